//! The generalisation suite (`avi_playground::sweep::suite`, `avi suite`):
//! the committed split, the generator's promises (reachable goals, starts
//! and goals apart, time limits, refused draws counted, the same files for
//! the same seed), the runner's commands, and the CI slice: about 20 small
//! scenes of the `choose` half run in-process against the committed
//! thresholds of `tests/data/suite/thresholds.json`.
mod common;

use avi_playground::formats::scenario::{FileSource, Scenario};
use avi_playground::sim::world::World;
use avi_playground::sweep::rows::{Row, Status};
use avi_playground::sweep::suite::{
    family_results, family_table, generate, time_bound, FamilyResult, Half, Manifest, Options, Split, Suite, FAMILIES,
    MAPS, MIN_SEPARATION, MIN_TRAVEL, SPLIT_JSON,
};
use avi_playground::sweep::{Sweep, SweepSpec};
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// FNV-1a of the committed split's text.
const SPLIT_FNV: u64 = 0xa9c7_efb6_efbb_d243;

fn fnv(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

#[test]
fn the_split_is_the_committed_one() {
    // The held-out half stays held out only while the split stays put.
    assert_eq!(
        fnv(SPLIT_JSON),
        SPLIT_FNV,
        "tests/data/suite/split.json changed: a changed split makes the held-out half seen; restore it"
    );
    let s = Split::committed().unwrap();
    for (name, _) in MAPS {
        let n = [Half::Choose, Half::Report].iter().filter(|&&h| s.mapf.values(h).iter().any(|m| m == name)).count();
        assert_eq!(n, 1, "{name} is in exactly one half");
    }
    let per_half = s.mapf.scenes + s.blocks.scenes + s.doorway.scenes + s.bottleneck.scenes;
    assert!(2 * (per_half + s.lattice.scenes + s.discs.scenes) >= 500, "at least 500 scenes in all");
}

#[test]
fn bad_splits_and_options_are_named() {
    let bad = |from: &str, to: &str| Split::parse(&SPLIT_JSON.replacen(from, to, 1)).unwrap_err();
    assert!(bad("\"report\": [0.55", "\"report\": [0.5").contains("doorway: 0.5 is in both halves"));
    assert!(bad("\"den312d\"", "\"den999\"").contains("mapf.report"));
    assert!(bad("\"scenes\": 105", "\"scenes\": 0").contains("mapf.scenes"));
    assert!(bad("\"version\": 1", "\"version\": 2").contains("version"));
    assert!(bad("\"about\"", "\"abut\"").contains("abut"));
    let o = |f: &dyn Fn(&mut Options)| {
        let mut o = Options::default();
        f(&mut o);
        o.validate().unwrap_err()
    };
    assert!(o(&|o| o.count = Some(0)).starts_with("count"));
    assert!(o(&|o| o.max_robots = Some(0)).starts_with("max-robots"));
    assert!(o(&|o| o.max_plan_m = Some(f64::NAN)).starts_with("max-plan"));
    assert!(o(&|o| o.seed = u64::MAX).starts_with("seed"));
    assert!(o(&|o| o.halves.clear()).starts_with("half"));
}

/// The map files of a generated suite, for loading its scene files back.
struct Files<'a>(&'a Suite);
impl FileSource for Files<'_> {
    fn read(&self, name: &str) -> Result<Vec<u8>, String> {
        self.0.map_files.iter().find(|(n, _)| n == name).map(|(_, t)| t.clone().into_bytes()).ok_or(name.into())
    }
}

fn small(halves: Vec<Half>, seed: u64) -> Suite {
    let o = Options { seed, halves, count: Some(2), max_robots: Some(16), max_plan_m: None };
    generate(&Split::committed().unwrap(), &o).unwrap()
}

#[test]
fn every_scene_keeps_the_generators_promises() {
    let suite = small(vec![Half::Choose, Half::Report], 7);
    assert_eq!(suite.scenes.len(), 2 * 2 * FAMILIES.len());
    let manifest = suite.manifest();
    for (s, m) in suite.scenes.iter().zip(&manifest.scenes) {
        let sc = &s.scenario;
        let f = &sc.file;
        // The file reads back to the same scene, with the defaults.
        let back = Scenario::from_json(&s.json(), &Files(&suite)).unwrap();
        assert_eq!(back, *sc, "{}", s.name);
        assert!(s.json().contains("\"params\": {}"), "{}: params left to the defaults", s.name);
        let world = World::new(&sc.world_spec());
        assert!(world.plan_errors().is_empty(), "{}: every goal reachable", s.name);
        assert!(f.sim.duration_s >= time_bound(&world), "{}", s.name);
        for r in &world.robots {
            let bound = 3.0 * r.planned.as_ref().unwrap().length() / 0.15 + 60.0;
            assert!(f.sim.duration_s >= bound, "{}: time limit {} under {bound}", s.name, f.sim.duration_s);
        }
        for (i, a) in f.robots.iter().enumerate() {
            let (sa, ga) = (DVec2::new(a.start[0], a.start[1]), DVec2::new(a.goal[0], a.goal[1]));
            assert!(sa.distance(ga) >= MIN_TRAVEL - 1e-9, "{}: robot {i} travels", s.name);
            for b in &f.robots[i + 1..] {
                let (sb, gb) = (DVec2::new(b.start[0], b.start[1]), DVec2::new(b.goal[0], b.goal[1]));
                assert!(sa.distance(sb) >= MIN_SEPARATION - 1e-9, "{}: starts apart", s.name);
                assert!(ga.distance(gb) >= MIN_SEPARATION - 1e-9, "{}: goals apart", s.name);
            }
        }
        assert!((1..=64).contains(&f.robots.len()), "{}", s.name);
        assert_eq!(
            (m.file.as_str(), m.family, m.half, m.robots),
            (s.file_name().as_str(), s.family, s.half, f.robots.len())
        );
        assert_eq!(m.draws_refused, m.refused.values().sum::<u32>());
    }
    // The totals add the scenes up, and the manifest reads back.
    for t in &manifest.totals {
        let of: Vec<_> = manifest.scenes.iter().filter(|s| s.family == t.family && s.half == t.half).collect();
        assert_eq!(t.scenes, of.len());
        assert_eq!(t.robots, of.iter().map(|s| s.robots).sum::<usize>());
        assert_eq!(t.draws_refused, of.iter().map(|s| s.draws_refused).sum::<u32>());
    }
    assert_eq!(Manifest::parse(&serde_json::to_string(&manifest).unwrap()).unwrap(), manifest);
    // Discs cross in `once` mode at 0.25 to 0.5 m/s.
    let discs: Vec<_> = suite.scenes.iter().flat_map(|s| &s.scenario.file.dynamic_obstacles).collect();
    assert!(!discs.is_empty());
    assert!(discs.iter().all(|d| (0.25..=0.5).contains(&d.speed) && d.waypoints.len() == 2));
}

#[test]
fn the_same_seed_gives_the_same_files() {
    let a = small(vec![Half::Choose], 3);
    let b = small(vec![Half::Choose], 3);
    let c = small(vec![Half::Choose], 4);
    let texts = |s: &Suite| s.scenes.iter().map(|x| x.json()).collect::<Vec<_>>();
    assert_eq!(texts(&a), texts(&b));
    assert_eq!(a.map_files, b.map_files);
    assert_eq!(a.manifest(), b.manifest());
    assert_ne!(texts(&a), texts(&c));
    // The halves draw from streams of their own: a scene of one half is no scene of the other.
    let r = small(vec![Half::Report], 3);
    assert!(r.scenes.iter().all(|x| texts(&a).iter().all(|t| *t != x.json())));
}

/// The CI slice and the thresholds it is held to.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Thresholds {
    about: String,
    options: Options,
    scenes: usize,
    families: Vec<Threshold>,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Threshold {
    family: String,
    controller: String,
    robots: usize,
    arrived_at_least: usize,
    collisions_at_most: f64,
    min_clearance_at_least_m: f64,
}

/// Runs every scene of `suite` under each controller, as `avi sweep` does,
/// on as many threads as there are cores; the rows in run order.
fn sweep_rows(suite: &Suite) -> Vec<Row> {
    sweep_rows_with(suite, Default::default())
}

/// The suite's scenes under both controllers, with `set` over each scene's parameters.
fn sweep_rows_with(suite: &Suite, set: std::collections::BTreeMap<String, Vec<serde_json::Value>>) -> Vec<Row> {
    let spec = SweepSpec { scenes: suite.scenes.iter().map(|s| s.file_name()).collect(), set, ..Default::default() };
    let sweep = Sweep::new(&spec, |label| {
        suite.scenes.iter().find(|s| s.file_name() == label).map(|s| s.scenario.clone()).ok_or(label.into())
    })
    .unwrap();
    let jobs = sweep.jobs();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(jobs.len());
    let next = std::sync::atomic::AtomicUsize::new(0);
    let mut rows: Vec<Row> = std::thread::scope(|s| {
        let workers: Vec<_> = (0..threads)
            .map(|_| {
                s.spawn(|| {
                    let mut mine = vec![];
                    loop {
                        let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some(job) = jobs.get(i) else { break };
                        mine.push(sweep.run(job, &sweep.draw(job.scene, job.variant)));
                    }
                    mine
                })
            })
            .collect();
        workers.into_iter().flat_map(|w| w.join().unwrap()).collect()
    });
    rows.sort_by_key(|r| r.index);
    rows
}

/// The committed thresholds of the CI slice, with the options that generate it.
fn thresholds() -> Thresholds {
    avi_playground::formats::scenario::parse_json(&std::fs::read_to_string(thresholds_path()).unwrap()).unwrap()
}

fn thresholds_path() -> std::path::PathBuf {
    common::repo("tests/data/suite/thresholds.json")
}

/// The thresholds file that the results `rs` of the slice would give (for
/// `AVI_WRITE_THRESHOLDS=1`): each at what they reach, clearance floored to the millimetre.
fn thresholds_of(old: &Thresholds, scenes: usize, rs: &[FamilyResult]) -> Thresholds {
    Thresholds {
        about: old.about.clone(),
        options: old.options.clone(),
        scenes,
        families: rs
            .iter()
            .map(|f| Threshold {
                family: f.family.name().into(),
                controller: f.controller.clone(),
                robots: f.robots,
                arrived_at_least: f.arrived,
                collisions_at_most: f.collisions,
                min_clearance_at_least_m: libm::floor(f.min_clearance_m.unwrap_or(0.0) * 1000.0) / 1000.0,
            })
            .collect(),
    }
}

#[test]
fn the_ci_slice_meets_its_thresholds() {
    let t = thresholds();
    assert_eq!(t.options.halves, [Half::Choose], "the slice is of the choose half only");
    let started = std::time::Instant::now();
    let suite = generate(&Split::committed().unwrap(), &t.options).unwrap();
    let rows = sweep_rows(&suite);
    let results = family_results(&rows, &suite.manifest()).unwrap();
    let table = family_table(&results);
    eprintln!(
        "the CI slice: {} scenes, {} runs in {:.1} s\n{table}",
        suite.scenes.len(),
        rows.len(),
        started.elapsed().as_secs_f64()
    );
    if std::env::var_os("AVI_WRITE_THRESHOLDS").is_some() {
        let new = thresholds_of(&t, suite.scenes.len(), &results);
        std::fs::write(thresholds_path(), serde_json::to_string_pretty(&new).unwrap() + "\n").unwrap();
        return;
    }
    assert_eq!(suite.scenes.len(), t.scenes, "the slice's scenes");
    assert_eq!(results.len(), t.families.len(), "a threshold for every family and controller:\n{table}");
    let mut failed = vec![];
    for th in &t.families {
        let f = results
            .iter()
            .find(|f| f.family.name() == th.family && f.controller == th.controller)
            .unwrap_or_else(|| panic!("no results for {} {}:\n{table}", th.family, th.controller));
        let who = format!("{} {}", th.family, th.controller);
        assert_eq!(f.robots, th.robots, "{who}: the slice's robots");
        if f.arrived < th.arrived_at_least {
            failed
                .push(format!("{who}: {} of {} arrived, at least {} before", f.arrived, f.robots, th.arrived_at_least));
        }
        if f.collisions > th.collisions_at_most {
            failed.push(format!("{who}: {} collisions, at most {} before", f.collisions, th.collisions_at_most));
        }
        let clr = f.min_clearance_m.unwrap_or(f64::NEG_INFINITY);
        if clr < th.min_clearance_at_least_m {
            failed.push(format!(
                "{who}: smallest clearance {clr:.4} m, at least {} m before",
                th.min_clearance_at_least_m
            ));
        }
    }
    assert!(
        failed.is_empty(),
        "the CI slice fell below tests/data/suite/thresholds.json:\n{}\n{table}\n(after an improvement, raise the thresholds to what the slice reaches: AVI_WRITE_THRESHOLDS=1 cargo test --release --test suite the_ci_slice)",
        failed.join("\n")
    );
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("avi-suite-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn avi_suite_generates_files_that_avi_sweep_runs() {
    let d = tmp("run");
    let out = d.join("s");
    let o = out.to_str().unwrap();
    let args = ["suite", "generate", "--out", o, "--count", "1", "--max-robots", "2", "--max-plan", "12"];
    let (code, stdout, err) = common::avi(&args);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("mapf") && stdout.contains("refused"), "{stdout}");
    let manifest = Manifest::parse(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest.scenes.len(), FAMILIES.len());
    let mapf = &manifest.scenes[0];
    assert!(out.join("scenes/maps").join(format!("{}-x5.map", mapf.map)).exists(), "the map it names");
    // Generating into the same folder again is refused.
    let (code, _, err) = common::avi(&args);
    assert_eq!(code, 2);
    assert!(err.contains("holds scenes already"), "{err}");
    let scenes: Vec<String> =
        manifest.scenes.iter().map(|s| out.join("scenes").join(&s.file).to_string_lossy().into()).collect();
    let rows = d.join("rows.jsonl");
    let mut sweep = vec!["sweep", "--quiet", "--controllers", "adaptive", "--jsonl", rows.to_str().unwrap()];
    sweep.extend(scenes.iter().map(String::as_str));
    let (code, _, err) = common::avi(&sweep);
    assert_eq!(code, 0, "{err}");
    let json = d.join("families.json");
    let m = out.join("manifest.json");
    let (code, table, err) = common::avi(&[
        "suite",
        "summarize",
        "--manifest",
        m.to_str().unwrap(),
        rows.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(table.lines().count(), 1 + FAMILIES.len(), "{table}");
    let results: Vec<FamilyResult> = serde_json::from_str(&std::fs::read_to_string(json).unwrap()).unwrap();
    assert_eq!(
        results.iter().map(|r| r.robots).sum::<usize>(),
        manifest.scenes.iter().map(|s| s.robots).sum::<usize>()
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn avi_suite_names_bad_input() {
    let d = tmp("bad");
    let o = d.join("x");
    let o = o.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["suite", "generate", "--out", o, "--half", "both"], "--half"),
        (vec!["suite", "generate", "--out", o, "--max-plan", "1"], "--max-plan"),
        (vec!["suite", "generate", "--out", o, "--seed", "-1"], "--seed"),
        (vec!["suite", "summarize", "--manifest", "maps/paper-sim1.json", "x.jsonl"], "paper-sim1.json"),
    ];
    common::assert_usage_errors(&cases);
    // Refused by the command line's parser, with its several-line message.
    let options: Vec<(Vec<&str>, &str)> = vec![
        (vec!["suite"], "generate"),
        (vec!["suite", "fly"], "fly"),
        (vec!["suite", "generate"], "--out"),
        (vec!["suite", "generate", "--out", o, "--count", "0"], "--count"),
        (vec!["suite", "generate", "--out", o, "--max-robots", "x"], "--max-robots"),
        (vec!["suite", "summarize", "rows.jsonl"], "--manifest"),
    ];
    common::assert_option_errors(&options);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
#[ignore = "generates all 510 scenes (a few seconds in release, minutes in debug): cargo test --release --test suite -- --ignored"]
fn the_whole_suite_generates() {
    let o = Options { halves: vec![Half::Choose, Half::Report], ..Default::default() };
    let suite = generate(&Split::committed().unwrap(), &o).unwrap();
    assert!(suite.scenes.len() >= 500);
    assert_eq!(suite.scenes.iter().map(|s| s.scenario.file.robots.len()).max(), Some(64));
    for s in &suite.scenes {
        let n = s.scenario.file.robots.len();
        assert!((1..=64).contains(&n), "{}: {n} robots", s.name);
    }
    eprint!("{}", suite.manifest().totals_table());
}

/// The CI slice run with the defaults and with `name` set to `value` on top,
/// both checked to have run every scene; the rows of each in run order.
fn slice_with(name: &str, value: serde_json::Value) -> (Vec<Row>, Vec<Row>) {
    slice_over(&[], name, value)
}

/// Version 8's four settings at version 7's values: the slice's scenes run as version 7.
const AS_VERSION_7: &[(&str, f64)] =
    &[("mates_all_round", 0.0), ("keep_right_spares_walls", 0.0), ("parked_yield", 0.0), ("crossing_yield", 4.0)];

/// As [`slice_with`], with `base` set on both sides.
fn slice_over(base: &[(&str, f64)], name: &str, value: serde_json::Value) -> (Vec<Row>, Vec<Row>) {
    let suite = generate(&Split::committed().unwrap(), &thresholds().options).unwrap();
    let of = |extra: Option<(&str, serde_json::Value)>| {
        let mut set: std::collections::BTreeMap<String, Vec<serde_json::Value>> =
            base.iter().map(|&(k, v)| (k.to_string(), vec![serde_json::json!(v)])).collect();
        if let Some((k, v)) = extra {
            set.insert(k.to_string(), vec![v]);
        }
        set
    };
    let (now, other) = (sweep_rows_with(&suite, of(None)), sweep_rows_with(&suite, of(Some((name, value)))));
    // A run that failed has no metrics and would count as nothing.
    assert_eq!(now.len(), other.len());
    assert!(now.iter().chain(&other).all(|r| r.status == Status::Ok), "every run of the slice ran");
    (now, other)
}

/// The sum of metric `name` over `rows`.
fn total(rows: &[Row], name: &str) -> f64 {
    rows.iter().map(|r| r.metric(name).unwrap_or(0.0)).sum()
}

/// The robots of `rows` that arrived in time.
fn arrived(rows: &[Row]) -> f64 {
    total(rows, "arrived_in_time")
}

/// The collisions of `rows`.
fn collisions(rows: &[Row]) -> f64 {
    total(rows, "collisions")
}

/// The excess turning of every robot of `rows` (a row gives the mean per robot of its run).
fn turning(rows: &[Row]) -> f64 {
    rows.iter().map(|r| r.metric("excess_turning_rad").unwrap_or(0.0) * r.metric("robots").unwrap_or(0.0)).sum()
}

#[test]
fn on_the_ci_slice_robots_turn_less_when_turns_take_the_shorter_way() {
    // Version 6 of the defaults turns the turn commitment off (the shorter way round, as the
    // paper's §5.3 law); version 5 kept a turn's direction beyond 0.6 pi of heading error,
    // and robots pushed about in crowds went on circling the same way. Measured as version 7:
    // version 8's push from all round takes much of the circling away by itself (2,702 against
    // 2,853 rad with and without the commitment at version 8, when this was written).
    let (now, before) = slice_over(AS_VERSION_7, "turn_commit_angle", serde_json::json!(0.6 * std::f64::consts::PI));
    eprintln!(
        "the CI slice, shorter way against committed: excess turning {:.0} against {:.0} rad, arrived {} against {}, collisions {} against {}",
        turning(&now),
        turning(&before),
        arrived(&now),
        arrived(&before),
        collisions(&now),
        collisions(&before)
    );
    assert!(turning(&now) < 0.9 * turning(&before), "less turning");
    assert!(arrived(&now) >= arrived(&before), "no fewer arrivals");
}

#[test]
fn on_the_ci_slice_robots_that_track_all_round_are_hit_less() {
    // Version 7 of the defaults gives the crossing yield the LiDAR's 360 rays all round
    // (`tracking_rays`); up to version 6 it read the controller's seven rays over the front
    // half, and a disc that came from the side or behind was lost or never seen.
    let (now, before) = slice_with("tracking_rays", serde_json::json!(0.0));
    eprintln!(
        "the CI slice, rays all round against the front half: collisions {} against {}, arrived {} against {}",
        collisions(&now),
        collisions(&before),
        arrived(&now),
        arrived(&before)
    );
    assert!(collisions(&before) > 0.0, "the slice has discs that hit robots reading the front half");
    assert!(collisions(&now) < 0.5 * collisions(&before), "fewer than half as many collisions");
    assert!(arrived(&now) >= arrived(&before), "no fewer arrivals");
    // Only the discs' scenes have anything a robot tracks: every other row is the same.
    let others = |rows: &[Row]| {
        rows.iter().filter(|r| !r.scene.contains("-discs-")).map(|r| format!("{:?}", r.metrics)).collect::<Vec<_>>()
    };
    assert_eq!(others(&now), others(&before), "no row outside discs changes");
}

#[test]
fn on_the_ci_slice_robots_pushed_from_all_round_turn_less() {
    // Version 8 of the defaults: with shared state the other robots push from their broadcast
    // discs all round (`mates_all_round` 0.3), instead of through the seven rays over the front
    // half, which sweep on and off them as a robot turns. Against version 8 without it.
    let (now, rays) = slice_with("mates_all_round", serde_json::json!(0.0));
    let least = |rows: &[Row]| {
        rows.iter()
            .filter(|r| !r.scene.contains("-discs-"))
            .map(|r| r.metric("min_clearance_m").unwrap_or(f64::NEG_INFINITY))
            .fold(f64::INFINITY, f64::min)
    };
    eprintln!(
        "the CI slice, robots pushing from all round against through the rays: excess turning {:.0} against {:.0} rad, arrived {} against {}, collisions {} against {}, least clearance outside discs {:.3} against {:.3} m",
        turning(&now),
        turning(&rays),
        arrived(&now),
        arrived(&rays),
        collisions(&now),
        collisions(&rays),
        least(&now),
        least(&rays)
    );
    assert!(turning(&now) < 0.8 * turning(&rays), "less turning");
    assert!(arrived(&now) >= arrived(&rays), "no fewer arrivals");
    assert!(collisions(&now) <= collisions(&rays), "no more collisions");
    assert!(least(&now) >= 0.02, "the guard's margin holds outside the discs");
}
