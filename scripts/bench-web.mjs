#!/usr/bin/env node
// Browser benchmark (not a timed test): frame time of the page in headless
// Chromium with 10 to 2000 robots (AVI_BENCH_SIZES=10,100,... picks others), and the wasm step time against the
// native one for the same scene (native: the `avi` runner, timed from here).
//
// Usage: node scripts/bench-web.mjs [--avi PATH]   (after scripts/build-web.sh)
//        node scripts/bench-web.mjs --old DIR      (DIR: an older build's www/, its pkg/ built)
// With --old, the page of the old build (its own HTML, JavaScript and wasm)
// and of www/ are compared: three runs of each, alternating, in one go;
// medians of the frame rates and the ratio new / old. An old build is made
// from a worktree of its commit: `git worktree add ../old COMMIT`, then
// `scripts/build-web.sh --test-hooks` there (both builds the same way).
// The native figure needs a release `avi` binary: PATH, $AVI_BIN, or
// target/release/avi; without one only the wasm figures are printed.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { startServer, launch, open, ROOT } from '../tests/web/harness.mjs';
import { crowd } from '../tests/web/scenes.mjs';

const argAvi = process.argv.indexOf('--avi');
const aviBin = [argAvi > 0 ? process.argv[argAvi + 1] : null, process.env.AVI_BIN, path.join(ROOT, 'target/release/avi')]
  .find((p) => p && fs.existsSync(p));

const scene = (n) => crowd(n, `bench-${n}`);

function nativeStepMs(file, steps) {
  const t = (d) => {
    const t0 = process.hrtime.bigint();
    execFileSync(aviBin, ['run', file, '--duration', String(d), '--json'], { stdio: ['ignore', 'pipe', 'inherit'] });
    return Number(process.hrtime.bigint() - t0) / 1e6;
  };
  t(0.02); // warm the file cache
  const best = (d) => Math.min(...Array.from({ length: 5 }, () => t(d)));
  return (best(steps * 0.02) - best(0.02)) / (steps - 1);
}

const argOld = process.argv.indexOf('--old');
if (argOld > 0) {
  await compareBuilds(process.argv[argOld + 1]);
  process.exit(0);
}

/** Plays `n` robots at 1x for `secs` s (after half a second to settle); the page's frame statistics. */
async function playFor(page, n, secs) {
  const json = JSON.stringify(scene(n));
  await page.evaluate((t) => { window.__avi.loadJson(t); window.__avi.setSpeed(1); window.__avi.play(); }, json);
  await page.waitForTimeout(500);
  await page.evaluate(() => window.__avi.resetFrameStats());
  await page.waitForTimeout(secs * 1000);
  return page.evaluate(() => ({ ...window.__avi.frameStats }));
}

/** Drawing alone: paused where the run got to, a forced redraw every animation frame for 2 s; redraws per second. */
function drawOnlyRate(page) {
  return page.evaluate(() => new Promise((res) => {
    const pg = window.__avi.pg;
    window.__avi.pause();
    let k = 0;
    const t0 = performance.now();
    const g = () => {
      pg.render(true);
      k++;
      if (performance.now() - t0 < 2000) requestAnimationFrame(g);
      else res(k / ((performance.now() - t0) / 1000));
    };
    requestAnimationFrame(g);
  }));
}

/** Frames/s of the page playing `n` robots at 1x for 4 s, and of forced redraws alone, paused, for 2 s. */
async function frameRates(page, n) {
  const f = await playFor(page, n, 4);
  const drawOnly = await drawOnlyRate(page);
  // The render() call alone, paused: the median of 41 forced redraws, each after an animation frame.
  const syncMs = await page.evaluate(() => new Promise((res) => {
    const pg = window.__avi.pg;
    const xs = [];
    const g = () => {
      const t0 = performance.now();
      pg.render(true);
      xs.push(performance.now() - t0);
      if (xs.length < 41) requestAnimationFrame(g);
      else res(xs.sort((a, b) => a - b)[20]);
    };
    requestAnimationFrame(g);
  }));
  return { fps: f.n / 4, drawOnly, renderMs: f.renderMs / f.n, syncMs };
}

/** The old build's page folder `oldWww` against www/: three alternating runs each, medians. */
async function compareBuilds(oldWww) {
  const sizes = (process.env.AVI_BENCH_SIZES || '10,100,500,1000,2000').split(',').map(Number);
  const servers = { old: await startServer({ www: oldWww }), new: await startServer() };
  const browser = await launch();
  const runs = { old: [], new: [] };
  for (let rep = 0; rep < 3; rep++) {
    for (const build of ['old', 'new']) {
      const ctx = await browser.newContext({ viewport: { width: 1400, height: 860 } });
      const { page, errors } = await open(ctx, servers[build].url);
      const row = {};
      for (const n of sizes) row[n] = await frameRates(page, n);
      if (errors.length) console.log(`${build} build, console errors:`, errors);
      runs[build].push(row);
      await ctx.close();
    }
  }
  await browser.close();
  await servers.old.close();
  await servers.new.close();
  const median = (xs) => [...xs].sort((a, b) => a - b)[1];
  const pad = (v, w) => String(v).padStart(w);
  console.log(`Old build ${oldWww} against www/, headless Chromium (software rendering: a floor), medians of 3 alternating runs`);
  console.log(`${pad('robots', 7)} ${pad('old f/s', 8)} ${pad('new f/s', 8)} ${pad('new/old', 8)} ${pad('old draw-only', 14)} ${pad('new draw-only', 14)} ${pad('new/old', 8)} ${pad('old draw ms', 12)} ${pad('new draw ms', 12)} ${pad('old render ms', 14)} ${pad('new render ms', 14)} ${pad('new/old', 8)}`);
  for (const n of sizes) {
    const m = (b, k) => median(runs[b].map((r) => r[n][k]));
    console.log(`${pad(n, 7)} ${pad(m('old', 'fps').toFixed(1), 8)} ${pad(m('new', 'fps').toFixed(1), 8)} ${pad((m('new', 'fps') / m('old', 'fps')).toFixed(3), 8)} `
      + `${pad(m('old', 'drawOnly').toFixed(1), 14)} ${pad(m('new', 'drawOnly').toFixed(1), 14)} ${pad((m('new', 'drawOnly') / m('old', 'drawOnly')).toFixed(3), 8)} `
      + `${pad(m('old', 'renderMs').toFixed(2), 12)} ${pad(m('new', 'renderMs').toFixed(2), 12)} `
      + `${pad(m('old', 'syncMs').toFixed(2), 14)} ${pad(m('new', 'syncMs').toFixed(2), 14)} ${pad((m('new', 'syncMs') / m('old', 'syncMs')).toFixed(3), 8)}`);
  }
  console.log('Each run (f/s playing / draw-only f/s / render ms paused):');
  for (const build of ['old', 'new']) {
    runs[build].forEach((r, i) => console.log(`  ${build} run ${i + 1}: ${sizes.map((n) => `${n}: ${r[n].fps.toFixed(1)} / ${r[n].drawOnly.toFixed(1)} / ${r[n].syncMs.toFixed(2)}`).join(', ')}`));
  }
  console.log('f/s = animation frames per second playing at 1x; draw-only = forced redraws per second, paused; draw ms = the render() call per frame while playing; render ms = the median render() call of 41 forced redraws, paused, one an animation frame.');
}

const server = await startServer();
const browser = await launch();
const ctx = await browser.newContext({ viewport: { width: 1400, height: 860 } });
const { page, errors } = await open(ctx, server.url);
const results = [];
const sizes = (process.env.AVI_BENCH_SIZES || '10,100,500,1000,2000').split(',').map(Number);
for (const n of sizes) {
  const json = JSON.stringify(scene(n));
  const secs = 4;
  const f = await playFor(page, n, secs);
  const drawOnly = await drawOnlyRate(page);
  // The same k steps from the start, best of 5, in the page and natively.
  const steps = n >= 1000 ? 50 : n >= 500 ? 200 : n >= 100 ? 1000 : 4000;
  const wasm = await page.evaluate((k) => {
    const pg = window.__avi.pg;
    window.__avi.pause();
    let best = Infinity;
    for (let rep = 0; rep < 5; rep++) {
      pg.reset();
      const t0 = performance.now();
      pg.step(k);
      best = Math.min(best, (performance.now() - t0) / k);
    }
    return best;
  }, steps);
  let native = null;
  if (aviBin) {
    const file = path.join(os.tmpdir(), `avi-bench-${n}.json`);
    fs.writeFileSync(file, json);
    native = nativeStepMs(file, steps);
  }
  results.push({ n, fps: f.n / secs, drawOnly, frameMs: f.work / f.n, frameMax: f.max, stepMs: f.stepMs / f.n, renderMs: f.renderMs / f.n, wasm, native });
}
await browser.close();
await server.close();

const pad = (s, w) => String(s).padStart(w);
console.log(`Headless Chromium (${'/usr/bin/chromium'}), scene: 20 m room, 400x400 cells, robots crossing to mirror goals, 1 dynamic obstacle, dt 0.02 s, 1x speed`);
console.log(`${pad('robots', 7)} ${pad('frames/s', 9)} ${pad('draw-only f/s', 14)} ${pad('frame ms', 9)} ${pad('steps ms', 9)} ${pad('draw ms', 8)} ${pad('max ms', 8)} ${pad('wasm step ms', 13)} ${pad('native step ms', 15)} ${pad('wasm/native', 12)}`);
for (const r of results) {
  console.log(`${pad(r.n, 7)} ${pad(r.fps.toFixed(1), 9)} ${pad(r.drawOnly.toFixed(1), 14)} ${pad(r.frameMs.toFixed(2), 9)} ${pad(r.stepMs.toFixed(2), 9)} ${pad(r.renderMs.toFixed(2), 8)} ${pad(r.frameMax.toFixed(1), 8)} ${pad(r.wasm.toFixed(3), 13)} `
    + `${pad(r.native == null ? 'n/a' : r.native.toFixed(3), 15)} ${pad(r.native == null ? 'n/a' : (r.wasm / r.native).toFixed(2) + 'x', 12)}`);
}
console.log('frame ms = the page\'s own work per animation frame (steps + drawing + panels), averaged, of which steps ms = the world\'s steps and draw ms = the render() call; frames/s = animation frames in 4 s at 1x; draw-only f/s = frames with a forced redraw and no steps, paused.');
console.log(aviBin ? `native = ${aviBin} run SCENE --duration D --json, timed from node: (best of 5 for D = k steps - best of 5 for 1 step) / (k - 1); wasm = best of 5 runs of pg.step(k) from the start (k = 4000, 1000, 200, 50 for 10, 100, 500, 1000+ robots).` : 'native: no avi binary found (build with cargo build --release, or pass --avi PATH)');
if (errors.length) console.log('console errors:', errors);
