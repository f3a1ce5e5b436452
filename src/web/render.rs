//! Draws the scene on the page's canvas through web-sys: the map raster
//! (built once per map change, kept on an offscreen canvas as `ImageData`,
//! drawn scaled each frame with smoothing off), then every layer batched
//! into a few paths, one per layer and colour, so that a crowd of robots
//! costs a few fills. The layers, colours and legend are those of the page.

mod compare;
pub use compare::CompareView;

use super::convert::{err, Tool};
use super::view::{self, corners, detailed, heading_handle, start_handles_shown, Camera, Trails, Ui};
use crate::sim::lidar::scan_angles;
use crate::sim::obstacles::MotionMode;
use crate::sim::world::{LayerState, Robot, World};
use glam::DVec2;
use std::f64::consts::{FRAC_1_SQRT_2, TAU};
use wasm_bindgen::{Clamped, JsCast, JsValue};
use web_sys::{CanvasRenderingContext2d as Ctx, HtmlCanvasElement, ImageData};

/// Robot colours, by index modulo their number.
pub const PALETTE: [&str; 8] = ["#2f6fdf", "#1e9e6a", "#e07b16", "#9b59b6", "#d6336c", "#0f9fb5", "#7d6b12", "#546de5"];

/// The colour of robot `i`.
pub fn robot_color(i: usize) -> &'static str {
    PALETTE[i % PALETTE.len()]
}

const BG: &str = "#dfe4ea";
const FREE: [u8; 3] = [251, 252, 253];
const WALL: [u8; 3] = [43, 52, 64];
const UNKNOWN: [u8; 3] = [217, 83, 79];
const INFLATE: [u8; 3] = [246, 221, 170];
const MAP_EDGE: &str = "#9aa6b5";
const HIT: &str = "#e0452b";
const MISS: &str = "rgba(80, 170, 90, 0.55)";
const ENVELOPE: &str = "rgba(70, 120, 200, 0.55)";
const ZONE: &str = "rgba(240, 160, 48, 0.9)";
const ZONE_FILL: &str = "rgba(240, 160, 48, 0.08)";
const DYN: &str = "#8e44ad";
const DYN_FILL: &str = "rgba(142, 68, 173, 0.55)";
const ROUTE: &str = "rgba(142, 68, 173, 0.5)";
const ROUTE_SELECTED: &str = "rgba(142, 68, 173, 0.95)";
const HELD: &str = "#e0452b";
/// The stall ring: amber, on a dark-amber outline that keeps it visible on light floor and the inflation band.
const STALL: &str = "#ffb000";
const STALL_EDGE: &str = "rgba(122, 74, 0, 0.85)";
/// The square round a stuck robot (see [`crate::sim::world::Robot::stuck`]) and its dark edge.
const STUCK: &str = "#e4007c";
const STUCK_EDGE: &str = "rgba(80, 0, 44, 0.85)";
/// The stuck square's half-side, in footprints (outside the stall ring's largest radius).
pub const STUCK_SQUARE: f64 = 2.0;
/// The badge of what the layer beyond the paper is doing with a robot
/// ([`LayerState`]): waiting, replanning, yielding.
pub const LAYER_BADGES: [(LayerState, &str); 3] =
    [(LayerState::Waiting, "#8a8f98"), (LayerState::Replanning, "#1f77ff"), (LayerState::Yielding, "#00a6a6")];
/// The stall ring's radius pulses between these multiples of the footprint.
pub const STALL_RING_MIN: f64 = 1.3;
/// See [`STALL_RING_MIN`].
pub const STALL_RING_MAX: f64 = 1.8;
/// Period of the stall ring's pulse, s of sim time (so a frame at a given time always looks the same).
pub const STALL_PULSE_S: f64 = 1.2;
const INK: &str = "#111";
const TEXT: &str = "#1d2733";
const WHITE: &str = "#fff";

/// The map raster's key: the world's map version and the inflation radius (its band).
pub type RasterKey = (u64, u64);

/// Everything a frame depends on; an unchanged key means nothing to redraw.
#[derive(Clone, Debug, PartialEq)]
struct FrameKey {
    steps: u64,
    epoch: u64,
    ui: Ui,
    camera: Camera,
    canvas: (u32, u32),
    raster: RasterKey,
    /// Compare mode: the second run's steps and the layout.
    compare: Option<(u64, crate::formats::scenario::CompareLayout)>,
}

/// The canvas, its 2-D context and the offscreen map raster.
pub struct Renderer {
    canvas: HtmlCanvasElement,
    ctx: Ctx,
    map: HtmlCanvasElement,
    map_ctx: Ctx,
    raster: Option<RasterKey>,
    raster_builds: u64,
    last: Option<FrameKey>,
    stall_rings: u32,
    /// How many stuck squares the last frame drew (both views' in compare's split layout).
    stuck_marks: std::cell::Cell<u32>,
    /// How many layer badges the last frame drew.
    layer_badges: std::cell::Cell<u32>,
    /// Leaves the stall rings out (test builds set it, to count the rings' strokes
    /// against the same frame without them).
    pub hide_stall_rings: bool,
    /// How many robots' forces the last frame drew (see [`super::forces`]).
    forces_drawn: std::cell::Cell<u32>,
    /// The force legend's fixed part, drawn offscreen.
    force_legend: super::forces::LegendCache,
    /// True while compare mode's run names take the view's top-left corner.
    labelled: std::cell::Cell<bool>,
    /// The trails drawn behind the robots.
    pub trails: Trails,
    /// The trails of compare mode's second run.
    pub twin_trails: Trails,
}

pub(super) fn context(c: &HtmlCanvasElement) -> Result<Ctx, JsValue> {
    c.get_context("2d")?
        .ok_or_else(|| err("the canvas has no 2-D context"))?
        .dyn_into::<Ctx>()
        .map_err(|_| err("the canvas's 2-D context is not a CanvasRenderingContext2D"))
}

/// Adds a circle as a sub-path (no line from the previous point).
pub(super) fn circle(ctx: &Ctx, p: DVec2, r: f64) {
    let r = r.max(0.0);
    ctx.move_to(p.x + r, p.y);
    let _ = ctx.arc(p.x, p.y, r, 0.0, TAU);
}

/// Adds a square of half-side `h` centred on `p` as a sub-path.
fn square(ctx: &Ctx, p: DVec2, h: f64) {
    ctx.rect(p.x - h, p.y - h, 2.0 * h, 2.0 * h);
}

/// Adds a diamond (a square turned 45 degrees) of half-side `h` centred on `p`.
fn diamond(ctx: &Ctx, p: DVec2, h: f64) {
    let d = h / FRAC_1_SQRT_2;
    ctx.move_to(p.x, p.y - d);
    ctx.line_to(p.x + d, p.y);
    ctx.line_to(p.x, p.y + d);
    ctx.line_to(p.x - d, p.y);
    ctx.close_path();
}

/// Adds a polyline of world points as a sub-path.
fn polyline(ctx: &Ctx, cam: &Camera, pts: impl IntoIterator<Item = DVec2>, closed: bool) {
    let mut first = true;
    for p in pts {
        let s = cam.to_screen(p);
        if first {
            ctx.move_to(s.x, s.y);
            first = false;
        } else {
            ctx.line_to(s.x, s.y);
        }
    }
    if closed && !first {
        ctx.close_path();
    }
}

fn dash(ctx: &Ctx, segments: &[f64]) {
    let a: js_sys::Array = segments.iter().map(|&x| JsValue::from_f64(x)).collect();
    let _ = ctx.set_line_dash(&a);
}

pub(super) fn stroke(ctx: &Ctx, color: &str, width: f64) {
    ctx.set_stroke_style_str(color);
    ctx.set_line_width(width);
    ctx.stroke();
}

pub(super) fn fill(ctx: &Ctx, color: &str) {
    ctx.set_fill_style_str(color);
    ctx.fill();
}

/// Starts a path of each robot's heading: a line `len` px from its centre.
pub(super) fn headings<'a>(ctx: &Ctx, cam: &Camera, robots: impl Iterator<Item = &'a Robot>, len: f64) {
    ctx.begin_path();
    for r in robots {
        let s = cam.to_screen(r.pose.position);
        ctx.move_to(s.x, s.y);
        ctx.line_to(s.x + libm::cos(r.pose.theta) * len, s.y - libm::sin(r.pose.theta) * len);
    }
}

/// The robots of colour `c` among `robots`, with their indices.
fn of_color(robots: &[Robot], c: usize) -> impl Iterator<Item = (usize, &Robot)> {
    robots.iter().enumerate().skip(c).step_by(PALETTE.len())
}

/// The stall ring's radius, px, for a footprint of `footprint_px` at sim time `t`: from
/// [`STALL_RING_MIN`] to [`STALL_RING_MAX`] times the footprint (drawn at least 3.5 px, as the
/// bodies are), and clear of the body by 3 to 7 px when zoomed far out.
pub fn stall_ring_radius(footprint_px: f64, t: f64) -> f64 {
    let pulse = 0.5 - 0.5 * libm::cos(TAU * t / STALL_PULSE_S);
    let body = footprint_px.max(3.5);
    (body * (STALL_RING_MIN + (STALL_RING_MAX - STALL_RING_MIN) * pulse)).max(body + 3.0 + 4.0 * pulse)
}

/// The RGBA pixels of the map: image rows from the top, grid rows from the bottom.
fn raster_pixels(world: &World) -> Vec<u8> {
    let (known, truth, inflated) = (world.known(), world.truth(), world.inflated());
    let (w, h) = (known.width(), known.height());
    let (k, t, f) = (known.cells(), truth.cells(), inflated.cells());
    let mut px = vec![255u8; w * h * 4];
    for gy in 0..h {
        let row = (h - 1 - gy) * w;
        for gx in 0..w {
            let c = gy * w + gx;
            let rgb = if k[c] {
                WALL
            } else if t.get(c).copied().unwrap_or(false) {
                UNKNOWN
            } else if f.get(c).copied().unwrap_or(false) {
                INFLATE
            } else {
                FREE
            };
            let o = (row + gx) * 4;
            px[o..o + 3].copy_from_slice(&rgb);
        }
    }
    px
}

/// Strokes a `mark` at every point `at` gives, once a pass of (colour, width): one
/// path a pass whatever the number of marks; returns how many marks a pass drew.
fn outline_marks<I: Iterator<Item = DVec2>>(
    ctx: &Ctx,
    passes: &[(&str, f64)],
    at: impl Fn() -> I,
    mark: impl Fn(DVec2),
) -> u32 {
    let mut n = 0;
    for &(color, width) in passes {
        ctx.begin_path();
        n = 0;
        for p in at() {
            mark(p);
            n += 1;
        }
        stroke(ctx, color, width);
    }
    n
}

impl Renderer {
    /// A renderer drawing on `canvas`.
    pub fn new(canvas: HtmlCanvasElement) -> Result<Renderer, JsValue> {
        let ctx = context(&canvas)?;
        let doc = web_sys::window()
            .and_then(|w| w.document())
            .ok_or_else(|| err("the canvas can only be drawn in a page (no document)"))?;
        let map =
            doc.create_element("canvas")?.dyn_into::<HtmlCanvasElement>().map_err(|_| err("no offscreen canvas"))?;
        let map_ctx = context(&map)?;
        Ok(Renderer {
            canvas,
            ctx,
            map,
            map_ctx,
            raster: None,
            raster_builds: 0,
            last: None,
            stall_rings: 0,
            stuck_marks: std::cell::Cell::new(0),
            layer_badges: std::cell::Cell::new(0),
            hide_stall_rings: false,
            forces_drawn: std::cell::Cell::new(0),
            force_legend: super::forces::LegendCache::new(&doc)?,
            labelled: std::cell::Cell::new(false),
            trails: Trails::default(),
            twin_trails: Trails::default(),
        })
    }

    /// Sizes the canvas's backing store to its CSS box times the device pixel ratio; updates `cam`.
    pub fn resize(&mut self, cam: &mut Camera) {
        let dpr =
            web_sys::window().map(|w| w.device_pixel_ratio()).filter(|d| d.is_finite() && *d > 0.0).unwrap_or(1.0);
        let r = self.canvas.get_bounding_client_rect();
        let (w, h) = (r.width().max(0.0), r.height().max(0.0));
        self.canvas.set_width((w * dpr).round().max(1.0) as u32);
        self.canvas.set_height((h * dpr).round().max(1.0) as u32);
        cam.dpr = dpr;
        cam.css_w = f64::from(self.canvas.width()) / dpr;
        cam.css_h = f64::from(self.canvas.height()) / dpr;
        self.last = None;
    }

    /// Rebuilds the map raster if `key` moved since the last one.
    fn update_raster(&mut self, world: &World, key: RasterKey) -> Result<(), JsValue> {
        if self.raster == Some(key) {
            return Ok(());
        }
        let (w, h) = (world.known().width() as u32, world.known().height() as u32);
        let px = raster_pixels(world);
        let img = ImageData::new_with_u8_clamped_array_and_sh(Clamped(&px), w, h)?;
        self.map.set_width(w);
        self.map.set_height(h);
        self.map_ctx.put_image_data(&img, 0.0, 0.0)?;
        self.raster = Some(key);
        self.raster_builds += 1;
        Ok(())
    }

    /// How many stall rings the last frame drew.
    pub fn stall_rings(&self) -> u32 {
        self.stall_rings
    }

    /// How many stuck squares the last frame drew.
    pub fn stuck_marks(&self) -> u32 {
        self.stuck_marks.get()
    }

    /// How many layer badges the last frame drew (one view).
    pub fn layer_badges(&self) -> u32 {
        self.layer_badges.get()
    }

    /// How many robots' forces the last frame drew.
    pub fn forces_drawn(&self) -> u32 {
        self.forces_drawn.get()
    }

    /// How many times the map raster was built so far (it moves only with the map).
    pub fn raster_builds(&self) -> u64 {
        self.raster_builds
    }

    /// Draws a frame if anything it shows changed (or `force`); true if it drew.
    /// `epoch` changes with every new world, `raster` with the map; `compare`
    /// is compare mode's second run and layout (None when off).
    #[allow(clippy::too_many_arguments)]
    pub fn render(
        &mut self,
        world: &World,
        compare: Option<CompareView>,
        cam: &Camera,
        ui: &Ui,
        epoch: u64,
        raster: RasterKey,
        force: bool,
    ) -> Result<bool, JsValue> {
        let key = FrameKey {
            steps: world.steps(),
            epoch,
            ui: ui.clone(),
            camera: cam.clone(),
            canvas: (self.canvas.width(), self.canvas.height()),
            raster,
            compare: compare.as_ref().map(|c| (c.twin.steps(), c.layout)),
        };
        if !force && self.last.as_ref() == Some(&key) {
            return Ok(false);
        }
        self.update_raster(world, raster)?;
        self.trails.update(world, epoch);
        self.stuck_marks.set(0);
        self.stall_rings = match compare {
            Some(c) => self.draw_compare(world, &c, cam, ui, epoch)?,
            None => self.draw(world, cam, ui, 0.0)?,
        };
        self.last = Some(key);
        Ok(true)
    }

    /// Draws a frame, `ox` CSS px from the canvas's left edge; returns how many stall rings it drew.
    fn draw(&self, world: &World, cam: &Camera, ui: &Ui, ox: f64) -> Result<u32, JsValue> {
        let ctx = &self.ctx;
        // Lines, marks and text scale with the presentation zoom (1 but in the presenter view);
        // the offset `ox` is in the page's CSS px.
        let device_ox = ox * cam.dpr;
        let cam = &cam.drawing();
        ctx.set_transform(cam.dpr, 0.0, 0.0, cam.dpr, device_ox, 0.0)?;
        ctx.set_global_alpha(1.0);
        dash(ctx, &[]);
        ctx.set_fill_style_str(BG);
        ctx.fill_rect(0.0, 0.0, cam.css_w, cam.css_h);
        // The map raster, scaled, pixels kept sharp.
        let g = world.known();
        let ext = g.extent();
        let top_left = cam.to_screen(DVec2::new(g.origin().x, g.origin().y + ext.y));
        let (mw, mh) = (ext.x * cam.scale, ext.y * cam.scale);
        ctx.set_image_smoothing_enabled(false);
        ctx.draw_image_with_html_canvas_element_and_dw_and_dh(&self.map, top_left.x, top_left.y, mw, mh)?;
        ctx.set_stroke_style_str(MAP_EDGE);
        ctx.set_line_width(1.0);
        ctx.stroke_rect(top_left.x, top_left.y, mw, mh);

        self.draw_dynamic(world, cam, ui);
        let n = world.robots.len();
        if n > view::CROWD {
            self.draw_crowd(world, cam, ui);
        }
        self.draw_detailed(world, cam, ui)?;
        let rings = self.draw_stalls(world, cam);
        self.draw_stuck(world, cam);
        self.draw_layer_badges(world, cam);
        self.draw_tool(world, cam, ui);
        self.forces_drawn.set(super::forces::draw(ctx, &self.force_legend, world, cam, ui, self.labelled.get())?);
        self.draw_scale_bar(cam)?;
        Ok(rings)
    }

    /// A pulsing amber ring round every stalled robot (not yet at its goal),
    /// its radius from the sim time; two paths whatever the number of robots.
    fn draw_stalls(&self, world: &World, cam: &Camera) -> u32 {
        let ctx = &self.ctx;
        let stalled = || world.robots.iter().filter(|r| r.stall.stalled && !r.reached);
        if self.hide_stall_rings || stalled().next().is_none() {
            return 0;
        }
        let radius = stall_ring_radius(world.params.robot.footprint_radius * cam.scale, world.time());
        // Level of detail: a big crowd's rings are one hairline each (thick strokes cost
        // most of a software-rendered frame).
        let passes: &[(&str, f64)] =
            if view::thin_lines(world.robots.len()) { &[(STALL, 1.0)] } else { &[(STALL_EDGE, 4.5), (STALL, 2.5)] };
        outline_marks(ctx, passes, || stalled().map(|r| cam.to_screen(r.pose.position)), |at| circle(ctx, at, radius))
    }

    /// A magenta square round every robot that is stuck now, whatever holds
    /// it (no progress along its path, or turning in place, for too long:
    /// [`crate::sim::world::Robot::stuck`]); steady, so that it reads apart
    /// from the stall ring's pulse. Two paths whatever the number of robots
    /// (one in a big crowd).
    fn draw_stuck(&self, world: &World, cam: &Camera) {
        let ctx = &self.ctx;
        let t = world.time();
        let stuck = || world.robots.iter().filter(|r| r.stuck(t));
        if stuck().next().is_none() {
            return;
        }
        let body = (world.params.robot.footprint_radius * cam.scale).max(3.5);
        let half = (body * STUCK_SQUARE).max(body + 8.0);
        let passes: &[(&str, f64)] =
            if view::thin_lines(world.robots.len()) { &[(STUCK, 1.0)] } else { &[(STUCK_EDGE, 4.0), (STUCK, 2.0)] };
        let n =
            outline_marks(ctx, passes, || stuck().map(|r| cam.to_screen(r.pose.position)), |at| square(ctx, at, half));
        self.stuck_marks.set(self.stuck_marks.get() + n);
    }

    /// A small dot at every robot's upper right in the colour of what the
    /// layer beyond the paper is doing with it ([`LAYER_BADGES`]; none while it
    /// simply follows its path): one path per state, whatever the number of robots.
    fn draw_layer_badges(&self, world: &World, cam: &Camera) {
        let ctx = &self.ctx;
        let (t, p) = (world.time(), &world.params);
        let body = (p.robot.footprint_radius * cam.scale).max(3.5);
        let (offset, radius) = (DVec2::new(body * 0.9, -body * 0.9), (body * 0.35).clamp(2.5, 6.0));
        let mut drawn = 0;
        for (state, color) in LAYER_BADGES {
            let mut any = false;
            for r in world.robots.iter().filter(|r| r.layer_state(p, t) == state) {
                if !any {
                    ctx.begin_path();
                    any = true;
                }
                circle(ctx, cam.to_screen(r.pose.position) + offset, radius);
                drawn += 1;
            }
            if any {
                fill(ctx, color);
            }
        }
        self.layer_badges.set(drawn);
    }

    /// Routes (dashed), route points, and the discs where they are now.
    fn draw_dynamic(&self, world: &World, cam: &Camera, ui: &Ui) {
        let ctx = &self.ctx;
        let sel = ui.selected_dynamic();
        dash(ctx, &[5.0, 4.0]);
        for selected in [false, true] {
            ctx.begin_path();
            for (i, d) in world.dynamic.iter().enumerate() {
                if (sel == Some(i)) == selected {
                    polyline(ctx, cam, d.waypoints.iter().copied(), d.mode == MotionMode::Loop);
                }
            }
            if selected {
                stroke(ctx, ROUTE_SELECTED, 2.0);
            } else {
                stroke(ctx, ROUTE, 1.3);
            }
        }
        dash(ctx, &[]);
        for first in [true, false] {
            ctx.begin_path();
            for d in &world.dynamic {
                let pts = d.waypoints.iter().enumerate().filter(|(j, _)| (*j == 0) == first);
                for (_, w) in pts {
                    square(ctx, cam.to_screen(*w), 3.5);
                }
            }
            fill(ctx, if first { DYN } else { WHITE });
            stroke(ctx, DYN, 1.3);
        }
        let t = world.time();
        ctx.begin_path();
        for d in &world.dynamic {
            circle(ctx, cam.to_screen(d.position(t)), d.radius * cam.scale);
        }
        fill(ctx, DYN_FILL);
        stroke(ctx, DYN, 1.5);
    }

    /// Rays of `robots` (those `pick` keeps): misses to the envelope, hits to the hit.
    fn draw_rays(&self, world: &World, cam: &Camera, pick: &dyn Fn(usize) -> bool, widths: (f64, f64), dots: bool) {
        let ctx = &self.ctx;
        let angles = scan_angles(world.params.sensing.scan);
        let envelope = world.params.sensing.sensing_envelope;
        let ends = |hit: bool, f: &mut dyn FnMut(DVec2, DVec2)| {
            for (i, r) in world.robots.iter().enumerate() {
                if !pick(i) || r.scan.ranges.len() != angles.len() {
                    continue;
                }
                let o = r.pose.position;
                for (a, &range) in angles.iter().zip(&r.scan.ranges) {
                    if range.is_nan() || range.is_finite() != hit {
                        continue;
                    }
                    let len = if hit { range } else { envelope };
                    let th = r.pose.theta + a;
                    f(cam.to_screen(o), cam.to_screen(o + DVec2::new(libm::cos(th), libm::sin(th)) * len));
                }
            }
        };
        for hit in [false, true] {
            ctx.begin_path();
            ends(hit, &mut |a, b| {
                ctx.move_to(a.x, a.y);
                ctx.line_to(b.x, b.y);
            });
            if hit {
                stroke(ctx, HIT, widths.1);
            } else {
                stroke(ctx, MISS, widths.0);
            }
        }
        if dots {
            ctx.begin_path();
            ends(true, &mut |_, b| circle(ctx, b, 2.2));
            fill(ctx, HIT);
        }
    }

    /// Every robot but the selected one, in the light crowd style.
    fn draw_crowd(&self, world: &World, cam: &Camera, ui: &Ui) {
        let ctx = &self.ctx;
        let robots = &world.robots;
        let n = robots.len();
        let skip = ui.selected_robot();
        let others = |i: usize| skip != Some(i);
        let body = (world.params.robot.footprint_radius * cam.scale).max(3.0);
        // Level of detail: hairlines for a big crowd.
        let w = |width: f64| if view::thin_lines(n) { 1.0 } else { width };
        // Level of detail: above `PATHS_UP_TO` robots, only the selected robot's path.
        let paths = n <= view::PATHS_UP_TO;
        for (c, &col) in PALETTE.iter().enumerate() {
            ctx.begin_path();
            for (i, r) in of_color(robots, c) {
                if let (true, true, Some(p)) = (paths, others(i), r.path.as_ref()) {
                    polyline(ctx, cam, corners(p.points()), false);
                }
            }
            ctx.set_global_alpha(0.4);
            stroke(ctx, col, w(1.3));
            ctx.begin_path();
            for (i, _) in of_color(robots, c) {
                if others(i) {
                    polyline(ctx, cam, self.trails.points.get(i).into_iter().flatten().copied(), false);
                }
            }
            ctx.set_global_alpha(0.35);
            stroke(ctx, col, w(1.3));
            ctx.set_global_alpha(1.0);
            ctx.begin_path();
            for (i, r) in of_color(robots, c) {
                if others(i) {
                    circle(ctx, cam.to_screen(r.goal), 4.0);
                }
            }
            stroke(ctx, col, w(1.5));
        }
        if n <= view::RAYS_UP_TO {
            self.draw_rays(world, cam, &others, (0.7, 1.1), false);
        }
        for (c, &col) in PALETTE.iter().enumerate() {
            ctx.begin_path();
            for (i, r) in of_color(robots, c) {
                if others(i) {
                    circle(ctx, cam.to_screen(r.pose.position), body);
                }
            }
            fill(ctx, col);
        }
        headings(
            ctx,
            cam,
            robots.iter().enumerate().filter(|(i, _)| others(*i)).map(|(_, r)| r),
            (body * 1.6).max(6.0),
        );
        stroke(ctx, INK, w(1.3));
        ctx.begin_path();
        for (i, r) in robots.iter().enumerate() {
            if others(i) && r.held {
                circle(ctx, cam.to_screen(r.pose.position), body);
            }
        }
        stroke(ctx, HELD, w(1.3));
    }

    /// The robots drawn in full: all of them up to [`view::CROWD`], else the selected one.
    fn draw_detailed(&self, world: &World, cam: &Camera, ui: &Ui) -> Result<(), JsValue> {
        let ctx = &self.ctx;
        let robots = &world.robots;
        let n = robots.len();
        let many = n > view::CROWD;
        let sel = ui.selected_robot();
        let show = |i: usize| detailed(n, i, ui);
        let p = &world.params;
        let fp = p.robot.footprint_radius * cam.scale;
        // Paths and trails under everything robot-related.
        for (c, &col) in PALETTE.iter().enumerate() {
            for selected in [false, true] {
                ctx.begin_path();
                let mut any = false;
                for (i, r) in of_color(robots, c) {
                    if let (true, true, Some(path)) = (show(i), (sel == Some(i)) == selected, r.path.as_ref()) {
                        polyline(ctx, cam, corners(path.points()), false);
                        any = true;
                    }
                }
                if any {
                    ctx.set_global_alpha(if selected || !many { 0.9 } else { 0.45 });
                    stroke(ctx, col, if selected { 2.5 } else { 1.8 });
                }
            }
            ctx.begin_path();
            for (i, _) in of_color(robots, c) {
                if show(i) {
                    polyline(ctx, cam, self.trails.points.get(i).into_iter().flatten().copied(), false);
                }
            }
            ctx.set_global_alpha(0.45);
            dash(ctx, &[3.0, 2.0]);
            stroke(ctx, col, 1.5);
            dash(ctx, &[]);
            ctx.set_global_alpha(1.0);
        }
        // Sensing envelope R (dashed) and security zone S.
        ctx.begin_path();
        for (_, r) in robots.iter().enumerate().filter(|(i, _)| show(*i)) {
            circle(ctx, cam.to_screen(r.pose.position), p.sensing.sensing_envelope * cam.scale);
        }
        dash(ctx, &[4.0, 4.0]);
        stroke(ctx, ENVELOPE, 1.0);
        dash(ctx, &[]);
        ctx.begin_path();
        for (_, r) in robots.iter().enumerate().filter(|(i, _)| show(*i)) {
            circle(ctx, cam.to_screen(r.pose.position), p.sensing.security_zone * cam.scale);
        }
        fill(ctx, ZONE_FILL);
        stroke(ctx, ZONE, 1.2);
        // LiDAR rays.
        self.draw_rays(world, cam, &|i| show(i), (0.8, 1.3), true);
        // Goals: a white disc ringed in the robot's colour, a dot in the middle.
        let goal_r = (p.evaluation.goal_tolerance * cam.scale).max(5.0);
        ctx.begin_path();
        for (_, r) in robots.iter().enumerate().filter(|(i, _)| show(*i)) {
            circle(ctx, cam.to_screen(r.goal), goal_r);
        }
        fill(ctx, WHITE);
        for (c, &col) in PALETTE.iter().enumerate() {
            let mine = || of_color(robots, c).filter(|(i, _)| show(*i));
            if mine().next().is_none() {
                continue;
            }
            ctx.begin_path();
            for (_, r) in mine() {
                circle(ctx, cam.to_screen(r.goal), goal_r);
            }
            stroke(ctx, col, 2.0);
            ctx.begin_path();
            for (_, r) in mine() {
                circle(ctx, cam.to_screen(r.goal), 2.0);
            }
            fill(ctx, col);
        }
        // Start ghost (dashed), the line to its heading handle, the handle.
        let handles = |i: usize| start_handles_shown(n, i, ui);
        for (c, &col) in PALETTE.iter().enumerate() {
            let mine = || of_color(robots, c).filter(|(i, _)| handles(*i));
            if mine().next().is_none() {
                continue;
            }
            ctx.begin_path();
            for (_, r) in mine() {
                circle(ctx, cam.to_screen(r.start.position), fp.max(4.0));
            }
            dash(ctx, &[3.0, 3.0]);
            stroke(ctx, col, 1.0);
            dash(ctx, &[]);
            ctx.begin_path();
            for (_, r) in mine() {
                let (a, b) =
                    (cam.to_screen(r.start.position), cam.to_screen(heading_handle(r.start.position, r.start.theta)));
                ctx.move_to(a.x, a.y);
                ctx.line_to(b.x, b.y);
            }
            ctx.stroke();
            ctx.begin_path();
            for (_, r) in mine() {
                circle(ctx, cam.to_screen(heading_handle(r.start.position, r.start.theta)), 4.0);
            }
            fill(ctx, WHITE);
            ctx.stroke();
        }
        // Reference point x_d: a diamond in the robot's colour, outlined white.
        for (c, &col) in PALETTE.iter().enumerate() {
            ctx.begin_path();
            let mut any = false;
            for (_, r) in of_color(robots, c).filter(|(i, r)| show(*i) && r.path.is_some()) {
                diamond(ctx, cam.to_screen(r.ref_state.position), 3.5);
                any = true;
            }
            if any {
                fill(ctx, col);
                stroke(ctx, WHITE, 1.0);
            }
        }
        // Bodies, their outlines (held: red, selected: dark and thick), headings.
        let body = fp.max(3.5);
        for (c, &col) in PALETTE.iter().enumerate() {
            ctx.begin_path();
            for (_, r) in of_color(robots, c).filter(|(i, _)| show(*i)) {
                circle(ctx, cam.to_screen(r.pose.position), body);
            }
            fill(ctx, col);
        }
        for (color, selected) in [(WHITE, false), (HELD, false), (INK, true), (HELD, true)] {
            ctx.begin_path();
            for (i, r) in robots.iter().enumerate().filter(|(i, _)| show(*i)) {
                let outline = if r.held {
                    HELD
                } else if sel == Some(i) {
                    INK
                } else {
                    WHITE
                };
                if outline == color && (sel == Some(i)) == selected {
                    circle(ctx, cam.to_screen(r.pose.position), body);
                }
            }
            stroke(ctx, color, if selected { 3.0 } else { 1.5 });
        }
        headings(ctx, cam, robots.iter().enumerate().filter(|(i, _)| show(*i)).map(|(_, r)| r), (fp * 1.6).max(7.0));
        stroke(ctx, INK, 2.0);
        // A tick on the robots at their goal.
        let tick = body.max(4.5);
        ctx.begin_path();
        for (_, r) in robots.iter().enumerate().filter(|(i, r)| show(*i) && r.reached) {
            let s = cam.to_screen(r.pose.position);
            ctx.move_to(s.x - 0.45 * tick, s.y);
            ctx.line_to(s.x - 0.1 * tick, s.y + 0.35 * tick);
            ctx.line_to(s.x + 0.5 * tick, s.y - 0.4 * tick);
        }
        stroke(ctx, WHITE, (tick * 0.22).max(1.5));
        // Index labels (few robots only).
        if !many {
            ctx.set_fill_style_str(TEXT);
            ctx.set_font("11px system-ui");
            ctx.set_text_align("left");
            ctx.set_text_baseline("bottom");
            let off = fp.max(4.0);
            for (i, r) in robots.iter().enumerate() {
                let s = cam.to_screen(r.pose.position);
                ctx.fill_text(&i.to_string(), s.x + off + 2.0, s.y - off)?;
            }
        }
        Ok(())
    }

    /// Tool feedback: the brush outline under the pointer, the robot being placed.
    fn draw_tool(&self, world: &World, cam: &Camera, ui: &Ui) {
        let ctx = &self.ctx;
        let brush_color = match ui.tool {
            Tool::Wall => Some("#2b3440"),
            Tool::Unknown => Some("#d9534f"),
            Tool::Erase => Some("#555"),
            _ => None,
        };
        if let (Some(color), Some(h)) = (brush_color, ui.hover) {
            ctx.begin_path();
            circle(ctx, h, ((ui.brush + 0.5) * world.known().resolution() * cam.scale).max(2.0));
            dash(ctx, &[3.0, 3.0]);
            stroke(ctx, color, 1.0);
            dash(ctx, &[]);
        }
        if let Some(pl) = ui.placing {
            let (a, b) = (cam.to_screen(pl.start), cam.to_screen(pl.goal));
            ctx.begin_path();
            ctx.move_to(a.x, a.y);
            ctx.line_to(b.x, b.y);
            dash(ctx, &[6.0, 4.0]);
            stroke(ctx, PALETTE[0], 1.5);
            dash(ctx, &[]);
            ctx.begin_path();
            circle(ctx, a, (world.params.robot.footprint_radius * cam.scale).max(4.0));
            circle(ctx, b, 6.0);
            ctx.stroke();
        }
    }

    /// A scale bar of 1, 2 or 5 times a power of ten metres, about 100 px long.
    fn draw_scale_bar(&self, cam: &Camera) -> Result<(), JsValue> {
        let ctx = &self.ctx;
        let target = 100.0 / cam.scale;
        let pow = 10f64.powi(libm::floor(libm::log10(target)) as i32);
        let len = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * pow).find(|v| *v >= target).unwrap_or(target);
        let px = len * cam.scale;
        ctx.set_fill_style_str(TEXT);
        ctx.fill_rect(cam.css_w - 20.0 - px, 16.0, px, 3.0);
        ctx.set_font("11px system-ui");
        ctx.set_text_align("right");
        ctx.set_text_baseline("top");
        let label = if len >= 1.0 { format!("{len} m") } else { format!("{len:.2} m") };
        ctx.fill_text(&label, cam.css_w - 20.0, 22.0)
    }
}
