//! Stalls resolved (beyond the paper, `stall_time`): a robot that has hardly
//! moved for a while, with something the planner did not know inside its
//! security zone, replans around what its LiDAR sees, on a copy of the
//! inflated known map, as Nav2's recoveries clear and re-plan a blocked path.
//! Every controller gets the same rule; with `stall_time` = 0 nothing here runs.

use super::World;
use crate::sim::grid::{BitGrid, Grid};
use crate::sim::lidar::Hit;
use crate::sim::params::PlannerKind;
use crate::sim::world::maps::{plan_path, Planner};
use glam::DVec2;

/// Net displacement below which a robot is not making progress, m.
pub const STALL_DISTANCE: f64 = 0.1;
/// How many sensed points of unknown static obstacles a robot remembers for its replans.
pub const REMEMBERED_POINTS: usize = 256;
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
    /// Where the next remembered point goes once the ring is full.
    next: usize,
}

impl StallWatch {
    /// A watch started at `anchor` at time 0; `remember` reserves the ring
    /// (so that a running world does not allocate for it).
    pub fn new(anchor: DVec2, remember: bool) -> Self {
        let seen = Vec::with_capacity(if remember { REMEMBERED_POINTS } else { 0 });
        StallWatch { since: 0.0, anchor, stalled: false, stalls: 0, replans: 0, seen, next: 0 }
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
    /// Resolves stalls at the end of a step (after [`World::evaluate`]).
    pub(super) fn resolve_stalls(&mut self) {
        let stall_time = self.params.beyond_paper.stall_time;
        if stall_time <= 0.0 {
            return;
        }
        let World { params: p, maps, robots, scratch, time, .. } = self;
        let (t, zone) = (*time, p.sensing.security_zone);
        let inflation = p.inflation_radius();
        let fp = p.robot.footprint_radius;
        let envelope = p.sensing.sensing_envelope;
        for (r, _) in robots.iter_mut().zip(&scratch.active).filter(|(r, &a)| a && !r.reached) {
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
            // While it waits, the robot remembers where its rays meet unknown
            // obstacles (once a cell), placed from the pose it sensed from.
            let cell = maps.inflated.resolution();
            for j in 0..r.scan.ranges.len() {
                if r.scan.ranges[j] < envelope && r.scan.hit(j) == Hit::Unknown {
                    w.remember(r.scan.hit_point(j), cell);
                }
            }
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
            // The known map, inflated, with what the robot has seen stamped
            // in: a robot as its whole disc (the fleet's footprint is known)
            // grown by the inflation; unknown obstacles as the remembered
            // points and the surfaces between adjacent rays, grown by it;
            // anything else as the hit point grown by it.
            let rp = &mut scratch.replanner;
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
                    if map.contains_cell(gx, gy)
                        && !known.blocked(gx, gy)
                        && map.cell_center(gx, gy).distance(pos) <= inflation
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
                if !(d < zone && hit.is_unforeseen()) {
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
            if let Ok(path) = plan_path(&mut rp.planner, p.planner, (map, &rp.bits), pos, r.goal) {
                r.path = Some(path);
                r.reference = crate::sim::path::Reference::new();
                // The cross-track error now counts from the new path: an
                // excursion under way ends here, unmeasured.
                r.metrics.path_replaced();
                w.replans += 1;
            }
        }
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
