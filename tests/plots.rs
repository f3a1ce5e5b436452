//! The page's plots, natively: each plot's frame (its series, one path per
//! series and run, its ranges, nothing non-finite with no or one sample),
//! and the SVG writer (well-formed XML, text escaped, the canvas's state
//! commands followed, one plot alone and one in compare mode against golden
//! documents, tests/golden/plots/*.svg; `AVI_GOLDEN=write cargo test --test
//! plots` rewrites them).

use avi_playground::edit::editor::Editor;
use avi_playground::formats::presets;
use avi_playground::sim::controller::ControllerKind;
use avi_playground::sim::metrics::TelemetryRow;
use avi_playground::sim::world::World;
use avi_playground::view::frame::{line, Align, Baseline, FixedWidth, Frame, Layer, Shape, Sub};
use avi_playground::view::plots::{self, Axes, Plot, PlotInput, PlotRequest, PLOTS};
use avi_playground::view::{svg, Camera, Input, Trails, Ui};
use glam::DVec2;
use std::path::PathBuf;

const SIZE: DVec2 = DVec2::new(300.0, 110.0);

/// Plot `plot` of `runs` at 300 x 110 CSS px, dpr 1.
fn plot_of(plot: Plot, runs: &[&[TelemetryRow]], names: Option<[&str; 2]>) -> (Frame, Axes) {
    let mut f = Frame::default();
    let input = PlotInput { runs, names, size: SIZE, dpr: 1.0, measure: &FixedWidth(0.55) };
    let axes = plots::build(&mut f, plot, &input);
    (f, axes)
}

/// The default preset's world after `steps` steps, under `controller` if given.
fn world(steps: u32, controller: Option<ControllerKind>) -> World {
    let ed = Editor::new(presets::load(presets::DEFAULT_PRESET).unwrap());
    let dt = ed.scenario().file.sim.dt;
    let mut w = ed.build_world();
    if let Some(c) = controller {
        w = w.with_controller(c);
    }
    for _ in 0..steps {
        w.step(dt);
    }
    w
}

fn series_paths(f: &Frame) -> Vec<&Shape> {
    f.shapes.iter().filter(|s| matches!(s, Shape::Path { layer: Layer::PlotSeries, .. })).collect()
}

/// Every coordinate the frame draws at is finite.
fn all_finite(f: &Frame) -> bool {
    let subs = f.subs.iter().all(|s| match *s {
        Sub::Circle { c, r } | Sub::Wedge { c, r, .. } => c.is_finite() && r.is_finite(),
        Sub::Rect { min, size } => min.is_finite() && size.is_finite(),
        Sub::Poly { points, .. } => f.poly_points(points).iter().all(|p| p.is_finite()),
    });
    let shapes = f.shapes.iter().all(|s| match s {
        Shape::Text { at, text, .. } => at.is_finite() && !text.contains("NaN") && !text.contains("inf"),
        _ => true,
    });
    subs && shapes
}

fn row(t: f64, v: f64, w: f64) -> TelemetryRow {
    TelemetryRow { t, v, w, k: 2.0, d: 1.0, cross_track: -0.01 * t, ..TelemetryRow::default() }
}

#[test]
fn each_plot_draws_one_path_per_series_and_run() {
    let (a, b) = (world(300, None), world(300, Some(ControllerKind::Conventional)));
    let (ra, rb) = (&a.robots[0].telemetry[..], &b.robots[0].telemetry[..]);
    assert!(ra.len() > 100 && rb.len() > 100, "{} and {} rows", ra.len(), rb.len());
    let counts: Vec<usize> = PLOTS.iter().map(|p| p.series().len()).collect();
    assert_eq!(counts, [2, 2, 1], "V and ω, K and D, e");
    for p in PLOTS {
        let (f, _) = plot_of(p, &[ra], None);
        assert_eq!(series_paths(&f).len(), p.series().len(), "{p:?} alone");
        let (f, _) = plot_of(p, &[ra, rb], Some(["adaptive", "conventional"]));
        let paths = series_paths(&f);
        assert_eq!(paths.len(), 2 * p.series().len(), "{p:?} in compare mode");
        let dashed = paths.iter().filter(|s| matches!(s, Shape::Path { stroke: Some(s), .. } if !s.dash.is_empty()));
        assert_eq!(dashed.count(), p.series().len(), "{p:?}: the second run dashed");
        let texts: Vec<&str> = f
            .shapes
            .iter()
            .filter_map(|s| if let Shape::Text { text, .. } = s { Some(text.as_str()) } else { None })
            .collect();
        assert!(texts.contains(&"1: adaptive") && texts.contains(&"2: conventional"), "{texts:?}");
        assert!(texts.contains(&p.title()), "{texts:?}");
        assert!(p.series().iter().all(|s| texts.contains(&s.label)), "{texts:?}");
    }
}

#[test]
fn the_axes_span_the_values_and_the_time() {
    let rows: Vec<TelemetryRow> = (0..=40).map(|i| row(0.1 * f64::from(i), 0.2 - 0.01 * f64::from(i), 0.5)).collect();
    let (f, axes) = plot_of(Plot::Speeds, &[&rows], None);
    // V from 0.2 down to -0.2, ω 0.5: the range -0.2 .. 0.5, padded 8 % of 0.7 on each side.
    let (lo, hi) = (-0.2 - 0.056, 0.5 + 0.056);
    assert!((axes.lo - lo).abs() < 1e-9 && (axes.hi - hi).abs() < 1e-9, "{axes:?}");
    assert_eq!(axes.t_max, 4.0);
    // The series fill the data area: x from 38 to 292 px, y inside 16 .. 92.
    for s in series_paths(&f) {
        let Shape::Path { subs, .. } = s else { unreachable!() };
        let Sub::Poly { points, .. } = f.subs[subs.start as usize] else { panic!("a polyline") };
        let p = f.poly_points(points);
        assert_eq!(p.len(), 41);
        assert!((p[0].x - 38.0).abs() < 1e-9 && (p[40].x - 292.0).abs() < 1e-9, "{:?} .. {:?}", p[0], p[40]);
        assert!(p.iter().all(|q| q.y > 16.0 && q.y < 92.0));
    }
    // The zero line, as the values cross 0; the time axis names its end.
    let zero = f.shapes.iter().filter(|s| matches!(s, Shape::Path { layer: Layer::PlotAxes, .. })).count();
    assert_eq!(zero, 2, "grid lines and the zero line");
    assert!(f.shapes.iter().any(|s| matches!(s, Shape::Text { text, .. } if text == "t (s) 0 … 4.0")));
    // The gains never reach 0: no zero line; K = 2, D = 1.
    let (f, axes) = plot_of(Plot::Gains, &[&rows], None);
    assert!((axes.lo - (1.0 - 0.08)).abs() < 1e-9 && (axes.hi - 2.08).abs() < 1e-9, "{axes:?}");
    assert_eq!(f.shapes.iter().filter(|s| matches!(s, Shape::Path { layer: Layer::PlotAxes, .. })).count(), 1);
}

#[test]
fn no_samples_one_sample_and_gaps_draw_nothing_non_finite() {
    for p in PLOTS {
        let (f, axes) = plot_of(p, &[], None);
        assert!(series_paths(&f).is_empty() && all_finite(&f), "{p:?} with no robot");
        assert_eq!(axes, Axes { t_max: 1.0, lo: -0.08, hi: 1.08 });
        let (f, _) = plot_of(p, &[&[], &[]], Some(["adaptive", "conventional"]));
        assert!(series_paths(&f).is_empty() && all_finite(&f), "{p:?} with no rows");
        let one = [row(0.0, 0.0, 0.0)];
        let (f, axes) = plot_of(p, &[&one], None);
        assert!(all_finite(&f) && axes.lo < axes.hi, "{p:?} with one row: {axes:?}");
        assert_eq!(series_paths(&f).len(), p.series().len(), "{p:?}: one point per series");
    }
    // A non-finite value is left out of its line; the range is the finite values'.
    let rows = [row(0.0, 0.1, 0.0), row(0.1, f64::NAN, f64::INFINITY), row(0.2, 0.3, 0.0)];
    let (f, axes) = plot_of(Plot::Speeds, &[&rows], None);
    assert!(all_finite(&f) && (axes.hi - (0.3 + 0.024)).abs() < 1e-9, "{axes:?}");
    let lengths: Vec<usize> = f
        .subs
        .iter()
        .filter_map(|s| if let Sub::Poly { points, .. } = s { Some(f.poly_points(*points).len()) } else { None })
        .collect();
    assert_eq!(lengths[lengths.len() - 2..], [2, 2], "V and ω without their non-finite sample");
    // A zoomed-out canvas or a small one still draws finite frames.
    let mut f = Frame::default();
    let input =
        PlotInput { runs: &[&rows], names: None, size: DVec2::new(1.0, 1.0), dpr: 3.0, measure: &FixedWidth(0.55) };
    plots::build(&mut f, Plot::CrossTrack, &input);
    assert!(all_finite(&f));
}

#[test]
fn plots_are_named_and_a_bad_name_lists_them() {
    for p in PLOTS {
        assert_eq!(Plot::parse(p.name()), Ok(p));
    }
    let e = Plot::parse("speed").unwrap_err();
    assert!(e.contains("\"speed\"") && e.contains("speeds, gains, cross-track"), "{e}");
}

#[test]
fn a_request_names_its_plot_robot_and_size_or_says_what_is_wrong() {
    let (a, b) = (world(20, None), world(20, Some(ControllerKind::Conventional)));
    let req = |plot: &str, robot, width, dpr| PlotRequest { plot: plot.into(), robot, width, height: 110.0, dpr };
    let build = |r: &PlotRequest| plots::build_for(&mut Frame::default(), r, &[&a, &b], None, &FixedWidth(0.55));
    let ok = build(&req("gains", Some(0), 300.0, 2.0)).unwrap();
    assert_eq!(ok.t_max, 1.0);
    assert_eq!(req("gains", Some(0), 300.4, 2.5).device_size(), (751, 275));
    assert_eq!(build(&req("gains", None, 300.0, 1.0)).unwrap(), Axes { t_max: 1.0, lo: -0.08, hi: 1.08 });
    assert_eq!(
        build(&req("gain", Some(0), 300.0, 1.0)).unwrap_err(),
        "plot \"gain\": no such plot (the plots are speeds, gains, cross-track)"
    );
    assert_eq!(build(&req("gains", Some(1), 300.0, 1.0)).unwrap_err(), "plot gains: no robot 1 (there are 1)");
    for (w, dpr) in [(0.0, 1.0), (300.0, f64::NAN), (-3.0, 1.0), (300.0, 0.0), (9000.0, 2.0), (f64::INFINITY, 1.0)] {
        let e = build(&req("speeds", Some(0), w, dpr)).unwrap_err();
        assert!(e.starts_with("plot speeds: ") && e.contains("no size to draw at"), "{w} at {dpr}: {e}");
    }
}

/// Checks that `doc` is well-formed XML (one root, tags nested and closed, attributes quoted and
/// unique, `&` only in entities, no `<` in text or values); returns the element names in order.
fn well_formed(doc: &str) -> Result<Vec<String>, String> {
    let entity = |s: &str| -> Result<(), String> {
        let mut rest = s;
        while let Some(i) = rest.find('&') {
            let end = rest[i..].find(';').ok_or(format!("a bare & in {s:?}"))?;
            let name = &rest[i + 1..i + end];
            let ok = ["amp", "lt", "gt", "quot", "apos"].contains(&name)
                || name.strip_prefix('#').is_some_and(|n| n.chars().all(|c| c.is_ascii_digit()) && !n.is_empty());
            if !ok {
                return Err(format!("entity &{name}; in {s:?}"));
            }
            rest = &rest[i + end..];
        }
        Ok(())
    };
    let mut doc = doc.trim();
    if let Some(rest) = doc.strip_prefix("<?xml") {
        doc = rest[rest.find("?>").ok_or("the declaration is not closed")? + 2..].trim_start();
    }
    let (mut stack, mut names, mut roots) = (Vec::<String>::new(), Vec::new(), 0);
    let mut rest = doc;
    while let Some(i) = rest.find('<') {
        let text = &rest[..i];
        if stack.is_empty() && !text.trim().is_empty() {
            return Err(format!("text outside the root: {text:?}"));
        }
        entity(text)?;
        let end = rest[i..].find('>').ok_or("a tag is not closed")? + i;
        let tag = &rest[i + 1..end];
        rest = &rest[end + 1..];
        if let Some(name) = tag.strip_prefix('/') {
            let open = stack.pop().ok_or(format!("</{name}> closes nothing"))?;
            if open != name.trim() {
                return Err(format!("<{open}> closed by </{name}>"));
            }
            continue;
        }
        let empty = tag.ends_with('/');
        let body = tag.trim_end_matches('/');
        let name = body.split_whitespace().next().ok_or("an empty tag")?.to_string();
        let mut attrs = &body[name.len()..];
        let mut seen = Vec::new();
        while !attrs.trim().is_empty() {
            let eq = attrs.find("=\"").ok_or(format!("an unquoted attribute in <{name}>: {attrs:?}"))?;
            let key = attrs[..eq].trim().to_string();
            let close = attrs[eq + 2..].find('"').ok_or("an attribute value is not closed")? + eq + 2;
            let value = &attrs[eq + 2..close];
            if value.contains('<') || key.is_empty() || key.contains(char::is_whitespace) || seen.contains(&key) {
                return Err(format!("attribute {key:?}={value:?} of <{name}>"));
            }
            entity(value)?;
            seen.push(key);
            attrs = &attrs[close + 1..];
        }
        if stack.is_empty() {
            roots += 1;
        }
        names.push(name.clone());
        if !empty {
            stack.push(name);
        }
    }
    if !stack.is_empty() || roots != 1 || !rest.trim().is_empty() {
        return Err(format!("{roots} roots, {stack:?} left open, {rest:?} after the root"));
    }
    Ok(names)
}

#[test]
fn the_xml_check_catches_what_is_not_well_formed() {
    assert!(well_formed("<svg><g><path d=\"M0 0\"/></g></svg>").is_ok());
    for bad in [
        "<svg><g></svg>",
        "<svg>a < b</svg>",
        "<svg>a & b</svg>",
        "<svg x=1></svg>",
        "<a/><b/>",
        "<svg x=\"1\" x=\"2\"/>",
    ] {
        assert!(well_formed(bad).is_err(), "{bad}");
    }
}

#[test]
fn the_svg_is_well_formed_with_text_escaped() {
    let mut f = Frame::default();
    f.push(Shape::Transform([2.0, 0.0, 0.0, 2.0, 0.0, 0.0]));
    let text = "<V> & \"ω\" 'x'".to_string();
    f.push(Shape::Text {
        layer: Layer::PlotLabels,
        at: DVec2::new(4.0, 5.0),
        text,
        font: "600 13px system-ui",
        align: Align::Right,
        baseline: Baseline::Top,
        color: "rgba(1, 2, 3, 0.5)",
    });
    f.push(Shape::Save);
    f.push(Shape::Translate(DVec2::new(10.0, 20.0)));
    f.push(Shape::Clip { min: DVec2::ZERO, size: DVec2::new(50.0, 40.0) });
    f.push(Shape::Scale(0.5));
    f.begin();
    f.circle(DVec2::new(1.0, 2.0), 3.0);
    f.wedge(DVec2::new(0.0, 0.0), 5.0, (0.0, 1.0), false);
    f.wedge(DVec2::new(0.0, 0.0), 5.0, (0.0, 7.0), true);
    f.end(Layer::Forces, None, line("#123", 1.0));
    f.push(Shape::Restore);
    f.push(Shape::Save);
    f.push(Shape::Clip { min: DVec2::ZERO, size: DVec2::ONE });
    let doc = svg::write(&f, DVec2::new(120.0, 80.0), 2.0);
    let names = well_formed(&doc).unwrap_or_else(|e| panic!("{e}\n{doc}"));
    assert_eq!(names, ["svg", "text", "clipPath", "rect", "g", "path", "clipPath", "rect", "g"]);
    assert!(doc.contains(">&lt;V&gt; &amp; &quot;ω&quot; &apos;x&apos;</text>"), "{doc}");
    assert!(doc.contains("fill=\"rgb(1,2,3)\" fill-opacity=\"0.5\"") && doc.contains("font-weight=\"600\""), "{doc}");
    // The text at dpr 2 under the frame's Transform(2) is in CSS px: no transform; the path is translated, scaled.
    assert!(doc.contains("<text x=\"4\" y=\"5\" font-family=\"system-ui, sans-serif\" font-size=\"13\""), "{doc}");
    assert!(doc.contains("transform=\"matrix(0.5 0 0 0.5 10 20)\"/>"), "{doc}");
    assert!(doc.contains("width=\"120\" height=\"80\" viewBox=\"0 0 120 80\""), "{doc}");
}

#[test]
fn every_preset_frame_writes_well_formed_svg() {
    for name in presets::names() {
        let ed = Editor::new(presets::load(name).unwrap());
        let w = ed.build_world();
        let mut cam = Camera { css_w: 480.0, css_h: 320.0, dpr: 2.0, ..Camera::default() };
        cam.fit(w.known().origin(), w.known().extent());
        let mut trails = Trails::default();
        trails.update(&w, 1);
        let ui = Ui::default();
        let input = Input {
            world: &w,
            trails: &trails,
            twin: None,
            cam: &cam,
            ui: &ui,
            measure: &FixedWidth(0.55),
            hide_stall_rings: false,
        };
        let mut f = Frame::default();
        avi_playground::view::build(&mut f, &input);
        let doc = svg::write(&f, DVec2::new(480.0, 320.0), 2.0);
        well_formed(&doc).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(!doc.contains("NaN") && !doc.contains("inf"), "{name}");
    }
}

fn golden(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("tests/golden/plots/{name}.svg"))
}

#[test]
fn plots_as_svg_match_their_golden_documents() {
    let (a, b) = (world(400, None), world(400, Some(ControllerKind::Conventional)));
    let (ra, rb) = (&a.robots[0].telemetry[..], &b.robots[0].telemetry[..]);
    let write = std::env::var("AVI_GOLDEN").is_ok_and(|v| v == "write");
    let mut differ = Vec::new();
    for (name, plot, runs, names) in [
        ("speeds", Plot::Speeds, vec![ra], None),
        ("gains-compare", Plot::Gains, vec![ra, rb], Some(["adaptive", "conventional"])),
    ] {
        let (f, _) = plot_of(plot, &runs, names);
        let doc = svg::write(&f, SIZE, 1.0);
        let names = well_formed(&doc).unwrap_or_else(|e| panic!("{name}: {e}"));
        let paths = doc.lines().filter(|l| l.starts_with("<path") && l.contains("stroke-width=\"1.4\"")).count();
        assert_eq!(
            paths,
            runs.len() * plot.series().len() + if runs.len() > 1 { 2 } else { 0 },
            "{name}: series and legend lines"
        );
        // Ticks and axis, the title, each series' label and its name at its line's end, the runs' legend.
        assert_eq!(
            names.iter().filter(|n| *n == "text").count(),
            5 + 1 + 2 * plot.series().len() + 2 * (runs.len() - 1)
        );
        let file = golden(name);
        if write {
            std::fs::create_dir_all(file.parent().unwrap()).unwrap();
            std::fs::write(&file, &doc).unwrap();
        } else if std::fs::read_to_string(&file).ok().as_deref() != Some(doc.as_str()) {
            let out = std::env::temp_dir().join(format!("avi-plot-{name}.svg"));
            std::fs::write(&out, &doc).unwrap();
            differ.push(format!("{name} (drawn now: {})", out.display()));
        }
    }
    assert!(differ.is_empty(), "plots unlike their golden documents (AVI_GOLDEN=write rewrites them): {differ:?}");
}
