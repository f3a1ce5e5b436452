//! The planned path as a polyline in metres, with arc length, projection of a
//! point onto it, and the reference point of model.md §5.

use crate::sim::geometry::closest_on_segment;
use glam::DVec2;

/// A polyline with cumulative arc length.
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    points: Vec<DVec2>,
    cum: Vec<f64>,
}

impl Path {
    /// A path through `points` (at least one); repeated points are dropped and
    /// collinear interior points merged.
    pub fn new(points: Vec<DVec2>) -> Path {
        let mut pts: Vec<DVec2> = Vec::with_capacity(points.len());
        for p in points {
            if pts.last().is_some_and(|&q: &DVec2| q.distance(p) < 1e-9) {
                continue;
            }
            if pts.len() >= 2 {
                let a = pts[pts.len() - 2];
                let b = pts[pts.len() - 1];
                let (u, v) = (b - a, p - b);
                if u.perp_dot(v).abs() < 1e-9 * u.length() * v.length() && u.dot(v) > 0.0 {
                    pts.pop();
                }
            }
            pts.push(p);
        }
        let mut cum = Vec::with_capacity(pts.len());
        let mut s = 0.0;
        for (i, p) in pts.iter().enumerate() {
            if i > 0 {
                s += p.distance(pts[i - 1]);
            }
            cum.push(s);
        }
        Path { points: pts, cum }
    }
    /// The vertices.
    pub fn points(&self) -> &[DVec2] {
        &self.points
    }
    /// Total length, m.
    pub fn length(&self) -> f64 {
        *self.cum.last().unwrap_or(&0.0)
    }
    /// Last vertex (the goal).
    pub fn end(&self) -> DVec2 {
        *self.points.last().unwrap_or(&DVec2::ZERO)
    }
    fn segment_at(&self, s: f64) -> usize {
        // Index i of the segment [i, i+1] holding arc length s.
        match self.cum.binary_search_by(|c| c.total_cmp(&s)) {
            Ok(i) => i.min(self.points.len().saturating_sub(2)),
            Err(i) => i.saturating_sub(1).min(self.points.len().saturating_sub(2)),
        }
    }
    /// Point at arc length `s` (clamped to the path).
    pub fn point_at(&self, s: f64) -> DVec2 {
        if self.points.len() < 2 {
            return self.end();
        }
        let s = s.clamp(0.0, self.length());
        let i = self.segment_at(s);
        let (a, b) = (self.points[i], self.points[i + 1]);
        let l = self.cum[i + 1] - self.cum[i];
        if l <= 0.0 {
            return a;
        }
        a + (b - a) * ((s - self.cum[i]) / l)
    }
    /// Unit tangent at arc length `s` (zero for a one-point path).
    pub fn tangent_at(&self, s: f64) -> DVec2 {
        if self.points.len() < 2 {
            return DVec2::ZERO;
        }
        let i = self.segment_at(s.clamp(0.0, self.length()));
        let d = self.points[i + 1] - self.points[i];
        let n = d.length();
        if n > 0.0 {
            d * (1.0 / n)
        } else {
            DVec2::ZERO
        }
    }
    /// Closest point of the path to `p` among arc lengths in [`s_lo`, `s_hi`]:
    /// returns (arc length, distance).
    pub fn project(&self, p: DVec2, s_lo: f64, s_hi: f64) -> (f64, f64) {
        if self.points.len() < 2 {
            return (0.0, p.distance(self.end()));
        }
        let (lo, hi) = (s_lo.max(0.0), s_hi.min(self.length()));
        let (i0, i1) = (self.segment_at(lo), self.segment_at(hi.max(lo)));
        let mut best = (lo, f64::INFINITY);
        for i in i0..=i1 {
            let (a, b) = (self.points[i], self.points[i + 1]);
            let (q, t) = closest_on_segment(p, a, b);
            let s = (self.cum[i] + t * (self.cum[i + 1] - self.cum[i])).clamp(lo, hi.max(lo));
            let d = if s == self.cum[i] + t * (self.cum[i + 1] - self.cum[i]) {
                p.distance(q)
            } else {
                p.distance(self.point_at(s))
            };
            if d < best.1 {
                best = (s, d);
            }
        }
        best
    }
}

/// How far (m) the robot's projection onto the path may move in one step.
pub const PROJECTION_WINDOW: f64 = 0.5;

/// The moving reference point x_d on the path (model.md §5, *interpretation*):
/// it advances at the nominal speed, never more than the look-ahead ahead of
/// the robot's projection, and stops at the goal.
#[derive(Clone, Debug, PartialEq)]
pub struct Reference {
    /// Arc length of x_d.
    pub s: f64,
    /// Arc length of the robot's projection onto the path.
    pub s_robot: f64,
}

/// Where the reference stands after one step: x_d, xdot_d and the cross-track error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReferenceState {
    /// Reference position x_d.
    pub position: DVec2,
    /// Reference velocity xdot_d.
    pub velocity: DVec2,
    /// Distance from the robot to the path near its projection.
    pub cross_track: f64,
}

impl Reference {
    /// The reference at the start of the path.
    pub fn new() -> Self {
        Reference { s: 0.0, s_robot: 0.0 }
    }

    /// Advances by `dt` for a robot at `p`.
    /// `motion` is (nominal speed, look-ahead, deceleration): the point slows
    /// to zero at the goal at that deceleration (0: it stops at once).
    pub fn advance(&mut self, path: &Path, p: DVec2, motion: (f64, f64, f64), dt: f64) -> ReferenceState {
        let (nominal_speed, lookahead, decel) = motion;
        // The robot's projection is searched near the previous one (so a
        // path passing close to itself cannot make it jump), and may move
        // back when the robot is pushed back along the path.
        let (s_r, cross) = path.project(p, self.s_robot - PROJECTION_WINDOW, self.s_robot + PROJECTION_WINDOW);
        self.s_robot = s_r;
        let old = self.s;
        let cap = (self.s_robot + lookahead).min(path.length());
        // x_d never moves backwards: while the robot is pushed back it waits,
        // so it is then at most the look-ahead plus the push ahead.
        let left = path.length() - old;
        let speed = if decel > 0.0 { nominal_speed.min(libm::sqrt(2.0 * decel * left)) } else { nominal_speed };
        // Never stall short of the goal: at least a millimetre a second.
        let speed = if left > 0.0 { speed.max(1e-3) } else { 0.0 };
        let new = (old + speed * dt).min(cap).max(old);
        self.s = new;
        let speed = if dt > 0.0 { (new - old) / dt } else { 0.0 };
        ReferenceState { position: path.point_at(new), velocity: path.tangent_at(new) * speed, cross_track: cross }
    }
}

impl Reference {
    /// Holds x_d at arc length `s` (at most the robot's projection), at rest:
    /// the robot, pulled back along the path it came by, backs out of the way
    /// (the right of way of `yield_time`, beyond the paper). Once the hold
    /// ends, [`Reference::advance`] moves x_d on from there.
    pub fn hold(&mut self, path: &Path, p: DVec2, s: f64) -> ReferenceState {
        let (s_r, cross) = path.project(p, self.s_robot - PROJECTION_WINDOW, self.s_robot + PROJECTION_WINDOW);
        self.s_robot = s_r;
        self.s = s.clamp(0.0, path.length());
        ReferenceState { position: path.point_at(self.s), velocity: DVec2::ZERO, cross_track: cross }
    }
}

impl Default for Reference {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn l_path() -> Path {
        Path::new(vec![DVec2::new(0.0, 0.0), DVec2::new(1.0, 0.0), DVec2::new(2.0, 0.0), DVec2::new(2.0, 1.0)])
    }

    #[test]
    fn collinear_points_merge() {
        assert_eq!(l_path().points().len(), 3);
        assert!((l_path().length() - 3.0).abs() < 1e-12);
    }

    #[test]
    fn point_and_projection() {
        let p = l_path();
        assert_eq!(p.point_at(2.5), DVec2::new(2.0, 0.5));
        let (s, d) = p.project(DVec2::new(1.0, 0.3), 0.0, 3.0);
        assert!((s - 1.0).abs() < 1e-12 && (d - 0.3).abs() < 1e-12);
    }

    #[test]
    fn reference_respects_lookahead_and_stops_at_end() {
        let p = l_path();
        let mut r = Reference::new();
        for _ in 0..1000 {
            r.advance(&p, DVec2::ZERO, (0.15, 1.5, 0.0), 0.02);
        }
        assert!((r.s - 1.5).abs() < 1e-9, "held at the look-ahead: {}", r.s);
        for _ in 0..1000 {
            r.advance(&p, DVec2::new(2.0, 1.0), (0.15, 1.5, 0.05), 0.02);
        }
        let st = r.advance(&p, DVec2::new(2.0, 1.0), (0.15, 1.5, 0.05), 0.02);
        assert_eq!(st.velocity, DVec2::ZERO);
        assert_eq!(st.position, DVec2::new(2.0, 1.0));
    }
}
