//! The scenario file (JSON, version 1): map, unknown and dynamic obstacles,
//! robots, parameters (over the version of the defaults the scene records)
//! and sim settings; parsed with messages that name the field, validated, and
//! written back.

use crate::sim::controller::ControllerKind;
use crate::sim::grid::Grid;
use crate::sim::kinematics::Pose;
use crate::sim::obstacles::{DynamicObstacle, MotionMode};
use crate::sim::params::{ParamOverrides, Params};
use crate::sim::world::{RobotSpec as WorldRobot, WorldSpec};
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// The only scenario format version so far.
pub const VERSION: u32 = 1;
/// Most robots a scenario may hold.
pub const MAX_ROBOTS: usize = 5000;
/// Most unknown-obstacle boxes a scenario may hold.
pub const MAX_UNKNOWN: usize = 200_000;
/// Most dynamic obstacles a scenario may hold.
pub const MAX_DYNAMIC: usize = 1000;
/// Most waypoints one dynamic obstacle may have.
pub const MAX_WAYPOINTS: usize = 1000;
/// Largest seed: a whole number a JavaScript number holds exactly, so links and the page keep it.
pub const MAX_SEED: u64 = (1 << 53) - 1;

/// The map as written in a scenario: inline rows or a file.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapSpec {
    /// Metres per cell (default 0.05, or the file's own).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub resolution: Option<f64>,
    /// World position of the bottom-left corner (default [0, 0], or the file's own).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub origin: Option<[f64; 2]>,
    /// Rows, top row first: '.' free, '#' wall (Moving AI characters accepted).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rows: Option<Vec<String>>,
    /// A map file relative to the scenario: Moving AI `.map` or ROS `.yaml`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// For ROS maps: treat unknown cells as free instead of blocked.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub unknown_as_free: bool,
}

/// An unknown static obstacle: a box the planner does not see.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnknownObstacle {
    /// [x0, y0, x1, y1] in metres, x0 < x1 and y0 < y1.
    #[serde(rename = "box")]
    pub bbox: [f64; 4],
}

fn zero() -> f64 {
    0.0
}

/// A dynamic obstacle as written in a scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DynamicSpec {
    /// Disc radius, m.
    pub radius: f64,
    /// Speed, m/s.
    pub speed: f64,
    /// loop, ping_pong or once.
    pub mode: MotionMode,
    /// Time before it moves, s.
    #[serde(default = "zero")]
    pub start_delay_s: f64,
    /// Route vertices in metres.
    pub waypoints: Vec<[f64; 2]>,
}

fn adaptive() -> ControllerKind {
    ControllerKind::Adaptive
}

/// A robot as written in a scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// [x, y, theta]: position in metres, heading in radians.
    pub start: [f64; 3],
    /// [x, y] in metres.
    pub goal: [f64; 2],
    /// adaptive (default), conventional or goal_attracted.
    #[serde(default = "adaptive")]
    pub controller: ControllerKind,
}

/// Step, duration and seed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimSpec {
    /// Time step, s.
    pub dt: f64,
    /// Time limit, s.
    pub duration_s: f64,
    /// Seed of the world's random generator.
    pub seed: u64,
}

impl Default for SimSpec {
    fn default() -> Self {
        SimSpec { dt: 0.02, duration_s: 120.0, seed: 1 }
    }
}

/// How compare mode draws its two runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CompareLayout {
    /// One view: the second run drawn as a translucent ghost over the first.
    #[default]
    Overlay,
    /// Two views of the same camera side by side, the first run on the left.
    Split,
}

impl CompareLayout {
    /// The scenario-file name of the layout.
    pub fn name(self) -> &'static str {
        match self {
            CompareLayout::Overlay => "overlay",
            CompareLayout::Split => "split",
        }
    }
    /// Parses a scenario-file name.
    pub fn parse(s: &str) -> Result<CompareLayout, String> {
        match s {
            "overlay" => Ok(CompareLayout::Overlay),
            "split" => Ok(CompareLayout::Split),
            _ => Err(format!("unknown compare layout {s:?} (overlay or split)")),
        }
    }
}

/// Compare mode: the scene run twice in lockstep, every robot under the first
/// controller in one run and under the second in the other.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompareSpec {
    /// The two controllers, first run first; they must differ.
    pub controllers: [ControllerKind; 2],
    /// overlay (default) or split.
    #[serde(default)]
    pub layout: CompareLayout,
}

impl Default for CompareSpec {
    fn default() -> Self {
        CompareSpec {
            controllers: [ControllerKind::Conventional, ControllerKind::Adaptive],
            layout: CompareLayout::Overlay,
        }
    }
}

/// The file as written (before the map is loaded). Its `params` are read over
/// the defaults of the version in `defaults` (see [`crate::sim::defaults`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawFile")]
pub struct ScenarioFile {
    /// Format version (1).
    pub version: u32,
    /// The version of the defaults the scene was made with (absent: 1): what
    /// `params` leaves out takes that version's values.
    pub defaults: u32,
    /// Short name.
    pub name: String,
    /// What the scene shows.
    #[serde(default)]
    pub description: String,
    /// The known map.
    pub map: MapSpec,
    /// Static obstacles the planner does not see.
    #[serde(default)]
    pub unknown_obstacles: Vec<UnknownObstacle>,
    /// Moving discs.
    #[serde(default)]
    pub dynamic_obstacles: Vec<DynamicSpec>,
    /// The robots.
    pub robots: Vec<RobotSpec>,
    /// Every parameter: the file's overrides over the defaults of version `defaults`.
    pub params: Params,
    /// Step, duration, seed.
    pub sim: SimSpec,
    /// Compare mode (absent: off): the pair of controllers and the layout.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub compare: Option<CompareSpec>,
}

fn first_defaults() -> u32 {
    1
}

/// [`ScenarioFile`] as read, its `params` not yet laid over the defaults of
/// its `defaults` version.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    version: u32,
    #[serde(default = "first_defaults")]
    defaults: u32,
    name: String,
    #[serde(default)]
    description: String,
    map: MapSpec,
    #[serde(default)]
    unknown_obstacles: Vec<UnknownObstacle>,
    #[serde(default)]
    dynamic_obstacles: Vec<DynamicSpec>,
    robots: Vec<RobotSpec>,
    #[serde(default)]
    params: ParamOverrides,
    #[serde(default)]
    sim: SimSpec,
    #[serde(default)]
    compare: Option<CompareSpec>,
}

impl TryFrom<RawFile> for ScenarioFile {
    type Error = String;
    fn try_from(r: RawFile) -> Result<ScenarioFile, String> {
        let params = r.params.over(&Params::defaults(r.defaults)?);
        Ok(ScenarioFile {
            version: r.version,
            defaults: r.defaults,
            name: r.name,
            description: r.description,
            map: r.map,
            unknown_obstacles: r.unknown_obstacles,
            dynamic_obstacles: r.dynamic_obstacles,
            robots: r.robots,
            params,
            sim: r.sim,
            compare: r.compare,
        })
    }
}

/// A loaded, validated scenario: the file with its map turned into a grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// The file's contents (its map spec as written).
    pub file: ScenarioFile,
    /// The known map.
    pub known: Grid,
}

/// Reads files a scenario refers to (relative names), for `map.file`.
pub trait FileSource {
    /// The bytes of `name`, or a readable error.
    fn read(&self, name: &str) -> Result<Vec<u8>, String>;
}

/// A source that has no files (for scenarios with inline maps).
pub struct NoFiles;
impl FileSource for NoFiles {
    fn read(&self, name: &str) -> Result<Vec<u8>, String> {
        Err(format!("map.file: cannot open {name:?} here (no file access); inline the map as rows"))
    }
}

/// Files relative to a folder on disk.
pub struct DirSource(pub std::path::PathBuf);
impl FileSource for DirSource {
    fn read(&self, name: &str) -> Result<Vec<u8>, String> {
        let p = self.0.join(name);
        std::fs::read(&p).map_err(|e| format!("{}: {e}", p.display()))
    }
}

fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Loads the map of a scenario's `map` spec.
pub fn load_map(spec: &MapSpec, files: &dyn FileSource) -> Result<Grid, String> {
    let res = spec.resolution.unwrap_or(0.05);
    let org = spec.origin.unwrap_or([0.0, 0.0]);
    if !finite(&org) {
        return Err("map.origin: must be two finite numbers".into());
    }
    let origin = DVec2::new(org[0], org[1]);
    if !(res.is_finite() && res > 0.0) {
        return Err(format!("map.resolution: {res} must be a positive number of metres per cell"));
    }
    match (&spec.rows, &spec.file) {
        (Some(_), Some(_)) => Err("map: give either `rows` or `file`, not both".into()),
        (None, None) => Err("map: needs `rows` (inline) or `file`".into()),
        (Some(rows), None) => Grid::from_rows(rows, res, origin).map_err(|e| format!("map.rows: {e}")),
        (None, Some(name)) => {
            let lower = name.to_ascii_lowercase();
            if lower.ends_with(".yaml") || lower.ends_with(".yml") {
                if spec.resolution.is_some() || spec.origin.is_some() {
                    return Err(
                        "map: a ROS map gives its own resolution and origin; remove map.resolution and map.origin"
                            .into(),
                    );
                }
                let yaml = files.read(name)?;
                let yaml = String::from_utf8(yaml).map_err(|_| format!("map.file: {name} is not UTF-8 text"))?;
                let meta = crate::formats::ros::parse_ros_yaml(&yaml, name)?;
                let dir = std::path::Path::new(name).parent().map(|p| p.to_path_buf()).unwrap_or_default();
                let img_name = dir.join(&meta.image);
                let img = files.read(&img_name.to_string_lossy())?;
                let pgm = crate::formats::ros::decode_pgm(&img, &meta.image)?;
                let opts = crate::formats::ros::RosMapOptions { unknown_as_free: spec.unknown_as_free };
                Ok(crate::formats::ros::ros_map_from_parts(&meta, &pgm, opts, name)?.grid)
            } else {
                let bytes = files.read(name)?;
                let text = String::from_utf8(bytes).map_err(|_| format!("map.file: {name} is not UTF-8 text"))?;
                crate::formats::movingai::parse_map(&text, res, origin).map_err(|e| format!("map.file {name}: {e}"))
            }
        }
    }
}

/// Parses JSON text into a value of `T`, naming the field on error and the
/// line/column on syntax errors.
pub fn parse_json<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, String> {
    let de = &mut serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        if path.is_empty() || path == "." {
            inner.to_string()
        } else {
            format!("{path}: {inner}")
        }
    })
}

impl Scenario {
    /// What the core builds a world from: this scene's maps, obstacles,
    /// robots, parameters and seed, in the core's own types.
    pub fn world_spec(&self) -> WorldSpec {
        let f = &self.file;
        WorldSpec {
            params: f.params.clone(),
            known: self.known.clone(),
            unknown: f.unknown_obstacles.iter().map(|o| o.bbox).collect(),
            dynamic: f
                .dynamic_obstacles
                .iter()
                .map(|d| {
                    let wp = d.waypoints.iter().map(|w| DVec2::new(w[0], w[1])).collect();
                    DynamicObstacle::new(d.radius, d.speed, d.mode, d.start_delay_s, wp)
                })
                .collect(),
            robots: f
                .robots
                .iter()
                .map(|r| WorldRobot {
                    start: Pose { position: DVec2::new(r.start[0], r.start[1]), theta: r.start[2] },
                    goal: DVec2::new(r.goal[0], r.goal[1]),
                    controller: r.controller,
                })
                .collect(),
            seed: f.sim.seed,
        }
    }

    /// Parses and validates scenario JSON; `files` resolves `map.file`.
    pub fn from_json(text: &str, files: &dyn FileSource) -> Result<Scenario, String> {
        let file: ScenarioFile = parse_json(text)?;
        Scenario::from_file(file, files)
    }

    /// Validates a parsed file and loads its map.
    pub fn from_file(file: ScenarioFile, files: &dyn FileSource) -> Result<Scenario, String> {
        if file.version != VERSION {
            return Err(format!("version: {} is not supported (this build reads version {VERSION})", file.version));
        }
        let known = load_map(&file.map, files)?;
        let s = Scenario { file, known };
        s.validate()?;
        Ok(s)
    }

    /// Checks values and setup (everything but path feasibility, which the
    /// world reports): each value on its own, then robots overlapping one
    /// another, walls, unknown boxes or moving discs ([`crate::formats::setup`]).
    pub fn validate(&self) -> Result<(), String> {
        let f = &self.file;
        crate::sim::defaults::check_version(f.defaults)?;
        f.params.validate()?;
        let sim = &f.sim;
        if !(sim.dt.is_finite() && (1e-4..=0.2).contains(&sim.dt)) {
            return Err(format!("sim.dt: {} must be between 0.0001 and 0.2 s", sim.dt));
        }
        // The explicit updates must stay stable at this step.
        let p = &f.params;
        let checks = [
            ("reference_natural_frequency", p.reference_omega() * sim.dt, 0.5, "w_n dt (w_n = sqrt(K/M) when 0)"),
            (
                "damping_max",
                p.adaptive.damping_max.max(p.conventional.damping) * sim.dt / p.conventional.virtual_mass,
                1.0,
                "D_max dt / M",
            ),
            ("heading_gain", p.tracking.heading_gain * sim.dt, 1.0, "k_theta dt"),
        ];
        for (name, value, max, what) in checks {
            if value > max {
                return Err(format!(
                    "params.{name}: {what} = {value:.3} with sim.dt = {} must be at most {max}; lower it or the step",
                    sim.dt
                ));
            }
        }
        if !(sim.duration_s.is_finite() && sim.duration_s > 0.0 && sim.duration_s <= 86_400.0) {
            return Err(format!("sim.duration_s: {} must be above 0 and at most 86400 s", sim.duration_s));
        }
        if sim.seed > MAX_SEED {
            return Err(format!("sim.seed: {} is above the largest seed, 2^53 - 1", sim.seed));
        }
        if f.unknown_obstacles.len() > MAX_UNKNOWN {
            return Err(format!("unknown_obstacles: {} boxes, at most {MAX_UNKNOWN}", f.unknown_obstacles.len()));
        }
        if f.dynamic_obstacles.len() > MAX_DYNAMIC {
            return Err(format!("dynamic_obstacles: {} obstacles, at most {MAX_DYNAMIC}", f.dynamic_obstacles.len()));
        }
        if let Some(i) = f.dynamic_obstacles.iter().position(|d| d.waypoints.len() > MAX_WAYPOINTS) {
            return Err(format!("dynamic_obstacles[{i}].waypoints: at most {MAX_WAYPOINTS} points"));
        }
        if let Some(c) = &f.compare {
            if c.controllers[0] == c.controllers[1] {
                return Err(format!(
                    "compare.controllers: both are {}; compare needs two different controllers",
                    c.controllers[0].name()
                ));
            }
        }
        if f.robots.is_empty() {
            return Err("robots: a scenario needs at least one robot".into());
        }
        if f.robots.len() > MAX_ROBOTS {
            return Err(format!("robots: {} robots, at most {MAX_ROBOTS}", f.robots.len()));
        }
        let g = &self.known;
        for (i, r) in f.robots.iter().enumerate() {
            if !finite(&r.start) || r.start[2].abs() > 1000.0 {
                return Err(format!(
                    "robots[{i}].start: must be three finite numbers [x, y, theta], |theta| <= 1000 rad"
                ));
            }
            if !finite(&r.goal) {
                return Err(format!("robots[{i}].goal: must be two finite numbers [x, y]"));
            }
            let s = DVec2::new(r.start[0], r.start[1]);
            if !g.contains(s) {
                return Err(format!("robots[{i}].start: ({}, {}) is off the map", r.start[0], r.start[1]));
            }
            let t = DVec2::new(r.goal[0], r.goal[1]);
            if !g.contains(t) {
                return Err(format!("robots[{i}].goal: ({}, {}) is off the map", r.goal[0], r.goal[1]));
            }
        }
        for (i, o) in f.unknown_obstacles.iter().enumerate() {
            let b = o.bbox;
            if !finite(&b) || b[0] >= b[2] || b[1] >= b[3] {
                return Err(format!("unknown_obstacles[{i}].box: must be [x0, y0, x1, y1] with x0 < x1 and y0 < y1"));
            }
        }
        for (i, d) in f.dynamic_obstacles.iter().enumerate() {
            if !(d.radius.is_finite() && d.radius > 0.0 && d.radius <= 10.0) {
                return Err(format!("dynamic_obstacles[{i}].radius: {} must be above 0 and at most 10 m", d.radius));
            }
            if !(d.speed.is_finite() && d.speed >= 0.0 && d.speed <= 10.0) {
                return Err(format!("dynamic_obstacles[{i}].speed: {} must be between 0 and 10 m/s", d.speed));
            }
            if !(d.start_delay_s.is_finite() && d.start_delay_s >= 0.0) {
                return Err(format!("dynamic_obstacles[{i}].start_delay_s: {} must be 0 or more", d.start_delay_s));
            }
            if d.waypoints.is_empty() {
                return Err(format!("dynamic_obstacles[{i}].waypoints: needs at least one point"));
            }
            let (o, e) = (g.origin(), g.extent());
            let near_map = |w: &[f64; 2]| {
                finite(w)
                    && w[0] >= o.x - 100.0
                    && w[0] <= o.x + e.x + 100.0
                    && w[1] >= o.y - 100.0
                    && w[1] <= o.y + e.y + 100.0
            };
            if !d.waypoints.iter().all(near_map) {
                return Err(format!(
                    "dynamic_obstacles[{i}].waypoints: every point must be two finite numbers within 100 m of the map"
                ));
            }
        }
        crate::formats::setup::check(f, g)
    }

    /// The scene of one run: every robot under `kind`, compare mode off (the
    /// single run that each world of a compare pair equals).
    pub fn with_controller(&self, kind: ControllerKind) -> Scenario {
        let mut sc = self.clone();
        sc.file.robots.iter_mut().for_each(|r| r.controller = kind);
        sc.file.compare = None;
        sc
    }

    /// The scenario as self-contained JSON (the map written inline as rows).
    pub fn to_json(&self) -> String {
        let mut f = self.file.clone();
        f.map = MapSpec {
            resolution: Some(self.known.resolution()),
            origin: Some([self.known.origin().x, self.known.origin().y]),
            rows: Some(self.known.to_rows()),
            file: None,
            unknown_as_free: false,
        };
        serde_json::to_string_pretty(&f).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }
}
