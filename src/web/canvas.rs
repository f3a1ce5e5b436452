//! The handle's view: the canvas it draws on, the camera, the interaction
//! state the drawing shows, hit-testing of the handles, and the plots.

use super::convert::{self, err, from_js, index, to_js};
use super::handle::Playground;
use super::painter::{context, replay, CanvasMeasure, Painter};
use crate::view::frame::{Frame, Widths};
use crate::view::info::SelectionInfo;
use crate::view::keys;
use crate::view::palette::LAYER_BADGES;
use crate::view::pick::{self, Pick};
use crate::view::plots::{self, PlotRequest};
use crate::view::ui::{Placing, Selection, SelectionKind};
use glam::DVec2;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

/// The view: the canvas, camera, interaction state the drawing shows, hit-testing.
#[wasm_bindgen]
impl Playground {
    /// Draws on `canvas` from now on (sized to its CSS box, the map fitted).
    pub fn attach_canvas(&mut self, canvas: HtmlCanvasElement) -> Result<(), JsValue> {
        self.painter = Some(Painter::new(canvas)?);
        self.resize_view();
        self.fit_view();
        Ok(())
    }

    /// Sizes the canvas to its CSS box times the device pixel ratio (after a
    /// layout or zoom change); refits the map unless the user moved the view.
    pub fn resize_view(&mut self) {
        if let Some(r) = self.painter.as_mut() {
            r.resize(&mut self.cam);
            if !self.cam.user_moved {
                self.fit_view();
            }
        }
    }

    /// Fits the whole map in the canvas, above the legend.
    pub fn fit_view(&mut self) {
        let g = self.world.known();
        // In the split layout the map fits one half (both views share the camera).
        let full = self.cam.css_w;
        if self.split() {
            self.cam.css_w = full / 2.0;
        }
        self.cam.fit(g.origin(), g.extent());
        self.cam.css_w = full;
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
        let compare = super::compare_mode::compare_view(&self.twin, self.editor.scenario());
        let r = self.painter.as_mut().ok_or_else(|| err("render: no canvas (call attach_canvas first)"))?;
        r.render(&self.world, compare, &self.cam, &self.ui, self.epoch, raster, force)
    }

    /// How many stall rings the last frame drew (one per stalled robot; for the page tests).
    pub fn stall_rings_drawn(&self) -> f64 {
        self.painter.as_ref().map_or(0.0, |r| f64::from(r.frame().stall_rings))
    }

    /// How many stuck squares the last frame drew (one per stuck robot; for the page tests).
    pub fn stuck_marks_drawn(&self) -> f64 {
        self.painter.as_ref().map_or(0.0, |r| f64::from(r.frame().stuck_marks))
    }

    /// How many layer badges the last frame drew (one per robot the layer is acting on; for the page tests).
    pub fn layer_badges_drawn(&self) -> f64 {
        self.painter.as_ref().map_or(0.0, |r| f64::from(r.frame().layer_badges))
    }

    /// The layer badges' legend: [[state name, CSS colour], ...], in drawing order.
    pub fn layer_legend(&self) -> Vec<js_sys::Array> {
        LAYER_BADGES
            .iter()
            .map(|(s, c)| js_sys::Array::of2(&JsValue::from_str(s.name()), &JsValue::from_str(c)))
            .collect()
    }

    /// What the layer beyond the paper is doing with each robot now, by index
    /// ("following", "waiting", "replanning" or "yielding").
    pub fn layer_states(&self) -> Vec<String> {
        let (p, t) = (&self.world.params, self.world.time());
        self.world.robots.iter().map(|r| r.layer_state(p, t).name().to_string()).collect()
    }

    /// Draws the plot `request` asks for on `canvas`, sized to it: `{plot, robot, width, height, dpr}`, a
    /// name of `plot_list`, the robot (left out: the axes only), CSS px and device px each (the plots, PNGs).
    pub fn draw_plot(&self, canvas: HtmlCanvasElement, request: JsValue) -> Result<(), JsValue> {
        let (ctx, req) = (context(&canvas)?, from_js::<PlotRequest>(request, "plot request")?);
        let f = self.plot(&req, &ctx)?;
        // Resized only when the size moves (the frame paints every pixel of it).
        let (dw, dh) = req.device_size();
        if (canvas.width(), canvas.height()) != (dw, dh) {
            canvas.set_width(dw);
            canvas.set_height(dh);
        }
        replay(&ctx, &f, |_| None)
    }

    /// The plot `request` asks for (as `draw_plot`, at dpr 1) as an SVG document, its text measured on `canvas`.
    pub fn plot_svg(&self, canvas: HtmlCanvasElement, request: JsValue) -> Result<String, JsValue> {
        let req = PlotRequest { dpr: 1.0, ..from_js(request, "plot request")? };
        Ok(crate::view::svg::write(&self.plot(&req, &context(&canvas)?)?, req.size(), 1.0))
    }

    /// The frame of plot `req`, its text measured on `ctx`.
    fn plot(&self, req: &PlotRequest, ctx: &web_sys::CanvasRenderingContext2d) -> Result<Frame, JsValue> {
        let names = super::compare_mode::compare_view(&self.twin, self.editor.scenario()).map(|c| c.names);
        let (mut f, runs) = (Frame::default(), [&self.world].into_iter().chain(&self.twin).collect::<Vec<_>>());
        plots::build_for(&mut f, req, &runs, names, &CanvasMeasure { ctx, known: &Widths::default() }).map_err(err)?;
        Ok(f)
    }

    /// Leaves the stall rings out of the frames drawn from now on, or puts them back (test
    /// builds only: the page test counts the rings' strokes against the same frame without them).
    #[cfg(feature = "test-hooks")]
    pub fn hide_stall_rings(&mut self, hide: bool) {
        if let Some(r) = self.painter.as_mut() {
            r.hide_stall_rings = hide;
        }
    }

    /// How many times the map raster was built (it moves with map edits only).
    pub fn raster_builds(&self) -> f64 {
        self.painter.as_ref().map_or(0.0, |r| r.raster_builds() as f64)
    }

    /// Sets the editing tool: "select", "wall", "unknown", "erase", "robot" or "dynamic".
    pub fn set_tool(&mut self, tool: JsValue) -> Result<(), JsValue> {
        self.ui.tool = convert::tool(tool)?;
        Ok(())
    }

    /// The editing tool's name (the UI state lives here only).
    pub fn tool(&self) -> String {
        self.ui.tool.name().to_string()
    }

    /// The brush radius, cells.
    pub fn brush(&self) -> f64 {
        self.ui.brush
    }

    /// The robot the plots and the "selected" forces follow: the selected robot, else robot 0.
    pub fn focus_robot(&self) -> Option<u32> {
        self.ui.force_focus(self.world.robots.len()).map(|i| i as u32)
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
    /// {kind: "robot", index, color, controller, start, goal, plan_error, stalled, stuck, stalls, replans} or
    /// {kind: "dynamic", index, radius, speed, mode, start_delay_s, waypoints}.
    pub fn selection(&self) -> Result<JsValue, JsValue> {
        to_js(&self.ui.selected.and_then(|s| SelectionInfo::of(s, &self.editor.scenario().file, &self.world)))
    }

    /// The handle under canvas point (sx, sy), CSS px, or `null`:
    /// {kind: "heading" | "goal" | "start", robot}, {kind: "waypoint", obstacle, waypoint}, {kind: "dynamic", obstacle}
    /// or {kind: "blob", gx, gy} (a red cell, select tool only).
    pub fn hit_test(&self, sx: f64, sy: f64) -> Result<JsValue, JsValue> {
        to_js(&pick::pick(&self.world, &self.cam, &self.ui, DVec2::new(sx, sy)))
    }

    /// Drags handle `hit` (as `hit_test` gave it) to canvas point (sx, sy), CSS px: moves
    /// a start, a goal, a route point or a blob of unknown cells, or turns a start heading towards the point.
    pub fn drag_handle(&mut self, hit: JsValue, sx: f64, sy: f64) -> Result<(), JsValue> {
        let hit: Pick = from_js(hit, "handle")?;
        let w = self.cam.to_world(DVec2::new(sx, sy));
        if !w.is_finite() {
            return Err(err(format!("drag: ({sx}, {sy}) is not a canvas point")));
        }
        self.move_handle(hit, w)
    }

    /// Moves the handle the keyboard has focused one cell along arrow (dx, dy)
    /// (y up; five cells with `big`; a heading turns); returns it in words.
    pub fn key_move(&mut self, dx: f64, dy: f64, big: bool) -> Result<String, JsValue> {
        let h = self.ui.keyboard.ok_or_else(|| err("keys: no handle has the keyboard's focus (Tab to one)"))?;
        let sign = |v: f64| {
            if v > 0.0 {
                1.0
            } else if v < 0.0 {
                -1.0
            } else {
                0.0
            }
        }; // NaN: 0
        let (dx, dy) = (sign(dx), sign(dy));
        let file = &self.editor.scenario().file;
        let to = keys::arrow_target_written(file, &self.world, h, dx, dy, big);
        let to = to.ok_or_else(|| err("keys: the handle is gone"))?;
        self.move_handle(h, to)?;
        Ok(keys::describe(&self.world, h))
    }

    /// Gives the keyboard's focus to the next handle of the canvas (the one
    /// before with `forward` false) and selects its robot or obstacle;
    /// returns it in words, or null past the last (the focus leaves the canvas).
    pub fn key_focus(&mut self, forward: bool) -> Option<String> {
        self.ui.keyboard = keys::step(&self.world, self.ui.keyboard, forward);
        let h = self.ui.keyboard?;
        self.ui.selected = keys::owner(h);
        Some(keys::describe(&self.world, h))
    }

    /// True while a handle has the keyboard's focus.
    pub fn has_key_handle(&self) -> bool {
        self.ui.keyboard.is_some()
    }

    /// Lets go of the keyboard's handle (Escape, or the focus left the canvas).
    pub fn key_release(&mut self) {
        self.ui.keyboard = None;
    }

    /// Moves handle `hit` to world point `w`, m (see [`Playground::drag_handle`]).
    fn move_handle(&mut self, hit: Pick, w: DVec2) -> Result<(), JsValue> {
        let r = match hit {
            Pick::Start { robot } => self.editor.set_robot_start(robot, w.x, w.y),
            Pick::Goal { robot } => self.editor.set_robot_goal(robot, w.x, w.y),
            Pick::Heading { robot } => match self.editor.scenario().file.robots.get(robot) {
                Some(r) => {
                    let theta = libm::atan2(w.y - r.start[1], w.x - r.start[0]);
                    self.editor.set_robot_heading(robot, theta)
                }
                None => Err(format!(
                    "robot {robot}: no such robot (there are {})",
                    self.editor.scenario().file.robots.len()
                )),
            },
            Pick::Waypoint { obstacle, waypoint } => self.editor.move_waypoint(obstacle, waypoint, w.x, w.y),
            Pick::Dynamic { obstacle } => {
                Err(format!("dynamic obstacle {obstacle}: it moves along its route; drag its route points"))
            }
            Pick::Blob { gx, gy } => return self.drag_blob((gx, gy), w),
        };
        self.done(r)
    }

    /// Moves the blob picked at cell `at` by whole cells to follow world
    /// point `w` (a stroke keeps the blob picked at its first move, so the
    /// drag is one undo step); rebuilds the world when it moved.
    fn drag_blob(&mut self, at: (i64, i64), w: DVec2) -> Result<(), JsValue> {
        let kept = self.blob.take().filter(|(cell, _)| *cell == at);
        let mut drag = match kept {
            Some((_, d)) => d,
            None => {
                let c = self.editor.scenario().known.cell_center(at.0, at.1);
                self.editor
                    .pick_blob(c.x, c.y)
                    .map_err(err)?
                    .ok_or_else(|| err(format!("blob: cell ({}, {}) holds no unknown obstacle to drag", at.0, at.1)))?
            }
        };
        let (px, py) = self.editor.scenario().known.cell_of(w);
        let moved = self.editor.move_blob(&mut drag, px.saturating_sub(at.0), py.saturating_sub(at.1));
        if self.in_stroke {
            self.blob = Some((at, drag));
        }
        if moved.map_err(err)? {
            self.rebuild();
        }
        Ok(())
    }

    /// The unknown (red) cells of the scene: `{cells, min: [gx, gy], max: [gx, gy]}`
    /// (their count and bounding box, cells), or `null` when there are none.
    pub fn unknown_extent(&self) -> Result<JsValue, JsValue> {
        use crate::edit::blob::{bounds, cell_list, unknown_cells};
        let red = cell_list(&unknown_cells(self.editor.scenario()));
        let ext =
            bounds(&red).map(|(lo, hi)| convert::CellExtent { cells: red.len(), min: [lo.0, lo.1], max: [hi.0, hi.1] });
        to_js(&ext)
    }

    /// True when canvas point (sx, sy), CSS px, is on the last route point of dynamic obstacle `i`.
    pub fn near_route_end(&self, i: f64, sx: f64, sy: f64) -> bool {
        index(i, "obstacle").is_ok_and(|i| pick::near_route_end(&self.world, &self.cam, i, DVec2::new(sx, sy)))
    }
}
