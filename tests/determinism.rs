//! The same scenario and seed give bit-identical trajectories.
mod common;

use avi_playground::sim::world::World;

fn trace(sc: &avi_playground::formats::scenario::Scenario, steps: usize) -> Vec<u64> {
    let mut w = World::new(&sc.world_spec());
    let mut out = vec![];
    for _ in 0..steps {
        w.step(sc.file.sim.dt);
        for r in &w.robots {
            out.extend([r.pose.position.x.to_bits(), r.pose.position.y.to_bits(), r.pose.theta.to_bits()]);
        }
    }
    out
}

#[test]
fn same_scenario_same_seed_bit_identical() {
    let mut sc = common::preset("paper-sim2");
    sc.file.params.sensing.range_noise_std = 0.01;
    assert_eq!(trace(&sc, 1500), trace(&sc, 1500));
    let multi = common::preset("paper-multi");
    assert_eq!(trace(&multi, 1000), trace(&multi, 1000));
}

#[test]
fn noise_follows_the_seed() {
    let mut a = common::preset("paper-sim1");
    a.file.params.sensing.range_noise_std = 0.02;
    let mut b = a.clone();
    b.file.sim.seed = 2;
    assert_ne!(trace(&a, 1500), trace(&b, 1500), "a different seed gives different noise");
}

#[test]
fn a_cloned_world_continues_identically() {
    let sc = common::preset("paper-multi");
    let mut w = World::new(&sc.world_spec());
    for _ in 0..300 {
        w.step(0.02);
    }
    let mut c = w.clone();
    for _ in 0..300 {
        w.step(0.02);
        c.step(0.02);
    }
    for (a, b) in w.robots.iter().zip(&c.robots) {
        assert_eq!(a.pose, b.pose);
    }
}

#[test]
fn a_world_rebuilt_after_an_edit_runs_as_a_new_one() {
    // World::rebuilt reuses maps and paths; the run must not differ by a bit.
    let mut a = common::preset("paper-multi");
    let old = World::new(&a.world_spec());
    a.file.robots[1].goal = [1.5, 5.5];
    a.file.params.conventional.stiffness = 3.5;
    let fresh = World::new(&a.world_spec());
    let rebuilt = World::rebuilt(&a.world_spec(), &old);
    for (x, y) in fresh.robots.iter().zip(&rebuilt.robots) {
        assert_eq!(x.path, y.path);
    }
    let (mut fresh, mut rebuilt) = (fresh, rebuilt);
    for _ in 0..800 {
        fresh.step(0.02);
        rebuilt.step(0.02);
    }
    for (x, y) in fresh.robots.iter().zip(&rebuilt.robots) {
        assert_eq!(x.pose, y.pose);
    }
    // A map edit is not reused: the new wall changes the plan.
    let mut b = a.clone();
    for gy in 0..b.known.height() as i64 {
        if gy > 20 {
            b.known.set(60, gy, true);
        }
    }
    let rebuilt = World::rebuilt(&b.world_spec(), &fresh);
    assert_eq!(rebuilt.known(), &b.known);
    assert_eq!(rebuilt.robots[0].path, World::new(&b.world_spec()).robots[0].path);
}
