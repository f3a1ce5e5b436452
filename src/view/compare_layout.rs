//! Compare mode's drawing: the second run as a translucent ghost with its own
//! trail over the first (overlay), or the canvas divided into two views of
//! the same camera (split), each labelled with its controller.

use super::camera::{split_camera, Camera};
use super::frame::{line, Align, Baseline, Fill, Frame, Layer, Measure, Shape, Stroke};
use super::input::{RunView, Twin};
use super::lod;
use super::palette::{DIVIDER, INK, PALETTE, TEXT, WHITE};
use super::robots::{headings, of_color};
use super::scene;
use super::ui::Ui;
use crate::formats::scenario::CompareLayout;
use glam::DVec2;

/// The ghost's body fill opacity.
pub const GHOST_ALPHA: f64 = 0.35;
const LABEL_FONT: &str = "600 13px system-ui";

/// Draws run `first` and the twin in the twin's layout (`first.labelled` is set).
pub fn draw(f: &mut Frame, first: &RunView, twin: &Twin, cam: &Camera) {
    let m = first.measure;
    match twin.layout {
        CompareLayout::Overlay => {
            scene::draw(f, first, cam, 0.0);
            // `draw` left the transform of the presenter zoom's camera: the ghost draws through it too.
            ghost(f, twin, &cam.drawing(), first.ui);
            f.push(Shape::Transform([cam.dpr, 0.0, 0.0, cam.dpr, 0.0, 0.0]));
            let lines = [format!("━ {} (solid)", twin.names[0]), format!("◌ {} (ghost)", twin.names[1])];
            label(f, m, &lines, 10.0);
        }
        CompareLayout::Split => {
            let half = split_camera(cam);
            clipped(f, first, &half, 0.0);
            let second = RunView { world: twin.world, trails: twin.trails, ..*first };
            clipped(f, &second, &half, half.css_w);
            f.push(Shape::Transform([cam.dpr, 0.0, 0.0, cam.dpr, 0.0, 0.0]));
            f.begin();
            f.segment(DVec2::new(half.css_w, 0.0), DVec2::new(half.css_w, cam.css_h));
            f.end(Layer::Compare, None, line(DIVIDER, 2.0));
            label(f, m, &[twin.names[0].to_string()], 10.0);
            label(f, m, &[twin.names[1].to_string()], half.css_w + 10.0);
        }
    }
}

/// One view of the split layout: `v` drawn through `cam`, `ox` px from the left, clipped to its half.
fn clipped(f: &mut Frame, v: &RunView, cam: &Camera, ox: f64) {
    f.push(Shape::Save);
    f.push(Shape::Transform([cam.dpr, 0.0, 0.0, cam.dpr, ox * cam.dpr, 0.0]));
    f.push(Shape::Clip { min: DVec2::ZERO, size: DVec2::new(cam.css_w, cam.css_h) });
    scene::draw(f, v, cam, ox);
    f.push(Shape::Restore);
}

/// The second run over the first: dotted trails, translucent bodies with a
/// dashed outline, headings (every robot up to [`lod::CROWD`], else bodies only
/// and the selected robot's trail).
fn ghost(f: &mut Frame, twin: &Twin, cam: &Camera, ui: &Ui) {
    let robots = &twin.world.robots;
    let n = robots.len();
    let show = |i: usize| lod::detailed(n, i, ui);
    let body = (twin.world.params.robot.footprint_radius * cam.scale).max(3.5);
    for (c, &col) in PALETTE.iter().enumerate() {
        f.begin();
        for (i, _) in of_color(robots, c).filter(|(i, _)| show(*i)) {
            f.poly(twin.trails.points.get(i).into_iter().flatten().map(|p| cam.to_screen(*p)), false);
        }
        f.end(Layer::Ghost, None, Some(Stroke { color: col, width: 1.6, alpha: 0.7, dash: &[1.5, 3.0] }));
        f.begin();
        for (_, r) in of_color(robots, c) {
            f.circle(cam.to_screen(r.pose.position), body);
        }
        let outline = Stroke { color: INK, width: 1.3, alpha: 0.8, dash: &[2.5, 2.0] };
        f.end(Layer::Ghost, Some(Fill { color: col, alpha: GHOST_ALPHA }), Some(outline));
    }
    f.begin();
    headings(f, cam, robots.iter().enumerate().filter(|(i, _)| show(*i)).map(|(_, r)| r), (body * 1.6).max(7.0));
    f.end(Layer::Ghost, None, Some(Stroke { color: INK, width: 1.5, alpha: 0.6, dash: &[] }));
}

/// A label box at the top of the canvas, `x` CSS px from the left: one line per entry.
fn label(f: &mut Frame, m: &dyn Measure, lines: &[String], x: f64) {
    let w = lines.iter().map(|l| m.text_width(LABEL_FONT, l)).fold(0.0, f64::max);
    let (y, lh) = (10.0, 18.0);
    let (min, size) = (DVec2::new(x, y), DVec2::new(w + 16.0, lh * lines.len() as f64 + 8.0));
    let (fill, stroke) = (Some(Fill { color: WHITE, alpha: 0.9 }), line(DIVIDER, 1.0));
    f.push(Shape::Rect { layer: Layer::Compare, min, size, fill, stroke });
    for (k, l) in lines.iter().enumerate() {
        f.push(Shape::Text {
            layer: Layer::Compare,
            at: DVec2::new(x + 8.0, y + 5.0 + lh * k as f64),
            text: l.clone(),
            font: LABEL_FONT,
            align: Align::Left,
            baseline: Baseline::Top,
            color: TEXT,
        });
    }
}
