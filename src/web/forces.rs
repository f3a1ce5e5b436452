//! The forces made visible (model.md §5.1-§5.3 at a glance): for the robots
//! whose forces are shown, arrows for the attraction U of Eq. (2), the
//! repulsion V of Eq. (4)-(5) (the sum applied, and each ray's share,
//! thinner), the command velocity v_c and the heading error e of §5.3 (an arc
//! from the heading to v_c's direction); the security zone and every ray that
//! pushes light up, and the block sector of Eq. (6) while it holds the robot.
//! A legend on the canvas gives the colours and the arrows' scale. Every
//! number comes from the core ([`ray_shares`], the robot's kept
//! [`crate::sim::controller::ForceInputs`]); nothing is re-derived here.

use super::render::{circle, context, fill, stroke};
use super::view::{Camera, Ui};
use crate::sim::controller::{ray_shares, RayShare};
use crate::sim::kinematics::heading_error;
use crate::sim::world::{Robot, World};
use glam::DVec2;
use serde::{Deserialize, Serialize};
use std::cell::Cell;
use wasm_bindgen::{JsCast, JsValue};
use web_sys::{CanvasRenderingContext2d as Ctx, HtmlCanvasElement};

/// Metres of arrow per newton of force (U, V and the rays' shares): 5 N per
/// metre, so the 2-10 N a robot meets near obstacles (the presets' 50th to 90th
/// percentiles) are 0.4-2 m long.
pub const ARROW_M_PER_N: f64 = 0.2;
/// Metres of arrow per m/s of the command velocity v_c: 0.1 m/s per 0.3 m.
pub const ARROW_M_PER_MPS: f64 = 3.0;

/// The attraction U (green: the pull towards the reference point).
pub const U_COLOR: &str = "#0a8f3c";
/// The repulsion V (magenta: the push away from what the rays see).
pub const V_COLOR: &str = "#c2185b";
/// A ray's share of V.
const SHARE_COLOR: &str = "rgba(194, 24, 91, 0.6)";
/// The command velocity v_c.
pub const VC_COLOR: &str = "#5e35b1";
/// The heading error e.
pub const E_COLOR: &str = "#ef6c00";
const E_FILL: &str = "rgba(239, 108, 0, 0.18)";
/// A ray that pushes (inside its zone).
pub const RAY_ACTIVE: &str = "#ff1744";
const ZONE_ACTIVE: &str = "rgba(240, 140, 0, 0.95)";
const ZONE_ACTIVE_FILL: &str = "rgba(240, 160, 48, 0.2)";
const HOLD_FILL: &str = "rgba(224, 69, 43, 0.35)";
const HOLD_EDGE: &str = "#e0452b";
const LEGEND_BG: &str = "rgba(255, 255, 255, 0.9)";
const LEGEND_EDGE: &str = "#d8dee6";
const TEXT: &str = "#1d2733";

/// Whose forces the canvas shows.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ForceView {
    /// None.
    Off,
    /// The selected robot's (robot 0's while no robot is selected, as the plots).
    #[default]
    Selected,
    /// Every robot's.
    All,
}

/// The robot whose forces "selected" shows: the selected robot, else robot 0 (the one the plots show).
pub fn focus(ui: &Ui, n: usize) -> Option<usize> {
    ui.selected_robot().filter(|&i| i < n).or((n > 0).then_some(0))
}

/// True when robot `i` of `n` has its forces shown.
pub fn shown(ui: &Ui, n: usize, i: usize) -> bool {
    match ui.forces {
        ForceView::Off => false,
        ForceView::Selected => focus(ui, n) == Some(i),
        ForceView::All => true,
    }
}

/// True when the robot acted in the last step (its forces are those of a step, not stale).
fn acting(world: &World, r: &Robot) -> bool {
    world.steps() > 0 && r.path.is_some() && !r.reached
}

/// The forces of one robot in its last step, for the page and its tests (all from the core).
#[derive(Clone, Debug, Serialize)]
pub struct ForceReadout {
    /// The robot's index.
    pub robot: usize,
    /// False before the first step, at the goal and without a plan (nothing acts).
    pub acting: bool,
    /// The attraction U of Eq. (2), N.
    pub attraction: [f64; 2],
    /// The repulsion V applied (low-passed when `repulsion_filter_time` is on), N.
    pub repulsion: [f64; 2],
    /// Each pushing ray's share of the step's V (before the low-pass), N.
    pub shares: Vec<ShareReadout>,
    /// The command velocity v_c, m/s.
    pub v_c: [f64; 2],
    /// The heading error e of §5.3 now, rad (0 when v_c is zero).
    pub heading_error: f64,
    /// True while Eq. (6) holds the robot.
    pub held: bool,
}

/// One ray's share of V.
#[derive(Clone, Debug, Serialize)]
pub struct ShareReadout {
    /// The ray's index in the scan.
    pub ray: usize,
    /// Its range, m.
    pub range: f64,
    /// Its share of V, N.
    pub force: [f64; 2],
}

fn xy(v: DVec2) -> [f64; 2] {
    [v.x, v.y]
}

/// The rays' shares of robot `r`'s V in its last step.
fn shares<'a>(world: &'a World, r: &'a Robot) -> impl Iterator<Item = RayShare> + 'a {
    let f = &r.forces;
    ray_shares(&world.params, f.theta, &r.scan, f.v_c, f.fade)
}

/// The heading error e between `r`'s heading and v_c now (None when v_c is zero).
fn error_now(r: &Robot) -> Option<f64> {
    (r.control.v_c != DVec2::ZERO).then(|| heading_error(r.control.v_c, r.pose.theta))
}

/// Robot `i`'s forces (None without such a robot).
pub fn readout(world: &World, i: usize) -> Option<ForceReadout> {
    let r = world.robots.get(i)?;
    let acting = acting(world, r);
    Some(ForceReadout {
        robot: i,
        acting,
        attraction: xy(r.forces.attraction),
        repulsion: xy(r.control.repulsion),
        shares: if acting {
            shares(world, r)
                .map(|s| ShareReadout { ray: s.ray, range: r.scan.ranges[s.ray], force: xy(s.total()) })
                .collect()
        } else {
            Vec::new()
        },
        v_c: xy(r.control.v_c),
        heading_error: error_now(r).unwrap_or(0.0),
        held: r.held,
    })
}

/// Adds an arrow from screen point `a` along the screen vector `d` to the
/// current path: the shaft to `shafts`' sub-paths, the head as a triangle of
/// `head` px (arrows shorter than a head get a smaller one).
fn arrow(shafts: &Ctx, heads: &mut Vec<[DVec2; 3]>, a: DVec2, d: DVec2, head: f64) {
    let len = d.length();
    if !(len.is_finite() && len > 0.5) {
        return;
    }
    let u = d / len;
    let h = head.min(len * 0.6);
    let b = a + d;
    let base = b - u * h;
    shafts.move_to(a.x, a.y);
    shafts.line_to(base.x, base.y);
    let side = DVec2::new(-u.y, u.x) * (h * 0.45);
    heads.push([b, base + side, base - side]);
}

/// Fills the arrow heads gathered by [`arrow`].
fn heads(ctx: &Ctx, heads: &[[DVec2; 3]], color: &str) {
    ctx.begin_path();
    for [a, b, c] in heads {
        ctx.move_to(a.x, a.y);
        ctx.line_to(b.x, b.y);
        ctx.line_to(c.x, c.y);
        ctx.close_path();
    }
    fill(ctx, color);
}

/// A world vector `v` (y up) in screen px (y down) at `m_per_unit` metres per unit.
fn screen_vec(cam: &Camera, v: DVec2, m_per_unit: f64) -> DVec2 {
    DVec2::new(v.x, -v.y) * (m_per_unit * cam.scale)
}

/// Picks one of a robot's vectors.
type Pick = fn(&Robot) -> DVec2;

/// Draws the forces of every robot `ui` shows (batched: a few paths per
/// layer); returns how many robots got arrows.
pub fn draw(
    ctx: &Ctx,
    cache: &LegendCache,
    world: &World,
    cam: &Camera,
    ui: &Ui,
    labelled: bool,
) -> Result<u32, JsValue> {
    let n = world.robots.len();
    let p = &world.params;
    let picked: Vec<usize> = (0..n).filter(|&i| shown(ui, n, i) && acting(world, &world.robots[i])).collect();
    if picked.is_empty() {
        return Ok(0);
    }
    let robots = || picked.iter().map(|&i| &world.robots[i]);
    let body = (p.robot.footprint_radius * cam.scale).max(3.5);
    // The security zone lights up while a ray inside it pushes. (Every layer
    // is one path, drawn even when empty: a frame costs the same few calls.)
    ctx.begin_path();
    for r in robots().filter(|r| shares(world, r).next().is_some()) {
        circle(ctx, cam.to_screen(r.pose.position), p.sensing.security_zone * cam.scale);
    }
    fill(ctx, ZONE_ACTIVE_FILL);
    stroke(ctx, ZONE_ACTIVE, 2.5);
    // The block sector of Eq. (6) while it holds the robot.
    ctx.begin_path();
    let c = &p.conventional;
    for r in robots().filter(|r| r.held) {
        let s = cam.to_screen(r.pose.position);
        let rad = (c.block_distance * cam.scale).max(body + 4.0);
        // Screen angles run clockwise (y down): the heading theta is at -theta.
        let (a0, a1) = (-r.pose.theta - c.block_half_angle, -r.pose.theta + c.block_half_angle);
        ctx.move_to(s.x, s.y);
        ctx.arc(s.x, s.y, rad, a0, a1)?;
        ctx.close_path();
    }
    fill(ctx, HOLD_FILL);
    stroke(ctx, HOLD_EDGE, 1.5);
    // The rays that push, from the body's edge to their hit.
    ctx.begin_path();
    for r in robots() {
        let o = r.pose.position;
        for s in shares(world, r) {
            let dir = DVec2::from_angle(r.pose.theta + r.scan.angles[s.ray]);
            let range = r.scan.ranges[s.ray];
            let from = cam.to_screen(o + dir * p.robot.footprint_radius.min(range));
            let to = cam.to_screen(o + dir * range);
            ctx.move_to(from.x, from.y);
            ctx.line_to(to.x, to.y);
        }
    }
    stroke(ctx, RAY_ACTIVE, 3.0);
    // The heading error: a wedge from the heading to v_c's direction, under the arrows.
    let arc_r = (body * 2.4).max(18.0);
    ctx.begin_path();
    for r in robots() {
        let Some(e) = error_now(r) else { continue };
        let s = cam.to_screen(r.pose.position);
        let (a0, a1) = (-r.pose.theta, -(r.pose.theta + e));
        ctx.move_to(s.x, s.y);
        ctx.arc_with_anticlockwise(s.x, s.y, arc_r, a0, a1, e > 0.0)?;
        ctx.close_path();
    }
    fill(ctx, E_FILL);
    stroke(ctx, E_COLOR, 1.5);
    // The arrows, thinnest first: each ray's share, then V, U and v_c.
    let mut tips = Vec::new();
    ctx.begin_path();
    for r in robots() {
        let o = cam.to_screen(r.pose.position);
        for s in shares(world, r) {
            arrow(ctx, &mut tips, o, screen_vec(cam, s.total(), ARROW_M_PER_N), 7.0);
        }
    }
    stroke(ctx, SHARE_COLOR, 1.4);
    heads(ctx, &tips, SHARE_COLOR);
    let vectors: [(Pick, f64, &str); 3] = [
        (|r| r.control.repulsion, ARROW_M_PER_N, V_COLOR),
        (|r| r.forces.attraction, ARROW_M_PER_N, U_COLOR),
        (|r| r.control.v_c, ARROW_M_PER_MPS, VC_COLOR),
    ];
    for (get, scale, color) in vectors {
        tips.clear();
        ctx.begin_path();
        for r in robots() {
            arrow(ctx, &mut tips, cam.to_screen(r.pose.position), screen_vec(cam, get(r), scale), 11.0);
        }
        stroke(ctx, color, 3.0);
        heads(ctx, &tips, color);
    }
    legend(ctx, cache, world, cam, ui, labelled)?;
    Ok(picked.len() as u32)
}

/// Room kept under the canvas's bottom edge for the page's legend, CSS px.
const PAGE_LEGEND_PX: f64 = 64.0;

/// Where the legend box of size `w` x `h` goes: the corner of the canvas
/// (top left, top right under the scale bar, bottom right, bottom left above
/// the page's legend) that hides the fewest robots, the first on a tie; not
/// the top left when `labelled` (compare mode's run names are there).
fn legend_corner(world: &World, cam: &Camera, w: f64, h: f64, labelled: bool) -> DVec2 {
    let (right, bottom) = ((cam.css_w - w - 10.0).max(10.0), (cam.css_h - h - PAGE_LEGEND_PX).max(10.0));
    let corners =
        [DVec2::new(10.0, 10.0), DVec2::new(right, 44.0), DVec2::new(right, bottom), DVec2::new(10.0, bottom)];
    let hidden = |c: &DVec2| {
        let (lo, hi) = (*c - DVec2::splat(20.0), *c + DVec2::new(w, h) + DVec2::splat(20.0));
        world
            .robots
            .iter()
            .map(|r| cam.to_screen(r.pose.position))
            .filter(|s| s.cmpge(lo).all() && s.cmple(hi).all())
            .count()
    };
    corners.into_iter().skip(usize::from(labelled)).min_by_key(hidden).unwrap_or(corners[1])
}

/// The legend's fixed part (the colours and the scale), drawn on an
/// offscreen canvas only when the drawing resolution moves, so that a frame
/// draws it as one image, then the sample arrow and one line of text live.
pub struct LegendCache {
    canvas: HtmlCanvasElement,
    ctx: Ctx,
    /// The drawing dpr it was drawn for, as bits, and its size in CSS px.
    drawn: Cell<Option<(u64, DVec2)>>,
}

const LINE: f64 = 16.0;
const ROWS: [(&str, &str); 5] = [
    (U_COLOR, "U attraction (Eq. (2))"),
    (V_COLOR, "V repulsion (Eq. (4)-(5)), thin: per ray"),
    (VC_COLOR, "v_c command velocity"),
    (E_COLOR, "e heading error (§5.3)"),
    (RAY_ACTIVE, "ray pushing (inside S)"),
];

impl LegendCache {
    /// An empty cache with its offscreen canvas.
    pub fn new(doc: &web_sys::Document) -> Result<LegendCache, JsValue> {
        let canvas = doc
            .create_element("canvas")?
            .dyn_into::<HtmlCanvasElement>()
            .map_err(|_| JsValue::from_str("no offscreen canvas for the force legend"))?;
        let ctx = context(&canvas)?;
        Ok(LegendCache { canvas, ctx, drawn: Cell::new(None) })
    }

    /// The fixed part at drawing resolution `dpr`; returns its size, CSS px.
    fn update(&self, dpr: f64) -> Result<DVec2, JsValue> {
        if let Some((k, size)) = self.drawn.get() {
            if k == dpr.to_bits() {
                return Ok(size);
            }
        }
        let ctx = &self.ctx;
        let scale_text = format!("arrows: 1 N = {:.1} m, 0.1 m/s = {:.1} m", ARROW_M_PER_N, 0.1 * ARROW_M_PER_MPS);
        ctx.set_font("11px system-ui");
        let mut width: f64 = ctx.measure_text(&scale_text)?.width() + 12.0;
        for (_, t) in ROWS {
            width = width.max(ctx.measure_text(t)?.width() + 36.0);
        }
        let size = DVec2::new(width, (ROWS.len() as f64 + 1.0) * LINE + 5.0);
        self.canvas.set_width((size.x * dpr).ceil() as u32);
        self.canvas.set_height((size.y * dpr).ceil() as u32);
        // Resizing resets the context's state.
        ctx.set_transform(dpr, 0.0, 0.0, dpr, 0.0, 0.0)?;
        ctx.set_font("11px system-ui");
        ctx.set_text_align("left");
        ctx.set_text_baseline("middle");
        let mut y = 5.0 + LINE / 2.0;
        let mut tips = Vec::new();
        for (color, t) in ROWS {
            ctx.begin_path();
            tips.clear();
            arrow(ctx, &mut tips, DVec2::new(6.0, y), DVec2::new(18.0, 0.0), 7.0);
            stroke(ctx, color, 2.5);
            heads(ctx, &tips, color);
            ctx.set_fill_style_str(TEXT);
            ctx.fill_text(t, 30.0, y)?;
            y += LINE;
        }
        ctx.fill_text(&scale_text, 6.0, y)?;
        self.drawn.set(Some((dpr.to_bits(), size)));
        Ok(size)
    }
}

/// The legend: the colours and the scale, a sample arrow at the view's scale
/// now, and the focused robot's values, in the corner that hides the fewest
/// robots.
fn legend(ctx: &Ctx, cache: &LegendCache, world: &World, cam: &Camera, ui: &Ui, labelled: bool) -> Result<(), JsValue> {
    let n = world.robots.len();
    let focused = match ui.forces {
        ForceView::All => ui.selected_robot().filter(|&i| i < n),
        _ => focus(ui, n),
    };
    // The presenter view's zoom would make the legend cover much of the
    // scene: it grows at most 1.25 times, drawn at k times the view's size.
    let k = (1.25 / cam.zoom).min(1.0);
    let fixed = cache.update(cam.dpr * k)?;
    // The sample arrow: the largest round force that is at most 80 px long now.
    let one_n = ARROW_M_PER_N * cam.scale;
    let sample_n = [20.0, 10.0, 5.0, 2.0, 1.0, 0.5, 0.2, 0.1].into_iter().find(|f| f * one_n <= 80.0).unwrap_or(0.1);
    let sample = sample_n * one_n;
    let values = focused.and_then(|i| readout(world, i)).filter(|r| r.acting).map(|r| {
        let len = |v: [f64; 2]| DVec2::new(v[0], v[1]).length();
        format!(
            "    robot {}: U {:.2} N, V {:.2} N, v_c {:.2} m/s, e {:.0}°{}",
            r.robot,
            len(r.attraction),
            len(r.repulsion),
            len(r.v_c),
            r.heading_error.to_degrees(),
            if r.held { ", held (Eq. (6))" } else { "" }
        )
    });
    // One text draw a frame: the sample's label and the values.
    let text = format!("= {sample_n} N{}", values.unwrap_or_default());
    ctx.set_font("11px system-ui");
    // Sizes in the legend's own units (k view px each); the sample keeps the view's scale.
    let sample = sample / k;
    let w = fixed.x.max(sample + 18.0 + ctx.measure_text(&text)?.width()) + 6.0;
    let h = fixed.y + LINE + 5.0;
    let corner = legend_corner(world, cam, w * k, h * k, labelled);
    ctx.save();
    ctx.translate(corner.x, corner.y)?;
    ctx.scale(k, k)?;
    let (x0, y0) = (0.0, 0.0);
    ctx.begin_path();
    ctx.rect(x0, y0, w, h);
    fill(ctx, LEGEND_BG);
    stroke(ctx, LEGEND_EDGE, 1.0);
    ctx.draw_image_with_html_canvas_element_and_dw_and_dh(&cache.canvas, x0, y0, fixed.x, fixed.y)?;
    let y = y0 + fixed.y + LINE / 2.0;
    ctx.begin_path();
    let mut tips = Vec::new();
    arrow(ctx, &mut tips, DVec2::new(x0 + 6.0, y), DVec2::new(sample, 0.0), 7.0);
    stroke(ctx, TEXT, 2.0);
    heads(ctx, &tips, TEXT);
    ctx.set_fill_style_str(TEXT);
    ctx.set_text_align("left");
    ctx.set_text_baseline("middle");
    let drawn = ctx.fill_text(&text, x0 + 12.0 + sample, y);
    ctx.restore();
    drawn
}
