//! The generalisation suite (issue 15, step 8): families of scenes drawn
//! from a seed, none of them a scene the defaults were chosen on.
//!
//! - `mapf`: maps of Moving AI's multi-agent benchmark (Stern et al., SoCS
//!   2019; `tests/data/mapf/`) with 0.5 m cells, drawn at 0.1 m a cell (each
//!   benchmark cell 5 x 5), 8 to 64 robots on random free start and goal cells;
//! - `blocks`: RVO2's Blocks example (four groups crossing to the opposite
//!   corners round four square blocks), scaled to TurtleBot3 size, the goals
//!   of a group on a 0.5 m lattice;
//! - `doorway`: two rooms joined by a door, robots on both sides swapping rooms;
//! - `bottleneck`: a column of robots through a narrow gap;
//! - `lattice`: goals on a 0.5 m lattice in an open room, random starts;
//! - `discs`: a few robots, and discs that cross their paths without avoiding,
//!   timed to meet them.
//!
//! The split between the half the defaults are chosen on and the half that
//! is reported is the committed `tests/data/suite/split.json`: by map for
//! `mapf`, by interleaved values of one geometric parameter for the others,
//! and every draw from a stream of its own per half. Every robot's goal is
//! reachable by the planner on the inflated map (the world is built and
//! its plan errors checked), starts and goals keep apart, and every draw the
//! generator refuses or re-draws is counted, with its reason. A scene's time
//! limit is the largest over its robots of 3 x first-plan length / 0.15 m/s
//! + 60 s. Pure and deterministic: `avi suite` writes the files.

use crate::formats::scenario::{DynamicSpec, MapSpec, RobotSpec, Scenario, SimSpec, MAX_SEED};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

mod families;
mod generate;
mod manifest;
mod place;
mod results;
mod split;

pub use generate::{generate, time_bound};
pub use manifest::{FamilyTotal, Manifest, ManifestScene};
pub use results::{family_results, family_table, FamilyResult};
pub use split::{Part, Split, MAPS, MAX_FAMILY_SCENES, SPLIT_JSON};

/// The reference point's speed of the time bound, m/s (issue 15's targets).
pub const BOUND_SPEED: f64 = 0.15;
/// A robot's time bound: this many times its first plan at [`BOUND_SPEED`] ...
pub const BOUND_FACTOR: f64 = 3.0;
/// ... plus this, s.
pub const BOUND_SLACK_S: f64 = 60.0;
/// Least distance between two starts, or two goals: two footprints (2 x
/// 0.105 m) and a margin of 0.09 m.
pub const MIN_SEPARATION: f64 = 0.30;
/// Separation of the starts and goals that are drawn anywhere in a room, m.
pub const ROOM_SEPARATION: f64 = 0.5;
/// Least straight-line distance from a robot's start to its goal, m.
pub const MIN_TRAVEL: f64 = 1.0;
/// A benchmark cell's side, m.
pub const MAPF_CELL: f64 = 0.5;
/// Scene cells a benchmark cell's side is drawn with.
pub const MAPF_SCALE: usize = 5;
/// The grid of the families drawn here, m a cell (the scene format's default).
pub const RESOLUTION: f64 = 0.05;
/// The robot counts of `mapf`, one after the other on each map.
pub const MAPF_ROBOTS: [usize; 5] = [8, 16, 32, 48, 64];
/// Draws of one robot (or disc) before the scene is drawn again.
pub const MAX_ITEM_DRAWS: u32 = 2000;
/// Draws of one scene before the generator gives up with an error.
pub const MAX_SCENE_DRAWS: u32 = 50;
/// The step of every scene, s.
pub const DT: f64 = 0.02;

/// A family of scenes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    /// Moving AI's MAPF benchmark maps, random starts and goals.
    Mapf,
    /// RVO2's Blocks example.
    Blocks,
    /// Two rooms joined by a door.
    Doorway,
    /// A column through a narrow gap.
    Bottleneck,
    /// Goals on a 0.5 m lattice in an open room.
    Lattice,
    /// Discs that cross without avoiding.
    Discs,
}

/// Every family, in the order scenes are generated and reported.
pub const FAMILIES: [Family; 6] =
    [Family::Mapf, Family::Blocks, Family::Doorway, Family::Bottleneck, Family::Lattice, Family::Discs];

impl Family {
    /// Its name in files and tables.
    pub fn name(self) -> &'static str {
        match self {
            Family::Mapf => "mapf",
            Family::Blocks => "blocks",
            Family::Doorway => "doorway",
            Family::Bottleneck => "bottleneck",
            Family::Lattice => "lattice",
            Family::Discs => "discs",
        }
    }
}

/// A half of the split.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Half {
    /// The half the defaults are chosen on.
    Choose,
    /// The held-out half, run once at the end.
    Report,
}

impl Half {
    /// Its name in files and tables.
    pub fn name(self) -> &'static str {
        match self {
            Half::Choose => "choose",
            Half::Report => "report",
        }
    }
    /// The halves a command-line value names: `choose`, `report` or `all` (both).
    pub fn parse_list(s: &str) -> Result<Vec<Half>, String> {
        match s {
            "choose" => Ok(vec![Half::Choose]),
            "report" => Ok(vec![Half::Report]),
            "all" => Ok(vec![Half::Choose, Half::Report]),
            _ => Err(format!("{s:?} is not choose, report or all")),
        }
    }
}

/// What to generate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Options {
    /// Seed of every draw.
    pub seed: u64,
    /// The halves.
    pub halves: Vec<Half>,
    /// At most this many scenes of each family and half (None: the split's number).
    pub count: Option<usize>,
    /// At most this many robots a scene (None: the families' own ranges).
    pub max_robots: Option<usize>,
    /// Refuse start and goal pairs whose first plan is longer, m (None: any length).
    pub max_plan_m: Option<f64>,
}

impl Default for Options {
    fn default() -> Self {
        Options { seed: 1, halves: vec![Half::Choose], count: None, max_robots: None, max_plan_m: None }
    }
}

impl Options {
    /// Checks the values; the message names the option.
    pub fn validate(&self) -> Result<(), String> {
        if self.seed > MAX_SEED {
            return Err(format!("seed: {} is above the largest seed, 2^53 - 1", self.seed));
        }
        if self.halves.is_empty() {
            return Err("half: no half given".into());
        }
        if self.count == Some(0) {
            return Err("count: 0; give at least 1".into());
        }
        if let Some(n) = self.max_robots {
            if !(1..=crate::formats::scenario::MAX_ROBOTS).contains(&n) {
                return Err(format!("max-robots: {n} must be from 1 to {}", crate::formats::scenario::MAX_ROBOTS));
            }
        }
        if let Some(m) = self.max_plan_m {
            if !(m.is_finite() && m >= 2.0 * MIN_TRAVEL) {
                return Err(format!("max-plan: {m} must be a length of at least {} m", 2.0 * MIN_TRAVEL));
            }
        }
        Ok(())
    }

    fn cap(&self, n: usize) -> usize {
        n.min(self.max_robots.unwrap_or(usize::MAX)).max(1)
    }
}

/// One generated scene.
#[derive(Clone, Debug)]
pub struct SuiteScene {
    /// File stem: `HALF-FAMILY-K-LAYOUT`.
    pub name: String,
    /// Its family.
    pub family: Family,
    /// Its half.
    pub half: Half,
    /// Its number in the family and half, from 0.
    pub index: usize,
    /// The benchmark map, or the family's name for the maps drawn here.
    pub map: String,
    /// The split parameter's value, as `parameter=value`.
    pub layout: String,
    /// The scene (its `map.file`, for `mapf`, names the map in [`Suite::map_files`]).
    pub scenario: Scenario,
    /// Draws refused or re-drawn, by reason.
    pub refused: BTreeMap<String, u32>,
}

impl SuiteScene {
    /// Every draw refused or re-drawn for this scene.
    pub fn draws_refused(&self) -> u32 {
        self.refused.values().sum()
    }

    /// Its file name in the scenes' folder.
    pub fn file_name(&self) -> String {
        format!("{}.json", self.name)
    }

    /// The scene file: its map as written (a file for `mapf`, else inline
    /// rows) and `params` empty, so that it runs with the defaults of the
    /// build that runs it.
    pub fn json(&self) -> String {
        let f = &self.scenario.file;
        let out = FileOut {
            version: f.version,
            defaults: f.defaults,
            name: &f.name,
            description: &f.description,
            map: &f.map,
            unknown_obstacles: &f.unknown_obstacles,
            dynamic_obstacles: &f.dynamic_obstacles,
            robots: &f.robots,
            params: BTreeMap::new(),
            sim: &f.sim,
        };
        serde_json::to_string_pretty(&out).unwrap_or_default() + "\n"
    }
}

/// A scene file as [`ScenarioFile`] writes it, in its order, with `params` empty.
#[derive(Serialize)]
struct FileOut<'a> {
    version: u32,
    defaults: u32,
    name: &'a str,
    description: &'a str,
    map: &'a MapSpec,
    unknown_obstacles: &'a [crate::formats::scenario::UnknownObstacle],
    dynamic_obstacles: &'a [DynamicSpec],
    robots: &'a [RobotSpec],
    params: BTreeMap<String, f64>,
    sim: &'a SimSpec,
}

/// A generated suite.
#[derive(Clone, Debug)]
pub struct Suite {
    /// What was asked for.
    pub options: Options,
    /// The scenes, by half, family and number.
    pub scenes: Vec<SuiteScene>,
    /// The map files the `mapf` scenes name, relative to the scenes' folder, with their text.
    pub map_files: Vec<(String, String)>,
}
