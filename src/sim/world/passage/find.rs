//! Where a robot's path runs through a passage: the stretches where the
//! free width across it on the known map is under `passage_width`.

use crate::sim::grid::Grid;
use crate::sim::path::Path;
use glam::DVec2;

/// A narrow stretch of a robot's path.
#[derive(Clone, Debug, PartialEq)]
pub struct Passage {
    /// Where it begins and ends along the path, m.
    pub s: (f64, f64),
    /// Its bounding box, grown by half the passage width: two robots' passages are
    /// the same passage when their boxes meet (their paths may cross a door at
    /// different places across it).
    pub bounds: (DVec2, DVec2),
    /// Which way the robot goes through it (unit vector from its entry to its exit).
    pub dir: DVec2,
}

/// True when the free width across `path` at arc length `s` on `known` is
/// under `width`: the free distances to the two sides along the path's normal,
/// sampled every `step`, sum to less than `width`. The second side is sampled
/// only while the sum stays under `width`: the result is the one of sampling both to `width`.
/// `room` bounds the distance to the blocked cells from below (see
/// [`find_passages_far`]): the probes nearer than it to a free probe are free, unlooked-at.
fn narrow_at(known: &Grid, path: &Path, (s, step, width): (f64, f64, f64), room: &impl Fn(DVec2) -> f64) -> bool {
    let p = path.point_at(s);
    let n = path.tangent_at(s).perp();
    let free = |q: DVec2| {
        let (gx, gy) = known.cell_of(q);
        known.contains_cell(gx, gy) && !known.blocked(gx, gy)
    };
    // Each side's probes go on while `under(d)`; a probe is looked at only past the
    // room of the last one looked at (a hair kept for rounding).
    let side = |dir: DVec2, under: &dyn Fn(f64) -> bool| {
        let (mut d, mut looked, mut clear) = (0.0, 0.0, f64::NEG_INFINITY);
        while under(d) {
            let ahead = d + step;
            if ahead - looked >= clear {
                let q = p + dir * ahead;
                if !free(q) {
                    break;
                }
                (looked, clear) = (ahead, room_there(known, q, room) * (1.0 - 1e-9));
            }
            d += step;
        }
        d
    };
    let first = side(n, &|d| d < width);
    // Past the step where `first + d` reaches `width`, the sum is not under it.
    first < width && first + side(-n, &|d| first + d < width) < width
}

/// A lower bound on the distance from `p` to every blocked cell of `known`
/// and to its edge, given `room`'s bound for the blocked cells (a probe off the map is not free).
fn room_there(known: &Grid, p: DVec2, room: &impl Fn(DVec2) -> f64) -> f64 {
    known.edge_distance(p).min(room(p))
}

/// The stretches of `path` where the free width across it on `known` is under
/// `width`, each grown by `pad` at both ends (a footprint: the robot's body
/// reaches that far), merged where they meet; their boxes are grown by half of `width`.
///
/// ```
/// use avi_playground::sim::grid::Grid;
/// use avi_playground::sim::path::Path;
/// use avi_playground::sim::world::find_passages;
/// use glam::DVec2;
///
/// // A room of 4 m x 2 m, 5 cm cells, with a wall at x = 2 m and a 0.5 m door in it.
/// let mut g = Grid::new(80, 40, 0.05, DVec2::ZERO).unwrap();
/// g.fill_box(1.95, 0.0, 2.05, 0.75);
/// g.fill_box(1.95, 1.25, 2.05, 2.0);
/// let path = Path::new(vec![DVec2::new(0.5, 1.0), DVec2::new(3.5, 1.0)]);
/// let found = find_passages(&g, &path, 0.9, 0.1);
/// assert_eq!(found.len(), 1, "the door");
/// let (s0, s1) = found[0].s;
/// assert!(s0 > 1.2 && s0 < 1.5 && s1 > 1.5 && s1 < 1.8, "{s0} {s1}");
/// assert_eq!(found[0].dir, DVec2::X);
/// ```
pub fn find_passages(known: &Grid, path: &Path, width: f64, pad: f64) -> Vec<Passage> {
    find_passages_far(known, path, width, pad, |_| f64::NEG_INFINITY)
}

/// [`find_passages`], with `room(p)` a lower bound on the distance from `p`
/// to every blocked cell of `known`: a sample with no blocked cell (nor the
/// map's edge) within reach is wide without probing, and so is every sample
/// after it along the path that lies nearer than the bound less that reach
/// (an arc is no shorter than its chord); the result is the same. A sample is
/// narrow when the free widths to its two sides sum to less than `width`, so
/// one of them is under half of it: a probe within half of `width` and a probe
/// step of the path found no free cell.
pub(in crate::sim::world) fn find_passages_far(
    known: &Grid,
    path: &Path,
    width: f64,
    pad: f64,
    room: impl Fn(DVec2) -> f64,
) -> Vec<Passage> {
    let res = known.resolution();
    let (ds, step) = ((0.5 * res).min(0.05), (0.25 * res).min(0.025));
    let len = path.length();
    let mut found: Vec<Passage> = Vec::new();
    let mut open: Option<f64> = None;
    let samples = (len / ds).ceil() as usize;
    // A narrow sample has a side under half the width, so a blocked probe (or one off
    // the map) within half the width and a probe step of the path, and a margin.
    let reach = 0.5 * width + step + 1e-6;
    let mut k = 0;
    while k <= samples {
        let s = (k as f64 * ds).min(len);
        let here = if k < samples { room_there(known, path.point_at(s), &room) } else { f64::NEG_INFINITY };
        let narrow = k < samples && here <= reach && narrow_at(known, path, (s, step, width), &room);
        match (narrow, open) {
            (true, None) => open = Some(s),
            (false, Some(s0)) => {
                open = None;
                let (a, b) = ((s0 - pad).max(0.0), (s + pad).min(len));
                match found.last_mut() {
                    Some(last) if last.s.1 >= a => last.s.1 = b,
                    _ => found.push(Passage { s: (a, b), bounds: (DVec2::ZERO, DVec2::ZERO), dir: DVec2::ZERO }),
                }
            }
            _ => {}
        }
        // The samples nearer than `here - reach` along the path are wide as well (a
        // hair is kept for rounding); the last sample is always visited.
        k += 1;
        while k < samples && k as f64 * ds - s < (here - reach) * (1.0 - 1e-9) {
            k += 1;
        }
    }
    for q in &mut found {
        let (a, b) = q.s;
        let (mut lo, mut hi) = (path.point_at(a), path.point_at(a));
        let mut s = a;
        while s < b {
            s = (s + ds).min(b);
            let p = path.point_at(s);
            (lo, hi) = (lo.min(p), hi.max(p));
        }
        q.bounds = (lo - DVec2::splat(0.5 * width), hi + DVec2::splat(0.5 * width));
        q.dir = (path.point_at(b) - path.point_at(a)).normalize_or_zero();
    }
    found
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wide_room_has_no_passage_and_a_door_wider_than_the_width_is_none() {
        let mut g = Grid::new(80, 40, 0.05, DVec2::ZERO).unwrap();
        let path = Path::new(vec![DVec2::new(0.5, 1.0), DVec2::new(3.5, 1.0)]);
        assert!(find_passages(&g, &path, 0.9, 0.1).is_empty());
        // A 1.2 m door is wider than 0.9 m: not a passage; under a width of 1.5 m it is one.
        g.fill_box(1.95, 0.0, 2.05, 0.4);
        g.fill_box(1.95, 1.6, 2.05, 2.0);
        assert!(find_passages(&g, &path, 0.9, 0.1).is_empty());
        assert_eq!(find_passages(&g, &path, 1.5, 0.1).len(), 1);
    }

    #[test]
    fn probing_less_finds_the_same_passages() {
        // Rooms with random wall boxes and random paths through them: a side probed only
        // while the sum is under the width, and the samples the distance transform puts
        // far from every wall taken for wide, give the verdicts of every probe.
        let mut rng = crate::sim::rng::Rng::new(7);
        let mut next = move || rng.uniform();
        let (wide, mut found) = (std::cell::Cell::new(0usize), 0usize);
        for _ in 0..40 {
            let res = if next() < 0.5 { 0.05 } else { 0.1 };
            let mut g = Grid::new((8.0 / res) as usize, (6.0 / res) as usize, res, DVec2::ZERO).unwrap();
            for _ in 0..6 {
                let (x, y) = (next() * 8.0, next() * 6.0);
                g.fill_box(x, y, x + 0.1 + next() * 1.5, y + 0.1 + next() * 1.5);
            }
            let dt = g.distance_transform();
            let room = |p: DVec2| {
                let (cx, cy) = g.cell_of(p);
                let d = if g.contains_cell(cx, cy) { dt[cy as usize * g.width() + cx as usize] } else { 0.0 };
                d - 1.5 * res
            };
            // Rooms wider than any width's reach let samples and probes go unlooked-at.
            let counted = |p: DVec2| {
                let f = room(p);
                wide.set(wide.get() + usize::from(f > 0.7));
                f
            };
            let points: Vec<DVec2> = (0..4).map(|_| DVec2::new(next() * 8.0, next() * 6.0)).collect();
            let path = Path::new(points);
            let width = 0.4 + next() * 0.8;
            // The probes of the second side, cut short, give the verdict of both probed in full.
            let step = (0.25 * res).min(0.025);
            for k in 0..200 {
                let s = path.length() * k as f64 / 200.0;
                let (p, n) = (path.point_at(s), path.tangent_at(s).perp());
                let full = |dir: DVec2| {
                    let mut d = 0.0;
                    while d < width && {
                        let (gx, gy) = g.cell_of(p + dir * (d + step));
                        g.contains_cell(gx, gy) && !g.blocked(gx, gy)
                    } {
                        d += step;
                    }
                    d
                };
                let all = full(n) + full(-n) < width;
                assert_eq!(narrow_at(&g, &path, (s, step, width), &|_| f64::NEG_INFINITY), all, "at {s} of {path:?}");
                assert_eq!(narrow_at(&g, &path, (s, step, width), &room), all, "at {s} of {path:?}, with the room");
            }
            let all = find_passages(&g, &path, width, 0.105);
            assert_eq!(find_passages_far(&g, &path, width, 0.105, counted), all, "width {width}");
            found += all.len();
        }
        let wide = wide.get();
        assert!(wide > 1000 && found > 10, "the maps have wide rooms ({wide}) and passages ({found})");
    }
}
