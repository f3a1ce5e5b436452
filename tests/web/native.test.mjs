// The core is deterministic across builds: for every preset, the page's wasm
// run and the native `avi` runner give bit-identical robot poses for the same
// scene and steps, at two times (one early, one late enough that robots have
// gone round obstacles, reached goals or stalled).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { useBrowser, open, ROOT } from './harness.mjs';

const env = useBrowser(before, after);
const TIMES = [15, 80]; // seconds

// The native runner of this source tree: $AVI_BIN, or a release build (cargo
// rebuilds it if the source changed) in $CARGO_TARGET_DIR or target/.
let built = null;
function aviBinary() {
  if (process.env.AVI_BIN) return process.env.AVI_BIN;
  if (!built) {
    execFileSync('cargo', ['build', '--release', '--quiet', '--bin', 'avi'], { cwd: ROOT, stdio: 'inherit' });
    built = path.join(process.env.CARGO_TARGET_DIR || path.join(ROOT, 'target'), 'release', 'avi');
  }
  return built;
}

function native(preset, seconds) {
  const out = execFileSync(aviBinary(), ['run', `maps/${preset}.json`, '--duration', String(seconds), '--json'], { cwd: ROOT });
  return JSON.parse(out.toString());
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
    const want = TIMES.map((t) => native(preset, t));
    const ctx = await env.browser.newContext();
    const { page, errors } = await open(ctx, env.server.url);
    const got = await page.evaluate(([name, times]) => {
      const a = window.__avi;
      a.pause();
      a.pg.load_preset(name);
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
    }, [preset, TIMES]);
    for (let k = 0; k < TIMES.length; k++) {
      const w = want[k].robots.flatMap((r) => r.final_pose);
      const g = got[k];
      assert.equal(g.time, want[k].sim_time_s, `${TIMES[k]} s: same number of steps`);
      assert.equal(g.poses.length, w.length);
      for (let i = 0; i < w.length; i++) {
        assert.ok(Object.is(g.poses[i], w[i]), `${TIMES[k]} s, value ${i}: browser ${g.poses[i]} vs native ${w[i]}`);
      }
    }
    assert.deepEqual(errors, []);
    await ctx.close();
  });
}
