//! The scene editor: owns a [`Scenario`] and changes it with edit commands
//! (walls, unknown obstacles and their blobs, robots, dynamic obstacles, map size, controller,
//! parameters), each validated before it is kept, with bounded undo/redo.
//!
//! Coordinates are metres in the map's frame; positions are snapped to 1 mm
//! and headings to 1 mrad so that every value survives a JSON round trip
//! exactly (a shared link then replays the same run).

use super::blob::BlobDrag;
use super::brush::{add_unknown_cells, brush_cells, covered, remove_unknown_cells, snap};
use crate::formats::scenario::{DynamicSpec, RobotSpec, Scenario};
use crate::sim::controller::ControllerKind;
use crate::sim::grid::Grid;
use crate::sim::obstacles::MotionMode;
use crate::sim::params::{Params, PlannerKind, ScanKind};
use crate::sim::world::World;
use glam::DVec2;

/// Most undo steps kept, whatever the map size.
pub const MAX_UNDO: usize = 100;
/// Memory budget of the undo history, cells (snapshots of big maps keep fewer steps).
pub const UNDO_CELL_BUDGET: usize = 32 * 1024 * 1024;

/// Which layer a brush paints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layer {
    /// Walls of the known map (the planner sees them).
    Known,
    /// Unknown static obstacles (only the LiDAR sees them).
    Unknown,
}

/// A scenario with edit commands and undo/redo.
#[derive(Clone, Debug)]
pub struct Editor {
    scenario: Scenario,
    undo: Vec<Scenario>,
    redo: Vec<Scenario>,
    in_stroke: bool,
    stroke_saved: bool,
    version: u64,
    map_version: u64,
}

impl Editor {
    /// An editor over `scenario` (normalised: see [`crate::formats::share::normalized`]).
    pub fn new(scenario: Scenario) -> Editor {
        Editor {
            scenario: crate::formats::share::normalized(scenario),
            undo: Vec::new(),
            redo: Vec::new(),
            in_stroke: false,
            stroke_saved: false,
            version: 0,
            map_version: 0,
        }
    }

    /// The current scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// Counts accepted changes (undo and redo included); see also [`Editor::map_version`].
    pub fn version(&self) -> u64 {
        self.version
    }

    /// Counts the accepted changes of the map: the known grid (cells, size,
    /// resolution, origin) or the unknown obstacles. Other edits (a goal drag, a
    /// parameter) leave it alone; the page rebuilds its map image only when it moves.
    pub fn map_version(&self) -> u64 {
        self.map_version
    }

    /// Moves the counters after the scene went from `prev` to the current one.
    fn bump(&mut self, prev: &Scenario) {
        self.version += 1;
        if !same_map(prev, &self.scenario) {
            self.map_version += 1;
        }
    }

    /// A fresh world of the current scenario (the sim restarts after every edit).
    pub fn build_world(&self) -> World {
        World::new(&self.scenario.world_spec())
    }

    fn depth(&self) -> usize {
        let cells = self.scenario.known.width() * self.scenario.known.height();
        (UNDO_CELL_BUDGET / cells.max(1)).clamp(4, MAX_UNDO)
    }

    /// Applies `f` to a copy; keeps it (with an undo step) only if it validates.
    fn edit<T>(&mut self, f: impl FnOnce(&mut Scenario) -> Result<T, String>) -> Result<T, String> {
        let mut next = self.scenario.clone();
        let out = f(&mut next)?;
        next.validate()?;
        let map_changed = !same_map(&self.scenario, &next);
        if !(self.in_stroke && self.stroke_saved) {
            let prev = std::mem::replace(&mut self.scenario, next);
            self.undo.push(prev);
            let depth = self.depth();
            if self.undo.len() > depth {
                let extra = self.undo.len() - depth;
                self.undo.drain(..extra);
            }
            self.stroke_saved = self.in_stroke;
        } else {
            self.scenario = next;
        }
        self.redo.clear();
        self.version += 1;
        if map_changed {
            self.map_version += 1;
        }
        Ok(out)
    }

    /// Starts a stroke: the edits until [`Editor::end_stroke`] make one undo step.
    pub fn begin_stroke(&mut self) {
        self.in_stroke = true;
        self.stroke_saved = false;
    }

    /// Ends a stroke.
    pub fn end_stroke(&mut self) {
        self.in_stroke = false;
        self.stroke_saved = false;
    }

    /// Replaces the whole scenario (undoable).
    pub fn load(&mut self, sc: Scenario) -> Result<(), String> {
        let sc = crate::formats::share::normalized(sc);
        self.edit(|s| {
            *s = sc;
            Ok(())
        })
    }

    /// Undoes the last edit; false when there is none. A stroke in progress
    /// starts a new undo step after it.
    pub fn undo(&mut self) -> bool {
        self.stroke_saved = false;
        match self.undo.pop() {
            Some(prev) => {
                let now = std::mem::replace(&mut self.scenario, prev);
                self.bump(&now);
                self.redo.push(now);
                true
            }
            None => false,
        }
    }

    /// Redoes the last undone edit; false when there is none.
    pub fn redo(&mut self) -> bool {
        self.stroke_saved = false;
        match self.redo.pop() {
            Some(next) => {
                let now = std::mem::replace(&mut self.scenario, next);
                self.bump(&now);
                self.undo.push(now);
                true
            }
            None => false,
        }
    }

    /// Number of undo steps available.
    pub fn undo_len(&self) -> usize {
        self.undo.len()
    }

    /// Number of redo steps available.
    pub fn redo_len(&self) -> usize {
        self.redo.len()
    }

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

    fn robot_index(&self, i: usize) -> Result<usize, String> {
        let n = self.scenario.file.robots.len();
        if i < n {
            Ok(i)
        } else {
            Err(format!("robot {i}: no such robot (there are {n})"))
        }
    }

    fn dynamic_index(&self, i: usize) -> Result<usize, String> {
        let n = self.scenario.file.dynamic_obstacles.len();
        if i < n {
            Ok(i)
        } else {
            Err(format!("dynamic obstacle {i}: no such obstacle (there are {n})"))
        }
    }

    /// Moves robot `i`'s start position.
    pub fn set_robot_start(&mut self, i: usize, x: f64, y: f64) -> Result<(), String> {
        let i = self.robot_index(i)?;
        self.edit(|s| {
            let r = &mut s.file.robots[i];
            r.start[0] = snap(x);
            r.start[1] = snap(y);
            Ok(())
        })
    }

    /// Sets robot `i`'s start heading, rad.
    pub fn set_robot_heading(&mut self, i: usize, theta: f64) -> Result<(), String> {
        let i = self.robot_index(i)?;
        // The scenario file's limit: a huge angle has lost its fraction of a turn.
        if !(theta.is_finite() && theta.abs() <= 1000.0) {
            return Err(format!("robots[{i}].start: heading {theta} must be a finite angle of at most 1000 rad"));
        }
        self.edit(|s| {
            s.file.robots[i].start[2] = snap(crate::sim::geometry::wrap_angle(theta));
            Ok(())
        })
    }

    /// Moves robot `i`'s goal.
    pub fn set_robot_goal(&mut self, i: usize, x: f64, y: f64) -> Result<(), String> {
        let i = self.robot_index(i)?;
        self.edit(|s| {
            s.file.robots[i].goal = [snap(x), snap(y)];
            Ok(())
        })
    }

    /// Adds a robot; returns its index.
    pub fn add_robot(&mut self, start: [f64; 3], goal: [f64; 2], controller: ControllerKind) -> Result<usize, String> {
        self.edit(|s| {
            let start = [snap(start[0]), snap(start[1]), snap(crate::sim::geometry::wrap_angle(start[2]))];
            s.file.robots.push(RobotSpec { start, goal: [snap(goal[0]), snap(goal[1])], controller });
            Ok(s.file.robots.len() - 1)
        })
    }

    /// Removes robot `i` (the last robot cannot be removed).
    pub fn remove_robot(&mut self, i: usize) -> Result<(), String> {
        let i = self.robot_index(i)?;
        if self.scenario.file.robots.len() == 1 {
            return Err("robots: the scene needs at least one robot; add another before removing this one".into());
        }
        self.edit(|s| {
            s.file.robots.remove(i);
            Ok(())
        })
    }

    /// Sets the controller of robot `which`, or of every robot when `None`.
    pub fn set_controller(&mut self, which: Option<usize>, kind: ControllerKind) -> Result<(), String> {
        if let Some(i) = which {
            self.robot_index(i)?;
        }
        self.edit(|s| {
            for (j, r) in s.file.robots.iter_mut().enumerate() {
                if which.is_none_or(|i| i == j) {
                    r.controller = kind;
                }
            }
            Ok(())
        })
    }

    /// Adds a dynamic obstacle starting at (x, y); returns its index.
    pub fn add_dynamic(&mut self, x: f64, y: f64, radius: f64, speed: f64, mode: MotionMode) -> Result<usize, String> {
        self.edit(|s| {
            s.file.dynamic_obstacles.push(DynamicSpec {
                radius: snap(radius),
                speed: snap(speed),
                mode,
                start_delay_s: 0.0,
                waypoints: vec![[snap(x), snap(y)]],
            });
            Ok(s.file.dynamic_obstacles.len() - 1)
        })
    }

    /// Appends a waypoint to obstacle `i`'s route.
    pub fn add_waypoint(&mut self, i: usize, x: f64, y: f64) -> Result<(), String> {
        let i = self.dynamic_index(i)?;
        self.edit(|s| {
            s.file.dynamic_obstacles[i].waypoints.push([snap(x), snap(y)]);
            Ok(())
        })
    }

    /// Moves waypoint `j` of obstacle `i`.
    pub fn move_waypoint(&mut self, i: usize, j: usize, x: f64, y: f64) -> Result<(), String> {
        let i = self.dynamic_index(i)?;
        let n = self.scenario.file.dynamic_obstacles[i].waypoints.len();
        if j >= n {
            return Err(format!("dynamic obstacle {i}: no waypoint {j} (it has {n})"));
        }
        self.edit(|s| {
            s.file.dynamic_obstacles[i].waypoints[j] = [snap(x), snap(y)];
            Ok(())
        })
    }

    /// Replaces obstacle `i`'s route.
    pub fn set_route(&mut self, i: usize, waypoints: &[[f64; 2]]) -> Result<(), String> {
        let i = self.dynamic_index(i)?;
        self.edit(|s| {
            s.file.dynamic_obstacles[i].waypoints = waypoints.iter().map(|w| [snap(w[0]), snap(w[1])]).collect();
            Ok(())
        })
    }

    /// Sets obstacle `i`'s radius (m), speed (m/s), mode and start delay (s).
    pub fn set_dynamic(
        &mut self,
        i: usize,
        radius: f64,
        speed: f64,
        mode: MotionMode,
        start_delay_s: f64,
    ) -> Result<(), String> {
        let i = self.dynamic_index(i)?;
        self.edit(|s| {
            let d = &mut s.file.dynamic_obstacles[i];
            d.radius = snap(radius);
            d.speed = snap(speed);
            d.mode = mode;
            d.start_delay_s = snap(start_delay_s);
            Ok(())
        })
    }

    /// Removes dynamic obstacle `i`.
    pub fn remove_dynamic(&mut self, i: usize) -> Result<(), String> {
        let i = self.dynamic_index(i)?;
        self.edit(|s| {
            s.file.dynamic_obstacles.remove(i);
            Ok(())
        })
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

    /// Sets one numeric parameter by name (validated by [`Params::with`]).
    /// Checks what [`Editor::set_param`] would do, against the whole scene
    /// (including the step's stability limits), without changing anything.
    pub fn check_param(&self, name: &str, value: f64) -> Result<(), String> {
        let mut next = self.scenario.clone();
        next.file.params = next.file.params.with(name, value)?;
        Ok(next.validate()?)
    }

    /// Checks what [`Editor::set_sim`] would do, without changing anything.
    pub fn check_sim(&self, seed: u64, duration_s: f64, dt: f64) -> Result<(), String> {
        let mut next = self.scenario.clone();
        next.file.sim.seed = seed;
        next.file.sim.duration_s = duration_s;
        next.file.sim.dt = dt;
        Ok(next.validate()?)
    }

    /// Sets a parameter by name (validated).
    pub fn set_param(&mut self, name: &str, value: f64) -> Result<(), String> {
        let p = self.scenario.file.params.with(name, value)?;
        self.edit(|s| {
            s.file.params = p;
            Ok(())
        })
    }

    /// Sets the LiDAR layout.
    pub fn set_scan(&mut self, kind: ScanKind) -> Result<(), String> {
        self.edit(|s| {
            s.file.params.sensing.scan = kind;
            Ok(())
        })
    }

    /// Sets the path planner.
    pub fn set_planner(&mut self, kind: PlannerKind) -> Result<(), String> {
        self.edit(|s| {
            s.file.params.planner = kind;
            Ok(())
        })
    }

    /// Restores the default parameters of the scene's version of the defaults
    /// ([`Editor::upgrade_defaults`] moves to this build's).
    pub fn reset_params(&mut self) -> Result<(), String> {
        let p = Params::defaults(self.scenario.file.defaults)?;
        self.edit(|s| {
            s.file.params = p;
            Ok(())
        })
    }

    /// Switches every parameter beyond the paper to its default (`on`, in the
    /// scene's version of the defaults) or off (the paper's controller), as
    /// one undoable edit.
    pub fn set_beyond_paper(&mut self, on: bool) -> Result<(), String> {
        let p = self.scenario.file.params.with_beyond_paper_for(on, self.scenario.file.defaults);
        self.edit(|s| {
            s.file.params = p;
            Ok(())
        })
    }

    /// The scene's version of the defaults and this build's.
    pub fn defaults_versions(&self) -> (u32, u32) {
        (self.scenario.file.defaults, crate::sim::defaults::CURRENT_DEFAULTS)
    }

    /// Moves the scene to this build's defaults, as one undoable edit: every
    /// parameter at its old default takes the new one, the parameters the
    /// scene changed and everything else stay ([`Params::rebased`]). Returns
    /// false (and records nothing) when the scene has this build's defaults already.
    pub fn upgrade_defaults(&mut self) -> Result<bool, String> {
        let (from, to) = self.defaults_versions();
        if from == to {
            return Ok(false);
        }
        let p = self.scenario.file.params.rebased(from, to)?;
        self.edit(|s| {
            s.file.params = p;
            s.file.defaults = to;
            Ok(true)
        })
    }

    /// Sets the seed, duration (s) and time step (s).
    pub fn set_sim(&mut self, seed: u64, duration_s: f64, dt: f64) -> Result<(), String> {
        self.edit(|s| {
            s.file.sim.seed = seed;
            s.file.sim.duration_s = duration_s;
            s.file.sim.dt = dt;
            Ok(())
        })
    }

    /// Turns compare mode on with `spec` (the pair of controllers and the layout), or off with `None`.
    pub fn set_compare(&mut self, spec: Option<crate::formats::scenario::CompareSpec>) -> Result<(), String> {
        self.edit(|s| {
            s.file.compare = spec;
            Ok(())
        })
    }

    /// Renames the scene.
    pub fn set_name(&mut self, name: &str) -> Result<(), String> {
        self.edit(|s| {
            s.file.name = name.to_string();
            Ok(())
        })
    }
}

/// True when `a` and `b` have the same map: known grid (cells, size,
/// resolution, origin) and unknown obstacles.
fn same_map(a: &Scenario, b: &Scenario) -> bool {
    a.file.unknown_obstacles == b.file.unknown_obstacles && a.known == b.known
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
