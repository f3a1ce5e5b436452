//! LiDAR (model.md §3): rays cast against the true world, exact grid traversal
//! (Amanatides-Woo) for walls and unknown obstacles, exact ray-disc hits for
//! dynamic obstacles and other robots.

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

/// Weight of one ray in the sums over sensed points (Eq. 4-5 and 27): its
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
    let res = grid.resolution();
    let org = grid.origin();
    let (ux, uy) = ((o.x - org.x) / res, (o.y - org.y) / res);
    let (mut cx, mut cy) = (libm::floor(ux) as i64, libm::floor(uy) as i64);
    if grid.blocked(cx, cy) {
        return Some(0.0);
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
            return Some(t * res);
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

/// The discs of one instant, bucketed on a coarse grid so a ray only tests
/// the discs near its origin.
#[derive(Clone, Debug, Default)]
pub struct DiscSet {
    /// All discs; robots first (index = robot index), then dynamic obstacles.
    pub discs: Vec<Disc>,
    cell: f64,
    min: DVec2,
    cols: usize,
    rows: usize,
    buckets: Vec<Vec<u32>>,
}

impl DiscSet {
    /// Buckets `discs` for queries of radius up to `reach` metres.
    pub fn new(discs: Vec<Disc>, reach: f64) -> DiscSet {
        let cell = reach.max(0.25);
        let mut set = DiscSet { discs, cell, ..Default::default() };
        if set.discs.is_empty() {
            return set;
        }
        let (mut lo, mut hi) =
            (DVec2::new(f64::INFINITY, f64::INFINITY), DVec2::new(f64::NEG_INFINITY, f64::NEG_INFINITY));
        for d in &set.discs {
            lo = DVec2::new(lo.x.min(d.center.x), lo.y.min(d.center.y));
            hi = DVec2::new(hi.x.max(d.center.x), hi.y.max(d.center.y));
        }
        // At most 1024 buckets a side, whatever the spread (far waypoints).
        let cols = ((hi.x - lo.x) / cell).clamp(0.0, 1023.0) as usize + 1;
        let rows = ((hi.y - lo.y) / cell).clamp(0.0, 1023.0) as usize + 1;
        set.min = lo;
        set.cols = cols;
        set.rows = rows;
        set.buckets = vec![Vec::new(); cols * rows];
        for (i, d) in set.discs.iter().enumerate() {
            let b = set.bucket_of(d.center);
            set.buckets[b.1 * cols + b.0].push(i as u32);
        }
        set
    }

    fn bucket_of(&self, p: DVec2) -> (usize, usize) {
        let bx = ((p.x - self.min.x) / self.cell).max(0.0) as usize;
        let by = ((p.y - self.min.y) / self.cell).max(0.0) as usize;
        (bx.min(self.cols - 1), by.min(self.rows - 1))
    }

    /// Calls `f` with the index of every disc whose centre may lie within
    /// `reach` of `p` (the reach given to [`DiscSet::new`] plus the largest radius
    /// fits in the 3x3 neighbourhood when radii are below one bucket).
    pub fn near(&self, p: DVec2, mut f: impl FnMut(usize)) {
        if self.discs.is_empty() {
            return;
        }
        // Buckets clamp at the border, so points outside still see the edge buckets.
        let lo = self.bucket_of(p - DVec2::new(self.cell * 1.5, self.cell * 1.5));
        let hi = self.bucket_of(p + DVec2::new(self.cell * 1.5, self.cell * 1.5));
        for by in lo.1..=hi.1 {
            for bx in lo.0..=hi.0 {
                for &i in &self.buckets[by * self.cols + bx] {
                    f(i as usize);
                }
            }
        }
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
}

/// Casts every ray (`rays` = angles and range limits) from `pose`, skipping
/// disc `own` (the robot itself). Noise, if any, is added by the caller.
pub fn cast_scan(
    truth: &Grid,
    discs: &DiscSet,
    own: Option<usize>,
    pose: crate::sim::kinematics::Pose,
    rays: (&[f64], (f64, f64)),
    scan: &mut Scan,
) {
    let (position, theta) = (pose.position, pose.theta);
    let (angles, limits) = rays;
    scan.angles.clear();
    scan.ranges.clear();
    scan.hit_velocity.clear();
    let mut near: Vec<usize> = Vec::new();
    discs.near(position, |i| {
        if Some(i) != own {
            near.push(i)
        }
    });
    for &a in angles {
        let dir = DVec2::from_angle(theta + a);
        let mut best = cast_grid(truth, position, dir, limits.1).unwrap_or(f64::INFINITY);
        let mut vel = DVec2::ZERO;
        for &i in &near {
            let d = &discs.discs[i];
            if let Some(t) = ray_disc(position, dir, d.center, d.radius) {
                if t < best {
                    best = t;
                    vel = d.velocity;
                }
            }
        }
        if best > limits.1 || best < limits.0 {
            best = f64::INFINITY;
            vel = DVec2::ZERO;
        }
        scan.angles.push(a);
        scan.ranges.push(best);
        scan.hit_velocity.push(vel);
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
