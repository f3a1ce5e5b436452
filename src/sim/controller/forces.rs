//! The forces of the impedance law: the attraction U of Eq. (2) and the
//! repulsion V of Eq. (4)-(5), ray by ray, with the remedies beyond the paper
//! that shape them (the goal fade, the known walls' zone, keep-right).

use crate::sim::lidar::{RayHit, Scan};
use crate::sim::params::Params;
use glam::DVec2;

/// Attraction U = K (x_d - x) + D (xdot_d - xdot), Eq. (2).
pub fn attraction(k: f64, d: f64, x_d: DVec2, xdot_d: DVec2, x: DVec2, xdot: DVec2) -> DVec2 {
    (x_d - x) * k + (xdot_d - xdot) * d
}

/// How much of the repulsion from static obstacles is left at `to_goal`
/// metres from the robot's own goal: `min(1, to_goal / rho)^2` within the
/// radius rho = `goal_repulsion_radius`, 1 everywhere when it is 0 (the
/// paper's law). Beyond the paper: the remedy of Ge and Cui ("New potential
/// functions for mobile robot path planning", IEEE Trans. Robotics and
/// Automation 16(5), 2000) for goals next to obstacles, whose repulsion is
/// multiplied by a power of the distance to the goal so that the goal stays
/// the equilibrium. Here it fades only what stays put (walls, unknown boxes);
/// robots and moving obstacles push as before, and Eq. (6) still holds.
pub fn goal_fade(p: &Params, to_goal: f64) -> f64 {
    let rho = p.beyond_paper.goal_repulsion_radius;
    if rho > 0.0 && to_goal < rho {
        let x = to_goal / rho;
        x * x
    } else {
        1.0
    }
}

/// One ray's share of the repulsion V of Eq. (4)-(5): the radial
/// spring-damper term along n_j and, when `keep_right_gain` is on, the
/// keep-right term (beyond the paper, model.md §5.1). V is their sum over the
/// rays inside their zone ([`repulsion`]); the page draws each share.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayShare {
    /// Index of the ray in the scan.
    pub ray: usize,
    /// w_ray [K_e (S - d_j) - D_e ddot_j] n_j, Eq. (4)-(5).
    pub radial: DVec2,
    /// keep_right_gain w_ray K_e (S - d_j) max(cos a_j, 0) perp(n_j); None when the term is off.
    pub keep_right: Option<DVec2>,
}

impl RayShare {
    /// The ray's whole share of V.
    pub fn total(&self) -> DVec2 {
        match self.keep_right {
            Some(k) => self.radial + k,
            None => self.radial,
        }
    }
}

/// The share of V of every ray hit inside the security zone S (Eq. (4)-(5), see
/// [`repulsion`]), in ray order; rays outside their zone have none.
///
/// For hit j at distance d_j along unit ray u_j, n_j = -u_j points from the
/// hit to the robot and ddot_j = n_j . (xdot - xdot_j) is the rate of change
/// of d_j (negative when closing), with xdot read as v_c (§5.3) and xdot_j
/// the velocity of what the ray hit: V_j = K_e (S - d_j) n_j - D_e ddot_j n_j.
/// *Correction*: the damping opposes the closing speed (the paper's
/// `+ D (xdot_i - xdot_j)` feeds energy in).
/// Hits on static obstacles count `fade` of their force ([`goal_fade`]).
pub fn ray_shares<'a>(
    p: &'a Params,
    theta: f64,
    scan: &'a Scan,
    v_c: DVec2,
    fade: f64,
) -> impl Iterator<Item = RayShare> + 'a {
    let zone = p.sensing.security_zone;
    let weight = crate::sim::lidar::ray_weight(p.sensing.scan);
    scan.angles.iter().zip(&scan.ranges).enumerate().filter_map(move |(j, (&a, &d))| {
        // Beyond the paper (`known_wall_zone`): a known wall pushes only
        // inside its own, smaller zone; the planner already kept the path off it.
        let hit = scan.hit(j);
        let kz = p.beyond_paper.known_wall_zone;
        let s = if kz > 0.0 && hit == RayHit::Known { zone.min(kz) } else { zone };
        if d.is_nan() || d >= s {
            return None;
        }
        let n = -DVec2::from_angle(theta + a);
        let ddot = n.dot(v_c - scan.hit_velocity.get(j).copied().unwrap_or(DVec2::ZERO));
        // Beyond the paper (`goal_fade_still_robots`): a robot that stands
        // still (parked at its goal, or waiting) fades like a wall.
        let still = p.beyond_paper.goal_fade_still_robots;
        let hit_v = scan.hit_velocity.get(j).copied().unwrap_or(DVec2::ZERO);
        let still_robot = still > 0.0 && hit == RayHit::Robot && hit_v.length() < still;
        let w = if hit.is_static() || still_robot { weight * fade } else { weight };
        let spring = w * p.conventional.obstacle_stiffness * (s - d);
        let radial = n * (spring - w * p.conventional.obstacle_damping * ddot);
        // n turned a quarter turn left points to the robot's right when
        // the hit is dead ahead; weight by how frontal the hit is.
        let keep_right = (p.beyond_paper.keep_right_gain > 0.0).then(|| {
            let frontal = libm::cos(a).max(0.0);
            DVec2::new(-n.y, n.x) * (p.beyond_paper.keep_right_gain * spring * frontal)
        });
        Some(RayShare { ray: j, radial, keep_right })
    })
}

/// Repulsion of Eq. (4)-(5) from every ray hit inside the security zone S,
/// plus the optional keep-right term (beyond the paper, model.md §5.1): the
/// sum of the [`ray_shares`], each ray's radial term added before its
/// keep-right term.
pub fn repulsion(p: &Params, theta: f64, scan: &Scan, v_c: DVec2, fade: f64) -> DVec2 {
    let mut f = DVec2::ZERO;
    for share in ray_shares(p, theta, scan, v_c, fade) {
        f += share.radial;
        if let Some(k) = share.keep_right {
            f += k;
        }
    }
    f
}

/// What the impedance law of one robot worked from in its last step: the
/// attraction U of Eq. (2) and the inputs of the repulsion (heading, v_c and
/// goal fade before the step's update), from which [`ray_shares`] gives back
/// the step's V ray by ray. Kept for display; it changes no result.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ForceInputs {
    /// The attraction U, N.
    pub attraction: DVec2,
    /// The heading the scan's rays were turned by, rad.
    pub theta: f64,
    /// v_c as it entered Eq. (4)-(5), m/s.
    pub v_c: DVec2,
    /// The goal fade of the static hits ([`goal_fade`]).
    pub fade: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A scan of one ray straight ahead that hit `hit` at `range`.
    fn one_ray(range: f64, hit: RayHit) -> Scan {
        Scan {
            angles: vec![0.0],
            ranges: vec![range],
            hit_velocity: vec![DVec2::ZERO],
            hits: vec![hit],
            ..Scan::default()
        }
    }

    #[test]
    fn a_known_wall_pushes_only_inside_its_zone_when_that_is_on() {
        let mut p = Params::default();
        p.beyond_paper.known_wall_zone = 0.5;
        assert_eq!(repulsion(&p, 0.0, &one_ray(0.6, RayHit::Known), DVec2::ZERO, 1.0), DVec2::ZERO);
        assert!(repulsion(&p, 0.0, &one_ray(0.6, RayHit::Unknown), DVec2::ZERO, 1.0).x < 0.0, "unknown: all of S");
        assert!(repulsion(&p, 0.0, &one_ray(0.4, RayHit::Known), DVec2::ZERO, 1.0).x < 0.0);
        p.beyond_paper.known_wall_zone = 0.0; // the paper: every wall inside S
        assert!(repulsion(&p, 0.0, &one_ray(0.6, RayHit::Known), DVec2::ZERO, 1.0).x < 0.0);
    }

    #[test]
    fn the_goal_fade_is_one_when_off_and_far_and_zero_at_the_goal() {
        let mut p = Params::default();
        p.beyond_paper.goal_repulsion_radius = 1.5;
        assert_eq!((goal_fade(&p, 2.0), goal_fade(&p, 0.0)), (1.0, 0.0));
        assert!((goal_fade(&p, 0.75) - 0.25).abs() < 1e-12);
        let static_push = repulsion(&p, 0.0, &one_ray(0.5, RayHit::Known), DVec2::ZERO, 0.25);
        let robot_push = repulsion(&p, 0.0, &one_ray(0.5, RayHit::Robot), DVec2::ZERO, 0.25);
        assert!(static_push.x > robot_push.x, "the fade spares robots: {static_push:?} {robot_push:?}");
        p.beyond_paper.goal_repulsion_radius = 0.0;
        assert_eq!(goal_fade(&p, 0.0), 1.0);
    }

    #[test]
    fn the_shares_are_the_rays_inside_the_zone_and_sum_to_the_repulsion() {
        let scan = Scan {
            angles: vec![-1.0, -0.3, 0.0, 0.4, 1.2],
            ranges: vec![0.3, 1.5, 0.55, f64::INFINITY, 0.8],
            hit_velocity: vec![DVec2::ZERO, DVec2::ZERO, DVec2::new(-0.1, 0.05), DVec2::ZERO, DVec2::ZERO],
            hits: vec![RayHit::Known, RayHit::Known, RayHit::Robot, RayHit::Nothing, RayHit::Unknown],
            ..Scan::default()
        };
        for keep_right in [0.0, 1.0] {
            let mut p = Params::default();
            p.beyond_paper.keep_right_gain = keep_right;
            let v_c = DVec2::new(0.12, -0.03);
            let shares: Vec<RayShare> = ray_shares(&p, 0.7, &scan, v_c, 0.6).collect();
            // Known walls push inside the 0.5 m known-wall zone only: ray 0 (0.3 m) acts, 1 does not.
            assert_eq!(shares.iter().map(|s| s.ray).collect::<Vec<_>>(), vec![0, 2, 4]);
            assert_eq!(shares.iter().all(|s| s.keep_right.is_some()), keep_right > 0.0);
            let mut sum = DVec2::ZERO;
            for s in &shares {
                sum += s.radial;
                if let Some(k) = s.keep_right {
                    sum += k;
                }
            }
            let v = repulsion(&p, 0.7, &scan, v_c, 0.6);
            assert_eq!((sum.x.to_bits(), sum.y.to_bits()), (v.x.to_bits(), v.y.to_bits()));
            let total: DVec2 = shares.iter().map(RayShare::total).sum();
            assert!((total - v).length() < 1e-12, "{total:?} {v:?}");
        }
    }

    #[test]
    fn repulsion_is_zero_outside_security_zone() {
        let p = Params::default();
        let scan = one_ray(1.5, RayHit::Known);
        assert_eq!(repulsion(&p, 0.0, &scan, DVec2::ZERO, 1.0), DVec2::ZERO);
    }

    #[test]
    fn repulsion_pushes_away_and_damping_opposes_closing() {
        let mut p = Params::default();
        p.beyond_paper.keep_right_gain = 0.0;
        let scan = one_ray(0.5, RayHit::Unknown);
        let still = repulsion(&p, 0.0, &scan, DVec2::ZERO, 1.0);
        assert!(still.x < 0.0 && still.y.abs() < 1e-12);
        let closing = repulsion(&p, 0.0, &scan, DVec2::new(0.2, 0.0), 1.0);
        assert!(closing.x < still.x, "closing speed adds repulsion");
    }

    #[test]
    fn keep_right_turns_to_the_right() {
        let p = Params::default();
        let scan = one_ray(0.5, RayHit::Unknown);
        let f = repulsion(&p, 0.0, &scan, DVec2::ZERO, 1.0);
        assert!(f.y < 0.0, "heading +x, the right is -y: {f:?}");
    }
}
