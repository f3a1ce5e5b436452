//! One way at a time through narrow passages (beyond the paper,
//! `passage_width`; needs `share_state`). A door or a gap narrower than
//! `passage_width` on a robot's path is a passage. Robots coming at it from
//! opposite sides settle who goes first before they meet in it, by a total
//! order that every robot computes alike from the broadcast state: a robot
//! already in the passage goes first, then the one that came near it first
//! (first come, first served: the order does not change while robots wait),
//! then the one nearer its entry, then the lower index. The others wait
//! `yield_distance` before their entry (their reference point held there, as
//! the right of way holds it), so that the one going first can come out.
//! Robots going the same way follow each other through.

use super::{Robot, World};
use crate::sim::grid::Grid;
use crate::sim::path::Path;
use glam::DVec2;

/// A robot counts as in a passage from this far before its entry, m (past it, it is committed).
const COMMITTED_M: f64 = 0.15;
/// A robot looks this many `yield_distance`s ahead along its path for its next passage.
const LOOK_AHEAD: f64 = 2.5;
/// A wait is settled again every step: the hold lasts a moment past the step's end, s.
const HELD_S: f64 = 1e-6;
/// A robot claims one passage at most this long, s; then it goes on regardless
/// (the progress watch and the right of way take over).
pub const MAX_WAIT_S: f64 = 60.0;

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

/// A robot's passages and its wait for the next one.
#[derive(Clone, Debug, PartialEq)]
pub struct Passages {
    /// The narrow stretches of its path, in order along it.
    pub list: Vec<Passage>,
    /// The time of the plan they were found on (`StallWatch::replanned_at`); NaN before any.
    pub of_plan: f64,
    /// Since when it has been near its next passage, s (NaN while it is not).
    pub near_since: f64,
}

impl Default for Passages {
    fn default() -> Self {
        Passages { list: Vec::new(), of_plan: f64::NAN, near_since: f64::NAN }
    }
}

/// True when the free width across `path` at arc length `s` on `known` is
/// under `width`: the free distances to the two sides along the path's normal,
/// sampled every `step`, sum to less than `width`. The second side is sampled
/// only while the sum stays under `width`: the result is the one of sampling both to `width`.
fn narrow_at(known: &Grid, path: &Path, s: f64, step: f64, width: f64) -> bool {
    let p = path.point_at(s);
    let n = path.tangent_at(s).perp();
    let free = |q: DVec2| {
        let (gx, gy) = known.cell_of(q);
        known.contains_cell(gx, gy) && !known.blocked(gx, gy)
    };
    // Each side's probes go on while `under(d)`.
    let side = |dir: DVec2, under: &dyn Fn(f64) -> bool| {
        let mut d = 0.0;
        while under(d) && free(p + dir * (d + step)) {
            d += step;
        }
        d
    };
    let first = side(n, &|d| d < width);
    // Past the step where `first + d` reaches `width`, the sum is not under it.
    first < width && first + side(-n, &|d| first + d < width) < width
}

/// True when `far` says no blocked cell lies within `reach` of `p` and the
/// map's edge lies farther than `reach` too (a probe off the map is not free).
fn wide_there(known: &Grid, p: DVec2, reach: f64, far: &impl Fn(DVec2, f64) -> bool) -> bool {
    known.edge_distance(p) > reach && far(p, reach)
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
    find_passages_far(known, path, width, pad, |_, _| false)
}

/// [`find_passages`], with `far(p, reach)` true only when no blocked cell of
/// `known` lies within `reach` of `p`: there a sample is wide without probing,
/// and the result is the same (a sample is narrow when the free widths to its
/// two sides sum to less than `width`, so one of them is under half of it:
/// a probe within half of `width` and a probe step of the path found no free cell).
pub(super) fn find_passages_far(
    known: &Grid,
    path: &Path,
    width: f64,
    pad: f64,
    far: impl Fn(DVec2, f64) -> bool,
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
    for k in 0..=samples {
        let s = (k as f64 * ds).min(len);
        let narrow =
            k < samples && !wide_there(known, path.point_at(s), reach, &far) && narrow_at(known, path, s, step, width);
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

/// One robot's claim on its next passage this step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Claim {
    /// The robot's index.
    robot: usize,
    /// Its passage's index in its list.
    passage: usize,
    /// In the passage (or committed to it).
    inside: bool,
    /// How long it has been near it, s.
    near: f64,
    /// How far its entry is ahead, m (0 inside).
    to_entry: f64,
    /// The x range of its passage's box, m (claims are swept in its order).
    x: (f64, f64),
}

impl Claim {
    /// True when `self` goes before `other` (a total order: in the passage first,
    /// then the one that came near it first, then the nearer entry, then the lower index).
    fn before(&self, other: &Claim) -> bool {
        let key = |c: &Claim| (c.inside, c.near, -c.to_entry);
        match key(self).partial_cmp(&key(other)) {
            Some(std::cmp::Ordering::Greater) => true,
            Some(std::cmp::Ordering::Less) => false,
            _ => self.robot < other.robot,
        }
    }
}

/// The claim of robot `i` on its next passage at time `t`, if it is near one.
fn claim(r: &Robot, i: usize, look: f64, t: f64) -> Option<Claim> {
    let s = r.reference.s_robot;
    let (k, q) = r.passages.list.iter().enumerate().find(|(_, q)| q.s.1 > s)?;
    let to_entry = (q.s.0 - s).max(0.0);
    if to_entry > look {
        return None;
    }
    let since = r.passages.near_since;
    let near = if since.is_nan() { 0.0 } else { t - since };
    let x = (q.bounds.0.x, q.bounds.1.x);
    Some(Claim { robot: i, passage: k, inside: to_entry <= COMMITTED_M, near, to_entry, x })
}

impl World {
    /// One way at a time (beyond the paper, `passage_width`): finds the
    /// passages of every new plan, then, for every robot near its next
    /// passage, whether a robot coming the other way through it goes first;
    /// a robot that must wait has its reference point held `yield_distance`
    /// before its entry for this step, and its progress watch paused.
    pub(super) fn keep_passages(&mut self) {
        let World { params: p, maps, robots, scratch, time, .. } = self;
        let (t, b) = (*time, &p.beyond_paper);
        let fp = p.robot.footprint_radius;
        scratch.claims.clear();
        for (i, r) in robots.iter_mut().enumerate() {
            let Some(path) = r.path.as_ref().filter(|_| scratch.active[i]) else { continue };
            if r.passages.of_plan.to_bits() != r.stall.replanned_at.to_bits() {
                let far = |q: DVec2, reach: f64| maps.known_far(q, reach, 0.0);
                r.passages.list = find_passages_far(&maps.known, path, b.passage_width, fp, far);
                (r.passages.of_plan, r.passages.near_since) = (r.stall.replanned_at, f64::NAN);
            }
            match claim(r, i, LOOK_AHEAD * b.yield_distance, t) {
                Some(c) if c.near < MAX_WAIT_S => {
                    if r.passages.near_since.is_nan() {
                        r.passages.near_since = t;
                    }
                    scratch.claims.push(c);
                }
                Some(_) => {}
                None => r.passages.near_since = f64::NAN,
            }
        }
        // Sorted by where their boxes begin along x, each claim meets only those whose
        // boxes begin within the widest box before its own end (a sweep, not all pairs).
        scratch.claims.sort_unstable_by(|a, b| a.x.0.total_cmp(&b.x.0).then(a.robot.cmp(&b.robot)));
        let claims = &scratch.claims;
        let widest = claims.iter().map(|c| c.x.1 - c.x.0).fold(0.0, f64::max);
        for c in claims {
            let mine = &robots[c.robot].passages.list[c.passage];
            let meets = |o: &Claim| {
                let theirs = &robots[o.robot].passages.list[o.passage];
                o.robot != c.robot
                    && mine.dir.dot(theirs.dir) < 0.0
                    && mine.bounds.0.cmple(theirs.bounds.1).all()
                    && theirs.bounds.0.cmple(mine.bounds.1).all()
            };
            let from = claims.partition_point(|o| o.x.0 < c.x.0 - widest);
            let waits = claims[from..].iter().take_while(|o| o.x.0 <= c.x.1).any(|o| meets(o) && o.before(c));
            let entry = mine.s.0;
            if !waits {
                continue;
            }
            let w = &mut robots[c.robot].stall;
            // Held for the next step only: the claims are settled again at its end.
            (w.yield_until, w.yield_at) = (t + HELD_S, (entry - b.yield_distance).max(0.0));
            w.progress_since = t;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(robot: usize, inside: bool, near: f64, to_entry: f64) -> Claim {
        Claim { robot, passage: 0, inside, near, to_entry, x: (0.0, 1.0) }
    }

    #[test]
    fn claims_are_ordered_in_the_passage_first_then_first_come_then_nearer_then_lower_index() {
        let cases = [
            (c(5, true, 0.0, 0.1), c(1, false, 30.0, 0.2)),
            (c(5, false, 3.0, 1.0), c(1, false, 2.0, 0.2)),
            (c(5, false, 3.0, 0.5), c(1, false, 3.0, 0.9)),
            (c(1, false, 3.0, 0.5), c(5, false, 3.0, 0.5)),
        ];
        for (first, second) in cases {
            assert!(first.before(&second) && !second.before(&first), "{first:?} before {second:?}");
        }
    }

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
        // while the sum is under the width, and the samples the distance transform calls
        // far taken for wide, give the verdicts of every probe.
        let mut seed = 7u64;
        let mut next = move || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let (skipped, mut found) = (std::cell::Cell::new(0usize), 0usize);
        for _ in 0..40 {
            let res = if next() < 0.5 { 0.05 } else { 0.1 };
            let mut g = Grid::new((8.0 / res) as usize, (6.0 / res) as usize, res, DVec2::ZERO).unwrap();
            for _ in 0..6 {
                let (x, y) = (next() * 8.0, next() * 6.0);
                g.fill_box(x, y, x + 0.1 + next() * 1.5, y + 0.1 + next() * 1.5);
            }
            let dt = g.distance_transform();
            let far = |p: DVec2, reach: f64| {
                let (cx, cy) = g.cell_of(p);
                g.contains_cell(cx, cy) && dt[cy as usize * g.width() + cx as usize] - 1.5 * res > reach
            };
            let counted = |p: DVec2, reach: f64| {
                let f = far(p, reach);
                skipped.set(skipped.get() + usize::from(f));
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
                assert_eq!(narrow_at(&g, &path, s, step, width), full(n) + full(-n) < width, "at {s} of {path:?}");
            }
            let all = find_passages(&g, &path, width, 0.105);
            assert_eq!(find_passages_far(&g, &path, width, 0.105, counted), all, "width {width}");
            found += all.len();
        }
        let skipped = skipped.get();
        assert!(skipped > 1000 && found > 10, "the maps have far samples ({skipped}) and passages ({found})");
    }
}
