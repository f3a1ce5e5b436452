//! The report's three figures: the forest plot of the paired differences,
//! the box plots per controller, the arrivals and collisions.

use super::panel::{err, grid_size, panel, short, span, RowMarks, HIGHER, INK, LOWER, MUTED, SERIES};
use super::REPORT_METRICS;
use crate::sweep::rows::{Row, Status};
use crate::sweep::stats::{Estimate, Verdict};
use crate::sweep::summary::Summary;
use plotters::prelude::*;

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
            label.push_str(&format!(", {} pairs", p.pairs));
            (label, p.metrics.iter().map(|m| (m.metric, m.estimate, m.verdict)).collect())
        })
        .collect()
}

/// What the differences are of: "adaptive − conventional" when every pair
/// is of the same two controllers, else "difference" (the rows name theirs).
fn difference_of(summary: &Summary) -> String {
    match summary.paired.first() {
        Some(p) if summary.paired.iter().all(|q| q.a == p.a && q.b == p.b) => format!("{} − {}", p.a, p.b),
        _ => "difference".into(),
    }
}

/// The forest plot of every pair's differences, a panel per metric.
pub(super) fn differences(summary: &Summary) -> Result<String, String> {
    let rows = pair_rows(summary);
    let of = difference_of(summary);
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
            let ends = cells.iter().flat_map(|c| [c.1.lo, c.1.hi, c.1.mean]).flatten().filter(|x| x.is_finite());
            panel(area, &format!("{axis}: {of}"), &labels, span(ends, true), |m| {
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
    let Some(mean) = e.mean.filter(|x| x.is_finite()) else { return Ok(()) };
    let y = m.y(i, 0.0);
    let colour = match v {
        Verdict::Lower => LOWER,
        Verdict::Higher => HIGHER,
        _ => MUTED,
    };
    if let (Some(lo), Some(hi)) = (e.lo.filter(|x| x.is_finite()), e.hi.filter(|x| x.is_finite())) {
        m.draw([PathElement::new(vec![(lo, y), (hi, y)], colour.stroke_width(2))])?;
    }
    match v {
        Verdict::Lower => m.draw([Circle::new((mean, y), 4, colour.filled())]),
        Verdict::Higher => m.draw([EmptyElement::at((mean, y)) + Rectangle::new([(-4, -4), (4, 4)], colour.filled())]),
        Verdict::NoClearDifference => m.draw([Circle::new((mean, y), 4, colour.stroke_width(2))]),
        // A cross: fewer than two pairs, so no interval and no verdict.
        Verdict::TooFewPairs => m.draw([
            EmptyElement::at((mean, y)) + PathElement::new(vec![(-4, -4), (4, 4)], colour.stroke_width(2)),
            EmptyElement::at((mean, y)) + PathElement::new(vec![(-4, 4), (4, -4)], colour.stroke_width(2)),
        ]),
    }
}

/// Quartiles, whiskers (to the furthest value within 1.5 IQR), mean and the
/// values beyond the whiskers, of a non-empty sorted sample.
pub(super) fn five(sorted: &[f64]) -> ([f64; 5], f64, Vec<f64>) {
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
pub(super) fn distributions(rows: &[Row]) -> Result<String, String> {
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

/// Per scene (or family) and controller, over the runs that ran: robots
/// arrived / robots, and collisions per run. None when no run ran (runs
/// with no valid variant or that could not plan are left out; the page's
/// summary counts them).
fn arrival_shares(rows: &[Row], scene: &str, controller: &str) -> Option<(f64, f64)> {
    let ok: Vec<&Row> =
        rows.iter().filter(|r| r.scene == scene && r.controller == controller && r.status == Status::Ok).collect();
    let robots: f64 = ok.iter().filter_map(|r| r.metric("robots")).sum();
    if ok.is_empty() || robots <= 0.0 {
        return None;
    }
    let reached: f64 = ok.iter().filter_map(|r| r.metric("reached")).sum();
    let collisions: f64 = ok.iter().filter_map(|r| r.metric("collisions")).sum();
    Some((reached / robots, collisions / ok.len() as f64))
}

/// Two panels of bars: arrived share and collisions per run.
pub(super) fn arrivals(rows: &[Row]) -> Result<String, String> {
    let (scenes, controllers) = blocks(rows);
    let labels: Vec<String> = scenes.iter().map(|s| short(s)).collect();
    let values: Vec<Vec<Option<(f64, f64)>>> =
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
            let xs = values.iter().flatten().flatten().map(|v| if which == 0 { v.0 } else { v.1 });
            let x = if which == 0 { (0.0, 1.0) } else { (0.0, span(xs, true).1) };
            panel(area, titles[which], &labels, x, |m| {
                let k = controllers.len().max(1) as f64;
                for (i, per) in values.iter().enumerate() {
                    for (c, v) in per.iter().enumerate() {
                        let (top, bottom) = (0.4 - c as f64 * 0.8 / k, 0.4 - (c + 1) as f64 * 0.8 / k);
                        let Some(v) = v else {
                            let style = ("sans-serif", 11).into_font().color(&MUTED);
                            m.draw([Text::new("no runs", (0.0, m.y(i, top)), style)])?;
                            continue;
                        };
                        let value = if which == 0 { v.0 } else { v.1 };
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
