//! The robots: the light crowd style for the robots not drawn in full, and
//! the full detail (paths, trails, sensing, rays, goals, starts, reference
//! points, bodies, labels) for the others, each layer batched by colour.

use super::camera::Camera;
use super::frame::{dashed, faint, fill, line, Align, Baseline, Frame, Layer, Shape, Stroke};
use super::input::RunView;
use super::lod::{self, corners, detailed as shown_in_full, start_handles_shown};
use super::palette::{ENVELOPE, HELD, HIT, INK, MISS, PALETTE, TEXT, WHITE, ZONE, ZONE_FILL};
use super::pick::heading_handle;
use crate::sim::lidar::scan_angles;
use crate::sim::world::{Robot, World};
use glam::DVec2;
use std::f64::consts::FRAC_1_SQRT_2;

/// The robots of colour `c` among `robots`, with their indices.
pub fn of_color(robots: &[Robot], c: usize) -> impl Iterator<Item = (usize, &Robot)> {
    robots.iter().enumerate().skip(c).step_by(PALETTE.len())
}

/// Adds each robot's heading to the open path: a line `len` px from its centre.
pub fn headings<'a>(f: &mut Frame, cam: &Camera, robots: impl Iterator<Item = &'a Robot>, len: f64) {
    for r in robots {
        let s = cam.to_screen(r.pose.position);
        f.segment(s, DVec2::new(s.x + libm::cos(r.pose.theta) * len, s.y - libm::sin(r.pose.theta) * len));
    }
}

/// Adds trail `i` of `v` to the open path.
fn trail(f: &mut Frame, v: &RunView, cam: &Camera, i: usize) {
    f.poly(v.trails.points.get(i).into_iter().flatten().map(|p| cam.to_screen(*p)), false);
}

/// Every robot but the selected one, in the light crowd style.
pub fn crowd(f: &mut Frame, v: &RunView, cam: &Camera) {
    let robots = &v.world.robots;
    let n = robots.len();
    let skip = v.ui.selected_robot();
    let others = |i: usize| skip != Some(i);
    let body = (v.world.params.robot.footprint_radius * cam.scale).max(3.0);
    // Level of detail: hairlines for a big crowd.
    let w = |width: f64| if lod::thin_lines(n) { 1.0 } else { width };
    // Level of detail: above `PATHS_UP_TO` robots, only the selected robot's path.
    let paths = n <= lod::PATHS_UP_TO;
    for (c, &col) in PALETTE.iter().enumerate() {
        f.begin();
        for (i, r) in of_color(robots, c) {
            if let (true, true, Some(p)) = (paths, others(i), r.path.as_ref()) {
                f.poly(corners(p.points()).map(|q| cam.to_screen(q)), false);
            }
        }
        f.end(Layer::Crowd, None, faint(col, w(1.3), 0.4));
        f.begin();
        for (i, _) in of_color(robots, c).filter(|(i, _)| others(*i)) {
            trail(f, v, cam, i);
        }
        f.end(Layer::Crowd, None, faint(col, w(1.3), 0.35));
        f.begin();
        for (_, r) in of_color(robots, c).filter(|(i, _)| others(*i)) {
            f.circle(cam.to_screen(r.goal), 4.0);
        }
        f.end(Layer::Crowd, None, line(col, w(1.5)));
    }
    if n <= lod::RAYS_UP_TO {
        rays(f, v.world, cam, &others, (0.7, 1.1), false);
    }
    for (c, &col) in PALETTE.iter().enumerate() {
        f.begin();
        for (_, r) in of_color(robots, c).filter(|(i, _)| others(*i)) {
            f.circle(cam.to_screen(r.pose.position), body);
        }
        f.end(Layer::Crowd, fill(col), None);
    }
    f.begin();
    headings(f, cam, robots.iter().enumerate().filter(|(i, _)| others(*i)).map(|(_, r)| r), (body * 1.6).max(6.0));
    f.end(Layer::Crowd, None, line(INK, w(1.3)));
    f.begin();
    for (_, r) in robots.iter().enumerate().filter(|(i, r)| others(*i) && r.held) {
        f.circle(cam.to_screen(r.pose.position), body);
    }
    f.end(Layer::Crowd, None, line(HELD, w(1.3)));
}

/// Rays of the robots `pick` keeps: misses to the envelope, hits to the hit (and a dot there with `dots`).
fn rays(f: &mut Frame, world: &World, cam: &Camera, pick: &dyn Fn(usize) -> bool, widths: (f64, f64), dots: bool) {
    let angles = scan_angles(world.params.sensing.scan);
    let envelope = world.params.sensing.sensing_envelope;
    let ends = |hit: bool, f: &mut dyn FnMut(DVec2, DVec2)| {
        for (i, r) in world.robots.iter().enumerate() {
            if !pick(i) || r.scan.ranges.len() != angles.len() {
                continue;
            }
            let o = r.pose.position;
            for (a, &range) in angles.iter().zip(&r.scan.ranges) {
                if range.is_nan() || range.is_finite() != hit {
                    continue;
                }
                let len = if hit { range } else { envelope };
                let th = r.pose.theta + a;
                f(cam.to_screen(o), cam.to_screen(o + DVec2::new(libm::cos(th), libm::sin(th)) * len));
            }
        }
    };
    for hit in [false, true] {
        f.begin();
        ends(hit, &mut |a, b| f.segment(a, b));
        f.end(Layer::Rays, None, if hit { line(HIT, widths.1) } else { line(MISS, widths.0) });
    }
    if dots {
        f.begin();
        ends(true, &mut |_, b| f.circle(b, 2.2));
        f.end(Layer::Rays, fill(HIT), None);
    }
}

/// The robots drawn in full: all of them up to [`lod::CROWD`], else the selected one.
pub fn detailed(f: &mut Frame, v: &RunView, cam: &Camera) {
    let n = v.world.robots.len();
    let show = |i: usize| shown_in_full(n, i, v.ui);
    paths_and_trails(f, v, cam, &show);
    let (robots, p) = (&v.world.robots, &v.world.params);
    // Sensing envelope R (dashed) and security zone S.
    f.begin();
    for (_, r) in robots.iter().enumerate().filter(|(i, _)| show(*i)) {
        f.circle(cam.to_screen(r.pose.position), p.sensing.sensing_envelope * cam.scale);
    }
    f.end(Layer::Sensing, None, dashed(ENVELOPE, 1.0, &[4.0, 4.0]));
    f.begin();
    for (_, r) in robots.iter().enumerate().filter(|(i, _)| show(*i)) {
        f.circle(cam.to_screen(r.pose.position), p.sensing.security_zone * cam.scale);
    }
    f.end(Layer::Sensing, fill(ZONE_FILL), line(ZONE, 1.2));
    rays(f, v.world, cam, &show, (0.8, 1.3), true);
    goals(f, v.world, cam, &show);
    starts(f, v, cam);
    // Reference point x_d: a diamond in the robot's colour, outlined white.
    for (c, &col) in PALETTE.iter().enumerate() {
        f.begin();
        for (_, r) in of_color(robots, c).filter(|(i, r)| show(*i) && r.path.is_some()) {
            let (q, d) = (cam.to_screen(r.ref_state.position), 3.5 / FRAC_1_SQRT_2);
            let corners = [(0.0, -d), (d, 0.0), (0.0, d), (-d, 0.0)];
            f.poly(corners.map(|(x, y)| DVec2::new(q.x + x, q.y + y)), true);
        }
        f.end(Layer::Reference, fill(col), line(WHITE, 1.0));
    }
    bodies(f, v, cam, &show);
}

/// Paths and trails, under everything robot-related.
fn paths_and_trails(f: &mut Frame, v: &RunView, cam: &Camera, show: &dyn Fn(usize) -> bool) {
    let robots = &v.world.robots;
    let many = robots.len() > lod::CROWD;
    let sel = v.ui.selected_robot();
    for (c, &col) in PALETTE.iter().enumerate() {
        for selected in [false, true] {
            f.begin();
            for (i, r) in of_color(robots, c) {
                if let (true, true, Some(path)) = (show(i), (sel == Some(i)) == selected, r.path.as_ref()) {
                    f.poly(corners(path.points()).map(|q| cam.to_screen(q)), false);
                }
            }
            let alpha = if selected || !many { 0.9 } else { 0.45 };
            f.end(Layer::Paths, None, faint(col, if selected { 2.5 } else { 1.8 }, alpha));
        }
        f.begin();
        for (i, _) in of_color(robots, c).filter(|(i, _)| show(*i)) {
            trail(f, v, cam, i);
        }
        f.end(Layer::Trails, None, Some(Stroke { color: col, width: 1.5, alpha: 0.45, dash: &[3.0, 2.0] }));
    }
}

/// Goals: a white disc ringed in the robot's colour, a dot in the middle.
fn goals(f: &mut Frame, world: &World, cam: &Camera, show: &dyn Fn(usize) -> bool) {
    let robots = &world.robots;
    let goal_r = (world.params.evaluation.goal_tolerance * cam.scale).max(5.0);
    f.begin();
    for (_, r) in robots.iter().enumerate().filter(|(i, _)| show(*i)) {
        f.circle(cam.to_screen(r.goal), goal_r);
    }
    f.end(Layer::Goals, fill(WHITE), None);
    for (c, &col) in PALETTE.iter().enumerate() {
        f.begin();
        for (_, r) in of_color(robots, c).filter(|(i, _)| show(*i)) {
            f.circle(cam.to_screen(r.goal), goal_r);
        }
        f.end(Layer::Goals, None, line(col, 2.0));
        f.begin();
        for (_, r) in of_color(robots, c).filter(|(i, _)| show(*i)) {
            f.circle(cam.to_screen(r.goal), 2.0);
        }
        f.end(Layer::Goals, fill(col), None);
    }
}

/// Start ghosts (dashed), the lines to their heading handles, the handles.
fn starts(f: &mut Frame, v: &RunView, cam: &Camera) {
    let robots = &v.world.robots;
    let n = robots.len();
    let fp = v.world.params.robot.footprint_radius * cam.scale;
    for (c, &col) in PALETTE.iter().enumerate() {
        let mine = || of_color(robots, c).filter(|(i, _)| start_handles_shown(n, *i, v.ui));
        f.begin();
        for (_, r) in mine() {
            f.circle(cam.to_screen(r.start.position), fp.max(4.0));
        }
        f.end(Layer::Starts, None, dashed(col, 1.0, &[3.0, 3.0]));
        f.begin();
        for (_, r) in mine() {
            let handle = heading_handle(r.start.position, r.start.theta);
            f.segment(cam.to_screen(r.start.position), cam.to_screen(handle));
        }
        f.end(Layer::Starts, None, line(col, 1.0));
        f.begin();
        for (_, r) in mine() {
            f.circle(cam.to_screen(heading_handle(r.start.position, r.start.theta)), 4.0);
        }
        f.end(Layer::Starts, fill(WHITE), line(col, 1.0));
    }
}

/// Bodies, their outlines (held: red, selected: dark and thick), headings,
/// a tick on the robots at their goal, and index labels (few robots only).
fn bodies(f: &mut Frame, v: &RunView, cam: &Camera, show: &dyn Fn(usize) -> bool) {
    let robots = &v.world.robots;
    let sel = v.ui.selected_robot();
    let fp = v.world.params.robot.footprint_radius * cam.scale;
    let body = fp.max(3.5);
    for (c, &col) in PALETTE.iter().enumerate() {
        f.begin();
        for (_, r) in of_color(robots, c).filter(|(i, _)| show(*i)) {
            f.circle(cam.to_screen(r.pose.position), body);
        }
        f.end(Layer::Bodies, fill(col), None);
    }
    for (color, selected) in [(WHITE, false), (HELD, false), (INK, true), (HELD, true)] {
        f.begin();
        for (i, r) in robots.iter().enumerate().filter(|(i, _)| show(*i)) {
            let outline = if r.held {
                HELD
            } else if sel == Some(i) {
                INK
            } else {
                WHITE
            };
            if outline == color && (sel == Some(i)) == selected {
                f.circle(cam.to_screen(r.pose.position), body);
            }
        }
        f.end(Layer::Bodies, None, line(color, if selected { 3.0 } else { 1.5 }));
    }
    f.begin();
    headings(f, cam, robots.iter().enumerate().filter(|(i, _)| show(*i)).map(|(_, r)| r), (fp * 1.6).max(7.0));
    f.end(Layer::Bodies, None, line(INK, 2.0));
    let tick = body.max(4.5);
    f.begin();
    for (_, r) in robots.iter().enumerate().filter(|(i, r)| show(*i) && r.reached) {
        let s = cam.to_screen(r.pose.position);
        let pts = [(-0.45, 0.0), (-0.1, 0.35), (0.5, -0.4)];
        f.poly(pts.map(|(x, y)| DVec2::new(s.x + x * tick, s.y + y * tick)), false);
    }
    f.end(Layer::Bodies, None, line(WHITE, (tick * 0.22).max(1.5)));
    if robots.len() <= lod::CROWD {
        let off = fp.max(4.0);
        for (i, r) in robots.iter().enumerate() {
            let s = cam.to_screen(r.pose.position);
            f.push(Shape::Text {
                layer: Layer::Labels,
                at: DVec2::new(s.x + off + 2.0, s.y - off),
                text: i.to_string(),
                font: "11px system-ui",
                align: Align::Left,
                baseline: Baseline::Bottom,
                color: TEXT,
            });
        }
    }
}
