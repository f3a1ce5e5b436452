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
//!
//! The scans are block-based (Harabor and Grastien, "Improving Jump Point
//! Search", ICAPS 2014): on the bit lines of a [`BitGrid`] a straight jump
//! reads 64 cells a word, finding the first blocked cell, forced neighbour
//! or goal ahead with one trailing- or leading-zero count; vertical jumps read
//! the transposed copy. A diagonal jump steps cell by cell and spawns the two
//! straight scans at each step ([`scan`]).
//!
//! JPS+ (the same paper) reads the jumps from a [`JumpTable`] computed once
//! for a static map ([`BitGrid::jumps`]); [`Jps::plan`] does when the bit
//! grid carries one. The search is the same: the same jump points, found in
//! the same order, so the same plans.

mod scan;
mod table;

pub use table::JumpTable;

use crate::sim::astar::{octile, Plan, PlanError, SearchBuffers};
use crate::sim::grid::BitGrid;
use scan::{NoTally, Scans, Tally};
use table::{Table, DIRECTIONS};

/// What a search did, counted by [`Jps::profile`] to show where its time
/// goes: the open list's work (pops, pushes) against the scans'.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct JpsCounts {
    /// Jump points taken from the open list and expanded.
    pub expanded: u64,
    /// Jump points offered to the open list (new or cheaper).
    pub offered: u64,
    /// Straight scans along a bit line (each reads one or more 64-cell words).
    pub scans: u64,
    /// 64-cell words those scans read.
    pub words: u64,
    /// Cell-by-cell steps of the diagonal jumps (each spawns two straight scans).
    pub diagonal_steps: u64,
}

/// How a search finds its jumps: by scanning the bit lines, or from a table.
trait Jumper {
    /// The map's bit lines.
    fn bits(&self) -> &BitGrid;

    /// Follows direction (dx, dy) from (x, y); the first jump point met, if any.
    fn jump(&self, x: i64, y: i64, dx: i64, dy: i64) -> Option<(i64, i64)>;

    /// Reads what expanding cell `i` will read, so that it is in cache
    /// by then (a jump point found is read while its record is).
    #[inline(always)]
    fn touch(&self, _i: usize) {}

    /// For a straight arrival at (x, y) in direction (dx, dy): whether the
    /// neighbour on the left of the motion, and the one on the right, are forced.
    #[inline]
    fn forced(&self, x: i64, y: i64, dx: i64, dy: i64) -> (bool, bool) {
        let b = self.bits();
        // The two sides of the motion: (-dy, dx) and (dy, -dx).
        let side = |sx: i64, sy: i64| !b.free_near(x - dx + sx, y - dy + sy) && b.free_near(x + sx, y + sy);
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
    /// An empty search; its buffers are reused by every later query on a
    /// grid of the same size.
    ///
    /// ```
    /// use avi_playground::sim::{grid::{BitGrid, Grid}, jps::Jps};
    /// use glam::DVec2;
    /// let bits = BitGrid::new(&Grid::from_rows(&["....", "...."], 1.0, DVec2::ZERO).unwrap());
    /// let mut j = Jps::new();
    /// assert_eq!(j.plan(&bits, (0, 0), (3, 1)).unwrap().cells.len(), 4);
    /// assert_eq!(j.plan(&bits, (3, 1), (0, 1)).unwrap().cost, 3.0);
    /// ```
    pub fn new() -> Self {
        Self::default()
    }

    /// Plans from `start` to `goal` (cells) on the grid of `bits`: the same
    /// cost as [`crate::sim::astar::AStar::plan`], the cells of one optimal
    /// path (the jump points and every cell between them). It reads the
    /// jumps from the grid's [`JumpTable`] when it carries one
    /// ([`BitGrid::with_jumps`]), else scans for them: the same plan either way.
    ///
    /// ```
    /// use avi_playground::sim::{grid::{BitGrid, Grid}, jps::Jps};
    /// use glam::DVec2;
    /// let g = Grid::from_rows(&["...", ".#.", "..."], 1.0, DVec2::ZERO).unwrap();
    /// let plan = Jps::new().plan(&BitGrid::new(&g), (0, 0), (2, 2)).unwrap();
    /// assert!((plan.cost - 4.0).abs() < 1e-12); // around the block, no corner cutting
    /// assert_eq!(plan.cells.len(), 5);
    /// let plus = Jps::new().plan(&BitGrid::new(&g).with_jumps(), (0, 0), (2, 2));
    /// assert_eq!(plus, Ok(plan), "JPS+: the same plan");
    /// ```
    pub fn plan(&mut self, bits: &BitGrid, start: (i64, i64), goal: (i64, i64)) -> Result<Plan, PlanError> {
        match bits.jumps() {
            Some(table) => self.search(&Table { bits, table, goal }, start, goal, &NoTally),
            None => self.search(&Scans { bits, goal, tally: &NoTally }, start, goal, &NoTally),
        }
    }

    /// [`Jps::plan`] by scans, counting what the search does: the same plan,
    /// and where its time goes (a little slower than `plan`, which counts nothing).
    ///
    /// ```
    /// use avi_playground::sim::{grid::{BitGrid, Grid}, jps::Jps};
    /// use glam::DVec2;
    /// let g = Grid::from_rows(&["....", ".#..", "...."], 1.0, DVec2::ZERO).unwrap();
    /// let bits = BitGrid::new(&g);
    /// let (plan, counts) = Jps::new().profile(&bits, (0, 0), (3, 2));
    /// assert_eq!(plan, Jps::new().plan(&bits, (0, 0), (3, 2)));
    /// assert!(counts.expanded >= 1 && counts.scans >= counts.expanded);
    /// ```
    pub fn profile(
        &mut self,
        bits: &BitGrid,
        start: (i64, i64),
        goal: (i64, i64),
    ) -> (Result<Plan, PlanError>, JpsCounts) {
        let tally = std::cell::Cell::new(JpsCounts::default());
        let plan = self.search(&Scans { bits, goal, tally: &tally }, start, goal, &tally);
        (plan, tally.get())
    }

    fn search<J: Jumper, T: Tally>(
        &mut self,
        c: &J,
        start: (i64, i64),
        goal: (i64, i64),
        tally: &T,
    ) -> Result<Plan, PlanError> {
        let bits = c.bits();
        let w = bits.width();
        let gen = self.b.begin((w, bits.height()), |x, y| bits.free(x, y), start, goal)?;
        let at = |x: i64, y: i64| (y * w as i64 + x) as usize;
        let (s, t) = (at(start.0, start.1), at(goal.0, goal.1));
        let (mut dirs, mut found) = ([(0i64, 0i64); 8], [(0usize, 0.0, 0.0); 8]);
        while let Some((g, idx)) = self.b.pop(gen) {
            let i = idx as usize;
            if i == t {
                return Ok(Plan { cells: self.walk_back(s, t, w), cost: g });
            }
            tally.add(|c| c.expanded += 1);
            let (x, y) = ((i % w) as i64, (i / w) as i64);
            let count = self.directions(c, i, s, w, &mut dirs);
            // The jumps first, then their records: the records' reads (far
            // apart in memory) overlap instead of waiting one by one.
            let mut n = 0;
            for &(dx, dy) in &dirs[..count] {
                if let Some((jx, jy)) = c.jump(x, y, dx, dy) {
                    c.touch(at(jx, jy));
                    found[n] = (at(jx, jy), octile(jx - x, jy - y), octile(goal.0 - jx, goal.1 - jy));
                    n += 1;
                }
            }
            for &(j, step, h) in &found[..n] {
                if !self.b.closed(j, gen) {
                    tally.add(|c| c.offered += 1);
                    self.b.relax(gen, j, g + step, h, idx);
                }
            }
        }
        Err(PlanError::NoPath)
    }

    /// The directions to jump in from cell `i` (the start `s`: all eight),
    /// written to `dirs`; returns how many.
    #[inline]
    fn directions<J: Jumper>(&self, c: &J, i: usize, s: usize, w: usize, dirs: &mut [(i64, i64); 8]) -> usize {
        if i == s {
            *dirs = DIRECTIONS;
            return 8;
        }
        let p = self.b.parent(i);
        let (x, y) = ((i % w) as i64, (i / w) as i64);
        let (dx, dy) = ((x - (p % w) as i64).signum(), (y - (p / w) as i64).signum());
        if dx != 0 && dy != 0 {
            dirs[..3].copy_from_slice(&[(dx, 0), (0, dy), (dx, dy)]);
            return 3;
        }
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

    /// The cells from start to goal: the jump points, and the straight or
    /// diagonal runs between them.
    fn walk_back(&self, s: usize, t: usize, w: usize) -> Vec<(i64, i64)> {
        let cell = |i: usize| ((i % w) as i64, (i / w) as i64);
        // One cell per step: the runs' lengths add up to the path's cell count.
        let (mut n, mut i) = (1, t);
        while i != s {
            let (p, (x, y)) = (self.b.parent(i), cell(i));
            let (px, py) = cell(p);
            n += (px - x).abs().max((py - y).abs()) as usize;
            i = p;
        }
        let mut out = Vec::with_capacity(n);
        out.push(cell(t));
        let mut i = t;
        while i != s {
            let p = self.b.parent(i);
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
    use crate::sim::grid::Grid;
    use glam::DVec2;

    #[test]
    fn a_straight_corridor_and_an_open_room() {
        let g = BitGrid::new(&Grid::from_rows(&["......", "......", "......"], 1.0, DVec2::ZERO).unwrap());
        let p = Jps::new().plan(&g, (0, 0), (5, 2)).unwrap();
        assert!((p.cost - (3.0 + 2.0 * std::f64::consts::SQRT_2)).abs() < 1e-12);
        assert_eq!(p.cells.len(), 6, "one cell per step: {:?}", p.cells);
        assert_eq!((p.cells[0], p.cells[5]), ((0, 0), (5, 2)));
    }

    #[test]
    fn counting_changes_no_plan() {
        // A 130 x 40 room with pillars (rows longer than a word), queries across it.
        let rows: Vec<String> = (0..40)
            .map(|y| (0..130).map(|x| if x % 7 == 3 && y % 5 != 0 && (x + y) % 3 != 0 { '#' } else { '.' }).collect())
            .collect();
        let rows: Vec<&str> = rows.iter().map(String::as_str).collect();
        let bits = BitGrid::new(&Grid::from_rows(&rows, 1.0, DVec2::ZERO).unwrap());
        let (mut a, mut b) = (Jps::new(), Jps::new());
        for (s, t) in [((0, 0), (129, 39)), ((1, 38), (128, 2)), ((64, 20), (0, 39)), ((0, 0), (2, 1))] {
            let (plan, counts) = b.profile(&bits, s, t);
            assert_eq!(plan, a.plan(&bits, s, t), "{s:?} to {t:?}");
            assert!(plan.is_ok(), "{s:?} to {t:?}: {plan:?}");
            assert!(counts.expanded >= 1 && counts.offered >= counts.expanded - 1, "{counts:?}");
            assert!(counts.words >= counts.scans, "every scan reads a word: {counts:?}");
        }
    }

    #[test]
    fn the_table_holds_the_jumps_the_scans_find() {
        let mut rng = crate::sim::rng::Rng::new(3);
        for &(w, h, density) in &[(1, 1, 0.0), (5, 3, 0.2), (62, 9, 0.1), (63, 17, 0.3), (130, 70, 0.2), (7, 140, 0.4)]
        {
            let mut g = Grid::new(w, h, 1.0, DVec2::ZERO).unwrap();
            for y in 0..h as i64 {
                for x in 0..w as i64 {
                    g.set(x, y, rng.uniform() < density);
                }
            }
            let bits = BitGrid::new(&g);
            let table = JumpTable::new(&bits);
            for k in 0..20 {
                // Off the map (no goal to meet), then goals anywhere.
                let goal = if k == 0 {
                    (-9, -9)
                } else {
                    ((rng.uniform() * w as f64) as i64, (rng.uniform() * h as f64) as i64)
                };
                let (scans, read) =
                    (Scans { bits: &bits, goal, tally: &NoTally }, Table { bits: &bits, table: &table, goal });
                for (x, y) in
                    (0..h as i64).flat_map(|y| (0..w as i64).map(move |x| (x, y))).filter(|&(x, y)| bits.free(x, y))
                {
                    for (dx, dy) in DIRECTIONS {
                        assert_eq!(
                            read.jump(x, y, dx, dy),
                            scans.jump(x, y, dx, dy),
                            "{w}x{h} ({x}, {y}) ({dx}, {dy}) to {goal:?}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn no_path_and_blocked_ends_are_reported() {
        let g = BitGrid::new(&Grid::from_rows(&["..#..", "..#..", "..#.."], 1.0, DVec2::ZERO).unwrap());
        assert_eq!(Jps::new().plan(&g, (0, 0), (4, 0)), Err(PlanError::NoPath));
        assert_eq!(Jps::new().plan(&g, (2, 0), (4, 0)), Err(PlanError::StartBlocked));
        assert_eq!(Jps::new().plan(&g, (0, 0), (9, 0)), Err(PlanError::GoalOffMap));
        let p = Jps::new().plan(&g, (1, 1), (1, 1)).unwrap();
        assert_eq!((p.cost, p.cells), (0.0, vec![(1, 1)]));
    }
}
