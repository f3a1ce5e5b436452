//! A scan of many rays evenly round the robot (the crossing yield's own
//! scan, `tracking_rays`), cast for the same hits as [`super::cast`] ray by
//! ray, at a fraction of its cost. Casting 360 rays one by one walks about
//! 60 grid cells (at 2 m and 5 cm cells) and a ring of disc buckets per ray; here
//!
//! - each ray runs through open space in strides as long as the true world's
//!   distance transform allows (sphere tracing: no blocked cell lies nearer
//!   than that lower bound), and walks the grid cell by cell (Amanatides-Woo,
//!   as [`super::cast`] does) only in short pieces near walls;
//! - the discs are gathered once (those whose edge lies within range), and
//!   each is tried only on the rays of its angular window.
//!
//! The rays' directions are the heading turned by precomputed directions, so
//! a range may differ from the ray-by-ray cast in the last bits, and a ray
//! that grazes a disc's edge or runs exactly through a cell's corner may
//! hit where that one misses, or the other way round; otherwise what is hit,
//! and which of equal hits wins (a wall before a disc, the lower index among
//! discs), are the same.

use super::{cast_grid_cell, RayHit, Scan, SensedWorld};
use crate::sim::kinematics::Pose;
use glam::DVec2;

/// Below this lower bound on the distance to the true world, in cells, a
/// ray walks the grid instead of striding.
const STRIDE_MIN_CELLS: f64 = 2.0;
/// How far, in cells, a ray walks the grid before it tries a stride again.
const WALK_CELLS: f64 = 8.0;

/// The buffers of [`cast_round`], kept between calls so that casting allocates nothing once warmed up.
#[derive(Clone, Debug, Default)]
pub struct RoundScratch {
    /// The discs within range: their indices, in increasing order.
    near: Vec<usize>,
    /// Per ray, the nearest disc hit so far: distance and index.
    disc: Vec<(f64, usize)>,
}

/// The unit directions of `angles` relative to a heading of 0, for [`cast_round`].
pub fn round_directions(angles: &[f64]) -> Vec<DVec2> {
    angles.iter().map(|&a| DVec2::from_angle(a)).collect()
}

/// Casts the rays of `rays` (angles evenly spaced all round, counter-clockwise
/// from the first, as [`crate::sim::crossing::tracking_angles`] gives them;
/// their directions from [`round_directions`], one per angle; and the range
/// limits) from `pose`, skipping disc `own`, into `scan`. `clear_at(q)` is a lower bound
/// on the distance from `q` to the true static world (blocked cells and the
/// map's edge), m. The hits are those of [`super::cast`] (see the module).
pub fn cast_round(
    world: &SensedWorld,
    clear_at: impl Fn(DVec2) -> f64,
    own: Option<usize>,
    pose: Pose,
    rays: (&[f64], &[DVec2], (f64, f64)),
    scratch: &mut RoundScratch,
    scan: &mut Scan,
) {
    let (angles, dirs, limits) = rays;
    debug_assert_eq!(angles.len(), dirs.len(), "one direction per angle");
    scan.empty_at(pose);
    scan.angles.extend_from_slice(angles);
    let (o, turn) = (pose.position, DVec2::from_angle(pose.theta));
    let walls = world.walls_within(limits.1);
    let res = world.truth.resolution();
    for &base in dirs {
        let d = turn.rotate(base);
        let grid = if walls { march(world, &clear_at, o, d, limits.1, res) } else { None };
        let (t, hit) = match grid {
            Some((t, (cx, cy))) => (t, if world.known.blocked(cx, cy) { RayHit::Known } else { RayHit::Unknown }),
            None => (f64::INFINITY, RayHit::Nothing),
        };
        scan.ranges.push(t);
        scan.hits.push(hit);
        scan.hit_velocity.push(DVec2::ZERO);
    }
    discs_round(world, own, (o, turn), (angles, dirs, limits.1), scratch, scan);
    for j in 0..scan.ranges.len() {
        if scan.ranges[j] > limits.1 || scan.ranges[j] < limits.0 {
            (scan.ranges[j], scan.hits[j], scan.hit_velocity[j]) = (f64::INFINITY, RayHit::Nothing, DVec2::ZERO);
        }
    }
}

/// The first blocked cell of the true world along unit `d` from `o` within
/// `max`: its distance and cell. Strides through open space by `clear_at`,
/// and walks the grid in pieces of [`WALK_CELLS`] where that is short.
fn march(
    world: &SensedWorld,
    clear_at: &impl Fn(DVec2) -> f64,
    o: DVec2,
    d: DVec2,
    max: f64,
    res: f64,
) -> Option<(f64, (i64, i64))> {
    let mut t = 0.0;
    while t <= max {
        let q = o + d * t;
        let c = clear_at(q);
        if c >= STRIDE_MIN_CELLS * res {
            t += c;
            continue;
        }
        let piece = (WALK_CELLS * res).min(max - t);
        if let Some((s, cell)) = cast_grid_cell(world.truth, q, d, piece) {
            return Some((t + s, cell));
        }
        t += piece;
        if piece <= 0.0 {
            break;
        }
    }
    None
}

/// Lets the discs within `range` of the scan's origin (`o`, heading turned
/// by `turn`) take the rays they meet nearer than the grid: each disc is
/// tried on the rays of its angular window, one ray wider on either side.
fn discs_round(
    world: &SensedWorld,
    own: Option<usize>,
    (o, turn): (DVec2, DVec2),
    (angles, dirs, range): (&[f64], &[DVec2], f64),
    scratch: &mut RoundScratch,
    scan: &mut Scan,
) {
    let n = dirs.len();
    let set = world.discs;
    scratch.near.clear();
    set.least(o, range, 0.0, |i| {
        if Some(i) != own {
            scratch.near.push(i);
        }
        f64::INFINITY
    });
    if scratch.near.is_empty() || n == 0 {
        return;
    }
    scratch.near.sort_unstable();
    scratch.near.dedup();
    scratch.disc.clear();
    scratch.disc.resize(n, (f64::INFINITY, usize::MAX));
    // The rays are evenly spaced all round (see [`cast_round`]).
    let (a0, step) = (angles[0], std::f64::consts::TAU / n as f64);
    let heading = turn.to_angle();
    for &i in &scratch.near {
        let disc = &set.discs[i];
        let rel = disc.center - o;
        let dist = rel.length();
        let rays = if dist <= disc.radius + 1e-9 {
            0..n as i64
        } else {
            let half = libm::asin((disc.radius / dist).min(1.0));
            let bearing = crate::sim::geometry::wrap_angle(rel.to_angle() - heading - a0);
            let lo = libm::floor((bearing - half) / step) as i64 - 1;
            let hi = libm::ceil((bearing + half) / step) as i64 + 1;
            lo..(hi + 1).min(lo + n as i64)
        };
        for k in rays {
            let j = k.rem_euclid(n as i64) as usize;
            if let Some(t) = crate::sim::geometry::ray_disc(o, turn.rotate(dirs[j]), disc.center, disc.radius) {
                if t <= range && t < scratch.disc[j].0 {
                    scratch.disc[j] = (t, i);
                }
            }
        }
    }
    for (j, &(t, i)) in scratch.disc.iter().enumerate() {
        if t < scan.ranges[j] {
            scan.ranges[j] = t;
            scan.hit_velocity[j] = set.discs[i].velocity;
            scan.hits[j] = if i < world.robots { RayHit::Robot } else { RayHit::Moving };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::discs::{Disc, DiscSet};
    use crate::sim::grid::Grid;
    use crate::sim::rng::Rng;

    /// A 6 m room of 5 cm cells with random blocks in it, and random discs.
    fn world(rng: &mut Rng) -> (Grid, Grid, DiscSet) {
        let mut truth = Grid::new(120, 120, 0.05, DVec2::ZERO).expect("a grid");
        for _ in 0..40 {
            let (x, y) = (rng.uniform() * 6.0, rng.uniform() * 6.0);
            let (w, h) = (rng.uniform() * 0.6, rng.uniform() * 0.6);
            truth.fill_box(x, y, x + w, y + h);
        }
        let mut known = truth.clone();
        // Some blocks are unknown: the known map lacks its left half.
        for gy in 0..120 {
            for gx in 0..60 {
                known.set(gx, gy, false);
            }
        }
        let discs = (0..12)
            .map(|_| Disc {
                center: DVec2::new(rng.uniform() * 6.0, rng.uniform() * 6.0),
                radius: 0.05 + rng.uniform() * 0.3,
                velocity: DVec2::new(rng.uniform(), rng.uniform()),
            })
            .collect();
        (truth, known, DiscSet::new(discs))
    }

    #[test]
    fn the_round_cast_hits_what_the_ray_by_ray_cast_hits() {
        let mut rng = Rng::new(11);
        let (mut rays, mut compared) = (0usize, 0usize);
        for _ in 0..6 {
            let (truth, known, discs) = world(&mut rng);
            let transform = truth.distance_transform();
            let clear_at = |q: DVec2| {
                let (cx, cy) = truth.cell_of(q);
                let d = if truth.contains_cell(cx, cy) { transform[cy as usize * 120 + cx as usize] } else { 0.0 };
                truth.edge_distance(q).min(d - std::f64::consts::SQRT_2 * 0.05).max(0.0)
            };
            let sensed = SensedWorld { truth: &truth, known: &known, discs: &discs, robots: 4, clear: 0.0 };
            let mut scratch = RoundScratch::default();
            for k in 0..40 {
                // Mostly the LDS-01's 360 rays, and a few sparse layouts.
                let count = [360.0, 1.0, 2.0, 3.0, 7.0][k % 5];
                let angles = crate::sim::crossing::tracking_angles(count);
                let dirs = round_directions(&angles);
                let pose =
                    Pose { position: DVec2::new(rng.uniform() * 6.0, rng.uniform() * 6.0), theta: rng.uniform() * 7.0 };
                let own = Some(0);
                let (mut slow, mut fast) = (Scan::default(), Scan::default());
                super::super::cast(&sensed, own, pose, (&angles, (0.12, 2.0)), &mut slow);
                cast_round(&sensed, clear_at, own, pose, (&angles, &dirs, (0.12, 2.0)), &mut scratch, &mut fast);
                assert_eq!(slow.angles, fast.angles);
                for j in 0..angles.len() {
                    rays += 1;
                    assert_eq!(slow.hit(j), fast.hit(j), "ray {j} from {pose:?}");
                    let (a, b) = (slow.ranges[j], fast.ranges[j]);
                    assert!(a == b || (a - b).abs() < 1e-9, "ray {j} from {pose:?}: {a} against {b}");
                    assert_eq!(slow.hit_velocity[j], fast.hit_velocity[j]);
                    compared += usize::from(a.is_finite());
                }
            }
        }
        assert!(compared > rays / 4, "a quarter of the rays at least hit something: {compared} of {rays}");
    }
}
