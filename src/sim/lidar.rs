//! LiDAR (model.md §3): rays cast against the true world, exact grid traversal
//! (Amanatides-Woo) for walls and unknown obstacles, exact ray-disc hits for
//! dynamic obstacles and other robots; and [`DiscSet`], the index of discs
//! that every neighbour query of the step goes through.

use crate::sim::geometry::ray_disc;
use crate::sim::grid::Grid;
use crate::sim::params::{Params, ScanKind};
use glam::DVec2;
use std::f64::consts::PI;

/// Shortest range the LDS-01 reports, m (the 360-ray option).
pub const LDS01_MIN_RANGE: f64 = 0.12;
/// Longest range the LDS-01 reports, m (the 360-ray option).
pub const LDS01_MAX_RANGE: f64 = 3.5;

/// Ray angles relative to the heading (0 = straight ahead, positive = left).
/// Table 1 gives pi, 5pi/6, 2pi/3, pi/2, pi/3, pi/6, 2pi measured from the
/// robot's right, so its angle a is a - pi/2 here.
pub fn scan_angles(kind: ScanKind) -> Vec<f64> {
    match kind {
        ScanKind::Paper7 => [PI, 5.0 * PI / 6.0, 2.0 * PI / 3.0, PI / 2.0, PI / 3.0, PI / 6.0, 2.0 * PI]
            .iter()
            .map(|a| crate::sim::geometry::wrap_angle(a - PI / 2.0))
            .collect(),
        ScanKind::Full360 => (0..360).map(|i| crate::sim::geometry::wrap_angle(i as f64 * PI / 180.0)).collect(),
    }
}

/// Weight of one ray in the sums over sensed points (Eq. (4)-(5) and 27): its
/// angular spacing over the paper's 30 degrees, so a 360-ray scan pushes as
/// hard as the seven rays of Table 1 rather than 30 times harder
/// (*interpretation*: the paper only uses the seven rays).
pub fn ray_weight(kind: ScanKind) -> f64 {
    match kind {
        ScanKind::Paper7 => 1.0,
        ScanKind::Full360 => 1.0 / 30.0,
    }
}

/// Range limits (min, max) of a scan kind under the given sensing envelope.
pub fn range_limits(p: &Params) -> (f64, f64) {
    match p.sensing.scan {
        ScanKind::Paper7 => (0.0, p.sensing.sensing_envelope),
        ScanKind::Full360 => (LDS01_MIN_RANGE, p.sensing.sensing_envelope.min(LDS01_MAX_RANGE)),
    }
}

/// Distance from `o` along unit direction `d` to the first blocked cell of
/// `grid` within `max` metres (0 when `o` is inside one). Off the map counts
/// as blocked.
pub fn cast_grid(grid: &Grid, o: DVec2, d: DVec2, max: f64) -> Option<f64> {
    cast_grid_cell(grid, o, d, max).map(|(t, _)| t)
}

/// As [`cast_grid`], with the cell that was hit.
pub(crate) fn cast_grid_cell(grid: &Grid, o: DVec2, d: DVec2, max: f64) -> Option<(f64, (i64, i64))> {
    let res = grid.resolution();
    let org = grid.origin();
    let (ux, uy) = ((o.x - org.x) / res, (o.y - org.y) / res);
    let (mut cx, mut cy) = (libm::floor(ux) as i64, libm::floor(uy) as i64);
    if grid.blocked(cx, cy) {
        return Some((0.0, (cx, cy)));
    }
    let step_x: i64 = if d.x > 0.0 { 1 } else { -1 };
    let step_y: i64 = if d.y > 0.0 { 1 } else { -1 };
    // Ray parameter (in cells) at which the next x / y cell boundary is crossed.
    let t_delta_x = if d.x != 0.0 { (1.0 / d.x).abs() } else { f64::INFINITY };
    let t_delta_y = if d.y != 0.0 { (1.0 / d.y).abs() } else { f64::INFINITY };
    let mut t_max_x = if d.x > 0.0 {
        (cx as f64 + 1.0 - ux) * t_delta_x
    } else if d.x < 0.0 {
        (ux - cx as f64) * t_delta_x
    } else {
        f64::INFINITY
    };
    let mut t_max_y = if d.y > 0.0 {
        (cy as f64 + 1.0 - uy) * t_delta_y
    } else if d.y < 0.0 {
        (uy - cy as f64) * t_delta_y
    } else {
        f64::INFINITY
    };
    let limit = max / res;
    loop {
        let t = if t_max_x < t_max_y {
            cx += step_x;
            let t = t_max_x;
            t_max_x += t_delta_x;
            t
        } else {
            cy += step_y;
            let t = t_max_y;
            t_max_y += t_delta_y;
            t
        };
        if t > limit {
            return None;
        }
        if grid.blocked(cx, cy) {
            return Some((t * res, (cx, cy)));
        }
    }
}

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

    fn bucket(&mut self) {
        self.starts.clear();
        self.entries.clear();
        let n = self.discs.len();
        if n == 0 {
            (self.cols, self.rows) = (0, 0);
            return;
        }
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
        let buckets = self.cols * self.rows;
        // Room, once, for the most buckets and entries these discs may get
        // (a disc of radius r spans at most ceil(2r / floor) + 2 buckets a side).
        self.starts.reserve(limit + 1);
        let most: usize = self.discs.iter().map(|d| (libm::ceil(2.0 * d.radius / floor) as usize + 2).pow(2)).sum();
        self.entries.reserve(most);
        // Count per bucket, turn the counts into starts, then place each disc.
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
        // The part of the ray inside the buckets' box (slab test).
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
        if t0 > t1 {
            return None;
        }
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

    /// The least of `bound` and `f(i)` over the discs i, for an `f` never
    /// below the distance from `p` to disc i (to its edge; 0 inside) less
    /// `slack`. The buckets are visited in rings round `p`'s, until a ring
    /// lies farther than the least so far plus `slack`; `f` is called for
    /// the discs of the buckets visited, maybe more than once for a disc.
    pub fn least(&self, p: DVec2, bound: f64, slack: f64, mut f: impl FnMut(usize) -> f64) -> f64 {
        let mut best = bound;
        if self.cols == 0 {
            return best;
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
                    *best = best.min(f(e.index as usize));
                }
            }
        };
        for k in first..=last {
            // Every point of ring k lies at least k - 1 buckets from p.
            if (k - 1) as f64 * self.cell - self.margin - slack > best {
                break;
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
        best
    }
}

/// About how many buckets a [`DiscSet`] makes for each disc.
const BUCKETS_PER_DISC: usize = 1;

/// What a ray hit: for the metrics (a recovery starts at a push from
/// something the planner did not know) and for the remedies beyond the
/// paper. The paper's controller does not use it; a robot with a known map
/// and a localisation could tell a known wall from anything else, as a
/// costmap's static layer does, and nothing more is assumed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Hit {
    /// Nothing within range.
    #[default]
    Nothing,
    /// A wall of the known map (or the map's edge).
    Known,
    /// An unknown static obstacle.
    Unknown,
    /// Another robot.
    Robot,
    /// A dynamic obstacle.
    Moving,
}

impl Hit {
    /// True for what stays put: walls and unknown static obstacles.
    pub fn is_static(self) -> bool {
        matches!(self, Hit::Known | Hit::Unknown)
    }
    /// True for what the planner did not know: unknown obstacles, dynamic ones and robots.
    pub fn is_unforeseen(self) -> bool {
        matches!(self, Hit::Unknown | Hit::Robot | Hit::Moving)
    }
}

/// One LiDAR reading.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scan {
    /// Ray angles relative to the heading, rad.
    pub angles: Vec<f64>,
    /// Measured range per ray, m; infinite when nothing is within range.
    pub ranges: Vec<f64>,
    /// Velocity of what each ray hit (zero for walls and when nothing was hit).
    pub hit_velocity: Vec<DVec2>,
    /// What each ray hit (empty for hand-built scans: read as [`Hit::Nothing`]).
    pub hits: Vec<Hit>,
    /// The pose the scan was cast from (hit points are placed from it).
    pub pose: crate::sim::kinematics::Pose,
}

impl Scan {
    /// What ray `j` hit.
    pub fn hit(&self, j: usize) -> Hit {
        self.hits.get(j).copied().unwrap_or_default()
    }

    /// True when something the planner did not know is closer than `zone`.
    pub fn unforeseen_within(&self, zone: f64) -> bool {
        self.ranges.iter().enumerate().any(|(j, &d)| d < zone && self.hit(j).is_unforeseen())
    }

    /// Where ray `j` hit, from the pose the scan was cast from.
    pub fn hit_point(&self, j: usize) -> DVec2 {
        self.pose.position + DVec2::from_angle(self.pose.theta + self.angles[j]) * self.ranges[j]
    }
}

/// What a scan is cast against: the true static world, the known map (to
/// tell known walls from unknown obstacles), and the discs, of which the
/// first `robots` are robots.
#[derive(Clone, Copy, Debug)]
pub struct SensedWorld<'a> {
    /// The true static world.
    pub truth: &'a Grid,
    /// The known map.
    pub known: &'a Grid,
    /// Robots, then dynamic obstacles.
    pub discs: &'a DiscSet,
    /// How many of the discs are robots.
    pub robots: usize,
    /// A lower bound on the distance from the scan's origin to the true
    /// static world (blocked cells and the map's edge), m; 0 when unknown.
    /// Rays shorter than it skip the grid.
    pub clear: f64,
}

/// Casts every ray (`rays` = angles and range limits) from `pose`, skipping
/// disc `own` (the robot itself). Noise, if any, is added by the caller.
/// A convenience over [`cast`], where every wall counts as known
/// and every disc as a robot.
pub fn cast_scan(
    truth: &Grid,
    discs: &DiscSet,
    own: Option<usize>,
    pose: crate::sim::kinematics::Pose,
    rays: (&[f64], (f64, f64)),
    scan: &mut Scan,
) {
    let world = SensedWorld { truth, known: truth, discs, robots: discs.discs.len(), clear: 0.0 };
    cast(&world, own, pose, rays, scan);
}

/// As [`cast_scan`], against a [`SensedWorld`]: every ray of `rays` from
/// `pose` against the static world and the discs but `own`. Each ray keeps
/// the nearest hit; a wall wins a tie with a disc, and of discs at the same
/// distance the first (robots before dynamic obstacles) wins. The scan's
/// buffers are reused, so casting allocates nothing once warmed up.
pub fn cast(
    world: &SensedWorld,
    own: Option<usize>,
    pose: crate::sim::kinematics::Pose,
    rays: (&[f64], (f64, f64)),
    scan: &mut Scan,
) {
    let (position, theta) = (pose.position, pose.theta);
    let (angles, limits) = rays;
    scan.pose = pose;
    scan.angles.clear();
    scan.ranges.clear();
    scan.hit_velocity.clear();
    scan.hits.clear();
    // The grid's cells are entered at least `clear` out (1e-9 for the rounding of the walk).
    let walls = world.clear.is_nan() || world.clear <= limits.1 + 1e-9 * (1.0 + limits.1);
    for &a in angles {
        let dir = DVec2::from_angle(theta + a);
        let grid = if walls { cast_grid_cell(world.truth, position, dir, limits.1) } else { None };
        let (mut best, mut hit) = match grid {
            Some((t, (cx, cy))) => (t, if world.known.blocked(cx, cy) { Hit::Known } else { Hit::Unknown }),
            None => (f64::INFINITY, Hit::Nothing),
        };
        let mut vel = DVec2::ZERO;
        if let Some((t, i)) = world.discs.first_hit(position, dir, best.min(limits.1), own) {
            if t < best {
                best = t;
                vel = world.discs.discs[i].velocity;
                hit = if i < world.robots { Hit::Robot } else { Hit::Moving };
            }
        }
        if best > limits.1 || best < limits.0 {
            best = f64::INFINITY;
            vel = DVec2::ZERO;
            hit = Hit::Nothing;
        }
        scan.angles.push(a);
        scan.ranges.push(best);
        scan.hit_velocity.push(vel);
        scan.hits.push(hit);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_angles_span_right_to_left() {
        let a = scan_angles(ScanKind::Paper7);
        assert_eq!(a.len(), 7);
        assert!((a[3]).abs() < 1e-12, "pi/2 is straight ahead");
        assert!((a[0] - PI / 2.0).abs() < 1e-12, "pi is the left");
        assert!((a[6] + PI / 2.0).abs() < 1e-12, "2pi is the right");
    }

    #[test]
    fn grid_cast_hits_cell_face() {
        let g = Grid::from_rows(&["....#"], 1.0, DVec2::ZERO).unwrap();
        let d = cast_grid(&g, DVec2::new(0.5, 0.5), DVec2::new(1.0, 0.0), 10.0).unwrap();
        assert!((d - 3.5).abs() < 1e-12, "{d}");
        assert!(cast_grid(&g, DVec2::new(0.5, 0.5), DVec2::new(1.0, 0.0), 3.0).is_none());
    }
}
