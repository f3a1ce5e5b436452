//! Occupancy grids (model.md §1): the known map the planner sees and the true
//! world the LiDAR sees, with text-row parsing, footprint inflation and a
//! Euclidean distance transform (in `distance.rs`); and their bit lines for
//! Jump Point Search ([`BitGrid`], in [`bits`]).

use glam::DVec2;

pub mod bits;
mod distance;

pub use bits::BitGrid;

/// A binary occupancy grid. Cell (gx, gy) has gx = column from the left and
/// gy = row from the bottom, so world y grows with gy; row 0 of a text map or
/// image (its top row) is gy = height - 1.
///
/// ```
/// use avi_playground::sim::grid::Grid;
/// use glam::DVec2;
///
/// // Three rows, top first: a wall cell top right and bottom left.
/// let g = Grid::from_rows(&["..#", "...", "#.."], 0.5, DVec2::new(10.0, 0.0)).unwrap();
/// assert!(g.blocked(2, 2) && g.blocked(0, 0) && !g.blocked(1, 1));
/// // World (10.25, 0.25) is the bottom-left cell.
/// assert_eq!(g.cell_of(DVec2::new(10.25, 0.25)), (0, 0));
/// ```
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

/// Why a grid cannot be built ([`Grid::new`], [`Grid::from_rows`]). Its
/// message names the value: `map size 0x3: both sides must be at least 1 cell`.
#[derive(Clone, Debug, PartialEq)]
pub enum GridError {
    /// A side of no cells.
    EmptySide {
        /// Width asked for, cells.
        width: usize,
        /// Height asked for, cells.
        height: usize,
    },
    /// A side over [`MAX_SIDE`].
    TooLarge {
        /// Width asked for, cells.
        width: usize,
        /// Height asked for, cells.
        height: usize,
    },
    /// Metres per cell not a positive finite number.
    Resolution(f64),
    /// An origin that is not two finite numbers.
    Origin,
    /// Text with no rows.
    NoRows,
    /// A text row of another length than the first.
    Ragged {
        /// The row, from 0 at the top.
        row: usize,
        /// Its cells.
        cells: usize,
        /// The first row's cells.
        width: usize,
    },
    /// A character that is neither free nor blocked.
    Character {
        /// The row, from 0 at the top.
        row: usize,
        /// The column, from 0 at the left.
        column: usize,
        /// The character.
        found: char,
    },
}

impl std::fmt::Display for GridError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            GridError::EmptySide { width, height } => {
                write!(f, "map size {width}x{height}: both sides must be at least 1 cell")
            }
            GridError::TooLarge { width, height } => {
                write!(f, "map size {width}x{height}: at most {MAX_SIDE} cells a side")
            }
            GridError::Resolution(r) => write!(f, "resolution {r}: must be a positive number of metres per cell"),
            GridError::Origin => f.write_str("origin: must be two finite numbers"),
            GridError::NoRows => f.write_str("map has no rows"),
            GridError::Ragged { row, cells, width } => {
                write!(f, "row {row} has {cells} cells, row 0 has {width}: all rows must be the same length")
            }
            GridError::Character { row, column, found } => write!(
                f,
                "row {row}, column {column}: unknown map character {found:?} (use '.' for free, '#' for wall)"
            ),
        }
    }
}

impl std::error::Error for GridError {}

impl From<GridError> for String {
    fn from(e: GridError) -> String {
        e.to_string()
    }
}

impl Grid {
    /// An all-free grid; `origin` is the world position of the bottom-left corner.
    ///
    /// ```
    /// use avi_playground::sim::grid::{Grid, GridError};
    /// use glam::DVec2;
    ///
    /// let g = Grid::new(4, 3, 0.05, DVec2::ZERO).unwrap();
    /// assert_eq!((g.width(), g.height(), g.blocked_count()), (4, 3, 0));
    /// let e = Grid::new(0, 3, 0.05, DVec2::ZERO).unwrap_err();
    /// assert_eq!(e, GridError::EmptySide { width: 0, height: 3 });
    /// assert_eq!(e.to_string(), "map size 0x3: both sides must be at least 1 cell");
    /// assert_eq!(Grid::new(4, 3, -1.0, DVec2::ZERO), Err(GridError::Resolution(-1.0)));
    /// ```
    pub fn new(width: usize, height: usize, resolution: f64, origin: DVec2) -> Result<Grid, GridError> {
        if width == 0 || height == 0 {
            return Err(GridError::EmptySide { width, height });
        }
        if width > MAX_SIDE || height > MAX_SIDE {
            return Err(GridError::TooLarge { width, height });
        }
        if !(resolution.is_finite() && resolution > 0.0) {
            return Err(GridError::Resolution(resolution));
        }
        if !origin.is_finite() {
            return Err(GridError::Origin);
        }
        Ok(Grid { width, height, resolution, origin, cells: vec![false; width * height] })
    }

    /// Parses text rows, top row first: '.', 'G', 'S' free; '#', '@', 'O', 'T', 'W' blocked.
    ///
    /// ```
    /// use avi_playground::sim::grid::{Grid, GridError};
    /// use glam::DVec2;
    ///
    /// let g = Grid::from_rows(&["#.", ".."], 0.1, DVec2::ZERO).unwrap();
    /// assert!(g.blocked(0, 1), "the top row is the highest gy");
    /// let ragged = Grid::from_rows(&["...", ".."], 0.1, DVec2::ZERO).unwrap_err();
    /// assert_eq!(ragged, GridError::Ragged { row: 1, cells: 2, width: 3 });
    /// let odd = Grid::from_rows(&[".x"], 0.1, DVec2::ZERO).unwrap_err();
    /// assert_eq!(odd, GridError::Character { row: 0, column: 1, found: 'x' });
    /// ```
    pub fn from_rows<S: AsRef<str>>(rows: &[S], resolution: f64, origin: DVec2) -> Result<Grid, GridError> {
        let height = rows.len();
        if height == 0 {
            return Err(GridError::NoRows);
        }
        let width = rows[0].as_ref().chars().count();
        let mut g = Grid::new(width, height, resolution, origin)?;
        for (r, row) in rows.iter().enumerate() {
            let row = row.as_ref();
            let n = row.chars().count();
            if n != width {
                return Err(GridError::Ragged { row: r, cells: n, width });
            }
            let gy = height - 1 - r;
            for (gx, ch) in row.chars().enumerate() {
                let blocked = match ch {
                    '.' | 'G' | 'S' => false,
                    '#' | '@' | 'O' | 'T' | 'W' => true,
                    found => return Err(GridError::Character { row: r, column: gx, found }),
                };
                g.cells[gy * width + gx] = blocked;
            }
        }
        Ok(g)
    }

    /// The grid as text rows, top row first ('.' free, '#' blocked).
    ///
    /// ```
    /// use avi_playground::sim::grid::Grid;
    /// use glam::DVec2;
    ///
    /// let g = Grid::from_rows(&["@.G", "T.."], 0.05, DVec2::ZERO).unwrap();
    /// assert_eq!(g.to_rows(), ["#..", "#.."]);
    /// ```
    pub fn to_rows(&self) -> Vec<String> {
        (0..self.height)
            .rev()
            .map(|gy| (0..self.width).map(|gx| if self.cells[gy * self.width + gx] { '#' } else { '.' }).collect())
            .collect()
    }

    /// Width in cells.
    ///
    /// ```
    /// # use avi_playground::sim::grid::Grid;
    /// # use glam::DVec2;
    /// assert_eq!(Grid::new(7, 2, 0.05, DVec2::ZERO).unwrap().width(), 7);
    /// ```
    pub fn width(&self) -> usize {
        self.width
    }
    /// Height in cells.
    ///
    /// ```
    /// # use avi_playground::sim::grid::Grid;
    /// # use glam::DVec2;
    /// assert_eq!(Grid::new(7, 2, 0.05, DVec2::ZERO).unwrap().height(), 2);
    /// ```
    pub fn height(&self) -> usize {
        self.height
    }
    /// Metres per cell.
    ///
    /// ```
    /// # use avi_playground::sim::grid::Grid;
    /// # use glam::DVec2;
    /// assert_eq!(Grid::new(7, 2, 0.25, DVec2::ZERO).unwrap().resolution(), 0.25);
    /// ```
    pub fn resolution(&self) -> f64 {
        self.resolution
    }
    /// World position of the bottom-left corner.
    ///
    /// ```
    /// # use avi_playground::sim::grid::Grid;
    /// # use glam::DVec2;
    /// let g = Grid::new(7, 2, 0.25, DVec2::new(-1.0, 2.0)).unwrap();
    /// assert_eq!(g.origin(), DVec2::new(-1.0, 2.0));
    /// ```
    pub fn origin(&self) -> DVec2 {
        self.origin
    }
    /// The cells, row by row from the bottom (true = blocked).
    ///
    /// ```
    /// # use avi_playground::sim::grid::Grid;
    /// # use glam::DVec2;
    /// let g = Grid::from_rows(&["#.", ".."], 0.1, DVec2::ZERO).unwrap();
    /// assert_eq!(g.cells(), [false, false, true, false]);
    /// ```
    pub fn cells(&self) -> &[bool] {
        &self.cells
    }
    /// Number of blocked cells.
    ///
    /// ```
    /// # use avi_playground::sim::grid::Grid;
    /// # use glam::DVec2;
    /// assert_eq!(Grid::from_rows(&["##.", "#.."], 0.1, DVec2::ZERO).unwrap().blocked_count(), 3);
    /// ```
    pub fn blocked_count(&self) -> usize {
        self.cells.iter().filter(|&&c| c).count()
    }
    /// True when (gx, gy) is blocked; cells off the map count as blocked.
    ///
    /// ```
    /// # use avi_playground::sim::grid::Grid;
    /// # use glam::DVec2;
    /// let g = Grid::new(2, 2, 0.1, DVec2::ZERO).unwrap();
    /// assert!(!g.blocked(1, 1));
    /// assert!(g.blocked(-1, 0) && g.blocked(2, 0), "off the map is a wall");
    /// ```
    pub fn blocked(&self, gx: i64, gy: i64) -> bool {
        if gx < 0 || gy < 0 || gx as usize >= self.width || gy as usize >= self.height {
            return true;
        }
        self.cells[gy as usize * self.width + gx as usize]
    }
    /// Sets a cell; returns false when (gx, gy) is off the map.
    ///
    /// ```
    /// # use avi_playground::sim::grid::Grid;
    /// # use glam::DVec2;
    /// let mut g = Grid::new(2, 2, 0.1, DVec2::ZERO).unwrap();
    /// assert!(g.set(1, 0, true) && g.blocked(1, 0));
    /// assert!(!g.set(5, 0, true));
    /// assert_eq!(g.blocked_count(), 1);
    /// ```
    pub fn set(&mut self, gx: i64, gy: i64, blocked: bool) -> bool {
        if gx < 0 || gy < 0 || gx as usize >= self.width || gy as usize >= self.height {
            return false;
        }
        self.cells[gy as usize * self.width + gx as usize] = blocked;
        true
    }
    /// The cell holding world point `p` (possibly off the map).
    ///
    /// ```
    /// # use avi_playground::sim::grid::Grid;
    /// # use glam::DVec2;
    /// let g = Grid::new(4, 4, 0.5, DVec2::new(1.0, 1.0)).unwrap();
    /// assert_eq!(g.cell_of(DVec2::new(2.2, 1.1)), (2, 0));
    /// assert_eq!(g.cell_of(DVec2::new(0.9, 1.1)), (-1, 0), "left of the origin");
    /// ```
    pub fn cell_of(&self, p: DVec2) -> (i64, i64) {
        (
            libm::floor((p.x - self.origin.x) / self.resolution) as i64,
            libm::floor((p.y - self.origin.y) / self.resolution) as i64,
        )
    }
    /// True when (gx, gy) lies on the map.
    ///
    /// ```
    /// # use avi_playground::sim::grid::Grid;
    /// # use glam::DVec2;
    /// let g = Grid::new(3, 2, 0.1, DVec2::ZERO).unwrap();
    /// assert!(g.contains_cell(2, 1) && !g.contains_cell(3, 1) && !g.contains_cell(0, -1));
    /// ```
    pub fn contains_cell(&self, gx: i64, gy: i64) -> bool {
        gx >= 0 && gy >= 0 && (gx as usize) < self.width && (gy as usize) < self.height
    }
    /// True when world point `p` lies on the map.
    ///
    /// ```
    /// # use avi_playground::sim::grid::Grid;
    /// # use glam::DVec2;
    /// let g = Grid::new(3, 2, 1.0, DVec2::ZERO).unwrap();
    /// assert!(g.contains(DVec2::new(2.5, 1.5)) && !g.contains(DVec2::new(3.0, 0.5)));
    /// assert!(!g.contains(DVec2::new(f64::NAN, 0.5)));
    /// ```
    pub fn contains(&self, p: DVec2) -> bool {
        let (gx, gy) = self.cell_of(p);
        p.is_finite() && self.contains_cell(gx, gy)
    }
    /// World position of the centre of cell (gx, gy).
    ///
    /// ```
    /// # use avi_playground::sim::grid::Grid;
    /// # use glam::DVec2;
    /// let g = Grid::new(3, 2, 0.5, DVec2::new(1.0, 0.0)).unwrap();
    /// assert_eq!(g.cell_center(1, 0), DVec2::new(1.75, 0.25));
    /// assert_eq!(g.cell_of(g.cell_center(2, 1)), (2, 1));
    /// ```
    pub fn cell_center(&self, gx: i64, gy: i64) -> DVec2 {
        DVec2::new(
            self.origin.x + (gx as f64 + 0.5) * self.resolution,
            self.origin.y + (gy as f64 + 0.5) * self.resolution,
        )
    }
    /// World size of the map (width, height) in metres.
    ///
    /// ```
    /// # use avi_playground::sim::grid::Grid;
    /// # use glam::DVec2;
    /// assert_eq!(Grid::new(40, 20, 0.05, DVec2::ZERO).unwrap().extent(), DVec2::new(2.0, 1.0));
    /// ```
    pub fn extent(&self) -> DVec2 {
        DVec2::new(self.width as f64 * self.resolution, self.height as f64 * self.resolution)
    }
    /// The distance (m) from `p` to the nearest edge of the map, negative off the map.
    ///
    /// ```
    /// use avi_playground::sim::grid::Grid;
    /// use glam::DVec2;
    /// let g = Grid::new(40, 20, 0.1, DVec2::new(1.0, 0.0)).unwrap();
    /// assert!((g.edge_distance(DVec2::new(2.0, 0.5)) - 0.5).abs() < 1e-12);
    /// assert!(g.edge_distance(DVec2::new(0.5, 1.0)) < 0.0);
    /// ```
    pub fn edge_distance(&self, p: DVec2) -> f64 {
        let (o, e) = (self.origin, self.extent());
        (p.x - o.x).min(o.x + e.x - p.x).min(p.y - o.y).min(o.y + e.y - p.y)
    }
    /// Blocks every cell that overlaps the open box [x0, y0, x1, y1] (world metres).
    ///
    /// ```
    /// # use avi_playground::sim::grid::Grid;
    /// # use glam::DVec2;
    /// let mut g = Grid::new(10, 10, 0.1, DVec2::ZERO).unwrap();
    /// // A box 0.2 m square on cell edges covers 2 x 2 cells, not the ones it only touches.
    /// g.fill_box(0.2, 0.3, 0.4, 0.5);
    /// assert_eq!(g.blocked_count(), 4);
    /// assert!(g.blocked(2, 3) && g.blocked(3, 4) && !g.blocked(4, 4));
    /// ```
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
    ///
    /// ```
    /// # use avi_playground::sim::grid::Grid;
    /// # use glam::DVec2;
    /// let other = Grid::from_rows(&["#..", "..#"], 0.2, DVec2::ONE).unwrap();
    /// let mut g = Grid::new(1, 1, 0.05, DVec2::ZERO).unwrap();
    /// g.copy_from(&other);
    /// assert_eq!(g, other);
    /// ```
    pub fn copy_from(&mut self, other: &Grid) {
        (self.width, self.height, self.resolution, self.origin) =
            (other.width, other.height, other.resolution, other.origin);
        self.cells.clone_from(&other.cells);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let e = Grid::from_rows(&["...", ".."], 0.05, DVec2::ZERO).unwrap_err().to_string();
        assert!(e.contains("row 1"), "{e}");
    }

    #[test]
    fn the_messages_name_the_value() {
        let o = DVec2::ZERO;
        let msg = |r: Result<Grid, GridError>| r.unwrap_err().to_string();
        assert_eq!(msg(Grid::new(5000, 2, 0.1, o)), "map size 5000x2: at most 4096 cells a side");
        assert_eq!(msg(Grid::new(2, 2, f64::NAN, o)), "resolution NaN: must be a positive number of metres per cell");
        assert_eq!(msg(Grid::new(2, 2, 0.1, DVec2::new(f64::INFINITY, 0.0))), "origin: must be two finite numbers");
        assert_eq!(msg(Grid::from_rows::<&str>(&[], 0.1, o)), "map has no rows");
        assert_eq!(
            msg(Grid::from_rows(&["..", ".?"], 0.1, o)),
            "row 1, column 1: unknown map character '?' (use '.' for free, '#' for wall)"
        );
    }
}
