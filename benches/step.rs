//! `World::step` with 1, 10, 100 and 1000 robots on an open floor.

#[path = "../tests/common/mod.rs"]
mod common;

use avi_playground::formats::scenario::{NoFiles, Scenario};
use avi_playground::sim::world::World;
use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion};

/// Robots on a 0.6 m lattice, each heading for the lattice point 3 m to its right.
pub fn lattice_scenario(n: usize) -> Scenario {
    let side = (n as f64).sqrt().ceil() as usize;
    let w_m = side as f64 * 0.6 + 5.0;
    let h_m = side as f64 * 0.6 + 2.0;
    let (w, h) = ((w_m / 0.05) as usize, (h_m / 0.05) as usize);
    let rows = common::room(w, h);
    let robots: Vec<String> = (0..n)
        .map(|i| {
            let (x, y) = (1.0 + (i % side) as f64 * 0.6, 1.0 + (i / side) as f64 * 0.6);
            format!(r#"{{"start":[{x},{y},0.0],"goal":[{},{y}]}}"#, x + 3.0)
        })
        .collect();
    let text = format!(
        r#"{{"version":1,"name":"lattice{n}","map":{{"rows":{}}},"robots":[{}]}}"#,
        serde_json::to_string(&rows).unwrap(),
        robots.join(",")
    );
    Scenario::from_json(&text, &NoFiles).unwrap()
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("world_step");
    group.sample_size(20);
    for n in [1usize, 10, 100, 1000] {
        let sc = lattice_scenario(n);
        let mut world = World::new(&sc);
        world.telemetry_every = 0;
        for _ in 0..50 {
            world.step(0.02);
        }
        // Every sample steps a copy of the same mid-run state, so the robots
        // never reach their goals during the measurement.
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter_batched_ref(|| world.clone(), |w| w.step(0.02), BatchSize::SmallInput)
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
