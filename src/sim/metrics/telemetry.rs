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

/// The version of the telemetry's CSV layout, its last column (`schema`).
pub const TELEMETRY_SCHEMA: u32 = 1;

/// CSV header matching [`TelemetryRow::csv`], with the robot id first and the
/// layout's version ([`TELEMETRY_SCHEMA`]) last.
pub const CSV_HEADER: &str = "robot,t,x,y,theta,v,w,wheel_right,wheel_left,k,d,j,cross_track,nearest,schema";

impl TelemetryRow {
    /// The row as CSV (empty field for an infinite nearest distance).
    pub fn csv(&self, robot: usize) -> String {
        let nearest = if self.nearest.is_finite() { format!("{:.6}", self.nearest) } else { String::new() };
        format!(
            "{robot},{:.4},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{nearest},{TELEMETRY_SCHEMA}",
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

/// The telemetry of every robot as CSV: [`CSV_HEADER`], then each robot's rows in robot order.
pub fn csv<'a>(robots: impl IntoIterator<Item = &'a [TelemetryRow]>) -> String {
    let mut out = format!("{CSV_HEADER}\n");
    for (i, rows) in robots.into_iter().enumerate() {
        for row in rows {
            out.push_str(&row.csv(i));
            out.push('\n');
        }
    }
    out
}

/// Most telemetry rows the page keeps over a whole run, all robots together (about 100 MB).
pub const TELEMETRY_ROW_BUDGET: f64 = 1.0e6;

/// How many steps apart the page records telemetry for `robots` robots in
/// `runs` runs of `steps` steps: every step for a few robots, thinner for
/// crowds and long runs (memory), never more than [`TELEMETRY_ROW_BUDGET`]
/// rows in all.
pub fn every(robots: usize, runs: usize, steps: f64) -> u32 {
    let n = robots.max(1) as f64;
    let base: f64 = if n <= 10.0 {
        1.0
    } else if n <= 100.0 {
        5.0
    } else {
        25.0
    };
    base.max((steps * n * runs as f64 / TELEMETRY_ROW_BUDGET).ceil()).min(f64::from(u32::MAX)) as u32
}
