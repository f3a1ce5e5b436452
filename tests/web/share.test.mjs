// Sharing and keeping scenes: the copy-link URL replays the same run in a
// fresh page, bad links and files leave the scene alone, reloads keep edits,
// JSON import by drag-and-drop.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { useBrowser, open, shot, worldToPage, drag, autosaved } from './harness.mjs';

const env = useBrowser(before, after);
const scene = (page) => page.evaluate(() => window.__avi.pg.to_json());

// Edits through the page's own handlers: a wall stroke, a second robot, a changed parameter.
async function edit(page) {
  await page.evaluate(() => window.__avi.pause());
  const at = await worldToPage(page);
  await page.click('[data-tool=unknown]');
  const [a, b] = await at(2.0, 2.2);
  await page.mouse.click(a, b);
  await page.click('[data-tool=robot]');
  const [c, d] = await at(1.0, 4.6);
  const [e, f] = await at(6.6, 4.9);
  await drag(page, [c, d], [e, f], 3);
  await page.fill('#param-adaptation_rate', '0.8');
  await page.press('#param-adaptation_rate', 'Enter');
  await page.click('[data-tool=select]');
}

test('the copy-link URL opened in a fresh page gives the same scene and the same run', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await edit(page);
  await page.click('#copy-link');
  const url = await page.locator('#link-out').inputValue();
  assert.ok(url.startsWith(env.server.url + '#v1.'), url);
  assert.ok(url.length < 2000, `link of ${url.length} chars`);
  const run = (p) => p.evaluate(() => { window.__avi.pause(); window.__avi.reset(); window.__avi.stepN(1200); return window.__avi.positions(); });
  const mine = await run(page);
  const json = await scene(page);
  const other = await env.fresh(); // no shared storage
  const { page: page2, errors: errors2 } = await open(other, url);
  assert.equal(await page2.evaluate(() => window.__avi.source), 'link');
  assert.equal(await scene(page2), json);
  const theirs = await run(page2);
  assert.deepEqual(theirs, mine, 'exactly the same robot poses after 1200 steps');
  assert.equal(await page2.evaluate(() => window.__avi.pg.time()), await page.evaluate(() => window.__avi.pg.time()));
  assert.equal(await page2.evaluate(() => location.hash), '', 'the fragment is consumed so a reload keeps later edits');
  await shot(page2, 'link-opened');
  assert.deepEqual(errors, []);
  assert.deepEqual(errors2, []);
  await ctx.close();
  await other.close();
});

test('a corrupt link shows its message and keeps the scene', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await edit(page);
  const json = await scene(page);
  await page.evaluate(() => { location.hash = '#v1.eJzLSM3JyQcABiwCFQ-broken'; });
  const msg = page.locator('.msg.error', { hasText: 'could not be opened' });
  await msg.waitFor({ timeout: 5000 });
  assert.match(await msg.textContent(), /damaged|invalid/);
  assert.equal(await scene(page), json, 'scene unchanged');
  await shot(page, 'corrupt-link');
  await autosaved(page);
  // A corrupt link at load: the message, and the autosaved scene instead.
  const { page: p2 } = await open(ctx, env.server.url + '#v1.@@@');
  await p2.locator('.msg.error', { hasText: 'could not be opened' }).waitFor({ timeout: 5000 });
  assert.equal(await scene(p2), json);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a bad file shows its message and keeps the scene; a good one opens by drag-and-drop', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await edit(page);
  const json = await scene(page);
  await page.setInputFiles('#json-file', { name: 'broken.json', mimeType: 'application/json', buffer: Buffer.from('{"version": 1, "name": "x", "map": {"rows": ["..", "."]}, "robots": []}') });
  const msg = page.locator('.msg.error', { hasText: 'broken.json' });
  await msg.waitFor({ timeout: 5000 });
  assert.match(await msg.textContent(), /map\.rows|row 1/);
  assert.equal(await scene(page), json);
  await page.setInputFiles('#json-file', { name: 'notjson.json', mimeType: 'application/json', buffer: Buffer.from('hello') });
  await page.locator('.msg.error', { hasText: 'notjson.json' }).waitFor({ timeout: 5000 });
  assert.equal(await scene(page), json);
  await shot(page, 'bad-file');
  // Drop a valid scene (the corridor preset's JSON exported from another page).
  const corridor = await page.evaluate(() => {
    const pg = new window.__avi.avi.Playground();
    pg.load_preset('corridor');
    return pg.to_json();
  });
  const dt = await page.evaluateHandle((text) => {
    const d = new DataTransfer();
    d.items.add(new File([text], 'corridor-copy.json', { type: 'application/json' }));
    return d;
  }, corridor);
  await page.dispatchEvent('#stage', 'drop', { dataTransfer: dt });
  await page.locator('.msg.ok', { hasText: 'corridor-copy.json' }).waitFor({ timeout: 5000 });
  assert.equal(await page.evaluate(() => window.__avi.S.info.name), 'corridor');
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a reload keeps the edits (autosave)', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await edit(page);
  const json = await scene(page);
  await autosaved(page);
  await page.reload();
  await page.waitForFunction(() => window.__avi && window.__avi.ready);
  assert.equal(await page.evaluate(() => window.__avi.source), 'autosave');
  assert.equal(await scene(page), json);
  assert.equal(await page.evaluate(() => window.__avi.pg.robot_count()), 2);
  await shot(page, 'reloaded');
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('exports: scene JSON, telemetry CSV and canvas PNG download', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await page.evaluate(() => { window.__avi.pause(); window.__avi.reset(); window.__avi.stepN(50); });
  const get = async (id) => {
    const [d] = await Promise.all([page.waitForEvent('download'), page.click(id)]);
    const stream = await d.createReadStream();
    const chunks = [];
    for await (const c of stream) chunks.push(c);
    return { name: d.suggestedFilename(), data: Buffer.concat(chunks) };
  };
  const j = await get('#export-json');
  assert.equal(j.name, 'paper-sim1.json');
  assert.equal(JSON.parse(j.data.toString()).name, 'paper-sim1');
  const c = await get('#export-csv');
  const lines = c.data.toString().trim().split('\n');
  assert.equal(lines[0], 'robot,t,x,y,theta,v,w,wheel_right,wheel_left,k,d,j,cross_track,nearest,schema');
  assert.equal(lines.length, 51);
  const p = await get('#export-png');
  assert.equal(p.data.subarray(1, 4).toString(), 'PNG');
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('opening a link keeps the user\'s own autosaved scene, one click away', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await edit(page);
  const mine = await scene(page);
  await autosaved(page);
  // A colleague's link: the U-trap preset.
  const link = await page.evaluate(() => {
    const pg = new window.__avi.avi.Playground();
    pg.load_preset('u-trap');
    return pg.link();
  });
  const { page: linked, errors: errors2 } = await open(ctx, `${env.server.url}#${link}`); // same browser storage
  assert.equal(await linked.evaluate(() => window.__avi.source), 'link');
  assert.notEqual(await scene(linked), mine);
  await autosaved(linked); // the link's scene is autosaved now
  await linked.click('button:has-text("Reopen my previous scene")');
  assert.equal(await scene(linked), mine, 'the scene from before the link is back');
  assert.deepEqual(errors, []);
  assert.deepEqual(errors2, []);
  await ctx.close();
});

test('an autosave that cannot be read is kept aside, not overwritten', async () => {
  const ctx = await env.fresh();
  const { page } = await open(ctx, env.server.url);
  await autosaved(page); // the first autosave
  await page.evaluate(() => localStorage.setItem('avi-playground.scene.v1', 'v1.not-a-scene'));
  await page.reload();
  await page.waitForFunction(() => window.__avi && window.__avi.ready);
  await page.locator('.msg.error', { hasText: 'could not be restored' }).waitFor({ timeout: 5000 });
  assert.equal(await page.evaluate(() => window.__avi.source), 'default');
  await autosaved(page); // the default scene autosaved over the key, the unreadable one aside
  assert.equal(await page.evaluate(() => localStorage.getItem('avi-playground.scene.v1.unreadable')), 'v1.not-a-scene');
  await ctx.close();
});
