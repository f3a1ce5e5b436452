// Side panels: the parameter panel (generated from the core's PARAM_TABLE,
// grouped by its `group` field, validated by the core as typed), the
// selection panel and the metrics table. Every value comes from the handle
// as a typed object.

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

// Panel titles of the parameter groups (the fields of the core's Params), in panel order.
const GROUP_TITLES = {
  robot: 'Robot (Table 1)',
  conventional: 'Impedance (Eq. 1-6)',
  sensing: 'Sensing (§3)',
  tracking: 'Path following (§5)',
  adaptive: 'Adaptation (Eq. 10-42)',
  beyond_paper: 'Beyond the paper',
  evaluation: 'Metrics (§7)',
};

export function createPanels(S, avi, api) {
  const table = avi.param_table();
  const fields = new Map();
  const box = $('params');
  // Known groups in their panel order, then any new group in table order.
  const order = Object.keys(GROUP_TITLES);
  for (const p of table) if (!order.includes(p.group)) order.push(p.group);
  for (const group of order) {
    const members = table.filter((p) => p.group === group);
    if (!members.length) continue;
    const sep = document.createElement('div');
    sep.className = 'sep';
    sep.textContent = GROUP_TITLES[group] || group.replace(/_/g, ' ');
    box.append(sep);
    for (const p of members) {
      const name = p.name;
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
    const i = sel.index;
    if (sel.kind === 'robot') {
      const r = sel;
      const h = document.createElement('div');
      h.innerHTML = `<span class="swatch" style="background:${r.color}"></span><b>Robot ${i}</b>`;
      body.append(h);
      const c = document.createElement('select');
      c.id = 'sel-controller';
      for (const k of CTRL) c.add(new Option(k.replace('_', '-'), k, false, k === r.controller));
      c.addEventListener('change', () => api.act(() => S.pg.set_controller(i, c.value)));
      add('controller', c);
      add('start x, y (m)', pair(num(r.start[0], (v) => api.act(() => S.pg.set_robot_start(i, v, r.start[1]))),
        num(r.start[1], (v) => api.act(() => S.pg.set_robot_start(i, r.start[0], v)))));
      add('heading (rad)', num(r.start[2], (v) => api.act(() => S.pg.set_robot_heading(i, v))));
      add('goal x, y (m)', pair(num(r.goal[0], (v) => api.act(() => S.pg.set_robot_goal(i, v, r.goal[1]))),
        num(r.goal[1], (v) => api.act(() => S.pg.set_robot_goal(i, r.goal[0], v)))));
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
      h.innerHTML = `<span class="swatch" style="background:#8e44ad"></span><b>Dynamic obstacle ${i}</b> · ${d.waypoints.length} route point${d.waypoints.length === 1 ? '' : 's'}`;
      body.append(h);
      const setD = (patch) => {
        const n = { ...d, ...patch };
        api.act(() => S.pg.set_dynamic(i, n.radius, n.speed, n.mode, n.start_delay_s));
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

  // ----- metrics -----
  const LIMIT = 30;
  function updateMetrics() {
    const reps = S.pg.reports();
    const head = ['#', 'ctrl', 'goal', 't goal (s)', 'path (m)', 'e rms', 'e max', 'min clr', 'coll', 'in S (s)', 'recov (s)', 'ω rev', 'K', 'D'];
    const rows = reps.slice(0, LIMIT).map((r) => {
      return `<tr><td><span class="swatch" style="background:${avi.robot_color(r.id)}"></span>${r.id}</td><td>${r.controller.replace('_attracted', '')}</td>`
        + `<td class="${r.reached_goal ? 'yes' : ''}">${r.reached_goal ? '✓' : '…'}</td>`
        + `<td>${fmt(r.time_to_goal_s, 1)}</td><td>${fmt(r.path_length_m, 2)}</td><td>${fmt(r.cross_track_rms_m)}</td>`
        + `<td>${fmt(r.cross_track_max_m)}</td><td>${fmt(r.min_clearance_m)}</td><td class="${r.collisions ? 'no' : ''}">${r.collisions}</td>`
        + `<td>${fmt(r.security_zone_time_s, 1)}</td><td>${fmt(r.recovery_time_s, 1)}</td><td>${r.omega_sign_reversals}</td>`
        + `<td>${fmt(r.k, 2)}</td><td>${fmt(r.d, 2)}</td></tr>`;
    });
    const more = reps.length > LIMIT ? `<tr><td colspan="${head.length}" class="muted">… and ${reps.length - LIMIT} more robots (export CSV for all)</td></tr>` : '';
    $('metrics').innerHTML = `<thead><tr>${head.map((h) => `<th>${h}</th>`).join('')}</tr></thead><tbody>${rows.join('')}${more}</tbody>`;
  }

  return { updateParams, updateSelection, updateMetrics };
}
