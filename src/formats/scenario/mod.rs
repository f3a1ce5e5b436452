//! The scenario file (JSON, version 1): map, unknown and dynamic obstacles,
//! robots, parameters (over the version of the defaults the scene records)
//! and sim settings; parsed with messages that name the field, validated
//! ([`Scenario::validate`], in `checks.rs`), and written back. Its map is
//! read in [`map`].

use crate::error::FieldError;
use crate::sim::controller::ControllerKind;
use crate::sim::grid::Grid;
use crate::sim::kinematics::Pose;
use crate::sim::obstacles::{DynamicObstacle, MotionMode};
use crate::sim::params::{ParamOverrides, Params};
use crate::sim::world::{RobotSpec as WorldRobot, WorldSpec};
use glam::DVec2;
use serde::{Deserialize, Serialize};

mod checks;
pub mod map;

pub use map::{load_map, DirSource, FileSource, NoFiles};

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
/// Longest time limit of a run, s (a day).
pub const MAX_DURATION_S: f64 = 86_400.0;
/// Largest start heading, rad, either way: a huge angle has lost its fraction of a turn.
pub const MAX_HEADING_RAD: f64 = 1000.0;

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
    type Error = FieldError;
    fn try_from(r: RawFile) -> Result<ScenarioFile, FieldError> {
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

/// Parses JSON text into a value of `T`, naming the field on error and the
/// line/column on syntax errors (an error of no one field).
pub fn parse_json<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, FieldError> {
    let de = &mut serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner().to_string();
        if path.is_empty() || path == "." {
            FieldError::whole(inner)
        } else {
            FieldError::new(path, inner)
        }
    })
}

impl Scenario {
    /// What the core builds a world from: this scene's maps, obstacles,
    /// robots, parameters and seed, in the core's own types.
    ///
    /// ```
    /// use avi_playground::formats::scenario::{NoFiles, Scenario};
    /// use avi_playground::sim::world::World;
    /// use glam::DVec2;
    ///
    /// let text = r#"{
    ///   "version": 1, "name": "two cells apart",
    ///   "map": { "resolution": 0.1, "rows": ["..........", "..........", ".........."] },
    ///   "robots": [ { "start": [0.2, 0.15, 0.0], "goal": [0.8, 0.15] } ],
    ///   "sim": { "seed": 3 }
    /// }"#;
    /// let sc = Scenario::from_json(text, &NoFiles).unwrap();
    /// let spec = sc.world_spec();
    /// assert_eq!((spec.seed, spec.robots.len()), (3, 1));
    /// assert_eq!(spec.robots[0].goal, DVec2::new(0.8, 0.15));
    /// assert_eq!(spec.known, sc.known);
    /// let world = World::new(&spec);
    /// assert_eq!(world.params, sc.file.params);
    /// ```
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

    /// Parses and validates scenario JSON; `files` resolves `map.file`. The
    /// error names the field that is wrong.
    ///
    /// ```
    /// use avi_playground::formats::scenario::{NoFiles, Scenario};
    ///
    /// let text = r#"{
    ///   "version": 1, "name": "two cells apart",
    ///   "map": { "resolution": 0.1, "rows": ["..........", "..........", ".........."] },
    ///   "robots": [ { "start": [0.2, 0.15, 0.0], "goal": [0.8, 0.15] } ],
    ///   "sim": { "seed": 3 }
    /// }"#;
    /// let sc = Scenario::from_json(text, &NoFiles).unwrap();
    /// assert_eq!((sc.known.width(), sc.known.height()), (10, 3));
    /// let e = Scenario::from_json(&text.replace("0.8, 0.15", "9.0, 0.15"), &NoFiles).unwrap_err();
    /// assert_eq!(e.path.as_deref(), Some("robots[0].goal"));
    /// assert_eq!(e.to_string(), "robots[0].goal: (9, 0.15) is off the map");
    /// let e = Scenario::from_json(&text.replace(r#""seed": 3"#, r#""seed": -3"#), &NoFiles).unwrap_err();
    /// assert_eq!(e.path.as_deref(), Some("sim.seed"));
    /// ```
    pub fn from_json(text: &str, files: &dyn FileSource) -> Result<Scenario, FieldError> {
        let file: ScenarioFile = parse_json(text)?;
        Scenario::from_file(file, files)
    }

    /// Validates a parsed file and loads its map.
    ///
    /// ```
    /// use avi_playground::formats::scenario::{parse_json, NoFiles, Scenario, ScenarioFile};
    ///
    /// let text = r#"{ "version": 1, "name": "t", "map": { "resolution": 0.1, "rows": ["....", "....", "...."] },
    ///                "robots": [ { "start": [0.2, 0.15, 0.0], "goal": [0.25, 0.15] } ] }"#;
    /// let file: ScenarioFile = parse_json(text).unwrap();
    /// assert!(Scenario::from_file(file.clone(), &NoFiles).is_ok());
    /// let mut two = file;
    /// two.version = 2;
    /// let e = Scenario::from_file(two, &NoFiles).unwrap_err();
    /// assert_eq!(e.to_string(), "version: 2 is not supported (this build reads version 1)");
    /// ```
    pub fn from_file(file: ScenarioFile, files: &dyn FileSource) -> Result<Scenario, FieldError> {
        if file.version != VERSION {
            let problem = format!("{} is not supported (this build reads version {VERSION})", file.version);
            return Err(FieldError::new("version", problem));
        }
        let known = load_map(&file.map, files)?;
        let s = Scenario { file, known };
        s.validate()?;
        Ok(s)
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
