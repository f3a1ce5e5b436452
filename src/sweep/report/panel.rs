//! The panels of the report's figures: a categorical y axis of row labels,
//! a value x axis, marks placed by row; colours and sizes.

use plotters::coord::ranged1d::SegmentValue;
use plotters::prelude::*;

/// A colour per controller, in the order they first appear.
pub(super) const SERIES: [RGBColor; 4] =
    [RGBColor(47, 111, 223), RGBColor(224, 123, 22), RGBColor(30, 158, 106), RGBColor(155, 89, 182)];
pub(super) const INK: RGBColor = RGBColor(40, 48, 60);
pub(super) const MUTED: RGBColor = RGBColor(130, 140, 152);
pub(super) const LOWER: RGBColor = RGBColor(30, 110, 200);
pub(super) const HIGHER: RGBColor = RGBColor(200, 80, 30);

/// Panel grid: two columns of panels of one height.
pub(super) const PANEL_W: u32 = 440;
pub(super) const LABEL_W: u32 = 170;

pub(super) fn err<E: std::fmt::Display>(e: E) -> String {
    format!("drawing the report: {e}")
}

/// A tick label: at most three decimals, no trailing zeros, no "-0".
pub(super) fn tick(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

/// The x range of values, with 0 in it when `with_zero`, padded by 6 %.
pub(super) fn span(values: impl Iterator<Item = f64>, with_zero: bool) -> (f64, f64) {
    let (mut lo, mut hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    if with_zero || !lo.is_finite() {
        (lo, hi) = (lo.min(0.0), hi.max(0.0));
    }
    if !(hi - lo).is_normal() {
        (lo, hi) = (lo - 1.0, hi + 1.0);
    }
    let pad = (hi - lo) * 0.06;
    (lo - pad, hi + pad)
}

/// One panel: a categorical y axis of `labels` (top to bottom) and a value
/// x axis; `draw` places marks in the secondary coordinates, where row `i`
/// (from the top) is centred at `n - i - 0.5`.
pub(super) fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    labels: &[String],
    x: (f64, f64),
    draw: impl FnOnce(&mut RowMarks<'_, DB>) -> Result<(), String>,
) -> Result<(), String> {
    let n = labels.len().max(1) as i32;
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 16).into_font().color(&INK))
        .margin(6)
        .x_label_area_size(24)
        .y_label_area_size(LABEL_W)
        .build_cartesian_2d(x.0..x.1, (0..n).into_segmented())
        .map_err(err)?
        // Segmented 0..n has n + 1 segments: rows take the first n, the top one stays empty.
        .set_secondary_coord(x.0..x.1, 0.0..(n + 1) as f64);
    let label_of = |v: &SegmentValue<i32>| match v {
        SegmentValue::CenterOf(i) => labels.get((n - 1 - i) as usize).cloned().unwrap_or_default(),
        _ => String::new(),
    };
    chart
        .configure_mesh()
        .y_labels(labels.len())
        .y_label_formatter(&label_of)
        .x_labels(5)
        .x_label_formatter(&|v: &f64| tick(*v))
        .light_line_style(RGBColor(236, 239, 243))
        .bold_line_style(RGBColor(215, 220, 227))
        .label_style(("sans-serif", 13).into_font().color(&INK))
        .draw()
        .map_err(err)?;
    let mut marks = RowMarks { chart, n: n as f64 };
    draw(&mut marks)
}

/// The marks of a panel, placed by row (0 at the top) and value.
pub(super) struct RowMarks<'a, DB: DrawingBackend> {
    chart: plotters::chart::DualCoordChartContext<
        'a,
        DB,
        Cartesian2d<
            plotters::coord::types::RangedCoordf64,
            plotters::coord::ranged1d::SegmentedCoord<plotters::coord::types::RangedCoordi32>,
        >,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    n: f64,
}

impl<DB: DrawingBackend> RowMarks<'_, DB> {
    /// The y of row `i`'s centre, offset by `dy` rows.
    pub(super) fn y(&self, i: usize, dy: f64) -> f64 {
        self.n - i as f64 - 0.5 + dy
    }

    pub(super) fn draw<E>(&mut self, elements: impl IntoIterator<Item = E>) -> Result<(), String>
    where
        for<'b> &'b E: plotters::element::PointCollection<'b, (f64, f64)>,
        E: plotters::element::Drawable<DB>,
    {
        self.chart.draw_secondary_series(elements).map_err(err).map(|_| ())
    }

    /// A vertical dashed-looking reference line at `x` (drawn as short segments).
    pub(super) fn zero_line(&mut self, x: f64) -> Result<(), String> {
        let steps = (self.n * 6.0).ceil() as usize;
        let dashes: Vec<PathElement<(f64, f64)>> = (0..steps)
            .step_by(2)
            .map(|k| {
                let (a, b) = (k as f64 / 6.0, ((k + 1) as f64 / 6.0).min(self.n));
                PathElement::new(vec![(x, a), (x, b)], MUTED.stroke_width(1))
            })
            .collect();
        self.draw(dashes)
    }
}

/// A scene label as shown: its file name without `.json`.
pub(super) fn short(scene: &str) -> String {
    let base = scene.rsplit(['/', '\\']).next().unwrap_or(scene);
    base.strip_suffix(".json").unwrap_or(base).to_string()
}

/// Splits the root into a two-column grid of `panels` panels.
pub(super) fn grid_size(panels: usize, rows_per_panel: usize) -> (u32, u32, usize) {
    let cols = if panels > 1 { 2 } else { 1 };
    let grid_rows = panels.div_ceil(cols);
    let h = 60 + 18 * rows_per_panel.max(1) as u32;
    ((PANEL_W + LABEL_W) * cols as u32, h * grid_rows as u32, grid_rows)
}
