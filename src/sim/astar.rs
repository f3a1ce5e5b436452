//! A* on an occupancy grid (model.md §4): 8-connected, octile costs (1 and
//! sqrt 2) and heuristic, no corner cutting (the Moving AI convention).

use crate::sim::grid::Grid;
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::fmt;

const SQRT2: f64 = std::f64::consts::SQRT_2;

/// Why a plan could not be made.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PlanError {
    /// The start cell is not on the map.
    StartOffMap,
    /// The goal cell is not on the map.
    GoalOffMap,
    /// The start cell is blocked.
    StartBlocked,
    /// The goal cell is blocked.
    GoalBlocked,
    /// Start and goal are not connected.
    NoPath,
}

impl fmt::Display for PlanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            PlanError::StartOffMap => "the start is off the map",
            PlanError::GoalOffMap => "the goal is off the map",
            PlanError::StartBlocked => "the start is inside an obstacle (of the map inflated by the footprint)",
            PlanError::GoalBlocked => "the goal is inside an obstacle (of the map inflated by the footprint)",
            PlanError::NoPath => "no path connects the start to the goal",
        })
    }
}

impl std::error::Error for PlanError {}

/// A plan: the cells from start to goal and its octile cost in cells.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Cells (gx, gy) from start to goal, both included.
    pub cells: Vec<(i64, i64)>,
    /// Length in cell units (1 per straight step, sqrt 2 per diagonal step).
    pub cost: f64,
}

/// An open-list entry: f = g + h and g as the bits of their (non-negative,
/// finite) values, which order as the values do, and the cell's index.
#[derive(Clone, Copy, PartialEq)]
pub(crate) struct Node {
    pub(crate) f: u64,
    pub(crate) g: u64,
    pub(crate) idx: u32,
}
impl Node {
    /// The entry for cell `idx` at cost `g` and estimate `f`.
    #[inline]
    fn new(f: f64, g: f64, idx: u32) -> Self {
        Self { f: f.to_bits(), g: g.to_bits(), idx }
    }
}
impl Eq for Node {}
impl Ord for Node {
    #[inline]
    fn cmp(&self, o: &Self) -> Ordering {
        // Min-heap on f; among equal f, deeper nodes (larger g) first.
        o.f.cmp(&self.f).then(self.g.cmp(&o.g))
    }
}
impl PartialOrd for Node {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// Octile distance between two cells: the length of a shortest 8-connected
/// path on an open grid (straight steps 1, diagonal steps sqrt 2).
///
/// ```
/// use avi_playground::sim::astar::octile;
/// assert_eq!(octile(3, 0), 3.0);
/// assert!((octile(-2, 3) - (1.0 + 2.0 * std::f64::consts::SQRT_2)).abs() < 1e-12);
/// ```
pub fn octile(dx: i64, dy: i64) -> f64 {
    let (a, b) = (dx.unsigned_abs(), dy.unsigned_abs());
    let (hi, lo) = if a > b { (a, b) } else { (b, a) };
    (hi - lo) as f64 + lo as f64 * SQRT2
}

/// What a search knows of one cell: cost so far, parent, and its stamp:
/// the query's (even) generation when it was last reached, one more once
/// closed (16 bytes, so four records share a cache line).
#[derive(Clone, Copy, Default)]
pub(crate) struct CellState {
    g: f64,
    parent: u32,
    stamp: u32,
}

/// The buffers of a best-first grid search (A* and Jump Point Search): a
/// [`CellState`] per cell and the open list. They survive between queries
/// on grids of the same size; a new generation (even: its closed cells
/// are stamped one more) clears them in O(1).
#[derive(Default)]
pub(crate) struct SearchBuffers {
    cells: Vec<CellState>,
    heap: BinaryHeap<Node>,
    generation: u32,
}

impl SearchBuffers {
    /// Checks the ends of a query on a grid of `size` (width, height) whose
    /// free cells are those where `free` holds, then readies the buffers for
    /// it with `start` open at cost 0; returns the query's generation.
    pub(crate) fn begin(
        &mut self,
        (w, h): (usize, usize),
        free: impl Fn(i64, i64) -> bool,
        start: (i64, i64),
        goal: (i64, i64),
    ) -> Result<u32, PlanError> {
        let on = |(x, y): (i64, i64)| x >= 0 && y >= 0 && (x as usize) < w && (y as usize) < h;
        if !on(start) {
            return Err(PlanError::StartOffMap);
        }
        if !on(goal) {
            return Err(PlanError::GoalOffMap);
        }
        if !free(start.0, start.1) {
            return Err(PlanError::StartBlocked);
        }
        if !free(goal.0, goal.1) {
            return Err(PlanError::GoalBlocked);
        }
        let n = w * h;
        if self.cells.len() != n {
            self.cells = vec![CellState::default(); n];
            self.generation = 0;
        }
        self.generation = self.generation.wrapping_add(2);
        if self.generation == 0 {
            self.cells.iter_mut().for_each(|c| c.stamp = 0);
            self.generation = 2;
        }
        let gen = self.generation;
        let s = start.1 as usize * w + start.0 as usize;
        self.heap.clear();
        self.cells[s] = CellState { g: 0.0, parent: s as u32, stamp: gen };
        self.heap.push(Node::new(octile(goal.0 - start.0, goal.1 - start.1), 0.0, s as u32));
        Ok(gen)
    }

    /// The next cell to expand, closed as it is taken: (cost so far, index),
    /// skipping cells already closed this generation.
    #[inline]
    pub(crate) fn pop(&mut self, gen: u32) -> Option<(f64, u32)> {
        while let Some(Node { g, idx, .. }) = self.heap.pop() {
            let c = &mut self.cells[idx as usize];
            if c.stamp != gen + 1 {
                c.stamp = gen + 1;
                return Some((f64::from_bits(g), idx));
            }
        }
        None
    }

    /// Offers cell `j`, not closed, at cost `g` from `parent` (with
    /// heuristic `h`): kept when it is new this generation or cheaper than before.
    #[inline]
    pub(crate) fn relax(&mut self, gen: u32, j: usize, g: f64, h: f64, parent: u32) {
        let c = &mut self.cells[j];
        if c.stamp != gen || g < c.g {
            (c.stamp, c.g, c.parent) = (gen, g, parent);
            self.heap.push(Node::new(g + h, g, j as u32));
        }
    }

    /// The parent of cell `i` (itself for the start).
    #[inline]
    pub(crate) fn parent(&self, i: usize) -> usize {
        self.cells[i].parent as usize
    }

    /// True when cell `j` was closed in generation `gen`.
    #[inline]
    pub(crate) fn closed(&self, j: usize, gen: u32) -> bool {
        self.cells[j].stamp == gen + 1
    }
}

/// A reusable A* search: its buffers survive between queries on grids of the
/// same size, so repeated planning allocates nothing.
#[derive(Default)]
pub struct AStar {
    b: SearchBuffers,
}

impl AStar {
    /// An empty search; its buffers grow to the first grid's size and are
    /// reused by every later query on a grid of that size.
    ///
    /// ```
    /// use avi_playground::sim::{astar::AStar, grid::Grid};
    /// use glam::DVec2;
    /// let g = Grid::from_rows(&["....", "...."], 1.0, DVec2::ZERO).unwrap();
    /// let mut a = AStar::new();
    /// assert_eq!(a.plan(&g, (0, 0), (3, 1)).unwrap().cells.len(), 4);
    /// assert_eq!(a.plan(&g, (3, 1), (0, 1)).unwrap().cost, 3.0);
    /// ```
    pub fn new() -> Self {
        Self::default()
    }

    /// Plans from `start` to `goal` (cells) on `grid`.
    ///
    /// ```
    /// use avi_playground::sim::{astar::AStar, grid::Grid};
    /// use glam::DVec2;
    /// let g = Grid::from_rows(&["...", ".#.", "..."], 1.0, DVec2::ZERO).unwrap();
    /// let plan = AStar::new().plan(&g, (0, 0), (2, 2)).unwrap();
    /// assert!((plan.cost - 4.0).abs() < 1e-12); // around the block, no corner cutting
    /// ```
    pub fn plan(&mut self, grid: &Grid, start: (i64, i64), goal: (i64, i64)) -> Result<Plan, PlanError> {
        let gen = self.b.begin((grid.width(), grid.height()), |x, y| !grid.blocked(x, y), start, goal)?;
        let w = grid.width();
        let n = w * grid.height();
        let cells = grid.cells();
        let free = |x: i64, y: i64| {
            x >= 0 && y >= 0 && (x as usize) < w && (y as usize) < n / w && !cells[y as usize * w + x as usize]
        };
        let s = start.1 as usize * w + start.0 as usize;
        let t = goal.1 as usize * w + goal.0 as usize;
        const STEPS: [(i64, i64); 8] = [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)];
        while let Some((g, idx)) = self.b.pop(gen) {
            let i = idx as usize;
            if i == t {
                return Ok(Plan { cells: self.walk_back(s, t, w), cost: g });
            }
            let (x, y) = ((i % w) as i64, (i / w) as i64);
            for &(dx, dy) in &STEPS {
                let (nx, ny) = (x + dx, y + dy);
                if !free(nx, ny) {
                    continue;
                }
                let step = if dx != 0 && dy != 0 {
                    // No corner cutting: both side cells must be free.
                    if !free(x + dx, y) || !free(x, y + dy) {
                        continue;
                    }
                    SQRT2
                } else {
                    1.0
                };
                let j = ny as usize * w + nx as usize;
                if self.b.closed(j, gen) {
                    continue;
                }
                self.b.relax(gen, j, g + step, octile(goal.0 - nx, goal.1 - ny), idx);
            }
        }
        Err(PlanError::NoPath)
    }

    fn walk_back(&self, s: usize, t: usize, w: usize) -> Vec<(i64, i64)> {
        let mut out = vec![];
        let mut i = t;
        loop {
            out.push(((i % w) as i64, (i / w) as i64));
            if i == s {
                break;
            }
            i = self.b.parent(i);
        }
        out.reverse();
        out
    }
}

/// One-shot convenience around [`AStar::plan`].
///
/// ```
/// use avi_playground::sim::{astar::{astar, PlanError}, grid::Grid};
/// use glam::DVec2;
/// let g = Grid::from_rows(&["..#..", "..#.."], 1.0, DVec2::ZERO).unwrap();
/// assert_eq!(astar(&g, (0, 0), (4, 1)), Err(PlanError::NoPath));
/// assert_eq!(astar(&g, (0, 0), (1, 1)).unwrap().cells, [(0, 0), (1, 1)]);
/// ```
pub fn astar(grid: &Grid, start: (i64, i64), goal: (i64, i64)) -> Result<Plan, PlanError> {
    AStar::new().plan(grid, start, goal)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn octile_distance() {
        assert_eq!(octile(3, 0), 3.0);
        assert!((octile(-2, 3) - (1.0 + 2.0 * SQRT2)).abs() < 1e-12);
    }

    #[test]
    fn buffers_are_reused_across_queries() {
        let g = Grid::from_rows(&["....", "....", "...."], 1.0, glam::DVec2::ZERO).unwrap();
        let mut a = AStar::new();
        for _ in 0..3 {
            assert_eq!(a.plan(&g, (0, 0), (3, 2)).unwrap().cells.len(), 4);
        }
    }
}
