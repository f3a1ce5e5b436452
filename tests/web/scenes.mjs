// Generated scenes for the page tests: a seeded generator (SplitMix32-like,
// so the same index always gives the same scene on every machine) that
// writes version-1 scenario JSON with an open map, pillars, several robots,
// unknown boxes, dynamic obstacles, range noise, either scan and the remedies
// on or off.

/** A seeded generator of floats in [0, 1) (mulberry32). */
export function rng(seed) {
  let a = seed >>> 0;
  const next = () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  return {
    next,
    range: (lo, hi) => lo + (hi - lo) * next(),
    int: (lo, hi) => lo + Math.floor(next() * (hi - lo + 1)), // inclusive
    pick: (xs) => xs[Math.floor(next() * xs.length)],
  };
}

/** Every remedy beyond the paper at its off setting (the paper's controller). */
export const REMEDIES_OFF = {
  turn_commit_angle: Math.PI + 0.1,
  min_tracked_speed: 0,
  keep_right_gain: 0,
  goal_repulsion_radius: 0,
  known_wall_zone: 0,
  stall_time: 0,
  gain_leakage: 0,
  repulsion_filter_time: 0,
  crossing_yield: 0,
  sharing: 0,
};

const round = (v, d = 3) => Number(v.toFixed(d));

/**
 * Scene `k` of the generated set: 2-8 robots on a 6-10 m map with a border
 * wall and a few pillars; unknown boxes; 1-3 dynamic obstacles (loop,
 * ping_pong, once); range noise 0.01-0.03 m in most; the 360-ray scan in
 * some; A* instead of Jump Point Search in a quarter; the remedies all on,
 * all off or partly off; a varied seed and dt.
 */
export function generatedScene(k, { robots: nRobots, duration = 100 } = {}) {
  const r = rng(0x5eed0000 + k * 7919);
  const res = 0.05;
  const W = r.int(120, 200);
  const H = r.int(100, 160);
  const grid = Array.from({ length: H }, () => new Array(W).fill('.'));
  for (let x = 0; x < W; x++) { grid[0][x] = '#'; grid[H - 1][x] = '#'; }
  for (let y = 0; y < H; y++) { grid[y][0] = '#'; grid[y][W - 1] = '#'; }
  // Pillars, in cells (row 0 of `grid` is the bottom row here; reversed when written).
  const pillars = [];
  const nPillars = r.int(2, 6);
  for (let i = 0; i < nPillars; i++) {
    const w = r.int(4, 10), h = r.int(4, 10);
    const x0 = r.int(20, W - 20 - w), y0 = r.int(20, H - 20 - h);
    pillars.push([x0, y0, x0 + w, y0 + h]);
    for (let y = y0; y < y0 + h; y++) for (let x = x0; x < x0 + w; x++) grid[y][x] = '#';
  }
  // Metres to the nearest wall cell of (x, y) (border or pillar), a lower bound is enough.
  const wallDist = (x, y) => {
    let d = Math.min(x - res, (W - 1) * res - x, y - res, (H - 1) * res - y);
    for (const [x0, y0, x1, y1] of pillars) {
      const dx = Math.max(x0 * res - x, 0, x - x1 * res);
      const dy = Math.max(y0 * res - y, 0, y - y1 * res);
      d = Math.min(d, Math.hypot(dx, dy));
    }
    return d;
  };
  const taken = [];
  const freePoint = (clear, apart) => {
    for (let tries = 0; tries < 10000; tries++) {
      const x = r.range(0.5, W * res - 0.5), y = r.range(0.5, H * res - 0.5);
      if (wallDist(x, y) < clear) continue;
      if (taken.some(([a, b]) => Math.hypot(a - x, b - y) < apart)) continue;
      return [round(x), round(y)];
    }
    throw new Error(`scene ${k}: no free point`);
  };
  const n = nRobots ?? 2 + ((k * 3) % 7); // 2 to 8, every count in the first seven scenes
  const ctrls = ['adaptive', 'conventional', 'goal_attracted'];
  const robots = [];
  for (let i = 0; i < n; i++) {
    const s = freePoint(0.45, 0.7);
    taken.push(s);
    let g;
    for (;;) {
      g = freePoint(0.45, 0.7);
      if (Math.hypot(g[0] - s[0], g[1] - s[1]) > 3.0) break;
    }
    taken.push(g);
    // Mostly path followers; now and then the goal-attracted one.
    const controller = r.next() < 0.15 ? ctrls[2] : ctrls[r.int(0, 1)];
    robots.push({ start: [s[0], s[1], round(r.range(-Math.PI, Math.PI), 4)], goal: g, controller });
  }
  const unknown = [];
  for (let i = r.int(1, 4); i > 0; i--) {
    const [cx, cy] = freePoint(0.5, 0.8);
    const hw = r.range(0.1, 0.25), hh = r.range(0.1, 0.25);
    unknown.push({ box: [round(cx - hw), round(cy - hh), round(cx + hw), round(cy + hh)] });
  }
  const modes = ['loop', 'ping_pong', 'once'];
  const dynamic = [];
  for (let i = r.int(1, 3); i > 0; i--) {
    const pts = [];
    for (let j = r.int(2, 4); j > 0; j--) pts.push(freePoint(0.4, 0));
    dynamic.push({
      radius: round(r.range(0.12, 0.3)),
      speed: round(r.range(0.1, 0.4)),
      mode: modes[(k + i) % 3],
      start_delay_s: round(r.range(0, 10), 2),
      waypoints: pts,
    });
  }
  const params = {};
  const remedies = k % 3; // 0: defaults (on), 1: all off, 2: some off
  if (remedies === 1) Object.assign(params, REMEDIES_OFF);
  if (remedies === 2) {
    for (const [name, off] of Object.entries(REMEDIES_OFF)) if (r.next() < 0.5) params[name] = off;
    params.stall_time ??= round(r.range(1, 8), 2);
  }
  if (k % 4 !== 3) params.range_noise_std = round(r.range(0.01, 0.03), 4);
  if (k % 3 === 0 || k === 7) params.scan = 'full360';
  if (k % 4 === 1) params.planner = 'astar';
  return {
    version: 1,
    name: `generated-${k}`,
    description: `generated scene ${k}: ${n} robots, ${dynamic.length} moving obstacles, ${unknown.length} unknown boxes`,
    map: { resolution: res, origin: [0, 0], rows: grid.reverse().map((row) => row.join('')) },
    unknown_obstacles: unknown,
    dynamic_obstacles: dynamic,
    robots,
    params,
    sim: { dt: [0.02, 0.01, 0.04][k % 5 === 4 ? 1 : k % 7 === 6 ? 2 : 0], duration_s: duration, seed: r.int(1, 2 ** 31) * 4096 + k },
  };
}

/** A 20 m room (400 x 400 cells) with `n` robots on a grid, each crossing to
 * the mirror point across the room, and one person walking to and fro: the
 * crowd of the page tests and of scripts/bench-web.mjs. */
export function crowd(n, name = `crowd-${n}`) {
  const cells = 400, res = 0.05, side = cells * res;
  const rows = [];
  for (let r = 0; r < cells; r++) rows.push(r === 0 || r === cells - 1 ? '#'.repeat(cells) : `#${'.'.repeat(cells - 2)}#`);
  const cols = Math.ceil(Math.sqrt(n));
  const gap = (side - 2) / cols;
  const robots = [];
  for (let i = 0; i < n; i++) {
    const x = 1 + gap * (i % cols) + gap / 2, y = 1 + gap * Math.floor(i / cols) + gap / 2;
    const gx = side - x, gy = side - y;
    robots.push({ start: [x, y, Math.atan2(gy - y, gx - x)], goal: [gx, gy], controller: 'adaptive' });
  }
  return {
    version: 1, name, description: `${n} robots crossing a 20 m room`,
    map: { resolution: res, origin: [0, 0], rows },
    dynamic_obstacles: [{ radius: 0.25, speed: 0.2, mode: 'ping_pong', waypoints: [[2, 10], [18, 10]] }],
    robots, sim: { dt: 0.02, duration_s: 600, seed: 1 },
  };
}
