//! Randomised variants of a scene: the unknown boxes moved and resized, the
//! starts, headings and goals jittered, the dynamic obstacles' delay and
//! speed changed, their routes moved sideways and reversed, each drawn from the world's seeded [`Rng`] so that variant
//! k of a scene is the same on every machine, shard and thread count, and is
//! given to every controller (pairing).

use crate::error::FieldError;
use crate::formats::scenario::Scenario;
use crate::sim::rng::Rng;
use crate::sim::world::World;
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// Draws tried for one variant before it is reported invalid.
pub const MAX_DRAWS: u32 = 20;

/// What a variant varies: each field is the half-width of a uniform draw (0: not varied).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Vary {
    /// Each unknown box moved by U(-a, a) m in x and, independently, in y.
    pub obstacle_shift: f64,
    /// Each unknown box's width and height scaled by U(1 - a, 1 + a) about its centre.
    pub obstacle_size: f64,
    /// Each robot's start moved by U(-a, a) m in x and in y.
    pub start: f64,
    /// Each robot's start heading turned by U(-a, a) rad.
    pub heading: f64,
    /// Each robot's goal moved by U(-a, a) m in x and in y.
    pub goal: f64,
    /// Each dynamic obstacle's start delay shifted by U(-a, a) s (at least 0).
    pub delay: f64,
    /// Each dynamic obstacle's speed scaled by U(1 - a, 1 + a).
    pub speed: f64,
    /// Each dynamic obstacle's route moved perpendicular to itself (to the
    /// line from its first to its last waypoint) by U(-a, a) m.
    pub line: f64,
    /// Each dynamic obstacle's route reversed with probability a / 2 (1: a fair coin).
    pub flip: f64,
}

/// One randomisation: its name, what it does, and its largest accepted half-width.
pub struct VaryInfo {
    /// Name on the command line (`--vary NAME=A`) and in a sweep file's `vary`.
    pub name: &'static str,
    /// What it varies, with the unit of A.
    pub what: &'static str,
    /// Largest accepted half-width.
    pub max: f64,
    get: fn(&Vary) -> f64,
    set: fn(&mut Vary, f64),
}

/// Every randomisation, in the order the draws are made.
pub const VARY_TABLE: &[VaryInfo] = &[
    VaryInfo {
        name: "obstacle_shift",
        what: "unknown boxes moved by up to A m in x and in y",
        max: 10.0,
        get: |v| v.obstacle_shift,
        set: |v, a| v.obstacle_shift = a,
    },
    VaryInfo {
        name: "obstacle_size",
        what: "unknown boxes' width and height scaled by 1 +- A",
        max: 0.9,
        get: |v| v.obstacle_size,
        set: |v, a| v.obstacle_size = a,
    },
    VaryInfo {
        name: "start",
        what: "starts moved by up to A m in x and in y",
        max: 10.0,
        get: |v| v.start,
        set: |v, a| v.start = a,
    },
    VaryInfo {
        name: "heading",
        what: "start headings turned by up to A rad",
        max: std::f64::consts::PI,
        get: |v| v.heading,
        set: |v, a| v.heading = a,
    },
    VaryInfo {
        name: "goal",
        what: "goals moved by up to A m in x and in y",
        max: 10.0,
        get: |v| v.goal,
        set: |v, a| v.goal = a,
    },
    VaryInfo {
        name: "delay",
        what: "dynamic obstacles' start delay shifted by up to A s",
        max: 3600.0,
        get: |v| v.delay,
        set: |v, a| v.delay = a,
    },
    VaryInfo {
        name: "speed",
        what: "dynamic obstacles' speed scaled by 1 +- A",
        max: 0.9,
        get: |v| v.speed,
        set: |v, a| v.speed = a,
    },
    VaryInfo {
        name: "line",
        what:
            "dynamic obstacles' routes moved sideways (perpendicular to the first-to-last waypoint line) by up to A m",
        max: 10.0,
        get: |v| v.line,
        set: |v, a| v.line = a,
    },
    VaryInfo {
        name: "flip",
        what: "dynamic obstacles' routes reversed with probability A/2 (1: half of them)",
        max: 1.0,
        get: |v| v.flip,
        set: |v, a| v.flip = a,
    },
];

impl Vary {
    /// Sets one randomisation by name, checking its range.
    pub fn set(&mut self, name: &str, a: f64) -> Result<(), String> {
        let info = VARY_TABLE.iter().find(|i| i.name == name).ok_or_else(|| {
            let names: Vec<&str> = VARY_TABLE.iter().map(|i| i.name).collect();
            format!("vary.{name}: no such randomisation (have: {})", names.join(", "))
        })?;
        (info.set)(self, a);
        self.validate()
    }

    /// Checks every half-width: a finite number from 0 to its maximum.
    pub fn validate(&self) -> Result<(), String> {
        for i in VARY_TABLE {
            let a = (i.get)(self);
            if !(a.is_finite() && (0.0..=i.max).contains(&a)) {
                return Err(format!("vary.{}: {a} must be between 0 and {} ({})", i.name, i.max, i.what));
            }
        }
        Ok(())
    }

    /// True when nothing is varied.
    pub fn is_none(&self) -> bool {
        VARY_TABLE.iter().all(|i| (i.get)(self) == 0.0)
    }

    /// The randomisations in use as `name=A` pairs.
    pub fn describe(&self) -> Vec<String> {
        VARY_TABLE.iter().filter(|i| (i.get)(self) != 0.0).map(|i| format!("{}={}", i.name, (i.get)(self))).collect()
    }
}

/// A variant as drawn: the scene, or why none of the draws was valid.
#[derive(Clone, Debug)]
pub struct Drawn {
    /// Variant number (1, 2, ...; 0 is the scene as written).
    pub k: u32,
    /// The draws it took (1 when the first was valid; [`MAX_DRAWS`] when none was).
    pub draws: u32,
    /// The valid scene, or the reason the last draw was rejected.
    pub scene: Result<Scenario, String>,
}

/// The generator of draw `attempt` of variant `k`: a stream of its own for
/// every (seed, k, attempt), so variants do not depend on one another.
fn stream(variant_seed: u64, k: u32, attempt: u32) -> Rng {
    let a = Rng::new(variant_seed).next_u64();
    let b = Rng::new(a ^ u64::from(k)).next_u64();
    Rng::new(b ^ (u64::from(attempt) << 32))
}

/// Uniform in [-1, 1).
fn signed(r: &mut Rng) -> f64 {
    2.0 * r.uniform() - 1.0
}

/// One draw of `base` varied by `vary`. Every number is drawn whether or not
/// its randomisation is on, so turning one on leaves the others' draws alone.
fn draw_once(base: &Scenario, vary: &Vary, r: &mut Rng) -> Scenario {
    let mut sc = base.clone();
    let f = &mut sc.file;
    for o in &mut f.unknown_obstacles {
        let b = o.bbox;
        let (dx, dy) = (signed(r) * vary.obstacle_shift, signed(r) * vary.obstacle_shift);
        let (sx, sy) = (1.0 + signed(r) * vary.obstacle_size, 1.0 + signed(r) * vary.obstacle_size);
        let (cx, cy) = (0.5 * (b[0] + b[2]) + dx, 0.5 * (b[1] + b[3]) + dy);
        let (hw, hh) = (0.5 * (b[2] - b[0]) * sx, 0.5 * (b[3] - b[1]) * sy);
        o.bbox = [cx - hw, cy - hh, cx + hw, cy + hh];
    }
    for rb in &mut f.robots {
        rb.start[0] += signed(r) * vary.start;
        rb.start[1] += signed(r) * vary.start;
        rb.start[2] += signed(r) * vary.heading;
        rb.goal[0] += signed(r) * vary.goal;
        rb.goal[1] += signed(r) * vary.goal;
    }
    for d in &mut f.dynamic_obstacles {
        d.start_delay_s = (d.start_delay_s + signed(r) * vary.delay).max(0.0);
        d.speed *= 1.0 + signed(r) * vary.speed;
    }
    // Drawn after all the others, so that adding them left the earlier
    // randomisations' draws as they were.
    for d in &mut f.dynamic_obstacles {
        let shift = signed(r) * vary.line;
        let flip = r.uniform() < 0.5 * vary.flip;
        if let Some(side) = route_normal(&d.waypoints) {
            for w in &mut d.waypoints {
                (w[0], w[1]) = (w[0] + side.x * shift, w[1] + side.y * shift);
            }
        }
        if flip {
            d.waypoints.reverse();
        }
    }
    sc
}

/// The unit normal (to the left) of a route's line from its first to its
/// last waypoint, or of its first segment of some length when those two
/// coincide (a closed loop); None for a route that stays at one point.
fn route_normal(waypoints: &[[f64; 2]]) -> Option<DVec2> {
    let at = |w: &[f64; 2]| DVec2::new(w[0], w[1]);
    let first = at(waypoints.first()?);
    let chord = at(waypoints.last()?) - first;
    let along = if chord.length() > 1e-9 {
        chord
    } else {
        waypoints.iter().map(|w| at(w) - first).find(|d| d.length() > 1e-9)?
    };
    let u = along.normalize();
    Some(DVec2::new(-u.y, u.x))
}

/// Why a scene cannot be run as a fair variant (None when it can): the file's
/// own checks, setup included (a start on a wall, an unknown box, a moving
/// disc's start or another robot; a goal on another:
/// [`crate::formats::setup`]), a goal by an unknown box, or a robot that
/// cannot plan.
pub fn invalid_reason(sc: &Scenario) -> Option<FieldError> {
    if let Err(e) = sc.validate().and_then(|()| crate::formats::setup::goals_clear_of_unknown(&sc.file)) {
        return Some(e);
    }
    let world = World::new(&sc.world_spec());
    world.plan_errors().into_iter().next().map(|(i, e)| FieldError::new(format!("robots[{i}]"), e.to_string()))
}

/// Variant `k` (from 1) of `base`: draws until one is valid (see
/// [`invalid_reason`]), at most [`MAX_DRAWS`] times.
pub fn draw(base: &Scenario, vary: &Vary, variant_seed: u64, k: u32) -> Drawn {
    let mut last = String::new();
    for attempt in 0..MAX_DRAWS {
        let sc = draw_once(base, vary, &mut stream(variant_seed, k, attempt));
        match invalid_reason(&sc) {
            None => return Drawn { k, draws: attempt + 1, scene: Ok(sc) },
            Some(e) => last = e.to_string(),
        }
    }
    Drawn { k, draws: MAX_DRAWS, scene: Err(format!("no valid draw in {MAX_DRAWS}: the last was rejected: {last}")) }
}

/// The scene as written, as variant 0 (checked like a drawn one).
pub fn as_written(base: &Scenario) -> Drawn {
    Drawn { k: 0, draws: 1, scene: invalid_reason(base).map_or_else(|| Ok(base.clone()), |e| Err(e.to_string())) }
}

#[cfg(test)]
mod tests {
    use super::route_normal;

    #[test]
    fn a_route_moves_square_to_its_line_or_its_first_leg() {
        let n = route_normal(&[[0.0, 0.0], [2.0, 0.0], [4.0, 0.0]]).unwrap();
        assert!((n.x - 0.0).abs() < 1e-12 && (n.y - 1.0).abs() < 1e-12, "left of +x is +y: {n:?}");
        // A closed loop (last = first): its first leg of some length.
        let n = route_normal(&[[1.0, 1.0], [1.0, 1.0], [1.0, 3.0], [1.0, 1.0]]).unwrap();
        assert!((n.x + 1.0).abs() < 1e-12 && n.y.abs() < 1e-12, "left of +y is -x: {n:?}");
        assert_eq!(route_normal(&[[2.0, 2.0]]), None, "a route that stays put is not moved");
        assert_eq!(route_normal(&[]), None);
    }
}
