// Live plots of one robot's telemetry: V and w against t (the paper's Figs 9
// and 12), K and D, and the cross-track error. Rows are fetched incrementally.
// In compare mode both runs are drawn per quantity: run 1 solid, run 2
// dashed, with a legend naming their controllers.

const COLS = { t: 0, v: 1, w: 2, k: 3, d: 4, j: 5, ct: 6 };
const WIDTH = 7;
const DASH = [5, 3]; // run 2 in compare mode

export function createPlots(S, canvases) {
  let robot = -1;
  let runs = [[]]; // per run, the rows fetched so far
  let version = -1;
  let steps = -1;

  function sync() {
    const pg = S.pg;
    const want = S.plotRobot();
    const st = pg.steps();
    const count = pg.run_count();
    // A new robot, world or pair, or a scrub back: fetch again (the handle cut its telemetry back).
    if (want !== robot || S.worldEpoch !== version || st < steps || count !== runs.length) {
      robot = want;
      version = S.worldEpoch;
      runs = Array.from({ length: count }, () => []);
    }
    steps = st;
    if (robot < 0) return;
    runs.forEach((rows, run) => {
      const have = rows.length / WIDTH;
      const total = pg.run_telemetry_len(run, robot);
      if (total > have) {
        const fresh = pg.run_telemetry(run, robot, have);
        for (let k = 0; k < fresh.length; k++) rows.push(fresh[k]);
      }
    });
  }

  function plot(canvas, series, title) {
    // S.plotScale (the presenter view's) draws text and lines larger: the plot is laid out that much smaller, scaled up.
    const z = S.plotScale || 1;
    const dpr = (window.devicePixelRatio || 1) * z;
    const cw = (canvas.clientWidth || 300) / z, ch = (canvas.clientHeight || 110) / z;
    if (canvas.width !== Math.round(cw * dpr)) canvas.width = Math.round(cw * dpr);
    if (canvas.height !== Math.round(ch * dpr)) canvas.height = Math.round(ch * dpr);
    const ctx = canvas.getContext('2d');
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, cw, ch);
    const pair = runs.length > 1 ? S.comparePair : null;
    const L = 38, Rm = 8, T = pair ? 28 : 16, B = 18;
    let tmax = 1, lo = Infinity, hi = -Infinity;
    for (const rows of runs) {
      const n = rows.length / WIDTH;
      if (n > 0) tmax = Math.max(tmax, rows[(n - 1) * WIDTH]);
      for (const s of series) {
        for (let r = 0; r < n; r++) {
          const v = rows[r * WIDTH + s.col];
          if (Number.isFinite(v)) { if (v < lo) lo = v; if (v > hi) hi = v; }
        }
      }
    }
    if (!Number.isFinite(lo)) { lo = 0; hi = 1; }
    if (hi - lo < 1e-6) { hi += 0.5; lo -= 0.5; }
    const pad = (hi - lo) * 0.08;
    lo -= pad; hi += pad;
    const X = (t) => L + (t / tmax) * (cw - L - Rm);
    const Y = (v) => T + (1 - (v - lo) / (hi - lo)) * (ch - T - B);
    ctx.strokeStyle = '#e3e7ec';
    ctx.lineWidth = 1;
    ctx.font = '10px system-ui';
    ctx.fillStyle = '#677485';
    ctx.textAlign = 'right';
    ctx.textBaseline = 'middle';
    for (let g = 0; g <= 3; g++) {
      const v = lo + ((hi - lo) * g) / 3;
      ctx.beginPath();
      ctx.moveTo(L, Y(v));
      ctx.lineTo(cw - Rm, Y(v));
      ctx.stroke();
      ctx.fillText(v.toFixed(Math.abs(hi - lo) < 1 ? 3 : 2), L - 3, Y(v));
    }
    if (lo < 0 && hi > 0) {
      ctx.strokeStyle = '#b8c1cc';
      ctx.beginPath();
      ctx.moveTo(L, Y(0));
      ctx.lineTo(cw - Rm, Y(0));
      ctx.stroke();
    }
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    ctx.fillText(`t (s) 0 … ${tmax.toFixed(1)}`, (L + cw - Rm) / 2, ch - B + 4);
    ctx.textAlign = 'left';
    ctx.fillStyle = '#1d2733';
    ctx.font = '11px system-ui';
    ctx.fillText(title, L, 2);
    let lx = cw - Rm;
    ctx.textAlign = 'right';
    for (const s of [...series].reverse()) {
      ctx.fillStyle = s.color;
      ctx.fillText(s.label, lx, 2);
      lx -= ctx.measureText(s.label).width + 10;
    }
    if (pair) {
      // The legend of the two runs: a line sample and the controller of each.
      ctx.font = '10.5px system-ui';
      ctx.textAlign = 'left';
      ctx.fillStyle = '#1d2733';
      let x = L;
      pair.forEach((name, i) => {
        ctx.strokeStyle = '#1d2733';
        ctx.lineWidth = 1.4;
        ctx.setLineDash(i ? DASH : []);
        ctx.beginPath();
        ctx.moveTo(x, 20);
        ctx.lineTo(x + 18, 20);
        ctx.stroke();
        const label = `${i + 1}: ${name.replace('_', '-')}`;
        ctx.fillText(label, x + 22, 15);
        x += 22 + ctx.measureText(label).width + 14;
      });
      ctx.setLineDash([]);
    }
    runs.forEach((rows, run) => {
      const n = rows.length / WIDTH;
      const stride = Math.max(1, Math.floor(n / (cw * 2)));
      ctx.setLineDash(run ? DASH : []);
      for (const s of series) {
        ctx.strokeStyle = s.color;
        ctx.lineWidth = 1.4;
        ctx.beginPath();
        let started = false;
        for (let r = 0; r < n; r += stride) {
          const v = rows[r * WIDTH + s.col];
          if (!Number.isFinite(v)) continue;
          const x = X(rows[r * WIDTH]), y = Y(v);
          if (!started) { ctx.moveTo(x, y); started = true; } else ctx.lineTo(x, y);
        }
        ctx.stroke();
      }
    });
    ctx.setLineDash([]);
  }

  function draw() {
    sync();
    plot(canvases.vw, [
      { col: COLS.v, label: 'V (m/s)', color: '#2f6fdf' },
      { col: COLS.w, label: 'ω (rad/s)', color: '#e07b16' },
    ], 'Velocities');
    plot(canvases.kd, [
      { col: COLS.k, label: 'K', color: '#1e9e6a' },
      { col: COLS.d, label: 'D', color: '#9b59b6' },
    ], 'Impedance');
    plot(canvases.ct, [{ col: COLS.ct, label: 'e (m)', color: '#d6336c' }], 'Cross-track error');
  }

  return { draw, rowCount: (run = 0) => (runs[run] || []).length / WIDTH };
}
