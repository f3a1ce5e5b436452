//! Properties over generated inputs (proptest): A* and JPS costs equal
//! Dijkstra's, a link decodes to the scene it was made from, export and import
//! round-trip, edit then undo gives the scene back and redo the edited one,
//! and two runs of a scene (and a third from a world rebuilt after an edit)
//! agree to the bit. Case counts keep the file to a few seconds in debug
//! builds; `PROPTEST_CASES` raises them all.
#![cfg(not(target_arch = "wasm32"))]
mod common;

#[allow(dead_code)]
#[path = "../fuzz/src/targets.rs"]
mod targets;

use avi_playground::edit::editor::Editor;
use avi_playground::formats::scenario::{
    DynamicSpec, MapSpec, NoFiles, RobotSpec, Scenario, ScenarioFile, SimSpec, UnknownObstacle, MAX_SEED,
};
use avi_playground::formats::{presets, share};
use avi_playground::sim::astar::{astar, AStar};
use avi_playground::sim::controller::ControllerKind;
use avi_playground::sim::grid::{BitGrid, Grid};
use avi_playground::sim::jps::Jps;
use avi_playground::sim::obstacles::MotionMode;
use avi_playground::sim::params::{Params, ScanKind, PARAM_TABLE};
use avi_playground::sim::world::World;
use glam::DVec2;
use proptest::prelude::*;
use proptest::test_runner::Config;

/// `cases` cases, unless `PROPTEST_CASES` says otherwise.
fn cases(cases: u32) -> Config {
    let env = std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok());
    Config { cases: env.unwrap_or(cases), ..Config::default() }
}

/// A grid of `w` x `h` cells (1 to 24 a side), each blocked with probability `density`.
fn grid() -> impl Strategy<Value = Grid> {
    (1usize..=24, 1usize..=24, 0.0f64..0.5, any::<u64>()).prop_map(|(w, h, density, seed)| {
        let mut rng = avi_playground::sim::rng::Rng::new(seed);
        let mut g = Grid::new(w, h, 1.0, DVec2::ZERO).unwrap();
        for y in 0..h as i64 {
            for x in 0..w as i64 {
                g.set(x, y, rng.uniform() < density);
            }
        }
        g
    })
}

proptest! {
    #![proptest_config(cases(256))]

    #[test]
    fn astar_and_jps_costs_equal_dijkstra(g in grid(), s in (0.0f64..1.0, 0.0f64..1.0), t in (0.0f64..1.0, 0.0f64..1.0)) {
        let cell = |(fx, fy): (f64, f64)| ((fx * g.width() as f64) as i64, (fy * g.height() as f64) as i64);
        let (s, t) = (cell(s), cell(t));
        let mut g = g;
        g.set(s.0, s.1, false);
        g.set(t.0, t.1, false);
        let want = common::dijkstra(&g, s, t);
        let got = astar(&g, s, t).ok().map(|p| p.cost);
        match (got, want) {
            (Some(a), Some(d)) => prop_assert!((a - d).abs() < 1e-9, "A* {} vs Dijkstra {}", a, d),
            (None, None) => {}
            other => prop_assert!(false, "A* and Dijkstra disagree: {:?}", other),
        }
        // The reusable planner, after a plan the other way, gives the same cost.
        let mut reused = AStar::new();
        let _ = reused.plan(&g, t, s);
        prop_assert_eq!(reused.plan(&g, s, t).ok().map(|p| p.cost), got);
        // So does Jump Point Search, fresh and reused.
        let (mut jps, bits) = (Jps::new(), BitGrid::new(&g));
        let fresh = jps.plan(&bits, s, t).ok().map(|p| p.cost);
        match (fresh, want) {
            (Some(j), Some(d)) => prop_assert!((j - d).abs() < 1e-9, "JPS {} vs Dijkstra {}", j, d),
            (None, None) => {}
            other => prop_assert!(false, "JPS and Dijkstra disagree: {:?}", other),
        }
        let _ = jps.plan(&bits, t, s);
        prop_assert_eq!(jps.plan(&bits, s, t).ok().map(|p| p.cost), fresh);
    }
}

/// A fraction of the way across (0 to 0.99, so a point stays on the map).
fn frac() -> impl Strategy<Value = f64> {
    0.0f64..0.99
}

fn controller() -> impl Strategy<Value = ControllerKind> {
    prop_oneof![Just(ControllerKind::Adaptive), Just(ControllerKind::Conventional), Just(ControllerKind::GoalAttracted)]
}

fn mode() -> impl Strategy<Value = MotionMode> {
    prop_oneof![Just(MotionMode::Loop), Just(MotionMode::PingPong), Just(MotionMode::Once)]
}

/// What a generated scene is built from (kept as plain data so it shrinks).
type Parts = (
    (usize, usize, f64, (f64, f64), u64, f64),
    Vec<(f64, f64, f64, f64, f64, ControllerKind)>,
    Vec<(f64, f64, f64, f64)>,
    Vec<(f64, f64, MotionMode, f64, Vec<(f64, f64)>)>,
    (Vec<(usize, f64)>, bool, f64),
    (u64, f64, f64, String, String),
);

/// A valid scene: a map of up to 48 x 48 cells with a wall border and random
/// walls, 1 to 4 robots anywhere on it, unknown boxes, dynamic obstacles,
/// changed parameters (noise among them), any seed, name and description.
/// The numbers are not rounded: links and exports must keep every bit.
fn scene() -> impl Strategy<Value = Scenario> {
    let map = (4usize..=48, 4usize..=48, 0.02f64..0.1, (-20.0f64..20.0, -20.0f64..20.0), any::<u64>(), 0.0f64..0.3);
    let robots = prop::collection::vec((frac(), frac(), -3.2f64..3.2, frac(), frac(), controller()), 1..=4);
    let unknown = prop::collection::vec((frac(), frac(), 0.001f64..0.3, 0.001f64..0.3), 0..=3);
    let dynamic = prop::collection::vec(
        (0.01f64..0.5, 0.0f64..1.0, mode(), 0.0f64..5.0, prop::collection::vec((frac(), frac()), 1..=4)),
        0..=2,
    );
    let params = (prop::collection::vec((any::<usize>(), 0.0f64..=1.0), 0..=4), any::<bool>(), 0.0f64..0.05);
    let sim = (0..=MAX_SEED, 0.01f64..0.05, 1.0f64..600.0, ".{0,12}", ".{0,20}");
    (map, robots, unknown, dynamic, params, sim).prop_map(build_scene)
}

fn build_scene(parts: Parts) -> Scenario {
    let ((w, h, res, (ox, oy), cells_seed, density), robots, unknown, dynamic, (changes, full360, noise), sim) = parts;
    let (seed, dt, duration_s, name, description) = sim;
    let mut g = Grid::new(w, h, res, DVec2::new(ox, oy)).unwrap();
    let mut rng = avi_playground::sim::rng::Rng::new(cells_seed);
    for y in 0..h as i64 {
        for x in 0..w as i64 {
            let edge = x == 0 || y == 0 || x == w as i64 - 1 || y == h as i64 - 1;
            g.set(x, y, edge || rng.uniform() < density);
        }
    }
    let (o, e) = (g.origin(), g.extent());
    let at = |fx: f64, fy: f64| [o.x + fx * e.x, o.y + fy * e.y];
    let robots = robots
        .into_iter()
        .map(|(sx, sy, th, gx, gy, controller)| {
            let s = at(sx, sy);
            RobotSpec { start: [s[0], s[1], th], goal: at(gx, gy), controller }
        })
        .collect();
    let unknown_obstacles = unknown
        .into_iter()
        .map(|(fx, fy, bw, bh)| {
            let p = at(fx, fy);
            UnknownObstacle { bbox: [p[0], p[1], p[0] + bw, p[1] + bh] }
        })
        .collect();
    let dynamic_obstacles = dynamic
        .into_iter()
        .map(|(radius, speed, mode, start_delay_s, route)| DynamicSpec {
            radius,
            speed,
            mode,
            start_delay_s,
            waypoints: route.into_iter().map(|(fx, fy)| at(fx, fy)).collect(),
        })
        .collect();
    let mut params = Params::default();
    params.sensing.scan = if full360 { ScanKind::Full360 } else { ScanKind::Paper7 };
    params.sensing.range_noise_std = noise;
    for (i, f) in changes {
        let info = &PARAM_TABLE[i % PARAM_TABLE.len()];
        if let Ok(p) = params.with(info.name, info.min + f * (info.max - info.min)) {
            params = p;
        }
    }
    let file = ScenarioFile {
        version: 1,
        defaults: avi_playground::sim::defaults::CURRENT_DEFAULTS,
        name,
        description,
        map: MapSpec::default(),
        unknown_obstacles,
        dynamic_obstacles,
        robots,
        params,
        sim: SimSpec { dt, duration_s, seed },
        // Compare mode off or one of three pairs and layouts (from the map seed's top bits).
        compare: {
            use avi_playground::formats::scenario::{CompareLayout, CompareSpec};
            use ControllerKind::{Adaptive, Conventional, GoalAttracted};
            let pair = |a, b, layout| Some(CompareSpec { controllers: [a, b], layout });
            match cells_seed >> 62 {
                0 => None,
                1 => pair(Conventional, Adaptive, CompareLayout::Overlay),
                2 => pair(Adaptive, GoalAttracted, CompareLayout::Split),
                _ => pair(GoalAttracted, Conventional, CompareLayout::Overlay),
            }
        },
    };
    let mut sc = share::normalized(Scenario { file, known: g });
    if sc.validate().is_err() {
        // A changed gain may be unstable at this step: keep the noise and scan only.
        let (scan, noise) = (sc.file.params.sensing.scan, sc.file.params.sensing.range_noise_std);
        sc.file.params = Params::default();
        (sc.file.params.sensing.scan, sc.file.params.sensing.range_noise_std) = (scan, noise);
    }
    settle(&mut sc);
    sc.validate().expect("a generated scene is valid");
    sc
}

/// Makes a generated scene's setup valid (the scenario refuses overlaps): a
/// footprint that fits inside the border walls, every start moved inside
/// them with the cells under its disc cleared, then the robots whose start or
/// goal overlaps an earlier one's dropped (the first stays), and the unknown
/// boxes and moving discs that overlap a start dropped.
fn settle(sc: &mut Scenario) {
    let g = &mut sc.known;
    let (o, e, res) = (g.origin(), g.extent(), g.resolution());
    let fp = &mut sc.file.params.robot.footprint_radius;
    *fp = fp.min(0.45 * (e.x.min(e.y) - 2.0 * res)).max(0.01);
    let r = *fp;
    let pad = res + r * 1.000_001 + 1e-9;
    for rb in &mut sc.file.robots {
        rb.start[0] = rb.start[0].clamp(o.x + pad, o.x + e.x - pad);
        rb.start[1] = rb.start[1].clamp(o.y + pad, o.y + e.y - pad);
        let s = DVec2::new(rb.start[0], rb.start[1]);
        let (w, h) = (g.width() as i64, g.height() as i64);
        for gy in 1..h - 1 {
            for gx in 1..w - 1 {
                let c0 = g.cell_center(gx, gy) - DVec2::splat(res / 2.0);
                let d = avi_playground::sim::geometry::point_box_distance(s, c0.x, c0.y, c0.x + res, c0.y + res);
                if d < r * 1.000_001 + 1e-9 {
                    g.set(gx, gy, false);
                }
            }
        }
    }
    let f = &mut sc.file;
    let pt = |a: &[f64]| DVec2::new(a[0], a[1]);
    let mut kept: Vec<RobotSpec> = Vec::new();
    for rb in std::mem::take(&mut f.robots) {
        let clear = kept.iter().all(|k| {
            pt(&k.start).distance(pt(&rb.start)) >= 2.0 * r * 1.000_001
                && pt(&k.goal).distance(pt(&rb.goal)) >= 2.0 * r * 1.000_001
        });
        if kept.is_empty() || clear {
            kept.push(rb);
        }
    }
    f.robots = kept;
    let near = |p: DVec2, b: &[f64; 4]| {
        avi_playground::sim::geometry::point_box_distance(p, b[0], b[1], b[2], b[3]) < r * 1.000_001 + 1e-9
    };
    let robots = &f.robots;
    f.unknown_obstacles.retain(|u| robots.iter().all(|rb| !near(pt(&rb.start), &u.bbox)));
    f.dynamic_obstacles.retain(|d| {
        let w = pt(&d.waypoints[0]);
        robots.iter().all(|rb| pt(&rb.start).distance(w) >= (r + d.radius) * 1.000_001)
    });
}

proptest! {
    #![proptest_config(cases(128))]

    #[test]
    fn a_link_decodes_to_the_scene_it_was_made_from(sc in scene()) {
        let link = share::encode(&sc);
        prop_assert_eq!(share::decode(&link), Ok(sc.clone()));
        prop_assert_eq!(share::decode(&format!("https://example.org/avi/#{link}")), Ok(sc));
    }

    #[test]
    fn export_and_import_round_trip(sc in scene()) {
        let text = sc.to_json();
        prop_assert_eq!(share::from_json(&text), Ok(sc.clone()));
        // Exported again, the text is the same.
        let back = Scenario::from_json(&text, &NoFiles).unwrap();
        prop_assert_eq!(back.to_json(), text);
    }
}

/// Every robot's pose, as bits.
fn poses(w: &World) -> Vec<u64> {
    w.robots.iter().flat_map(|r| [r.pose.position.x, r.pose.position.y, r.pose.theta].map(f64::to_bits)).collect()
}

proptest! {
    #![proptest_config(cases(48))]

    #[test]
    fn two_runs_of_a_scene_agree_to_the_bit(sc in scene()) {
        let steps = if sc.file.params.sensing.scan == ScanKind::Full360 { 40 } else { 150 };
        // A third run starts from a world rebuilt after an edit (as the page
        // does): the first robot's goal moved back onto its start.
        let mut before = sc.clone();
        let r = &mut before.file.robots[0];
        r.goal = [r.start[0], r.start[1]];
        let (mut a, mut b) = (World::new(&sc.world_spec()), World::new(&sc.world_spec()));
        let mut c = World::rebuilt(&sc.world_spec(), &World::new(&before.world_spec()));
        for i in 0..steps {
            for w in [&mut a, &mut b, &mut c] {
                w.step(sc.file.sim.dt);
            }
            prop_assert_eq!(poses(&a), poses(&b), "step {}", i);
            prop_assert_eq!(poses(&a), poses(&c), "step {} (rebuilt)", i);
        }
        // The whole state (Debug prints each float's shortest exact form).
        let state = format!("{a:?}");
        prop_assert_eq!(&state, &format!("{b:?}"));
        prop_assert_eq!(&state, &format!("{c:?}"));
        prop_assert_eq!(a.reports(), b.reports());
    }
}

proptest! {
    #![proptest_config(cases(128))]

    #[test]
    fn edit_then_undo_gives_the_scene_back_and_redo_the_edited_one(bytes in prop::collection::vec(any::<u8>(), 0..600)) {
        let (preset, commands) = targets::session(&bytes);
        let names = presets::names();
        let mut ed = Editor::new(presets::load(names[usize::from(preset) % names.len()]).unwrap());
        let initial = ed.scenario().clone();
        let mut kept = 0;
        for cmd in &commands {
            use targets::Command::{BeginStroke, EndStroke, Redo, Undo};
            if matches!(cmd, BeginStroke | EndStroke) {
                continue; // a stroke makes several edits one undo step: tests/editor.rs
            }
            let before = ed.scenario().clone();
            let (version, map_version, undo_len) = (ed.version(), ed.map_version(), ed.undo_len());
            targets::apply(&mut ed, cmd);
            if matches!(cmd, Undo | Redo) {
                continue;
            }
            if ed.version() == version {
                prop_assert_eq!(ed.scenario(), &before, "a refused {:?} changed the scene", cmd);
                prop_assert_eq!(ed.undo_len(), undo_len);
                continue;
            }
            kept += 1;
            let after = ed.scenario().clone();
            let map_changed = before.known != after.known || before.file.unknown_obstacles != after.file.unknown_obstacles;
            prop_assert_eq!(ed.map_version() != map_version, map_changed, "map version after {:?}", cmd);
            prop_assert_eq!(ed.redo_len(), 0);
            prop_assert!(ed.undo());
            prop_assert_eq!(ed.scenario(), &before, "undo of {:?}", cmd);
            prop_assert!(ed.redo());
            prop_assert_eq!(ed.scenario(), &after, "redo of {:?}", cmd);
        }
        // Undoing everything gives the preset back.
        while ed.undo() {}
        prop_assert_eq!(ed.scenario(), &initial, "after {} kept edits", kept);
    }
}
