//! The three controllers (model.md §5) and the security constraint, on small scenes.
mod common;

use avi_playground::sim::controller::ControllerKind;
use avi_playground::sim::world::World;

fn open_room(controller: &str) -> avi_playground::formats::scenario::Scenario {
    let rows = common::room(80, 60);
    let rows: Vec<&str> = rows.iter().map(String::as_str).collect();
    let robots = format!(r#"[{{"start":[1.0,1.5,0.0],"goal":[3.0,1.5],"controller":"{controller}"}}]"#);
    common::inline(&rows, &robots, r#","sim":{"dt":0.02,"duration_s":60,"seed":1}"#)
}

#[test]
fn conventional_follows_a_free_path_closely() {
    let w = common::run(&open_room("conventional"));
    let r = &w.reports()[0];
    assert!(r.reached_goal, "{r:?}");
    assert!(r.cross_track_max_m < 0.05, "no obstacle, no reason to leave the path: {r:?}");
    assert_eq!(r.collisions, 0);
    let t = r.time_to_goal_s.unwrap();
    // Reached 0.1 m (the goal tolerance) before the end of the 2 m path.
    assert!(t > 1.9 / 0.15 - 0.5 && t < 2.0 / 0.15 + 10.0, "the reference runs at 0.15 m/s: {t}");
}

#[test]
fn goal_attracted_goes_straight_and_fast() {
    let w = common::run(&open_room("goal_attracted"));
    let r = &w.reports()[0];
    assert!(r.reached_goal, "{r:?}");
    let t = r.time_to_goal_s.unwrap();
    assert!(t < 2.0 / 0.15, "pulled by the goal, not by the 0.15 m/s reference: {t}");
}

#[test]
fn adaptive_reaches_and_adapts_k_and_d() {
    let w = common::run(&open_room("adaptive"));
    assert!(w.reports()[0].reached_goal, "{:?}", w.reports()[0]);
    // Round an obstacle the adaptation has work to do (Eq. (42)), within its band.
    let w = common::run(&common::preset("paper-sim1"));
    let robot = &w.robots[0];
    let (k0, d0) = (w.params.conventional.stiffness, w.params.conventional.damping);
    let spread = robot.telemetry.iter().map(|row| (row.k - k0).abs().max((row.d - d0).abs())).fold(0.0, f64::max);
    assert!(spread > 0.5, "K and D adapt online: largest change {spread}");
    for row in &robot.telemetry {
        assert!((w.params.adaptive.stiffness_min..=w.params.adaptive.stiffness_max).contains(&row.k));
        assert!((w.params.adaptive.damping_min..=w.params.adaptive.damping_max).contains(&row.d));
    }
}

#[test]
fn conventional_keeps_k_and_d_fixed() {
    let w = common::run(&open_room("conventional"));
    assert!(w.robots[0].telemetry.iter().all(|row| row.k == 3.0 && row.d == 4.0));
}

#[test]
fn security_constraint_holds_a_robot_facing_a_close_wall() {
    // A wall at x = 1.5 m; the robot is put 0.1 m from it, facing it, after planning.
    let mut rows = common::room(60, 40);
    for row in rows.iter_mut().skip(1).take(38) {
        row.replace_range(30..31, "#");
    }
    let rows: Vec<&str> = rows.iter().map(String::as_str).collect();
    let sc = common::inline(&rows, r#"[{"start":[0.5,1.0,0.0],"goal":[1.2,1.0],"controller":"goal_attracted"}]"#, "");
    let mut w = World::new(&sc.world_spec());
    w.robots[0].pose.position = glam::DVec2::new(1.4, 1.0);
    w.robots[0].goal = glam::DVec2::new(2.5, 1.0);
    w.step(0.02);
    assert!(w.robots[0].held, "0.1 m ahead is closer than L_block = 0.155 m (Eq. (6))");
    assert_eq!(w.robots[0].cmd.v, 0.0);
}

#[test]
fn u_trap_catches_goal_attracted_but_not_the_path_follower() {
    let sc = common::preset("u-trap");
    let w = common::run(&sc);
    assert!(!w.reports()[0].reached_goal, "goal-attracted is caught in the U's local minimum");
    let mut adaptive = sc.clone();
    adaptive.file.robots[0].controller = ControllerKind::Adaptive;
    let w = common::run(&adaptive);
    assert!(w.reports()[0].reached_goal, "the path-attracted adaptive controller goes round: {:?}", w.reports()[0]);
}

#[test]
fn a_world_keeps_what_gives_back_its_last_repulsion_bit_for_bit() {
    // The paper's presets have no low-pass: the V applied is the step's sum.
    let sc = avi_playground::formats::presets::load("paper-sim1").unwrap();
    let mut w = World::new(&sc.world_spec());
    let mut acted = 0;
    for _ in 0..1500 {
        w.step(sc.file.sim.dt);
        let r = &w.robots[0];
        let f = r.forces;
        let v = avi_playground::sim::controller::repulsion(&w.params, f.theta, &r.scan, f.v_c, f.fade);
        assert_eq!((v.x.to_bits(), v.y.to_bits()), (r.control.repulsion.x.to_bits(), r.control.repulsion.y.to_bits()));
        acted += usize::from(v != glam::DVec2::ZERO);
        assert!(f.attraction.is_finite() && f.attraction != glam::DVec2::ZERO);
    }
    assert!(acted > 100, "the box pushed in {acted} steps");
}
