//! The virtual impedance controllers (model.md §5): conventional (attracted to
//! the path), goal-attracted conventional, and adaptive (reference model with
//! gradient adaptation of K and D).

use crate::sim::crossing::{yield_drive, Tracker};
use crate::sim::grid::Grid;
use crate::sim::kinematics::{track, DriveCommand, Pose};
use crate::sim::lidar::{Hit, Scan};
use crate::sim::params::Params;
use glam::DVec2;
use serde::{Deserialize, Serialize};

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

/// Attraction U = K (x_d - x) + D (xdot_d - xdot), Eq. (2).
pub fn attraction(k: f64, d: f64, x_d: DVec2, xdot_d: DVec2, x: DVec2, xdot: DVec2) -> DVec2 {
    (x_d - x) * k + (xdot_d - xdot) * d
}

/// How much of the repulsion from static obstacles is left at `to_goal`
/// metres from the robot's own goal: `min(1, to_goal / rho)^2` within the
/// radius rho = `goal_repulsion_radius`, 1 everywhere when it is 0 (the
/// paper's law). Beyond the paper: the remedy of Ge and Cui ("New potential
/// functions for mobile robot path planning", IEEE Trans. Robotics and
/// Automation 16(5), 2000) for goals next to obstacles, whose repulsion is
/// multiplied by a power of the distance to the goal so that the goal stays
/// the equilibrium. Here it fades only what stays put (walls, unknown boxes);
/// robots and moving obstacles push as before, and Eq. (6) still holds.
pub fn goal_fade(p: &Params, to_goal: f64) -> f64 {
    let rho = p.beyond_paper.goal_repulsion_radius;
    if rho > 0.0 && to_goal < rho {
        let x = to_goal / rho;
        x * x
    } else {
        1.0
    }
}

/// One ray's share of the repulsion V of Eq. (4)-(5): the radial
/// spring-damper term along n_j and, when `keep_right_gain` is on, the
/// keep-right term (beyond the paper, model.md §5.1). V is their sum over the
/// rays inside their zone ([`repulsion`]); the page draws each share.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayShare {
    /// Index of the ray in the scan.
    pub ray: usize,
    /// w_ray [K_e (S - d_j) - D_e ddot_j] n_j, Eq. (4)-(5).
    pub radial: DVec2,
    /// keep_right_gain w_ray K_e (S - d_j) max(cos a_j, 0) perp(n_j); None when the term is off.
    pub keep_right: Option<DVec2>,
}

impl RayShare {
    /// The ray's whole share of V.
    pub fn total(&self) -> DVec2 {
        match self.keep_right {
            Some(k) => self.radial + k,
            None => self.radial,
        }
    }
}

/// The share of V of every ray hit inside the security zone S (Eq. (4)-(5), see
/// [`repulsion`]), in ray order; rays outside their zone have none.
///
/// For hit j at distance d_j along unit ray u_j, n_j = -u_j points from the
/// hit to the robot and ddot_j = n_j . (xdot - xdot_j) is the rate of change
/// of d_j (negative when closing), with xdot read as v_c (§5.3) and xdot_j
/// the velocity of what the ray hit: V_j = K_e (S - d_j) n_j - D_e ddot_j n_j.
/// *Correction*: the damping opposes the closing speed (the paper's
/// `+ D (xdot_i - xdot_j)` feeds energy in).
/// Hits on static obstacles count `fade` of their force ([`goal_fade`]).
pub fn ray_shares<'a>(
    p: &'a Params,
    theta: f64,
    scan: &'a Scan,
    v_c: DVec2,
    fade: f64,
) -> impl Iterator<Item = RayShare> + 'a {
    let zone = p.sensing.security_zone;
    let weight = crate::sim::lidar::ray_weight(p.sensing.scan);
    scan.angles.iter().zip(&scan.ranges).enumerate().filter_map(move |(j, (&a, &d))| {
        // Beyond the paper (`known_wall_zone`): a known wall pushes only
        // inside its own, smaller zone; the planner already kept the path off it.
        let hit = scan.hit(j);
        let kz = p.beyond_paper.known_wall_zone;
        let s = if kz > 0.0 && hit == Hit::Known { zone.min(kz) } else { zone };
        if d.is_nan() || d >= s {
            return None;
        }
        let n = -DVec2::from_angle(theta + a);
        let ddot = n.dot(v_c - scan.hit_velocity.get(j).copied().unwrap_or(DVec2::ZERO));
        // Beyond the paper (`goal_fade_still_robots`): a robot that stands
        // still (parked at its goal, or waiting) fades like a wall.
        let still = p.beyond_paper.goal_fade_still_robots;
        let hit_v = scan.hit_velocity.get(j).copied().unwrap_or(DVec2::ZERO);
        let still_robot = still > 0.0 && hit == Hit::Robot && hit_v.length() < still;
        let w = if hit.is_static() || still_robot { weight * fade } else { weight };
        let spring = w * p.conventional.obstacle_stiffness * (s - d);
        let radial = n * (spring - w * p.conventional.obstacle_damping * ddot);
        // n turned a quarter turn left points to the robot's right when
        // the hit is dead ahead; weight by how frontal the hit is.
        let keep_right = (p.beyond_paper.keep_right_gain > 0.0).then(|| {
            let frontal = libm::cos(a).max(0.0);
            DVec2::new(-n.y, n.x) * (p.beyond_paper.keep_right_gain * spring * frontal)
        });
        Some(RayShare { ray: j, radial, keep_right })
    })
}

/// Repulsion of Eq. (4)-(5) from every ray hit inside the security zone S,
/// plus the optional keep-right term (beyond the paper, model.md §5.1): the
/// sum of the [`ray_shares`], each ray's radial term added before its
/// keep-right term.
pub fn repulsion(p: &Params, theta: f64, scan: &Scan, v_c: DVec2, fade: f64) -> DVec2 {
    let mut f = DVec2::ZERO;
    for share in ray_shares(p, theta, scan, v_c, fade) {
        f += share.radial;
        if let Some(k) = share.keep_right {
            f += k;
        }
    }
    f
}

/// What the impedance law of one robot worked from in its last step: the
/// attraction U of Eq. (2) and the inputs of the repulsion (heading, v_c and
/// goal fade before the step's update), from which [`ray_shares`] gives back
/// the step's V ray by ray. Kept for display; it changes no result.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ForceInputs {
    /// The attraction U, N.
    pub attraction: DVec2,
    /// The heading the scan's rays were turned by, rad.
    pub theta: f64,
    /// v_c as it entered Eq. (4)-(5), m/s.
    pub v_c: DVec2,
    /// The goal fade of the static hits ([`goal_fade`]).
    pub fade: f64,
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
            Tracker::with_capacity(crate::sim::lidar::scan_angles(p.sensing.scan).len())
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
    let v = repulsion(p, s.pose.theta, s.scan, state.v_c, fade);
    let forces = ForceInputs { attraction: u, theta: s.pose.theta, v_c: state.v_c, fade };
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
        state.tracker.update(s.scan, p.sensing.sensing_envelope, dt, s.team);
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
    let limit = p.beyond_paper.spin_limit;
    if limit > 0.0 && !yielding {
        if state.spinning >= limit {
            let to = x_d - x;
            let e =
                if to.length() > 1e-9 { crate::sim::geometry::wrap_angle(to.to_angle() - s.pose.theta) } else { 0.0 };
            let max_w = p.robot.max_angular_speed;
            drive = crate::sim::kinematics::saturate(p, 0.0, (p.tracking.heading_gain * e).clamp(-max_w, max_w));
        }
        // Turning on the spot as the metrics count it.
        use crate::sim::metrics::{TURN_IN_PLACE_RATE, TURN_IN_PLACE_SPEED};
        let spins = drive.v.abs() < TURN_IN_PLACE_SPEED && drive.w.abs() > TURN_IN_PLACE_RATE;
        state.spinning = if spins { state.spinning + dt } else { 0.0 };
    }
    Command { drive, held, forces, yielding }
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

/// Adaptive state of one robot: the reference model and the adapted K, D.
#[derive(Clone, Debug, PartialEq)]
pub struct Adaptation {
    /// Adapted stiffness K.
    pub k: f64,
    /// Adapted damping D.
    pub d: f64,
    /// Reference model position x_ref.
    pub x_ref: DVec2,
    /// Reference model velocity xdot_ref.
    pub v_ref: DVec2,
    /// Last value of the cost J, Eq. (27).
    pub cost: f64,
}

impl Adaptation {
    /// Starts at the parameters' K and D with the reference model at `start`, at rest.
    pub fn new(p: &Params, start: DVec2) -> Self {
        Adaptation {
            k: p.conventional.stiffness,
            d: p.conventional.damping,
            x_ref: start,
            v_ref: DVec2::ZERO,
            cost: 0.0,
        }
    }

    /// One step of the reference model (Eq. (19)-(26)) and of the gradient update
    /// of K and D (Eq. (27)-(42)), for a robot at `x` with velocity `xdot` (v_c),
    /// reference point `x_d`, `xdot_d`, and the robot's latest `scan`.
    pub fn update(&mut self, p: &Params, x: DVec2, xdot: DVec2, reference: (DVec2, DVec2), scan: &Scan, dt: f64) {
        let (x_d, xdot_d) = reference;
        // Reference model, Eq. (19) corrected: xddot_ref = w_n^2 (x_d - x_ref) + 2 zeta w_n (xdot_d - xdot_ref).
        let wn = p.reference_omega();
        let a_ref =
            (x_d - self.x_ref) * (wn * wn) + (xdot_d - self.v_ref) * (2.0 * p.adaptive.reference_damping_ratio * wn);
        self.v_ref += a_ref * dt;
        self.x_ref += self.v_ref * dt;

        // g = (X - X_ref) - lambda sum_j delta_ij (X - X_j), X = [x, xdot, y, ydot],
        // X_j the sensed point with the velocity of what the ray hit; delta_ij = 1
        // inside the sensing envelope R (Eq. (27)-(39)), each ray weighted as in Eq. (4).
        // Only the velocity part of g is needed: dX/dK and dX/dD have no
        // position part (Eq. (40)-(41)).
        let e_pos = x - self.x_ref;
        let e_vel = xdot - self.v_ref;
        let weight = crate::sim::lidar::ray_weight(p.sensing.scan);
        let mut g_vel = e_vel;
        let mut obstacle_cost = 0.0;
        for (j, &d) in scan.ranges.iter().enumerate() {
            if d < p.sensing.sensing_envelope {
                let v_j = scan.hit_velocity.get(j).copied().unwrap_or(DVec2::ZERO);
                g_vel -= (xdot - v_j) * (weight * p.adaptive.obstacle_weight);
                let dsec = p.adaptive.security_distance;
                obstacle_cost += weight * p.adaptive.obstacle_weight * (dsec * dsec - d * d);
            }
        }
        self.cost = 0.5 * (e_pos.length_squared() + e_vel.length_squared()) + 0.5 * obstacle_cost;

        // Sensitivities, Eq. (40)-(41): dX/dK = [0, -(x - x_d)/M, 0, -(y - y_d)/M],
        // dX/dD = [0, -(xdot - xdot_d)/M, 0, -(ydot - ydot_d)/M].
        let m = p.conventional.virtual_mass;
        let dj_dk = g_vel.dot((x - x_d) * (-1.0 / m));
        let dj_dd = g_vel.dot((xdot - xdot_d) * (-1.0 / m));
        // Update, Eq. (42), clamped to the positive band.
        let (mut k, mut d) = (self.k - p.adaptive.adaptation_rate * dj_dk, self.d - p.adaptive.adaptation_rate * dj_dd);
        // Beyond the paper (`gain_leakage`): sigma-modification pulls the
        // gains back towards the nominal K, D, so they cannot drift to a
        // bound and stay there once the error that drove them is gone.
        let sigma = p.beyond_paper.gain_leakage;
        if sigma > 0.0 {
            k -= sigma * dt * (k - p.conventional.stiffness);
            d -= sigma * dt * (d - p.conventional.damping);
        }
        // A non-finite step (a diverging input) keeps the previous gains.
        if k.is_finite() && d.is_finite() {
            self.k = k.clamp(p.adaptive.stiffness_min, p.adaptive.stiffness_max);
            self.d = d.clamp(p.adaptive.damping_min, p.adaptive.damping_max);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A scan of one ray straight ahead that hit `hit` at `range`.
    fn one_ray(range: f64, hit: Hit) -> Scan {
        Scan {
            angles: vec![0.0],
            ranges: vec![range],
            hit_velocity: vec![DVec2::ZERO],
            hits: vec![hit],
            ..Scan::default()
        }
    }

    #[test]
    fn a_known_wall_pushes_only_inside_its_zone_when_that_is_on() {
        let mut p = Params::default();
        p.beyond_paper.known_wall_zone = 0.5;
        assert_eq!(repulsion(&p, 0.0, &one_ray(0.6, Hit::Known), DVec2::ZERO, 1.0), DVec2::ZERO);
        assert!(repulsion(&p, 0.0, &one_ray(0.6, Hit::Unknown), DVec2::ZERO, 1.0).x < 0.0, "unknown: all of S");
        assert!(repulsion(&p, 0.0, &one_ray(0.4, Hit::Known), DVec2::ZERO, 1.0).x < 0.0);
        p.beyond_paper.known_wall_zone = 0.0; // the paper: every wall inside S
        assert!(repulsion(&p, 0.0, &one_ray(0.6, Hit::Known), DVec2::ZERO, 1.0).x < 0.0);
    }

    #[test]
    fn the_goal_fade_is_one_when_off_and_far_and_zero_at_the_goal() {
        let mut p = Params::default();
        p.beyond_paper.goal_repulsion_radius = 1.5;
        assert_eq!((goal_fade(&p, 2.0), goal_fade(&p, 0.0)), (1.0, 0.0));
        assert!((goal_fade(&p, 0.75) - 0.25).abs() < 1e-12);
        let static_push = repulsion(&p, 0.0, &one_ray(0.5, Hit::Known), DVec2::ZERO, 0.25);
        let robot_push = repulsion(&p, 0.0, &one_ray(0.5, Hit::Robot), DVec2::ZERO, 0.25);
        assert!(static_push.x > robot_push.x, "the fade spares robots: {static_push:?} {robot_push:?}");
        p.beyond_paper.goal_repulsion_radius = 0.0;
        assert_eq!(goal_fade(&p, 0.0), 1.0);
    }

    #[test]
    fn leakage_pulls_the_gains_back_and_is_nothing_when_off() {
        let mut p = Params::default();
        let run = |p: &Params| {
            let mut a = Adaptation::new(p, DVec2::ZERO);
            a.k = 10.0;
            a.update(p, DVec2::ZERO, DVec2::ZERO, (DVec2::ZERO, DVec2::ZERO), &Scan::default(), 0.02);
            a.k
        };
        p.beyond_paper.gain_leakage = 0.0;
        assert_eq!(run(&p), 10.0, "no error, no gradient, no leak: K stays");
        p.beyond_paper.gain_leakage = 1.0;
        assert!((run(&p) - (10.0 - 0.02 * 7.0)).abs() < 1e-12);
    }

    #[test]
    fn the_shares_are_the_rays_inside_the_zone_and_sum_to_the_repulsion() {
        let scan = Scan {
            angles: vec![-1.0, -0.3, 0.0, 0.4, 1.2],
            ranges: vec![0.3, 1.5, 0.55, f64::INFINITY, 0.8],
            hit_velocity: vec![DVec2::ZERO, DVec2::ZERO, DVec2::new(-0.1, 0.05), DVec2::ZERO, DVec2::ZERO],
            hits: vec![Hit::Known, Hit::Known, Hit::Robot, Hit::Nothing, Hit::Unknown],
            ..Scan::default()
        };
        for keep_right in [0.0, 1.0] {
            let mut p = Params::default();
            p.beyond_paper.keep_right_gain = keep_right;
            let v_c = DVec2::new(0.12, -0.03);
            let shares: Vec<RayShare> = ray_shares(&p, 0.7, &scan, v_c, 0.6).collect();
            // Known walls push inside the 0.5 m known-wall zone only: ray 0 (0.3 m) acts, 1 does not.
            assert_eq!(shares.iter().map(|s| s.ray).collect::<Vec<_>>(), vec![0, 2, 4]);
            assert_eq!(shares.iter().all(|s| s.keep_right.is_some()), keep_right > 0.0);
            let mut sum = DVec2::ZERO;
            for s in &shares {
                sum += s.radial;
                if let Some(k) = s.keep_right {
                    sum += k;
                }
            }
            let v = repulsion(&p, 0.7, &scan, v_c, 0.6);
            assert_eq!((sum.x.to_bits(), sum.y.to_bits()), (v.x.to_bits(), v.y.to_bits()));
            let total: DVec2 = shares.iter().map(RayShare::total).sum();
            assert!((total - v).length() < 1e-12, "{total:?} {v:?}");
        }
    }

    #[test]
    fn repulsion_is_zero_outside_security_zone() {
        let p = Params::default();
        let scan = one_ray(1.5, Hit::Known);
        assert_eq!(repulsion(&p, 0.0, &scan, DVec2::ZERO, 1.0), DVec2::ZERO);
    }

    #[test]
    fn repulsion_pushes_away_and_damping_opposes_closing() {
        let mut p = Params::default();
        p.beyond_paper.keep_right_gain = 0.0;
        let scan = one_ray(0.5, Hit::Unknown);
        let still = repulsion(&p, 0.0, &scan, DVec2::ZERO, 1.0);
        assert!(still.x < 0.0 && still.y.abs() < 1e-12);
        let closing = repulsion(&p, 0.0, &scan, DVec2::new(0.2, 0.0), 1.0);
        assert!(closing.x < still.x, "closing speed adds repulsion");
    }

    #[test]
    fn keep_right_turns_to_the_right() {
        let p = Params::default();
        let scan = one_ray(0.5, Hit::Unknown);
        let f = repulsion(&p, 0.0, &scan, DVec2::ZERO, 1.0);
        assert!(f.y < 0.0, "heading +x, the right is -y: {f:?}");
    }

    #[test]
    fn lagging_robot_stiffens() {
        let p = Params::default();
        let mut a = Adaptation::new(&p, DVec2::ZERO);
        a.x_ref = DVec2::new(1.0, 0.0);
        a.v_ref = DVec2::new(0.2, 0.0);
        let scan = Scan::default();
        a.update(&p, DVec2::ZERO, DVec2::ZERO, (DVec2::new(1.0, 0.0), DVec2::new(0.15, 0.0)), &scan, 0.02);
        assert!(a.k > p.conventional.stiffness, "K {}", a.k);
    }
}
