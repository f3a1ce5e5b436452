//! A* against `pathfinding::directed::astar` on the same queries with the same
//! costs: the Moving AI arena map and a seeded 1024x1024 random map.

use avi_playground::formats::movingai::parse_scen;
use avi_playground::sim::astar::{octile, AStar};
use avi_playground::sim::grid::Grid;
use avi_playground::sim::rng::Rng;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use glam::DVec2;
use std::hint::black_box;

/// f64 with a total order, so `pathfinding` can use the same octile costs.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
struct Cost(f64);
impl PartialOrd for Cost {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Eq for Cost {}
impl Ord for Cost {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&o.0)
    }
}
impl std::ops::Add for Cost {
    type Output = Cost;
    fn add(self, o: Cost) -> Cost {
        Cost(self.0 + o.0)
    }
}
impl num_traits_zero::Zero for Cost {
    fn zero() -> Self {
        Cost(0.0)
    }
    fn is_zero(&self) -> bool {
        self.0 == 0.0
    }
}
mod num_traits_zero {
    pub use pathfinding::num_traits::Zero;
}

fn their_astar(g: &Grid, s: (i64, i64), t: (i64, i64)) -> Option<f64> {
    let free = |x: i64, y: i64| !g.blocked(x, y);
    pathfinding::directed::astar::astar(
        &s,
        |&(x, y)| {
            let mut v: Vec<((i64, i64), Cost)> = Vec::with_capacity(8);
            for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)] {
                let (nx, ny) = (x + dx, y + dy);
                if !free(nx, ny) {
                    continue;
                }
                if dx != 0 && dy != 0 {
                    if !free(x + dx, y) || !free(x, y + dy) {
                        continue;
                    }
                    v.push(((nx, ny), Cost(std::f64::consts::SQRT_2)));
                } else {
                    v.push(((nx, ny), Cost(1.0)));
                }
            }
            v
        },
        |&(x, y)| Cost(octile(t.0 - x, t.1 - y)),
        |&p| p == t,
    )
    .map(|(_, c)| c.0)
}

/// A map and its (start, goal) cell queries.
type Bench = (Grid, Vec<((i64, i64), (i64, i64))>);

fn arena() -> Bench {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/movingai");
    let g = avi_playground::formats::movingai::parse_map(
        &std::fs::read_to_string(dir.join("arena.map")).unwrap(),
        1.0,
        DVec2::ZERO,
    )
    .unwrap();
    let h = g.height() as i64;
    let q = parse_scen(&std::fs::read_to_string(dir.join("arena.map.scen")).unwrap())
        .unwrap()
        .iter()
        .map(|q| ((q.start.0, h - 1 - q.start.1), (q.goal.0, h - 1 - q.goal.1)))
        .collect();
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

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("astar");
    group.sample_size(10);
    for (name, (g, queries)) in [("arena", arena()), ("random1024", random_map())] {
        // Same answers first: the comparison is only fair if both find the same optimum.
        let mut ours = AStar::new();
        for &(s, t) in &queries {
            let a = ours.plan(&g, s, t).ok().map(|p| p.cost);
            let b = their_astar(&g, s, t);
            assert_eq!(a.is_some(), b.is_some());
            if let (Some(a), Some(b)) = (a, b) {
                assert!((a - b).abs() < 1e-6, "{name}: {a} vs {b}");
            }
        }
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
