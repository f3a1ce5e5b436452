// Side panels: the parameter panel (generated from the core's PARAM_TABLE,
// grouped by its `group` field, validated by the core as typed; the remedies
// beyond the paper in a section of their own with their notes and one switch),
// the selection panel and the metrics table. Every value comes from the handle
// as a typed object.

const $ = (id) => document.getElementById(id);
// A parameter value as short as it is exact to 3 decimals (1.884955… as 1.885, 0.5 as 0.5).
const shortNum = (v) => (v === null || v === undefined ? '–' : String(Number(Number(v).toFixed(3))));
// A colour swatch; its colour set through the CSSOM (the page's CSP allows no style attributes in markup).
const swatch = (color) => {
  const s = document.createElement('span');
  s.className = 'swatch';
  s.style.background = color;
  return s;
};
const fmt = (v, d = 3) => (v === null || v === undefined ? '–' : Number.isFinite(v) ? v.toFixed(d) : '∞');

// One validated number field: `check(value)` throws a readable error; `apply(value)` commits.
function numberField(container, { id, label, title, value, check, apply }) {
  const lab = document.createElement('label');
  lab.htmlFor = id;
  lab.textContent = label;
  if (title) lab.title = title;
  const input = document.createElement('input');
  input.type = 'number';
  input.step = 'any';
  input.id = id;
  input.value = value;
  const err = document.createElement('div');
  err.className = 'err';
  err.hidden = true;
  container.append(lab, input, err);
  const validate = () => {
    const text = input.value.trim();
    const v = Number(text);
    let msg = null;
    if (text === '' || !Number.isFinite(v)) msg = `${label}: not a number${text ? ` ("${input.value}")` : ''}`;
    else {
      try { check(v); } catch (e) { msg = e && e.message ? e.message : String(e); }
    }
    input.classList.toggle('bad', !!msg);
    err.hidden = !msg;
    err.textContent = msg || '';
    return msg ? null : v;
  };
  input.addEventListener('input', validate);
  input.addEventListener('change', () => {
    const v = validate();
    if (v !== null) apply(v);
  });
  input.addEventListener('keydown', (e) => e.stopPropagation());
  return { input, set(v) { if (document.activeElement !== input && !input.classList.contains('bad')) input.value = v; } };
}

export function createPanels(S, avi, api) {
  // The parameter groups' titles in panel order, the controllers and the route modes: the core's names.
  const V = S.names;
  const BEYOND = V.beyond_group;
  const GROUP_TITLES = Object.fromEntries(V.param_groups.map((g) => [g.name, g.label]));
  // A validated number field for one PARAM_TABLE row.
  const paramField = (container, p) => numberField(container, {
    id: `param-${p.name}`,
    label: p.label,
    title: `${p.name}: ${p.min_exclusive ? '>' : '≥'} ${p.min}, ≤ ${p.max}`,
    value: S.pg.param(p.name),
    check: (v) => S.pg.check_param(p.name, v),
    apply: (v) => api.act(() => S.pg.set_param(p.name, v)),
  });
  const table = avi.param_table();
  const fields = new Map();
  const box = $('params');
  // Known groups in their panel order, then any new group in table order.
  const order = Object.keys(GROUP_TITLES);
  for (const p of table) if (!order.includes(p.group)) order.push(p.group);
  let beyond = null;
  for (const group of order) {
    const members = table.filter((p) => p.group === group);
    if (!members.length) continue;
    if (group === BEYOND) {
      beyond = beyondSection(box, members);
      continue;
    }
    const sep = document.createElement('div');
    sep.className = 'sep';
    sep.textContent = GROUP_TITLES[group] || group.replace(/_/g, ' ');
    box.append(sep);
    for (const p of members) {
      const name = p.name;
      fields.set(name, paramField(box, p));
    }
  }

  // "Beyond the paper": its own section, a switch for all of them at once
  // (one undoable edit), then each remedy with its note and its off value.
  function beyondSection(container, members) {
    const wrap = document.createElement('div');
    wrap.className = 'beyond';
    wrap.id = 'beyond-paper';
    wrap.setAttribute('role', 'group');
    wrap.setAttribute('aria-labelledby', 'beyond-title');
    const title = document.createElement('div');
    title.className = 'beyond-title';
    title.id = 'beyond-title';
    title.textContent = GROUP_TITLES[BEYOND];
    const intro = document.createElement('p');
    intro.className = 'hint';
    intro.textContent = 'Remedies this playground adds to the paper\'s controller. With them off it is the paper\'s law exactly.';
    const sw = document.createElement('button');
    sw.type = 'button';
    sw.id = 'beyond-switch';
    sw.className = 'switch';
    sw.title = 'Switch every remedy below to its default (on) or off (the paper\'s controller): one edit, undoable (Ctrl+Z)';
    sw.setAttribute('aria-describedby', 'beyond-state');
    sw.innerHTML = '<span class="track" aria-hidden="true"><span class="knob"></span></span>'
      + '<span class="switch-text">Beyond the paper: <b class="state">on</b></span>';
    // Space and Enter press the switch; the page's own shortcuts (Space: play) stay out of it.
    sw.addEventListener('keydown', (e) => { if (e.key === ' ' || e.key === 'Enter') e.stopPropagation(); });
    sw.addEventListener('click', () => {
      const on = S.pg.beyond_paper() !== true; // off or mixed: all on; on: all off
      const ok = api.act(() => { S.pg.set_beyond_paper(on); return true; });
      if (ok) {
        api.message(on ? 'Beyond the paper: on, every remedy at its default. The run restarts (undo: Ctrl+Z).'
          : 'Beyond the paper: off, the paper\'s controller exactly. The run restarts (undo: Ctrl+Z).', 'info', undefined, 'beyond');
      }
    });
    const state = document.createElement('div');
    state.id = 'beyond-state';
    state.className = 'hint beyond-state';
    state.setAttribute('aria-live', 'polite');
    const grid = document.createElement('div');
    grid.className = 'params';
    const rows = [];
    for (const p of members) {
      const name = p.name;
      const f = paramField(grid, p);
      fields.set(name, f);
      const note = document.createElement('div');
      note.className = 'note';
      note.id = `note-${name}`;
      const what = document.createElement('span');
      what.textContent = p.note;
      const values = document.createElement('span');
      values.className = 'values';
      note.append(what, ' ', values);
      grid.append(note);
      f.input.setAttribute('aria-describedby', note.id);
      rows.push({ p, label: f.input.previousSibling, input: f.input, values });
    }
    wrap.append(title, intro, sw, state, grid);
    container.append(wrap);

    function update() {
      const on = S.pg.beyond_paper(); // true, false or undefined (mixed)
      const word = on === true ? 'on' : on === false ? 'off' : 'mixed';
      sw.setAttribute('aria-pressed', on === true ? 'true' : on === false ? 'false' : 'mixed');
      sw.dataset.state = word;
      sw.querySelector('.state').textContent = word;
      // The defaults of the scene's version: an old scene replays with its own.
      const defaults = S.pg.scene_param_defaults();
      let off = 0, custom = 0;
      for (const r of rows) {
        r.values.textContent = `Default ${shortNum(defaults[r.p.name])} · off: ${shortNum(r.p.off)}${r.p.off > Math.PI ? ' (≥ π)' : ''}`;
        const v = S.pg.param(r.p.name);
        const isOff = v === r.p.off;
        if (isOff) off++;
        else if (v !== defaults[r.p.name]) custom++;
        r.label.classList.toggle('is-off', isOff);
        r.input.classList.toggle('is-off', isOff);
      }
      const parts = [`${off} of ${rows.length} off${off ? ' (marked below)' : ''}`];
      if (custom) parts.push(`${custom} away from ${custom === 1 ? 'its default' : 'their defaults'}`);
      state.textContent = on === true ? 'All remedies at their defaults. Press to switch them off.'
        : on === false ? 'All remedies off: the paper\'s controller. Press to switch them on.'
          : `Mixed: ${parts.join(', ')}. Press to switch all on.`;
    }
    return { update };
  }

  const simBox = $('sim-params');
  const simSep = document.createElement('div');
  simSep.className = 'sep';
  simSep.textContent = 'Simulation';
  simBox.append(simSep);
  const sim = () => S.info.sim;
  const simField = (key, label, check) => numberField(simBox, {
    id: `sim-${key}`, label, value: sim()[key],
    check,
    apply: (v) => {
      const s = { ...sim(), [key]: v };
      api.act(() => S.pg.set_sim(s.seed, s.duration_s, s.dt));
    },
  });
  // The core checks the whole scene (ranges and the step's stability limits).
  const simCheck = (key) => (v) => {
    const s = { ...sim(), [key]: v };
    S.pg.check_sim(s.seed, s.duration_s, s.dt);
  };
  const simFields = {
    dt: simField('dt', 'time step dt (s)', simCheck('dt')),
    duration_s: simField('duration_s', 'time limit (s)', simCheck('duration_s')),
    seed: simField('seed', 'random seed', simCheck('seed')),
  };

  $('params-defaults').addEventListener('click', () => {
    api.act(() => S.pg.reset_params());
    for (const f of fields.values()) { f.input.classList.remove('bad'); f.input.nextSibling.hidden = true; }
  });
  $('scan').addEventListener('change', (e) => api.act(() => S.pg.set_scan(e.target.value)));
  $('planner').addEventListener('change', (e) => api.act(() => S.pg.set_planner(e.target.value)));

  function updateParams() {
    for (const [name, f] of fields) f.set(S.pg.param(name));
    for (const [k, f] of Object.entries(simFields)) f.set(sim()[k]);
    $('scan').value = S.info.params.scan;
    $('planner').value = S.info.params.planner;
    if (beyond) beyond.update();
  }

  // ----- selection -----
  function updateSelection() {
    const body = $('sel-body');
    const sel = S.pg.selection();
    body.innerHTML = '';
    body.className = 'small';
    if (!sel) {
      body.className = 'muted small';
      body.textContent = 'Click a robot or an obstacle with the Select tool.';
      return;
    }
    const grid = document.createElement('div');
    grid.className = 'selgrid';
    const add = (label, el) => {
      const l = document.createElement('span');
      l.textContent = label;
      grid.append(l, el);
    };
    const num = (value, onChange, what, w = '5em') => {
      const i = document.createElement('input');
      i.type = 'number';
      i.step = 'any';
      i.value = value;
      i.setAttribute('aria-label', what);
      i.style.width = w;
      i.addEventListener('keydown', (e) => e.stopPropagation());
      i.addEventListener('change', () => {
        const v = Number(i.value);
        if (i.value.trim() === '' || !Number.isFinite(v)) api.message(`${what}: not a number${i.value.trim() ? ` ("${i.value}")` : ''}`, 'error');
        else onChange(v);
        // An accepted edit rebuilds this panel; a rejected one leaves the field,
        // which shows the scene's value again (and the next bad entry is a change too).
        if (i.isConnected) i.value = value;
      });
      return i;
    };
    const pair = (...els) => { const s = document.createElement('span'); s.append(...els); return s; };
    const i = sel.index;
    if (sel.kind === 'robot') {
      const r = sel;
      const h = document.createElement('div');
      const b = document.createElement('b');
      b.textContent = `Robot ${i}`;
      h.append(swatch(r.color), b);
      body.append(h);
      const c = document.createElement('select');
      c.id = 'sel-controller';
      c.setAttribute('aria-label', `Controller of robot ${i}`);
      for (const k of V.controllers) c.add(new Option(k.label, k.name, false, k.name === r.controller));
      c.addEventListener('change', () => api.act(() => S.pg.set_controller(i, c.value)));
      add('controller', c);
      add('start x, y (m)', pair(num(r.start[0], (v) => api.act(() => S.pg.set_robot_start(i, v, r.start[1])), 'start x'),
        num(r.start[1], (v) => api.act(() => S.pg.set_robot_start(i, r.start[0], v)), 'start y')));
      add('heading (rad)', num(r.start[2], (v) => api.act(() => S.pg.set_robot_heading(i, v)), 'heading'));
      add('goal x, y (m)', pair(num(r.goal[0], (v) => api.act(() => S.pg.set_robot_goal(i, v, r.goal[1])), 'goal x'),
        num(r.goal[1], (v) => api.act(() => S.pg.set_robot_goal(i, r.goal[0], v)), 'goal y')));
      const stalls = document.createElement('span');
      stalls.id = 'sel-stalls';
      stalls.setAttribute('aria-live', 'polite');
      add('stalls, replans', stalls);
      showStalls(stalls, r);
      if (r.plan_error) {
        const e = document.createElement('span');
        e.className = 'no';
        e.style.color = 'var(--bad)';
        e.textContent = `no path: ${r.plan_error}`;
        add('plan', e);
      }
      body.append(grid);
      const rm = document.createElement('button');
      rm.textContent = 'Remove robot';
      rm.id = 'remove-selected';
      rm.addEventListener('click', () => api.removeSelected());
      const row = document.createElement('div');
      row.className = 'row';
      row.append(rm);
      body.append(row);
    } else {
      const d = sel;
      const h = document.createElement('div');
      const b = document.createElement('b');
      b.textContent = `Dynamic obstacle ${i}`;
      h.append(swatch('var(--c-dyn)'), b, ` · ${d.waypoints.length} route point${d.waypoints.length === 1 ? '' : 's'}`);
      body.append(h);
      const setD = (patch) => {
        const n = { ...d, ...patch };
        api.act(() => S.pg.set_dynamic(i, n.radius, n.speed, n.mode, n.start_delay_s));
      };
      add('radius (m)', num(d.radius, (v) => setD({ radius: v }), 'radius'));
      add('speed (m/s)', num(d.speed, (v) => setD({ speed: v }), 'speed'));
      const m = document.createElement('select');
      for (const k of V.motion_modes) m.add(new Option(k.label, k.name, false, k.name === d.mode));
      m.addEventListener('change', () => setD({ mode: m.value }));
      add('mode', m);
      add('start delay (s)', num(d.start_delay_s, (v) => setD({ start_delay_s: v }), 'start delay'));
      body.append(grid);
      const row = document.createElement('div');
      row.className = 'row';
      const route = document.createElement('button');
      route.textContent = S.routeDraft === i ? 'Finish route' : 'Add route points';
      route.addEventListener('click', () => api.toggleRoute(i));
      const rm = document.createElement('button');
      rm.textContent = 'Remove obstacle';
      rm.id = 'remove-selected';
      rm.addEventListener('click', () => api.removeSelected());
      row.append(route, rm);
      body.append(row);
      const p = document.createElement('p');
      p.className = 'hint';
      p.textContent = 'Drag the route points with the Select tool.';
      body.append(p);
    }
  }

  // The selected robot's stall counts: they move as the run goes, so they are
  // refreshed with the metrics (the rest of the panel only on edits).
  const plural = (n, w) => `${n} ${w}${n === 1 ? '' : 's'}`;
  function showStalls(el, r) {
    const off = S.pg.param('stall_time') === 0;
    el.textContent = `${plural(r.stalls, 'stall')}, ${plural(r.replans, 'replan')}`
      + (off ? ' (replans off: stall time 0)' : r.stalled ? ' · stalled now: replanning' : '')
      + (r.stuck ? ' · stuck' : '')
      + (r.layer && r.layer !== 'following' && !r.stalled ? ` · ${r.layer}` : ''); // a stall says it already
    el.classList.toggle('stalled', (!!r.stalled && !off) || !!r.stuck);
    el.title = 'Stalls: times it stood still with something unforeseen in its security zone for the stall time. '
      + 'Replans: those that found a new path round what it saw.';
  }
  function updateSelectionLive() {
    const el = $('sel-stalls');
    if (!el) return;
    const r = S.pg.selection();
    if (r && r.kind === 'robot') showStalls(el, r);
  }

  // ----- metrics -----
  const LIMIT = 30;
  function updateMetrics() {
    updateSelectionLive();
    if (api.compareMetrics()) return; // compare mode: both runs side by side
    $('metrics').className = '';
    const reps = S.pg.reports();
    const head = ['#', 'ctrl', 'goal', 't goal (s)', 'path (m)', 'e rms', 'e max', 'min clr', 'coll', 'in S (s)', 'recov (s)', 'ω rev',
      'spin (s)', 'no prog (s)', 'in time', 'K', 'D'];
    const [noProgress, turning] = S.pg.stuck_thresholds();
    const stuckWhy = `stuck: no progress along its path for over ${noProgress} s, or turning in place for over ${turning} s`;
    const rows = reps.slice(0, LIMIT).map((r) => {
      const goal = r.reached_goal ? ['yes', '✓', ''] : r.stuck ? ['no', 'stuck', stuckWhy] : ['', '…', ''];
      const due = r.arrival_deadline_s === null ? '' : `deadline ${fmt(r.arrival_deadline_s, 1)} s (3 × first plan ${fmt(r.first_plan_length_m, 2)} m at 0.15 m/s + 60 s)`;
      const inTime = r.arrived_in_time ? ['yes', '✓'] : r.reached_goal ? ['no', 'late'] : ['', '…'];
      return `<tr><td><span class="swatch" data-robot="${r.id}"></span>${r.id}</td><td>${V.short(r.controller)}</td>`
        + `<td class="${goal[0]}" title="${goal[2]}">${goal[1]}</td>`
        + `<td>${fmt(r.time_to_goal_s, 1)}</td><td>${fmt(r.path_length_m, 2)}</td><td>${fmt(r.cross_track_rms_m)}</td>`
        + `<td>${fmt(r.cross_track_max_m)}</td><td>${fmt(r.min_clearance_m)}</td><td class="${r.collisions ? 'no' : ''}">${r.collisions}</td>`
        + `<td>${fmt(r.security_zone_time_s, 1)}</td><td>${fmt(r.recovery_time_s, 1)}</td><td>${r.omega_sign_reversals}</td>`
        + `<td class="${r.turn_in_place_max_s > turning ? 'no' : ''}" title="longest stretch of turning in place (|v| under 1 cm/s, |ω| over 0.5 rad/s)">${fmt(r.turn_in_place_max_s, 1)}</td>`
        + `<td class="${r.stuck ? 'no' : ''}" title="longest stretch without progress along its path (0.1 m)">${fmt(r.no_progress_max_s, 1)}</td>`
        + `<td class="${inTime[0]}" title="${due}">${inTime[1]}</td>`
        + `<td>${fmt(r.k, 2)}</td><td>${fmt(r.d, 2)}</td></tr>`;
    });
    const more = reps.length > LIMIT ? `<tr><td colspan="${head.length}" class="muted">… and ${reps.length - LIMIT} more robots (export CSV for all)</td></tr>` : '';
    $('metrics').innerHTML = `<thead><tr>${head.map((h) => `<th>${h}</th>`).join('')}</tr></thead><tbody>${rows.join('')}${more}</tbody>`;
    for (const sw of $('metrics').querySelectorAll('.swatch[data-robot]')) sw.style.background = avi.robot_color(Number(sw.dataset.robot));
  }

  return { updateParams, updateSelection, updateMetrics };
}
