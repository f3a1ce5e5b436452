//! The wasm-bindgen layer: one handle, [`Playground`], owning the editor,
//! the world, the view (camera, interaction state, trails) and the painter
//! that draws on the page's canvas. Structured values cross as typed
//! JavaScript values (see [`super::convert`]); numeric series (paths,
//! telemetry, poses) as typed-array copies. No simulation here.

use super::convert::{self, err, to_js, MapInfo, SceneInfo};
use super::painter::Painter;
use crate::edit::blob::BlobDrag;
use crate::edit::editor::Editor;
use crate::formats::presets;
use crate::sim::metrics::{self, telemetry};
use crate::sim::params::PARAM_TABLE;
use crate::sim::timeline::{all_finished, Timeline};
use crate::sim::world::World;
use crate::view::palette::robot_color as color_of;
use crate::view::plots::PLOTS;
use crate::view::{run_data, Camera, Ui};
use wasm_bindgen::prelude::*;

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

/// The parameter table: [{name, label, min, max, min_exclusive, group, note, off}], in panel
/// order; `off` is the value that switches a parameter beyond the paper off (null for the paper's own).
#[wasm_bindgen]
pub fn param_table() -> Result<JsValue, JsValue> {
    to_js(&PARAM_TABLE.iter().map(convert::ParamRow::new).collect::<Vec<_>>())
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

/// The page's names, colours and legend swatches ([`crate::view::names::Vocabulary`]).
#[wasm_bindgen]
pub fn vocabulary() -> Result<JsValue, JsValue> {
    to_js(&crate::view::names::vocabulary())
}

/// The page's plots, in order: [[name, title], ...] (see `Playground::draw_plot`).
#[wasm_bindgen]
pub fn plot_list() -> Vec<js_sys::Array> {
    PLOTS.iter().map(|p| js_sys::Array::of2(&p.name().into(), &p.title().into())).collect()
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

/// The playground: editor, world, view and painter.
#[wasm_bindgen]
pub struct Playground {
    pub(super) editor: Editor,
    pub(super) world: World,
    pub(super) in_stroke: bool,
    pub(super) stale: bool,
    /// The blob being dragged in this stroke, with the cell it was picked at.
    pub(super) blob: Option<((i64, i64), BlobDrag)>,
    /// The editor's map version the world was built from (keys the map raster).
    pub(super) world_map_version: u64,
    /// Counts the worlds built (a new world restarts the trails).
    pub(super) epoch: u64,
    pub(super) cam: Camera,
    pub(super) ui: Ui,
    pub(super) painter: Option<Painter>,
    /// Compare mode's second run (None when compare is off).
    pub(super) twin: Option<World>,
    /// The run's history (both runs in compare mode): lockstep steps and snapshots.
    pub(super) timeline: Timeline,
    pub(super) lessons: crate::lesson::session::Session,
}

/// The runs stepped together: the world, then the twin if there is one.
pub(super) fn runs<'a>(world: &'a mut World, twin: &'a mut Option<World>) -> Vec<&'a mut World> {
    std::iter::once(world).chain(twin.as_mut()).collect()
}

#[wasm_bindgen]
impl Playground {
    /// Opens the default preset (the paper's simulation 1).
    #[wasm_bindgen(constructor)]
    pub fn new() -> Result<Playground, JsValue> {
        let sc = presets::load(presets::DEFAULT_PRESET).map_err(err)?;
        let editor = Editor::new(sc);
        let mut world = editor.build_world();
        // Made again, with the scene's dt and duration, by `rebuild` below.
        let timeline = Timeline::new(&mut [&mut world], 1.0, 1.0);
        let mut pg = Playground {
            editor,
            world,
            in_stroke: false,
            stale: false,
            blob: None,
            world_map_version: 0,
            epoch: 0,
            cam: Camera::default(),
            ui: Ui::default(),
            painter: None,
            twin: None,
            timeline,
            lessons: Default::default(),
        };
        pg.rebuild();
        Ok(pg)
    }

    pub(super) fn rebuild(&mut self) {
        self.stale = false;
        // Maps and paths the edit left alone are reused (big maps stay responsive).
        let sc = self.editor.scenario();
        let world = World::rebuilt(&sc.world_spec(), &self.world);
        // Compare mode: both runs from the one scene, every controller replaced.
        let (mut world, mut twin) = match sc.file.compare {
            Some(c) => (world.clone().with_controller(c.controllers[0]), Some(world.with_controller(c.controllers[1]))),
            None => (world, None),
        };
        // The rows go into the memory the last run's rows grew (see World::reuse_telemetry).
        world.reuse_telemetry(&mut self.world);
        if let (Some(t), Some(old)) = (twin.as_mut(), self.twin.as_mut()) {
            t.reuse_telemetry(old);
        }
        (self.world, self.twin) = (world, twin);
        let runs_n = 1 + usize::from(sc.file.compare.is_some());
        let every = telemetry::every(sc.file.robots.len(), runs_n, (sc.file.sim.duration_s / sc.file.sim.dt).ceil());
        self.world.telemetry_every = every;
        if let Some(t) = self.twin.as_mut() {
            t.telemetry_every = every;
        }
        self.timeline =
            Timeline::new(&mut runs(&mut self.world, &mut self.twin), sc.file.sim.dt, sc.file.sim.duration_s);
        self.world_map_version = self.editor.map_version();
        self.epoch += 1;
        self.ui.keep_valid_selection(self.world.robots.len(), self.world.dynamic.len());
    }

    pub(super) fn done(&mut self, r: Result<(), String>) -> Result<(), JsValue> {
        r.map_err(err)?;
        self.rebuild();
        Ok(())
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
        poses_of(&self.world)
    }

    /// Takes up to `n` steps of the scenario's fixed dt (none once the run is finished); returns the sim time.
    /// In compare mode both runs step in lockstep, each stopping as it would alone.
    pub fn step(&mut self, n: u32) -> f64 {
        // The same stopping rule as the native runner: a step count, and
        // nothing more once every robot has arrived.
        self.timeline.step(&mut runs(&mut self.world, &mut self.twin), u64::from(n));
        self.time()
    }

    /// Sim time, s (of the run that went furthest, in compare mode).
    pub fn time(&self) -> f64 {
        self.twin.as_ref().map_or(self.world.time(), |t| t.time().max(self.world.time()))
    }

    /// Steps taken since the last reset (lockstep steps in compare mode).
    pub fn steps(&self) -> f64 {
        self.timeline.at() as f64
    }

    /// The scenario's time step, s.
    pub fn dt(&self) -> f64 {
        self.editor.scenario().file.sim.dt
    }

    /// The scenario's time limit, s.
    pub fn duration(&self) -> f64 {
        self.editor.scenario().file.sim.duration_s
    }

    /// True when every robot with a plan is at its goal, or the time limit is reached (in both runs, in compare mode).
    pub fn finished(&self) -> bool {
        let sim = &self.editor.scenario().file.sim;
        all_finished(std::iter::once(&self.world).chain(&self.twin), sim.dt, sim.duration_s)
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
        crate::view::map_layers(&self.world)
    }

    /// The legend's lines for this scene: [{swatch, label}] ([`crate::view::names::legend`]).
    pub fn legend(&self) -> Result<JsValue, JsValue> {
        to_js(&crate::view::names::legend(&self.world.params))
    }

    /// Number of robots.
    pub fn robot_count(&self) -> usize {
        self.world.robots.len()
    }

    /// The robots stalled now, by index: stopped by something the planner did not know, replanning
    /// (`stall.stalled`, until they move again; robots at their goal are left out).
    pub fn stalled_robots(&self) -> Vec<u32> {
        (0u32..).zip(&self.world.robots).filter(|(_, r)| r.stall.stalled && !r.reached).map(|(i, _)| i).collect()
    }

    /// The robots stuck now, by index, whatever holds them: not at their goal,
    /// without progress along their path for more than
    /// `metrics::STUCK_NO_PROGRESS_S` or turning in place for more than
    /// `metrics::STUCK_TURNING_S` (`Robot::stuck`; the canvas squares them).
    pub fn stuck_robots(&self) -> Vec<u32> {
        let t = self.world.time();
        (0u32..).zip(&self.world.robots).filter(|(_, r)| r.stuck(t)).map(|(i, _)| i).collect()
    }

    /// The thresholds of [`Playground::stuck_robots`], s: [no progress, turning in place].
    pub fn stuck_thresholds(&self) -> Vec<f64> {
        vec![metrics::STUCK_NO_PROGRESS_S, metrics::STUCK_TURNING_S]
    }

    /// The LiDAR ray angles relative to the heading (a copy).
    pub fn ray_angles(&self) -> Vec<f64> {
        crate::sim::lidar::scan_angles(self.world.params.sensing.scan)
    }

    /// Robot `i`'s planned path as x0, y0, x1, y1, … (a copy; empty without a plan).
    pub fn path(&self, i: f64) -> Result<Vec<f64>, JsValue> {
        let r = robot_of(&self.world, i)?;
        Ok(r.path.as_ref().map(|p| p.points().iter().flat_map(|q| [q.x, q.y]).collect()).unwrap_or_default())
    }

    /// Robot `i`'s recorded positions from telemetry row `from`: x0, y0, x1, y1, … (a copy).
    pub fn track(&self, i: f64, from: f64) -> Result<Vec<f64>, JsValue> {
        let (r, from) = (robot_of(&self.world, i)?, convert::index(from, "from")?);
        Ok(r.telemetry.iter().skip(from).flat_map(|t| [t.x, t.y]).collect())
    }

    /// Number of telemetry rows of robot `i`.
    pub fn telemetry_len(&self, i: f64) -> Result<usize, JsValue> {
        Ok(robot_of(&self.world, i)?.telemetry.len())
    }

    /// All telemetry as CSV (header + one row per robot per sample).
    pub fn telemetry_csv(&self) -> String {
        telemetry::csv(self.world.robots.iter().map(|r| &r.telemetry[..]))
    }

    /// The §7 metrics of every robot so far, with the gains in use now:
    /// [{id, controller, reached_goal, …, final_pose, k, d}].
    pub fn reports(&self) -> Result<JsValue, JsValue> {
        reports_of(&self.world)
    }

    /// Robots whose goal a wall will likely hold them short of: [{robot, message}].
    pub fn goal_warnings(&self) -> Result<JsValue, JsValue> {
        to_js(&run_data::goal_warnings(&self.world))
    }

    /// Robots whose planning failed: [{robot, message}].
    pub fn plan_errors(&self) -> Result<JsValue, JsValue> {
        to_js(&run_data::plan_errors(&self.world))
    }
}

/// Robot `i` of `w`, `i` as JavaScript sends it: a whole number below the number of robots
/// (wasm-bindgen would wrap -1 to 4294967295 in a `u32` and say nothing).
pub(super) fn robot_of(w: &World, i: f64) -> Result<&crate::sim::world::Robot, JsValue> {
    let k = convert::index(i, "robot")?;
    w.robots.get(k).ok_or_else(|| err(format!("robot {k}: no such robot (there are {})", w.robots.len())))
}

/// Every robot's pose in `w`: x, y, theta per robot.
pub(super) fn poses_of(w: &World) -> Vec<f64> {
    w.robots.iter().flat_map(|r| [r.pose.position.x, r.pose.position.y, r.pose.theta]).collect()
}

/// The §7 metrics of every robot of `w`, with the gains in use now.
pub(super) fn reports_of(w: &World) -> Result<JsValue, JsValue> {
    to_js(&convert::MetricsRow::rows(w))
}
