//! No input panics: mutated scenario files either load with a message or run.
mod common;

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
    assert!(World::new(&base).plan_errors().is_empty(), "the unmutated scene plans");
    let mut rng = Rng::new(99);
    let (mut loaded, mut rejected) = (0, 0);
    for _ in 0..600 {
        let mut text = BASE.to_string();
        for _ in 0..1 + (rng.uniform() * 1.5) as usize {
            text = mutate(&mut rng, &text);
        }
        match Scenario::from_json(&text.replace("ROWS", ROWS), &NoFiles) {
            Ok(sc) => {
                loaded += 1;
                let mut w = World::new(&sc);
                for _ in 0..50 {
                    w.step(sc.file.sim.dt);
                }
                let _ = w.reports();
                assert!(Scenario::from_json(&sc.to_json(), &NoFiles).is_ok(), "export of a loaded scene reloads");
            }
            Err(e) => {
                rejected += 1;
                assert!(!e.is_empty());
                assert!(!e.contains("panicked"), "{e}");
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
        let _ = avi_playground::formats::movingai::parse_map(&garble(&mut rng, &map), 0.05, Default::default());
        let _ = avi_playground::formats::movingai::parse_scen(&garble(&mut rng, &scen));
        match avi_playground::formats::share::decode(&garble(&mut rng, &link)) {
            Ok(sc) => {
                let mut w = World::new(&sc);
                w.step(sc.file.sim.dt);
            }
            Err(e) => assert!(!e.is_empty()),
        }
    }
    // Random characters as a link: a readable error (they are not a v1 link).
    assert!(avi_playground::formats::share::decode("").is_err());
    for n in [1usize, 5, 64, 700] {
        let junk: String = (0..n).map(|_| (b'!' + (rng.uniform() * 90.0) as u8) as char).collect();
        let e = avi_playground::formats::share::decode(&junk).unwrap_err();
        assert!(!e.is_empty());
    }
}
