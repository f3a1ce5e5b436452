//! Replanning round what a robot has seen (beyond the paper: the stall
//! replans of `stall_time` and the progress watch's of `progress_time`): a
//! copy of the inflated known map with the robot's sightings stamped in.
//! The copy and its bit lines are kept: a replan stamps its cells in, plans,
//! and flips them back, so that no replan copies or rebuilds the whole map.

use super::maps::{plan_path, Planner, StaticMaps};
use super::Robot;
use crate::sim::grid::{BitGrid, Grid};
use crate::sim::lidar::RayHit;
use crate::sim::params::Params;
use glam::DVec2;

/// Adjacent rays' hits on unknown obstacles closer than this are taken as one surface, m.
const SAME_SURFACE: f64 = 0.6;

/// The buffers a replan reuses: a copy of the inflated known map and its
/// bit lines (for Jump Point Search), equal to the world's between replans
/// (a world's maps never change), the cells a replan flipped on them, and the planner.
#[derive(Default)]
pub(super) struct Replanner {
    copy: Option<(Grid, BitGrid)>,
    flipped: Vec<(usize, usize)>,
    planner: Planner,
}

/// The map copy and its bit lines while a replan stamps them, with the cells it flipped.
struct Sheet<'a> {
    map: &'a mut Grid,
    bits: &'a mut BitGrid,
    flipped: &'a mut Vec<(usize, usize)>,
}

impl Sheet<'_> {
    /// Sets cell (gx, gy) blocked or free, on the map and its bit lines, if it is on the map.
    fn set(&mut self, gx: i64, gy: i64, blocked: bool) {
        if self.map.contains_cell(gx, gy) && self.map.blocked(gx, gy) != blocked {
            self.map.set(gx, gy, blocked);
            let (x, y) = (gx as usize, gy as usize);
            self.bits.set_free(x, y, !blocked);
            self.flipped.push((x, y));
        }
    }

    /// Flips every cell flipped back: the map and its lines are the inflated map's again.
    fn restore(&mut self) {
        for (x, y) in self.flipped.drain(..) {
            let blocked = self.map.blocked(x as i64, y as i64);
            self.map.set(x as i64, y as i64, !blocked);
            self.bits.set_free(x, y, blocked);
        }
    }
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

/// Replans robot `r`'s path from where it stands round what it has seen, on
/// a copy of the inflated known map (`movers`: with the robots and moving
/// things in its security zone; else only the unknown obstacles it has
/// seen); true when a path was found (it then replaces the robot's path, at time `t`).
pub(super) fn replan(p: &Params, maps: &StaticMaps, rp: &mut Replanner, r: &mut Robot, movers: bool, t: f64) -> bool {
    let pos = r.pose.position;
    // The known map, inflated, with what the robot has seen stamped
    // in: a robot as its whole disc (the fleet's footprint is known)
    // grown by the inflation; unknown obstacles as the remembered
    // points and the surfaces between adjacent rays, grown by it;
    // anything else as the hit point grown by it.
    // Bit lines of its own, made once: never a table of jumps (JPS+) that the stamps would outdate.
    let (map, bits) = rp.copy.get_or_insert_with(|| (maps.inflated.clone(), BitGrid::new(&maps.inflated)));
    let mut sheet = Sheet { map, bits, flipped: &mut rp.flipped };
    clear_start(&mut sheet, &maps.known, pos, p.inflation_radius());
    stamp_seen(p, &mut sheet, r, movers);
    let planned = plan_path(&mut rp.planner, p.planner, (&*sheet.map, &*sheet.bits), pos, r.goal);
    sheet.restore();
    match planned {
        Ok(path) => {
            r.path = Some(path);
            r.stall.replanned_at = t;
            // A hold aside (`passage_aside`) was worked out on the old path.
            r.stall.yield_aside = DVec2::ZERO;
            r.reference = crate::sim::path::Reference::new();
            // The cross-track error now counts from the new path: an
            // excursion under way ends here, unmeasured.
            r.metrics.path_replaced();
            true
        }
        Err(_) => false,
    }
}

/// The robot's own place at `pos` is free whatever the inflation says there
/// (it may have been pushed into the band): clears the cells of `map` within
/// `inflation` of it that are free on the `known` map, so that the plan can start.
fn clear_start(sheet: &mut Sheet, known: &Grid, pos: DVec2, inflation: f64) {
    let map = &sheet.map;
    let (lo, hi) = (map.cell_of(pos - DVec2::splat(inflation)), map.cell_of(pos + DVec2::splat(inflation)));
    for gy in lo.1..=hi.1 {
        for gx in lo.0..=hi.0 {
            if !known.blocked(gx, gy) && sheet.map.cell_center(gx, gy).distance(pos) <= inflation {
                sheet.set(gx, gy, false);
            }
        }
    }
}

/// Stamps into `map` what robot `r` has seen (see [`replan`]), never over
/// the robot itself: its remembered points, its scan's unknown surfaces and,
/// inside its security zone, what is unforeseen (with `movers`; else only
/// the unknown obstacles).
fn stamp_seen(p: &Params, map: &mut Sheet, r: &Robot, movers: bool) {
    let zone = p.sensing.security_zone;
    let inflation = p.inflation_radius();
    let fp = p.robot.footprint_radius;
    let envelope = p.sensing.sensing_envelope;
    let pos = r.pose.position;
    let res = map.map.resolution();
    let clip = |c: DVec2, r: f64| r.min(c.distance(pos) - res);
    for &q in &r.stall.seen {
        stamp_disc(map, q, clip(q, inflation));
    }
    let mut previous: Option<DVec2> = None;
    let origin = r.scan.pose;
    for (j, (&a, &d)) in r.scan.angles.iter().zip(&r.scan.ranges).enumerate() {
        let hit = r.scan.hit(j);
        let q = r.scan.hit_point(j);
        if hit == RayHit::Unknown && d < envelope {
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
        if !(d < zone && hit.is_unforeseen()) || (!movers && hit != RayHit::Unknown) {
            continue;
        }
        let dir = DVec2::from_angle(origin.theta + a);
        let (centre, radius) = match hit {
            RayHit::Robot => (origin.position + dir * (d + fp), fp + inflation),
            _ => (q, inflation),
        };
        // Never over the robot itself: the plan starts where it stands.
        stamp_disc(map, centre, clip(centre, radius));
        if hit == RayHit::Robot {
            // Pass other robots on the right (the roundabout rule of
            // Pallottino et al., IEEE T-RO 23(6), 2007): the gap on
            // the blocker's far side from our right is closed.
            let left = centre + dir.perp() * (2.0 * fp + inflation);
            stamp_disc(map, left, clip(left, radius));
        }
    }
}

/// Blocks every cell whose centre lies within `radius` of `c`.
fn stamp_disc(sheet: &mut Sheet, c: DVec2, radius: f64) {
    if radius.is_nan() || radius <= 0.0 {
        return;
    }
    let g = &sheet.map;
    let res = g.resolution();
    let (lo, hi) = (g.cell_of(c - DVec2::splat(radius)), g.cell_of(c + DVec2::splat(radius)));
    for gy in lo.1..=hi.1 {
        for gx in lo.0..=hi.0 {
            if sheet.map.cell_center(gx, gy).distance(c) <= radius + 1e-9 * res {
                sheet.set(gx, gy, true);
            }
        }
    }
}
