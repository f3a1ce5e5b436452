//! The six families' drawings: a scene's map, robots and discs from its
//! value of the split's parameter.

use super::place::{
    heading, inline, int, map_file_name, path_distance, point_in, room, shuffled, snap, uniform, Draft, Placer,
    WALL_MARGIN,
};
use super::{Options, BOUND_SPEED, MAPF_CELL, MAPF_SCALE, MAX_ITEM_DRAWS, MIN_SEPARATION, RESOLUTION, ROOM_SEPARATION};
use crate::formats::scenario::{DynamicSpec, MapSpec};
use crate::sim::grid::Grid;
use crate::sim::obstacles::MotionMode;
use crate::sim::rng::Rng;
use glam::DVec2;
use std::f64::consts::PI;

pub(super) fn draw_mapf(
    map: &str,
    scene: &Grid,
    cells: &Grid,
    n: usize,
    o: &Options,
    r: &mut Rng,
) -> Result<Draft, String> {
    let free: Vec<DVec2> = (0..cells.height() as i64)
        .flat_map(|gy| (0..cells.width() as i64).map(move |gx| (gx, gy)))
        .filter(|&(gx, gy)| !cells.blocked(gx, gy))
        .map(|(gx, gy)| DVec2::new((gx as f64 + 0.5) * MAPF_CELL, (gy as f64 + 0.5) * MAPF_CELL))
        .collect();
    if free.len() < 2 {
        return Err(format!("{map} has fewer than two free cells"));
    }
    let mut placer = Placer::new(scene, ROOM_SEPARATION, o.max_plan_m);
    placer.fill(r, n, |r, _| {
        let s = free[int(r, 0, free.len() - 1)];
        let g = free[int(r, 0, free.len() - 1)];
        (s, heading(r), g)
    })?;
    Ok(Draft {
        known: scene.clone(),
        map_spec: MapSpec {
            resolution: Some(scene.resolution()),
            origin: Some([0.0, 0.0]),
            rows: None,
            file: Some(map_file_name(map)),
            unknown_as_free: false,
        },
        description: format!(
            "Moving AI's MAPF benchmark map {map} with {MAPF_CELL} m cells (each drawn {MAPF_SCALE} x {MAPF_SCALE} at {} m), {n} robots on random free start and goal cells.",
            scene.resolution()
        ),
        placer,
        dynamic: vec![],
    })
}

/// RVO2's Blocks (its `examples/Blocks.cpp`): agents 10 units apart from 55
/// units out in each quadrant, heading for the opposite corner at 75 units,
/// round four blocks from 10 to 40 units; here `s` metres a unit, the goals
/// of a group on a 0.5 m lattice about its corner.
pub(super) fn draw_blocks(s: f64, o: &Options, r: &mut Rng) -> Result<Draft, String> {
    let g = (o.cap(int(r, 4, 16) * 4) / 4).max(1);
    let cols = (1..=g).find(|c| c * c >= g).unwrap_or(g);
    let rows = g.div_ceil(cols);
    let span = (cols.max(rows) - 1) as f64;
    let start_far = (55.0 + 10.0 * span) * s;
    let goal_far = 75.0 * s + 0.5 * ROOM_SEPARATION * span;
    let e = snap(start_far.max(goal_far) + 0.8);
    let mut known = room(2.0 * e, 2.0 * e)?;
    let c = DVec2::splat(e + RESOLUTION);
    for (qx, qy) in [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
        let (a, b) = (c + DVec2::new(qx * 10.0 * s, qy * 10.0 * s), c + DVec2::new(qx * 40.0 * s, qy * 40.0 * s));
        known.fill_box(a.x.min(b.x), a.y.min(b.y), a.x.max(b.x), a.y.max(b.y));
    }
    let mut placer = Placer::new(&known, MIN_SEPARATION, o.max_plan_m);
    for (qx, qy) in [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
        let q = DVec2::new(qx, qy);
        let order = shuffled(r, g);
        for (m, &gm) in order.iter().enumerate() {
            let (i, j) = ((m % cols) as f64, (m / cols) as f64);
            let jitter = DVec2::new(uniform(r, -0.05, 0.05), uniform(r, -0.05, 0.05));
            let start = c + q * DVec2::new((55.0 + 10.0 * i) * s, (55.0 + 10.0 * j) * s) + jitter;
            let (gi, gj) = ((gm % cols) as f64, (gm / cols) as f64);
            let lattice = DVec2::new(gi - 0.5 * (cols - 1) as f64, gj - 0.5 * (rows - 1) as f64) * ROOM_SEPARATION;
            let goal = c - q * DVec2::splat(75.0 * s) + lattice;
            let h = heading(r);
            if let Some(why) = placer.try_add(start, h, goal) {
                return Err(format!("a robot of the blocks layout was refused: {why}"));
            }
        }
    }
    Ok(Draft {
        map_spec: inline(&known),
        known,
        description: format!(
            "RVO2's Blocks example at {s} m a unit: four groups of {g} cross to the opposite corners round four square blocks, the goals of a group 0.5 m apart."
        ),
        placer,
        dynamic: vec![],
    })
}

pub(super) fn draw_doorway(w: f64, o: &Options, r: &mut Rng) -> Result<Draft, String> {
    let (a, b, t) = (snap(uniform(r, 3.0, 5.0)), snap(uniform(r, 3.0, 5.0)), 0.2);
    let mut known = room(2.0 * a + t, b)?;
    let (x0, x1) = (RESOLUTION + a, RESOLUTION + a + t);
    let slack = (0.5 * b - 0.5 * w - 0.6).max(0.0);
    let lo = snap(RESOLUTION + 0.5 * b - 0.5 * w + uniform(r, -slack, slack));
    known.fill_box(x0, 0.0, x1, lo);
    known.fill_box(x0, lo + w, x1, b + 2.0 * RESOLUTION);
    let n = o.cap(int(r, 4, 16));
    let left = n / 2;
    let m = WALL_MARGIN;
    let (l0, l1) = (RESOLUTION + m, x0 - m);
    let (r0, r1) = (x1 + m, x1 + a - m);
    let (y0, y1) = (RESOLUTION + m, RESOLUTION + b - m);
    let mut placer = Placer::new(&known, ROOM_SEPARATION, o.max_plan_m);
    placer.fill(r, n, |r, i| {
        let (sa, sb, ga, gb) = if i < left { (l0, l1, r0, r1) } else { (r0, r1, l0, l1) };
        let s = point_in(r, sa, y0, sb, y1);
        let g = point_in(r, ga, y0, gb, y1);
        (s, heading(r), g)
    })?;
    Ok(Draft {
        map_spec: inline(&known),
        known,
        description: format!(
            "Two rooms of {a:.2} x {b:.2} m joined by a {w} m door: {left} robots on the left and {} on the right swap rooms.",
            n - left
        ),
        placer,
        dynamic: vec![],
    })
}

pub(super) fn draw_bottleneck(gap: f64, o: &Options, r: &mut Rng) -> Result<Draft, String> {
    let n = o.cap(int(r, 4, 16));
    let d = uniform(r, 0.4, 0.6);
    let t = snap(uniform(r, 0.1, 0.5));
    let h = snap(uniform(r, 3.0, 5.0));
    let first = uniform(r, 0.8, 1.4);
    let offset = uniform(r, -0.5, 0.5);
    let goal_rows = n.min(libm::floor((h - 1.0) / ROOM_SEPARATION) as usize + 1).max(1);
    let goal_cols = n.div_ceil(goal_rows);
    let left = snap(first + (n - 1) as f64 * d + 0.6);
    let right = snap(1.0 + (goal_cols - 1) as f64 * ROOM_SEPARATION + 0.6);
    let mut known = room(left + t + right, h)?;
    let (x0, x1) = (RESOLUTION + left, RESOLUTION + left + t);
    let lo = snap(RESOLUTION + 0.5 * h - 0.5 * gap);
    known.fill_box(x0, 0.0, x1, lo);
    known.fill_box(x0, lo + gap, x1, h + 2.0 * RESOLUTION);
    let yc = lo + 0.5 * gap;
    let mut placer = Placer::new(&known, MIN_SEPARATION, o.max_plan_m);
    let order = shuffled(r, n);
    for (i, &gi) in order.iter().enumerate() {
        let start = DVec2::new(x0 - first - i as f64 * d, yc + offset);
        let (c, row) = ((gi / goal_rows) as f64, (gi % goal_rows) as f64);
        let goal =
            DVec2::new(x1 + 1.0 + c * ROOM_SEPARATION, yc + (row - 0.5 * (goal_rows - 1) as f64) * ROOM_SEPARATION);
        let hd = uniform(r, -0.3, 0.3);
        if let Some(why) = placer.try_add(start, hd, goal) {
            return Err(format!("a robot of the column was refused: {why}"));
        }
    }
    Ok(Draft {
        map_spec: inline(&known),
        known,
        description: format!(
            "A column of {n} robots {d:.2} m apart through a {gap} m gap in a {t:.2} m wall, to goals on a 0.5 m lattice beyond it."
        ),
        placer,
        dynamic: vec![],
    })
}

pub(super) fn draw_lattice(side: f64, o: &Options, r: &mut Rng) -> Result<Draft, String> {
    let most = (libm::floor(side * side) as usize).clamp(8, 64);
    let n = o.cap(int(r, 8, most));
    let density = uniform(r, 0.5, 1.0);
    let points = (libm::ceil(n as f64 / density) as usize).max(n);
    let cols = (1..=points).find(|c| c * c >= points).unwrap_or(points);
    let rows = points.div_ceil(cols);
    let m = WALL_MARGIN + 0.05;
    let (bw, bh) = ((cols - 1) as f64 * ROOM_SEPARATION, (rows - 1) as f64 * ROOM_SEPARATION);
    if bw > side - 2.0 * m || bh > side - 2.0 * m {
        return Err(format!("a lattice of {cols} x {rows} goals does not fit a {side} m room"));
    }
    let known = room(side, side)?;
    let corner = point_in(r, RESOLUTION + m, RESOLUTION + m, RESOLUTION + side - m - bw, RESOLUTION + side - m - bh);
    let pick = shuffled(r, cols * rows);
    let goals: Vec<DVec2> = pick[..n]
        .iter()
        .map(|&p| corner + DVec2::new((p % cols) as f64, (p / cols) as f64) * ROOM_SEPARATION)
        .collect();
    let (lo, hi) = (RESOLUTION + WALL_MARGIN, RESOLUTION + side - WALL_MARGIN);
    let mut placer = Placer::new(&known, ROOM_SEPARATION, o.max_plan_m);
    placer.fill(r, n, |r, i| (point_in(r, lo, lo, hi, hi), heading(r), goals[i]))?;
    Ok(Draft {
        map_spec: inline(&known),
        known,
        description: format!(
            "An open {side} m room: {n} robots from random starts to goals on a 0.5 m lattice ({n} of a {cols} x {rows} block)."
        ),
        placer,
        dynamic: vec![],
    })
}

/// Clearance a waiting or resting disc keeps from every start, goal and path, m.
pub(super) const DISC_CLEAR: f64 = 0.2;

pub(super) fn draw_discs(radius: f64, o: &Options, r: &mut Rng) -> Result<Draft, String> {
    let side = snap(uniform(r, 6.0, 10.0));
    let known = room(side, side)?;
    let n = o.cap(int(r, 1, 4));
    let (lo, hi) = (RESOLUTION + WALL_MARGIN, RESOLUTION + side - WALL_MARGIN);
    let mut placer = Placer::new(&known, ROOM_SEPARATION, o.max_plan_m);
    placer.min_travel = 3.0;
    placer.fill(r, n, |r, _| (point_in(r, lo, lo, hi, hi), heading(r), point_in(r, lo, lo, hi, hi)))?;
    let fp = placer.params.robot.footprint_radius;
    let keep = radius + fp + DISC_CLEAR;
    let (e0, e1) = (RESOLUTION + radius + 0.05, RESOLUTION + side - radius - 0.05);
    let inside = |p: DVec2| p.x >= e0 && p.x <= e1 && p.y >= e0 && p.y <= e1;
    // How far from `p` along `u` the disc stays in the room.
    let reach = |p: DVec2, u: DVec2| -> f64 {
        let mut d: f64 = 0.0;
        while d < 6.0 && inside(p + u * (d + 0.05)) {
            d += 0.05;
        }
        d
    };
    let mut dynamic = vec![];
    for i in 0..placer.robots.len() {
        let discs = int(r, 1, 2);
        for _ in 0..discs {
            let placed = (0..MAX_ITEM_DRAWS).find_map(|_| draw_crossing(r, &mut placer, i, radius, keep, &reach));
            dynamic.push(placed.ok_or_else(|| format!("no place for a disc crossing robot {i}"))?);
        }
    }
    Ok(Draft {
        map_spec: inline(&known),
        description: format!(
            "An open {side} m room: {n} robots, and {} discs of radius {radius} m that cross their paths at 0.25 to 0.5 m/s without avoiding, timed to meet them.",
            dynamic.len()
        ),
        known,
        placer,
        dynamic,
    })
}

/// One draw of a disc of `radius` that crosses robot `i`'s path square to
/// it, give or take 45°, timed to meet the robot there: None (the refusal
/// counted) when it has no room to approach or to leave, or waits or rests
/// within `keep` of a robot's start, goal or path. `reach(p, u)` is how far
/// from `p` along `u` a disc stays in the room.
fn draw_crossing(
    r: &mut Rng,
    placer: &mut Placer,
    i: usize,
    radius: f64,
    keep: f64,
    reach: &dyn Fn(DVec2, DVec2) -> f64,
) -> Option<DynamicSpec> {
    let path = &placer.robots[i].path;
    let len = path.length();
    let s_meet = uniform(r, 1.0, (len - 1.0).max(1.0));
    let t_meet = s_meet / BOUND_SPEED + uniform(r, -2.0, 2.0);
    let p = path.point_at(s_meet);
    let tau = path.tangent_at(s_meet);
    let side_sign = if r.uniform() < 0.5 { 1.0 } else { -1.0 };
    let angle = side_sign * (0.5 * PI + uniform(r, -0.25 * PI, 0.25 * PI));
    let u = DVec2::from_angle(angle).rotate(tau);
    let speed = uniform(r, 0.25, 0.5);
    let (approach, exit) = (reach(p, -u).min(uniform(r, 1.5, 4.0)), reach(p, u).min(uniform(r, 1.5, 4.0)));
    // Late to the meeting: start nearer, at once.
    let approach = approach.min(speed * t_meet.max(0.0));
    let delay = (t_meet - approach / speed).max(0.0);
    let (a, b) = (p - u * approach, p + u * exit);
    let near = |x: DVec2| {
        placer
            .robots
            .iter()
            .any(|q| q.start.distance(x) < keep || q.goal.distance(x) < keep || path_distance(x, &q.path) < keep)
    };
    let why = if approach < keep + 0.3 {
        Some("disc has no room to approach")
    } else if exit < keep {
        Some("disc has no room to leave")
    } else if near(a) {
        Some("disc waits near a robot's start, goal or path")
    } else if near(b) {
        Some("disc rests near a robot's start, goal or path")
    } else {
        None
    };
    match why {
        Some(w) => {
            placer.refuse(w);
            None
        }
        None => Some(DynamicSpec {
            radius,
            speed,
            mode: MotionMode::Once,
            start_delay_s: delay,
            waypoints: vec![[a.x, a.y], [b.x, b.y]],
        }),
    }
}
