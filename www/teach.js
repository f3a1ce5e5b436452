// Teaching aids: whose forces the canvas shows, the first-use guide, the
// preset's line "what to look for", the presenter view and clip recording.
// The forces and the presenter view's larger lines and text are drawn by
// the handle in Rust; this module owns their DOM controls, keys and state.

const $ = (id) => document.getElementById(id);

/** Browser-storage key that remembers the guide was seen. */
export const GUIDE_KEY = 'avi-playground.guide.v1';
/** Query parameter that opens the page in the presenter view (`?present`). */
export const PRESENT_PARAM = 'present';
/** WebM types tried for recording, best first. */
const WEBM_TYPES = ['video/webm;codecs=vp9', 'video/webm;codecs=vp8', 'video/webm'];
/** Frames per second of a recorded clip. */
const CLIP_FPS = 30;

const clock = (s) => `${Math.floor(s / 60)}:${String(Math.floor(s % 60)).padStart(2, '0')}`;

/** The WebM type this browser can record the canvas in, or null (with why, in `why`). */
export function webmSupport() {
  if (typeof MediaRecorder === 'undefined') return { type: null, why: 'this browser has no MediaRecorder' };
  if (typeof HTMLCanvasElement.prototype.captureStream !== 'function') return { type: null, why: 'this browser cannot stream a canvas (no captureStream)' };
  const type = WEBM_TYPES.find((t) => MediaRecorder.isTypeSupported(t));
  return type ? { type, why: null } : { type: null, why: 'this browser cannot record WebM video' };
}

/**
 * Wires the teaching controls. `app` gives: S, avi, message, guard, files
 * (download, safeName), stored / store (browser storage), setPlaying, resetRun.
 * Returns {sceneChanged, tick, setNames, present, guide, recording}.
 */
export function createTeach(app) {
  const { S, message, files } = app;
  // Controller names for the presenter header: a function returning a list
  // (compare mode's pair) or null (then the scene's controllers).
  let namesSource = () => null;

  // ----- forces -----
  const forceButtons = [...document.querySelectorAll('#forces button[data-forces]')];
  function setForces(view) {
    try { S.pg.set_forces(view); } catch (e) { app.guard(e); return; }
    for (const b of forceButtons) {
      const on = b.dataset.forces === view;
      b.classList.toggle('active', on);
      b.setAttribute('aria-checked', String(on));
    }
  }
  for (const b of forceButtons) b.addEventListener('click', () => setForces(b.dataset.forces));
  setForces(S.pg.forces());

  // ----- the guide -----
  const guideBox = $('guide');
  let guideReturn = null;
  function openGuide() {
    guideReturn = document.activeElement;
    guideBox.hidden = false;
    $('guide-close').focus();
  }
  function closeGuide() {
    if (guideBox.hidden) return;
    guideBox.hidden = true;
    const e = app.store(GUIDE_KEY, 'seen');
    if (e) message(`The guide will show again next time: this browser's storage is blocked (${e.message || e}).`, 'info');
    if (guideReturn && guideReturn.focus) guideReturn.focus();
  }
  $('guide-open').addEventListener('click', openGuide);
  $('guide-close').addEventListener('click', closeGuide);
  $('guide-x').addEventListener('click', closeGuide);
  guideBox.addEventListener('click', (e) => { if (e.target === guideBox) closeGuide(); });

  // ----- what to look for -----
  function lookFor() {
    const name = S.info && S.info.name;
    return name ? app.avi.preset_look_for(name) : undefined;
  }

  // ----- presenter view -----
  let presenting = false;
  function sceneNames() {
    const seen = [];
    for (const r of S.info ? S.info.robots : []) if (!seen.includes(r.controller)) seen.push(r.controller);
    return seen;
  }
  function showNames() {
    const pair = namesSource();
    const names = pair && pair.length ? pair : sceneNames();
    const box = $('pres-names');
    box.replaceChildren();
    names.forEach((n, k) => {
      if (k > 0) {
        const sep = document.createElement('span');
        sep.className = 'pres-sep';
        sep.textContent = pair && pair.length ? 'vs' : '+';
        box.append(sep);
      }
      const s = document.createElement('span');
      s.className = 'pres-name';
      s.textContent = S.names.label(n); // the core's name of the controller
      box.append(s);
    });
    if (!names.length) box.textContent = 'no robots';
  }
  function zoom() {
    // 1.6 on a 1280 x 720 projector; never below 1.25 nor above 2.5.
    return Math.min(2.5, Math.max(1.25, Math.min(window.innerWidth / 800, window.innerHeight / 450)));
  }
  function present(on) {
    on = !!on;
    if (on === presenting) return;
    presenting = on;
    document.body.classList.toggle('presenting', on);
    $('presenter-bar').hidden = !on;
    $('present').classList.toggle('active', on);
    $('present').setAttribute('aria-pressed', String(on));
    // Larger text in the plots; less where they sit three abreast under the canvas (narrow screens).
    S.plotScale = on ? (window.innerWidth > 820 ? 1.4 : 1.15) : 1;
    try { S.pg.set_presentation_zoom(on ? zoom() : 1); } catch (e) { app.guard(e); }
    if (on) { sceneChanged(); tick(); }
    // The layout changed: size the canvas to its new box now (the observer follows too).
    S.pg.resize_view();
    S.pg.fit_view();
  }
  window.addEventListener('resize', () => {
    if (!presenting) return;
    try { S.pg.set_presentation_zoom(zoom()); } catch (e) { app.guard(e); }
  });
  $('present').addEventListener('click', () => present(!presenting));
  $('pres-exit').addEventListener('click', () => present(false));
  $('pres-play').addEventListener('click', () => app.setPlaying(!S.playing));
  $('pres-reset').addEventListener('click', () => app.resetRun());

  function sceneChanged() {
    const line = lookFor();
    for (const id of ['look-for', 'pres-look']) {
      const el = $(id);
      el.textContent = line ? `What to look for: ${line}` : '';
      el.title = line || '';
      el.hidden = !line;
    }
    if (presenting) showNames();
  }

  function tick() {
    if (!presenting) return;
    $('pres-time').textContent = `t = ${S.pg.time().toFixed(1)} s`;
    $('pres-play').textContent = S.playing ? '❚❚ Pause' : '▶ Play';
  }

  // ----- recording -----
  const rec = { recorder: null, started: 0, timer: null, chunks: [], stream: null };
  const recButtons = [$('record'), $('pres-record')];
  function showRecording(on) {
    for (const b of recButtons) {
      b.classList.toggle('recording', on);
      b.setAttribute('aria-pressed', String(on));
      b.querySelector('.rec-label').textContent = on ? `Stop ${clock((performance.now() - rec.started) / 1000)}` : 'Record';
      b.title = on ? 'Stop recording and download the clip' : 'Record what the canvas shows as a WebM video';
    }
  }
  function startRecording() {
    const { type, why } = webmSupport();
    if (!type) { message(`Recording is not available: ${why}. Export a Canvas PNG instead, or use a recent Chrome, Edge or Firefox.`, 'error'); return; }
    let recorder;
    try {
      rec.stream = $('view').captureStream(CLIP_FPS);
      recorder = new MediaRecorder(rec.stream, { mimeType: type, videoBitsPerSecond: 4_000_000 });
    } catch (e) {
      message(`Recording could not start: ${e.message || e}`, 'error');
      return;
    }
    rec.chunks = [];
    rec.recorder = recorder;
    recorder.addEventListener('dataavailable', (e) => { if (e.data && e.data.size) rec.chunks.push(e.data); });
    recorder.addEventListener('error', (e) => message(`Recording failed: ${(e.error && e.error.message) || 'the recorder stopped'}`, 'error'));
    recorder.addEventListener('stop', () => {
      const seconds = (performance.now() - rec.started) / 1000;
      for (const t of rec.stream.getTracks()) t.stop();
      const blob = new Blob(rec.chunks, { type: 'video/webm' });
      rec.recorder = null;
      rec.chunks = [];
      if (!blob.size) { message('The clip came out empty: nothing was drawn while recording. Play the run while recording.', 'error'); return; }
      const name = `${files.safeName()}.webm`;
      rec.last = blob;
      files.download(name, blob);
      message(`Saved ${name}: ${seconds.toFixed(1)} s of video, ${(blob.size / 1024).toFixed(0)} KB.`, 'ok');
    });
    recorder.start(250);
    rec.started = performance.now();
    S.pg.render(true); // the first frame, even while paused
    rec.timer = setInterval(() => showRecording(true), 250);
    showRecording(true);
  }
  function stopRecording() {
    if (!rec.recorder) return;
    clearInterval(rec.timer);
    showRecording(false);
    rec.recorder.stop();
  }
  for (const b of recButtons) b.addEventListener('click', () => (rec.recorder ? stopRecording() : startRecording()));

  // ----- keys: P presenter view, ? guide, Esc leaves either -----
  window.addEventListener('keydown', (e) => {
    const tag = (e.target && e.target.tagName) || '';
    if (['INPUT', 'SELECT', 'TEXTAREA'].includes(tag) || e.ctrlKey || e.metaKey || e.altKey) return;
    if (e.key === 'Escape') {
      if (!guideBox.hidden) closeGuide();
      else if (presenting) present(false);
    } else if (!guideBox.hidden) {
      // A modal: the page's keys wait until it is closed (Tab still moves the focus).
      if (e.key === 'Tab') return;
      e.stopImmediatePropagation();
      if (e.key === 'Enter' || e.key === ' ') { e.preventDefault(); closeGuide(); }
    } else if (e.key === 'p' || e.key === 'P') present(!presenting);
    else if (e.key === '?') openGuide();
  }, true);

  // First visit (and not straight into the presenter view): the guide.
  const params = new URLSearchParams(location.search);
  if (params.has(PRESENT_PARAM)) present(true);
  else if (app.stored(GUIDE_KEY) !== 'seen') openGuide();
  sceneChanged();

  return {
    sceneChanged,
    tick,
    setNames(fn) { namesSource = typeof fn === 'function' ? fn : () => null; if (presenting) showNames(); },
    present,
    presenting: () => presenting,
    guide: { open: openGuide, close: closeGuide, shown: () => !guideBox.hidden },
    recording: () => !!rec.recorder,
    lastClip: () => rec.last || null,
    setForces,
  };
}
