//! The `avi` runner: output shapes, exit codes and messages on bad input.
mod common;

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("avi-runner-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn run_json_has_every_metric() {
    let (code, out, err) = common::avi(&["run", "maps/paper-multi.json", "--json", "--duration", "5"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["scenario"], "paper-multi");
    assert_eq!(v["schema"], 1, "the layout's version");
    let robots = v["robots"].as_array().unwrap();
    assert_eq!(robots.len(), 4);
    for key in [
        "id",
        "controller",
        "reached_goal",
        "time_to_goal_s",
        "path_length_m",
        "cross_track_rms_m",
        "cross_track_max_m",
        "min_clearance_m",
        "collisions",
        "security_zone_time_s",
        "recovery_time_s",
        "omega_sign_reversals",
        "omega_dot_rms",
        "excess_turning_rad",
        "turn_in_place_max_s",
        "no_progress_max_s",
        "first_plan_length_m",
        "arrival_deadline_s",
        "arrived_in_time",
        "stuck",
    ] {
        assert!(robots[0].get(key).is_some(), "missing {key}");
    }
}

#[test]
fn run_controller_override_and_csv() {
    let csv = tmp("csv").join("t.csv");
    let (code, out, err) = common::avi(&[
        "run",
        "maps/paper-sim1.json",
        "--controller",
        "conventional",
        "--duration",
        "2",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("conventional"), "{out}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(avi_playground::sim::metrics::CSV_HEADER));
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 100, "2 s at dt = 0.02");
    let columns = avi_playground::sim::metrics::CSV_HEADER.split(',').count();
    assert!(
        rows.iter().all(|r| r.split(',').count() == columns && r.ends_with(",1")),
        "every row ends with its schema"
    );
}

#[test]
fn bad_input_exits_2_with_one_line() {
    let bad = tmp("bad");
    std::fs::write(bad.join("syntax.json"), "{ \"version\": 1,\n \"name\": }").unwrap();
    std::fs::write(
        bad.join("wall.json"),
        r##"{"version":1,"name":"w","map":{"rows":["#.."]},"robots":[{"start":[0.02,0.02,0],"goal":[0.12,0.02]}]}"##,
    )
    .unwrap();
    let syntax = bad.join("syntax.json");
    let wall = bad.join("wall.json");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["run", "maps/nope.json"], "nope.json"),
        (vec!["run", syntax.to_str().unwrap()], "line 2"),
        (vec!["run", wall.to_str().unwrap()], "robots[0]"),
        (vec!["run", "maps/paper-sim1.json", "--set", "planner=dijkstra"], "jps or astar"),
        (vec!["plan", "--map", "maps/paper-sim1.json", "--from", "100,1", "--to", "2,2"], "off the map"),
        (vec!["scen", "maps/paper-sim1.json"], "line"),
        (
            vec!["scen", "tests/data/movingai/arena.map.scen", "--map", "tests/data/movingai/den312d.map"],
            "does not fit",
        ),
    ];
    common::assert_usage_errors(&cases);
}

#[test]
fn bad_options_exit_2_with_clap_s_message() {
    // Options are clap's: its message runs to several lines (the error, a usage line, a pointer to --help).
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["run", "maps/paper-sim1.json", "--controller", "pid"], "--controller"),
        (vec!["run", "maps/paper-sim1.json", "--controller", "pid"], "adaptive, conventional or goal_attracted"),
        (vec!["run", "maps/paper-sim1.json", "--duration", "-1"], "--duration"),
        (vec!["run", "maps/paper-sim1.json", "--frobnicate"], "--frobnicate"),
        (vec!["run"], "<SCENARIO>"),
        (vec!["plan", "--map", "maps/paper-sim1.json", "--from", "1,1", "--to", "x"], "--to"),
        (vec!["plan", "--map", "maps/paper-sim1.json", "--from", "1,1"], "--to"),
        (vec!["plan", "--map", "m.map", "--from", "1,1", "--to", "2,2", "--planner", "dijkstra"], "jps, astar"),
        (vec!["scen", "a.scen", "--planner", "bfs"], "--planner"),
        (vec!["fly"], "fly"),
        (vec![], "Commands:"),
    ];
    common::assert_option_errors(&cases);
}

#[test]
fn every_command_has_help_listing_the_accepted_values() {
    use avi_playground::sim::params::PARAM_NAMES;
    use avi_playground::sweep::variants::VARY_TABLE;
    let help = |args: &[&str]| {
        let (code, out, err) = common::avi(args);
        assert_eq!(code, 0, "{args:?}: {err}");
        assert!(out.contains("Usage: avi"), "{args:?}: {out}");
        out
    };
    for cmd in ["run", "plan", "scen", "sweep", "suite", "completions"] {
        assert_eq!(help(&[cmd, "-h"]).lines().next(), help(&[cmd, "--help"]).lines().next(), "{cmd}");
    }
    help(&["suite", "generate", "-h"]);
    help(&["suite", "summarize", "--help"]);
    let top = help(&["--help"]);
    assert!(["run", "plan", "scen", "sweep", "suite"].iter().all(|c| top.contains(c)), "{top}");
    let run = help(&["run", "--help"]);
    assert!(run.contains("adaptive, conventional, goal_attracted"), "{run}");
    let sweep = help(&["sweep", "-h"]);
    for name in PARAM_NAMES.iter().copied().chain(VARY_TABLE.iter().map(|v| v.name)) {
        assert!(sweep.contains(name), "sweep -h lists {name}: {sweep}");
    }
    let long = help(&["sweep", "--help"]);
    assert!(VARY_TABLE.iter().all(|v| long.contains(v.what)), "{long}");
    assert!(help(&["scen", "-h"]).contains("jps (the default, as in the world) or astar"));
}

#[test]
fn completions_for_bash() {
    let (code, out, err) = common::avi(&["completions", "bash"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("_avi()") && out.contains("--controller") && out.contains("completions"), "{out}");
}

#[test]
fn plan_in_metres_and_in_cells() {
    let (code, out, _) =
        common::avi(&["plan", "--map", "maps/paper-sim1.json", "--from", "1.0,1.2", "--to", "7.0,4.6", "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["found"], true);
    assert!(v["cost"].as_f64().unwrap() > 6.0 && v["cost"].as_f64().unwrap() < 9.0, "{v}");
    let arena = "tests/data/movingai/arena.map";
    let (code, out, _) = common::avi(&["plan", "--map", arena, "--from", "1,13", "--to", "4,12", "--cells", "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!((v["cost"].as_f64().unwrap() - 3.41421).abs() < 1e-4, "the .scen file's third query: {v}");
    let (code, out, _) = common::avi(&["plan", "--map", arena, "--from", "0,0", "--to", "4,12", "--cells", "--json"]);
    assert_eq!(code, 1, "a blocked start is a planning result, not bad input");
    assert!(out.contains("\"found\":false") && out.contains("start"), "{out}");
}

#[test]
fn scen_json_matches_all() {
    for planner in ["jps", "astar"] {
        let (code, out, err) =
            common::avi(&["scen", "tests/data/movingai/arena.map.scen", "--json", "--planner", planner]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["planner"], planner);
        assert_eq!(v["queries"], 160);
        assert_eq!(v["optimal"], 160);
        assert_eq!(v["pinned"], 160, "5 decimals pin every arena length down");
        assert_eq!((v["shorter"].as_u64(), v["longer"].as_u64()), (Some(0), Some(0)));
        assert!(v["worst_abs_error"].as_f64().unwrap() <= 1e-4);
        assert!(v["plan_ms_total"].as_f64().is_some());
        assert!(v["rule"].as_str().unwrap().contains("diagonal"));
    }
    let (code, out, _) = common::avi(&["scen", "tests/data/movingai/arena.map.scen"]);
    assert_eq!(code, 0);
    assert!(out.contains("planner jps") && out.contains("160 optimal") && out.contains("rule:"), "{out}");
}

#[test]
fn plan_names_its_planner_and_both_find_the_same_cost() {
    let arena = "tests/data/movingai/arena.map";
    let cost = |planner: &[&str]| {
        let mut args = vec!["plan", "--map", arena, "--from", "1,13", "--to", "40,30", "--cells", "--json"];
        args.extend_from_slice(planner);
        let (code, out, err) = common::avi(&args);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        (v["planner"].as_str().unwrap().to_string(), v["cost"].as_f64().unwrap())
    };
    let (jps, astar) = (cost(&[]), cost(&["--planner", "astar"]));
    assert_eq!(jps.0, "jps", "JPS is the default, as in the world");
    assert_eq!(astar.0, "astar");
    assert!((jps.1 - astar.1).abs() < 1e-9, "{jps:?} {astar:?}");
    let (_, out, _) = common::avi(&["plan", "--map", arena, "--from", "1,13", "--to", "40,30", "--cells"]);
    assert!(out.starts_with("path found (jps)"), "{out}");
}

#[test]
fn ros_map_scenario_runs_to_the_goal_and_plans() {
    // The simulation 1 floor written as a ROS map_server map, then driven through the runner.
    let dir = tmp("ros");
    let sc = common::preset("paper-sim1");
    let (yaml, pgm) = avi_playground::formats::ros::encode_ros_map(&sc.known, "floor.pgm");
    std::fs::write(dir.join("floor.yaml"), yaml).unwrap();
    std::fs::write(dir.join("floor.pgm"), pgm).unwrap();
    let mut file = sc.file.clone();
    file.map = avi_playground::formats::scenario::MapSpec { file: Some("floor.yaml".into()), ..Default::default() };
    file.unknown_obstacles.clear();
    std::fs::write(dir.join("ros.json"), serde_json::to_string(&file).unwrap()).unwrap();
    let (code, out, err) = common::avi(&["run", dir.join("ros.json").to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["robots"][0]["reached_goal"], true, "{v}");
    let (code, out, err) = common::avi(&[
        "plan",
        "--map",
        dir.join("floor.yaml").to_str().unwrap(),
        "--from",
        "1.0,1.2",
        "--to",
        "7.0,4.6",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("\"found\":true"), "{out}");
}

#[test]
fn a_compare_scene_runs_as_written_and_says_so() {
    let dir = tmp("compare");
    let file = dir.join("c.json");
    let mut sc = common::preset("paper-sim1");
    sc.file.compare = Some(avi_playground::formats::scenario::CompareSpec::default());
    std::fs::write(&file, sc.to_json()).unwrap();
    let (code, out, err) = common::avi(&["run", file.to_str().unwrap(), "--duration", "2"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("adaptive"), "the robots' own controller: {out}");
    assert!(
        err.contains("compare mode (conventional against adaptive)") && err.contains("--controller conventional"),
        "{err}"
    );
    let (code, out, err) =
        common::avi(&["run", file.to_str().unwrap(), "--duration", "2", "--controller", "conventional"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("conventional") && !err.contains("compare mode"), "{out} {err}");
}

#[test]
fn the_planner_is_set_from_the_command_line() {
    // paper-sim1 says "astar": setting it again changes nothing; with JPS the robot plans
    // a path of the same length (other ties) and reaches its goal too.
    let run = |set: &[&str]| {
        let mut args = vec!["run", "maps/paper-sim1.json", "--json"];
        args.extend_from_slice(set);
        let (code, out, err) = common::avi(&args);
        assert_eq!(code, 0, "{set:?}: {err}");
        out
    };
    let (plain, astar, jps) = (run(&[]), run(&["--set", "planner=astar"]), run(&["--set", "planner=jps"]));
    assert_eq!(plain, astar);
    let v: serde_json::Value = serde_json::from_str(&jps).unwrap();
    assert_eq!(v["robots"][0]["reached_goal"], serde_json::Value::Bool(true), "{jps}");
}

#[cfg(unix)]
#[test]
fn a_reader_that_stops_reading_ends_the_run_quietly() {
    use std::process::{Command, Stdio};
    // `avi run --json | head -c 1` and `avi sweep --jsonl - | head -c 1`:
    // the pipe closes before avi writes.
    let runs: [&[&str]; 2] = [
        &["run", "maps/corridor.json", "--json", "--duration", "5"],
        &["sweep", "maps/corridor.json", "--duration", "5", "--jsonl", "-", "--quiet"],
    ];
    for args in runs {
        let mut child = Command::new(env!("CARGO_BIN_EXE_avi"))
            .args(args)
            .current_dir(common::repo(""))
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Closing our end of the pipe before avi writes.
        child.stdout = None;
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("internal error"), "{args:?}: a closed pipe is not an internal error: {err}");
        assert!(err.is_empty(), "{args:?}: a closed pipe is not worth a message: {err}");
        assert_eq!(out.status.code(), Some(141), "{args:?}: the exit status of a program ended by SIGPIPE: {err}");
    }
}
