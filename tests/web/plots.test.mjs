// The plots in the page: Rust draws a canvas per plot (its list, names and
// colours from Rust), and each exports as SVG (the plot's frame written by
// Rust: it parses, its series are paths in the colours the canvas shows) and
// as PNG (the same frame drawn at 2x: it decodes, at twice the plot's size);
// the files name the plot, the robot and the scene time; compare mode's
// second run is dashed and its legend names both controllers; bad requests
// get a clear error.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { useBrowser, open, shot } from './harness.mjs';
import { decodePng } from './png.mjs';

const env = useBrowser(before, after);

async function download(page, selector) {
  const [d] = await Promise.all([page.waitForEvent('download'), page.click(selector)]);
  const chunks = [];
  for await (const c of await d.createReadStream()) chunks.push(c);
  return { name: d.suggestedFilename(), data: Buffer.concat(chunks) };
}

// What an SVG document holds, parsed by the browser's DOMParser.
const parseSvg = (page, text) => page.evaluate((text) => {
  const doc = new DOMParser().parseFromString(text, 'image/svg+xml');
  const bad = doc.querySelector('parsererror');
  const paths = [...doc.querySelectorAll('path')].map((p) => ({
    stroke: p.getAttribute('stroke'), width: p.getAttribute('stroke-width'), dash: p.getAttribute('stroke-dasharray'), d: p.getAttribute('d'),
  }));
  return {
    error: bad ? bad.textContent : null,
    root: doc.documentElement.nodeName,
    size: [doc.documentElement.getAttribute('width'), doc.documentElement.getAttribute('height')],
    texts: [...doc.querySelectorAll('text')].map((t) => t.textContent),
    paths,
  };
}, text);

// The lines the series draw: 1.4 px paths of more than one point (the legend's samples are one segment).
const seriesOf = (svg) => svg.paths.filter((p) => p.width === '1.4' && (p.d.match(/L/g) || []).length > 1);

// How many pixels of `rgba` (w x h, 4 bytes each) are within 40 of colour `hex` on every channel.
function pixelsOf(rgba, hex) {
  const c = [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16));
  let n = 0;
  for (let i = 0; i < rgba.length; i += 4) {
    if (rgba[i + 3] > 200 && c.every((v, k) => Math.abs(rgba[i + k] - v) < 40)) n++;
  }
  return n;
}

test('a canvas per plot, drawn by Rust, with SVG and PNG exports that name the plot, robot and time', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await page.evaluate(() => { const a = window.__avi; a.pause(); a.reset(); a.stepN(150); a.plots.draw(); });
  const list = await page.evaluate(() => window.__avi.avi.plot_list());
  assert.deepEqual(list.map(([name]) => name), ['speeds', 'gains', 'cross-track']);
  const boxes = await page.evaluate(() => [...document.querySelectorAll('#plots-section .plot')].map((b) => ({
    plot: b.querySelector('canvas').dataset.plot,
    label: b.querySelector('canvas').getAttribute('aria-label'),
    role: b.querySelector('canvas').getAttribute('role'),
    buttons: [...b.querySelectorAll('button')].map((x) => [x.textContent, x.getAttribute('aria-label')]),
  })));
  assert.deepEqual(boxes.map((b) => b.plot), list.map(([name]) => name));
  for (const [i, [, title]] of list.entries()) {
    assert.equal(boxes[i].role, 'img');
    assert.equal(boxes[i].label, `${title} plot`);
    assert.deepEqual(boxes[i].buttons, [['SVG', `Download the ${title} plot as SVG`], ['PNG', `Download the ${title} plot as PNG`]]);
  }
  await shot(page, 'plots');
  const time = await page.evaluate(() => window.__avi.pg.time().toFixed(2));
  assert.equal(time, '3.00');
  for (const [name, title] of list) {
    const box = `#plots-section .plot:has(canvas[data-plot="${name}"])`;
    const svgFile = await download(page, `${box} button[data-export="svg"]`);
    assert.equal(svgFile.name, `paper-sim1-${name}-robot0-t${time}s.svg`);
    const svg = await parseSvg(page, svgFile.data.toString());
    assert.equal(svg.error, null, `${name}: the SVG parses`);
    assert.equal(svg.root, 'svg');
    assert.ok(svg.texts.includes(title) && svg.texts.some((t) => t.startsWith('t (s) 0 … 3.0')), `${name}: ${svg.texts}`);
    const series = seriesOf(svg);
    assert.equal(series.length, name === 'cross-track' ? 1 : 2, `${name}: one path per series`);
    assert.ok(series.every((p) => !p.dash && !/NaN|Infinity/.test(p.d)));
    // The canvas shows the series in the colours of the SVG's paths.
    const { rgba, size } = await page.evaluate((sel) => {
      const c = document.querySelector(sel);
      return { rgba: Array.from(c.getContext('2d').getImageData(0, 0, c.width, c.height).data), size: [c.clientWidth, c.clientHeight, c.width, c.height] };
    }, `${box} canvas`);
    const dpr = await page.evaluate(() => window.devicePixelRatio);
    assert.equal(size[2], Math.round(size[0] * dpr), `${name}: the backing store is the CSS width times the dpr`);
    for (const p of series) assert.ok(pixelsOf(rgba, p.stroke) > 30, `${name}: the canvas draws ${p.stroke}`);
    assert.deepEqual(svg.size, [String(size[0]), String(size[1])], `${name}: the SVG is the plot's size`);
    // The PNG: the same plot at 2x.
    const pngFile = await download(page, `${box} button[data-export="png"]`);
    assert.equal(pngFile.name, `paper-sim1-${name}-robot0-t${time}s.png`);
    const png = decodePng(pngFile.data);
    assert.deepEqual([png.width, png.height], [2 * size[0], 2 * size[1]], `${name}: twice the plot's CSS size`);
    for (const p of series) assert.ok(pixelsOf(png.data, p.stroke) > 60, `${name}: the PNG draws ${p.stroke}`);
  }
  // Another robot: its plots, named in the files.
  const t2 = await page.evaluate(() => {
    const a = window.__avi;
    a.pg.load_preset('circle-swap');
    a.loadJson(a.pg.to_json());
    a.pause();
    a.stepN(40);
    a.select({ kind: 'robot', index: 1 });
    a.plots.draw();
    return a.pg.time().toFixed(2);
  });
  const other = await download(page, '#plots-section .plot:has(canvas[data-plot="gains"]) button[data-export="svg"]');
  assert.equal(other.name, `circle-swap-gains-robot1-t${t2}s.svg`);
  assert.equal(seriesOf(await parseSvg(page, other.data.toString())).length, 2);
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('in compare mode the plots draw both runs, the second dashed, with a legend of the controllers', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  await page.evaluate(() => window.__avi.pause());
  await page.click('#compare-toggle');
  const pair = await page.evaluate(() => { const a = window.__avi; a.pause(); a.reset(); a.stepN(100); a.plots.draw(); return a.pg.compare_pair(); });
  const file = await download(page, '#plots-section .plot:has(canvas[data-plot="speeds"]) button[data-export="svg"]');
  const svg = await parseSvg(page, file.data.toString());
  assert.equal(svg.error, null);
  const series = seriesOf(svg);
  assert.equal(series.length, 4, 'V and ω of both runs');
  assert.deepEqual(series.map((p) => !!p.dash), [false, false, true, true], 'run 2 dashed');
  assert.deepEqual(series.slice(0, 2).map((p) => p.stroke), series.slice(2).map((p) => p.stroke), 'a quantity keeps its colour');
  const names = pair.map((n, i) => `${i + 1}: ${n.replace('_', '-')}`);
  assert.ok(names.every((n) => svg.texts.includes(n)), `${names} in ${svg.texts}`);
  await shot(page, 'plots-compare');
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('by touch at 820x1180 the export buttons are finger-sized and still download', async () => {
  const ctx = await env.browser.newContext({ viewport: { width: 820, height: 1180 }, hasTouch: true, isMobile: true, deviceScaleFactor: 2 });
  const { page, errors } = await open(ctx, env.server.url);
  await page.evaluate(() => { const a = window.__avi; a.pause(); a.stepN(50); a.plots.draw(); });
  const sizes = await page.evaluate(() => [...document.querySelectorAll('.plot-export button')].map((b) => {
    const r = b.getBoundingClientRect();
    return [r.width, r.height];
  }));
  assert.equal(sizes.length, 6);
  assert.ok(sizes.every(([w, h]) => w >= 44 && h >= 40), JSON.stringify(sizes));
  const sel = '#plots-section .plot:has(canvas[data-plot="cross-track"]) button[data-export="png"]';
  await page.locator(sel).scrollIntoViewIfNeeded();
  const [d] = await Promise.all([page.waitForEvent('download'), page.tap(sel)]);
  const chunks = [];
  for await (const c of await d.createReadStream()) chunks.push(c);
  const size = await page.evaluate(() => { const c = document.querySelector('canvas[data-plot="cross-track"]'); return [c.clientWidth, c.clientHeight]; });
  const png = decodePng(Buffer.concat(chunks));
  assert.deepEqual([png.width, png.height], [2 * size[0], 2 * size[1]], 'at 2x whatever the device pixel ratio');
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('a bad plot request gets a clear error', async () => {
  const ctx = await env.fresh();
  const { page, errors } = await open(ctx, env.server.url);
  const msgs = await page.evaluate(() => {
    const pg = window.__avi.pg;
    const c = document.createElement('canvas');
    const tryIt = (f) => { try { f(); return 'no error'; } catch (e) { return String(e.message || e); } };
    return [
      tryIt(() => pg.draw_plot(c, { plot: 'speed', robot: 0, width: 300, height: 110, dpr: 1 })),
      tryIt(() => pg.plot_svg(c, { plot: 'speeds', robot: 99, width: 300, height: 110 })),
      tryIt(() => pg.draw_plot(c, { plot: 'gains', robot: 0, width: 300, height: 110, dpr: NaN })),
      tryIt(() => pg.draw_plot(c, { plot: 'gains', robot: 0, width: 1e6, height: 110, dpr: 2 })),
      tryIt(() => pg.draw_plot(c, { plot: 'gains', robot: -1, width: 300, height: 110 })),
      tryIt(() => pg.draw_plot(c, { plot: 'gains', width: 300 })),
      tryIt(() => pg.draw_plot(c, { plot: 'gains', robot: undefined, width: 300, height: 110 })),
    ];
  });
  assert.match(msgs[0], /plot "speed": no such plot \(the plots are speeds, gains, cross-track\)/);
  assert.match(msgs[1], /plot speeds: no robot 99 \(there are \d+\)/);
  assert.match(msgs[2], /plot gains: .* no size to draw at/);
  assert.match(msgs[3], /plot gains: .* no size to draw at/);
  assert.match(msgs[4], /plot request: .*-1/);
  assert.match(msgs[5], /plot request: .*missing field `height`/);
  assert.equal(msgs[6], 'no error', 'no robot: the axes alone');
  assert.deepEqual(errors, []);
  await ctx.close();
});
