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

/// Everything a [`World`](super::World) is built from.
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
