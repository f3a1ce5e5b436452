//! Shared helpers of the behaviour tests.
#![allow(dead_code)]

use avi_playground::formats::scenario::{DirSource, NoFiles, RobotSpec, Scenario};
use avi_playground::sim::controller::ControllerKind;
use avi_playground::sim::grid::Grid;
use avi_playground::sim::world::World;
use std::path::PathBuf;

/// Path of a file in the repository.
pub fn repo(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// Loads a preset from maps/.
pub fn preset(name: &str) -> Scenario {
    let p = repo(&format!("maps/{name}.json"));
    let text = std::fs::read_to_string(&p).unwrap();
    Scenario::from_json(&text, &DirSource(repo("maps"))).unwrap()
}

/// A scenario from inline JSON pieces: rows, robots and extra top-level fields.
pub fn inline(rows: &[&str], robots: &str, extra: &str) -> Scenario {
    let rows: Vec<String> = rows.iter().map(|r| format!("\"{r}\"")).collect();
    let text = format!(
        "{{\"version\":1,\"name\":\"t\",\"map\":{{\"resolution\":0.05,\"rows\":[{}]}},\"robots\":{robots}{extra}}}",
        rows.join(",")
    );
    Scenario::from_json(&text, &NoFiles).unwrap()
}

/// An open room of `w` x `h` cells with a wall border.
pub fn room(w: usize, h: usize) -> Vec<String> {
    (0..h).map(|y| if y == 0 || y == h - 1 { "#".repeat(w) } else { format!("#{}#", ".".repeat(w - 2)) }).collect()
}

/// Robots on a 0.6 m lattice, each heading for the lattice point 3 m to its
/// right. The robots are set after parsing: a scenario file holds at most
/// `formats::scenario::MAX_ROBOTS`.
pub fn lattice(n: usize) -> Scenario {
    let side = (n as f64).sqrt().ceil() as usize;
    let w_m = side as f64 * 0.6 + 5.0;
    let h_m = side as f64 * 0.6 + 2.0;
    let (w, h) = ((w_m / 0.05) as usize, (h_m / 0.05) as usize);
    let rows = room(w, h);
    let text = format!(
        r#"{{"version":1,"name":"lattice{n}","map":{{"rows":{}}},"robots":[{{"start":[1,1,0],"goal":[4,1]}}]}}"#,
        serde_json::to_string(&rows).unwrap(),
    );
    let mut sc = Scenario::from_json(&text, &NoFiles).unwrap();
    sc.file.robots = (0..n)
        .map(|i| {
            let (x, y) = (1.0 + (i % side) as f64 * 0.6, 1.0 + (i / side) as f64 * 0.6);
            RobotSpec { start: [x, y, 0.0], goal: [x + 3.0, y], controller: ControllerKind::Adaptive }
        })
        .collect();
    sc
}

/// Runs a scenario to its time limit (or until all robots arrive).
pub fn run(sc: &Scenario) -> World {
    let mut w = World::new(&sc.world_spec());
    w.telemetry_every = 1;
    w.run(sc.file.sim.dt, sc.file.sim.duration_s);
    w
}

/// Plain Dijkstra with the same moves, the reference for optimality.
pub fn dijkstra(grid: &Grid, s: (i64, i64), t: (i64, i64)) -> Option<f64> {
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let mut dist = vec![f64::INFINITY; (w * h) as usize];
    let mut done = vec![false; (w * h) as usize];
    dist[(s.1 * w + s.0) as usize] = 0.0;
    loop {
        let mut best = None;
        for i in 0..dist.len() {
            if !done[i] && dist[i].is_finite() && best.is_none_or(|b: usize| dist[i] < dist[b]) {
                best = Some(i);
            }
        }
        let i = best?;
        done[i] = true;
        let (x, y) = (i as i64 % w, i as i64 / w);
        if (x, y) == t {
            return Some(dist[i]);
        }
        for dx in -1..=1i64 {
            for dy in -1..=1i64 {
                let (nx, ny) = (x + dx, y + dy);
                if (dx, dy) == (0, 0) || grid.blocked(nx, ny) {
                    continue;
                }
                if dx != 0 && dy != 0 && (grid.blocked(x + dx, y) || grid.blocked(x, y + dy)) {
                    continue;
                }
                let c = dist[i] + if dx != 0 && dy != 0 { std::f64::consts::SQRT_2 } else { 1.0 };
                let j = (ny * w + nx) as usize;
                if c < dist[j] {
                    dist[j] = c;
                }
            }
        }
    }
}

/// Runs the `avi` runner in the repository: exit code, stdout, stderr.
pub fn avi(args: &[&str]) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_avi")).args(args).current_dir(repo("")).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// Asserts that each of `cases` (arguments, a part of the message) exits with
/// code 2 and one line on stderr that holds the part, no backtrace.
pub fn assert_usage_errors(cases: &[(Vec<&str>, &str)]) {
    for (args, want) in cases {
        let (code, out, err) = avi(args);
        assert_eq!(code, 2, "{args:?}: {out} {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: one line, no backtrace: {err}");
        assert!(err.contains(want), "{args:?}: expected {want:?} in {err:?}");
    }
}

/// Asserts that each of `cases` (arguments, a part of the message) is a bad
/// option that the command line's parser (clap) refuses: exit code 2, its
/// message on stderr (several lines: the error, often a usage line, a
/// pointer to `--help`) holding the part, nothing on stdout.
pub fn assert_option_errors(cases: &[(Vec<&str>, &str)]) {
    for (args, want) in cases {
        let (code, out, err) = avi(args);
        assert_eq!(code, 2, "{args:?}: {out} {err}");
        assert!(out.is_empty(), "{args:?}: nothing on stdout: {out}");
        assert!(err.starts_with("error: ") || err.contains("Usage:"), "{args:?}: clap's message: {err}");
        assert!(err.contains("--help"), "{args:?}: clap's message says where the help is: {err}");
        assert!(err.contains(want), "{args:?}: expected {want:?} in {err:?}");
    }
}
