// Side panels: the parameter panel (generated from the core's PARAM_TABLE,
// validated by the core as typed), the selection panel and the metrics table.

import { robotColor } from './view.js';

const $ = (id) => document.getElementById(id);
const CTRL = ['adaptive', 'conventional', 'goal_attracted'];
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
    if (text === '' || !Number.isFinite(v)) msg = `${label}: "${input.value}" is not a number`;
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
  const table = JSON.parse(avi.param_table());
  const fields = new Map();
  const box = $('params');
  const groups = [
    ['Robot (Table 1)', ['wheel_radius', 'wheel_separation', 'footprint_radius', 'max_linear_speed', 'max_angular_speed']],
    ['Impedance (Table 1)', ['virtual_mass', 'stiffness', 'damping', 'obstacle_stiffness', 'obstacle_damping']],
    ['Sensing', ['sensing_envelope', 'security_zone', 'range_noise_std', 'inflation_margin']],
    ['Path following', ['nominal_speed', 'lookahead', 'heading_gain', 'keep_right_gain', 'block_distance', 'block_half_angle']],
    ['Adaptation', ['adaptation_rate', 'obstacle_weight', 'security_distance', 'reference_damping_ratio', 'reference_natural_frequency',
      'stiffness_min', 'stiffness_max', 'damping_min', 'damping_max']],
    ['Metrics (§7)', ['goal_tolerance', 'omega_dead_band', 'recovery_tolerance']],
  ];
  const placed = new Set(groups.flatMap((g) => g[1]));
  const rest = table.map((p) => p.name).filter((n) => !placed.has(n));
  if (rest.length) groups.push(['Other', rest]);
  for (const [title, names] of groups) {
    const sep = document.createElement('div');
    sep.className = 'sep';
    sep.textContent = title;
    box.append(sep);
    for (const name of names) {
      const p = table.find((q) => q.name === name);
      if (!p) continue;
      const range = `${p.min_exclusive ? '>' : '≥'} ${p.min}, ≤ ${p.max}`;
      fields.set(name, numberField(box, {
        id: `param-${name}`,
        label: p.label,
        title: `${name}: ${range}`,
        value: S.pg.param(name),
        check: (v) => S.pg.check_param(name, v),
        apply: (v) => api.act(() => S.pg.set_param(name, v)),
      }));
    }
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

  function updateParams() {
    for (const [name, f] of fields) f.set(S.pg.param(name));
    for (const [k, f] of Object.entries(simFields)) f.set(sim()[k]);
    $('scan').value = S.info.params.scan;
  }

  // ----- selection -----
  function updateSelection() {
    const body = $('sel-body');
    const sel = S.selected;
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
    const num = (value, onChange, w = '5em') => {
      const i = document.createElement('input');
      i.type = 'number';
      i.step = 'any';
      i.value = value;
      i.style.width = w;
      i.addEventListener('keydown', (e) => e.stopPropagation());
      i.addEventListener('change', () => {
        const v = Number(i.value);
        if (i.value.trim() === '' || !Number.isFinite(v)) { api.message(`"${i.value}" is not a number`, 'error'); return; }
        onChange(v);
      });
      return i;
    };
    const pair = (...els) => { const s = document.createElement('span'); s.append(...els); return s; };
    if (sel.kind === 'robot') {
      const r = S.info.robots[sel.i];
      if (!r) { S.selected = null; updateSelection(); return; }
      const h = document.createElement('div');
      h.innerHTML = `<span class="swatch" style="background:${robotColor(sel.i)}"></span><b>Robot ${sel.i}</b>`;
      body.append(h);
      const c = document.createElement('select');
      c.id = 'sel-controller';
      for (const k of CTRL) c.add(new Option(k.replace('_', '-'), k, false, k === r.controller));
      c.addEventListener('change', () => api.act(() => S.pg.set_controller(sel.i, c.value)));
      add('controller', c);
      add('start x, y (m)', pair(num(r.start[0], (v) => api.act(() => S.pg.set_robot_start(sel.i, v, r.start[1]))),
        num(r.start[1], (v) => api.act(() => S.pg.set_robot_start(sel.i, r.start[0], v)))));
      add('heading (rad)', num(r.start[2], (v) => api.act(() => S.pg.set_robot_heading(sel.i, v))));
      add('goal x, y (m)', pair(num(r.goal[0], (v) => api.act(() => S.pg.set_robot_goal(sel.i, v, r.goal[1]))),
        num(r.goal[1], (v) => api.act(() => S.pg.set_robot_goal(sel.i, r.goal[0], v)))));
      const err = S.planErrors.find((e) => e[0] === sel.i);
      if (err) {
        const e = document.createElement('span');
        e.className = 'no';
        e.style.color = 'var(--bad)';
        e.textContent = `no path: ${err[1]}`;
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
      const d = S.info.dynamic_obstacles[sel.i];
      if (!d) { S.selected = null; updateSelection(); return; }
      const h = document.createElement('div');
      h.innerHTML = `<span class="swatch" style="background:#8e44ad"></span><b>Dynamic obstacle ${sel.i}</b> · ${d.waypoints.length} route point${d.waypoints.length === 1 ? '' : 's'}`;
      body.append(h);
      const setD = (patch) => {
        const n = { ...d, ...patch };
        api.act(() => S.pg.set_dynamic(sel.i, n.radius, n.speed, n.mode, n.start_delay_s));
      };
      add('radius (m)', num(d.radius, (v) => setD({ radius: v })));
      add('speed (m/s)', num(d.speed, (v) => setD({ speed: v })));
      const m = document.createElement('select');
      for (const k of ['ping_pong', 'loop', 'once']) m.add(new Option(k.replace('_', '-'), k, false, k === d.mode));
      m.addEventListener('change', () => setD({ mode: m.value }));
      add('mode', m);
      add('start delay (s)', num(d.start_delay_s, (v) => setD({ start_delay_s: v })));
      body.append(grid);
      const row = document.createElement('div');
      row.className = 'row';
      const route = document.createElement('button');
      route.textContent = S.routeDraft === sel.i ? 'Finish route' : 'Add route points';
      route.addEventListener('click', () => api.toggleRoute(sel.i));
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

  // ----- metrics -----
  const LIMIT = 30;
  function updateMetrics() {
    const reps = JSON.parse(S.pg.reports_json());
    const R = S.pg.robots().slice();
    const head = ['#', 'ctrl', 'goal', 't goal (s)', 'path (m)', 'e rms', 'e max', 'min clr', 'coll', 'in S (s)', 'recov (s)', 'ω rev', 'K', 'D'];
    const rows = reps.slice(0, LIMIT).map((r, i) => {
      const o = i * S.stride;
      return `<tr><td><span class="swatch" style="background:${robotColor(i)}"></span>${r.id}</td><td>${r.controller.replace('_attracted', '')}</td>`
        + `<td class="${r.reached_goal ? 'yes' : ''}">${r.reached_goal ? '✓' : '…'}</td>`
        + `<td>${fmt(r.time_to_goal_s, 1)}</td><td>${fmt(r.path_length_m, 2)}</td><td>${fmt(r.cross_track_rms_m)}</td>`
        + `<td>${fmt(r.cross_track_max_m)}</td><td>${fmt(r.min_clearance_m)}</td><td class="${r.collisions ? 'no' : ''}">${r.collisions}</td>`
        + `<td>${fmt(r.security_zone_time_s, 1)}</td><td>${fmt(r.recovery_time_s, 1)}</td><td>${r.omega_sign_reversals}</td>`
        + `<td>${fmt(R[o + 7], 2)}</td><td>${fmt(R[o + 8], 2)}</td></tr>`;
    });
    const more = reps.length > LIMIT ? `<tr><td colspan="${head.length}" class="muted">… and ${reps.length - LIMIT} more robots (export CSV for all)</td></tr>` : '';
    $('metrics').innerHTML = `<thead><tr>${head.map((h) => `<th>${h}</th>`).join('')}</tr></thead><tbody>${rows.join('')}${more}</tbody>`;
  }

  return { updateParams, updateSelection, updateMetrics };
}
