// The remedies beyond the paper in the page: their section of the parameter
// panel (notes, off values, the one switch for all, by mouse, keyboard and
// touch, undoable), and the ring the canvas draws round a stalled robot.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { useBrowser, open, shot, worldToPage, ARTIFACTS } from './harness.mjs';

const env = useBrowser(before, after);

// The corridor preset's two robots arrive in 26.7 s of sim time with the remedies on and never with them off.
const CORRIDOR_WITHIN_S = 35;

/** How many robots are at their goal after `seconds` of sim time from a reset. */
function arrivedWithin(page, seconds) {
  return page.evaluate((s) => {
    const a = window.__avi;
    a.pause();
    a.reset();
    a.stepN(Math.round(s / a.pg.dt()));
    return a.pg.reports().filter((r) => r.reached_goal).length;
  }, seconds);
}

/** The switch as the page shows it: aria-pressed, the state word, the handle's beyond_paper(). */
function switchState(page) {
  return page.evaluate(() => {
    const sw = document.getElementById('beyond-switch');
    const on = window.__avi.pg.beyond_paper();
    return {
      pressed: sw.getAttribute('aria-pressed'),
      word: sw.querySelector('.state').textContent,
      text: sw.textContent,
      handle: on === undefined ? 'mixed' : on,
      playing: window.__avi.S.playing,
    };
  });
}

test('Beyond the paper: its own section, every remedy with its note and off value visible', async () => {
  // Tall enough for the whole section in one screenshot.
  const ctx = await env.browser.newContext({ viewport: { width: 1400, height: 1500 } });
  const { page, errors } = await open(ctx, env.server.url);
  await page.selectOption('#preset', 'corridor');
  await page.evaluate(() => window.__avi.pause());
  const section = page.locator('#beyond-paper');
  await section.scrollIntoViewIfNeeded();
  assert.equal(await section.locator('.beyond-title').textContent(), 'Beyond the paper');
  assert.ok(await section.locator('.beyond-title').isVisible());
  const table = await page.evaluate(() => window.__avi.avi.param_table());
  const remedies = table.filter((p) => p.group === 'beyond_paper');
  assert.equal(remedies.length, 26);
  assert.ok(table.filter((p) => p.group !== 'beyond_paper').every((p) => p.off === null), 'the paper\'s own parameters have no off value');
  for (const p of remedies) {
    assert.ok(p.note.length > 10 && typeof p.off === 'number', `${p.name}: note and off value in the table`);
    const field = section.locator(`#param-${p.name}`);
    const note = section.locator(`#note-${p.name}`);
    await note.scrollIntoViewIfNeeded();
    assert.ok(await field.isVisible() && await note.isVisible(), `${p.name}: field and note visible`);
    const text = await note.textContent();
    assert.ok(text.includes(p.note), `${p.name}: the note is shown: ${text}`);
    assert.ok(text.includes(`off: ${p.off}`), `${p.name}: the off value is shown: ${text}`);
    const [f, n] = [await field.boundingBox(), await note.boundingBox()];
    assert.ok(n.y >= f.y + f.height - 1 && n.height > 8, `${p.name}: the note is a line of text under the field`);
    const size = await note.evaluate((el) => parseFloat(getComputedStyle(el).fontSize));
    assert.ok(size >= 10 && size <= 12.5, `${p.name}: small text (${size}px)`);
    assert.equal(await field.getAttribute('aria-describedby'), `note-${p.name}`);
  }
  assert.match(await section.locator(`#note-turn_commit_angle`).textContent(), /off: 4 \(≥ π\)/);
  // None of the page's other groups lost a field.
  assert.ok(await page.locator('#params input').count() >= 30);
  fs.mkdirSync(ARTIFACTS, { recursive: true });
  await section.screenshot({ path: path.join(ARTIFACTS, 'beyond-section.png') });
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('the Beyond the paper switch changes the corridor run, is one undoable edit, and works by keyboard', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await page.selectOption('#preset', 'corridor');
  await page.evaluate(() => window.__avi.pause());
  const sw = page.locator('#beyond-switch');
  let s = await switchState(page);
  assert.deepEqual([s.pressed, s.word, s.handle], ['true', 'on', true]);
  assert.match(s.text, /Beyond the paper: on/);
  assert.equal(await arrivedWithin(page, CORRIDOR_WITHIN_S), 2, 'with the remedies both robots arrive');

  const undo0 = await page.evaluate(() => window.__avi.pg.undo_len());
  await sw.click();
  s = await switchState(page);
  assert.deepEqual([s.pressed, s.word, s.handle], ['false', 'off', false]);
  assert.equal(await page.evaluate(() => window.__avi.pg.undo_len()), undo0 + 1, 'one edit');
  assert.equal(await page.evaluate(() => window.__avi.pg.param('stall_time')), 0);
  assert.equal(await page.locator('#param-stall_time').inputValue(), '0', 'the fields follow');
  assert.equal(await page.locator('#preset').inputValue(), '', 'an edited preset is a custom scene');
  await page.locator('.msg', { hasText: 'the paper\'s controller exactly' }).waitFor({ timeout: 2000 });
  assert.equal(await arrivedWithin(page, CORRIDOR_WITHIN_S), 0, 'with the paper\'s law they stall nose to nose');
  await shot(page, 'beyond-off-corridor');

  // Undo (button) restores the remedies and the run; redo (keys) takes them off again.
  await page.click('#undo');
  s = await switchState(page);
  assert.deepEqual([s.pressed, s.handle], ['true', true]);
  assert.equal(await arrivedWithin(page, CORRIDOR_WITHIN_S), 2, 'undo restores the run');
  await page.locator('#view').click({ position: { x: 5, y: 5 } }); // focus off the fields: the page's keys
  await page.keyboard.press('Control+Shift+Z');
  assert.equal((await switchState(page)).pressed, 'false', 'redo');
  await page.keyboard.press('Control+z');
  assert.equal((await switchState(page)).pressed, 'true', 'undo by keys');

  // Keyboard: Tab reaches it, Space and Enter press it, and Space does not start the run.
  await page.locator('#param-stiffness').focus();
  // Backwards through the page (wrapping round): up to 120 stops, the compare and timeline controls among them.
  for (let k = 0; k < 120 && !(await sw.evaluate((el) => el === document.activeElement)); k++) await page.keyboard.press('Shift+Tab');
  assert.ok(await sw.evaluate((el) => el === document.activeElement), 'reachable with Tab');
  await page.keyboard.press('Space');
  s = await switchState(page);
  assert.deepEqual([s.pressed, s.playing], ['false', false], 'Space pressed the switch, not play');
  await page.keyboard.press('Enter');
  assert.equal((await switchState(page)).pressed, 'true', 'Enter pressed it back');

  // A remedy changed by hand: mixed; the switch then puts every one back on.
  await page.fill('#param-stall_time', '2');
  await page.press('#param-stall_time', 'Enter');
  s = await switchState(page);
  assert.deepEqual([s.pressed, s.word, s.handle], ['mixed', 'mixed', 'mixed']);
  // Nine of the 26 are off at the corridor's defaults (version 2): tracking_rays (off up to
  // version 6), passage_width and spin_counts_guard (version 3 turns them on),
  // passage_follow and passage_aside (version 4), mates_all_round, keep_right_spares_walls
  // and parked_yield (version 8 turns them on), passage_hold (off in every version).
  assert.match(await page.locator('#beyond-state').textContent(), /Mixed: 9 of 26 off \(marked below\), 1 away from its default/);
  // The notes give the defaults of the scene's version (the corridor's 2), not this build's.
  assert.match(await page.locator('#note-goal_fade_still_robots .values').textContent(), /^Default 0\.02 · off: 0$/);
  await page.fill('#param-keep_right_gain', '0');
  await page.press('#param-keep_right_gain', 'Enter');
  assert.match(await page.locator('#beyond-state').textContent(), /Mixed: 10 of 26 off \(marked below\), 1 away/);
  assert.ok(await page.locator('label[for=param-keep_right_gain]').evaluate((el) => el.classList.contains('is-off')));
  await sw.click();
  s = await switchState(page);
  assert.deepEqual([s.pressed, s.handle], ['true', true]);
  assert.equal(await page.evaluate(() => window.__avi.pg.param('stall_time')), 6);
  // Loading a preset shows its own state: the paper's presets keep a few of the remedies.
  await page.selectOption('#preset', 'paper-sim1');
  s = await switchState(page);
  assert.equal(s.pressed, s.handle === 'mixed' ? 'mixed' : String(s.handle));
  assert.notEqual(s.handle, true);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('the Beyond the paper switch works by touch', async () => {
  const ctx = await env.browser.newContext({ viewport: { width: 1024, height: 768 }, deviceScaleFactor: 2, hasTouch: true });
  const { page, errors } = await open(ctx, env.server.url);
  await page.selectOption('#preset', 'corridor');
  await page.evaluate(() => window.__avi.pause());
  const sw = page.locator('#beyond-switch');
  await sw.scrollIntoViewIfNeeded();
  const box = await sw.boundingBox();
  assert.ok(box.height >= 32, `a finger-sized target (${box.height}px high)`);
  await sw.tap();
  assert.equal((await switchState(page)).pressed, 'false');
  await sw.tap();
  assert.equal((await switchState(page)).pressed, 'true');
  await shot(page, 'beyond-touch');
  assert.deepEqual(errors, []);
  await ctx.close();
});

/**
 * tests/arrive.rs `blocked_way`: an 8 m x 4 m room round a known island
 * (x 2-6 m, y 1.2-2.8 m); an unknown box closes the lower, shorter way, so
 * the robot stalls in front of it and replans round the island's top.
 */
function blockedWay(stallTime) {
  const w = 160, h = 80;
  const rows = [];
  for (let r = 0; r < h; r++) {
    let row = r === 0 || r === h - 1 ? '#'.repeat(w) : `#${'.'.repeat(w - 2)}#`;
    if (r >= 24 && r < 56) row = row.slice(0, 40) + '#'.repeat(80) + row.slice(120);
    rows.push(row);
  }
  return JSON.stringify({
    version: 1, name: 'blocked-way', description: 'An unknown box closes the short way round the island',
    map: { resolution: 0.05, origin: [0, 0], rows },
    robots: [{ start: [1.0, 0.65, 0.0], goal: [7.0, 0.65], controller: 'adaptive' }],
    unknown_obstacles: [{ box: [3.9, 0.05, 4.1, 1.2] }],
    params: { stall_time: stallTime },
    sim: { dt: 0.02, duration_s: 150, seed: 1 },
  });
}

/** Pixels of the stall ring's amber (#ffb000) in the annulus 1.1-2.0 footprints round world point (x, y). */
function amberAround(page, x, y) {
  return page.evaluate(([wx, wy]) => {
    const pg = window.__avi.pg;
    pg.render(true);
    const c = document.getElementById('view');
    const dpr = c.width / c.getBoundingClientRect().width;
    const [sx, sy] = pg.to_screen(wx, wy).map((v) => v * dpr);
    const fp = pg.param('footprint_radius') * pg.view_scale() * dpr;
    const r = Math.ceil(2.0 * fp) + 2;
    const img = c.getContext('2d').getImageData(Math.round(sx - r), Math.round(sy - r), 2 * r, 2 * r).data;
    let n = 0;
    for (let j = 0; j < 2 * r; j++) {
      for (let i = 0; i < 2 * r; i++) {
        const d = Math.hypot(i - r, j - r);
        if (d < 1.1 * fp || d > 2.0 * fp) continue;
        const o = (j * 2 * r + i) * 4;
        const [R, G, B] = [img[o], img[o + 1], img[o + 2]];
        if (R > 235 && G > 150 && G < 200 && B < 40) n++;
      }
    }
    return n;
  }, [x, y]);
}

test('a stalled robot is ringed in pulsing amber on the canvas; the selection shows its stalls and replans', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await page.evaluate((t) => { window.__avi.pause(); window.__avi.loadJson(t); }, blockedWay(6));
  assert.ok(await page.locator('#legend', { hasText: 'stalled: replanning' }).isVisible(), 'in the legend');
  // Select the robot with the mouse.
  const at = await worldToPage(page);
  await page.mouse.click(...(await at(1.0, 0.65)));
  assert.match(await page.locator('#sel-stalls').textContent(), /^0 stalls, 0 replans$/);

  // Before the stall: no ring.
  await page.evaluate(() => window.__avi.stepN(1500));
  let pos = await page.evaluate(() => window.__avi.positions());
  assert.deepEqual(await page.evaluate(() => Array.from(window.__avi.pg.stalled_robots())), []);
  assert.equal(await page.evaluate(() => { window.__avi.redraw(); return window.__avi.pg.stall_rings_drawn(); }), 0);
  assert.equal(await amberAround(page, pos[0], pos[1]), 0, 'no amber round a robot that is moving');

  // Step to the stall (in front of the unknown box): the ring shows while
  // the robot waits, from half the stall time; then to its replan.
  const waiting = await page.evaluate(() => {
    const a = window.__avi;
    while (a.pg.stalled_robots().length === 0 && !a.pg.finished()) a.pg.step(1);
    return a.pg.selection().stalls;
  });
  assert.equal(waiting, 0, 'ringed while it waits, before the replan');
  const t = await page.evaluate(() => {
    const a = window.__avi;
    while (a.pg.selection().stalls === 0 && !a.pg.finished()) a.pg.step(1);
    return a.stepN(8);
  });
  assert.ok(t > 30 && t < 40, `stalled at t = ${t}`);
  assert.deepEqual(await page.evaluate(() => Array.from(window.__avi.pg.stalled_robots())), [0]);
  assert.equal(await page.evaluate(() => { window.__avi.redraw(); return window.__avi.pg.stall_rings_drawn(); }), 1, 'one ring');
  pos = await page.evaluate(() => window.__avi.positions());
  assert.ok(pos[0] > 3.2 && pos[0] < 3.9, `in front of the box: x = ${pos[0]}`);
  const amber = await amberAround(page, pos[0], pos[1]);
  assert.ok(amber > 30, `the ring is drawn in amber round the robot (${amber} px)`);
  // stepN refreshed the metrics, and with them the selection's counts.
  assert.match(await page.locator('#sel-stalls').textContent(), /^1 stall, 1 replan · stalled now: replanning$/);
  await shot(page, 'stall-ring');
  // Zoomed in on the robot for a close look.
  await page.evaluate(([x, y]) => {
    const pg = window.__avi.pg;
    const [sx, sy] = pg.to_screen(x, y);
    pg.zoom_at(sx, sy, 3);
    pg.render(true);
  }, [pos[0], pos[1]]);
  const [px, py] = await at(pos[0], pos[1]);
  await page.screenshot({ path: path.join(ARTIFACTS, 'stall-ring-zoom.png'), clip: { x: px - 160, y: py - 110, width: 320, height: 220 } });
  // The same frame time draws the same pixels (the pulse comes from the sim time).
  const same = await page.evaluate(() => {
    const c = document.getElementById('view');
    const grab = () => { window.__avi.pg.render(true); return c.toDataURL(); };
    return grab() === grab();
  });
  assert.ok(same, 'deterministic frames');

  // Once it moves on, the ring goes; the counts stay.
  await page.evaluate(() => window.__avi.fit());
  const end = await page.evaluate(() => {
    const a = window.__avi;
    while (!a.pg.finished()) a.stepN(500);
    a.redraw();
    return { rings: a.pg.stall_rings_drawn(), reached: a.pg.reports()[0].reached_goal, stalled: Array.from(a.pg.stalled_robots()) };
  });
  assert.deepEqual(end, { rings: 0, reached: true, stalled: [] });
  assert.match(await page.locator('#sel-stalls').textContent(), /^1 stall, 1 replan$/);
  await shot(page, 'stall-replanned');

  // With stall_time 0 (the paper's controller) it waits at the box for ever: no stall, no ring.
  await page.evaluate((t) => { window.__avi.loadJson(t); window.__avi.stepN(2500); window.__avi.redraw(); }, blockedWay(0));
  assert.equal(await page.evaluate(() => window.__avi.pg.stall_rings_drawn()), 0);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('stall rings are batched: two strokes whatever the number of stalled robots', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  // Fourteen copies of the blocked way's robot, side by side in rows of a taller room (a crowd: > 12 robots).
  const scene = JSON.parse(blockedWay(6));
  scene.robots = [];
  const rows = [];
  const w = 160;
  for (let k = 0; k < 14; k++) {
    for (let r = 0; r < 20; r++) rows.push(r === 0 ? '#'.repeat(w) : `#${'.'.repeat(w - 2)}#`);
    scene.robots.push({ start: [1.0, 0.5 + k, 0.0], goal: [7.0, 0.5 + k], controller: 'adaptive' });
  }
  rows.push('#'.repeat(w));
  scene.map.rows = rows;
  scene.unknown_obstacles = scene.robots.map((_, k) => ({ box: [3.9, 0.05 + k, 4.1, 0.95 + k] }));
  const counts = await page.evaluate((t) => {
    const a = window.__avi;
    a.pause();
    a.loadJson(t);
    while (a.pg.stalled_robots().length < 2 && !a.pg.finished()) a.pg.step(1);
    const stalled = a.pg.stalled_robots().length;
    // The same frame twice, in one synchronous block (same state, canvas and camera): with
    // the rings, then without them. Only the rings differ, so the difference is theirs.
    // Only the view canvas's strokes count (an offscreen cache the painter may rebuild, such as
    // the force legend's, is another canvas), each recorded with its style and width.
    const view = document.getElementById('view');
    const proto = CanvasRenderingContext2D.prototype;
    const orig = proto.stroke;
    const strokesOf = () => {
      const strokes = [];
      proto.stroke = function (...args) {
        if (this.canvas === view) strokes.push(`${this.strokeStyle} ${this.lineWidth}`);
        return orig.apply(this, args);
      };
      try { a.redraw(); } finally { proto.stroke = orig; }
      return strokes;
    };
    // One frame first: what the first frame builds once is then out of the counts.
    a.redraw();
    const with_ = strokesOf();
    const rings = a.pg.stall_rings_drawn();
    a.pg.hide_stall_rings(true);
    const without = strokesOf();
    const hiddenRings = a.pg.stall_rings_drawn();
    a.pg.hide_stall_rings(false);
    const again = strokesOf();
    // What the frame with the rings strokes that the frame without them does not (a multiset difference).
    const extra = [...with_];
    for (const s of without) {
      const k = extra.indexOf(s);
      if (k >= 0) extra.splice(k, 1);
    }
    return { stalled, rings, hiddenRings, strokes: with_.length, without: without.length, again: again.length, extra, robots: a.pg.robot_count() };
  }, JSON.stringify(scene));
  assert.equal(counts.robots, 14);
  assert.ok(counts.stalled >= 2, `stalled: ${counts.stalled}`);
  assert.equal(counts.rings, counts.stalled);
  assert.equal(counts.hiddenRings, 0);
  assert.equal(counts.again, counts.strokes, 'the same frame drawn again costs the same strokes');
  // The rings are two strokes, the dark edge under the amber, whatever the number of stalled robots.
  assert.deepEqual(counts.extra, ['rgba(122, 74, 0, 0.85) 4.5', '#ffb000 2.5'], `the rings' strokes (${counts.strokes} against ${counts.without})`);
  assert.equal(counts.strokes - counts.without, 2, `the rings cost two strokes (${counts.strokes} against ${counts.without})`);
  await page.evaluate(() => window.__avi.stepN(0)); // the clock and metrics catch up
  await shot(page, 'stall-crowd');
  assert.deepEqual(errors, []);
  await ctx.close();
});

/** tests/progress.rs `narrow_passage`: two conventional robots meet head-on in a 2 m passage 0.6 m wide. */
function narrowPassage() {
  const w = 120, h = 60;
  const rows = [];
  for (let gy = h - 1; gy >= 0; gy--) {
    let row = '';
    for (let gx = 0; gx < w; gx++) {
      const [x, y] = [(gx + 0.5) * 0.05, (gy + 0.5) * 0.05];
      const edge = gx === 0 || gy === 0 || gx === w - 1 || gy === h - 1;
      row += edge || (x > 2 && x < 4 && Math.abs(y - 1.5) > 0.3) ? '#' : '.';
    }
    rows.push(row);
  }
  return JSON.stringify({
    // Version 2 of the defaults (src/sim/defaults.rs): the layer with the right of way.
    version: 1, defaults: 2, name: 'narrow-passage', description: 'Head-on in a one-robot passage',
    map: { resolution: 0.05, origin: [0, 0], rows },
    robots: [
      { start: [0.8, 1.5, 0.0], goal: [5.2, 1.5], controller: 'conventional' },
      { start: [5.2, 1.5, 3.14159], goal: [0.8, 1.5], controller: 'conventional' },
    ],
    params: { spin_limit: 0 }, // the right of way alone (as in tests/progress.rs)
    sim: { dt: 0.02, duration_s: 300, seed: 1 },
  });
}

test('the layer beyond the paper shows per robot: a badge in its colour, the legend, the selection', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  const legend = await page.locator('#legend-layer').textContent();
  for (const name of ['waiting', 'replanning', 'yielding']) assert.ok(legend.includes(name), legend);
  const seen = await page.evaluate((t) => {
    const a = window.__avi;
    a.pause();
    a.loadJson(t);
    const first = {};
    // Until one of the two gives way (the right of way), or the run ends.
    while (!a.pg.finished()) {
      a.pg.step(5);
      const states = Array.from(a.pg.layer_states());
      a.redraw();
      const acting = states.filter((s) => s !== 'following').length;
      for (const s of states) if (s !== 'following' && !(s in first)) first[s] = { acting, badges: a.pg.layer_badges_drawn() };
      if (states.includes('yielding')) return { states, first, badges: a.pg.layer_badges_drawn(), acting };
    }
    return { states: [], first, badges: 0, acting: 0 };
  }, narrowPassage());
  assert.ok(seen.states.includes('yielding'), JSON.stringify(seen));
  assert.ok('waiting' in seen.first, `it waited before it gave way: ${JSON.stringify(seen.first)}`);
  assert.equal(seen.badges, seen.acting, 'one badge per robot the layer acts on');
  for (const { acting, badges } of Object.values(seen.first)) assert.equal(badges, acting);
  // The selection names what the layer does with the robot that gives way.
  const k = seen.states.indexOf('yielding');
  await page.evaluate((i) => { window.__avi.select({ kind: 'robot', index: i }); window.__avi.stepN(0); }, k);
  assert.match(await page.locator('#sel-stalls').textContent(), /yielding/);
  await shot(page, 'layer-yielding');
  assert.deepEqual(errors, []);
  await ctx.close();
});
