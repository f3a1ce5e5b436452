//! The table of the numeric parameters: each one's name in scenario files,
//! its label and note for the page, its group, its accepted range, and how
//! to read and write it.

use super::Params;
use serde::Serialize;

/// Description of one numeric parameter, for validation and for the page.
#[derive(Clone, Debug, Serialize)]
pub struct ParamInfo {
    /// Field name in the scenario's `params`.
    pub name: &'static str,
    /// Human label with unit.
    pub label: &'static str,
    /// Smallest accepted value.
    pub min: f64,
    /// Largest accepted value.
    pub max: f64,
    /// True when the minimum itself is excluded.
    pub min_exclusive: bool,
    /// The group it belongs to (a field of [`Params`]), for the page's panel.
    pub group: &'static str,
    /// For the parameters beyond the paper: one line on what it fixes and whence it comes.
    pub note: &'static str,
    /// Reads it.
    #[serde(skip)]
    pub get: fn(&Params) -> f64,
    /// Writes it (unchecked: [`Params::with`] validates).
    #[serde(skip)]
    pub set: fn(&mut Params, f64),
}

/// One [`PARAM_TABLE`] row: `info!(group.field, label, min, max, min_exclusive[, note])`.
macro_rules! info {
    ($g:ident . $f:ident, $label:expr, $min:expr, $max:expr, $excl:expr) => {
        info!($g.$f, $label, $min, $max, $excl, "")
    };
    ($g:ident . $f:ident, $label:expr, $min:expr, $max:expr, $excl:expr, $note:expr) => {
        ParamInfo {
            name: stringify!($f),
            label: $label,
            min: $min,
            max: $max,
            min_exclusive: $excl,
            group: stringify!($g),
            note: $note,
            get: |p| p.$g.$f,
            set: |p, v| p.$g.$f = v,
        }
    };
}

/// The group of the parameters beyond the paper (the field [`Params::beyond_paper`]).
pub const BEYOND_GROUP: &str = "beyond_paper";

/// The numeric parameters with their accepted ranges (all but `scan` and `planner`).
pub const PARAM_TABLE: &[ParamInfo] = &[
    info!(robot.wheel_radius, "wheel radius r (m)", 0.001, 1.0, false),
    info!(robot.wheel_separation, "wheel separation L (m)", 0.01, 2.0, false),
    info!(robot.footprint_radius, "footprint radius (m)", 0.01, 2.0, false),
    info!(robot.max_linear_speed, "max linear speed (m/s)", 0.0, 10.0, true),
    info!(robot.max_angular_speed, "max angular speed (rad/s)", 0.0, 20.0, true),
    info!(conventional.virtual_mass, "virtual mass M (kg)", 0.01, 100.0, false),
    info!(conventional.stiffness, "stiffness K (N/m)", 0.0, 100.0, true),
    info!(conventional.damping, "damping D (N s/m)", 0.0, 100.0, true),
    info!(conventional.obstacle_stiffness, "repulsion stiffness K_e (N/m)", 0.0, 1000.0, false),
    info!(conventional.obstacle_damping, "repulsion damping D_e (N s/m)", 0.0, 1000.0, false),
    info!(sensing.sensing_envelope, "sensing envelope R (m)", 0.0, 10.0, true),
    info!(sensing.security_zone, "security zone S (m)", 0.0, 10.0, true),
    info!(sensing.range_noise_std, "LiDAR range noise std (m)", 0.0, 1.0, false),
    info!(robot.inflation_margin, "inflation margin (m)", 0.0, 2.0, false),
    info!(tracking.nominal_speed, "reference point speed (m/s)", 0.0, 10.0, true),
    info!(tracking.goal_deceleration, "reference deceleration at the goal (m/s^2, 0: stop at once)", 0.0, 10.0, false),
    info!(tracking.lookahead, "reference look-ahead (m)", 0.0, 20.0, true),
    info!(tracking.heading_gain, "heading gain k_theta (1/s)", 0.0, 100.0, true),
    info!(
        beyond_paper.turn_commit_angle,
        "turn commit angle (rad, >= pi: off)",
        0.0,
        4.0,
        false,
        "Stops the turn flipping every step when the command points behind the robot."
    ),
    info!(
        beyond_paper.min_tracked_speed,
        "slowest command that turns (m/s, 0: off)",
        0.0,
        0.1,
        false,
        "Stops a robot whose forces balance from spinning after noise."
    ),
    info!(
        beyond_paper.keep_right_gain,
        "keep-right gain (0: off)",
        0.0,
        5.0,
        false,
        "Turns part of a frontal push to the right: breaks the stand-off of an obstacle dead ahead."
    ),
    info!(
        beyond_paper.goal_repulsion_radius,
        "goal fade radius (m, 0: off)",
        0.0,
        5.0,
        false,
        "Fades walls' push near the goal, so goals by a wall are reached (Ge and Cui 2000)."
    ),
    info!(
        beyond_paper.known_wall_zone,
        "known-wall zone (m, 0: off)",
        0.0,
        10.0,
        false,
        "Known walls push only when this close: robots pass in corridors and between pillars."
    ),
    info!(
        beyond_paper.stall_time,
        "stall time before a replan (s, 0: off)",
        0.0,
        600.0,
        false,
        "A robot stuck this long by something unforeseen replans round it (as Nav2 recovers)."
    ),
    info!(
        beyond_paper.gain_leakage,
        "adapted gains' leakage (1/s, 0: off)",
        0.0,
        100.0,
        false,
        "Pulls adapted K and D back to nominal (sigma-modification): no slow creep at the goal."
    ),
    info!(
        beyond_paper.repulsion_filter_time,
        "repulsion low-pass (s, 0: off)",
        0.0,
        10.0,
        false,
        "Smooths the jumps of sparse rays on obstacle edges: no chatter between pillars."
    ),
    info!(
        beyond_paper.goal_fade_still_robots,
        "goal fade of still robots (m/s, 0: off)",
        0.0,
        1.0,
        false,
        "Parked and slowed neighbours fade near one's own goal like walls: goals 0.5 m apart are reached."
    ),
    info!(
        beyond_paper.progress_time,
        "progress watch (s, 0: off)",
        0.0,
        600.0,
        false,
        "No progress along the path for this long, whatever holds it: replan from where it stands."
    ),
    info!(
        beyond_paper.off_path_replan,
        "off-path replan distance (m, 0: off)",
        0.0,
        10.0,
        false,
        "Farther than this from its path (pushed, or pulled along a wall): replan from where it stands."
    ),
    info!(
        beyond_paper.share_state,
        "share poses and priorities (0: LiDAR only, 1: on)",
        0.0,
        1.0,
        false,
        "Robots broadcast pose, progress and index over their network (the right of way uses them)."
    ),
    info!(
        beyond_paper.yield_time,
        "right of way: wait before giving way (s, 0: off)",
        0.0,
        600.0,
        false,
        "Two robots stuck nose to nose: the one that waited less backs out along its path."
    ),
    info!(
        beyond_paper.yield_distance,
        "right of way: back-out distance (m)",
        0.0,
        10.0,
        false,
        "How far back along its path a robot that gives way is pulled."
    ),
    info!(
        beyond_paper.passage_width,
        "one way at a time: passage width (m, 0: off)",
        0.0,
        5.0,
        false,
        "A door or gap narrower than this is crossed one way at a time: robots settle who goes first before they meet."
    ),
    info!(
        beyond_paper.passage_follow,
        "one way at a time: follow through for (s, 0: off)",
        0.0,
        600.0,
        false,
        "Robots going the way of one that goes through a passage follow it, until one on the other side has waited this long."
    ),
    info!(
        beyond_paper.passage_aside,
        "one way at a time: wait aside (m, 0: off)",
        0.0,
        3.0,
        false,
        "A robot waiting for a passage waits this far to the side of its line, so the one coming out gets past."
    ),
    info!(
        beyond_paper.passage_hold,
        "one way at a time: wait before (m, 0: yield distance)",
        0.0,
        5.0,
        false,
        "A robot waiting for a passage waits this far before its entry (and claims it from 2.5 times as far), so the one coming out has room. Tried, not a default."
    ),
    info!(
        beyond_paper.clearance_guard,
        "clearance guard (m, 0: off)",
        0.0,
        0.5,
        false,
        "No step forward brings the robot nearer than this to what it knows of: at least 2 cm everywhere."
    ),
    info!(
        beyond_paper.spin_limit,
        "spin limit (s, 0: off)",
        0.0,
        600.0,
        false,
        "Turning on the spot this long: face the reference point instead of chasing v_c round."
    ),
    info!(
        beyond_paper.spin_counts_guard,
        "spin limit counts the guard's cut (0/1)",
        0.0,
        1.0,
        false,
        "The spin limit also counts a robot the clearance guard stops while it turns."
    ),
    info!(
        beyond_paper.crossing_yield,
        "crossing yield horizon (s, 0: off)",
        0.0,
        30.0,
        false,
        "Tracks moving discs in the scans; brakes or backs out of the way of one that would hit within this time (velocity obstacles)."
    ),
    info!(
        beyond_paper.tracking_rays,
        "crossing yield's rays all round (0: the controller's)",
        0.0,
        360.0,
        false,
        "The tracker of moving discs reads this many rays round the robot, behind it too; the forces keep the controller's scan."
    ),
    info!(
        beyond_paper.mates_all_round,
        "robots push from all round (share, 0: off)",
        0.0,
        1.0,
        false,
        "With shared state, other robots push from their broadcast discs all round, at this share of the rays they cover, not through the rays that hit them."
    ),
    info!(
        beyond_paper.keep_right_spares_walls,
        "keep-right spares known walls (share, 0: off)",
        0.0,
        1.0,
        false,
        "Known walls, which the path is already planned round, lose this share of their keep-right push, so robots are not slid along a door's frame."
    ),
    info!(
        beyond_paper.parked_yield,
        "parked robots yield (0: off)",
        0.0,
        1.0,
        false,
        "A robot parked at its goal keeps tracking what moves, steps out of the way of a disc that would hit it, and comes back."
    ),
    info!(conventional.block_distance, "security constraint L_block (m)", 0.0, 5.0, false),
    info!(conventional.block_half_angle, "security constraint half-angle (rad)", 0.0, std::f64::consts::PI, false),
    info!(adaptive.adaptation_rate, "adaptation rate eta", 0.0, 1000.0, false),
    info!(adaptive.obstacle_weight, "cost obstacle weight lambda", 0.0, 10.0, false),
    info!(adaptive.security_distance, "cost security distance d_sec (m)", 0.0, 10.0, false),
    info!(adaptive.reference_damping_ratio, "reference model zeta", 0.0, 10.0, true),
    info!(adaptive.reference_natural_frequency, "reference model w_n (rad/s, 0 = sqrt(K/M))", 0.0, 100.0, false),
    info!(adaptive.stiffness_min, "adapted K lower bound", 0.0, 100.0, true),
    info!(adaptive.stiffness_max, "adapted K upper bound", 0.0, 100.0, true),
    info!(adaptive.damping_min, "adapted D lower bound", 0.0, 100.0, true),
    info!(adaptive.damping_max, "adapted D upper bound", 0.0, 100.0, true),
    info!(evaluation.goal_tolerance, "goal tolerance (m)", 0.0, 10.0, true),
    info!(evaluation.omega_dead_band, "omega dead band (rad/s)", 0.0, 10.0, false),
    info!(evaluation.recovery_tolerance, "recovery tolerance (m)", 0.0, 10.0, true),
    info!(evaluation.excursion_threshold, "excursion threshold (m)", 0.0, 10.0, true),
];

/// Every name a scenario's `params` may hold: the table's, in its order, then `scan` and `planner`.
pub const PARAM_NAMES: &[&str] = &{
    let mut names = [""; PARAM_TABLE.len() + 2];
    let mut i = 0;
    while i < PARAM_TABLE.len() {
        names[i] = PARAM_TABLE[i].name;
        i += 1;
    }
    names[i] = "scan";
    names[i + 1] = "planner";
    names
};
