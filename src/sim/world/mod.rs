//! The world: owns all state (maps, obstacles, robots, clock, RNG) and
//! advances it with `step(dt)`; deterministic for a given scenario and seed.
//! Here: building it from a [`WorldSpec`] and reading it. Its robots are in
//! `robot.rs`, the step's phases in `step.rs`, running to the end and the
//! reports in `run.rs`, and what the layer beyond the paper adds in
//! `stall.rs`, `replan.rs`, `give_way.rs`, `guard.rs` and `goals.rs`.

mod describe;
mod give_way;
mod goals;
mod guard;
mod maps;
mod passage;
mod replan;
mod robot;
mod run;
mod spec;
mod stall;
mod step;

pub use describe::{describe_runs, DESCRIBED_ROBOTS};
pub use maps::{plan_path, Planner};
pub use passage::{find_passages, Passage, Passages};
pub use robot::Robot;
pub use spec::{RobotSpec, WorldSpec};
pub use stall::{LayerState, StallWatch, REMEMBERED_POINTS, STALL_DISTANCE};

use crate::sim::astar::PlanError;
use crate::sim::controller::ControllerKind;
use crate::sim::grid::Grid;
use crate::sim::kinematics::Pose;
use crate::sim::lidar::scan_angles;
use crate::sim::obstacles::DynamicObstacle;
use crate::sim::params::{Params, PlannerKind};
use crate::sim::rng::Rng;
use maps::StaticMaps;
use std::sync::Arc;
use step::Scratch;

/// The simulated world.
#[derive(Clone, Debug)]
pub struct World {
    /// Model parameters.
    pub params: Params,
    maps: Arc<StaticMaps>,
    /// Dynamic obstacles.
    pub dynamic: Vec<DynamicObstacle>,
    /// Robots.
    pub robots: Vec<Robot>,
    time: f64,
    steps: u64,
    rng: Rng,
    angles: Vec<f64>,
    /// The crossing yield's own rays all round (`tracking_rays`; empty: off).
    track_angles: Vec<f64>,
    /// Their directions at a heading of 0, for [`crate::sim::lidar::cast_round`].
    track_dirs: Vec<glam::DVec2>,
    /// Record a telemetry row every this many steps (0 = never).
    pub telemetry_every: u32,
    scratch: Scratch,
}

impl World {
    /// Builds the world of `spec` and plans every robot's path (a robot
    /// whose planning fails stays put and reports why: see [`World::plan_errors`]).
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
    /// let world = World::new(&spec);
    /// assert!(world.plan_errors().is_empty());
    /// let r = &world.robots[0];
    /// assert_eq!(r.pose, r.start);
    /// assert!(r.planned.as_ref().is_some_and(|p| (p.length() - 2.0).abs() < 0.1), "about 2 m along the room");
    /// // A goal inside a wall's inflated band cannot be planned to; the robot stays put.
    /// let mut walled = spec.clone();
    /// walled.known.fill_box(2.0, 0.0, 3.0, 1.0);
    /// let world = World::new(&walled);
    /// assert_eq!(world.plan_errors().len(), 1);
    /// assert!(world.robots[0].path.is_none());
    /// ```
    pub fn new(spec: &WorldSpec) -> World {
        World::build(spec, None)
    }

    /// The world of `spec` at its start, like [`World::new`], reusing from
    /// `previous` (a world of an earlier version of the scene) the maps and
    /// the paths that the edit left unchanged. The result is the same as
    /// [`World::new`]'s; only faster after small edits on big maps.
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
    /// let first = World::new(&spec);
    /// // An edit that leaves the map alone: a second robot.
    /// let mut edited = spec.clone();
    /// edited.robots.push(robot(0.5, 0.2, 2.5, 0.8));
    /// let again = World::rebuilt(&edited, &first);
    /// assert_eq!(again.state_text(), World::new(&edited).state_text());
    /// ```
    pub fn rebuilt(spec: &WorldSpec, previous: &World) -> World {
        World::build(spec, Some(previous))
    }

    /// The same world with every robot's controller replaced by `kind` (one
    /// run of compare mode): equal to the world of the scene with every robot
    /// set to `kind`, since a robot's initial state does not depend on its controller.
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
    /// let conventional = World::new(&spec).with_controller(ControllerKind::Conventional);
    /// let mut direct = spec.clone();
    /// direct.robots[0].controller = ControllerKind::Conventional;
    /// assert_eq!(conventional.state_text(), World::new(&direct).state_text());
    /// ```
    pub fn with_controller(mut self, kind: ControllerKind) -> World {
        self.robots.iter_mut().for_each(|r| r.controller = kind);
        self
    }

    /// Takes `old`'s telemetry buffers, emptied but with their capacity, for
    /// this world's robots, robot by robot in order (a robot beyond `old`'s
    /// count keeps its own). The page calls it when it restarts or rebuilds a
    /// run, so the new run writes its rows into the blocks the last run grew
    /// instead of growing new ones beside them: in wasm's linear memory,
    /// which never shrinks, a rerun then needs no more memory than the run
    /// before it. The rows written are the same either way.
    pub fn reuse_telemetry(&mut self, old: &mut World) {
        for (r, o) in self.robots.iter_mut().zip(&mut old.robots) {
            if r.telemetry.is_empty() && o.telemetry.capacity() > r.telemetry.capacity() {
                r.telemetry = std::mem::take(&mut o.telemetry);
                r.telemetry.clear();
            }
        }
    }

    fn build(spec: &WorldSpec, previous: Option<&World>) -> World {
        let params = spec.params.clone();
        let reused = previous.filter(|w| w.maps.fits(spec));
        let maps = match reused {
            Some(w) => Arc::clone(&w.maps),
            None => Arc::new(StaticMaps::new(spec)),
        };
        if params.planner == PlannerKind::Jps {
            // JPS+: the jump table of the inflated map, computed once and
            // shared by the worlds that share the maps.
            maps.inflated_bits.build_jumps();
        }
        let inflated = (&maps.inflated, &maps.inflated_bits);
        let dynamic = spec.dynamic.clone();
        let mut planner = Planner::new();
        let robots = spec
            .robots
            .iter()
            .map(|r| {
                let start = Pose { position: r.start.position, theta: crate::sim::geometry::wrap_angle(r.start.theta) };
                let goal = r.goal;
                // A robot of the previous world with the same start and goal on
                // the same maps, planned by the same planner, has the very path
                // it would find again.
                let same = reused
                    .filter(|w| w.params.planner == params.planner)
                    .and_then(|w| w.robots.iter().find(|q| q.start.position == start.position && q.goal == goal));
                let (path, plan_error) = match same {
                    Some(q) => (q.planned.clone(), q.plan_error.clone()),
                    None => match plan_path(&mut planner, params.planner, inflated, start.position, goal) {
                        Ok(p) => (Some(p), None),
                        Err(e) => (None, Some(e)),
                    },
                };
                Robot::at_start(&params, r.controller, start, goal, path, plan_error)
            })
            .collect();
        let angles = scan_angles(params.sensing.scan);
        // Only the crossing yield reads them.
        let b = &params.beyond_paper;
        let track_angles =
            crate::sim::crossing::tracking_angles(if b.crossing_yield > 0.0 { b.tracking_rays } else { 0.0 });
        World {
            params,
            maps,
            dynamic,
            robots,
            time: 0.0,
            steps: 0,
            rng: Rng::new(spec.seed),
            angles,
            track_dirs: crate::sim::lidar::round_directions(&track_angles),
            track_angles,
            telemetry_every: 1,
            scratch: Scratch::default(),
        }
    }

    /// Everything a step changes (robots with their telemetry, obstacles,
    /// clock, step count, the random generator's state; not the static maps)
    /// as text that writes every number so that it reads back to the same
    /// bits: two states are equal to the bit when their texts are.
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
    /// let (mut a, mut b) = (World::new(&spec), World::new(&spec));
    /// for _ in 0..50 {
    ///     a.step(0.02);
    ///     b.step(0.02);
    /// }
    /// assert_eq!(a.state_text(), b.state_text(), "the same scene and seed, the same bits");
    /// b.step(0.02);
    /// assert_ne!(a.state_text(), b.state_text());
    /// ```
    pub fn state_text(&self) -> String {
        format!("{:?}\n{:?}\n{:?}\n{:?} {:?}", self.robots, self.dynamic, self.rng, self.time, self.steps)
    }

    /// Sim time, s.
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
    /// world.step(0.02);
    /// world.step(0.02);
    /// assert!((world.time() - 0.04).abs() < 1e-12);
    /// ```
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Steps taken.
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
    /// world.step(0.02);
    /// world.step(f64::NAN); // ignored
    /// assert_eq!(world.steps(), 1);
    /// ```
    pub fn steps(&self) -> u64 {
        self.steps
    }
    /// The known map.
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
    /// let world = World::new(&spec);
    /// assert_eq!(world.known(), &spec.known);
    /// ```
    pub fn known(&self) -> &Grid {
        &self.maps.known
    }
    /// The known map inflated by footprint and margin (what the planner plans on).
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
    /// let world = World::new(&spec);
    /// // The footprint (0.105 m) and the margin (0.05 m) from the walls, the map's edge counting as one.
    /// assert!(world.inflated().blocked(1, 10) && !world.inflated().blocked(10, 10));
    /// ```
    pub fn inflated(&self) -> &Grid {
        &self.maps.inflated
    }
    /// The true world's static cells (known map plus unknown obstacles).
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
    /// let mut boxed = spec.clone();
    /// boxed.unknown.push([1.4, 0.0, 1.6, 0.3]);
    /// let world = World::new(&boxed);
    /// assert!(world.truth().blocked(30, 2) && !world.known().blocked(30, 2), "only the LiDAR sees it");
    /// ```
    pub fn truth(&self) -> &Grid {
        &self.maps.truth
    }
    /// Robots whose planning failed, with the reason.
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
    /// let mut off = spec.clone();
    /// off.robots.push(robot(0.5, 0.5, 9.0, 0.5));
    /// let errors = World::new(&off).plan_errors();
    /// assert_eq!(errors.len(), 1);
    /// assert_eq!(errors[0].0, 1, "the second robot's goal is off the map");
    /// ```
    pub fn plan_errors(&self) -> Vec<(usize, PlanError)> {
        self.robots.iter().enumerate().filter_map(|(i, r)| r.plan_error.clone().map(|e| (i, e))).collect()
    }
}
