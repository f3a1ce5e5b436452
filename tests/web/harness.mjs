// Shared set-up of the page tests: a static server of www/ on a free port,
// Debian's headless Chromium through playwright-core, console-error capture.
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { execFileSync } from 'node:child_process';
import { chromium } from 'playwright-core';

const here = path.dirname(fileURLToPath(import.meta.url));
export const ROOT = path.resolve(here, '../..');
export const WWW = path.join(ROOT, 'www');
export const ARTIFACTS = path.join(ROOT, 'test-artifacts');

const TYPES = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript', '.mjs': 'text/javascript', '.css': 'text/css',
  '.wasm': 'application/wasm', '.json': 'application/json', '.png': 'image/png', '.svg': 'image/svg+xml',
};

/**
 * Serves www/ on 127.0.0.1 at a free port; resolves to {url, close}. With
 * `www`, another build's page folder (its own HTML, JavaScript and pkg/) is
 * served instead: the benchmark's old build against the new.
 */
export function startServer({ www = WWW } = {}) {
  const root = path.resolve(www);
  const pkgDir = path.join(root, 'pkg');
  if (!fs.existsSync(path.join(pkgDir, 'avi_playground_bg.wasm'))) {
    throw new Error(`${pkgDir} holds no wasm build: run scripts/build-web.sh first`);
  }
  const server = http.createServer((req, res) => {
    const url = new URL(req.url, 'http://x');
    const name = decodeURIComponent(url.pathname);
    let p = path.normalize(path.join(root, name));
    if (!p.startsWith(root)) { res.writeHead(403).end(); return; }
    if (fs.existsSync(p) && fs.statSync(p).isDirectory()) p = path.join(p, 'index.html');
    fs.readFile(p, (err, data) => {
      if (err) { res.writeHead(404).end('not found'); return; }
      res.writeHead(200, { 'content-type': TYPES[path.extname(p)] || 'application/octet-stream', 'cache-control': 'no-store' });
      res.end(data);
    });
  });
  return new Promise((resolve) => {
    server.listen(0, '127.0.0.1', () => {
      const { port } = server.address();
      resolve({ url: `http://127.0.0.1:${port}/`, close: () => new Promise((r) => server.close(r)) });
    });
  });
}

/** Launches Debian's Chromium headless; `extraArgs` are added to its command line. */
export function launch(extraArgs = []) {
  return chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync', ...extraArgs],
  });
}

// Before any script of the page: every Content-Security-Policy violation is
// kept in window.__csp and logged as a console error, so that every test's
// check of console errors also checks that the page runs under its CSP.
function watchCsp() {
  window.__csp = [];
  document.addEventListener('securitypolicyviolation', (e) => {
    const v = { directive: e.effectiveDirective || e.violatedDirective, blocked: e.blockedURI, sample: e.sample, source: e.sourceFile, line: e.lineNumber };
    window.__csp.push(v);
    console.error(`CSP violation: ${v.directive} blocked ${v.blocked || 'inline'} ${v.sample ? `"${v.sample}" ` : ''}at ${v.source}:${v.line}`);
  });
}

/** The browser-storage key of the first-use guide (www/teach.js GUIDE_KEY). */
export const GUIDE_KEY = 'avi-playground.guide.v1';

/** The browser-storage key of the autosaved scene (www/app.js AUTOSAVE_KEY). */
export const AUTOSAVE_KEY = 'avi-playground.scene.v1';

/**
 * Waits until the page's autosave (debounced, 300 ms after the last change)
 * holds the scene the page shows: a fixed wait can fall short on a loaded machine.
 */
export async function autosaved(page) {
  await page.waitForFunction((key) => localStorage.getItem(key) === window.__avi.pg.link(), AUTOSAVE_KEY, { timeout: 5000 });
}

/**
 * Opens `url` in a page of `context`, recording console errors and page
 * errors (CSP violations among them); waits for the app. The first-use guide
 * counts as seen (so that it covers nothing) unless `firstVisit` is set.
 */
export async function open(context, url, { firstVisit = false } = {}) {
  const page = await context.newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.addInitScript(watchCsp);
  if (!firstVisit) await page.addInitScript((key) => { try { localStorage.setItem(key, 'seen'); } catch (_) { /* storage blocked */ } }, GUIDE_KEY);
  await page.goto(url);
  await page.waitForFunction(() => window.__avi && window.__avi.ready, null, { timeout: 20000 });
  return { page, errors };
}

/** Saves a screenshot under test-artifacts/. */
export async function shot(page, name) {
  fs.mkdirSync(ARTIFACTS, { recursive: true });
  const file = path.join(ARTIFACTS, `${name}.png`);
  await page.screenshot({ path: file });
  return file;
}

/**
 * Registers a server and a browser for the calling test file (started before
 * its tests, closed after). Returns `{ server, browser, fresh }`, whose fields
 * are filled in once the tests start; `fresh()` opens a new 1400x860 context.
 * `args` are extra Chromium switches.
 */
export function useBrowser(before, after, { args = [] } = {}) {
  const env = {
    server: null,
    browser: null,
    fresh: () => env.browser.newContext({ viewport: { width: 1400, height: 860 } }),
  };
  before(async () => {
    env.server = await startServer();
    env.browser = await launch(args);
  });
  after(async () => {
    await env.browser?.close();
    await env.server?.close();
  });
  return env;
}

/** A function from world metres to page pixels for the canvas of `page`. */
export async function worldToPage(page) {
  const box = await page.locator('#view').boundingBox();
  return async (x, y) => {
    const [sx, sy] = await page.evaluate(([a, b]) => window.__avi.toScreen(a, b), [x, y]);
    return [box.x + sx, box.y + sy];
  };
}

/** Drags the mouse from one page point to another in `steps` moves. */
export async function drag(page, [ax, ay], [bx, by], steps = 4) {
  await page.mouse.move(ax, ay);
  await page.mouse.down();
  await page.mouse.move(bx, by, { steps });
  await page.mouse.up();
}

/** A touch drag through the DevTools protocol: start, moves, end (a real finger's events). */
export async function touchDrag(page, [ax, ay], [bx, by], steps = 8) {
  const cdp = await page.context().newCDPSession(page);
  const pt = (x, y) => [{ x, y, id: 1, radiusX: 6, radiusY: 6, force: 1 }];
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: pt(ax, ay) });
  for (let i = 1; i <= steps; i++) {
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: pt(ax + ((bx - ax) * i) / steps, ay + ((by - ay) * i) / steps) });
  }
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  await cdp.detach();
}

// The native runner of this source tree: $AVI_BIN, or a release build (cargo
// rebuilds it if the source changed) in $CARGO_TARGET_DIR or target/.
let aviBuilt = null;
export function aviBinary() {
  if (process.env.AVI_BIN) return process.env.AVI_BIN;
  if (!aviBuilt) {
    execFileSync('cargo', ['build', '--release', '--quiet', '--bin', 'avi'], { cwd: ROOT, stdio: 'inherit' });
    aviBuilt = path.join(process.env.CARGO_TARGET_DIR || path.join(ROOT, 'target'), 'release', 'avi');
  }
  return aviBuilt;
}
