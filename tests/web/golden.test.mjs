// Golden images of the canvas: every preset (maps/*.json) at fixed step
// counts, plus a few views that exercise the rest of the drawing (a crowd's
// selected robot, every robot's forces, compare's overlay and split, the
// tools' feedback, the presenter zoom), captured on a 480 x 320 canvas at
// device pixel ratio 1 and compared pixel for pixel with tests/golden/*.png.
// Steps are exact (pg.step), never wall-clock time, so a frame is a pure
// function of the scene, the steps and the view.
//
// AVI_GOLDEN=write node --test tests/web/golden.test.mjs  rewrites the images.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { useBrowser, open, ROOT, ARTIFACTS } from './harness.mjs';
import { encodePng, decodePng } from './png.mjs';

const env = useBrowser(before, after);
const GOLDEN = path.join(ROOT, 'tests', 'golden');
const WRITE = process.env.AVI_GOLDEN === 'write';
const [W, H] = [480, 320];

const PRESETS = fs.readdirSync(path.join(ROOT, 'maps')).filter((f) => f.endsWith('.json')).sort();
const STEPS = [0, 300];

/** The frames: {name, preset, steps, setup} (setup: what the view shows besides the defaults). */
const FRAMES = [
  ...PRESETS.flatMap((f) => STEPS.map((steps) => ({ name: `${path.basename(f, '.json')}-${steps}`, preset: f, steps, setup: {} }))),
  { name: 'crowd-selected', preset: 'circle-swap-16.json', steps: 300, setup: { select: 5 } },
  { name: 'forces-all', preset: 'paper-multi.json', steps: 200, setup: { forces: 'all' } },
  { name: 'compare-overlay', preset: 'corridor.json', steps: 300, setup: { compare: 'overlay' } },
  { name: 'compare-split', preset: 'corridor.json', steps: 300, setup: { compare: 'split' } },
  { name: 'tool-brush', preset: 'arena.json', steps: 0, setup: { tool: 'wall', hover: [240, 160] } },
  { name: 'tool-placing', preset: 'paper-sim1.json', steps: 0, setup: { tool: 'robot', placing: [1, 1, 3, 2] } },
  { name: 'presenter-zoom', preset: 'u-trap.json', steps: 200, setup: { zoom: 2 } },
];

// In the page, in one synchronous block (the page's own frames cannot come
// between): load, size the canvas, set the view up, step, draw, read the pixels.
function capture({ json, steps, setup, w, h }) {
  const a = window.__avi;
  const pg = a.pg;
  a.pause();
  a.loadJson(json);
  const c = document.getElementById('view');
  c.style.cssText = `position: absolute; left: 0; top: 0; width: ${w}px; height: ${h}px;`;
  if (setup.compare) pg.set_compare('adaptive', 'conventional', setup.compare);
  if (setup.zoom) pg.set_presentation_zoom(setup.zoom);
  pg.resize_view();
  pg.fit_view();
  if (setup.select !== undefined) pg.select({ kind: 'robot', index: setup.select });
  if (setup.forces) pg.set_forces(setup.forces);
  if (setup.tool) pg.set_tool(setup.tool);
  if (setup.hover) pg.set_hover(...setup.hover);
  if (setup.placing) pg.set_placing(...setup.placing);
  pg.step(steps);
  pg.render(true);
  const img = c.getContext('2d').getImageData(0, 0, c.width, c.height);
  let s = '';
  for (let k = 0; k < img.data.length; k += 0x8000) s += String.fromCharCode(...img.data.subarray(k, k + 0x8000));
  return { w: c.width, h: c.height, pixels: btoa(s) };
}

test('the canvas of every preset matches its golden images pixel for pixel', async () => {
  const ctx = await env.browser.newContext({ viewport: { width: 1400, height: 860 }, deviceScaleFactor: 1 });
  const { page, errors } = await open(ctx, env.server.url);
  fs.mkdirSync(GOLDEN, { recursive: true });
  const failures = [];
  for (const f of FRAMES) {
    const json = fs.readFileSync(path.join(ROOT, 'maps', f.preset), 'utf8');
    const got = await page.evaluate(capture, { json, steps: f.steps, setup: f.setup, w: W, h: H });
    assert.deepEqual([got.w, got.h], [W, H], `${f.name}: the canvas is ${W} x ${H}`);
    const pixels = Buffer.from(got.pixels, 'base64');
    const file = path.join(GOLDEN, `${f.name}.png`);
    if (WRITE) {
      fs.writeFileSync(file, encodePng(W, H, pixels));
      continue;
    }
    assert.ok(fs.existsSync(file), `${f.name}: no golden image ${path.relative(ROOT, file)} (AVI_GOLDEN=write writes them)`);
    const want = decodePng(fs.readFileSync(file));
    assert.deepEqual([want.width, want.height], [W, H], `${f.name}: the golden image is ${W} x ${H}`);
    let differ = 0, first = -1;
    for (let k = 0; k < pixels.length; k += 4) {
      if (pixels.readUInt32LE(k) !== want.data.readUInt32LE(k)) {
        differ++;
        if (first < 0) first = k / 4;
      }
    }
    if (differ > 0) {
      fs.mkdirSync(ARTIFACTS, { recursive: true });
      fs.writeFileSync(path.join(ARTIFACTS, `golden-${f.name}.png`), encodePng(W, H, pixels));
      failures.push(`${f.name}: ${differ} pixels differ, the first at (${first % W}, ${Math.floor(first / W)})`);
    }
  }
  assert.deepEqual(failures, [], `frames unlike their golden images (the frames drawn are in test-artifacts/golden-*.png):\n${failures.join('\n')}`);
  assert.deepEqual(errors, []);
  await ctx.close();
});
