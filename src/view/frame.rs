//! The display list a frame is drawn from, as egui's epaint `Shape`: styled
//! batches of sub-paths (circles, rectangles, polylines, wedges), rectangles,
//! text and images named by id, plus the few transform and clip commands the
//! canvas needs. Coordinates are drawing units (CSS px of the drawing camera,
//! y down). A painter replays the commands in order; one `Path` is one
//! canvas path, filled then stroked, so a layer of a thousand robots is one
//! command. The buffers are kept between frames ([`Frame::clear`]).

use glam::DVec2;
use std::ops::Range;

/// A CSS colour.
pub type Color = &'static str;

/// A line dash pattern, px (empty: solid).
pub type Dash = &'static [f64];

/// A solid line.
pub const SOLID: Dash = &[];

/// How a path or rectangle is filled.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fill {
    /// The colour.
    pub color: Color,
    /// The opacity the fill is drawn at (the canvas's global alpha).
    pub alpha: f64,
}

/// How a path or rectangle is outlined.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stroke {
    /// The colour.
    pub color: Color,
    /// The line width, px.
    pub width: f64,
    /// The opacity the line is drawn at.
    pub alpha: f64,
    /// The dash pattern.
    pub dash: Dash,
}

/// An opaque fill of `color`.
pub fn fill(color: Color) -> Option<Fill> {
    Some(Fill { color, alpha: 1.0 })
}

/// A solid, opaque line of `color`, `width` px wide.
pub fn line(color: Color, width: f64) -> Option<Stroke> {
    Some(Stroke { color, width, alpha: 1.0, dash: SOLID })
}

/// A dashed, opaque line.
pub fn dashed(color: Color, width: f64, dash: Dash) -> Option<Stroke> {
    Some(Stroke { color, width, alpha: 1.0, dash })
}

/// A solid line at opacity `alpha`.
pub fn faint(color: Color, width: f64, alpha: f64) -> Option<Stroke> {
    Some(Stroke { color, width, alpha, dash: SOLID })
}

/// One sub-path of a [`Shape::Path`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sub {
    /// A full circle (its own sub-path).
    Circle {
        /// Centre.
        c: DVec2,
        /// Radius (drawn at least 0).
        r: f64,
    },
    /// An axis-aligned rectangle.
    Rect {
        /// Top-left corner.
        min: DVec2,
        /// Width and height.
        size: DVec2,
    },
    /// A polyline of the frame's points `points`, closed or open.
    Poly {
        /// The range of [`Frame::points`].
        points: (u32, u32),
        /// Closed back to its first point.
        closed: bool,
    },
    /// A pie slice: from the centre, along the arc from angle `a0` to `a1`, back.
    Wedge {
        /// Centre.
        c: DVec2,
        /// Radius.
        r: f64,
        /// Start angle, rad (screen angles: clockwise, y down).
        a0: f64,
        /// End angle, rad.
        a1: f64,
        /// The arc runs anticlockwise.
        anticlockwise: bool,
    },
}

/// What a command belongs to (for counts and the golden summaries; painters ignore it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Layer {
    /// Background, map raster and its edge.
    Map,
    /// Dynamic obstacles, their routes and route points.
    Dynamic,
    /// The light crowd style (robots not drawn in full).
    Crowd,
    /// Planned paths of the robots drawn in full.
    Paths,
    /// Trails of the robots drawn in full.
    Trails,
    /// Sensing envelope and security zone.
    Sensing,
    /// LiDAR rays.
    Rays,
    /// Goals.
    Goals,
    /// Start ghosts and heading handles.
    Starts,
    /// Reference points.
    Reference,
    /// Bodies, outlines, headings, ticks.
    Bodies,
    /// Robot index labels.
    Labels,
    /// Stall rings.
    StallRings,
    /// Stuck squares.
    Stuck,
    /// The layer badges.
    Badges,
    /// Tool feedback.
    Tool,
    /// Force arrows, zones, rays and wedges.
    Forces,
    /// The force legend.
    Legend,
    /// The scale bar.
    ScaleBar,
    /// Compare mode's ghost run.
    Ghost,
    /// Compare mode's divider and run names.
    Compare,
    /// A plot's background, grid, values and time axis ([`crate::view::plots`]).
    PlotAxes,
    /// A plot's title, series labels and runs' legend.
    PlotLabels,
    /// A plot's series lines, one path per series and run.
    PlotSeries,
}

/// How text is anchored horizontally.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Align {
    /// At its left end.
    Left,
    /// At its middle.
    Center,
    /// At its right end.
    Right,
}

impl Align {
    /// The canvas's `textAlign` value.
    pub fn canvas(self) -> &'static str {
        match self {
            Align::Left => "left",
            Align::Center => "center",
            Align::Right => "right",
        }
    }
}

/// How text is anchored vertically.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Baseline {
    /// At its top.
    Top,
    /// At its middle.
    Middle,
    /// At its bottom.
    Bottom,
}

/// The images a frame draws, by id (the painter keeps them).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ImageId {
    /// The map raster (one pixel a cell, rows from the top; see [`crate::view::map_pixels`]).
    Map,
    /// The force legend's fixed part drawn at resolution `dpr` (see [`crate::view::legend::fixed`]).
    ForceLegend {
        /// Device pixels per drawing unit it is drawn at.
        dpr: f64,
    },
}

/// One command of a frame.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// One path of sub-paths, filled then outlined.
    Path {
        /// What it belongs to.
        layer: Layer,
        /// The range of [`Frame::subs`].
        subs: Range<u32>,
        /// Its fill, if any.
        fill: Option<Fill>,
        /// Its outline, if any.
        stroke: Option<Stroke>,
    },
    /// A rectangle filled then outlined (the canvas's own rectangle calls, no path).
    Rect {
        /// What it belongs to.
        layer: Layer,
        /// Top-left corner.
        min: DVec2,
        /// Width and height.
        size: DVec2,
        /// Its fill, if any.
        fill: Option<Fill>,
        /// Its outline, if any.
        stroke: Option<Stroke>,
    },
    /// A line of text.
    Text {
        /// What it belongs to.
        layer: Layer,
        /// The anchor point.
        at: DVec2,
        /// The text.
        text: String,
        /// A CSS font.
        font: &'static str,
        /// Horizontal anchor.
        align: Align,
        /// Vertical anchor.
        baseline: Baseline,
        /// Its colour (opaque).
        color: Color,
    },
    /// An image the painter keeps, scaled to a rectangle, pixels kept sharp.
    Image {
        /// What it belongs to.
        layer: Layer,
        /// Which image.
        id: ImageId,
        /// Top-left corner.
        min: DVec2,
        /// Width and height.
        size: DVec2,
    },
    /// Sets the transform from drawing units to device pixels: (a, b, c, d, e, f) as the canvas's.
    Transform([f64; 6]),
    /// Moves the origin (after the current transform).
    Translate(DVec2),
    /// Scales both axes (after the current transform).
    Scale(f64),
    /// Keeps the drawing state to restore it.
    Save,
    /// Restores the last kept drawing state.
    Restore,
    /// Clips everything after it to a rectangle (until the next [`Shape::Restore`]).
    Clip {
        /// Top-left corner.
        min: DVec2,
        /// Width and height.
        size: DVec2,
    },
}

/// The display list of one frame, and the counts the page tests read.
#[derive(Clone, Debug, Default)]
pub struct Frame {
    /// The commands, in drawing order.
    pub shapes: Vec<Shape>,
    /// The sub-paths the paths use.
    pub subs: Vec<Sub>,
    /// The points the polylines use.
    pub points: Vec<DVec2>,
    /// Where the open path's sub-paths start.
    open: u32,
    /// How many stall rings the frame draws.
    pub stall_rings: u32,
    /// How many stuck squares it draws (both views' in compare's split layout).
    pub stuck_marks: u32,
    /// How many layer badges it draws (the last view's).
    pub layer_badges: u32,
    /// How many robots get force arrows (the last view's).
    pub forces_drawn: u32,
}

impl Frame {
    /// Empties the frame, keeping its buffers.
    pub fn clear(&mut self) {
        self.shapes.clear();
        self.subs.clear();
        self.points.clear();
        self.open = 0;
        (self.stall_rings, self.stuck_marks, self.layer_badges, self.forces_drawn) = (0, 0, 0, 0);
    }

    /// Starts a path: the sub-paths added from now on go into it.
    pub fn begin(&mut self) {
        self.open = self.subs.len() as u32;
    }

    /// Adds a circle to the open path.
    pub fn circle(&mut self, c: DVec2, r: f64) {
        self.subs.push(Sub::Circle { c, r });
    }

    /// Adds a rectangle to the open path.
    pub fn rect(&mut self, min: DVec2, size: DVec2) {
        self.subs.push(Sub::Rect { min, size });
    }

    /// Adds a square of half-side `h` centred on `p` to the open path.
    pub fn square(&mut self, p: DVec2, h: f64) {
        self.rect(DVec2::new(p.x - h, p.y - h), DVec2::new(2.0 * h, 2.0 * h));
    }

    /// Adds a wedge to the open path.
    pub fn wedge(&mut self, c: DVec2, r: f64, (a0, a1): (f64, f64), anticlockwise: bool) {
        self.subs.push(Sub::Wedge { c, r, a0, a1, anticlockwise });
    }

    /// Adds a polyline through `pts` (drawing units) to the open path; none for no points.
    pub fn poly(&mut self, pts: impl IntoIterator<Item = DVec2>, closed: bool) {
        let start = self.points.len() as u32;
        self.points.extend(pts);
        let end = self.points.len() as u32;
        if end > start {
            self.subs.push(Sub::Poly { points: (start, end), closed });
        }
    }

    /// Adds the segment from `a` to `b` to the open path.
    pub fn segment(&mut self, a: DVec2, b: DVec2) {
        self.poly([a, b], false);
    }

    /// Ends the open path, filled then outlined (nothing when it is empty);
    /// returns how many sub-paths it holds.
    pub fn end(&mut self, layer: Layer, fill: Option<Fill>, stroke: Option<Stroke>) -> u32 {
        let subs = self.open..self.subs.len() as u32;
        let n = subs.len() as u32;
        if n > 0 {
            self.shapes.push(Shape::Path { layer, subs, fill, stroke });
        }
        self.open = self.subs.len() as u32;
        n
    }

    /// The points of polyline `points` of a [`Sub::Poly`].
    pub fn poly_points(&self, points: (u32, u32)) -> &[DVec2] {
        &self.points[points.0 as usize..points.1 as usize]
    }

    /// Adds a command.
    pub fn push(&mut self, shape: Shape) {
        self.shapes.push(shape);
    }

    /// How many paths of `layer` the frame strokes.
    pub fn strokes(&self, layer: Layer) -> usize {
        self.shapes.iter().filter(|s| matches!(s, Shape::Path { layer: l, stroke: Some(_), .. } if *l == layer)).count()
    }
}

/// Measures text as the painter will draw it (the canvas's `measureText`); the
/// view lays out its labels and legend with it.
pub trait Measure {
    /// The width of `text` in CSS font `font`, px.
    fn text_width(&self, font: &str, text: &str) -> f64;
}

/// The last text widths a [`Measure`] took, kept (a frame measures the same
/// labels again and again, and their widths do not move).
#[derive(Debug, Default)]
pub struct Widths(std::cell::RefCell<Vec<(String, String, f64)>>);

impl Widths {
    /// How many widths are kept.
    const KEPT: usize = 32;

    /// The width of `text` in `font`: the one kept, or `measure`'s (then kept).
    pub fn get(&self, font: &str, text: &str, measure: impl FnOnce() -> f64) -> f64 {
        let mut known = self.0.borrow_mut();
        if let Some((_, _, w)) = known.iter().find(|(f, t, _)| f == font && t == text) {
            return *w;
        }
        let w = measure();
        if known.len() >= Self::KEPT {
            known.clear();
        }
        known.push((font.to_string(), text.to_string(), w));
        w
    }
}

/// A measure for native use and tests: every character `em` times the font's px size wide.
#[derive(Clone, Copy, Debug)]
pub struct FixedWidth(pub f64);

impl Measure for FixedWidth {
    fn text_width(&self, font: &str, text: &str) -> f64 {
        let px = font.split_whitespace().find_map(|w| w.strip_suffix("px")?.parse::<f64>().ok()).unwrap_or(10.0);
        text.chars().count() as f64 * px * self.0
    }
}
