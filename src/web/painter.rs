//! The page's painter: replays a [`Frame`] of [`crate::view`] on the canvas
//! through web-sys, one canvas path per batch, setting only the styles that
//! change. It keeps the images a frame names: the map raster (built once per
//! map change on an offscreen canvas, drawn scaled with smoothing off) and
//! the force legend's fixed part. A frame is built only when something it
//! shows changed.

use super::convert::err;
use crate::formats::scenario::CompareLayout;
use crate::sim::world::World;
use crate::view::frame::{Align, Baseline, Dash, Frame, ImageId, Measure, Shape, Sub, Widths};
use crate::view::{self, Camera, Input, Trails, Twin, Ui};
use std::f64::consts::TAU;
use wasm_bindgen::{Clamped, JsCast, JsValue};
use web_sys::{CanvasRenderingContext2d as Ctx, HtmlCanvasElement, ImageData};

/// The map raster's key: the world's map version and the inflation radius (its band).
pub type RasterKey = (u64, u64);

/// Compare mode's second run as the painter needs it.
pub struct CompareView<'a> {
    /// The second run.
    pub twin: &'a World,
    /// Overlay or split.
    pub layout: CompareLayout,
    /// The controllers of the first and second runs.
    pub names: [&'a str; 2],
}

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
    compare: Option<(u64, CompareLayout)>,
    hide_stall_rings: bool,
}

/// An offscreen canvas and its context.
struct Offscreen {
    canvas: HtmlCanvasElement,
    ctx: Ctx,
}

impl Offscreen {
    fn new(doc: &web_sys::Document) -> Result<Offscreen, JsValue> {
        let canvas =
            doc.create_element("canvas")?.dyn_into::<HtmlCanvasElement>().map_err(|_| err("no offscreen canvas"))?;
        let ctx = context(&canvas)?;
        Ok(Offscreen { canvas, ctx })
    }
}

/// The canvas, its 2-D context, the frame and the images it names.
pub struct Painter {
    canvas: HtmlCanvasElement,
    ctx: Ctx,
    map: Offscreen,
    raster: Option<RasterKey>,
    raster_builds: u64,
    legend: Offscreen,
    /// The dpr the legend's fixed part was drawn for, as bits.
    legend_dpr: Option<u64>,
    last: Option<FrameKey>,
    frame: Frame,
    scratch: Frame,
    widths: Widths,
    /// Leaves the stall rings out (test builds set it, to count the rings' strokes
    /// against the same frame without them).
    pub hide_stall_rings: bool,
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

/// Text measured by the canvas, the last widths kept.
pub(super) struct CanvasMeasure<'a> {
    pub(super) ctx: &'a Ctx,
    pub(super) known: &'a Widths,
}

impl Measure for CanvasMeasure<'_> {
    fn text_width(&self, font: &str, text: &str) -> f64 {
        self.known.get(font, text, || {
            self.ctx.set_font(font);
            self.ctx.measure_text(text).map_or(0.0, |m| m.width())
        })
    }
}

impl Painter {
    /// A painter drawing on `canvas`.
    pub fn new(canvas: HtmlCanvasElement) -> Result<Painter, JsValue> {
        let ctx = context(&canvas)?;
        let doc = web_sys::window()
            .and_then(|w| w.document())
            .ok_or_else(|| err("the canvas can only be drawn in a page (no document)"))?;
        Ok(Painter {
            canvas,
            ctx,
            map: Offscreen::new(&doc)?,
            raster: None,
            raster_builds: 0,
            legend: Offscreen::new(&doc)?,
            legend_dpr: None,
            last: None,
            frame: Frame::default(),
            scratch: Frame::default(),
            widths: Widths::default(),
            hide_stall_rings: false,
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
        let px = view::map_pixels(world);
        let img = ImageData::new_with_u8_clamped_array_and_sh(Clamped(&px), w, h)?;
        self.map.canvas.set_width(w);
        self.map.canvas.set_height(h);
        self.map.ctx.put_image_data(&img, 0.0, 0.0)?;
        self.raster = Some(key);
        self.raster_builds += 1;
        Ok(())
    }

    /// Draws the legend's fixed part again if the frame names it at another resolution.
    fn update_legend(&mut self) -> Result<(), JsValue> {
        let dpr = self.frame.shapes.iter().find_map(|s| match s {
            Shape::Image { id: ImageId::ForceLegend { dpr }, .. } => Some(*dpr),
            _ => None,
        });
        let Some(dpr) = dpr.filter(|d| Some(d.to_bits()) != self.legend_dpr) else { return Ok(()) };
        self.scratch.clear();
        let size =
            view::legend::fixed(&mut self.scratch, &CanvasMeasure { ctx: &self.legend.ctx, known: &self.widths }, dpr);
        self.legend.canvas.set_width((size.x * dpr).ceil() as u32);
        self.legend.canvas.set_height((size.y * dpr).ceil() as u32);
        // Resizing reset the context's state: the replay sets what it needs.
        replay(&self.legend.ctx, &self.scratch, |_| None)?;
        self.legend_dpr = Some(dpr.to_bits());
        Ok(())
    }

    /// The last frame drawn (its display list and counts).
    pub fn frame(&self) -> &Frame {
        &self.frame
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
            hide_stall_rings: self.hide_stall_rings,
        };
        if !force && self.last.as_ref() == Some(&key) {
            return Ok(false);
        }
        self.update_raster(world, raster)?;
        self.trails.update(world, epoch);
        if let Some(c) = &compare {
            self.twin_trails.update(c.twin, epoch);
        }
        let twin_trails = &self.twin_trails;
        let twin = compare.map(|c| Twin { world: c.twin, trails: twin_trails, layout: c.layout, names: c.names });
        let measure = CanvasMeasure { ctx: &self.ctx, known: &self.widths };
        let input = Input {
            world,
            trails: &self.trails,
            twin,
            cam,
            ui,
            measure: &measure,
            hide_stall_rings: self.hide_stall_rings,
        };
        view::build(&mut self.frame, &input);
        self.update_legend()?;
        let (map, legend) = (&self.map.canvas, &self.legend.canvas);
        replay(&self.ctx, &self.frame, |id| match id {
            ImageId::Map => Some(map),
            ImageId::ForceLegend { .. } => Some(legend),
        })?;
        self.last = Some(key);
        Ok(true)
    }
}

/// The drawing state last set on a context (None: not known), to set only what changes.
#[derive(Clone, Default)]
struct Styles {
    alpha: Option<f64>,
    fill: Option<&'static str>,
    stroke: Option<&'static str>,
    width: Option<f64>,
    dash: Option<Dash>,
    font: Option<&'static str>,
    align: Option<Align>,
    baseline: Option<Baseline>,
    smoothing: Option<bool>,
}

impl Styles {
    fn alpha(&mut self, ctx: &Ctx, a: f64) {
        if self.alpha != Some(a) {
            ctx.set_global_alpha(a);
            self.alpha = Some(a);
        }
    }

    fn fill(&mut self, ctx: &Ctx, c: &'static str) {
        if self.fill != Some(c) {
            ctx.set_fill_style_str(c);
            self.fill = Some(c);
        }
    }

    fn stroke(&mut self, ctx: &Ctx, s: &view::frame::Stroke) {
        self.alpha(ctx, s.alpha);
        if self.dash != Some(s.dash) {
            let a: js_sys::Array = s.dash.iter().map(|&x| JsValue::from_f64(x)).collect();
            let _ = ctx.set_line_dash(&a);
            self.dash = Some(s.dash);
        }
        if self.stroke != Some(s.color) {
            ctx.set_stroke_style_str(s.color);
            self.stroke = Some(s.color);
        }
        if self.width != Some(s.width) {
            ctx.set_line_width(s.width);
            self.width = Some(s.width);
        }
    }

    fn text(&mut self, ctx: &Ctx, font: &'static str, align: Align, baseline: Baseline, color: &'static str) {
        self.alpha(ctx, 1.0);
        self.fill(ctx, color);
        if self.font != Some(font) {
            ctx.set_font(font);
            self.font = Some(font);
        }
        if self.align != Some(align) {
            ctx.set_text_align(align.canvas());
            self.align = Some(align);
        }
        if self.baseline != Some(baseline) {
            ctx.set_text_baseline(match baseline {
                Baseline::Top => "top",
                Baseline::Middle => "middle",
                Baseline::Bottom => "bottom",
            });
            self.baseline = Some(baseline);
        }
    }
}

/// Adds sub-path `s` of frame `f` to the context's path.
fn trace(ctx: &Ctx, f: &Frame, s: &Sub) -> Result<(), JsValue> {
    match *s {
        Sub::Circle { c, r } => {
            let r = r.max(0.0);
            ctx.move_to(c.x + r, c.y);
            ctx.arc(c.x, c.y, r, 0.0, TAU)?;
        }
        Sub::Rect { min, size } => ctx.rect(min.x, min.y, size.x, size.y),
        Sub::Poly { points, closed } => {
            let p = f.poly_points(points);
            if let Some((first, rest)) = p.split_first() {
                ctx.move_to(first.x, first.y);
                for q in rest {
                    ctx.line_to(q.x, q.y);
                }
                if closed {
                    ctx.close_path();
                }
            }
        }
        Sub::Wedge { c, r, a0, a1, anticlockwise } => {
            ctx.move_to(c.x, c.y);
            ctx.arc_with_anticlockwise(c.x, c.y, r, a0, a1, anticlockwise)?;
            ctx.close_path();
        }
    }
    Ok(())
}

/// Fills (`do_fill`) then strokes (`do_stroke`) in the styles given, setting those that change.
fn fill_and_stroke(
    ctx: &Ctx,
    st: &mut Styles,
    fill: &Option<view::frame::Fill>,
    stroke: &Option<view::frame::Stroke>,
    do_fill: impl Fn(&Ctx),
    do_stroke: impl Fn(&Ctx),
) {
    if let Some(fl) = fill {
        st.alpha(ctx, fl.alpha);
        st.fill(ctx, fl.color);
        do_fill(ctx);
    }
    if let Some(s) = stroke {
        st.stroke(ctx, s);
        do_stroke(ctx);
    }
}

/// Replays frame `f` on any 2-D context `ctx` (the canvas's, a plot's, an offscreen one); `image` gives
/// the canvas of an image id.
pub(super) fn replay<'a>(
    ctx: &Ctx,
    f: &Frame,
    image: impl Fn(ImageId) -> Option<&'a HtmlCanvasElement>,
) -> Result<(), JsValue> {
    let mut st = Styles::default();
    let mut saved = Vec::new();
    for s in &f.shapes {
        match s {
            Shape::Path { subs, fill, stroke, .. } => {
                ctx.begin_path();
                for sub in &f.subs[subs.start as usize..subs.end as usize] {
                    trace(ctx, f, sub)?;
                }
                fill_and_stroke(ctx, &mut st, fill, stroke, |c| c.fill(), |c| c.stroke());
            }
            Shape::Rect { min, size, fill, stroke, .. } => {
                let (x, y, w, h) = (min.x, min.y, size.x, size.y);
                fill_and_stroke(ctx, &mut st, fill, stroke, |c| c.fill_rect(x, y, w, h), |c| c.stroke_rect(x, y, w, h));
            }
            Shape::Text { at, text, font, align, baseline, color, .. } => {
                st.text(ctx, font, *align, *baseline, color);
                ctx.fill_text(text, at.x, at.y)?;
            }
            Shape::Image { id, min, size, .. } => {
                let Some(canvas) = image(*id) else { continue };
                st.alpha(ctx, 1.0);
                if st.smoothing != Some(false) {
                    ctx.set_image_smoothing_enabled(false);
                    st.smoothing = Some(false);
                }
                ctx.draw_image_with_html_canvas_element_and_dw_and_dh(canvas, min.x, min.y, size.x, size.y)?;
            }
            Shape::Transform([a, b, c, d, e, g]) => ctx.set_transform(*a, *b, *c, *d, *e, *g)?,
            Shape::Translate(p) => ctx.translate(p.x, p.y)?,
            Shape::Scale(k) => ctx.scale(*k, *k)?,
            Shape::Save => {
                ctx.save();
                saved.push(st.clone());
            }
            Shape::Restore => {
                ctx.restore();
                st = saved.pop().unwrap_or_default();
            }
            Shape::Clip { min, size } => {
                ctx.begin_path();
                ctx.rect(min.x, min.y, size.x, size.y);
                ctx.clip();
            }
        }
    }
    Ok(())
}
