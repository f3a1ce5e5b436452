//! What the page keeps and hands out of a run, decided without a platform:
//! how thin its telemetry is kept, the telemetry as CSV, the map's layers as
//! one byte per cell, and the runs a lesson's check reads.

use crate::formats::scenario::Scenario;
use crate::sim::metrics::{RobotReport, CSV_HEADER};
use crate::sim::world::World;
use serde::Serialize;

/// A message about one robot (a planning failure, a goal warning).
#[derive(Clone, Debug, Serialize)]
pub struct RobotMessage {
    /// Robot index.
    pub robot: usize,
    /// What is wrong.
    pub message: String,
}

/// Robots of `w` whose goal a wall will likely hold them short of.
pub fn goal_warnings(w: &World) -> Vec<RobotMessage> {
    w.goal_warnings().into_iter().map(|(robot, message)| RobotMessage { robot, message }).collect()
}

/// Robots of `w` whose planning failed.
pub fn plan_errors(w: &World) -> Vec<RobotMessage> {
    w.plan_errors().into_iter().map(|(robot, e)| RobotMessage { robot, message: e.to_string() }).collect()
}

/// Most telemetry rows kept over a whole run, all robots together (about 100 MB).
pub const TELEMETRY_ROW_BUDGET: f64 = 1.0e6;

/// Telemetry at every step for a few robots, thinner for crowds and long runs
/// (memory), never more than [`TELEMETRY_ROW_BUDGET`] rows in a run (both runs together in compare mode).
pub fn telemetry_every(sc: &Scenario) -> u32 {
    let n = sc.file.robots.len().max(1) as f64;
    let runs = if sc.file.compare.is_some() { 2.0 } else { 1.0 };
    let base: f64 = if n <= 10.0 {
        1.0
    } else if n <= 100.0 {
        5.0
    } else {
        25.0
    };
    let steps = (sc.file.sim.duration_s / sc.file.sim.dt).ceil();
    base.max((steps * n * runs / TELEMETRY_ROW_BUDGET).ceil()).min(f64::from(u32::MAX)) as u32
}

/// All telemetry of `w` as CSV (header + one row per robot per sample).
pub fn telemetry_csv(w: &World) -> String {
    let mut out = String::from(CSV_HEADER);
    out.push('\n');
    for (i, r) in w.robots.iter().enumerate() {
        for row in &r.telemetry {
            out.push_str(&row.csv(i));
            out.push('\n');
        }
    }
    out
}

/// One byte per cell of `w`'s map, row 0 = bottom: bit 0 known wall, bit 1
/// unknown obstacle, bit 2 inflation band.
pub fn map_layers(w: &World) -> Vec<u8> {
    let (k, t, f) = (w.known().cells(), w.truth().cells(), w.inflated().cells());
    k.iter().zip(t).zip(f).map(|((&k, &t), &f)| u8::from(k) | (u8::from(t && !k) << 1) | (u8::from(f) << 2)).collect()
}

/// The runs of `sc` on the page as a lesson's check reads them: each with
/// the scene it ran (compare mode's under its controller) and its reports.
pub fn lesson_runs(sc: &Scenario, world: &World, twin: Option<&World>) -> Vec<(Scenario, Vec<RobotReport>)> {
    match (sc.file.compare, twin) {
        (Some(c), Some(t)) => {
            vec![
                (sc.with_controller(c.controllers[0]), world.reports()),
                (sc.with_controller(c.controllers[1]), t.reports()),
            ]
        }
        _ => vec![(sc.clone(), world.reports())],
    }
}
