//! One step of the world, in named phases: every robot senses the world as
//! it was at the start of the step, then all compute their commands, then all
//! move at once; the clock advances, the new state is evaluated (clearance,
//! metrics, goals), stalls are resolved (beyond the paper) and the state is
//! recorded. The buffers the phases need are kept in
//! [`Scratch`], so that a running world allocates nothing per step (beyond
//! the telemetry it is asked to record).

use super::{Robot, World};
use crate::sim::controller::{command, Sensed};
use crate::sim::discs::{Disc, DiscSet};
use crate::sim::kinematics::{integrate, DriveCommand, Pose};
use crate::sim::lidar::{cast, cast_round, range_limits, RoundScratch, SensedWorld};
use crate::sim::metrics::{StepSample, TelemetryRow};
use glam::DVec2;

/// The buffers a step reuses.
#[derive(Clone, Debug, Default)]
pub(super) struct Scratch {
    /// Which robots act this step: planned and not yet at the goal.
    pub(super) active: Vec<bool>,
    /// Which robots are parked at their goal and still watch what moves (`parked_yield`).
    pub(super) watching: Vec<bool>,
    /// What the LiDAR can hit at the start of the step: robots, then dynamic obstacles.
    sensed: DiscSet,
    /// Every robot's pose after this step's move.
    next: Vec<Pose>,
    /// The robots' bodies after the move, then the dynamic obstacles, for the clearance.
    pub(super) bodies: DiscSet,
    /// The map copy and planner of stall replans.
    pub(super) replanner: super::replan::Replanner,
    /// The robots that give way this step (`yield_time`), by index.
    pub(super) yielders: Vec<usize>,
    /// Each acting robot's lower bound on its distance to the true static
    /// world where it sensed from ([`super::maps::StaticMaps::static_clear`]; 0 for the others).
    clear: Vec<f64>,
    /// Each robot's nearest other robot after the move, as the evaluation's
    /// clearance query met it: (distance between the discs, index), and how
    /// far that query went ([`crate::sim::discs::DiscSet::least_reach`]).
    pub(super) nearest: Vec<((f64, usize), f64)>,
    /// The buffers of the crossing yield's scans all round (`tracking_rays`).
    round: RoundScratch,
    /// The robots near their next passage this step (`passage_width`).
    pub(super) claims: Vec<super::passage::Claim>,
    /// The claims' indices in their order (`passage_follow`).
    pub(super) claim_order: Vec<usize>,
}

impl Scratch {
    /// A lower bound on the gap from each robot's disc to every other robot's
    /// disc, from the last evaluation's clearance query (the nearest robot it
    /// met, or, when it met none as near, how far it went), while every robot
    /// still stands where that query saw it with a disc of `footprint`; else
    /// (and without `needed`, when no guard will read it) `-inf`.
    fn apart(&self, robots: &[Robot], footprint: f64, needed: bool) -> impl Fn(usize) -> f64 + '_ {
        let discs = &self.bodies.discs;
        let fresh = needed
            && self.nearest.len() == robots.len()
            && discs.len() >= robots.len()
            && robots.iter().zip(discs).all(|(r, d)| r.pose.position == d.center && d.radius == footprint);
        move |i| if fresh { self.nearest[i].0 .0.min(self.nearest[i].1) } else { f64::NEG_INFINITY }
    }
}

impl World {
    /// Advances the world by `dt` seconds (ignored unless finite and positive).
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
    /// let mut world = World::new(&spec);
    /// let start = world.robots[0].pose.position;
    /// for _ in 0..100 {
    ///     world.step(0.02);
    /// }
    /// let r = &world.robots[0];
    /// // Two seconds on, it follows its reference point (0.15 m/s) along the room.
    /// assert!(r.pose.position.x > start.x + 0.1 && r.pose.position.distance(r.goal) < 1.9);
    /// assert!(r.metrics.min_clearance > 0.0 && !r.reached);
    /// ```
    pub fn step(&mut self, dt: f64) {
        if !(dt.is_finite() && dt > 0.0) {
            return;
        }
        self.sense();
        self.control(dt);
        self.integrate(dt);
        self.time += dt;
        self.steps += 1;
        self.evaluate(dt);
        self.resolve_stalls();
        self.record();
    }

    /// Sensing (§3): marks the robots that act, then each casts its scan
    /// against the static world and every other disc, with seeded range noise.
    fn sense(&mut self) {
        // The crossing yield's own rays follow the parameters, which may change between steps.
        let b = &self.params.beyond_paper;
        let rays = if b.crossing_yield > 0.0 { b.tracking_rays } else { 0.0 };
        if crate::sim::crossing::tracking_angles_count(rays) != self.track_angles.len() {
            self.track_angles = crate::sim::crossing::tracking_angles(rays);
            self.track_dirs = crate::sim::lidar::round_directions(&self.track_angles);
            // A scan of the old layout is not kept once the yield reads another.
            self.robots.iter_mut().for_each(|r| r.track_scan.empty_at(r.pose));
        }
        let World { params: p, maps, robots, dynamic, scratch, rng, angles, track_angles, track_dirs, time, .. } = self;
        let b = &p.beyond_paper;
        scratch.active.clear();
        scratch.active.extend(robots.iter().map(|r| r.path.is_some() && !r.reached));
        // Beyond the paper (`parked_yield`): parked robots keep their crossing yield.
        let watch = b.parked_yield > 0.0 && b.crossing_yield > 0.0;
        scratch.watching.clear();
        scratch.watching.extend(robots.iter().map(|r| watch && r.path.is_some() && r.reached));
        let limits = range_limits(p);
        let fp = p.robot.footprint_radius;
        let discs = robots
            .iter()
            .map(|r| Disc { center: r.pose.position, radius: fp, velocity: DVec2::from_angle(r.pose.theta) * r.cmd.v })
            .chain(dynamic.iter().map(|d| Disc {
                center: d.position(*time),
                radius: d.radius,
                velocity: d.velocity(*time),
            }));
        scratch.sensed.rebuild(discs);
        let (n, shared) = (robots.len(), p.beyond_paper.share_state > 0.0);
        scratch.clear.clear();
        scratch.clear.resize(n, 0.0);
        for (i, r) in robots.iter_mut().enumerate().filter(|(i, _)| scratch.active[*i] || scratch.watching[*i]) {
            let (truth, known, discs, clear) =
                (&maps.truth, &maps.known, &scratch.sensed, maps.static_clear(r.pose.position));
            scratch.clear[i] = clear;
            let world = SensedWorld { truth, known, discs, robots: n, clear };
            // A parked robot casts its seven rays too: its clearance guard reads them.
            cast(&world, Some(i), r.pose, (angles, limits), &mut r.scan);
            add_noise(&mut r.scan, p.sensing.range_noise_std, limits, rng);
            if !track_angles.is_empty() {
                // Beyond the paper (`tracking_rays`): the crossing yield's own rays all round.
                if shared
                    && r.control.tracker.tracks.is_empty()
                    && nothing_to_track(&world, maps, r.pose.position, limits.1)
                {
                    // Every hit would be a known wall or a teammate, which the
                    // tracker leaves out: it is told the robot saw nothing new.
                    r.track_scan.empty_at(r.pose);
                } else {
                    let rays = (track_angles.as_slice(), track_dirs.as_slice(), limits);
                    let clear_at = |q: DVec2| maps.static_clear(q);
                    cast_round(&world, clear_at, Some(i), r.pose, rays, &mut scratch.round, &mut r.track_scan);
                    add_noise(&mut r.track_scan, p.sensing.range_noise_std, limits, rng);
                }
            }
        }
    }

    /// Control: each acting robot's reference point (§5), then its
    /// controller ([`command`]: the impedance law, Eq. (1)-(5), the security
    /// constraint, Eq. (6), and the tracking law, §5.3). A robot at its goal stops,
    /// or with `parked_yield` keeps its crossing yield ([`parked_step`]).
    fn control(&mut self, dt: f64) {
        let World { params: p, maps, robots, scratch, time, track_angles, .. } = self;
        // The sensed discs of this step, robots first, hold the robots'
        // broadcast poses and velocities, when they share them.
        let (n, shared) = (robots.len(), p.beyond_paper.share_state > 0.0);
        let guarded = shared && p.beyond_paper.clearance_guard > 0.0;
        let apart = scratch.apart(robots, p.robot.footprint_radius, guarded);
        for (me, (r, &active)) in robots.iter_mut().zip(&scratch.active).enumerate() {
            if r.reached {
                r.cmd = DriveCommand::default();
                r.control.v_c = DVec2::ZERO;
            }
            if scratch.watching[me] {
                // Beyond the paper (`parked_yield`): parked, it still yields.
                let near = (&scratch.sensed, scratch.clear[me], apart(me));
                parked_step(p, maps, near, (me, n), r, !track_angles.is_empty(), dt);
                continue;
            }
            let (true, Some(path)) = (active, r.path.as_ref()) else { continue };
            let t = &p.tracking;
            r.ref_state = if r.stall.yield_until > *time {
                // Beyond the paper (`yield_time`): x_d held back, the robot gives way.
                let mut held = r.reference.hold(path, r.pose.position, r.stall.yield_at);
                if r.stall.yield_aside != DVec2::ZERO {
                    // Beyond the paper (`passage_aside`): held off the passage's line.
                    held.position += r.stall.yield_aside;
                }
                held
            } else {
                r.reference.advance(path, r.pose.position, (t.nominal_speed, t.lookahead, t.goal_deceleration), dt)
            };
            let sensed = Sensed {
                kind: r.controller,
                pose: r.pose,
                goal: r.goal,
                reference: (r.ref_state.position, r.ref_state.velocity),
                scan: &r.scan,
                track: if track_angles.is_empty() { &r.scan } else { &r.track_scan },
                last_w: r.cmd.w,
                map: Some(&maps.known),
                team: shared.then_some(crate::sim::crossing::Team { discs: &scratch.sensed, robots: n, me }),
            };
            let c = command(p, &sensed, &mut r.control, dt);
            let drive =
                super::guard::guard(p, (maps, scratch.clear[me]), (&scratch.sensed, n, apart(me)), me, r, c.drive, dt);
            // Beyond the paper (`spin_counts_guard`): the spin limit counts what the guard leaves.
            let counted = if p.beyond_paper.spin_counts_guard > 0.0 { &drive } else { &c.drive };
            crate::sim::controller::count_spin(p, &mut r.control, counted, c.yielding, dt);
            (r.cmd, r.held, r.forces, r.yielding) = (drive, c.held, c.forces, c.yielding);
        }
    }

    /// Integration, Eq. (7)-(9): each acting robot's next pose from its
    /// command, and each parked robot that still yields (`parked_yield`); the
    /// others stay.
    fn integrate(&mut self, dt: f64) {
        let World { robots, scratch, .. } = self;
        scratch.next.clear();
        scratch.next.extend(robots.iter().zip(scratch.active.iter().zip(&scratch.watching)).map(|(r, (&a, &w))| {
            if a || w {
                integrate(r.pose, &r.cmd, dt)
            } else {
                r.pose
            }
        }));
    }

    /// Evaluation (§7) at the end of the step: every robot's clearance to
    /// walls, obstacles and the other robots (those at their goal and those
    /// that could not plan included, so that a disc driving through a parked
    /// robot counts); each acting robot's other metrics, and whether it
    /// reached its goal; the robots take their new poses.
    pub(super) fn evaluate(&mut self, dt: f64) {
        let World { params: p, maps, robots, dynamic, scratch, time, .. } = self;
        let (t, fp, n) = (*time, p.robot.footprint_radius, robots.len());
        let bodies = scratch.next.iter().map(|q| Disc { center: q.position, radius: fp, velocity: DVec2::ZERO });
        let obstacles = dynamic.iter().map(|d| Disc { center: d.position(t), radius: d.radius, velocity: DVec2::ZERO });
        scratch.bodies.rebuild(bodies.chain(obstacles));
        let discs = &scratch.bodies;
        scratch.nearest.resize(n, ((f64::INFINITY, usize::MAX), 0.0));
        for (i, r) in robots.iter_mut().enumerate() {
            let q = scratch.next[i];
            // The least of the wall clearance and the clearances to every
            // other robot and every dynamic obstacle; the index visits only
            // those that may be nearer. The nearest robot met is kept (for the right of way).
            let mut near = (f64::INFINITY, usize::MAX);
            let (clearance, reach) =
                discs.least_reach(q.position, maps.wall_clearance(q.position, fp), fp, |j, c| match j {
                    _ if j == i => f64::INFINITY,
                    _ if j < n => {
                        let d = q.position.distance(c) - 2.0 * fp;
                        near = if d < near.0 { (d, j) } else { near };
                        d
                    }
                    _ => q.position.distance(c) - discs.discs[j].radius - fp,
                });
            scratch.nearest[i] = (near, reach);
            if !scratch.active[i] {
                // Parked at its goal, or without a plan: it stays, and only
                // its clearance counts (and, without a plan, its lack of progress).
                r.metrics.clearance(clearance);
                if scratch.watching[i] {
                    r.pose = q;
                }
                if r.path.is_none() {
                    r.metrics.unplanned(t);
                }
                continue;
            }
            let moved = q.position.distance(r.pose.position);
            r.pose = q;
            let nearest = r.nearest();
            let zone = p.sensing.security_zone;
            let pushed = r.scan.unforeseen_within(zone);
            let cross_track = r.ref_state.cross_track;
            let (v, w, progress) = (r.cmd.v, r.cmd.w, r.reference.s_robot);
            let sample = StepSample { t, dt, moved, cross_track, clearance, nearest, v, w, pushed, progress };
            let e = &p.evaluation;
            r.metrics.add(&sample, zone, e);
            if q.position.distance(r.goal) < e.goal_tolerance {
                r.reached = true;
                r.metrics.time_to_goal = Some(t);
                r.stall.stalled = false;
            }
        }
    }

    /// Recording: a telemetry row for each robot that acted, every
    /// `telemetry_every` steps.
    fn record(&mut self) {
        let every = u64::from(self.telemetry_every);
        if every == 0 || !self.steps.is_multiple_of(every) {
            return;
        }
        let World { robots, scratch, time, .. } = self;
        for (r, _) in robots.iter_mut().zip(&scratch.active).filter(|(_, &a)| a) {
            let (q, nearest) = (r.pose, r.nearest());
            r.telemetry.push(TelemetryRow {
                t: *time,
                x: q.position.x,
                y: q.position.y,
                theta: q.theta,
                v: r.cmd.v,
                w: r.cmd.w,
                wheel_right: r.cmd.wheel_right,
                wheel_left: r.cmd.wheel_left,
                k: r.control.adaptation.k,
                d: r.control.adaptation.d,
                j: r.control.adaptation.cost,
                cross_track: r.ref_state.cross_track,
                nearest,
            });
        }
    }
}

/// Beyond the paper (`parked_yield`): robot `r`, index `me` of the `n`
/// robots, parked at its goal, given its command for the step
/// ([`crate::sim::crossing::parked_drive`], then the clearance guard), with
/// `near` the step's sensed discs, the static clearance it sensed from and
/// the guard's bound on its distance to the other robots; `round`: its yield
/// reads its scan all round.
fn parked_step(
    p: &crate::sim::params::Params,
    maps: &super::maps::StaticMaps,
    (discs, clear, apart): (&DiscSet, f64, f64),
    (me, n): (usize, usize),
    r: &mut Robot,
    round: bool,
    dt: f64,
) {
    let shared = p.beyond_paper.share_state > 0.0;
    let sensed = Sensed {
        kind: r.controller,
        pose: r.pose,
        goal: r.goal,
        reference: (r.goal, DVec2::ZERO),
        scan: &r.scan,
        track: if round { &r.track_scan } else { &r.scan },
        last_w: r.cmd.w,
        map: Some(&maps.known),
        team: shared.then_some(crate::sim::crossing::Team { discs, robots: n, me }),
    };
    let (drive, yielding) = crate::sim::crossing::parked_drive(p, &sensed, &mut r.control.tracker, dt);
    let guarded = super::guard::guard(p, (maps, clear), (discs, n, apart), me, r, drive, dt);
    (r.cmd, r.yielding) = (guarded, yielding);
}

/// Seeded range noise of standard deviation `noise` on a scan's readings; a
/// reading pushed outside the sensor's `limits` is no reading and hit nothing.
fn add_noise(scan: &mut crate::sim::lidar::Scan, noise: f64, limits: (f64, f64), rng: &mut crate::sim::rng::Rng) {
    if noise <= 0.0 {
        return;
    }
    for d in scan.ranges.iter_mut().filter(|d| d.is_finite()) {
        let noisy = *d + noise * rng.gaussian();
        *d = if noisy < limits.0 || noisy > limits.1 { f64::INFINITY } else { noisy.max(0.0) };
    }
    for j in 0..scan.ranges.len() {
        if scan.ranges[j].is_infinite() {
            scan.hits[j] = crate::sim::lidar::RayHit::Nothing;
            scan.hit_velocity[j] = DVec2::ZERO;
        }
    }
}

/// True when a scan all round from `at`, within `range`, can hit nothing but
/// known walls and robots: no dynamic obstacle's edge and no cell of an
/// unknown obstacle lies within `range` (the world's own knowledge, used
/// only to skip casting rays whose every hit the tracker would leave out).
fn nothing_to_track(world: &SensedWorld, maps: &super::maps::StaticMaps, at: DVec2, range: f64) -> bool {
    let moving = &world.discs.discs[world.robots..];
    maps.unknown_clear(at) > range && moving.iter().all(|d| d.center.distance(at) - d.radius > range)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::controller::ControllerKind;
    use crate::sim::grid::Grid;
    use crate::sim::params::Params;
    use crate::sim::world::{RobotSpec, WorldSpec};

    #[test]
    fn a_robot_the_last_evaluation_put_far_enough_off_cannot_break_the_guard() {
        // Two crowds of twelve cross an open room head-on; after every step, each robot
        // the evaluation's bound lets the guard pass by is checked against every other
        // robot's broadcast disc, for a step at top speed in each of 16 headings.
        let mut robots = Vec::new();
        for k in 0..24 {
            let (row, left) = ((k % 12) as f64, k < 12);
            let y = 0.6 + row * 0.45 + if left { 0.0 } else { 0.2 };
            let (x0, x1) = if left { (0.6, 5.4) } else { (5.4, 0.6) };
            let theta = if left { 0.0 } else { std::f64::consts::PI };
            let start = Pose { position: DVec2::new(x0, y), theta };
            robots.push(RobotSpec { start, goal: DVec2::new(x1, y), controller: ControllerKind::Adaptive });
        }
        let known = Grid::new(120, 130, 0.05, DVec2::ZERO).unwrap();
        let spec = WorldSpec { params: Params::default(), known, unknown: vec![], dynamic: vec![], robots, seed: 3 };
        let mut world = World::new(&spec);
        let (p, dt) = (world.params.clone(), 0.02);
        let (fp, margin) = (p.robot.footprint_radius, p.beyond_paper.clearance_guard);
        let (step, theirs) = (p.robot.max_linear_speed * dt, p.robot.max_linear_speed * dt);
        let (mut passed, mut checked) = (0, 0);
        for _ in 0..1500 {
            world.step(dt);
            // The sensed discs as the next step casts them.
            world.sense();
            let World { robots, scratch, .. } = &world;
            let apart = scratch.apart(robots, fp, true);
            for (i, r) in robots.iter().enumerate() {
                let near = apart(i) < margin + step + theirs + 1e-9;
                checked += 1;
                if near {
                    continue;
                }
                passed += 1;
                for k in 0..16 {
                    let next = r.pose.position + DVec2::from_angle(k as f64 * std::f64::consts::FRAC_PI_8) * step;
                    let discs = (&scratch.sensed, robots.len());
                    let breaks = super::super::guard::robot_breaks(
                        discs,
                        i,
                        (r.pose.position, next),
                        (fp, step, theirs),
                        margin,
                    );
                    assert!(!breaks, "robot {i} at {:?}, {} apart by the bound", r.pose.position, apart(i));
                }
            }
        }
        assert!(passed > 1000 && passed < checked, "{passed} of {checked} passed by");
    }
}
