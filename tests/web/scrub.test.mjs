// The timeline in the page: the state at a moment reached by dragging the
// timeline back (or forward again) equals the first pass's at that moment,
// bit for bit (the whole world's state, random generator included, as text
// that writes every number exactly), alone and in compare mode; the plots'
// telemetry follows the scrub; play continues from the moment shown; the ←
// and → keys and the buttons step back and forward one step; the slider and
// the buttons work by touch at 820x1180.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { useBrowser, open, shot, touchDrag } from './harness.mjs';

const env = useBrowser(before, after);

// u-trap with range noise (the random generator matters) and, if `compare`, in compare mode.
async function setup(page, compare) {
  await page.evaluate((compare) => {
    const a = window.__avi;
    a.pause();
    a.pg.load_preset('u-trap');
    const sc = JSON.parse(a.pg.to_json());
    sc.params.range_noise_std = 0.02;
    if (compare) sc.compare = { controllers: ['conventional', 'adaptive'] };
    a.loadJson(JSON.stringify(sc));
    a.reset();
  }, compare);
}

// The first pass: the states of every run at every multiple of `each` steps up to `total`.
const firstPass = (page, each, total) => page.evaluate(([each, total]) => {
  const pg = window.__avi.pg;
  const states = {};
  const take = () => { states[pg.steps()] = Array.from({ length: pg.run_count() }, (_, i) => [pg.run_state(i), pg.run_telemetry_len(i, 0)]); };
  take();
  while (pg.steps() < total) {
    if (pg.finished()) throw new Error(`the run finished at step ${pg.steps()}, before ${total}`);
    pg.step(each);
    take();
  }
  window.__avi.redraw();
  return states;
}, [each, total]);

// Drags the timeline's slider to step `n` the way a user's drag ends there: its value and an input event.
const slideTo = (page, n) => page.evaluate((n) => {
  const r = document.getElementById('tl-range');
  r.value = String(n);
  r.dispatchEvent(new Event('input', { bubbles: true }));
}, n);

const now = (page) => page.evaluate(() => {
  const pg = window.__avi.pg;
  return { at: pg.steps(), states: Array.from({ length: pg.run_count() }, (_, i) => [pg.run_state(i), pg.run_telemetry_len(i, 0)]) };
});

for (const compare of [false, true]) {
  test(`scrubbing the timeline gives the first pass's state bit for bit${compare ? ' (compare mode, both runs)' : ''}`, async () => {
    const ctx = await env.browser.newContext({ viewport: { width: 1280, height: 720 } });
    const { page, errors } = await open(ctx, env.server.url);
    await setup(page, compare);
    const states = await firstPass(page, 100, 2000);
    assert.equal(await page.evaluate(() => window.__avi.pg.furthest_steps()), 2000);
    await page.waitForTimeout(100); // a frame: the slider follows the run
    assert.equal(await page.getAttribute('#tl-range', 'max'), '2000');
    // Back, further back, forward, to the start, to the end, about.
    for (const at of [1500, 400, 500, 0, 2000, 100, 1000, 1900, 200]) {
      await slideTo(page, at);
      const got = await now(page);
      assert.equal(got.at, at);
      assert.equal(got.states.length, compare ? 2 : 1);
      got.states.forEach(([state, rows], run) => {
        assert.ok(state === states[at][run][0], `run ${run}: the state at step ${at} reached by scrubbing differs from the first pass's`);
        assert.equal(rows, states[at][run][1], `run ${run}: the telemetry is cut back to step ${at}`);
      });
    }
    // The clock and the slider show the moment.
    await page.waitForTimeout(100);
    assert.equal(await page.inputValue('#tl-range'), '200');
    assert.match(await page.textContent('#tl-time'), /^4\.00 s of 40\.00 s$/);
    await shot(page, `compare-scrub${compare ? '-both' : ''}-1280x720`);
    assert.deepEqual(errors, []);
    await ctx.close();
  });
}

test('the ← and → keys and the buttons step back and forward one step; play continues from the moment shown', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await setup(page, false);
  const states = await firstPass(page, 1, 300);
  await page.locator('#view').click({ position: { x: 5, y: 5 } }); // focus on the page, not a field
  await page.keyboard.press('ArrowLeft');
  let got = await now(page);
  assert.equal(got.at, 299);
  assert.ok(got.states[0][0] === states[299][0][0], 'one step back: the first pass at step 299');
  for (let k = 0; k < 10; k++) await page.keyboard.press('ArrowLeft');
  got = await now(page);
  assert.equal(got.at, 289);
  assert.ok(got.states[0][0] === states[289][0][0]);
  await page.keyboard.press('ArrowRight');
  got = await now(page);
  assert.equal(got.at, 290);
  assert.ok(got.states[0][0] === states[290][0][0]);
  await page.click('#tl-back');
  await page.click('#tl-back');
  assert.equal((await now(page)).at, 288);
  await page.click('#tl-fwd');
  got = await now(page);
  assert.equal(got.at, 289);
  assert.ok(got.states[0][0] === states[289][0][0]);
  // Play from step 100: the run goes on from there, and reaches the first pass's states again.
  await slideTo(page, 100);
  await page.keyboard.press(' ');
  await page.waitForFunction(() => window.__avi.pg.steps() > 160, null, { timeout: 10000 });
  await page.keyboard.press(' ');
  const at = await page.evaluate(() => window.__avi.pg.steps());
  assert.ok(at > 160 && at < 1000, `playing went on from step 100 (now ${at})`);
  if (at <= 300) assert.ok((await now(page)).states[0][0] === states[at][0][0], `step ${at} after playing on equals the first pass`);
  await slideTo(page, 150);
  assert.ok((await now(page)).states[0][0] === states[150][0][0]);
  // At the end of the run so far, → takes a new step.
  const end = await page.evaluate(() => window.__avi.pg.furthest_steps());
  await slideTo(page, end);
  await page.keyboard.press('ArrowRight');
  assert.equal((await now(page)).at, end + 1);
  // An edit restarts the run and the timeline.
  await page.evaluate(() => window.__avi.pg.set_param('adaptation_rate', 0.8));
  await page.evaluate(() => window.__avi.S.pg.reset());
  assert.equal(await page.evaluate(() => window.__avi.pg.furthest_steps()), 0);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('the timeline by touch on a tablet (820x1180): drag back, tap the step buttons', async () => {
  const ctx = await env.browser.newContext({ viewport: { width: 820, height: 1180 }, hasTouch: true, isMobile: true });
  const { page, errors } = await open(ctx, env.server.url);
  await setup(page, true);
  const states = await firstPass(page, 100, 2000);
  for (const id of ['#tl-back', '#tl-fwd', '#tl-range']) {
    const b = await page.locator(id).boundingBox();
    assert.ok(b.height >= 40 && b.width >= 40, `${id}: ${b.width.toFixed(0)} x ${b.height.toFixed(0)} px, at least 40 on touch`);
  }
  const r = await page.locator('#tl-range').boundingBox();
  const y = r.y + r.height / 2;
  // From the thumb at the right end to about the middle.
  await touchDrag(page, [r.x + r.width - 6, y], [r.x + r.width / 2, y]);
  const mid = await page.evaluate(() => window.__avi.pg.steps());
  assert.ok(mid > 600 && mid < 1400, `dragged back to about the middle: step ${mid} of 2000`);
  await shot(page, 'compare-scrub-touch-820x1180');
  const tap = async (id) => {
    const b = await page.locator(id).boundingBox();
    await page.touchscreen.tap(b.x + b.width / 2, b.y + b.height / 2);
  };
  await tap('#tl-back');
  assert.equal(await page.evaluate(() => window.__avi.pg.steps()), mid - 1);
  await tap('#tl-fwd');
  await tap('#tl-fwd');
  assert.equal(await page.evaluate(() => window.__avi.pg.steps()), mid + 1);
  // Exact there too, both runs.
  await slideTo(page, 1000);
  (await now(page)).states.forEach(([s], run) => assert.ok(s === states[1000][run][0], `run ${run} at step 1000`));
  assert.deepEqual(errors, []);
  await ctx.close();
});
