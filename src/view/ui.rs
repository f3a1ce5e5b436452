//! The page's interaction state the drawing shows: the tool and its brush,
//! the pointer, the robot being placed, the selection, whose forces are shown.

use glam::DVec2;
use serde::{Deserialize, Serialize};

/// The page's editing tools (what the canvas shows as feedback depends on it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Tool {
    /// Select and drag handles, pan.
    Select,
    /// Paint known walls.
    Wall,
    /// Paint unknown obstacles.
    Unknown,
    /// Erase both layers.
    Erase,
    /// Place a robot (press at the start, drag to the goal).
    Robot,
    /// Place a dynamic obstacle and its route.
    Dynamic,
}

impl Tool {
    /// The page's name of the tool (its `data-tool`).
    pub fn name(self) -> &'static str {
        match self {
            Tool::Select => "select",
            Tool::Wall => "wall",
            Tool::Unknown => "unknown",
            Tool::Erase => "erase",
            Tool::Robot => "robot",
            Tool::Dynamic => "dynamic",
        }
    }
}

/// What is selected, as the page sends it: `{kind: "robot" | "dynamic", index}` (or `null`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Selection {
    /// Robot or dynamic obstacle.
    pub kind: SelectionKind,
    /// Its index.
    pub index: usize,
}

/// The kinds of selectable things.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SelectionKind {
    /// A robot.
    Robot,
    /// A dynamic obstacle.
    Dynamic,
}

/// Whose forces the canvas shows.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ForceView {
    /// None.
    Off,
    /// The selected robot's (robot 0's while no robot is selected, as the plots).
    #[default]
    Selected,
    /// Every robot's.
    All,
}

/// A robot being placed with the robot tool: from its start to where its goal will be.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placing {
    /// Start, m.
    pub start: DVec2,
    /// Goal, m.
    pub goal: DVec2,
}

/// What the page's input state adds to the drawing.
#[derive(Clone, Debug, PartialEq)]
pub struct Ui {
    /// The editing tool.
    pub tool: Tool,
    /// Brush radius, cells.
    pub brush: f64,
    /// The pointer, CSS px (None when it is off the canvas).
    pub hover: Option<DVec2>,
    /// The robot being placed.
    pub placing: Option<Placing>,
    /// The selection.
    pub selected: Option<Selection>,
    /// Whose forces are drawn.
    pub forces: ForceView,
    /// The reader asked for reduced motion (`prefers-reduced-motion`): nothing pulses.
    pub reduced_motion: bool,
    /// The handle the keyboard has focused on the canvas ([`super::keys`]), ringed.
    pub keyboard: Option<super::pick::Pick>,
}

impl Default for Ui {
    fn default() -> Self {
        Ui {
            tool: Tool::Select,
            brush: 2.0,
            hover: None,
            placing: None,
            selected: None,
            forces: Default::default(),
            reduced_motion: false,
            keyboard: None,
        }
    }
}

impl Ui {
    /// The selected robot's index, if a robot is selected.
    pub fn selected_robot(&self) -> Option<usize> {
        self.selected.filter(|s| s.kind == SelectionKind::Robot).map(|s| s.index)
    }

    /// The selected dynamic obstacle's index, if one is selected.
    pub fn selected_dynamic(&self) -> Option<usize> {
        self.selected.filter(|s| s.kind == SelectionKind::Dynamic).map(|s| s.index)
    }

    /// Drops a selection that no longer exists (after an edit).
    pub fn keep_valid_selection(&mut self, robots: usize, dynamic: usize) {
        if let Some(s) = self.selected {
            let n = match s.kind {
                SelectionKind::Robot => robots,
                SelectionKind::Dynamic => dynamic,
            };
            if s.index >= n {
                self.selected = None;
            }
        }
    }

    /// The robot whose forces "selected" shows: the selected robot, else robot 0 (the one the plots show).
    pub fn force_focus(&self, n: usize) -> Option<usize> {
        self.selected_robot().filter(|&i| i < n).or((n > 0).then_some(0))
    }

    /// True when robot `i` of `n` has its forces shown.
    pub fn forces_shown(&self, n: usize, i: usize) -> bool {
        match self.forces {
            ForceView::Off => false,
            ForceView::Selected => self.force_focus(n) == Some(i),
            ForceView::All => true,
        }
    }
}
