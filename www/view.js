// The canvas: camera (pan, zoom, fit, high-DPI) and drawing of every layer.
// Reads the handle's typed-array views and copies only the small per-frame
// arrays; the map image is rebuilt only when the scene's version changes.

export const PALETTE = ['#2f6fdf', '#1e9e6a', '#e07b16', '#9b59b6', '#d6336c', '#0f9fb5', '#7d6b12', '#546de5'];
export const robotColor = (i) => PALETTE[i % PALETTE.length];

const COLORS = {
  bg: '#dfe4ea',
  free: [251, 252, 253],
  wall: [43, 52, 64],
  unknown: [217, 83, 79],
  inflate: [246, 221, 170],
  hit: '#e0452b',
  miss: 'rgba(80, 170, 90, 0.55)',
  env: 'rgba(70, 120, 200, 0.55)',
  sz: 'rgba(240, 160, 48, 0.9)',
  szFill: 'rgba(240, 160, 48, 0.08)',
  dyn: '#8e44ad',
};

export function createView(canvas, S) {
  const ctx = canvas.getContext('2d');
  const mapCanvas = document.createElement('canvas');
  let dpr = 1;
  const cam = { cx: 0, cy: 0, scale: 50, userMoved: false };

  function resize() {
    dpr = window.devicePixelRatio || 1;
    const r = canvas.getBoundingClientRect();
    canvas.width = Math.max(1, Math.round(r.width * dpr));
    canvas.height = Math.max(1, Math.round(r.height * dpr));
    if (!cam.userMoved) fit();
  }

  const cssW = () => canvas.width / dpr;
  const cssH = () => canvas.height / dpr;

  function fit() {
    const pg = S.pg;
    const res = pg.resolution();
    const w = pg.map_width() * res, h = pg.map_height() * res;
    cam.cx = pg.origin_x() + w / 2;
    cam.cy = pg.origin_y() + h / 2;
    const pad = 24, bottom = 46; // room for the legend
    cam.scale = Math.max(1e-3, Math.min((cssW() - 2 * pad) / w, (cssH() - 2 * pad - bottom) / h));
    cam.cy -= bottom / 2 / cam.scale;
    cam.userMoved = false;
  }

  const toScreen = (x, y) => [(x - cam.cx) * cam.scale + cssW() / 2, cssH() / 2 - (y - cam.cy) * cam.scale];
  const toWorld = (sx, sy) => [(sx - cssW() / 2) / cam.scale + cam.cx, cam.cy - (sy - cssH() / 2) / cam.scale];

  function zoomAt(sx, sy, factor) {
    const [wx, wy] = toWorld(sx, sy);
    cam.scale = Math.min(2000, Math.max(0.5, cam.scale * factor));
    const [nx, ny] = toWorld(sx, sy);
    cam.cx += wx - nx;
    cam.cy += wy - ny;
    cam.userMoved = true;
  }

  function panBy(dx, dy) {
    cam.cx -= dx / cam.scale;
    cam.cy += dy / cam.scale;
    cam.userMoved = true;
  }

  function rebuildMap() {
    const pg = S.pg;
    const w = pg.map_width(), h = pg.map_height();
    const layers = pg.map_layers();
    mapCanvas.width = w;
    mapCanvas.height = h;
    const mctx = mapCanvas.getContext('2d');
    const img = mctx.createImageData(w, h);
    const d = img.data;
    for (let gy = 0; gy < h; gy++) {
      const row = (h - 1 - gy) * w; // image rows count from the top, grid rows from the bottom
      for (let gx = 0; gx < w; gx++) {
        const v = layers[gy * w + gx];
        const c = v & 1 ? COLORS.wall : v & 2 ? COLORS.unknown : v & 4 ? COLORS.inflate : COLORS.free;
        const k = (row + gx) * 4;
        d[k] = c[0]; d[k + 1] = c[1]; d[k + 2] = c[2]; d[k + 3] = 255;
      }
    }
    mctx.putImageData(img, 0, 0);
  }

  function circle(x, y, r) {
    ctx.beginPath();
    ctx.arc(x, y, r, 0, Math.PI * 2);
  }

  function polyline(pts, closed, begin = true) {
    if (begin) ctx.beginPath();
    for (let k = 0; k < pts.length; k += 2) {
      const [sx, sy] = toScreen(pts[k], pts[k + 1]);
      if (k === 0) ctx.moveTo(sx, sy); else ctx.lineTo(sx, sy);
    }
    if (closed) ctx.closePath();
  }

  // Crowds: one path per colour for paths, trails, goals and bodies, one for
  // all ray hits and one for all misses (hundreds of robots stay fast).
  function drawCrowd(R, st, n, skip, fp, p, scans, angles) {
    const nr = angles.length;
    const groups = new Map();
    for (let i = 0; i < n; i++) {
      if (i === skip) continue;
      const c = robotColor(i);
      if (!groups.has(c)) groups.set(c, []);
      groups.get(c).push(i);
    }
    const body = Math.max(3, fp);
    for (const [col, ids] of groups) {
      ctx.strokeStyle = col;
      ctx.globalAlpha = 0.4;
      ctx.lineWidth = 1.3;
      ctx.beginPath();
      for (const i of ids) if (S.paths[i] && S.paths[i].length >= 4) polyline(S.paths[i], false, false);
      ctx.stroke();
      ctx.globalAlpha = 0.35;
      ctx.beginPath();
      for (const i of ids) if (S.trails[i] && S.trails[i].length >= 4) polyline(S.trails[i], false, false);
      ctx.stroke();
      ctx.globalAlpha = 1;
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      for (const i of ids) {
        const [gx, gy] = toScreen(R[i * st + 12], R[i * st + 13]);
        ctx.moveTo(gx + 4, gy);
        ctx.arc(gx, gy, 4, 0, Math.PI * 2);
      }
      ctx.stroke();
    }
    if (n <= 60) {
      for (const hit of [false, true]) {
        ctx.beginPath();
        for (let i = 0; i < n; i++) {
          if (i === skip) continue;
          const x = R[i * st], y = R[i * st + 1], th = R[i * st + 2];
          const [sx, sy] = toScreen(x, y);
          for (let k = 0; k < nr; k++) {
            const rng = scans[i * nr + k];
            if (Number.isNaN(rng) || Number.isFinite(rng) !== hit) continue;
            const len = hit ? rng : p.sensing_envelope;
            const [ex, ey] = toScreen(x + Math.cos(th + angles[k]) * len, y + Math.sin(th + angles[k]) * len);
            ctx.moveTo(sx, sy);
            ctx.lineTo(ex, ey);
          }
        }
        ctx.strokeStyle = hit ? COLORS.hit : COLORS.miss;
        ctx.lineWidth = hit ? 1.1 : 0.7;
        ctx.stroke();
      }
    }
    for (const [col, ids] of groups) {
      ctx.beginPath();
      for (const i of ids) {
        const [sx, sy] = toScreen(R[i * st], R[i * st + 1]);
        ctx.moveTo(sx + body, sy);
        ctx.arc(sx, sy, body, 0, Math.PI * 2);
      }
      ctx.fillStyle = col;
      ctx.fill();
    }
    ctx.beginPath();
    for (let i = 0; i < n; i++) {
      if (i === skip) continue;
      const [sx, sy] = toScreen(R[i * st], R[i * st + 1]);
      const th = R[i * st + 2], hl = Math.max(6, body * 1.6);
      ctx.moveTo(sx, sy);
      ctx.lineTo(sx + Math.cos(th) * hl, sy - Math.sin(th) * hl);
    }
    ctx.strokeStyle = '#111';
    ctx.lineWidth = 1.3;
    ctx.stroke();
    ctx.beginPath();
    for (let i = 0; i < n; i++) {
      if (i === skip || !(R[i * st + 11] > 0)) continue;
      const [sx, sy] = toScreen(R[i * st], R[i * st + 1]);
      ctx.moveTo(sx + body, sy);
      ctx.arc(sx, sy, body, 0, Math.PI * 2);
    }
    ctx.strokeStyle = '#e0452b';
    ctx.stroke();
  }

  function draw() {
    const pg = S.pg;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.fillStyle = COLORS.bg;
    ctx.fillRect(0, 0, cssW(), cssH());
    const res = pg.resolution();
    const mw = pg.map_width() * res, mh = pg.map_height() * res;
    const [mx, my] = toScreen(pg.origin_x(), pg.origin_y() + mh);
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(mapCanvas, mx, my, mw * cam.scale, mh * cam.scale);
    ctx.strokeStyle = '#9aa6b5';
    ctx.lineWidth = 1;
    ctx.strokeRect(mx, my, mw * cam.scale, mh * cam.scale);

    const info = S.info;
    const p = info.params;
    const fp = p.footprint_radius * cam.scale;
    const n = pg.robot_count();
    const many = n > 12;

    // Dynamic obstacles: routes, then discs.
    info.dynamic_obstacles.forEach((d, i) => {
      const sel = S.selected && S.selected.kind === 'dynamic' && S.selected.i === i;
      ctx.setLineDash([5, 4]);
      ctx.strokeStyle = sel ? 'rgba(142, 68, 173, 0.95)' : 'rgba(142, 68, 173, 0.5)';
      ctx.lineWidth = sel ? 2 : 1.3;
      polyline(d.waypoints.flat(), d.mode === 'loop');
      ctx.stroke();
      ctx.setLineDash([]);
      d.waypoints.forEach(([x, y], j) => {
        const [sx, sy] = toScreen(x, y);
        ctx.fillStyle = j === 0 ? COLORS.dyn : '#fff';
        ctx.strokeStyle = COLORS.dyn;
        ctx.fillRect(sx - 3.5, sy - 3.5, 7, 7);
        ctx.strokeRect(sx - 3.5, sy - 3.5, 7, 7);
      });
    });
    const dyn = pg.dynamic().slice();
    for (let k = 0; k < dyn.length; k += 3) {
      const [sx, sy] = toScreen(dyn[k], dyn[k + 1]);
      circle(sx, sy, dyn[k + 2] * cam.scale);
      ctx.fillStyle = 'rgba(142, 68, 173, 0.55)';
      ctx.fill();
      ctx.strokeStyle = COLORS.dyn;
      ctx.lineWidth = 1.5;
      ctx.stroke();
    }

    const R = pg.robots().slice();
    const st = S.stride;
    const scans = pg.scans().slice();
    const angles = S.rayAngles;
    const nr = angles.length;
    const selRobot = S.selected && S.selected.kind === 'robot' ? S.selected.i : -1;

    if (many) drawCrowd(R, st, n, selRobot, fp, p, scans, angles);
    // Paths and trails under everything robot-related (crowds: the selected robot only).
    for (let i = 0; i < n; i++) {
      if (many && i !== selRobot) continue;
      const col = robotColor(i);
      const path = S.paths[i];
      if (path && path.length >= 4) {
        ctx.strokeStyle = col;
        ctx.globalAlpha = i === selRobot || !many ? 0.9 : 0.45;
        ctx.lineWidth = i === selRobot ? 2.5 : 1.8;
        polyline(path, false);
        ctx.stroke();
        ctx.globalAlpha = 1;
      }
      const tr = S.trails[i];
      if (tr && tr.length >= 4) {
        ctx.strokeStyle = col;
        ctx.globalAlpha = 0.45;
        ctx.lineWidth = 1.5;
        ctx.setLineDash([3, 2]);
        polyline(tr, false);
        ctx.stroke();
        ctx.setLineDash([]);
        ctx.globalAlpha = 1;
      }
    }

    for (let i = 0; i < n; i++) {
      if (many && i !== selRobot) continue;
      const o = i * st;
      const x = R[o], y = R[o + 1], th = R[o + 2];
      const col = robotColor(i);
      const [sx, sy] = toScreen(x, y);
      const detail = !many || i === selRobot;
      // Sensing envelope R and security zone S.
      if (detail) {
        circle(sx, sy, p.sensing_envelope * cam.scale);
        ctx.setLineDash([4, 4]);
        ctx.strokeStyle = COLORS.env;
        ctx.lineWidth = 1;
        ctx.stroke();
        ctx.setLineDash([]);
        circle(sx, sy, p.security_zone * cam.scale);
        ctx.fillStyle = COLORS.szFill;
        ctx.fill();
        ctx.strokeStyle = COLORS.sz;
        ctx.lineWidth = 1.2;
        ctx.stroke();
      }
      // LiDAR rays: hit (red, to the hit) or miss (green, to the envelope).
      if (detail || n <= 60) {
        for (let k = 0; k < nr; k++) {
          const rng = scans[i * nr + k];
          if (Number.isNaN(rng)) continue;
          const a = th + angles[k];
          const hit = Number.isFinite(rng);
          const len = hit ? rng : p.sensing_envelope;
          const [ex, ey] = toScreen(x + Math.cos(a) * len, y + Math.sin(a) * len);
          ctx.beginPath();
          ctx.moveTo(sx, sy);
          ctx.lineTo(ex, ey);
          ctx.strokeStyle = hit ? COLORS.hit : COLORS.miss;
          ctx.lineWidth = hit ? 1.3 : 0.8;
          ctx.stroke();
          if (hit) {
            circle(ex, ey, 2.2);
            ctx.fillStyle = COLORS.hit;
            ctx.fill();
          }
        }
      }
      // Goal.
      const [gx, gy] = toScreen(R[o + 12], R[o + 13]);
      circle(gx, gy, Math.max(5, p.goal_tolerance * cam.scale));
      ctx.fillStyle = '#fff';
      ctx.fill();
      ctx.strokeStyle = col;
      ctx.lineWidth = 2;
      ctx.stroke();
      circle(gx, gy, 2);
      ctx.fillStyle = col;
      ctx.fill();
      // Start pose (ghost) with its heading handle, when the robot has left it.
      const [s0x, s0y] = toScreen(R[o + 15], R[o + 16]);
      if (S.tool === 'select' && (detail || n <= 60)) {
        const sth = R[o + 17];
        const [hx, hy] = toScreen(R[o + 15] + Math.cos(sth) * S.headingHandle, R[o + 16] + Math.sin(sth) * S.headingHandle);
        ctx.setLineDash([3, 3]);
        circle(s0x, s0y, Math.max(4, fp));
        ctx.strokeStyle = col;
        ctx.lineWidth = 1;
        ctx.stroke();
        ctx.setLineDash([]);
        ctx.beginPath();
        ctx.moveTo(s0x, s0y);
        ctx.lineTo(hx, hy);
        ctx.stroke();
        circle(hx, hy, 4);
        ctx.fillStyle = '#fff';
        ctx.fill();
        ctx.stroke();
      }
      // Reference point x_d.
      if (R[o + 19] > 0) {
        const [rx, ry] = toScreen(R[o + 5], R[o + 6]);
        ctx.save();
        ctx.translate(rx, ry);
        ctx.rotate(Math.PI / 4);
        ctx.fillStyle = col;
        ctx.strokeStyle = '#fff';
        ctx.lineWidth = 1;
        ctx.fillRect(-3.5, -3.5, 7, 7);
        ctx.strokeRect(-3.5, -3.5, 7, 7);
        ctx.restore();
      }
      // Body and heading.
      circle(sx, sy, Math.max(3.5, fp));
      ctx.fillStyle = col;
      ctx.fill();
      ctx.lineWidth = i === selRobot ? 3 : 1.5;
      ctx.strokeStyle = R[o + 11] > 0 ? '#e0452b' : i === selRobot ? '#111' : '#fff';
      ctx.stroke();
      const hl = Math.max(7, fp * 1.6);
      ctx.beginPath();
      ctx.moveTo(sx, sy);
      ctx.lineTo(sx + Math.cos(th) * hl, sy - Math.sin(th) * hl);
      ctx.strokeStyle = '#111';
      ctx.lineWidth = 2;
      ctx.stroke();
      if (R[o + 10] > 0) {
        ctx.fillStyle = '#fff';
        ctx.font = `bold ${Math.max(9, fp)}px system-ui`;
        ctx.textAlign = 'center';
        ctx.textBaseline = 'middle';
        ctx.fillText('✓', sx, sy);
      }
      if (!many) {
        ctx.fillStyle = '#1d2733';
        ctx.font = '11px system-ui';
        ctx.textAlign = 'left';
        ctx.textBaseline = 'bottom';
        ctx.fillText(String(i), sx + Math.max(4, fp) + 2, sy - Math.max(4, fp));
      }
    }

    // Tool feedback: brush outline and the robot being placed.
    if (S.hover && ['wall', 'unknown', 'erase'].includes(S.tool)) {
      const [hx, hy] = toScreen(S.hover[0], S.hover[1]);
      circle(hx, hy, Math.max(2, (S.brush + 0.5) * res * cam.scale));
      ctx.strokeStyle = S.tool === 'unknown' ? '#d9534f' : S.tool === 'erase' ? '#555' : '#2b3440';
      ctx.setLineDash([3, 3]);
      ctx.lineWidth = 1;
      ctx.stroke();
      ctx.setLineDash([]);
    }
    if (S.placing) {
      const [ax, ay] = toScreen(S.placing.start[0], S.placing.start[1]);
      const [bx, by] = toScreen(S.placing.goal[0], S.placing.goal[1]);
      ctx.strokeStyle = '#2f6fdf';
      ctx.setLineDash([6, 4]);
      ctx.beginPath();
      ctx.moveTo(ax, ay);
      ctx.lineTo(bx, by);
      ctx.stroke();
      ctx.setLineDash([]);
      circle(ax, ay, Math.max(4, fp));
      ctx.stroke();
      circle(bx, by, 6);
      ctx.stroke();
    }

    // Scale bar.
    const target = 100 / cam.scale;
    const pow = Math.pow(10, Math.floor(Math.log10(target)));
    const len = [1, 2, 5, 10].map((m) => m * pow).find((v) => v >= target) || target;
    const px = len * cam.scale;
    ctx.fillStyle = '#1d2733';
    ctx.fillRect(cssW() - 20 - px, 16, px, 3);
    ctx.font = '11px system-ui';
    ctx.textAlign = 'right';
    ctx.textBaseline = 'top';
    ctx.fillText(`${len >= 1 ? len : len.toFixed(2)} m`, cssW() - 20, 22);
  }

  return { resize, fit, draw, toWorld, toScreen, zoomAt, panBy, rebuildMap, cam, canvas };
}
