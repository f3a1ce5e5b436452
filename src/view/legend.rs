//! The force legend: the colours and the arrows' scale (a fixed part the
//! painter keeps as an image, drawn again only when the drawing resolution
//! moves), a sample arrow at the view's scale now and the focused robot's
//! values, in the corner of the canvas that hides the fewest robots.

use super::camera::{Camera, FIT_PAD_PX, LEGEND_PX};
use super::forces::{arrow, end_arrows, readout, ARROW_M_PER_MPS, ARROW_M_PER_N};
use super::frame::{fill, line, Align, Baseline, Frame, ImageId, Layer, Measure, Shape};
use super::input::RunView;
use super::palette::{E_COLOR, LEGEND_BG, LEGEND_EDGE, RAY_ACTIVE, TEXT, U_COLOR, VC_COLOR, V_COLOR};
use super::ui::ForceView;
use crate::sim::world::World;
use glam::DVec2;

/// Room kept under the canvas's bottom edge for the page's legend, CSS px.
const PAGE_LEGEND_PX: f64 = 64.0;
const LINE: f64 = 16.0;
const FONT: &str = "11px system-ui";
const ROWS: [(&str, &str); 5] = [
    (U_COLOR, "U attraction (Eq. (2))"),
    (V_COLOR, "V repulsion (Eq. (4)-(5)), thin: per ray"),
    (VC_COLOR, "v_c command velocity"),
    (E_COLOR, "e heading error (§5.3)"),
    (RAY_ACTIVE, "ray pushing (inside S)"),
];

/// Below this canvas width, CSS px, the legend folds to one line (a phone, a
/// split view's half), as it does in the presenter view.
pub const FOLD_BELOW_PX: f64 = 480.0;
/// The length of the folded legend's sample arrows, px.
const FOLDED_ARROW_PX: f64 = 14.0;
/// The room round each arrow's name besides the name itself (3 px before it, 8 after), px.
const FOLDED_GAP_PX: f64 = 11.0;
/// The folded legend's short names, in [`ROWS`]'s order.
const SHORT: [&str; 5] = ["U", "V", "v_c", "e", "ray"];

/// True when the legend folds to one line: a canvas (or split half) narrower
/// than [`FOLD_BELOW_PX`], or the presenter view.
pub fn folded(cam: &Camera) -> bool {
    cam.css_w * cam.zoom < FOLD_BELOW_PX || cam.zoom > 1.0
}

/// Where the legend box of size `w` x `h` goes: the corner of the canvas
/// (top left, top right under the scale bar, bottom right, bottom left above
/// the page's legend) that hides the fewest robots, the first on a tie; not
/// the top left when `labelled` (compare mode's run names are there).
pub fn legend_corner(world: &World, cam: &Camera, w: f64, h: f64, labelled: bool) -> DVec2 {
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

fn scale_text() -> String {
    format!("arrows: 1 N = {:.1} m, 0.1 m/s = {:.1} m", ARROW_M_PER_N, 0.1 * ARROW_M_PER_MPS)
}

/// The folded legend's scale line.
fn folded_scale_text() -> String {
    format!("1 N = {:.1} m", ARROW_M_PER_N)
}

/// A line of the legend's text at `at`, anchored at its left and middle.
fn legend_text(f: &mut Frame, text: &str, at: DVec2) {
    let (font, align, baseline) = (FONT, Align::Left, Baseline::Middle);
    f.push(Shape::Text { layer: Layer::Legend, at, text: text.to_string(), font, align, baseline, color: TEXT });
}

/// Opens the legend's box of `size` (its own units) at `at`, drawn at scale `k`: the caller pushes its
/// contents, then [`Shape::Restore`].
fn open_box(f: &mut Frame, at: DVec2, k: f64, size: DVec2) {
    f.push(Shape::Save);
    f.push(Shape::Translate(at));
    f.push(Shape::Scale(k));
    f.begin();
    f.rect(DVec2::ZERO, size);
    f.end(Layer::Legend, fill(LEGEND_BG), line(LEGEND_EDGE, 1.0));
}

/// The size of the legend's fixed part, CSS px.
pub fn fixed_size(measure: &dyn Measure) -> DVec2 {
    let mut width: f64 = measure.text_width(FONT, &scale_text()) + 12.0;
    for (_, t) in ROWS {
        width = width.max(measure.text_width(FONT, t) + 36.0);
    }
    DVec2::new(width, (ROWS.len() as f64 + 1.0) * LINE + 5.0)
}

/// The legend's fixed part (the colours and the scale) at `dpr` device pixels
/// per CSS px, for the painter's image [`ImageId::ForceLegend`]; returns its size, CSS px.
pub fn fixed(f: &mut Frame, measure: &dyn Measure, dpr: f64) -> DVec2 {
    f.push(Shape::Transform([dpr, 0.0, 0.0, dpr, 0.0, 0.0]));
    let mut y = 5.0 + LINE / 2.0;
    let mut tips = Vec::new();
    for (color, t) in ROWS {
        f.begin();
        tips.clear();
        arrow(f, &mut tips, DVec2::new(6.0, y), DVec2::new(18.0, 0.0), 7.0);
        end_arrows(f, Layer::Legend, &tips, color, 2.5);
        legend_text(f, t, DVec2::new(30.0, y));
        y += LINE;
    }
    legend_text(f, &scale_text(), DVec2::new(6.0, y));
    fixed_size(measure)
}

/// The line of robot `i`'s values (None while it is not acting).
fn values(world: &World, i: usize) -> Option<String> {
    let r = readout(world, i).filter(|r| r.acting)?;
    let len = |v: [f64; 2]| DVec2::new(v[0], v[1]).length();
    Some(format!(
        "    robot {}: U {:.2} N, V {:.2} N, v_c {:.2} m/s, e {:.0}°{}",
        r.robot,
        len(r.attraction),
        len(r.repulsion),
        len(r.v_c),
        r.heading_error.to_degrees(),
        if r.held { ", held (Eq. (6))" } else { "" }
    ))
}

/// Where the folded legend goes and its size, in the drawing units of `cam`
/// (its drawing camera): in the strip under the fitted map, above the page's legend.
pub fn folded_box(cam: &Camera, measure: &dyn Measure) -> (DVec2, DVec2) {
    let (at, size, _) = folded_layout(cam, measure);
    (at, size)
}

/// [`folded_box`] and the scale the line is drawn at (smaller on a canvas too narrow for it).
fn folded_layout(cam: &Camera, measure: &dyn Measure) -> (DVec2, DVec2, f64) {
    let h = LINE + 2.0;
    let label_w: f64 = SHORT.iter().map(|t| measure.text_width(FONT, t)).sum();
    let items = SHORT.len() as f64 * (FOLDED_ARROW_PX + FOLDED_GAP_PX);
    let w = 6.0 + items + label_w + measure.text_width(FONT, &folded_scale_text()) + 6.0;
    // At most 1.25 times the view's own size in the presenter view, and no wider than the canvas.
    let k = (1.25 / cam.zoom).min(1.0).min((cam.css_w - 20.0 / cam.zoom) / w);
    // Drawing units are `zoom` CSS px: the strip is FIT_PAD_PX CSS px high.
    let below = if cam.zoom > 1.0 { 0.0 } else { LEGEND_PX };
    let strip = FIT_PAD_PX / cam.zoom;
    let at = DVec2::new(10.0 / cam.zoom, cam.css_h - below / cam.zoom - strip + (strip - h * k) / 2.0);
    (at, DVec2::new(w, h) * k, k)
}

/// The legend folded to one line (colours and the arrows' scale, no values),
/// in the strip that fitting the map keeps free under it, above the page's
/// legend (the presenter view has none): it covers no part of the fitted map.
fn draw_folded(f: &mut Frame, v: &RunView, cam: &Camera) {
    let (at, size, k) = folded_layout(cam, v.measure);
    let size = size / k;
    open_box(f, at, k, size);
    let (mut x, y, mut tips) = (6.0, size.y / 2.0, Vec::new());
    for ((color, _), label) in ROWS.iter().zip(SHORT) {
        f.begin();
        tips.clear();
        arrow(f, &mut tips, DVec2::new(x, y), DVec2::new(FOLDED_ARROW_PX, 0.0), 6.0);
        end_arrows(f, Layer::Legend, &tips, color, 2.5);
        legend_text(f, label, DVec2::new(x + FOLDED_ARROW_PX + 3.0, y));
        x += FOLDED_ARROW_PX + FOLDED_GAP_PX + v.measure.text_width(FONT, label);
    }
    legend_text(f, &folded_scale_text(), DVec2::new(x, y));
    f.push(Shape::Restore);
}

/// The legend of the forces `v` shows, drawn through `cam` (one line when [`folded`]).
pub fn draw(f: &mut Frame, v: &RunView, cam: &Camera) {
    if folded(cam) {
        return draw_folded(f, v, cam);
    }
    let (world, ui) = (v.world, v.ui);
    let n = world.robots.len();
    let focused = match ui.forces {
        ForceView::All => ui.selected_robot().filter(|&i| i < n),
        _ => ui.force_focus(n),
    };
    // The presenter view's zoom would make the legend cover much of the
    // scene: it grows at most 1.25 times, drawn at k times the view's size.
    let k = (1.25 / cam.zoom).min(1.0);
    let fixed = fixed_size(v.measure);
    // The sample arrow: the largest round force that is at most 80 px long now.
    let one_n = ARROW_M_PER_N * cam.scale;
    let sample_n = [20.0, 10.0, 5.0, 2.0, 1.0, 0.5, 0.2, 0.1].into_iter().find(|f| f * one_n <= 80.0).unwrap_or(0.1);
    let sample = sample_n * one_n;
    let values = focused.and_then(|i| values(world, i));
    // One text draw a frame: the sample's label and the values.
    let text = format!("= {sample_n} N{}", values.unwrap_or_default());
    // Sizes in the legend's own units (k view px each); the sample keeps the view's scale.
    let sample = sample / k;
    let w = fixed.x.max(sample + 18.0 + v.measure.text_width(FONT, &text)) + 6.0;
    let h = fixed.y + LINE + 5.0;
    let corner = legend_corner(world, cam, w * k, h * k, v.labelled);
    open_box(f, corner, k, DVec2::new(w, h));
    f.push(Shape::Image {
        layer: Layer::Legend,
        id: ImageId::ForceLegend { dpr: cam.dpr * k },
        min: DVec2::ZERO,
        size: fixed,
    });
    let y = fixed.y + LINE / 2.0;
    f.begin();
    let mut tips = Vec::new();
    arrow(f, &mut tips, DVec2::new(6.0, y), DVec2::new(sample, 0.0), 7.0);
    end_arrows(f, Layer::Legend, &tips, TEXT, 2.0);
    let at = DVec2::new(12.0 + sample, y);
    f.push(Shape::Text {
        layer: Layer::Legend,
        at,
        text,
        font: FONT,
        align: Align::Left,
        baseline: Baseline::Middle,
        color: TEXT,
    });
    f.push(Shape::Restore);
}
