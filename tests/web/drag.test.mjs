// Dragging the red box (a blob of unknown cells) with the Select tool, by
// mouse and by touch: the cells move onto the robot's path, the run restarts,
// the drag is one undo step, and a move cursor shows over a red cell.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { useBrowser, open, shot, worldToPage, drag, touchDrag } from './harness.mjs';

const env = useBrowser(before, after);

// The paper box [3.8, 3.0, 4.2, 3.45] at 5 cm: 8 x 9 cells at columns 76..83, rows 60..68.
const BOX = { cells: 72, min: [76, 60], max: [83, 68] };

/** Runs paper-sim1 a second, then drags the box from its centre onto a point of the path with `move`. */
async function dragBoxOntoPath(page, move) {
  await page.evaluate(() => { window.__avi.pause(); window.__avi.stepN(50); });
  const s = await page.evaluate(() => {
    const pg = window.__avi.pg;
    const p = Array.from(pg.path(0));
    // The point a quarter of the way along the path (between the start and the first wall, before the box).
    const seg = (k) => Math.hypot(p[2 * k + 2] - p[2 * k], p[2 * k + 3] - p[2 * k + 1]);
    const n = p.length / 2;
    let total = 0;
    for (let k = 0; k + 1 < n; k++) total += seg(k);
    let k = 0;
    for (let run = 0; k + 1 < n && run + seg(k) < total / 4; k++) run += seg(k);
    const target = [p[2 * k], p[2 * k + 1]];
    return { ext: pg.unknown_extent(), t: pg.time(), undo: pg.undo_len(), target, res: pg.resolution(), ox: pg.origin_x(), oy: pg.origin_y() };
  });
  assert.deepEqual(s.ext, BOX, 'the paper box before the drag');
  assert.ok(s.t > 0.9, `the run ran: t = ${s.t}`);
  const at = await worldToPage(page);
  await move(await at(4.0, 3.225), await at(...s.target));
  const cell = [Math.floor((s.target[0] - s.ox) / s.res), Math.floor((s.target[1] - s.oy) / s.res)];
  return { ...s, cell };
}

async function checkMovedThenUndo(page, s) {
  const r = await page.evaluate(() => ({ ext: window.__avi.pg.unknown_extent(), t: window.__avi.pg.time(), undo: window.__avi.pg.undo_len() }));
  assert.equal(r.ext.cells, BOX.cells, 'every cell moved (none landed on a wall)');
  assert.equal(r.ext.max[0] - r.ext.min[0], 7, 'still 8 columns wide');
  assert.equal(r.ext.max[1] - r.ext.min[1], 8, 'still 9 rows high');
  assert.ok(r.ext.min[0] <= s.cell[0] && s.cell[0] <= r.ext.max[0] && r.ext.min[1] <= s.cell[1] && s.cell[1] <= r.ext.max[1],
    `the box ${JSON.stringify(r.ext)} covers the path's cell ${s.cell}`);
  assert.notDeepEqual(r.ext, BOX, 'the box moved');
  assert.equal(r.t, 0, 'the run restarted');
  assert.equal(r.undo, s.undo + 1, 'the whole drag is one undo step');
  await page.click('#undo');
  assert.deepEqual(await page.evaluate(() => window.__avi.pg.unknown_extent()), BOX, 'undo puts the box back');
  await page.click('#redo');
  assert.deepEqual(await page.evaluate(() => window.__avi.pg.unknown_extent()), r.ext, 'redo moves it again');
}

test('mouse: the red box drags onto the path, the run restarts, undo puts it back; a move cursor over red cells', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  const at = await worldToPage(page);
  const cursor = () => page.evaluate(() => document.getElementById('view').style.cursor);
  await page.mouse.move(...(await at(4.0, 3.225)));
  assert.equal(await cursor(), 'move', 'over the red box');
  await page.mouse.move(...(await at(2.0, 2.0)));
  assert.equal(await cursor(), '', 'over a free cell');
  // The handles come first: a goal over the box is hit, not the box.
  const hitAtBox = () => page.evaluate(() => window.__avi.pg.hit_test(...window.__avi.toScreen(4.0, 3.225)));
  assert.deepEqual(await hitAtBox(), { kind: 'blob', gx: 80, gy: 64 });
  await page.evaluate(() => window.__avi.pg.set_robot_goal(0, 4.0, 3.225));
  assert.deepEqual(await hitAtBox(), { kind: 'goal', robot: 0 });
  await page.evaluate(() => window.__avi.pg.undo());
  assert.deepEqual(await hitAtBox(), { kind: 'blob', gx: 80, gy: 64 });
  const s = await dragBoxOntoPath(page, (a, b) => drag(page, a, b, 12));
  await shot(page, 'drag-box-mouse');
  await checkMovedThenUndo(page, s);
  // With a painting tool a press on the box paints; the Select tool's drag needs V.
  await page.keyboard.press('u');
  await page.evaluate(() => window.__avi.pg.undo()); // the box back where hitAtBox looks
  assert.equal(await hitAtBox(), null);
  // A bad blob handle is a clear error and changes nothing.
  const bad = await page.evaluate(() => {
    const pg = window.__avi.pg;
    const before = JSON.stringify(pg.unknown_extent());
    const tryDrag = (hit) => { try { pg.drag_handle(hit, 300, 300); return 'no error'; } catch (e) { return e.message; } };
    return { free: tryDrag({ kind: 'blob', gx: 20, gy: 20 }), off: tryDrag({ kind: 'blob', gx: -3, gy: 5 }), same: JSON.stringify(pg.unknown_extent()) === before };
  });
  assert.match(bad.free, /cell \(20, 20\) holds no unknown obstacle/);
  assert.match(bad.off, /off the map/);
  assert.ok(bad.same, 'nothing moved');
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('touch: a finger drags the red box onto the path, undo puts it back', async () => {
  const ctx = await env.browser.newContext({ viewport: { width: 1024, height: 768 }, hasTouch: true });
  const { page, errors } = await open(ctx, env.server.url);
  const s = await dragBoxOntoPath(page, (a, b) => touchDrag(page, a, b, 12));
  await shot(page, 'drag-box-touch');
  await checkMovedThenUndo(page, s);
  assert.deepEqual(errors, []);
  await ctx.close();
});
