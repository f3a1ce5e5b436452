//! Time that scrubs: the state at a moment reached by seeking (back to a
//! snapshot and forward again, or forward from the moment shown) equals the
//! first pass's at that moment, bit for bit: every robot's pose, v_c, gains,
//! reference, scan, metrics, stall watch and telemetry, the obstacles, the
//! clock and the random generator's state. The worlds are compared through
//! their `Debug` text, which writes every f64 so that it reads back to the
//! same bits (two different values never print alike).

mod common;

use avi_playground::formats::scenario::Scenario;
use avi_playground::sim::timeline::{Timeline, MAX_SNAPSHOTS};
use avi_playground::sim::world::World;
use common::preset;

/// The whole state of `w`, every number exact.
fn state(w: &World) -> String {
    format!("{w:?}")
}

/// A first pass of `sc` for `seconds`, recording the state at every multiple
/// of `each` steps; then seeks in the order `order` (indices of those moments)
/// and checks each state against the first pass's.
fn check(sc: &Scenario, seconds: f64, each: u64, cap: Option<usize>, order: &[usize]) {
    let (dt, duration) = (sc.file.sim.dt, sc.file.sim.duration_s);
    let mut w = World::new(&sc.world_spec());
    let mut t = Timeline::new(&mut [&mut w], dt, duration);
    if let Some(c) = cap {
        t = t.with_cap(c);
    }
    let total = (seconds / dt).round() as u64;
    let mut moments = vec![(0, state(&w))];
    while t.at() < total {
        if t.step(&mut [&mut w], each.min(total - t.at())) == 0 {
            break;
        }
        moments.push((t.at(), state(&w)));
    }
    assert!(moments.len() > 4, "{}: the run has moments to seek to", sc.file.name);
    assert!(t.snapshots() <= t.cap(), "{}: {} snapshots, cap {}", sc.file.name, t.snapshots(), t.cap());
    for &k in order {
        let (at, want) = &moments[k % moments.len()];
        assert_eq!(t.seek(&mut [&mut w], *at), *at);
        assert!(
            state(&w) == *want,
            "{}: the state at step {at} reached by seeking differs from the first pass's",
            sc.file.name
        );
    }
}

// Back, forward, back to the start, to the end, and about.
const ORDER: [usize; 12] = [3, 7, 1, 0, 9999, 5, 6, 2, 8, 4, 11, 13];

#[test]
fn scrubbing_a_preset_gives_the_first_pass_bit_for_bit() {
    for name in ["paper-sim2", "paper-multi", "u-trap", "arena"] {
        check(&preset(name), 40.0, 173, None, &ORDER);
    }
}

#[test]
fn scrubbing_with_range_noise_restores_the_random_generator() {
    let mut sc = preset("circle-swap");
    sc.file.params.sensing.range_noise_std = 0.02;
    sc.validate().unwrap();
    check(&sc, 30.0, 97, None, &ORDER);
}

#[test]
fn thinned_snapshots_still_give_the_first_pass() {
    // Four snapshots at most: the interval doubles several times in 60 s.
    let sc = preset("u-trap");
    check(&sc, 60.0, 211, Some(4), &ORDER);
    let (dt, duration) = (sc.file.sim.dt, sc.file.sim.duration_s);
    let mut w = World::new(&sc.world_spec());
    let mut t = Timeline::new(&mut [&mut w], dt, duration).with_cap(4);
    t.step(&mut [&mut w], 3000);
    assert!(t.snapshots() <= 4 && t.every() >= 800, "{} snapshots every {} steps", t.snapshots(), t.every());
}

#[test]
fn telemetry_is_cut_back_and_grows_again() {
    let sc = preset("paper-sim1");
    let (dt, duration) = (sc.file.sim.dt, sc.file.sim.duration_s);
    let mut w = World::new(&sc.world_spec());
    let mut t = Timeline::new(&mut [&mut w], dt, duration);
    t.step(&mut [&mut w], 1500);
    let full = w.robots[0].telemetry.clone();
    t.seek(&mut [&mut w], 400);
    let rows = &w.robots[0].telemetry;
    assert!(rows.len() < full.len() && rows.last().unwrap().t <= w.time(), "telemetry stops at the moment shown");
    assert_eq!(format!("{:?}", rows), format!("{:?}", &full[..rows.len()]));
    // The snapshots hold no telemetry: the one copy is the running world's.
    assert!(t.snapshot_bytes() > 0 && t.snapshots() <= MAX_SNAPSHOTS);
    t.seek(&mut [&mut w], 1500);
    assert_eq!(format!("{:?}", w.robots[0].telemetry), format!("{full:?}"));
}

#[test]
fn seeking_past_the_end_stops_at_the_furthest_step() {
    let sc = preset("paper-sim1");
    let (dt, duration) = (sc.file.sim.dt, sc.file.sim.duration_s);
    let mut w = World::new(&sc.world_spec());
    let mut t = Timeline::new(&mut [&mut w], dt, duration);
    t.step(&mut [&mut w], 300);
    assert_eq!(t.seek(&mut [&mut w], 10_000), 300);
    assert_eq!(t.seek(&mut [&mut w], 120), 120);
    assert_eq!(t.furthest(), 300);
}
