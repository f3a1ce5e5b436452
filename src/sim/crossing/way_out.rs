//! The yield to what moves and does not avoid: the ways out it tries, how
//! each is judged against the tracks within the horizon, and the choice
//! (see the module [`super`]).

use super::tracker::Tracker;
use super::{CLEARANCE, PREDICTION_STEP, SPREAD, SPREAD_ACROSS};
use crate::sim::controller::Sensed;
use crate::sim::kinematics::{saturate, DriveCommand, Pose};
use crate::sim::params::Params;
use glam::DVec2;

/// A way out the yield tries: turn by `turn` (rad, at the top turn rate,
/// with the wheels' saturation), then drive straight at `speed` (m/s,
/// negative backwards) for at most `free` metres, then stand.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Way {
    turn: f64,
    speed: f64,
    free: f64,
}

/// Where a robot at `pose` taking `way` is after `t` seconds.
fn follow(p: &Params, pose: Pose, way: Way, t: f64) -> DVec2 {
    let wmax = p.robot.max_angular_speed;
    let turning = saturate(p, way.speed, wmax * way.turn.signum());
    let (v1, w1) = (turning.v, turning.w);
    let t_turn = if way.turn == 0.0 || w1 == 0.0 { 0.0 } else { (way.turn / w1).abs() };
    let t1 = t.min(t_turn);
    let mut at = arc(pose, v1, w1, t1);
    if t > t_turn {
        let heading = pose.theta + way.turn;
        let run = (way.speed.abs() * (t - t_turn)).min(way.free.max(0.0));
        at += DVec2::from_angle(heading) * (run * way.speed.signum());
    }
    at
}

/// The position after `t` seconds of constant V = `v` and ω = `w` from `pose` (the exact arc).
fn arc(pose: Pose, v: f64, w: f64, t: f64) -> DVec2 {
    if w.abs() < 1e-9 {
        return pose.position + DVec2::from_angle(pose.theta) * (v * t);
    }
    let r = v / w;
    let (s0, c0) = (libm::sin(pose.theta), libm::cos(pose.theta));
    let (s1, c1) = (libm::sin(pose.theta + w * t), libm::cos(pose.theta + w * t));
    pose.position + DVec2::new(r * (s1 - s0), -r * (c1 - c0))
}

/// How far the robot that senses `s` can drive straight along the world
/// direction `heading`, m: to the known map's walls (three rays, from its
/// centre and from either side), to the scan's hits in its path and, with
/// sharing on, to its teammates' discs, less its footprint and a 2 cm
/// margin; at most `reach`.
pub fn free_along(p: &Params, s: &Sensed, heading: f64, reach: f64) -> f64 {
    let (fp, pose, scan) = (p.robot.footprint_radius, s.pose, s.track);
    let ahead = DVec2::from_angle(heading);
    let side = DVec2::new(-ahead.y, ahead.x);
    let mut free = reach;
    if let Some(g) = s.map {
        for off in [-0.9 * fp, 0.0, 0.9 * fp] {
            let from = pose.position + side * off;
            if let Some(d) = crate::sim::lidar::cast_grid(g, from, ahead, reach + fp + 0.02) {
                free = free.min(d - fp - 0.02);
            }
        }
    }
    for j in 0..scan.ranges.len() {
        if !scan.ranges[j].is_finite() {
            continue;
        }
        let rel = scan.hit_point(j) - pose.position;
        let (along, lateral) = (rel.dot(ahead), rel.dot(side).abs());
        if along > 0.0 && lateral < fp + 0.02 {
            free = free.min(along - fp - 0.02);
        }
    }
    if let Some(team) = s.team {
        for off in [-0.9 * fp, 0.0, 0.9 * fp] {
            if let Some(d) = team.first_mate(pose.position + side * off, ahead, reach + fp + 0.02) {
                free = free.min(d - fp - 0.02);
            }
        }
    }
    free.max(0.0)
}

/// The turns the yield tries, rad.
const TURNS: [f64; 5] = [
    0.0,
    -std::f64::consts::FRAC_PI_4,
    std::f64::consts::FRAC_PI_4,
    -std::f64::consts::FRAC_PI_2,
    std::f64::consts::FRAC_PI_2,
];
/// The speeds it tries after the turn, as shares of the top speed.
const SPEEDS: [f64; 4] = [1.0, 0.5, -0.5, -1.0];
/// How much later another way must meet a threat to replace the way kept from the last step, s.
pub const COMMIT: f64 = 0.5;
/// With the LiDAR only, a track must be this much faster than the robots'
/// top speed to be yielded to: anything slower may be a teammate, which
/// avoids by itself.
pub const LIDAR_ONLY_SPEED_FACTOR: f64 = 1.1;

/// (first contact within the horizon, least gap) of a robot moving as
/// `at(t)` against every track the yield reckons with ([`super::Track::threat`]):
/// each is a point moving at its velocity, met inside an ellipse round it
/// that grows with time, by `reach` + [`SPREAD`] t along the line of sight
/// and `reach` + [`SPREAD_ACROSS`] t across it (the velocity is an
/// estimate); sampled every [`PREDICTION_STEP`] from now.
fn judge(tracker: &Tracker, reach: f64, horizon: f64, at: impl Fn(f64) -> DVec2) -> (Option<f64>, f64) {
    let steps = libm::ceil(horizon / PREDICTION_STEP - 1e-9) as usize;
    let mut least = f64::INFINITY;
    let eye = at(0.0);
    for k in 0..=steps {
        let t = (k as f64 * PREDICTION_STEP).min(horizon);
        let robot = at(t);
        for tr in tracker.tracks.iter().filter(|t| t.threat) {
            let sight = (tr.position - eye).normalize_or_zero();
            let d = robot - (tr.position + tr.velocity * t);
            let (along, across) = (d.dot(sight), d.perp_dot(sight));
            let (a, c) = (reach + SPREAD * t, reach + SPREAD_ACROSS * t);
            let gap = (libm::sqrt((along / a) * (along / a) + (across / c) * (across / c)) - 1.0) * a;
            least = least.min(gap);
            if gap < 0.0 {
                return (Some(t), least);
            }
        }
    }
    (None, least)
}

/// Whether the robot that senses `s` may yield at all. Without the team's
/// broadcast, a robot whose scan does not see behind it (the paper's seven
/// rays) cannot back out, knowing nothing of what is there, teammates
/// included; and braking alone does not keep it out of the way of what does
/// not avoid. It then neither tracks nor yields.
pub fn can_yield(s: &Sensed) -> bool {
    s.team.is_some() || s.track.angles.iter().any(|a| a.abs() > 2.0 * std::f64::consts::FRAC_PI_3)
}

/// Marks the tracks the yield reckons with ([`super::Track::threat`]): those that
/// move ([`super::Track::moving`]) and are no teammate. With sharing on, the hits
/// on teammates made no track; with the LiDAR only, any track not faster
/// than [`LIDAR_ONLY_SPEED_FACTOR`] times the robots' top speed may be one.
/// True when there is any.
fn mark_threats(p: &Params, tracker: &mut Tracker, s: &Sensed) -> bool {
    let slowest = if s.team.is_some() { 0.0 } else { LIDAR_ONLY_SPEED_FACTOR * p.robot.max_linear_speed };
    let mut any = false;
    for t in &mut tracker.tracks {
        t.threat = t.moving() && t.velocity.length() > slowest;
        any |= t.threat;
    }
    any
}

/// The yield (see the module's text) for the robot that senses `s`, whose
/// controller chose `drive` (with Eq. (6) holding it when `held`): None
/// when `drive`, held at its V and ω, meets no threat within the horizon
/// `crossing_yield`, else the command of the way out it takes instead: of
/// standing still and of turning by 0, ±45° or ±90° and then driving
/// forwards or backwards at the top speed or half of it, as far as
/// [`free_along`] allows (forwards not while Eq. (6) holds the robot),
/// those that meet nothing within the horizon, the nearest to the command
/// (the difference of the velocities after the turn, plus 0.05 m/s a
/// radian of turn); when all meet something, the one that meets it latest,
/// then with the widest least gap. The way taken last step is kept while it
/// meets nothing.
pub fn yield_drive(
    p: &Params,
    tracker: &mut Tracker,
    s: &Sensed,
    drive: DriveCommand,
    held: bool,
    dt: f64,
) -> Option<DriveCommand> {
    let horizon = p.beyond_paper.crossing_yield;
    let reach = p.robot.footprint_radius + CLEARANCE;
    let pose = s.pose;
    if horizon <= 0.0
        || !can_yield(s)
        || !mark_threats(p, tracker, s)
        || judge(tracker, reach, horizon, |t| arc(pose, drive.v, drive.w, t)).0.is_none()
    {
        tracker.last_way = None;
        return None;
    }
    let way = choose(p, tracker, s, drive, held, reach, horizon);
    // Remembered as a direction of travel, so that the next step tries it first.
    let heading = pose.theta + way.turn + if way.speed < 0.0 { std::f64::consts::PI } else { 0.0 };
    tracker.last_way = (way.speed != 0.0).then_some((heading, way.speed.abs()));
    // Now: the turn at the top rate while it lasts longer than the step,
    // the rest of it in this step, and the straight drive.
    let wmax = p.robot.max_angular_speed;
    let speed = if way.free > 0.0 { way.speed } else { 0.0 };
    Some(saturate(p, speed, (way.turn / dt).clamp(-wmax, wmax)))
}

/// The way out [`yield_drive`] takes (see there).
fn choose(p: &Params, tracker: &Tracker, s: &Sensed, drive: DriveCommand, held: bool, reach: f64, horizon: f64) -> Way {
    let pose = s.pose;
    let vmax = p.robot.max_linear_speed;
    let wanted = DVec2::from_angle(pose.theta) * drive.v;
    let longest = vmax * horizon;
    let meets = |way: Way| judge(tracker, reach, horizon, |t| follow(p, pose, way, t));
    // The way taken last step, while it still meets nothing, is kept; when
    // it meets something, another must meet nothing, or meet it at least
    // COMMIT later, to replace it (two ways that meet at about the same time
    // would otherwise take turns, a step each, and the robot go nowhere).
    let mut kept: Option<(f64, Way)> = None;
    if let Some(way) = last_way(p, tracker, s, held, longest) {
        match meets(way).0 {
            None => return way,
            Some(t) => kept = Some((t, way)),
        }
    }
    // (meets nothing, first contact or horizon, least gap, cost, way) of the best so far.
    let mut best: Option<(bool, f64, f64, f64, Way)> = None;
    let mut consider = |way: Way| {
        let (hit, least) = meets(way);
        let velocity = DVec2::from_angle(pose.theta + way.turn) * way.speed;
        // Standing still first (braking, as the approach mode of Nav2's
        // collision monitor), then the way nearest the command.
        let cost = if way.speed == 0.0 { 0.0 } else { (velocity - wanted).length() + 0.05 * way.turn.abs() };
        let cand = (hit.is_none(), hit.unwrap_or(horizon), least, cost, way);
        let better = best.is_none_or(|b| match (cand.0, b.0) {
            (true, false) => true,
            (false, true) => false,
            (true, true) => cand.3 < b.3,
            (false, false) => cand.1 > b.1 || (cand.1 == b.1 && cand.2 > b.2),
        });
        if better {
            best = Some(cand);
        }
    };
    let stand = Way { turn: 0.0, speed: 0.0, free: 0.0 };
    consider(stand);
    for turn in TURNS {
        let fwd = free_along(p, s, pose.theta + turn, longest);
        let back = free_along(p, s, pose.theta + turn + std::f64::consts::PI, longest);
        for share in SPEEDS {
            if share > 0.0 && held && turn == 0.0 {
                continue;
            }
            let free = if share > 0.0 { fwd } else { back };
            consider(Way { turn, speed: share * vmax, free });
        }
    }
    match (best, kept) {
        (Some((false, t, ..)), Some((k, way))) if t < k + COMMIT => way,
        (Some(b), _) => b.4,
        (None, _) => stand,
    }
}

/// The way taken last step, from where the robot now stands and faces
/// (forwards or backwards, whichever turns less), as far as it is free; None
/// when there was none, or when it drives straight on while Eq. (6) holds
/// the robot.
fn last_way(p: &Params, tracker: &Tracker, s: &Sensed, held: bool, longest: f64) -> Option<Way> {
    let (heading, speed) = tracker.last_way?;
    let ahead = crate::sim::geometry::wrap_angle(heading - s.pose.theta);
    let (turn, speed) = if ahead.abs() <= std::f64::consts::FRAC_PI_2 {
        (ahead, speed)
    } else {
        (crate::sim::geometry::wrap_angle(ahead - std::f64::consts::PI), -speed)
    };
    let way = Way { turn, speed, free: free_along(p, s, heading, longest) };
    (!(speed > 0.0 && held && turn == 0.0)).then_some(way)
}
