//! Our A* and Jump Point Search against `pathfinding::directed::astar` (with
//! integer costs, its fast use) on the same queries with the same moves: the
//! Moving AI maps arena, den312d and den520d (games), Paris_1_256 (a city),
//! random512-20-0 (20 % random) and maze512-2-5 (2-cell corridors), every
//! query of their `.scen` files in `tests/data/movingai`; maze512-2-0 (2-cell
//! corridors, the named maze), which has no scenario file, on 200
//! seeded queries drawn here (tests/data/README.md); a seeded 1024x1024
//! random map, a 1024x1024 map of rooms, and a 511x511 maze of one-cell
//! corridors. Jump Point Search's bit grid is built
//! once per map, outside the timing, as the world builds it once per map;
//! JPS+ reads the same bit grid's jump table, also built once per map and
//! timed apart (`jps+ table`).

use avi_playground::formats::movingai::parse_scen;
use avi_playground::sim::astar::{octile, AStar};
use avi_playground::sim::grid::{BitGrid, Grid};
use avi_playground::sim::jps::{Jps, JpsCounts, JumpTable};
use avi_playground::sim::rng::Rng;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use glam::DVec2;
use std::hint::black_box;

/// Integer costs for `pathfinding` (straight 1,000,000, diagonal 1,414,214):
/// its fast way of use; floating-point costs need a wrapper and run slower.
const STRAIGHT: u64 = 1_000_000;
const DIAGONAL: u64 = 1_414_214;

fn their_astar(g: &Grid, s: (i64, i64), t: (i64, i64)) -> Option<f64> {
    let free = |x: i64, y: i64| !g.blocked(x, y);
    let h = |x: i64, y: i64| {
        let (a, b) = ((t.0 - x).unsigned_abs(), (t.1 - y).unsigned_abs());
        let (hi, lo) = if a > b { (a, b) } else { (b, a) };
        (hi - lo) * STRAIGHT + lo * DIAGONAL
    };
    pathfinding::directed::astar::astar(
        &s,
        |&(x, y)| {
            let mut v: Vec<((i64, i64), u64)> = Vec::with_capacity(8);
            for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)] {
                let (nx, ny) = (x + dx, y + dy);
                if !free(nx, ny) {
                    continue;
                }
                if dx != 0 && dy != 0 {
                    if !free(x + dx, y) || !free(x, y + dy) {
                        continue;
                    }
                    v.push(((nx, ny), DIAGONAL));
                } else {
                    v.push(((nx, ny), STRAIGHT));
                }
            }
            v
        },
        |&(x, y)| h(x, y),
        |&p| p == t,
    )
    .map(|(_, c)| c as f64 / STRAIGHT as f64)
}

/// A (start, goal) cell query.
type Query = ((i64, i64), (i64, i64));

/// A map and its queries.
type Bench = (Grid, Vec<Query>);

/// A Moving AI map of `tests/data/movingai` and every query of its `.scen` file.
fn moving_ai(name: &str) -> Bench {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/movingai");
    let map = format!("{name}.map");
    let g = avi_playground::formats::movingai::parse_map(
        &std::fs::read_to_string(dir.join(&map)).unwrap(),
        1.0,
        DVec2::ZERO,
    )
    .unwrap();
    let h = g.height() as i64;
    let q = parse_scen(&std::fs::read_to_string(dir.join(format!("{map}.scen"))).unwrap())
        .unwrap()
        .iter()
        .map(|q| ((q.start.0, h - 1 - q.start.1), (q.goal.0, h - 1 - q.goal.1)))
        .collect();
    (g, q)
}

/// A label per cell, the same for cells joined by straight steps (with no
/// corner cutting, the diagonal steps join no more); blocked cells get none.
fn components(g: &Grid) -> Vec<Option<usize>> {
    let (w, h) = (g.width() as i64, g.height() as i64);
    let mut label = vec![None; (w * h) as usize];
    let mut next = 0;
    for start in 0..w * h {
        if label[start as usize].is_some() || g.blocked(start % w, start / w) {
            continue;
        }
        label[start as usize] = Some(next);
        let mut stack = vec![start];
        while let Some(i) = stack.pop() {
            for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
                let (x, y) = (i % w + dx, i / w + dy);
                if x >= 0 && y >= 0 && x < w && y < h && !g.blocked(x, y) && label[(y * w + x) as usize].is_none() {
                    label[(y * w + x) as usize] = Some(next);
                    stack.push(y * w + x);
                }
            }
        }
        next += 1;
    }
    label
}

/// A Moving AI map with no scenario file: `count` queries drawn with `seed`
/// by `queries`, kept where start and goal share a component.
fn drawn(name: &str, seed: u64, count: usize, min_len: f64) -> Bench {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/data/movingai/{name}.map"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let g = avi_playground::formats::movingai::parse_map(&text, 1.0, DVec2::ZERO)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let (label, w) = (components(&g), g.width() as i64);
    let mut rng = Rng::new(seed);
    let mut q = vec![];
    while q.len() < count {
        let (s, t) = queries(&g, &mut rng, 1, min_len)[0];
        if label[(s.1 * w + s.0) as usize] == label[(t.1 * w + t.0) as usize] {
            q.push((s, t));
        }
    }
    (g, q)
}

fn random_map() -> Bench {
    let mut rng = Rng::new(2024);
    let n = 1024;
    let mut g = Grid::new(n, n, 1.0, DVec2::ZERO).unwrap();
    for y in 0..n as i64 {
        for x in 0..n as i64 {
            g.set(x, y, rng.uniform() < 0.2);
        }
    }
    let mut q = vec![];
    while q.len() < 8 {
        let mut cell = || ((rng.uniform() * n as f64) as i64, (rng.uniform() * n as f64) as i64);
        let (s, t) = (cell(), cell());
        if !g.blocked(s.0, s.1) && !g.blocked(t.0, t.1) && octile(t.0 - s.0, t.1 - s.1) > 300.0 {
            q.push((s, t));
        }
    }
    (g, q)
}

/// Random queries between free cells at least `min_len` apart.
fn queries(g: &Grid, rng: &mut Rng, count: usize, min_len: f64) -> Vec<Query> {
    let (w, h) = (g.width() as f64, g.height() as f64);
    let mut q = vec![];
    while q.len() < count {
        let mut cell = || ((rng.uniform() * w) as i64, (rng.uniform() * h) as i64);
        let (s, t) = (cell(), cell());
        if !g.blocked(s.0, s.1) && !g.blocked(t.0, t.1) && octile(t.0 - s.0, t.1 - s.1) > min_len {
            q.push((s, t));
        }
    }
    q
}

fn rooms() -> Bench {
    // 32 x 32 cell rooms, each wall with one door at a seeded place.
    let (n, room) = (1024i64, 32i64);
    let mut rng = Rng::new(7);
    let mut g = Grid::new(n as usize, n as usize, 1.0, DVec2::ZERO).unwrap();
    for y in 0..n {
        for x in 0..n {
            g.set(x, y, x % room == 0 || y % room == 0);
        }
    }
    for by in 0..n / room {
        for bx in 0..n / room {
            let (x0, y0) = (bx * room, by * room);
            let d = 1 + (rng.uniform() * (room - 2) as f64) as i64;
            for k in 0..3 {
                g.set(x0 + (d + k).min(room - 1), y0, false);
                g.set(x0, y0 + (d + k).min(room - 1), false);
            }
        }
    }
    let q = queries(&g, &mut rng, 8, 300.0);
    (g, q)
}

fn maze() -> Bench {
    // A depth-first maze of one-cell corridors, 255 x 255 corridor cells.
    let c = 255i64;
    let n = 2 * c + 1;
    let mut rng = Rng::new(9);
    let mut g = Grid::new(n as usize, n as usize, 1.0, DVec2::ZERO).unwrap();
    for y in 0..n {
        for x in 0..n {
            g.set(x, y, true);
        }
    }
    let mut seen = vec![false; (c * c) as usize];
    let mut stack = vec![(0i64, 0i64)];
    seen[0] = true;
    g.set(1, 1, false);
    while let Some(&(x, y)) = stack.last() {
        let mut next = [(0i64, 0i64); 4];
        let mut k = 0;
        for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
            let (nx, ny) = (x + dx, y + dy);
            if nx >= 0 && ny >= 0 && nx < c && ny < c && !seen[(ny * c + nx) as usize] {
                next[k] = (nx, ny);
                k += 1;
            }
        }
        if k == 0 {
            stack.pop();
            continue;
        }
        let (nx, ny) = next[(rng.uniform() * k as f64) as usize];
        seen[(ny * c + nx) as usize] = true;
        g.set(2 * nx + 1, 2 * ny + 1, false);
        g.set(x + nx + 1, y + ny + 1, false);
        stack.push((nx, ny));
    }
    let q = queries(&g, &mut rng, 8, 200.0);
    (g, q)
}

/// Where JPS's time goes on a map: what its search does per query (printed
/// before the map's timings, so one run gives both).
fn profile(name: &str, bits: &BitGrid, queries: &[Query]) {
    let mut jps = Jps::new();
    let mut sum = JpsCounts::default();
    for &(s, t) in queries {
        let (_, c) = jps.profile(bits, s, t);
        sum.expanded += c.expanded;
        sum.offered += c.offered;
        sum.scans += c.scans;
        sum.words += c.words;
        sum.diagonal_steps += c.diagonal_steps;
    }
    let n = queries.len().max(1) as f64;
    eprintln!(
        "jps profile {name}: {} queries; per query {:.0} expanded, {:.0} offered, {:.0} straight scans reading {:.0} words, {:.0} diagonal steps",
        queries.len(),
        sum.expanded as f64 / n,
        sum.offered as f64 / n,
        sum.scans as f64 / n,
        sum.words as f64 / n,
        sum.diagonal_steps as f64 / n
    );
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("planners");
    group.sample_size(10);
    for (name, (g, queries)) in [
        ("arena", moving_ai("arena")),
        ("den312d", moving_ai("den312d")),
        ("den520d", moving_ai("den520d")),
        ("Paris_1_256", moving_ai("Paris_1_256")),
        ("random512-20-0", moving_ai("random512-20-0")),
        ("maze512-2-5", moving_ai("maze512-2-5")),
        // Drawn more than 300 cells apart (octile): their optimal lengths
        // average 2,370 (median 2,146), maze512-2-5's published 2,459 (2,548).
        ("maze512-2-0", drawn("maze512-2-0", 2020, 200, 300.0)),
        ("random1024", random_map()),
        ("rooms1024", rooms()),
        ("maze511", maze()),
    ] {
        // Same answers first: the comparison is only fair if all find the same optimum.
        let (mut ours, mut jps, bits) = (AStar::new(), Jps::new(), BitGrid::new(&g));
        let plus = BitGrid::new(&g).with_jumps();
        for &(s, t) in &queries {
            let a = ours.plan(&g, s, t).ok().map(|p| p.cost);
            let j = jps.plan(&bits, s, t).ok().map(|p| p.cost);
            assert_eq!(jps.plan(&plus, s, t).ok().map(|p| p.cost), j, "{name}: JPS+ against JPS");
            let b = their_astar(&g, s, t);
            assert_eq!((a.is_some(), j.is_some()), (b.is_some(), b.is_some()));
            if let (Some(a), Some(j), Some(b)) = (a, j, b) {
                // The peer's rounded sqrt 2 (1.414214) drifts by 2e-7 a diagonal step.
                assert!((a - j).abs() < 1e-9 && (a - b).abs() < 1e-3, "{name}: {a} / {j} vs {b}");
            }
        }
        profile(name, &bits, &queries);
        group.bench_with_input(BenchmarkId::new("jps+", name), &queries, |bch, qs| {
            bch.iter(|| {
                for &(s, t) in qs {
                    black_box(jps.plan(&plus, s, t).ok());
                }
            })
        });
        group.bench_with_input(BenchmarkId::new("jps+ table", name), &bits, |bch, bits| {
            bch.iter(|| black_box(JumpTable::new(bits)))
        });
        group.bench_with_input(BenchmarkId::new("jps", name), &queries, |bch, qs| {
            bch.iter(|| {
                for &(s, t) in qs {
                    black_box(jps.plan(&bits, s, t).ok());
                }
            })
        });
        group.bench_with_input(BenchmarkId::new("avi", name), &queries, |bch, qs| {
            bch.iter(|| {
                for &(s, t) in qs {
                    black_box(ours.plan(&g, s, t).ok());
                }
            })
        });
        group.bench_with_input(BenchmarkId::new("pathfinding", name), &queries, |bch, qs| {
            bch.iter(|| {
                for &(s, t) in qs {
                    black_box(their_astar(&g, s, t));
                }
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
