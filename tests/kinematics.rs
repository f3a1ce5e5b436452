//! TurtleBot3 Burger differential drive (model.md §2, Eq. (7)-(9)) and the §5.3 tracking law.

use avi_playground::sim::kinematics::{integrate, saturate, track, Pose};
use avi_playground::sim::params::Params;
use glam::DVec2;
use std::f64::consts::PI;

#[test]
fn straight_line_at_constant_speed() {
    let p = Params::default();
    let mut pose = Pose { position: DVec2::ZERO, theta: 0.0 };
    let cmd = saturate(&p, 0.2, 0.0);
    for _ in 0..100 {
        pose = integrate(pose, &cmd, 0.01);
    }
    assert!((pose.position.x - 0.2).abs() < 1e-12 && pose.position.y.abs() < 1e-12);
}

#[test]
fn circle_of_radius_v_over_w() {
    let p = Params::default();
    let cmd = saturate(&p, 0.1, 0.5);
    let mut pose = Pose { position: DVec2::ZERO, theta: 0.0 };
    let steps = (2.0 * PI / 0.5 / 0.001) as usize;
    for _ in 0..steps {
        pose = integrate(pose, &cmd, 0.001);
    }
    assert!(pose.position.length() < 2e-3, "back near the start after a full turn: {:?}", pose.position);
    let mut pose = Pose::default();
    for _ in 0..(PI / 0.5 / 0.001) as usize {
        pose = integrate(pose, &cmd, 0.001);
    }
    assert!((pose.position.y - 0.4).abs() < 2e-3, "half a turn gives the diameter 2 V / w: {:?}", pose.position);
}

#[test]
fn wheel_speeds_follow_eq_8_9() {
    let p = Params::default();
    let c = saturate(&p, 0.1, 0.5);
    assert!((p.robot.wheel_radius * (c.wheel_right + c.wheel_left) / 2.0 - 0.1).abs() < 1e-12);
    assert!((p.robot.wheel_radius * (c.wheel_right - c.wheel_left) / p.robot.wheel_separation - 0.5).abs() < 1e-12);
}

#[test]
fn saturation_keeps_curvature_and_limits_wheels() {
    let p = Params::default();
    let c = saturate(&p, 0.22, 2.0);
    let max = p.max_wheel_speed();
    assert!(c.wheel_right.abs() <= max + 1e-12 && c.wheel_left.abs() <= max + 1e-12);
    assert!(c.v < 0.22, "the outer wheel saturates, so V drops");
    assert!((c.w / c.v - 2.0 / 0.22).abs() < 1e-9, "curvature kept");
    let spin = saturate(&p, 0.0, 10.0);
    assert!((spin.w - p.robot.max_angular_speed).abs() < 1e-9, "turning in place reaches the vendor's 2.84 rad/s");
}

#[test]
fn tracking_turns_towards_v_c_and_never_reverses() {
    let p = Params::default();
    let ahead = track(&p, DVec2::new(0.2, 0.0), 0.0, true, 0.0);
    assert!((ahead.v - 0.2).abs() < 1e-12 && ahead.w.abs() < 1e-12);
    let left = track(&p, DVec2::new(0.0, 0.2), 0.0, true, 0.0);
    assert!(left.w > 0.0 && left.v.abs() < 1e-12, "90 degrees off: turn left, V = |v_c| cos e = 0");
    let behind = track(&p, DVec2::new(-0.2, 0.01), 0.0, true, 0.0);
    assert!(behind.v == 0.0, "no reversing");
    let held = track(&p, DVec2::new(0.2, 0.05), 0.0, false, 0.0);
    assert!(held.v == 0.0 && held.w > 0.0, "Eq. (6) holds the position but lets it turn");
}

#[test]
fn regression_no_turn_chatter_when_v_c_points_straight_behind() {
    // e crossing +-pi flipped the turn every step before the hysteresis.
    let p = Params::default();
    let mut pose = Pose { position: DVec2::ZERO, theta: 0.0 };
    let v_c = DVec2::new(-0.2, 0.0);
    let mut w = 0.0;
    let mut flips = 0;
    for _ in 0..200 {
        let c = track(&p, v_c, pose.theta, true, w);
        if c.w * w < 0.0 {
            flips += 1;
        }
        w = c.w;
        pose = integrate(pose, &c, 0.02);
    }
    assert_eq!(flips, 0);
    assert!(pose.theta.abs() > 3.0, "it turned round: {}", pose.theta);
}
