//! The discs of one instant (robots and moving obstacles) in the one
//! spatial index of the world's neighbour queries: what a ray meets first
//! ([`DiscSet::first_hit`], for the LiDAR) and the least of a distance over
//! the discs near a point ([`DiscSet::least`], for the clearances).

use crate::sim::geometry::ray_disc;
use glam::DVec2;

/// A disc in the world that rays can hit (a dynamic obstacle or a robot).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disc {
    /// Centre, m.
    pub center: DVec2,
    /// Radius, m.
    pub radius: f64,
    /// Velocity, m/s.
    pub velocity: DVec2,
}

/// One disc as a bucket holds it: a copy of what the queries read, so that
/// the discs of a bucket lie together in memory.
#[derive(Clone, Copy, Debug, Default)]
struct Entry {
    center: DVec2,
    radius: f64,
    index: u32,
}

/// The discs of one instant, in the one spatial index of the world's
/// neighbour queries: the rays of the LiDAR ([`DiscSet::first_hit`]) and the
/// clearances ([`DiscSet::least`]). The discs are bucketed on a uniform grid
/// about as fine as they are dense, each in every bucket its bounding box
/// (grown by a rounding margin) overlaps. The buckets are a counting sort
/// (each bucket's start into one entry array), and [`DiscSet::rebuild`]
/// reuses them, so a world that rebuilds its set every step allocates nothing
/// once running.
#[derive(Clone, Debug, Default)]
pub struct DiscSet {
    /// All discs; robots first (index = robot index), then dynamic obstacles.
    pub discs: Vec<Disc>,
    cell: f64,
    /// What a bounding box is grown by, and a query's slack for rounding, m.
    margin: f64,
    /// Corner of bucket (0, 0).
    min: DVec2,
    cols: usize,
    rows: usize,
    /// Bucket b holds `entries[starts[b]..starts[b + 1]]`, buckets in row order.
    starts: Vec<u32>,
    entries: Vec<Entry>,
}

impl DiscSet {
    /// Indexes `discs`.
    pub fn new(discs: Vec<Disc>) -> DiscSet {
        let mut set = DiscSet { discs, ..Default::default() };
        set.bucket();
        set
    }

    /// Replaces the discs with `discs` and indexes them, reusing the set's memory.
    pub fn rebuild(&mut self, discs: impl IntoIterator<Item = Disc>) {
        self.discs.clear();
        self.discs.extend(discs);
        self.bucket();
    }

    /// Lays out the buckets for the discs and sorts the discs into them.
    fn bucket(&mut self) {
        self.starts.clear();
        self.entries.clear();
        let n = self.discs.len();
        if n == 0 {
            (self.cols, self.rows) = (0, 0);
            return;
        }
        let (floor, limit) = self.lay_out();
        let buckets = self.cols * self.rows;
        // Room, once, for the most buckets and entries these discs may get
        // (a disc of radius r spans at most ceil(2r / floor) + 2 buckets a side).
        self.starts.reserve(limit + 1);
        let most: usize = self.discs.iter().map(|d| (libm::ceil(2.0 * d.radius / floor) as usize + 2).pow(2)).sum();
        self.entries.reserve(most);
        self.sort_into(buckets);
    }

    /// Chooses the bucket grid (cell, margin, corner, columns and rows) for
    /// the discs, at least one. Returns the narrowest cell allowed (a mean
    /// disc's diameter) and the most buckets allowed.
    fn lay_out(&mut self) -> (f64, usize) {
        let n = self.discs.len();
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        let mut radii = 0.0;
        for d in &self.discs {
            lo = lo.min(d.center - d.radius);
            hi = hi.max(d.center + d.radius);
            radii += d.radius;
        }
        // Buckets no narrower than a mean disc, and about as many as there
        // are discs (3 more): the smallest cell c with
        // (sx/c + 1)(sy/c + 1) <= limit, the positive root of
        // (limit - 1) c^2 - (sx + sy) c - sx sy = 0. (Measured on the step
        // bench's crowds: twice or half as many buckets were slower, and so
        // were 64 more for a few discs.)
        let floor = 2.0 * radii / n as f64;
        let limit = BUCKETS_PER_DISC * n + 3;
        let (spread, l) = (hi - lo, limit as f64);
        let (a, b, c) = (l - 1.0, spread.x + spread.y, spread.x * spread.y);
        let mut cell = floor.max((b + libm::sqrt(b * b + 4.0 * a * c)) / (2.0 * a)).max(1e-6);
        let sides = |cell: f64| ((spread.x / cell) as usize + 1, (spread.y / cell) as usize + 1);
        // Rounding may leave the root a hair short of fitting.
        while sides(cell).0.saturating_mul(sides(cell).1) > limit {
            cell *= 1.0 + 1e-9;
        }
        self.cell = cell;
        self.margin = 1e-9 * (cell + lo.abs().max_element() + hi.abs().max_element());
        self.min = lo - self.margin;
        (self.cols, self.rows) = sides(cell);
        (floor, limit)
    }

    /// Sorts the discs into the `buckets` laid out (a counting sort): counts
    /// per bucket, turns the counts into starts, then places each disc.
    fn sort_into(&mut self, buckets: usize) {
        let n = self.discs.len();
        self.starts.resize(buckets + 1, 0);
        for i in 0..n {
            let (x0, y0, x1, y1) = self.span(&self.discs[i]);
            for by in y0..=y1 {
                for bx in x0..=x1 {
                    self.starts[by * self.cols + bx + 1] += 1;
                }
            }
        }
        for b in 0..buckets {
            self.starts[b + 1] += self.starts[b];
        }
        self.entries.resize(self.starts[buckets] as usize, Entry::default());
        for i in 0..n {
            let d = self.discs[i];
            let entry = Entry { center: d.center, radius: d.radius, index: i as u32 };
            let (x0, y0, x1, y1) = self.span(&d);
            for by in y0..=y1 {
                for bx in x0..=x1 {
                    // starts[b] serves as bucket b's fill cursor here; it is shifted back below.
                    let b = by * self.cols + bx;
                    self.entries[self.starts[b] as usize] = entry;
                    self.starts[b] += 1;
                }
            }
        }
        for b in (1..=buckets).rev() {
            self.starts[b] = self.starts[b - 1];
        }
        self.starts[0] = 0;
    }

    /// The bucket (column, row) of `p`, unclamped.
    fn bucket_of(&self, p: DVec2) -> (i64, i64) {
        let q = (p - self.min) / self.cell;
        (libm::floor(q.x) as i64, libm::floor(q.y) as i64)
    }

    /// The bucket of `p`, clamped into the grid. (Truncating is flooring
    /// once clamped at 0, and cheaper.)
    fn clamped_bucket(&self, p: DVec2) -> (usize, usize) {
        let q = (p - self.min) / self.cell;
        ((q.x as usize).min(self.cols - 1), (q.y as usize).min(self.rows - 1))
    }

    /// The buckets (x0, y0, x1, y1) a disc's grown bounding box overlaps.
    fn span(&self, d: &Disc) -> (usize, usize, usize, usize) {
        let grown = d.radius + self.margin;
        let (x0, y0) = self.clamped_bucket(d.center - grown);
        let (x1, y1) = self.clamped_bucket(d.center + grown);
        (x0, y0, x1, y1)
    }

    /// The entries of buckets x0..=x1 of row `by` (contiguous in the entry array).
    fn row(&self, by: usize, x0: usize, x1: usize) -> &[Entry] {
        let row = by * self.cols;
        &self.entries[self.starts[row + x0] as usize..self.starts[row + x1 + 1] as usize]
    }

    /// The nearest disc that the ray from `o` along unit `d` meets within
    /// `max` metres, but disc `skip`: its distance (0 from inside it) and
    /// index. Of discs met at exactly the same distance, the lowest index
    /// wins. The ray walks the buckets it crosses (Amanatides-Woo), nearest
    /// first, and stops at the first bucket that begins beyond the nearest
    /// hit so far: a hit lies in a bucket the disc is kept in.
    pub fn first_hit(&self, o: DVec2, d: DVec2, max: f64, skip: Option<usize>) -> Option<(f64, usize)> {
        // Nothing to meet: no disc but `skip` (a lone robot's own).
        let others = self.discs.len() - usize::from(skip.is_some_and(|i| i < self.discs.len()));
        if others == 0 || max.is_nan() || max < 0.0 {
            return None;
        }
        // The walk only decides which buckets are searched (the margins
        // cover its rounding), so it may multiply by the inverse direction.
        let inv = DVec2::ONE / d;
        let t0 = self.entry_distance(o, d, inv, max)?;
        let (bx, by) = self.clamped_bucket(o + d * t0);
        let (mut bx, mut by) = (bx as i64, by as i64);
        // Ray distance to the next column / row boundary, and between boundaries.
        let next = |b: i64, o: f64, d: f64, inv: f64, min: f64| {
            if d > 0.0 {
                (min + (b + 1) as f64 * self.cell - o) * inv
            } else if d < 0.0 {
                (min + b as f64 * self.cell - o) * inv
            } else {
                f64::INFINITY
            }
        };
        let (mut next_x, mut next_y) = (next(bx, o.x, d.x, inv.x, self.min.x), next(by, o.y, d.y, inv.y, self.min.y));
        let (delta_x, delta_y) = (self.cell * inv.x.abs(), self.cell * inv.y.abs());
        let (step_x, step_y) = (if d.x > 0.0 { 1 } else { -1 }, if d.y > 0.0 { 1 } else { -1 });
        let mut best: Option<(f64, usize)> = None;
        let mut bound = max;
        loop {
            for e in self.row(by as usize, bx as usize, bx as usize) {
                let i = e.index as usize;
                if Some(i) == skip {
                    continue;
                }
                if let Some(t) = ray_disc(o, d, e.center, e.radius) {
                    if t <= bound && best.is_none_or(|(bt, bi)| t < bt || (t == bt && i < bi)) {
                        (best, bound) = (Some((t, i)), t);
                    }
                }
            }
            if next_x.min(next_y) > bound + self.margin {
                return best;
            }
            if next_x < next_y {
                bx += step_x;
                next_x += delta_x;
            } else {
                by += step_y;
                next_y += delta_y;
            }
            if bx < 0 || by < 0 || bx >= self.cols as i64 || by >= self.rows as i64 {
                return best;
            }
        }
    }

    /// Where the ray from `o` along `d` (`inv` = 1 / `d`) enters the
    /// buckets' box within `max` (plus the margin): its distance, None when
    /// it misses the box (a slab test).
    fn entry_distance(&self, o: DVec2, d: DVec2, inv: DVec2, max: f64) -> Option<f64> {
        let far = self.min + DVec2::new(self.cols as f64, self.rows as f64) * self.cell;
        let (mut t0, mut t1) = (0.0f64, max + self.margin);
        for (o, d, inv, lo, hi) in [(o.x, d.x, inv.x, self.min.x, far.x), (o.y, d.y, inv.y, self.min.y, far.y)] {
            if d == 0.0 {
                if o < lo || o > hi {
                    return None;
                }
            } else {
                let (a, b) = ((lo - o) * inv, (hi - o) * inv);
                (t0, t1) = (t0.max(a.min(b)), t1.min(a.max(b)));
            }
        }
        (t0 <= t1).then_some(t0)
    }

    /// The least of `bound` and `f(i)` over the discs i, for an `f` never
    /// below the distance from `p` to disc i (to its edge; 0 inside) less
    /// `slack`. The buckets are visited in rings round `p`'s, until a ring
    /// lies farther than the least so far plus `slack`; `f` is called for
    /// the discs of the buckets visited, maybe more than once for a disc.
    pub fn least(&self, p: DVec2, bound: f64, slack: f64, mut f: impl FnMut(usize) -> f64) -> f64 {
        self.least_at(p, bound, slack, |i, _| f(i))
    }

    /// Calls `f` with the index and centre of each disc kept in the buckets
    /// that the square of half-side `reach` round `p` overlaps (maybe more
    /// than once for a disc): every disc that comes within `reach` of `p` is
    /// among them. Only when those buckets lie among `p`'s own and its eight
    /// neighbours, which [`DiscSet::least`] always visits from a `p` inside
    /// the buckets' box, that is when the square is narrower than a bucket
    /// with room to spare; else it calls nothing and returns false.
    ///
    /// ```
    /// use avi_playground::sim::discs::{Disc, DiscSet};
    /// use glam::DVec2;
    ///
    /// let disc = |x: f64| Disc { center: DVec2::new(x, 0.0), radius: 0.1, velocity: DVec2::ZERO };
    /// let set = DiscSet::new((0..10).map(|k| disc(k as f64)).collect());
    /// let mut seen = vec![];
    /// assert!(set.visit_near(DVec2::new(3.2, 0.0), 0.05, |i, _| seen.push(i)));
    /// assert!(seen.contains(&3) && !seen.contains(&0) && !seen.contains(&9));
    /// assert!(!set.visit_near(DVec2::new(3.2, 0.0), 5.0, |_, _| ()), "too wide a square");
    /// ```
    pub fn visit_near(&self, p: DVec2, reach: f64, mut f: impl FnMut(usize, DVec2)) -> bool {
        if self.cols == 0 {
            return true;
        }
        let (bx, by) = self.bucket_of(p);
        let inside = bx >= 0 && by >= 0 && bx < self.cols as i64 && by < self.rows as i64;
        if !(inside && reach >= 0.0 && reach + self.margin < 0.5 * self.cell) {
            return false;
        }
        let ((x0, y0), (x1, y1)) = (self.clamped_bucket(p - reach), self.clamped_bucket(p + reach));
        for y in y0..=y1 {
            for e in self.row(y, x0, x1) {
                f(e.index as usize, e.center);
            }
        }
        true
    }

    /// [`DiscSet::least`] with `f` given each disc's centre as well, from
    /// the bucket's own copy (no look-up in [`DiscSet::discs`]): the same
    /// buckets visited, in the same order, and the same result.
    ///
    /// ```
    /// use avi_playground::sim::discs::{Disc, DiscSet};
    /// use glam::DVec2;
    ///
    /// let disc = |x: f64| Disc { center: DVec2::new(x, 0.0), radius: 0.1, velocity: DVec2::ZERO };
    /// let set = DiscSet::new(vec![disc(0.0), disc(1.0), disc(3.0)]);
    /// let gap = |c: DVec2| c.distance(DVec2::new(0.5, 0.0)) - 0.1;
    /// assert_eq!(set.least_at(DVec2::new(0.5, 0.0), 9.0, 0.0, |_, c| gap(c)), 0.4);
    /// assert_eq!(set.least(DVec2::new(0.5, 0.0), 9.0, 0.0, |i| gap(set.discs[i].center)), 0.4);
    /// ```
    pub fn least_at(&self, p: DVec2, bound: f64, slack: f64, f: impl FnMut(usize, DVec2) -> f64) -> f64 {
        self.least_reach(p, bound, slack, f).0
    }

    /// [`DiscSet::least_at`], and how far the search went: every disc it did
    /// not visit lies at least that far from `p` (to its edge) less `slack`
    /// (infinite when it visited every bucket).
    ///
    /// ```
    /// use avi_playground::sim::discs::{Disc, DiscSet};
    /// use glam::DVec2;
    ///
    /// let disc = |x: f64| Disc { center: DVec2::new(x, 0.0), radius: 0.1, velocity: DVec2::ZERO };
    /// let set = DiscSet::new((0..40).map(|k| disc(k as f64)).collect());
    /// let p = DVec2::new(0.5, 0.0);
    /// let (least, reach) = set.least_reach(p, 9.0, 0.0, |_, c| c.distance(p) - 0.1);
    /// assert!((least - 0.4).abs() < 1e-12 && reach > least && reach.is_finite());
    /// ```
    pub fn least_reach(&self, p: DVec2, bound: f64, slack: f64, mut f: impl FnMut(usize, DVec2) -> f64) -> (f64, f64) {
        let mut best = bound;
        if self.cols == 0 {
            return (best, f64::INFINITY);
        }
        let (cols, rows) = (self.cols as i64, self.rows as i64);
        // Far outside, the rings stop at the first that meets a bucket.
        let (bx, by) = self.bucket_of(p);
        let (bx, by) = (bx.clamp(-cols - 1, 2 * cols), by.clamp(-rows - 1, 2 * rows));
        // The rings of the first and the last bucket.
        let first = (-bx).max(bx - (cols - 1)).max(-by).max(by - (rows - 1)).max(0);
        let last = bx.max(cols - 1 - bx).max(by).max(rows - 1 - by);
        let mut visit = |by: i64, x0: i64, x1: i64, best: &mut f64| {
            let (x0, x1) = (x0.max(0), x1.min(cols - 1));
            if by >= 0 && by < rows && x0 <= x1 {
                for e in self.row(by as usize, x0 as usize, x1 as usize) {
                    *best = best.min(f(e.index as usize, e.center));
                }
            }
        };
        for k in first..=last {
            // Every point of ring k lies at least k - 1 buckets from p.
            let reach = (k - 1) as f64 * self.cell - self.margin - slack;
            if reach > best {
                return (best, reach);
            }
            visit(by - k, bx - k, bx + k, &mut best);
            if k > 0 {
                for y in (by - k + 1)..(by + k) {
                    visit(y, bx - k, bx - k, &mut best);
                    visit(y, bx + k, bx + k, &mut best);
                }
                visit(by + k, bx - k, bx + k, &mut best);
            }
        }
        (best, f64::INFINITY)
    }
}

/// About how many buckets a [`DiscSet`] makes for each disc.
const BUCKETS_PER_DISC: usize = 1;
