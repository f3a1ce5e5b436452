//! The world: owns all state (maps, obstacles, robots, clock, RNG) and
//! advances it with `step(dt)`; deterministic for a given scenario and seed.

use crate::formats::scenario::Scenario;
use crate::sim::astar::{AStar, PlanError};
use crate::sim::controller::{attraction, repulsion, Adaptation, ControllerKind};
use crate::sim::geometry::point_box_distance;
use crate::sim::grid::Grid;
use crate::sim::kinematics::{integrate, track, DriveCommand, Pose};
use crate::sim::lidar::{cast_scan, range_limits, scan_angles, Disc, DiscSet, Scan};
use crate::sim::metrics::{MetricsAcc, RobotReport, StepSample, TelemetryRow};
use crate::sim::obstacles::DynamicObstacle;
use crate::sim::params::Params;
use crate::sim::path::{Path, Reference, ReferenceState};
use crate::sim::rng::Rng;
use glam::DVec2;
use std::sync::Arc;

/// One simulated robot: its plan, controller state, sensing and metrics.
#[derive(Clone, Debug)]
pub struct Robot {
    /// Which controller it runs.
    pub controller: ControllerKind,
    /// Start pose.
    pub start: Pose,
    /// Goal position.
    pub goal: DVec2,
    /// Current pose.
    pub pose: Pose,
    /// The controller's planar velocity v_c (§5.3).
    pub v_c: DVec2,
    /// Last drive command after saturation.
    pub cmd: DriveCommand,
    /// The A* path planned at the start (None when planning failed).
    pub path: Option<Path>,
    /// Why planning failed, if it did.
    pub plan_error: Option<PlanError>,
    /// The reference point's progress.
    pub reference: Reference,
    /// The reference point this step (x_d, xdot_d, cross-track).
    pub ref_state: ReferenceState,
    /// Adaptive state (reference model, K, D); fixed K, D for the other controllers.
    pub adaptation: Adaptation,
    /// Latest LiDAR scan.
    pub scan: Scan,
    /// True once the goal is reached.
    pub reached: bool,
    /// True while the security constraint (Eq. 6) holds the robot.
    pub held: bool,
    /// Metrics so far.
    pub metrics: MetricsAcc,
    /// Telemetry samples (when recording).
    pub telemetry: Vec<TelemetryRow>,
}

impl Robot {
    /// Nearest sensed distance of the latest scan (infinite when nothing is sensed).
    pub fn nearest(&self) -> f64 {
        self.scan.ranges.iter().copied().fold(f64::INFINITY, f64::min)
    }
    /// Stiffness and damping in use.
    pub fn gains(&self) -> (f64, f64) {
        (self.adaptation.k, self.adaptation.d)
    }
}

/// The static maps a world derives from its scenario; worlds rebuilt after
/// an edit that left the map alone share them instead of recomputing them.
#[derive(Debug)]
struct StaticMaps {
    known: Grid,
    inflated: Grid,
    truth: Grid,
    truth_distance: Vec<f64>,
    inflation: f64,
    unknown: Vec<[f64; 4]>,
}

impl StaticMaps {
    fn new(sc: &Scenario) -> StaticMaps {
        let p = &sc.file.params;
        let inflation = p.inflation_radius();
        let known = sc.known.clone();
        let inflated = known.inflate(inflation);
        let mut truth = known.clone();
        let unknown: Vec<[f64; 4]> = sc.file.unknown_obstacles.iter().map(|o| o.bbox).collect();
        for b in &unknown {
            truth.fill_box(b[0], b[1], b[2], b[3]);
        }
        let truth_distance = truth.distance_transform();
        StaticMaps { known, inflated, truth, truth_distance, inflation, unknown }
    }

    /// True when these maps are the ones `sc` would give.
    fn fits(&self, sc: &Scenario) -> bool {
        let p = &sc.file.params;
        self.inflation == p.inflation_radius()
            && self.unknown.len() == sc.file.unknown_obstacles.len()
            && self.unknown.iter().zip(&sc.file.unknown_obstacles).all(|(a, b)| *a == b.bbox)
            && self.known == sc.known
    }
}

/// The simulated world.
#[derive(Clone, Debug)]
pub struct World {
    /// Model parameters.
    pub params: Params,
    maps: Arc<StaticMaps>,
    /// Dynamic obstacles.
    pub dynamic: Vec<DynamicObstacle>,
    /// Robots.
    pub robots: Vec<Robot>,
    time: f64,
    steps: u64,
    rng: Rng,
    angles: Vec<f64>,
    /// Record a telemetry row every this many steps (0 = never).
    pub telemetry_every: u32,
}

/// The cell coordinates of world point `p` on `g`.
fn cell(g: &Grid, p: DVec2) -> (i64, i64) {
    g.cell_of(p)
}

impl World {
    /// Builds the world of a scenario and plans every robot's path (a robot
    /// whose planning fails stays put and reports why: see [`World::plan_errors`]).
    pub fn new(sc: &Scenario) -> World {
        World::build(sc, None)
    }

    /// The world of `sc` at its start, like [`World::new`], reusing from
    /// `previous` (a world of an earlier version of the scene) the maps and
    /// the paths that the edit left unchanged. The result is the same as
    /// [`World::new`]'s; only faster after small edits on big maps.
    pub fn rebuilt(sc: &Scenario, previous: &World) -> World {
        World::build(sc, Some(previous))
    }

    fn build(sc: &Scenario, previous: Option<&World>) -> World {
        let f = &sc.file;
        let params = f.params.clone();
        let reused = previous.filter(|w| w.maps.fits(sc));
        let maps = match reused {
            Some(w) => Arc::clone(&w.maps),
            None => Arc::new(StaticMaps::new(sc)),
        };
        let inflated = &maps.inflated;
        let dynamic = f
            .dynamic_obstacles
            .iter()
            .map(|d| {
                let wp = d.waypoints.iter().map(|w| DVec2::new(w[0], w[1])).collect();
                DynamicObstacle::new(d.radius, d.speed, d.mode, d.start_delay_s, wp)
            })
            .collect();
        let mut astar = AStar::new();
        let robots = f
            .robots
            .iter()
            .map(|r| {
                let start = Pose {
                    position: DVec2::new(r.start[0], r.start[1]),
                    theta: crate::sim::geometry::wrap_angle(r.start[2]),
                };
                let goal = DVec2::new(r.goal[0], r.goal[1]);
                // A robot of the previous world with the same start and goal on
                // the same maps has the very path A* would find again.
                let same =
                    reused.and_then(|w| w.robots.iter().find(|q| q.start.position == start.position && q.goal == goal));
                let (path, plan_error) = match same {
                    Some(q) => (q.path.clone(), q.plan_error.clone()),
                    None => match plan_path(&mut astar, inflated, start.position, goal) {
                        Ok(p) => (Some(p), None),
                        Err(e) => (None, Some(e)),
                    },
                };
                Robot {
                    controller: r.controller,
                    start,
                    goal,
                    pose: start,
                    v_c: DVec2::ZERO,
                    cmd: DriveCommand::default(),
                    path,
                    plan_error,
                    reference: Reference::new(),
                    ref_state: ReferenceState { position: start.position, velocity: DVec2::ZERO, cross_track: 0.0 },
                    adaptation: Adaptation::new(&params, start.position),
                    scan: Scan::default(),
                    reached: false,
                    held: false,
                    metrics: MetricsAcc::default(),
                    telemetry: Vec::new(),
                }
            })
            .collect();
        let angles = scan_angles(params.sensing.scan);
        World {
            params,
            maps,
            dynamic,
            robots,
            time: 0.0,
            steps: 0,
            rng: Rng::new(f.sim.seed),
            angles,
            telemetry_every: 1,
        }
    }

    /// Sim time, s.
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }
    /// The known map.
    pub fn known(&self) -> &Grid {
        &self.maps.known
    }
    /// The known map inflated by footprint and margin (what A* plans on).
    pub fn inflated(&self) -> &Grid {
        &self.maps.inflated
    }
    /// The true world's static cells (known map plus unknown obstacles).
    pub fn truth(&self) -> &Grid {
        &self.maps.truth
    }
    /// Robots whose planning failed, with the reason.
    pub fn plan_errors(&self) -> Vec<(usize, PlanError)> {
        self.robots.iter().enumerate().filter_map(|(i, r)| r.plan_error.clone().map(|e| (i, e))).collect()
    }
    /// Goals that the robot will likely stop short of: a wall inside the
    /// security zone S ahead of the goal, in the direction the path arrives
    /// in, pushes back. With that ray's repulsion balancing the spring,
    /// Eq. (2) and (4) give a gap of e = K_e (S - d) / (K + K_e) for a wall d
    /// beyond the goal; a warning names the robots where e reaches the goal
    /// tolerance.
    pub fn goal_warnings(&self) -> Vec<(usize, String)> {
        let p = &self.params;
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
            let Some(d) = crate::sim::lidar::cast_grid(&self.maps.truth, r.goal, ahead, p.sensing.security_zone) else {
                continue;
            };
            let w = crate::sim::lidar::ray_weight(p.sensing.scan);
            let gap = w * p.conventional.obstacle_stiffness * (p.sensing.security_zone - d)
                / (p.conventional.stiffness + w * p.conventional.obstacle_stiffness);
            if gap >= p.evaluation.goal_tolerance {
                out.push((
                    i,
                    format!(
                        "a wall {d:.2} m beyond the goal, inside the {:.1} m security zone, may hold the robot about {gap:.2} m short (move the goal into the open, or lower security_zone)",
                        p.sensing.security_zone
                    ),
                ));
            }
        }
        out
    }

    /// True when every robot with a plan has reached its goal.
    pub fn all_reached(&self) -> bool {
        self.robots.iter().all(|r| r.reached || r.path.is_none())
    }

    /// The discs rays can hit at the current instant: robots first, then dynamic obstacles.
    pub fn discs(&self) -> Vec<Disc> {
        let mut v: Vec<Disc> = self
            .robots
            .iter()
            .map(|r| Disc {
                center: r.pose.position,
                radius: self.params.robot.footprint_radius,
                velocity: DVec2::from_angle(r.pose.theta) * r.cmd.v,
            })
            .collect();
        v.extend(self.dynamic.iter().map(|d| Disc {
            center: d.position(self.time),
            radius: d.radius,
            velocity: d.velocity(self.time),
        }));
        v
    }

    /// Clearance of a robot disc at `p` to the true static world, m: the exact
    /// distance to the nearest blocked cell or the map border, minus the footprint.
    fn wall_clearance(&self, p: DVec2) -> f64 {
        let g = &self.maps.truth;
        let res = g.resolution();
        let (o, e) = (g.origin(), g.extent());
        let border = (p.x - o.x).min(o.x + e.x - p.x).min(p.y - o.y).min(o.y + e.y - p.y);
        let (cx, cy) = cell(g, p);
        let approx =
            if g.contains_cell(cx, cy) { self.maps.truth_distance[cy as usize * g.width() + cx as usize] } else { 0.0 };
        let fp = self.params.robot.footprint_radius;
        // Far from everything: the centre-to-centre distance less a cell is a
        // close enough lower bound, and no search is needed.
        if approx - res > fp + 0.5 {
            return (approx - res).min(border) - fp;
        }
        let wanted = libm::ceil(approx / res) as i64 + 2;
        let r = wanted.min(64);
        // A window cut short may miss the nearest cell: the transform's lower bound stands in.
        let mut best = if wanted > r { border.min(approx - std::f64::consts::SQRT_2 * res) } else { border };
        for gy in cy - r..=cy + r {
            for gx in cx - r..=cx + r {
                if g.contains_cell(gx, gy) && g.blocked(gx, gy) {
                    let c0 = g.cell_center(gx, gy) - DVec2::new(res / 2.0, res / 2.0);
                    best = best.min(point_box_distance(p, c0.x, c0.y, c0.x + res, c0.y + res));
                }
            }
        }
        best - fp
    }

    /// Advances the world by `dt` seconds: every robot senses the world as it
    /// was at the start of the step, then all move at once.
    pub fn step(&mut self, dt: f64) {
        if !(dt.is_finite() && dt > 0.0) {
            return;
        }
        let p = self.params.clone();
        let limits = range_limits(&p);
        let all = self.discs();
        let widest = all.iter().map(|d| d.radius).fold(0.0, f64::max);
        let discs = DiscSet::new(all, limits.1 + widest);
        let mut next: Vec<Pose> = Vec::with_capacity(self.robots.len());
        for i in 0..self.robots.len() {
            let pose = self.robots[i].pose;
            let r = &mut self.robots[i];
            let Some(path) = r.path.as_ref() else {
                next.push(pose);
                continue;
            };
            if r.reached {
                r.cmd = DriveCommand::default();
                r.v_c = DVec2::ZERO;
                next.push(pose);
                continue;
            }
            // Sensing (§3).
            cast_scan(&self.maps.truth, &discs, Some(i), pose, (&self.angles, limits), &mut r.scan);
            if p.sensing.range_noise_std > 0.0 {
                for d in r.scan.ranges.iter_mut().filter(|d| d.is_finite()) {
                    let noisy = *d + p.sensing.range_noise_std * self.rng.gaussian();
                    // A reading pushed outside the sensor's range is no reading.
                    *d = if noisy < limits.0 || noisy > limits.1 { f64::INFINITY } else { noisy.max(0.0) };
                }
            }
            // Reference point (§5) and the controller's x_d, xdot_d.
            let motion = (p.tracking.nominal_speed, p.tracking.lookahead, p.tracking.goal_deceleration);
            r.ref_state = r.reference.advance(path, pose.position, motion, dt);
            let (x_d, xdot_d) = match r.controller {
                ControllerKind::GoalAttracted => (r.goal, DVec2::ZERO),
                _ => (r.ref_state.position, r.ref_state.velocity),
            };
            if r.controller == ControllerKind::Adaptive {
                r.adaptation.update(&p, pose.position, r.v_c, (x_d, xdot_d), &r.scan, dt);
            }
            let (k, d) = r.gains();
            // M xddot = U + V, Eq. (1)-(5), integrated into v_c (§5.3).
            let u = attraction(k, d, x_d, xdot_d, pose.position, r.v_c);
            let v = repulsion(&p, pose.theta, &r.scan, r.v_c);
            r.v_c = (r.v_c + (u + v) * (dt / p.conventional.virtual_mass)).clamp_length_max(p.robot.max_linear_speed);
            // Security constraint, Eq. (6): hold position while something is
            // closer than L_block in the sector ahead.
            r.held = r.scan.angles.iter().zip(&r.scan.ranges).any(|(&a, &dist)| {
                a.abs() <= p.conventional.block_half_angle + 1e-12 && dist <= p.conventional.block_distance
            });
            r.cmd = track(&p, r.v_c, pose.theta, !r.held, r.cmd.w);
            next.push(integrate(pose, &r.cmd, dt));
        }
        self.time += dt;
        self.steps += 1;
        let t = self.time;
        let obstacles: Vec<(DVec2, f64)> = self.dynamic.iter().map(|d| (d.position(t), d.radius)).collect();
        let record = self.telemetry_every > 0 && self.steps.is_multiple_of(self.telemetry_every as u64);
        let fp = p.robot.footprint_radius;
        let near = DiscSet::new(
            next.iter().map(|q| Disc { center: q.position, radius: fp, velocity: DVec2::ZERO }).collect(),
            2.0 * fp + 0.5,
        );
        for i in 0..self.robots.len() {
            let q = next[i];
            if self.robots[i].path.is_none() || self.robots[i].reached {
                continue;
            }
            let mut clearance = self.wall_clearance(q.position);
            for &(c, rad) in &obstacles {
                clearance = clearance.min(q.position.distance(c) - rad - fp);
            }
            near.near(q.position, |j| {
                if j != i {
                    clearance = clearance.min(q.position.distance(next[j].position) - 2.0 * fp);
                }
            });
            let r = &mut self.robots[i];
            let moved = q.position.distance(r.pose.position);
            r.pose = q;
            let nearest = r.nearest();
            let sample =
                StepSample { t, dt, moved, cross_track: r.ref_state.cross_track, clearance, nearest, w: r.cmd.w };
            r.metrics.add(
                &sample,
                p.sensing.security_zone,
                p.evaluation.omega_dead_band,
                p.evaluation.recovery_tolerance,
            );
            if q.position.distance(r.goal) < p.evaluation.goal_tolerance {
                r.reached = true;
                r.metrics.time_to_goal = Some(t);
            }
            if record {
                r.telemetry.push(TelemetryRow {
                    t,
                    x: q.position.x,
                    y: q.position.y,
                    theta: q.theta,
                    v: r.cmd.v,
                    w: r.cmd.w,
                    wheel_right: r.cmd.wheel_right,
                    wheel_left: r.cmd.wheel_left,
                    k: r.adaptation.k,
                    d: r.adaptation.d,
                    j: r.adaptation.cost,
                    cross_track: r.ref_state.cross_track,
                    nearest,
                });
            }
        }
    }

    /// Runs until every robot is at its goal or `duration` seconds have passed.
    pub fn run(&mut self, dt: f64, duration: f64) {
        while !self.finished(dt, duration) {
            self.step(dt);
        }
    }

    /// True when the run is over: every robot is at its goal, or the steps of
    /// `duration` at `dt` are taken (counted, so that every build stops at the
    /// same step).
    pub fn finished(&self, dt: f64, duration: f64) -> bool {
        let limit = if dt > 0.0 && duration.is_finite() { libm::ceil(duration / dt - 1e-9).max(0.0) as u64 } else { 0 };
        self.all_reached() || self.steps >= limit
    }

    /// The §7 metrics of every robot now.
    pub fn reports(&self) -> Vec<RobotReport> {
        self.robots
            .iter()
            .enumerate()
            .map(|(id, r)| {
                let m = &r.metrics;
                RobotReport {
                    id,
                    controller: r.controller.name(),
                    reached_goal: r.reached,
                    time_to_goal_s: m.time_to_goal,
                    path_length_m: m.path_length,
                    cross_track_rms_m: m.cross_track_rms(),
                    cross_track_max_m: m.cross_max,
                    min_clearance_m: m.min_clearance,
                    collisions: m.collisions,
                    security_zone_time_s: m.security_zone_time,
                    recovery_time_s: m.recovery_time,
                    recovery_unfinished: m.recovery_unfinished(),
                    omega_sign_reversals: m.omega_sign_reversals,
                    omega_dot_rms: m.omega_dot_rms(),
                    excess_turning_rad: m.excess_turning(),
                    final_pose: [r.pose.position.x, r.pose.position.y, r.pose.theta],
                }
            })
            .collect()
    }
}

/// Plans a path in metres on the inflated map: A* between the cells of
/// `start` and `goal`, through cell centres, with the exact start and goal at
/// its ends.
pub fn plan_path(astar: &mut AStar, inflated: &Grid, start: DVec2, goal: DVec2) -> Result<Path, PlanError> {
    if !inflated.contains(start) {
        return Err(PlanError::StartOffMap);
    }
    if !inflated.contains(goal) {
        return Err(PlanError::GoalOffMap);
    }
    let plan = astar.plan(inflated, cell(inflated, start), cell(inflated, goal))?;
    let mut pts = Vec::with_capacity(plan.cells.len() + 2);
    pts.push(start);
    let n = plan.cells.len();
    for (k, &(gx, gy)) in plan.cells.iter().enumerate() {
        // The first and last cell centres are replaced by the exact points.
        if k == 0 || k + 1 == n {
            continue;
        }
        pts.push(inflated.cell_center(gx, gy));
    }
    pts.push(goal);
    Ok(Path::new(pts))
}
