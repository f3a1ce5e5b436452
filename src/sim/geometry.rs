//! Planar geometry: vectors, angles and segment helpers (all trigonometry and
//! square roots through `libm`, so native and wasm builds agree to the bit).

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::ops::{Add, AddAssign, Mul, Neg, Sub};

/// A point or vector in the world frame (x right, y up), in metres.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Vec2 {
    /// x component.
    pub x: f64,
    /// y component.
    pub y: f64,
}

impl Vec2 {
    /// The zero vector.
    pub const ZERO: Vec2 = Vec2 { x: 0.0, y: 0.0 };
    /// Builds a vector from its components.
    pub const fn new(x: f64, y: f64) -> Self {
        Vec2 { x, y }
    }
    /// Unit vector at angle `a` from the x axis.
    pub fn from_angle(a: f64) -> Self {
        Vec2::new(libm::cos(a), libm::sin(a))
    }
    /// Dot product.
    pub fn dot(self, o: Vec2) -> f64 {
        self.x * o.x + self.y * o.y
    }
    /// z component of the cross product.
    pub fn cross(self, o: Vec2) -> f64 {
        self.x * o.y - self.y * o.x
    }
    /// Euclidean length.
    pub fn norm(self) -> f64 {
        libm::sqrt(self.x * self.x + self.y * self.y)
    }
    /// Squared length.
    pub fn norm_sq(self) -> f64 {
        self.x * self.x + self.y * self.y
    }
    /// Angle from the x axis.
    pub fn angle(self) -> f64 {
        libm::atan2(self.y, self.x)
    }
    /// Distance to another point.
    pub fn dist(self, o: Vec2) -> f64 {
        (self - o).norm()
    }
    /// The vector turned a quarter turn clockwise (to the right).
    pub fn right_perp(self) -> Vec2 {
        Vec2::new(self.y, -self.x)
    }
    /// The vector scaled down to length `max` if longer.
    pub fn clamp_norm(self, max: f64) -> Vec2 {
        let n = self.norm();
        if n > max && n > 0.0 {
            self * (max / n)
        } else {
            self
        }
    }
    /// True when both components are finite.
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
}

impl Add for Vec2 {
    type Output = Vec2;
    fn add(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x + o.x, self.y + o.y)
    }
}
impl AddAssign for Vec2 {
    fn add_assign(&mut self, o: Vec2) {
        self.x += o.x;
        self.y += o.y;
    }
}
impl Sub for Vec2 {
    type Output = Vec2;
    fn sub(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x - o.x, self.y - o.y)
    }
}
impl Mul<f64> for Vec2 {
    type Output = Vec2;
    fn mul(self, s: f64) -> Vec2 {
        Vec2::new(self.x * s, self.y * s)
    }
}
impl Neg for Vec2 {
    type Output = Vec2;
    fn neg(self) -> Vec2 {
        Vec2::new(-self.x, -self.y)
    }
}

/// Wraps an angle into (-pi, pi].
pub fn wrap_angle(a: f64) -> f64 {
    if a > -PI && a <= PI {
        return a;
    }
    let two_pi = 2.0 * PI;
    let mut r = a - two_pi * libm::floor((a + PI) / two_pi);
    if r <= -PI {
        r += two_pi;
    }
    if r > PI {
        r -= two_pi;
    }
    r
}

/// Closest point to `p` on segment `a`-`b`, with its parameter in [0, 1].
pub fn closest_on_segment(p: Vec2, a: Vec2, b: Vec2) -> (Vec2, f64) {
    let ab = b - a;
    let len_sq = ab.norm_sq();
    if len_sq == 0.0 {
        return (a, 0.0);
    }
    let t = ((p - a).dot(ab) / len_sq).clamp(0.0, 1.0);
    (a + ab * t, t)
}

/// Distance along a ray (origin `o`, unit direction `d`) to the first hit of a
/// disc (centre `c`, radius `r`), if the ray starts outside it and hits it.
pub fn ray_disc(o: Vec2, d: Vec2, c: Vec2, r: f64) -> Option<f64> {
    let oc = o - c;
    let b = oc.dot(d);
    let cc = oc.norm_sq() - r * r;
    if cc <= 0.0 {
        return Some(0.0); // inside the disc
    }
    if b > 0.0 {
        return None; // pointing away
    }
    let disc = b * b - cc;
    if disc < 0.0 {
        return None;
    }
    Some(-b - libm::sqrt(disc))
}

/// Distance from point `p` to the axis-aligned box [x0, y0, x1, y1] (0 inside).
pub fn point_box_distance(p: Vec2, x0: f64, y0: f64, x1: f64, y1: f64) -> f64 {
    let dx = (x0 - p.x).max(0.0).max(p.x - x1);
    let dy = (y0 - p.y).max(0.0).max(p.y - y1);
    libm::sqrt(dx * dx + dy * dy)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_angle_stays_in_range() {
        for k in -20..20 {
            let a = k as f64 * 0.77;
            let w = wrap_angle(a);
            assert!(w > -PI && w <= PI, "{a} -> {w}");
            assert!((libm::sin(w) - libm::sin(a)).abs() < 1e-9);
            assert!((libm::cos(w) - libm::cos(a)).abs() < 1e-9);
        }
        assert_eq!(wrap_angle(-PI), PI);
    }

    #[test]
    fn ray_disc_hits_front_surface() {
        let d = ray_disc(Vec2::ZERO, Vec2::new(1.0, 0.0), Vec2::new(2.0, 0.0), 0.5);
        assert!((d.unwrap() - 1.5).abs() < 1e-12);
        assert!(ray_disc(Vec2::ZERO, Vec2::new(-1.0, 0.0), Vec2::new(2.0, 0.0), 0.5).is_none());
        assert!(ray_disc(Vec2::ZERO, Vec2::new(0.0, 1.0), Vec2::new(2.0, 0.0), 0.5).is_none());
    }

    #[test]
    fn point_box_distance_is_zero_inside() {
        assert_eq!(point_box_distance(Vec2::new(1.0, 1.0), 0.0, 0.0, 2.0, 2.0), 0.0);
        assert!((point_box_distance(Vec2::new(3.0, 1.0), 0.0, 0.0, 2.0, 2.0) - 1.0).abs() < 1e-12);
    }
}
