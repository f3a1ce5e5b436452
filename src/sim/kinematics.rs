//! TurtleBot3 Burger differential drive (model.md §2, Eq. (7)-(9)) and the
//! velocity tracking law of §5.3.

use crate::sim::geometry::wrap_angle;
use crate::sim::params::Params;
use glam::DVec2;

/// A planar pose.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pose {
    /// Position, m.
    pub position: DVec2,
    /// Heading, rad (0 = +x).
    pub theta: f64,
}

/// What the drive actually does in one step, after wheel saturation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DriveCommand {
    /// Linear speed V, m/s.
    pub v: f64,
    /// Angular speed w, rad/s.
    pub w: f64,
    /// Right wheel speed, rad/s.
    pub wheel_right: f64,
    /// Left wheel speed, rad/s.
    pub wheel_left: f64,
}

/// Turns (V, w) into wheel speeds, clamps them to what the wheels can do
/// (keeping the ratio, so the curvature is kept) and turns them back:
/// V = r (wR + wL) / 2, w = r (wR - wL) / L (Eq. (8)-(9)).
pub fn saturate(p: &Params, v: f64, w: f64) -> DriveCommand {
    let (r, l) = (p.robot.wheel_radius, p.robot.wheel_separation);
    let mut wr = (2.0 * v + w * l) / (2.0 * r);
    let mut wl = (2.0 * v - w * l) / (2.0 * r);
    let peak = wr.abs().max(wl.abs());
    let max = p.max_wheel_speed();
    if peak > max {
        let k = max / peak;
        wr *= k;
        wl *= k;
    }
    DriveCommand { v: r * (wr + wl) / 2.0, w: r * (wr - wl) / l, wheel_right: wr, wheel_left: wl }
}

/// The drive's tracking of the controller's planar velocity v_c (§5.3):
/// e = wrap(atan2(v_c) - theta), w = k_theta e, V = |v_c| cos e (no reversing),
/// both clamped to the robot's limits; `may_move` false holds V at zero (Eq. (6)).
/// `last_w` is the previous angular speed: when v_c points well behind
/// (|e| > `turn_commit_angle`), a turn in progress keeps its direction
/// instead of flipping every step as e crosses +-pi or as the rays sweep
/// across an obstacle's edge (a chatter at the sample rate otherwise).
pub fn track(p: &Params, v_c: DVec2, theta: f64, may_move: bool, last_w: f64) -> DriveCommand {
    let speed = v_c.length();
    if speed == 0.0 {
        return saturate(p, 0.0, 0.0);
    }
    let mut e = heading_error(v_c, theta);
    if e.abs() > p.beyond_paper.turn_commit_angle && last_w * e < 0.0 {
        // Keep turning the way we were: go round the long way.
        e -= 2.0 * std::f64::consts::PI * e.signum();
    }
    // Below `min_tracked_speed` the command's direction is noise (forces in
    // balance): creep along it without turning rather than spin after it.
    let w = if speed < p.beyond_paper.min_tracked_speed {
        0.0
    } else {
        (p.tracking.heading_gain * e).clamp(-p.robot.max_angular_speed, p.robot.max_angular_speed)
    };
    let v = if may_move { (speed * libm::cos(e)).clamp(0.0, p.robot.max_linear_speed) } else { 0.0 };
    saturate(p, v, w)
}

/// The heading error of §5.3, e = wrap(atan2(v_c.y, v_c.x) - theta), rad.
pub fn heading_error(v_c: DVec2, theta: f64) -> f64 {
    wrap_angle(v_c.to_angle() - theta)
}

/// Integrates the pose over `dt` (Eq. (7)): x += V dt cos theta, y += V dt sin theta, theta += w dt.
pub fn integrate(pose: Pose, cmd: &DriveCommand, dt: f64) -> Pose {
    let dir = DVec2::from_angle(pose.theta);
    Pose { position: pose.position + dir * (cmd.v * dt), theta: wrap_angle(pose.theta + cmd.w * dt) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wheel_speeds_reproduce_v_and_w_below_saturation() {
        let p = Params::default();
        let c = saturate(&p, 0.1, 0.5);
        assert!((c.v - 0.1).abs() < 1e-12 && (c.w - 0.5).abs() < 1e-12);
    }
}
