//! The setup checks of a scene: no robot starts overlapping another robot,
//! a wall of the known map (or the map's edge), an unknown box or a moving
//! disc's start, and no two goals closer than two footprints.
//! [`crate::formats::scenario::Scenario::validate`] runs them (the only copy:
//! the editor and the sweep's variants go through it), after every value has
//! been checked on its own. The variants add one rule of their own, here too:
//! no goal within a footprint of an unknown box ([`goals_clear_of_unknown`]).
//!
//! A robot is a disc of `params.footprint_radius` round its position; two
//! discs overlap when their centres are closer than the sum of the radii
//! (touching is allowed). Pairs are found through a sorted bucket index, so a
//! scene of thousands of robots is checked in a few milliseconds.

use crate::error::FieldError;
use crate::formats::scenario::ScenarioFile;
use crate::sim::geometry::point_box_distance;
use crate::sim::grid::Grid;
use glam::DVec2;

/// Metres as written in a message: to the millimetre, without trailing zeros;
/// with more digits when the millimetre would hide a difference from `other`.
fn metres(x: f64, other: f64) -> String {
    let short = |x: f64, d: usize| {
        let s = format!("{x:.d$}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s.is_empty() || s == "-" {
            "0".to_string()
        } else {
            s.to_string()
        }
    };
    if short(x, 3) == short(other, 3) && x != other {
        short(x, 6)
    } else {
        short(x, 3)
    }
}

/// The points of a scene in square buckets of side `cell`, sorted by bucket
/// and then by index: the candidates near a box come out without a pass over
/// every point.
struct Buckets {
    cell: f64,
    keys: Vec<((i64, i64), usize)>,
}

impl Buckets {
    fn new(points: &[DVec2], cell: f64) -> Buckets {
        let mut keys: Vec<_> = points.iter().enumerate().map(|(i, &p)| (Self::key(p, cell), i)).collect();
        keys.sort_unstable();
        Buckets { cell, keys }
    }

    /// The bucket of `p` (saturating far out: a huge coordinate cannot overflow).
    fn key(p: DVec2, cell: f64) -> (i64, i64) {
        (libm::floor(p.x / cell) as i64, libm::floor(p.y / cell) as i64)
    }

    /// Calls `f` with the index of every point whose bucket meets the box
    /// [lo, hi] (a superset of the points inside it), in no fixed order.
    fn near(&self, lo: DVec2, hi: DVec2, mut f: impl FnMut(usize)) {
        let (a, b) = (Self::key(lo, self.cell), Self::key(hi, self.cell));
        let columns = i128::from(b.0) - i128::from(a.0) + 1;
        if columns > self.keys.len() as i128 {
            // A box wider than there are points: look at every point once.
            for &((kx, ky), i) in &self.keys {
                if (a.0..=b.0).contains(&kx) && (a.1..=b.1).contains(&ky) {
                    f(i);
                }
            }
            return;
        }
        for kx in a.0..=b.0 {
            let from = self.keys.partition_point(|&(k, _)| k < (kx, a.1));
            for &((x, y), i) in &self.keys[from..] {
                if x != kx || y > b.1 {
                    break;
                }
                f(i);
            }
        }
    }
}

/// The first pair (i, j), i < j, of `points` closer than `need`, with their
/// distance: the smallest i that has one, and its smallest j.
fn first_close_pair(points: &[DVec2], need: f64) -> Option<(usize, usize, f64)> {
    let index = Buckets::new(points, need);
    let reach = DVec2::splat(need);
    for (i, &p) in points.iter().enumerate() {
        let mut best: Option<(usize, f64)> = None;
        index.near(p - reach, p + reach, |j| {
            let d = p.distance(points[j]);
            if j > i && d < need && best.is_none_or(|(b, _)| j < b) {
                best = Some((j, d));
            }
        });
        if let Some((j, d)) = best {
            return Some((i, j, d));
        }
    }
    None
}

/// The first (robot, box) of `points` against `boxes` with the point less than
/// `reach` from the box, with the distance: smallest robot first, then box.
fn first_near_box(points: &[DVec2], boxes: &[[f64; 4]], reach: f64) -> Option<(usize, usize, f64)> {
    if points.is_empty() || boxes.is_empty() {
        return None;
    }
    let index = Buckets::new(points, 2.0 * reach);
    let mut best: Option<(usize, usize, f64)> = None;
    for (j, b) in boxes.iter().enumerate() {
        let (lo, hi) = (DVec2::new(b[0] - reach, b[1] - reach), DVec2::new(b[2] + reach, b[3] + reach));
        index.near(lo, hi, |i| {
            let d = point_box_distance(points[i], b[0], b[1], b[2], b[3]);
            if d < reach && best.is_none_or(|(bi, bj, _)| (i, j) < (bi, bj)) {
                best = Some((i, j, d));
            }
        });
    }
    best
}

/// Why a robot disc of radius `radius` centred at `p` cannot stand on the
/// known map `g` (None when it can): it overlaps a blocked cell, or crosses the
/// map's edge (which counts as a wall, as it does for the planner, the LiDAR
/// and the clearance). The message follows the robot's field name.
pub fn wall_overlap(g: &Grid, p: DVec2, radius: f64) -> Option<String> {
    let (o, res, border) = (g.origin(), g.resolution(), g.edge_distance(p));
    let (a, b) = (g.cell_of(p - DVec2::splat(radius)), g.cell_of(p + DVec2::splat(radius)));
    let (w, h) = (g.width() as i64, g.height() as i64);
    let mut wall = f64::INFINITY;
    for gy in a.1.max(0)..=b.1.min(h - 1) {
        for gx in a.0.max(0)..=b.0.min(w - 1) {
            if g.blocked(gx, gy) {
                let (x0, y0) = (o.x + gx as f64 * res, o.y + gy as f64 * res);
                wall = wall.min(point_box_distance(p, x0, y0, x0 + res, y0 + res));
            }
        }
    }
    let fp = || format!("the footprint radius is {} m", metres(radius, radius));
    if wall < radius && wall <= border {
        Some(format!(
            "the robot's disc overlaps a wall of the map (its centre is {} m from it; {})",
            metres(wall, radius),
            fp()
        ))
    } else if border < radius {
        Some(format!(
            "the robot's disc crosses the map's edge (its centre is {} m from it; {})",
            metres(border, radius),
            fp()
        ))
    } else {
        None
    }
}

fn goals_of(f: &ScenarioFile) -> Vec<DVec2> {
    f.robots.iter().map(|b| DVec2::new(b.goal[0], b.goal[1])).collect()
}

/// The sweep's variants' extra rule (not the scenario's: a goal on an unknown
/// box is a scene the page may show, one whose robot cannot arrive): no goal
/// within a footprint of an unknown box, so a drawn variant stays fair.
pub fn goals_clear_of_unknown(f: &ScenarioFile) -> Result<(), FieldError> {
    let r = f.params.robot.footprint_radius;
    let boxes: Vec<[f64; 4]> = f.unknown_obstacles.iter().map(|o| o.bbox).collect();
    match first_near_box(&goals_of(f), &boxes, r) {
        Some((i, j, d)) => Err(FieldError::new(format!("robots[{i}].goal"), format!("within a footprint of unknown_obstacles[{j}] ({} m from the box; a robot's disc, radius {} m, cannot stand there)",
            metres(d, r),
            metres(r, r)
        ))),
        None => Ok(()),
    }
}

/// Checks the setup of a scene whose values are each valid: see the module's
/// documentation. The error names the robot's field and what it overlaps,
/// as `robots[3].start: overlaps robots[5].start (0.05 m apart; robot discs need 0.21 m)`.
pub fn check(f: &ScenarioFile, known: &Grid) -> Result<(), FieldError> {
    let r = f.params.robot.footprint_radius;
    let starts: Vec<DVec2> = f.robots.iter().map(|b| DVec2::new(b.start[0], b.start[1])).collect();
    let goals = goals_of(f);
    for (i, &s) in starts.iter().enumerate() {
        if let Some(why) = wall_overlap(known, s, r) {
            return Err(FieldError::new(format!("robots[{i}].start"), why));
        }
    }
    let boxes: Vec<[f64; 4]> = f.unknown_obstacles.iter().map(|o| o.bbox).collect();
    if let Some((i, j, d)) = first_near_box(&starts, &boxes, r) {
        return Err(FieldError::new(
            format!("robots[{i}].start"),
            format!(
                "overlaps unknown_obstacles[{j}] (its centre is {} m from the box; the footprint radius is {} m)",
                metres(d, r),
                metres(r, r)
            ),
        ));
    }
    if let Some(e) = start_on_a_disc(f, &starts) {
        return Err(e);
    }
    let need = 2.0 * r;
    if let Some((i, j, d)) = first_close_pair(&starts, need) {
        return Err(FieldError::new(
            format!("robots[{i}].start"),
            format!(
                "overlaps robots[{j}].start ({} m apart; robot discs need {} m)",
                metres(d, need),
                metres(need, need)
            ),
        ));
    }
    if let Some((i, j, d)) = first_close_pair(&goals, need) {
        return Err(FieldError::new(
            format!("robots[{i}].goal"),
            format!(
                "overlaps robots[{j}].goal ({} m apart; goals need two footprints, {} m)",
                metres(d, need),
                metres(need, need)
            ),
        ));
    }
    Ok(())
}

/// The first robot start (lowest robot, then lowest disc) that overlaps the
/// start of a dynamic obstacle, as the error of [`check`].
fn start_on_a_disc(f: &ScenarioFile, starts: &[DVec2]) -> Option<FieldError> {
    if f.dynamic_obstacles.is_empty() {
        return None;
    }
    let r = f.params.robot.footprint_radius;
    let index = Buckets::new(starts, 2.0 * r);
    let mut best: Option<(usize, usize, f64, f64)> = None;
    for (j, o) in f.dynamic_obstacles.iter().enumerate() {
        let Some(w) = o.waypoints.first() else { continue };
        let (c, need) = (DVec2::new(w[0], w[1]), r + o.radius);
        index.near(c - DVec2::splat(need), c + DVec2::splat(need), |i| {
            let d = starts[i].distance(c);
            if d < need && best.is_none_or(|(bi, bj, ..)| (i, j) < (bi, bj)) {
                best = Some((i, j, d, need));
            }
        });
    }
    let (i, j, d, need) = best?;
    Some(FieldError::new(
        format!("robots[{i}].start"),
        format!(
            "overlaps dynamic_obstacles[{j}]'s start ({} m apart; the robot and the disc need {} m)",
            metres(d, need),
            metres(need, need)
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metres_are_short_and_tell_close_values_apart() {
        assert_eq!(metres(0.05, 0.21), "0.05");
        assert_eq!(metres(0.21, 0.21), "0.21");
        assert_eq!(metres(0.2099, 0.21), "0.2099");
        assert_eq!(metres(0.0, 0.21), "0");
        assert_eq!(metres(2.0, 0.21), "2");
    }

    #[test]
    fn close_pairs_come_out_smallest_first() {
        let p = |x: f64, y: f64| DVec2::new(x, y);
        let pts = [p(0.0, 0.0), p(5.0, 5.0), p(1.0, 0.0), p(5.1, 5.0), p(0.05, 0.0)];
        assert_eq!(first_close_pair(&pts, 0.21).map(|(i, j, _)| (i, j)), Some((0, 4)));
        assert_eq!(first_close_pair(&pts[1..4], 0.21).map(|(i, j, _)| (i, j)), Some((0, 2)));
        assert_eq!(first_close_pair(&pts[..3], 0.21), None);
        // Far out and huge: saturating buckets, no overflow.
        assert_eq!(first_close_pair(&[p(1e300, -1e300), p(-1e300, 1e300)], 0.21), None);
        let boxes = [[10.0, 10.0, 11.0, 11.0], [0.9, -0.05, 0.95, 0.05], [-1e9, -1e9, 1e9, -0.1]];
        assert_eq!(first_near_box(&pts, &boxes, 0.105).map(|(i, j, _)| (i, j)), Some((0, 2)));
        assert_eq!(first_near_box(&pts[1..], &boxes, 0.105).map(|(i, j, _)| (i, j)), Some((1, 1)));
    }

    #[test]
    fn walls_and_the_edge_block_a_disc() {
        let g = Grid::from_rows(&["....", "...#", "...."], 0.1, DVec2::ZERO).unwrap();
        assert_eq!(wall_overlap(&g, DVec2::new(0.15, 0.15), 0.05), None);
        assert!(wall_overlap(&g, DVec2::new(0.25, 0.15), 0.06).unwrap().contains("overlaps a wall"));
        assert!(wall_overlap(&g, DVec2::new(0.03, 0.15), 0.05).unwrap().contains("crosses the map's edge"));
        assert_eq!(wall_overlap(&g, DVec2::new(0.25, 0.15), 0.049), None);
    }
}
