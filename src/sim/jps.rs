//! Jump Point Search (Harabor and Grastien, "Online graph pruning for
//! pathfinding on grid maps", AAAI 2011) for the moves and costs of
//! [`crate::sim::astar`]: 8-connected, costs 1 and sqrt 2, no corner
//! cutting (a diagonal step needs both side cells free). Its paths have the
//! same cost as A*'s; it expands only jump points, so it is much faster on
//! open maps.
//!
//! Pruning without corner cutting: arriving straight (say east) at a cell,
//! only the cell ahead is a natural successor; the cell above is *forced*
//! (reachable at its best cost only through this cell) when the cell above
//! the previous one is blocked, and with it the diagonal ahead-above; the
//! same below. Arriving diagonally, the two straight components and the
//! diagonal are the successors and none is forced (the side cells a
//! diagonal step needs free make every other neighbour as cheap to reach
//! without it). A straight jump stops at a cell with a forced neighbour; a
//! diagonal jump stops where a straight jump from it would stop.

use crate::sim::astar::{octile, Plan, PlanError, SearchBuffers};
use crate::sim::grid::Grid;

/// The grid as the search reads it: free cells, off the map counts blocked.
struct Cells<'a> {
    cells: &'a [bool],
    w: i64,
    h: i64,
}

impl Cells<'_> {
    #[inline]
    fn free(&self, x: i64, y: i64) -> bool {
        (x as u64) < (self.w as u64) && (y as u64) < (self.h as u64) && !self.cells[(y * self.w + x) as usize]
    }

    /// Follows direction (dx, dy) from (x, y); the first jump point met, if any.
    fn jump(&self, mut x: i64, mut y: i64, dx: i64, dy: i64, goal: (i64, i64)) -> Option<(i64, i64)> {
        loop {
            let (nx, ny) = (x + dx, y + dy);
            if !self.free(nx, ny) {
                return None;
            }
            if dx != 0 && dy != 0 {
                if !self.free(x + dx, y) || !self.free(x, y + dy) {
                    return None; // no corner cutting
                }
                (x, y) = (nx, ny);
                if (x, y) == goal || self.jump(x, y, dx, 0, goal).is_some() || self.jump(x, y, 0, dy, goal).is_some() {
                    return Some((x, y));
                }
            } else {
                (x, y) = (nx, ny);
                if (x, y) == goal || self.forced(x, y, dx, dy) != (false, false) {
                    return Some((x, y));
                }
            }
        }
    }

    /// For a straight arrival at (x, y) in direction (dx, dy): whether the
    /// neighbour on the left of the motion, and the one on the right, are forced.
    #[inline]
    fn forced(&self, x: i64, y: i64, dx: i64, dy: i64) -> (bool, bool) {
        // The two sides of the motion: (-dy, dx) and (dy, -dx).
        let side = |sx: i64, sy: i64| !self.free(x - dx + sx, y - dy + sy) && self.free(x + sx, y + sy);
        (side(-dy, dx), side(dy, -dx))
    }
}

/// A reusable Jump Point Search: its buffers survive between queries on
/// grids of the same size.
#[derive(Default)]
pub struct Jps {
    b: SearchBuffers,
}

impl Jps {
    /// An empty search.
    pub fn new() -> Self {
        Self::default()
    }

    /// Plans from `start` to `goal` (cells) on `grid`: the same cost as
    /// [`crate::sim::astar::AStar::plan`], the cells of one optimal path.
    ///
    /// ```
    /// use avi_playground::sim::{grid::Grid, jps::Jps};
    /// use glam::DVec2;
    /// let g = Grid::from_rows(&["...", ".#.", "..."], 1.0, DVec2::ZERO).unwrap();
    /// let plan = Jps::new().plan(&g, (0, 0), (2, 2)).unwrap();
    /// assert!((plan.cost - 4.0).abs() < 1e-12); // around the block, no corner cutting
    /// assert_eq!(plan.cells.len(), 5);
    /// ```
    pub fn plan(&mut self, grid: &Grid, start: (i64, i64), goal: (i64, i64)) -> Result<Plan, PlanError> {
        let gen = self.b.begin(grid, start, goal)?;
        let (w, h) = (grid.width(), grid.height());
        let c = Cells { cells: grid.cells(), w: w as i64, h: h as i64 };
        let at = |x: i64, y: i64| (y * w as i64 + x) as usize;
        let (s, t) = (at(start.0, start.1), at(goal.0, goal.1));
        const ALL: [(i64, i64); 8] = [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)];
        let mut dirs = [(0i64, 0i64); 8];
        while let Some((g, idx)) = self.b.pop(gen) {
            let i = idx as usize;
            if i == t {
                return Ok(Plan { cells: self.walk_back(s, t, w), cost: g });
            }
            let (x, y) = ((i % w) as i64, (i / w) as i64);
            let count = if i == s {
                dirs = ALL;
                8
            } else {
                let p = self.b.parent[i] as usize;
                let (dx, dy) = (((i % w) as i64 - (p % w) as i64).signum(), ((i / w) as i64 - (p / w) as i64).signum());
                if dx != 0 && dy != 0 {
                    dirs[..3].copy_from_slice(&[(dx, 0), (0, dy), (dx, dy)]);
                    3
                } else {
                    dirs[0] = (dx, dy);
                    let mut k = 1;
                    let (left, right) = c.forced(x, y, dx, dy);
                    for (on, (sx, sy)) in [(left, (-dy, dx)), (right, (dy, -dx))] {
                        if on {
                            dirs[k] = (sx, sy);
                            dirs[k + 1] = (dx + sx, dy + sy);
                            k += 2;
                        }
                    }
                    k
                }
            };
            for &(dx, dy) in &dirs[..count] {
                let Some((jx, jy)) = c.jump(x, y, dx, dy, goal) else { continue };
                let j = at(jx, jy);
                if self.b.closed[j] == gen {
                    continue;
                }
                self.b.relax(gen, j, g + octile(jx - x, jy - y), octile(goal.0 - jx, goal.1 - jy), idx);
            }
        }
        Err(PlanError::NoPath)
    }

    /// The cells from start to goal: the jump points, and the straight or
    /// diagonal runs between them.
    fn walk_back(&self, s: usize, t: usize, w: usize) -> Vec<(i64, i64)> {
        let cell = |i: usize| ((i % w) as i64, (i / w) as i64);
        let mut out = vec![cell(t)];
        let mut i = t;
        while i != s {
            let p = self.b.parent[i] as usize;
            let ((x, y), (px, py)) = (cell(i), cell(p));
            let (dx, dy) = ((px - x).signum(), (py - y).signum());
            let (mut cx, mut cy) = (x, y);
            while (cx, cy) != (px, py) {
                (cx, cy) = (cx + dx, cy + dy);
                out.push((cx, cy));
            }
            i = p;
        }
        out.reverse();
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    #[test]
    fn a_straight_corridor_and_an_open_room() {
        let g = Grid::from_rows(&["......", "......", "......"], 1.0, DVec2::ZERO).unwrap();
        let p = Jps::new().plan(&g, (0, 0), (5, 2)).unwrap();
        assert!((p.cost - (3.0 + 2.0 * std::f64::consts::SQRT_2)).abs() < 1e-12);
        assert_eq!(p.cells.len(), 6, "one cell per step: {:?}", p.cells);
        assert_eq!((p.cells[0], p.cells[5]), ((0, 0), (5, 2)));
    }

    #[test]
    fn no_path_and_blocked_ends_are_reported() {
        let g = Grid::from_rows(&["..#..", "..#..", "..#.."], 1.0, DVec2::ZERO).unwrap();
        assert_eq!(Jps::new().plan(&g, (0, 0), (4, 0)), Err(PlanError::NoPath));
        assert_eq!(Jps::new().plan(&g, (2, 0), (4, 0)), Err(PlanError::StartBlocked));
        assert_eq!(Jps::new().plan(&g, (0, 0), (9, 0)), Err(PlanError::GoalOffMap));
        let p = Jps::new().plan(&g, (1, 1), (1, 1)).unwrap();
        assert_eq!((p.cost, p.cells), (0.0, vec![(1, 1)]));
    }
}
