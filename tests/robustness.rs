//! No input panics: mutated scenario files, maps, .scen files and links
//! either load or give a message, and what loads runs. Every attempt runs
//! under `catch_unwind`, so a panic anywhere fails the test with the input
//! that caused it.
mod common;

use std::panic::{catch_unwind, AssertUnwindSafe};

/// Runs `f` on `input`; a panic becomes an error naming the input.
fn no_panic<T>(what: &str, input: &str, f: impl FnOnce() -> T) -> T {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(v) => v,
        Err(e) => {
            let msg = e.downcast_ref::<&str>().map(|s| s.to_string()).or_else(|| e.downcast_ref::<String>().cloned());
            panic!("{what} panicked ({}) on input:\n{input}", msg.unwrap_or_default())
        }
    }
}

use avi_playground::formats::scenario::{NoFiles, Scenario};
use avi_playground::sim::rng::Rng;
use avi_playground::sim::world::World;

const BASE: &str = r#"{"version":1,"name":"r","map":{"resolution":0.05,"origin":[0.0,0.0],
"rows":ROWS},
"unknown_obstacles":[{"box":[1.2,0.4,1.4,0.6]}],
"dynamic_obstacles":[{"radius":0.1,"speed":0.3,"mode":"loop","start_delay_s":0.5,"waypoints":[[0.5,0.7],[1.5,0.7]]}],
"robots":[{"start":[0.3,0.3,0.0],"goal":[1.7,0.7],"controller":"adaptive"},
          {"start":[1.7,0.3,3.1],"goal":[0.3,0.7],"controller":"conventional"}],
"params":{"keep_right_gain":0.5,"range_noise_std":0.01},"sim":{"dt":0.02,"duration_s":5.0,"seed":3}}"#;

const ROWS: &str = r#"["@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@","@......................................@","@......................................@","@......................................@","@......................................@","@......................................@","@......................................@","@......................................@","@...............@@@@...................@","@......................................@","@......................................@","@......................................@","@......................................@","@......................................@","@......................................@","@......................................@","@......................................@","@......................................@","@......................................@","@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@"]"#;

const REPLACEMENTS: &[&str] = &[
    "0",
    "-1",
    "1e308",
    "-1e308",
    "1e-308",
    "NaN",
    "null",
    "\"x\"",
    "[]",
    "{}",
    "[1]",
    "[1,2,3,4,5]",
    "true",
    "9999999",
    "\"@\"",
    "\"....\"",
    "-0.0",
    "4097",
];

fn mutate(rng: &mut Rng, text: &str) -> String {
    let bytes: Vec<char> = text.chars().collect();
    let at = (rng.uniform() * bytes.len() as f64) as usize;
    // Mostly number swaps (which often still load), sometimes structural damage.
    let op = rng.uniform();
    match if op < 0.7 { 1 } else { (rng.uniform() * 4.0) as u32 } {
        0 => {
            // Delete a short run.
            let len = 1 + (rng.uniform() * 6.0) as usize;
            bytes[..at].iter().chain(bytes[(at + len).min(bytes.len())..].iter()).collect()
        }
        1 => {
            // Replace the number or token that starts at a digit.
            let start = (at..bytes.len()).find(|&i| bytes[i].is_ascii_digit()).unwrap_or(at);
            let end = (start..bytes.len()).find(|&i| !(bytes[i].is_ascii_digit() || bytes[i] == '.')).unwrap_or(start);
            let rep = REPLACEMENTS[(rng.uniform() * REPLACEMENTS.len() as f64) as usize];
            let mut s: String = bytes[..start].iter().collect();
            s.push_str(rep);
            s.extend(&bytes[end..]);
            s
        }
        2 => {
            // Duplicate a run (extra fields, repeated entries).
            let len = 1 + (rng.uniform() * 20.0) as usize;
            let end = (at + len).min(bytes.len());
            bytes[..end].iter().chain(bytes[at..].iter()).collect()
        }
        _ => {
            // Swap in a random printable character.
            let mut b = bytes.clone();
            if at < b.len() {
                b[at] = (b' ' + (rng.uniform() * 94.0) as u8) as char;
            }
            b.into_iter().collect()
        }
    }
}

#[test]
fn mutated_scenarios_never_panic() {
    // Mutations hit the fields, not the map rows (the grid parser has its own tests).
    let base = Scenario::from_json(&BASE.replace("ROWS", ROWS), &NoFiles).unwrap();
    assert!(World::new(&base.world_spec()).plan_errors().is_empty(), "the unmutated scene plans");
    let mut rng = Rng::new(99);
    let (mut loaded, mut rejected) = (0, 0);
    for _ in 0..600 {
        let mut text = BASE.to_string();
        for _ in 0..1 + (rng.uniform() * 1.5) as usize {
            text = mutate(&mut rng, &text);
        }
        let full = text.replace("ROWS", ROWS);
        match no_panic("loading a scenario", &text, || Scenario::from_json(&full, &NoFiles)) {
            Ok(sc) => {
                loaded += 1;
                let reloads = no_panic("running a loaded scenario", &text, || {
                    let mut w = World::new(&sc.world_spec());
                    for _ in 0..50 {
                        w.step(sc.file.sim.dt);
                    }
                    let _ = w.reports();
                    let _ = w.goal_warnings();
                    Scenario::from_json(&sc.to_json(), &NoFiles).is_ok()
                });
                assert!(reloads, "export of a loaded scene reloads: {text}");
            }
            Err(e) => {
                rejected += 1;
                assert!(!e.problem.is_empty());
            }
        }
    }
    eprintln!("{loaded} loaded, {rejected} rejected");
    assert!(loaded > 30 && rejected > 30, "both paths exercised: {loaded} loaded, {rejected} rejected");
}

fn garble(rng: &mut Rng, text: &str) -> String {
    let mut t = text.to_string();
    for _ in 0..1 + (rng.uniform() * 3.0) as usize {
        t = mutate(rng, &t);
    }
    t
}

#[test]
fn mutated_map_scen_and_link_texts_never_panic() {
    let dir = common::repo("tests/data/movingai");
    let map = std::fs::read_to_string(dir.join("arena.map")).unwrap();
    let scen = std::fs::read_to_string(dir.join("arena.map.scen")).unwrap();
    let link = avi_playground::formats::share::encode(&common::preset("paper-sim2"));
    let mut rng = Rng::new(7);
    for _ in 0..300 {
        let m = garble(&mut rng, &map);
        no_panic("parsing a .map", &m, || avi_playground::formats::movingai::parse_map(&m, 0.05, Default::default()))
            .ok();
        let q = garble(&mut rng, &scen);
        no_panic("parsing a .scen", &q, || avi_playground::formats::movingai::parse_scen(&q)).ok();
        let l = garble(&mut rng, &link);
        match no_panic("decoding a link", &l, || avi_playground::formats::share::decode(&l)) {
            Ok(sc) => no_panic("running a decoded link", &l, || {
                let mut w = World::new(&sc.world_spec());
                w.step(sc.file.sim.dt);
            }),
            Err(e) => assert!(!e.is_empty()),
        }
    }
    // Random characters as a link: a readable error (they are not a v1 link).
    assert!(avi_playground::formats::share::decode("").is_err());
    for n in [1usize, 5, 64, 700] {
        let junk: String = (0..n).map(|_| (b'!' + (rng.uniform() * 90.0) as u8) as char).collect();
        let e = no_panic("decoding junk", &junk, || avi_playground::formats::share::decode(&junk)).unwrap_err();
        assert!(!e.is_empty());
    }
}

#[test]
fn a_panic_in_the_checked_code_fails_the_test() {
    // The guard itself: a panicking closure must not pass silently.
    let caught = catch_unwind(|| no_panic("a deliberate panic", "input", || panic!("boom")));
    assert!(caught.is_err());
}
