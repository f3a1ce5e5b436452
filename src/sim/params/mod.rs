//! Every tunable of model.md in one struct, grouped as the model is, with
//! its defaults. The flat object of scenario files is in [`flat`], the table
//! that names, labels and bounds each number in [`table`], the checks
//! ([`Params::validate`]) in `validate.rs`, and the switch between the
//! paper's law and the remedies beyond it ([`Params::with_beyond_paper`]) in
//! `beyond.rs`.

use serde::{Deserialize, Serialize};

mod beyond;
pub mod flat;
pub mod table;
mod validate;

pub use flat::ParamOverrides;
pub use table::{ParamInfo, BEYOND_GROUP, PARAM_NAMES, PARAM_TABLE};

/// The LiDAR layout (model.md §3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ScanKind {
    /// The paper's seven rays over the front half-plane (Table 1).
    Paper7,
    /// A full 360-ray scan at 1 degree, like the LDS-01 (0.12-3.5 m).
    Full360,
}

/// The path planner (model.md §4): both find a shortest 8-connected path
/// without corner cutting; among paths of equal cost they may pick different ones.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlannerKind {
    /// Jump Point Search on the map's bit grid (Harabor and Grastien 2011, 2014): fast on big maps.
    #[default]
    Jps,
    /// A*, the paper's planner.
    Astar,
}

/// All model parameters, grouped as the model is; `Default` gives this
/// build's defaults, the newest version of [`crate::sim::defaults`] (the
/// groups' own `Default`s are version 1). In scenario files they are one flat
/// object (`params.stiffness`, not `params.conventional.stiffness`), read and
/// written through [`PARAM_TABLE`].
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// The robot: TurtleBot3 Burger drive (Table 1, Eq. (7)-(9)) and its footprint.
    pub robot: RobotParams,
    /// The LiDAR (§3): layout, envelope, security zone, noise.
    pub sensing: SensingParams,
    /// The conventional impedance law, Eq. (1)-(5), and the security constraint, Eq. (6).
    pub conventional: ConventionalParams,
    /// The adaptive law: reference model (Eq. (19)), cost (Eq. (27)) and gradient descent (Eq. (42)).
    pub adaptive: AdaptiveParams,
    /// The reference point along the path (§5) and the force-to-wheels law (§5.3).
    pub tracking: TrackingParams,
    /// Additions beyond the paper, each off at 0 (or, for the turn commit, at pi or more), which gives the paper's law.
    pub beyond_paper: BeyondPaperParams,
    /// What the §7 metrics count: reaching the goal, sign reversals, recovery.
    pub evaluation: EvaluationParams,
    /// The path planner (§4).
    pub planner: PlannerKind,
}

/// The robot: TurtleBot3 Burger drive (Table 1, Eq. (7)-(9)) and its footprint.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotParams {
    /// Wheel radius r, m (Table 1).
    pub wheel_radius: f64,
    /// Wheel separation L, m (Table 1).
    pub wheel_separation: f64,
    /// Footprint radius of the robot disc, m.
    pub footprint_radius: f64,
    /// Maximum linear speed, m/s.
    pub max_linear_speed: f64,
    /// Maximum angular speed, rad/s.
    pub max_angular_speed: f64,
    /// Extra clearance added to the footprint when inflating the known map, m.
    pub inflation_margin: f64,
}

impl Default for RobotParams {
    fn default() -> Self {
        RobotParams {
            wheel_radius: 0.033,
            wheel_separation: 0.160,
            footprint_radius: 0.105,
            max_linear_speed: 0.22,
            max_angular_speed: 2.84,
            inflation_margin: 0.05,
        }
    }
}

/// The LiDAR (§3): layout, envelope, security zone, noise.
#[derive(Clone, Debug, PartialEq)]
pub struct SensingParams {
    /// Sensing envelope R: hits farther away are ignored, m (Table 1).
    pub sensing_envelope: f64,
    /// Security zone S: repulsion acts only inside it, m (Table 1).
    pub security_zone: f64,
    /// LiDAR layout.
    pub scan: ScanKind,
    /// Standard deviation of Gaussian range noise, m (0 = none).
    pub range_noise_std: f64,
}

impl Default for SensingParams {
    fn default() -> Self {
        SensingParams { sensing_envelope: 2.0, security_zone: 1.0, scan: ScanKind::Paper7, range_noise_std: 0.0 }
    }
}

/// The conventional impedance law, Eq. (1)-(5), and the security constraint, Eq. (6).
#[derive(Clone, Debug, PartialEq)]
pub struct ConventionalParams {
    /// Virtual mass M, kg (Table 1).
    pub virtual_mass: f64,
    /// Stiffness K of the attraction to the path, N/m (Table 1).
    pub stiffness: f64,
    /// Damping D of the attraction to the path, N s/m (Table 1).
    pub damping: f64,
    /// Repulsion stiffness K_e inside the security zone, N/m (Eq. (4)).
    pub obstacle_stiffness: f64,
    /// Repulsion damping D_e on the closing speed, N s/m (Eq. (5)).
    pub obstacle_damping: f64,
    /// Security constraint distance L_block, m (Eq. (6)).
    pub block_distance: f64,
    /// Half-angle of the sector ahead checked by Eq. (6), rad.
    pub block_half_angle: f64,
}

impl Default for ConventionalParams {
    fn default() -> Self {
        ConventionalParams {
            virtual_mass: 1.0,
            stiffness: 3.0,
            damping: 4.0,
            // Chosen so that repulsion inside S dominates attraction, as the
            // paper asks: one ray 0.4 m from a wall already pushes with
            // 10 * (1 - 0.4) = 6 N, twice the spring's pull at 1 m (K = 3).
            obstacle_stiffness: 10.0,
            obstacle_damping: 2.0,
            block_distance: 0.155,
            block_half_angle: std::f64::consts::FRAC_PI_3,
        }
    }
}

/// The adaptive law: reference model (Eq. (19)), cost (Eq. (27)) and gradient descent (Eq. (42)).
#[derive(Clone, Debug, PartialEq)]
pub struct AdaptiveParams {
    /// Adaptation rate eta of the gradient descent (Eq. (42)).
    pub adaptation_rate: f64,
    /// Weight lambda of the obstacle term of the cost (Eq. (27)).
    pub obstacle_weight: f64,
    /// Security distance d_sec of the cost (Eq. (27)), m.
    pub security_distance: f64,
    /// Damping ratio zeta of the reference model (Eq. (19)).
    pub reference_damping_ratio: f64,
    /// Natural frequency w_n of the reference model, rad/s; 0 means sqrt(K/M).
    pub reference_natural_frequency: f64,
    /// Lower bound of the adapted stiffness K.
    pub stiffness_min: f64,
    /// Upper bound of the adapted stiffness K.
    pub stiffness_max: f64,
    /// Lower bound of the adapted damping D.
    pub damping_min: f64,
    /// Upper bound of the adapted damping D.
    pub damping_max: f64,
}

impl Default for AdaptiveParams {
    fn default() -> Self {
        AdaptiveParams {
            // eta and lambda (Eq. (42), (27)), from a sweep on paper-sim1: eta = 0.5
            // reached the goal first (50.9 s) with the fewest omega reversals
            // of the adaptive runs; 2 and 8 drove K, D to their bounds, passed
            // closer to the box and arrived later (docs/model.md, §5.4). lambda = 0.05
            // keeps the obstacle term (up to 7 rays inside R) below the
            // tracking term, so it cannot flip the gradient's sign.
            adaptation_rate: 0.5,
            obstacle_weight: 0.05,
            security_distance: 1.0,
            reference_damping_ratio: 1.0,
            reference_natural_frequency: 0.0,
            stiffness_min: 0.5,
            stiffness_max: 20.0,
            damping_min: 0.5,
            damping_max: 20.0,
        }
    }
}

/// The reference point along the path (§5) and the force-to-wheels law (§5.3).
#[derive(Clone, Debug, PartialEq)]
pub struct TrackingParams {
    /// Speed of the reference point along the path, m/s.
    pub nominal_speed: f64,
    /// Deceleration of the reference point into the goal, m/s^2 (0: it stops at once).
    pub goal_deceleration: f64,
    /// Farthest the reference point may run ahead of the robot's projection, m.
    pub lookahead: f64,
    /// Heading gain k_theta of the drive's tracking law, 1/s (§5.3).
    pub heading_gain: f64,
}

impl Default for TrackingParams {
    fn default() -> Self {
        TrackingParams {
            nominal_speed: 0.15,
            // "Slow it to zero at the goal" (model.md §5): from 0.15 m/s over
            // the last 0.22 m, without the force step of a sudden stop.
            goal_deceleration: 0.05,
            lookahead: 1.5,
            heading_gain: 3.0,
        }
    }
}

/// Additions beyond the paper, each off at 0 (or, for the turn commit, at pi or more), which gives the paper's law.
#[derive(Clone, Debug, PartialEq)]
pub struct BeyondPaperParams {
    /// Beyond this heading error a turn in progress keeps its direction, rad (>= pi: the plain §5.3 law).
    pub turn_commit_angle: f64,
    /// Commands slower than this do not turn the robot, m/s (0: the plain §5.3 law).
    pub min_tracked_speed: f64,
    /// Symmetry-breaking gain: share of the frontal repulsion turned to the robot's right (0 = the paper's radial repulsion).
    pub keep_right_gain: f64,
    /// Within this distance of its own goal, repulsion from static obstacles fades as (distance / radius)^2, so the goal stays the equilibrium (after Ge and Cui 2000), m (0: off, the paper's law).
    pub goal_repulsion_radius: f64,
    /// Rays whose hit lies on the known map (walls the planner already kept the path clear of) repel only inside this distance instead of the security zone S, m (0: off, the paper's law).
    pub known_wall_zone: f64,
    /// A robot that has moved less than 0.1 m in this long, with something the planner did not know inside its security zone at the end, is stalled: it replans around what it has seen, on a copy of the inflated known map, s (0: off, the paper's controller). It shows as stalled from half this time.
    pub stall_time: f64,
    /// Leakage sigma of the adapted gains towards the nominal K and D (sigma-modification, Ioannou and Kokotovic 1984), 1/s (0: off, the paper's Eq. (42)).
    pub gain_leakage: f64,
    /// Time constant of a first-order low-pass on the repulsion V, s (0: off, the paper's Eq. (4)-(5) as sensed).
    pub repulsion_filter_time: f64,
    /// Robots sensed moving slower than this (parked at their goals, waiting, or slowed in a crowd) fade near one's own goal like static obstacles (the goal fade of `goal_repulsion_radius`), so that a goal 0.5 m from a parked neighbour stays the equilibrium and a crowd converging on goals 0.5 m apart does not hold itself off them; Eq. (6) still holds, m/s (0: off, the paper's law; 0.02 in defaults 2 to 4, 0.1 from version 5).
    pub goal_fade_still_robots: f64,
    /// The progress watch: a robot whose path length left to its goal has not fallen by 0.1 m in this long, whatever holds it (robots, moving things, walls known or not, its own turning), replans from where it stands round what it has seen, s (0: off, the paper's controller).
    pub progress_time: f64,
    /// With the progress watch on, a robot farther than this from its path replans from where it stands (at most once every half `progress_time`), m (0: off).
    pub off_path_replan: f64,
    /// Robots broadcast their pose, velocity, progress and index to each other, as a real team would over its network (0: off, the LiDAR only; 1: on). The right of way (`yield_time`) and the clearance guard's robot check need it; with it the crossing yield knows its teammates from people.
    pub share_state: f64,
    /// The right of way: a robot without progress this long, with a robot not at its goal in its security zone that has waited longer (the lower index on a tie), gives way for this long, s (0: off).
    pub yield_time: f64,
    /// How far back along its path a robot that gives way is pulled, m.
    pub yield_distance: f64,
    /// One way at a time: a stretch of a robot's path narrower than this (a door, a gap) is a passage; robots coming at it from opposite sides settle before they meet which goes first (in it already, then with `passage_follow` one admitted in the last step, then the longer wait, the nearer entry, the lower index), and the others wait `passage_hold` (or, when that is 0, `yield_distance`) before their entry; needs `share_state`, m (0: off).
    pub passage_width: f64,
    /// One way at a time lets robots follow through: the claims on passages are settled in their order, and a claim waits for one before it the other way only when that one goes, or has waited this long. So robots going the same way as one that goes follow it through, even though a robot waiting on the other side came near before them, until that robot has waited this long; an admitted claim keeps its place before the claims that wait. Every claim is dropped after 60 s near its passage as before (the deadlock breaker), so a patience of 60 s or more never stops a follower, s (0: off, as in version 3 of the defaults, where a claim waited for every claim before it the other way, waiting or not).
    pub passage_follow: f64,
    /// A robot that waits for a passage holds its reference point at least this far to the side of the passage's line (on the side it stands, or the other when that is walled), so that the one going first can come out of the passage past the waiting robots, m (0: off, held on its own path as in version 3).
    pub passage_aside: f64,
    /// How far before its entry a robot that waits for a passage holds its reference point, and (times 2.5) how far ahead of its entry it claims the passage; so that the one going first comes out into room, m (0: off, `yield_distance`, as in every version of the defaults: tried on the generalisation suite and not made a default, docs/arrival.md).
    pub passage_hold: f64,
    /// The clearance guard: no step forward brings the robot nearer than this to a wall of its map, a ray's hit ahead or (with `share_state`) another robot, nor nearer still once closer, m (0: off).
    pub clearance_guard: f64,
    /// A robot that has turned on the spot (under 1 cm/s, over 0.5 rad/s) for this long turns to face its reference point instead of chasing v_c, until it stops turning, s (0: off).
    pub spin_limit: f64,
    /// The spin limit counts the turning the clearance guard leaves, when it cuts the forward speed of a command that turns (1), not the controller's own command (0: as in version 2 of the defaults, where a robot held by the guard could turn on the spot past the limit).
    pub spin_counts_guard: f64,
    /// Horizon of the crossing yield: moving discs are tracked from the robot's own scans, and when the drive command would meet one within this time at constant velocities, the robot brakes, stops or backs out of its way (velocity obstacles, Fiorini and Shiller 1998), s (0: off, the paper's law).
    pub crossing_yield: f64,
    /// The crossing yield's own scan: this many rays evenly round the robot, read by its tracker and its look for room, while the controller's forces keep the scan of `scan`; the LiDAR sees all round (the TurtleBot3's LDS-01 does), the paper's controller reads seven of its rays (0: off, the tracker reads the controller's scan; 360 since version 7 of the defaults).
    pub tracking_rays: f64,
    /// With `share_state`, the other robots push from their broadcast discs all round the robot instead of through the rays that hit them, each as a ray along the line of centres weighed by the 30-degree rays its disc covers times this share (0: off, the rays only, as up to version 7 of the defaults; 0.3 since version 8, docs/arrival.md).
    pub mates_all_round: f64,
    /// The share of the keep-right term (`keep_right_gain`) taken off the rays that hit a known wall, which the planner already routed round: at 1 a known wall pushes only radially, so a robot is not slid along the frame of a door its path goes through (0: off, every hit as before, as up to version 7 of the defaults; 1 since version 8).
    pub keep_right_spares_walls: f64,
    /// A robot parked at its goal keeps its crossing yield: it tracks what moves round it, steps out of the way of a disc that would meet it standing, and drives back to its goal once clear (0: off, a parked robot neither senses nor moves, as up to version 7 of the defaults; 1 since version 8).
    pub parked_yield: f64,
}

impl Default for BeyondPaperParams {
    fn default() -> Self {
        BeyondPaperParams {
            // Two additions to the §5.3 law, for every controller alike; both
            // can be switched off. Without the first the turn flipped every
            // step when v_c pointed behind the robot (e crossing +-pi, or rays
            // sweeping an obstacle's edge); without the second a robot whose
            // forces balance spun after the noise-level direction of v_c (it
            // still creeps along v_c, so a slow approach to the goal goes on).
            turn_commit_angle: 0.6 * std::f64::consts::PI,
            min_tracked_speed: 0.005,
            // Beyond the paper (model.md 5.1): at 0 the conventional controller
            // stalls in front of simulation 1's box. With the paper's radial
            // wall repulsion, 1 and 2 broke the U-trap's adaptive run, so 0.5
            // was the default; with known_wall_zone on, 1 serves every preset
            // and is what gets the circle swaps through (docs/remedies.md). The paper presets keep 0.5.
            keep_right_gain: 1.0,
            // Ge and Cui (IEEE T-RA 16(5), 2000): repulsion that vanishes at
            // the goal. Head-on towards a wall 0.25-0.7 m beyond the goal, or a
            // pillar's face, 1.5 m was the smallest radius tried (0.5, 1, 1.5)
            // with which every controller arrived (docs/remedies.md).
            goal_repulsion_radius: 1.5,
            // The rest from the sweep in docs/remedies.md: the
            // smallest settings with which the corridor, both circle swaps and
            // the arena all arrive, for both path-following controllers.
            known_wall_zone: 0.5,
            stall_time: 6.0,
            gain_leakage: 0.2,
            repulsion_filter_time: 0.6,
            // Added in version 2 of the defaults (src/sim/defaults.rs), which turns them on;
            // version 1 has them off, as they did not exist.
            goal_fade_still_robots: 0.0,
            progress_time: 0.0,
            off_path_replan: 0.0,
            share_state: 0.0,
            yield_time: 0.0,
            yield_distance: 0.0,
            passage_width: 0.0,
            passage_follow: 0.0,
            passage_aside: 0.0,
            passage_hold: 0.0,
            clearance_guard: 0.0,
            spin_limit: 0.0,
            spin_counts_guard: 0.0,
            crossing_yield: 0.0,
            tracking_rays: 0.0,
            mates_all_round: 0.0,
            keep_right_spares_walls: 0.0,
            parked_yield: 0.0,
        }
    }
}

/// What the §7 metrics count: reaching the goal, sign reversals, recovery.
#[derive(Clone, Debug, PartialEq)]
pub struct EvaluationParams {
    /// Distance to the goal that counts as reached, m (§7).
    pub goal_tolerance: f64,
    /// Angular speeds below this do not count as a sign reversal, rad/s (§7).
    pub omega_dead_band: f64,
    /// Cross-track error under which the robot counts as back on its path, m (§7).
    pub recovery_tolerance: f64,
    /// Cross-track error past which a push from something the planner did not know starts an excursion, m (§7 recovery).
    pub excursion_threshold: f64,
}

impl Default for EvaluationParams {
    fn default() -> Self {
        EvaluationParams {
            goal_tolerance: 0.1,
            omega_dead_band: 0.05,
            recovery_tolerance: 0.05,
            excursion_threshold: 0.1,
        }
    }
}

impl Params {
    /// The radius by which the known map is inflated for planning: the
    /// footprint plus the margin (§4).
    pub fn inflation_radius(&self) -> f64 {
        self.robot.footprint_radius + self.robot.inflation_margin
    }

    /// Largest wheel speed, rad/s: enough for both the top linear speed and
    /// turning in place at the top angular speed (Eq. (7)-(9)).
    pub fn max_wheel_speed(&self) -> f64 {
        (self.robot.max_linear_speed / self.robot.wheel_radius)
            .max(self.robot.max_angular_speed * self.robot.wheel_separation / (2.0 * self.robot.wheel_radius))
    }

    /// Natural frequency of the reference model (Eq. (19)): w_n, or sqrt(K/M) when 0.
    pub fn reference_omega(&self) -> f64 {
        if self.adaptive.reference_natural_frequency > 0.0 {
            self.adaptive.reference_natural_frequency
        } else {
            libm::sqrt(self.conventional.stiffness / self.conventional.virtual_mass)
        }
    }
}
