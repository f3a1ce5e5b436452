//! The canvas from the keyboard: Tab and Shift+Tab step through the handles a
//! pointer can drag (each robot's start, heading and goal, then each route
//! point of each dynamic obstacle), the arrow keys move the focused one (a
//! heading turns), and past the last handle the focus leaves the canvas, so
//! the keyboard is never trapped. The focused handle is ringed on the canvas
//! and named in words for the page's live region.

use super::camera::Camera;
use super::frame::{dashed, Frame, Layer};
use super::palette::{INK, WHITE};
use super::pick::{heading_handle, Pick};
use super::ui::{Selection, SelectionKind, Ui};
use crate::formats::scenario::ScenarioFile;
use crate::sim::world::World;
use glam::DVec2;

/// A heading turns by this much per arrow key, rad (15°).
pub const TURN_STEP_RAD: f64 = std::f64::consts::PI / 12.0;
/// With Shift, an arrow key moves a handle this many cells (else one).
pub const BIG_STEP_CELLS: f64 = 5.0;

/// The handles in Tab order.
pub fn handles(world: &World) -> Vec<Pick> {
    let robots = (0..world.robots.len())
        .flat_map(|robot| [Pick::Start { robot }, Pick::Heading { robot }, Pick::Goal { robot }]);
    let points =
        world.dynamic.iter().enumerate().flat_map(|(obstacle, d)| {
            (0..d.waypoints.len()).map(move |waypoint| Pick::Waypoint { obstacle, waypoint })
        });
    robots.chain(points).collect()
}

/// The handle after `current` (before it with `forward` false); from none,
/// the first (the last). None past either end: the focus leaves the canvas.
pub fn step(world: &World, current: Option<Pick>, forward: bool) -> Option<Pick> {
    let all = handles(world);
    let at = current.and_then(|c| all.iter().position(|h| *h == c));
    let next = match (at, forward) {
        (None, true) => Some(0),
        (None, false) => all.len().checked_sub(1),
        (Some(k), true) => Some(k + 1),
        (Some(k), false) => k.checked_sub(1),
    };
    next.and_then(|k| all.get(k).copied())
}

/// The robot or dynamic obstacle handle `h` belongs to (None for a blob of cells).
pub fn owner(h: Pick) -> Option<Selection> {
    match h {
        Pick::Start { robot } | Pick::Heading { robot } | Pick::Goal { robot } => {
            Some(Selection { kind: SelectionKind::Robot, index: robot })
        }
        Pick::Waypoint { obstacle, .. } | Pick::Dynamic { obstacle } => {
            Some(Selection { kind: SelectionKind::Dynamic, index: obstacle })
        }
        Pick::Blob { .. } => None,
    }
}

/// Where handle `h` is, m (None when it names nothing of `world`).
pub fn position(world: &World, h: Pick) -> Option<DVec2> {
    match h {
        Pick::Start { robot } => world.robots.get(robot).map(|r| r.start.position),
        Pick::Heading { robot } => world.robots.get(robot).map(|r| heading_handle(r.start.position, r.start.theta)),
        Pick::Goal { robot } => world.robots.get(robot).map(|r| r.goal),
        Pick::Waypoint { obstacle, waypoint } => {
            world.dynamic.get(obstacle).and_then(|d| d.waypoints.get(waypoint)).copied()
        }
        Pick::Dynamic { .. } | Pick::Blob { .. } => None,
    }
}

/// Where handle `h` is in scene `file`, as written (a goal the world moved off a wall, say, is where the
/// file has it); None for a heading and for what names nothing.
pub fn written_position(file: &ScenarioFile, h: Pick) -> Option<DVec2> {
    let xy = |p: &[f64]| DVec2::new(p[0], p[1]);
    match h {
        Pick::Start { robot } => file.robots.get(robot).map(|r| xy(&r.start)),
        Pick::Goal { robot } => file.robots.get(robot).map(|r| xy(&r.goal)),
        Pick::Waypoint { obstacle, waypoint } => {
            file.dynamic_obstacles.get(obstacle).and_then(|d| d.waypoints.get(waypoint)).map(|w| xy(w))
        }
        _ => None,
    }
}

/// Where the arrow key (dx, dy) takes handle `h` of scene `file` run as `world`, m: as
/// [`arrow_target`], from where the file has it.
pub fn arrow_target_written(file: &ScenarioFile, world: &World, h: Pick, dx: f64, dy: f64, big: bool) -> Option<DVec2> {
    let to = arrow_target(world, h, dx, dy, big)?;
    match written_position(file, h) {
        Some(p) => Some(p + (to - position(world, h)?)),
        None => Some(to),
    }
}

/// Where the arrow key (dx, dy) (each -1, 0 or 1; y up) takes handle `h`, m:
/// one cell that way, [`BIG_STEP_CELLS`] with `big`; a heading handle turns
/// by [`TURN_STEP_RAD`] instead (left or up: anticlockwise).
pub fn arrow_target(world: &World, h: Pick, dx: f64, dy: f64, big: bool) -> Option<DVec2> {
    let at = position(world, h)?;
    let cells = if big { BIG_STEP_CELLS } else { 1.0 };
    match h {
        Pick::Heading { robot } => {
            let start = world.robots.get(robot)?.start;
            let turn = if dx < 0.0 || dy > 0.0 { 1.0 } else { -1.0 } * TURN_STEP_RAD * cells.min(3.0);
            Some(heading_handle(start.position, start.theta + turn))
        }
        _ => Some(at + DVec2::new(dx, dy) * world.known().resolution() * cells),
    }
}

/// Handle `h` in words: "robot 0's goal at (3.00, 1.50) m".
pub fn describe(world: &World, h: Pick) -> String {
    let at = position(world, h).map_or(String::from("(gone)"), |p| format!("at ({:.2}, {:.2}) m", p.x, p.y));
    match h {
        Pick::Start { robot } => format!("robot {robot}'s start {at}; arrows move it"),
        Pick::Heading { robot } => {
            let deg = world.robots.get(robot).map_or(0.0, |r| r.start.theta.to_degrees());
            format!("robot {robot}'s start heading, {deg:.0}°; arrows turn it")
        }
        Pick::Goal { robot } => format!("robot {robot}'s goal {at}; arrows move it"),
        Pick::Waypoint { obstacle, waypoint } => {
            format!("dynamic obstacle {obstacle}'s route point {waypoint} {at}; arrows move it")
        }
        Pick::Dynamic { obstacle } => format!("dynamic obstacle {obstacle}"),
        Pick::Blob { gx, gy } => format!("unknown obstacle at cell ({gx}, {gy})"),
    }
}

/// The ring round the handle the keyboard has focused (white under a dashed ink line, visible on any floor).
pub fn focus_ring(f: &mut Frame, world: &World, cam: &Camera, ui: &Ui) {
    let Some(at) = ui.keyboard.and_then(|h| position(world, h)) else { return };
    let radius = (world.params.robot.footprint_radius * cam.scale).max(8.0) + 4.0;
    for (color, width, dash) in [(WHITE, 4.0, &[] as &[f64]), (INK, 2.0, &[4.0, 3.0])] {
        f.begin();
        f.circle(cam.to_screen(at), radius);
        f.end(Layer::Tool, None, dashed(color, width, dash));
    }
}
