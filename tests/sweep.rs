//! Sweeps (`avi_playground::sweep` and `avi sweep`): the run list, variants,
//! pairing, the statistics, the rows' files, shards and threads, and the
//! runner's messages on bad input.
mod common;

use avi_playground::formats::presets;
use avi_playground::formats::scenario::Scenario;
use avi_playground::sim::controller::ControllerKind;
use avi_playground::sweep::rows::{metric_index, read_rows, Format, Row, RowWriter, Status, METRICS, ROW_SCHEMA};
use avi_playground::sweep::stats::Verdict;
use avi_playground::sweep::summary::{summarize, summarize_arrived};
use avi_playground::sweep::variants::{Vary, MAX_DRAWS};
use avi_playground::sweep::{Shard, Sweep, SweepSpec};
use std::collections::BTreeMap;

fn spec(scenes: &[&str]) -> SweepSpec {
    SweepSpec { scenes: scenes.iter().map(|s| s.to_string()).collect(), ..Default::default() }
}

fn jitter() -> Vary {
    Vary { obstacle_shift: 0.15, obstacle_size: 0.25, heading: 0.5, start: 0.1, goal: 0.1, ..Default::default() }
}

fn build(s: &SweepSpec) -> Sweep {
    Sweep::new(s, presets::load).unwrap()
}

#[test]
fn the_run_list_is_the_product_in_a_fixed_order() {
    let mut s = spec(&["paper-sim1", "corridor"]);
    s.set.insert("stiffness".into(), vec![1.into(), 2.into(), 3.into()]);
    s.set.insert("scan".into(), vec!["paper7".into(), "full360".into()]);
    s.seeds = vec![4, 5];
    s.variants = Some(4);
    s.vary = jitter();
    let sw = build(&s);
    let jobs = sw.jobs();
    assert_eq!(jobs.len(), 2 * 6 * 4 * 2 * 2);
    assert_eq!(sw.len(), jobs.len());
    assert!(jobs.iter().enumerate().all(|(i, j)| j.index == i));
    assert_eq!(sw.set_names, ["scan", "stiffness"]);
    assert_eq!(sw.points[1], ["paper7", "2"], "the last name varies fastest");
    // Controllers innermost: each variant's pair is adjacent.
    for p in jobs.chunks(2) {
        assert_eq!((p[0].controller, p[1].controller), (ControllerKind::Adaptive, ControllerKind::Conventional));
        assert_eq!(
            (p[0].scene, p[0].point, p[0].variant, p[0].seed),
            (p[1].scene, p[1].point, p[1].variant, p[1].seed)
        );
    }
    assert_eq!(jobs.last().unwrap().scene, 1);
    assert_eq!(jobs[0].variant, 1);
}

#[test]
fn shards_partition_the_run_list() {
    let mut s = spec(&["paper-sim1"]);
    s.seeds = (1..=7).collect();
    let jobs = build(&s).jobs();
    for n in 1..=5 {
        let mut seen: Vec<usize> = vec![];
        for k in 1..=n {
            let shard = Shard::parse(&format!("{k}/{n}")).unwrap();
            let mine: Vec<_> = jobs.iter().filter(|j| shard.has(j.index)).copied().collect();
            assert_eq!(build(&s).shard_jobs(shard), mine, "{k}/{n}");
            seen.extend(mine.iter().map(|j| j.index));
        }
        seen.sort_unstable();
        assert_eq!(seen, (0..jobs.len()).collect::<Vec<_>>(), "{n} shards");
    }
    for bad in ["3/2", "0/2", "1/0", "2", "a/b", "-1/2", ""] {
        assert!(Shard::parse(bad).is_err(), "{bad:?}");
    }
}

#[test]
fn variants_are_deterministic_bounded_and_independent() {
    let mut s = spec(&["paper-sim1"]);
    s.variants = Some(5);
    s.vary = jitter();
    let (a, b) = (build(&s), build(&s));
    let base = &a.scenes[0].scenario.file;
    let mut seen = vec![];
    for k in 1..=5 {
        let x = a.draw(0, k).scene.unwrap();
        assert_eq!(x.file, b.draw(0, k).scene.unwrap().file, "variant {k} is the same every time");
        let (bx, x0) = (x.file.unknown_obstacles[0].bbox, base.unknown_obstacles[0].bbox);
        let (c, c0) = ((bx[0] + bx[2]) / 2.0, (x0[0] + x0[2]) / 2.0);
        assert!((c - c0).abs() <= 0.15 + 1e-12, "box centre moved by at most 0.15 m");
        let (w, w0) = (bx[2] - bx[0], x0[2] - x0[0]);
        assert!(w >= 0.75 * w0 - 1e-12 && w <= 1.25 * w0 + 1e-12, "box width within 25 %");
        let dh = x.file.robots[0].start[2] - base.robots[0].start[2];
        assert!(dh.abs() <= 0.5);
        seen.push(x.file);
    }
    seen.dedup();
    assert_eq!(seen.len(), 5, "variants differ");
    // Turning one randomisation off leaves the others' draws as they were.
    let mut only_heading = s.clone();
    only_heading.vary = Vary { heading: 0.5, ..Default::default() };
    let h = build(&only_heading).draw(0, 3).scene.unwrap();
    let full = a.draw(0, 3).scene.unwrap();
    // (Both first draws are valid, so both come from draw 1's numbers.)
    assert_eq!((a.draw(0, 3).draws, build(&only_heading).draw(0, 3).draws), (1, 1));
    assert_eq!(h.file.robots[0].start[2], full.file.robots[0].start[2]);
    assert_ne!(h.file.robots[0].start[2], base.robots[0].start[2]);
    assert_eq!(h.file.unknown_obstacles, base.unknown_obstacles);
    // Another variant seed, other variants.
    let mut other = s.clone();
    other.variant_seed = 9;
    assert_ne!(build(&other).draw(0, 1).scene.unwrap().file, a.draw(0, 1).scene.unwrap().file);
}

#[test]
fn routes_move_sideways_and_turn_round_and_leave_the_other_draws_alone() {
    let mut s = spec(&["paper-sim2"]);
    s.variants = Some(200);
    s.vary = Vary { delay: 4.0, speed: 0.25, line: 0.6, flip: 1.0, ..Default::default() };
    let sw = build(&s);
    let base = &sw.scenes[0].scenario.file.dynamic_obstacles[0];
    // paper-sim2's person walks x = 4.1 from y = 0.3 to 3.8: the line moves in x only.
    let (mut flipped, mut shifts) = (0, vec![]);
    let mut only_timing = s.clone();
    only_timing.vary = Vary { delay: 4.0, speed: 0.25, ..Default::default() };
    let timing = build(&only_timing);
    for k in 1..=200 {
        let d = sw.draw(0, k).scene.unwrap().file.dynamic_obstacles[0].clone();
        let (a, b) = (d.waypoints[0], d.waypoints[1]);
        assert_eq!(a[0], b[0], "variant {k}: the route stays parallel to itself");
        let shift = a[0] - base.waypoints[0][0];
        assert!(shift.abs() <= 0.6 + 1e-12, "variant {k}: moved {shift} m");
        shifts.push(shift);
        let up = a[1] < b[1];
        flipped += usize::from(!up);
        assert_eq!([a[1].min(b[1]), a[1].max(b[1])], [0.3, 3.8], "variant {k}: the same crossing, either way");
        // The line and the flip are drawn after everything else.
        let t = timing.draw(0, k).scene.unwrap().file.dynamic_obstacles[0].clone();
        assert_eq!((t.start_delay_s, t.speed), (d.start_delay_s, d.speed), "variant {k}");
    }
    assert!((70..=130).contains(&flipped), "about half reversed: {flipped} of 200");
    assert!(shifts.iter().any(|x| *x < -0.4) && shifts.iter().any(|x| *x > 0.4), "the whole range is drawn");
    // flip above 1 is refused, with the range in the message.
    let mut bad = s.clone();
    bad.vary.flip = 2.0;
    let e = Sweep::new(&bad, presets::load).unwrap_err();
    assert!(e.contains("vary.flip") && e.contains("between 0 and 1"), "{e}");
}

/// A room with a box right by the robot's start.
fn boxed_start(box_json: &str) -> Scenario {
    common::inline(
        &common::room(60, 40).iter().map(String::as_str).collect::<Vec<_>>(),
        "[{\"start\":[0.5,1.0,0],\"goal\":[2.5,1.0]}]",
        &format!(",\"unknown_obstacles\":[{{\"box\":{box_json}}}]"),
    )
}

#[test]
fn invalid_draws_are_redrawn_or_reported_never_dropped() {
    // The box sits 0.2 m ahead: a 0.3 m shift puts the start inside it now and then.
    let near = boxed_start("[0.7,0.8,1.0,1.2]");
    let mut s = spec(&["near"]);
    s.variants = Some(40);
    s.vary = Vary { obstacle_shift: 0.3, ..Default::default() };
    let sw = Sweep::new(&s, |_| Ok(near.clone())).unwrap();
    let drawn: Vec<_> = (1..=40).map(|k| sw.draw(0, k)).collect();
    assert!(drawn.iter().all(|d| d.scene.is_ok()), "every variant found a valid draw");
    assert!(drawn.iter().any(|d| d.draws > 1), "some needed a re-draw");
    // A goal walled off whatever is drawn: reported as invalid rows. (A start
    // inside the box no longer loads at all: the scenario refuses it.)
    let mut walled: Vec<String> = common::room(60, 40);
    for row in &mut walled {
        row.replace_range(40..41, "#");
    }
    let inside = common::inline(
        &walled.iter().map(String::as_str).collect::<Vec<_>>(),
        "[{\"start\":[0.5,1.0,0],\"goal\":[2.5,1.0]}]",
        "",
    );
    let mut s = spec(&["inside"]);
    s.variants = Some(2);
    s.vary = Vary { heading: 0.3, ..Default::default() };
    let sw = Sweep::new(&s, |_| Ok(inside.clone())).unwrap();
    let rows: Vec<Row> = sw.jobs().iter().map(|j| sw.run(j, &sw.draw(j.scene, j.variant))).collect();
    assert_eq!(rows.len(), 4);
    for r in &rows {
        assert_eq!((r.status, r.draws), (Status::Invalid, MAX_DRAWS), "{r:?}");
        assert!(r.error.contains("robots[0]: no path connects the start to the goal"), "{}", r.error);
    }
    let sum = summarize(&rows).unwrap();
    assert_eq!((sum.invalid, sum.invalid_variants, sum.ok), (4, 2, 0));
    assert!(sum.table().contains("2 with no valid draw"), "{}", sum.table());
}

#[test]
fn every_controller_gets_the_same_variant() {
    let mut s = spec(&["paper-multi"]);
    s.variants = Some(3);
    s.vary = jitter();
    s.controllers = vec!["adaptive".into(), "conventional".into(), "goal_attracted".into()];
    s.duration_s = Some(1.0);
    let sw = build(&s);
    let mut given: BTreeMap<u32, Vec<Scenario>> = BTreeMap::new();
    for j in sw.jobs() {
        let d = sw.draw(j.scene, j.variant);
        sw.run_with(&j, &d, |sc, _| {
            let mut sc = sc.clone();
            assert!(sc.file.robots.iter().all(|r| r.controller == j.controller));
            sc.file.robots.iter_mut().for_each(|r| r.controller = ControllerKind::Adaptive);
            given.entry(j.variant).or_default().push(sc);
            Err("not run".into())
        });
    }
    for (k, scs) in given {
        assert_eq!(scs.len(), 3);
        assert!(scs.iter().all(|sc| sc.file == scs[0].file), "variant {k}: one scene for every controller");
    }
}

#[test]
fn a_panic_in_a_run_is_a_row() {
    let sw = build(&spec(&["paper-sim1"]));
    let j = sw.jobs()[0];
    let row = sw.run_with(&j, &sw.draw(0, 0), |_, _| panic!("boom"));
    assert_eq!(row.status, Status::Panicked);
    assert!(row.error.contains("boom"), "{}", row.error);
    assert!(row.metrics.is_empty());
    let sum = summarize(&[row]).unwrap();
    assert_eq!((sum.panicked, sum.ok), (1, 0));
}

/// A row of the given controller and variant with two metrics set.
fn synthetic(index: usize, of: usize, controller: &str, variant: u32, time: f64, rev: f64) -> Row {
    let mut metrics = vec![Some(0.0); METRICS.len()];
    metrics[metric_index("time_s").unwrap()] = Some(time);
    metrics[metric_index("omega_sign_reversals").unwrap()] = Some(rev);
    Row {
        index,
        of,
        scene: "s".into(),
        variant,
        draws: 1,
        controller: controller.into(),
        seed: 1,
        set: vec![],
        status: Status::Ok,
        error: String::new(),
        metrics,
    }
}

#[test]
fn summary_and_paired_differences_by_hand() {
    // Adaptive times 10, 12, 14; conventional 11, 15, 13: differences -1, -3, 1.
    let (ta, tc) = ([10.0, 12.0, 14.0], [11.0, 15.0, 13.0]);
    let mut rows = vec![];
    for k in 0..3 {
        rows.push(synthetic(2 * k, 6, "adaptive", k as u32 + 1, ta[k], 5.0));
        rows.push(synthetic(2 * k + 1, 6, "conventional", k as u32 + 1, tc[k], 9.0 + k as f64));
    }
    rows.reverse(); // any order
    let s = summarize(&rows).unwrap();
    assert_eq!((s.rows, s.of, s.ok), (6, 6, 6));
    let est = |g: usize, m: &str| s.groups[g].metrics.iter().find(|x| x.metric == m).unwrap().estimate;
    assert_eq!(s.groups[0].controller, "adaptive");
    let a = est(0, "time_s");
    assert_eq!((a.n, a.mean, a.sd), (3, Some(12.0), Some(2.0)));
    // t(0.975, 2) = 4.302653: half-width 4.302653 * 2 / sqrt(3).
    let half = 4.302653 * 2.0 / 3f64.sqrt();
    assert!((a.hi.unwrap() - 12.0 - half).abs() < 1e-5);
    let p = &s.paired[0];
    assert_eq!((p.a.as_str(), p.b.as_str(), p.pairs), ("adaptive", "conventional", 3));
    let d = p.metrics.iter().find(|x| x.metric == "time_s").unwrap();
    // Differences -1, -3, 1: mean -1, sd 2.
    assert_eq!((d.estimate.mean, d.estimate.sd), (Some(-1.0), Some(2.0)));
    assert!((d.estimate.lo.unwrap() - (-1.0 - half)).abs() < 1e-5);
    assert_eq!(d.verdict, Verdict::NoClearDifference);
    let r = p.metrics.iter().find(|x| x.metric == "omega_sign_reversals").unwrap();
    // 5 - (9, 10, 11) = -4, -5, -6: all below zero.
    assert_eq!((r.estimate.mean, r.verdict), (Some(-5.0), Verdict::Lower));
    // A run seen twice is refused.
    rows.push(rows[0].clone());
    assert!(summarize(&rows).unwrap_err().contains("appears twice"));
}

#[test]
fn only_the_runs_that_arrived_when_asked() {
    let mut rows = vec![];
    for k in 0..3 {
        for (i, c) in ["adaptive", "conventional"].iter().enumerate() {
            let mut r = synthetic(2 * k + i, 6, c, k as u32 + 1, 10.0 + k as f64, 1.0);
            r.metrics[metric_index("robots").unwrap()] = Some(2.0);
            r.metrics[metric_index("reached").unwrap()] = Some(if k == 1 && i == 1 { 1.0 } else { 2.0 });
            rows.push(r);
        }
    }
    let all = summarize(&rows).unwrap();
    assert_eq!((all.paired[0].pairs, all.left_out_not_arrived), (3, 0));
    let s = summarize_arrived(&rows).unwrap();
    assert_eq!((s.rows, s.of, s.left_out_not_arrived), (5, 6, 1));
    assert_eq!((s.groups[0].runs, s.groups[1].runs, s.paired[0].pairs), (3, 2, 2));
    assert!(s.table().contains("1 runs that ran are left out"), "{}", s.table());
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("avi-sweep-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn rows_read_back_exactly_from_csv_and_json_lines() {
    let mut s = spec(&["paper-sim1"]);
    s.variants = Some(2);
    s.vary = jitter();
    s.duration_s = Some(3.0);
    s.set.insert("scan".into(), vec!["paper7".into(), "full360".into()]);
    let sw = build(&s);
    let mut rows: Vec<Row> = sw.jobs().iter().map(|j| sw.run(j, &sw.draw(j.scene, j.variant))).collect();
    rows[1].status = Status::Failed;
    rows[1].error = "robots[0]: no path, \"quoted\", with commas".into();
    rows[1].metrics.clear();
    assert!(rows[0].metric("time_s").is_none() && rows[0].metric("omega_dot_rms").is_some());
    let dir = tmp("roundtrip");
    for (format, name) in [(Format::Csv, "rows.csv"), (Format::Jsonl, "rows.jsonl")] {
        let path = dir.join(name);
        let mut w = RowWriter::new(format, Box::new(std::fs::File::create(&path).unwrap()), &sw.set_names).unwrap();
        rows.iter().for_each(|r| w.write(r).unwrap());
        drop(w);
        let back = read_rows(&std::fs::read_to_string(&path).unwrap(), name).unwrap();
        assert_eq!(back, rows, "{name}");
        // Every row says its layout's version; another version is refused, by
        // name, and rows written before the field existed read as version 1.
        let text = std::fs::read_to_string(&path).unwrap();
        let schema = format!("\"schema\":{ROW_SCHEMA}");
        assert!(if format == Format::Csv {
            text.lines().next().unwrap().ends_with(",schema")
        } else {
            text.contains(&schema)
        });
        let other = if format == Format::Csv {
            text.replace(&format!(",{ROW_SCHEMA}\n"), ",7\n")
        } else {
            text.replace(&schema, "\"schema\":7")
        };
        let e = read_rows(&other, name).unwrap_err();
        let first = if format == Format::Csv { "line 2" } else { "line 1" };
        assert!(e.contains(first) && e.contains("schema \"7\"; this avi reads schema 1"), "{e}");
        let unversioned = if format == Format::Csv {
            text.replace(",schema\n", "\n").replace(&format!(",{ROW_SCHEMA}\n"), "\n")
        } else {
            text.replace(&format!(",{schema}"), "")
        };
        assert!(!unversioned.contains("schema"));
        assert_eq!(read_rows(&unversioned, name).unwrap(), rows, "{name} without its schema");
    }
    let e = read_rows("index,of\n1,x\n", "f.csv").unwrap_err();
    assert!(e.contains("f.csv") && e.contains("line 2"), "{e}");
    assert!(read_rows("a,b\n1,2\n", "g.csv").unwrap_err().contains("not the rows of a sweep"));
}

#[test]
fn a_row_carries_turning_in_place_no_progress_the_deadline_and_stuck_robots() {
    // paper-multi with the goal-attracted controller: one robot arrives, the
    // other three turn in place and get nowhere (measured: 133 s of turning in place).
    let mut s = spec(&["paper-multi"]);
    s.controllers = vec!["goal_attracted".into()];
    let sw = build(&s);
    let j = sw.jobs()[0];
    let row = sw.run(&j, &sw.draw(j.scene, j.variant));
    let w = common::run(&common::preset("paper-multi").with_controller(ControllerKind::GoalAttracted));
    let rs = w.reports();
    let max = |f: &dyn Fn(&avi_playground::sim::metrics::RobotReport) -> f64| rs.iter().map(f).fold(0.0, f64::max);
    assert_eq!(row.metric("arrived_in_time"), Some(rs.iter().filter(|r| r.arrived_in_time).count() as f64));
    assert_eq!(row.metric("stuck"), Some(rs.iter().filter(|r| r.stuck).count() as f64));
    assert_eq!(row.metric("turn_in_place_max_s"), Some(max(&|r| r.turn_in_place_max_s)));
    assert_eq!(row.metric("no_progress_max_s"), Some(max(&|r| r.no_progress_max_s)));
    let plans: Vec<f64> = rs.iter().filter_map(|r| r.first_plan_length_m).collect();
    assert_eq!(row.metric("first_plan_length_m"), Some(plans.iter().sum::<f64>() / plans.len() as f64));
    assert_eq!(
        (row.metric("reached"), row.metric("arrived_in_time"), row.metric("stuck")),
        (Some(1.0), Some(1.0), Some(3.0))
    );
    assert!(row.metric("turn_in_place_max_s").unwrap() > 100.0, "{row:?}");
    // The description names the thresholds the core applies.
    let (_, about) = METRICS[metric_index("stuck").unwrap()];
    use avi_playground::sim::metrics::{STUCK_NO_PROGRESS_S, STUCK_TURNING_S};
    assert!(
        about.contains(&format!("over {STUCK_NO_PROGRESS_S} s"))
            && about.contains(&format!("over {STUCK_TURNING_S} s")),
        "{about}"
    );
    // The summary's table shows them.
    let table = summarize(&[row]).unwrap().table();
    for m in ["arrived_in_time", "stuck", "turn_in_place_max_s", "no_progress_max_s"] {
        assert!(table.contains(m), "{m}: {table}");
    }
}

#[test]
fn bad_specs_name_what_is_wrong() {
    let with = |f: &dyn Fn(&mut SweepSpec)| {
        let mut s = spec(&["paper-sim1"]);
        f(&mut s);
        Sweep::new(&s, presets::load).unwrap_err()
    };
    let cases: Vec<(String, &str)> = vec![
        (with(&|s| s.scenes.clear()), "no scene"),
        (with(&|s| s.scenes.push("paper-sim1".into())), "given twice"),
        (with(&|s| s.scenes = vec!["nope".into()]), "nope"),
        (with(&|s| s.controllers = vec!["pid".into()]), "controllers"),
        (with(&|s| s.variants = Some(0)), "variants: 0"),
        (with(&|s| s.variants = Some(3)), "nothing is varied"),
        (with(&|s| s.vary.heading = 0.3), "--variants N"),
        (
            with(&|s| {
                s.variants = Some(1);
                s.vary.heading = 9.0
            }),
            "vary.heading",
        ),
        (with(&|s| _ = s.set.insert("stiffnes".into(), vec![1.into()])), "stiffnes: no such parameter"),
        (with(&|s| _ = s.set.insert("stiffness".into(), vec![(-1).into()])), "params.stiffness"),
        (with(&|s| _ = s.set.insert("stiffness".into(), vec!["x".into()])), "not a number"),
        (with(&|s| _ = s.set.insert("stiffness".into(), vec![])), "no values"),
        (with(&|s| s.seeds = vec![1, 1]), "seeds: 1 is given twice"),
        (with(&|s| s.duration_s = Some(-1.0)), "duration"),
    ];
    for (e, want) in cases {
        assert!(e.contains(want), "expected {want:?} in {e:?}");
    }
}

const SWEEP: &[&str] = &[
    "sweep",
    "paper-sim1",
    "paper-multi",
    "--variants",
    "3",
    "--vary",
    "obstacle_shift=0.15,obstacle_size=0.25,heading=0.5,start=0.1,goal=0.1",
    "--duration",
    "6",
    "--quiet",
];

fn sweep_to(dir: &std::path::Path, name: &str, extra: &[&str]) -> String {
    let csv = dir.join(name);
    let mut args = SWEEP.to_vec();
    args.extend(["--csv", csv.to_str().unwrap()]);
    args.extend(extra);
    let (code, _, err) = common::avi(&args);
    assert_eq!(code, 0, "{err}");
    std::fs::read_to_string(csv).unwrap()
}

#[test]
fn the_same_rows_on_any_thread_count_and_shards_add_up_to_the_whole() {
    let dir = tmp("shards");
    let one = sweep_to(&dir, "one.csv", &["--threads", "1"]);
    let two = sweep_to(&dir, "two.csv", &["--threads", "2"]);
    assert_eq!(one, two, "byte for byte, in run order");
    assert_eq!(one.lines().count(), 1 + 12);
    let s1 = sweep_to(&dir, "s1.csv", &["--shard", "1/2"]);
    let s2 = sweep_to(&dir, "s2.csv", &["--shard", "2/2", "--threads", "1"]);
    let body = |t: &str| t.lines().skip(1).map(str::to_string).collect::<Vec<_>>();
    let mut union = [body(&s1), body(&s2)].concat();
    union.sort_by_key(|l| l.split(',').next().unwrap().parse::<usize>().unwrap());
    assert_eq!(union, body(&one));
    // The summary of the two shards' files is the whole sweep's.
    let whole = dir.join("whole.json");
    sweep_to(&dir, "w.csv", &["--summary-json", whole.to_str().unwrap()]);
    let parts = dir.join("parts.json");
    let (code, out, err) = common::avi(&[
        "sweep",
        "--summarize",
        dir.join("s2.csv").to_str().unwrap(),
        dir.join("s1.csv").to_str().unwrap(),
        "--summary-json",
        parts.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("12 of 12 runs") && out.contains("adaptive - conventional (3 pairs)"), "{out}");
    assert_eq!(std::fs::read_to_string(whole).unwrap(), std::fs::read_to_string(parts).unwrap());
    // One shard alone is summarised with a warning that runs are missing.
    let (code, _, err) = common::avi(&["sweep", "--summarize", dir.join("s1.csv").to_str().unwrap()]);
    assert_eq!(code, 0);
    assert!(err.contains("6 of the sweep's 12 runs"), "{err}");
}

#[test]
fn a_row_is_what_avi_run_gives_on_the_exported_variant() {
    let dir = tmp("export");
    let jsonl = dir.join("rows.jsonl");
    let mut args = SWEEP.to_vec();
    args.extend(["--jsonl", jsonl.to_str().unwrap(), "--export-variants", dir.to_str().unwrap()]);
    let (code, _, err) = common::avi(&args);
    assert_eq!(code, 0, "{err}");
    let rows = read_rows(&std::fs::read_to_string(&jsonl).unwrap(), "rows.jsonl").unwrap();
    let row =
        rows.iter().find(|r| r.scene == "paper-multi" && r.variant == 2 && r.controller == "conventional").unwrap();
    let variant = dir.join("paper-multi-2.json");
    let (code, out, err) =
        common::avi(&["run", variant.to_str().unwrap(), "--controller", "conventional", "--duration", "6", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let robots = v["robots"].as_array().unwrap();
    let mean = |k: &str| robots.iter().map(|r| r[k].as_f64().unwrap()).sum::<f64>() / robots.len() as f64;
    assert_eq!(row.metric("omega_dot_rms"), Some(mean("omega_dot_rms")));
    assert_eq!(row.metric("cross_track_rms_m"), Some(mean("cross_track_rms_m")));
    assert_eq!(row.metric("sim_time_s"), v["sim_time_s"].as_f64());
}

#[test]
fn bad_sweep_input_exits_2_with_one_line() {
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["sweep", "nope"], "no preset of that name"),
        (vec!["sweep"], "no scene"),
        (vec!["sweep", "paper-sim1", "--set", "stiffnes=1,2"], "stiffnes: no such parameter"),
        (vec!["sweep", "paper-sim1", "--set", "stiffness=1,x"], "\"x\" is not a number"),
        (vec!["sweep", "paper-sim1", "--set", "stiffness"], "NAME=V1,V2"),
        (vec!["sweep", "paper-sim1", "--shard", "3/2"], "--shard"),
        (vec!["sweep", "paper-sim1", "--shard", "0/2"], "--shard"),
        (vec!["sweep", "paper-sim1", "--variants", "0", "--vary", "heading=0.1"], "variants: 0"),
        (vec!["sweep", "paper-sim1", "--variants", "x"], "--variants"),
        (vec!["sweep", "paper-sim1", "--variants", "2", "--vary", "wobble=1"], "no such randomisation"),
        (vec!["sweep", "paper-sim1", "--vary", "heading=0.2"], "--variants N"),
        (
            vec!["sweep", "paper-sim1", "--seeds", "1-999999", "--set", "stiffness=1,2,3"],
            "split the sweep with --shard",
        ),
        (vec!["sweep", "paper-sim1", "--seeds", "5-2"], "--seeds"),
        (vec!["sweep", "paper-sim1", "--controllers", "pid"], "controllers"),
        (vec!["sweep", "paper-sim1", "--file", "nope.json"], "nope.json"),
        (vec!["sweep", "--summarize"], "--summarize needs"),
        (vec!["sweep", "--summarize", "maps/paper-sim1.json"], "line"),
        (vec!["sweep", "--summarize", "Cargo.toml", "--threads", "2"], "does not apply"),
    ];
    common::assert_usage_errors(&cases);
    // Refused by the command line's parser, with its several-line message.
    common::assert_option_errors(&[(vec!["sweep", "paper-sim1", "--threads", "0"], "--threads")]);
}

#[test]
fn a_sweep_file_describes_the_same_sweep() {
    let dir = tmp("file");
    let file = dir.join("sweep.json");
    std::fs::write(
        &file,
        r#"{"scenes": ["paper-sim1"], "controllers": ["conventional", "adaptive"], "seeds": [1, 2],
            "set": {"scan": ["paper7"]}, "variants": 2, "vary": {"heading": 0.3}, "duration_s": 2}"#,
    )
    .unwrap();
    let (code, out, err) = common::avi(&["sweep", "--file", file.to_str().unwrap(), "--csv", "-", "--quiet"]);
    assert_eq!(code, 0, "{err}");
    let rows = read_rows(&out, "stdout").unwrap();
    assert_eq!(rows.len(), 2 * 2 * 2);
    assert_eq!(rows[0].controller, "conventional");
    assert_eq!(rows[0].set, [("scan".to_string(), "paper7".to_string())]);
    // Pairs in the controllers' own order, whatever order they are listed in.
    assert!(err.contains("adaptive - conventional (4 pairs)"), "{err}");
    std::fs::write(&file, r#"{"scenes": ["paper-sim1"], "variant": 2}"#).unwrap();
    let (code, _, err) = common::avi(&["sweep", "--file", file.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("variant"), "{err}");
}

#[test]
fn a_grid_too_big_to_run_is_refused_before_it_is_built() {
    // Ten parameters of ten values each: 10^10 points, more than a sweep runs.
    let mut s = spec(&["paper-sim1"]);
    for k in 0..10 {
        s.set.insert(format!("p{k}"), (0..10).map(serde_json::Value::from).collect());
    }
    let Err(e) = Sweep::new(&s, presets::load) else { panic!("a grid of 10^10 points was accepted") };
    assert!(e.contains("more than") && e.contains("points"), "{e}");
}
