//! What the page hands out of a run, decided without a platform: the
//! messages about its robots and the runs a lesson's check reads (the
//! telemetry's thinning and CSV are `sim::metrics::telemetry`'s, the map's
//! layers [`super::map_layers`]).

use super::info::RobotMessage;
use crate::formats::scenario::Scenario;
use crate::sim::metrics::RobotReport;
use crate::sim::world::World;

/// Robots of `w` whose goal a wall will likely hold them short of.
pub fn goal_warnings(w: &World) -> Vec<RobotMessage> {
    w.goal_warnings().into_iter().map(|(robot, message)| RobotMessage { robot, message }).collect()
}

/// Robots of `w` whose planning failed.
pub fn plan_errors(w: &World) -> Vec<RobotMessage> {
    w.plan_errors().into_iter().map(|(robot, e)| RobotMessage { robot, message: e.to_string() }).collect()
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
