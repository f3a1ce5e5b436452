//! The paper's results (model.md §6) on the presets.
mod common;

use avi_playground::controller::ControllerKind;
use avi_playground::metrics::RobotReport;
use avi_playground::world::World;

/// Goes round the unknown obstacle and comes back to the planned path.
fn assert_leaves_and_returns(w: &World) {
    let tel = &w.robots[0].telemetry;
    let (imax, max) =
        tel.iter().enumerate().fold((0, 0.0), |b, (i, r)| if r.cross_track > b.1 { (i, r.cross_track) } else { b });
    assert!(max > 0.2, "left the path to go round the obstacle: max cross-track {max}");
    assert!(tel[imax..].iter().any(|r| r.cross_track < 0.05), "came back within 5 cm of the path after the detour");
}

fn paper_run(name: &str) -> World {
    let w = common::run(&common::preset(name));
    let r = &w.reports()[0];
    assert!(r.reached_goal, "{name}: {r:?}");
    assert_eq!(r.collisions, 0, "{name}: {r:?}");
    w
}

#[test]
fn simulation_1_goes_round_the_unknown_box_and_back() {
    let w = paper_run("paper-sim1");
    assert_leaves_and_returns(&w);
    // It senses the box before it is repelled: something within R = 2 m but outside S = 1 m.
    assert!(w.robots[0].telemetry.iter().any(|r| r.nearest > 1.0 && r.nearest < 2.0));
}

#[test]
fn simulation_2_avoids_the_crossing_person_and_recovers() {
    let w = paper_run("paper-sim2");
    assert_leaves_and_returns(&w);
    assert!(w.reports()[0].recovery_time_s.is_some(), "a recovery after the person left the security zone");
}

#[test]
fn multi_robot_no_collision_and_all_reach() {
    let w = common::run(&common::preset("paper-multi"));
    for r in w.reports() {
        assert!(r.reached_goal, "{r:?}");
        assert_eq!(r.collisions, 0, "{r:?}");
    }
}

fn mean(rs: &[RobotReport], f: impl Fn(&RobotReport) -> f64) -> f64 {
    rs.iter().map(f).sum::<f64>() / rs.len() as f64
}

fn with(name: &str, c: ControllerKind) -> Vec<RobotReport> {
    let mut sc = common::preset(name);
    sc.file.robots.iter_mut().for_each(|r| r.controller = c);
    common::run(&sc).reports()
}

/// The paper's claim (model.md §6.4): adaptive impedance oscillates less than
/// conventional on the same scene. Measured on three presets; asserted on the
/// multi-robot one, where this implementation reproduces it. On simulations 1
/// and 2 it does not (see README, "Measured"), and the test only prints them.
#[test]
fn adaptive_oscillates_less_than_conventional_where_reproduced() {
    for name in ["paper-sim1", "paper-sim2", "paper-multi"] {
        let a = with(name, ControllerKind::Adaptive);
        let c = with(name, ControllerKind::Conventional);
        eprintln!(
            "{name}: omega_dot_rms adaptive {:.2} conventional {:.2}; excess_turning {:.2} vs {:.2}; reversals {:.1} vs {:.1}",
            mean(&a, |r| r.omega_dot_rms),
            mean(&c, |r| r.omega_dot_rms),
            mean(&a, |r| r.excess_turning_rad),
            mean(&c, |r| r.excess_turning_rad),
            mean(&a, |r| r.omega_sign_reversals as f64),
            mean(&c, |r| r.omega_sign_reversals as f64)
        );
        if name == "paper-multi" {
            assert!(mean(&a, |r| r.omega_dot_rms) < mean(&c, |r| r.omega_dot_rms));
            assert!(mean(&a, |r| r.excess_turning_rad) < mean(&c, |r| r.excess_turning_rad));
        }
    }
}
