//! Scenario files: every preset loads; bad files are rejected with a message naming the field.
mod common;

use avi_playground::formats::scenario::{NoFiles, Scenario};

const GOOD: &str = r#"{ "version": 1, "name": "t", "description": "d",
  "map": { "resolution": 0.05, "origin": [0.0, 0.0], "rows": ["..........", ".####.....", ".........."] },
  "unknown_obstacles": [ { "box": [0.3, 0.0, 0.4, 0.05] } ],
  "dynamic_obstacles": [ { "radius": 0.05, "speed": 0.3, "mode": "ping_pong", "start_delay_s": 0.0, "waypoints": [[0.1,0.1],[0.4,0.1]] } ],
  "robots": [ { "start": [0.025, 0.025, 0.0], "goal": [0.475, 0.125], "controller": "adaptive" } ],
  "params": { "stiffness": 3.0 },
  "sim": { "dt": 0.02, "duration_s": 120.0, "seed": 1 } }"#;

fn err(text: &str) -> String {
    Scenario::from_json(text, &NoFiles).unwrap_err()
}

#[test]
fn the_issue_example_shape_parses() {
    let s = Scenario::from_json(GOOD, &NoFiles).unwrap();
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
fn a_robot_inside_a_wall_is_reported_by_the_world() {
    let s = Scenario::from_json(
        &GOOD.replace("\"start\": [0.025, 0.025, 0.0]", "\"start\": [0.125, 0.075, 0.0]"),
        &NoFiles,
    )
    .unwrap();
    let w = avi_playground::sim::world::World::new(&s.world_spec());
    let errs = w.plan_errors();
    assert_eq!(errs.len(), 1);
    assert!(errs[0].1.to_string().contains("start is inside an obstacle"));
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
