//! JPS+ (Harabor and Grastien, "Improving Jump Point Search", ICAPS 2014):
//! the jump of every cell in every direction, computed once for a static
//! map, so that a search reads a jump where [`super::scan`] scans for it.
//! The goal is the one thing a table cannot know: a search checks, from the
//! distances, whether the goal lies on a jump before its stop, and so stops
//! where the scans would, at the same cells in the same order.

use super::Jumper;
use crate::sim::grid::BitGrid;

/// The eight directions, in the order of a [`JumpTable`] entry: east, west,
/// north, south (y up), then the diagonals.
pub(super) const DIRECTIONS: [(i64, i64); 8] = [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)];

/// The index of direction (dx, dy) in [`DIRECTIONS`].
#[inline(always)]
fn slot(dx: i64, dy: i64) -> usize {
    const SLOTS: [u8; 9] = [7, 3, 5, 1, 0, 0, 6, 2, 4];
    SLOTS[((dy + 1) * 3 + dx + 1) as usize] as usize
}

/// The jump of every cell of a map in each of the eight directions, as one
/// `i16` a direction (16 bytes a cell): `d > 0`, the jump stops at its `d`th
/// cell (a straight jump at a cell with a forced neighbour, a diagonal one at
/// a cell whose straight jumps stop); `d <= 0`, it is blocked after `-d`
/// cells. Built from a [`BitGrid`] in eight sweeps of the map (the world
/// keeps one with its inflated map's bits: [`BitGrid::jumps`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct JumpTable {
    width: usize,
    jumps: Vec<[i16; 8]>,
}

impl JumpTable {
    /// The jumps of the map of `bits`.
    ///
    /// ```
    /// use avi_playground::sim::grid::{BitGrid, Grid};
    /// use avi_playground::sim::jps::JumpTable;
    /// use glam::DVec2;
    /// // Row 0 is the bottom row: east from (0, 0) the wall above ends at
    /// // x = 2, so (3, 0) has a forced neighbour, (3, 1).
    /// let g = Grid::from_rows(&["###..", "....."], 1.0, DVec2::ZERO).unwrap();
    /// let t = JumpTable::new(&BitGrid::new(&g));
    /// assert_eq!(t.jump(0, 0, (1, 0)), 3, "a jump point 3 cells east");
    /// assert_eq!(t.jump(4, 0, (1, 0)), 0, "the map's edge right after");
    /// assert_eq!(t.jump(4, 0, (-1, 0)), -4, "4 cells, then the edge");
    /// ```
    pub fn new(bits: &BitGrid) -> JumpTable {
        let (w, h) = (bits.width(), bits.height());
        let mut t = JumpTable { width: w, jumps: vec![[0; 8]; w * h] };
        // The free cells, with a blocked border: one byte a cell to read.
        let (pw, ph) = (w as i64 + 2, h as i64 + 2);
        let open: Vec<bool> = (0..ph * pw).map(|i| bits.free_near(i % pw - 1, i / pw - 1)).collect();
        for (k, &(dx, dy)) in DIRECTIONS.iter().enumerate() {
            t.sweep(&open, (w as i64, h as i64), k, (dx, dy));
        }
        t
    }

    /// Fills direction `k`, (dx, dy), from the far side of the map back, so
    /// that the cell ahead is done first (and, for a diagonal, the straight
    /// jumps of every cell); `open` holds the free cells of the map of
    /// size (w, h), with a blocked border.
    fn sweep(&mut self, open: &[bool], (w, h): (i64, i64), k: usize, (dx, dy): (i64, i64)) {
        let free = |x: i64, y: i64| open[((y + 1) * (w + 2) + x + 1) as usize];
        // A straight arrival at (x, y) has a forced neighbour: a side cell
        // free whose neighbour behind is blocked.
        let forced = |x: i64, y: i64| {
            let side = |sx: i64, sy: i64| free(x + sx, y + sy) && !free(x - dx + sx, y - dy + sy);
            side(-dy, dx) || side(dy, -dx)
        };
        for j in 0..h {
            let y = if dy > 0 { h - 1 - j } else { j };
            for i in 0..w {
                let x = if dx > 0 { w - 1 - i } else { i };
                let (nx, ny) = (x + dx, y + dy);
                let d = if dx != 0 && dy != 0 {
                    if !free(nx, ny) || !free(nx, y) || !free(x, ny) {
                        0
                    } else if self.jump(nx, ny, (dx, 0)) > 0 || self.jump(nx, ny, (0, dy)) > 0 {
                        1
                    } else {
                        self.further(nx, ny, k)
                    }
                } else if !free(nx, ny) {
                    0
                } else if forced(nx, ny) {
                    1
                } else {
                    self.further(nx, ny, k)
                };
                self.jumps[(y * w + x) as usize][k] = d;
            }
        }
    }

    /// The jump from the cell before free cell (x, y) in direction `k`,
    /// when (x, y) does not stop it: one cell longer than (x, y)'s.
    fn further(&self, x: i64, y: i64, k: usize) -> i16 {
        let d = self.jumps[y as usize * self.width + x as usize][k];
        if d > 0 {
            d + 1
        } else {
            d - 1
        }
    }

    /// The jump of cell (x, y) in direction `dir` (each of its steps -1, 0
    /// or 1, not both 0): see [`JumpTable`].
    ///
    /// ```
    /// use avi_playground::sim::grid::{BitGrid, Grid};
    /// use avi_playground::sim::jps::JumpTable;
    /// use glam::DVec2;
    /// let t = JumpTable::new(&BitGrid::new(&Grid::from_rows(&["...", "...", "..."], 1.0, DVec2::ZERO).unwrap()));
    /// assert_eq!(t.jump(0, 0, (1, 1)), -2, "an open room has no jump points");
    /// ```
    #[inline(always)]
    pub fn jump(&self, x: i64, y: i64, (dx, dy): (i64, i64)) -> i16 {
        self.jumps[y as usize * self.width + x as usize][slot(dx, dy)]
    }

    /// The bytes the table takes.
    ///
    /// ```
    /// use avi_playground::sim::grid::{BitGrid, Grid};
    /// use avi_playground::sim::jps::JumpTable;
    /// use glam::DVec2;
    /// let bits = BitGrid::new(&Grid::new(100, 50, 1.0, DVec2::ZERO).unwrap());
    /// assert_eq!(JumpTable::new(&bits).bytes(), 100 * 50 * 16);
    /// ```
    pub fn bytes(&self) -> usize {
        self.jumps.len() * std::mem::size_of::<[i16; 8]>()
    }
}

/// Jumps read from a [`JumpTable`], with the goal checked on the way.
pub(super) struct Table<'a> {
    pub(super) bits: &'a BitGrid,
    pub(super) table: &'a JumpTable,
    pub(super) goal: (i64, i64),
}

impl Table<'_> {
    /// The straight jump from (x, y) in direction (dx, dy), one of them 0:
    /// the goal if it lies ahead no further than the stop, else the stop.
    #[inline(always)]
    fn straight(&self, x: i64, y: i64, dx: i64, dy: i64) -> Option<(i64, i64)> {
        let d = self.table.jump(x, y, (dx, dy)) as i64;
        let g = self.goal;
        let to_goal = if dy == 0 {
            if g.1 == y {
                (g.0 - x) * dx
            } else {
                0
            }
        } else if g.0 == x {
            (g.1 - y) * dy
        } else {
            0
        };
        if to_goal > 0 && to_goal <= d.abs() {
            Some(g)
        } else {
            (d > 0).then_some((x + d * dx, y + d * dy))
        }
    }
}

impl Jumper for Table<'_> {
    fn bits(&self) -> &BitGrid {
        self.bits
    }

    #[inline(always)]
    fn touch(&self, i: usize) {
        std::hint::black_box(self.table.jumps[i]);
    }

    #[inline]
    fn jump(&self, x: i64, y: i64, dx: i64, dy: i64) -> Option<(i64, i64)> {
        if dx == 0 || dy == 0 {
            return self.straight(x, y, dx, dy);
        }
        let d = self.table.jump(x, y, (dx, dy)) as i64;
        // The scans would stop early only where the goal's row or column is
        // crossed and a straight jump from there finds the goal.
        let g = self.goal;
        let (row, col) = ((g.1 - y) * dy, (g.0 - x) * dx);
        for k in [row.min(col), row.max(col)] {
            if k > 0 && k <= d.abs() {
                let (cx, cy) = (x + k * dx, y + k * dy);
                if (cx, cy) == g || self.straight(cx, cy, dx, 0).is_some() || self.straight(cx, cy, 0, dy).is_some() {
                    return Some((cx, cy));
                }
            }
        }
        (d > 0).then_some((x + d * dx, y + d * dy))
    }
}
