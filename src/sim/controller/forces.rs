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
        if hit == RayHit::Robot && skips_robots(p) {
            return None;
        }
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
        let (radial, mut keep_right) = hit_push(p, n, w, s - d, ddot, || a);
        // Beyond the paper (`keep_right_spares_walls`): the path is planned
        // round a known wall already; sliding along it slides off the path.
        let spare = p.beyond_paper.keep_right_spares_walls;
        if let (Some(k), true) = (keep_right.as_mut(), spare > 0.0 && hit == RayHit::Known) {
            *k *= 1.0 - spare;
        }
        Some(RayShare { ray: j, radial, keep_right })
    })
}

/// One hit's push, Eq. (4)-(5): along `n` (from the hit to the robot), of
/// weight `w`, `depth` = S - d inside its zone, closing at `ddot`; the radial
/// spring-damper term, and the keep-right term when `keep_right_gain` is on,
/// by how frontal the hit is (`bearing`: its angle from the heading, asked
/// for only then).
fn hit_push(
    p: &Params,
    n: DVec2,
    w: f64,
    depth: f64,
    ddot: f64,
    bearing: impl FnOnce() -> f64,
) -> (DVec2, Option<DVec2>) {
    let spring = w * p.conventional.obstacle_stiffness * depth;
    let radial = n * (spring - w * p.conventional.obstacle_damping * ddot);
    // n turned a quarter turn left points to the robot's right when
    // the hit is dead ahead; weight by how frontal the hit is.
    let keep_right = (p.beyond_paper.keep_right_gain > 0.0).then(|| {
        let frontal = libm::cos(bearing()).max(0.0);
        DVec2::new(-n.y, n.x) * (p.beyond_paper.keep_right_gain * spring * frontal)
    });
    (radial, keep_right)
}

/// Beyond the paper (`mates_all_round`): true when the robots' pushes come
/// from their broadcast discs ([`mates_push`]), so the rays that hit a robot
/// push nothing. The controller then adds [`mates_push`], from the team's
/// broadcast, which [`super::Sensed::team`] carries whenever `share_state` is on.
pub fn skips_robots(p: &Params) -> bool {
    p.beyond_paper.mates_all_round > 0.0 && p.beyond_paper.share_state > 0.0
}

/// Beyond the paper (`mates_all_round`): the repulsion from the other robots,
/// from their broadcast discs all round the robot at `x` (heading `theta`),
/// instead of from the rays that hit them. Each robot within the security
/// zone pushes as a ray of Eq. (4)-(5) along the line of centres would (d its
/// distance to the near edge, the damping on the closing speed against its
/// broadcast velocity), weighed by the angle its disc subtends over the
/// paper's 30 degrees between rays (the rays of 30 degrees a scan all round
/// would put on it, as [`crate::sim::lidar::ray_weight`] counts them; the
/// seven rays over the front half put about 0.58 of that on it, averaged
/// over headings), times the parameter. So the radial push no longer changes
/// as the robot turns and its rays sweep on and off its neighbours; the
/// keep-right term still goes by how frontal a robot is. The discs push
/// through walls and through one another: a broadcast is not occluded.
/// Robots slower than `goal_fade_still_robots` fade by `fade`, as their rays
/// do.
pub fn mates_push(p: &Params, team: &crate::sim::crossing::Team, x: DVec2, theta: f64, v_c: DVec2, fade: f64) -> DVec2 {
    let zone = p.sensing.security_zone;
    let still = p.beyond_paper.goal_fade_still_robots;
    // The robots whose edge lies within the zone, each once, in index order
    // (the sum's order, so that the result does not hang on the buckets).
    // Only those that will push are kept (the test of the loop below), on
    // the stack while they fit, so that a step allocates nothing.
    let (mut kept, mut count, mut more) = ([0u32; 64], 0, Vec::new());
    team.discs.least_at(x, zone, 0.0, |i, _| {
        let m = &team.discs.discs[i];
        let dist = (x - m.center).length();
        if i < team.robots && i != team.me && (dist - m.radius).max(0.0) < zone && dist > 1e-9 {
            match kept.get_mut(count) {
                Some(slot) => (*slot, count) = (i as u32, count + 1),
                None => more.push(i as u32),
            }
        }
        f64::INFINITY
    });
    let near: &mut [u32] = if more.is_empty() {
        &mut kept[..count]
    } else {
        more.extend_from_slice(&kept);
        &mut more
    };
    near.sort_unstable();
    let mut f = DVec2::ZERO;
    let mut last = None;
    for &i in near.iter() {
        if last.replace(i) == Some(i) {
            continue;
        }
        let m = &team.discs.discs[i as usize];
        let off = x - m.center;
        let dist = off.length();
        // Within the zone and off its centre: the test above.
        let (d, n) = ((dist - m.radius).max(0.0), off / dist);
        // The rays of 30 degrees its disc covers, times the parameter's share.
        let cover = 2.0 * libm::asin((m.radius / dist).min(1.0)) / (std::f64::consts::PI / 6.0);
        let cover = cover * p.beyond_paper.mates_all_round;
        let w = if still > 0.0 && m.velocity.length() < still { cover * fade } else { cover };
        let (radial, keep_right) = hit_push(p, n, w, zone - d, n.dot(v_c - m.velocity), || (-n).to_angle() - theta);
        f += radial;
        if let Some(k) = keep_right {
            f += k;
        }
    }
    f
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
/// the step's V ray by ray, and the push of the robots all round that the
/// rays leave to `mates_all_round`. Kept for display; it changes no result.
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
    /// The other robots' push from all round with `mates_all_round` ([`mates_push`]; zero when off), N.
    pub mates: DVec2,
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
        // The rays on robots push (version 8's push from all round would skip them).
        (p.beyond_paper.goal_repulsion_radius, p.beyond_paper.mates_all_round) = (1.5, 0.0);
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
            // Every ray as the rays push (version 8 skips those on robots and spares the walls' keep-right).
            let b = &mut p.beyond_paper;
            (b.keep_right_gain, b.mates_all_round, b.keep_right_spares_walls) = (keep_right, 0.0, 0.0);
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

    #[test]
    fn sparing_known_walls_takes_their_keep_right_share_only() {
        let mut p = Params::default();
        p.beyond_paper.keep_right_spares_walls = 0.0;
        let (wall, unknown) = (one_ray(0.3, RayHit::Known), one_ray(0.3, RayHit::Unknown));
        let share = |p: &Params, s: &Scan| ray_shares(p, 0.0, s, DVec2::ZERO, 1.0).next().unwrap();
        let (before, box_before) = (share(&p, &wall), share(&p, &unknown));
        let k = before.keep_right.unwrap();
        assert!(k.y < 0.0);
        for spare in [0.5, 1.0] {
            p.beyond_paper.keep_right_spares_walls = spare;
            let now = share(&p, &wall);
            assert_eq!(now.radial, before.radial, "the radial push stays");
            assert!((now.keep_right.unwrap() - k * (1.0 - spare)).length() < 1e-12, "{now:?}");
            assert_eq!(share(&p, &unknown), box_before, "an unknown box keeps its keep-right push");
        }
    }

    /// A team of discs: `me` at the origin first, then robots at `others`
    /// (centre, velocity), then one moving obstacle.
    fn team_of(others: &[(DVec2, DVec2)]) -> crate::sim::discs::DiscSet {
        use crate::sim::discs::{Disc, DiscSet};
        let disc = |center, velocity| Disc { center, radius: 0.105, velocity };
        let mut discs = vec![disc(DVec2::ZERO, DVec2::ZERO)];
        discs.extend(others.iter().map(|&(c, v)| disc(c, v)));
        discs.push(disc(DVec2::new(0.3, 0.0), DVec2::ZERO));
        DiscSet::new(discs)
    }

    #[test]
    fn the_robots_push_from_all_round_each_once_as_a_ray_would() {
        use crate::sim::crossing::Team;
        let mut p = Params::default();
        (p.beyond_paper.keep_right_gain, p.beyond_paper.mates_all_round) = (0.0, 1.0);
        let others = [
            (DVec2::new(-0.4, 0.1), DVec2::new(0.1, 0.0)),
            (DVec2::new(0.2, -0.5), DVec2::ZERO),
            (DVec2::new(0.0, 1.3), DVec2::ZERO), // its edge beyond the 1 m zone
        ];
        let discs = team_of(&others);
        let team = Team { discs: &discs, robots: 4, me: 0 };
        let v_c = DVec2::new(0.05, 0.02);
        let f = mates_push(&p, &team, DVec2::ZERO, 0.0, v_c, 1.0);
        // Each robot within the zone, once, as a ray along the line of centres
        // pushes, weighed by the 30-degree rays its disc covers; the moving
        // obstacle (index 4) and the robot beyond the zone push nothing.
        let mut want = DVec2::ZERO;
        for &(c, v) in &others[..2] {
            let (dist, n) = (c.length(), -c.normalize());
            let cover = 2.0 * libm::asin(0.105 / dist) / (std::f64::consts::PI / 6.0);
            let ddot = n.dot(v_c - v);
            let (ke, de) = (p.conventional.obstacle_stiffness, p.conventional.obstacle_damping);
            want += n * cover * (ke * (p.sensing.security_zone - (dist - 0.105)) - de * ddot);
        }
        assert!((f - want).length() < 1e-12, "{f:?} {want:?}");
        assert!(f.x > 0.0 && f.y > 0.0, "pushed away from both, behind included: {f:?}");
        // Its share halves the push.
        p.beyond_paper.mates_all_round = 0.5;
        assert!((mates_push(&p, &team, DVec2::ZERO, 0.0, v_c, 1.0) - f * 0.5).length() < 1e-12);
    }

    #[test]
    fn with_the_robots_pushing_from_all_round_a_ray_that_hits_one_pushes_nothing() {
        let mut p = Params::default();
        p.beyond_paper.mates_all_round = 1.0;
        let robot = one_ray(0.5, RayHit::Robot);
        assert_eq!(repulsion(&p, 0.0, &robot, DVec2::ZERO, 1.0), DVec2::ZERO);
        assert!(repulsion(&p, 0.0, &one_ray(0.5, RayHit::Unknown), DVec2::ZERO, 1.0).x < 0.0, "walls still push");
        assert!(
            repulsion(&p, 0.0, &one_ray(0.5, RayHit::Moving), DVec2::ZERO, 1.0).x < 0.0,
            "moving things still push"
        );
        // Without shared state the robots' discs are not known: the rays push.
        p.beyond_paper.share_state = 0.0;
        assert!(repulsion(&p, 0.0, &robot, DVec2::ZERO, 1.0).x < 0.0);
    }

    #[test]
    fn a_robot_pushing_from_all_round_dead_ahead_turns_one_right_and_one_behind_does_not() {
        use crate::sim::crossing::Team;
        let mut p = Params::default();
        (p.beyond_paper.keep_right_gain, p.beyond_paper.mates_all_round) = (1.0, 1.0);
        let ahead = team_of(&[(DVec2::new(0.5, 0.0), DVec2::ZERO)]);
        let behind = team_of(&[(DVec2::new(-0.5, 0.0), DVec2::ZERO)]);
        let push = |discs| mates_push(&p, &Team { discs, robots: 2, me: 0 }, DVec2::ZERO, 0.0, DVec2::ZERO, 1.0);
        let (a, b) = (push(&ahead), push(&behind));
        // Heading +x: the right is -y, as for a ray's keep-right term (`keep_right_turns_to_the_right`).
        assert!(a.x < 0.0 && a.y < 0.0, "pushed back and to the right: {a:?}");
        assert!(b.x > 0.0 && b.y.abs() < 1e-12, "pushed on, not turned: {b:?}");
        // Turned to face the one behind, the robot gets its keep-right part instead.
        let facing = mates_push(
            &p,
            &Team { discs: &behind, robots: 2, me: 0 },
            DVec2::ZERO,
            std::f64::consts::PI,
            DVec2::ZERO,
            1.0,
        );
        assert!(facing.x > 0.0 && facing.y > 1e-6, "heading -x, its right is +y: {facing:?}");
    }

    #[test]
    fn a_still_robot_near_ones_goal_fades_when_it_pushes_from_all_round() {
        use crate::sim::crossing::Team;
        let mut p = Params::default();
        (p.beyond_paper.keep_right_gain, p.beyond_paper.mates_all_round) = (0.0, 1.0);
        let discs = team_of(&[(DVec2::new(0.5, 0.0), DVec2::ZERO), (DVec2::new(-0.5, 0.0), DVec2::new(0.0, 0.3))]);
        let team = Team { discs: &discs, robots: 3, me: 0 };
        let near_goal = mates_push(&p, &team, DVec2::ZERO, 0.0, DVec2::ZERO, 0.25);
        let far = mates_push(&p, &team, DVec2::ZERO, 0.0, DVec2::ZERO, 1.0);
        // The still one ahead fades to a quarter; the moving one behind does not.
        assert!(near_goal.x > far.x && near_goal.x > 0.0, "{near_goal:?} {far:?}");
    }
}
