//! The checks of a loaded scene: each value on its own (the step and the
//! stability of the explicit updates at it, the counts, the robots, the
//! boxes, the moving discs), then the setup ([`crate::formats::setup`]).

use super::{
    DynamicSpec, Scenario, ScenarioFile, MAX_DURATION_S, MAX_DYNAMIC, MAX_HEADING_RAD, MAX_ROBOTS, MAX_SEED,
    MAX_UNKNOWN, MAX_WAYPOINTS,
};
use crate::error::FieldError;
use crate::sim::grid::Grid;
use glam::DVec2;

fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

impl Scenario {
    /// Checks values and setup (everything but path feasibility, which the
    /// world reports): each value on its own, then robots overlapping one
    /// another, walls, unknown boxes or moving discs ([`crate::formats::setup`]).
    /// The error names the field, as `robots[2].goal: (9, 1) is off the map`.
    ///
    /// ```
    /// use avi_playground::formats::presets;
    ///
    /// let mut sc = presets::load("paper-sim1").unwrap();
    /// assert!(sc.validate().is_ok());
    /// sc.file.sim.dt = 0.5;
    /// assert_eq!(sc.validate().unwrap_err().to_string(), "sim.dt: 0.5 must be between 0.0001 and 0.2 s");
    /// sc.file.sim.dt = 0.02;
    /// sc.file.robots[0].start[2] = 2000.0;
    /// let e = sc.validate().unwrap_err();
    /// assert!(e.is_in("robots[0]"), "{e}");
    /// ```
    pub fn validate(&self) -> Result<(), FieldError> {
        let f = &self.file;
        crate::sim::defaults::check_version(f.defaults)?;
        f.params.validate()?;
        check_sim(f)?;
        check_counts(f)?;
        let g = &self.known;
        check_robots(f, g)?;
        for (i, o) in f.unknown_obstacles.iter().enumerate() {
            let b = o.bbox;
            if !finite(&b) || b[0] >= b[2] || b[1] >= b[3] {
                return Err(FieldError::new(
                    format!("unknown_obstacles[{i}].box"),
                    "must be [x0, y0, x1, y1] with x0 < x1 and y0 < y1",
                ));
            }
        }
        for (i, d) in f.dynamic_obstacles.iter().enumerate() {
            check_dynamic(i, d, g)?;
        }
        crate::formats::setup::check(f, g)
    }
}

/// The step, the stability of the explicit updates at it, the duration and the seed.
fn check_sim(f: &ScenarioFile) -> Result<(), FieldError> {
    let sim = &f.sim;
    if !(sim.dt.is_finite() && (1e-4..=0.2).contains(&sim.dt)) {
        return Err(FieldError::new("sim.dt", format!("{} must be between 0.0001 and 0.2 s", sim.dt)));
    }
    // The explicit updates must stay stable at this step.
    let p = &f.params;
    let checks = [
        ("reference_natural_frequency", p.reference_omega() * sim.dt, 0.5, "w_n dt (w_n = sqrt(K/M) when 0)"),
        (
            "damping_max",
            p.adaptive.damping_max.max(p.conventional.damping) * sim.dt / p.conventional.virtual_mass,
            1.0,
            "D_max dt / M",
        ),
        ("heading_gain", p.tracking.heading_gain * sim.dt, 1.0, "k_theta dt"),
    ];
    for (name, value, max, what) in checks {
        if value > max {
            return Err(FieldError::new(
                format!("params.{name}"),
                format!("{what} = {value:.3} with sim.dt = {} must be at most {max}; lower it or the step", sim.dt),
            ));
        }
    }
    if !(sim.duration_s.is_finite() && sim.duration_s > 0.0 && sim.duration_s <= MAX_DURATION_S) {
        return Err(FieldError::new(
            "sim.duration_s",
            format!("{} must be above 0 and at most {MAX_DURATION_S} s", sim.duration_s),
        ));
    }
    if sim.seed > MAX_SEED {
        return Err(FieldError::new("sim.seed", format!("{} is above the largest seed, 2^53 - 1", sim.seed)));
    }
    Ok(())
}

/// How many of each thing, and compare mode's pair.
fn check_counts(f: &ScenarioFile) -> Result<(), FieldError> {
    if f.unknown_obstacles.len() > MAX_UNKNOWN {
        let n = f.unknown_obstacles.len();
        return Err(FieldError::new("unknown_obstacles", format!("{n} boxes, at most {MAX_UNKNOWN}")));
    }
    if f.dynamic_obstacles.len() > MAX_DYNAMIC {
        let n = f.dynamic_obstacles.len();
        return Err(FieldError::new("dynamic_obstacles", format!("{n} obstacles, at most {MAX_DYNAMIC}")));
    }
    if let Some(i) = f.dynamic_obstacles.iter().position(|d| d.waypoints.len() > MAX_WAYPOINTS) {
        return Err(FieldError::new(
            format!("dynamic_obstacles[{i}].waypoints"),
            format!("at most {MAX_WAYPOINTS} points"),
        ));
    }
    if let Some(c) = &f.compare {
        if c.controllers[0] == c.controllers[1] {
            return Err(FieldError::new(
                "compare.controllers",
                format!("both are {}; compare needs two different controllers", c.controllers[0].name()),
            ));
        }
    }
    if f.robots.is_empty() {
        return Err(FieldError::new("robots", "a scenario needs at least one robot"));
    }
    if f.robots.len() > MAX_ROBOTS {
        return Err(FieldError::new("robots", format!("{} robots, at most {MAX_ROBOTS}", f.robots.len())));
    }
    Ok(())
}

/// Every robot's start and goal: finite, a heading of at most
/// [`MAX_HEADING_RAD`], on the map.
fn check_robots(f: &ScenarioFile, g: &Grid) -> Result<(), FieldError> {
    for (i, r) in f.robots.iter().enumerate() {
        if !finite(&r.start) || r.start[2].abs() > MAX_HEADING_RAD {
            return Err(FieldError::new(
                format!("robots[{i}].start"),
                format!("must be three finite numbers [x, y, theta], |theta| <= {MAX_HEADING_RAD} rad"),
            ));
        }
        if !finite(&r.goal) {
            return Err(FieldError::new(format!("robots[{i}].goal"), "must be two finite numbers [x, y]"));
        }
        if !g.contains(DVec2::new(r.start[0], r.start[1])) {
            let problem = format!("({}, {}) is off the map", r.start[0], r.start[1]);
            return Err(FieldError::new(format!("robots[{i}].start"), problem));
        }
        if !g.contains(DVec2::new(r.goal[0], r.goal[1])) {
            let problem = format!("({}, {}) is off the map", r.goal[0], r.goal[1]);
            return Err(FieldError::new(format!("robots[{i}].goal"), problem));
        }
    }
    Ok(())
}

/// Dynamic obstacle `i`: its radius, speed and delay, and a route of finite
/// points within 100 m of the map `g`.
fn check_dynamic(i: usize, d: &DynamicSpec, g: &Grid) -> Result<(), FieldError> {
    let field = |name: &str, problem: String| FieldError::new(format!("dynamic_obstacles[{i}].{name}"), problem);
    if !(d.radius.is_finite() && d.radius > 0.0 && d.radius <= 10.0) {
        return Err(field("radius", format!("{} must be above 0 and at most 10 m", d.radius)));
    }
    if !(d.speed.is_finite() && d.speed >= 0.0 && d.speed <= 10.0) {
        return Err(field("speed", format!("{} must be between 0 and 10 m/s", d.speed)));
    }
    if !(d.start_delay_s.is_finite() && d.start_delay_s >= 0.0) {
        return Err(field("start_delay_s", format!("{} must be 0 or more", d.start_delay_s)));
    }
    if d.waypoints.is_empty() {
        return Err(field("waypoints", "needs at least one point".into()));
    }
    let (o, e) = (g.origin(), g.extent());
    let near_map = |w: &[f64; 2]| {
        finite(w)
            && w[0] >= o.x - 100.0
            && w[0] <= o.x + e.x + 100.0
            && w[1] >= o.y - 100.0
            && w[1] <= o.y + e.y + 100.0
    };
    if !d.waypoints.iter().all(near_map) {
        return Err(field("waypoints", "every point must be two finite numbers within 100 m of the map".into()));
    }
    Ok(())
}
