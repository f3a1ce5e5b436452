//! Dynamic obstacles (model.md §1): discs moving along waypoint polylines.

use glam::DVec2;
use serde::{Deserialize, Serialize};

/// How a dynamic obstacle goes along its waypoints.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MotionMode {
    /// Round the closed polygon (last waypoint back to the first), forever.
    Loop,
    /// Back and forth along the polyline, forever.
    PingPong,
    /// Once along the polyline, then stays at the last waypoint.
    Once,
}

/// A disc moving at constant speed along waypoints; its position is a pure
/// function of time, so a run can be reset or replayed exactly.
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicObstacle {
    /// Radius, m.
    pub radius: f64,
    /// Speed along the route, m/s.
    pub speed: f64,
    /// Route mode.
    pub mode: MotionMode,
    /// Time before it starts moving, s.
    pub start_delay: f64,
    /// Route vertices (at least one).
    pub waypoints: Vec<DVec2>,
    cum: Vec<f64>,
}

impl DynamicObstacle {
    /// Builds an obstacle; the route is closed for `Loop`.
    pub fn new(radius: f64, speed: f64, mode: MotionMode, start_delay: f64, waypoints: Vec<DVec2>) -> Self {
        let mut route = waypoints.clone();
        if mode == MotionMode::Loop && route.len() > 1 {
            route.push(route[0]);
        }
        let mut cum = vec![0.0];
        for i in 1..route.len() {
            cum.push(cum[i - 1] + route[i].distance(route[i - 1]));
        }
        DynamicObstacle { radius, speed, mode, start_delay, waypoints, cum }
    }

    fn route_point(&self, i: usize) -> DVec2 {
        self.waypoints[i % self.waypoints.len()]
    }

    fn at_arc(&self, s: f64) -> DVec2 {
        let n = self.cum.len();
        if n < 2 {
            return self.waypoints.first().copied().unwrap_or(DVec2::ZERO);
        }
        let i = match self.cum.binary_search_by(|c| c.total_cmp(&s)) {
            Ok(i) => i.min(n - 2),
            Err(i) => i.saturating_sub(1).min(n - 2),
        };
        let (a, b) = (self.route_point(i), self.route_point(i + 1));
        let l = self.cum[i + 1] - self.cum[i];
        if l <= 0.0 {
            a
        } else {
            a + (b - a) * (((s - self.cum[i]) / l).clamp(0.0, 1.0))
        }
    }

    /// Position at time `t`.
    pub fn position(&self, t: f64) -> DVec2 {
        let total = *self.cum.last().unwrap_or(&0.0);
        let travelled = self.speed * (t - self.start_delay).max(0.0);
        if total <= 0.0 {
            return self.at_arc(0.0);
        }
        let s = match self.mode {
            MotionMode::Once => travelled.min(total),
            MotionMode::Loop => travelled - total * libm::floor(travelled / total),
            MotionMode::PingPong => {
                let period = 2.0 * total;
                let u = travelled - period * libm::floor(travelled / period);
                if u <= total {
                    u
                } else {
                    period - u
                }
            }
        };
        self.at_arc(s)
    }

    /// Velocity at time `t` (finite difference over 1 ms, exact on straight parts).
    pub fn velocity(&self, t: f64) -> DVec2 {
        let h = 1e-3;
        (self.position(t + h) - self.position(t)) * (1.0 / h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ping_pong_returns() {
        let o =
            DynamicObstacle::new(0.2, 1.0, MotionMode::PingPong, 1.0, vec![DVec2::new(0.0, 0.0), DVec2::new(2.0, 0.0)]);
        assert_eq!(o.position(0.5), DVec2::new(0.0, 0.0));
        assert_eq!(o.position(2.0), DVec2::new(1.0, 0.0));
        assert_eq!(o.position(3.0), DVec2::new(2.0, 0.0));
        assert_eq!(o.position(4.0), DVec2::new(1.0, 0.0));
    }

    #[test]
    fn loop_closes_and_once_stops() {
        let pts = vec![DVec2::new(0.0, 0.0), DVec2::new(1.0, 0.0), DVec2::new(1.0, 1.0)];
        let l = DynamicObstacle::new(0.1, 1.0, MotionMode::Loop, 0.0, pts.clone());
        let per = 2.0 + std::f64::consts::SQRT_2;
        assert!(l.position(per + 0.5).distance(DVec2::new(0.5, 0.0)) < 1e-9);
        let o = DynamicObstacle::new(0.1, 1.0, MotionMode::Once, 0.0, pts);
        assert_eq!(o.position(100.0), DVec2::new(1.0, 1.0));
    }
}
