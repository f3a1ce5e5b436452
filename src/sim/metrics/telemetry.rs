//! The telemetry time series: one row per robot and step, and its CSV.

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
