// Real maps in the page: a ROS map_server map (YAML + PGM, built here) and a
// Moving AI map open by the file picker or by drag-and-drop, plan and share.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { useBrowser, open, shot, worldToPage, drag } from './harness.mjs';

const env = useBrowser(before, after);

// A 101 x 67 room (odd sizes) with a wall across the middle leaving a gap at the top, 0.1 m cells.
function rosRoom() {
  const w = 101, h = 67;
  const px = [];
  for (let r = 0; r < h; r++) {
    for (let c = 0; c < w; c++) {
      const border = r === 0 || c === 0 || r === h - 1 || c === w - 1;
      const wall = c >= 49 && c <= 51 && r >= 15; // image rows count from the top: gap at the top rows
      px.push(border || wall ? 0 : r > 60 && c < 10 ? 205 : 254);
    }
  }
  const pgm = Buffer.concat([Buffer.from(`P5\n# built by the test\n${w} ${h}\n255\n`), Buffer.from(px)]);
  const yaml = 'image: room.pgm\nresolution: 0.1\norigin: [-2.0, -1.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n';
  return { yaml, pgm, w, h };
}

test('a ROS map (YAML + PGM) opens by the picker, plans round its wall and travels in a link', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  const { yaml, pgm, w, h } = rosRoom();
  await page.setInputFiles('#map-file', [
    { name: 'room.yaml', mimeType: 'application/x-yaml', buffer: Buffer.from(yaml) },
    { name: 'room.pgm', mimeType: 'image/x-portable-graymap', buffer: pgm },
  ]);
  const opened = page.locator('.msg.ok', { hasText: 'room.yaml' });
  await opened.waitFor({ timeout: 10000 });
  assert.match(await opened.textContent(), /45 unknown cells count as blocked/);
  const info = await page.evaluate(() => {
    const pg = window.__avi.pg;
    return { w: pg.map_width(), h: pg.map_height(), ox: pg.origin_x(), oy: pg.origin_y(), robots: pg.robot_count() };
  });
  assert.deepEqual(info, { w, h, ox: -2, oy: -1, robots: 1 });
  // Put the robot left of the wall and the goal right of it: the plan must go over the gap.
  await page.evaluate(() => {
    const pg = window.__avi.pg;
    pg.set_robot_start(0, 1.0, 1.0);
    pg.set_robot_goal(0, 6.5, 1.0);
  });
  const path = await page.evaluate(() => Array.from(window.__avi.pg.path(0)));
  assert.ok(path.length >= 4, 'a plan exists');
  const maxY = Math.max(...path.filter((_, k) => k % 2 === 1));
  assert.ok(maxY > 3.9, `the path goes up through the gap (max y ${maxY})`);
  const link = await page.evaluate(() => window.__avi.pg.link());
  const p2ctx = await env.fresh();
  const { page: p2 } = await open(p2ctx, `${env.server.url}#${link}`);
  assert.equal(await p2.evaluate(() => window.__avi.pg.to_json()), await page.evaluate(() => window.__avi.pg.to_json()));
  await page.evaluate(() => { window.__avi.S.pg.reset(); window.__avi.redraw(); });
  await page.evaluate(() => document.querySelector('#fit').click());
  // Refresh the page state after the direct handle edits above.
  await page.click('#undo');
  await page.click('#redo');
  await shot(page, 'ros-map');
  assert.deepEqual(errors, []);
  await ctx.close();
  await p2ctx.close();
});

test('a ROS map without its image and a broken image give readable messages', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  const before = await page.evaluate(() => window.__avi.pg.to_json());
  const { yaml, pgm } = rosRoom();
  await page.setInputFiles('#map-file', [{ name: 'room.yaml', mimeType: 'application/x-yaml', buffer: Buffer.from(yaml) }]);
  await page.locator('.msg.error', { hasText: 'room.pgm' }).waitFor({ timeout: 5000 });
  await page.setInputFiles('#map-file', [
    { name: 'room.yaml', mimeType: 'application/x-yaml', buffer: Buffer.from(yaml) },
    { name: 'room.pgm', mimeType: 'image/x-portable-graymap', buffer: pgm.subarray(0, 300) },
  ]);
  const msg = page.locator('.msg.error').last();
  await page.waitForTimeout(300);
  assert.match(await msg.textContent(), /room\.pgm/);
  assert.equal(await page.evaluate(() => window.__avi.pg.to_json()), before);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a Moving AI map opens by drag-and-drop and plans', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  const rows = [];
  for (let r = 0; r < 48; r++) {
    let s = '';
    for (let c = 0; c < 64; c++) s += r === 0 || r === 47 || c === 0 || c === 63 || (c === 30 && r > 10) ? '@' : '.';
    rows.push(s);
  }
  const text = `type octile\nheight 48\nwidth 64\nmap\n${rows.join('\n')}\n`;
  const dt = await page.evaluateHandle((t) => {
    const d = new DataTransfer();
    d.items.add(new File([t], 'arena.map'));
    return d;
  }, text);
  await page.dispatchEvent('#stage', 'drop', { dataTransfer: dt });
  await page.locator('.msg.ok', { hasText: 'arena.map' }).waitFor({ timeout: 5000 });
  const r = await page.evaluate(() => ({ w: window.__avi.pg.map_width(), h: window.__avi.pg.map_height(), path: window.__avi.pg.path(0).length }));
  assert.deepEqual([r.w, r.h], [64, 48]);
  assert.ok(r.path >= 4);
  await shot(page, 'movingai-map');
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a 1024 x 1024 Moving AI map loads with the busy indicator, draws and plans', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await page.evaluate(() => window.__avi.pause());
  // A border and a long wall with a gap, so the plan has to go round.
  const n = 1024;
  const rows = [];
  for (let y = 0; y < n; y++) {
    let row = '';
    for (let x = 0; x < n; x++) {
      const border = x === 0 || y === 0 || x === n - 1 || y === n - 1;
      const wall = x === 512 && y > 40;
      row += border || wall ? '@' : '.';
    }
    rows.push(row);
  }
  const text = `type octile\nheight ${n}\nwidth ${n}\nmap\n${rows.join('\n')}\n`;
  await page.evaluate(() => {
    window.__busySeen = false;
    const el = document.getElementById('busy');
    new MutationObserver(() => { if (!el.hidden) window.__busySeen = true; }).observe(el, { attributes: true });
  });
  const dt = await page.evaluateHandle((t) => {
    const d = new DataTransfer();
    d.items.add(new File([t], 'big.map'));
    return d;
  }, text);
  await page.dispatchEvent('#stage', 'drop', { dataTransfer: dt });
  await page.locator('.msg.ok', { hasText: 'big.map' }).waitFor({ timeout: 60000 });
  const r = await page.evaluate(() => ({
    w: window.__avi.pg.map_width(), h: window.__avi.pg.map_height(), busy: window.__busySeen,
    errors: window.__avi.pg.plan_errors(),
  }));
  assert.deepEqual([r.w, r.h], [n, n]);
  assert.ok(r.busy, 'the busy indicator was shown while the map loaded');
  // Drag a new robot from one side of the wall to the other with the robot
  // tool: the plan goes through the gap at the top.
  const at = await worldToPage(page);
  await page.click('[data-tool=robot]');
  const [a, b] = await at(20, 25);
  const [c, d] = await at(31, 25);
  await drag(page, [a, b], [c, d], 4);
  await page.click('[data-tool=select]');
  const path = await page.evaluate(() => {
    const pg = window.__avi.pg;
    return Array.from(pg.path(pg.robot_count() - 1));
  });
  assert.ok(path.length >= 6, 'a path was planned');
  const maxY = Math.max(...path.filter((_, k) => k % 2 === 1));
  assert.ok(maxY > 48, `it goes round the wall's end near the top (max y ${maxY})`);
  await shot(page, 'big-map');
  assert.deepEqual(errors, []);
  await ctx.close();
});
