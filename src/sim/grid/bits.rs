//! The free cells of a grid as bit lines, for Jump Point Search.

use super::Grid;
use crate::sim::jps::JumpTable;
use std::sync::OnceLock;

/// The free cells of a grid as bit lines, for Jump Point Search's
/// word-at-a-time scans (Harabor and Grastien, ICAPS 2014): the rows, and a
/// transposed copy (the columns) for vertical scans. Bit `x + 1` of row `y`
/// (and bit `y + 1` of column `x`) is set when cell (x, y) is free; bit 0,
/// the bits past the end and a zero line before and after each set stand
/// for the blocked cells off the map, so every scan stops on its own.
/// Built once per map and shared by every query on it; it may carry the
/// map's [`JumpTable`] too (JPS+), dropped when the lines are refilled.
#[derive(Clone, Debug, Default)]
pub struct BitGrid {
    width: usize,
    height: usize,
    row_words: usize,
    col_words: usize,
    rows: Vec<u64>,
    cols: Vec<u64>,
    jumps: OnceLock<JumpTable>,
}

/// The same cells (the jump table, made from them, is left out).
impl PartialEq for BitGrid {
    fn eq(&self, o: &Self) -> bool {
        (self.width, self.height, &self.rows, &self.cols) == (o.width, o.height, &o.rows, &o.cols)
    }
}

/// Words a line of `len` cells takes: the cells at bits 1..=len, a blocked bit each side.
fn line_words(len: usize) -> usize {
    (len + 2).div_ceil(64)
}

impl BitGrid {
    /// The bit lines of `grid`.
    ///
    /// ```
    /// use avi_playground::sim::grid::{BitGrid, Grid};
    /// use glam::DVec2;
    ///
    /// let g = Grid::from_rows(&["#..", "..."], 0.05, DVec2::ZERO).unwrap();
    /// let bits = BitGrid::new(&g);
    /// assert!(!bits.free(0, 1) && bits.free(1, 1) && bits.free(0, 0));
    /// assert_eq!((bits.width(), bits.height()), (3, 2));
    /// ```
    pub fn new(grid: &Grid) -> BitGrid {
        let mut b = BitGrid::default();
        b.refill(grid);
        b
    }

    /// Makes these the bit lines of `grid`, reusing the memory.
    ///
    /// ```
    /// use avi_playground::sim::grid::{BitGrid, Grid};
    /// use glam::DVec2;
    ///
    /// let mut g = Grid::new(70, 3, 0.05, DVec2::ZERO).unwrap();
    /// let mut bits = BitGrid::new(&g);
    /// g.set(66, 1, true);
    /// bits.refill(&g);
    /// assert_eq!(bits, BitGrid::new(&g));
    /// assert!(!bits.free(66, 1) && bits.free(65, 1));
    /// ```
    pub fn refill(&mut self, grid: &Grid) {
        let (w, h) = (grid.width, grid.height);
        self.jumps = OnceLock::new();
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

    /// Sets cell (x, y), on the map, free or blocked in the rows and the
    /// columns alike: the lines [`BitGrid::refill`] would give after the
    /// same change to the grid (the jump table, if any, is dropped).
    ///
    /// ```
    /// use avi_playground::sim::grid::{BitGrid, Grid};
    /// use glam::DVec2;
    ///
    /// let mut g = Grid::new(70, 3, 0.05, DVec2::ZERO).unwrap();
    /// let mut bits = BitGrid::new(&g).with_jumps();
    /// g.set(66, 1, true);
    /// bits.set_free(66, 1, false);
    /// assert_eq!(bits, BitGrid::new(&g));
    /// assert!(bits.jumps().is_none(), "the table no longer fits");
    /// g.set(66, 1, false);
    /// bits.set_free(66, 1, true);
    /// assert_eq!(bits, BitGrid::new(&g));
    /// ```
    pub fn set_free(&mut self, x: usize, y: usize, free: bool) {
        if self.jumps.get().is_some() {
            self.jumps = OnceLock::new();
        }
        let put = |word: &mut u64, bit: usize| {
            if free {
                *word |= 1 << (bit % 64);
            } else {
                *word &= !(1 << (bit % 64));
            }
        };
        put(&mut self.rows[(y + 1) * self.row_words + (x + 1) / 64], x + 1);
        put(&mut self.cols[(x + 1) * self.col_words + (y + 1) / 64], y + 1);
    }

    /// These bit lines with their [`JumpTable`] (computed, if not yet), so
    /// that [`crate::sim::jps::Jps::plan`] reads its jumps from it (JPS+).
    ///
    /// ```
    /// use avi_playground::sim::grid::{BitGrid, Grid};
    /// use glam::DVec2;
    /// let g = Grid::from_rows(&["..#..", "....."], 1.0, DVec2::ZERO).unwrap();
    /// let bits = BitGrid::new(&g).with_jumps();
    /// assert!(bits.jumps().is_some() && BitGrid::new(&g).jumps().is_none());
    /// assert_eq!(bits, BitGrid::new(&g), "the same cells");
    /// ```
    pub fn with_jumps(self) -> BitGrid {
        self.build_jumps();
        self
    }

    /// The [`JumpTable`] of these lines, computed on the first call (for bit
    /// lines shared behind a reference, as the world's are); a
    /// [`BitGrid::refill`] drops it.
    ///
    /// ```
    /// use avi_playground::sim::grid::{BitGrid, Grid};
    /// use glam::DVec2;
    /// let mut g = Grid::new(4, 3, 1.0, DVec2::ZERO).unwrap();
    /// let mut bits = BitGrid::new(&g);
    /// assert_eq!(bits.build_jumps().jump(0, 0, (1, 0)), -3);
    /// g.set(2, 0, true);
    /// bits.refill(&g);
    /// assert!(bits.jumps().is_none(), "a new map, no table yet");
    /// assert_eq!(bits.build_jumps().jump(0, 0, (1, 0)), -1);
    /// ```
    pub fn build_jumps(&self) -> &JumpTable {
        self.jumps.get_or_init(|| JumpTable::new(self))
    }

    /// The [`JumpTable`], if computed ([`BitGrid::with_jumps`]).
    ///
    /// ```
    /// use avi_playground::sim::grid::{BitGrid, Grid};
    /// use glam::DVec2;
    /// let bits = BitGrid::new(&Grid::new(3, 3, 1.0, DVec2::ZERO).unwrap());
    /// assert!(bits.jumps().is_none());
    /// ```
    pub fn jumps(&self) -> Option<&JumpTable> {
        self.jumps.get()
    }

    /// Width in cells.
    ///
    /// ```
    /// # use avi_playground::sim::grid::{BitGrid, Grid};
    /// # use glam::DVec2;
    /// assert_eq!(BitGrid::new(&Grid::new(5, 4, 0.05, DVec2::ZERO).unwrap()).width(), 5);
    /// ```
    pub fn width(&self) -> usize {
        self.width
    }
    /// Height in cells.
    ///
    /// ```
    /// # use avi_playground::sim::grid::{BitGrid, Grid};
    /// # use glam::DVec2;
    /// assert_eq!(BitGrid::new(&Grid::new(5, 4, 0.05, DVec2::ZERO).unwrap()).height(), 4);
    /// ```
    pub fn height(&self) -> usize {
        self.height
    }

    /// True when (x, y) is on the map and free.
    ///
    /// ```
    /// # use avi_playground::sim::grid::{BitGrid, Grid};
    /// # use glam::DVec2;
    /// let bits = BitGrid::new(&Grid::from_rows(&[".#"], 0.05, DVec2::ZERO).unwrap());
    /// assert!(bits.free(0, 0) && !bits.free(1, 0));
    /// assert!(!bits.free(-1, 0) && !bits.free(2, 0) && !bits.free(0, 1), "off the map is blocked");
    /// ```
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
