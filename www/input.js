// Pointer input (mouse, pen and touch through pointer events): the editing
// tools, dragging start / heading / goal / waypoints / a blob of unknown
// cells (a move cursor over one), pan and zoom, pinch.
// Positions go to the handle as canvas CSS pixels; the handle converts them,
// finds the handle under the pointer (`hit_test`) and drags it
// (`drag_handle`). Nothing is simulated or measured here.

export function attachInput(canvas, S, api) {
  const pointers = new Map();
  let drag = null; // {mode, ...}
  let pinch = null;

  const local = (e) => {
    const r = canvas.getBoundingClientRect();
    const x = e.clientX - r.left;
    // Compare mode's split views share the camera: a point in either half is the same world point.
    if (S.split) { const h = r.width / 2; return [(x % h) + h / 2, e.clientY - r.top]; }
    return [x, e.clientY - r.top];
  };
  const toWorld = (sx, sy) => S.pg.to_world(sx, sy);

  function paintAt(x, y) {
    const pg = S.pg;
    try {
      const tool = pg.tool(), brush = pg.brush();
      const n = tool === 'erase' ? pg.erase(x, y, brush)
        : pg.paint(tool === 'wall' ? 'known' : 'unknown', x, y, brush, true);
      if (n > 0) S.strokeDirty = true; // the frame loop syncs the world once per frame
    } catch (err) {
      api.guard(err, true); // off the map mid-stroke: ignore quietly
    }
  }

  function paintSegment(a, b) {
    const step = Math.max(S.pg.resolution() * 0.5, S.pg.resolution() * S.pg.brush() * 0.5);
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

  function showPlacing() {
    const p = S.placing;
    if (p) S.pg.set_placing(p.start[0], p.start[1], p.goal[0], p.goal[1]);
    else S.pg.clear_placing();
  }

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
    const w = toWorld(sx, sy);
    if (e.button === 1 || e.button === 2) {
      drag = { mode: 'pan', last: [sx, sy], moved: 0 };
      return;
    }
    const pg = S.pg;
    switch (S.pg.tool()) {
      case 'select': {
        const hit = pg.hit_test(sx, sy);
        if (hit && hit.kind === 'blob') {
          // A red box: the whole blob of unknown cells follows the pointer, one undo step.
          pg.begin_stroke();
          drag = { mode: 'handle', hit, moved: 0 };
        } else if (hit && hit.kind !== 'dynamic') {
          api.select(hit.kind === 'waypoint' ? { kind: 'dynamic', index: hit.obstacle } : { kind: 'robot', index: hit.robot });
          pg.begin_stroke();
          drag = { mode: 'handle', hit, moved: 0 };
        } else {
          if (hit) api.select({ kind: 'dynamic', index: hit.obstacle });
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
        showPlacing();
        drag = { mode: 'place' };
        break;
      case 'dynamic': {
        if (S.routeDraft == null) {
          const i = api.act(() => pg.add_dynamic(w[0], w[1], 0.2, 0.15, 'ping_pong'));
          if (i !== undefined) {
            S.routeDraft = i;
            api.select({ kind: 'dynamic', index: i });
            api.hint('Click to add route points; click the last point again, double-click or press Enter to finish.');
          }
        } else if (pg.near_route_end(S.routeDraft, sx, sy)) {
          finishRoute();
        } else {
          api.act(() => pg.add_waypoint(S.routeDraft, w[0], w[1]));
        }
        break;
      }
    }
  }

  function move(e) {
    const [sx, sy] = local(e);
    if (pointers.has(e.pointerId)) pointers.set(e.pointerId, [sx, sy]);
    S.pg.set_hover(sx, sy);
    if (!drag) {
      const hit = S.pg.tool() === 'select' && pointers.size === 0 ? S.pg.hit_test(sx, sy) : null;
      canvas.style.cursor = hit && hit.kind === 'blob' ? 'move' : '';
    }
    if (pinch && pointers.size === 2) {
      const [a, b] = [...pointers.values()];
      const dist = Math.hypot(a[0] - b[0], a[1] - b[1]);
      const mid = [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2];
      S.pg.pan_by(mid[0] - pinch.mid[0], mid[1] - pinch.mid[1]);
      if (pinch.dist > 0) S.pg.zoom_at(mid[0], mid[1], dist / pinch.dist);
      pinch = { dist, mid };
      return;
    }
    if (!drag) return;
    const pg = S.pg;
    switch (drag.mode) {
      case 'pan':
        drag.moved += Math.abs(sx - drag.last[0]) + Math.abs(sy - drag.last[1]);
        pg.pan_by(sx - drag.last[0], sy - drag.last[1]);
        drag.last = [sx, sy];
        break;
      case 'paint': {
        const w = toWorld(sx, sy);
        paintSegment(drag.last, w);
        drag.last = w;
        break;
      }
      case 'place':
        S.placing.goal = toWorld(sx, sy);
        showPlacing();
        break;
      case 'handle': {
        drag.moved = 1;
        const hit = drag.hit;
        api.act(() => pg.drag_handle(hit, sx, sy), true);
        break;
      }
    }
  }

  function endDrag(commit) {
    if (!drag) return;
    const pg = S.pg;
    const d = drag;
    drag = null;
    if (d.mode === 'handle' || d.mode === 'paint') {
      pg.end_stroke();
      S.strokeDirty = false;
      api.changed();
    }
    if (d.mode === 'pan' && d.deselect && d.moved < 4 && commit) api.select(null);
    if (d.mode === 'place') {
      const p = S.placing;
      S.placing = null;
      showPlacing();
      if (!commit) return;
      let [gx, gy] = p.goal;
      if (Math.hypot(gx - p.start[0], gy - p.start[1]) < 0.15) {
        gx = p.start[0] + 1.0;
        gy = p.start[1];
      }
      const th = Math.atan2(gy - p.start[1], gx - p.start[0]);
      const i = api.act(() => pg.add_robot(p.start[0], p.start[1], th, gx, gy, api.controllerKind()));
      if (i !== undefined) api.select({ kind: 'robot', index: i });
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
  canvas.addEventListener('pointerleave', () => S.pg.clear_hover());
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  canvas.addEventListener('dblclick', () => { if (S.pg.tool() === 'dynamic') finishRoute(); });
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    const [sx, sy] = local(e);
    S.pg.zoom_at(sx, sy, Math.exp(-e.deltaY * (e.deltaMode === 1 ? 0.05 : 0.0015)));
  }, { passive: false });
}
