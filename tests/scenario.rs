//! Scenario files: every preset loads; bad files are rejected with a message naming the field.
mod common;

use avi_playground::formats::scenario::{NoFiles, Scenario};

const GOOD: &str = r#"{ "version": 1, "name": "t", "description": "d",
  "map": { "resolution": 0.05, "origin": [0.0, 0.0], "rows": ["..........", ".####.....", ".........."] },
  "unknown_obstacles": [ { "box": [0.3, 0.0, 0.4, 0.05] } ],
  "dynamic_obstacles": [ { "radius": 0.05, "speed": 0.3, "mode": "ping_pong", "start_delay_s": 0.0, "waypoints": [[0.1,0.1],[0.4,0.1]] } ],
  "robots": [ { "start": [0.025, 0.025, 0.0], "goal": [0.475, 0.125], "controller": "adaptive" } ],
  "params": { "stiffness": 3.0, "footprint_radius": 0.02 },
  "sim": { "dt": 0.02, "duration_s": 120.0, "seed": 1 } }"#;

fn err(text: &str) -> String {
    Scenario::from_json(text, &NoFiles).unwrap_err().to_string()
}

#[test]
fn the_issue_example_shape_parses() {
    let s = Scenario::from_json(GOOD, &NoFiles).unwrap();
    assert_eq!(s.file.defaults, 1, "no `defaults`: version 1");
    assert_eq!(s.known.width(), 10);
    assert_eq!(s.known.height(), 3);
    assert!(s.known.blocked(1, 1) && !s.known.blocked(0, 2));
}

#[test]
fn every_preset_loads_and_plans() {
    for entry in std::fs::read_dir(common::repo("maps")).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|e| e == "json") {
            let name = p.file_stem().unwrap().to_string_lossy().into_owned();
            let sc = common::preset(&name);
            let w = avi_playground::sim::world::World::new(&sc.world_spec());
            assert!(w.plan_errors().is_empty(), "{name}: {:?}", w.plan_errors());
        }
    }
}

#[test]
fn regression_export_round_trips_floats_exactly() {
    // serde_json without float_roundtrip parsed 1.047197551196598 one ulp off.

    let s = Scenario::from_json(GOOD, &NoFiles).unwrap();
    let again = Scenario::from_json(&s.to_json(), &NoFiles).unwrap();
    assert_eq!(again.known, s.known);
    assert_eq!(again.file.robots, s.file.robots);
    assert_eq!(again.file.params, s.file.params);
}

#[test]
fn unknown_field_is_named() {
    let e = err(&GOOD.replace("\"seed\": 1", "\"seed\": 1, \"sed\": 2"));
    assert!(e.contains("sim") && e.contains("sed"), "{e}");
    let e = err(&GOOD.replace("\"stiffness\": 3.0", "\"stifness\": 3.0"));
    assert!(e.contains("params") && e.contains("stifness"), "{e}");
}

#[test]
fn bad_values_name_their_field() {
    let cases = [
        ("\"stiffness\": 3.0", "\"stiffness\": -3.0", "params.stiffness"),
        ("\"dt\": 0.02", "\"dt\": 0", "sim.dt"),
        ("\"radius\": 0.05", "\"radius\": -1", "dynamic_obstacles[0].radius"),
        ("\"mode\": \"ping_pong\"", "\"mode\": \"zigzag\"", "dynamic_obstacles[0].mode"),
        ("\"controller\": \"adaptive\"", "\"controller\": \"fuzzy\"", "robots[0].controller"),
        ("\"start\": [0.025, 0.025, 0.0]", "\"start\": [0.025, 0.025]", "robots[0].start"),
        ("\"start\": [0.025, 0.025, 0.0]", "\"start\": [9.0, 0.025, 0.0]", "robots[0].start"),
        ("\"goal\": [0.475, 0.125]", "\"goal\": [0.475, -1]", "robots[0].goal"),
        ("\"box\": [0.3, 0.0, 0.4, 0.05]", "\"box\": [0.4, 0.0, 0.3, 0.05]", "unknown_obstacles[0].box"),
        ("\"version\": 1", "\"version\": 7", "version"),
        ("\"version\": 1", "\"version\": 1, \"defaults\": 99", "defaults: 99 is not a version of the defaults"),
        ("\"version\": 1", "\"version\": 1, \"defaults\": 0", "defaults: 0"),
        ("\"version\": 1", "\"version\": 1, \"defaults\": \"new\"", "defaults"),
        ("\"rows\": [\"..........\", \".####.....\"", "\"rows\": [\"..........\", \".####....\"", "map.rows"),
        ("\"rows\": [\"..........\", \".####.....\"", "\"rows\": [\"..........\", \".####x....\"", "map.rows"),
        ("\"waypoints\": [[0.1,0.1],[0.4,0.1]]", "\"waypoints\": []", "dynamic_obstacles[0].waypoints"),
    ];
    for (from, to, field) in cases {
        assert!(GOOD.contains(from), "{from}");
        let e = err(&GOOD.replace(from, to));
        assert!(e.contains(field), "{to}: expected {field} in {e:?}");
    }
}

#[test]
fn syntax_errors_give_line_and_column() {
    let e = err("{ \"version\": 1,\n  \"name\": \"x\",,\n}");
    assert!(e.contains("line 2"), "{e}");
    assert!(e.contains("column"), "{e}");
}

#[test]
fn missing_robots_and_map() {
    let e = err(r#"{"version":1,"name":"x","map":{"rows":["..."]},"robots":[]}"#);
    assert!(e.contains("robots"), "{e}");
    let e = err(r#"{"version":1,"name":"x","map":{},"robots":[]}"#);
    assert!(e.contains("map"), "{e}");
    let e = err(r#"{"version":1,"name":"x","map":{"file":"a.map"},"robots":[]}"#);
    assert!(e.contains("map.file"), "{e}");
}

#[test]
fn a_robot_inside_a_wall_is_refused_and_one_in_the_margin_is_reported_by_the_world() {
    let e = err(&GOOD.replace("\"start\": [0.025, 0.025, 0.0]", "\"start\": [0.125, 0.075, 0.0]"));
    assert!(e.starts_with("robots[0].start: the robot's disc overlaps a wall of the map"), "{e}");
    // Clear of the wall (0.025 m from it, footprint 0.02 m) but in the inflated margin: the world says why it stays.
    let s = Scenario::from_json(
        &GOOD.replace("\"start\": [0.025, 0.025, 0.0]", "\"start\": [0.125, 0.025, 0.0]"),
        &NoFiles,
    )
    .unwrap();
    let w = avi_playground::sim::world::World::new(&s.world_spec());
    let errs = w.plan_errors();
    assert_eq!(errs.len(), 1);
    assert!(errs[0].1.to_string().contains("start is inside an obstacle"));
}

/// A 4 x 3 m room with two robots; `edit` moves things about before loading.
fn two_robots(edit: impl FnOnce(&mut serde_json::Value)) -> Result<Scenario, String> {
    let mut v = serde_json::json!({
        "version": 1, "name": "two",
        "map": { "resolution": 0.05, "rows": common::room(80, 60) },
        "robots": [
            { "start": [1.0, 1.0, 0.0], "goal": [3.0, 2.0] },
            { "start": [1.0, 2.0, 0.0], "goal": [3.0, 1.0] }
        ]
    });
    edit(&mut v);
    Scenario::from_json(&v.to_string(), &NoFiles).map_err(String::from)
}

/// A change of a scene's JSON.
type Edit = fn(&mut serde_json::Value);

#[test]
fn overlapping_setups_are_refused_naming_both() {
    two_robots(|_| {}).unwrap();
    let cases: [(&str, Edit); 7] = [
        ("robots[0].start: overlaps robots[1].start (0.05 m apart; robot discs need 0.21 m)", |v| {
            v["robots"][1]["start"] = serde_json::json!([1.05, 1.0, 0.0])
        }),
        ("robots[0].goal: overlaps robots[1].goal (0.2 m apart; goals need two footprints, 0.21 m)", |v| {
            v["robots"][1]["goal"] = serde_json::json!([3.0, 1.8])
        }),
        ("robots[1].start: the robot's disc overlaps a wall of the map (its centre is 0.05 m from it", |v| {
            v["robots"][1]["start"] = serde_json::json!([0.1, 2.0, 0.0])
        }),
        ("robots[1].start: the robot's disc crosses the map's edge", |v| {
            v["map"]["rows"] = serde_json::json!(vec![".".repeat(80); 60]);
            v["robots"][1]["start"] = serde_json::json!([0.05, 2.0, 0.0])
        }),
        ("robots[0].start: overlaps unknown_obstacles[1] (its centre is 0.05 m from the box", |v| {
            v["unknown_obstacles"] =
                serde_json::json!([{ "box": [2.0, 2.0, 2.5, 2.5] }, { "box": [1.05, 0.5, 1.5, 1.5] }])
        }),
        (
            "robots[1].start: overlaps dynamic_obstacles[0]'s start (0.3 m apart; the robot and the disc need 0.355 m)",
            |v| v["dynamic_obstacles"] = serde_json::json!([{ "radius": 0.25, "speed": 0.2, "mode": "loop", "waypoints": [[1.3, 2.0], [3.0, 2.0]] }]),
        ),
        // A bigger footprint makes the same robots overlap.
        ("robots[0].start: overlaps robots[1].start (1 m apart; robot discs need 1.2 m)", |v| {
            v["params"] = serde_json::json!({ "footprint_radius": 0.6 })
        }),
    ];
    for (want, edit) in cases {
        let e = two_robots(edit).unwrap_err();
        assert!(e.starts_with(want), "expected {want:?}, got {e:?}");
    }
    // Discs just clear of each other.
    two_robots(|v| v["robots"][1]["start"] = serde_json::json!([1.25, 1.0, 0.0])).unwrap();
    // A goal on an unknown box loads (its robot cannot arrive: a scene to show); the sweep's variants refuse it.
    let on_box = two_robots(|v| v["unknown_obstacles"] = serde_json::json!([{ "box": [3.1, 0.5, 3.5, 1.5] }])).unwrap();
    let e = avi_playground::sweep::variants::invalid_reason(&on_box).unwrap();
    assert!(e.is_in("robots[1]"), "{e}");
    let e = e.to_string();
    assert!(e.starts_with("robots[1].goal: within a footprint of unknown_obstacles[0] (0.1 m from the box"), "{e}");
}

#[test]
fn moving_ai_map_file_loads_relative_to_the_scenario() {
    let dir = common::repo("tests/data/movingai");
    let text = r#"{"version":1,"name":"arena","map":{"file":"arena.map","resolution":0.1},
        "robots":[{"start":[1.55,3.55,0],"goal":[2.55,3.55]}]}"#;
    let s = Scenario::from_json(text, &avi_playground::formats::scenario::DirSource(dir)).unwrap();
    assert_eq!((s.known.width(), s.known.height()), (49, 49));
    assert_eq!(s.known.resolution(), 0.1);
}

#[test]
fn regression_unstable_steps_are_rejected() {
    // The explicit reference model diverged (NaN poses) for w_n dt above about 1.
    let e = err(&GOOD.replace("\"dt\": 0.02", "\"dt\": 0.2").replace("\"stiffness\": 3.0", "\"stiffness\": 20.0"));
    assert!(e.contains("params.reference_natural_frequency") && e.contains("sim.dt"), "{e}");
    let e = err(&GOOD.replace("\"dt\": 0.02", "\"dt\": 0.1"));
    assert!(e.contains("params.damping_max"), "D_max dt / M = 2: {e}");
    let e = err(&GOOD.replace("\"dt\": 0.02", "\"dt\": 0.00001"));
    assert!(e.contains("sim.dt"), "{e}");
}

#[test]
fn regression_far_waypoints_are_rejected() {
    let e = err(&GOOD.replace("[[0.1,0.1],[0.4,0.1]]", "[[0.1,0.1],[1e20,0.1]]"));
    assert!(e.contains("dynamic_obstacles[0].waypoints"), "{e}");
}

#[test]
fn counts_and_seeds_are_bounded() {
    let e = err(&GOOD.replace("\"seed\": 1", "\"seed\": 18446744073709551615"));
    assert!(e.contains("sim.seed"), "{e}");
    let many: Vec<String> = (0..1001).map(|i| format!("[0.1,{}]", 0.1 + i as f64 * 1e-4)).collect();
    let e = err(&GOOD.replace("[[0.1,0.1],[0.4,0.1]]", &format!("[{}]", many.join(","))));
    assert!(e.contains("dynamic_obstacles[0].waypoints"), "{e}");
}
