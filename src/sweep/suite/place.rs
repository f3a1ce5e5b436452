//! What every family draws with: its own random stream per scene and
//! attempt, uniform draws on the scenes' grid, rooms, and the placer that
//! takes robots one by one as the world will check them.

use super::{Family, Half, MAPF_CELL, MAPF_SCALE, MAX_ITEM_DRAWS, MIN_TRAVEL, RESOLUTION};
use crate::formats::scenario::{DynamicSpec, MapSpec};
use crate::sim::geometry::closest_on_segment;
use crate::sim::grid::{BitGrid, Grid};
use crate::sim::params::Params;
use crate::sim::path::Path;
use crate::sim::rng::Rng;
use crate::sim::world::{plan_path, Planner};
use glam::DVec2;
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// A benchmark map drawn at the scene's resolution: each cell `MAPF_SCALE` cells a side.
pub(super) fn scaled(cells: &Grid) -> Result<Grid, String> {
    let k = MAPF_SCALE;
    let res = MAPF_CELL / k as f64;
    let mut g = Grid::new(cells.width() * k, cells.height() * k, res, DVec2::ZERO)?;
    for gy in 0..cells.height() as i64 {
        for gx in 0..cells.width() as i64 {
            if cells.blocked(gx, gy) {
                for dy in 0..k as i64 {
                    for dx in 0..k as i64 {
                        g.set(gx * k as i64 + dx, gy * k as i64 + dy, true);
                    }
                }
            }
        }
    }
    Ok(g)
}

/// The map-file name of a benchmark map in the scenes' folder.
pub(super) fn map_file_name(map: &str) -> String {
    format!("maps/{map}-x{MAPF_SCALE}.map")
}

/// A generator of its own for every (seed, family, half, scene, attempt).
pub(super) fn stream(seed: u64, family: Family, half: Half, k: usize, attempt: u32) -> Rng {
    let mut h = Rng::new(seed).next_u64();
    for x in [family as u64 + 1, half as u64 + 1, k as u64, u64::from(attempt)] {
        h = Rng::new(h ^ x.wrapping_mul(0xD6E8_FEB8_6659_FD93)).next_u64();
    }
    Rng::new(h)
}

/// Uniform in [lo, hi).
pub(super) fn uniform(r: &mut Rng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * r.uniform()
}

/// Uniform whole number in [lo, hi].
pub(super) fn int(r: &mut Rng, lo: usize, hi: usize) -> usize {
    if hi <= lo {
        return lo;
    }
    lo + (r.next_u64() % (hi - lo + 1) as u64) as usize
}

/// A heading uniform in [-pi, pi).
pub(super) fn heading(r: &mut Rng) -> f64 {
    uniform(r, -PI, PI)
}

/// `x` rounded to the grid of the drawn families.
pub(super) fn snap(x: f64) -> f64 {
    libm::round(x / RESOLUTION) * RESOLUTION
}

/// A random order of `0..n` (Fisher-Yates).
pub(super) fn shuffled(r: &mut Rng, n: usize) -> Vec<usize> {
    let mut v: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        let j = int(r, 0, i);
        v.swap(i, j);
    }
    v
}

/// Distance from `p` to a path's polyline, m.
pub(super) fn path_distance(p: DVec2, path: &Path) -> f64 {
    let pts = path.points();
    if pts.len() == 1 {
        return p.distance(pts[0]);
    }
    pts.windows(2).map(|w| p.distance(closest_on_segment(p, w[0], w[1]).0)).fold(f64::INFINITY, f64::min)
}

/// A robot the placer took.
pub(super) struct Placed {
    pub(super) start: DVec2,
    pub(super) heading: f64,
    pub(super) goal: DVec2,
    pub(super) path: Path,
}

/// Places robots one by one on a map, checking each start and goal pair as
/// the world will (the inflated map, the planner), and counting every refusal.
pub(super) struct Placer {
    pub(super) inflated: Grid,
    pub(super) bits: BitGrid,
    pub(super) planner: Planner,
    pub(super) params: Params,
    pub(super) separation: f64,
    pub(super) min_travel: f64,
    pub(super) max_plan: Option<f64>,
    pub(super) robots: Vec<Placed>,
    pub(super) refused: BTreeMap<String, u32>,
}

impl Placer {
    pub(super) fn new(known: &Grid, separation: f64, max_plan: Option<f64>) -> Placer {
        let params = Params::default();
        let inflated = known.inflate(params.inflation_radius());
        let bits = BitGrid::new(&inflated).with_jumps();
        Placer {
            inflated,
            bits,
            planner: Planner::new(),
            params,
            separation,
            min_travel: MIN_TRAVEL,
            max_plan,
            robots: vec![],
            refused: BTreeMap::new(),
        }
    }

    pub(super) fn refuse(&mut self, why: &str) {
        *self.refused.entry(why.to_string()).or_default() += 1;
    }

    pub(super) fn free(&self, p: DVec2) -> bool {
        let (gx, gy) = self.inflated.cell_of(p);
        self.inflated.contains(p) && !self.inflated.blocked(gx, gy)
    }

    /// Takes the robot when the pair passes every check (None); else counts
    /// and returns why not.
    pub(super) fn try_add(&mut self, start: DVec2, heading: f64, goal: DVec2) -> Option<&'static str> {
        // A hair under the separation still counts as the separation (lattices).
        let near = |a: DVec2, b: DVec2, d: f64| a.distance(b) < d - 1e-9;
        let mut why = if !self.free(start) {
            Some("start in the inflated margin")
        } else if !self.free(goal) {
            Some("goal in the inflated margin")
        } else if near(start, goal, self.min_travel) {
            Some("goal too near its start")
        } else if self.robots.iter().any(|r| near(r.start, start, self.separation)) {
            Some("start near another start")
        } else if self.robots.iter().any(|r| near(r.goal, goal, self.separation)) {
            Some("goal near another goal")
        } else {
            None
        };
        if why.is_none() {
            let maps = (&self.inflated, &self.bits);
            match plan_path(&mut self.planner, self.params.planner, maps, start, goal) {
                Err(_) => why = Some("goal unreachable"),
                Ok(p) if self.max_plan.is_some_and(|m| p.length() > m) => why = Some("plan longer than max-plan"),
                Ok(path) => self.robots.push(Placed { start, heading, goal, path }),
            }
        }
        if let Some(w) = why {
            self.refuse(w);
        }
        why
    }

    /// Draws pairs from `draw` until `n` robots stand, at most
    /// [`MAX_ITEM_DRAWS`] a robot.
    pub(super) fn fill(
        &mut self,
        r: &mut Rng,
        n: usize,
        mut draw: impl FnMut(&mut Rng, usize) -> (DVec2, f64, DVec2),
    ) -> Result<(), String> {
        while self.robots.len() < n {
            let i = self.robots.len();
            let mut taken = false;
            for _ in 0..MAX_ITEM_DRAWS {
                let (s, h, g) = draw(r, i);
                if self.try_add(s, h, g).is_none() {
                    taken = true;
                    break;
                }
            }
            if !taken {
                return Err(format!("robot {i} found no start and goal in {MAX_ITEM_DRAWS} draws"));
            }
        }
        Ok(())
    }
}

/// A scene as drawn, before it is checked as a whole.
pub(super) struct Draft {
    pub(super) known: Grid,
    pub(super) map_spec: MapSpec,
    pub(super) description: String,
    pub(super) placer: Placer,
    pub(super) dynamic: Vec<DynamicSpec>,
}

/// A room of `w` x `h` metres inside a one-cell border, on the drawn families' grid.
pub(super) fn room(w: f64, h: f64) -> Result<Grid, String> {
    let (nx, ny) = (libm::round(w / RESOLUTION) as usize + 2, libm::round(h / RESOLUTION) as usize + 2);
    let mut g = Grid::new(nx, ny, RESOLUTION, DVec2::ZERO)?;
    let (ew, eh) = (nx as f64 * RESOLUTION, ny as f64 * RESOLUTION);
    g.fill_box(0.0, 0.0, ew, RESOLUTION);
    g.fill_box(0.0, eh - RESOLUTION, ew, eh);
    g.fill_box(0.0, 0.0, RESOLUTION, eh);
    g.fill_box(ew - RESOLUTION, 0.0, ew, eh);
    Ok(g)
}

pub(super) fn inline(g: &Grid) -> MapSpec {
    MapSpec {
        resolution: Some(g.resolution()),
        origin: Some([g.origin().x, g.origin().y]),
        rows: Some(g.to_rows()),
        file: None,
        unknown_as_free: false,
    }
}

/// A point uniform in the box `[x0, x1] x [y0, y1]`.
pub(super) fn point_in(r: &mut Rng, x0: f64, y0: f64, x1: f64, y1: f64) -> DVec2 {
    DVec2::new(uniform(r, x0, x1), uniform(r, y0, y1))
}

/// Clearance kept from walls by the starts and goals drawn in a room, m.
pub(super) const WALL_MARGIN: f64 = 0.35;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::params::Params;

    #[test]
    fn streams_differ_by_every_key() {
        let first = |f, h, k, a| stream(1, f, h, k, a).next_u64();
        let base = first(Family::Mapf, Half::Choose, 0, 0);
        assert_ne!(base, first(Family::Blocks, Half::Choose, 0, 0));
        assert_ne!(base, first(Family::Mapf, Half::Report, 0, 0));
        assert_ne!(base, first(Family::Mapf, Half::Choose, 1, 0));
        assert_ne!(base, first(Family::Mapf, Half::Choose, 0, 1));
        assert_eq!(base, first(Family::Mapf, Half::Choose, 0, 0));
    }

    #[test]
    fn a_scaled_map_keeps_one_cell_corridors_open() {
        // A corridor one benchmark cell wide: its middle line stays free once inflated.
        let cells = Grid::from_rows(&["@@@@", "....", "@@@@"], MAPF_CELL, DVec2::ZERO).unwrap();
        let g = scaled(&cells).unwrap();
        assert_eq!((g.width(), g.height()), (20, 15));
        let inflated = g.inflate(Params::default().inflation_radius());
        // The map's edge counts as a wall too, so the corridor's two ends close.
        let gy = 7;
        assert!((2..18).all(|gx| !inflated.blocked(gx, gy)), "{:?}", inflated.to_rows());
        assert!((0..20).all(|gx| inflated.blocked(gx, gy + 1) && inflated.blocked(gx, gy - 1)));
    }
}
