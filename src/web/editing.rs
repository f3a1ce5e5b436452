//! The handle's edits: each goes through the [`crate::edit::editor::Editor`]
//! (validated, undoable) and restarts the run on a rebuilt world.

use super::convert::{self, err, index, to_js, whole_seed};
use super::handle::Playground;
use wasm_bindgen::prelude::*;

/// Editing (each restarts the run).
#[wasm_bindgen]
impl Playground {
    /// Starts a stroke: the edits until `end_stroke` undo as one, and
    /// painting in it rebuilds the world only at `sync` or `end_stroke`
    /// (big maps stay responsive while painting).
    pub fn begin_stroke(&mut self) {
        self.editor.begin_stroke();
        self.in_stroke = true;
        self.blob = None;
    }

    /// Ends a stroke (and brings the world up to date).
    pub fn end_stroke(&mut self) {
        self.editor.end_stroke();
        self.in_stroke = false;
        self.blob = None;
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

    /// Sets robot `i`'s start heading, rad: finite and at most
    /// [`crate::formats::scenario::MAX_HEADING_RAD`] in size, as in scenario
    /// files (the editor checks it before it wraps the angle).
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

    /// Sets the path planner: "jps" or "astar".
    pub fn set_planner(&mut self, kind: JsValue) -> Result<(), JsValue> {
        let r = self.editor.set_planner(convert::planner(kind)?);
        self.done(r)
    }

    /// Restores model.md's defaults.
    pub fn reset_params(&mut self) -> Result<(), JsValue> {
        let r = self.editor.reset_params();
        self.done(r)
    }

    /// Switches every parameter beyond the paper to its default (true) or
    /// off (false: the paper's controller), as one undoable edit.
    pub fn set_beyond_paper(&mut self, on: bool) -> Result<(), JsValue> {
        let r = self.editor.set_beyond_paper(on);
        self.done(r)
    }

    /// Whether the parameters beyond the paper are all on (true: at the
    /// defaults of the scene's version), all off (false) or mixed (undefined).
    pub fn beyond_paper(&self) -> Option<bool> {
        let f = &self.editor.scenario().file;
        f.params.beyond_paper_for(f.defaults)
    }

    /// The default value of every parameter in the scene's version of the
    /// defaults (what a reset puts back, and what the scene replays with), as
    /// one flat object (as in scenario files); [`super::handle::param_defaults`]
    /// gives this build's, and so does this for a version the build does not
    /// know (as [`Playground::beyond_paper`] reads it; loading refuses one).
    pub fn scene_param_defaults(&self) -> Result<JsValue, JsValue> {
        let version = self.editor.scenario().file.defaults;
        to_js(&crate::sim::params::Params::defaults(version).unwrap_or_default())
    }

    /// The scene's version of the defaults and this build's:
    /// {scene, current, changes}, `changes` a line for each version after the
    /// scene's (empty when the scene has this build's defaults).
    pub fn defaults_versions(&self) -> Result<JsValue, JsValue> {
        let (scene, current) = self.editor.defaults_versions();
        to_js(&convert::DefaultsInfo { scene, current, changes: crate::sim::defaults::changes_since(scene) })
    }

    /// Moves the scene to this build's defaults, keeping the parameters it
    /// changed and everything else (one undoable edit; the run restarts);
    /// false when it has them already.
    pub fn upgrade_defaults(&mut self) -> Result<bool, JsValue> {
        let changed = self.editor.upgrade_defaults().map_err(err)?;
        if changed {
            self.rebuild();
        }
        Ok(changed)
    }

    /// Sets seed, duration (s) and dt (s).
    pub fn set_sim(&mut self, seed: f64, duration_s: f64, dt: f64) -> Result<(), JsValue> {
        let seed = whole_seed(seed)?;
        let r = self.editor.set_sim(seed, duration_s, dt);
        self.done(r)
    }

    /// Undoes the last edit; false when there is none.
    pub fn undo(&mut self) -> bool {
        // A blob picked before no longer matches the scene.
        self.blob = None;
        let ok = self.editor.undo();
        if ok {
            self.rebuild();
        }
        ok
    }

    /// Redoes; false when there is nothing to redo.
    pub fn redo(&mut self) -> bool {
        // A blob picked before no longer matches the scene.
        self.blob = None;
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
