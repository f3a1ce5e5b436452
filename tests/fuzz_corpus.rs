//! Replays the committed fuzz corpus (`fuzz/corpus/<target>/`) and the crash
//! inputs of fixed bugs (`fuzz/regressions/<target>/`) through the fuzz
//! targets' own bodies (`fuzz/src/targets.rs`, included here: one copy), on
//! stable Rust, so a finding once fixed stays fixed. A panic fails the test
//! and names the file.
#![cfg(not(target_arch = "wasm32"))]
mod common;

#[path = "../fuzz/src/targets.rs"]
mod targets;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

/// The files of `dir` (none when it does not exist), sorted.
fn files(dir: &Path) -> Vec<std::path::PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else { return Vec::new() };
    let mut out: Vec<_> = entries.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| p.is_file()).collect();
    out.sort();
    out
}

/// Runs every file under `fuzz/<kind>/<target>/` through its target; returns
/// how many ran and the failures (file and panic message).
fn replay(kind: &str) -> (usize, Vec<String>) {
    let root = common::repo("fuzz").join(kind);
    if let Ok(entries) = std::fs::read_dir(&root) {
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().to_string();
            assert!(
                targets::TARGETS.iter().any(|(t, _)| *t == name),
                "fuzz/{kind}/{name}: no fuzz target of that name"
            );
        }
    }
    let (mut ran, mut failed) = (0, Vec::new());
    for &(name, body) in targets::TARGETS {
        for file in files(&root.join(name)) {
            let data = std::fs::read(&file).unwrap();
            ran += 1;
            if let Err(e) = catch_unwind(AssertUnwindSafe(|| body(&data))) {
                let msg =
                    e.downcast_ref::<&str>().map(|s| s.to_string()).or_else(|| e.downcast_ref::<String>().cloned());
                failed.push(format!("{}: {}", file.display(), msg.unwrap_or_default()));
            }
        }
    }
    (ran, failed)
}

#[test]
fn the_fuzz_corpus_replays_without_a_panic() {
    let (ran, failed) = replay("corpus");
    eprintln!("{ran} corpus inputs replayed");
    for &(name, _) in targets::TARGETS {
        assert!(!files(&common::repo("fuzz/corpus").join(name)).is_empty(), "fuzz/corpus/{name} is empty");
    }
    assert!(failed.is_empty(), "{} of {ran} corpus inputs panicked:\n{}", failed.len(), failed.join("\n"));
}

#[test]
fn the_fixed_fuzz_findings_stay_fixed() {
    let (ran, failed) = replay("regressions");
    eprintln!("{ran} regression inputs replayed");
    assert!(failed.is_empty(), "{} of {ran} regression inputs panicked:\n{}", failed.len(), failed.join("\n"));
}

/// Small scenes for the seeds: every controller, motion mode and scan, unknown
/// and dynamic obstacles, noise, a `map.file` (which `NoFiles` refuses).
fn small_scenes() -> Vec<String> {
    let rows = common::room(24, 16);
    let rows: Vec<String> = rows.iter().map(|r| format!("{r:?}")).collect();
    let rows = rows.join(",");
    let mut out = Vec::new();
    for (i, (controller, mode, scan)) in
        [("adaptive", "loop", "paper7"), ("conventional", "ping_pong", "full360"), ("goal_attracted", "once", "paper7")]
            .into_iter()
            .enumerate()
    {
        out.push(format!(
            r#"{{"version":1,"name":"seed {i}","description":"d","map":{{"resolution":0.05,"origin":[-0.5,0.25],"rows":[{rows}]}},
"unknown_obstacles":[{{"box":[0.2,0.6,0.3,0.7]}}],
"dynamic_obstacles":[{{"radius":0.05,"speed":0.2,"mode":"{mode}","start_delay_s":0.1,"waypoints":[[0.0,0.5],[0.5,0.8]]}}],
"robots":[{{"start":[-0.3,0.45,0.0],"goal":[0.4,0.8],"controller":"{controller}"}},{{"start":[0.4,0.45,3.1],"goal":[-0.3,0.8]}}],
"params":{{"scan":"{scan}","range_noise_std":0.01,"stall_time":0.5,"keep_right_gain":1.0}},"sim":{{"dt":0.05,"duration_s":3.0,"seed":{i}}}}}"#
        ));
    }
    out.push(
        r#"{"version":1,"name":"file","map":{"file":"arena.map"},"robots":[{"start":[1,1,0],"goal":[2,2]}]}"#.into(),
    );
    out.push(r#"{"version":1,"name":"ros","map":{"file":"m.yaml","unknown_as_free":true},"robots":[]}"#.into());
    out
}

/// Writes the seed corpus (before minimisation) to `$AVI_SEED_DIR/<target>/`:
/// `bash scripts/fuzz.sh --minimize` runs it, then `cargo fuzz cmin` into
/// `fuzz/corpus/`.
#[test]
#[ignore = "writes files; run by scripts/fuzz.sh --minimize"]
fn write_seed_corpus() {
    use avi_playground::formats::{presets, ros, share};
    use avi_playground::sim::grid::Grid;
    use avi_playground::sim::rng::Rng;
    let root = std::path::PathBuf::from(std::env::var("AVI_SEED_DIR").expect("AVI_SEED_DIR names the seed folder"));
    let put = |target: &str, name: &str, bytes: &[u8]| {
        let dir = root.join(target);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join(name), bytes).unwrap();
    };
    // Scenario JSON and links: the presets (the two circle swaps, 52 KB of
    // rows each, only as links) and the small scenes.
    for (name, text) in presets::PRESETS {
        if !name.starts_with("circle-swap") {
            put("scenario_json", &format!("{name}.json"), text.as_bytes());
        }
        let sc = presets::load(name).unwrap();
        put("share_link", &format!("{name}.link"), share::encode(&sc).as_bytes());
        put("share_link", &format!("{name}.link.json"), share::link_json(&sc).as_bytes());
    }
    for (i, text) in small_scenes().iter().enumerate() {
        put("scenario_json", &format!("small-{i}.json"), text.as_bytes());
        if let Ok(sc) = share::from_json(text) {
            put("scenario_json", &format!("small-{i}.export.json"), sc.to_json().as_bytes());
            let link = share::encode(&sc);
            put("share_link", &format!("small-{i}.link"), format!("http://127.0.0.1:8000/#{link}").as_bytes());
            put("share_link", &format!("small-{i}.link.json"), share::link_json(&sc).as_bytes());
        }
    }
    // Moving AI: the benchmark files and a tiny map of every character.
    let dir = common::repo("tests/data/movingai");
    put("movingai_map", "arena.map", &std::fs::read(dir.join("arena.map")).unwrap());
    put("movingai_map", "tiny.map", b"type octile\nheight 3\nwidth 4\nmap\n.GS@\r\nOTW.\n....\n");
    put("movingai_scen", "arena.map.scen", &std::fs::read(dir.join("arena.map.scen")).unwrap());
    put(
        "movingai_scen",
        "tiny.scen",
        b"version 1.0\n3\ttiny.map\t4\t3\t0\t0\t3\t2\t3.82842\r\n1 t.map 4 3 1 1 2 2 1.41421\n",
    );
    // ROS: YAML variants, PGM variants, and pairs of them.
    let mut g = Grid::new(5, 4, 0.05, glam::DVec2::new(-1.0, -2.0)).unwrap();
    for (x, y) in [(0, 0), (1, 1), (4, 3), (2, 0)] {
        g.set(x, y, true);
    }
    let (yaml, p5) = ros::encode_ros_map(&g, "map.pgm");
    let yamls = [
        yaml.clone(),
        "# saved\nimage: \"my map.pgm\" # c\nresolution: 0.1\norigin: [1, -2.5, 0.3]\nnegate: 1\nmode: scale\noccupied_thresh: 0.5\nfree_thresh: 0.25\n".to_string(),
        "%YAML 1.1\n---\nimage: 'm.pgm'\r\nresolution: 1\r\norigin: [0, 0, 0,]\r\nmode: raw\r\nnegate: true\r\nextra:\n  - nested\n...\n".to_string(),
    ];
    let pgm =
        |w: usize, h: usize, maxval: u16, px: &[u16]| ros::Pgm { width: w, height: h, maxval, pixels: px.to_vec() };
    let images = [
        p5,
        pgm(3, 2, 255, &[0, 254, 205, 100, 255, 1]).encode(true, "plain"),
        pgm(2, 2, 65535, &[0, 65535, 30000, 257]).encode(false, "sixteen"),
        pgm(2, 1, 1000, &[1000, 0]).encode(true, "wide plain"),
        b"P5 2 1 255\n\n#".to_vec(),
    ];
    for (i, y) in yamls.iter().enumerate() {
        put("ros_yaml", &format!("{i}.yaml"), y.as_bytes());
    }
    for (i, img) in images.iter().enumerate() {
        put("pgm", &format!("{i}.pgm"), img);
    }
    for (i, y) in yamls.iter().enumerate() {
        for (j, img) in images.iter().enumerate().filter(|(j, _)| (i + j) % 2 == 0 || i == 0) {
            let mut pair = y.as_bytes().to_vec();
            pair.push(0);
            pair.extend(img);
            put("ros_pair", &format!("{i}-{j}.pair"), &pair);
        }
    }
    // Editor sessions: random bytes (arbitrary reads any bytes as commands).
    let mut rng = Rng::new(2024);
    for i in 0..32 {
        let n = 8 + (rng.uniform() * 400.0) as usize;
        let bytes: Vec<u8> = (0..n).map(|_| (rng.uniform() * 256.0) as u8).collect();
        put("editor", &format!("random-{i}.bin"), &bytes);
    }
}
