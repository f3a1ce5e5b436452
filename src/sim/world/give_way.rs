//! The right of way between robots that meet head-on (beyond the paper,
//! `yield_time`; needs `share_state`).

use super::{Robot, World};
use glam::DVec2;

/// Two robots meet head-on for the right of way when their paths' directions
/// where they stand make a cosine below minus this (more than about 120 degrees apart).
const HEAD_ON: f64 = 0.5;

impl World {
    /// The right of way (beyond the paper, `yield_time`; needs `share_state`):
    /// a robot without progress for `yield_time` whose nearest robot, within
    /// the security zone, is not at its goal and meets it head-on (their
    /// paths run against each other where they stand) compares their broadcast
    /// priorities: the one without progress for longer goes first, the
    /// lower index on a tie (the waiting-time priorities of PIBT, Okumura et
    /// al., Artificial Intelligence 2022). The other gives way: its reference
    /// point is held `yield_distance` back along its path for as long as it
    /// takes to drive there at the reference speed, and `yield_time` more,
    /// so that it backs out of a door or a gap; a robot that gives way into
    /// another one that has made no progress makes that one give way in turn
    /// once its own time comes (the backing out cascades).
    pub(super) fn give_way(&mut self) {
        let World { params: p, robots, scratch, time, .. } = self;
        let (t, b, fp) = (*time, &p.beyond_paper, p.robot.footprint_radius);
        let zone = p.sensing.security_zone;
        let n = robots.len();
        scratch.yielders.clear();
        let waited = |r: &Robot| t - r.stall.progress_since;
        for (i, r) in robots.iter().enumerate() {
            if !scratch.active[i] || r.reached || r.stall.yield_until > t || waited(r) < b.yield_time {
                continue;
            }
            let (d, j) = nearest_robot(scratch, i, n, (zone, fp));
            if d >= zone || robots[j].reached {
                continue;
            }
            let (mine, theirs) = (waited(r), if scratch.active[j] { waited(&robots[j]) } else { 0.0 });
            if !(theirs > mine || (theirs == mine && j < i)) {
                continue;
            }
            // Only robots that meet head-on (their paths run against each other where they
            // stand) settle the right of way: in a crowd going one way nobody backs out.
            let heading = |k: usize| {
                let q = &robots[k];
                q.path.as_ref().map_or(DVec2::ZERO, |path| path.tangent_at(q.reference.s_robot))
            };
            if heading(i).dot(heading(j)) > -HEAD_ON {
                continue;
            }
            scratch.yielders.push(i);
        }
        for &i in &scratch.yielders {
            let r = &mut robots[i];
            let w = &mut r.stall;
            // Long enough to drive back there at the reference speed, then to wait `yield_time`.
            let hold = b.yield_time + b.yield_distance / p.tracking.nominal_speed.max(1e-3);
            (w.yield_until, w.yield_at, w.yield_aside) =
                (t + hold, (r.reference.s_robot - b.yield_distance).max(0.0), DVec2::ZERO);
            (w.progress_since, w.best_left) = (t + hold, f64::INFINITY);
            w.yields += 1;
        }
    }
}

/// The nearest other robot to acting robot `i` after the move (the distance
/// between the discs and its index; of two as near, the one the search meets first) when it
/// is nearer than `zone`; else something no nearer than it. The evaluation's
/// query met it when that query went farther than it (every robot it did not
/// visit lies farther off); else a query of its own within the zone finds it.
fn nearest_robot(scratch: &super::step::Scratch, i: usize, n: usize, (zone, fp): (f64, f64)) -> (f64, usize) {
    let (met, reach) = scratch.nearest[i];
    if met.0 < reach {
        return met;
    }
    let pos = scratch.bodies.discs[i].center;
    let mut nearest = (f64::INFINITY, usize::MAX);
    // A robot farther than this is beyond the zone: it cannot be the one that counts.
    let far = zone + 2.0 * fp + 1e-6;
    scratch.bodies.least_at(pos, zone, fp, |j, c| {
        let d = if j == i || j >= n || pos.distance_squared(c) > far * far {
            f64::INFINITY
        } else {
            pos.distance(c) - 2.0 * fp
        };
        if d < nearest.0 {
            nearest = (d, j);
        }
        d
    });
    nearest
}
