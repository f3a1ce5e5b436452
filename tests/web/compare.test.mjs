// Compare mode in the page: each of the two runs equals, bit for bit, the
// native runner's single run of its controller; the link and the exported
// JSON carry the mode and reopen it; overlay and split switch (the split
// views share the camera: a tap on either half picks the same robot); the
// metrics table has both runs, the difference and the better one marked;
// every control works by touch at 820x1180. Screenshots at 1280x720 and
// 820x1180.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { useBrowser, open, shot, ROOT, ARTIFACTS, aviBinary } from './harness.mjs';

const env = useBrowser(before, after);

function native(file, controller, seconds) {
  const out = execFileSync(aviBinary(), ['run', file, '--controller', controller, '--duration', String(seconds), '--json'], { cwd: ROOT, stdio: ['ignore', 'pipe', 'pipe'] });
  return JSON.parse(out.toString());
}

const pause = (page) => page.evaluate(() => window.__avi.pause());

test('each run of compare mode equals the native single run of its controller, bit for bit', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'avi-compare-'));
  const cases = [
    { preset: 'paper-sim2', pair: ['conventional', 'adaptive'], seconds: 40 },
    { preset: 'paper-multi', pair: ['adaptive', 'goal_attracted'], seconds: 30 },
    { preset: 'arena', pair: ['conventional', 'adaptive'], seconds: 25 },
  ];
  for (const c of cases) {
    const got = await page.evaluate(([c]) => {
      const a = window.__avi;
      a.pause();
      a.pg.load_preset(c.preset);
      a.pg.set_compare(c.pair[0], c.pair[1], 'overlay');
      a.reset();
      a.pg.step(Math.ceil(c.seconds / a.pg.dt() - 1e-9));
      return { json: a.pg.to_json(), runs: [0, 1].map((i) => ({ poses: Array.from(a.pg.run_poses(i)), time: a.pg.run_time(i) })) };
    }, [c]);
    assert.deepEqual(JSON.parse(got.json).compare, { controllers: c.pair, layout: 'overlay' });
    const file = path.join(dir, `${c.preset}.json`);
    fs.writeFileSync(file, got.json);
    c.pair.forEach((ctrl, i) => {
      const want = native(file, ctrl, c.seconds);
      const w = want.robots.flatMap((r) => r.final_pose);
      const g = got.runs[i];
      assert.ok(Object.is(g.time, want.sim_time_s), `${c.preset}, run ${i + 1} (${ctrl}): t = ${g.time} in the page, ${want.sim_time_s} native`);
      assert.equal(g.poses.length, w.length);
      for (let k = 0; k < w.length; k++) assert.ok(Object.is(g.poses[k], w[k]), `${c.preset}, run ${i + 1} (${ctrl}), value ${k}: ${g.poses[k]} vs ${w[k]}`);
    });
    // The two runs differ (they are two controllers, not one run twice).
    assert.notDeepEqual(got.runs[0].poses, got.runs[1].poses, `${c.preset}: the two runs differ`);
  }
  fs.rmSync(dir, { recursive: true, force: true });
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('edits apply to both runs: they rebuild from the one scene', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  const got = await page.evaluate(() => {
    const a = window.__avi;
    a.pause();
    a.pg.load_preset('paper-multi');
    a.pg.set_compare('conventional', 'adaptive', 'overlay');
    a.pg.step(400);
    // Move robot 2's start: both runs restart from it, and stay each equal to its single run.
    a.pg.set_robot_start(2, 2.0, 2.0);
    a.reset();
    const start = [0, 1].map((i) => Array.from(a.pg.run_poses(i)).slice(6, 8));
    a.pg.step(600);
    const pair = [0, 1].map((i) => Array.from(a.pg.run_poses(i)));
    const json = a.pg.to_json();
    // The single runs of the edited scene, in a second handle.
    const single = ['conventional', 'adaptive'].map((k) => {
      const pg = new a.avi.Playground();
      const sc = JSON.parse(json);
      delete sc.compare;
      sc.robots.forEach((r) => { r.controller = k; });
      pg.load_json(JSON.stringify(sc));
      pg.step(600);
      const p = Array.from(pg.poses());
      pg.free();
      return p;
    });
    return { start, pair, single, steps: a.pg.steps() };
  });
  for (const s of got.start) assert.deepEqual(s, [2, 2], 'both runs start from the moved start');
  assert.equal(got.steps, 600);
  got.pair.forEach((p, i) => p.forEach((v, k) => assert.ok(Object.is(v, got.single[i][k]), `run ${i + 1}, value ${k}: ${v} vs ${got.single[i][k]}`)));
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('compare mode keeps the preset\'s name; an edit of the scene does not', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await pause(page);
  assert.equal(await page.locator('#preset').inputValue(), 'paper-sim1');
  await page.click('#compare-toggle');
  await page.click('#compare-split');
  assert.equal(await page.locator('#preset').inputValue(), 'paper-sim1', 'compare mode is not an edit of the scene');
  await page.click('#compare-toggle');
  assert.equal(await page.locator('#preset').inputValue(), 'paper-sim1');
  await page.evaluate(() => { window.__avi.pg.set_param('stiffness', 4); });
  await page.evaluate(() => window.__avi.reset());
  await page.locator('#compare-toggle').click();
  await page.locator('#compare-toggle').click();
  assert.equal(await page.locator('#preset').inputValue(), '', 'a changed parameter makes it a custom scene');
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('the link and the exported JSON carry compare mode and reopen it', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await pause(page);
  await page.selectOption('#compare-a', 'goal_attracted');
  await page.click('#compare-toggle');
  await page.click('#compare-split');
  const on = await page.evaluate(() => ({ pair: window.__avi.pg.compare_pair(), layout: window.__avi.pg.compare_layout() }));
  assert.deepEqual(on, { pair: ['goal_attracted', 'adaptive'], layout: 'split' });
  assert.equal(await page.getAttribute('#compare-toggle', 'aria-checked'), 'true');
  const url = await page.evaluate(() => window.__avi.link());
  const [d] = await Promise.all([page.waitForEvent('download'), page.click('#export-json')]);
  const chunks = [];
  for await (const c of await d.createReadStream()) chunks.push(c);
  const exported = Buffer.concat(chunks).toString();
  assert.deepEqual(JSON.parse(exported).compare, { controllers: ['goal_attracted', 'adaptive'], layout: 'split' });

  // A fresh page opens the link in compare mode, split, with the controls showing it.
  const other = await env.fresh();
  const { page: p2, errors: e2 } = await open(other, url);
  assert.deepEqual(await p2.evaluate(() => [window.__avi.pg.compare_pair(), window.__avi.pg.compare_layout(), window.__avi.pg.run_count()]),
    [['goal_attracted', 'adaptive'], 'split', 2]);
  assert.equal(await p2.getAttribute('#compare-toggle', 'aria-checked'), 'true');
  assert.equal(await p2.inputValue('#compare-a'), 'goal_attracted');
  assert.equal(await p2.getAttribute('#compare-split', 'aria-checked'), 'true');
  // The exported JSON opened in yet another page: the same.
  const third = await env.fresh();
  const { page: p3, errors: e3 } = await open(third, env.server.url);
  await p3.evaluate((j) => window.__avi.loadJson(j), exported);
  assert.deepEqual(await p3.evaluate(() => [window.__avi.pg.compare_pair(), window.__avi.pg.compare_layout()]), [['goal_attracted', 'adaptive'], 'split']);
  // Undo turns it back to what it was before the import; off again, the link has no compare.
  await p3.click('#compare-toggle');
  assert.equal(await p3.evaluate(() => window.__avi.pg.compare_pair()), null);
  assert.equal(JSON.parse(await p3.evaluate(() => window.__avi.pg.to_json())).compare, undefined);
  // A bad pair is refused with a message and changes nothing.
  await p3.selectOption('#compare-a', 'adaptive');
  await p3.click('#compare-toggle');
  await p3.locator('.msg.error', { hasText: 'two different controllers' }).waitFor({ timeout: 3000 });
  assert.equal(await p3.evaluate(() => window.__avi.pg.compare_pair()), null);
  const bad = await p3.evaluate(() => { try { window.__avi.pg.set_compare('adaptive', 'fuzzy', 'overlay'); return 'no error'; } catch (e) { return String(e.message || e); } });
  assert.match(bad, /compare, second controller: .*fuzzy/);
  for (const e of [errors, e2]) assert.deepEqual(e, []);
  assert.deepEqual(e3.filter((m) => !m.includes('two different controllers')), []);
  await ctx.close();
  await other.close();
  await third.close();
});

// Reads the canvas pixel at CSS point (x, y).
const pixel = (page, x, y) => page.evaluate(([x, y]) => {
  const c = document.getElementById('view');
  const d = window.devicePixelRatio || 1;
  return Array.from(c.getContext('2d').getImageData(Math.round(x * d), Math.round(y * d), 1, 1).data);
}, [x, y]);

test('overlay and split switch; the split views share the camera; the metrics table compares', async () => {
  for (const [w, h] of [[1280, 720], [820, 1180]]) {
    const ctx = await env.browser.newContext({ viewport: { width: w, height: h } });
    const { page, errors } = await open(ctx, env.server.url);
    await page.evaluate(() => { window.__avi.pause(); window.__avi.pg.load_preset('paper-multi'); window.__avi.loadJson(window.__avi.pg.to_json()); });
    await page.click('#compare-toggle');
    await page.evaluate(() => { window.__avi.stepN(1500); window.__avi.redraw(); });
    await page.waitForTimeout(700); // the metrics refresh
    assert.equal(await page.evaluate(() => window.__avi.pg.compare_layout()), 'overlay');
    await shot(page, `compare-overlay-${w}x${h}`);

    // The metrics table: a row per metric, both runs, the difference, the better one marked.
    const table = await page.evaluate(() => {
      const t = document.getElementById('metrics');
      return {
        head: [...t.querySelectorAll('thead th')].map((x) => x.textContent),
        rows: [...t.querySelectorAll('tbody tr')].map((r) => ({ key: r.dataset.metric, title: r.title, cells: [...r.cells].map((c) => ({ text: c.textContent, better: c.classList.contains('better') })) })),
        caption: document.getElementById('metrics-note').textContent,
        titles: [...t.querySelectorAll('thead th')].map((x) => x.title),
        reports: [window.__avi.pg.run_reports(0), window.__avi.pg.run_reports(1)],
      };
    });
    await page.locator('#metrics-note').scrollIntoViewIfNeeded();
    await page.locator('#metrics').locator('xpath=../..').screenshot({ path: path.join(ARTIFACTS, `compare-metrics-${w}x${h}.png`) });
    assert.deepEqual(table.head, ['metric', '1: conv.', '2: adaptive', '2 − 1']);
    assert.deepEqual(table.titles.slice(1, 3), ['run 1: conventional', 'run 2: adaptive']);
    assert.equal(table.rows.length, 10);
    assert.match(table.caption, /better run/);
    const sum = (rs, f) => rs.reduce((s, r) => s + f(r), 0);
    const rev = table.rows.find((r) => r.key === 'rev');
    const [r0, r1] = table.reports.map((rs) => sum(rs, (r) => r.omega_sign_reversals));
    assert.equal(rev.cells[1].text.replace(' ✓', ''), String(r0));
    assert.equal(rev.cells[2].text.replace(' ✓', ''), String(r1));
    assert.equal(rev.cells[3].text, `${r1 - r0 > 0 ? '+' : ''}${r1 - r0}`);
    assert.deepEqual([rev.cells[1].better, rev.cells[2].better], [r0 < r1, r1 < r0], 'fewer ω reversals is better');
    assert.match(rev.title, /fewer is better/);
    const reached = table.rows.find((r) => r.key === 'reached');
    const [g0, g1] = table.reports.map((rs) => rs.filter((r) => r.reached_goal).length);
    assert.deepEqual([reached.cells[1].better, reached.cells[2].better], [g0 > g1, g1 > g0], 'more at the goal is better');
    for (const r of table.rows) assert.ok(!(r.cells[1].better && r.cells[2].better), `${r.key}: at most one better`);
    assert.ok(table.rows.some((r) => r.cells[1].better || r.cells[2].better), 'some metric has a better run');

    // Split: a divider down the middle, both halves drawn, each run labelled.
    await page.click('#compare-split');
    await page.evaluate(() => window.__avi.redraw());
    assert.equal(await page.evaluate(() => window.__avi.pg.compare_layout()), 'split');
    // Back to the canvas (the tablet's one column scrolled down to the metrics).
    await page.locator('#view').scrollIntoViewIfNeeded();
    const box = await page.locator('#view').boundingBox();
    assert.deepEqual((await pixel(page, box.width / 2, box.height / 2)).slice(0, 3), [0x5b, 0x67, 0x77], 'the divider');
    await shot(page, `compare-split-${w}x${h}`);
    // At the start (both runs at their starts), a click on robot 1 in either half selects it: the views share the camera.
    await page.evaluate(() => { window.__avi.reset(); window.__avi.redraw(); });
    const [sx, sy] = await page.evaluate(() => { const p = window.__avi.pg.run_poses(0); return window.__avi.toScreen(p[3], p[4]); });
    for (const half of [0, 1]) {
      await page.evaluate(() => window.__avi.S.pg.select(null));
      // The full-canvas camera puts the point at sx; the left view at sx - w/4, the right at sx + w/4.
      const x = sx - box.width / 4 + half * (box.width / 2);
      await page.mouse.click(box.x + x, box.y + sy);
      assert.deepEqual(await page.evaluate(() => ((s) => s && [s.kind, s.index])(window.__avi.pg.selection())), ['robot', 1], `picked in the ${half ? 'right' : 'left'} view`);
    }
    // Back to overlay; compare off restores the single table.
    await page.click('#compare-overlay');
    assert.equal(await page.evaluate(() => window.__avi.pg.compare_layout()), 'overlay');
    await page.click('#compare-toggle');
    await page.waitForTimeout(600);
    assert.equal(await page.evaluate(() => window.__avi.pg.run_count()), 1);
    assert.equal(await page.evaluate(() => document.querySelector('#metrics thead th').textContent), '#');
    assert.ok(await page.locator('#metrics-note').isHidden(), 'the comparison note goes with compare mode');
    assert.deepEqual(errors, []);
    await ctx.close();
  }
});

test('compare controls by touch on a tablet (820x1180)', async () => {
  const ctx = await env.browser.newContext({ viewport: { width: 820, height: 1180 }, hasTouch: true, isMobile: true });
  const { page, errors } = await open(ctx, env.server.url);
  await pause(page);
  for (const id of ['#compare-toggle', '#compare-overlay', '#compare-split', '#compare-a', '#compare-b']) {
    await page.locator(id).scrollIntoViewIfNeeded();
    const b = await page.locator(id).boundingBox();
    assert.ok(b.height >= 40 && b.width >= 40, `${id}: ${b.width.toFixed(0)} x ${b.height.toFixed(0)} px, at least 40 on touch`);
  }
  const tap = async (id) => {
    await page.locator(id).scrollIntoViewIfNeeded();
    const b = await page.locator(id).boundingBox();
    await page.touchscreen.tap(b.x + b.width / 2, b.y + b.height / 2);
  };
  await tap('#compare-toggle');
  assert.deepEqual(await page.evaluate(() => window.__avi.pg.compare_pair()), ['conventional', 'adaptive']);
  await tap('#compare-split');
  assert.equal(await page.evaluate(() => window.__avi.pg.compare_layout()), 'split');
  await tap('#compare-overlay');
  assert.equal(await page.evaluate(() => window.__avi.pg.compare_layout()), 'overlay');
  await tap('#compare-toggle');
  assert.equal(await page.evaluate(() => window.__avi.pg.compare_pair()), null);
  assert.deepEqual(errors, []);
  await ctx.close();
});
