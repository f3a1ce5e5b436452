//! A running world allocates nothing per step: the step's phases reuse the
//! buffers the world keeps. Counted with a global allocator that tallies the
//! allocations of the calling thread only (tests run on several threads).

mod common;

use avi_playground::formats::scenario::DynamicSpec;
use avi_playground::sim::obstacles::MotionMode;
use avi_playground::sim::params::ScanKind;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

/// Allocations over `steps` steps of `sc` after a few warm-up steps, with
/// no telemetry, leaving out the steps in which a robot's stall was detected
/// (each tries a replan: an event, with a new path and, the first time, a
/// map copy).
fn allocations_while_running(sc: &avi_playground::formats::scenario::Scenario, steps: usize) -> u64 {
    let mut w = avi_playground::sim::world::World::new(&sc.world_spec());
    w.telemetry_every = 0;
    let dt = sc.file.sim.dt;
    for _ in 0..10 {
        w.step(dt);
    }
    let replans = |w: &avi_playground::sim::world::World| w.robots.iter().map(|r| r.stall.stalls).sum::<u32>();
    let mut total = 0;
    for _ in 0..steps {
        let (before, planned) = (allocations(), replans(&w));
        w.step(dt);
        if replans(&w) == planned {
            total += allocations() - before;
        }
    }
    total
}

#[test]
fn stepping_allocates_nothing_once_running() {
    for name in ["paper-sim2", "paper-multi", "circle-swap", "arena"] {
        let n = allocations_while_running(&common::preset(name), 1000);
        assert_eq!(n, 0, "{name}: {n} allocations in 1000 steps");
    }
}

#[test]
fn stepping_allocates_nothing_with_the_full_scan_and_noise() {
    let mut sc = common::preset("paper-multi");
    sc.file.params.sensing.scan = ScanKind::Full360;
    sc.file.params.sensing.range_noise_std = 0.01;
    let n = allocations_while_running(&sc, 500);
    assert_eq!(n, 0, "{n} allocations in 500 steps");
}

#[test]
fn stepping_a_crowd_allocates_nothing() {
    // 1000 robots 0.6 m apart, and three dynamic obstacles crossing them.
    let mut sc = common::lattice(1000);
    sc.file.dynamic_obstacles =
        [(0.25, [1.0, 1.0], [19.0, 19.0]), (0.4, [10.0, 0.5], [10.0, 20.0]), (3.0, [0.5, 10.0], [30.0, 10.0])]
            .into_iter()
            .map(|(radius, a, b)| DynamicSpec {
                radius,
                speed: 0.5,
                mode: MotionMode::PingPong,
                start_delay_s: 0.0,
                waypoints: vec![a, b],
            })
            .collect();
    let n = allocations_while_running(&sc, 200);
    assert_eq!(n, 0, "{n} allocations in 200 steps");
}

#[test]
fn the_counter_sees_allocations() {
    let before = allocations();
    let v: Vec<u64> = std::hint::black_box((0..100).collect());
    assert!(allocations() > before && v.len() == 100);
}

/// Allocations over the first `steps` steps of `w`, recording a telemetry
/// row every `every` steps (0: none).
fn allocations_over(w: &mut avi_playground::sim::world::World, steps: usize, every: u32, dt: f64) -> u64 {
    w.telemetry_every = every;
    let before = allocations();
    for _ in 0..steps {
        w.step(dt);
    }
    allocations() - before
}

#[test]
fn a_rerun_writes_its_telemetry_into_the_last_runs_buffers() {
    // A run's first steps allocate their scratch buffers whatever it records;
    // a rerun that takes the last run's telemetry buffers allocates no more
    // than that, while a run that records into new ones grows them.
    let sc = common::preset("circle-swap");
    let (spec, dt) = (sc.world_spec(), sc.file.sim.dt);
    let new = || avi_playground::sim::world::World::new(&spec);
    let silent = allocations_over(&mut new(), 1500, 0, dt);
    let mut first = new();
    let grown = allocations_over(&mut first, 1500, 1, dt);
    assert!(grown > silent, "recording into new buffers grows them: {grown} allocations against {silent}");
    let mut rerun = new();
    rerun.reuse_telemetry(&mut first);
    assert!(rerun.robots.iter().all(|r| r.telemetry.is_empty()), "the buffers come emptied");
    assert_eq!(allocations_over(&mut rerun, 1500, 1, dt), silent, "the rerun grows nothing");
    let mut fresh = new();
    allocations_over(&mut fresh, 1500, 1, dt);
    for (a, b) in fresh.robots.iter().zip(&rerun.robots) {
        assert_eq!(format!("{:?}", a.telemetry), format!("{:?}", b.telemetry));
    }
}
