//! Compare mode's drawing: the second run as a translucent ghost with its own
//! trail over the first (overlay), or the canvas divided into two views of
//! the same camera (split), each labelled with its controller.

use super::{circle, dash, fill, headings, of_color, polyline, stroke, Renderer, INK, PALETTE, TEXT, WHITE};
use crate::formats::scenario::CompareLayout;
use crate::sim::world::World;
use crate::web::view::{self, Camera, Ui};
use wasm_bindgen::JsValue;

/// Compare mode's second run as the renderer needs it.
pub struct CompareView<'a> {
    /// The second run.
    pub twin: &'a World,
    /// Overlay or split.
    pub layout: CompareLayout,
    /// The controllers of the first and second runs.
    pub names: [&'a str; 2],
}

/// The camera of one view of the split layout: the same centre and scale over half the width.
pub fn split_camera(cam: &Camera) -> Camera {
    Camera { css_w: cam.css_w / 2.0, ..cam.clone() }
}

/// The ghost's body fill and outline opacity.
const GHOST_ALPHA: f64 = 0.35;
const DIVIDER: &str = "#5b6777";

impl Renderer {
    /// Draws both runs in `c.layout`; returns how many stall rings it drew.
    pub(super) fn draw_compare(
        &mut self,
        world: &World,
        c: &CompareView,
        cam: &Camera,
        ui: &Ui,
        epoch: u64,
    ) -> Result<u32, JsValue> {
        self.twin_trails.update(c.twin, epoch);
        // The run names go in each view's top-left corner: the force legend keeps out of it.
        self.labelled.set(true);
        let rings = self.draw_layout(world, c, cam, ui);
        self.labelled.set(false);
        rings
    }

    /// [`Renderer::draw_compare`]'s drawing, in its layout.
    fn draw_layout(&mut self, world: &World, c: &CompareView, cam: &Camera, ui: &Ui) -> Result<u32, JsValue> {
        match c.layout {
            CompareLayout::Overlay => {
                let rings = self.draw(world, cam, ui, 0.0)?;
                // `draw` left the transform of the presenter zoom's camera: the ghost draws through it too.
                self.draw_ghost(c.twin, &cam.drawing(), ui);
                self.ctx.set_transform(cam.dpr, 0.0, 0.0, cam.dpr, 0.0, 0.0)?;
                self.label(&[&format!("━ {} (solid)", c.names[0]), &format!("◌ {} (ghost)", c.names[1])], 10.0)?;
                Ok(rings)
            }
            CompareLayout::Split => {
                let half = split_camera(cam);
                let left = self.clipped(world, &half, ui, 0.0)?;
                // The right view draws the second run's trails.
                std::mem::swap(&mut self.trails, &mut self.twin_trails);
                let right = self.clipped(c.twin, &half, ui, half.css_w);
                std::mem::swap(&mut self.trails, &mut self.twin_trails);
                let right = right?;
                let ctx = &self.ctx;
                ctx.set_transform(cam.dpr, 0.0, 0.0, cam.dpr, 0.0, 0.0)?;
                ctx.begin_path();
                ctx.move_to(half.css_w, 0.0);
                ctx.line_to(half.css_w, cam.css_h);
                stroke(ctx, DIVIDER, 2.0);
                self.label(&[c.names[0]], 10.0)?;
                self.label(&[c.names[1]], half.css_w + 10.0)?;
                Ok(left + right)
            }
        }
    }

    /// One view of the split layout: `world` drawn through `cam`, `ox` px from the left, clipped to its half.
    fn clipped(&self, world: &World, cam: &Camera, ui: &Ui, ox: f64) -> Result<u32, JsValue> {
        let ctx = &self.ctx;
        ctx.save();
        ctx.set_transform(cam.dpr, 0.0, 0.0, cam.dpr, ox * cam.dpr, 0.0)?;
        ctx.begin_path();
        ctx.rect(0.0, 0.0, cam.css_w, cam.css_h);
        ctx.clip();
        let rings = self.draw(world, cam, ui, ox);
        ctx.restore();
        rings
    }

    /// The second run over the first: dotted trails, translucent bodies with a
    /// dashed outline, headings (every robot up to [`view::CROWD`], else bodies only
    /// and the selected robot's trail).
    fn draw_ghost(&self, twin: &World, cam: &Camera, ui: &Ui) {
        let ctx = &self.ctx;
        let robots = &twin.robots;
        let n = robots.len();
        let show = |i: usize| view::detailed(n, i, ui);
        let body = (twin.params.robot.footprint_radius * cam.scale).max(3.5);
        for (c, &col) in PALETTE.iter().enumerate() {
            ctx.begin_path();
            for (i, _) in of_color(robots, c).filter(|(i, _)| show(*i)) {
                polyline(ctx, cam, self.twin_trails.points.get(i).into_iter().flatten().copied(), false);
            }
            ctx.set_global_alpha(0.7);
            dash(ctx, &[1.5, 3.0]);
            stroke(ctx, col, 1.6);
            ctx.begin_path();
            for (_, r) in of_color(robots, c) {
                circle(ctx, cam.to_screen(r.pose.position), body);
            }
            ctx.set_global_alpha(GHOST_ALPHA);
            fill(ctx, col);
            ctx.set_global_alpha(0.8);
            dash(ctx, &[2.5, 2.0]);
            stroke(ctx, INK, 1.3);
            dash(ctx, &[]);
        }
        headings(ctx, cam, robots.iter().enumerate().filter(|(i, _)| show(*i)).map(|(_, r)| r), (body * 1.6).max(7.0));
        ctx.set_global_alpha(0.6);
        stroke(ctx, INK, 1.5);
        ctx.set_global_alpha(1.0);
    }

    /// A label box at the top of the canvas, `x` CSS px from the left: one line per entry.
    fn label(&self, lines: &[&str], x: f64) -> Result<(), JsValue> {
        let ctx = &self.ctx;
        ctx.set_font("600 13px system-ui");
        ctx.set_text_align("left");
        ctx.set_text_baseline("top");
        let w = lines.iter().filter_map(|l| ctx.measure_text(l).ok()).map(|m| m.width()).fold(0.0, f64::max);
        let (y, lh) = (10.0, 18.0);
        ctx.set_global_alpha(0.9);
        ctx.set_fill_style_str(WHITE);
        ctx.fill_rect(x, y, w + 16.0, lh * lines.len() as f64 + 8.0);
        ctx.set_global_alpha(1.0);
        ctx.set_stroke_style_str(DIVIDER);
        ctx.set_line_width(1.0);
        ctx.stroke_rect(x, y, w + 16.0, lh * lines.len() as f64 + 8.0);
        ctx.set_fill_style_str(TEXT);
        for (k, l) in lines.iter().enumerate() {
            ctx.fill_text(l, x + 8.0, y + 5.0 + lh * k as f64)?;
        }
        Ok(())
    }
}
