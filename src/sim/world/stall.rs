//! Stalls resolved (beyond the paper, `stall_time`): a robot that has hardly
//! moved for a while, with something the planner did not know inside its
//! security zone, replans around what its LiDAR sees, on a copy of the
//! inflated known map, as Nav2's recoveries clear and re-plan a blocked path.
//! Every controller gets the same rule; with `stall_time` = 0 nothing here runs.

use super::maps::StaticMaps;
use super::{Robot, World};
use crate::sim::grid::{BitGrid, Grid};
use crate::sim::lidar::Hit;
use crate::sim::params::Params;
use crate::sim::params::PlannerKind;
use crate::sim::world::maps::{plan_path, Planner};
use glam::DVec2;

/// Net displacement below which a robot is not making progress, m.
pub const STALL_DISTANCE: f64 = 0.1;
/// How many sensed points of unknown static obstacles a robot remembers for its replans.
pub const REMEMBERED_POINTS: usize = 256;
/// Two robots meet head-on for the right of way when their paths' directions
/// where they stand make a cosine below minus this (more than about 120 degrees apart).
const HEAD_ON: f64 = 0.5;
/// Adjacent rays' hits on unknown obstacles closer than this are taken as one surface, m.
const SAME_SURFACE: f64 = 0.6;

/// A robot's watch for stalls: where it stood when the watch last restarted,
/// and the points of unknown static obstacles its scans have met (a ring of
/// the latest [`REMEMBERED_POINTS`]), which its replans keep clear of.
#[derive(Clone, Debug, PartialEq)]
pub struct StallWatch {
    /// Time the watch restarted, s.
    pub since: f64,
    /// Position then.
    pub anchor: DVec2,
    /// True while the robot waits stalled: from half the stall time without
    /// progress, blocked by something unforeseen, until it has moved again.
    pub stalled: bool,
    /// Stalls detected so far (each tries a replan).
    pub stalls: u32,
    /// Replans that found a path.
    pub replans: u32,
    /// Remembered points of unknown static obstacles.
    pub seen: Vec<DVec2>,
    /// The least path length left to the goal so far, m (the progress watch of `progress_time`).
    pub best_left: f64,
    /// When the path length left last fell by [`STALL_DISTANCE`], s.
    pub progress_since: f64,
    /// When the progress watch last replanned, s.
    pub progress_replanned: f64,
    /// Replans of the progress watch: no progress along the path, or far off it.
    pub progress_replans: u32,
    /// The robot gives way until this time, s (`yield_time`).
    pub yield_until: f64,
    /// The arc length its reference point is held at while it gives way, m.
    pub yield_at: f64,
    /// Times it gave way.
    pub yields: u32,
    /// When it last replanned (either watch), s.
    pub replanned_at: f64,
    /// Where the next remembered point goes once the ring is full.
    next: usize,
}

impl StallWatch {
    /// A watch started at `anchor` at time 0; `remember` reserves the ring
    /// (so that a running world does not allocate for it).
    pub fn new(anchor: DVec2, remember: bool) -> Self {
        let seen = Vec::with_capacity(if remember { REMEMBERED_POINTS } else { 0 });
        StallWatch {
            since: 0.0,
            anchor,
            stalled: false,
            stalls: 0,
            replans: 0,
            seen,
            best_left: f64::INFINITY,
            progress_since: 0.0,
            progress_replanned: f64::NEG_INFINITY,
            progress_replans: 0,
            yield_until: f64::NEG_INFINITY,
            yield_at: 0.0,
            yields: 0,
            replanned_at: f64::NEG_INFINITY,
            next: 0,
        }
    }

    fn remember(&mut self, p: DVec2, cell: f64) {
        if self.seen.iter().any(|q| q.distance_squared(p) < cell * cell) {
            return;
        }
        if self.seen.len() < REMEMBERED_POINTS {
            self.seen.push(p);
        } else {
            self.seen[self.next] = p;
            self.next = (self.next + 1) % REMEMBERED_POINTS;
        }
    }
}

/// What the layer beyond the paper is doing with a robot now (for the page's
/// markers and legend; it changes nothing).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LayerState {
    /// Nothing: the robot follows its path, or is at its goal.
    Following,
    /// No progress for half the progress watch's time, or stalled: it waits.
    Waiting,
    /// It replanned within the last two seconds.
    Replanning,
    /// It gives way: to a robot (the right of way: its reference point is held back),
    /// or to a moving thing (the crossing yield).
    Yielding,
}

impl LayerState {
    /// The name the page shows.
    pub fn name(self) -> &'static str {
        match self {
            LayerState::Following => "following",
            LayerState::Waiting => "waiting",
            LayerState::Replanning => "replanning",
            LayerState::Yielding => "yielding",
        }
    }
}

impl Robot {
    /// What the layer beyond the paper is doing with this robot at time `t`.
    pub fn layer_state(&self, p: &Params, t: f64) -> LayerState {
        let w = &self.stall;
        if self.reached || self.path.is_none() {
            LayerState::Following
        } else if w.yield_until > t || self.yielding {
            LayerState::Yielding
        } else if t - w.replanned_at < 2.0 {
            LayerState::Replanning
        } else if w.stalled
            || (p.beyond_paper.progress_time > 0.0 && t - w.progress_since >= 0.5 * p.beyond_paper.progress_time)
        {
            LayerState::Waiting
        } else {
            LayerState::Following
        }
    }
}

/// The buffers a replan reuses: the map copy with the blockers stamped in,
/// its bit lines (for Jump Point Search), and the planner.
#[derive(Default)]
pub(super) struct Replanner {
    map: Option<Grid>,
    bits: BitGrid,
    planner: Planner,
}

/// Scratch only: a cloned world starts with empty buffers.
impl Clone for Replanner {
    fn clone(&self) -> Self {
        Replanner::default()
    }
}

impl std::fmt::Debug for Replanner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Replanner").finish_non_exhaustive()
    }
}

impl World {
    /// Resolves stalls at the end of a step (after [`World::evaluate`]):
    /// the stall replans of `stall_time`, then the progress watch of `progress_time`.
    pub(super) fn resolve_stalls(&mut self) {
        if self.params.beyond_paper.yield_time > 0.0 && self.params.beyond_paper.share_state > 0.0 {
            self.give_way();
        }
        let stall_time = self.params.beyond_paper.stall_time;
        let progress_time = self.params.beyond_paper.progress_time;
        if stall_time <= 0.0 && progress_time <= 0.0 {
            return;
        }
        let World { params: p, maps, robots, scratch, time, .. } = self;
        let (t, zone) = (*time, p.sensing.security_zone);
        let envelope = p.sensing.sensing_envelope;
        for (r, _) in robots.iter_mut().zip(&scratch.active).filter(|(r, &a)| a && !r.reached) {
            if progress_time > 0.0 {
                if t - r.stall.progress_since >= 0.5 * progress_time {
                    // Without progress, the robot remembers the unknown obstacles it sees
                    // (as the stall watch does), so that its replans keep clear of them.
                    remember_unknown(r, maps.inflated.resolution(), envelope);
                }
                if let Some(why) = watch_progress(p, r, t) {
                    replan(p, maps, &mut scratch.replanner, r, why == Why::NoProgress, t);
                }
            }
            if stall_time <= 0.0 {
                continue;
            }
            let pos = r.pose.position;
            let w = &mut r.stall;
            // Ground the crossing yield made (beyond the paper) is not progress:
            // while it yields, the watch moves its anchor along without restarting.
            if r.yielding {
                w.anchor = pos;
                continue;
            }
            if pos.distance(w.anchor) > STALL_DISTANCE {
                (w.since, w.anchor, w.stalled) = (t, pos, false);
                continue;
            }
            let waited = t - w.since;
            if waited < 0.5 * stall_time {
                continue;
            }
            remember_unknown(r, maps.inflated.resolution(), envelope);
            let w = &mut r.stall;
            let blocked = r.scan.unforeseen_within(zone);
            // Half-way through, a blocked robot shows as stalled (it waits;
            // the page rings it), until it has moved again.
            w.stalled |= blocked;
            if waited < stall_time {
                continue;
            }
            (w.since, w.anchor) = (t, pos);
            if !blocked {
                continue;
            }
            w.stalls += 1;
            if replan(p, maps, &mut scratch.replanner, r, true, t) {
                r.stall.replans += 1;
            }
        }
    }
}

impl World {
    /// The right of way (beyond the paper, `yield_time`; needs `share_state`):
    /// a robot without progress for `yield_time` whose nearest robot, within
    /// the security zone, is not at its goal and meets it head-on (their
    /// paths run against each other where they stand) compares their broadcast
    /// priorities: the one without progress for longer goes first, the
    /// lower index on a tie (the waiting-time priorities of PIBT, Okumura et
    /// al., Artificial Intelligence 2022). The other gives way: its reference
    /// point is held `yield_distance` back along its path for as long as it
    /// takes to drive there at the reference speed, and `yield_time` more,
    /// so that it backs out of a door or a gap; a robot that gives way into
    /// another one that has made no progress makes that one give way in turn
    /// once its own time comes (the backing out cascades).
    fn give_way(&mut self) {
        let World { params: p, robots, scratch, time, .. } = self;
        let (t, b, fp) = (*time, &p.beyond_paper, p.robot.footprint_radius);
        let zone = p.sensing.security_zone;
        let n = robots.len();
        scratch.yielders.clear();
        let waited = |r: &Robot| t - r.stall.progress_since;
        for (i, r) in robots.iter().enumerate() {
            if !scratch.active[i] || r.reached || r.stall.yield_until > t || waited(r) < b.yield_time {
                continue;
            }
            let pos = r.pose.position;
            let mut nearest = (f64::INFINITY, usize::MAX);
            scratch.bodies.least(pos, zone, fp, |j| {
                let d = if j == i || j >= n {
                    f64::INFINITY
                } else {
                    pos.distance(scratch.bodies.discs[j].center) - 2.0 * fp
                };
                if d < nearest.0 {
                    nearest = (d, j);
                }
                d
            });
            let (d, j) = nearest;
            if d >= zone || robots[j].reached {
                continue;
            }
            // Only robots that meet head-on (their paths run against each other where they
            // stand) settle the right of way: in a crowd going one way nobody backs out.
            let heading = |k: usize| {
                let q = &robots[k];
                q.path.as_ref().map_or(DVec2::ZERO, |path| path.tangent_at(q.reference.s_robot))
            };
            if heading(i).dot(heading(j)) > -HEAD_ON {
                continue;
            }
            let (mine, theirs) = (waited(r), if scratch.active[j] { waited(&robots[j]) } else { 0.0 });
            if theirs > mine || (theirs == mine && j < i) {
                scratch.yielders.push(i);
            }
        }
        for &i in &scratch.yielders {
            let r = &mut robots[i];
            let w = &mut r.stall;
            // Long enough to drive back there at the reference speed, then to wait `yield_time`.
            let hold = b.yield_time + b.yield_distance / p.tracking.nominal_speed.max(1e-3);
            (w.yield_until, w.yield_at) = (t + hold, (r.reference.s_robot - b.yield_distance).max(0.0));
            (w.progress_since, w.best_left) = (t + hold, f64::INFINITY);
            w.yields += 1;
        }
    }
}

/// While it waits, a robot remembers where its rays meet unknown obstacles
/// (once a `cell`, within the sensing `envelope`), placed from the pose it sensed from.
fn remember_unknown(r: &mut Robot, cell: f64, envelope: f64) {
    for j in 0..r.scan.ranges.len() {
        if r.scan.ranges[j] < envelope && r.scan.hit(j) == Hit::Unknown {
            r.stall.remember(r.scan.hit_point(j), cell);
        }
    }
}

/// Why the progress watch replans.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Why {
    /// No progress along the path for `progress_time`.
    NoProgress,
    /// Farther than `off_path_replan` from the path.
    OffPath,
}

/// The progress watch (beyond the paper, `progress_time`): why robot `r`
/// should replan now, at time `t`, if it should: the path length left to its goal has
/// not fallen by [`STALL_DISTANCE`] for `progress_time`, whatever holds it
/// (robots, moving things, walls known or not, its own turning or
/// dithering), or it is farther than `off_path_replan` from its path with no
/// progress for a third of `progress_time`, at most once every half `progress_time`.
fn watch_progress(p: &Params, r: &mut Robot, t: f64) -> Option<Why> {
    let path = r.path.as_ref()?;
    let b = &p.beyond_paper;
    let w = &mut r.stall;
    let left = path.length() - r.reference.s_robot;
    if left < w.best_left - STALL_DISTANCE {
        (w.best_left, w.progress_since) = (left, t);
    }
    let stuck = t - w.progress_since >= b.progress_time;
    // Far off the path and not getting closer to the goal for a third of the
    // watch's time (a robot pushed aside in a crowd that still makes way does not replan).
    let off = b.off_path_replan > 0.0
        && r.ref_state.cross_track.abs() > b.off_path_replan
        && t - w.progress_since >= b.progress_time / 3.0
        && t - w.progress_replanned >= 0.5 * b.progress_time;
    if !(stuck || off) {
        return None;
    }
    (w.progress_since, w.progress_replanned, w.best_left) = (t, t, f64::INFINITY);
    w.progress_replans += 1;
    Some(if stuck { Why::NoProgress } else { Why::OffPath })
}

/// Replans robot `r`'s path from where it stands round what it has seen, on
/// a copy of the inflated known map (`movers`: with the robots and moving
/// things in its security zone; else only the unknown obstacles it has
/// seen); true when a path was found (it then replaces the robot's path, at time `t`).
fn replan(p: &Params, maps: &StaticMaps, rp: &mut Replanner, r: &mut Robot, movers: bool, t: f64) -> bool {
    let zone = p.sensing.security_zone;
    let inflation = p.inflation_radius();
    let fp = p.robot.footprint_radius;
    let envelope = p.sensing.sensing_envelope;
    let pos = r.pose.position;
    let w = &r.stall;
    // The known map, inflated, with what the robot has seen stamped
    // in: a robot as its whole disc (the fleet's footprint is known)
    // grown by the inflation; unknown obstacles as the remembered
    // points and the surfaces between adjacent rays, grown by it;
    // anything else as the hit point grown by it.
    let map = match &mut rp.map {
        Some(m) => {
            m.copy_from(&maps.inflated);
            m
        }
        slot => slot.insert(maps.inflated.clone()),
    };
    let res = map.resolution();
    // The robot's own place is free whatever the inflation says
    // there (it may have been pushed into the band): clear the
    // cells round it that are free on the known map, so that the
    // plan can start.
    let known = &maps.known;
    let (lo, hi) = (map.cell_of(pos - DVec2::splat(inflation)), map.cell_of(pos + DVec2::splat(inflation)));
    for gy in lo.1..=hi.1 {
        for gx in lo.0..=hi.0 {
            if map.contains_cell(gx, gy) && !known.blocked(gx, gy) && map.cell_center(gx, gy).distance(pos) <= inflation
            {
                map.set(gx, gy, false);
            }
        }
    }
    let clip = |c: DVec2, r: f64| r.min(c.distance(pos) - res);
    for &q in &w.seen {
        stamp_disc(map, q, clip(q, inflation));
    }
    let mut previous: Option<DVec2> = None;
    let origin = r.scan.pose;
    for (j, (&a, &d)) in r.scan.angles.iter().zip(&r.scan.ranges).enumerate() {
        let hit = r.scan.hit(j);
        let q = r.scan.hit_point(j);
        if hit == Hit::Unknown && d < envelope {
            if let Some(q0) = previous.filter(|q0| q0.distance(q) < SAME_SURFACE) {
                let n = libm::ceil(q0.distance(q) / res) as i64;
                for k in 1..n {
                    let c = q0 + (q - q0) * (k as f64 / n as f64);
                    stamp_disc(map, c, clip(c, inflation));
                }
            }
            previous = Some(q);
        } else {
            previous = None;
        }
        if !(d < zone && hit.is_unforeseen()) || (!movers && hit != Hit::Unknown) {
            continue;
        }
        let dir = DVec2::from_angle(origin.theta + a);
        let (centre, radius) = match hit {
            Hit::Robot => (origin.position + dir * (d + fp), fp + inflation),
            _ => (q, inflation),
        };
        // Never over the robot itself: the plan starts where it stands.
        stamp_disc(map, centre, clip(centre, radius));
        if hit == Hit::Robot {
            // Pass other robots on the right (the roundabout rule of
            // Pallottino et al., IEEE T-RO 23(6), 2007): the gap on
            // the blocker's far side from our right is closed.
            let left = centre + dir.perp() * (2.0 * fp + inflation);
            stamp_disc(map, left, clip(left, radius));
        }
    }
    if p.planner == PlannerKind::Jps {
        rp.bits.refill(map);
    }
    match plan_path(&mut rp.planner, p.planner, (map, &rp.bits), pos, r.goal) {
        Ok(path) => {
            r.path = Some(path);
            r.stall.replanned_at = t;
            r.reference = crate::sim::path::Reference::new();
            // The cross-track error now counts from the new path: an
            // excursion under way ends here, unmeasured.
            r.metrics.path_replaced();
            true
        }
        Err(_) => false,
    }
}

/// Blocks every cell whose centre lies within `radius` of `c`.
fn stamp_disc(g: &mut Grid, c: DVec2, radius: f64) {
    if radius.is_nan() || radius <= 0.0 {
        return;
    }
    let res = g.resolution();
    let (lo, hi) = (g.cell_of(c - DVec2::splat(radius)), g.cell_of(c + DVec2::splat(radius)));
    for gy in lo.1..=hi.1 {
        for gx in lo.0..=hi.0 {
            if g.contains_cell(gx, gy) && g.cell_center(gx, gy).distance(c) <= radius + 1e-9 * res {
                g.set(gx, gy, true);
            }
        }
    }
}
