// Compare mode's controls and its metrics table. The mode is a setting of the
// scene (links and exported JSON carry it): turning it on, changing the pair
// or the layout is an undoable edit through the handle, which then runs two
// worlds in lockstep and draws them (ghost overlay or split views).

const $ = (id) => document.getElementById(id);

// The compared metrics: how each is summed up over the robots, and which way is better
// (-1: lower, +1: higher, 0: neither). `why` is the table's tooltip.
const METRICS = [
  { key: 'reached', label: 'at goal', of: (r) => (r.reached_goal ? 1 : 0), sum: true, better: +1, digits: 0, why: 'robots at their goal: more is better' },
  { key: 't', label: 't goal (s)', of: (r) => r.time_to_goal_s, better: -1, digits: 2, why: 'mean time to the goal of the robots that reached it: lower is better' },
  { key: 'path', label: 'path (m)', of: (r) => r.path_length_m, better: 0, digits: 2, why: 'mean distance travelled (neither better nor worse)' },
  { key: 'erms', label: 'e rms (m)', of: (r) => r.cross_track_rms_m, better: -1, digits: 4, why: 'mean RMS cross-track error: lower is better' },
  { key: 'emax', label: 'e max (m)', of: (r) => r.cross_track_max_m, max: true, better: -1, digits: 4, why: 'largest cross-track error: lower is better' },
  { key: 'clr', label: 'min clr (m)', of: (r) => r.min_clearance_m, min: true, better: 0, digits: 3, why: 'smallest clearance to anything (shown, not judged)' },
  { key: 'coll', label: 'collisions', of: (r) => r.collisions, sum: true, better: -1, digits: 0, why: 'collisions, all robots: fewer is better' },
  { key: 'rev', label: 'ω reversals', of: (r) => r.omega_sign_reversals, sum: true, better: -1, digits: 0, why: 'sign reversals of ω, all robots (oscillation): fewer is better' },
  { key: 'wdot', label: 'ω̇ rms', of: (r) => r.omega_dot_rms, better: -1, digits: 3, why: 'mean RMS angular acceleration (jerkiness): lower is better' },
  { key: 'turn', label: 'turning (rad)', of: (r) => r.excess_turning_rad, sum: true, better: -1, digits: 2, why: 'turning beyond the path\'s own, all robots: lower is better' },
];

// One number per metric over the robots: a sum, a max, a min or a mean of the finite values (null if none).
function summarise(reports) {
  const out = {};
  for (const m of METRICS) {
    const vals = reports.map(m.of).filter((v) => v !== null && v !== undefined && Number.isFinite(v));
    if (!vals.length) { out[m.key] = m.sum ? 0 : null; continue; }
    out[m.key] = m.sum ? vals.reduce((a, b) => a + b, 0) : m.max ? Math.max(...vals) : m.min ? Math.min(...vals) : vals.reduce((a, b) => a + b, 0) / vals.length;
  }
  return out;
}

const fmt = (v, d) => (v === null || v === undefined || !Number.isFinite(v) ? '—' : v.toFixed(d));
const esc = (s) => String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);

export function createCompare(S, api) {
  // The controllers' names and the table's narrow labels: the core's (names.js).
  const NAMES = S.names.label, SHORT = S.names.short;
  const box = $('compare-box'), toggle = $('compare-toggle'), a = $('compare-a'), b = $('compare-b');
  const layouts = [$('compare-overlay'), $('compare-split')];

  // The pair and layout the controls ask for now.
  const wanted = () => ({ first: a.value, second: b.value, layout: layouts.find((x) => x.getAttribute('aria-checked') === 'true').dataset.layout });

  function apply(pair) {
    if (pair.first === pair.second) {
      api.message(`Compare needs two different controllers (both runs are ${NAMES(pair.first)}).`, 'error', undefined, 'compare');
      update();
      return false;
    }
    const before = S.pg.compare_layout();
    const ok = api.act(() => { S.pg.set_compare(pair.first, pair.second, pair.layout); return true; });
    // A new layout shows the whole map again (a split view is half as wide).
    if (ok && before !== S.pg.compare_layout()) S.pg.fit_view();
    if (ok) api.message(`Compare: ${NAMES(pair.first)} against ${NAMES(pair.second)} (${pair.layout}); the runs restart (undo: Ctrl+Z).`, 'info', undefined, 'compare');
    return !!ok;
  }

  function setOn(on) {
    if (on) return apply(wanted());
    const split = S.split;
    const ok = api.act(() => { S.pg.compare_off(); return true; });
    if (ok && split) S.pg.fit_view();
    if (ok) api.message('Compare off: the robots run their own controllers again.', 'info', undefined, 'compare');
    return !!ok;
  }

  // The controls show the scene's setting (after every edit, undo and load).
  function update() {
    const pair = S.pg.compare_pair();
    const layout = S.pg.compare_layout();
    const on = !!pair;
    toggle.dataset.state = on ? 'on' : 'off';
    toggle.setAttribute('aria-checked', String(on));
    toggle.querySelector('.state').textContent = on ? 'on' : 'off';
    box.classList.toggle('off', !on);
    if (on) { a.value = pair[0]; b.value = pair[1]; }
    for (const x of layouts) {
      const sel = x.dataset.layout === (layout || wanted().layout);
      x.setAttribute('aria-checked', String(sel));
      x.classList.toggle('active', sel);
    }
    S.split = layout === 'split';
    $('legend-ghost').hidden = layout !== 'overlay';
    S.comparePair = pair;
  }

  toggle.addEventListener('keydown', (e) => { if (e.key === ' ' || e.key === 'Enter') e.stopPropagation(); });
  toggle.addEventListener('click', () => setOn(!S.pg.compare_pair()));
  for (const sel of [a, b]) sel.addEventListener('change', () => { if (S.pg.compare_pair()) apply(wanted()); });
  for (const x of layouts) {
    x.addEventListener('keydown', (e) => { if (e.key === ' ' || e.key === 'Enter') e.stopPropagation(); });
    x.addEventListener('click', () => {
      for (const y of layouts) y.setAttribute('aria-checked', String(y === x));
      if (S.pg.compare_pair()) apply(wanted());
      else update();
    });
  }

  // The metrics table in compare mode: a row per metric, both runs, the
  // difference (run 2 - run 1), the better one marked. False when compare is off.
  function metrics() {
    const pair = S.pg.compare_pair();
    $('metrics-note').hidden = !pair;
    if (!pair) return false;
    const runs = [summarise(S.pg.run_reports(0)), summarise(S.pg.run_reports(1))];
    const n = S.pg.robot_count();
    const rows = METRICS.map((m) => {
      const [x, y] = [runs[0][m.key], runs[1][m.key]];
      const both = x !== null && y !== null;
      const d = both ? y - x : null;
      const win = both && m.better && d !== 0 ? (Math.sign(d) === m.better ? 1 : 0) : -1;
      const cell = (v, i) => `<td class="${win === i ? 'better' : ''}">${fmt(v, m.digits)}</td>`;
      return `<tr title="${esc(m.why)}" data-metric="${m.key}"><td>${esc(m.label)}</td>${cell(x, 0)}${cell(y, 1)}`
        + `<td>${d === null ? '—' : `${d > 0 ? '+' : ''}${d.toFixed(m.digits)}`}</td></tr>`;
    });
    const t = $('metrics');
    t.className = 'compare';
    const head = (i) => `<th title="run ${i + 1}: ${esc(NAMES(pair[i]))}">${i + 1}: ${esc(SHORT(pair[i]))}</th>`;
    t.innerHTML = `<thead><tr><th>metric</th>${head(0)}${head(1)}<th title="run 2 minus run 1">2 − 1</th></tr></thead><tbody>${rows.join('')}</tbody>`;
    const note = $('metrics-note');
    note.hidden = false;
    note.textContent = `${n} robot${n === 1 ? '' : 's'}: counts summed, times and errors averaged (e max the largest, clearance the smallest). `
      + '✓ marks the better run: more robots at the goal, fewer collisions and ω reversals, lower time, cross-track error, ω̇ and turning; '
      + 'path and clearance are shown, not judged.';
    return true;
  }

  return { update, setOn, toggle: () => setOn(!S.pg.compare_pair()), metrics, names: NAMES };
}
