// Teaching aids in real headless Chromium: the force arrows (selected robot,
// all behind the toggle), the first-use guide (once, remembered, reopened),
// the preset lines "what to look for", the presenter view at 1280x720, a
// recorded WebM clip, and every new control by touch at 820x1180.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { useBrowser, open, shot, worldToPage } from './harness.mjs';

const env = useBrowser(before, after);
const HD = { width: 1280, height: 720 };
const TABLET = { viewport: { width: 820, height: 1180 }, hasTouch: true, isMobile: true, deviceScaleFactor: 2 };

/** Pixels within `radius` CSS px (a disc) of world point (x, y) whose colour is within `tol` of `rgb`. */
function pixelsNear(page, [x, y], radius, rgb, tol = 14) {
  return page.evaluate(([wx, wy, rad, [r0, g0, b0], t]) => {
    const pg = window.__avi.pg;
    pg.render(true);
    const c = document.getElementById('view');
    const dpr = c.width / c.getBoundingClientRect().width;
    const [sx, sy] = pg.to_screen(wx, wy).map((v) => v * dpr);
    const r = Math.ceil(rad * dpr);
    const img = c.getContext('2d').getImageData(Math.round(sx - r), Math.round(sy - r), 2 * r, 2 * r).data;
    let n = 0;
    for (let j = 0; j < 2 * r; j++) {
      for (let i = 0; i < 2 * r; i++) {
        if (Math.hypot(i - r, j - r) > r) continue;
        const o = (j * 2 * r + i) * 4;
        if (Math.abs(img[o] - r0) <= t && Math.abs(img[o + 1] - g0) <= t && Math.abs(img[o + 2] - b0) <= t) n++;
      }
    }
    return n;
  }, [x, y, radius, rgb, tol]);
}
const VC_RGB = [0x5e, 0x35, 0xb1];
const RAY_RGB = [0xff, 0x17, 0x44];
const pose = (page, i) => page.evaluate((k) => window.__avi.positions().slice(3 * k, 3 * k + 2), i);

test('the forces of the selected robot are drawn from the core, and every robot\'s behind the toggle', async () => {
  const ctx = await env.browser.newContext({ viewport: HD });
  const { page, errors } = await open(ctx, env.server.url);
  await page.selectOption('#preset', 'paper-multi');
  await page.evaluate(() => { window.__avi.pause(); window.__avi.stepN(250); });
  assert.equal(await page.evaluate(() => window.__avi.pg.forces()), 'selected', 'on by default, for one robot');
  // Nothing selected: robot 0's, as the plots.
  assert.equal(await page.evaluate(() => window.__avi.pg.forces_drawn()), 1);
  const r0 = await page.evaluate(() => window.__avi.pg.force_readout(0));
  assert.ok(r0.acting && Math.hypot(...r0.v_c) > 0.05, `v_c of robot 0: ${r0.v_c}`);
  assert.ok(r0.attraction.every(Number.isFinite) && r0.repulsion.every(Number.isFinite));
  assert.ok(await pixelsNear(page, await pose(page, 0), 45, VC_RGB) > 20, 'robot 0\'s v_c arrow is drawn');
  assert.equal(await pixelsNear(page, await pose(page, 2), 45, VC_RGB), 0, 'robot 2 has none');
  // Select robot 2 with the mouse: its forces, not robot 0's.
  const at = await worldToPage(page);
  await page.mouse.click(...(await at(...(await pose(page, 2)))));
  assert.equal(await page.evaluate(() => window.__avi.pg.selection()?.index), 2);
  assert.ok(await pixelsNear(page, await pose(page, 2), 45, VC_RGB) > 20, 'the selected robot\'s v_c arrow');
  assert.equal(await pixelsNear(page, await pose(page, 0), 45, VC_RGB), 0);
  // The toggle: all four, then none.
  await page.click('#forces [data-forces=all]');
  assert.equal(await page.evaluate(() => { window.__avi.pg.render(true); return window.__avi.pg.forces_drawn(); }), 4);
  for (const i of [0, 1, 3]) assert.ok(await pixelsNear(page, await pose(page, i), 45, VC_RGB) > 20, `robot ${i} with "all"`);
  assert.equal(await page.locator('#forces [data-forces=all]').getAttribute('aria-checked'), 'true');
  await page.click('#forces [data-forces=off]');
  assert.equal(await page.evaluate(() => { window.__avi.pg.render(true); return window.__avi.pg.forces_drawn(); }), 0);
  assert.equal(await pixelsNear(page, await pose(page, 2), 45, VC_RGB), 0);
  await page.evaluate(() => window.__avi.S.pg.set_forces('bogus')).then(
    () => assert.fail('a bad view is refused'),
    (e) => assert.match(String(e), /unknown forces view "bogus" \(expected off, selected or all\)/),
  );
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('the rays inside the security zone light up and their shares add up to V (simulation 1)', async () => {
  const ctx = await env.browser.newContext({ viewport: HD });
  const { page, errors } = await open(ctx, env.server.url);
  await page.evaluate(() => window.__avi.pause());
  assert.equal(await pixelsNear(page, await pose(page, 0), 200, RAY_RGB, 20), 0, 'no ray lit at the start');
  // Step until a ray inside the 1 m zone pushes (the box on the path).
  const r = await page.evaluate(() => {
    for (let k = 0; k < 3000; k++) {
      window.__avi.pg.step(1);
      const f = window.__avi.pg.force_readout(0);
      if (f.shares.length >= 2) return f;
    }
    return null;
  });
  assert.ok(r, 'rays inside the zone within 60 s');
  assert.ok(r.shares.every((s) => s.range < 1.0), `shares only inside S: ${r.shares.map((s) => s.range)}`);
  // The paper's preset has no low-pass: V applied is the sum of the shares.
  const sum = r.shares.reduce((a, s) => [a[0] + s.force[0], a[1] + s.force[1]], [0, 0]);
  assert.ok(Math.hypot(sum[0] - r.repulsion[0], sum[1] - r.repulsion[1]) < 1e-9, `${sum} vs ${r.repulsion}`);
  assert.ok(await pixelsNear(page, await pose(page, 0), 200, RAY_RGB, 20) > 30, 'the pushing rays are lit');
  // At the box (t = 22 s): U pulls back to the path, V pushes off the box.
  await page.evaluate(() => { window.__avi.reset(); window.__avi.stepN(1100); });
  const box = await page.evaluate(() => window.__avi.pg.force_readout(0));
  assert.ok(box.shares.length > 0 && Math.hypot(...box.attraction) > 1, JSON.stringify(box));
  await shot(page, 'teach-forces-1280');
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('the first-use guide shows once, is remembered, and reopens with ? (button and key)', async () => {
  const ctx = await env.browser.newContext({ viewport: HD });
  const { page, errors } = await open(ctx, env.server.url, { firstVisit: true });
  const guide = page.locator('#guide');
  assert.ok(await guide.isVisible(), 'shown on the first visit');
  const text = await guide.textContent();
  for (const s of ['What this page shows', 'Drag the red box onto the path', 'Switch to conventional', 'Turn on compare']) assert.ok(text.includes(s), s);
  await shot(page, 'teach-guide-1280');
  // The guide is a modal: Space closes it rather than toggling the run.
  const playing = await page.evaluate(() => window.__avi.S.playing);
  await page.keyboard.press('Space');
  assert.ok(!(await guide.isVisible()));
  assert.equal(await page.evaluate(() => window.__avi.S.playing), playing);
  assert.equal(await page.evaluate((k) => localStorage.getItem(k), 'avi-playground.guide.v1'), 'seen');
  await page.reload();
  await page.waitForFunction(() => window.__avi && window.__avi.ready);
  assert.ok(!(await guide.isVisible()), 'remembered after a reload');
  await page.keyboard.press('?');
  assert.ok(await guide.isVisible(), '? reopens it');
  await page.keyboard.press('Escape');
  assert.ok(!(await guide.isVisible()));
  await page.click('#guide-open');
  assert.ok(await guide.isVisible(), 'the ? button reopens it');
  await page.click('#guide-x');
  assert.ok(!(await guide.isVisible()));
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('every preset has its line "what to look for" next to the menu; an own scene has none', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  const names = await page.evaluate(() => window.__avi.avi.preset_names());
  for (const name of names) {
    await page.selectOption('#preset', name);
    const want = await page.evaluate((n) => window.__avi.avi.preset_look_for(n), name);
    assert.ok(want && want.length > 40, `${name}: ${want}`);
    assert.equal(await page.locator('#look-for').textContent(), `What to look for: ${want}`);
    assert.ok(await page.locator('#look-for').isVisible());
  }
  await page.evaluate(() => window.__avi.loadJson(JSON.stringify({
    version: 1, name: 'mine', map: { resolution: 0.05, origin: [0, 0], rows: Array(20).fill('.'.repeat(20)) },
    robots: [{ start: [0.2, 0.2, 0], goal: [0.8, 0.8] }],
  })));
  assert.ok(!(await page.locator('#look-for').isVisible()), 'no line for a scene that is not a preset');
  assert.equal(await page.evaluate(() => window.__avi.avi.preset_look_for('mine')), undefined);
  assert.deepEqual(errors, []);
  await ctx.close();
});

/** The visible controls matching `selector` smaller than 40 x 40 CSS px. */
function smallTargets(page, selector) {
  return page.evaluate((sel) => [...document.querySelectorAll(sel)]
    .map((b) => [b.id || b.dataset.forces, b.getBoundingClientRect()])
    .filter(([, r]) => r.width > 0 && (r.height < 40 || r.width < 40))
    .map(([n, r]) => `${n} ${r.width}x${r.height}`), selector);
}

/** What the presenter view shows: layout boxes, fonts and texts. */
function presenterState(page) {
  return page.evaluate(() => {
    const box = (sel) => { const e = document.querySelector(sel); const r = e.getBoundingClientRect(); return { w: r.width, h: r.height, x: r.x, y: r.y, shown: !!(r.width && r.height) }; };
    const px = (sel) => parseFloat(getComputedStyle(document.querySelector(sel)).fontSize);
    return {
      presenting: document.body.classList.contains('presenting'),
      zoom: window.__avi.pg.presentation_zoom(), scale: window.__avi.pg.view_scale(),
      canvas: box('#view'), left: box('.panel.left'), topbar: box('.topbar'), footer: box('.footer'),
      plots: [...document.querySelectorAll('#plots-section .plot canvas')].map((c) => c.getBoundingClientRect().height),
      params: box('#params-box'), metrics: box('#metrics'),
      names: document.getElementById('pres-names').textContent, time: document.getElementById('pres-time').textContent,
      look: document.getElementById('pres-look').textContent,
      namesPx: px('#pres-names'), timePx: px('#pres-time'),
    };
  });
}

test('the presenter view at 1280x720: side panels hidden, canvas and plots large, controllers and time in large type', async () => {
  const ctx = await env.browser.newContext({ viewport: HD });
  const { page, errors } = await open(ctx, env.server.url);
  await page.evaluate(() => { window.__avi.pause(); window.__avi.reset(); window.__avi.stepN(1100); });
  const normal = await presenterState(page);
  assert.ok(!normal.presenting && normal.left.shown && normal.zoom === 1);
  await page.keyboard.press('p');
  const s = await presenterState(page);
  assert.ok(s.presenting);
  assert.ok(!s.left.shown && !s.topbar.shown && !s.footer.shown && !s.params.shown && !s.metrics.shown, 'panels hidden');
  assert.ok(s.canvas.w >= 860 && s.canvas.h >= 600, `canvas ${s.canvas.w} x ${s.canvas.h} (normal ${normal.canvas.w} x ${normal.canvas.h})`);
  assert.ok(s.scale >= 1.15 * normal.scale, `the map drawn at ${s.scale} px/m, ${normal.scale} in the normal view`);
  assert.ok(s.plots.length === 3 && s.plots.every((h) => h >= 150), `plots ${s.plots}`);
  assert.equal(s.names, 'adaptive');
  assert.match(s.time, /^t = 22\.0 s$/);
  assert.ok(s.namesPx >= 28 && s.timePx >= 28, `type ${s.namesPx}px, ${s.timePx}px`);
  assert.match(s.look, /^What to look for: The robot sees the red box/);
  assert.ok(Math.abs(s.zoom - 1.6) < 1e-9, `lines and text drawn ${s.zoom}x`);
  // The time follows the run.
  await page.evaluate(() => window.__avi.stepN(50));
  assert.equal((await presenterState(page)).time, 't = 23.0 s');
  // The lead's compare mode hands over its pair.
  await page.evaluate(() => window.__avi.teach.setNames(() => ['conventional', 'adaptive']));
  assert.equal((await presenterState(page)).names, 'conventionalvsadaptive');
  assert.equal(await page.locator('#pres-names .pres-sep').textContent(), 'vs');
  await page.evaluate(() => window.__avi.teach.setNames(null));
  await shot(page, 'teach-presenter-1280');
  await page.keyboard.press('Escape');
  const back = await presenterState(page);
  assert.ok(!back.presenting && back.left.shown && back.zoom === 1, 'Esc leaves it');
  await page.keyboard.press('P');
  assert.ok((await presenterState(page)).presenting);
  await page.click('#pres-exit');
  assert.ok(!(await presenterState(page)).presenting, 'Exit leaves it');
  await shot(page, 'teach-normal-1280');
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('?present opens straight into the presenter view, with the scene of the link and no guide', async () => {
  const ctx = await env.browser.newContext({ viewport: HD });
  const first = await open(ctx, env.server.url);
  await first.page.selectOption('#preset', 'corridor');
  const link = await first.page.evaluate(() => window.__avi.pg.link());
  const { page, errors } = await open(ctx, `${env.server.url}?present#${link}`, { firstVisit: true });
  const s = await presenterState(page);
  assert.ok(s.presenting && !s.left.shown);
  assert.equal(await page.evaluate(() => window.__avi.S.info.name), 'corridor');
  assert.match(s.look, /corridor/);
  assert.ok(!(await page.locator('#guide').isVisible()), 'no guide over a presentation');
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('Record saves what the canvas shows as a non-empty WebM clip, with a visible recording state', async () => {
  const ctx = await env.browser.newContext({ viewport: HD });
  const { page, errors } = await open(ctx, env.server.url);
  await page.click('#record');
  assert.ok(await page.evaluate(() => window.__avi.teach.recording()));
  assert.match(await page.locator('#record').getAttribute('class'), /recording/);
  await page.waitForTimeout(1600);
  assert.match(await page.locator('#record .rec-label').textContent(), /^Stop 0:0[1-2]$/);
  const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#record')]);
  assert.equal(dl.suggestedFilename(), 'paper-sim1.webm');
  const bytes = fs.readFileSync(await dl.path());
  assert.ok(bytes.length > 1000, `${bytes.length} bytes`);
  assert.deepEqual([...bytes.subarray(0, 4)], [0x1a, 0x45, 0xdf, 0xa3], 'EBML magic: a WebM file');
  assert.ok(bytes.includes(Buffer.from('webm')), 'doc type webm');
  assert.ok(!(await page.evaluate(() => window.__avi.teach.recording())));
  assert.match(await page.locator('#record .rec-label').textContent(), /^Record$/);
  await page.locator('.msg', { hasText: 'Saved paper-sim1.webm' }).waitFor();
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('without MediaRecorder, Record says why instead of failing', async () => {
  const ctx = await env.browser.newContext({ viewport: HD });
  await ctx.addInitScript(() => { delete window.MediaRecorder; });
  const { page, errors } = await open(ctx, env.server.url);
  await page.click('#record');
  await page.locator('.msg.error', { hasText: 'Recording is not available: this browser has no MediaRecorder' }).waitFor();
  assert.ok(!(await page.evaluate(() => window.__avi.teach.recording())));
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('by touch at 820x1180: forces, guide, presenter view and recording, every target finger-sized', async () => {
  const ctx = await env.browser.newContext(TABLET);
  const { page, errors } = await open(ctx, env.server.url, { firstVisit: true });
  assert.ok(await page.locator('#guide').isVisible());
  await shot(page, 'teach-guide-820');
  await page.tap('#guide-close');
  assert.ok(!(await page.locator('#guide').isVisible()));
  const small = await smallTargets(page, '.teach button');
  assert.deepEqual(small, [], 'every new control at least 40 px');
  await page.tap('#forces [data-forces=all]');
  assert.equal(await page.evaluate(() => window.__avi.pg.forces()), 'all');
  await page.tap('#forces [data-forces=selected]');
  await page.evaluate(() => { window.__avi.pause(); window.__avi.reset(); window.__avi.stepN(1100); });
  await shot(page, 'teach-normal-820');
  await page.tap('#guide-open');
  assert.ok(await page.locator('#guide').isVisible());
  assert.deepEqual(await smallTargets(page, '#guide button'), []);
  await page.tap('#guide-x');
  await page.tap('#present');
  const s = await presenterState(page);
  assert.ok(s.presenting && !s.left.shown && s.canvas.w >= 800 && s.plots.every((h) => h >= 150), JSON.stringify(s));
  assert.deepEqual(await smallTargets(page, '#presenter-bar button'), []);
  await shot(page, 'teach-presenter-820');
  await page.tap('#pres-play');
  assert.ok(await page.evaluate(() => window.__avi.S.playing));
  await page.tap('#pres-record');
  await page.waitForTimeout(800);
  const [dl] = await Promise.all([page.waitForEvent('download'), page.tap('#pres-record')]);
  const bytes = fs.readFileSync(await dl.path());
  assert.deepEqual([...bytes.subarray(0, 4)], [0x1a, 0x45, 0xdf, 0xa3]);
  await page.tap('#pres-exit');
  assert.ok(!(await presenterState(page)).presenting);
  assert.deepEqual(errors, []);
  await ctx.close();
});
