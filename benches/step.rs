//! `World::step` with 1, 10, 100, 1000 and 10,000 robots on an open floor.

#[path = "../tests/common/mod.rs"]
mod common;

use avi_playground::formats::scenario::{NoFiles, RobotSpec, Scenario};
use avi_playground::sim::controller::ControllerKind;
use avi_playground::sim::world::World;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::time::{Duration, Instant};

/// Robots on a 0.6 m lattice, each heading for the lattice point 3 m to its
/// right. The robots are set after parsing: a scenario file holds at most
/// `formats::scenario::MAX_ROBOTS`.
pub fn lattice_scenario(n: usize) -> Scenario {
    let side = (n as f64).sqrt().ceil() as usize;
    let w_m = side as f64 * 0.6 + 5.0;
    let h_m = side as f64 * 0.6 + 2.0;
    let (w, h) = ((w_m / 0.05) as usize, (h_m / 0.05) as usize);
    let rows = common::room(w, h);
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

/// Steps timed on one copy of the mid-run world before the next copy.
const STEPS_PER_COPY: u64 = 50;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("world_step");
    group.sample_size(20);
    for n in [1usize, 10, 100, 1000, 10_000] {
        let sc = lattice_scenario(n);
        let mut world = World::new(&sc);
        world.telemetry_every = 0;
        for _ in 0..50 {
            world.step(0.02);
        }
        // The timed steps run on copies of the same mid-run state (steps 52
        // to 101, so no robot reaches its goal): each copy takes one untimed
        // step first, so that the time is that of a step after a step, not
        // of the copy's first touch of its freshly cloned memory.
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter_custom(|iters| {
                let (mut total, mut left) = (Duration::ZERO, iters);
                while left > 0 {
                    let mut w = world.clone();
                    w.step(0.02);
                    let k = left.min(STEPS_PER_COPY);
                    let start = Instant::now();
                    for _ in 0..k {
                        w.step(0.02);
                    }
                    total += start.elapsed();
                    left -= k;
                }
                total
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
