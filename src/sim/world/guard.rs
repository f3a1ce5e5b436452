//! The clearance guard (beyond the paper, `clearance_guard`): the last check
//! on a drive command before the robot moves. No step forward may bring the
//! robot's disc nearer than the guard to anything it knows of, or nearer
//! still where it already is closer: the walls of its own map, what its
//! scan sees ahead, and, with `share_state` on, the other robots' broadcast
//! positions (each allowing for the other's own step at top speed). Turning
//! on the spot never changes a disc's clearance, so only the forward speed
//! is cut; the robot then turns, and the controller finds another way.

use super::maps::StaticMaps;
use super::Robot;
use crate::sim::discs::DiscSet;
use crate::sim::kinematics::{saturate, DriveCommand};
use crate::sim::params::Params;
use glam::DVec2;

/// `cmd` for robot `i` (its forward speed cut to zero if the step would break the guard);
/// `clear` is the robot's [`StaticMaps::static_clear`] where it stands.
/// `discs` holds the robots' broadcast discs first, `robots` of them; what follows (the
/// moving obstacles) is never read: a moving thing is known only through the scan.
/// `apart` is a lower bound on the gap between robot `i`'s disc and every other
/// robot's (`-inf` when none is known): a robot that far off cannot break the guard.
pub(super) fn guard(
    p: &Params,
    (maps, clear): (&StaticMaps, f64),
    (discs, robots, apart): (&DiscSet, usize, f64),
    i: usize,
    r: &Robot,
    cmd: DriveCommand,
    dt: f64,
) -> DriveCommand {
    let margin = p.beyond_paper.clearance_guard;
    if margin <= 0.0 || cmd.v <= 0.0 {
        return cmd;
    }
    let (fp, step) = (p.robot.footprint_radius, cmd.v * dt);
    // A gap may not fall below the margin, nor fall at all once below it.
    let breaks = |before: f64, after: f64| after < margin && after < before;
    for (&a, &d) in r.scan.angles.iter().zip(&r.scan.ranges) {
        // A hit the whole step away stays beyond the margin whatever the ray's angle.
        if !(d.is_finite() && d - fp - step < margin) {
            continue;
        }
        let toward = libm::cos(a);
        if toward > 0.0 && breaks(d - fp, d - fp - step * toward) {
            return saturate(p, 0.0, cmd.w);
        }
    }
    // Where the robot would be after the step (its heading's sine and cosine are
    // taken only where a wall or a robot is near enough to need them).
    let now = r.pose.position;
    let next = || now + DVec2::from_angle(r.pose.theta) * step;
    if !maps.known_clear_of((now, clear), step, fp) {
        let (wall_now, wall_next) = maps.known_clearances((now, clear), next(), fp);
        if breaks(wall_now, wall_next) {
            return saturate(p, 0.0, cmd.w);
        }
    }
    let theirs = p.robot.max_linear_speed * dt;
    // A step that breaks the guard to a robot starts less than the margin, the step
    // and its own step away from it (a hair kept for rounding).
    let near = apart < margin + step + theirs + 1e-9;
    if p.beyond_paper.share_state > 0.0
        && near
        && robot_breaks((discs, robots), i, (now, next()), (fp, step, theirs), margin)
    {
        return saturate(p, 0.0, cmd.w);
    }
    cmd
}

/// True when the step of robot `i` from `now` to `next` (`step` long, its
/// disc `fp` in radius) breaks the guard's `margin` to another robot's
/// broadcast disc, which may step `theirs` towards it too (at most at top speed).
pub(super) fn robot_breaks(
    (discs, robots): (&DiscSet, usize),
    i: usize,
    (now, next): (DVec2, DVec2),
    (fp, step, theirs): (f64, f64, f64),
    margin: f64,
) -> bool {
    let breaks = |before: f64, after: f64| after < margin && after < before;
    let (mut hit, bound) = (false, margin + fp + step + theirs);
    // Farther than this, a robot's disc (a footprint) neither breaks the
    // guard nor lowers the bound: the query may pass it by unread.
    let far = bound + 2.0 * fp + step + 1e-6;
    let mut check = |j: usize, c: DVec2| {
        if j == i || j >= robots || now.distance_squared(c) > far * far {
            return f64::INFINITY;
        }
        let q = &discs.discs[j];
        let before = now.distance(q.center) - q.radius - fp;
        let after = next.distance(q.center) - q.radius - fp - theirs;
        hit |= breaks(before, after);
        (before - step).max(0.0)
    };
    // A robot that breaks the guard comes within `bound` of us. When the
    // buckets near enough are all among those the ring search visits
    // first, they alone decide, as they do in it.
    if !discs.visit_near(now, bound + 1e-6, |j, c| {
        check(j, c);
    }) {
        discs.least_at(now, bound, fp, check);
    }
    hit
}
