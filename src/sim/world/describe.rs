//! The scene in words, for a student who cannot see the canvas: a sentence
//! per robot on where it is going and what holds or steers it, read from
//! the world's own state (the page puts it in a live region).

use super::{LayerState, World};
use crate::sim::geometry::wrap_angle;
use crate::sim::lidar::RayHit;

/// Robots described one by one in [`describe_runs`]; the rest are counted.
pub const DESCRIBED_ROBOTS: usize = 8;

/// The run in words; with compare mode's second run and the two controllers'
/// names, both, each named.
pub fn describe_runs(first: &World, second: Option<(&World, [&str; 2])>) -> String {
    let one = first.describe(DESCRIBED_ROBOTS);
    match second {
        Some((w, [a, b])) => format!("Run 1, {a}: {one} Run 2, {b}: {}", w.describe(DESCRIBED_ROBOTS)),
        None => one,
    }
}

/// Rays within this of straight ahead (or behind) are "ahead" ("behind"), rad.
const AHEAD: f64 = 0.35;

/// Where angle `a` (relative to the heading, counter-clockwise) points.
fn side(a: f64) -> &'static str {
    let a = wrap_angle(a);
    if a.abs() < AHEAD {
        "ahead"
    } else if a.abs() > std::f64::consts::PI - AHEAD {
        "behind it"
    } else if a > 0.0 {
        "on its left"
    } else {
        "on its right"
    }
}

fn thing(h: RayHit) -> &'static str {
    match h {
        RayHit::Unknown => "an unknown obstacle",
        RayHit::Robot => "another robot",
        RayHit::Moving => "a moving obstacle",
        RayHit::Known | RayHit::Nothing => "a wall",
    }
}

impl World {
    /// The scene in words: the time, then a sentence per robot (at most
    /// `max_robots` of them, then how many more).
    pub fn describe(&self, max_robots: usize) -> String {
        let arrived = self.robots.iter().filter(|r| r.reached).count();
        let mut s = format!(
            "At {:.1} s, {arrived} of {} robot{} at {} goal.",
            self.time(),
            self.robots.len(),
            if self.robots.len() == 1 { "" } else { "s" },
            if self.robots.len() == 1 { "its" } else { "their" }
        );
        for i in 0..self.robots.len().min(max_robots) {
            s.push(' ');
            s.push_str(&self.describe_robot(i));
        }
        if self.robots.len() > max_robots {
            s.push_str(&format!(" {} more robots are not described.", self.robots.len() - max_robots));
        }
        s
    }

    /// One robot in words, e.g. "Robot 0 (adaptive) is 1.2 m from its goal,
    /// going round an unknown obstacle on its left."
    pub fn describe_robot(&self, i: usize) -> String {
        let Some(r) = self.robots.get(i) else { return format!("There is no robot {i}.") };
        let who = format!("Robot {i} ({})", r.controller.name());
        if r.reached {
            return format!("{who} is at its goal.");
        }
        if let Some(e) = &r.plan_error {
            return format!("{who} has no path: {e}.");
        }
        let left = (r.goal - r.pose.position).length();
        let doing = match r.layer_state(&self.params, self.time()) {
            LayerState::Waiting => "waiting, as it has made no progress for a while".to_string(),
            LayerState::Replanning => "taking a new path round what it has seen".to_string(),
            LayerState::Yielding => "giving way".to_string(),
            LayerState::Following if r.held => "held still by something just ahead (Eq. (6))".to_string(),
            LayerState::Following => self.pushed_by(i),
        };
        format!("{who} is {left:.1} m from its goal, {doing}.")
    }

    /// What pushes robot `i` from inside its security zone, in words; or how
    /// closely it follows its path when nothing does.
    fn pushed_by(&self, i: usize) -> String {
        let r = &self.robots[i];
        let zone = self.params.sensing.security_zone;
        let nearest = (0..r.scan.ranges.len())
            .filter(|&j| r.scan.ranges[j] < zone && r.scan.hit(j) != RayHit::Known)
            .min_by(|&a, &b| r.scan.ranges[a].total_cmp(&r.scan.ranges[b]));
        match nearest {
            Some(j) => format!(
                "going round {} {}, {:.1} m away",
                thing(r.scan.hit(j)),
                side(r.scan.angles[j]),
                r.scan.ranges[j]
            ),
            None => format!("following its path ({:.2} m off it)", r.ref_state.cross_track),
        }
    }
}
