// The page in real headless Chromium: loading, running a preset to its goal,
// editing the map, switching controller, the panic display.
import { test, before, after } from 'node:test';
import { crowd as crowdScene } from './scenes.mjs';
import assert from 'node:assert/strict';
import { useBrowser, open, shot, worldToPage, drag } from './harness.mjs';

const env = useBrowser(before, after);

test('the page loads with no console error and opens the paper\'s simulation 1, playing', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await page.waitForTimeout(1200);
  const s = await page.evaluate(() => ({
    source: window.__avi.source, name: window.__avi.S.info.name, t: window.__avi.pg.time(), playing: window.__avi.S.playing,
    params: document.querySelectorAll('#params input').length, presets: document.querySelectorAll('#preset option').length,
    names: window.__avi.avi.preset_names(),
  }));
  assert.equal(s.source, 'default');
  assert.equal(s.name, 'paper-sim1');
  assert.ok(s.playing && s.t > 0.3, `playing, t = ${s.t}`);
  assert.ok(s.params >= 30, `parameter fields: ${s.params}`);
  assert.ok(s.names.length >= 6 && s.names.includes('paper-sim1'), `presets: ${s.names}`);
  assert.equal(s.presets, s.names.length + 1, 'every preset and "(custom scene)"');
  await shot(page, 'load');
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a preset plays, the robot moves and reaches its goal', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await page.selectOption('#preset', 'paper-sim2');
  await page.evaluate(() => window.__avi.setSpeed(60)); // 60x real time, fixed dt steps
  const start = await page.evaluate(() => window.__avi.positions());
  await page.waitForFunction(() => window.__avi.pg.finished(), null, { timeout: 60000 });
  const r = await page.evaluate(() => ({ rep: window.__avi.pg.reports()[0], pos: window.__avi.positions(), t: window.__avi.pg.time() }));
  assert.ok(r.rep.reached_goal, `reached at t = ${r.t}`);
  assert.equal(r.rep.collisions, 0);
  assert.ok(Math.hypot(r.pos[0] - start[0], r.pos[1] - start[1]) > 3, 'the robot moved');
  await page.waitForTimeout(700);
  const cell = await page.locator('#metrics tbody tr').first().locator('td').nth(2).textContent();
  assert.equal(cell, '✓');
  await shot(page, 'preset-reached');
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('painting a wall cell on the path changes the planned path', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await page.evaluate(() => window.__avi.pause());
  const before = await page.evaluate(() => Array.from(window.__avi.pg.path(0)));
  const n = before.length / 2;
  const mid = [before[2 * Math.floor(n / 2)], before[2 * Math.floor(n / 2) + 1]];
  const [sx, sy] = await page.evaluate(([x, y]) => window.__avi.toScreen(x, y), mid);
  const box = await page.locator('#view').boundingBox();
  await page.click('[data-tool=wall]');
  await page.keyboard.press('[');
  await page.mouse.click(box.x + sx, box.y + sy);
  const after = await page.evaluate(() => Array.from(window.__avi.pg.path(0)));
  assert.notDeepEqual(after, before);
  const layer = await page.evaluate(([x, y]) => {
    const pg = window.__avi.pg;
    const gx = Math.floor((x - pg.origin_x()) / pg.resolution()), gy = Math.floor((y - pg.origin_y()) / pg.resolution());
    return pg.map_layers()[gy * pg.map_width() + gx];
  }, mid);
  assert.equal(layer & 1, 1, 'the clicked cell is a known wall');
  assert.equal(await page.evaluate(() => window.__avi.pg.time()), 0, 'the run restarted');
  await shot(page, 'painted');
  // Undo brings the old path back.
  await page.click('#undo');
  assert.deepEqual(await page.evaluate(() => Array.from(window.__avi.pg.path(0))), before);
  // A dragged stroke across the path is one undo step and replans.
  const undo0 = await page.evaluate(() => window.__avi.pg.undo_len());
  await page.mouse.move(box.x + sx, box.y + sy - 40);
  await page.mouse.down();
  await page.mouse.move(box.x + sx, box.y + sy + 40, { steps: 8 });
  await page.mouse.up();
  assert.equal(await page.evaluate(() => window.__avi.pg.undo_len()), undo0 + 1);
  assert.notDeepEqual(await page.evaluate(() => Array.from(window.__avi.pg.path(0))), before);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('switching the controller changes the run', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  const run = () => page.evaluate(() => { window.__avi.pause(); window.__avi.reset(); window.__avi.stepN(1500); return window.__avi.positions(); });
  const adaptive = await run();
  await page.selectOption('#controller', 'conventional');
  await page.click('#ctrl-all');
  const conventional = await run();
  assert.notDeepEqual(conventional, adaptive);
  const kinds = await page.evaluate(() => window.__avi.S.info.robots.map((r) => r.controller));
  assert.deepEqual(kinds, ['conventional']);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('editing tools: add a robot by dragging, place a dynamic obstacle with a route, drag a goal', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await page.evaluate(() => window.__avi.pause());
  const at = await worldToPage(page);
  await page.click('[data-tool=robot]');
  let [ax, ay] = await at(1.0, 4.5);
  let [bx, by] = await at(6.5, 5.0);
  await page.mouse.move(ax, ay);
  await page.mouse.down();
  await page.mouse.move((ax + bx) / 2, (ay + by) / 2);
  await page.mouse.move(bx, by);
  await page.mouse.up();
  assert.equal(await page.evaluate(() => window.__avi.pg.robot_count()), 2);
  await page.click('[data-tool=dynamic]');
  for (const [x, y] of [[4.0, 1.0], [4.0, 3.0], [4.0, 3.0]]) {
    const [px, py] = await at(x, y);
    await page.mouse.click(px, py);
  }
  const dyn = await page.evaluate(() => window.__avi.S.info.dynamic_obstacles.at(-1));
  assert.deepEqual(dyn.waypoints, [[4, 1], [4, 3]]);
  await page.fill('#sel-body input >> nth=1', '0.3');
  await page.press('#sel-body input >> nth=1', 'Enter');
  assert.equal(await page.evaluate(() => window.__avi.S.info.dynamic_obstacles.at(-1).speed), 0.3);
  // Drag robot 1's goal with the Select tool.
  await page.click('[data-tool=select]');
  const g = await page.evaluate(() => window.__avi.S.info.robots[1].goal);
  [ax, ay] = await at(g[0], g[1]);
  [bx, by] = await at(6.0, 2.0);
  await drag(page, [ax, ay], [bx, by], 4);
  const g2 = await page.evaluate(() => window.__avi.S.info.robots[1].goal);
  assert.ok(Math.hypot(g2[0] - 6.0, g2[1] - 2.0) < 0.1, `goal moved to ${g2}`);
  const undos = await page.evaluate(() => window.__avi.pg.undo_len());
  await page.keyboard.press('Control+z');
  assert.equal(await page.evaluate(() => window.__avi.pg.undo_len()), undos - 1, 'a drag is one undo step');
  await page.evaluate(() => window.__avi.stepN(200));
  await shot(page, 'edited');
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a parameter typed out of range shows an inline message and is not applied', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await page.fill('#param-stiffness', '-3');
  await page.press('#param-stiffness', 'Enter');
  const err = page.locator('#param-stiffness + .err');
  assert.match(await err.textContent(), /params\.stiffness/);
  assert.equal(await page.evaluate(() => window.__avi.pg.param('stiffness')), 3);
  await page.fill('#param-stiffness', '5');
  await page.press('#param-stiffness', 'Enter');
  assert.equal(await err.isHidden(), true);
  assert.equal(await page.evaluate(() => window.__avi.pg.param('stiffness')), 5);
  await page.click('#params-defaults');
  assert.equal(await page.evaluate(() => window.__avi.pg.param('stiffness')), 3);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a panic in the core is shown in the page', async () => {
  const ctx = await env.fresh();
  const { page } = await open(ctx, env.server.url);
  assert.equal(await page.evaluate(() => typeof window.__avi.avi.panic_for_test), 'function',
    'panic_for_test is missing: build the page with scripts/build-web.sh --test-hooks (scripts/test.sh does)');
  await page.evaluate(() => { try { window.__avi.avi.panic_for_test(); } catch (_) { /* the page shows it */ } });
  await page.locator('#panic').waitFor({ state: 'visible', timeout: 5000 });
  assert.match(await page.locator('#panic-text').textContent(), /test panic/);
  await shot(page, 'panic');
  await ctx.close();
});

test('touch and high-DPI: a tap paints, two fingers pinch-zoom, the canvas backs 2x pixels', async () => {
  const ctx = await env.browser.newContext({ viewport: { width: 1024, height: 768 }, deviceScaleFactor: 2, hasTouch: true });
  const { page, errors } = await open(ctx, env.server.url);
  await page.evaluate(() => window.__avi.pause());
  const dims = await page.evaluate(() => { const c = document.getElementById('view'); const r = c.getBoundingClientRect(); return [c.width, c.height, r.width, r.height]; });
  assert.ok(Math.abs(dims[0] - dims[2] * 2) <= 1 && Math.abs(dims[1] - dims[3] * 2) <= 1, `backing ${dims}`);
  await page.tap('[data-tool=wall]');
  const box = await page.locator('#view').boundingBox();
  const [sx, sy] = await page.evaluate(() => window.__avi.toScreen(2.0, 4.0));
  const blocked = () => page.evaluate(() => {
    const pg = window.__avi.pg;
    const gx = Math.floor((2.0 - pg.origin_x()) / pg.resolution()), gy = Math.floor((4.0 - pg.origin_y()) / pg.resolution());
    return pg.map_layers()[gy * pg.map_width() + gx] & 1;
  });
  assert.equal(await blocked(), 0);
  await page.touchscreen.tap(box.x + sx, box.y + sy);
  assert.equal(await blocked(), 1, 'the tap painted a wall');
  // Two touch pointers moving apart zoom in.
  const scale0 = await page.evaluate(() => window.__avi.toScreen(1, 0)[0] - window.__avi.toScreen(0, 0)[0]);
  await page.evaluate(([cx, cy]) => {
    const c = document.getElementById('view');
    const ev = (type, id, x, y) => c.dispatchEvent(new PointerEvent(type, { pointerId: id, pointerType: 'touch', clientX: x, clientY: y, bubbles: true, isPrimary: id === 11 }));
    ev('pointerdown', 11, cx - 20, cy);
    ev('pointerdown', 12, cx + 20, cy);
    for (let k = 1; k <= 5; k++) { ev('pointermove', 11, cx - 20 - 10 * k, cy); ev('pointermove', 12, cx + 20 + 10 * k, cy); }
    ev('pointerup', 11, cx - 70, cy);
    ev('pointerup', 12, cx + 70, cy);
  }, [box.x + box.width / 2, box.y + box.height / 2]);
  const scale1 = await page.evaluate(() => window.__avi.toScreen(1, 0)[0] - window.__avi.toScreen(0, 0)[0]);
  assert.ok(scale1 > scale0 * 2, `pinch zoomed from ${scale0} to ${scale1} px/m`);
  await shot(page, 'touch-hidpi');
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('dragging a goal close before a wall shows the stop-short warning', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await page.evaluate(() => window.__avi.pause());
  // The paper's law: no fade of the repulsion near the goal (goal_repulsion_radius 0).
  await page.fill('#param-goal_repulsion_radius', '0');
  await page.press('#param-goal_repulsion_radius', 'Enter');
  assert.equal(await page.evaluate(() => window.__avi.pg.param('goal_repulsion_radius')), 0);
  const at = await worldToPage(page);
  // Simulation 1's goal is at (7.0, 4.6), 0.95 m from the right wall: no warning.
  assert.equal(await page.locator('.msg', { hasText: 'may hold the robot' }).count(), 0);
  const [ax, ay] = await at(7.0, 4.6);
  const [bx, by] = await at(7.6, 4.6);
  await drag(page, [ax, ay], [bx, by], 4);
  await page.locator('.msg', { hasText: 'may hold the robot' }).waitFor({ timeout: 5000 });
  const warnings = await page.evaluate(() => window.__avi.pg.goal_warnings());
  assert.equal(warnings.length, 1);
  assert.equal(await page.locator('.msg', { hasText: 'may hold the robot' }).count(), 1, 'the latest outcome only');
  await shot(page, 'goal-warning');
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('the map raster is rebuilt on a paint, not on a goal drag', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await page.evaluate(() => window.__avi.pause());
  const at = await worldToPage(page);
  const builds = () => page.evaluate(() => { window.__avi.redraw(); return window.__avi.pg.raster_builds(); });
  const b0 = await builds();
  assert.ok(b0 >= 1, 'drawn once');
  const mapVersion = await page.evaluate(() => window.__avi.pg.map_version());
  const [ax, ay] = await at(7.0, 4.6);
  const [bx, by] = await at(6.5, 4.0);
  await drag(page, [ax, ay], [bx, by], 6);
  const g = await page.evaluate(() => window.__avi.S.info.robots[0].goal);
  assert.ok(Math.hypot(g[0] - 6.5, g[1] - 4.0) < 0.1, `goal moved to ${g}`);
  assert.equal(await page.evaluate(() => window.__avi.pg.map_version()), mapVersion);
  assert.equal(await builds(), b0, 'a goal drag leaves the map raster alone');
  await page.click('[data-tool=wall]');
  const [px, py] = await at(2.0, 4.0);
  await page.mouse.click(px, py);
  assert.ok(await page.evaluate(() => window.__avi.pg.map_version()) > mapVersion);
  assert.equal(await builds(), b0 + 1, 'a paint rebuilds it once');
  assert.deepEqual(errors, []);
  await ctx.close();
});

function crowd(n) {
  return JSON.stringify(crowdScene(n));
}

test('a thousand robots draw in a few dozen fills and strokes', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await page.evaluate((t) => { window.__avi.pause(); window.__avi.loadJson(t); window.__avi.stepN(50); }, crowd(1000));
  await page.evaluate(() => window.__avi.S.pg.select({ kind: 'robot', index: 0 }));
  const calls = await page.evaluate(() => {
    const proto = CanvasRenderingContext2D.prototype;
    const counts = { fill: 0, stroke: 0, beginPath: 0, fillText: 0 };
    const orig = {};
    for (const k of Object.keys(counts)) {
      orig[k] = proto[k];
      proto[k] = function (...args) { counts[k]++; return orig[k].apply(this, args); };
    }
    window.__avi.redraw();
    for (const k of Object.keys(counts)) proto[k] = orig[k];
    return counts;
  });
  assert.equal(await page.evaluate(() => window.__avi.pg.robot_count()), 1000);
  assert.ok(calls.fill + calls.stroke < 120, `fills ${calls.fill}, strokes ${calls.stroke} for 1000 robots`);
  // Text does not grow with the crowd: the scale bar and the legend's line, and the names at the
  // tips of the selected robot's three force arrows (view/forces.rs, colour-alone).
  assert.ok(calls.fillText <= 2 + 3, `text draws: ${calls.fillText}`);
  await shot(page, 'crowd');
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('handles are hit in Rust: a typed hit for the goal, the heading handle, nothing off the map', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await page.evaluate(() => window.__avi.pause());
  const r = await page.evaluate(() => {
    const pg = window.__avi.pg;
    const hit = (x, y) => pg.hit_test(...pg.to_screen(x, y));
    const s = window.__avi.S.info.robots[0].start;
    return {
      goal: hit(7.0, 4.6),
      heading: hit(s[0] + 0.45 * Math.cos(s[2]), s[1] + 0.45 * Math.sin(s[2])),
      body: hit(s[0], s[1]),
      none: hit(4.0, 5.5),
      off: pg.hit_test(-1e6, 1e6),
      nan: pg.hit_test(NaN, 0),
    };
  });
  assert.deepEqual(r.goal, { kind: 'goal', robot: 0 });
  assert.deepEqual(r.heading, { kind: 'heading', robot: 0 });
  assert.deepEqual(r.body, { kind: 'start', robot: 0 });
  assert.equal(r.none, null);
  assert.equal(r.off, null);
  assert.equal(r.nan, null);
  // A bad handle or index is a readable error, not a panic.
  const bad = await page.evaluate(() => {
    const pg = window.__avi.pg;
    const msg = (f) => { try { f(); return null; } catch (e) { return e.message; } };
    return [
      msg(() => pg.drag_handle({ kind: 'goal', robot: 7 }, 100, 100)),
      msg(() => pg.drag_handle({ kind: 'spin' }, 100, 100)),
      msg(() => pg.select({ kind: 'robot', index: 3 })),
      msg(() => pg.set_tool('lasso')),
      msg(() => pg.paint('sky', 1, 1, 1, true)),
    ];
  });
  assert.match(bad[0], /robot 7: no such robot/);
  assert.match(bad[1], /handle/);
  assert.match(bad[2], /no robot 3/);
  assert.match(bad[3], /unknown tool "lasso"/);
  assert.match(bad[4], /unknown layer "sky"/);
  assert.deepEqual(errors, []);
  await ctx.close();
});
