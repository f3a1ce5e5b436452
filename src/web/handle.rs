//! The wasm-bindgen layer: one handle, [`Playground`], owning the editor,
//! the world, the view (camera, interaction state, trails) and the renderer
//! that draws on the page's canvas. Structured values cross as typed
//! JavaScript values (see [`super::convert`]); numeric series (paths,
//! telemetry, poses) as typed-array copies. No simulation here.

use super::convert::{self, err, from_js, index, to_js, whole_seed, Hit, MapInfo, SceneInfo, Selection, SelectionKind};
use super::render::{robot_color as color_of, Renderer};
use super::view::{self, Camera, Placing, Ui};
use crate::edit::editor::Editor;
use crate::formats::{presets, share};
use crate::sim::metrics;
use crate::sim::params::PARAM_TABLE;
use crate::sim::world::World;
use glam::DVec2;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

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

/// The parameter table: [{name, label, min, max, min_exclusive, group}], in panel order.
#[wasm_bindgen]
pub fn param_table() -> Result<JsValue, JsValue> {
    to_js(PARAM_TABLE)
}

/// The default value of every parameter, as one flat object (as in scenario files).
#[wasm_bindgen]
pub fn param_defaults() -> Result<JsValue, JsValue> {
    to_js(&crate::sim::params::Params::default())
}

/// The preset names, in menu order.
#[wasm_bindgen]
pub fn preset_names() -> Result<JsValue, JsValue> {
    to_js(&presets::names())
}

/// The preset opened when there is nothing else to open.
#[wasm_bindgen]
pub fn default_preset() -> String {
    presets::DEFAULT_PRESET.to_string()
}

/// The colour robot `i` is drawn in (CSS).
#[wasm_bindgen]
pub fn robot_color(i: usize) -> String {
    color_of(i).to_string()
}

/// Panics on purpose (for the page test of the panic display; test builds only).
#[cfg(feature = "test-hooks")]
#[wasm_bindgen]
pub fn panic_for_test() {
    panic!("test panic requested by the page");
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

/// The playground: editor, world, view and renderer.
#[wasm_bindgen]
pub struct Playground {
    editor: Editor,
    world: World,
    in_stroke: bool,
    stale: bool,
    /// The editor's map version the world was built from (keys the map raster).
    world_map_version: u64,
    /// Counts the worlds built (a new world restarts the trails).
    epoch: u64,
    cam: Camera,
    ui: Ui,
    renderer: Option<Renderer>,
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
            in_stroke: false,
            stale: false,
            world_map_version: 0,
            epoch: 0,
            cam: Camera::default(),
            ui: Ui::default(),
            renderer: None,
        };
        pg.rebuild();
        Ok(pg)
    }

    fn rebuild(&mut self) {
        self.stale = false;
        // Maps and paths the edit left alone are reused (big maps stay responsive).
        self.world = World::rebuilt(self.editor.scenario(), &self.world);
        self.world.telemetry_every = telemetry_every(self.editor.scenario());
        self.world_map_version = self.editor.map_version();
        self.epoch += 1;
        self.ui.keep_valid_selection(self.world.robots.len(), self.world.dynamic.len());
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
    /// returns {free, occupied, unknown, unknown_as_free, yaw} about the map.
    pub fn load_ros_map(
        &mut self,
        yaml_text: &str,
        yaml_name: &str,
        image: &[u8],
        unknown_as_free: bool,
    ) -> Result<JsValue, JsValue> {
        let opts = crate::formats::ros::RosMapOptions { unknown_as_free };
        let m = crate::formats::ros::load_ros_map(yaml_text, yaml_name, image, opts).map_err(err)?;
        let summary = to_js(&convert::RosMapSummary {
            free: m.free_cells,
            occupied: m.occupied_cells,
            unknown: m.unknown_cells,
            unknown_as_free,
            yaw: m.yaw,
        })?;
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

    /// The scene without its map cells and unknown boxes: {name, description,
    /// robots, dynamic_obstacles, unknown_obstacles (a count), params, sim,
    /// map: {width, height, resolution, origin}}.
    pub fn scene_info(&self) -> Result<JsValue, JsValue> {
        let sc = self.editor.scenario();
        let g = &sc.known;
        let map = MapInfo {
            width: g.width(),
            height: g.height(),
            resolution: g.resolution(),
            origin: [g.origin().x, g.origin().y],
        };
        to_js(&SceneInfo::new(&sc.file, map))
    }

    // ----- running -----

    /// Restarts the run from the scenario.
    pub fn reset(&mut self) {
        self.rebuild();
    }

    /// Every robot's pose now: x, y, theta per robot (a copy; runs compare with it to the bit).
    pub fn poses(&self) -> Vec<f64> {
        self.world.robots.iter().flat_map(|r| [r.pose.position.x, r.pose.position.y, r.pose.theta]).collect()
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

    /// Edits so far (undo and redo included).
    pub fn version(&self) -> f64 {
        self.editor.version() as f64
    }

    /// Edits of the map so far (cells, size, unknown obstacles); the map raster is rebuilt only when it moves.
    pub fn map_version(&self) -> f64 {
        self.editor.map_version() as f64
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
    /// obstacle, bit 2 inflation band (a copy).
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

    /// The LiDAR ray angles relative to the heading (a copy).
    pub fn ray_angles(&self) -> Vec<f64> {
        crate::sim::lidar::scan_angles(self.world.params.sensing.scan)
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

    /// Telemetry rows of robot `i` from row `from`: t, v, w, k, d, j, cross_track each (a copy).
    pub fn telemetry(&self, i: usize, from: usize) -> Vec<f64> {
        let Some(r) = self.world.robots.get(i) else { return Vec::new() };
        r.telemetry.iter().skip(from).flat_map(|t| [t.t, t.v, t.w, t.k, t.d, t.j, t.cross_track]).collect()
    }

    /// Robot `i`'s recorded positions from telemetry row `from`: x0, y0, x1, y1, … (a copy).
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

    /// The §7 metrics of every robot so far, with the gains in use now:
    /// [{id, controller, reached_goal, …, final_pose, k, d}].
    pub fn reports(&self) -> Result<JsValue, JsValue> {
        let rows: Vec<convert::MetricsRow> = self
            .world
            .reports()
            .into_iter()
            .zip(&self.world.robots)
            .map(|(report, r)| convert::MetricsRow { report, k: r.adaptation.k, d: r.adaptation.d })
            .collect();
        to_js(&rows)
    }

    /// Robots whose goal a wall will likely hold them short of: [{robot, message}].
    pub fn goal_warnings(&self) -> Result<JsValue, JsValue> {
        let v: Vec<convert::RobotMessage> = self
            .world
            .goal_warnings()
            .into_iter()
            .map(|(robot, message)| convert::RobotMessage { robot, message })
            .collect();
        to_js(&v)
    }

    /// Robots whose planning failed: [{robot, message}].
    pub fn plan_errors(&self) -> Result<JsValue, JsValue> {
        let v: Vec<convert::RobotMessage> = self
            .world
            .plan_errors()
            .into_iter()
            .map(|(robot, e)| convert::RobotMessage { robot, message: e.to_string() })
            .collect();
        to_js(&v)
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
        layer: JsValue,
        x: f64,
        y: f64,
        radius_cells: f64,
        blocked: bool,
    ) -> Result<usize, JsValue> {
        let n = self.editor.paint(convert::layer(layer)?, x, y, radius_cells, blocked).map_err(err)?;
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

    /// Adds a robot with controller `kind` ("adaptive", "conventional" or "goal_attracted"); returns its index.
    pub fn add_robot(&mut self, x: f64, y: f64, theta: f64, gx: f64, gy: f64, kind: JsValue) -> Result<usize, JsValue> {
        let i = self.editor.add_robot([x, y, theta], [gx, gy], convert::controller(kind)?).map_err(err)?;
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
    pub fn set_controller(&mut self, which: f64, kind: JsValue) -> Result<(), JsValue> {
        let k = convert::controller(kind)?;
        let which = if which == -1.0 { None } else { Some(index(which, "robot")?) };
        let r = self.editor.set_controller(which, k);
        self.done(r)
    }

    /// Adds a dynamic obstacle at (x, y) moving in `mode` ("loop", "ping_pong" or "once"); returns its index.
    pub fn add_dynamic(&mut self, x: f64, y: f64, radius: f64, speed: f64, mode: JsValue) -> Result<usize, JsValue> {
        let i = self.editor.add_dynamic(x, y, radius, speed, convert::mode(mode)?).map_err(err)?;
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
    pub fn set_dynamic(&mut self, i: f64, radius: f64, speed: f64, mode: JsValue, delay: f64) -> Result<(), JsValue> {
        let i = index(i, "index")?;
        let m = convert::mode(mode)?;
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
    pub fn set_scan(&mut self, kind: JsValue) -> Result<(), JsValue> {
        let r = self.editor.set_scan(convert::scan(kind)?);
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

/// The view: the canvas, camera, interaction state the drawing shows, hit-testing.
#[wasm_bindgen]
impl Playground {
    /// Draws on `canvas` from now on (sized to its CSS box, the map fitted).
    pub fn attach_canvas(&mut self, canvas: HtmlCanvasElement) -> Result<(), JsValue> {
        self.renderer = Some(Renderer::new(canvas)?);
        self.resize_view();
        self.fit_view();
        Ok(())
    }

    /// Sizes the canvas to its CSS box times the device pixel ratio (after a
    /// layout or zoom change); refits the map unless the user moved the view.
    pub fn resize_view(&mut self) {
        if let Some(r) = self.renderer.as_mut() {
            r.resize(&mut self.cam);
            if !self.cam.user_moved {
                self.fit_view();
            }
        }
    }

    /// Fits the whole map in the canvas, above the legend.
    pub fn fit_view(&mut self) {
        let g = self.world.known();
        self.cam.fit(g.origin(), g.extent());
    }

    /// Zooms by `factor` about the canvas point (sx, sy), CSS px (mouse wheel, pinch).
    pub fn zoom_at(&mut self, sx: f64, sy: f64, factor: f64) {
        self.cam.zoom_at(sx, sy, factor);
    }

    /// Pans by a pointer move of (dx, dy) CSS px.
    pub fn pan_by(&mut self, dx: f64, dy: f64) {
        self.cam.pan_by(dx, dy);
    }

    /// The canvas point (CSS px) of world point (x, y): [sx, sy].
    pub fn to_screen(&self, x: f64, y: f64) -> Result<JsValue, JsValue> {
        let s = self.cam.to_screen(DVec2::new(x, y));
        to_js(&[s.x, s.y])
    }

    /// The world point of canvas point (sx, sy), CSS px: [x, y].
    pub fn to_world(&self, sx: f64, sy: f64) -> Result<JsValue, JsValue> {
        let w = self.cam.to_world(DVec2::new(sx, sy));
        to_js(&[w.x, w.y])
    }

    /// CSS pixels per metre.
    pub fn view_scale(&self) -> f64 {
        self.cam.scale
    }

    /// Draws the frame if anything it shows changed since the last one (or
    /// `force`); true if it drew. Fails without a canvas.
    pub fn render(&mut self, force: bool) -> Result<bool, JsValue> {
        let raster = (self.world_map_version, self.world.params.inflation_radius().to_bits());
        let r = self.renderer.as_mut().ok_or_else(|| err("render: no canvas (call attach_canvas first)"))?;
        r.render(&self.world, &self.cam, &self.ui, self.epoch, raster, force)
    }

    /// How many times the map raster was built (it moves with map edits only).
    pub fn raster_builds(&self) -> f64 {
        self.renderer.as_ref().map_or(0.0, |r| r.raster_builds() as f64)
    }

    /// Sets the editing tool: "select", "wall", "unknown", "erase", "robot" or "dynamic".
    pub fn set_tool(&mut self, tool: JsValue) -> Result<(), JsValue> {
        self.ui.tool = convert::tool(tool)?;
        Ok(())
    }

    /// Sets the brush radius the outline shows, cells (non-finite or negative values are ignored).
    pub fn set_brush(&mut self, cells: f64) {
        if cells.is_finite() && cells >= 0.0 {
            self.ui.brush = cells;
        }
    }

    /// The pointer is at canvas point (sx, sy), CSS px (a non-finite one clears it).
    pub fn set_hover(&mut self, sx: f64, sy: f64) {
        let s = DVec2::new(sx, sy);
        self.ui.hover = s.is_finite().then_some(s);
    }

    /// The pointer left the canvas.
    pub fn clear_hover(&mut self) {
        self.ui.hover = None;
    }

    /// Shows a robot being placed from world point (ax, ay) to (bx, by).
    pub fn set_placing(&mut self, ax: f64, ay: f64, bx: f64, by: f64) {
        let (a, b) = (DVec2::new(ax, ay), DVec2::new(bx, by));
        self.ui.placing = (a.is_finite() && b.is_finite()).then_some(Placing { start: a, goal: b });
    }

    /// Stops showing the robot being placed.
    pub fn clear_placing(&mut self) {
        self.ui.placing = None;
    }

    /// Selects `{kind: "robot" | "dynamic", index}`, or nothing with `null`.
    pub fn select(&mut self, selection: JsValue) -> Result<(), JsValue> {
        if selection.is_null() || selection.is_undefined() {
            self.ui.selected = None;
            return Ok(());
        }
        let s: Selection = from_js(selection, "selection")?;
        let (n, what) = match s.kind {
            SelectionKind::Robot => (self.world.robots.len(), "robot"),
            SelectionKind::Dynamic => (self.world.dynamic.len(), "dynamic obstacle"),
        };
        if s.index >= n {
            return Err(err(format!("select: no {what} {} (there are {n})", s.index)));
        }
        self.ui.selected = Some(s);
        Ok(())
    }

    /// The selection with its details (for the selection panel), or `null`:
    /// {kind: "robot", index, color, controller, start, goal, plan_error} or
    /// {kind: "dynamic", index, radius, speed, mode, start_delay_s, waypoints}.
    pub fn selection(&self) -> Result<JsValue, JsValue> {
        let file = &self.editor.scenario().file;
        let info = self.ui.selected.and_then(|s| match s.kind {
            SelectionKind::Robot => file.robots.get(s.index).map(|r| convert::SelectionInfo::Robot {
                index: s.index,
                color: color_of(s.index),
                controller: r.controller,
                start: r.start,
                goal: r.goal,
                plan_error: self.world.robots.get(s.index).and_then(|w| w.plan_error.as_ref()).map(|e| e.to_string()),
            }),
            SelectionKind::Dynamic => file.dynamic_obstacles.get(s.index).map(|d| convert::SelectionInfo::Dynamic {
                index: s.index,
                radius: d.radius,
                speed: d.speed,
                mode: d.mode,
                start_delay_s: d.start_delay_s,
                waypoints: d.waypoints.clone(),
            }),
        });
        to_js(&info)
    }

    /// The handle under canvas point (sx, sy), CSS px, or `null`:
    /// {kind: "heading" | "goal" | "start", robot}, {kind: "waypoint", obstacle, waypoint} or {kind: "dynamic", obstacle}.
    pub fn hit_test(&self, sx: f64, sy: f64) -> Result<JsValue, JsValue> {
        to_js(&view::hit_test(&self.world, &self.cam, &self.ui, DVec2::new(sx, sy)))
    }

    /// Drags handle `hit` (as `hit_test` gave it) to canvas point (sx, sy), CSS px: moves
    /// a start, a goal or a route point, or turns a start heading towards the point.
    pub fn drag_handle(&mut self, hit: JsValue, sx: f64, sy: f64) -> Result<(), JsValue> {
        let hit: Hit = from_js(hit, "handle")?;
        let w = self.cam.to_world(DVec2::new(sx, sy));
        if !w.is_finite() {
            return Err(err(format!("drag: ({sx}, {sy}) is not a canvas point")));
        }
        let r = match hit {
            Hit::Start { robot } => self.editor.set_robot_start(robot, w.x, w.y),
            Hit::Goal { robot } => self.editor.set_robot_goal(robot, w.x, w.y),
            Hit::Heading { robot } => match self.editor.scenario().file.robots.get(robot) {
                Some(r) => {
                    let theta = libm::atan2(w.y - r.start[1], w.x - r.start[0]);
                    self.editor.set_robot_heading(robot, theta)
                }
                None => Err(format!(
                    "robot {robot}: no such robot (there are {})",
                    self.editor.scenario().file.robots.len()
                )),
            },
            Hit::Waypoint { obstacle, waypoint } => self.editor.move_waypoint(obstacle, waypoint, w.x, w.y),
            Hit::Dynamic { obstacle } => {
                Err(format!("dynamic obstacle {obstacle}: it moves along its route; drag its route points"))
            }
        };
        self.done(r)
    }

    /// True when canvas point (sx, sy), CSS px, is on the last route point of dynamic obstacle `i`.
    pub fn near_route_end(&self, i: f64, sx: f64, sy: f64) -> bool {
        index(i, "obstacle").is_ok_and(|i| view::near_route_end(&self.world, &self.cam, i, DVec2::new(sx, sy)))
    }
}
