// Live plots of one robot's telemetry: V and w against t (the paper's Figs 9
// and 12), K and D, and the cross-track error. Rows are fetched incrementally.

const COLS = { t: 0, v: 1, w: 2, k: 3, d: 4, j: 5, ct: 6 };
const WIDTH = 7;

export function createPlots(S, canvases) {
  let robot = -1;
  let rows = [];
  let version = -1;
  let steps = -1;

  function sync() {
    const pg = S.pg;
    const want = S.plotRobot();
    const st = pg.steps();
    if (want !== robot || S.worldEpoch !== version || st < steps) {
      robot = want;
      version = S.worldEpoch;
      rows = [];
    }
    steps = st;
    if (robot < 0) return;
    const have = rows.length / WIDTH;
    const total = pg.telemetry_len(robot);
    if (total > have) {
      const fresh = pg.telemetry(robot, have);
      for (let k = 0; k < fresh.length; k++) rows.push(fresh[k]);
    }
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
    const L = 38, Rm = 8, T = 16, B = 18;
    const n = rows.length / WIDTH;
    let tmax = 1, lo = Infinity, hi = -Infinity;
    if (n > 0) tmax = Math.max(1, rows[(n - 1) * WIDTH]);
    for (const s of series) {
      for (let r = 0; r < n; r++) {
        const v = rows[r * WIDTH + s.col];
        if (Number.isFinite(v)) { if (v < lo) lo = v; if (v > hi) hi = v; }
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
    const stride = Math.max(1, Math.floor(n / (cw * 2)));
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

  return { draw, rowCount: () => rows.length / WIDTH };
}
