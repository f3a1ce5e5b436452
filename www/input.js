// Pointer input (mouse, pen and touch through pointer events): the editing
// tools, dragging start / heading / goal / waypoints, pan and zoom, pinch.
// Every change goes to the handle as a command; nothing is simulated here.

export function attachInput(canvas, S, view, api) {
  const pointers = new Map();
  let drag = null; // {mode, ...}
  let pinch = null;

  const local = (e) => {
    const r = canvas.getBoundingClientRect();
    return [e.clientX - r.left, e.clientY - r.top];
  };

  function robotAt(sx, sy) {
    const pg = S.pg;
    const R = pg.robots().slice();
    const st = S.stride;
    const n = pg.robot_count();
    const fp = Math.max(6, S.info.params.footprint_radius * view.cam.scale) + 3;
    const near = (x, y, r) => {
      const [px, py] = view.toScreen(x, y);
      return Math.hypot(px - sx, py - sy) <= r;
    };
    for (let i = n - 1; i >= 0; i--) {
      const o = i * st;
      const th = R[o + 17];
      const hx = R[o + 15] + Math.cos(th) * S.headingHandle, hy = R[o + 16] + Math.sin(th) * S.headingHandle;
      if (near(hx, hy, 9)) return { mode: 'heading', i };
    }
    for (let i = n - 1; i >= 0; i--) {
      if (near(R[i * st + 12], R[i * st + 13], 10)) return { mode: 'goal', i };
    }
    for (let i = n - 1; i >= 0; i--) {
      const o = i * st;
      if (near(R[o + 15], R[o + 16], fp) || near(R[o], R[o + 1], fp)) return { mode: 'start', i };
    }
    const dyn = S.info.dynamic_obstacles;
    for (let i = dyn.length - 1; i >= 0; i--) {
      for (let j = dyn[i].waypoints.length - 1; j >= 0; j--) {
        const [x, y] = dyn[i].waypoints[j];
        if (near(x, y, 8)) return { mode: 'waypoint', i, j };
      }
    }
    const now = pg.dynamic().slice();
    for (let k = 0; k < now.length; k += 3) {
      if (near(now[k], now[k + 1], Math.max(8, now[k + 2] * view.cam.scale))) return { mode: 'dynamic', i: k / 3 };
    }
    return null;
  }

  function paintAt(x, y) {
    const pg = S.pg;
    try {
      const n = S.tool === 'erase' ? pg.erase(x, y, S.brush)
        : pg.paint(S.tool === 'wall' ? 'known' : 'unknown', x, y, S.brush, true);
      if (n > 0) S.strokeDirty = true; // the frame loop syncs the world once per frame
    } catch (err) {
      api.guard(err, true); // off the map mid-stroke: ignore quietly
    }
  }

  function paintSegment(a, b) {
    const step = Math.max(S.pg.resolution() * 0.5, S.pg.resolution() * S.brush * 0.5);
    const d = Math.hypot(b[0] - a[0], b[1] - a[1]);
    const k = Math.max(1, Math.ceil(d / step));
    for (let s = 1; s <= k; s++) paintAt(a[0] + ((b[0] - a[0]) * s) / k, a[1] + ((b[1] - a[1]) * s) / k);
  }

  function finishRoute() {
    if (S.routeDraft != null) {
      S.routeDraft = null;
      api.hint();
    }
  }
  api.finishRoute = finishRoute;

  function down(e) {
    try { canvas.setPointerCapture(e.pointerId); } catch (_) { /* synthetic pointers cannot be captured */ }
    const [sx, sy] = local(e);
    pointers.set(e.pointerId, [sx, sy]);
    if (pointers.size === 2) {
      endDrag(false);
      const [a, b] = [...pointers.values()];
      pinch = { dist: Math.hypot(a[0] - b[0], a[1] - b[1]), mid: [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2] };
      return;
    }
    if (pointers.size > 2) return;
    const w = view.toWorld(sx, sy);
    if (e.button === 1 || e.button === 2) {
      drag = { mode: 'pan', last: [sx, sy], moved: 0 };
      return;
    }
    const pg = S.pg;
    switch (S.tool) {
      case 'select': {
        const hit = robotAt(sx, sy);
        if (hit && hit.mode !== 'dynamic') {
          api.select(hit.mode === 'waypoint' ? { kind: 'dynamic', i: hit.i } : { kind: 'robot', i: hit.i });
          pg.begin_stroke();
          drag = { ...hit, moved: 0 };
        } else {
          if (hit) api.select({ kind: 'dynamic', i: hit.i });
          drag = { mode: 'pan', last: [sx, sy], moved: 0, deselect: !hit };
        }
        break;
      }
      case 'wall':
      case 'unknown':
      case 'erase':
        pg.begin_stroke();
        drag = { mode: 'paint', last: w };
        paintAt(w[0], w[1]);
        break;
      case 'robot':
        S.placing = { start: w, goal: w };
        drag = { mode: 'place' };
        break;
      case 'dynamic': {
        if (S.routeDraft == null) {
          const i = api.act(() => pg.add_dynamic(w[0], w[1], 0.2, 0.15, 'ping_pong'));
          if (i !== undefined) {
            S.routeDraft = i;
            api.select({ kind: 'dynamic', i });
            api.hint('Click to add route points; click the last point again, double-click or press Enter to finish.');
          }
        } else {
          const d = S.info.dynamic_obstacles[S.routeDraft];
          const last = d && d.waypoints[d.waypoints.length - 1];
          if (last) {
            const [lx, ly] = view.toScreen(last[0], last[1]);
            if (Math.hypot(lx - sx, ly - sy) < 6) {
              finishRoute();
              break;
            }
          }
          api.act(() => pg.add_waypoint(S.routeDraft, w[0], w[1]));
        }
        break;
      }
    }
  }

  function move(e) {
    const [sx, sy] = local(e);
    if (pointers.has(e.pointerId)) pointers.set(e.pointerId, [sx, sy]);
    S.hover = view.toWorld(sx, sy);
    if (pinch && pointers.size === 2) {
      const [a, b] = [...pointers.values()];
      const dist = Math.hypot(a[0] - b[0], a[1] - b[1]);
      const mid = [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2];
      view.panBy(mid[0] - pinch.mid[0], mid[1] - pinch.mid[1]);
      if (pinch.dist > 0) view.zoomAt(mid[0], mid[1], dist / pinch.dist);
      pinch = { dist, mid };
      return;
    }
    if (!drag) return;
    const w = view.toWorld(sx, sy);
    const pg = S.pg;
    switch (drag.mode) {
      case 'pan':
        drag.moved += Math.abs(sx - drag.last[0]) + Math.abs(sy - drag.last[1]);
        view.panBy(sx - drag.last[0], sy - drag.last[1]);
        drag.last = [sx, sy];
        break;
      case 'paint':
        paintSegment(drag.last, w);
        drag.last = w;
        break;
      case 'place':
        S.placing.goal = w;
        break;
      case 'start':
        drag.moved = 1;
        api.act(() => pg.set_robot_start(drag.i, w[0], w[1]), true);
        break;
      case 'goal':
        drag.moved = 1;
        api.act(() => pg.set_robot_goal(drag.i, w[0], w[1]), true);
        break;
      case 'heading': {
        drag.moved = 1;
        const R = pg.robots().slice();
        const o = drag.i * S.stride;
        api.act(() => pg.set_robot_heading(drag.i, Math.atan2(w[1] - R[o + 16], w[0] - R[o + 15])), true);
        break;
      }
      case 'waypoint':
        drag.moved = 1;
        api.act(() => pg.move_waypoint(drag.i, drag.j, w[0], w[1]), true);
        break;
    }
  }

  function endDrag(commit) {
    if (!drag) return;
    const pg = S.pg;
    const d = drag;
    drag = null;
    if (['start', 'goal', 'heading', 'waypoint', 'paint'].includes(d.mode)) {
      pg.end_stroke();
      S.strokeDirty = false;
      api.changed();
    }
    if (d.mode === 'pan' && d.deselect && d.moved < 4 && commit) api.select(null);
    if (d.mode === 'place') {
      const p = S.placing;
      S.placing = null;
      if (!commit) return;
      let [gx, gy] = p.goal;
      if (Math.hypot(gx - p.start[0], gy - p.start[1]) < 0.15) {
        gx = p.start[0] + 1.0;
        gy = p.start[1];
      }
      const th = Math.atan2(gy - p.start[1], gx - p.start[0]);
      const i = api.act(() => pg.add_robot(p.start[0], p.start[1], th, gx, gy, api.controllerKind()));
      if (i !== undefined) api.select({ kind: 'robot', i });
    }
  }

  function up(e) {
    pointers.delete(e.pointerId);
    if (pinch) {
      if (pointers.size < 2) pinch = null;
      return;
    }
    endDrag(e.type === 'pointerup');
  }

  canvas.addEventListener('pointerdown', down);
  canvas.addEventListener('pointermove', move);
  canvas.addEventListener('pointerup', up);
  canvas.addEventListener('pointercancel', up);
  canvas.addEventListener('pointerleave', () => { S.hover = null; });
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  canvas.addEventListener('dblclick', () => { if (S.tool === 'dynamic') finishRoute(); });
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    const [sx, sy] = local(e);
    view.zoomAt(sx, sy, Math.exp(-e.deltaY * (e.deltaMode === 1 ? 0.05 : 0.0015)));
  }, { passive: false });
}
