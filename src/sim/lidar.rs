//! LiDAR (model.md §3): rays cast against the true world, exact grid traversal
//! (Amanatides-Woo) for walls and unknown obstacles, exact ray-disc hits for
//! dynamic obstacles and other robots (through [`DiscSet`], the world's
//! index of discs, in [`crate::sim::discs`]).

use crate::sim::discs::DiscSet;
use crate::sim::grid::Grid;
use crate::sim::params::{Params, ScanKind};
use glam::DVec2;
use std::f64::consts::PI;

mod round;
pub use round::{cast_round, round_directions, RoundScratch};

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

/// What a ray hit: for the metrics (a recovery starts at a push from
/// something the planner did not know) and for the remedies beyond the
/// paper. The paper's controller does not use it; a robot with a known map
/// and a localisation could tell a known wall from anything else, as a
/// costmap's static layer does, and nothing more is assumed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum RayHit {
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

impl RayHit {
    /// True for what stays put: walls and unknown static obstacles.
    pub fn is_static(self) -> bool {
        matches!(self, RayHit::Known | RayHit::Unknown)
    }
    /// True for what the planner did not know: unknown obstacles, dynamic ones and robots.
    pub fn is_unforeseen(self) -> bool {
        matches!(self, RayHit::Unknown | RayHit::Robot | RayHit::Moving)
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
    /// What each ray hit (empty for hand-built scans: read as [`RayHit::Nothing`]).
    pub hits: Vec<RayHit>,
    /// The pose the scan was cast from (hit points are placed from it).
    pub pose: crate::sim::kinematics::Pose,
}

impl Scan {
    /// Makes this a scan of no rays from `pose` (the buffers are kept).
    pub fn empty_at(&mut self, pose: crate::sim::kinematics::Pose) {
        self.angles.clear();
        self.ranges.clear();
        self.hit_velocity.clear();
        self.hits.clear();
        self.pose = pose;
    }

    /// What ray `j` hit.
    pub fn hit(&self, j: usize) -> RayHit {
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

impl SensedWorld<'_> {
    /// Whether a ray of range `max` may reach the static world: the grid's
    /// cells are entered at least `clear` out (1e-9 for the rounding of the walk).
    fn walls_within(&self, max: f64) -> bool {
        self.clear.is_nan() || self.clear <= max + 1e-9 * (1.0 + max)
    }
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
    let walls = world.walls_within(limits.1);
    for &a in angles {
        let dir = DVec2::from_angle(theta + a);
        let grid = if walls { cast_grid_cell(world.truth, position, dir, limits.1) } else { None };
        let (mut best, mut hit) = match grid {
            Some((t, (cx, cy))) => (t, if world.known.blocked(cx, cy) { RayHit::Known } else { RayHit::Unknown }),
            None => (f64::INFINITY, RayHit::Nothing),
        };
        let mut vel = DVec2::ZERO;
        if let Some((t, i)) = world.discs.first_hit(position, dir, best.min(limits.1), own) {
            if t < best {
                best = t;
                vel = world.discs.discs[i].velocity;
                hit = if i < world.robots { RayHit::Robot } else { RayHit::Moving };
            }
        }
        if best > limits.1 || best < limits.0 {
            best = f64::INFINITY;
            vel = DVec2::ZERO;
            hit = RayHit::Nothing;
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
