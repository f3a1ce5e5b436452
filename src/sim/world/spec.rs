//! What a world is built from: the core's own input, free of any file
//! format. `formats::scenario` turns a scene file into one; tests and
//! generators can build one directly.

use crate::sim::controller::ControllerKind;
use crate::sim::grid::Grid;
use crate::sim::kinematics::Pose;
use crate::sim::obstacles::DynamicObstacle;
use crate::sim::params::Params;
use glam::DVec2;

/// One robot as a world starts it.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotSpec {
    /// Start pose (its heading is wrapped to (-π, π] when the world is built).
    pub start: Pose,
    /// Goal position, m.
    pub goal: DVec2,
    /// Which controller it runs.
    pub controller: ControllerKind,
}

/// Everything a [`World`](super::World) is built from. A scene file gives
/// one (`formats::scenario::Scenario::world_spec`); it can be written out too:
///
/// ```
/// use avi_playground::sim::controller::ControllerKind;
/// use avi_playground::sim::grid::Grid;
/// use avi_playground::sim::kinematics::Pose;
/// use avi_playground::sim::obstacles::{DynamicObstacle, MotionMode};
/// use avi_playground::sim::params::Params;
/// use avi_playground::sim::world::{RobotSpec, World, WorldSpec};
/// use glam::DVec2;
///
/// let spec = WorldSpec {
///     params: Params::default(),
///     // A free room of 4 m x 2 m, 5 cm cells.
///     known: Grid::new(80, 40, 0.05, DVec2::ZERO).unwrap(),
///     // A box the planner does not know about.
///     unknown: vec![[1.9, 0.9, 2.1, 1.1]],
///     // A disc of 0.2 m crossing the room at 0.3 m/s, to and fro.
///     dynamic: vec![DynamicObstacle::new(
///         0.2,
///         0.3,
///         MotionMode::PingPong,
///         0.0,
///         vec![DVec2::new(3.0, 0.3), DVec2::new(3.0, 1.7)],
///     )],
///     robots: vec![RobotSpec {
///         start: Pose { position: DVec2::new(0.5, 1.0), theta: 7.0 },
///         goal: DVec2::new(3.5, 1.0),
///         controller: ControllerKind::Conventional,
///     }],
///     seed: 7,
/// };
/// let world = World::new(&spec);
/// assert!(world.plan_errors().is_empty(), "the plan goes straight through the unknown box");
/// assert!(world.truth().blocked(40, 20) && !world.known().blocked(40, 20));
/// assert!((world.robots[0].pose.theta - (7.0 - std::f64::consts::TAU)).abs() < 1e-12, "headings are wrapped");
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct WorldSpec {
    /// Model parameters.
    pub params: Params,
    /// The known map (what the planner plans on, once inflated).
    pub known: Grid,
    /// Unknown static obstacles: boxes `[x0, y0, x1, y1]`, m, in the true world only.
    pub unknown: Vec<[f64; 4]>,
    /// Moving obstacles on their routes.
    pub dynamic: Vec<DynamicObstacle>,
    /// The robots.
    pub robots: Vec<RobotSpec>,
    /// Seed of the world's random generator (range noise).
    pub seed: u64,
}
