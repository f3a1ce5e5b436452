//! Per-robot metrics (model.md §7) and the telemetry time series.

use crate::sim::params::EvaluationParams;
use serde::Serialize;

/// One telemetry sample of one robot.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct TelemetryRow {
    /// Sim time, s.
    pub t: f64,
    /// Position x, m.
    pub x: f64,
    /// Position y, m.
    pub y: f64,
    /// Heading, rad.
    pub theta: f64,
    /// Linear speed V, m/s.
    pub v: f64,
    /// Angular speed w, rad/s.
    pub w: f64,
    /// Right wheel speed, rad/s.
    pub wheel_right: f64,
    /// Left wheel speed, rad/s.
    pub wheel_left: f64,
    /// Stiffness K in use.
    pub k: f64,
    /// Damping D in use.
    pub d: f64,
    /// Adaptive cost J (Eq. (27); 0 for the conventional controllers).
    pub j: f64,
    /// Cross-track error from the planned path, m.
    pub cross_track: f64,
    /// Nearest sensed distance, m (infinite when nothing is sensed).
    pub nearest: f64,
}

/// CSV header matching [`TelemetryRow::csv`], with the robot id first.
pub const CSV_HEADER: &str = "robot,t,x,y,theta,v,w,wheel_right,wheel_left,k,d,j,cross_track,nearest";

impl TelemetryRow {
    /// The row as CSV (empty field for an infinite nearest distance).
    pub fn csv(&self, robot: usize) -> String {
        let nearest = if self.nearest.is_finite() { format!("{:.6}", self.nearest) } else { String::new() };
        format!(
            "{robot},{:.4},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{nearest}",
            self.t,
            self.x,
            self.y,
            self.theta,
            self.v,
            self.w,
            self.wheel_right,
            self.wheel_left,
            self.k,
            self.d,
            self.j,
            self.cross_track
        )
    }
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
    /// Angular speed, rad/s.
    pub w: f64,
}

impl MetricsAcc {
    /// Adds one step (`security_zone` and what to count, `e`, from the params).
    pub fn add(&mut self, s: &StepSample, security_zone: f64, e: &EvaluationParams) {
        self.path_length += s.moved;
        self.cross_sq += s.cross_track * s.cross_track;
        self.samples += 1;
        self.cross_max = self.cross_max.max(s.cross_track);
        self.min_clearance = self.min_clearance.min(s.clearance);
        let colliding = s.clearance < 0.0;
        if colliding && !self.in_collision {
            self.collisions += 1;
        }
        self.in_collision = colliding;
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

    /// Ends an excursion under way without measuring it: the path it was
    /// measured from has been replaced (a replan).
    pub fn path_replaced(&mut self) {
        self.in_excursion = false;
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

/// The metrics of one robot as reported by the runner and the page.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RobotReport {
    /// Robot index.
    pub id: usize,
    /// Controller name.
    pub controller: &'static str,
    /// Goal reached within tolerance before the time limit.
    pub reached_goal: bool,
    /// Time to goal, s.
    pub time_to_goal_s: Option<f64>,
    /// Distance travelled, m.
    pub path_length_m: f64,
    /// RMS cross-track error, m.
    pub cross_track_rms_m: f64,
    /// Largest cross-track error, m.
    pub cross_track_max_m: f64,
    /// Smallest clearance, m.
    pub min_clearance_m: f64,
    /// Collisions (clearance went below zero).
    pub collisions: u32,
    /// Time with something inside the security zone, s.
    pub security_zone_time_s: f64,
    /// Longest completed recovery back to the path, s.
    pub recovery_time_s: Option<f64>,
    /// A recovery was still under way when the run ended or the goal was reached.
    pub recovery_unfinished: bool,
    /// Completed excursions (avoidances of something unforeseen, and back on the path).
    pub excursions: u32,
    /// Angular speed sign reversals above the dead band.
    pub omega_sign_reversals: u32,
    /// RMS angular acceleration, rad/s^2.
    pub omega_dot_rms: f64,
    /// Excess turning, rad.
    pub excess_turning_rad: f64,
    /// Pose [x, y, theta] at the end of the run (compares runs bit for bit).
    pub final_pose: [f64; 3],
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t: f64, w: f64, cross: f64, nearest: f64) -> StepSample {
        let pushed = nearest < 1.0;
        StepSample { t, dt: 0.1, moved: 0.01, cross_track: cross, clearance: 1.0, nearest, w, pushed }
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

    #[test]
    fn excess_turning_of_a_wiggle() {
        let mut m = MetricsAcc::default();
        add(&mut m, sample(0.1, 1.0, 0.0, 5.0));
        add(&mut m, sample(0.2, -1.0, 0.0, 5.0));
        assert!((m.excess_turning() - 0.2).abs() < 1e-12);
    }
}
