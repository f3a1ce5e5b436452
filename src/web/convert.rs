//! The values that cross the wasm boundary, and their conversions: every
//! structured value goes to JavaScript as a plain object or array through
//! serde-wasm-bindgen (never as JSON text), and every enum argument coming
//! in (controller, motion mode, LiDAR layout, layer, tool, selection, handle)
//! is read back through it, with a readable message when it does not fit.

use crate::edit::editor::Layer;
use crate::formats::scenario::{DynamicSpec, RobotSpec, ScenarioFile, SimSpec};
use crate::sim::controller::ControllerKind;
use crate::sim::metrics::RobotReport;
use crate::sim::obstacles::MotionMode;
use crate::sim::params::{ParamInfo, Params, PlannerKind, ScanKind};
use crate::view::ui::Tool;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use wasm_bindgen::JsValue;

/// How values go out: `None` as `null`, maps as plain objects (as JSON would have them).
const OUT: serde_wasm_bindgen::Serializer = serde_wasm_bindgen::Serializer::json_compatible();

/// A JavaScript `Error` with `msg` (what every failing call of the handle throws).
pub fn err(msg: impl AsRef<str>) -> JsValue {
    js_sys::Error::new(msg.as_ref()).into()
}

/// `v` as a typed JavaScript value (object, array, number, string, null).
pub fn to_js<T: Serialize + ?Sized>(v: &T) -> Result<JsValue, JsValue> {
    v.serialize(&OUT).map_err(|e| err(format!("internal error: a value could not be converted for the page: {e}")))
}

/// A typed value from JavaScript; `what` names it in the message.
pub fn from_js<T: DeserializeOwned>(v: JsValue, what: &str) -> Result<T, JsValue> {
    serde_wasm_bindgen::from_value(v)
        .map_err(|e| err(format!("{what}: {}", e.to_string().trim_start_matches("Error: "))))
}

/// A string naming an enum variant: `unknown WHAT "x" (expected EXPECTED)` when it names none.
pub(super) fn named<T: DeserializeOwned>(v: JsValue, what: &str, expected: &str) -> Result<T, JsValue> {
    match v.as_string() {
        Some(s) => {
            serde_wasm_bindgen::from_value(v).map_err(|_| err(format!("unknown {what} {s:?} (expected {expected})")))
        }
        None => Err(err(format!("{what}: {v:?} is not a name (expected {expected})"))),
    }
}

/// A controller name: adaptive, conventional or goal_attracted.
pub fn controller(v: JsValue) -> Result<ControllerKind, JsValue> {
    named(v, "controller", "adaptive, conventional or goal_attracted")
}

/// A motion mode name: loop, ping_pong or once.
pub fn mode(v: JsValue) -> Result<MotionMode, JsValue> {
    named(v, "mode", "loop, ping_pong or once")
}

/// A LiDAR layout name: paper7 or full360.
pub fn scan(v: JsValue) -> Result<ScanKind, JsValue> {
    named(v, "scan", "paper7 or full360")
}

/// A path planner name: jps or astar.
pub fn planner(v: JsValue) -> Result<PlannerKind, JsValue> {
    named(v, "planner", "jps or astar")
}

/// The layer names a brush paints, as the page writes them.
#[derive(Deserialize)]
#[serde(rename_all = "snake_case")]
enum LayerName {
    Known,
    Unknown,
}

/// A layer name: known or unknown.
pub fn layer(v: JsValue) -> Result<Layer, JsValue> {
    Ok(match named::<LayerName>(v, "layer", "known or unknown")? {
        LayerName::Known => Layer::Known,
        LayerName::Unknown => Layer::Unknown,
    })
}

/// A tool name: select, wall, unknown, erase, robot or dynamic.
pub fn tool(v: JsValue) -> Result<Tool, JsValue> {
    named(v, "tool", "select, wall, unknown, erase, robot or dynamic")
}

/// One row of `param_table()`: the core's [`ParamInfo`] (name, label, range,
/// group, note) and the value that switches it off.
#[derive(Clone, Debug, Serialize)]
pub struct ParamRow {
    /// The core's description of the parameter.
    #[serde(flatten)]
    pub info: &'static ParamInfo,
    /// For a parameter beyond the paper, the value that gives the paper's law ([`Params::off_value`]); `null` otherwise.
    pub off: Option<f64>,
}

impl ParamRow {
    /// The row of `info`.
    pub fn new(info: &'static ParamInfo) -> ParamRow {
        ParamRow { info, off: Params::off_value(info) }
    }
}

/// How many unknown (red) cells the map has and their bounding box, cells.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct CellExtent {
    /// Number of unknown cells.
    pub cells: usize,
    /// Lowest column and row.
    pub min: [i64; 2],
    /// Highest column and row.
    pub max: [i64; 2],
}

/// The size and placement of the map.
#[derive(Clone, Debug, Serialize)]
pub struct MapInfo {
    /// Width, cells.
    pub width: usize,
    /// Height, cells.
    pub height: usize,
    /// Metres per cell.
    pub resolution: f64,
    /// World position of the bottom-left corner, m.
    pub origin: [f64; 2],
}

/// The scene without its map cells and unknown boxes (the panels' view of it).
#[derive(Clone, Debug, Serialize)]
pub struct SceneInfo<'a> {
    /// Scene name.
    pub name: &'a str,
    /// What it shows.
    pub description: &'a str,
    /// The robots as written.
    pub robots: &'a [RobotSpec],
    /// The dynamic obstacles as written.
    pub dynamic_obstacles: &'a [DynamicSpec],
    /// How many unknown-obstacle boxes there are.
    pub unknown_obstacles: usize,
    /// Every parameter (flat, as in scenario files).
    pub params: &'a Params,
    /// Step, time limit, seed.
    pub sim: &'a SimSpec,
    /// The map's size and placement.
    pub map: MapInfo,
    /// The preset this scene is, unedited apart from compare mode.
    pub preset: Option<&'static str>,
}

impl<'a> SceneInfo<'a> {
    /// The info of `file` on a map described by `map`.
    pub fn new(file: &'a ScenarioFile, map: MapInfo) -> SceneInfo<'a> {
        SceneInfo {
            name: &file.name,
            description: &file.description,
            robots: &file.robots,
            dynamic_obstacles: &file.dynamic_obstacles,
            unknown_obstacles: file.unknown_obstacles.len(),
            params: &file.params,
            sim: &file.sim,
            map,
            preset: crate::formats::presets::unedited(file),
        }
    }
}

/// The details of the selection, for the selection panel.
#[derive(Clone, Debug, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SelectionInfo {
    /// A robot.
    Robot {
        /// Robot index.
        index: usize,
        /// Its colour on the canvas.
        color: &'static str,
        /// Its controller.
        controller: ControllerKind,
        /// Start pose [x, y, theta].
        start: [f64; 3],
        /// Goal [x, y].
        goal: [f64; 2],
        /// Why it has no path, if it has none.
        plan_error: Option<String>,
        /// True while it waits stalled (from half the stall time without progress, blocked, until it moves again).
        stalled: bool,
        /// True while it is stuck, whatever holds it (`Robot::stuck`: no
        /// progress along its path, or turning in place, for too long).
        stuck: bool,
        /// What the layer beyond the paper is doing with it (`LayerState::name`).
        layer: &'static str,
        /// Stalls detected so far in this run (each tries a replan).
        stalls: u32,
        /// Replans that found a path so far in this run.
        replans: u32,
    },
    /// A dynamic obstacle.
    Dynamic {
        /// Obstacle index.
        index: usize,
        /// Disc radius, m.
        radius: f64,
        /// Speed, m/s.
        speed: f64,
        /// How it goes along its route.
        mode: MotionMode,
        /// Time before it moves, s.
        start_delay_s: f64,
        /// Route vertices.
        waypoints: Vec<[f64; 2]>,
    },
}

/// The versions of the defaults: the scene's and this build's, and what changed between them.
#[derive(Clone, Debug, Serialize)]
pub struct DefaultsInfo {
    /// The version the scene records.
    pub scene: u32,
    /// This build's version.
    pub current: u32,
    /// What each version after the scene's changed, oldest first.
    pub changes: Vec<&'static str>,
}

/// One row of the metrics table: the §7 report and the gains in use now.
#[derive(Clone, Debug, Serialize)]
pub struct MetricsRow {
    /// The report.
    #[serde(flatten)]
    pub report: RobotReport,
    /// Stiffness K now.
    pub k: f64,
    /// Damping D now.
    pub d: f64,
}

/// What opening a ROS map found.
#[derive(Clone, Debug, Serialize)]
pub struct RosMapSummary {
    /// Free cells.
    pub free: usize,
    /// Occupied cells.
    pub occupied: usize,
    /// Unknown cells.
    pub unknown: usize,
    /// Whether unknown cells count as free.
    pub unknown_as_free: bool,
    /// The origin's yaw, rad (not applied).
    pub yaw: f64,
}

/// A seed from JavaScript: a whole number that a JS number holds exactly.
pub fn whole_seed(seed: f64) -> Result<u64, JsValue> {
    if seed.is_finite() && seed >= 0.0 && seed.fract() == 0.0 && seed <= 9_007_199_254_740_991.0 {
        Ok(seed as u64)
    } else {
        Err(err(format!("sim.seed: {seed} must be a whole number from 0 to 2^53 - 1")))
    }
}

/// An index or count from JavaScript: a whole number 0 or more (wasm-bindgen
/// would turn NaN, undefined or -1 into 0 or 4294967295 silently).
pub fn index(v: f64, what: &str) -> Result<usize, JsValue> {
    if v.is_finite() && v >= 0.0 && v.fract() == 0.0 && v <= u32::MAX as f64 {
        Ok(v as usize)
    } else {
        Err(err(format!("{what} {v}: must be a whole number 0 or more")))
    }
}
