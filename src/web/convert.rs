//! The values that cross the wasm boundary, and their conversions: every
//! structured value goes to JavaScript as a plain object or array through
//! serde-wasm-bindgen (never as JSON text), and every enum argument coming
//! in (controller, motion mode, LiDAR layout, layer, tool, selection, handle)
//! is read back through it, with a readable message when it does not fit.

use crate::edit::editor::Layer;
use crate::sim::controller::ControllerKind;
use crate::sim::obstacles::MotionMode;
use crate::sim::params::{PlannerKind, ScanKind};
use crate::view::ui::Tool;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

pub use crate::view::info::{
    CellExtent, DefaultsInfo, MapInfo, MetricsRow, ParamRow, RobotMessage, RosMapSummary, SceneInfo, SelectionInfo,
};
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
