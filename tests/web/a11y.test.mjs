// Accessibility: axe-core's WCAG 2.1 A and AA rules on every view of the
// page (main, the first-use guide, compare's overlay and split, the presenter
// view, a lesson (its bar and builder, in the presenter view, on a phone), a phone and a tablet),
// with nothing excluded; and the canvas, which
// axe cannot see into, has an accessible name and a text description.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { useBrowser, open, ROOT } from './harness.mjs';

const env = useBrowser(before, after);
const AXE = path.join(ROOT, 'node_modules', 'axe-core', 'axe.min.js');
const TAGS = ['wcag2a', 'wcag2aa', 'wcag21a', 'wcag21aa'];

/** axe's violations of the WCAG 2.1 A/AA rules on `page`, as readable lines. */
async function violations(page) {
  await page.addScriptTag({ path: AXE });
  const found = await page.evaluate(async (tags) => {
    const r = await window.axe.run(document, { runOnly: { type: 'tag', values: tags }, resultTypes: ['violations'] });
    return r.violations.map((v) => ({ id: v.id, nodes: v.nodes.map((n) => `${n.target.join(' ')}: ${n.failureSummary.split('\n').slice(1).join(' ')}`) }));
  }, TAGS);
  return found.map((v) => `${v.id} (${v.nodes.length}): ${v.nodes.slice(0, 4).join(' | ')}`);
}

/** Opens the page in a context of `options` (the CSP lets axe's script in). */
async function view(options, { firstVisit = false, query = '' } = {}) {
  const ctx = await env.browser.newContext({ bypassCSP: true, ...options });
  const { page, errors } = await open(ctx, env.server.url + query, { firstVisit });
  return { ctx, page, errors };
}

const DESKTOP = { viewport: { width: 1400, height: 860 } };
const PHONE = { viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true, deviceScaleFactor: 3 };
const TABLET = { viewport: { width: 820, height: 1180 }, hasTouch: true, isMobile: true, deviceScaleFactor: 2 };

const VIEWS = [
  ['main', DESKTOP, {}, async () => {}],
  ['guide', DESKTOP, { firstVisit: true }, async () => {}],
  ['compare overlay', DESKTOP, {}, async (page) => { await page.click('#compare-toggle'); }],
  ['compare split', DESKTOP, {}, async (page) => { await page.click('#compare-toggle'); await page.click('#compare-split'); }],
  ['presenter', DESKTOP, { query: '?present' }, async () => {}],
  ['lesson', DESKTOP, {}, async (page) => {
    await page.selectOption('#lesson-menu', 'paper');
    await page.click('#lesson-next');
    await page.click('#lesson-next');
    await page.click('#build-box summary');
    await page.selectOption('#build-check', 'arrives');
  }],
  ['lesson presenter', DESKTOP, { query: '?present#lesson=paper&step=3' }, async () => {}],
  ['phone', PHONE, {}, async () => {}],
  ['lesson phone', PHONE, { query: '#lesson=paper&step=3' }, async () => {}],
  ['tablet', TABLET, {}, async () => {}],
];

for (const [name, options, how, act] of VIEWS) {
  test(`axe finds no WCAG 2.1 A/AA violation: ${name}`, async () => {
    const { ctx, page, errors } = await view(options, how);
    await act(page);
    const v = await violations(page);
    assert.deepEqual(v, [], `${name}:\n${v.join('\n')}`);
    assert.deepEqual(errors, []);
    await ctx.close();
  });
}

test('the canvas has an accessible name and a text description that follows the scene', async () => {
  const { ctx, page } = await view(DESKTOP);
  const canvas = page.locator('#view');
  // An application: a screen reader leaves its keys to it (Tab through handles, arrows move them).
  assert.equal(await canvas.getAttribute('role'), 'application');
  assert.equal(await canvas.getAttribute('tabindex'), '0');
  assert.ok((await canvas.getAttribute('aria-label')).length > 10);
  const described = await canvas.getAttribute('aria-describedby');
  assert.ok(described, 'aria-describedby');
  const desc = page.locator(`#${described}`);
  assert.equal(await desc.getAttribute('aria-live'), 'polite');
  assert.match(await desc.textContent(), /^At 0\.0 s, 0 of 1 robot at its goal\. Robot 0 \(adaptive\) is \d+\.\d m from its goal/);
  // On demand (D, or the Describe button), from the run as it is now.
  const t = await page.evaluate(() => { window.__avi.pause(); return window.__avi.stepN(1500); });
  await page.keyboard.press('d');
  const later = await desc.textContent();
  assert.ok(later.startsWith(`At ${t.toFixed(1)} s`) && t >= 30, later);
  assert.ok(later.includes('Robot 0 (adaptive)'), later);
  await ctx.close();
});

test('with prefers-reduced-motion the page opens paused, says how to play, and plays on Space', async () => {
  const { ctx, page, errors } = await view({ ...DESKTOP, reducedMotion: 'reduce' });
  await page.waitForTimeout(400);
  assert.equal(await page.evaluate(() => window.__avi.S.playing), false);
  assert.equal(await page.evaluate(() => window.__avi.pg.time()), 0, 'nothing ran');
  assert.match(await page.locator('#messages').textContent(), /reduced motion: press ▶ Play \(or Space\)/);
  assert.equal((await page.locator('#play').textContent()).trim(), '▶ Play');
  await page.keyboard.press('Space');
  assert.equal(await page.evaluate(() => window.__avi.S.playing), true);
  assert.deepEqual(errors, []);
  await ctx.close();
});
