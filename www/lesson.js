// Lessons on the page: the lesson bar (step k of n, back and next, the
// step's text, the task and its check, the reveal once it passes), the
// lesson menu and files, lesson links and the teacher's builder. Everything a
// lesson is and decides lives in Rust (`pg.lesson(command)`, the handle's
// `lesson::session`); this module only makes DOM. Texts arrive parsed into
// spans and become text nodes: nothing from a lesson file is ever HTML.

const $ = (id) => document.getElementById(id);
const text = (e) => (e && e.message ? e.message : String(e));
/** The element each markup style becomes (the style names are Rust's `markup::Span`). */
const TAGS = { plain: null, em: 'em', strong: 'strong', code: 'code' };
/** What the check's state reads as, besides its colour. */
const STATE_WORDS = { pending: 'Not yet', passed: 'Passed ✓', statement: 'Statement' };
/** Browser-storage keys: the teacher's draft (lesson JSON) and the lesson open (its link), kept over a reload. */
export const DRAFT_KEY = 'avi-playground.lesson-draft.v1';
export const OPEN_KEY = 'avi-playground.lesson-open.v1';
/** The commands that change the draft (after them the draft is saved). */
const DRAFT_EDITS = ['add_step', 'remove_step', 'set_title', 'clear_draft'];

/** Fills `box` with the paragraphs of parsed markup `paragraphs` (text nodes only). */
export function renderMarkup(box, paragraphs) {
  box.replaceChildren();
  for (const spans of paragraphs || []) {
    const p = document.createElement('p');
    for (const s of spans) {
      const tag = TAGS[s.style];
      if (tag) {
        const el = document.createElement(tag);
        el.textContent = s.text;
        p.append(el);
      } else {
        p.append(document.createTextNode(s.text));
      }
    }
    box.append(p);
  }
}

/**
 * Wires the lessons. `app` gives: S, avi, message, guard, afterLoad, files
 * (download), setPlaying, stored / store / unstore (browser storage).
 * Returns {openLink, frame, resume, reply, ...} for app.js and the tests.
 */
export function createLessons(app) {
  const { S, avi, message } = app;
  const catalog = avi.lesson_catalog();
  let last = null; // the last reply: {bar, draft, note, export}

  function run(command, quiet) {
    try {
      const r = S.pg.lesson(command);
      show(r);
      if (r.note) message(r.note, 'info', undefined, 'lesson');
      if (DRAFT_EDITS.includes(command.op)) saveDraft(r);
      if (r.bar) app.store(OPEN_KEY, r.bar.link);
      else app.unstore(OPEN_KEY);
      return r;
    } catch (e) {
      if (!quiet) app.guard(e);
      else throw e;
      return null;
    }
  }

  // A command that opens a step: the scene is loaded; the run waits for Play.
  function openStep(command, quiet) {
    const r = run(command, quiet);
    if (r && r.bar) {
      app.afterLoad();
      app.setPlaying(false);
      const b = r.bar;
      $('lesson-live').textContent = `${b.lesson}, step ${b.step + 1} of ${b.of}: ${b.title}.`;
    }
    return r;
  }

  // ----- kept over a reload -----
  function saveDraft(r) {
    if (!r.draft.steps.length) { app.unstore(DRAFT_KEY); return; }
    const e = app.store(DRAFT_KEY, S.pg.lesson({ op: 'export' }).export.json);
    if (e) message(`The lesson being built could not be kept in this browser (${text(e)}): export its JSON to keep it.`, 'error', undefined, 'lesson-build');
  }
  function restoreDraft() {
    const draft = app.stored(DRAFT_KEY);
    if (!draft) return;
    try { show(S.pg.lesson({ op: 'load_draft', text: draft })); } catch (e) { message(`The lesson being built could not be restored (it stays in this browser's storage): ${text(e)}`, 'error', undefined, 'lesson-build'); }
  }
  /**
   * At load: with `on` (the page reopened its autosaved scene) the lesson
   * that was open comes back at its step, over that scene; otherwise (a link,
   * the default scene) it is forgotten.
   */
  function resume(on) {
    const open = app.stored(OPEN_KEY);
    if (!open) return;
    if (on) {
      try { show(S.pg.lesson({ op: 'resume', fragment: open })); return; } catch (_) { /* a lesson this build no longer has */ }
    }
    if (!last.bar) app.unstore(OPEN_KEY);
  }

  // ----- the bar -----
  function show(r) {
    const before = last && last.bar;
    last = r;
    const bar = r.bar;
    $('lesson-bar').hidden = !bar;
    $('lesson-menu').value = '';
    renderDraft(r.draft);
    if (!bar) return;
    $('lesson-title').textContent = bar.lesson;
    $('lesson-progress').textContent = `step ${bar.step + 1} of ${bar.of}`;
    $('lesson-step-title').textContent = bar.title;
    renderMarkup($('lesson-text'), bar.text);
    $('lesson-back').disabled = bar.step === 0;
    $('lesson-next').disabled = bar.step + 1 >= bar.of;
    const task = bar.task;
    $('lesson-task').hidden = !task;
    if (!task) return;
    renderMarkup($('lesson-task-text'), task.text);
    const state = bar.check_state;
    const check = $('lesson-check');
    check.dataset.state = state;
    $('lesson-check-state').textContent = STATE_WORDS[state];
    $('lesson-check-what').textContent = state === 'statement' ? `${task.check}: this holds as the step opens, with nothing done.` : `Check: ${task.check}.`;
    $('lesson-missing').textContent = task.missing ? `Still missing: ${task.missing}.` : '';
    $('lesson-missing').hidden = !task.missing;
    renderMarkup($('lesson-reveal'), task.reveal);
    $('lesson-reveal').hidden = !task.reveal.length;
    const same = before && before.step === bar.step && before.lesson === bar.lesson;
    if (same && before.task && !before.task.passed && task.passed) check.classList.add('just-passed');
    else if (!same) check.classList.remove('just-passed');
  }

  /** Puts the check's verdict and the scene in words into the lesson's live region. */
  function announce(bar) {
    const t = bar.task;
    if (!t) return;
    const verdict = bar.check_state === 'passed' ? `Check passed: ${t.check}.`
      : bar.check_state === 'statement' ? `${t.check}: a statement, it holds as the step opens.`
        : `Check not passed yet: ${t.missing || t.check}.`;
    $('lesson-live').textContent = `${verdict} ${S.pg.describe()}`;
  }

  // Every frame while a lesson is open: a run that has just finished is recorded and checked in Rust.
  function frame() {
    if (!last || !last.bar) return;
    const bar = S.pg.lesson_record();
    if (!bar) return;
    show({ ...last, bar, note: null, export: null });
    announce(bar);
  }

  function openLink(fragment) {
    try {
      openStep({ op: 'open_link', fragment }, true);
      return true;
    } catch (e) {
      if (e instanceof WebAssembly.RuntimeError) app.guard(e);
      else message(`This lesson link could not be opened: ${text(e)}. The current scene and lesson are kept.`, 'error');
      return false;
    }
  }

  async function shareLink(fragment, ok, what) {
    const url = `${location.origin}${location.pathname}#${fragment}`;
    let copied = false;
    try { await navigator.clipboard.writeText(url); copied = true; } catch (_) { /* no clipboard: the field below */ }
    const input = document.createElement('input');
    input.readOnly = true;
    input.value = url;
    input.setAttribute('aria-label', `Link to ${what}`);
    input.addEventListener('focus', () => input.select());
    const note = ok ? `${copied ? 'Link copied' : 'Copy this link'} (${url.length} characters): it opens ${what}.`
      : `The link is ${url.length} characters: too long to share reliably (a big inline scene). Export the lesson's JSON instead.`;
    message(note, ok ? 'ok' : 'error', input, 'lesson-link');
    return url;
  }

  // ----- the menu, files, the bar's buttons -----
  const menu = $('lesson-menu');
  menu.add(new Option('(choose a lesson)', ''));
  for (const l of catalog.lessons) menu.add(new Option(`${l.title} (${l.steps} steps)`, l.name));
  menu.addEventListener('change', () => { if (menu.value) openStep({ op: 'open', name: menu.value, step: 0 }); });
  $('lesson-open-file').addEventListener('click', () => $('lesson-file').click());
  $('lesson-file').addEventListener('change', async (e) => {
    const f = e.target.files[0];
    e.target.value = '';
    if (f) await openFile(f);
  });
  async function openFile(f) {
    try {
      openStep({ op: 'open_file', text: await f.text() }, true);
      message(`Opened the lesson ${f.name}.`, 'ok', undefined, 'lesson');
    } catch (e) {
      if (e instanceof WebAssembly.RuntimeError) app.guard(e);
      else message(`${f.name}: ${text(e)}. The current scene and lesson are kept.`, 'error', undefined, 'lesson');
    }
  }
  // Back and Next; at either end the focus moves to the other (a disabled button cannot keep it).
  function nav(by, other) {
    openStep({ op: 'go', step: last.bar.step + by });
    if (document.activeElement && document.activeElement.disabled) $(other).focus();
  }
  $('lesson-back').addEventListener('click', () => nav(-1, 'lesson-next'));
  $('lesson-next').addEventListener('click', () => nav(1, 'lesson-back'));
  $('lesson-close').addEventListener('click', () => { run({ op: 'close' }); menu.focus(); });
  $('lesson-link').addEventListener('click', () => shareLink(last.bar.link, last.bar.link_ok, 'this lesson at this step'));

  // ----- the builder -----
  const kindSel = $('build-check');
  kindSel.add(new Option('no task (text only)', ''));
  for (const k of catalog.checks) kindSel.add(new Option(k.label, k.kind));
  const keepBox = $('build-keep');
  for (const part of catalog.parts) {
    const label = document.createElement('label');
    const box = document.createElement('input');
    box.type = 'checkbox';
    box.value = part;
    label.append(box, ` ${part}`);
    keepBox.append(label);
  }
  function fieldsOf(kind) {
    return (catalog.checks.find((k) => k.kind === kind) || { fields: [] }).fields;
  }
  function renderFields() {
    const box = $('build-fields');
    box.replaceChildren();
    const kind = kindSel.value;
    $('build-task').hidden = !kind;
    for (const f of fieldsOf(kind)) {
      const label = document.createElement('label');
      label.className = 'row';
      label.append(`${f.label}${f.optional ? ' (optional)' : ''} `);
      let input;
      if (f.kind === 'controller') {
        input = document.createElement('select');
        if (f.optional) input.add(new Option('(any)', ''));
        for (const c of catalog.controllers) input.add(new Option(c, c));
      } else {
        input = document.createElement('input');
        input.type = 'number';
        input.min = '0';
        input.step = f.kind === 'robot' ? '1' : '0.01';
        if (f.kind === 'robot') input.value = '0';
      }
      input.dataset.field = f.name;
      input.dataset.kind = f.kind;
      label.append(input);
      box.append(label);
    }
  }
  kindSel.addEventListener('change', renderFields);
  renderFields();

  // The step the form describes, as Rust's `builder::StepDraft` reads it.
  function stepFromForm() {
    const step = { title: $('build-step-title').value, text: $('build-text').value };
    const kind = kindSel.value;
    if (!kind) return step;
    const check = { kind };
    for (const input of $('build-fields').querySelectorAll('[data-field]')) {
      if (input.value === '') continue;
      check[input.dataset.field] = input.dataset.kind === 'controller' ? input.value : Number(input.value);
    }
    const keep = [...keepBox.querySelectorAll('input:checked')].map((b) => b.value);
    step.task = { text: $('build-task-text').value, check, keep, reveal: $('build-reveal').value };
    return step;
  }

  function renderDraft(d) {
    $('build-title').value = document.activeElement === $('build-title') ? $('build-title').value : d.title;
    const list = $('build-steps');
    list.replaceChildren();
    d.steps.forEach(([title, check], k) => {
      const li = document.createElement('li');
      li.append(`${title}${check ? ` (check: ${check})` : ''} `);
      const rm = document.createElement('button');
      rm.type = 'button';
      rm.textContent = 'Remove';
      rm.setAttribute('aria-label', `Remove step ${k + 1}, ${title}`);
      rm.addEventListener('click', () => run({ op: 'remove_step', step: k }));
      li.append(rm);
      list.append(li);
    });
    $('build-count').textContent = d.steps.length ? `${d.steps.length} step${d.steps.length > 1 ? 's' : ''}` : 'no steps yet';
    for (const id of ['build-try', 'build-export', 'build-share', 'build-clear']) $(id).disabled = !d.steps.length;
  }

  $('build-title').addEventListener('change', (e) => run({ op: 'set_title', title: e.target.value }));
  $('build-add').addEventListener('click', () => {
    const r = run({ op: 'add_step', step: stepFromForm() });
    if (r) {
      message(`Added the scene as step ${r.draft.steps.length}.`, 'ok', undefined, 'lesson-build');
      for (const id of ['build-step-title', 'build-text', 'build-task-text', 'build-reveal']) $(id).value = '';
    }
  });
  $('build-try').addEventListener('click', () => openStep({ op: 'try' }));
  $('build-clear').addEventListener('click', () => run({ op: 'clear_draft' }));
  const exported = () => run({ op: 'export' });
  $('build-export').addEventListener('click', () => {
    const r = exported();
    if (!r) return;
    const name = (r.draft.title || 'lesson').replace(/[^\w.-]+/g, '_');
    app.files.download(`${name}.lesson.json`, new Blob([r.export.json], { type: 'application/json' }));
  });
  $('build-share').addEventListener('click', () => {
    const r = exported();
    if (r) shareLink(r.export.link, r.export.link_ok, 'the lesson you built');
  });

  show(S.pg.lesson({ op: 'show' }));
  restoreDraft();
  // The bar's height, for the presenter view's plots to fit beside it (style.css --lesson-h).
  new ResizeObserver(() => {
    const h = $('lesson-bar').hidden ? 0 : $('lesson-bar').offsetHeight;
    document.body.style.setProperty('--lesson-h', `${h}px`);
  }).observe($('lesson-bar'));

  return {
    openLink,
    openFile,
    frame,
    resume,
    reply: () => last,
    command: (c) => run(c, true),
    open: (name, step = 0) => openStep({ op: 'open', name, step }, true),
    go: (step) => openStep({ op: 'go', step }, true),
    solution: (k) => openStep({ op: 'solution', run: k }, true),
    catalog,
  };
}
