// The page: boots the wasm handle, runs the frame loop (fixed dt, speed =
// more steps per frame, then one `render` call: the handle draws the canvas
// in Rust), wires the buttons, files, links, autosave and keyboard.
// Planning, sensing, control, drawing and hit-testing all happen in Rust;
// the values coming back are typed objects, not JSON text.

import init, * as avi from './pkg/avi_playground.js';
import { createPlots } from './plots.js';
import { createPanels } from './panels.js';
import { attachInput } from './input.js';
import { createFiles } from './files.js';
import { createTeach } from './teach.js';
import { createCompare } from './compare.js';
import { createTimeline } from './timeline.js';
import { loadVocabulary, updateLegend, attachLegendToggle } from './names.js';
import { attachKeys } from './keys.js';
import { createLessons } from './lesson.js';

const $ = (id) => document.getElementById(id);
const AUTOSAVE_KEY = 'avi-playground.scene.v1';
const PREVIOUS_KEY = `${AUTOSAVE_KEY}.before-link`;
const UNREADABLE_KEY = `${AUTOSAVE_KEY}.unreadable`;
const SPEEDS = [0.25, 0.5, 1, 2, 4, 8];

const S = {
  pg: null,
  playing: false,
  reducedMotion: false, // prefers-reduced-motion: open paused, nothing pulses
  speed: 1,
  // The tool, the brush and the selection live in the handle (tool(), brush(), selection()).
  names: null, // the core's vocabulary (names.js)
  info: null,
  planErrors: [],
  worldEpoch: 0,
  placing: null,
  routeDraft: null,
  dead: false,
  plotRobot: () => (S.pg ? S.pg.focus_robot() ?? -1 : -1), // the selected robot, else robot 0
};

// ----- messages and failures -----

// A message with a `topic` replaces the earlier one of that topic (a drag
// that re-plans at every step shows only its latest outcome).
function clearTopic(topic) {
  for (const m of $('messages').querySelectorAll('.msg')) if (m.dataset.topic === topic) m.remove();
}

function message(text, kind = 'info', extra, topic) {
  const box = $('messages');
  for (const m of box.querySelectorAll('.msg')) if (m.dataset.text === text) m.remove();
  if (topic) clearTopic(topic);
  const el = document.createElement('div');
  el.className = `msg ${kind}`;
  el.dataset.text = text;
  if (topic) el.dataset.topic = topic;
  el.setAttribute('role', kind === 'error' ? 'alert' : 'status');
  const span = document.createElement('span');
  span.textContent = text;
  el.append(span);
  if (extra) el.append(extra);
  const close = document.createElement('button');
  close.className = 'close';
  close.textContent = '×';
  close.title = 'Dismiss';
  close.addEventListener('click', () => el.remove());
  el.append(close);
  box.append(el);
  while (box.children.length > 4) box.firstChild.remove();
  if (kind !== 'error') setTimeout(() => el.remove(), extra ? 15000 : 5000);
  else setTimeout(() => el.remove(), 20000);
  return el;
}

function showPanic(text) {
  if (S.dead) return;
  S.dead = true;
  S.playing = false;
  $('panic-text').textContent = String(text);
  $('panic').hidden = false;
}
window.__aviPanic = (msg) => showPanic(msg);
// A wasm trap anywhere (out of memory, a panic) shows the panic overlay; other page errors a message.
window.addEventListener('error', (e) => {
  if (S.dead) return;
  if (isPanic(e.error)) guard(e.error);
  else message(`Page error: ${e.message}`, 'error');
});
window.addEventListener('unhandledrejection', (e) => {
  if (S.dead) return;
  if (isPanic(e.reason)) guard(e.reason);
  else message(`Page error: ${text(e.reason)}`, 'error');
});

const isPanic = (e) => e instanceof WebAssembly.RuntimeError || (e && /unreachable|RuntimeError/.test(String(e.name || '')));
const text = (e) => (e && e.message ? e.message : String(e));

function guard(e, quiet) {
  if (isPanic(e)) showPanic(`${text(e)}\n\n${lastPanic || ''}`);
  else if (!quiet) message(text(e), 'error');
}

let lastPanic = '';
const origError = console.error;
console.error = (...args) => {
  const t = args.map(String).join(' ');
  if (t.includes('panicked at')) lastPanic = t;
  origError.apply(console, args);
};

// Runs an edit; on success the scene is refreshed (the run restarts), on error the message is shown and nothing changes.
// `quiet` keeps repeated failures of a drag (one per pointer move) out of the messages.
function act(fn, quiet) {
  if (S.dead) return undefined;
  try {
    const r = fn();
    changed();
    return r;
  } catch (e) {
    guard(e, quiet);
    return undefined;
  }
}

// ----- scene state -----

let plots, panels, files, teach, compareUi, timeline, lessons;
let autosaveTimer = null;

function changed() {
  const pg = S.pg;
  S.info = pg.scene_info();
  S.planErrors = pg.plan_errors();
  S.worldEpoch++;
  updateLegend(pg);
  $('map-w').value = S.info.map.width;
  $('map-h').value = S.info.map.height;
  $('map-info').textContent = `${S.info.map.width} × ${S.info.map.height} cells at ${S.info.map.resolution} m · `
    + `${(S.info.map.width * S.info.map.resolution).toFixed(2)} × ${(S.info.map.height * S.info.map.resolution).toFixed(2)} m`;
  $('scene-name').textContent = `${S.info.name}${S.info.description ? ': ' + S.info.description : ''}`;
  teach?.sceneChanged();
  // The menu names the preset only while the scene is that preset, unedited apart from compare mode (Rust says).
  $('preset').value = S.info.preset || '';
  offerDefaults();
  $('undo').disabled = pg.undo_len() === 0;
  $('redo').disabled = pg.redo_len() === 0;
  panels.updateParams();
  panels.updateSelection();
  compareUi.update();
  panels.updateMetrics();
  const planFails = S.planErrors.length;
  const warnings = pg.goal_warnings();
  if (planFails) message(`${planFails} robot${planFails > 1 ? 's have' : ' has'} no path: ${S.planErrors.map((e) => `robot ${e.robot}: ${e.message}`).slice(0, 3).join('; ')}`, 'error', undefined, 'plan');
  else if (warnings.length) message(warnings.map((w) => `Robot ${w.robot}: ${w.message}.`).slice(0, 3).join(' '), 'info', undefined, 'plan');
  else clearTopic('plan');
  clearTimeout(autosaveTimer);
  autosaveTimer = setTimeout(autosave, 300);
}

// A scene made with older defaults replays with them; the offer moves it to this build's in one click.
function offerDefaults() {
  const d = S.pg.defaults_versions();
  $('defaults-offer').hidden = d.scene >= d.current;
  $('defaults-text').textContent = `Made with the defaults of version ${d.scene}, and replayed with them. `
    + `This build's are version ${d.current}: ${d.changes.join('; ')}.`;
}

// Browser storage, which may be blocked (privacy settings) or full: never fatal.
function stored(key) {
  try { return localStorage.getItem(key); } catch (_) { return null; }
}
function store(key, value) {
  try { localStorage.setItem(key, value); return null; } catch (e) { return e; }
}
function unstore(key) {
  try { localStorage.removeItem(key); } catch (_) { /* storage blocked: nothing to remove */ }
}

let autosaveWarned = false;
function autosave() {
  clearTimeout(autosaveTimer);
  autosaveTimer = null;
  if (S.dead) return;
  const e = store(AUTOSAVE_KEY, S.pg.link());
  if (e) {
    // Never leave an older scene behind that a reload would restore as "your last scene".
    unstore(AUTOSAVE_KEY);
    if (!autosaveWarned) message(`Autosave failed (${text(e)}): export the scene as JSON to keep it.`, 'error');
    autosaveWarned = true;
  } else {
    autosaveWarned = false;
  }
}
// Edits made just before the tab closes are saved too.
window.addEventListener('pagehide', () => { if (autosaveTimer) autosave(); });
document.addEventListener('visibilitychange', () => { if (document.visibilityState === 'hidden' && autosaveTimer) autosave(); });

function resetRun() {
  if (S.dead) return;
  S.pg.reset();
  S.worldEpoch++;
}

function setPlaying(on) {
  if (S.dead) return;
  if (on && S.pg.finished()) resetRun();
  const was = S.playing;
  S.playing = on;
  $('play').textContent = on ? '❚❚ Pause' : '▶ Play';
  $('play').classList.toggle('active', on);
  teach?.tick();
  if (was && !on) describeScene();
}

/** Puts the scene in words (Rust's description) into the canvas's live region. */
function describeScene() {
  if (S.dead) return;
  $('view-desc').textContent = S.pg.describe();
}

function setSpeed(v) {
  if (SPEEDS.includes(v)) S.speed = v; // only the menu's speeds (a bad value would stop or race the run)
  const sel = $('speed');
  if ([...sel.options].some((o) => Number(o.value) === S.speed)) sel.value = String(S.speed);
}

// `sel` is {kind: 'robot' | 'dynamic', index} or null; the handle keeps it (the canvas shows it).
function select(sel) {
  try { S.pg.select(sel); } catch (e) { guard(e); }
  panels.updateSelection();
  $('plot-robot').textContent = `(robot ${S.plotRobot()})`;
}

function setBrush(n) {
  S.pg.set_brush(n);
  $('brush').value = n;
  $('brush-out').textContent = n;
}

function setTool(t) {
  if (S.pg.tool() === 'dynamic' && t !== 'dynamic' && inputApi.finishRoute) inputApi.finishRoute();
  S.pg.set_tool(t);
  for (const b of document.querySelectorAll('#tools button')) b.classList.toggle('active', b.dataset.tool === t);
  hint();
}

const HINTS = {
  select: 'Drag a robot (or its start ghost) to move its start, the white handle to turn it, its goal ring to move the goal; drag route points or a red box; drag empty space to pan.',
  wall: 'Paint known walls: the planner sees them and plans around them.',
  unknown: 'Paint unknown obstacles: only the LiDAR sees them, the plan goes straight through.',
  erase: 'Erase walls and unknown obstacles.',
  robot: 'Press at the start and drag to the goal (a click puts the goal 1 m ahead).',
  dynamic: 'Click to place a moving obstacle, then click its route points; Enter or double-click finishes.',
};
function hint(t) {
  $('tool-hint').textContent = t || HINTS[S.pg.tool()] || '';
}

function removeSelected() {
  const sel = S.pg.selection();
  if (!sel) return;
  if (sel.kind === 'robot') act(() => S.pg.remove_robot(sel.index));
  else act(() => S.pg.remove_dynamic(sel.index));
  if (S.routeDraft === sel.index && sel.kind === 'dynamic') S.routeDraft = null;
  select(null);
}

const inputApi = {
  act,
  changed,
  guard,
  select,
  hint,
  message,
  removeSelected,
  refreshSelection: () => { panels.updateSelection(); $('plot-robot').textContent = `(robot ${S.plotRobot()})`; },
  controllerKind: () => $('controller').value,
  compareMetrics: () => compareUi.metrics(),
  toggleRoute(i) {
    if (S.routeDraft === i) S.routeDraft = null;
    else { setTool('dynamic'); S.routeDraft = i; hint('Click to add route points; Enter or double-click finishes.'); }
    panels.updateSelection();
  },
};

// ----- loading -----

function afterLoad() {
  S.pg.select(null);
  S.routeDraft = null;
  changed();
  S.pg.fit_view();
}

// A lesson link (Rust tells) opens the lesson at its step; any other link a scene.
const openLink = (link, quiet) => (avi.is_lesson_link(link) ? lessons.openLink(link) : loadLink(link, quiet));

function loadLink(link, quiet) {
  try {
    S.pg.load_link(link);
    afterLoad();
    return true;
  } catch (e) {
    if (isPanic(e)) guard(e);
    else if (!quiet) guard(new Error(`This link could not be opened: ${text(e)}. The current scene is kept.`));
    return false;
  }
}

// ----- frame loop -----

let last = performance.now();
let acc = 0;
let lastPlots = 0, lastMetrics = 0;
let plotsDue = true, metricsDue = true;

// After a drawn frame: the clock now, the plots and metrics soon (throttled).
function readoutsDue() {
  $('clock').textContent = `t = ${S.pg.time().toFixed(2)} s / ${S.pg.duration()} s`;
  teach?.tick();
  plotsDue = metricsDue = true;
}
const frameStats = { n: 0, work: 0, max: 0, steps: 0, stepMs: 0, renderMs: 0 };

function frame(now) {
  if (S.dead) return;
  const t0 = performance.now();
  try {
    const wall = Math.min(0.1, Math.max(0, (now - last) / 1000));
    last = now;
    const pg = S.pg;
    if (S.strokeDirty) {
      S.strokeDirty = false;
      if (pg.sync()) changed();
    }
    if (S.playing) {
      const dt = pg.dt();
      acc += wall * S.speed;
      let n = Math.floor(acc / dt + 1e-9);
      acc -= n * dt;
      if (n > 0) {
        const s0 = performance.now();
        pg.step(n);
        frameStats.stepMs += performance.now() - s0;
        frameStats.steps += n;
      }
      if (pg.finished()) {
        setPlaying(false);
        const atGoal = (reports) => reports.filter((r) => r.reached_goal).length;
        const pair = pg.compare_pair();
        const outcome = pair
          ? pair.map((c, k) => `${c} ${atGoal(pg.run_reports(k))} of ${pg.robot_count()}`).join(', ') + ' robots at their goals'
          : `${atGoal(pg.reports())} of ${pg.robot_count()} robots at their goals`;
        message(`Run finished at t = ${pg.time().toFixed(2)} s: ${outcome}.`, 'ok');
      }
    }
    // The handle redraws only when something it shows changed (an idle page costs no CPU).
    const r0 = performance.now();
    const drew = pg.render(false);
    frameStats.renderMs += performance.now() - r0;
    if (drew) readoutsDue();
    lessons.frame();
    timeline.update();
    if (plotsDue && now - lastPlots > 100) { plots.draw(); lastPlots = now; plotsDue = false; }
    if (metricsDue && now - lastMetrics > 500) { panels.updateMetrics(); lastMetrics = now; metricsDue = false; }
  } catch (e) {
    guard(e);
    if (S.dead) return;
  }
  const work = performance.now() - t0;
  frameStats.n++;
  frameStats.work += work;
  frameStats.max = Math.max(frameStats.max, work);
  requestAnimationFrame(frame);
}

// ----- wiring -----

function wire() {
  $('play').addEventListener('click', () => setPlaying(!S.playing));
  $('step').addEventListener('click', () => { setPlaying(false); S.pg.step(1); });
  $('reset').addEventListener('click', () => resetRun());
  $('describe').addEventListener('click', () => describeScene());
  $('speed').addEventListener('change', (e) => setSpeed(Number(e.target.value)));
  $('undo').addEventListener('click', () => { if (S.pg.undo()) changed(); });
  $('redo').addEventListener('click', () => { if (S.pg.redo()) changed(); });
  $('upgrade-defaults').addEventListener('click', () => {
    if (act(() => S.pg.upgrade_defaults())) message('The new defaults are in; the parameters this scene changed stay. The run restarts (undo: Ctrl+Z).', 'ok', undefined, 'defaults');
  });
  $('copy-link').addEventListener('click', () => files.copyLink());
  for (const b of document.querySelectorAll('#tools button')) b.addEventListener('click', () => setTool(b.dataset.tool));
  $('brush').addEventListener('input', (e) => setBrush(Number(e.target.value)));
  $('resize').addEventListener('click', () => {
    const w = Number($('map-w').value), h = Number($('map-h').value);
    if (!Number.isInteger(w) || !Number.isInteger(h) || w < 1 || h < 1) { message('Map size: whole numbers of cells, at least 1', 'error'); return; }
    act(() => S.pg.resize(w, h));
    S.pg.fit_view();
  });
  $('clear-map').addEventListener('click', () => act(() => S.pg.clear_map()));
  $('fit').addEventListener('click', () => S.pg.fit_view());
  $('open-map').addEventListener('click', () => $('map-file').click());
  $('map-file').addEventListener('change', (e) => { files.openFiles(e.target.files); e.target.value = ''; });
  $('import-json').addEventListener('click', () => $('json-file').click());
  $('json-file').addEventListener('change', (e) => { files.openFiles(e.target.files); e.target.value = ''; });
  $('export-json').addEventListener('click', () => files.download(`${files.safeName()}.json`, new Blob([S.pg.to_json()], { type: 'application/json' })));
  $('export-csv').addEventListener('click', () => files.download(`${files.safeName()}-telemetry.csv`, new Blob([S.pg.telemetry_csv()], { type: 'text/csv' })));
  $('export-png').addEventListener('click', () => $('view').toBlob((b) => files.download(`${files.safeName()}.png`, b), 'image/png'));
  $('ctrl-all').addEventListener('click', () => act(() => S.pg.set_controller(-1, $('controller').value)));
  $('ctrl-one').addEventListener('click', () => {
    const sel = S.pg.selection();
    if (!sel || sel.kind !== 'robot') { message('Select a robot first (Select tool, click a robot).', 'info'); return; }
    act(() => S.pg.set_controller(sel.index, $('controller').value));
  });
  $('panic-reload').addEventListener('click', () => location.reload());

  const presetSel = $('preset');
  presetSel.add(new Option('(custom scene)', ''));
  for (const name of avi.preset_names()) presetSel.add(new Option(name, name));
  presetSel.addEventListener('change', () => {
    if (!presetSel.value) return;
    try {
      S.pg.load_preset(presetSel.value);
      afterLoad();
      if (!S.reducedMotion) setPlaying(true);
    } catch (e) { guard(e); }
  });

  const stage = $('stage');
  let depth = 0;
  stage.addEventListener('dragenter', (e) => { e.preventDefault(); depth++; $('drop').hidden = false; });
  stage.addEventListener('dragover', (e) => e.preventDefault());
  stage.addEventListener('dragleave', () => { if (--depth <= 0) { depth = 0; $('drop').hidden = true; } });
  stage.addEventListener('drop', (e) => {
    e.preventDefault();
    depth = 0;
    $('drop').hidden = true;
    files.openFiles(e.dataTransfer.files);
  });

  window.addEventListener('hashchange', () => {
    const h = location.hash.slice(1);
    if (!h) return;
    const ok = openLink(h);
    // Consumed either way, as at load: the same link opened again is a change again (and gets its message again).
    history.replaceState(null, '', location.pathname + location.search);
    if (ok && !S.reducedMotion) setPlaying(true);
  });

  window.addEventListener('keydown', (e) => {
    const tag = (e.target && e.target.tagName) || '';
    if (['INPUT', 'SELECT', 'TEXTAREA'].includes(tag)) return;
    const k = e.key;
    const mod = e.ctrlKey || e.metaKey;
    if (mod && (k === 'z' || k === 'Z')) { e.preventDefault(); if (e.shiftKey ? S.pg.redo() : S.pg.undo()) changed(); return; }
    if (mod && (k === 'y' || k === 'Y')) { e.preventDefault(); if (S.pg.redo()) changed(); return; }
    // Alt+arrows are the browser's history keys, Alt+letters its menus.
    if (mod || e.altKey) return;
    // Esc that closes the guide or leaves the presenter view does only that (teach.js handles it).
    if (k === 'Escape' && teach && (teach.guide.shown() || teach.presenting())) return;
    const tools = { v: 'select', w: 'wall', u: 'unknown', e: 'erase', a: 'robot', o: 'dynamic' };
    if (k === ' ') { e.preventDefault(); setPlaying(!S.playing); }
    else if (k === 'n' || k === 'N') { setPlaying(false); S.pg.step(1); }
    else if (k === 'r' || k === 'R') resetRun();
    else if (k === 'ArrowLeft') { e.preventDefault(); timeline.back(); }
    else if (k === 'ArrowRight') { e.preventDefault(); timeline.forward(); }
    else if (k === 'c' || k === 'C') compareUi.toggle();
    else if (k === '+' || k === '=') setSpeed(SPEEDS[Math.min(SPEEDS.length - 1, SPEEDS.indexOf(S.speed) + 1)] || 1);
    else if (k === '-' || k === '_') setSpeed(SPEEDS[Math.max(0, SPEEDS.indexOf(S.speed) - 1)] || 1);
    else if (tools[k.toLowerCase()]) setTool(tools[k.toLowerCase()]);
    else if (k === '[') setBrush(Math.max(Number($('brush').min), S.pg.brush() - 1));
    else if (k === ']') setBrush(Math.min(Number($('brush').max), S.pg.brush() + 1));
    else if (k === 'Delete' || k === 'Backspace') removeSelected();
    else if (k === 'f' || k === 'F') S.pg.fit_view();
    else if (k === 'l' || k === 'L') files.copyLink();
    else if (k === 'd' || k === 'D') describeScene();
    else if (k === 'Enter' || k === 'Escape') { if (inputApi.finishRoute) inputApi.finishRoute(); if (k === 'Escape') select(null); }
  });

  new ResizeObserver(() => S.pg.resize_view()).observe($('stage'));
  window.matchMedia(`(resolution: ${window.devicePixelRatio}dppx)`).addEventListener?.('change', () => S.pg.resize_view());
}

// ----- boot -----

async function boot() {
  try {
    await init();
    S.pg = new avi.Playground();
  } catch (e) {
    showPanic(`The simulation could not start: ${text(e)}`);
    return;
  }
  try {
    S.pg.attach_canvas($('view'));
  } catch (e) {
    showPanic(`The canvas could not be set up: ${text(e)}`);
    return;
  }
  S.names = loadVocabulary(avi);
  attachLegendToggle();
  S.info = S.pg.scene_info();
  updateLegend(S.pg);
  // The layer badges' legend: names and colours from the core.
  for (const [name, color] of S.pg.layer_legend()) {
    const dot = document.createElement('i');
    dot.className = `sw badge badge-${name}`; // its shape, as on the canvas (style.css)
    dot.style.background = color;
    $('legend-layer').append(' ', dot, name);
  }
  panels = createPanels(S, avi, inputApi);
  compareUi = createCompare(S, inputApi);
  timeline = createTimeline(S, { pause: () => setPlaying(false), shown: readoutsDue, guard });
  plots = createPlots(S, avi, $('plots-section'), { download: (n, b) => files.download(n, b), safeName: () => files.safeName(), guard });
  attachInput($('view'), S, inputApi);
  attachKeys($('view'), S, inputApi);
  files = createFiles({ S, avi, message, guard, afterLoad, openLesson: (f) => lessons.openFile(f) });
  wire();
  S.pg.resize_view();
  teach = createTeach({ S, avi, message, guard, files, stored, store, setPlaying, resetRun });
  // The presenter view names compare mode's two controllers (or the scene's own when it is off).
  teach.setNames(() => S.pg.compare_pair());
  lessons = createLessons({ S, avi, message, guard, afterLoad, files, setPlaying, stored, store, unstore });

  // Link first, then the autosave, then the default preset (already open).
  const hash = location.hash.slice(1);
  let source = 'default';
  const saved = stored(AUTOSAVE_KEY);
  if (hash) {
    if (openLink(hash)) {
      source = 'link';
      // The link's scene will be autosaved over the user's own: keep that one aside.
      if (saved) store(PREVIOUS_KEY, saved);
    }
    history.replaceState(null, '', location.pathname + location.search);
  }
  if (source === 'default' && saved) {
    if (loadLink(saved, true)) source = 'autosave';
    else {
      // Kept, not overwritten: a later build may read it, and it can be downloaded.
      store(UNREADABLE_KEY, saved);
      message('The autosaved scene could not be restored (it is kept aside in this browser\'s storage); opened the paper\'s simulation 1.', 'error');
    }
  }
  S.pg.end_stroke();
  afterLoad();
  select(null);
  setTool('select');
  if (source === 'autosave') message('Restored your last scene (autosaved in this browser).', 'info');
  lessons.resume(source === 'autosave');
  if (source === 'link' && stored(PREVIOUS_KEY)) {
    const back = document.createElement('button');
    back.textContent = 'Reopen my previous scene';
    back.addEventListener('click', () => {
      const prev = stored(PREVIOUS_KEY);
      if (prev && loadLink(prev)) message('Reopened your previous scene (the link\'s scene is one undo away).', 'ok');
    });
    message('Opened the shared link. Your own last scene is kept.', 'info', back);
  }
  // With prefers-reduced-motion the page opens paused (the Play button says how to start) and nothing pulses.
  const still = window.matchMedia('(prefers-reduced-motion: reduce)');
  S.reducedMotion = still.matches;
  S.pg.set_reduced_motion(still.matches);
  still.addEventListener?.('change', (e) => { S.reducedMotion = e.matches; S.pg.set_reduced_motion(e.matches); S.pg.render(true); });
  if (still.matches) message('Paused, as your system asks for reduced motion: press ▶ Play (or Space) to run.', 'info');
  else setPlaying(true);
  window.__avi = {
    S,
    avi,
    get pg() { return S.pg; },
    source,
    play: () => setPlaying(true),
    pause: () => setPlaying(false),
    setSpeed: (v) => { S.speed = v; },
    stepN: (n) => { S.pg.step(n); S.pg.render(true); readoutsDue(); panels.updateMetrics(); return S.pg.time(); },
    positions: () => Array.from(S.pg.poses()),
    link: () => files.linkUrl(),
    copyLink: () => files.copyLink(),
    openFiles: (f) => files.openFiles(f),
    loadJson: (t) => { S.pg.load_json(t); afterLoad(); },
    frameStats,
    resetFrameStats: () => Object.assign(frameStats, { n: 0, work: 0, max: 0, steps: 0, stepMs: 0, renderMs: 0 }),
    redraw: () => S.pg.render(true),
    select: (sel) => select(sel),
    toScreen: (x, y) => S.pg.to_screen(x, y),
    reset: () => resetRun(),
    fit: () => S.pg.fit_view(),
    teach,
    lessons,
    compare: compareUi,
    timeline,
    plots,
    ready: true,
  };
  describeScene();
  requestAnimationFrame((t) => { last = t; frame(t); });
}

boot();
