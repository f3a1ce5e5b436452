//! Per-robot metrics (model.md §7) as a run goes: the accumulator
//! ([`MetricsAcc`]) of each step's sample; the report at the end in
//! [`report`], the telemetry rows in [`telemetry`].

use crate::sim::params::EvaluationParams;

pub mod report;
pub mod telemetry;

pub use report::RobotReport;
pub use telemetry::{TelemetryRow, CSV_HEADER};

/// Below this linear speed a turning robot turns in place, m/s (issue 15: 1 cm/s).
pub const TURN_IN_PLACE_SPEED: f64 = 0.01;
/// Above this angular speed a robot below [`TURN_IN_PLACE_SPEED`] turns in place, rad/s.
pub const TURN_IN_PLACE_RATE: f64 = 0.5;
/// How far the robot's projection onto its path must pass its best mark so
/// far to count as progress, m (see [`MetricsAcc::no_progress_max`]).
pub const PROGRESS_STEP: f64 = 0.1;
/// The arrival deadline's speed: the reference point's nominal 0.15 m/s (issue 15's target).
pub const DEADLINE_SPEED: f64 = 0.15;
/// The arrival deadline's factor on the first plan's length at [`DEADLINE_SPEED`].
pub const DEADLINE_FACTOR: f64 = 3.0;
/// The arrival deadline's slack, s.
pub const DEADLINE_SLACK_S: f64 = 60.0;
/// A robot not at its goal that has made no progress along its path for
/// longer than this is stuck (the page marks it), s.
pub const STUCK_NO_PROGRESS_S: f64 = 20.0;
/// A robot not at its goal that has turned in place for longer than this at
/// a stretch is stuck, s (issue 15's target: no robot turns in place for more than 10 s).
pub const STUCK_TURNING_S: f64 = 10.0;

/// The arrival deadline of a robot whose first plan is `first_plan` m long:
/// [`DEADLINE_FACTOR`] times its time at [`DEADLINE_SPEED`], plus [`DEADLINE_SLACK_S`], s.
pub fn arrival_deadline(first_plan: f64) -> f64 {
    DEADLINE_FACTOR * first_plan / DEADLINE_SPEED + DEADLINE_SLACK_S
}

/// Running accumulators of §7 for one robot.
#[derive(Clone, Debug, PartialEq)]
pub struct MetricsAcc {
    /// Time the goal was reached, s.
    pub time_to_goal: Option<f64>,
    /// Distance travelled, m.
    pub path_length: f64,
    cross_sq: f64,
    samples: u64,
    /// Largest cross-track error, m.
    pub cross_max: f64,
    /// Smallest clearance to walls, obstacles and robots, m.
    pub min_clearance: f64,
    /// Number of times the clearance went below zero.
    pub collisions: u32,
    in_collision: bool,
    /// Time with something sensed inside the security zone, s.
    pub security_zone_time: f64,
    in_excursion: bool,
    last_push: Option<f64>,
    /// Longest completed recovery, s (None if none was completed): from the
    /// last push by something the planner did not know to back on the path.
    pub recovery_time: Option<f64>,
    /// Completed excursions (avoidances the robot came back from).
    pub excursions: u32,
    /// Angular speed sign reversals above the dead band.
    pub omega_sign_reversals: u32,
    last_sign: i8,
    omega_dot_sq: f64,
    last_w: f64,
    abs_turn: f64,
    net_turn: f64,
    /// The stretch of turning in place under way, s (0 when not turning in place).
    pub turning_in_place: f64,
    /// Longest stretch of turning in place (|v| under [`TURN_IN_PLACE_SPEED`],
    /// |w| over [`TURN_IN_PLACE_RATE`]), s.
    pub turn_in_place_max: f64,
    /// The best mark of the robot's projection onto its current path, m
    /// (None until the first step on a path, and again after a replan).
    progress_mark: Option<f64>,
    /// When the robot last made progress (or started), s.
    pub progress_since: f64,
    /// Longest stretch without progress along the path, s: the time from
    /// one progress (or the start) to the next, or to the goal, or to now.
    /// Progress is the robot's projection onto its current path (the arc
    /// length of `Reference::s_robot`) passing its best mark by more than
    /// [`PROGRESS_STEP`]; that projection then becomes the mark. A replan
    /// starts a new mark on the new path (where the robot stands) but not a
    /// new stretch: a new path is not progress. A robot that could not plan
    /// never progresses.
    pub no_progress_max: f64,
}

impl Default for MetricsAcc {
    fn default() -> Self {
        MetricsAcc {
            time_to_goal: None,
            path_length: 0.0,
            cross_sq: 0.0,
            samples: 0,
            cross_max: 0.0,
            min_clearance: f64::INFINITY,
            collisions: 0,
            in_collision: false,
            security_zone_time: 0.0,
            in_excursion: false,
            last_push: None,
            recovery_time: None,
            excursions: 0,
            omega_sign_reversals: 0,
            last_sign: 0,
            omega_dot_sq: 0.0,
            last_w: 0.0,
            abs_turn: 0.0,
            net_turn: 0.0,
            turning_in_place: 0.0,
            turn_in_place_max: 0.0,
            progress_mark: None,
            progress_since: 0.0,
            no_progress_max: 0.0,
        }
    }
}

/// What one step contributes to the metrics.
#[derive(Clone, Copy, Debug)]
pub struct StepSample {
    /// Sim time at the end of the step, s.
    pub t: f64,
    /// Step, s.
    pub dt: f64,
    /// Distance moved in the step, m.
    pub moved: f64,
    /// Cross-track error, m.
    pub cross_track: f64,
    /// Clearance, m.
    pub clearance: f64,
    /// Nearest sensed distance, m.
    pub nearest: f64,
    /// True when something the planner did not know (an unknown obstacle, a
    /// dynamic one, a robot) is inside the security zone and so pushes the robot.
    pub pushed: bool,
    /// Linear speed, m/s.
    pub v: f64,
    /// Angular speed, rad/s.
    pub w: f64,
    /// Arc length of the robot's projection onto its current path, m (the
    /// one the reference point was placed from this step: `Reference::s_robot`).
    pub progress: f64,
}

impl MetricsAcc {
    /// Adds one step (`security_zone` and what to count, `e`, from the params).
    pub fn add(&mut self, s: &StepSample, security_zone: f64, e: &EvaluationParams) {
        self.path_length += s.moved;
        self.cross_sq += s.cross_track * s.cross_track;
        self.samples += 1;
        self.cross_max = self.cross_max.max(s.cross_track);
        self.clearance(s.clearance);
        if s.v.abs() < TURN_IN_PLACE_SPEED && s.w.abs() > TURN_IN_PLACE_RATE {
            self.turning_in_place += s.dt;
            self.turn_in_place_max = self.turn_in_place_max.max(self.turning_in_place);
        } else {
            self.turning_in_place = 0.0;
        }
        // The stretch runs to this step, which may end it.
        self.no_progress_max = self.no_progress_max.max(s.t - self.progress_since);
        match self.progress_mark {
            Some(m) if s.progress <= m + PROGRESS_STEP => {}
            Some(_) => (self.progress_mark, self.progress_since) = (Some(s.progress), s.t),
            None => self.progress_mark = Some(s.progress),
        }
        if s.nearest < security_zone {
            self.security_zone_time += s.dt;
        }
        // Recovery (§7, our definition): an excursion starts when the
        // cross-track error passes the threshold while something the planner
        // did not know pushes the robot; known walls alone never start one.
        // It ends when the error is back under the tolerance, and its
        // recovery time runs from the last such push to that moment.
        if s.pushed {
            self.last_push = Some(s.t);
            self.in_excursion |= s.cross_track > e.excursion_threshold;
        }
        if self.in_excursion && s.cross_track < e.recovery_tolerance {
            let t0 = self.last_push.unwrap_or(s.t);
            self.recovery_time = Some(self.recovery_time.map_or(s.t - t0, |r: f64| r.max(s.t - t0)));
            self.excursions += 1;
            self.in_excursion = false;
        }
        if s.w.abs() > e.omega_dead_band {
            let sign = if s.w > 0.0 { 1 } else { -1 };
            if self.last_sign != 0 && sign != self.last_sign {
                self.omega_sign_reversals += 1;
            }
            self.last_sign = sign;
        }
        let wd = (s.w - self.last_w) / s.dt;
        self.omega_dot_sq += wd * wd;
        self.last_w = s.w;
        self.abs_turn += s.w.abs() * s.dt;
        self.net_turn += s.w * s.dt;
    }

    /// Counts a clearance, m: the least so far, and a collision when it
    /// goes below zero (every robot at every step: [`MetricsAcc::add`] counts
    /// it for a robot that acts, the world calls this for the others).
    pub fn clearance(&mut self, clearance: f64) {
        self.min_clearance = self.min_clearance.min(clearance);
        let colliding = clearance < 0.0;
        if colliding && !self.in_collision {
            self.collisions += 1;
        }
        self.in_collision = colliding;
    }

    /// A step at time `t` of a robot that could not plan: it makes no progress.
    pub fn unplanned(&mut self, t: f64) {
        self.no_progress_max = self.no_progress_max.max(t - self.progress_since);
    }

    /// Ends an excursion under way without measuring it, and starts a new
    /// progress mark: the path they were measured on has been replaced (a replan).
    pub fn path_replaced(&mut self) {
        self.in_excursion = false;
        self.progress_mark = None;
    }

    /// The stretch without progress under way at time `t`, s (for a robot not at its goal).
    pub fn no_progress_now(&self, t: f64) -> f64 {
        t - self.progress_since
    }

    /// True when a robot not at its goal is stuck at time `t`: no progress
    /// for longer than [`STUCK_NO_PROGRESS_S`], or turning in place for
    /// longer than [`STUCK_TURNING_S`], whatever holds it.
    pub fn stuck(&self, t: f64) -> bool {
        self.time_to_goal.is_none()
            && (self.no_progress_now(t) > STUCK_NO_PROGRESS_S || self.turning_in_place > STUCK_TURNING_S)
    }

    /// True when an excursion was still under way at the end of the run (or at the goal).
    pub fn recovery_unfinished(&self) -> bool {
        self.in_excursion
    }

    /// RMS cross-track error, m.
    pub fn cross_track_rms(&self) -> f64 {
        if self.samples == 0 {
            0.0
        } else {
            libm::sqrt(self.cross_sq / self.samples as f64)
        }
    }
    /// RMS angular acceleration, rad/s^2.
    pub fn omega_dot_rms(&self) -> f64 {
        if self.samples == 0 {
            0.0
        } else {
            libm::sqrt(self.omega_dot_sq / self.samples as f64)
        }
    }
    /// Integral of |w| minus the net heading change, rad.
    pub fn excess_turning(&self) -> f64 {
        self.abs_turn - self.net_turn.abs()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t: f64, w: f64, cross: f64, nearest: f64) -> StepSample {
        let pushed = nearest < 1.0;
        StepSample {
            t,
            dt: 0.1,
            moved: 0.01,
            cross_track: cross,
            clearance: 1.0,
            nearest,
            v: 0.1,
            w,
            pushed,
            progress: t,
        }
    }

    fn add(m: &mut MetricsAcc, s: StepSample) {
        m.add(&s, 1.0, &EvaluationParams::default());
    }

    #[test]
    fn reversals_ignore_the_dead_band() {
        let mut m = MetricsAcc::default();
        for (i, w) in [0.2, 0.01, -0.01, 0.3, -0.2, 0.04, 0.3].iter().enumerate() {
            add(&mut m, sample(i as f64 * 0.1, *w, 0.0, 5.0));
        }
        assert_eq!(m.omega_sign_reversals, 2);
    }

    #[test]
    fn recovery_runs_from_the_last_push_to_back_on_path() {
        let mut m = MetricsAcc::default();
        add(&mut m, sample(0.1, 0.0, 0.3, 0.5));
        add(&mut m, sample(0.2, 0.0, 0.3, 1.5));
        add(&mut m, sample(0.3, 0.0, 0.1, 1.5));
        add(&mut m, sample(0.4, 0.0, 0.01, 1.5));
        assert!((m.recovery_time.unwrap() - 0.3).abs() < 1e-9);
        assert_eq!(m.excursions, 1);
    }

    #[test]
    fn known_walls_alone_start_no_excursion() {
        let mut m = MetricsAcc::default();
        let mut s = sample(0.1, 0.0, 0.3, 0.5);
        s.pushed = false; // a wall in the zone, nothing unforeseen
        add(&mut m, s);
        add(&mut m, sample(0.2, 0.0, 0.01, 1.5));
        assert_eq!((m.recovery_time, m.excursions), (None, 0));
    }

    #[test]
    fn a_push_below_the_threshold_starts_no_excursion() {
        let mut m = MetricsAcc::default();
        add(&mut m, sample(0.1, 0.0, 0.08, 0.5));
        add(&mut m, sample(0.2, 0.0, 0.01, 1.5));
        assert_eq!((m.recovery_time, m.excursions), (None, 0));
    }

    #[test]
    fn regression_an_unfinished_recovery_is_not_reported_as_done() {
        let mut m = MetricsAcc::default();
        add(&mut m, sample(0.1, 0.0, 0.3, 0.5));
        add(&mut m, sample(0.2, 0.0, 0.3, 1.5));
        assert_eq!(m.recovery_time, None);
        assert!(m.recovery_unfinished());
    }

    /// A sample at time `t` with speeds `v`, `w` and the projection at `progress`.
    fn moving(t: f64, v: f64, w: f64, progress: f64) -> StepSample {
        StepSample { v, w, progress, ..sample(t, w, 0.0, 5.0) }
    }

    #[test]
    fn turning_in_place_is_the_longest_stretch_slow_and_turning() {
        let mut m = MetricsAcc::default();
        // 0.3 s turning in place, a step driving, 0.5 s turning in place, a slow turn.
        let steps =
            [(0.0, 1.0), (0.005, -2.8), (0.0, 0.6), (0.1, 1.0)].into_iter().chain([(0.0, 2.0); 5]).chain([(0.0, 0.4)]);
        for (i, (v, w)) in steps.enumerate() {
            add(&mut m, moving(0.1 * (i + 1) as f64, v, w, 0.0));
        }
        assert!((m.turn_in_place_max - 0.5).abs() < 1e-12, "{}", m.turn_in_place_max);
        assert_eq!(m.turning_in_place, 0.0, "the slow turn ended the stretch");
    }

    #[test]
    fn progress_is_passing_the_mark_by_a_tenth_of_a_metre() {
        let mut m = MetricsAcc::default();
        // Dithering by 8 cm about 1 m from the start to 10 s is no progress; then 0.15 m on is.
        for i in 1..=100 {
            add(&mut m, moving(0.1 * i as f64, 0.1, 0.0, if i % 2 == 0 { 1.08 } else { 1.0 }));
        }
        assert!((m.no_progress_max - 10.0).abs() < 1e-9, "{}", m.no_progress_max);
        assert!(m.stuck(20.5) && !m.stuck(10.0));
        add(&mut m, moving(10.1, 0.1, 0.0, 1.15));
        assert_eq!(m.progress_since, 10.1);
        assert!((m.no_progress_max - 10.1).abs() < 1e-9, "the stretch ran to the progress: {}", m.no_progress_max);
        assert!(!m.stuck(25.0), "not stuck 14.9 s later");
    }

    #[test]
    fn a_replan_starts_a_new_mark_not_a_new_stretch() {
        let mut m = MetricsAcc::default();
        add(&mut m, moving(0.1, 0.1, 0.0, 3.0));
        add(&mut m, moving(5.0, 0.1, 0.0, 3.05));
        m.path_replaced();
        // On the new path the robot stands at 0: that is the new mark, not progress.
        add(&mut m, moving(5.1, 0.1, 0.0, 0.0));
        add(&mut m, moving(9.0, 0.1, 0.0, 0.1));
        assert_eq!(m.progress_since, 0.0);
        add(&mut m, moving(9.1, 0.1, 0.0, 0.11));
        assert_eq!(m.progress_since, 9.1);
        assert!((m.no_progress_max - 9.1).abs() < 1e-9);
    }

    #[test]
    fn excess_turning_of_a_wiggle() {
        let mut m = MetricsAcc::default();
        add(&mut m, sample(0.1, 1.0, 0.0, 5.0));
        add(&mut m, sample(0.2, -1.0, 0.0, 5.0));
        assert!((m.excess_turning() - 0.2).abs() < 1e-12);
    }
}
