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

mod figures;
mod panel;

use super::rows::{Row, METRICS, ROW_SCHEMA};
use super::summary::Summary;
use figures::{arrivals, differences, distributions};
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
                      (higher); hollow circle: no clear difference; cross: fewer than two pairs, no interval. \
                      Each row gives its number of pairs (metrics defined only when every robot arrived, as \
                      the last arrival, have fewer)."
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
            caption: "Per scene (or family) and controller, over the runs that ran: the share of robots at \
                      their goal, and collisions per run (every robot counted, parked ones included)."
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
    use super::figures::five;
    use super::panel::{span, tick};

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
