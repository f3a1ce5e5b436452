//! Running a world to its end, and what its robots did: the §7 metrics.

use super::World;
use crate::sim::metrics::RobotReport;
use crate::sim::path::Path;

impl World {
    /// True when every robot with a plan has reached its goal.
    ///
    /// ```
    /// # use avi_playground::sim::{controller::ControllerKind, grid::Grid, kinematics::Pose, params::Params};
    /// # use avi_playground::sim::world::{RobotSpec, World, WorldSpec};
    /// # use glam::DVec2;
    /// # let robot = |x: f64, y: f64, gx: f64, gy: f64| RobotSpec {
    /// #     start: Pose { position: DVec2::new(x, y), theta: 0.0 }, goal: DVec2::new(gx, gy),
    /// #     controller: ControllerKind::Adaptive };
    /// # // A free room of 3 m x 1 m, 5 cm cells; one robot crossing it.
    /// # let (known, robots) = (Grid::new(60, 20, 0.05, DVec2::ZERO).unwrap(), vec![robot(0.5, 0.5, 2.5, 0.5)]);
    /// # let spec = WorldSpec { params: Params::default(), known, unknown: vec![], dynamic: vec![], robots, seed: 1 };
    /// let mut world = World::new(&spec);
    /// assert!(!world.all_reached());
    /// world.run(0.02, 60.0);
    /// assert!(world.all_reached());
    /// ```
    pub fn all_reached(&self) -> bool {
        self.robots.iter().all(|r| r.reached || r.path.is_none())
    }

    /// Runs until every robot is at its goal or `duration` seconds have passed.
    ///
    /// ```
    /// # use avi_playground::sim::{controller::ControllerKind, grid::Grid, kinematics::Pose, params::Params};
    /// # use avi_playground::sim::world::{RobotSpec, World, WorldSpec};
    /// # use glam::DVec2;
    /// # let robot = |x: f64, y: f64, gx: f64, gy: f64| RobotSpec {
    /// #     start: Pose { position: DVec2::new(x, y), theta: 0.0 }, goal: DVec2::new(gx, gy),
    /// #     controller: ControllerKind::Adaptive };
    /// # // A free room of 3 m x 1 m, 5 cm cells; one robot crossing it.
    /// # let (known, robots) = (Grid::new(60, 20, 0.05, DVec2::ZERO).unwrap(), vec![robot(0.5, 0.5, 2.5, 0.5)]);
    /// # let spec = WorldSpec { params: Params::default(), known, unknown: vec![], dynamic: vec![], robots, seed: 1 };
    /// let mut world = World::new(&spec);
    /// world.run(0.02, 60.0);
    /// let r = &world.robots[0];
    /// assert!(r.reached && r.pose.position.distance(r.goal) <= world.params.evaluation.goal_tolerance);
    /// assert!(world.time() < 60.0, "it stopped once the robot arrived");
    /// ```
    pub fn run(&mut self, dt: f64, duration: f64) {
        while !self.finished(dt, duration) {
            self.step(dt);
        }
    }

    /// True when the run is over: every robot is at its goal, or the steps of
    /// `duration` at `dt` are taken (counted, so that every build stops at the
    /// same step).
    ///
    /// ```
    /// # use avi_playground::sim::{controller::ControllerKind, grid::Grid, kinematics::Pose, params::Params};
    /// # use avi_playground::sim::world::{RobotSpec, World, WorldSpec};
    /// # use glam::DVec2;
    /// # let robot = |x: f64, y: f64, gx: f64, gy: f64| RobotSpec {
    /// #     start: Pose { position: DVec2::new(x, y), theta: 0.0 }, goal: DVec2::new(gx, gy),
    /// #     controller: ControllerKind::Adaptive };
    /// # // A free room of 3 m x 1 m, 5 cm cells; one robot crossing it.
    /// # let (known, robots) = (Grid::new(60, 20, 0.05, DVec2::ZERO).unwrap(), vec![robot(0.5, 0.5, 2.5, 0.5)]);
    /// # let spec = WorldSpec { params: Params::default(), known, unknown: vec![], dynamic: vec![], robots, seed: 1 };
    /// let mut world = World::new(&spec);
    /// for _ in 0..5 {
    ///     assert!(!world.finished(0.02, 0.1));
    ///     world.step(0.02);
    /// }
    /// assert!(world.finished(0.02, 0.1), "five steps of 0.02 s make 0.1 s");
    /// ```
    pub fn finished(&self, dt: f64, duration: f64) -> bool {
        let limit = if dt > 0.0 && duration.is_finite() { libm::ceil(duration / dt - 1e-9).max(0.0) as u64 } else { 0 };
        self.all_reached() || self.steps >= limit
    }

    /// The §7 metrics of every robot now.
    ///
    /// ```
    /// # use avi_playground::sim::{controller::ControllerKind, grid::Grid, kinematics::Pose, params::Params};
    /// # use avi_playground::sim::world::{RobotSpec, World, WorldSpec};
    /// # use glam::DVec2;
    /// # let robot = |x: f64, y: f64, gx: f64, gy: f64| RobotSpec {
    /// #     start: Pose { position: DVec2::new(x, y), theta: 0.0 }, goal: DVec2::new(gx, gy),
    /// #     controller: ControllerKind::Adaptive };
    /// # // A free room of 3 m x 1 m, 5 cm cells; one robot crossing it.
    /// # let (known, robots) = (Grid::new(60, 20, 0.05, DVec2::ZERO).unwrap(), vec![robot(0.5, 0.5, 2.5, 0.5)]);
    /// # let spec = WorldSpec { params: Params::default(), known, unknown: vec![], dynamic: vec![], robots, seed: 1 };
    /// let mut world = World::new(&spec);
    /// world.run(0.02, 60.0);
    /// let report = &world.reports()[0];
    /// assert!(report.reached_goal && report.arrived_in_time);
    /// assert_eq!(report.collisions, 0);
    /// assert!(report.path_length_m > 1.9 && report.time_to_goal_s.is_some());
    /// ```
    pub fn reports(&self) -> Vec<RobotReport> {
        self.robots
            .iter()
            .enumerate()
            .map(|(id, r)| {
                let m = &r.metrics;
                let first_plan = r.planned.as_ref().map(Path::length);
                let deadline = first_plan.map(crate::sim::metrics::arrival_deadline);
                RobotReport {
                    id,
                    controller: r.controller.name(),
                    reached_goal: r.reached,
                    time_to_goal_s: m.time_to_goal,
                    path_length_m: m.path_length,
                    cross_track_rms_m: m.cross_track_rms(),
                    cross_track_max_m: m.cross_max,
                    min_clearance_m: m.min_clearance,
                    collisions: m.collisions,
                    security_zone_time_s: m.security_zone_time,
                    recovery_time_s: m.recovery_time,
                    recovery_unfinished: m.recovery_unfinished(),
                    excursions: m.excursions,
                    omega_sign_reversals: m.omega_sign_reversals,
                    omega_dot_rms: m.omega_dot_rms(),
                    excess_turning_rad: m.excess_turning(),
                    turn_in_place_max_s: m.turn_in_place_max,
                    no_progress_max_s: m.no_progress_max,
                    first_plan_length_m: first_plan,
                    arrival_deadline_s: deadline,
                    arrived_in_time: match (m.time_to_goal, deadline) {
                        (Some(t), Some(d)) => r.reached && t <= d,
                        _ => false,
                    },
                    stuck: r.stuck(self.time),
                    final_pose: [r.pose.position.x, r.pose.position.y, r.pose.theta],
                }
            })
            .collect()
    }
}
