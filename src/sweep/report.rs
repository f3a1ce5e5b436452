//! `avi sweep --report DIR`: a sweep's rows as a self-contained HTML page
//! with SVG figures drawn by `plotters` (its SVG backend only, so no font
//! library is needed; the browser lays out the text):
//!
//! - `differences.svg`: per metric, a forest plot of the paired differences
//!   (the first controller minus the second, on the same variant and seed)
//!   with their 95 % intervals, one row per scene (or family) and grid point;
//! - `distributions.svg`: per metric, each controller's runs as a box plot
//!   (quartiles, whiskers to the furthest run within 1.5 IQR, the mean as a
//!   diamond);
//! - `arrivals.svg`: per scene family and controller, the share of robots
//!   that arrived and the collisions per run.
//!
//! Blocks are scenes unless rows are [`regroup`]ed by family first (the
//! generalisation suite's report). The page also carries the run's command
//! line, the versions and the summary table. Nothing in it depends on the
//! time or the machine, so the same rows give the same report.

use super::rows::{Row, Status, METRICS, ROW_SCHEMA};
use super::stats::{Estimate, Verdict};
use super::summary::Summary;
use plotters::coord::ranged1d::SegmentValue;
use plotters::prelude::*;
use std::collections::BTreeMap;

/// The metrics the figures show, with the label of their axis.
pub const REPORT_METRICS: &[(&str, &str)] = &[
    ("reached", "robots arrived"),
    ("collisions", "collisions"),
    ("time_s", "last arrival, s"),
    ("cross_track_rms_m", "cross-track RMS, m"),
    ("min_clearance_m", "smallest clearance, m"),
    ("omega_sign_reversals", "ω sign reversals"),
    ("omega_dot_rms", "RMS ω̇, rad/s²"),
    ("excess_turning_rad", "excess turning, rad"),
];

/// What the report says about the run that made the rows.
#[derive(Clone, Debug, Default)]
pub struct ReportMeta {
    /// The page's title.
    pub title: String,
    /// The command line that made the rows (or read them back).
    pub command: String,
    /// Versions worth quoting: the tool's, the defaults', the rows' schema.
    pub versions: Vec<(String, String)>,
}

/// One figure: its file name, caption and SVG text.
#[derive(Clone, Debug)]
pub struct Figure {
    /// The file name it is written to (`differences.svg`, ...).
    pub file: String,
    /// What it shows, in a sentence or two (also the HTML caption).
    pub caption: String,
    /// The SVG document.
    pub svg: String,
}

/// A report: its figures and the HTML page that holds them inline.
#[derive(Clone, Debug)]
pub struct Report {
    /// The figures, in page order.
    pub figures: Vec<Figure>,
    /// The self-contained page (`index.html`).
    pub html: String,
}

/// Relabels every row's scene by `family_of` its scene label (for example
/// the suite's families), so that the figures have a row per family. Each
/// original (scene, variant) pair becomes a variant of its own, so the
/// paired differences still pair runs of the same scene, variant and seed.
pub fn regroup(rows: &[Row], family_of: impl Fn(&str) -> Result<String, String>) -> Result<Vec<Row>, String> {
    let mut ids: BTreeMap<(String, u32), u32> = BTreeMap::new();
    let mut sorted: Vec<&Row> = rows.iter().collect();
    sorted.sort_by_key(|r| r.index);
    sorted
        .into_iter()
        .map(|r| {
            let next = ids.len() as u32;
            let id = *ids.entry((r.scene.clone(), r.variant)).or_insert(next);
            Ok(Row { scene: family_of(&r.scene)?, variant: id, ..r.clone() })
        })
        .collect()
}

/// Builds the report of `rows`, whose summary is `summary` (all runs, or
/// only those where every robot arrived, as the sweep was asked).
pub fn build(rows: &[Row], summary: &Summary, meta: &ReportMeta) -> Result<Report, String> {
    let figures = vec![
        Figure {
            file: "differences.svg".into(),
            caption: "Paired differences (first controller minus second, same variant and seed), mean and 95 % \
                      interval. Filled circle: the interval lies below 0 (lower); filled square: above 0 \
                      (higher); hollow circle: no clear difference."
                .into(),
            svg: differences(summary)?,
        },
        Figure {
            file: "distributions.svg".into(),
            caption: "Each controller's runs: the box spans the quartiles with the median as a bar, whiskers \
                      reach the furthest run within 1.5 IQR, the diamond is the mean; runs beyond the whiskers \
                      are dots."
                .into(),
            svg: distributions(rows)?,
        },
        Figure {
            file: "arrivals.svg".into(),
            caption: "Per scene (or family) and controller: the share of robots at their goal, and collisions \
                      per run (every robot counted, parked ones included)."
                .into(),
            svg: arrivals(rows)?,
        },
    ];
    let html = page(&figures, summary, meta);
    Ok(Report { figures, html })
}

/// The versions every report quotes: the tool's and the rows' schema.
pub fn base_versions() -> Vec<(String, String)> {
    vec![("avi".into(), env!("CARGO_PKG_VERSION").into()), ("row schema".into(), ROW_SCHEMA.to_string())]
}

/// A colour per controller, in the order they first appear.
const SERIES: [RGBColor; 4] =
    [RGBColor(47, 111, 223), RGBColor(224, 123, 22), RGBColor(30, 158, 106), RGBColor(155, 89, 182)];
const INK: RGBColor = RGBColor(40, 48, 60);
const MUTED: RGBColor = RGBColor(130, 140, 152);
const LOWER: RGBColor = RGBColor(30, 110, 200);
const HIGHER: RGBColor = RGBColor(200, 80, 30);

/// Panel grid: two columns of panels of one height.
const PANEL_W: u32 = 440;
const LABEL_W: u32 = 170;

fn err<E: std::fmt::Display>(e: E) -> String {
    format!("drawing the report: {e}")
}

/// A tick label: at most three decimals, no trailing zeros, no "-0".
fn tick(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

/// The x range of values, with 0 in it when `with_zero`, padded by 6 %.
fn span(values: impl Iterator<Item = f64>, with_zero: bool) -> (f64, f64) {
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
fn panel<DB: DrawingBackend>(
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
struct RowMarks<'a, DB: DrawingBackend> {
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
    fn y(&self, i: usize, dy: f64) -> f64 {
        self.n - i as f64 - 0.5 + dy
    }

    fn draw<E>(&mut self, elements: impl IntoIterator<Item = E>) -> Result<(), String>
    where
        for<'b> &'b E: plotters::element::PointCollection<'b, (f64, f64)>,
        E: plotters::element::Drawable<DB>,
    {
        self.chart.draw_secondary_series(elements).map_err(err).map(|_| ())
    }

    /// A vertical dashed-looking reference line at `x` (drawn as short segments).
    fn zero_line(&mut self, x: f64) -> Result<(), String> {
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

/// One row of the forest plots: its label and, per metric, the difference and its verdict.
type PairRow = (String, Vec<(&'static str, Estimate, Verdict)>);

/// The rows of a summary's pairs.
fn pair_rows(summary: &Summary) -> Vec<PairRow> {
    summary
        .paired
        .iter()
        .map(|p| {
            let point: Vec<String> = p.set.iter().map(|(n, v)| format!("{n}={v}")).collect();
            let mut label = short(&p.scene);
            if !point.is_empty() {
                label.push_str(&format!(" ({})", point.join(", ")));
            }
            if summary.paired.iter().any(|q| (q.a != p.a || q.b != p.b) && q.scene == p.scene) {
                label.push_str(&format!(" {}−{}", p.a, p.b));
            }
            (label, p.metrics.iter().map(|m| (m.metric, m.estimate, m.verdict)).collect())
        })
        .collect()
}

/// A scene label as shown: its file name without `.json`.
fn short(scene: &str) -> String {
    let base = scene.rsplit(['/', '\\']).next().unwrap_or(scene);
    base.strip_suffix(".json").unwrap_or(base).to_string()
}

/// Splits the root into a two-column grid of `panels` panels.
fn grid_size(panels: usize, rows_per_panel: usize) -> (u32, u32, usize) {
    let cols = if panels > 1 { 2 } else { 1 };
    let grid_rows = panels.div_ceil(cols);
    let h = 60 + 18 * rows_per_panel.max(1) as u32;
    ((PANEL_W + LABEL_W) * cols as u32, h * grid_rows as u32, grid_rows)
}

/// The forest plot of every pair's differences, a panel per metric.
fn differences(summary: &Summary) -> Result<String, String> {
    let rows = pair_rows(summary);
    let (w, h, grid_rows) = grid_size(REPORT_METRICS.len(), rows.len());
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let areas = root.split_evenly((grid_rows, 2));
        let labels: Vec<String> = rows.iter().map(|r| r.0.clone()).collect();
        for ((metric, axis), area) in REPORT_METRICS.iter().zip(&areas) {
            let cells: Vec<(usize, Estimate, Verdict)> = rows
                .iter()
                .enumerate()
                .filter_map(|(i, r)| r.1.iter().find(|m| m.0 == *metric).map(|m| (i, m.1, m.2)))
                .collect();
            let ends = cells.iter().flat_map(|c| [c.1.lo, c.1.hi, c.1.mean]).flatten();
            panel(area, &format!("{axis}: difference"), &labels, span(ends, true), |m| {
                m.zero_line(0.0)?;
                for (i, e, v) in &cells {
                    forest_mark(m, *i, e, *v)?;
                }
                Ok(())
            })?;
        }
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// One row of a forest plot: the interval as a line, the mean as a marker
/// whose shape (and colour) says the verdict.
fn forest_mark<DB: DrawingBackend>(m: &mut RowMarks<'_, DB>, i: usize, e: &Estimate, v: Verdict) -> Result<(), String> {
    let Some(mean) = e.mean else { return Ok(()) };
    let y = m.y(i, 0.0);
    let colour = match v {
        Verdict::Lower => LOWER,
        Verdict::Higher => HIGHER,
        _ => MUTED,
    };
    if let (Some(lo), Some(hi)) = (e.lo, e.hi) {
        m.draw([PathElement::new(vec![(lo, y), (hi, y)], colour.stroke_width(2))])?;
    }
    match v {
        Verdict::Lower => m.draw([Circle::new((mean, y), 4, colour.filled())]),
        Verdict::Higher => m.draw([EmptyElement::at((mean, y)) + Rectangle::new([(-4, -4), (4, 4)], colour.filled())]),
        _ => m.draw([Circle::new((mean, y), 4, colour.stroke_width(2))]),
    }
}

/// Quartiles, whiskers (to the furthest value within 1.5 IQR), mean and the
/// values beyond the whiskers, of a non-empty sorted sample.
fn five(sorted: &[f64]) -> ([f64; 5], f64, Vec<f64>) {
    let q = |p: f64| {
        let r = p * (sorted.len() - 1) as f64;
        let (k, d) = (r.floor() as usize, r - r.floor());
        let next = sorted[(k + 1).min(sorted.len() - 1)];
        sorted[k] + (next - sorted[k]) * d
    };
    let (q1, med, q3) = (q(0.25), q(0.5), q(0.75));
    let (fence_lo, fence_hi) = (q1 - 1.5 * (q3 - q1), q3 + 1.5 * (q3 - q1));
    let lo = sorted.iter().copied().find(|x| *x >= fence_lo).unwrap_or(q1);
    let hi = sorted.iter().rev().copied().find(|x| *x <= fence_hi).unwrap_or(q3);
    let outliers = sorted.iter().copied().filter(|x| *x < lo || *x > hi).collect();
    ([lo, q1, med, q3, hi], sorted.iter().sum::<f64>() / sorted.len() as f64, outliers)
}

/// Scenes (or families) and controllers in the order of their first row.
fn blocks(rows: &[Row]) -> (Vec<String>, Vec<String>) {
    let (mut scenes, mut controllers) = (vec![], vec![]);
    let mut sorted: Vec<&Row> = rows.iter().collect();
    sorted.sort_by_key(|r| r.index);
    for r in sorted {
        if !scenes.contains(&r.scene) {
            scenes.push(r.scene.clone());
        }
        if !controllers.contains(&r.controller) {
            controllers.push(r.controller.clone());
        }
    }
    (scenes, controllers)
}

/// The box plots of every metric, a row per scene and controller.
fn distributions(rows: &[Row]) -> Result<String, String> {
    let (scenes, controllers) = blocks(rows);
    let mut keys: Vec<(usize, usize)> = vec![];
    for s in 0..scenes.len() {
        keys.extend((0..controllers.len()).map(|c| (s, c)));
    }
    let labels: Vec<String> =
        keys.iter().map(|(s, c)| format!("{} · {}", short(&scenes[*s]), controllers[*c])).collect();
    let (w, h, grid_rows) = grid_size(REPORT_METRICS.len(), keys.len());
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let areas = root.split_evenly((grid_rows, 2));
        for ((metric, axis), area) in REPORT_METRICS.iter().zip(&areas) {
            let samples: Vec<Vec<f64>> = keys
                .iter()
                .map(|(s, c)| {
                    let mut xs: Vec<f64> = rows
                        .iter()
                        .filter(|r| r.scene == scenes[*s] && r.controller == controllers[*c])
                        .filter_map(|r| r.metric(metric))
                        .filter(|x| x.is_finite())
                        .collect();
                    xs.sort_by(f64::total_cmp);
                    xs
                })
                .collect();
            let x = span(samples.iter().flatten().copied(), false);
            panel(area, axis, &labels, x, |m| {
                for (i, xs) in samples.iter().enumerate().filter(|(_, xs)| !xs.is_empty()) {
                    box_mark(m, i, xs, SERIES[keys[i].1 % SERIES.len()])?;
                }
                Ok(())
            })?;
        }
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// One box plot on row `i`.
fn box_mark<DB: DrawingBackend>(
    m: &mut RowMarks<'_, DB>,
    i: usize,
    xs: &[f64],
    colour: RGBColor,
) -> Result<(), String> {
    let ([lo, q1, med, q3, hi], mean, outliers) = five(xs);
    let (y, top, bottom) = (m.y(i, 0.0), m.y(i, 0.3), m.y(i, -0.3));
    m.draw([
        PathElement::new(vec![(lo, y), (q1, y)], colour.stroke_width(1)),
        PathElement::new(vec![(q3, y), (hi, y)], colour.stroke_width(1)),
        PathElement::new(vec![(med, top), (med, bottom)], INK.stroke_width(2)),
    ])?;
    m.draw([Rectangle::new([(q1, top), (q3, bottom)], colour.mix(0.25).filled())])?;
    m.draw([Rectangle::new([(q1, top), (q3, bottom)], colour.stroke_width(1))])?;
    m.draw(outliers.into_iter().map(|x| Circle::new((x, y), 2, colour.mix(0.7).filled())))?;
    m.draw([EmptyElement::at((mean, y)) + Polygon::new(vec![(0, -4), (4, 0), (0, 4), (-4, 0)], INK.filled())])
}

/// Per scene (or family) and controller: robots arrived / robots, and
/// collisions per run, from the rows that ran (a run that did not run
/// counts its robots as not arrived when its robot count is known).
fn arrival_shares(rows: &[Row], scene: &str, controller: &str) -> (f64, f64) {
    let rs: Vec<&Row> = rows.iter().filter(|r| r.scene == scene && r.controller == controller).collect();
    let ok: Vec<&&Row> = rs.iter().filter(|r| r.status == Status::Ok).collect();
    let robots: f64 = ok.iter().filter_map(|r| r.metric("robots")).sum();
    let reached: f64 = ok.iter().filter_map(|r| r.metric("reached")).sum();
    let collisions: f64 = ok.iter().filter_map(|r| r.metric("collisions")).sum();
    let share = if robots > 0.0 { reached / robots } else { 0.0 };
    (share, if rs.is_empty() { 0.0 } else { collisions / rs.len() as f64 })
}

/// Two panels of bars: arrived share and collisions per run.
fn arrivals(rows: &[Row]) -> Result<String, String> {
    let (scenes, controllers) = blocks(rows);
    let labels: Vec<String> = scenes.iter().map(|s| short(s)).collect();
    let values: Vec<Vec<(f64, f64)>> =
        scenes.iter().map(|s| controllers.iter().map(|c| arrival_shares(rows, s, c)).collect()).collect();
    let rows_per = scenes.len() * controllers.len().max(1);
    let (w, h, _) = grid_size(2, rows_per.div_ceil(2).max(scenes.len()));
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h + 24)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let (legend, body) = root.split_vertically(24);
        for (k, c) in controllers.iter().enumerate() {
            let x = 12 + 170 * k as i32;
            let colour = SERIES[k % SERIES.len()];
            legend.draw(&Rectangle::new([(x, 6), (x + 12, 18)], colour.filled())).map_err(err)?;
            legend.draw(&Text::new(c.clone(), (x + 18, 6), ("sans-serif", 12).into_font().color(&INK))).map_err(err)?;
        }
        let areas = body.split_evenly((1, 2));
        let titles = ["robots arrived, share", "collisions per run"];
        for (which, area) in areas.iter().enumerate() {
            let xs = values.iter().flatten().map(|v| if which == 0 { v.0 } else { v.1 });
            let x = if which == 0 { (0.0, 1.0) } else { (0.0, span(xs, true).1) };
            panel(area, titles[which], &labels, x, |m| {
                let k = controllers.len().max(1) as f64;
                for (i, per) in values.iter().enumerate() {
                    for (c, v) in per.iter().enumerate() {
                        let value = if which == 0 { v.0 } else { v.1 };
                        let (top, bottom) = (0.4 - c as f64 * 0.8 / k, 0.4 - (c + 1) as f64 * 0.8 / k);
                        let bar = [(0.0, m.y(i, top)), (value, m.y(i, bottom + 0.04))];
                        m.draw([Rectangle::new(bar, SERIES[c % SERIES.len()].filled())])?;
                    }
                }
                Ok(())
            })?;
        }
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// Escapes text for HTML.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// The page: title, the run's facts, the figures inline, the summary table.
fn page(figures: &[Figure], summary: &Summary, meta: &ReportMeta) -> String {
    let mut h = format!(
        "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{t}</title>\n<style>\n\
         body {{ font-family: sans-serif; color: #28303c; max-width: 1240px; margin: 1.5em auto; padding: 0 1em; }}\n\
         figure {{ margin: 1.5em 0; }} figcaption {{ max-width: 60em; }} svg {{ max-width: 100%; height: auto; }}\n\
         pre {{ overflow-x: auto; background: #f4f6f8; padding: 0.8em; font-size: 12px; }}\n\
         th {{ text-align: left; padding-right: 1em; }}\n</style>\n</head>\n<body>\n<h1>{t}</h1>\n<table>\n",
        t = esc(&meta.title)
    );
    h.push_str(&format!("<tr><th>command</th><td><code>{}</code></td></tr>\n", esc(&meta.command)));
    for (k, v) in &meta.versions {
        h.push_str(&format!("<tr><th>{}</th><td>{}</td></tr>\n", esc(k), esc(v)));
    }
    h.push_str(&format!(
        "<tr><th>runs</th><td>{} rows of {}: {} ok, {} invalid, {} failed, {} panicked</td></tr>\n</table>\n",
        summary.rows, summary.of, summary.ok, summary.invalid, summary.failed, summary.panicked
    ));
    for f in figures {
        let svg = f.svg.find("<svg").map_or(f.svg.as_str(), |i| &f.svg[i..]);
        h.push_str(&format!(
            "<figure>\n{svg}\n<figcaption>{} (<a href=\"{}\">{}</a>)</figcaption>\n</figure>\n",
            esc(&f.caption),
            esc(&f.file),
            esc(&f.file)
        ));
    }
    let described: Vec<String> = METRICS.iter().map(|(n, d)| format!("{n}: {d}")).collect();
    h.push_str(&format!(
        "<h2>Summary</h2>\n<pre>{}</pre>\n<h2>Metrics</h2>\n<pre>{}</pre>\n</body>\n</html>\n",
        esc(&summary.table()),
        esc(&described.join("\n"))
    ));
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn five_numbers_of_a_sample_with_an_outlier() {
        let xs = [1.0, 2.0, 3.0, 4.0, 100.0];
        let ([lo, q1, med, q3, hi], mean, out) = five(&xs);
        assert_eq!((lo, q1, med, q3, hi), (1.0, 2.0, 3.0, 4.0, 4.0));
        assert_eq!(mean, 22.0);
        assert_eq!(out, vec![100.0]);
    }

    #[test]
    fn tick_labels_are_short() {
        assert_eq!([tick(-0.0001), tick(0.5), tick(-20.0), tick(0.30000000000000004)], ["0", "0.5", "-20", "0.3"]);
    }

    #[test]
    fn span_pads_and_keeps_zero_when_asked() {
        let (lo, hi) = span([2.0, 4.0].into_iter(), true);
        assert!(lo < 0.0 && hi > 4.0);
        let (lo, hi) = span([2.0, 4.0].into_iter(), false);
        assert!(lo > 1.8 && lo < 2.0 && hi > 4.0);
        let (lo, hi) = span(std::iter::empty(), false);
        assert!(lo < 0.0 && hi > 0.0);
    }
}
