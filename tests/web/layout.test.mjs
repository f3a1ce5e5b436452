// Small screens: on a phone (390x844) and a tablet (820x1180), both touch,
// the page is laid out at exactly the screen's width (no sideways overflow,
// no zooming out), every top-bar control is on screen, the key bar is gone,
// the legend folds to one line on the phone, and on the tablet the tools
// come before the plots (reachable without scrolling past them).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { useBrowser, open, shot } from './harness.mjs';

const env = useBrowser(before, after);
const PHONE = { viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true, deviceScaleFactor: 3 };
const TABLET = { viewport: { width: 820, height: 1180 }, hasTouch: true, isMobile: true, deviceScaleFactor: 2 };

/** What the layout tests read of the page. */
const measure = (page) => page.evaluate(() => {
  const vw = window.innerWidth;
  const controls = [...document.querySelectorAll('.topbar button, .topbar select, .topbar input')];
  const off = controls.filter((e) => {
    const r = e.getBoundingClientRect();
    return r.width === 0 || r.left < -0.5 || r.right > vw + 0.5;
  }).map((e) => e.id || e.textContent.trim());
  const top = (sel) => document.querySelector(sel).getBoundingClientRect().top + window.scrollY;
  const legend = document.getElementById('legend').getBoundingClientRect();
  return {
    vw,
    scrollW: document.documentElement.scrollWidth,
    controls: controls.length,
    off,
    footer: getComputedStyle(document.querySelector('.footer')).display,
    legendH: legend.height,
    tools: top('#tools'),
    plots: top('#plots-section'),
    view: top('#view'),
  };
});

for (const [name, options] of [['phone', PHONE], ['tablet', TABLET]]) {
  test(`${name}: laid out at the screen's width, every top-bar control on screen, no key bar`, async () => {
    const ctx = await env.browser.newContext(options);
    const { page, errors } = await open(ctx, env.server.url);
    const m = await measure(page);
    assert.equal(m.vw, options.viewport.width, `the layout viewport is the screen (${m.vw} px): the browser did not zoom out`);
    assert.ok(m.scrollW <= m.vw, `no sideways overflow: ${m.scrollW} px wide on ${m.vw}`);
    assert.ok(m.controls >= 10);
    assert.deepEqual(m.off, [], 'every top-bar control is on screen');
    assert.equal(m.footer, 'none', 'no key bar on a touch screen');
    assert.ok(m.view < m.tools && m.tools < m.plots, `canvas, then the tools, then the plots: ${m.view}, ${m.tools}, ${m.plots}`);
    if (name === 'phone') {
      assert.ok(m.legendH <= 40, `the legend folds to one line: ${m.legendH} px`);
      await page.click('#legend-toggle');
      const open_ = await page.evaluate(() => ({ h: document.getElementById('legend').getBoundingClientRect().height, expanded: document.getElementById('legend-toggle').getAttribute('aria-expanded') }));
      assert.ok(open_.h > 80 && open_.expanded === 'true', `a tap opens it: ${JSON.stringify(open_)}`);
      await shot(page, 'layout-phone-legend-open');
      await page.click('#legend-toggle');
      assert.ok((await measure(page)).legendH <= 40, 'and folds it again');
    } else {
      // The tools are on the first screen or the next, above the plots: no scrolling past the plots to reach them.
      assert.ok(m.tools < m.plots);
    }
    await shot(page, `layout-${name}`);
    assert.deepEqual(errors, []);
    await ctx.close();
  });
}

test('a desktop keeps the whole legend and the key bar', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  const m = await measure(page);
  assert.equal(m.footer, 'block');
  assert.ok(m.legendH > 40, `the whole legend: ${m.legendH} px`);
  assert.equal(await page.evaluate(() => getComputedStyle(document.getElementById('legend-toggle')).display), 'none');
  assert.deepEqual(errors, []);
  await ctx.close();
});
