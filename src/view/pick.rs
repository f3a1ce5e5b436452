//! Hit-testing: in one place, the geometry of every handle the pointer can
//! pick (heading handles, goals, starts and bodies, route points, dynamic
//! obstacles, unknown cells) and the order they are tried in.

use super::camera::Camera;
use super::lod::start_handles_shown;
use super::ui::{Tool, Ui};
use crate::sim::world::World;
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// Distance of the heading handle from the start position, m.
pub const HEADING_HANDLE_M: f64 = 0.45;
/// Pick radius of a heading handle, px.
pub const HEADING_PICK_PX: f64 = 9.0;
/// Pick radius of a goal, px.
pub const GOAL_PICK_PX: f64 = 10.0;
/// Pick radius of a route point, px.
pub const WAYPOINT_PICK_PX: f64 = 8.0;
/// A click this close to a route's last point finishes the route, px.
pub const ROUTE_END_PX: f64 = 6.0;
/// Smallest pick radius of a robot body or start, px (plus [`BODY_PICK_SLACK_PX`]).
pub const BODY_PICK_MIN_PX: f64 = 6.0;
/// Slack added around a body's pick radius, px.
pub const BODY_PICK_SLACK_PX: f64 = 3.0;
/// Smallest pick radius of a dynamic obstacle, px.
pub const DYNAMIC_PICK_MIN_PX: f64 = 8.0;

/// A handle under the pointer, as [`pick`] finds it and the page hands it
/// back to drag it: `{kind: "heading", robot: 0}` etc.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Pick {
    /// Robot `robot`'s start heading handle.
    Heading {
        /// Robot index.
        robot: usize,
    },
    /// Robot `robot`'s goal.
    Goal {
        /// Robot index.
        robot: usize,
    },
    /// Robot `robot`'s start (its start ghost or its body).
    Start {
        /// Robot index.
        robot: usize,
    },
    /// Waypoint `waypoint` of dynamic obstacle `obstacle`.
    Waypoint {
        /// Obstacle index.
        obstacle: usize,
        /// Waypoint index.
        waypoint: usize,
    },
    /// Dynamic obstacle `obstacle`'s disc (selectable, not draggable).
    Dynamic {
        /// Obstacle index.
        obstacle: usize,
    },
    /// The blob of unknown (red) cells holding cell (gx, gy), dragged whole.
    Blob {
        /// Column of the cell pressed.
        gx: i64,
        /// Row of the cell pressed.
        gy: i64,
    },
}

/// Where the heading handle of a robot starting at `start` with heading `theta` sits, m.
pub fn heading_handle(start: DVec2, theta: f64) -> DVec2 {
    start + DVec2::new(libm::cos(theta), libm::sin(theta)) * HEADING_HANDLE_M
}

/// The handle under the pointer at `s` (CSS px), by priority: heading handles,
/// goals, starts and bodies, route points, dynamic obstacles (the last drawn
/// first); then, with the select tool, an unknown (red) cell of the map.
pub fn pick(world: &World, cam: &Camera, ui: &Ui, s: DVec2) -> Option<Pick> {
    if !s.is_finite() {
        return None;
    }
    let near = |p: DVec2, r: f64| cam.to_screen(p).distance(s) <= r;
    pick_robot(world, cam, ui, &near).or_else(|| pick_dynamic(world, cam, &near)).or_else(|| {
        let (gx, gy) = world.known().cell_of(cam.to_world(s));
        let truth = world.truth();
        let red = truth.contains_cell(gx, gy) && truth.blocked(gx, gy) && !world.known().blocked(gx, gy);
        (ui.tool == Tool::Select && red).then_some(Pick::Blob { gx, gy })
    })
}

/// The robots' handles: heading handles, then goals, then starts and bodies.
fn pick_robot(world: &World, cam: &Camera, ui: &Ui, near: &dyn Fn(DVec2, f64) -> bool) -> Option<Pick> {
    let robots = &world.robots;
    let n = robots.len();
    for (i, r) in robots.iter().enumerate().rev() {
        if start_handles_shown(n, i, ui) && near(heading_handle(r.start.position, r.start.theta), HEADING_PICK_PX) {
            return Some(Pick::Heading { robot: i });
        }
    }
    for (i, r) in robots.iter().enumerate().rev() {
        if near(r.goal, GOAL_PICK_PX) {
            return Some(Pick::Goal { robot: i });
        }
    }
    let body = (world.params.robot.footprint_radius * cam.scale).max(BODY_PICK_MIN_PX) + BODY_PICK_SLACK_PX;
    for (i, r) in robots.iter().enumerate().rev() {
        if near(r.pose.position, body) || (start_handles_shown(n, i, ui) && near(r.start.position, body)) {
            return Some(Pick::Start { robot: i });
        }
    }
    None
}

/// The dynamic obstacles' handles: route points, then discs.
fn pick_dynamic(world: &World, cam: &Camera, near: &dyn Fn(DVec2, f64) -> bool) -> Option<Pick> {
    for (i, d) in world.dynamic.iter().enumerate().rev() {
        for (j, w) in d.waypoints.iter().enumerate().rev() {
            if near(*w, WAYPOINT_PICK_PX) {
                return Some(Pick::Waypoint { obstacle: i, waypoint: j });
            }
        }
    }
    let t = world.time();
    for (i, d) in world.dynamic.iter().enumerate().rev() {
        if near(d.position(t), (d.radius * cam.scale).max(DYNAMIC_PICK_MIN_PX)) {
            return Some(Pick::Dynamic { obstacle: i });
        }
    }
    None
}

/// True when `s` (CSS px) is on the last route point of dynamic obstacle `i`.
pub fn near_route_end(world: &World, cam: &Camera, i: usize, s: DVec2) -> bool {
    let last = world.dynamic.get(i).and_then(|d| d.waypoints.last());
    last.is_some_and(|w| s.is_finite() && cam.to_screen(*w).distance(s) < ROUTE_END_PX)
}
