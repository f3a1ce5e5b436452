//! Every tunable of model.md in one struct with its default, plus a table
//! describing each one (for the scenario format, the runner and the page).

use serde::{Deserialize, Serialize};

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
            // closer to the box and arrived later (README, "Model"). lambda = 0.05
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
    /// Robots sensed moving slower than this (parked at their goals, or waiting) fade near one's own goal like static obstacles (the goal fade of `goal_repulsion_radius`), so that a goal 0.5 m from a parked neighbour stays the equilibrium; Eq. (6) still holds, m/s (0: off, the paper's law).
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
    /// The clearance guard: no step forward brings the robot nearer than this to a wall of its map, a ray's hit ahead or (with `share_state`) another robot, nor nearer still once closer, m (0: off).
    pub clearance_guard: f64,
    /// A robot that has turned on the spot (under 1 cm/s, over 0.5 rad/s) for this long turns to face its reference point instead of chasing v_c, until it stops turning, s (0: off).
    pub spin_limit: f64,
    /// Horizon of the crossing yield: moving discs are tracked from the robot's own scans, and when the drive command would meet one within this time at constant velocities, the robot brakes, stops or backs out of its way (velocity obstacles, Fiorini and Shiller 1998), s (0: off, the paper's law).
    pub crossing_yield: f64,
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
            // and is what gets the circle swaps through (README, "Beyond the
            // paper"). The paper presets keep 0.5.
            keep_right_gain: 1.0,
            // Ge and Cui (IEEE T-RA 16(5), 2000): repulsion that vanishes at
            // the goal. Head-on towards a wall 0.25-0.7 m beyond the goal, or a
            // pillar's face, 1.5 m was the smallest radius tried (0.5, 1, 1.5)
            // with which every controller arrived (README, "Beyond the paper").
            goal_repulsion_radius: 1.5,
            // The rest from the sweep in README, "Beyond the paper": the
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
            clearance_guard: 0.0,
            spin_limit: 0.0,
            crossing_yield: 0.0,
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

impl Serialize for Params {
    /// One flat object: every [`PARAM_TABLE`] entry by name, `scan` and `planner`.
    fn serialize<S: serde::Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = ser.serialize_map(Some(PARAM_NAMES.len()))?;
        for p in PARAM_TABLE {
            m.serialize_entry(p.name, &(p.get)(self))?;
        }
        m.serialize_entry("scan", &self.sensing.scan)?;
        m.serialize_entry("planner", &self.planner)?;
        m.end()
    }
}

/// The parameters a `params` object sets, by name, before they are laid over
/// a version of the defaults ([`ParamOverrides::over`]): a scenario file
/// leaves out what it does not change, and what it leaves out takes the
/// defaults of the version it records.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ParamOverrides {
    /// Numeric parameters set: index in [`PARAM_TABLE`] and value, in the order written.
    numbers: Vec<(usize, f64)>,
    /// The LiDAR layout, if set.
    scan: Option<ScanKind>,
    /// The planner, if set.
    planner: Option<PlannerKind>,
}

impl ParamOverrides {
    /// `base` with these parameters set (unchecked: [`Params::validate`] checks).
    pub fn over(&self, base: &Params) -> Params {
        let mut p = base.clone();
        for &(i, v) in &self.numbers {
            (PARAM_TABLE[i].set)(&mut p, v);
        }
        if let Some(scan) = self.scan {
            p.sensing.scan = scan;
        }
        if let Some(planner) = self.planner {
            p.planner = planner;
        }
        p
    }
}

impl<'de> Deserialize<'de> for Params {
    /// One flat object (see [`ParamOverrides`]) over this build's defaults.
    fn deserialize<D: serde::Deserializer<'de>>(de: D) -> Result<Params, D::Error> {
        ParamOverrides::deserialize(de).map(|o| o.over(&Params::default()))
    }
}

impl<'de> Deserialize<'de> for ParamOverrides {
    /// One flat object; any field may be left out, an unknown or repeated one
    /// is an error naming it.
    fn deserialize<D: serde::Deserializer<'de>>(de: D) -> Result<ParamOverrides, D::Error> {
        /// A key of the object: its index in [`PARAM_NAMES`]. An unknown
        /// name fails while the key is read, so the error's path names it.
        struct Name;
        impl<'de> serde::de::DeserializeSeed<'de> for Name {
            type Value = usize;
            fn deserialize<D: serde::Deserializer<'de>>(self, de: D) -> Result<usize, D::Error> {
                de.deserialize_str(self)
            }
        }
        impl serde::de::Visitor<'_> for Name {
            type Value = usize;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a parameter name")
            }
            fn visit_str<E: serde::de::Error>(self, key: &str) -> Result<usize, E> {
                PARAM_NAMES.iter().position(|n| *n == key).ok_or_else(|| E::unknown_field(key, PARAM_NAMES))
            }
        }
        struct Flat;
        impl<'de> serde::de::Visitor<'de> for Flat {
            type Value = ParamOverrides;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an object of parameters")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<ParamOverrides, A::Error> {
                use serde::de::Error;
                let mut o = ParamOverrides::default();
                let mut seen = [false; PARAM_NAMES.len()];
                while let Some(i) = map.next_key_seed(Name)? {
                    if std::mem::replace(&mut seen[i], true) {
                        return Err(A::Error::duplicate_field(PARAM_NAMES[i]));
                    }
                    match PARAM_TABLE.get(i) {
                        Some(_) => o.numbers.push((i, map.next_value()?)),
                        None if PARAM_NAMES[i] == "scan" => o.scan = Some(map.next_value()?),
                        None => o.planner = Some(map.next_value()?),
                    }
                }
                Ok(o)
            }
        }
        de.deserialize_map(Flat)
    }
}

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
        "Parked neighbours fade near one's own goal like walls: goals 0.5 m apart are reached."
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
        beyond_paper.crossing_yield,
        "crossing yield horizon (s, 0: off)",
        0.0,
        30.0,
        false,
        "Tracks moving discs in the scans; brakes or backs out of the way of one that would hit within this time (velocity obstacles)."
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

impl Params {
    /// Checks every value against its range and the cross-field rules; the
    /// message names the field as `params.NAME`.
    pub fn validate(&self) -> Result<(), String> {
        for p in PARAM_TABLE {
            let x = (p.get)(self);
            let low_ok = if p.min_exclusive { x > p.min } else { x >= p.min };
            if !(x.is_finite() && low_ok && x <= p.max) {
                let op = if p.min_exclusive { "above" } else { "at least" };
                return Err(format!("params.{}: {x} is out of range ({op} {} and at most {})", p.name, p.min, p.max));
            }
        }
        if self.adaptive.stiffness_min > self.adaptive.stiffness_max {
            return Err("params.stiffness_min: must not exceed stiffness_max".into());
        }
        if self.adaptive.damping_min > self.adaptive.damping_max {
            return Err("params.damping_min: must not exceed damping_max".into());
        }
        if self.sensing.security_zone > self.sensing.sensing_envelope {
            return Err("params.security_zone: must not exceed sensing_envelope".into());
        }
        if self.beyond_paper.share_state != 0.0 && self.beyond_paper.share_state != 1.0 {
            return Err(format!(
                "params.share_state: {} must be 0 (LiDAR only) or 1 (shared)",
                self.beyond_paper.share_state
            ));
        }
        if self.evaluation.excursion_threshold < self.evaluation.recovery_tolerance {
            return Err("params.excursion_threshold: must not be below recovery_tolerance".into());
        }
        Ok(())
    }

    /// Returns a copy with one parameter set from a typed value (validated).
    pub fn with(&self, name: &str, value: f64) -> Result<Params, String> {
        let info = PARAM_TABLE.iter().find(|p| p.name == name).ok_or(format!("params.{name}: no such parameter"))?;
        if !value.is_finite() {
            return Err(format!("params.{name}: {value} is not a finite number"));
        }
        let mut p = self.clone();
        (info.set)(&mut p, value);
        p.validate()?;
        Ok(p)
    }

    /// Reads one numeric parameter by name.
    pub fn get(&self, name: &str) -> Option<f64> {
        PARAM_TABLE.iter().find(|p| p.name == name).map(|p| (p.get)(self))
    }

    /// The off setting of a parameter beyond the paper (the value that gives
    /// the paper's law), None for the paper's own parameters.
    pub fn off_value(info: &ParamInfo) -> Option<f64> {
        match (info.group, info.name) {
            ("beyond_paper", "turn_commit_angle") => Some(info.max), // >= pi: the plain §5.3 law
            ("beyond_paper", _) => Some(0.0),
            _ => None,
        }
    }

    /// A copy with every parameter beyond the paper at this build's default
    /// (`on`) or at its off setting: with `on` false, the paper's controller
    /// exactly. See [`Params::with_beyond_paper_for`] for a scene's own version.
    pub fn with_beyond_paper(&self, on: bool) -> Params {
        self.with_beyond_paper_for(on, crate::sim::defaults::CURRENT_DEFAULTS)
    }

    /// As [`Params::with_beyond_paper`], with the defaults of version
    /// `defaults` (this build's for a version it does not know).
    pub fn with_beyond_paper_for(&self, on: bool, defaults: u32) -> Params {
        let mut p = self.clone();
        let defaults = Params::defaults(defaults).unwrap_or_default();
        for info in PARAM_TABLE {
            if let Some(off) = Params::off_value(info) {
                (info.set)(&mut p, if on { (info.get)(&defaults) } else { off });
            }
        }
        p
    }

    /// Whether the parameters beyond the paper are all at this build's
    /// defaults (Some(true)), all off (Some(false)), or mixed (None).
    pub fn beyond_paper(&self) -> Option<bool> {
        self.beyond_paper_for(crate::sim::defaults::CURRENT_DEFAULTS)
    }

    /// As [`Params::beyond_paper`], against the defaults of version `defaults`.
    pub fn beyond_paper_for(&self, defaults: u32) -> Option<bool> {
        [true, false].into_iter().find(|&on| self.with_beyond_paper_for(on, defaults) == *self)
    }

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_every_table_entry_is_a_field() {
        let p = Params::default();
        p.validate().unwrap();
        for i in PARAM_TABLE {
            assert!(p.get(i.name).is_some(), "{}", i.name);
        }
    }

    #[test]
    fn the_flat_object_round_trips_and_names_are_unique() {
        let mut p = Params::default();
        (p.conventional.stiffness, p.sensing.scan, p.beyond_paper.stall_time) = (4.5, ScanKind::Full360, 3.0);
        p.planner = PlannerKind::Astar;
        let text = serde_json::to_string(&p).unwrap();
        assert_eq!(serde_json::from_str::<Params>(&text).unwrap(), p);
        assert_eq!(serde_json::from_str::<Params>("{}").unwrap(), Params::default());
        for (i, n) in PARAM_NAMES.iter().enumerate() {
            assert!(!PARAM_NAMES[..i].contains(n), "{n} twice");
        }
        assert!(serde_json::from_str::<Params>(r#"{"stiffness": 1, "stiffness": 2}"#).is_err());
        assert!(serde_json::from_str::<Params>(r#"{"stiffnes": 1}"#).unwrap_err().to_string().contains("stiffnes"));
    }

    #[test]
    fn beyond_the_paper_switches_together() {
        let p = Params::default();
        assert_eq!(p.beyond_paper(), Some(true));
        let off = p.with_beyond_paper(false);
        assert_eq!(off.beyond_paper(), Some(false));
        off.validate().unwrap();
        assert_eq!((off.beyond_paper.keep_right_gain, off.beyond_paper.stall_time), (0.0, 0.0));
        assert!(off.beyond_paper.turn_commit_angle >= std::f64::consts::PI);
        assert_eq!(off.conventional, p.conventional, "the paper's own parameters stay");
        assert_eq!(off.with_beyond_paper(true), p);
        assert_eq!(p.with("stall_time", 2.0).unwrap().beyond_paper(), None);
    }

    #[test]
    fn with_rejects_out_of_range_and_unknown() {
        let p = Params::default();
        assert!(p.with("stiffness", -1.0).unwrap_err().contains("params.stiffness"));
        assert!(p.with("nope", 1.0).unwrap_err().contains("no such parameter"));
        assert_eq!(p.with("stiffness", 5.0).unwrap().conventional.stiffness, 5.0);
    }
}
