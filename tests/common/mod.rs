//! Shared helpers of the behaviour tests.
#![allow(dead_code)]

use avi_playground::formats::scenario::{DirSource, Scenario};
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
    Scenario::from_json(&text, &avi_playground::formats::scenario::NoFiles).unwrap()
}

/// An open room of `w` x `h` cells with a wall border.
pub fn room(w: usize, h: usize) -> Vec<String> {
    (0..h).map(|y| if y == 0 || y == h - 1 { "#".repeat(w) } else { format!("#{}#", ".".repeat(w - 2)) }).collect()
}

/// Runs a scenario to its time limit (or until all robots arrive).
pub fn run(sc: &Scenario) -> World {
    let mut w = World::new(sc);
    w.telemetry_every = 1;
    w.run(sc.file.sim.dt, sc.file.sim.duration_s);
    w
}
