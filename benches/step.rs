//! `World::step` with 1, 10, 100, 1000 and 10,000 robots on an open floor;
//! and at 1000 robots with the crossing yield on (the default), off, and on
//! with the LiDAR only (every robot then tracks the others).

#[path = "../tests/common/mod.rs"]
mod common;

use avi_playground::sim::world::World;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::time::{Duration, Instant};

/// Steps timed on one copy of the mid-run world before the next copy.
const STEPS_PER_COPY: u64 = 50;

/// The time of `iters` steps taken on copies of `world`, [`STEPS_PER_COPY`] a copy,
/// each copy after one untimed step (see the comment in [`bench`]).
fn steps_on_copies(world: &World, iters: u64) -> Duration {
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
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("world_step");
    group.sample_size(20);
    for n in [1usize, 10, 100, 1000, 10_000] {
        let sc = common::lattice(n);
        let mut world = World::new(&sc.world_spec());
        world.telemetry_every = 0;
        for _ in 0..50 {
            world.step(0.02);
        }
        // The timed steps run on copies of the same mid-run state (steps 52
        // to 101, so no robot reaches its goal): each copy takes one untimed
        // step first, so that the time is that of a step after a step, not
        // of the copy's first touch of its freshly cloned memory.
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter_custom(|iters| steps_on_copies(&world, iters))
        });
    }
    group.finish();
    let mut group = c.benchmark_group("crossing_yield_1000");
    group.sample_size(20);
    for (label, crossing, sharing) in [("on", 4.0, 1.0), ("off", 0.0, 1.0), ("lidar_only", 4.0, 0.0)] {
        let mut sc = common::lattice(1000);
        (sc.file.params.beyond_paper.crossing_yield, sc.file.params.beyond_paper.share_state) = (crossing, sharing);
        let mut world = World::new(&sc.world_spec());
        world.telemetry_every = 0;
        for _ in 0..50 {
            world.step(0.02);
        }
        group.bench_function(label, |b| b.iter_custom(|iters| steps_on_copies(&world, iters)));
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
