// The page with the keyboard alone: a whole lesson step (choose a preset,
// select a robot, move its goal on the canvas, switch its controller, play,
// copy the link) with key presses only, the focus visible at every stop.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { useBrowser, open, shot } from './harness.mjs';

const env = useBrowser(before, after);

/** Presses Tab until the element with `id` has the focus (at most `limit` presses); returns the presses. */
async function tabTo(page, id, limit = 150) {
  for (let k = 1; k <= limit; k++) {
    await page.keyboard.press('Tab');
    if (await page.evaluate((want) => document.activeElement && document.activeElement.id === want, id)) return k;
  }
  throw new Error(`#${id} not reached in ${limit} Tab presses (focus on ${await page.evaluate(() => document.activeElement && (document.activeElement.id || document.activeElement.tagName))})`);
}

/** The focused element's outline, as the browser draws it for keyboard focus. */
const focusOutline = (page) => page.evaluate(() => {
  const s = getComputedStyle(document.activeElement);
  return { style: s.outlineStyle, width: parseFloat(s.outlineWidth) };
});

test('a whole lesson step with the keyboard only', async () => {
  const ctx = await env.fresh();
  await ctx.grantPermissions(['clipboard-read', 'clipboard-write']);
  const { page, errors } = await open(ctx, env.server.url);
  await page.evaluate(() => window.__avi.pause());
  await page.evaluate(() => document.activeElement && document.activeElement.blur());

  // Choose a preset: Tab to the menu, arrow down to the next preset.
  await tabTo(page, 'preset');
  const before = await page.evaluate(() => window.__avi.S.info.name);
  await page.keyboard.press('ArrowDown');
  await page.waitForFunction((b) => window.__avi.S.info.name !== b, before);
  const preset = await page.evaluate(() => document.getElementById('preset').value);
  assert.ok(preset, 'a preset is open');
  await page.evaluate(() => window.__avi.pause());

  // On to the canvas; Tab steps through robot 0's start, heading and goal.
  await tabTo(page, 'view');
  assert.ok((await focusOutline(page)).width >= 2, 'the canvas shows that it has the focus');
  const said = [];
  for (let k = 0; k < 3; k++) {
    await page.keyboard.press('Tab');
    said.push(await page.evaluate(() => document.getElementById('view-desc').textContent));
  }
  assert.match(said[0], /^robot 0's start at/);
  assert.match(said[1], /^robot 0's start heading/);
  assert.match(said[2], /^robot 0's goal at/);
  assert.equal(await page.evaluate(() => document.activeElement.id), 'view', 'the focus stays on the canvas');
  const sel = await page.evaluate(() => window.__avi.pg.selection());
  assert.equal(sel.kind, 'robot');
  assert.equal(sel.index, 0);
  assert.equal(await page.evaluate(() => window.__avi.pg.has_key_handle()), true);

  // Three cells up with the arrow key, five more with Shift: the goal moves, one undoable edit each.
  const res = await page.evaluate(() => window.__avi.pg.resolution());
  const goal0 = sel.goal;
  const undo0 = await page.evaluate(() => window.__avi.pg.undo_len());
  for (let k = 0; k < 3; k++) await page.keyboard.press('ArrowUp');
  await page.keyboard.press('Shift+ArrowLeft');
  const goal1 = (await page.evaluate(() => window.__avi.pg.selection())).goal;
  assert.ok(Math.abs(goal1[1] - goal0[1] - 3 * res) < 1e-9, `goal y ${goal0[1]} -> ${goal1[1]}`);
  assert.ok(Math.abs(goal1[0] - goal0[0] + 5 * res) < 1e-9, `goal x ${goal0[0]} -> ${goal1[0]}`);
  assert.equal(await page.evaluate(() => window.__avi.pg.undo_len()), undo0 + 4);
  assert.match(await page.evaluate(() => document.getElementById('view-desc').textContent), /^robot 0's goal at/);
  await shot(page, 'keyboard-goal');

  // Enter opens the selection's fields; the controller menu is among them.
  await page.keyboard.press('Enter');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'sel-controller', 'the focus is on the selection\'s first field');
  assert.equal(await page.evaluate(() => document.activeElement.getAttribute('aria-label')), 'Controller of robot 0');
  const ctrl0 = await page.evaluate(() => document.getElementById('sel-controller').value);
  await page.keyboard.press('ArrowDown');
  await page.waitForFunction((c) => window.__avi.S.info.robots[0].controller !== c, ctrl0);
  const ctrl1 = await page.evaluate(() => window.__avi.S.info.robots[0].controller);
  assert.notEqual(ctrl1, ctrl0);

  // Play: Tab to the Play button and press Space; the clock runs.
  await tabTo(page, 'play');
  await page.keyboard.press(' ');
  await page.waitForFunction(() => window.__avi.pg.time() > 0.5);
  assert.equal(await page.evaluate(() => window.__avi.S.playing), true);

  // Copy the link: L (away from a text field); the link opens the same scene.
  await tabTo(page, 'view');
  await page.keyboard.press('Escape'); // lets go of the handle, not of the scene
  assert.equal(await page.evaluate(() => window.__avi.pg.has_key_handle()), false);
  await page.keyboard.press('l');
  await page.waitForFunction(() => document.getElementById('link-out'));
  const link = await page.evaluate(() => document.getElementById('link-out').value);
  const copied = await page.evaluate(() => navigator.clipboard.readText());
  assert.equal(copied, link);
  const ctx2 = await env.fresh();
  const other = await open(ctx2, link);
  const opened = await other.page.evaluate(() => window.__avi.S.info.robots[0]);
  assert.deepEqual(opened.goal, goal1);
  assert.equal(opened.controller, ctrl1);
  await ctx2.close();
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('Tab leaves the canvas after the last handle, Shift+Tab before the first', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await page.evaluate(() => window.__avi.pause());
  const handles = await page.evaluate(() => {
    const pg = window.__avi.pg;
    return 3 * pg.robot_count() + window.__avi.S.info.dynamic_obstacles.reduce((n, d) => n + d.waypoints.length, 0);
  });
  await page.focus('#view');
  for (let k = 0; k < handles; k++) {
    await page.keyboard.press('Tab');
    assert.equal(await page.evaluate(() => document.activeElement.id), 'view', `handle ${k + 1} of ${handles}`);
  }
  await page.keyboard.press('Tab');
  assert.notEqual(await page.evaluate(() => document.activeElement.id), 'view', 'past the last handle the focus moves on');
  assert.equal(await page.evaluate(() => window.__avi.pg.has_key_handle()), false, 'and the canvas lets go');
  await page.focus('#view');
  await page.keyboard.press('Shift+Tab');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'view', 'Shift+Tab from none: the last handle');
  // An arrow with no room: a move off the map is refused with a message, the scene unchanged.
  const json = await page.evaluate(() => window.__avi.pg.to_json());
  for (let k = 0; k < 60; k++) await page.keyboard.press('Shift+ArrowRight');
  const after = await page.evaluate(() => window.__avi.pg.to_json());
  assert.notEqual(after, json, 'the handle moved until the edge');
  const msgs = await page.evaluate(() => Array.from(document.querySelectorAll('#messages .msg')).map((m) => m.dataset.text));
  assert.ok(msgs.some((m) => /off the map|outside|wall|blocked/.test(m)), `a refused move says why: ${JSON.stringify(msgs)}`);
  assert.deepEqual(errors, []);
  await ctx.close();
});
