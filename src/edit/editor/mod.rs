//! The scene editor: owns a [`Scenario`] and changes it with edit commands
//! (walls, unknown obstacles and their blobs, robots, dynamic obstacles, map size, controller,
//! parameters), each validated before it is kept, with bounded undo/redo.
//!
//! Coordinates are metres in the map's frame; positions are snapped to 1 mm
//! and headings to 1 mrad so that every value survives a JSON round trip
//! exactly (a shared link then replays the same run).

use crate::formats::scenario::Scenario;
use crate::sim::world::World;

mod map;
mod robots;
mod settings;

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
}

/// True when `a` and `b` have the same map: known grid (cells, size,
/// resolution, origin) and unknown obstacles.
fn same_map(a: &Scenario, b: &Scenario) -> bool {
    a.file.unknown_obstacles == b.file.unknown_obstacles && a.known == b.known
}
