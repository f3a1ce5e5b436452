//! Planar geometry that glam lacks: angle wrapping, the closest point on a
//! segment, ray-disc intersection and point-box distance. Vectors are glam's
//! `DVec2`, built with glam's `libm` feature; here too all trigonometry and
//! square roots go through `libm`, so native and wasm builds agree to the bit.

use glam::DVec2;
use std::f64::consts::PI;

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
pub fn closest_on_segment(p: DVec2, a: DVec2, b: DVec2) -> (DVec2, f64) {
    let ab = b - a;
    let len_sq = ab.length_squared();
    if len_sq == 0.0 {
        return (a, 0.0);
    }
    let t = ((p - a).dot(ab) / len_sq).clamp(0.0, 1.0);
    (a + ab * t, t)
}

/// Distance along a ray (origin `o`, unit direction `d`) to the first hit of a
/// disc (centre `c`, radius `r`), if the ray starts outside it and hits it.
pub fn ray_disc(o: DVec2, d: DVec2, c: DVec2, r: f64) -> Option<f64> {
    let oc = o - c;
    let b = oc.dot(d);
    let cc = oc.length_squared() - r * r;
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
pub fn point_box_distance(p: DVec2, x0: f64, y0: f64, x1: f64, y1: f64) -> f64 {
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
        let d = ray_disc(DVec2::ZERO, DVec2::new(1.0, 0.0), DVec2::new(2.0, 0.0), 0.5);
        assert!((d.unwrap() - 1.5).abs() < 1e-12);
        assert!(ray_disc(DVec2::ZERO, DVec2::new(-1.0, 0.0), DVec2::new(2.0, 0.0), 0.5).is_none());
        assert!(ray_disc(DVec2::ZERO, DVec2::new(0.0, 1.0), DVec2::new(2.0, 0.0), 0.5).is_none());
    }

    #[test]
    fn point_box_distance_is_zero_inside() {
        assert_eq!(point_box_distance(DVec2::new(1.0, 1.0), 0.0, 0.0, 2.0, 2.0), 0.0);
        assert!((point_box_distance(DVec2::new(3.0, 1.0), 0.0, 0.0, 2.0, 2.0) - 1.0).abs() < 1e-12);
    }
}
