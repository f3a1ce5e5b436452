//! Goals a robot will likely stop short of: a wall just beyond the goal,
//! inside the security zone, pushes back harder than the spring pulls.

use super::World;
use glam::DVec2;

impl World {
    /// Goals that the robot will likely stop short of: walls within the
    /// security zone S beyond the goal, in the direction the path arrives
    /// in, push back. For a robot `e` metres short of its goal, facing along
    /// the arrival, the scan's rays give the repulsion of Eq. (4) along the
    /// path (with the goal fade of `goal_repulsion_radius`, if on) and the
    /// spring of Eq. (2) pulls with K e; coming from afar, the robot stops
    /// at the largest e where the push reaches the pull. A warning names the
    /// robots where that e reaches the goal tolerance.
    ///
    /// ```
    /// # use avi_playground::sim::{controller::ControllerKind, grid::Grid, kinematics::Pose, params::Params};
    /// # use avi_playground::sim::world::{RobotSpec, World, WorldSpec};
    /// # use glam::DVec2;
    /// # let robot = |x: f64, y: f64, gx: f64, gy: f64| RobotSpec {
    /// #     start: Pose { position: DVec2::new(x, y), theta: 0.0 }, goal: DVec2::new(gx, gy),
    /// #     controller: ControllerKind::Adaptive };
    /// # // A free room of 3 m x 1 m, 5 cm cells; one robot crossing it.
    /// # let (known, robots) = (Grid::new(60, 20, 0.05, DVec2::ZERO).unwrap(), vec![robot(0.5, 0.5, 2.5, 0.5)]);
    /// # let spec = WorldSpec { params: Params::default(), known, unknown: vec![], dynamic: vec![], robots, seed: 1 };
    /// assert!(World::new(&spec).goal_warnings().is_empty(), "a goal in the open");
    /// // A goal 0.2 m before the room's end wall, with the goal fade off.
    /// let mut near = spec.clone();
    /// near.robots[0].goal = DVec2::new(2.8, 0.5);
    /// near.params.beyond_paper.goal_repulsion_radius = 0.0;
    /// let warnings = World::new(&near).goal_warnings();
    /// assert_eq!(warnings.len(), 1);
    /// assert!(warnings[0].1.starts_with("a wall 0.20 m beyond the goal"), "{}", warnings[0].1);
    /// ```
    pub fn goal_warnings(&self) -> Vec<(usize, String)> {
        let p = &self.params;
        let zone = p.sensing.security_zone;
        let mut out = vec![];
        for (i, r) in self.robots.iter().enumerate() {
            let Some(path) = &r.path else { continue };
            // The arrival direction over the last half metre (the very last
            // segment, from a cell centre to the exact goal, may be skewed).
            let back = r.goal - path.point_at(path.length() - 0.5);
            if back.length() < 1e-6 {
                continue;
            }
            let ahead = back * (1.0 / back.length());
            let Some(d) = crate::sim::lidar::cast_grid(&self.maps.truth, r.goal, ahead, zone) else {
                continue;
            };
            let gap = self.stop_short(r.goal, ahead);
            if gap >= p.evaluation.goal_tolerance {
                out.push((
                    i,
                    format!(
                        "a wall {d:.2} m beyond the goal, inside the {zone:.1} m security zone, may hold the robot about {gap:.2} m short (move the goal into the open, {}, or lower security_zone)",
                        if p.beyond_paper.goal_repulsion_radius > 0.0 {
                            "widen goal_repulsion_radius"
                        } else {
                            "turn on goal_repulsion_radius"
                        }
                    ),
                ));
            }
        }
        out
    }

    /// How far short of `goal` a robot arriving along unit `ahead` comes to
    /// rest against the static world (see [`World::goal_warnings`]), m.
    fn stop_short(&self, goal: DVec2, ahead: DVec2) -> f64 {
        let p = &self.params;
        let (zone, heading) = (p.sensing.security_zone, ahead.to_angle());
        let w = crate::sim::lidar::ray_weight(p.sensing.scan);
        let (k, k_e) = (p.conventional.stiffness, p.conventional.obstacle_stiffness);
        // From the edge of the zone in, 5 mm at a time.
        let steps = libm::ceil(zone / 0.005) as i64;
        for n in (1..=steps).rev() {
            let e = n as f64 * 0.005;
            let at = goal - ahead * e;
            let push: f64 = self
                .angles
                .iter()
                .filter_map(|&a| {
                    let dir = DVec2::from_angle(heading + a);
                    let (d, (cx, cy)) = crate::sim::lidar::cast_grid_cell(&self.maps.truth, at, dir, zone)?;
                    // A known wall pushes inside its own zone when known_wall_zone is on.
                    let kz = p.beyond_paper.known_wall_zone;
                    let s = if kz > 0.0 && self.maps.known.blocked(cx, cy) { zone.min(kz) } else { zone };
                    // The repulsion n_j = -dir, along -ahead: dir . ahead.
                    Some(w * k_e * (s - d).max(0.0) * dir.dot(ahead).max(0.0))
                })
                .sum();
            if push * crate::sim::controller::goal_fade(p, e) >= k * e {
                return e;
            }
        }
        0.0
    }
}
