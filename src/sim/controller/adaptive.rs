//! The adaptive law (model.md §5.2): the reference model of Eq. (19) and the
//! gradient descent of K and D on the cost of Eq. (27), Eq. (42).

use crate::sim::lidar::Scan;
use crate::sim::params::Params;
use glam::DVec2;

/// Adaptive state of one robot: the reference model and the adapted K, D.
#[derive(Clone, Debug, PartialEq)]
pub struct Adaptation {
    /// Adapted stiffness K.
    pub k: f64,
    /// Adapted damping D.
    pub d: f64,
    /// Reference model position x_ref.
    pub x_ref: DVec2,
    /// Reference model velocity xdot_ref.
    pub v_ref: DVec2,
    /// Last value of the cost J, Eq. (27).
    pub cost: f64,
}

impl Adaptation {
    /// Starts at the parameters' K and D with the reference model at `start`, at rest.
    pub fn new(p: &Params, start: DVec2) -> Self {
        Adaptation {
            k: p.conventional.stiffness,
            d: p.conventional.damping,
            x_ref: start,
            v_ref: DVec2::ZERO,
            cost: 0.0,
        }
    }

    /// One step of the reference model (Eq. (19)-(26)) and of the gradient update
    /// of K and D (Eq. (27)-(42)), for a robot at `x` with velocity `xdot` (v_c),
    /// reference point `x_d`, `xdot_d`, and the robot's latest `scan`.
    pub fn update(&mut self, p: &Params, x: DVec2, xdot: DVec2, reference: (DVec2, DVec2), scan: &Scan, dt: f64) {
        let (x_d, xdot_d) = reference;
        // Reference model, Eq. (19) corrected: xddot_ref = w_n^2 (x_d - x_ref) + 2 zeta w_n (xdot_d - xdot_ref).
        let wn = p.reference_omega();
        let a_ref =
            (x_d - self.x_ref) * (wn * wn) + (xdot_d - self.v_ref) * (2.0 * p.adaptive.reference_damping_ratio * wn);
        self.v_ref += a_ref * dt;
        self.x_ref += self.v_ref * dt;

        // g = (X - X_ref) - lambda sum_j delta_ij (X - X_j), X = [x, xdot, y, ydot],
        // X_j the sensed point with the velocity of what the ray hit; delta_ij = 1
        // inside the sensing envelope R (Eq. (27)-(39)), each ray weighted as in Eq. (4).
        // Only the velocity part of g is needed: dX/dK and dX/dD have no
        // position part (Eq. (40)-(41)).
        let e_pos = x - self.x_ref;
        let e_vel = xdot - self.v_ref;
        let weight = crate::sim::lidar::ray_weight(p.sensing.scan);
        let mut g_vel = e_vel;
        let mut obstacle_cost = 0.0;
        for (j, &d) in scan.ranges.iter().enumerate() {
            if d < p.sensing.sensing_envelope {
                let v_j = scan.hit_velocity.get(j).copied().unwrap_or(DVec2::ZERO);
                g_vel -= (xdot - v_j) * (weight * p.adaptive.obstacle_weight);
                let dsec = p.adaptive.security_distance;
                obstacle_cost += weight * p.adaptive.obstacle_weight * (dsec * dsec - d * d);
            }
        }
        self.cost = 0.5 * (e_pos.length_squared() + e_vel.length_squared()) + 0.5 * obstacle_cost;

        // Sensitivities, Eq. (40)-(41): dX/dK = [0, -(x - x_d)/M, 0, -(y - y_d)/M],
        // dX/dD = [0, -(xdot - xdot_d)/M, 0, -(ydot - ydot_d)/M].
        let m = p.conventional.virtual_mass;
        let dj_dk = g_vel.dot((x - x_d) * (-1.0 / m));
        let dj_dd = g_vel.dot((xdot - xdot_d) * (-1.0 / m));
        // Update, Eq. (42), clamped to the positive band.
        let (mut k, mut d) = (self.k - p.adaptive.adaptation_rate * dj_dk, self.d - p.adaptive.adaptation_rate * dj_dd);
        // Beyond the paper (`gain_leakage`): sigma-modification pulls the
        // gains back towards the nominal K, D, so they cannot drift to a
        // bound and stay there once the error that drove them is gone.
        let sigma = p.beyond_paper.gain_leakage;
        if sigma > 0.0 {
            k -= sigma * dt * (k - p.conventional.stiffness);
            d -= sigma * dt * (d - p.conventional.damping);
        }
        // A non-finite step (a diverging input) keeps the previous gains.
        if k.is_finite() && d.is_finite() {
            self.k = k.clamp(p.adaptive.stiffness_min, p.adaptive.stiffness_max);
            self.d = d.clamp(p.adaptive.damping_min, p.adaptive.damping_max);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leakage_pulls_the_gains_back_and_is_nothing_when_off() {
        let mut p = Params::default();
        let run = |p: &Params| {
            let mut a = Adaptation::new(p, DVec2::ZERO);
            a.k = 10.0;
            a.update(p, DVec2::ZERO, DVec2::ZERO, (DVec2::ZERO, DVec2::ZERO), &Scan::default(), 0.02);
            a.k
        };
        p.beyond_paper.gain_leakage = 0.0;
        assert_eq!(run(&p), 10.0, "no error, no gradient, no leak: K stays");
        p.beyond_paper.gain_leakage = 1.0;
        assert!((run(&p) - (10.0 - 0.02 * 7.0)).abs() < 1e-12);
    }

    #[test]
    fn lagging_robot_stiffens() {
        let p = Params::default();
        let mut a = Adaptation::new(&p, DVec2::ZERO);
        a.x_ref = DVec2::new(1.0, 0.0);
        a.v_ref = DVec2::new(0.2, 0.0);
        let scan = Scan::default();
        a.update(&p, DVec2::ZERO, DVec2::ZERO, (DVec2::new(1.0, 0.0), DVec2::new(0.15, 0.0)), &scan, 0.02);
        assert!(a.k > p.conventional.stiffness, "K {}", a.k);
    }
}
