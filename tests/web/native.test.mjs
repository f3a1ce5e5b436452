// The core is deterministic across builds: the page's wasm run and the native
// `avi` runner give bit-identical robot poses for the same scene and steps.
// Checked on every preset at two times (one early, one late enough that
// robots have gone round obstacles, reached goals or stalled), and on a dozen
// generated scenes (2-8 robots, moving obstacles in every mode, unknown
// boxes, range noise, the 360-ray scan, remedies on and off, varied seeds
// and steps) at three times: each scene is written to a temporary file for
// the runner and the same JSON text is opened in the page.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { useBrowser, open, ROOT, aviBinary } from './harness.mjs';
import { generatedScene, REMEDIES_OFF } from './scenes.mjs';

const env = useBrowser(before, after);
const TIMES = [15, 80]; // seconds, presets
const GEN_TIMES = [6, 24, 60]; // seconds, generated scenes
const GENERATED = 12;

// The runner's report of `file` (stderr, its goal warnings, is not wanted here).
function native(file, seconds) {
  const out = execFileSync(aviBinary(), ['run', file, '--duration', String(seconds), '--json'], { cwd: ROOT, stdio: ['ignore', 'pipe', 'pipe'] });
  return JSON.parse(out.toString());
}

// In the page: open the scene (`how` is {preset} or {json}), then step to each time as the runner counts steps.
async function pageRun(page, how, times) {
  return page.evaluate(([how, times]) => {
    const a = window.__avi;
    a.pause();
    if (how.preset) a.pg.load_preset(how.preset);
    else a.loadJson(how.json);
    a.reset();
    const dt = a.pg.dt();
    const out = [];
    for (const t of times) {
      // The runner's step count for a time limit, minus the steps already taken.
      const steps = Math.max(0, Math.ceil(t / dt - 1e-9) - a.pg.steps());
      a.pg.step(steps);
      out.push({ poses: Array.from(a.pg.poses()), time: a.pg.time() });
    }
    return out;
  }, [how, times]);
}

function assertSame(want, got, times) {
  for (let k = 0; k < times.length; k++) {
    const w = want[k].robots.flatMap((r) => r.final_pose);
    const g = got[k];
    assert.ok(Object.is(g.time, want[k].sim_time_s), `${times[k]} s: same number of steps (browser t = ${g.time}, native ${want[k].sim_time_s})`);
    assert.equal(g.poses.length, w.length);
    for (let i = 0; i < w.length; i++) {
      assert.ok(Object.is(g.poses[i], w[i]), `${times[k]} s, value ${i}: browser ${g.poses[i]} vs native ${w[i]}`);
    }
  }
}

const presets = fs.readdirSync(path.join(ROOT, 'maps')).filter((f) => f.endsWith('.json')).map((f) => f.slice(0, -5)).sort();

test('the page offers every preset of maps/', async () => {
  const ctx = await env.browser.newContext();
  const { page, errors } = await open(ctx, env.server.url);
  const names = await page.evaluate(() => window.__avi.avi.preset_names());
  assert.deepEqual([...names].sort(), presets);
  assert.deepEqual(errors, []);
  await ctx.close();
});

for (const preset of presets) {
  test(`${preset}: wasm in the browser and native agree to the bit after ${TIMES.join(' s and ')} s`, async () => {
    const want = TIMES.map((t) => native(`maps/${preset}.json`, t));
    const ctx = await env.browser.newContext();
    const { page, errors } = await open(ctx, env.server.url);
    assertSame(want, await pageRun(page, { preset }, TIMES), TIMES);
    assert.deepEqual(errors, []);
    await ctx.close();
  });
}

test('the generated scenes cover what they should', () => {
  const scenes = Array.from({ length: GENERATED }, (_, k) => generatedScene(k));
  const counts = new Set(scenes.map((s) => s.robots.length));
  for (let n = 2; n <= 8; n++) assert.ok(counts.has(n), `a scene with ${n} robots`);
  const modes = new Set(scenes.flatMap((s) => s.dynamic_obstacles.map((d) => d.mode)));
  assert.deepEqual([...modes].sort(), ['loop', 'once', 'ping_pong']);
  assert.ok(scenes.every((s) => s.unknown_obstacles.length > 0 && s.dynamic_obstacles.length > 0));
  const noisy = scenes.filter((s) => s.params.range_noise_std >= 0.01 && s.params.range_noise_std <= 0.03).length;
  assert.ok(noisy >= 8, `${noisy} scenes with range noise`);
  assert.ok(scenes.filter((s) => s.params.scan === 'full360').length >= 3, '360-ray scan in some');
  const off = scenes.map(remediesOff);
  assert.ok(off.includes(0) && off.includes(8) && off.some((n) => n > 0 && n < 8), 'remedies all on, all off and mixed');
  assert.equal(new Set(scenes.map((s) => s.sim.seed)).size, GENERATED, 'a seed each');
  assert.ok(new Set(scenes.map((s) => s.sim.dt)).size >= 2, 'more than one dt');
});

const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'avi-native-'));
after(() => fs.rmSync(tmp, { recursive: true, force: true }));

const remediesOff = (scene) => Object.entries(REMEDIES_OFF).filter(([name, off]) => scene.params[name] === off).length;

for (let k = 0; k < GENERATED; k++) {
  const scene = generatedScene(k);
  const what = `${scene.robots.length} robots, ${scene.dynamic_obstacles.map((d) => d.mode).join('/')}, `
    + `${scene.params.scan === 'full360' ? '360 rays' : '7 rays'}, noise ${scene.params.range_noise_std ?? 0}, `
    + `${remediesOff(scene)} of ${Object.keys(REMEDIES_OFF).length} remedies off, dt ${scene.sim.dt}`;
  test(`generated scene ${k} (${what}): browser and native agree to the bit at ${GEN_TIMES.join(', ')} s`, async () => {
    const json = JSON.stringify(scene);
    const file = path.join(tmp, `generated-${k}.json`);
    fs.writeFileSync(file, json);
    const want = GEN_TIMES.map((t) => native(file, t));
    const ctx = await env.browser.newContext();
    const { page, errors } = await open(ctx, env.server.url);
    const got = await pageRun(page, { json }, GEN_TIMES);
    assert.equal(await page.evaluate(() => window.__avi.S.info.name), scene.name);
    assertSame(want, got, GEN_TIMES);
    assert.deepEqual(errors, []);
    await ctx.close();
  });
}
