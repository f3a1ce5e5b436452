//! The exact Euclidean distance transform of a grid (Felzenszwalb and
//! Huttenlocher) and the inflation of its walls by a footprint.

use super::Grid;

impl Grid {
    /// Distance in metres from each cell centre to the nearest blocked cell
    /// centre (exact Euclidean transform, Felzenszwalb-Huttenlocher); infinite
    /// when the grid has no blocked cell.
    ///
    /// ```
    /// use avi_playground::sim::grid::Grid;
    /// use glam::DVec2;
    ///
    /// let g = Grid::from_rows(&["#....", "....."], 0.1, DVec2::ZERO).unwrap();
    /// let d = g.distance_transform();
    /// // Row by row from the bottom: the wall is cell (0, 1), index 5.
    /// assert_eq!(d[5], 0.0);
    /// assert!((d[9] - 0.4).abs() < 1e-12, "four cells right of it");
    /// assert!((d[1] - 0.1 * 2f64.sqrt()).abs() < 1e-12, "one cell down and right");
    /// assert!(Grid::new(3, 3, 0.1, DVec2::ZERO).unwrap().distance_transform().iter().all(|d| d.is_infinite()));
    /// ```
    pub fn distance_transform(&self) -> Vec<f64> {
        let (w, h) = (self.width, self.height);
        let inf = 1e20;
        let mut d: Vec<f64> = self.cells.iter().map(|&b| if b { 0.0 } else { inf }).collect();
        let n = w.max(h);
        let (mut f, mut out) = (vec![0.0; n], vec![0.0; n]);
        let (mut v, mut z) = (vec![0usize; n], vec![0.0; n + 1]);
        for gx in 0..w {
            for gy in 0..h {
                f[gy] = d[gy * w + gx];
            }
            edt_1d(&f[..h], &mut out[..h], &mut v, &mut z);
            for gy in 0..h {
                d[gy * w + gx] = out[gy];
            }
        }
        for gy in 0..h {
            f[..w].copy_from_slice(&d[gy * w..gy * w + w]);
            edt_1d(&f[..w], &mut out[..w], &mut v, &mut z);
            d[gy * w..gy * w + w].copy_from_slice(&out[..w]);
        }
        let r = self.resolution;
        d.iter().map(|&s| if s >= inf { f64::INFINITY } else { libm::sqrt(s) * r }).collect()
    }

    /// The grid with every cell blocked whose centre lies within `radius`
    /// metres of a blocked cell or of the map's edge (model.md §4: plan on the
    /// inflated map).
    ///
    /// ```
    /// use avi_playground::sim::grid::Grid;
    /// use glam::DVec2;
    ///
    /// // A wall cell in the middle of a 7 x 7 room of 0.1 m cells.
    /// let mut g = Grid::new(7, 7, 0.1, DVec2::ZERO).unwrap();
    /// g.set(3, 3, true);
    /// let inflated = g.inflate(0.1);
    /// assert!(inflated.blocked(3, 4) && inflated.blocked(4, 4), "the wall's neighbours, diagonal too");
    /// assert!(!inflated.blocked(3, 5), "two cells off stays free");
    /// assert!(inflated.blocked(0, 3), "the map's edge counts as a wall");
    /// assert_eq!(g.inflate(0.0), g);
    /// ```
    pub fn inflate(&self, radius: f64) -> Grid {
        if radius <= 0.0 {
            return self.clone();
        }
        let dt = self.distance_transform();
        // A blocked cell's edge is half a cell nearer than its centre.
        let limit = radius + 0.5 * self.resolution;
        let mut g = self.clone();
        let (w, h, r) = (self.width, self.height, self.resolution);
        for (i, (c, &d)) in g.cells.iter_mut().zip(&dt).enumerate() {
            // The map's border counts as a wall, as it does for the LiDAR and
            // the clearance: the nearest off-map cell centre is one cell out.
            let (gx, gy) = (i % w, i / w);
            let border = (gx.min(w - 1 - gx).min(gy).min(h - 1 - gy) + 1) as f64 * r;
            *c = d < limit || border < limit;
        }
        g
    }
}

/// One-dimensional squared distance transform of sampled function `f`.
fn edt_1d(f: &[f64], out: &mut [f64], v: &mut [usize], z: &mut [f64]) {
    let n = f.len();
    let mut k = 0usize;
    v[0] = 0;
    z[0] = f64::NEG_INFINITY;
    z[1] = f64::INFINITY;
    for q in 1..n {
        let qf = q as f64;
        loop {
            let p = v[k];
            let pf = p as f64;
            let s = ((f[q] + qf * qf) - (f[p] + pf * pf)) / (2.0 * qf - 2.0 * pf);
            if s <= z[k] && k > 0 {
                k -= 1;
                continue;
            }
            if s <= z[k] {
                // k == 0 and the new parabola dominates from -inf
                v[0] = q;
                z[0] = f64::NEG_INFINITY;
                z[1] = f64::INFINITY;
                break;
            }
            k += 1;
            v[k] = q;
            z[k] = s;
            z[k + 1] = f64::INFINITY;
            break;
        }
    }
    k = 0;
    for (q, o) in out.iter_mut().enumerate() {
        let qf = q as f64;
        while z[k + 1] < qf {
            k += 1;
        }
        let p = v[k] as f64;
        *o = (qf - p) * (qf - p) + f[v[k]];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    fn brute(g: &Grid) -> Vec<f64> {
        let mut out = vec![f64::INFINITY; g.width * g.height];
        for y in 0..g.height {
            for x in 0..g.width {
                for by in 0..g.height {
                    for bx in 0..g.width {
                        if g.cells[by * g.width + bx] {
                            let dx = x as f64 - bx as f64;
                            let dy = y as f64 - by as f64;
                            let d = libm::sqrt(dx * dx + dy * dy) * g.resolution;
                            out[y * g.width + x] = out[y * g.width + x].min(d);
                        }
                    }
                }
            }
        }
        out
    }

    #[test]
    fn distance_transform_matches_brute_force() {
        let mut g = Grid::new(13, 9, 0.1, DVec2::ZERO).unwrap();
        let mut r = crate::sim::rng::Rng::new(5);
        for i in 0..g.cells.len() {
            g.cells[i] = r.uniform() < 0.12;
        }
        let a = g.distance_transform();
        let b = brute(&g);
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 1e-9, "{x} vs {y}");
        }
    }
}
