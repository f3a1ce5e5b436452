// The core is deterministic across builds: the page's wasm run and the native
// `avi` runner give bit-identical robot poses for the same scene and steps.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { useBrowser, open, ROOT } from './harness.mjs';

const env = useBrowser(before, after);

function aviBinary() {
  const bin = process.env.AVI_BIN || path.join(ROOT, 'target/release/avi');
  if (!fs.existsSync(bin)) execFileSync('cargo', ['build', '--release', '--quiet', '--bin', 'avi'], { cwd: ROOT, stdio: 'inherit' });
  return bin;
}

for (const [preset, seconds] of [['paper-multi', 30], ['paper-sim2', 40]]) {
  test(`${preset}: wasm in the browser and native agree to the bit after ${seconds} s`, async () => {
    const out = execFileSync(aviBinary(), ['run', `maps/${preset}.json`, '--duration', String(seconds), '--json'], { cwd: ROOT });
    const native = JSON.parse(out.toString());
    const want = native.robots.flatMap((r) => r.final_pose);
    const steps = Math.round(seconds / 0.02);
    const ctx = await env.browser.newContext();
    const { page, errors } = await open(ctx, env.server.url);
    const got = await page.evaluate(([name, n]) => {
      window.__avi.pause();
      window.__avi.pg.load_preset(name);
      window.__avi.reset();
      window.__avi.stepN(n);
      return { poses: window.__avi.positions(), time: window.__avi.pg.time() };
    }, [preset, steps]);
    assert.equal(got.time, native.sim_time_s, 'same number of steps');
    assert.equal(got.poses.length, want.length);
    for (let i = 0; i < want.length; i++) {
      assert.ok(Object.is(got.poses[i], want[i]), `value ${i}: browser ${got.poses[i]} vs native ${want[i]}`);
    }
    assert.deepEqual(errors, []);
    await ctx.close();
  });
}
