//! `avi sweep --report`: the figures and the page of a sweep's rows
//! (`avi_playground::sweep::report`), on rows made by hand, whose paired
//! differences are known, and on a real sweep.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use avi_playground::formats::presets;
use avi_playground::sweep::report::{build, regroup, ReportMeta, REPORT_METRICS};
use avi_playground::sweep::rows::{Row, METRICS};
use avi_playground::sweep::summary::summarize;
use avi_playground::sweep::variants::Vary;
use avi_playground::sweep::{Sweep, SweepSpec};

/// A row of `scene` with every metric `base`, `time_s` `time`.
fn row(index: usize, scene: &str, variant: u32, controller: &str, time: f64, base: f64) -> Row {
    let metrics = METRICS
        .iter()
        .map(|(m, _)| match *m {
            "time_s" => Some(time),
            "robots" => Some(2.0),
            "reached" => Some(if controller == "adaptive" { 2.0 } else { 1.0 }),
            "collisions" => Some(0.0),
            _ => Some(base + variant as f64 * 0.01),
        })
        .collect();
    common::ok_row(index, 12, scene, variant, controller, metrics)
}

/// Three variants of two scenes: adaptive arrives 5 s sooner on "a", and
/// the two are the same (up to noise) on "b".
fn known_rows() -> Vec<Row> {
    let mut rows = vec![];
    for (s, scene) in ["dir/a.json", "b"].iter().enumerate() {
        for v in 1..=3u32 {
            let i = s * 6 + (v as usize - 1) * 2;
            let noise = [0.3, -0.2, -0.1][v as usize - 1];
            let lead = if s == 0 { 5.0 } else { noise };
            rows.push(row(i, scene, v, "adaptive", 50.0 - lead + v as f64, 1.0));
            rows.push(row(i + 1, scene, v, "conventional", 50.0 + v as f64, 1.0));
        }
    }
    rows
}

fn meta() -> ReportMeta {
    ReportMeta { title: "test <report>".into(), command: "avi sweep a b --report out".into(), versions: vec![] }
}

#[test]
fn three_figures_inline_in_one_page() {
    let rows = known_rows();
    let r = build(&rows, &summarize(&rows).unwrap(), &meta()).unwrap();
    let files: Vec<&str> = r.figures.iter().map(|f| f.file.as_str()).collect();
    assert_eq!(files, ["differences.svg", "distributions.svg", "arrivals.svg"]);
    for f in &r.figures {
        assert!(f.svg.contains("<svg") && f.svg.trim_end().ends_with("</svg>"), "{} is an SVG document", f.file);
        assert!(r.html.contains(&f.svg[f.svg.find("<svg").unwrap()..]), "{} is inline in the page", f.file);
    }
    assert!(r.html.contains("test &lt;report&gt;"), "the title is escaped");
    assert!(r.html.contains("avi sweep a b --report out"));
    assert!(r.html.contains("12 rows of 12: 12 ok"));
    assert!(!r.html.contains("<script"), "the page runs nothing");
}

#[test]
fn the_forest_plot_marks_each_verdict_by_shape() {
    let rows = known_rows();
    let r = build(&rows, &summarize(&rows).unwrap(), &meta()).unwrap();
    let svg = &r.figures[0].svg;
    // Scene labels are file names without .json, one row each.
    assert!(svg.contains(">\na, 3 pairs\n<") && svg.contains(">\nb, 3 pairs\n<"), "row labels a and b");
    assert!(svg.contains("last arrival, s: adaptive − conventional"), "the panels say what minus what");
    // time_s: "a" is lower (one filled circle); reached: adaptive 1 higher on
    // both scenes, with no spread (two filled squares); every other metric
    // and scene: no clear difference (hollow circles).
    let filled = svg.matches("<circle").count() - svg.matches("fill=\"none\" stroke=\"#828C98\"").count();
    assert_eq!(filled, 1, "one lower verdict, a filled circle");
    assert_eq!(svg.matches("fill=\"#C8501E\" stroke=\"none\"").count(), 2, "two higher verdicts, squares");
    let hollow = svg.matches("<circle").count() - filled;
    assert_eq!(hollow, REPORT_METRICS.len() * 2 - 3, "the rest: hollow circles");
    // The filled circle sits on row "a" of its panel (the third: last arrival).
    let filled_at = svg.find("fill=\"#1E6EC8\" stroke=\"none\"").unwrap();
    let start = svg[..filled_at].rfind("<circle").unwrap();
    let cy: i64 = {
        let v = &svg[start..][svg[start..].find("cy=\"").unwrap() + 4..];
        v[..v.find('"').unwrap()].parse().unwrap()
    };
    let panel = svg.find("last arrival, s: adaptive").unwrap();
    let label = panel + svg[panel..].find(">\na, 3 pairs\n<").unwrap();
    let text_start = svg[..label].rfind("<text").unwrap();
    let ly: i64 = {
        let v = &svg[text_start..][svg[text_start..].find(" y=\"").unwrap() + 4..];
        v[..v.find('"').unwrap()].parse().unwrap()
    };
    // Within a pixel of rounding (the rows are 18 px apart).
    assert!((cy - ly).abs() <= 1, "the lower verdict of scene a is drawn on a's row: {cy} against {ly}");
}

#[test]
fn the_same_rows_give_the_same_report() {
    let rows = known_rows();
    let mut shuffled = rows.clone();
    shuffled.reverse();
    let a = build(&rows, &summarize(&rows).unwrap(), &meta()).unwrap();
    let b = build(&shuffled, &summarize(&shuffled).unwrap(), &meta()).unwrap();
    assert_eq!(a.html, b.html);
}

#[test]
fn regrouped_rows_pair_within_their_family() {
    let rows = known_rows();
    let family = |s: &str| Ok::<_, String>(if s.contains('a') { "fa".to_string() } else { "fb".to_string() });
    let g = regroup(&rows, family).unwrap();
    let s = summarize(&g).unwrap();
    assert_eq!(s.paired.len(), 2);
    assert_eq!(s.paired[0].pairs, 3, "three pairs of family fa");
    let bad = regroup(&rows, |s: &str| Err(format!("{s} has no family")));
    assert_eq!(bad.unwrap_err(), "dir/a.json has no family");
}

#[test]
fn a_real_sweep_reports_every_metric() {
    let spec = SweepSpec {
        scenes: vec!["paper-sim1".into()],
        variants: Some(4),
        vary: Vary { heading: 0.5, start: 0.1, ..Default::default() },
        ..Default::default()
    };
    let sw = Sweep::new(&spec, presets::load).unwrap();
    let rows: Vec<Row> = sw.jobs().iter().map(|j| sw.run(j, &sw.draw(j.scene, j.variant))).collect();
    let r = build(&rows, &summarize(&rows).unwrap(), &meta()).unwrap();
    for (_, axis) in REPORT_METRICS {
        let shown = axis.replace('&', "&amp;");
        assert!(r.figures[1].svg.contains(&shown), "the distributions show {axis}");
    }
    assert!(r.figures[2].svg.contains("adaptive") && r.figures[2].svg.contains("conventional"));
}

#[test]
fn avi_sweep_writes_the_report_and_rows_read_back_give_the_same_figures() {
    let dir = std::env::temp_dir().join(format!("avi-report-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (direct, again, rows) = (dir.join("direct"), dir.join("again"), dir.join("rows.csv"));
    let (d, r) = (direct.to_str().unwrap(), rows.to_str().unwrap());
    let args =
        ["sweep", "paper-sim1", "--variants", "3", "--vary", "heading=0.5", "--quiet", "--csv", r, "--report", d];
    let (code, _, err) = common::avi(&args);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = common::avi(&["sweep", "--summarize", r, "--report", again.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    for f in ["differences.svg", "distributions.svg", "arrivals.svg"] {
        let a = std::fs::read_to_string(direct.join(f)).unwrap();
        assert_eq!(a, std::fs::read_to_string(again.join(f)).unwrap(), "{f}");
    }
    let html = std::fs::read_to_string(direct.join("index.html")).unwrap();
    assert!(html.contains("avi sweep paper-sim1 --variants 3") && html.contains("defaults of paper-sim1"));
    // A folder that cannot be made is an error of the run, not a panic.
    let (code, _, err) = common::avi(&["sweep", "--summarize", r, "--report", "/proc/no/such/dir"]);
    assert_eq!(code, 1);
    assert!(err.contains("--report /proc/no/such/dir"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}
