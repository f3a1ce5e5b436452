//! The wasm-bindgen layer: one handle, [`Playground`], owning the editor and
//! the world. Commands return small values; per-frame drawing data comes as
//! `Float64Array` views of buffers the handle keeps (a view is invalid after
//! the next call into the handle: read it at once). No simulation here.

use crate::edit::editor::{Editor, Layer};
use crate::formats::{presets, share};
use crate::sim::controller::ControllerKind;
use crate::sim::metrics;
use crate::sim::obstacles::MotionMode;
use crate::sim::params::{ScanKind, PARAM_TABLE};
use crate::sim::world::World;
use glam::DVec2;
use js_sys::Float64Array;
use wasm_bindgen::prelude::*;

/// Numbers per robot in [`Playground::robots`].
pub const ROBOT_STRIDE: usize = 20;

fn err(e: impl AsRef<str>) -> JsValue {
    js_sys::Error::new(e.as_ref()).into()
}

/// Installs the panic hook: the message goes to the console and to the
/// page's `window.__aviPanic(message)` if it has one.
#[wasm_bindgen(start)]
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        console_error_panic_hook::hook(info);
        let msg = JsValue::from_str(&info.to_string());
        if let Ok(f) = js_sys::Reflect::get(&js_sys::global(), &JsValue::from_str("__aviPanic")) {
            if let Some(f) = f.dyn_ref::<js_sys::Function>() {
                let _ = f.call1(&JsValue::NULL, &msg);
            }
        }
    }));
}

/// The parameter table (name, label, min, max, min_exclusive) as JSON.
#[wasm_bindgen]
pub fn param_table() -> String {
    serde_json::to_string(PARAM_TABLE).unwrap_or_default()
}

/// The default value of every parameter as JSON.
#[wasm_bindgen]
pub fn param_defaults() -> String {
    serde_json::to_string(&crate::sim::params::Params::default()).unwrap_or_default()
}

/// The preset names as a JSON array, in menu order.
#[wasm_bindgen]
pub fn preset_names() -> String {
    serde_json::to_string(&presets::names()).unwrap_or_default()
}

/// The preset opened when there is nothing else to open.
#[wasm_bindgen]
pub fn default_preset() -> String {
    presets::DEFAULT_PRESET.to_string()
}

/// Numbers per robot in [`Playground::robots`].
#[wasm_bindgen]
pub fn robot_stride() -> usize {
    ROBOT_STRIDE
}

/// Panics on purpose (for the page test of the panic display).
#[wasm_bindgen]
pub fn panic_for_test() {
    panic!("test panic requested by the page");
}

fn controller(kind: &str) -> Result<ControllerKind, JsValue> {
    ControllerKind::parse(kind).map_err(err)
}

fn mode(m: &str) -> Result<MotionMode, JsValue> {
    match m {
        "loop" => Ok(MotionMode::Loop),
        "ping_pong" => Ok(MotionMode::PingPong),
        "once" => Ok(MotionMode::Once),
        other => Err(err(format!("unknown mode {other:?} (expected loop, ping_pong or once)"))),
    }
}

fn layer(l: &str) -> Result<Layer, JsValue> {
    match l {
        "known" => Ok(Layer::Known),
        "unknown" => Ok(Layer::Unknown),
        other => Err(err(format!("unknown layer {other:?} (expected known or unknown)"))),
    }
}

/// Most telemetry rows kept over a whole run, all robots together (about 100 MB).
pub const TELEMETRY_ROW_BUDGET: f64 = 1.0e6;

/// Telemetry at every step for a few robots, thinner for crowds and long runs
/// (memory), never more than [`TELEMETRY_ROW_BUDGET`] rows in a run.
fn telemetry_every(sc: &crate::formats::scenario::Scenario) -> u32 {
    let n = sc.file.robots.len().max(1) as f64;
    let base: f64 = if n <= 10.0 {
        1.0
    } else if n <= 100.0 {
        5.0
    } else {
        25.0
    };
    let steps = (sc.file.sim.duration_s / sc.file.sim.dt).ceil();
    base.max((steps * n / TELEMETRY_ROW_BUDGET).ceil()).min(f64::from(u32::MAX)) as u32
}

/// The playground: editor + world + drawing buffers.
#[wasm_bindgen]
pub struct Playground {
    editor: Editor,
    world: World,
    robots_buf: Vec<f64>,
    scan_buf: Vec<f64>,
    dyn_buf: Vec<f64>,
    in_stroke: bool,
    stale: bool,
}

#[wasm_bindgen]
impl Playground {
    /// Opens the default preset (the paper's simulation 1).
    #[wasm_bindgen(constructor)]
    pub fn new() -> Result<Playground, JsValue> {
        let sc = presets::load(presets::DEFAULT_PRESET).map_err(err)?;
        let editor = Editor::new(sc);
        let world = editor.build_world();
        let mut pg = Playground {
            editor,
            world,
            robots_buf: Vec::new(),
            scan_buf: Vec::new(),
            dyn_buf: Vec::new(),
            in_stroke: false,
            stale: false,
        };
        pg.rebuild();
        Ok(pg)
    }

    fn rebuild(&mut self) {
        self.stale = false;
        // Maps and paths the edit left alone are reused (big maps stay responsive).
        self.world = World::rebuilt(self.editor.scenario(), &self.world);
        self.world.telemetry_every = telemetry_every(self.editor.scenario());
    }

    fn done(&mut self, r: Result<(), String>) -> Result<(), JsValue> {
        r.map_err(err)?;
        self.rebuild();
        Ok(())
    }

    // ----- loading and saving -----

    /// Opens a preset by name (undoable).
    pub fn load_preset(&mut self, name: &str) -> Result<(), JsValue> {
        let sc = presets::load(name).map_err(err)?;
        let r = self.editor.load(sc);
        self.done(r)
    }

    /// Opens scenario JSON (as exported); on error the scene is kept.
    pub fn load_json(&mut self, text: &str) -> Result<(), JsValue> {
        let sc = share::from_json(text).map_err(|e| err(format!("this file is not a valid scene: {e}")))?;
        let r = self.editor.load(sc);
        self.done(r)
    }

    /// Opens a link fragment (`v1.…`, with or without `#`); on error the scene is kept.
    pub fn load_link(&mut self, link: &str) -> Result<(), JsValue> {
        let sc = share::decode(link).map_err(err)?;
        let r = self.editor.load(sc);
        self.done(r)
    }

    /// Replaces the map by a ROS map_server map (YAML text and its PGM image);
    /// returns JSON {free, occupied, unknown, unknown_as_free, yaw} about the map.
    pub fn load_ros_map(
        &mut self,
        yaml_text: &str,
        yaml_name: &str,
        image: &[u8],
        unknown_as_free: bool,
    ) -> Result<String, JsValue> {
        let opts = crate::formats::ros::RosMapOptions { unknown_as_free };
        let m = crate::formats::ros::load_ros_map(yaml_text, yaml_name, image, opts).map_err(err)?;
        let summary = serde_json::json!({
            "free": m.free_cells, "occupied": m.occupied_cells, "unknown": m.unknown_cells,
            "unknown_as_free": unknown_as_free, "yaw": m.yaw,
        })
        .to_string();
        let name = yaml_name.trim_end_matches(".yaml").trim_end_matches(".yml").to_string();
        let r = self.editor.replace_map(m.grid, &name);
        self.done(r)?;
        Ok(summary)
    }

    /// Replaces the map by a Moving AI `.map` at `resolution` m per cell.
    pub fn load_movingai(&mut self, text: &str, name: &str, resolution: f64) -> Result<(), JsValue> {
        let g = crate::formats::movingai::parse_map(text, resolution, DVec2::ZERO)
            .map_err(|e| err(format!("{name}: {e}")))?;
        let r = self.editor.replace_map(g, name.trim_end_matches(".map"));
        self.done(r)
    }

    /// The scene as a link fragment (no `#`).
    pub fn link(&self) -> String {
        share::encode(self.editor.scenario())
    }

    /// Links up to this length are comfortable to share.
    pub fn comfortable_link_chars() -> usize {
        share::COMFORTABLE_LINK_CHARS
    }

    /// The scene as self-contained scenario JSON (for export).
    pub fn to_json(&self) -> String {
        self.editor.scenario().to_json()
    }

    /// The scene without its map rows, as JSON (name, robots, obstacles, params, sim, map size).
    pub fn scene_info(&self) -> String {
        let sc = self.editor.scenario();
        let mut v = serde_json::to_value(&sc.file).unwrap_or_default();
        if let Some(o) = v.as_object_mut() {
            let g = &sc.known;
            o.insert(
                "map".into(),
                serde_json::json!({"width": g.width(), "height": g.height(), "resolution": g.resolution(), "origin": [g.origin().x, g.origin().y]}),
            );
        }
        v.to_string()
    }

    // ----- running -----

    /// Restarts the run from the scenario.
    pub fn reset(&mut self) {
        self.rebuild();
    }

    /// Takes up to `n` steps of the scenario's fixed dt (none once the run is finished); returns the sim time.
    pub fn step(&mut self, n: u32) -> f64 {
        let sim = &self.editor.scenario().file.sim;
        let (dt, limit) = (sim.dt, sim.duration_s);
        // The same stopping rule as the native runner: a step count, and
        // nothing more once every robot has arrived.
        for _ in 0..n {
            if self.world.finished(dt, limit) {
                break;
            }
            self.world.step(dt);
        }
        self.world.time()
    }

    /// Sim time, s.
    pub fn time(&self) -> f64 {
        self.world.time()
    }

    /// Steps taken since the last reset.
    pub fn steps(&self) -> f64 {
        self.world.steps() as f64
    }

    /// The scenario's time step, s.
    pub fn dt(&self) -> f64 {
        self.editor.scenario().file.sim.dt
    }

    /// The scenario's time limit, s.
    pub fn duration(&self) -> f64 {
        self.editor.scenario().file.sim.duration_s
    }

    /// True when every robot with a plan is at its goal, or the time limit is reached.
    pub fn finished(&self) -> bool {
        let sim = &self.editor.scenario().file.sim;
        self.world.finished(sim.dt, sim.duration_s)
    }

    // ----- drawing -----

    /// Edits so far; the map layers change only when this does.
    pub fn version(&self) -> f64 {
        self.editor.version() as f64
    }

    /// Map width, cells.
    pub fn map_width(&self) -> usize {
        self.world.known().width()
    }

    /// Map height, cells.
    pub fn map_height(&self) -> usize {
        self.world.known().height()
    }

    /// Metres per cell.
    pub fn resolution(&self) -> f64 {
        self.world.known().resolution()
    }

    /// World x of the map's bottom-left corner.
    pub fn origin_x(&self) -> f64 {
        self.world.known().origin().x
    }

    /// World y of the map's bottom-left corner.
    pub fn origin_y(&self) -> f64 {
        self.world.known().origin().y
    }

    /// One byte per cell, row 0 = bottom: bit 0 known wall, bit 1 unknown
    /// obstacle, bit 2 inflation band (a copy; fetch it when `version` moves).
    pub fn map_layers(&self) -> Vec<u8> {
        let (k, t, f) = (self.world.known().cells(), self.world.truth().cells(), self.world.inflated().cells());
        k.iter()
            .zip(t)
            .zip(f)
            .map(|((&k, &t), &f)| u8::from(k) | (u8::from(t && !k) << 1) | (u8::from(f) << 2))
            .collect()
    }

    /// Number of robots.
    pub fn robot_count(&self) -> usize {
        self.world.robots.len()
    }

    /// Per robot, [`ROBOT_STRIDE`] numbers: x, y, theta, v, w, ref_x, ref_y,
    /// k, d, cost, reached, held, goal_x, goal_y, cross_track, start_x,
    /// start_y, start_theta, controller (0 adaptive, 1 conventional, 2 goal
    /// attracted), has_path. A view: invalid after the next call.
    pub fn robots(&mut self) -> Float64Array {
        self.robots_buf.clear();
        for r in &self.world.robots {
            let c = match r.controller {
                ControllerKind::Adaptive => 0.0,
                ControllerKind::Conventional => 1.0,
                ControllerKind::GoalAttracted => 2.0,
            };
            self.robots_buf.extend_from_slice(&[
                r.pose.position.x,
                r.pose.position.y,
                r.pose.theta,
                r.cmd.v,
                r.cmd.w,
                r.ref_state.position.x,
                r.ref_state.position.y,
                r.adaptation.k,
                r.adaptation.d,
                r.adaptation.cost,
                f64::from(u8::from(r.reached)),
                f64::from(u8::from(r.held)),
                r.goal.x,
                r.goal.y,
                r.ref_state.cross_track,
                r.start.position.x,
                r.start.position.y,
                r.start.theta,
                c,
                f64::from(u8::from(r.path.is_some())),
            ]);
        }
        // SAFETY: the view is over a Vec the handle keeps; it is documented as
        // invalid after the next call, which is the only way wasm memory moves.
        unsafe { Float64Array::view(&self.robots_buf) }
    }

    /// The LiDAR ray angles relative to the heading (a copy).
    pub fn ray_angles(&self) -> Vec<f64> {
        crate::sim::lidar::scan_angles(self.world.params.sensing.scan)
    }

    /// Latest ranges, `ray_angles().length` per robot (Infinity = no hit
    /// within the envelope, NaN = not scanned yet). A view: invalid after the next call.
    pub fn scans(&mut self) -> Float64Array {
        let n = crate::sim::lidar::scan_angles(self.world.params.sensing.scan).len();
        self.scan_buf.clear();
        for r in &self.world.robots {
            if r.scan.ranges.len() == n {
                self.scan_buf.extend_from_slice(&r.scan.ranges);
            } else {
                self.scan_buf.extend(std::iter::repeat_n(f64::NAN, n));
            }
        }
        // SAFETY: as in `robots`.
        unsafe { Float64Array::view(&self.scan_buf) }
    }

    /// Robot `i`'s planned path as x0, y0, x1, y1, … (a copy; empty without a plan).
    pub fn path(&self, i: usize) -> Vec<f64> {
        self.world
            .robots
            .get(i)
            .and_then(|r| r.path.as_ref())
            .map(|p| p.points().iter().flat_map(|q| [q.x, q.y]).collect())
            .unwrap_or_default()
    }

    /// Dynamic obstacles now: x, y, radius each. A view: invalid after the next call.
    pub fn dynamic(&mut self) -> Float64Array {
        let t = self.world.time();
        self.dyn_buf.clear();
        for d in &self.world.dynamic {
            let p = d.position(t);
            self.dyn_buf.extend_from_slice(&[p.x, p.y, d.radius]);
        }
        // SAFETY: as in `robots`.
        unsafe { Float64Array::view(&self.dyn_buf) }
    }

    /// Telemetry rows of robot `i` from row `from`: t, v, w, k, d, j, cross_track each (a copy).
    pub fn telemetry(&self, i: usize, from: usize) -> Vec<f64> {
        let Some(r) = self.world.robots.get(i) else { return Vec::new() };
        r.telemetry.iter().skip(from).flat_map(|t| [t.t, t.v, t.w, t.k, t.d, t.j, t.cross_track]).collect()
    }

    /// Robot `i`'s recorded positions from telemetry row `from`: x0, y0, x1, y1, … (a copy; the page's trail).
    pub fn track(&self, i: usize, from: usize) -> Vec<f64> {
        let Some(r) = self.world.robots.get(i) else { return Vec::new() };
        r.telemetry.iter().skip(from).flat_map(|t| [t.x, t.y]).collect()
    }

    /// Number of telemetry rows of robot `i`.
    pub fn telemetry_len(&self, i: usize) -> usize {
        self.world.robots.get(i).map_or(0, |r| r.telemetry.len())
    }

    /// All telemetry as CSV (header + one row per robot per sample).
    pub fn telemetry_csv(&self) -> String {
        let mut out = String::from(metrics::CSV_HEADER);
        out.push('\n');
        for (i, r) in self.world.robots.iter().enumerate() {
            for row in &r.telemetry {
                out.push_str(&row.csv(i));
                out.push('\n');
            }
        }
        out
    }

    /// The §7 metrics of every robot so far, as JSON.
    pub fn reports_json(&self) -> String {
        serde_json::to_string(&self.world.reports()).unwrap_or_default()
    }

    /// Robots whose goal a wall will likely hold them short of, as JSON [[index, message], ...].
    pub fn goal_warnings_json(&self) -> String {
        serde_json::to_string(&self.world.goal_warnings()).unwrap_or_else(|_| "[]".into())
    }

    /// Robots whose planning failed, as JSON [[index, message], …].
    pub fn plan_errors_json(&self) -> String {
        let v: Vec<(usize, String)> = self.world.plan_errors().into_iter().map(|(i, e)| (i, e.to_string())).collect();
        serde_json::to_string(&v).unwrap_or_default()
    }

    // ----- editing (each restarts the run) -----

    /// Starts a stroke: the edits until `end_stroke` undo as one, and
    /// painting in it rebuilds the world only at `sync` or `end_stroke`
    /// (big maps stay responsive while painting).
    pub fn begin_stroke(&mut self) {
        self.editor.begin_stroke();
        self.in_stroke = true;
    }

    /// Ends a stroke (and brings the world up to date).
    pub fn end_stroke(&mut self) {
        self.editor.end_stroke();
        self.in_stroke = false;
        self.sync();
    }

    /// Rebuilds the world if painting left it behind the scene; true if it did.
    pub fn sync(&mut self) -> bool {
        let stale = self.stale;
        if stale {
            self.rebuild();
        }
        stale
    }

    fn painted(&mut self, n: usize) {
        if n > 0 {
            if self.in_stroke {
                self.stale = true;
            } else {
                self.rebuild();
            }
        }
    }

    /// Paints (`blocked` true) or erases cells on layer "known" or "unknown"; returns cells changed
    /// (in a stroke the world catches up at `sync` / `end_stroke`).
    pub fn paint(
        &mut self,
        layer_name: &str,
        x: f64,
        y: f64,
        radius_cells: f64,
        blocked: bool,
    ) -> Result<usize, JsValue> {
        let n = self.editor.paint(layer(layer_name)?, x, y, radius_cells, blocked).map_err(err)?;
        self.painted(n);
        Ok(n)
    }

    /// Erases both layers under the brush; returns cells changed.
    pub fn erase(&mut self, x: f64, y: f64, radius_cells: f64) -> Result<usize, JsValue> {
        let n = self.editor.erase(x, y, radius_cells).map_err(err)?;
        self.painted(n);
        Ok(n)
    }

    /// Moves robot `i`'s start.
    pub fn set_robot_start(&mut self, i: f64, x: f64, y: f64) -> Result<(), JsValue> {
        let i = index(i, "index")?;
        let r = self.editor.set_robot_start(i, x, y);
        self.done(r)
    }

    /// Sets robot `i`'s start heading, rad.
    pub fn set_robot_heading(&mut self, i: f64, theta: f64) -> Result<(), JsValue> {
        let i = index(i, "index")?;
        let r = self.editor.set_robot_heading(i, theta);
        self.done(r)
    }

    /// Moves robot `i`'s goal.
    pub fn set_robot_goal(&mut self, i: f64, x: f64, y: f64) -> Result<(), JsValue> {
        let i = index(i, "index")?;
        let r = self.editor.set_robot_goal(i, x, y);
        self.done(r)
    }

    /// Adds a robot; returns its index.
    pub fn add_robot(&mut self, x: f64, y: f64, theta: f64, gx: f64, gy: f64, kind: &str) -> Result<usize, JsValue> {
        let i = self.editor.add_robot([x, y, theta], [gx, gy], controller(kind)?).map_err(err)?;
        self.rebuild();
        Ok(i)
    }

    /// Removes robot `i`.
    pub fn remove_robot(&mut self, i: f64) -> Result<(), JsValue> {
        let i = index(i, "index")?;
        let r = self.editor.remove_robot(i);
        self.done(r)
    }

    /// Sets the controller of robot `which`, or of all robots when `which` is -1.
    pub fn set_controller(&mut self, which: f64, kind: &str) -> Result<(), JsValue> {
        let k = controller(kind)?;
        let which = if which == -1.0 { None } else { Some(index(which, "robot")?) };
        let r = self.editor.set_controller(which, k);
        self.done(r)
    }

    /// Adds a dynamic obstacle at (x, y); returns its index.
    pub fn add_dynamic(&mut self, x: f64, y: f64, radius: f64, speed: f64, mode_name: &str) -> Result<usize, JsValue> {
        let i = self.editor.add_dynamic(x, y, radius, speed, mode(mode_name)?).map_err(err)?;
        self.rebuild();
        Ok(i)
    }

    /// Appends a waypoint to obstacle `i`'s route.
    pub fn add_waypoint(&mut self, i: f64, x: f64, y: f64) -> Result<(), JsValue> {
        let i = index(i, "index")?;
        let r = self.editor.add_waypoint(i, x, y);
        self.done(r)
    }

    /// Moves waypoint `j` of obstacle `i`.
    pub fn move_waypoint(&mut self, i: f64, j: f64, x: f64, y: f64) -> Result<(), JsValue> {
        let i = index(i, "index")?;
        let j = index(j, "waypoint")?;
        let r = self.editor.move_waypoint(i, j, x, y);
        self.done(r)
    }

    /// Sets obstacle `i`'s radius, speed, mode and start delay.
    pub fn set_dynamic(&mut self, i: f64, radius: f64, speed: f64, mode_name: &str, delay: f64) -> Result<(), JsValue> {
        let i = index(i, "index")?;
        let m = mode(mode_name)?;
        let r = self.editor.set_dynamic(i, radius, speed, m, delay);
        self.done(r)
    }

    /// Removes dynamic obstacle `i`.
    pub fn remove_dynamic(&mut self, i: f64) -> Result<(), JsValue> {
        let i = index(i, "index")?;
        let r = self.editor.remove_dynamic(i);
        self.done(r)
    }

    /// Resizes the map, cells.
    pub fn resize(&mut self, width: f64, height: f64) -> Result<(), JsValue> {
        let r = self.editor.resize(index(width, "width")?, index(height, "height")?);
        self.done(r)
    }

    /// Clears walls and unknown obstacles.
    pub fn clear_map(&mut self) -> Result<(), JsValue> {
        let r = self.editor.clear_map();
        self.done(r)
    }

    /// Checks a parameter value without applying it.
    pub fn check_param(&self, name: &str, value: f64) -> Result<(), JsValue> {
        self.editor.check_param(name, value).map_err(err)
    }

    /// Checks step, time limit and seed against the whole scene, changing nothing.
    pub fn check_sim(&self, seed: f64, duration_s: f64, dt: f64) -> Result<(), JsValue> {
        let seed = whole_seed(seed)?;
        self.editor.check_sim(seed, duration_s, dt).map_err(err)
    }

    /// Sets a parameter (validated).
    pub fn set_param(&mut self, name: &str, value: f64) -> Result<(), JsValue> {
        let r = self.editor.set_param(name, value);
        self.done(r)
    }

    /// Current value of a parameter.
    pub fn param(&self, name: &str) -> Option<f64> {
        self.editor.scenario().file.params.get(name)
    }

    /// Sets the LiDAR layout: "paper7" or "full360".
    pub fn set_scan(&mut self, kind: &str) -> Result<(), JsValue> {
        let k = match kind {
            "paper7" => ScanKind::Paper7,
            "full360" => ScanKind::Full360,
            other => return Err(err(format!("unknown scan {other:?} (expected paper7 or full360)"))),
        };
        let r = self.editor.set_scan(k);
        self.done(r)
    }

    /// Restores model.md's defaults.
    pub fn reset_params(&mut self) -> Result<(), JsValue> {
        let r = self.editor.reset_params();
        self.done(r)
    }

    /// Sets seed, duration (s) and dt (s).
    pub fn set_sim(&mut self, seed: f64, duration_s: f64, dt: f64) -> Result<(), JsValue> {
        let seed = whole_seed(seed)?;
        let r = self.editor.set_sim(seed, duration_s, dt);
        self.done(r)
    }

    /// Undoes the last edit; false when there is none.
    pub fn undo(&mut self) -> bool {
        let ok = self.editor.undo();
        if ok {
            self.rebuild();
        }
        ok
    }

    /// Redoes; false when there is nothing to redo.
    pub fn redo(&mut self) -> bool {
        let ok = self.editor.redo();
        if ok {
            self.rebuild();
        }
        ok
    }

    /// Undo steps available.
    pub fn undo_len(&self) -> usize {
        self.editor.undo_len()
    }

    /// Redo steps available.
    pub fn redo_len(&self) -> usize {
        self.editor.redo_len()
    }
}

/// A seed from JavaScript: a whole number that a JS number holds exactly.
fn whole_seed(seed: f64) -> Result<u64, JsValue> {
    if seed.is_finite() && seed >= 0.0 && seed.fract() == 0.0 && seed <= 9_007_199_254_740_991.0 {
        Ok(seed as u64)
    } else {
        Err(err(format!("sim.seed: {seed} must be a whole number from 0 to 2^53 - 1")))
    }
}

/// An index or count from JavaScript: a whole number 0 or more (wasm-bindgen
/// would turn NaN, undefined or -1 into 0 or 4294967295 silently).
fn index(v: f64, what: &str) -> Result<usize, JsValue> {
    if v.is_finite() && v >= 0.0 && v.fract() == 0.0 && v <= u32::MAX as f64 {
        Ok(v as usize)
    } else {
        Err(err(format!("{what} {v}: must be a whole number 0 or more")))
    }
}
