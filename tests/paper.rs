//! The paper's results (model.md §6) on the presets.
mod common;

use avi_playground::sim::controller::ControllerKind;
use avi_playground::sim::metrics::RobotReport;
use avi_playground::sim::world::World;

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
}

#[test]
fn simulation_1_sees_the_box_before_the_security_zone() {
    // The first ray to land on the unknown box does so between S = 1 m and R = 2 m.
    let sc = common::preset("paper-sim1");
    let b = sc.file.unknown_obstacles[0].bbox;
    let mut w = World::new(&sc.world_spec());
    let inside = |p: glam::DVec2| p.x >= b[0] - 1e-9 && p.x <= b[2] + 1e-9 && p.y >= b[1] - 1e-9 && p.y <= b[3] + 1e-9;
    for _ in 0..5000 {
        w.step(sc.file.sim.dt);
        let r = &w.robots[0];
        for (&a, &d) in r.scan.angles.iter().zip(&r.scan.ranges) {
            let hit = r.pose.position + glam::DVec2::from_angle(r.pose.theta + a) * d;
            if d.is_finite() && inside(hit) {
                assert!(d > 1.0 && d <= 2.0, "first seen at {d} m");
                return;
            }
        }
    }
    panic!("the box was never seen");
}

#[test]
fn simulation_2_avoids_the_crossing_person_and_recovers() {
    let w = paper_run("paper-sim2");
    assert_leaves_and_returns(&w);
    // The person really came inside the security zone (surface within S = 1 m of the robot's centre).
    let person = &w.dynamic[0];
    let closest = w.robots[0]
        .telemetry
        .iter()
        .map(|r| glam::DVec2::new(r.x, r.y).distance(person.position(r.t)) - person.radius)
        .fold(f64::INFINITY, f64::min);
    assert!(closest < 1.0, "the person passed {closest} m from the robot");
    assert!(w.reports()[0].recovery_time_s.is_some(), "a recovery after the person left the security zone");
}

#[test]
fn recovery_is_measured_in_both_paper_simulations_for_both_controllers() {
    // Known walls stay inside the security zone all along these paths; the
    // recovery starts at the push of what the planner did not know (the box,
    // the person) and ends back within 5 cm of the path.
    for name in ["paper-sim1", "paper-sim2"] {
        for c in [ControllerKind::Conventional, ControllerKind::Adaptive] {
            let mut sc = common::preset(name);
            sc.file.robots.iter_mut().for_each(|r| r.controller = c);
            let r = &common::run(&sc).reports()[0];
            assert!(r.reached_goal, "{name} {c:?}: {r:?}");
            let t = r.recovery_time_s.unwrap_or_else(|| panic!("{name} {c:?}: no recovery measured: {r:?}"));
            assert!(t > 1.0 && t < 60.0 && r.excursions >= 1 && !r.recovery_unfinished, "{name} {c:?}: {r:?}");
        }
    }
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
    with_scan(name, c, avi_playground::sim::params::ScanKind::Paper7)
}

fn with_scan(name: &str, c: ControllerKind, scan: avi_playground::sim::params::ScanKind) -> Vec<RobotReport> {
    let mut sc = common::preset(name);
    sc.file.params.sensing.scan = scan;
    sc.file.robots.iter_mut().for_each(|r| r.controller = c);
    common::run(&sc).reports()
}

/// The paper's claim (model.md §6.4): adaptive impedance oscillates less than
/// conventional on the same scene. Measured on three presets; asserted on the
/// multi-robot one, where this implementation reproduces it. On simulations 1
/// and 2 it does not (see docs/measured.md), and the test only prints them.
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

/// The same claim with the 360-ray scan: there it holds on all three scenes
/// for the RMS angular acceleration and the excess turning (not for the count
/// of sign reversals, which the test only prints).
#[test]
fn with_a_360_ray_scan_adaptive_oscillates_less_on_all_three() {
    let full = avi_playground::sim::params::ScanKind::Full360;
    for name in ["paper-sim1", "paper-sim2", "paper-multi"] {
        let a = with_scan(name, ControllerKind::Adaptive, full);
        let c = with_scan(name, ControllerKind::Conventional, full);
        assert!(a.iter().chain(&c).all(|r| r.reached_goal && r.collisions == 0), "{name}");
        let (wa, wc) = (mean(&a, |r| r.omega_dot_rms), mean(&c, |r| r.omega_dot_rms));
        let (ea, ec) = (mean(&a, |r| r.excess_turning_rad), mean(&c, |r| r.excess_turning_rad));
        eprintln!(
            "{name} (360 rays): omega_dot_rms {wa:.2} vs {wc:.2}; excess_turning {ea:.2} vs {ec:.2}; reversals {:.1} vs {:.1}",
            mean(&a, |r| r.omega_sign_reversals as f64),
            mean(&c, |r| r.omega_sign_reversals as f64)
        );
        assert!(wa < wc, "{name}: {wa} vs {wc}");
        assert!(ea < ec, "{name}: {ea} vs {ec}");
    }
}
