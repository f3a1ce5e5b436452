//! `avi scen` on the Moving AI street map Paris_1_256 and on files made from
//! it: its own file at 8 decimals, the same lengths printed with 3 and 2
//! decimals, lengths one octile step away (which must never pass), lengths
//! of a corner-cutting move model, and the file against another map.
mod common;

use avi_playground::formats::movingai::{parse_map, parse_scen, ScenQuery};
use glam::DVec2;
use std::path::PathBuf;

const SQRT2: f64 = std::f64::consts::SQRT_2;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("avi-scen-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn paris() -> (String, Vec<ScenQuery>) {
    let text = std::fs::read_to_string(common::repo("tests/data/movingai/Paris_1_256.map.scen")).unwrap();
    let q = parse_scen(&text).unwrap();
    (text, q)
}

/// The file with each query's length replaced by `len(query)`.
fn rewrite(text: &str, queries: &[ScenQuery], len: impl Fn(&ScenQuery) -> String) -> String {
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    for q in queries {
        let l = &mut lines[q.line - 1];
        let cut = l.rfind('\t').unwrap();
        *l = format!("{}\t{}", &l[..cut], len(q));
    }
    lines.join("\n") + "\n"
}

/// `avi scen FILE --map Paris --json` on `text` written to a scratch file.
fn scen(dir: &str, text: &str, extra: &[&str]) -> serde_json::Value {
    let file = tmp(dir).join("t.map.scen");
    std::fs::write(&file, text).unwrap();
    let mut args = vec!["scen", file.to_str().unwrap(), "--map", "tests/data/movingai/Paris_1_256.map", "--json"];
    args.extend_from_slice(extra);
    let (code, out, err) = common::avi(&args);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).unwrap()
}

fn count(v: &serde_json::Value, key: &str) -> u64 {
    v[key].as_u64().unwrap_or_else(|| panic!("{key} in {v}"))
}

#[test]
fn paris_is_optimal_at_8_3_and_2_decimals() {
    let (text, q) = paris();
    assert_eq!(q.len(), 1090);
    assert!(q.iter().all(|q| q.decimals == 8));
    let eight = scen("p8", &text, &[]);
    assert_eq!((count(&eight, "optimal"), count(&eight, "pinned")), (1090, 1090), "{eight}");
    assert_eq!(eight["planner"], "jps");
    let astar = scen("pa", &text, &["--planner", "astar"]);
    assert_eq!(
        (count(&astar, "optimal"), count(&astar, "pinned"), astar["planner"].as_str()),
        (1090, 1090, Some("astar"))
    );
    let three = scen("p3", &rewrite(&text, &q, |q| format!("{:.3}", q.optimal)), &[]);
    let two = scen("p2", &rewrite(&text, &q, |q| format!("{:.2}", q.optimal)), &[]);
    for v in [&three, &two] {
        assert_eq!(count(v, "optimal"), 1090, "{v}");
        assert_eq!(count(v, "shorter") + count(v, "longer") + count(v, "unreachable"), 0, "{v}");
    }
    // Fewer decimals leave room for other octile lengths: the report says how many it cannot pin down.
    assert!(count(&two, "pinned") < count(&three, "pinned"), "{two} {three}");
    assert!(count(&two, "pinned") < 1090);
}

/// The octile length nearest `q.optimal` that a path of the query could
/// have (the offset's parity, enough steps), other than the one that matches.
fn nearest_other(q: &ScenQuery) -> f64 {
    let (dx, dy) = ((q.goal.0 - q.start.0).unsigned_abs(), (q.goal.1 - q.start.1).unsigned_abs());
    let mut best = f64::INFINITY;
    for b in 0..=(q.optimal / SQRT2) as u64 + 2 {
        let r = (q.optimal - b as f64 * SQRT2).round() as i64;
        for a in (r - 3..=r + 3).filter(|&a| a >= 0).map(|a| a as u64) {
            let ok = a % 2 == (dx + dy) % 2 && a + b >= dx.max(dy) && a + 2 * b >= dx + dy;
            let len = a as f64 + b as f64 * SQRT2;
            if ok && (len - q.optimal).abs() > 1e-6 && (len - q.optimal).abs() < (best - q.optimal).abs() {
                best = len;
            }
        }
    }
    best
}

#[test]
fn a_length_one_octile_step_away_never_passes() {
    // Each query's length moved to the nearest other length a path of it
    // could have, printed with 8 decimals: as close as a wrong path can come.
    let (text, q) = paris();
    let moved: Vec<f64> = q.iter().map(nearest_other).collect();
    let closest = q.iter().zip(&moved).map(|(q, m)| (m - q.optimal).abs()).fold(f64::INFINITY, f64::min);
    assert!(closest < 0.01, "some are very close: {closest}");
    let by_line: std::collections::HashMap<usize, f64> = q.iter().zip(&moved).map(|(q, m)| (q.line, *m)).collect();
    let v = scen("wrong", &rewrite(&text, &q, |q| format!("{:.8}", by_line[&q.line])), &[]);
    assert_eq!(count(&v, "optimal"), 0, "{v}");
    assert_eq!(count(&v, "shorter") + count(&v, "longer"), 1090, "{v}");
    assert!(count(&v, "shorter") > 0 && count(&v, "longer") > 0, "both directions: {v}");
    let worst = v["worst_longer"].as_array().unwrap();
    assert_eq!(worst.len(), 5);
    let diffs: Vec<f64> = worst.iter().map(|w| w["diff"].as_f64().unwrap()).collect();
    assert!(diffs.windows(2).all(|d| d[0] >= d[1]) && diffs[0] > 0.0, "worst first: {diffs:?}");
    assert!(worst[0]["line"].as_u64().unwrap() >= 2);
}

/// Dijkstra where a diagonal step needs only one of its side cells free
/// (cutting corners), on the map's rows (y down, as the .scen file counts).
fn corner_cutting(rows: &[Vec<bool>], s: (i64, i64), t: (i64, i64)) -> f64 {
    let (w, h) = (rows[0].len() as i64, rows.len() as i64);
    let free = |x: i64, y: i64| x >= 0 && y >= 0 && x < w && y < h && rows[y as usize][x as usize];
    let mut dist = vec![f64::INFINITY; (w * h) as usize];
    let mut open = std::collections::BinaryHeap::new();
    dist[(s.1 * w + s.0) as usize] = 0.0;
    open.push((std::cmp::Reverse(0u64), s));
    while let Some((_, (x, y))) = open.pop() {
        let d = dist[(y * w + x) as usize];
        if (x, y) == t {
            return d;
        }
        for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)] {
            let diagonal = dx != 0 && dy != 0;
            if !free(x + dx, y + dy) || (diagonal && !free(x + dx, y) && !free(x, y + dy)) {
                continue;
            }
            let nd = d + if diagonal { SQRT2 } else { 1.0 };
            let j = ((y + dy) * w + x + dx) as usize;
            if nd < dist[j] - 1e-9 {
                dist[j] = nd;
                open.push((std::cmp::Reverse((nd * 1e9) as u64), (x + dx, y + dy)));
            }
        }
    }
    f64::INFINITY
}

#[test]
fn a_file_of_another_move_model_is_named_as_such() {
    let (text, q) = paris();
    let map = std::fs::read_to_string(common::repo("tests/data/movingai/Paris_1_256.map")).unwrap();
    let grid = parse_map(&map, 1.0, DVec2::ZERO).unwrap();
    let h = grid.height() as i64;
    let rows: Vec<Vec<bool>> =
        (0..h).map(|r| (0..grid.width() as i64).map(|x| !grid.blocked(x, h - 1 - r)).collect()).collect();
    let cut: std::collections::HashMap<usize, f64> =
        q.iter().map(|q| (q.line, corner_cutting(&rows, q.start, q.goal))).collect();
    let differ = q.iter().filter(|q| (cut[&q.line] - q.optimal).abs() > 1e-3).count();
    assert!(differ > 100, "cutting corners shortens many of Paris's paths: {differ}");
    let v = scen("cut", &rewrite(&text, &q, |q| format!("{:.8}", cut[&q.line])), &[]);
    assert_eq!(count(&v, "longer"), differ as u64, "ours are longer than the file's: {v}");
    assert_eq!(count(&v, "shorter"), 0, "{v}");
    let notes = v["diagnosis"].to_string();
    assert!(notes.contains("another move model") && notes.contains("cut corners"), "{notes}");
}

#[test]
fn a_file_for_another_map_is_named_as_such() {
    // Paris upside down: the same size, other streets.
    let map = std::fs::read_to_string(common::repo("tests/data/movingai/Paris_1_256.map")).unwrap();
    let lines: Vec<&str> = map.lines().collect();
    let rows = lines.iter().position(|l| l.trim() == "map").unwrap() + 1;
    let flipped: Vec<&str> = lines[..rows].iter().chain(lines[rows..].iter().rev()).copied().collect();
    let dir = tmp("flip");
    std::fs::write(dir.join("Paris_1_256.map"), flipped.join("\n") + "\n").unwrap();
    let scen = dir.join("Paris_1_256.map.scen");
    std::fs::copy(common::repo("tests/data/movingai/Paris_1_256.map.scen"), &scen).unwrap();
    let (code, out, err) = common::avi(&["scen", scen.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("without a path; the worst:") && out.contains("does not fit this map"), "{out}");
}
