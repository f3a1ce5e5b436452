//! The cost of the progress-and-right-of-way layer (beyond the paper, issue
//! 15) in `World::step` at 1,000 robots in a congested scene: two crowds
//! swap sides of a room through the 0.5 m gaps of a wall, onto goals on a
//! 0.5 m lattice (crowded goals and bottlenecks). The world is run for 40 s
//! with the layer on, then the same mid-run state is stepped with the layer
//! on and with it off. Criterion reports the mean step of each; the run also
//! prints the median and 99th-percentile single step of each, timed in the
//! same run.

use avi_playground::sim::controller::ControllerKind;
use avi_playground::sim::grid::Grid;
use avi_playground::sim::kinematics::Pose;
use avi_playground::sim::params::Params;
use avi_playground::sim::world::{RobotSpec, World, WorldSpec};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use glam::DVec2;
use std::time::{Duration, Instant};

/// Steps timed on one copy of the mid-run world before the next copy.
const STEPS_PER_COPY: u64 = 25;
/// Copies of each stepped in turn, layer on and off: 2,000 steps each, so that
/// the 99th percentile is the 20th slowest step, not the 10th.
const INTERLEAVED_COPIES: usize = 80;

/// The layer's parameters off (everything else at the defaults).
fn layer_off(mut p: Params) -> Params {
    let b = &mut p.beyond_paper;
    (b.goal_fade_still_robots, b.progress_time, b.off_path_replan) = (0.0, 0.0, 0.0);
    (b.share_state, b.yield_time, b.clearance_guard, b.spin_limit) = (0.0, 0.0, 0.0, 0.0);
    (b.passage_width, b.spin_counts_guard, b.crossing_yield) = (0.0, 0.0, 0.0);
    (b.passage_follow, b.passage_aside) = (0.0, 0.0);
    (b.mates_all_round, b.keep_right_spares_walls, b.parked_yield) = (0.0, 0.0, 0.0);
    p
}

/// Two crowds of `n / 2` robots swap the halves of a room through a wall with 0.5 m gaps every 2 m.
fn congested(n: usize) -> WorldSpec {
    let half = n / 2;
    let rows = (half as f64).sqrt().ceil() as usize;
    let cols = half.div_ceil(rows);
    let depth = cols as f64 * 0.6;
    let (w_m, h_m) = (2.0 * depth + 6.0, rows as f64 * 0.6 + 2.0);
    let res = 0.05;
    let mut known = Grid::new((w_m / res) as usize, (h_m / res) as usize, res, DVec2::ZERO).expect("a valid grid");
    let (w, h) = (known.width() as i64, known.height() as i64);
    for gx in 0..w {
        known.set(gx, 0, true);
        known.set(gx, h - 1, true);
    }
    for gy in 0..h {
        known.set(0, gy, true);
        known.set(w - 1, gy, true);
        // The wall at mid-width: 2 cells thick, a 0.5 m gap every 2 m.
        let y = (gy as f64 + 0.5) * res;
        if (y % 2.0 - 1.0).abs() > 0.25 {
            known.set(w / 2, gy, true);
            known.set(w / 2 + 1, gy, true);
        }
    }
    let mut robots = Vec::with_capacity(2 * half);
    for side in [0.0, 1.0] {
        for i in 0..half {
            let (c, r) = ((i % cols) as f64, (i / cols) as f64);
            let y = 1.0 + r * 0.6;
            let x_left = 1.0 + c * 0.6;
            let start = if side == 0.0 { x_left } else { w_m - x_left };
            // Goals on a 0.5 m lattice in the other half, as deep in as the start was.
            let goal_x = if side == 0.0 { w_m - 1.0 - c * 0.5 } else { 1.0 + c * 0.5 };
            let theta = if side == 0.0 { 0.0 } else { std::f64::consts::PI };
            robots.push(RobotSpec {
                start: Pose { position: DVec2::new(start, y), theta },
                goal: DVec2::new(goal_x, 1.0 + r * 0.5),
                controller: ControllerKind::Adaptive,
            });
        }
    }
    WorldSpec { params: Params::default(), known, unknown: vec![], dynamic: vec![], robots, seed: 1 }
}

fn percentile(sorted: &[Duration], q: f64) -> Duration {
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

fn bench(c: &mut Criterion) {
    let n = 1000;
    let mut world = World::new(&congested(n));
    world.telemetry_every = 0;
    for _ in 0..2000 {
        world.step(0.02);
    }
    let mut group = c.benchmark_group("layer_step_1000_congested");
    group.sample_size(20);
    for (name, on) in [("on", true), ("off", false)] {
        let mut start = world.clone();
        if !on {
            start.params = layer_off(start.params.clone());
        }
        let mut singles: Vec<Duration> = Vec::new();
        group.bench_with_input(BenchmarkId::from_parameter(name), &on, |b, _| {
            b.iter_custom(|iters| {
                let (mut total, mut left) = (Duration::ZERO, iters);
                while left > 0 {
                    let mut w = start.clone();
                    w.step(0.02);
                    let k = left.min(STEPS_PER_COPY);
                    for _ in 0..k {
                        let t0 = Instant::now();
                        w.step(0.02);
                        let dt = t0.elapsed();
                        total += dt;
                        singles.push(dt);
                    }
                    left -= k;
                }
                total
            })
        });
        singles.sort();
        if !singles.is_empty() {
            eprintln!(
                "layer {name}: {} single steps, median {:?}, p99 {:?}",
                singles.len(),
                percentile(&singles, 0.5),
                percentile(&singles, 0.99)
            );
        }
    }
    group.finish();
    // The same two, interleaved copy by copy (the machine's load hits both alike).
    let (on, mut off) = (world.clone(), world.clone());
    off.params = layer_off(off.params.clone());
    let mut times = [Vec::new(), Vec::new()];
    for _ in 0..INTERLEAVED_COPIES {
        for (k, start) in [&on, &off].into_iter().enumerate() {
            let mut w = start.clone();
            w.step(0.02);
            for _ in 0..STEPS_PER_COPY {
                let t0 = Instant::now();
                w.step(0.02);
                times[k].push(t0.elapsed());
            }
        }
    }
    for t in &mut times {
        t.sort();
    }
    let (m_on, m_off) = (percentile(&times[0], 0.5), percentile(&times[1], 0.5));
    let (p_on, p_off) = (percentile(&times[0], 0.99), percentile(&times[1], 0.99));
    eprintln!(
        "interleaved, {} steps each: median on {m_on:?} off {m_off:?} (ratio {:.3}); p99 on {p_on:?} off {p_off:?} (ratio {:.3})",
        times[0].len(),
        m_on.as_secs_f64() / m_off.as_secs_f64(),
        p_on.as_secs_f64() / p_off.as_secs_f64()
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
