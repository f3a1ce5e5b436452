//! The metrics of one robot at the end of a run, as the runner and the page report them.

use serde::Serialize;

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
    /// Longest stretch of turning in place (|v| under 1 cm/s, |w| over 0.5 rad/s), s.
    pub turn_in_place_max_s: f64,
    /// Longest stretch without progress along its path, s (see [`super::MetricsAcc::no_progress_max`]).
    pub no_progress_max_s: f64,
    /// Length of its first plan, m (None when it could not plan).
    pub first_plan_length_m: Option<f64>,
    /// Its arrival deadline, s: [`super::arrival_deadline`] of the first plan's length.
    pub arrival_deadline_s: Option<f64>,
    /// It reached its goal by the deadline.
    pub arrived_in_time: bool,
    /// Stuck at the end of the run: not at its goal, with no progress for
    /// more than [`super::STUCK_NO_PROGRESS_S`] or turning in place for more than
    /// [`super::STUCK_TURNING_S`] (see [`super::MetricsAcc::stuck`]).
    pub stuck: bool,
    /// Pose [x, y, theta] at the end of the run (compares runs bit for bit).
    pub final_pose: [f64; 3],
}
