//! What the page's panels show, as plain values the handle sends to
//! JavaScript: the parameter table's rows, the scene without its cells, the
//! selection's details, the metrics rows, the versions of the defaults and
//! what opening a ROS map found. Platform-free, so that it is tested natively.

use crate::formats::scenario::{DynamicSpec, RobotSpec, ScenarioFile, SimSpec};
use crate::sim::controller::ControllerKind;
use crate::sim::metrics::RobotReport;
use crate::sim::obstacles::MotionMode;
use crate::sim::params::{ParamInfo, Params};
use crate::sim::world::World;
use crate::view::palette::robot_color;
use crate::view::ui::{Selection, SelectionKind};
use serde::Serialize;

/// One row of `param_table()`: the core's [`ParamInfo`] (name, label, range,
/// group, note) and the value that switches it off.
#[derive(Clone, Debug, Serialize)]
pub struct ParamRow {
    /// The core's description of the parameter.
    #[serde(flatten)]
    pub info: &'static ParamInfo,
    /// For a parameter beyond the paper, the value that gives the paper's law ([`Params::off_value`]); `null` otherwise.
    pub off: Option<f64>,
}

impl ParamRow {
    /// The row of `info`.
    pub fn new(info: &'static ParamInfo) -> ParamRow {
        ParamRow { info, off: Params::off_value(info) }
    }
}

/// How many unknown (red) cells the map has and their bounding box, cells.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct CellExtent {
    /// Number of unknown cells.
    pub cells: usize,
    /// Lowest column and row.
    pub min: [i64; 2],
    /// Highest column and row.
    pub max: [i64; 2],
}

/// The size and placement of the map.
#[derive(Clone, Debug, Serialize)]
pub struct MapInfo {
    /// Width, cells.
    pub width: usize,
    /// Height, cells.
    pub height: usize,
    /// Metres per cell.
    pub resolution: f64,
    /// World position of the bottom-left corner, m.
    pub origin: [f64; 2],
}

/// The scene without its map cells and unknown boxes (the panels' view of it).
#[derive(Clone, Debug, Serialize)]
pub struct SceneInfo<'a> {
    /// Scene name.
    pub name: &'a str,
    /// What it shows.
    pub description: &'a str,
    /// The robots as written.
    pub robots: &'a [RobotSpec],
    /// The dynamic obstacles as written.
    pub dynamic_obstacles: &'a [DynamicSpec],
    /// How many unknown-obstacle boxes there are.
    pub unknown_obstacles: usize,
    /// Every parameter (flat, as in scenario files).
    pub params: &'a Params,
    /// Step, time limit, seed.
    pub sim: &'a SimSpec,
    /// The map's size and placement.
    pub map: MapInfo,
    /// The preset this scene is, unedited apart from compare mode.
    pub preset: Option<&'static str>,
}

impl<'a> SceneInfo<'a> {
    /// The info of `file` on a map described by `map`.
    pub fn new(file: &'a ScenarioFile, map: MapInfo) -> SceneInfo<'a> {
        SceneInfo {
            name: &file.name,
            description: &file.description,
            robots: &file.robots,
            dynamic_obstacles: &file.dynamic_obstacles,
            unknown_obstacles: file.unknown_obstacles.len(),
            params: &file.params,
            sim: &file.sim,
            map,
            preset: crate::formats::presets::unedited(file),
        }
    }
}

/// The details of the selection, for the selection panel.
#[derive(Clone, Debug, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SelectionInfo {
    /// A robot.
    Robot {
        /// Robot index.
        index: usize,
        /// Its colour on the canvas.
        color: &'static str,
        /// Its controller.
        controller: ControllerKind,
        /// Start pose [x, y, theta].
        start: [f64; 3],
        /// Goal [x, y].
        goal: [f64; 2],
        /// Why it has no path, if it has none.
        plan_error: Option<String>,
        /// True while it waits stalled (from half the stall time without progress, blocked, until it moves again).
        stalled: bool,
        /// True while it is stuck, whatever holds it (`Robot::stuck`: no
        /// progress along its path, or turning in place, for too long).
        stuck: bool,
        /// What the layer beyond the paper is doing with it (`LayerState::name`).
        layer: &'static str,
        /// Stalls detected so far in this run (each tries a replan).
        stalls: u32,
        /// Replans that found a path so far in this run.
        replans: u32,
    },
    /// A dynamic obstacle.
    Dynamic {
        /// Obstacle index.
        index: usize,
        /// Disc radius, m.
        radius: f64,
        /// Speed, m/s.
        speed: f64,
        /// How it goes along its route.
        mode: MotionMode,
        /// Time before it moves, s.
        start_delay_s: f64,
        /// Route vertices.
        waypoints: Vec<[f64; 2]>,
    },
}

impl SelectionInfo {
    /// The details of selection `s` in scene `file` run as `world` (None when it names nothing).
    pub fn of(s: Selection, file: &ScenarioFile, world: &World) -> Option<SelectionInfo> {
        let (t, i) = (world.time(), s.index);
        match s.kind {
            SelectionKind::Robot => file.robots.get(i).map(|r| {
                let live = world.robots.get(i);
                let stall = live.map(|w| &w.stall);
                SelectionInfo::Robot {
                    index: i,
                    color: robot_color(i),
                    controller: r.controller,
                    start: r.start,
                    goal: r.goal,
                    plan_error: live.and_then(|w| w.plan_error.as_ref()).map(|e| e.to_string()),
                    stalled: live.is_some_and(|w| w.stall.stalled && !w.reached),
                    stuck: live.is_some_and(|w| w.stuck(t)),
                    layer: live.map_or("following", |w| w.layer_state(&world.params, t).name()),
                    stalls: stall.map_or(0, |w| w.stalls),
                    replans: stall.map_or(0, |w| w.replans),
                }
            }),
            SelectionKind::Dynamic => file.dynamic_obstacles.get(i).map(|d| SelectionInfo::Dynamic {
                index: i,
                radius: d.radius,
                speed: d.speed,
                mode: d.mode,
                start_delay_s: d.start_delay_s,
                waypoints: d.waypoints.clone(),
            }),
        }
    }
}

/// The versions of the defaults: the scene's and this build's, and what changed between them.
#[derive(Clone, Debug, Serialize)]
pub struct DefaultsInfo {
    /// The version the scene records.
    pub scene: u32,
    /// This build's version.
    pub current: u32,
    /// What each version after the scene's changed, oldest first.
    pub changes: Vec<&'static str>,
}

/// A message about one robot (a planning failure, a goal warning).
#[derive(Clone, Debug, Serialize)]
pub struct RobotMessage {
    /// Robot index.
    pub robot: usize,
    /// What is wrong.
    pub message: String,
}

/// One row of the metrics table: the §7 report and the gains in use now.
#[derive(Clone, Debug, Serialize)]
pub struct MetricsRow {
    /// The report.
    #[serde(flatten)]
    pub report: RobotReport,
    /// Stiffness K now.
    pub k: f64,
    /// Damping D now.
    pub d: f64,
}

impl MetricsRow {
    /// The rows of every robot of `w`: its §7 report and the gains it uses now.
    pub fn rows(w: &World) -> Vec<MetricsRow> {
        let gains = w.robots.iter().map(|r| (r.control.adaptation.k, r.control.adaptation.d));
        w.reports().into_iter().zip(gains).map(|(report, (k, d))| MetricsRow { report, k, d }).collect()
    }
}

/// What opening a ROS map found.
#[derive(Clone, Debug, Serialize)]
pub struct RosMapSummary {
    /// Free cells.
    pub free: usize,
    /// Occupied cells.
    pub occupied: usize,
    /// Unknown cells.
    pub unknown: usize,
    /// Whether unknown cells count as free.
    pub unknown_as_free: bool,
    /// The origin's yaw, rad (not applied).
    pub yaw: f64,
}
