//! Occupancy grids (model.md §1): the known map the planner sees and the true
//! world the LiDAR sees, with text-row parsing, footprint inflation
//! and a Euclidean distance transform.

use glam::DVec2;

/// A binary occupancy grid. Cell (gx, gy) has gx = column from the left and
/// gy = row from the bottom, so world y grows with gy; row 0 of a text map or
/// image (its top row) is gy = height - 1.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    width: usize,
    height: usize,
    resolution: f64,
    origin: DVec2,
    cells: Vec<bool>,
}

/// Largest side a grid may have, in cells (keeps memory bounded on bad input).
pub const MAX_SIDE: usize = 4096;

impl Grid {
    /// An all-free grid; `origin` is the world position of the bottom-left corner.
    pub fn new(width: usize, height: usize, resolution: f64, origin: DVec2) -> Result<Grid, String> {
        if width == 0 || height == 0 {
            return Err(format!("map size {width}x{height}: both sides must be at least 1 cell"));
        }
        if width > MAX_SIDE || height > MAX_SIDE {
            return Err(format!("map size {width}x{height}: at most {MAX_SIDE} cells a side"));
        }
        if !(resolution.is_finite() && resolution > 0.0) {
            return Err(format!("resolution {resolution}: must be a positive number of metres per cell"));
        }
        if !origin.is_finite() {
            return Err("origin: must be two finite numbers".into());
        }
        Ok(Grid { width, height, resolution, origin, cells: vec![false; width * height] })
    }

    /// Parses text rows, top row first: '.', 'G', 'S' free; '#', '@', 'O', 'T', 'W' blocked.
    pub fn from_rows<S: AsRef<str>>(rows: &[S], resolution: f64, origin: DVec2) -> Result<Grid, String> {
        let height = rows.len();
        if height == 0 {
            return Err("map has no rows".into());
        }
        let width = rows[0].as_ref().chars().count();
        let mut g = Grid::new(width, height, resolution, origin)?;
        for (r, row) in rows.iter().enumerate() {
            let row = row.as_ref();
            let n = row.chars().count();
            if n != width {
                return Err(format!("row {r} has {n} cells, row 0 has {width}: all rows must be the same length"));
            }
            let gy = height - 1 - r;
            for (gx, ch) in row.chars().enumerate() {
                let blocked = match ch {
                    '.' | 'G' | 'S' => false,
                    '#' | '@' | 'O' | 'T' | 'W' => true,
                    other => {
                        return Err(format!(
                            "row {r}, column {gx}: unknown map character {other:?} (use '.' for free, '#' for wall)"
                        ))
                    }
                };
                g.cells[gy * width + gx] = blocked;
            }
        }
        Ok(g)
    }

    /// The grid as text rows, top row first ('.' free, '#' blocked).
    pub fn to_rows(&self) -> Vec<String> {
        (0..self.height)
            .rev()
            .map(|gy| (0..self.width).map(|gx| if self.cells[gy * self.width + gx] { '#' } else { '.' }).collect())
            .collect()
    }

    /// Width in cells.
    pub fn width(&self) -> usize {
        self.width
    }
    /// Height in cells.
    pub fn height(&self) -> usize {
        self.height
    }
    /// Metres per cell.
    pub fn resolution(&self) -> f64 {
        self.resolution
    }
    /// World position of the bottom-left corner.
    pub fn origin(&self) -> DVec2 {
        self.origin
    }
    /// The cells, row by row from the bottom (true = blocked).
    pub fn cells(&self) -> &[bool] {
        &self.cells
    }
    /// Number of blocked cells.
    pub fn blocked_count(&self) -> usize {
        self.cells.iter().filter(|&&c| c).count()
    }
    /// True when (gx, gy) is blocked; cells off the map count as blocked.
    pub fn blocked(&self, gx: i64, gy: i64) -> bool {
        if gx < 0 || gy < 0 || gx as usize >= self.width || gy as usize >= self.height {
            return true;
        }
        self.cells[gy as usize * self.width + gx as usize]
    }
    /// Sets a cell; returns false when (gx, gy) is off the map.
    pub fn set(&mut self, gx: i64, gy: i64, blocked: bool) -> bool {
        if gx < 0 || gy < 0 || gx as usize >= self.width || gy as usize >= self.height {
            return false;
        }
        self.cells[gy as usize * self.width + gx as usize] = blocked;
        true
    }
    /// The cell holding world point `p` (possibly off the map).
    pub fn cell_of(&self, p: DVec2) -> (i64, i64) {
        (
            libm::floor((p.x - self.origin.x) / self.resolution) as i64,
            libm::floor((p.y - self.origin.y) / self.resolution) as i64,
        )
    }
    /// True when (gx, gy) lies on the map.
    pub fn contains_cell(&self, gx: i64, gy: i64) -> bool {
        gx >= 0 && gy >= 0 && (gx as usize) < self.width && (gy as usize) < self.height
    }
    /// True when world point `p` lies on the map.
    pub fn contains(&self, p: DVec2) -> bool {
        let (gx, gy) = self.cell_of(p);
        p.is_finite() && self.contains_cell(gx, gy)
    }
    /// World position of the centre of cell (gx, gy).
    pub fn cell_center(&self, gx: i64, gy: i64) -> DVec2 {
        DVec2::new(
            self.origin.x + (gx as f64 + 0.5) * self.resolution,
            self.origin.y + (gy as f64 + 0.5) * self.resolution,
        )
    }
    /// World size of the map (width, height) in metres.
    pub fn extent(&self) -> DVec2 {
        DVec2::new(self.width as f64 * self.resolution, self.height as f64 * self.resolution)
    }
    /// Blocks every cell that overlaps the open box [x0, y0, x1, y1] (world metres).
    pub fn fill_box(&mut self, x0: f64, y0: f64, x1: f64, y1: f64) {
        let eps = 1e-9;
        let (cx0, cy0) = self.cell_of(DVec2::new(x0 + eps, y0 + eps));
        let (cx1, cy1) = self.cell_of(DVec2::new(x1 - eps, y1 - eps));
        for gy in cy0.max(0)..=cy1.min(self.height as i64 - 1) {
            for gx in cx0.max(0)..=cx1.min(self.width as i64 - 1) {
                self.cells[gy as usize * self.width + gx as usize] = true;
            }
        }
    }

    /// Makes this grid a copy of `other`, reusing its memory when the sizes agree.
    pub fn copy_from(&mut self, other: &Grid) {
        (self.width, self.height, self.resolution, self.origin) =
            (other.width, other.height, other.resolution, other.origin);
        self.cells.clone_from(&other.cells);
    }

    /// Distance in metres from each cell centre to the nearest blocked cell
    /// centre (exact Euclidean transform, Felzenszwalb-Huttenlocher); infinite
    /// when the grid has no blocked cell.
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

/// The free cells of a grid as bit lines, for Jump Point Search's
/// word-at-a-time scans (Harabor and Grastien, ICAPS 2014): the rows, and a
/// transposed copy (the columns) for vertical scans. Bit `x + 1` of row `y`
/// (and bit `y + 1` of column `x`) is set when cell (x, y) is free; bit 0,
/// the bits past the end and a zero line before and after each set stand
/// for the blocked cells off the map, so every scan stops on its own.
/// Built once per map and shared by every query on it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BitGrid {
    width: usize,
    height: usize,
    row_words: usize,
    col_words: usize,
    rows: Vec<u64>,
    cols: Vec<u64>,
}

/// Words a line of `len` cells takes: the cells at bits 1..=len, a blocked bit each side.
fn line_words(len: usize) -> usize {
    (len + 2).div_ceil(64)
}

impl BitGrid {
    /// The bit lines of `grid`.
    pub fn new(grid: &Grid) -> BitGrid {
        let mut b = BitGrid::default();
        b.refill(grid);
        b
    }

    /// Makes these the bit lines of `grid`, reusing the memory.
    pub fn refill(&mut self, grid: &Grid) {
        let (w, h) = (grid.width, grid.height);
        (self.width, self.height, self.row_words, self.col_words) = (w, h, line_words(w), line_words(h));
        self.rows.clear();
        self.rows.resize((h + 2) * self.row_words, 0);
        self.cols.clear();
        self.cols.resize((w + 2) * self.col_words, 0);
        for (i, _) in grid.cells.iter().enumerate().filter(|(_, &b)| !b) {
            let (x, y) = (i % w, i / w);
            self.rows[(y + 1) * self.row_words + (x + 1) / 64] |= 1 << ((x + 1) % 64);
            self.cols[(x + 1) * self.col_words + (y + 1) / 64] |= 1 << ((y + 1) % 64);
        }
    }

    /// Width in cells.
    pub fn width(&self) -> usize {
        self.width
    }
    /// Height in cells.
    pub fn height(&self) -> usize {
        self.height
    }

    /// True when (x, y) is on the map and free.
    #[inline]
    pub fn free(&self, x: i64, y: i64) -> bool {
        if (x as u64) >= self.width as u64 || (y as u64) >= self.height as u64 {
            return false;
        }
        let b = x as usize + 1;
        self.rows[(y as usize + 1) * self.row_words + b / 64] >> (b % 64) & 1 == 1
    }

    /// True when (x, y) is free, for cells on the map or one off its edge
    /// (the padding's blocked bits): no range check.
    #[inline]
    pub(crate) fn free_near(&self, x: i64, y: i64) -> bool {
        let b = (x + 1) as usize;
        self.rows[(y + 1) as usize * self.row_words + b / 64] >> (b % 64) & 1 == 1
    }

    /// Rows `y - 1`, `y` and `y + 1` of a row `y` on the map, one after the
    /// other, and the words a row takes.
    #[inline]
    pub(crate) fn rows_around(&self, y: i64) -> (&[u64], usize) {
        let (n, k) = (self.row_words, y as usize * self.row_words);
        (&self.rows[k..k + 3 * n], n)
    }

    /// Columns `x - 1`, `x` and `x + 1` of a column `x` on the map, one
    /// after the other, and the words a column takes.
    #[inline]
    pub(crate) fn cols_around(&self, x: i64) -> (&[u64], usize) {
        let (n, k) = (self.col_words, x as usize * self.col_words);
        (&self.cols[k..k + 3 * n], n)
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

    #[test]
    fn rows_round_trip_top_first() {
        let rows = ["..#", "...", "#.."];
        let g = Grid::from_rows(&rows, 0.05, DVec2::ZERO).unwrap();
        assert!(g.blocked(2, 2));
        assert!(g.blocked(0, 0));
        assert!(!g.blocked(1, 1));
        assert_eq!(g.to_rows(), rows);
    }

    #[test]
    fn ragged_rows_are_rejected() {
        let e = Grid::from_rows(&["...", ".."], 0.05, DVec2::ZERO).unwrap_err();
        assert!(e.contains("row 1"), "{e}");
    }

    #[test]
    fn fill_box_covers_overlapping_cells() {
        let mut g = Grid::new(10, 10, 0.1, DVec2::ZERO).unwrap();
        g.fill_box(0.2, 0.3, 0.4, 0.5);
        assert_eq!(g.blocked_count(), 4);
        assert!(g.blocked(2, 3) && g.blocked(3, 4) && !g.blocked(4, 4));
    }
}
