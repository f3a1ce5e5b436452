//! The virtual impedance controllers (model.md §5): conventional (attracted to
//! the path), goal-attracted conventional, and adaptive (reference model with
//! gradient adaptation of K and D). [`command`] is the one entry, from what a
//! robot senses to its drive command; the forces U and V are in [`forces`],
//! the adaptation of K and D in [`adaptive`].

use crate::sim::crossing::{yield_drive, Tracker};
use crate::sim::grid::Grid;
use crate::sim::kinematics::{track, DriveCommand, Pose};
use crate::sim::lidar::Scan;
use crate::sim::params::Params;
use glam::DVec2;
use serde::{Deserialize, Serialize};

pub mod adaptive;
pub mod forces;

pub use adaptive::Adaptation;
pub use forces::{attraction, goal_fade, ray_shares, repulsion, ForceInputs, RayShare};

/// Which controller a robot runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ControllerKind {
    /// Adaptive virtual impedance (Sections 3-5 of the paper).
    Adaptive,
    /// Conventional virtual impedance attracted to the planned path (Section 2).
    Conventional,
    /// Textbook virtual impedance attracted straight to the goal.
    GoalAttracted,
}

impl ControllerKind {
    /// The scenario-file name of the controller.
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::Adaptive => "adaptive",
            ControllerKind::Conventional => "conventional",
            ControllerKind::GoalAttracted => "goal_attracted",
        }
    }
    /// Parses a scenario-file name.
    pub fn parse(s: &str) -> Result<ControllerKind, String> {
        match s {
            "adaptive" => Ok(ControllerKind::Adaptive),
            "conventional" => Ok(ControllerKind::Conventional),
            "goal_attracted" => Ok(ControllerKind::GoalAttracted),
            other => Err(format!("unknown controller {other:?} (expected adaptive, conventional or goal_attracted)")),
        }
    }
}

/// What a robot's controller carries from one step to the next.
#[derive(Clone, Debug, PartialEq)]
pub struct ControlState {
    /// The controller's planar velocity v_c (§5.3).
    pub v_c: DVec2,
    /// The repulsion V last applied (low-passed when `repulsion_filter_time` is on).
    pub repulsion: DVec2,
    /// Adaptive state (reference model, K, D); fixed K, D for the other controllers.
    pub adaptation: Adaptation,
    /// How long the robot has been turning on the spot, s (the `spin_limit` of beyond the paper).
    pub spinning: f64,
    /// The tracks of moving discs the crossing yield keeps (empty while `crossing_yield` is off).
    pub tracker: Tracker,
}

impl ControlState {
    /// At rest at `start`, with the parameters' K and D.
    pub fn new(p: &Params, start: DVec2) -> ControlState {
        let tracker = if p.beyond_paper.crossing_yield > 0.0 {
            let own = crate::sim::crossing::tracking_angles(p.beyond_paper.tracking_rays).len();
            Tracker::with_capacity(own.max(crate::sim::lidar::scan_angles(p.sensing.scan).len()))
        } else {
            Tracker::default()
        };
        ControlState {
            v_c: DVec2::ZERO,
            repulsion: DVec2::ZERO,
            adaptation: Adaptation::new(p, start),
            tracker,
            spinning: 0.0,
        }
    }
}

/// What a robot's controller reads in a step.
#[derive(Clone, Copy, Debug)]
pub struct Sensed<'a> {
    /// Which controller it runs.
    pub kind: ControllerKind,
    /// Its pose at the start of the step.
    pub pose: Pose,
    /// Its goal.
    pub goal: DVec2,
    /// The reference point x_d on the path and its velocity xdot_d (§5).
    pub reference: (DVec2, DVec2),
    /// Its LiDAR scan of this step.
    pub scan: &'a Scan,
    /// The scan the crossing yield reads: the same as `scan`, or its own
    /// rays all round with `tracking_rays` (a scan of no rays in a step where
    /// nothing it would track is within range).
    pub track: &'a Scan,
    /// The angular rate of its last command, rad/s (the tracking law keeps a committed turn).
    pub last_w: f64,
    /// Its known map, for the crossing yield's look behind before it backs up (None: no map).
    pub map: Option<&'a Grid>,
    /// What its teammates broadcast, when `sharing` is on (None: the LiDAR only).
    pub team: Option<crate::sim::crossing::Team<'a>>,
}

/// What the controller decided in a step.
#[derive(Clone, Copy, Debug)]
pub struct Command {
    /// The drive command after saturation.
    pub drive: DriveCommand,
    /// True while the security constraint of Eq. (6) holds the robot.
    pub held: bool,
    /// U and the inputs of V (for display).
    pub forces: ForceInputs,
    /// True when the crossing yield replaced the tracking law's command (beyond the paper).
    pub yielding: bool,
}

/// One robot's controller for one step: what it senses to its drive command.
/// In order: the adaptation of K and D (adaptive only, Eq. (19)-(42)), the
/// attraction U of Eq. (2) to x_d (the goal for the goal-attracted
/// controller), the repulsion V of Eq. (4)-(5) with the goal fade and,
/// beyond the paper, the low-pass of `repulsion_filter_time`; the impedance
/// law M xddot = U + V of Eq. (1) integrated into v_c; the security
/// constraint of Eq. (6), which holds the robot while something is closer
/// than L_block in the sector ahead; the tracking law (§5.3); and, beyond
/// the paper (`crossing_yield`), the tracking of moving discs in the scans
/// and the yield to them ([`crate::sim::crossing`]), which may replace the
/// drive command.
pub fn command(p: &Params, s: &Sensed, state: &mut ControlState, dt: f64) -> Command {
    let (x_d, xdot_d) = match s.kind {
        ControllerKind::GoalAttracted => (s.goal, DVec2::ZERO),
        _ => s.reference,
    };
    let x = s.pose.position;
    // Kept to be put back if the crossing yield takes the step over.
    let adaptation = (p.beyond_paper.crossing_yield > 0.0).then(|| state.adaptation.clone());
    if s.kind == ControllerKind::Adaptive {
        state.adaptation.update(p, x, state.v_c, (x_d, xdot_d), s.scan, dt);
    }
    let (k, d) = (state.adaptation.k, state.adaptation.d);
    let u = attraction(k, d, x_d, xdot_d, x, state.v_c);
    let fade = goal_fade(p, x.distance(s.goal));
    // Beyond the paper (`mates_all_round`): with shared state, the other robots
    // push from their broadcast discs all round, not through the rays.
    let mut v = repulsion(p, s.pose.theta, s.scan, state.v_c, fade);
    let mut mates = DVec2::ZERO;
    if let (Some(team), true) = (&s.team, forces::skips_robots(p)) {
        mates = forces::mates_push(p, team, x, s.pose.theta, state.v_c, fade);
        v += mates;
    }
    let forces = ForceInputs { attraction: u, theta: s.pose.theta, v_c: state.v_c, fade, mates };
    // Beyond the paper (`repulsion_filter_time`): a first-order low-pass
    // smooths the jumps of a sparse scan's rays sliding on and off an obstacle's edge.
    let tau = p.beyond_paper.repulsion_filter_time;
    state.repulsion = if tau > 0.0 { state.repulsion + (v - state.repulsion) * (dt / tau).min(1.0) } else { v };
    let v = state.repulsion;
    state.v_c = (state.v_c + (u + v) * (dt / p.conventional.virtual_mass)).clamp_length_max(p.robot.max_linear_speed);
    let held = security_hold(p, s.scan);
    let mut drive = track(p, state.v_c, s.pose.theta, !held, s.last_w);
    let mut yielding = false;
    if p.beyond_paper.crossing_yield > 0.0 && crate::sim::crossing::can_yield(s) {
        state.tracker.update(s.track, p.sensing.sensing_envelope, dt, s.team);
        if let Some(d) = yield_drive(p, &mut state.tracker, s, drive, held, dt) {
            (drive, yielding) = (d, true);
            // The yield's motion is not the impedance law's: the adaptation
            // does not learn from it, and v_c restarts from what the robot does.
            if let Some(a) = adaptation {
                state.adaptation = a;
            }
            state.v_c = DVec2::from_angle(s.pose.theta) * d.v;
        }
    }
    // Beyond the paper (`spin_limit`): a robot that has turned on the spot for this
    // long stops chasing v_c (whose direction turns with what the forward-looking scan
    // sees as the robot turns) and turns to face its reference point x_d instead.
    // The time is counted by [`count_spin`] on the command the robot is given.
    if p.beyond_paper.spin_limit > 0.0 && !yielding && state.spinning >= p.beyond_paper.spin_limit {
        let to = x_d - x;
        let e = if to.length() > 1e-9 { crate::sim::geometry::wrap_angle(to.to_angle() - s.pose.theta) } else { 0.0 };
        let max_w = p.robot.max_angular_speed;
        drive = crate::sim::kinematics::saturate(p, 0.0, (p.tracking.heading_gain * e).clamp(-max_w, max_w));
    }
    Command { drive, held, forces, yielding }
}

/// Beyond the paper (`spin_limit`): counts how long the robot has turned on the
/// spot (as the metrics count it: under 1 cm/s, over 0.5 rad/s), from `drive`: the
/// controller's command, or with `spin_counts_guard` the command the robot is finally
/// given (the clearance guard may cut its forward speed and leave it turning on the
/// spot). The count stands still while the crossing yield drives.
pub fn count_spin(p: &Params, state: &mut ControlState, drive: &DriveCommand, yielding: bool, dt: f64) {
    if p.beyond_paper.spin_limit > 0.0 && !yielding {
        use crate::sim::metrics::{TURN_IN_PLACE_RATE, TURN_IN_PLACE_SPEED};
        let spins = drive.v.abs() < TURN_IN_PLACE_SPEED && drive.w.abs() > TURN_IN_PLACE_RATE;
        state.spinning = if spins { state.spinning + dt } else { 0.0 };
    }
}

/// The security constraint of Eq. (6): true while a ray in the sector ahead
/// (|angle| within the block half-angle) reads L_block or less.
pub fn security_hold(p: &Params, scan: &Scan) -> bool {
    let c = &p.conventional;
    scan.angles
        .iter()
        .zip(&scan.ranges)
        .any(|(&a, &dist)| a.abs() <= c.block_half_angle + 1e-12 && dist <= c.block_distance)
}
