// Bad input in the page: hostile and random strings typed into every field,
// random bytes opened as every kind of file, mangled links. Each gets a
// visible message and leaves the scene as it was (the exported scene JSON is
// compared before and after); nothing throws uncaught. A value the page does
// take is a finite number the core accepts, and undo gives the scene back.
// Then: the data of a scene never runs as code, and the page's
// Content-Security-Policy is in force and never violated in normal use.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import zlib from 'node:zlib';
import { useBrowser, open, shot, worldToPage, drag, autosaved } from './harness.mjs';
import { rng } from './scenes.mjs';

const env = useBrowser(before, after);
const scene = (page) => page.evaluate(() => window.__avi.pg.to_json());

const HOSTILE = [
  '', ' ', '   ', 'NaN', 'nan', 'Infinity', '-Infinity', '-0', '1e309', '-1e309', '1e308', '-1e308',
  '99999999999999999999', '9'.repeat(400), '5e-324', '1e-320', '0x1F', '1,5', '1.2.3', '--1', '+-1', '1e', 'e5',
  '<script>window.__pwned=1</script>', '"><img src=x onerror="window.__pwned=1">', "'; DROP TABLE robots; --",
  'ümlaut ١٢٣ ४२ 三', '🤖🤖', '\u202e1\u00a02', 'x'.repeat(10000), '1'.repeat(5000), '-1', '1.5', '4097',
];
const POOL = [...'0123456789.eE+-  ,abcxyzNaInfity<>/"\'&;=()[]{}\\١٢٣🤖üß\u202e\u00a0'];

// A random string from the pool (mostly short, sometimes very long), from a seeded generator.
function randomString(r) {
  const n = r.next() < 0.1 ? r.int(1000, 5000) : r.int(1, 24);
  let s = '';
  for (let i = 0; i < n; i++) s += r.pick(POOL);
  return s;
}

// In the page: drops the messages shown so far (as the user would dismiss them).
const clearMessages = (page) => page.evaluate(() => { for (const m of document.querySelectorAll('#messages .msg')) m.remove(); });

// In the page: the visible messages.
function shownMessages(page) {
  return page.evaluate(() => {
    const messages = [];
    const visible = (e) => e && !e.hidden && e.getClientRects().length > 0 && e.textContent.trim() !== '';
    for (const m of document.querySelectorAll('#messages .msg')) if (visible(m)) messages.push(m.textContent);
    return messages;
  });
}

/**
 * Types `text` into the field `sel` as a user would (its old text selected
 * and deleted first; keys, or an insertion like a paste for longer text), then commits it:
 * Enter, leaving the field, and a click on `commit` if given. Returns
 * {seen: the field's value the page read, edited}. Checks the rule of this
 * file: no edit means the same scene and a visible message; an edit means a
 * finite number was read, and undo gives the scene back.
 */
async function attempt(page, sel, text, { what, commit, reset }) {
  const before = await page.evaluate(([sel, reset]) => {
    for (const m of document.querySelectorAll('#messages .msg')) m.remove();
    const e = document.querySelector(sel);
    // A field left bad keeps its message: start each entry from the field's valid value.
    if (reset !== undefined) { e.value = reset; e.dispatchEvent(new Event('input')); }
    e.focus();
    e.select();
    return { json: window.__avi.pg.to_json(), version: window.__avi.pg.version(), value: e.value };
  }, [sel, reset]);
  await page.keyboard.press('Delete');
  if (text.length <= 3) await page.keyboard.type(text);
  else await page.keyboard.insertText(text);
  const seen = await page.evaluate((sel) => document.querySelector(sel).value, sel);
  await page.keyboard.press('Enter');
  const after = await page.evaluate(([sel, commit]) => {
    const e = document.querySelector(sel); // (a panel rebuilt by an edit has a new field)
    if (document.activeElement) document.activeElement.blur();
    if (commit) document.querySelector(commit).click();
    const messages = [];
    const visible = (m) => m && !m.hidden && m.getClientRects().length > 0 && m.textContent.trim() !== '';
    for (const m of document.querySelectorAll('#messages .msg')) if (visible(m)) messages.push(m.textContent);
    const err = e && e.nextElementSibling;
    if (err && err.classList.contains('err') && visible(err)) messages.push(err.textContent);
    return { json: window.__avi.pg.to_json(), version: window.__avi.pg.version(), messages };
  }, [sel, commit]);
  const label = `${what} <- ${JSON.stringify(text.length > 30 ? `${text.slice(0, 30)}…(${text.length})` : text)} (the page read ${JSON.stringify(seen.slice(0, 30))})`;
  const edited = after.version !== before.version;
  if (!edited) {
    assert.equal(after.json, before.json, `${label}: the scene is unchanged`);
    // The value the field already held, typed again, is no edit and nothing wrong: no message.
    const same = seen.trim() !== '' && Number(seen) === Number(before.value);
    if (!same) assert.ok(after.messages.length > 0, `${label}: a visible message`);
  } else {
    assert.ok(seen.trim() !== '' && Number.isFinite(Number(seen)), `${label}: only a finite number is taken`);
    await page.click('#undo');
    assert.equal(await scene(page), before.json, `${label}: undo gives the scene back`);
  }
  return { seen, edited };
}

// A small scene (cheap to export and rebuild at every entry): a robot and a moving obstacle on a 3 x 2 m map.
const SMALL = JSON.stringify({
  version: 1,
  name: 'small',
  description: '',
  map: { resolution: 0.05, origin: [0, 0], rows: Array.from({ length: 40 }, () => '.'.repeat(60)) },
  unknown_obstacles: [{ box: [1.0, 0.2, 1.2, 0.4] }],
  dynamic_obstacles: [{ radius: 0.15, speed: 0.2, mode: 'ping_pong', start_delay_s: 5, waypoints: [[2.0, 1.0], [2.0, 1.8]] }],
  robots: [{ start: [0.5, 0.5, 0], goal: [2.5, 1.5], controller: 'adaptive' }],
  params: {},
  sim: { dt: 0.02, duration_s: 60, seed: 1 },
});

// Every field gets entries: the whole hostile list for a few of each kind, a seeded sample of it and random strings for the rest.
test('hostile and random strings typed into every field: a message each, the scene unchanged', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await page.evaluate((json) => { window.__avi.pause(); window.__avi.loadJson(json); window.__avi.pause(); }, SMALL);
  const r = rng(1234);
  const tally = { attempts: 0, taken: [] };
  const run = async (sel, values, opts) => {
    for (const v of values) {
      const out = await attempt(page, sel, v, opts);
      tally.attempts++;
      if (out.edited) tally.taken.push(`${opts.what}=${out.seen}`);
    }
  };
  const sample = () => [r.pick(HOSTILE), r.pick(HOSTILE), randomString(r)];
  const everything = () => [...HOSTILE, randomString(r)];

  // The parameter panel and the simulation fields.
  const ids = await page.evaluate(() => [...document.querySelectorAll('#sim-params input, #params input')].map((e) => e.id));
  assert.ok(ids.length > 40, `${ids.length} number fields`);
  const full = new Set(['sim-seed', 'param-stiffness']);
  for (const id of ids) {
    const good = await page.locator(`#${id}`).inputValue();
    await run(`#${id}`, full.has(id) ? everything() : sample(), { what: id, reset: good });
  }

  // Map size: typed, then Resize.
  for (const id of ['map-w', 'map-h']) {
    const good = await page.locator(`#${id}`).inputValue();
    await run(`#${id}`, id === 'map-w' ? everything() : sample(), { what: id, commit: '#resize', reset: good });
  }

  // The selection panel: the robot (clicked on the canvas), then the moving obstacle.
  const at = await worldToPage(page);
  await page.mouse.click(...(await at(0.5, 0.5)));
  assert.equal(await page.evaluate(() => window.__avi.pg.selection()?.kind), 'robot');
  const labels = async () => page.evaluate(() => [...document.querySelectorAll('#sel-body input[type=number]')].map((e) => e.getAttribute('aria-label')));
  assert.deepEqual(await labels(), ['start x', 'start y', 'heading', 'goal x', 'goal y']);
  for (const what of await labels()) {
    await run(`#sel-body input[aria-label="${what}"]`, what === 'heading' ? everything() : sample(), { what: `robot ${what}` });
  }
  await page.mouse.click(...(await at(2.0, 1.0)));
  assert.equal(await page.evaluate(() => window.__avi.pg.selection()?.kind), 'dynamic');
  assert.deepEqual(await labels(), ['radius', 'speed', 'start delay']);
  for (const what of await labels()) {
    await run(`#sel-body input[aria-label="${what}"]`, what === 'radius' ? everything() : sample(), { what: `obstacle ${what}` });
  }

  // Menus and the brush given values none of their options has (devtools, extensions, autofill):
  // a message, never a broken state.
  const before = await scene(page);
  for (const v of ['', 'bogus', '<script>', '1e309', 'NaN']) {
    await clearMessages(page);
    await page.evaluate((v) => {
      for (const id of ['speed', 'scan', 'planner', 'controller', 'preset']) {
        const e = document.getElementById(id);
        e.value = v; // not an option: the menu reads ''
        e.dispatchEvent(new Event('change'));
      }
      document.getElementById('ctrl-all').click(); // the controller menu's (bad) value for every robot
      const mode = document.querySelector('#sel-body select');
      mode.value = v;
      mode.dispatchEvent(new Event('change'));
      const b = document.getElementById('brush');
      b.value = v;
      b.dispatchEvent(new Event('input'));
    }, v);
    const s = await page.evaluate(() => ({ speed: window.__avi.S.speed, brush: window.__avi.pg.brush(), menu: document.getElementById('speed').value }));
    assert.ok([0.25, 0.5, 1, 2, 4, 8].includes(s.speed) && s.menu === String(s.speed), `speed stays a menu speed: ${JSON.stringify(s)}`);
    assert.ok(Number.isInteger(s.brush) && s.brush >= 0 && s.brush <= 12, `brush ${s.brush}`);
    assert.equal(await scene(page), before, `menus given ${JSON.stringify(v)}: the scene is unchanged`);
    assert.ok((await shownMessages(page)).length > 0, `menus given ${JSON.stringify(v)}: a message`);
    tally.attempts++;
  }

  // A heading is taken only within the 1000 rad of scenario files (a huge one would wrap to noise).
  const headings = tally.taken.filter((t) => t.startsWith('robot heading=')).map((t) => Number(t.split('=')[1]));
  assert.ok(headings.length > 0 && headings.every((h) => Math.abs(h) <= 1000), `headings taken: ${headings}`);
  const short = (t) => (t.length > 40 ? `${t.slice(0, 40)}…` : t);
  console.log(`[hostile fields] ${tally.attempts} entries into ${ids.length + 2 + 8} fields and 5 menus; ${tally.taken.length} taken as valid numbers: ${tally.taken.map(short).join(', ')}`);
  assert.equal(await page.evaluate(() => window.__pwned), undefined);
  assert.equal(await page.locator('#panic').isHidden(), true);
  await shot(page, 'hostile-fields');
  assert.deepEqual(errors, []);
  await ctx.close();
});

// ----- files -----

const ROS_YAML = 'image: m.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n';

test('random and hostile bytes opened as every kind of file: a message each, the scene unchanged', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await page.evaluate(() => window.__avi.pause());
  const r = rng(99);
  const bytes = (n) => Buffer.from(Array.from({ length: n }, () => r.int(0, 255)));
  const text = (s) => Buffer.from(s);
  const f = (name, buffer) => ({ name, mimeType: 'application/octet-stream', buffer });
  const pgm = (w, h, body) => Buffer.concat([text(`P5\n${w} ${h}\n255\n`), body]);
  const cases = [
    // Scenario JSON
    ['#json-file', [f('random.json', bytes(4000))]],
    ['#json-file', [f('empty.json', Buffer.alloc(0))]],
    ['#json-file', [f('utf16.json', Buffer.from('\ufeff{"version": 1}', 'utf16le'))]],
    ['#json-file', [f('nested.json', text('['.repeat(200000)))]],
    ['#json-file', [f('numbers.json', text('{"version": 1e999, "robots": [{"start": [NaN, Infinity, -0]}]}'))]],
    ['#json-file', [f('huge-map.json', text('{"version":1,"name":"x","map":{"rows":["' + '.'.repeat(5000) + '"]},"robots":[{"start":[0.1,0.025,0],"goal":[1,0.025]}],"sim":{"dt":0.02,"duration_s":10,"seed":1}}'))]],
    ['#json-file', [f('proto.json', text('{"__proto__": {"polluted": 1}, "constructor": {"prototype": {"x": 1}}}'))]],
    ['#json-file', [f('LOUD.JSON', bytes(100))]],
    // ROS map: YAML + PGM, each alone and as a pair
    ['#map-file', [f('random.yaml', bytes(600)), f('random.pgm', bytes(6000))]],
    ['#map-file', [f('m.yaml', text(ROS_YAML)), f('m.pgm', bytes(6000))]],
    ['#map-file', [f('m.yml', bytes(300)), f('m.pgm', pgm(40, 30, Buffer.alloc(1200, 254)))]],
    ['#map-file', [f('m.yaml', text(ROS_YAML)), f('m.pgm', pgm(100000, 100000, bytes(64)))]],
    ['#map-file', [f('m.yaml', text(ROS_YAML)), f('m.pgm', pgm(40, 30, bytes(100)))]],
    ['#map-file', [f('m.yaml', text(ROS_YAML)), f('m.pgm', Buffer.concat([text('P5\n40 30\n70000\n'), bytes(2400)]))]],
    ['#map-file', [f('m.yaml', text(ROS_YAML.replace('0.05', '1e-300'))), f('m.pgm', pgm(40, 30, Buffer.alloc(1200, 254)))]],
    ['#map-file', [f('m.yaml', text(ROS_YAML.replace('[0.0, 0.0, 0.0]', '[1e308, NaN, 0]'))), f('m.pgm', pgm(40, 30, Buffer.alloc(1200, 254)))]],
    ['#map-file', [f('m.yaml', text(ROS_YAML.replace('m.pgm', '../../../etc/passwd'))), f('m.pgm', pgm(40, 30, Buffer.alloc(1200, 0)))]],
    ['#map-file', [f('alone.yaml', bytes(300))]],
    ['#map-file', [f('alone.pgm', bytes(300))]],
    // Moving AI
    ['#map-file', [f('random.map', bytes(4000))]],
    ['#map-file', [f('empty.map', Buffer.alloc(0))]],
    ['#map-file', [f('huge.map', text('type octile\nheight 99999999\nwidth 99999999\nmap\n....\n'))]],
    ['#map-file', [f('neg.map', text('type octile\nheight -1\nwidth 18446744073709551617\nmap\n'))]],
    ['#map-file', [f('ragged.map', text('type octile\nheight 3\nwidth 4\nmap\n....\n..\n......\n'))]],
    ['#map-file', [f('<img src=x onerror="window.__pwned=1">.map', bytes(50))]],
    // Neither
    ['#map-file', [f('notes.txt', bytes(100))]],
  ];
  let n = 0;
  for (const [input, files] of cases) {
    await clearMessages(page);
    const before = await scene(page);
    const what = files.map((x) => x.name).join(' + ');
    await page.setInputFiles(input, files);
    const msg = page.locator('#messages .msg.error');
    await msg.first().waitFor({ timeout: 10000 }).catch(() => {});
    const shown = await shownMessages(page);
    assert.ok(shown.length > 0 && (await msg.count()) > 0, `${what}: an error message (${shown})`);
    assert.equal(await scene(page), before, `${what}: the scene is unchanged`);
    n++;
  }
  // And by drag-and-drop, random bytes under each name.
  for (const name of ['dropped.json', 'dropped.map', 'dropped.yaml']) {
    await clearMessages(page);
    const before = await scene(page);
    const dt = await page.evaluateHandle(([name, data]) => {
      const d = new DataTransfer();
      d.items.add(new File([new Uint8Array(data)], name));
      return d;
    }, [name, [...bytes(500)]]);
    await page.dispatchEvent('#stage', 'drop', { dataTransfer: dt });
    await page.locator('#messages .msg.error').first().waitFor({ timeout: 10000 });
    assert.equal(await scene(page), before, `${name} dropped: the scene is unchanged`);
    n++;
  }
  console.log(`[hostile files] ${n} files and pairs, each refused with a message`);
  assert.equal(await page.evaluate(() => window.__pwned), undefined);
  assert.equal(await page.locator('#panic').isHidden(), true);
  await shot(page, 'hostile-files');
  assert.deepEqual(errors, []);
  await ctx.close();
});

// ----- links -----

test('mangled links: a message each, the scene unchanged, the same bad link twice gets it twice', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await page.evaluate(() => { window.__avi.pause(); window.__avi.pg.set_param('stiffness', 4); window.__avi.loadJson(window.__avi.pg.to_json()); });
  const link = await page.evaluate(() => window.__avi.pg.link());
  const body = link.slice(3);
  const r = rng(7);
  const ALPHA = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_';
  const flip = (s) => {
    const i = r.int(3, s.length - 1);
    let c;
    do c = r.pick([...ALPHA]); while (c === s[i]);
    return s.slice(0, i) + c + s.slice(i + 1);
  };
  const deflated = (s) => `v1.${zlib.deflateRawSync(Buffer.from(s)).toString('base64url')}`;
  const mangled = [
    ['truncated to half', link.slice(0, Math.floor(link.length / 2))],
    ['missing its last character', link.slice(0, -1)],
    ['cut to its prefix', 'v1.'],
    ['cut to 5 characters', link.slice(0, 5)],
    ...Array.from({ length: 12 }, (_, k) => [`flipped ${k + 1}`, flip(link)]),
    ['two flips', flip(flip(link))],
    ['wrong prefix v2.', `v2.${body}`],
    ['wrong prefix V1.', `V1.${body}`],
    ['no dot in the prefix', `v1${body}`],
    ['a prefix only', 'v1'],
    ['base64 with padding inside', `v1.${body.slice(0, 10)}==${body.slice(10)}`],
    ['characters outside base64url', `v1.${body.slice(0, 20)}<script>${body.slice(20)}`],
    ['unicode', `v1.🤖${body}`],
    ['percent escapes', `v1.%00%ff${body}`],
    ['huge: 2 MB of A', `v1.${'A'.repeat(2_000_000)}`],
    ['huge: 1 MB of random base64', `v1.${Array.from({ length: 1_000_000 }, () => r.pick([...ALPHA])).join('')}`],
    ['a decompression bomb (60 MB of spaces)', `v1.${zlib.deflateRawSync(Buffer.alloc(60_000_000, 32)).toString('base64url')}`],
    ['deflated garbage', `v1.${zlib.deflateRawSync(Buffer.from(bytesOf(r, 300))).toString('base64url')}`],
    ['deflated non-JSON', deflated('hello')],
    ['deflated JSON, not a scene', deflated('{"version":1}')],
    ['a huge grid', deflated('{"version":1,"name":"x","grid":{"w":99999999,"h":99999999,"res":0.05,"org":[0,0],"rle":"1"},"robots":[]}')],
    ['an overflowing run', deflated('{"version":1,"name":"x","grid":{"w":10,"h":10,"res":0.05,"org":[0,0],"rle":"18446744073709551615,5"},"robots":[]}')],
  ];
  // A flip the decoder takes is a valid (other) scene, not a mangled one: skipped.
  const isFlip = (what) => what.startsWith('flipped') || what === 'two flips';
  const flips = mangled.filter(([w]) => isFlip(w)).map(([, l]) => l);
  const decodes = await page.evaluate((links) => links.map((l) => {
    const pg = new window.__avi.avi.Playground();
    try { pg.load_link(l); return true; } catch (_) { return false; } finally { pg.free(); }
  }), flips);
  const validFlips = new Set(flips.filter((_, k) => decodes[k]));
  assert.ok(validFlips.size <= 2, `${validFlips.size} of ${flips.length} flips decode to a valid scene`);
  const before = await scene(page);
  let n = 0;
  const openLink = async (what, l) => {
    await clearMessages(page);
    await page.evaluate((l) => { location.hash = l; }, l);
    const msg = page.locator('.msg.error', { hasText: 'could not be opened' });
    await msg.waitFor({ timeout: 15000 });
    assert.match(await msg.textContent(), /The current scene is kept/, what);
    assert.equal(await scene(page), before, `${what}: the scene is unchanged`);
    assert.equal(await page.evaluate(() => location.hash), '', `${what}: the fragment is consumed`);
    n++;
  };
  for (const [what, l] of mangled) {
    if (isFlip(what) && validFlips.has(l)) continue;
    await openLink(what, l);
  }
  // The same bad link again: a change of the fragment again, the message again.
  await openLink('truncated, again', link.slice(0, Math.floor(link.length / 2)));
  await openLink('truncated, once more', link.slice(0, Math.floor(link.length / 2)));
  // At load: the message, and the page opens what it would have opened anyway.
  for (const l of [link.slice(0, 40), `v2.${body}`, flips.find((x) => !validFlips.has(x))]) {
    const { page: p2, errors: e2 } = await open(ctx, `${env.server.url}#${l}`);
    await p2.locator('.msg.error', { hasText: 'could not be opened' }).waitFor({ timeout: 10000 });
    assert.equal(await p2.evaluate(() => window.__avi.source), 'autosave');
    assert.equal(await p2.evaluate(() => location.hash), '');
    assert.deepEqual(e2, []);
    await p2.close();
    n++;
  }
  console.log(`[hostile links] ${n} mangled links, each refused with a message`);
  assert.equal(await page.locator('#panic').isHidden(), true);
  await shot(page, 'hostile-links');
  assert.deepEqual(errors, []);
  await ctx.close();
});

function bytesOf(r, n) {
  return Array.from({ length: n }, () => r.int(0, 255));
}

// ----- data never runs -----

const IMG = '<img src=x onerror="window.__pwned=1">';
const SCRIPT = '<script>window.__pwned=2</script>';

// The DOM holds no element that came from the data, and no handler ran.
async function assertInert(page, what) {
  const dom = await page.evaluate(() => ({
    imgs: document.querySelectorAll('img').length,
    scripts: [...document.querySelectorAll('script')].map((s) => s.getAttribute('src')),
    handlers: document.querySelectorAll('[onerror], [onload], [onclick]').length,
    pwned: window.__pwned,
    sceneName: document.getElementById('scene-name').textContent,
  }));
  assert.equal(dom.imgs, 0, `${what}: no <img> in the page`);
  assert.deepEqual(dom.scripts, ['app.js'], `${what}: only the page's own script`);
  assert.equal(dom.handlers, 0, `${what}: no inline handler`);
  assert.equal(dom.pwned, undefined, `${what}: no handler ran`);
  return dom;
}

test('a scene whose name and description hold markup shows them as text; nothing in them runs', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await page.evaluate(() => window.__avi.pause());
  const json = await page.evaluate(([name, description]) => {
    const sc = JSON.parse(window.__avi.pg.to_json());
    return JSON.stringify({ ...sc, name, description });
  }, [IMG, SCRIPT]);
  // By the file picker, under a hostile file name too.
  const fileName = `<img src=x onerror="window.__pwned=3">.json`;
  await page.setInputFiles('#json-file', { name: fileName, mimeType: 'application/json', buffer: Buffer.from(json) });
  const opened = page.locator('.msg.ok', { hasText: 'Opened' });
  await opened.waitFor({ timeout: 5000 });
  assert.equal(await opened.locator('span').first().textContent(), `Opened ${fileName}.`);
  await page.waitForTimeout(300); // an image error handler would have fired by now
  let dom = await assertInert(page, 'picked file');
  assert.equal(dom.sceneName, `${IMG}: ${SCRIPT}`, 'shown as text');
  assert.equal(await page.locator('#scene-name').innerHTML(), '&lt;img src=x onerror="window.__pwned=1"&gt;: &lt;script&gt;window.__pwned=2&lt;/script&gt;');
  // Exported under a safe file name.
  const [d] = await Promise.all([page.waitForEvent('download'), page.click('#export-json')]);
  assert.match(d.suggestedFilename(), /^[\w.-]+$/);
  assert.equal(JSON.parse(await streamText(d)).name, IMG);
  // Through a link in a fresh page, and after a reload (the autosave).
  await page.click('#copy-link');
  const url = await page.locator('#link-out').inputValue();
  const other = await env.fresh();
  const { page: p2, errors: e2 } = await open(other, url);
  await p2.waitForTimeout(300);
  dom = await assertInert(p2, 'link');
  assert.equal(dom.sceneName, `${IMG}: ${SCRIPT}`);
  await autosaved(p2);
  await p2.reload();
  await p2.waitForFunction(() => window.__avi && window.__avi.ready);
  assert.equal(await p2.evaluate(() => window.__avi.source), 'autosave');
  await p2.waitForTimeout(300);
  dom = await assertInert(p2, 'autosave');
  assert.equal(dom.sceneName, `${IMG}: ${SCRIPT}`);
  // A ROS map whose file name is markup: the scene takes its name.
  const rosName = `${IMG}.yaml`;
  await p2.setInputFiles('#map-file', [
    { name: rosName, mimeType: 'application/x-yaml', buffer: Buffer.from(ROS_YAML) },
    { name: 'm.pgm', mimeType: 'image/x-portable-graymap', buffer: Buffer.concat([Buffer.from('P5\n60 40\n255\n'), Buffer.alloc(2400, 254)]) },
  ]);
  await p2.locator('.msg.ok', { hasText: 'Opened the ROS map' }).waitFor({ timeout: 5000 });
  await p2.waitForTimeout(300);
  dom = await assertInert(p2, 'ROS map');
  assert.ok(dom.sceneName.startsWith(IMG), dom.sceneName);
  await shot(p2, 'markup-as-text');
  assert.deepEqual(errors, []);
  assert.deepEqual(e2, []);
  await ctx.close();
  await other.close();
});

async function streamText(download) {
  const chunks = [];
  for await (const c of await download.createReadStream()) chunks.push(c);
  return Buffer.concat(chunks).toString();
}

// ----- the Content-Security-Policy -----

const CSP = "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; style-src 'self'; img-src 'self' data:; object-src 'none'; base-uri 'none'; form-action 'none'";

test('the CSP is in force: injected inline script, handlers, eval, style attributes and outside loads are blocked and reported', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  assert.equal(await page.locator('meta[http-equiv="Content-Security-Policy"]').getAttribute('content'), CSP);
  const out = await page.evaluate(async () => {
    const events = [];
    document.addEventListener('securitypolicyviolation', (e) => events.push(e.effectiveDirective || e.violatedDirective));
    const tick = () => new Promise((r) => setTimeout(r, 50));
    // An inline script and an inline handler, injected through the DOM.
    const s = document.createElement('script');
    s.textContent = 'window.__inline = 1';
    document.body.append(s);
    const b = document.createElement('button');
    b.setAttribute('onclick', 'window.__handler = 1');
    document.body.append(b);
    b.click();
    const img = document.createElement('img');
    img.setAttribute('onerror', 'window.__imgHandler = 1');
    img.src = 'data:,not-an-image';
    document.body.append(img);
    // A data: script and eval.
    const d = document.createElement('script');
    d.src = 'data:text/javascript,window.__dataScript=1';
    document.body.append(d);
    // (In a task of the page's own: code evaluated by the test itself is exempt from CSP.)
    let evalBlocked = false;
    setTimeout('window.__eval = 1', 0);
    setTimeout(() => {
      try { window.eval('window.__eval = 2'); } catch (e) { evalBlocked = e instanceof EvalError; }
      try { new Function('window.__eval = 3')(); } catch (e) { evalBlocked &&= e instanceof EvalError; }
    }, 0);
    // A style attribute in markup is blocked; the CSSOM (what the page uses) is not.
    const div = document.createElement('div');
    div.innerHTML = '<span style="color: rgb(255, 0, 0)">x</span>';
    document.body.append(div);
    const cssom = document.createElement('span');
    cssom.style.color = 'rgb(0, 128, 0)';
    document.body.append(cssom);
    // Anything from elsewhere.
    const far = document.createElement('img');
    far.src = 'https://example.com/x.png';
    document.body.append(far);
    let fetchBlocked = false;
    try { await fetch('https://example.com/'); } catch (_) { fetchBlocked = true; }
    await tick();
    await tick();
    const res = {
      events,
      inline: window.__inline, handler: window.__handler, imgHandler: window.__imgHandler, dataScript: window.__dataScript, evalRan: window.__eval,
      evalBlocked, fetchBlocked,
      attrColor: getComputedStyle(div.firstChild).color,
      cssomColor: getComputedStyle(cssom).color,
    };
    for (const e of [s, b, img, d, div, cssom, far]) e.remove();
    return res;
  });
  assert.equal(out.inline, undefined, 'inline script did not run');
  assert.equal(out.handler, undefined, 'inline onclick did not run');
  assert.equal(out.imgHandler, undefined, 'inline onerror did not run');
  assert.equal(out.dataScript, undefined, 'data: script did not run');
  assert.equal(out.evalRan, undefined, 'eval did not run');
  assert.ok(out.evalBlocked, 'eval throws EvalError');
  assert.ok(out.fetchBlocked, 'fetch elsewhere is blocked');
  assert.notEqual(out.attrColor, 'rgb(255, 0, 0)', 'a style attribute in markup is not applied');
  assert.equal(out.cssomColor, 'rgb(0, 128, 0)', 'the CSSOM is');
  for (const dir of ['script-src-elem', 'script-src-attr', 'style-src-attr', 'img-src', 'connect-src', 'script-src']) {
    assert.ok(out.events.includes(dir), `a securitypolicyviolation event for ${dir} (got ${out.events})`);
  }
  // The harness's listener saw them too; every console error is one of these reports.
  assert.ok((await page.evaluate(() => window.__csp.length)) >= 6);
  assert.ok(errors.length > 0 && errors.every((e) => /Content Security Policy|CSP violation/i.test(e)), errors.join('\n'));
  await ctx.close();
});

test('no CSP violation in normal use: every preset, editing, the panels, exports, links, maps', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  for (const name of await page.evaluate(() => [...document.querySelectorAll('#preset option')].map((o) => o.value).filter(Boolean))) {
    await page.selectOption('#preset', name);
    await page.waitForTimeout(150); // a few frames, playing
  }
  await page.selectOption('#preset', 'paper-sim2');
  await page.evaluate(() => { window.__avi.pause(); window.__avi.reset(); window.__avi.stepN(300); });
  const at = await worldToPage(page);
  // Edits: paint, add a robot, a moving obstacle, a parameter, the switch, the scan, the planner, undo/redo.
  await page.click('[data-tool=wall]');
  await drag(page, await at(2.0, 4.0), await at(3.0, 4.0), 4);
  await page.click('[data-tool=robot]');
  await drag(page, await at(1.0, 4.6), await at(6.0, 4.8), 3);
  await page.click('[data-tool=dynamic]');
  for (const [x, y] of [[5.0, 2.0], [6.0, 2.0], [6.0, 2.0]]) await page.mouse.click(...(await at(x, y)));
  await page.click('[data-tool=select]');
  const pose = await page.evaluate(() => window.__avi.positions());
  await page.mouse.click(...(await at(pose[0], pose[1]))); // the selection panel, with its swatch
  await page.fill('#param-stiffness', '4');
  await page.press('#param-stiffness', 'Enter');
  await page.click('#beyond-switch');
  await page.selectOption('#scan', 'full360');
  await page.selectOption('#planner', 'astar');
  await page.keyboard.press('Control+z');
  await page.keyboard.press('Control+Shift+z');
  await page.click('#params-defaults');
  await page.evaluate(() => { window.__avi.play(); });
  await page.waitForTimeout(700); // plots and metrics (their swatches) redraw
  await page.evaluate(() => window.__avi.pause());
  // Exports.
  for (const id of ['#export-json', '#export-csv', '#export-png']) {
    const [d] = await Promise.all([page.waitForEvent('download'), page.click(id)]);
    assert.ok((await streamText(d)).length > 0, id);
  }
  // The link, in another page of the same browser; a ROS map and a Moving AI map.
  await page.click('#copy-link');
  const url = await page.locator('#link-out').inputValue();
  const { page: p2, errors: e2 } = await open(ctx, url);
  await p2.waitForTimeout(300);
  await p2.setInputFiles('#map-file', [
    { name: 'room.yaml', mimeType: 'application/x-yaml', buffer: Buffer.from(ROS_YAML) },
    { name: 'm.pgm', mimeType: 'image/x-portable-graymap', buffer: Buffer.concat([Buffer.from('P5\n60 40\n255\n'), Buffer.alloc(2400, 254)]) },
  ]);
  await p2.locator('.msg.ok', { hasText: 'Opened the ROS map' }).waitFor({ timeout: 5000 });
  const rows = Array.from({ length: 40 }, (_, y) => (y === 20 ? '.'.repeat(10) + '@'.repeat(20) + '.'.repeat(30) : '.'.repeat(60)));
  await p2.setInputFiles('#map-file', { name: 'room.map', mimeType: 'text/plain', buffer: Buffer.from(`type octile\nheight 40\nwidth 60\nmap\n${rows.join('\n')}\n`) });
  await p2.locator('.msg.ok', { hasText: 'Moving AI' }).waitFor({ timeout: 5000 });
  await p2.setViewportSize({ width: 900, height: 700 }); // a resize redraws
  await p2.waitForTimeout(300);
  const violations = [...await page.evaluate(() => window.__csp), ...await p2.evaluate(() => window.__csp)];
  assert.deepEqual(violations, [], 'no securitypolicyviolation event');
  assert.deepEqual(errors, []);
  assert.deepEqual(e2, []);
  await ctx.close();
});
