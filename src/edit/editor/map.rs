//! The editor's map edits: painting and erasing the known and the unknown
//! layers, dragging blobs, resizing, clearing and replacing the map.

use super::{Editor, Layer};
use crate::edit::blob::BlobDrag;
use crate::edit::brush::{add_unknown_cells, brush_cells, covered, remove_unknown_cells, snap};
use crate::formats::scenario::RobotSpec;
use crate::sim::controller::ControllerKind;
use crate::sim::grid::Grid;
use glam::DVec2;

impl Editor {
    /// Paints (`blocked`) or erases a disc of cells of radius `radius_cells`
    /// around (x, y) on `layer`; returns how many cells changed.
    pub fn paint(&mut self, layer: Layer, x: f64, y: f64, radius_cells: f64, blocked: bool) -> Result<usize, String> {
        let g = &self.scenario.known;
        let widest = g.width().max(g.height()) as f64;
        if !(radius_cells.is_finite() && (0.0..=widest).contains(&radius_cells)) {
            return Err(format!("paint: brush radius {radius_cells} must be between 0 and {widest} cells"));
        }
        let cells = brush_cells(&self.scenario.known, x, y, radius_cells);
        if cells.is_empty() {
            return Err(format!("paint: ({x:.2}, {y:.2}) is off the map"));
        }
        let changed = match layer {
            Layer::Known => cells.iter().filter(|&&(gx, gy)| self.scenario.known.blocked(gx, gy) != blocked).count(),
            Layer::Unknown => {
                let g = &self.scenario.known;
                let obs = &self.scenario.file.unknown_obstacles;
                cells.iter().filter(|&&(gx, gy)| covered(obs, g.cell_center(gx, gy)) != blocked).count()
            }
        };
        if changed == 0 {
            return Ok(0);
        }
        self.edit(|s| {
            match layer {
                Layer::Known => {
                    for &(gx, gy) in &cells {
                        s.known.set(gx, gy, blocked);
                    }
                }
                Layer::Unknown if blocked => add_unknown_cells(s, &cells),
                Layer::Unknown => remove_unknown_cells(s, &cells),
            }
            Ok(changed)
        })
    }

    /// Erases both layers under the brush; returns how many cells changed.
    pub fn erase(&mut self, x: f64, y: f64, radius_cells: f64) -> Result<usize, String> {
        let was = (self.in_stroke, self.stroke_saved);
        if !self.in_stroke {
            self.begin_stroke();
        }
        let a = self.paint(Layer::Known, x, y, radius_cells, false);
        let b = self.paint(Layer::Unknown, x, y, radius_cells, false);
        if !was.0 {
            self.end_stroke();
        }
        Ok(a? + b?)
    }

    /// Picks the blob of unknown cells under (x, y) for [`Editor::move_blob`]:
    /// `None` on a free cell or a known wall, an error off the map.
    pub fn pick_blob(&self, x: f64, y: f64) -> Result<Option<BlobDrag>, String> {
        BlobDrag::pick(&self.scenario, x, y)
    }

    /// Moves the picked blob by (dx, dy) cells from where it was picked,
    /// stopping at the map's edge (see [`BlobDrag::clamp`]); cells landing on
    /// known walls are absorbed. Returns false when it was there already. In
    /// a stroke the whole drag is one undo step.
    pub fn move_blob(&mut self, drag: &mut BlobDrag, dx: i64, dy: i64) -> Result<bool, String> {
        let offset = drag.clamp(dx, dy, self.scenario.known.width(), self.scenario.known.height());
        if offset == drag.offset() {
            return Ok(false);
        }
        self.edit(|s| {
            drag.place(s, offset);
            Ok(())
        })?;
        drag.moved_to(offset);
        Ok(true)
    }

    /// Resizes the map to `width` x `height` cells, keeping the cells that
    /// still fit (anchored at the bottom-left corner); fails if a robot or
    /// goal would fall off.
    pub fn resize(&mut self, width: usize, height: usize) -> Result<(), String> {
        self.edit(|s| {
            let old = &s.known;
            let mut g = Grid::new(width, height, old.resolution(), old.origin())?;
            for gy in 0..height.min(old.height()) as i64 {
                for gx in 0..width.min(old.width()) as i64 {
                    g.set(gx, gy, old.blocked(gx, gy));
                }
            }
            s.known = g;
            Ok(())
        })
    }

    /// Clears the map: no walls, no unknown obstacles (robots and dynamic obstacles stay).
    pub fn clear_map(&mut self) -> Result<(), String> {
        self.edit(|s| {
            let g = &s.known;
            s.known = Grid::new(g.width(), g.height(), g.resolution(), g.origin())?;
            s.file.unknown_obstacles.clear();
            Ok(())
        })
    }

    /// Replaces the known map (e.g. a loaded ROS or Moving AI map): the
    /// previous scene's unknown and dynamic obstacles are dropped, robots off
    /// the new map or on a wall (their start or goal in its inflated margin,
    /// or their disc on a wall) are dropped, and if none is left one robot is
    /// placed on free cells far apart.
    pub fn replace_map(&mut self, grid: Grid, name: &str) -> Result<(), String> {
        let inflated = grid.inflate(self.scenario.file.params.inflation_radius());
        let footprint = self.scenario.file.params.robot.footprint_radius;
        let free = |p: DVec2| grid.contains(p) && !inflated.blocked(inflated.cell_of(p).0, inflated.cell_of(p).1);
        let mut robots: Vec<RobotSpec> = self
            .scenario
            .file
            .robots
            .iter()
            .filter(|r| {
                let s = DVec2::new(r.start[0], r.start[1]);
                free(s)
                    && free(DVec2::new(r.goal[0], r.goal[1]))
                    && crate::formats::setup::wall_overlap(&grid, s, footprint).is_none()
            })
            .cloned()
            .collect();
        if robots.is_empty() {
            let (s, g) =
                far_free_cells(&inflated).ok_or_else(|| format!("{name}: the map has no free cell for a robot"))?;
            robots.push(RobotSpec {
                start: [snap(s.x), snap(s.y), 0.0],
                goal: [snap(g.x), snap(g.y)],
                controller: ControllerKind::Adaptive,
            });
        }
        self.edit(|s| {
            s.file.unknown_obstacles.clear();
            s.file.dynamic_obstacles.clear();
            s.file.description = "A loaded map: place robots, goals and obstacles on it.".to_string();
            s.file.robots = robots;
            s.file.name = name.to_string();
            s.known = grid;
            Ok(())
        })
    }
}

/// Two free cells of `inflated` far apart (the first free and the last free in scan order).
fn far_free_cells(inflated: &Grid) -> Option<(DVec2, DVec2)> {
    let (w, h) = (inflated.width() as i64, inflated.height() as i64);
    let mut all = (0..h).flat_map(|gy| (0..w).map(move |gx| (gx, gy)));
    let first = all.find(|&(gx, gy)| !inflated.blocked(gx, gy))?;
    let last =
        (0..h).rev().flat_map(|gy| (0..w).rev().map(move |gx| (gx, gy))).find(|&(gx, gy)| !inflated.blocked(gx, gy))?;
    Some((inflated.cell_center(first.0, first.1), inflated.cell_center(last.0, last.1)))
}
