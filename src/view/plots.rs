//! The page's plots of one robot's telemetry, for every target: V and ω
//! against t (the paper's Figs 9 and 12), the gains K and D, and the
//! cross-track error. Each is a [`Frame`] that the page's painter replays on
//! its plot canvas and [`super::svg`] writes as SVG, so an export is the
//! plot on the page. In compare mode both runs are drawn per quantity: run 1
//! solid, run 2 dashed, with a legend naming their controllers. The plots'
//! names, titles, series, columns and colours are decided here only.

use super::frame::{fill, Align, Baseline, Color, Dash, Frame, Layer, Measure, Shape, Stroke, SOLID};
use super::names::controller_name;
use super::palette::{PLOT_D, PLOT_E, PLOT_GRID, PLOT_K, PLOT_TICK, PLOT_V, PLOT_W, PLOT_ZERO, TEXT, WHITE};
use crate::sim::controller::ControllerKind;
use crate::sim::metrics::TelemetryRow;
use crate::sim::world::World;
use glam::DVec2;
use serde::Deserialize;

/// The margins round the data: left, right, top (without and with the runs' legend), bottom, CSS px.
const LEFT: f64 = 38.0;
const RIGHT: f64 = 8.0;
const TOP: f64 = 16.0;
const TOP_PAIR: f64 = 28.0;
const BOTTOM: f64 = 18.0;
/// The tick labels' and time axis's font.
const TICK_FONT: &str = "10px system-ui";
/// The title's and series labels' font.
const TITLE_FONT: &str = "11px system-ui";
/// The runs' legend's font.
const RUN_FONT: &str = "10.5px system-ui";
/// Compare mode's second run's dash.
pub const RUN2_DASH: Dash = &[5.0, 3.0];
/// The series' line width, px.
const SERIES_WIDTH: f64 = 1.4;

/// One plotted quantity: its label, colour and telemetry column.
#[derive(Clone, Copy, Debug)]
pub struct Series {
    /// The label, with its unit.
    pub label: &'static str,
    /// The line's colour.
    pub color: Color,
    /// Its column of a telemetry row.
    pub value: fn(&TelemetryRow) -> f64,
}

/// One of the page's plots.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Plot {
    /// V and ω against t.
    Speeds,
    /// The gains K and D.
    Gains,
    /// The cross-track error.
    CrossTrack,
}

/// The plots, in page order.
pub const PLOTS: [Plot; 3] = [Plot::Speeds, Plot::Gains, Plot::CrossTrack];

const SPEEDS: [Series; 2] = [
    Series { label: "V (m/s)", color: PLOT_V, value: |r| r.v },
    Series { label: "ω (rad/s)", color: PLOT_W, value: |r| r.w },
];
const GAINS: [Series; 2] =
    [Series { label: "K", color: PLOT_K, value: |r| r.k }, Series { label: "D", color: PLOT_D, value: |r| r.d }];
const CROSS_TRACK: [Series; 1] = [Series { label: "e (m)", color: PLOT_E, value: |r| r.cross_track }];

impl Plot {
    /// Its name (in file names and across the page's boundary).
    pub fn name(self) -> &'static str {
        match self {
            Plot::Speeds => "speeds",
            Plot::Gains => "gains",
            Plot::CrossTrack => "cross-track",
        }
    }

    /// Its title, as the plot shows it.
    pub fn title(self) -> &'static str {
        match self {
            Plot::Speeds => "Velocities",
            Plot::Gains => "Impedance",
            Plot::CrossTrack => "Cross-track error",
        }
    }

    /// The plot named `name`, or a message naming the plots there are.
    pub fn parse(name: &str) -> Result<Plot, String> {
        PLOTS.into_iter().find(|p| p.name() == name).ok_or_else(|| {
            let names: Vec<&str> = PLOTS.iter().map(|p| p.name()).collect();
            format!("plot {name:?}: no such plot (the plots are {})", names.join(", "))
        })
    }

    /// What it draws, in legend order.
    pub fn series(self) -> &'static [Series] {
        match self {
            Plot::Speeds => &SPEEDS,
            Plot::Gains => &GAINS,
            Plot::CrossTrack => &CROSS_TRACK,
        }
    }
}

/// What a plot is drawn from.
pub struct PlotInput<'a> {
    /// The plotted robot's telemetry in each run (one, or compare mode's two; none without a robot).
    pub runs: &'a [&'a [TelemetryRow]],
    /// Compare mode's controllers, first run first: a legend names the runs (with two runs only).
    pub names: Option<[&'a str; 2]>,
    /// The plot's size, CSS px.
    pub size: DVec2,
    /// Device pixels per CSS px.
    pub dpr: f64,
    /// Measures the labels as the painter draws them.
    pub measure: &'a dyn Measure,
}

/// A plot's data ranges: time from 0 to `t_max`, values from `lo` to `hi` (padded).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axes {
    /// The last time plotted, s (at least 1).
    pub t_max: f64,
    /// The value at the bottom.
    pub lo: f64,
    /// The value at the top.
    pub hi: f64,
}

impl Axes {
    /// The ranges of `series` over `runs`: the finite values, 8 % padded, at least 1e-6 wide.
    pub fn of(runs: &[&[TelemetryRow]], series: &[Series]) -> Axes {
        let t_max = runs.iter().filter_map(|rows| rows.last()).map(|r| r.t).fold(1.0, f64::max);
        let values = runs.iter().flat_map(|rows| series.iter().flat_map(move |s| rows.iter().map(s.value)));
        let (mut lo, mut hi) = values
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
        if !lo.is_finite() {
            (lo, hi) = (0.0, 1.0);
        }
        if hi - lo < 1e-6 {
            (lo, hi) = (lo - 0.5, hi + 0.5);
        }
        let pad = (hi - lo) * 0.08;
        Axes { t_max, lo: lo - pad, hi: hi + pad }
    }
}

/// The most device pixels a plot is drawn at, across.
pub const MAX_DEVICE_PX: f64 = 16384.0;

/// A plot the page asks for: `{plot, robot, width, height, dpr}`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlotRequest {
    /// The plot's name ([`Plot::name`]).
    pub plot: String,
    /// The plotted robot (left out: the axes only).
    #[serde(default)]
    pub robot: Option<u32>,
    /// The plot's width, CSS px.
    pub width: f64,
    /// The plot's height, CSS px.
    pub height: f64,
    /// Device pixels per CSS px (1 if left out).
    #[serde(default = "one")]
    pub dpr: f64,
}

fn one() -> f64 {
    1.0
}

impl PlotRequest {
    /// Its size, CSS px.
    pub fn size(&self) -> DVec2 {
        DVec2::new(self.width, self.height)
    }

    /// The device pixels it is drawn on: its size times the dpr, rounded, at least 1 x 1.
    pub fn device_size(&self) -> (u32, u32) {
        let px = |v: f64| (v * self.dpr).round().clamp(1.0, MAX_DEVICE_PX) as u32;
        (px(self.width), px(self.height))
    }
}

/// Builds the plot `req` names of robot `req.robot` in each of `runs` into
/// `f` (compare mode's `names` name two runs), or says what is wrong: the
/// name, the robot or the size.
pub fn build_for(
    f: &mut Frame,
    req: &PlotRequest,
    runs: &[&World],
    names: Option<[&str; 2]>,
    measure: &dyn Measure,
) -> Result<Axes, String> {
    let plot = Plot::parse(&req.plot)?;
    let (size, dpr, name) = (req.size(), req.dpr, &req.plot);
    let device = size * dpr;
    if !(size.x > 0.0 && size.y > 0.0 && dpr > 0.0 && device.max_element() <= MAX_DEVICE_PX) {
        return Err(format!(
            "plot {name}: {} x {} CSS px at {dpr} device px each is no size to draw at (at most {MAX_DEVICE_PX} device px)",
            size.x, size.y
        ));
    }
    let rows = match req.robot {
        None => Vec::new(),
        Some(i) => runs
            .iter()
            .map(|w| w.robots.get(i as usize).map(|r| &r.telemetry[..]))
            .collect::<Option<Vec<_>>>()
            .ok_or_else(|| {
                format!("plot {name}: no robot {i} (there are {})", runs.first().map_or(0, |w| w.robots.len()))
            })?,
    };
    Ok(build(f, plot, &PlotInput { runs: &rows, names, size, dpr, measure }))
}

/// The data rectangle and the mapping of (t, value) into it.
struct Area {
    min: DVec2,
    max: DVec2,
    axes: Axes,
}

impl Area {
    fn x(&self, t: f64) -> f64 {
        self.min.x + t / self.axes.t_max * (self.max.x - self.min.x)
    }

    fn y(&self, v: f64) -> f64 {
        self.min.y + (1.0 - (v - self.axes.lo) / (self.axes.hi - self.axes.lo)) * (self.max.y - self.min.y)
    }
}

/// How a label is set: its font and anchors.
type TextStyle = (&'static str, Align, Baseline);
/// The values on the grid lines.
const TICK: TextStyle = (TICK_FONT, Align::Right, Baseline::Middle);
/// The time axis's label.
const AXIS: TextStyle = (TICK_FONT, Align::Left, Baseline::Top);
/// The title.
const TITLE: TextStyle = (TITLE_FONT, Align::Left, Baseline::Top);
/// A series' name at the end of its line.
const END_NAME: TextStyle = (TICK_FONT, Align::Right, Baseline::Bottom);
/// The series' labels.
const SERIES_LABEL: TextStyle = (TITLE_FONT, Align::Right, Baseline::Top);
/// The runs' names.
const RUN_LABEL: TextStyle = (RUN_FONT, Align::Left, Baseline::Top);

/// A line of text.
fn text(f: &mut Frame, layer: Layer, at: DVec2, text: String, (font, align, baseline): TextStyle, color: Color) {
    f.push(Shape::Text { layer, at, text, font, align, baseline, color });
}

fn stroke(color: Color, width: f64, dash: Dash) -> Option<Stroke> {
    Some(Stroke { color, width, alpha: 1.0, dash })
}

/// Builds plot `plot` of `input` into `f` (cleared first); returns its ranges.
pub fn build(f: &mut Frame, plot: Plot, input: &PlotInput) -> Axes {
    f.clear();
    let (size, dpr) = (input.size, input.dpr);
    f.push(Shape::Transform([dpr, 0.0, 0.0, dpr, 0.0, 0.0]));
    f.push(Shape::Rect { layer: Layer::PlotAxes, min: DVec2::ZERO, size, fill: fill(WHITE), stroke: None });
    let pair = input.names.filter(|_| input.runs.len() > 1);
    let top = if pair.is_some() { TOP_PAIR } else { TOP };
    let axes = Axes::of(input.runs, plot.series());
    let area = Area { min: DVec2::new(LEFT, top), max: DVec2::new(size.x - RIGHT, size.y - BOTTOM), axes };
    grid(f, &area, input.measure);
    labels(f, plot, &area, input.measure);
    if let Some(names) = pair {
        run_legend(f, names, input.measure);
    }
    for (run, rows) in input.runs.iter().enumerate() {
        let stride = ((rows.len() as f64 / (size.x * 2.0)).floor() as usize).max(1);
        let dash = if run > 0 { RUN2_DASH } else { SOLID };
        for s in plot.series() {
            f.begin();
            let at = |r: &TelemetryRow| DVec2::new(area.x(r.t), area.y((s.value)(r)));
            f.poly(rows.iter().step_by(stride).map(at).filter(|p| p.is_finite()), false);
            f.end(Layer::PlotSeries, None, stroke(s.color, SERIES_WIDTH, dash));
        }
    }
    end_names(f, plot, &area, input.runs.first().copied().unwrap_or_default());
    axes
}

/// Each series named at the end of run 1's line, just above its last point,
/// so that no line is told apart by its colour alone ("V", "ω", "K", "D", "e").
fn end_names(f: &mut Frame, plot: Plot, a: &Area, rows: &[TelemetryRow]) {
    for s in plot.series() {
        let last = rows.iter().rev().map(|r| DVec2::new(a.x(r.t), a.y((s.value)(r)))).find(|p| p.is_finite());
        if let Some(p) = last {
            let name = s.label.split(' ').next().unwrap_or(s.label);
            text(f, Layer::PlotLabels, p + DVec2::new(-2.0, -3.0), name.into(), END_NAME, s.color);
        }
    }
}

/// The grid lines with their values, the zero line and the time axis's label.
fn grid(f: &mut Frame, a: &Area, m: &dyn Measure) {
    let (lo, hi) = (a.axes.lo, a.axes.hi);
    f.begin();
    for g in 0..=3 {
        let v = lo + (hi - lo) * f64::from(g) / 3.0;
        f.segment(DVec2::new(a.min.x, a.y(v)), DVec2::new(a.max.x, a.y(v)));
        let label = if (hi - lo).abs() < 1.0 { format!("{v:.3}") } else { format!("{v:.2}") };
        text(f, Layer::PlotAxes, DVec2::new(a.min.x - 3.0, a.y(v)), label, TICK, PLOT_TICK);
    }
    f.end(Layer::PlotAxes, None, stroke(PLOT_GRID, 1.0, SOLID));
    if lo < 0.0 && hi > 0.0 {
        f.begin();
        f.segment(DVec2::new(a.min.x, a.y(0.0)), DVec2::new(a.max.x, a.y(0.0)));
        f.end(Layer::PlotAxes, None, stroke(PLOT_ZERO, 1.0, SOLID));
    }
    let label = format!("t (s) 0 … {:.1}", a.axes.t_max);
    let x = (a.min.x + a.max.x) / 2.0 - m.text_width(TICK_FONT, &label) / 2.0;
    text(f, Layer::PlotAxes, DVec2::new(x, a.max.y + 4.0), label, AXIS, PLOT_TICK);
}

/// The title, and the series' labels in their colours from the right.
fn labels(f: &mut Frame, plot: Plot, a: &Area, m: &dyn Measure) {
    text(f, Layer::PlotLabels, DVec2::new(a.min.x, 2.0), plot.title().into(), TITLE, TEXT);
    let mut x = a.max.x;
    for s in plot.series().iter().rev() {
        text(f, Layer::PlotLabels, DVec2::new(x, 2.0), s.label.into(), SERIES_LABEL, s.color);
        x -= m.text_width(TITLE_FONT, s.label) + 10.0;
    }
}

/// Compare mode's legend of the runs: a line sample and the controller of each.
fn run_legend(f: &mut Frame, names: [&str; 2], m: &dyn Measure) {
    let mut x = LEFT;
    for (i, name) in names.iter().enumerate() {
        f.begin();
        f.segment(DVec2::new(x, 20.0), DVec2::new(x + 18.0, 20.0));
        f.end(Layer::PlotLabels, None, stroke(TEXT, SERIES_WIDTH, if i > 0 { RUN2_DASH } else { SOLID }));
        let label = ControllerKind::parse(name).map_or(name.to_string(), |k| controller_name(k).label.to_string());
        let label = format!("{}: {label}", i + 1);
        let w = m.text_width(RUN_FONT, &label);
        text(f, Layer::PlotLabels, DVec2::new(x + 22.0, 15.0), label, RUN_LABEL, TEXT);
        x += 22.0 + w + 14.0;
    }
}
