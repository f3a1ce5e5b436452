//! The world: owns all state (maps, obstacles, robots, clock, RNG) and
//! advances it with `step(dt)`; deterministic for a given scenario and seed.

mod give_way;
mod goals;
mod guard;
mod maps;
mod replan;
mod spec;
mod stall;
mod step;

pub use maps::{plan_path, Planner};
pub use spec::{RobotSpec, WorldSpec};
pub use stall::{LayerState, StallWatch, REMEMBERED_POINTS, STALL_DISTANCE};

use crate::sim::astar::PlanError;
use crate::sim::controller::{ControlState, ControllerKind, ForceInputs};
use crate::sim::grid::Grid;
use crate::sim::kinematics::{DriveCommand, Pose};
use crate::sim::lidar::{scan_angles, Scan};
use crate::sim::metrics::{MetricsAcc, RobotReport, TelemetryRow};
use crate::sim::obstacles::DynamicObstacle;
use crate::sim::params::Params;
use crate::sim::path::{Path, Reference, ReferenceState};
use crate::sim::rng::Rng;
use glam::DVec2;
use maps::StaticMaps;
use std::sync::Arc;
use step::Scratch;

/// One simulated robot: its plan, controller state, sensing and metrics.
#[derive(Clone, Debug)]
pub struct Robot {
    /// Which controller it runs.
    pub controller: ControllerKind,
    /// Start pose.
    pub start: Pose,
    /// Goal position.
    pub goal: DVec2,
    /// Current pose.
    pub pose: Pose,
    /// The controller's state: v_c, the V applied, the adaptation.
    pub control: ControlState,
    /// The attraction U and the inputs of V of the last step (for display).
    pub forces: ForceInputs,
    /// Last drive command after saturation.
    pub cmd: DriveCommand,
    /// The path planned at the start, by the scene's planner (None when planning failed).
    pub planned: Option<Path>,
    /// The path followed now: the planned one, or a replan around a stall.
    pub path: Option<Path>,
    /// Why planning failed, if it did.
    pub plan_error: Option<PlanError>,
    /// The reference point's progress.
    pub reference: Reference,
    /// The reference point this step (x_d, xdot_d, cross-track).
    pub ref_state: ReferenceState,
    /// Latest LiDAR scan.
    pub scan: Scan,
    /// True once the goal is reached.
    pub reached: bool,
    /// True while the security constraint (Eq. (6)) holds the robot.
    pub held: bool,
    /// True while the crossing yield replaces its command (beyond the paper, `crossing_yield`).
    pub yielding: bool,
    /// Metrics so far.
    pub metrics: MetricsAcc,
    /// Telemetry samples (when recording).
    pub telemetry: Vec<TelemetryRow>,
    /// The watch for stalls (beyond the paper, `stall_time`).
    pub stall: StallWatch,
}

impl Robot {
    /// A robot at rest at `start`, heading for `goal` along `path` (None,
    /// with the reason, when planning failed), nothing sensed or measured yet.
    fn at_start(
        params: &Params,
        controller: ControllerKind,
        start: Pose,
        goal: DVec2,
        path: Option<Path>,
        plan_error: Option<PlanError>,
    ) -> Robot {
        let remember = params.beyond_paper.stall_time > 0.0 || params.beyond_paper.progress_time > 0.0;
        Robot {
            controller,
            start,
            goal,
            pose: start,
            control: ControlState::new(params, start.position),
            forces: ForceInputs::default(),
            cmd: DriveCommand::default(),
            planned: path.clone(),
            path,
            plan_error,
            reference: Reference::new(),
            ref_state: ReferenceState { position: start.position, velocity: DVec2::ZERO, cross_track: 0.0 },
            scan: Scan::default(),
            reached: false,
            held: false,
            yielding: false,
            metrics: MetricsAcc::default(),
            telemetry: Vec::new(),
            stall: StallWatch::new(start.position, remember),
        }
    }

    /// Nearest sensed distance of the latest scan (infinite when nothing is sensed).
    ///
    /// ```
    /// # use avi_playground::sim::{controller::ControllerKind, grid::Grid, kinematics::Pose, params::Params};
    /// # use avi_playground::sim::world::{RobotSpec, World, WorldSpec};
    /// # use glam::DVec2;
    /// # let spec = WorldSpec {
    /// #     params: Params::default(),
    /// #     known: Grid::new(60, 20, 0.05, DVec2::ZERO).unwrap(),
    /// #     unknown: vec![],
    /// #     dynamic: vec![],
    /// #     robots: vec![RobotSpec {
    /// #         start: Pose { position: DVec2::new(0.5, 0.5), theta: 0.0 },
    /// #         goal: DVec2::new(2.5, 0.5),
    /// #         controller: ControllerKind::Adaptive,
    /// #     }],
    /// #     seed: 1,
    /// # };
    /// let mut world = World::new(&spec);
    /// assert_eq!(world.robots[0].nearest(), f64::INFINITY, "nothing sensed before the first step");
    /// world.step(0.02);
    /// // The paper's seven rays over the front half-plane: the side walls, 0.5 m away.
    /// assert!((world.robots[0].nearest() - 0.5).abs() < 1e-9);
    /// ```
    pub fn nearest(&self) -> f64 {
        self.scan.ranges.iter().copied().fold(f64::INFINITY, f64::min)
    }
    /// Stiffness and damping in use.
    ///
    /// ```
    /// # use avi_playground::sim::{controller::ControllerKind, grid::Grid, kinematics::Pose, params::Params};
    /// # use avi_playground::sim::world::{RobotSpec, World, WorldSpec};
    /// # use glam::DVec2;
    /// # let spec = WorldSpec {
    /// #     params: Params::default(),
    /// #     known: Grid::new(60, 20, 0.05, DVec2::ZERO).unwrap(),
    /// #     unknown: vec![],
    /// #     dynamic: vec![],
    /// #     robots: vec![RobotSpec {
    /// #         start: Pose { position: DVec2::new(0.5, 0.5), theta: 0.0 },
    /// #         goal: DVec2::new(2.5, 0.5),
    /// #         controller: ControllerKind::Adaptive,
    /// #     }],
    /// #     seed: 1,
    /// # };
    /// let world = World::new(&spec);
    /// let p = &world.params.conventional;
    /// assert_eq!(world.robots[0].gains(), (p.stiffness, p.damping), "the adaptation starts at K and D");
    /// ```
    pub fn gains(&self) -> (f64, f64) {
        (self.control.adaptation.k, self.control.adaptation.d)
    }
    /// True when the robot is stuck at time `t` (now, in a running world),
    /// whatever holds it: not at its goal, and without progress along its
    /// path for more than `metrics::STUCK_NO_PROGRESS_S` or turning in place
    /// for more than `metrics::STUCK_TURNING_S` (see [`MetricsAcc::stuck`]).
    ///
    /// ```
    /// # use avi_playground::sim::{controller::ControllerKind, grid::Grid, kinematics::Pose, params::Params};
    /// # use avi_playground::sim::world::{RobotSpec, World, WorldSpec};
    /// # use glam::DVec2;
    /// # let spec = WorldSpec {
    /// #     params: Params::default(),
    /// #     known: Grid::new(60, 20, 0.05, DVec2::ZERO).unwrap(),
    /// #     unknown: vec![],
    /// #     dynamic: vec![],
    /// #     robots: vec![RobotSpec {
    /// #         start: Pose { position: DVec2::new(0.5, 0.5), theta: 0.0 },
    /// #         goal: DVec2::new(2.5, 0.5),
    /// #         controller: ControllerKind::Adaptive,
    /// #     }],
    /// #     seed: 1,
    /// # };
    /// let mut world = World::new(&spec);
    /// world.run(0.02, 60.0);
    /// assert!(!world.robots[0].stuck(world.time()), "a robot at its goal is not stuck");
    /// ```
    pub fn stuck(&self, t: f64) -> bool {
        !self.reached && self.metrics.stuck(t)
    }
}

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
    /// #     start: Pose { position: DVec2::new(x, y), theta: 0.0 },
    /// #     goal: DVec2::new(gx, gy),
    /// #     controller: ControllerKind::Adaptive,
    /// # };
    /// # // A free room of 3 m x 1 m, 5 cm cells.
    /// # let known = Grid::new(60, 20, 0.05, DVec2::ZERO).unwrap();
    /// # let spec = WorldSpec {
    /// #     params: Params::default(),
    /// #     known,
    /// #     unknown: vec![],
    /// #     dynamic: vec![],
    /// #     robots: vec![robot(0.5, 0.5, 2.5, 0.5)],
    /// #     seed: 1,
    /// # };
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
    /// #     start: Pose { position: DVec2::new(x, y), theta: 0.0 },
    /// #     goal: DVec2::new(gx, gy),
    /// #     controller: ControllerKind::Adaptive,
    /// # };
    /// # // A free room of 3 m x 1 m, 5 cm cells.
    /// # let known = Grid::new(60, 20, 0.05, DVec2::ZERO).unwrap();
    /// # let spec = WorldSpec {
    /// #     params: Params::default(),
    /// #     known,
    /// #     unknown: vec![],
    /// #     dynamic: vec![],
    /// #     robots: vec![robot(0.5, 0.5, 2.5, 0.5)],
    /// #     seed: 1,
    /// # };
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
    /// #     start: Pose { position: DVec2::new(x, y), theta: 0.0 },
    /// #     goal: DVec2::new(gx, gy),
    /// #     controller: ControllerKind::Adaptive,
    /// # };
    /// # // A free room of 3 m x 1 m, 5 cm cells.
    /// # let known = Grid::new(60, 20, 0.05, DVec2::ZERO).unwrap();
    /// # let spec = WorldSpec {
    /// #     params: Params::default(),
    /// #     known,
    /// #     unknown: vec![],
    /// #     dynamic: vec![],
    /// #     robots: vec![robot(0.5, 0.5, 2.5, 0.5)],
    /// #     seed: 1,
    /// # };
    /// let conventional = World::new(&spec).with_controller(ControllerKind::Conventional);
    /// let mut direct = spec.clone();
    /// direct.robots[0].controller = ControllerKind::Conventional;
    /// assert_eq!(conventional.state_text(), World::new(&direct).state_text());
    /// ```
    pub fn with_controller(mut self, kind: ControllerKind) -> World {
        self.robots.iter_mut().for_each(|r| r.controller = kind);
        self
    }

    fn build(spec: &WorldSpec, previous: Option<&World>) -> World {
        let params = spec.params.clone();
        let reused = previous.filter(|w| w.maps.fits(spec));
        let maps = match reused {
            Some(w) => Arc::clone(&w.maps),
            None => Arc::new(StaticMaps::new(spec)),
        };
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
        World {
            params,
            maps,
            dynamic,
            robots,
            time: 0.0,
            steps: 0,
            rng: Rng::new(spec.seed),
            angles,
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
    /// #     start: Pose { position: DVec2::new(x, y), theta: 0.0 },
    /// #     goal: DVec2::new(gx, gy),
    /// #     controller: ControllerKind::Adaptive,
    /// # };
    /// # // A free room of 3 m x 1 m, 5 cm cells.
    /// # let known = Grid::new(60, 20, 0.05, DVec2::ZERO).unwrap();
    /// # let spec = WorldSpec {
    /// #     params: Params::default(),
    /// #     known,
    /// #     unknown: vec![],
    /// #     dynamic: vec![],
    /// #     robots: vec![robot(0.5, 0.5, 2.5, 0.5)],
    /// #     seed: 1,
    /// # };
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
    /// #     start: Pose { position: DVec2::new(x, y), theta: 0.0 },
    /// #     goal: DVec2::new(gx, gy),
    /// #     controller: ControllerKind::Adaptive,
    /// # };
    /// # // A free room of 3 m x 1 m, 5 cm cells.
    /// # let known = Grid::new(60, 20, 0.05, DVec2::ZERO).unwrap();
    /// # let spec = WorldSpec {
    /// #     params: Params::default(),
    /// #     known,
    /// #     unknown: vec![],
    /// #     dynamic: vec![],
    /// #     robots: vec![robot(0.5, 0.5, 2.5, 0.5)],
    /// #     seed: 1,
    /// # };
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
    /// #     start: Pose { position: DVec2::new(x, y), theta: 0.0 },
    /// #     goal: DVec2::new(gx, gy),
    /// #     controller: ControllerKind::Adaptive,
    /// # };
    /// # // A free room of 3 m x 1 m, 5 cm cells.
    /// # let known = Grid::new(60, 20, 0.05, DVec2::ZERO).unwrap();
    /// # let spec = WorldSpec {
    /// #     params: Params::default(),
    /// #     known,
    /// #     unknown: vec![],
    /// #     dynamic: vec![],
    /// #     robots: vec![robot(0.5, 0.5, 2.5, 0.5)],
    /// #     seed: 1,
    /// # };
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
    /// #     start: Pose { position: DVec2::new(x, y), theta: 0.0 },
    /// #     goal: DVec2::new(gx, gy),
    /// #     controller: ControllerKind::Adaptive,
    /// # };
    /// # // A free room of 3 m x 1 m, 5 cm cells.
    /// # let known = Grid::new(60, 20, 0.05, DVec2::ZERO).unwrap();
    /// # let spec = WorldSpec {
    /// #     params: Params::default(),
    /// #     known,
    /// #     unknown: vec![],
    /// #     dynamic: vec![],
    /// #     robots: vec![robot(0.5, 0.5, 2.5, 0.5)],
    /// #     seed: 1,
    /// # };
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
    /// #     start: Pose { position: DVec2::new(x, y), theta: 0.0 },
    /// #     goal: DVec2::new(gx, gy),
    /// #     controller: ControllerKind::Adaptive,
    /// # };
    /// # // A free room of 3 m x 1 m, 5 cm cells.
    /// # let known = Grid::new(60, 20, 0.05, DVec2::ZERO).unwrap();
    /// # let spec = WorldSpec {
    /// #     params: Params::default(),
    /// #     known,
    /// #     unknown: vec![],
    /// #     dynamic: vec![],
    /// #     robots: vec![robot(0.5, 0.5, 2.5, 0.5)],
    /// #     seed: 1,
    /// # };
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
    /// #     start: Pose { position: DVec2::new(x, y), theta: 0.0 },
    /// #     goal: DVec2::new(gx, gy),
    /// #     controller: ControllerKind::Adaptive,
    /// # };
    /// # // A free room of 3 m x 1 m, 5 cm cells.
    /// # let known = Grid::new(60, 20, 0.05, DVec2::ZERO).unwrap();
    /// # let spec = WorldSpec {
    /// #     params: Params::default(),
    /// #     known,
    /// #     unknown: vec![],
    /// #     dynamic: vec![],
    /// #     robots: vec![robot(0.5, 0.5, 2.5, 0.5)],
    /// #     seed: 1,
    /// # };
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
    /// #     start: Pose { position: DVec2::new(x, y), theta: 0.0 },
    /// #     goal: DVec2::new(gx, gy),
    /// #     controller: ControllerKind::Adaptive,
    /// # };
    /// # // A free room of 3 m x 1 m, 5 cm cells.
    /// # let known = Grid::new(60, 20, 0.05, DVec2::ZERO).unwrap();
    /// # let spec = WorldSpec {
    /// #     params: Params::default(),
    /// #     known,
    /// #     unknown: vec![],
    /// #     dynamic: vec![],
    /// #     robots: vec![robot(0.5, 0.5, 2.5, 0.5)],
    /// #     seed: 1,
    /// # };
    /// let mut off = spec.clone();
    /// off.robots.push(robot(0.5, 0.5, 9.0, 0.5));
    /// let errors = World::new(&off).plan_errors();
    /// assert_eq!(errors.len(), 1);
    /// assert_eq!(errors[0].0, 1, "the second robot's goal is off the map");
    /// ```
    pub fn plan_errors(&self) -> Vec<(usize, PlanError)> {
        self.robots.iter().enumerate().filter_map(|(i, r)| r.plan_error.clone().map(|e| (i, e))).collect()
    }
    /// True when every robot with a plan has reached its goal.
    ///
    /// ```
    /// # use avi_playground::sim::{controller::ControllerKind, grid::Grid, kinematics::Pose, params::Params};
    /// # use avi_playground::sim::world::{RobotSpec, World, WorldSpec};
    /// # use glam::DVec2;
    /// # let robot = |x: f64, y: f64, gx: f64, gy: f64| RobotSpec {
    /// #     start: Pose { position: DVec2::new(x, y), theta: 0.0 },
    /// #     goal: DVec2::new(gx, gy),
    /// #     controller: ControllerKind::Adaptive,
    /// # };
    /// # // A free room of 3 m x 1 m, 5 cm cells.
    /// # let known = Grid::new(60, 20, 0.05, DVec2::ZERO).unwrap();
    /// # let spec = WorldSpec {
    /// #     params: Params::default(),
    /// #     known,
    /// #     unknown: vec![],
    /// #     dynamic: vec![],
    /// #     robots: vec![robot(0.5, 0.5, 2.5, 0.5)],
    /// #     seed: 1,
    /// # };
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
    /// #     start: Pose { position: DVec2::new(x, y), theta: 0.0 },
    /// #     goal: DVec2::new(gx, gy),
    /// #     controller: ControllerKind::Adaptive,
    /// # };
    /// # // A free room of 3 m x 1 m, 5 cm cells.
    /// # let known = Grid::new(60, 20, 0.05, DVec2::ZERO).unwrap();
    /// # let spec = WorldSpec {
    /// #     params: Params::default(),
    /// #     known,
    /// #     unknown: vec![],
    /// #     dynamic: vec![],
    /// #     robots: vec![robot(0.5, 0.5, 2.5, 0.5)],
    /// #     seed: 1,
    /// # };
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
    /// #     start: Pose { position: DVec2::new(x, y), theta: 0.0 },
    /// #     goal: DVec2::new(gx, gy),
    /// #     controller: ControllerKind::Adaptive,
    /// # };
    /// # // A free room of 3 m x 1 m, 5 cm cells.
    /// # let known = Grid::new(60, 20, 0.05, DVec2::ZERO).unwrap();
    /// # let spec = WorldSpec {
    /// #     params: Params::default(),
    /// #     known,
    /// #     unknown: vec![],
    /// #     dynamic: vec![],
    /// #     robots: vec![robot(0.5, 0.5, 2.5, 0.5)],
    /// #     seed: 1,
    /// # };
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
    /// #     start: Pose { position: DVec2::new(x, y), theta: 0.0 },
    /// #     goal: DVec2::new(gx, gy),
    /// #     controller: ControllerKind::Adaptive,
    /// # };
    /// # // A free room of 3 m x 1 m, 5 cm cells.
    /// # let known = Grid::new(60, 20, 0.05, DVec2::ZERO).unwrap();
    /// # let spec = WorldSpec {
    /// #     params: Params::default(),
    /// #     known,
    /// #     unknown: vec![],
    /// #     dynamic: vec![],
    /// #     robots: vec![robot(0.5, 0.5, 2.5, 0.5)],
    /// #     seed: 1,
    /// # };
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
