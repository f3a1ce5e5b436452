//! The static maps a world derives from its spec (known, inflated, true
//! world and its distance transform), the exact wall clearance of a robot
//! disc, and planning a path on the inflated map (§4).

use super::WorldSpec;
use crate::sim::astar::{AStar, Plan, PlanError};
use crate::sim::geometry::point_box_distance;
use crate::sim::grid::{BitGrid, Grid};
use crate::sim::jps::Jps;
use crate::sim::params::PlannerKind;
use crate::sim::path::Path;
use glam::DVec2;

/// The static maps a world derives from its spec; worlds rebuilt after
/// an edit that left the map alone share them instead of recomputing them.
#[derive(Debug)]
pub(super) struct StaticMaps {
    pub(super) known: Grid,
    pub(super) inflated: Grid,
    /// The inflated map's bit lines, for Jump Point Search.
    pub(super) inflated_bits: BitGrid,
    pub(super) truth: Grid,
    truth_distance: Vec<f64>,
    /// The distance transform of the cells the true world blocks and the
    /// known map does not (the unknown obstacles); empty when there are none.
    unknown_distance: Vec<f64>,
    inflation: f64,
    unknown: Vec<[f64; 4]>,
}

impl StaticMaps {
    pub(super) fn new(spec: &WorldSpec) -> StaticMaps {
        let inflation = spec.params.inflation_radius();
        let known = spec.known.clone();
        let inflated = known.inflate(inflation);
        let inflated_bits = BitGrid::new(&inflated);
        let mut truth = known.clone();
        let unknown = spec.unknown.clone();
        for b in &unknown {
            truth.fill_box(b[0], b[1], b[2], b[3]);
        }
        let truth_distance = truth.distance_transform();
        let unknown_distance = if unknown.is_empty() { Vec::new() } else { unknown_cells(&truth, &known) };
        StaticMaps { known, inflated, inflated_bits, truth, truth_distance, unknown_distance, inflation, unknown }
    }

    /// True when these maps are the ones `spec` would give.
    pub(super) fn fits(&self, spec: &WorldSpec) -> bool {
        self.inflation == spec.params.inflation_radius() && self.unknown == spec.unknown && self.known == spec.known
    }

    /// A lower bound on the distance from `p` to the nearest cell that the
    /// true world blocks and the known map does not (an unknown obstacle), m;
    /// infinite when there is none.
    pub(super) fn unknown_clear(&self, p: DVec2) -> f64 {
        if self.unknown_distance.is_empty() {
            return f64::INFINITY;
        }
        let g = &self.truth;
        let (cx, cy) = g.cell_of(p);
        // Off the map, nothing is known: 0.
        let approx =
            if g.contains_cell(cx, cy) { self.unknown_distance[cy as usize * g.width() + cx as usize] } else { 0.0 };
        (approx - std::f64::consts::SQRT_2 * g.resolution()).max(0.0)
    }

    /// The distance from `p` to the map's edge, and the distance transform
    /// of the true world at `p`'s cell (0 off the map), m.
    fn border_and_transform(&self, p: DVec2) -> (f64, f64) {
        let g = &self.truth;
        let border = g.edge_distance(p);
        // The cell of `p`, as [`Grid::cell_of`] finds it: truncation is the
        // floor of what is not negative, and what is negative is off the map.
        let (fx, fy) = ((p.x - g.origin().x) / g.resolution(), (p.y - g.origin().y) / g.resolution());
        let on = fx >= 0.0 && fy >= 0.0 && (fx as usize) < g.width() && (fy as usize) < g.height();
        let approx = if on { self.truth_distance[fy as usize * g.width() + fx as usize] } else { 0.0 };
        (border, approx)
    }

    /// A lower bound on the distance from `p` to the true static world
    /// (blocked cells and the map's edge), m: `p` and the nearest blocked
    /// cell's edge each lie within half a cell diagonal of their centres.
    pub(super) fn static_clear(&self, p: DVec2) -> f64 {
        let (border, approx) = self.border_and_transform(p);
        border.min(approx - std::f64::consts::SQRT_2 * self.truth.resolution()).max(0.0)
    }

    /// Clearance of a robot disc at `p` to the true static world, m: the exact
    /// distance to the nearest blocked cell or the map border, minus the footprint.
    pub(super) fn wall_clearance(&self, p: DVec2, footprint: f64) -> f64 {
        let g = &self.truth;
        let res = g.resolution();
        let (border, approx) = self.border_and_transform(p);
        let (cx, cy) = g.cell_of(p);
        let fp = footprint;
        // Far from everything: the centre-to-centre distance less a cell is a
        // close enough lower bound, and no search is needed.
        if approx - res > fp + 0.5 {
            return (approx - res).min(border) - fp;
        }
        let wanted = libm::ceil(approx / res) as i64 + 2;
        let r = wanted.min(64);
        // A window cut short may miss the nearest cell: the transform's lower bound stands in.
        let mut best = if wanted > r { border.min(approx - std::f64::consts::SQRT_2 * res) } else { border };
        for gy in cy - r..=cy + r {
            for gx in cx - r..=cx + r {
                if g.contains_cell(gx, gy) && g.blocked(gx, gy) {
                    let c0 = g.cell_center(gx, gy) - DVec2::new(res / 2.0, res / 2.0);
                    best = best.min(point_box_distance(p, c0.x, c0.y, c0.x + res, c0.y + res));
                }
            }
        }
        best - fp
    }
}

impl StaticMaps {
    /// Clearance of a robot disc at `p` to the known map's blocked cells and
    /// its edge, m (what the robot knows; unknown obstacles left out): the
    /// distance to the nearest within a window of the footprint plus 5 cm,
    /// minus the footprint (the window's reach when none is nearer).
    pub(super) fn known_clearance(&self, p: DVec2, footprint: f64) -> f64 {
        let g = &self.known;
        let res = g.resolution();
        let reach = footprint + 0.05;
        let mut best = g.edge_distance(p).min(reach);
        // Beyond the reach, no cell can lower `best`.
        if self.known_far(p, reach, 0.0) {
            return best - footprint;
        }
        let (lo, hi) = (g.cell_of(p - DVec2::splat(reach)), g.cell_of(p + DVec2::splat(reach)));
        for gy in lo.1..=hi.1 {
            for gx in lo.0..=hi.0 {
                if g.contains_cell(gx, gy) && g.blocked(gx, gy) {
                    let c0 = g.cell_center(gx, gy) - DVec2::new(res / 2.0, res / 2.0);
                    best = best.min(point_box_distance(p, c0.x, c0.y, c0.x + res, c0.y + res));
                }
            }
        }
        best - footprint
    }
}

/// How far [`StaticMaps::known_clearances`] looks for known walls round a
/// robot of `footprint`, m: its footprint and 5 cm.
fn known_reach(footprint: f64) -> f64 {
    footprint + 0.05
}

impl StaticMaps {
    /// True when every blocked cell of the known map lies farther than
    /// `reach` from every point within `moved` of `p`. The known walls are
    /// blocked on the true map too, so its distance transform at `p`'s cell,
    /// less a cell diagonal (see `static_clear`) and `moved`, bounds the
    /// distance to them from below (with a tenth of a cell to spare).
    fn known_far(&self, p: DVec2, reach: f64, moved: f64) -> bool {
        self.known_room(p) - moved > reach
    }

    /// A lower bound on the distance from `p` to every blocked cell of the
    /// known map, m (see [`StaticMaps::known_far`]; the map's edge left out).
    pub(super) fn known_room(&self, p: DVec2) -> f64 {
        self.border_and_transform(p).1 - 1.5 * self.truth.resolution()
    }

    /// [`StaticMaps::known_clearance`] at `now` and at `next`, both from the
    /// map's edge alone when no known wall lies within reach of either (the
    /// same values without a look-up): when `clear`, `now`'s
    /// [`StaticMaps::static_clear`], less a tenth of a cell and the step, exceeds the reach.
    pub(super) fn known_clearances(&self, (now, clear): (DVec2, f64), next: DVec2, footprint: f64) -> (f64, f64) {
        let reach = known_reach(footprint);
        // A positive `clear` is at most the transform less a cell diagonal (see `known_far`).
        if clear - 0.1 * self.truth.resolution() - (now.distance(next) + 1e-9) <= reach {
            return (self.known_clearance(now, footprint), self.known_clearance(next, footprint));
        }
        let border = |p: DVec2| self.known.edge_distance(p).min(reach);
        (border(now) - footprint, border(next) - footprint)
    }

    /// True when [`StaticMaps::known_clearances`] gives the same clearance,
    /// its reach less the footprint, at `now` and at every point within `step`
    /// of it: no known wall lies within reach of either, nor the map's edge
    /// (two nanometres kept for the rounding of the points and distances).
    pub(super) fn known_clear_of(&self, (now, clear): (DVec2, f64), step: f64, footprint: f64) -> bool {
        let (reach, moved) = (known_reach(footprint), step + 2e-9);
        clear - 0.1 * self.truth.resolution() - moved > reach && self.known.edge_distance(now) - moved > reach
    }
}

/// A path planner of either kind (§4), with the buffers it reuses between queries.
#[derive(Default)]
pub struct Planner {
    astar: AStar,
    jps: Jps,
}

impl Planner {
    /// An empty planner.
    ///
    /// ```
    /// use avi_playground::sim::grid::{BitGrid, Grid};
    /// use avi_playground::sim::params::PlannerKind;
    /// use avi_playground::sim::world::Planner;
    /// use glam::DVec2;
    ///
    /// let g = Grid::new(5, 5, 0.1, DVec2::ZERO).unwrap();
    /// let plan = Planner::new().plan(PlannerKind::Astar, (&g, &BitGrid::new(&g)), (0, 0), (4, 4)).unwrap();
    /// assert_eq!(plan.cells.len(), 5, "the diagonal");
    /// ```
    pub fn new() -> Self {
        Self::default()
    }

    /// Plans between the cells `start` and `goal` of `grid` with the planner
    /// `kind`; Jump Point Search reads `bits`, the bit lines of `grid`.
    ///
    /// ```
    /// use avi_playground::sim::grid::{BitGrid, Grid};
    /// use avi_playground::sim::params::PlannerKind;
    /// use avi_playground::sim::world::Planner;
    /// use glam::DVec2;
    ///
    /// // A wall across the middle with a gap at the top.
    /// let g = Grid::from_rows(&[".....", "..#..", "..#..", "..#.."], 1.0, DVec2::ZERO).unwrap();
    /// let bits = BitGrid::new(&g);
    /// let mut planner = Planner::new();
    /// let a = planner.plan(PlannerKind::Astar, (&g, &bits), (0, 0), (4, 0)).unwrap();
    /// let j = planner.plan(PlannerKind::Jps, (&g, &bits), (0, 0), (4, 0)).unwrap();
    /// assert!((a.cost - j.cost).abs() < 1e-9, "equal costs, maybe different cells");
    /// assert!(a.cells.iter().any(|&(_, y)| y == 3), "over the top of the wall");
    /// ```
    pub fn plan(
        &mut self,
        kind: PlannerKind,
        (grid, bits): (&Grid, &BitGrid),
        start: (i64, i64),
        goal: (i64, i64),
    ) -> Result<Plan, PlanError> {
        match kind {
            PlannerKind::Astar => self.astar.plan(grid, start, goal),
            PlannerKind::Jps => self.jps.plan(bits, start, goal),
        }
    }
}

/// Plans a path in metres on the inflated map (given with its bit lines):
/// `kind` of planner between the cells of `start` and `goal`, through cell
/// centres (every cell of the plan, Jump Point Search's jump points and
/// the cells between them alike), with the exact start and goal at its ends.
///
/// ```
/// use avi_playground::sim::astar::PlanError;
/// use avi_playground::sim::grid::{BitGrid, Grid};
/// use avi_playground::sim::params::PlannerKind;
/// use avi_playground::sim::world::{plan_path, Planner};
/// use glam::DVec2;
///
/// let g = Grid::new(20, 10, 0.1, DVec2::ZERO).unwrap();
/// let (bits, mut planner) = (BitGrid::new(&g), Planner::new());
/// let (start, goal) = (DVec2::new(0.23, 0.51), DVec2::new(1.77, 0.48));
/// let path = plan_path(&mut planner, PlannerKind::Jps, (&g, &bits), start, goal).unwrap();
/// assert_eq!(path.point_at(0.0), start);
/// assert!(path.point_at(path.length()).distance(goal) < 1e-12, "it ends at the exact goal");
/// let off = plan_path(&mut planner, PlannerKind::Jps, (&g, &bits), start, DVec2::new(5.0, 0.5));
/// assert!(matches!(off, Err(PlanError::GoalOffMap)));
/// ```
pub fn plan_path(
    planner: &mut Planner,
    kind: PlannerKind,
    (inflated, bits): (&Grid, &BitGrid),
    start: DVec2,
    goal: DVec2,
) -> Result<Path, PlanError> {
    if !inflated.contains(start) {
        return Err(PlanError::StartOffMap);
    }
    if !inflated.contains(goal) {
        return Err(PlanError::GoalOffMap);
    }
    let plan = planner.plan(kind, (inflated, bits), inflated.cell_of(start), inflated.cell_of(goal))?;
    let mut pts = Vec::with_capacity(plan.cells.len() + 2);
    pts.push(start);
    let n = plan.cells.len();
    for (k, &(gx, gy)) in plan.cells.iter().enumerate() {
        // The first and last cell centres are replaced by the exact points.
        if k == 0 || k + 1 == n {
            continue;
        }
        pts.push(inflated.cell_center(gx, gy));
    }
    pts.push(goal);
    Ok(Path::new(pts))
}

/// The distance transform of the cells `truth` blocks and `known` does not.
fn unknown_cells(truth: &Grid, known: &Grid) -> Vec<f64> {
    let mut cells = truth.clone();
    for gy in 0..truth.height() as i64 {
        for gx in 0..truth.width() as i64 {
            cells.set(gx, gy, truth.blocked(gx, gy) && !known.blocked(gx, gy));
        }
    }
    cells.distance_transform()
}
