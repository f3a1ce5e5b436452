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

use super::rows::{Row, Status};
use super::variants::invalid_reason;
use crate::formats::movingai::{parse_map, write_map};
use crate::formats::scenario::{
    parse_json, DynamicSpec, FileSource, MapSpec, RobotSpec, Scenario, ScenarioFile, SimSpec, MAX_SEED, VERSION,
};
use crate::sim::controller::ControllerKind;
use crate::sim::geometry::closest_on_segment;
use crate::sim::grid::{BitGrid, Grid};
use crate::sim::obstacles::MotionMode;
use crate::sim::params::Params;
use crate::sim::path::Path;
use crate::sim::rng::Rng;
use crate::sim::world::{plan_path, Planner, World};
use glam::DVec2;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::f64::consts::PI;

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

/// The committed split (`tests/data/suite/split.json`).
pub const SPLIT_JSON: &str = include_str!("../../tests/data/suite/split.json");

/// The benchmark maps the split may name: name and the `.map` file's text.
pub const MAPS: &[(&str, &str)] = &[
    ("empty-32-32", include_str!("../../tests/data/mapf/empty-32-32.map")),
    ("empty-48-48", include_str!("../../tests/data/mapf/empty-48-48.map")),
    ("random-32-32-10", include_str!("../../tests/data/mapf/random-32-32-10.map")),
    ("random-32-32-20", include_str!("../../tests/data/mapf/random-32-32-20.map")),
    ("random-64-64-10", include_str!("../../tests/data/mapf/random-64-64-10.map")),
    ("random-64-64-20", include_str!("../../tests/data/mapf/random-64-64-20.map")),
    ("room-32-32-4", include_str!("../../tests/data/mapf/room-32-32-4.map")),
    ("room-64-64-8", include_str!("../../tests/data/mapf/room-64-64-8.map")),
    ("room-64-64-16", include_str!("../../tests/data/mapf/room-64-64-16.map")),
    ("maze-32-32-2", include_str!("../../tests/data/mapf/maze-32-32-2.map")),
    ("maze-32-32-4", include_str!("../../tests/data/mapf/maze-32-32-4.map")),
    ("warehouse-10-20-10-2-1", include_str!("../../tests/data/mapf/warehouse-10-20-10-2-1.map")),
    ("warehouse-10-20-10-2-2", include_str!("../../tests/data/mapf/warehouse-10-20-10-2-2.map")),
    ("den312d", include_str!("../../tests/data/movingai/den312d.map")),
];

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

/// One family's part of the split: the parameter it is split on, the
/// scenes of each half, and the values of each half.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Part<T> {
    /// What the values are (a map name, or a parameter with its unit).
    pub parameter: String,
    /// Scenes of the family in each half.
    pub scenes: usize,
    /// The values of the half the defaults are chosen on.
    pub choose: Vec<T>,
    /// The values of the held-out half.
    pub report: Vec<T>,
}

impl<T> Part<T> {
    /// The values of `half`.
    pub fn values(&self, half: Half) -> &[T] {
        match half {
            Half::Choose => &self.choose,
            Half::Report => &self.report,
        }
    }
}

/// The split file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Split {
    /// Format version (1).
    pub version: u32,
    /// What the file is.
    pub about: String,
    /// Benchmark maps by half.
    pub mapf: Part<String>,
    /// RVO2 units to metres (RVO2's agents have radius 2 and stand 10 apart).
    pub blocks: Part<f64>,
    /// Door widths, m.
    pub doorway: Part<f64>,
    /// Gap widths, m.
    pub bottleneck: Part<f64>,
    /// Room sides, m.
    pub lattice: Part<f64>,
    /// Disc radii, m.
    pub discs: Part<f64>,
}

/// Most scenes a family may have in a half.
pub const MAX_FAMILY_SCENES: usize = 10_000;

fn check_part<T: PartialEq + std::fmt::Debug>(
    name: &str,
    p: &Part<T>,
    ok: impl Fn(&T) -> bool,
    range: &str,
) -> Result<(), String> {
    if !(1..=MAX_FAMILY_SCENES).contains(&p.scenes) {
        return Err(format!("{name}.scenes: {} must be from 1 to {MAX_FAMILY_SCENES}", p.scenes));
    }
    for (half, vs) in [("choose", &p.choose), ("report", &p.report)] {
        if vs.is_empty() {
            return Err(format!("{name}.{half}: needs at least one value"));
        }
        if let Some(v) = vs.iter().find(|v| !ok(v)) {
            return Err(format!("{name}.{half}: {v:?} is not {range}"));
        }
        for (i, v) in vs.iter().enumerate() {
            if vs[..i].contains(v) {
                return Err(format!("{name}.{half}: {v:?} is given twice"));
            }
        }
    }
    if let Some(v) = p.choose.iter().find(|v| p.report.contains(v)) {
        return Err(format!("{name}: {v:?} is in both halves"));
    }
    Ok(())
}

impl Split {
    /// The committed split.
    pub fn committed() -> Result<Split, String> {
        Split::parse(SPLIT_JSON).map_err(|e| format!("tests/data/suite/split.json: {e}"))
    }

    /// Parses and checks a split file's text.
    pub fn parse(text: &str) -> Result<Split, String> {
        let s: Split = parse_json(text)?;
        if s.version != 1 {
            return Err(format!("version: {} is not supported (only 1)", s.version));
        }
        let known = |m: &String| MAPS.iter().any(|(n, _)| n == m);
        check_part("mapf", &s.mapf, known, "a map of the suite (see suite::MAPS)")?;
        let within = |lo: f64, hi: f64| move |x: &f64| x.is_finite() && (lo..=hi).contains(x);
        check_part("blocks", &s.blocks, within(0.04, 0.08), "a scale from 0.04 to 0.08 m per unit")?;
        check_part("doorway", &s.doorway, within(0.45, 1.5), "a door from 0.45 to 1.5 m")?;
        check_part("bottleneck", &s.bottleneck, within(0.35, 1.5), "a gap from 0.35 to 1.5 m")?;
        check_part("lattice", &s.lattice, within(4.0, 30.0), "a room side from 4 to 30 m")?;
        check_part("discs", &s.discs, within(0.05, 0.5), "a disc radius from 0.05 to 0.5 m")?;
        Ok(s)
    }

    fn scenes(&self, family: Family) -> usize {
        match family {
            Family::Mapf => self.mapf.scenes,
            Family::Blocks => self.blocks.scenes,
            Family::Doorway => self.doorway.scenes,
            Family::Bottleneck => self.bottleneck.scenes,
            Family::Lattice => self.lattice.scenes,
            Family::Discs => self.discs.scenes,
        }
    }

    fn numbers(&self, family: Family, half: Half) -> &[f64] {
        match family {
            Family::Mapf => &[],
            Family::Blocks => self.blocks.values(half),
            Family::Doorway => self.doorway.values(half),
            Family::Bottleneck => self.bottleneck.values(half),
            Family::Lattice => self.lattice.values(half),
            Family::Discs => self.discs.values(half),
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

/// Files held in memory (the maps of a suite being generated).
struct MemFiles<'a>(&'a [(String, String)]);
impl FileSource for MemFiles<'_> {
    fn read(&self, name: &str) -> Result<Vec<u8>, String> {
        self.0
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, t)| t.clone().into_bytes())
            .ok_or_else(|| format!("{name}: not a map of the suite"))
    }
}

/// A benchmark map drawn at the scene's resolution: each cell `MAPF_SCALE` cells a side.
fn scaled(cells: &Grid) -> Result<Grid, String> {
    let k = MAPF_SCALE;
    let res = MAPF_CELL / k as f64;
    let mut g = Grid::new(cells.width() * k, cells.height() * k, res, DVec2::ZERO)?;
    for gy in 0..cells.height() as i64 {
        for gx in 0..cells.width() as i64 {
            if cells.blocked(gx, gy) {
                for dy in 0..k as i64 {
                    for dx in 0..k as i64 {
                        g.set(gx * k as i64 + dx, gy * k as i64 + dy, true);
                    }
                }
            }
        }
    }
    Ok(g)
}

/// The map-file name of a benchmark map in the scenes' folder.
fn map_file_name(map: &str) -> String {
    format!("maps/{map}-x{MAPF_SCALE}.map")
}

/// A generator of its own for every (seed, family, half, scene, attempt).
fn stream(seed: u64, family: Family, half: Half, k: usize, attempt: u32) -> Rng {
    let mut h = Rng::new(seed).next_u64();
    for x in [family as u64 + 1, half as u64 + 1, k as u64, u64::from(attempt)] {
        h = Rng::new(h ^ x.wrapping_mul(0xD6E8_FEB8_6659_FD93)).next_u64();
    }
    Rng::new(h)
}

/// Uniform in [lo, hi).
fn uniform(r: &mut Rng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * r.uniform()
}

/// Uniform whole number in [lo, hi].
fn int(r: &mut Rng, lo: usize, hi: usize) -> usize {
    if hi <= lo {
        return lo;
    }
    lo + (r.next_u64() % (hi - lo + 1) as u64) as usize
}

/// A heading uniform in [-pi, pi).
fn heading(r: &mut Rng) -> f64 {
    uniform(r, -PI, PI)
}

/// `x` rounded to the grid of the drawn families.
fn snap(x: f64) -> f64 {
    libm::round(x / RESOLUTION) * RESOLUTION
}

/// A random order of `0..n` (Fisher-Yates).
fn shuffled(r: &mut Rng, n: usize) -> Vec<usize> {
    let mut v: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        let j = int(r, 0, i);
        v.swap(i, j);
    }
    v
}

/// Distance from `p` to a path's polyline, m.
fn path_distance(p: DVec2, path: &Path) -> f64 {
    let pts = path.points();
    if pts.len() == 1 {
        return p.distance(pts[0]);
    }
    pts.windows(2).map(|w| p.distance(closest_on_segment(p, w[0], w[1]).0)).fold(f64::INFINITY, f64::min)
}

/// A robot the placer took.
struct Placed {
    start: DVec2,
    heading: f64,
    goal: DVec2,
    path: Path,
}

/// Places robots one by one on a map, checking each start and goal pair as
/// the world will (the inflated map, the planner), and counting every refusal.
struct Placer {
    inflated: Grid,
    bits: BitGrid,
    planner: Planner,
    params: Params,
    separation: f64,
    min_travel: f64,
    max_plan: Option<f64>,
    robots: Vec<Placed>,
    refused: BTreeMap<String, u32>,
}

impl Placer {
    fn new(known: &Grid, separation: f64, max_plan: Option<f64>) -> Placer {
        let params = Params::default();
        let inflated = known.inflate(params.inflation_radius());
        let bits = BitGrid::new(&inflated);
        Placer {
            inflated,
            bits,
            planner: Planner::new(),
            params,
            separation,
            min_travel: MIN_TRAVEL,
            max_plan,
            robots: vec![],
            refused: BTreeMap::new(),
        }
    }

    fn refuse(&mut self, why: &str) {
        *self.refused.entry(why.to_string()).or_default() += 1;
    }

    fn free(&self, p: DVec2) -> bool {
        let (gx, gy) = self.inflated.cell_of(p);
        self.inflated.contains(p) && !self.inflated.blocked(gx, gy)
    }

    /// Takes the robot when the pair passes every check (None); else counts
    /// and returns why not.
    fn try_add(&mut self, start: DVec2, heading: f64, goal: DVec2) -> Option<&'static str> {
        // A hair under the separation still counts as the separation (lattices).
        let near = |a: DVec2, b: DVec2, d: f64| a.distance(b) < d - 1e-9;
        let mut why = if !self.free(start) {
            Some("start in the inflated margin")
        } else if !self.free(goal) {
            Some("goal in the inflated margin")
        } else if near(start, goal, self.min_travel) {
            Some("goal too near its start")
        } else if self.robots.iter().any(|r| near(r.start, start, self.separation)) {
            Some("start near another start")
        } else if self.robots.iter().any(|r| near(r.goal, goal, self.separation)) {
            Some("goal near another goal")
        } else {
            None
        };
        if why.is_none() {
            let maps = (&self.inflated, &self.bits);
            match plan_path(&mut self.planner, self.params.planner, maps, start, goal) {
                Err(_) => why = Some("goal unreachable"),
                Ok(p) if self.max_plan.is_some_and(|m| p.length() > m) => why = Some("plan longer than max-plan"),
                Ok(path) => self.robots.push(Placed { start, heading, goal, path }),
            }
        }
        if let Some(w) = why {
            self.refuse(w);
        }
        why
    }

    /// Draws pairs from `draw` until `n` robots stand, at most
    /// [`MAX_ITEM_DRAWS`] a robot.
    fn fill(
        &mut self,
        r: &mut Rng,
        n: usize,
        mut draw: impl FnMut(&mut Rng, usize) -> (DVec2, f64, DVec2),
    ) -> Result<(), String> {
        while self.robots.len() < n {
            let i = self.robots.len();
            let mut taken = false;
            for _ in 0..MAX_ITEM_DRAWS {
                let (s, h, g) = draw(r, i);
                if self.try_add(s, h, g).is_none() {
                    taken = true;
                    break;
                }
            }
            if !taken {
                return Err(format!("robot {i} found no start and goal in {MAX_ITEM_DRAWS} draws"));
            }
        }
        Ok(())
    }
}

/// A scene as drawn, before it is checked as a whole.
struct Draft {
    known: Grid,
    map_spec: MapSpec,
    description: String,
    placer: Placer,
    dynamic: Vec<DynamicSpec>,
}

/// A room of `w` x `h` metres inside a one-cell border, on the drawn families' grid.
fn room(w: f64, h: f64) -> Result<Grid, String> {
    let (nx, ny) = (libm::round(w / RESOLUTION) as usize + 2, libm::round(h / RESOLUTION) as usize + 2);
    let mut g = Grid::new(nx, ny, RESOLUTION, DVec2::ZERO)?;
    let (ew, eh) = (nx as f64 * RESOLUTION, ny as f64 * RESOLUTION);
    g.fill_box(0.0, 0.0, ew, RESOLUTION);
    g.fill_box(0.0, eh - RESOLUTION, ew, eh);
    g.fill_box(0.0, 0.0, RESOLUTION, eh);
    g.fill_box(ew - RESOLUTION, 0.0, ew, eh);
    Ok(g)
}

fn inline(g: &Grid) -> MapSpec {
    MapSpec {
        resolution: Some(g.resolution()),
        origin: Some([g.origin().x, g.origin().y]),
        rows: Some(g.to_rows()),
        file: None,
        unknown_as_free: false,
    }
}

/// A point uniform in the box `[x0, x1] x [y0, y1]`.
fn point_in(r: &mut Rng, x0: f64, y0: f64, x1: f64, y1: f64) -> DVec2 {
    DVec2::new(uniform(r, x0, x1), uniform(r, y0, y1))
}

/// Clearance kept from walls by the starts and goals drawn in a room, m.
const WALL_MARGIN: f64 = 0.35;

fn draw_mapf(map: &str, scene: &Grid, cells: &Grid, n: usize, o: &Options, r: &mut Rng) -> Result<Draft, String> {
    let free: Vec<DVec2> = (0..cells.height() as i64)
        .flat_map(|gy| (0..cells.width() as i64).map(move |gx| (gx, gy)))
        .filter(|&(gx, gy)| !cells.blocked(gx, gy))
        .map(|(gx, gy)| DVec2::new((gx as f64 + 0.5) * MAPF_CELL, (gy as f64 + 0.5) * MAPF_CELL))
        .collect();
    if free.len() < 2 {
        return Err(format!("{map} has fewer than two free cells"));
    }
    let mut placer = Placer::new(scene, ROOM_SEPARATION, o.max_plan_m);
    placer.fill(r, n, |r, _| {
        let s = free[int(r, 0, free.len() - 1)];
        let g = free[int(r, 0, free.len() - 1)];
        (s, heading(r), g)
    })?;
    Ok(Draft {
        known: scene.clone(),
        map_spec: MapSpec {
            resolution: Some(scene.resolution()),
            origin: Some([0.0, 0.0]),
            rows: None,
            file: Some(map_file_name(map)),
            unknown_as_free: false,
        },
        description: format!(
            "Moving AI's MAPF benchmark map {map} with {MAPF_CELL} m cells (each drawn {MAPF_SCALE} x {MAPF_SCALE} at {} m), {n} robots on random free start and goal cells.",
            scene.resolution()
        ),
        placer,
        dynamic: vec![],
    })
}

/// RVO2's Blocks (its `examples/Blocks.cpp`): agents 10 units apart from 55
/// units out in each quadrant, heading for the opposite corner at 75 units,
/// round four blocks from 10 to 40 units; here `s` metres a unit, the goals
/// of a group on a 0.5 m lattice about its corner.
fn draw_blocks(s: f64, o: &Options, r: &mut Rng) -> Result<Draft, String> {
    let g = (o.cap(int(r, 4, 16) * 4) / 4).max(1);
    let cols = (1..=g).find(|c| c * c >= g).unwrap_or(g);
    let rows = g.div_ceil(cols);
    let span = (cols.max(rows) - 1) as f64;
    let start_far = (55.0 + 10.0 * span) * s;
    let goal_far = 75.0 * s + 0.5 * ROOM_SEPARATION * span;
    let e = snap(start_far.max(goal_far) + 0.8);
    let mut known = room(2.0 * e, 2.0 * e)?;
    let c = DVec2::splat(e + RESOLUTION);
    for (qx, qy) in [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
        let (a, b) = (c + DVec2::new(qx * 10.0 * s, qy * 10.0 * s), c + DVec2::new(qx * 40.0 * s, qy * 40.0 * s));
        known.fill_box(a.x.min(b.x), a.y.min(b.y), a.x.max(b.x), a.y.max(b.y));
    }
    let mut placer = Placer::new(&known, MIN_SEPARATION, o.max_plan_m);
    for (qx, qy) in [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
        let q = DVec2::new(qx, qy);
        let order = shuffled(r, g);
        for (m, &gm) in order.iter().enumerate() {
            let (i, j) = ((m % cols) as f64, (m / cols) as f64);
            let jitter = DVec2::new(uniform(r, -0.05, 0.05), uniform(r, -0.05, 0.05));
            let start = c + q * DVec2::new((55.0 + 10.0 * i) * s, (55.0 + 10.0 * j) * s) + jitter;
            let (gi, gj) = ((gm % cols) as f64, (gm / cols) as f64);
            let lattice = DVec2::new(gi - 0.5 * (cols - 1) as f64, gj - 0.5 * (rows - 1) as f64) * ROOM_SEPARATION;
            let goal = c - q * DVec2::splat(75.0 * s) + lattice;
            let h = heading(r);
            if let Some(why) = placer.try_add(start, h, goal) {
                return Err(format!("a robot of the blocks layout was refused: {why}"));
            }
        }
    }
    Ok(Draft {
        map_spec: inline(&known),
        known,
        description: format!(
            "RVO2's Blocks example at {s} m a unit: four groups of {g} cross to the opposite corners round four square blocks, the goals of a group 0.5 m apart."
        ),
        placer,
        dynamic: vec![],
    })
}

fn draw_doorway(w: f64, o: &Options, r: &mut Rng) -> Result<Draft, String> {
    let (a, b, t) = (snap(uniform(r, 3.0, 5.0)), snap(uniform(r, 3.0, 5.0)), 0.2);
    let mut known = room(2.0 * a + t, b)?;
    let (x0, x1) = (RESOLUTION + a, RESOLUTION + a + t);
    let slack = (0.5 * b - 0.5 * w - 0.6).max(0.0);
    let lo = snap(RESOLUTION + 0.5 * b - 0.5 * w + uniform(r, -slack, slack));
    known.fill_box(x0, 0.0, x1, lo);
    known.fill_box(x0, lo + w, x1, b + 2.0 * RESOLUTION);
    let n = o.cap(int(r, 4, 16));
    let left = n / 2;
    let m = WALL_MARGIN;
    let (l0, l1) = (RESOLUTION + m, x0 - m);
    let (r0, r1) = (x1 + m, x1 + a - m);
    let (y0, y1) = (RESOLUTION + m, RESOLUTION + b - m);
    let mut placer = Placer::new(&known, ROOM_SEPARATION, o.max_plan_m);
    placer.fill(r, n, |r, i| {
        let (sa, sb, ga, gb) = if i < left { (l0, l1, r0, r1) } else { (r0, r1, l0, l1) };
        let s = point_in(r, sa, y0, sb, y1);
        let g = point_in(r, ga, y0, gb, y1);
        (s, heading(r), g)
    })?;
    Ok(Draft {
        map_spec: inline(&known),
        known,
        description: format!(
            "Two rooms of {a:.2} x {b:.2} m joined by a {w} m door: {left} robots on the left and {} on the right swap rooms.",
            n - left
        ),
        placer,
        dynamic: vec![],
    })
}

fn draw_bottleneck(gap: f64, o: &Options, r: &mut Rng) -> Result<Draft, String> {
    let n = o.cap(int(r, 4, 16));
    let d = uniform(r, 0.4, 0.6);
    let t = snap(uniform(r, 0.1, 0.5));
    let h = snap(uniform(r, 3.0, 5.0));
    let first = uniform(r, 0.8, 1.4);
    let offset = uniform(r, -0.5, 0.5);
    let goal_rows = n.min(libm::floor((h - 1.0) / ROOM_SEPARATION) as usize + 1).max(1);
    let goal_cols = n.div_ceil(goal_rows);
    let left = snap(first + (n - 1) as f64 * d + 0.6);
    let right = snap(1.0 + (goal_cols - 1) as f64 * ROOM_SEPARATION + 0.6);
    let mut known = room(left + t + right, h)?;
    let (x0, x1) = (RESOLUTION + left, RESOLUTION + left + t);
    let lo = snap(RESOLUTION + 0.5 * h - 0.5 * gap);
    known.fill_box(x0, 0.0, x1, lo);
    known.fill_box(x0, lo + gap, x1, h + 2.0 * RESOLUTION);
    let yc = lo + 0.5 * gap;
    let mut placer = Placer::new(&known, MIN_SEPARATION, o.max_plan_m);
    let order = shuffled(r, n);
    for (i, &gi) in order.iter().enumerate() {
        let start = DVec2::new(x0 - first - i as f64 * d, yc + offset);
        let (c, row) = ((gi / goal_rows) as f64, (gi % goal_rows) as f64);
        let goal =
            DVec2::new(x1 + 1.0 + c * ROOM_SEPARATION, yc + (row - 0.5 * (goal_rows - 1) as f64) * ROOM_SEPARATION);
        let hd = uniform(r, -0.3, 0.3);
        if let Some(why) = placer.try_add(start, hd, goal) {
            return Err(format!("a robot of the column was refused: {why}"));
        }
    }
    Ok(Draft {
        map_spec: inline(&known),
        known,
        description: format!(
            "A column of {n} robots {d:.2} m apart through a {gap} m gap in a {t:.2} m wall, to goals on a 0.5 m lattice beyond it."
        ),
        placer,
        dynamic: vec![],
    })
}

fn draw_lattice(side: f64, o: &Options, r: &mut Rng) -> Result<Draft, String> {
    let most = (libm::floor(side * side) as usize).clamp(8, 64);
    let n = o.cap(int(r, 8, most));
    let density = uniform(r, 0.5, 1.0);
    let points = (libm::ceil(n as f64 / density) as usize).max(n);
    let cols = (1..=points).find(|c| c * c >= points).unwrap_or(points);
    let rows = points.div_ceil(cols);
    let m = WALL_MARGIN + 0.05;
    let (bw, bh) = ((cols - 1) as f64 * ROOM_SEPARATION, (rows - 1) as f64 * ROOM_SEPARATION);
    if bw > side - 2.0 * m || bh > side - 2.0 * m {
        return Err(format!("a lattice of {cols} x {rows} goals does not fit a {side} m room"));
    }
    let known = room(side, side)?;
    let corner = point_in(r, RESOLUTION + m, RESOLUTION + m, RESOLUTION + side - m - bw, RESOLUTION + side - m - bh);
    let pick = shuffled(r, cols * rows);
    let goals: Vec<DVec2> = pick[..n]
        .iter()
        .map(|&p| corner + DVec2::new((p % cols) as f64, (p / cols) as f64) * ROOM_SEPARATION)
        .collect();
    let (lo, hi) = (RESOLUTION + WALL_MARGIN, RESOLUTION + side - WALL_MARGIN);
    let mut placer = Placer::new(&known, ROOM_SEPARATION, o.max_plan_m);
    placer.fill(r, n, |r, i| (point_in(r, lo, lo, hi, hi), heading(r), goals[i]))?;
    Ok(Draft {
        map_spec: inline(&known),
        known,
        description: format!(
            "An open {side} m room: {n} robots from random starts to goals on a 0.5 m lattice ({n} of a {cols} x {rows} block)."
        ),
        placer,
        dynamic: vec![],
    })
}

/// Clearance a waiting or resting disc keeps from every start, goal and path, m.
const DISC_CLEAR: f64 = 0.2;

fn draw_discs(radius: f64, o: &Options, r: &mut Rng) -> Result<Draft, String> {
    let side = snap(uniform(r, 6.0, 10.0));
    let known = room(side, side)?;
    let n = o.cap(int(r, 1, 4));
    let (lo, hi) = (RESOLUTION + WALL_MARGIN, RESOLUTION + side - WALL_MARGIN);
    let mut placer = Placer::new(&known, ROOM_SEPARATION, o.max_plan_m);
    placer.min_travel = 3.0;
    placer.fill(r, n, |r, _| (point_in(r, lo, lo, hi, hi), heading(r), point_in(r, lo, lo, hi, hi)))?;
    let fp = placer.params.robot.footprint_radius;
    let keep = radius + fp + DISC_CLEAR;
    let (e0, e1) = (RESOLUTION + radius + 0.05, RESOLUTION + side - radius - 0.05);
    let inside = |p: DVec2| p.x >= e0 && p.x <= e1 && p.y >= e0 && p.y <= e1;
    // How far from `p` along `u` the disc stays in the room.
    let reach = |p: DVec2, u: DVec2| -> f64 {
        let mut d: f64 = 0.0;
        while d < 6.0 && inside(p + u * (d + 0.05)) {
            d += 0.05;
        }
        d
    };
    let mut dynamic = vec![];
    for i in 0..placer.robots.len() {
        let discs = int(r, 1, 2);
        for _ in 0..discs {
            let mut placed = None;
            for _ in 0..MAX_ITEM_DRAWS {
                let path = &placer.robots[i].path;
                let len = path.length();
                let s_meet = uniform(r, 1.0, (len - 1.0).max(1.0));
                let t_meet = s_meet / BOUND_SPEED + uniform(r, -2.0, 2.0);
                let p = path.point_at(s_meet);
                let tau = path.tangent_at(s_meet);
                let side_sign = if r.uniform() < 0.5 { 1.0 } else { -1.0 };
                let angle = side_sign * (0.5 * PI + uniform(r, -0.25 * PI, 0.25 * PI));
                let u = DVec2::from_angle(angle).rotate(tau);
                let speed = uniform(r, 0.25, 0.5);
                let (approach, exit) = (reach(p, -u).min(uniform(r, 1.5, 4.0)), reach(p, u).min(uniform(r, 1.5, 4.0)));
                // Late to the meeting: start nearer, at once.
                let approach = approach.min(speed * t_meet.max(0.0));
                let delay = (t_meet - approach / speed).max(0.0);
                let (a, b) = (p - u * approach, p + u * exit);
                let why = if approach < keep + 0.3 {
                    Some("disc has no room to approach")
                } else if exit < keep {
                    Some("disc has no room to leave")
                } else if placer.robots.iter().any(|q| {
                    q.start.distance(a) < keep || q.goal.distance(a) < keep || path_distance(a, &q.path) < keep
                }) {
                    Some("disc waits near a robot's start, goal or path")
                } else if placer.robots.iter().any(|q| {
                    q.start.distance(b) < keep || q.goal.distance(b) < keep || path_distance(b, &q.path) < keep
                }) {
                    Some("disc rests near a robot's start, goal or path")
                } else {
                    None
                };
                match why {
                    Some(w) => placer.refuse(w),
                    None => {
                        placed = Some(DynamicSpec {
                            radius,
                            speed,
                            mode: MotionMode::Once,
                            start_delay_s: delay,
                            waypoints: vec![[a.x, a.y], [b.x, b.y]],
                        });
                        break;
                    }
                }
            }
            dynamic.push(placed.ok_or_else(|| format!("no place for a disc crossing robot {i}"))?);
        }
    }
    Ok(Draft {
        map_spec: inline(&known),
        description: format!(
            "An open {side} m room: {n} robots, and {} discs of radius {radius} m that cross their paths at 0.25 to 0.5 m/s without avoiding, timed to meet them.",
            dynamic.len()
        ),
        known,
        placer,
        dynamic,
    })
}

/// The time limit of a world's robots: the largest of 3 x first plan at 0.15 m/s + 60 s, whole seconds.
pub fn time_bound(world: &World) -> f64 {
    let worst = world
        .robots
        .iter()
        .filter_map(|r| r.planned.as_ref())
        .map(|p| BOUND_FACTOR * p.length() / BOUND_SPEED + BOUND_SLACK_S)
        .fold(BOUND_SLACK_S, f64::max);
    libm::ceil(worst)
}

/// The benchmark map `name` as cells (0.5 m) and at the scene's resolution.
fn mapf_grids(name: &str) -> Result<(Grid, Grid), String> {
    let text = MAPS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t).ok_or_else(|| format!("no map {name:?}"))?;
    let cells = parse_map(text, MAPF_CELL, DVec2::ZERO).map_err(|e| format!("{name}: {e}"))?;
    let scene = scaled(&cells)?;
    Ok((cells, scene))
}

/// Generates the scenes `options` asks for from `split`.
pub fn generate(split: &Split, options: &Options) -> Result<Suite, String> {
    options.validate()?;
    let mut halves = options.halves.clone();
    halves.sort();
    halves.dedup();
    let mut map_files: Vec<(String, String)> = vec![];
    let mut grids: BTreeMap<String, (Grid, Grid)> = BTreeMap::new();
    for &half in &halves {
        for m in split.mapf.values(half) {
            let (cells, scene) = mapf_grids(m)?;
            map_files.push((map_file_name(m), write_map(&scene)));
            grids.insert(m.clone(), (cells, scene));
        }
    }
    let mut scenes = vec![];
    for &half in &halves {
        for family in FAMILIES {
            let n = split.scenes(family).min(options.count.unwrap_or(usize::MAX));
            for k in 0..n {
                scenes.push(scene(split, options, &grids, &map_files, family, half, k)?);
            }
        }
    }
    // Only the maps the scenes name.
    map_files.retain(|(name, _)| scenes.iter().any(|s| s.scenario.file.map.file.as_ref() == Some(name)));
    Ok(Suite { options: options.clone(), scenes, map_files })
}

/// Scene `k` of `family` in `half`: drawn until the whole passes the
/// sweep's own check of a scene ([`invalid_reason`]: the file's checks,
/// starts and goals apart, every robot planned by the world).
fn scene(
    split: &Split,
    o: &Options,
    grids: &BTreeMap<String, (Grid, Grid)>,
    map_files: &[(String, String)],
    family: Family,
    half: Half,
    k: usize,
) -> Result<SuiteScene, String> {
    let (value, map, layout) = match family {
        Family::Mapf => {
            let maps = split.mapf.values(half);
            let m = &maps[k % maps.len()];
            (0.0, m.clone(), format!("map={m}"))
        }
        _ => {
            let vs = split.numbers(family, half);
            let v = vs[k % vs.len()];
            let p = match family {
                Family::Blocks => &split.blocks.parameter,
                Family::Doorway => &split.doorway.parameter,
                Family::Bottleneck => &split.bottleneck.parameter,
                Family::Lattice => &split.lattice.parameter,
                _ => &split.discs.parameter,
            };
            (v, family.name().to_string(), format!("{p}={v}"))
        }
    };
    let slug = layout.split_once('=').map_or(layout.as_str(), |(_, v)| v);
    let name = format!("{}-{}-{k:03}-{slug}", half.name(), family.name());
    let mut refused: BTreeMap<String, u32> = BTreeMap::new();
    let mut last = String::new();
    for attempt in 0..MAX_SCENE_DRAWS {
        let r = &mut stream(o.seed, family, half, k, attempt);
        let drafted = match family {
            Family::Mapf => {
                let (cells, grid) = &grids[&map];
                let nmaps = split.mapf.values(half).len();
                let n = o.cap(MAPF_ROBOTS[(k / nmaps) % MAPF_ROBOTS.len()]);
                draw_mapf(&map, grid, cells, n, o, r)
            }
            Family::Blocks => draw_blocks(value, o, r),
            Family::Doorway => draw_doorway(value, o, r),
            Family::Bottleneck => draw_bottleneck(value, o, r),
            Family::Lattice => draw_lattice(value, o, r),
            Family::Discs => draw_discs(value, o, r),
        };
        let draft = match drafted {
            Ok(d) => d,
            Err(e) => {
                *refused.entry(format!("scene re-drawn: {}", generic(&e))).or_default() += 1;
                last = e;
                continue;
            }
        };
        for (why, c) in &draft.placer.refused {
            *refused.entry(why.clone()).or_default() += c;
        }
        let seed = r.next_u64() & MAX_SEED;
        let file = ScenarioFile {
            version: VERSION,
            defaults: crate::sim::defaults::CURRENT_DEFAULTS,
            name: name.clone(),
            description: format!(
                "{} Suite family {}, {} half, scene {k}, seed {}: generated by `avi suite generate` (src/sweep/suite.rs).",
                draft.description,
                family.name(),
                half.name(),
                o.seed
            ),
            map: draft.map_spec,
            unknown_obstacles: vec![],
            dynamic_obstacles: draft.dynamic,
            robots: draft
                .placer
                .robots
                .iter()
                .map(|p| RobotSpec {
                    start: [p.start.x, p.start.y, p.heading],
                    goal: [p.goal.x, p.goal.y],
                    controller: ControllerKind::Adaptive,
                })
                .collect(),
            params: Params::default(),
            sim: SimSpec { dt: DT, duration_s: 1.0, seed },
            compare: None,
        };
        let mut sc = match Scenario::from_file(file, &MemFiles(map_files)) {
            Ok(sc) => sc,
            Err(e) => {
                *refused.entry("scene refused by the scenario's checks".into()).or_default() += 1;
                last = e;
                continue;
            }
        };
        debug_assert!(sc.known == draft.known, "the map read back is the map drawn");
        sc.file.sim.duration_s = time_bound(&World::new(&sc.world_spec()));
        if let Some(e) = invalid_reason(&sc) {
            *refused.entry("scene refused by the sweep's check".into()).or_default() += 1;
            last = e;
            continue;
        }
        return Ok(SuiteScene { name, family, half, index: k, map, layout, scenario: sc, refused });
    }
    Err(format!("{name}: no valid draw in {MAX_SCENE_DRAWS}; the last was refused: {last}"))
}

/// A refusal's message without its numbers, so that like ones count together.
fn generic(e: &str) -> String {
    e.split_whitespace().filter(|w| !w.chars().any(|c| c.is_ascii_digit())).collect::<Vec<_>>().join(" ")
}

/// The manifest's entry for one scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManifestScene {
    /// File name in the scenes' folder.
    pub file: String,
    /// Family name.
    pub family: Family,
    /// Half.
    pub half: Half,
    /// Benchmark map, or the family's name.
    pub map: String,
    /// The split parameter's value.
    pub layout: String,
    /// Robots.
    pub robots: usize,
    /// Dynamic obstacles.
    pub dynamic_obstacles: usize,
    /// Time limit, s.
    pub duration_s: f64,
    /// Draws refused or re-drawn.
    pub draws_refused: u32,
    /// Those draws by reason.
    pub refused: BTreeMap<String, u32>,
}

/// A family's totals in one half.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FamilyTotal {
    /// Family.
    pub family: Family,
    /// Half.
    pub half: Half,
    /// Scenes.
    pub scenes: usize,
    /// Robots in all.
    pub robots: usize,
    /// Draws refused or re-drawn in all.
    pub draws_refused: u32,
    /// Those draws by reason.
    pub refused: BTreeMap<String, u32>,
}

/// What `avi suite generate` writes next to the scenes: how they were
/// made, and per scene its family, half, map, robots and refused draws.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// Format version (1).
    pub version: u32,
    /// The options of the generation.
    pub options: Options,
    /// Per family and half.
    pub totals: Vec<FamilyTotal>,
    /// Per scene.
    pub scenes: Vec<ManifestScene>,
}

impl Suite {
    /// The manifest of the suite.
    pub fn manifest(&self) -> Manifest {
        let scenes: Vec<ManifestScene> = self
            .scenes
            .iter()
            .map(|s| ManifestScene {
                file: s.file_name(),
                family: s.family,
                half: s.half,
                map: s.map.clone(),
                layout: s.layout.clone(),
                robots: s.scenario.file.robots.len(),
                dynamic_obstacles: s.scenario.file.dynamic_obstacles.len(),
                duration_s: s.scenario.file.sim.duration_s,
                draws_refused: s.draws_refused(),
                refused: s.refused.clone(),
            })
            .collect();
        let mut totals: Vec<FamilyTotal> = vec![];
        for s in &scenes {
            let t = match totals.iter_mut().find(|t| t.family == s.family && t.half == s.half) {
                Some(t) => t,
                None => {
                    totals.push(FamilyTotal {
                        family: s.family,
                        half: s.half,
                        scenes: 0,
                        robots: 0,
                        draws_refused: 0,
                        refused: BTreeMap::new(),
                    });
                    totals.last_mut().expect("just pushed")
                }
            };
            t.scenes += 1;
            t.robots += s.robots;
            t.draws_refused += s.draws_refused;
            for (k, v) in &s.refused {
                *t.refused.entry(k.clone()).or_default() += v;
            }
        }
        Manifest { version: 1, options: self.options.clone(), totals, scenes }
    }
}

impl Manifest {
    /// Parses a manifest's text.
    pub fn parse(text: &str) -> Result<Manifest, String> {
        let m: Manifest = parse_json(text)?;
        if m.version != 1 {
            return Err(format!("version: {} is not supported (only 1)", m.version));
        }
        Ok(m)
    }

    /// The totals as a table: per family and half, scenes, robots and the draws refused by reason.
    pub fn totals_table(&self) -> String {
        let mut s =
            format!("{:<11} {:<7} {:>6} {:>7} {:>8}  by reason\n", "family", "half", "scenes", "robots", "refused");
        for t in &self.totals {
            let why: Vec<String> = t.refused.iter().map(|(k, v)| format!("{k}: {v}")).collect();
            s.push_str(&format!(
                "{:<11} {:<7} {:>6} {:>7} {:>8}  {}\n",
                t.family.name(),
                t.half.name(),
                t.scenes,
                t.robots,
                t.draws_refused,
                if why.is_empty() { "-".into() } else { why.join("; ") }
            ));
        }
        s
    }
}

/// Per family and controller: what the suite's runs give.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FamilyResult {
    /// Family.
    pub family: Family,
    /// Controller.
    pub controller: String,
    /// Runs (scene rows).
    pub runs: usize,
    /// Runs that ran.
    pub ok: usize,
    /// Robots in all the runs (those of runs that did not run included).
    pub robots: usize,
    /// Robots that arrived.
    pub arrived: usize,
    /// Runs in which every robot arrived.
    pub all_arrived: usize,
    /// Collisions, summed.
    pub collisions: f64,
    /// Runs with a collision.
    pub runs_with_collision: usize,
    /// Smallest clearance of any run, m.
    pub min_clearance_m: Option<f64>,
    /// Runs whose smallest clearance is under 2 cm.
    pub runs_under_2cm: usize,
    /// Mean over runs of the robots' mean excess turning, rad.
    pub excess_turning_rad: Option<f64>,
    /// Draws the generator refused for these scenes.
    pub draws_refused: u32,
}

impl FamilyResult {
    /// Robots that arrived, percent of all.
    pub fn arrived_percent(&self) -> f64 {
        if self.robots == 0 {
            0.0
        } else {
            100.0 * self.arrived as f64 / self.robots as f64
        }
    }
}

/// The file name of a row's scene label.
fn base_name(label: &str) -> &str {
    label.rsplit(['/', '\\']).next().unwrap_or(label)
}

/// Groups sweep rows by the manifest's family and the controller. Every row
/// must be of a scene of the manifest; a run that did not run counts its
/// robots as not arrived.
pub fn family_results(rows: &[Row], manifest: &Manifest) -> Result<Vec<FamilyResult>, String> {
    let by_file: BTreeMap<&str, &ManifestScene> = manifest.scenes.iter().map(|s| (s.file.as_str(), s)).collect();
    let mut sorted: Vec<&Row> = rows.iter().collect();
    sorted.sort_by_key(|r| r.index);
    let mut out: Vec<FamilyResult> = vec![];
    let mut turning: Vec<Vec<f64>> = vec![];
    for row in sorted {
        let file = base_name(&row.scene);
        let sc =
            by_file.get(file).ok_or_else(|| format!("row {}: scene {file:?} is not in the manifest", row.index))?;
        let i = match out.iter().position(|f| f.family == sc.family && f.controller == row.controller) {
            Some(i) => i,
            None => {
                out.push(FamilyResult {
                    family: sc.family,
                    controller: row.controller.clone(),
                    runs: 0,
                    ok: 0,
                    robots: 0,
                    arrived: 0,
                    all_arrived: 0,
                    collisions: 0.0,
                    runs_with_collision: 0,
                    min_clearance_m: None,
                    runs_under_2cm: 0,
                    excess_turning_rad: None,
                    draws_refused: 0,
                });
                turning.push(vec![]);
                out.len() - 1
            }
        };
        let f = &mut out[i];
        f.runs += 1;
        f.robots += sc.robots;
        f.draws_refused += sc.draws_refused;
        if row.status != Status::Ok {
            continue;
        }
        f.ok += 1;
        let arrived = row.metric("reached").unwrap_or(0.0) as usize;
        f.arrived += arrived;
        f.all_arrived += usize::from(arrived == sc.robots);
        let c = row.metric("collisions").unwrap_or(0.0);
        f.collisions += c;
        f.runs_with_collision += usize::from(c > 0.0);
        if let Some(m) = row.metric("min_clearance_m") {
            f.min_clearance_m = Some(f.min_clearance_m.map_or(m, |x: f64| x.min(m)));
            f.runs_under_2cm += usize::from(m < 0.02);
        }
        if let Some(t) = row.metric("excess_turning_rad") {
            turning[i].push(t);
        }
    }
    for (f, t) in out.iter_mut().zip(&turning) {
        f.excess_turning_rad = (!t.is_empty()).then(|| t.iter().sum::<f64>() / t.len() as f64);
    }
    let rank = |f: &FamilyResult| {
        (FAMILIES.iter().position(|x| *x == f.family), ControllerKind::parse(&f.controller).map(|c| c as usize).ok())
    };
    out.sort_by_key(rank);
    Ok(out)
}

/// The per-family results as a text table.
pub fn family_table(results: &[FamilyResult]) -> String {
    let mut s = format!(
        "{:<11} {:<13} {:>5} {:>4} {:>7} {:>8} {:>9} {:>7} {:>6} {:>9} {:>9} {:>8} {:>9} {:>8}\n",
        "family",
        "controller",
        "runs",
        "ok",
        "robots",
        "arrived",
        "arrived%",
        "all_in",
        "coll",
        "coll_runs",
        "min_clr_m",
        "clr<2cm",
        "excess_rad",
        "refused"
    );
    for f in results {
        s.push_str(&format!(
            "{:<11} {:<13} {:>5} {:>4} {:>7} {:>8} {:>9.1} {:>7} {:>6} {:>9} {:>9} {:>8} {:>9} {:>8}\n",
            f.family.name(),
            f.controller,
            f.runs,
            f.ok,
            f.robots,
            f.arrived,
            f.arrived_percent(),
            f.all_arrived,
            f.collisions,
            f.runs_with_collision,
            f.min_clearance_m.map_or("-".into(), |m| format!("{m:.3}")),
            f.runs_under_2cm,
            f.excess_turning_rad.map_or("-".into(), |m| format!("{m:.1}")),
            f.draws_refused
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_differ_by_every_key() {
        let first = |f, h, k, a| stream(1, f, h, k, a).next_u64();
        let base = first(Family::Mapf, Half::Choose, 0, 0);
        assert_ne!(base, first(Family::Blocks, Half::Choose, 0, 0));
        assert_ne!(base, first(Family::Mapf, Half::Report, 0, 0));
        assert_ne!(base, first(Family::Mapf, Half::Choose, 1, 0));
        assert_ne!(base, first(Family::Mapf, Half::Choose, 0, 1));
        assert_eq!(base, first(Family::Mapf, Half::Choose, 0, 0));
    }

    #[test]
    fn a_scaled_map_keeps_one_cell_corridors_open() {
        // A corridor one benchmark cell wide: its middle line stays free once inflated.
        let cells = Grid::from_rows(&["@@@@", "....", "@@@@"], MAPF_CELL, DVec2::ZERO).unwrap();
        let g = scaled(&cells).unwrap();
        assert_eq!((g.width(), g.height()), (20, 15));
        let inflated = g.inflate(Params::default().inflation_radius());
        // The map's edge counts as a wall too, so the corridor's two ends close.
        let gy = 7;
        assert!((2..18).all(|gx| !inflated.blocked(gx, gy)), "{:?}", inflated.to_rows());
        assert!((0..20).all(|gx| inflated.blocked(gx, gy + 1) && inflated.blocked(gx, gy - 1)));
    }

    #[test]
    fn generic_drops_numbers() {
        assert_eq!(generic("robot 3 found no start and goal in 2000 draws"), "robot found no start and goal in draws");
    }
}
