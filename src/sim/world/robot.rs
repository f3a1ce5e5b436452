//! One simulated robot: its plan, its controller's state, what it senses
//! and what it has done.

use super::StallWatch;
use crate::sim::astar::PlanError;
use crate::sim::controller::{ControlState, ControllerKind, ForceInputs};
use crate::sim::kinematics::{DriveCommand, Pose};
use crate::sim::lidar::Scan;
use crate::sim::metrics::{MetricsAcc, TelemetryRow};
use crate::sim::params::Params;
use crate::sim::path::{Path, Reference, ReferenceState};
use glam::DVec2;

/// One simulated robot: its plan, controller state, sensing and metrics.
///
/// Laid out in the order of its fields (`repr(C)`): what every step reads of
/// every robot comes first, side by side, so that the passes over a
/// thousand robots read a few cache lines of each, not one line from each of many places.
#[derive(Clone, Debug)]
#[repr(C)]
pub struct Robot {
    /// Current pose.
    pub pose: Pose,
    /// The path followed now: the planned one, or a replan around a stall.
    pub path: Option<Path>,
    /// The reference point's progress.
    pub reference: Reference,
    /// The watch for stalls (beyond the paper, `stall_time`).
    pub stall: StallWatch,
    /// The narrow passages of its path and its wait for the next (beyond the paper, `passage_width`).
    pub passages: super::Passages,
    /// Last drive command after saturation.
    pub cmd: DriveCommand,
    /// The reference point this step (x_d, xdot_d, cross-track).
    pub ref_state: ReferenceState,
    /// Goal position.
    pub goal: DVec2,
    /// True once the goal is reached.
    pub reached: bool,
    /// True while the security constraint (Eq. (6)) holds the robot.
    pub held: bool,
    /// True while the crossing yield replaces its command (beyond the paper, `crossing_yield`).
    pub yielding: bool,
    /// Which controller it runs.
    pub controller: ControllerKind,
    /// Start pose.
    pub start: Pose,
    /// The controller's state: v_c, the V applied, the adaptation.
    pub control: ControlState,
    /// The attraction U and the inputs of V of the last step (for display).
    pub forces: ForceInputs,
    /// The path planned at the start, by the scene's planner (None when planning failed).
    pub planned: Option<Path>,
    /// Why planning failed, if it did.
    pub plan_error: Option<PlanError>,
    /// Latest LiDAR scan.
    pub scan: Scan,
    /// The crossing yield's own scan all round, with `tracking_rays` (else empty; empty too in a step where nothing it tracks is in range, see model.md §5.5).
    pub track_scan: Scan,
    /// Metrics so far.
    pub metrics: MetricsAcc,
    /// Telemetry samples (when recording).
    pub telemetry: Vec<TelemetryRow>,
}

impl Robot {
    /// A robot at rest at `start`, heading for `goal` along `path` (None,
    /// with the reason, when planning failed), nothing sensed or measured yet.
    pub(super) fn at_start(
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
            track_scan: Scan::default(),
            reached: false,
            held: false,
            yielding: false,
            metrics: MetricsAcc::default(),
            telemetry: Vec::new(),
            stall: StallWatch::new(start.position, remember),
            passages: super::Passages::default(),
        }
    }

    /// Nearest sensed distance of the latest scan (infinite when nothing is sensed).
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
    /// # let robot = |x: f64, y: f64, gx: f64, gy: f64| RobotSpec {
    /// #     start: Pose { position: DVec2::new(x, y), theta: 0.0 }, goal: DVec2::new(gx, gy),
    /// #     controller: ControllerKind::Adaptive };
    /// # // A free room of 3 m x 1 m, 5 cm cells; one robot crossing it.
    /// # let (known, robots) = (Grid::new(60, 20, 0.05, DVec2::ZERO).unwrap(), vec![robot(0.5, 0.5, 2.5, 0.5)]);
    /// # let spec = WorldSpec { params: Params::default(), known, unknown: vec![], dynamic: vec![], robots, seed: 1 };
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
    /// # let robot = |x: f64, y: f64, gx: f64, gy: f64| RobotSpec {
    /// #     start: Pose { position: DVec2::new(x, y), theta: 0.0 }, goal: DVec2::new(gx, gy),
    /// #     controller: ControllerKind::Adaptive };
    /// # // A free room of 3 m x 1 m, 5 cm cells; one robot crossing it.
    /// # let (known, robots) = (Grid::new(60, 20, 0.05, DVec2::ZERO).unwrap(), vec![robot(0.5, 0.5, 2.5, 0.5)]);
    /// # let spec = WorldSpec { params: Params::default(), known, unknown: vec![], dynamic: vec![], robots, seed: 1 };
    /// let mut world = World::new(&spec);
    /// world.run(0.02, 60.0);
    /// assert!(!world.robots[0].stuck(world.time()), "a robot at its goal is not stuck");
    /// ```
    pub fn stuck(&self, t: f64) -> bool {
        !self.reached && self.metrics.stuck(t)
    }
}
