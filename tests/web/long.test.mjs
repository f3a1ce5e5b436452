// A long run in the page: sixteen robots at 8x for 30 simulated minutes keep
// the memory bounded and the frame time steady. The run is stepped in big
// batches through the test hooks (each batch drawn, and the page's own frame
// loop given a frame between batches for its plots and metrics) rather than
// waited for in real time; frames are timed at the start and at the end, both
// as the test hook's step(n) + render and as the page's own frame loop playing
// at 8x.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { useBrowser, open, shot } from './harness.mjs';

// Precise JS heap figures and a callable GC, so the heap is compared after collection.
const env = useBrowser(before, after, { args: ['--enable-precise-memory-info', '--js-flags=--expose-gc'] });

const MINUTES = 30;
const SPEED = 8;
// Steps per frame at 8x and 60 frames per second with dt = 0.02 s: 8 / 60 / 0.02 = 6.67.
const FRAME_STEPS = 7;
const ROW_BYTES = 13 * 8; // a TelemetryRow of src/sim/metrics.rs: 13 f64
const ROW_BUDGET = 1e6; // TELEMETRY_ROW_BUDGET of src/web/handle.rs

// circle-swap-16 made to run for the whole 30 minutes: a goal tolerance no
// robot ever meets (1e-6 m is not enough: robots settle that close to their
// goals, 13 of 16 within 30 minutes), and three moving obstacles, two going
// round the circle of starts and goals both ways and one across it, that keep
// pushing the robots off their goals, so they keep moving to the end.
function longScene(presetJson) {
  const sc = JSON.parse(presetJson);
  // The ring's points lie half-way between the robots' starts (a disc may not start on a robot).
  const ring = Array.from({ length: 16 }, (_, i) => [5.5 + 4 * Math.cos(((i + 0.5) * Math.PI) / 8), 5.5 + 4 * Math.sin(((i + 0.5) * Math.PI) / 8)]);
  sc.name = 'circle-swap-16-long';
  sc.params.goal_tolerance = 1e-300;
  sc.sim.duration_s = MINUTES * 60;
  sc.dynamic_obstacles = [
    { radius: 0.2, speed: 0.3, mode: 'loop', start_delay_s: 60, waypoints: ring },
    { radius: 0.2, speed: 0.3, mode: 'loop', start_delay_s: 100, waypoints: [...ring].reverse() },
    { radius: 0.2, speed: 0.2, mode: 'ping_pong', start_delay_s: 5, waypoints: [[2.5, 5.5], [8.5, 5.5]] },
  ];
  return JSON.stringify(sc);
}

const MB = 1024 * 1024;
const mb = (b) => `${(b / MB).toFixed(1)} MB`;
const ms = (v) => `${v.toFixed(2)} ms`;

// Alone, and in compare mode (the scene's adaptive run against a conventional one: two worlds, two sets of snapshots).
for (const compare of [false, true]) test(`sixteen robots at ${SPEED}x for ${MINUTES} simulated minutes: memory bounded, frame time steady${compare ? ' (compare mode)' : ''}`, async () => {
  const tag = compare ? '[long run, compare]' : '[long run]';
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  const preset = await page.evaluate(() => {
    const pg = new window.__avi.avi.Playground();
    pg.load_preset('circle-swap-16');
    const j = pg.to_json();
    pg.free();
    return j;
  });
  const scene = JSON.parse(longScene(preset));
  if (compare) scene.compare = { controllers: ['adaptive', 'conventional'] };
  await page.evaluate((json) => { window.__avi.pause(); window.__avi.loadJson(json); window.__avi.reset(); }, JSON.stringify(scene));
  await page.selectOption('#speed', String(SPEED));
  assert.equal(await page.evaluate(() => window.__avi.S.speed), SPEED);

  // Helpers in the page: memory (wasm linear memory, GC'd JS heap), frame timing.
  await page.evaluate(async () => {
    const a = window.__avi;
    const wasm = await a.avi.default(); // the instance the page runs (init returns it once loaded)
    const T = {};
    T.memory = () => { window.gc(); return { wasm: wasm.memory.buffer.byteLength, heap: performance.memory.usedJSHeapSize }; };
    // `n` frames of the hook's step(k) + render (+ clock and metrics), each timed: median and max.
    T.frames = (n, k) => {
      const xs = [];
      for (let i = 0; i < n; i++) {
        const t0 = performance.now();
        a.stepN(k);
        xs.push(performance.now() - t0);
      }
      xs.sort((p, q) => p - q);
      return { median: xs[n >> 1], max: xs[n - 1] };
    };
    // The page's own loop playing for `wallMs`: mean and max work per frame.
    T.play = async (wallMs) => {
      a.resetFrameStats();
      a.play();
      await new Promise((r) => setTimeout(r, wallMs));
      a.pause();
      const f = a.frameStats;
      return { frames: f.n, mean: f.work / Math.max(1, f.n), max: f.max, steps: f.steps, stepMs: f.stepMs };
    };
    // Steps in batches of `batch` until sim time `until`, letting the page draw a frame between batches.
    T.runTo = async (until, batch) => {
      while (a.pg.time() < until - 1e-9 && !a.pg.finished()) {
        a.stepN(Math.max(1, Math.min(batch, Math.round((until - a.pg.time()) / a.pg.dt()))));
        await new Promise((r) => requestAnimationFrame(() => r()));
      }
      return a.pg.time();
    };
    T.pathLengths = () => a.pg.reports().map((r) => r.path_length_m);
    // Telemetry rows of every robot of every run.
    T.rows = () => Array.from({ length: a.pg.run_count() * a.pg.robot_count() }, (_, k) => a.pg.run_telemetry_len(Math.floor(k / a.pg.robot_count()), k % a.pg.robot_count())).reduce((p, q) => p + q, 0);
    window.__long = T;
  });

  const wallStart = Date.now();
  await page.evaluate(() => window.__long.runTo(1, 50)); // first frames: the map raster and trails exist
  const mem0 = await page.evaluate(() => window.__long.memory());
  const frames0 = await page.evaluate((k) => window.__long.frames(60, k), FRAME_STEPS);
  const loop0 = await page.evaluate(() => window.__long.play(1500));

  const end = MINUTES * 60;
  // Two thirds of the way, then to 90 s before the end: how far the robots went in the last stretch.
  await page.evaluate((t) => window.__long.runTo(t, 1500), end - 90);
  const lengthsBefore = await page.evaluate(() => window.__long.pathLengths());
  await page.evaluate((t) => window.__long.runTo(t, 1500), end - 30);
  const frames1 = await page.evaluate((k) => window.__long.frames(60, k), FRAME_STEPS);
  const loop1 = await page.evaluate(() => window.__long.play(1500));
  await page.evaluate((t) => window.__long.runTo(t, 1500), end);
  const mem1 = await page.evaluate(() => window.__long.memory());
  const state = await page.evaluate(() => ({
    time: window.__avi.pg.time(),
    finished: window.__avi.pg.finished(),
    arrived: window.__avi.pg.reports().filter((r) => r.reached_goal).length,
    rows: window.__long.rows(),
    snapshots: window.__avi.pg.snapshot_count(),
    snapshotEvery: window.__avi.pg.snapshot_every(),
    snapshotBytes: window.__avi.pg.snapshot_bytes(),
  }));
  const lengthsAfter = await page.evaluate(() => window.__long.pathLengths());
  await shot(page, compare ? 'compare-long-run-end' : 'long-run-end');

  // Two more runs of the same scene after a reset reuse what the first freed: no growth.
  const again = async () => {
    await page.evaluate(() => window.__avi.reset());
    await page.evaluate((t) => window.__long.runTo(t, 3000), end);
    return page.evaluate(() => window.__long.memory());
  };
  const mem2 = await again();
  const mem3 = await again();
  const wallSeconds = (Date.now() - wallStart) / 1000;

  console.log(`${tag} the timeline keeps ${state.snapshots} snapshots, every ${state.snapshotEvery} steps, about ${mb(state.snapshotBytes)}`);
  const moved = lengthsAfter.map((l, i) => l - lengthsBefore[i]);
  console.log(`${tag} ${MINUTES} min of 16 robots in ${wallSeconds.toFixed(1)} s of wall time; ${state.rows} telemetry rows`);
  console.log(`${tag} wasm memory ${mb(mem0.wasm)} at the start, ${mb(mem1.wasm)} at the end, ${mb(mem2.wasm)} and ${mb(mem3.wasm)} after a second and a third run; `
    + `JS heap ${mb(mem0.heap)} -> ${mb(mem1.heap)} -> ${mb(mem2.heap)} -> ${mb(mem3.heap)}`);
  console.log(`${tag} step(${FRAME_STEPS}) + render: median ${ms(frames0.median)} (max ${ms(frames0.max)}) at the start, `
    + `${ms(frames1.median)} (max ${ms(frames1.max)}) at the end`);
  const perFrame = (l) => `${l.frames} frames of ${(l.steps / Math.max(1, l.frames)).toFixed(1)} steps, mean ${ms(l.mean)} (max ${ms(l.max)})`;
  console.log(`${tag} the page's loop at ${SPEED}x for 1.5 s: ${perFrame(loop0)} at the start, ${perFrame(loop1)} at the end`);
  console.log(`${tag} metres driven in the last 90 s, per robot: ${moved.map((m) => m.toFixed(2)).join(' ')}`);

  // The whole 30 minutes ran, with every robot still going at the end.
  assert.ok(Math.abs(state.time - end) < 1e-6 && state.finished, `run to ${end} s (t = ${state.time})`);
  assert.equal(state.arrived, 0, 'no robot ever arrives (the tolerance is never met)');
  assert.ok(moved.every((m) => m > 0.2), `every robot moved in the last 90 s: ${moved.map((m) => m.toFixed(2))}`);

  // Memory. The world keeps a telemetry row per robot every few steps (the
  // handle thins them to at most TELEMETRY_ROW_BUDGET rows a run), the view
  // a trail of at most 2000 points per robot, and the timeline at most 64
  // snapshots of the world without its telemetry (thinned as the run grows);
  // nothing else grows with the run. So the growth is at most the rows times
  // their size, times 3 for the Vecs' doubling (capacity up to twice the
  // length, plus the blocks a reallocation leaves behind), plus the
  // snapshots, plus 8 MB for the trails and the allocator.
  assert.ok(state.rows <= ROW_BUDGET + 16, `${state.rows} rows within the budget`);
  // The timeline's snapshots (src/sim/timeline.rs) stay within their cap and budget.
  assert.ok(state.snapshots <= 64 && state.snapshotBytes <= 48 * MB, `${state.snapshots} snapshots, ${mb(state.snapshotBytes)}`);
  const bound = mem0.wasm + 3 * state.rows * ROW_BYTES + state.snapshotBytes + 8 * MB;
  assert.ok(mem1.wasm <= bound, `wasm memory ${mb(mem1.wasm)} within ${mb(bound)}`);
  // Later runs reuse the freed memory: their rows go into the first run's row
  // Vecs (World::reuse_telemetry; before it, the Vecs grew anew beside the
  // freed ones and a third run could take 10 MB more). The slack of 2 MB is
  // for the allocator's placement of the snapshots and trails, which the
  // page's frames interleave with the steps as the machine's timing falls.
  for (const [k, m] of [[2, mem2], [3, mem3]]) {
    assert.ok(m.wasm <= mem1.wasm + 2 * MB, `run ${k} reuses the memory: ${mb(m.wasm)} after it, ${mb(mem1.wasm)} after the first`);
  }
  // The JS side keeps nothing per step (Rust draws the plots from the world's telemetry).
  const heapBound = mem0.heap + 16 * MB;
  for (const m of [mem1, mem2, mem3]) assert.ok(m.heap <= heapBound, `JS heap ${mb(m.heap)} within ${mb(heapBound)}`);

  // Frame time steady: the end within 2.5x the start, plus 3 ms for the
  // noise of a shared machine (software rendering, other processes).
  assert.ok(frames1.median <= 2.5 * frames0.median + 3, `step + render: ${ms(frames1.median)} at the end vs ${ms(frames0.median)} at the start`);
  assert.ok(loop0.frames > 10 && loop1.frames > 10, 'the page loop ran');
  assert.ok(loop1.mean <= 2.5 * loop0.mean + 3, `page frames: ${ms(loop1.mean)} at the end vs ${ms(loop0.mean)} at the start`);
  assert.deepEqual(errors, []);
  await ctx.close();
});
