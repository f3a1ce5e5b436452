//! Level of detail: how much of each robot a frame draws, by the number of
//! robots and the selection.

use super::ui::{Tool, Ui};
use glam::DVec2;

/// Above this many robots the canvas draws a crowd: full detail for the selected robot only.
pub const CROWD: usize = 12;
/// Up to this many robots every robot's rays are drawn.
pub const RAYS_UP_TO: usize = 60;
/// Up to this many robots every robot's path is drawn; above, the selected robot's only.
pub const PATHS_UP_TO: usize = 250;
/// Above this many robots the crowd's lines (trails, goals, headings, stall rings) are hairlines.
pub const THIN_LINES_ABOVE: usize = 250;
/// Above this many robots the trails keep a point every [`super::trails::CROWD_TRAIL_STEP_M`].
pub const FINE_TRAILS_UP_TO: usize = 250;

/// True when a crowd of `n` robots is drawn with hairlines.
pub fn thin_lines(n: usize) -> bool {
    n > THIN_LINES_ABOVE
}

/// True when robot `i` of `n` is drawn in full (envelope, zone, start ghost and handle).
pub fn detailed(n: usize, i: usize, ui: &Ui) -> bool {
    n <= CROWD || ui.selected_robot() == Some(i)
}

/// True when robot `i`'s start ghost and heading handle are shown (and so can be picked).
pub fn start_handles_shown(n: usize, i: usize, ui: &Ui) -> bool {
    ui.tool == Tool::Select && detailed(n, i, ui)
}

/// The points of a polyline where it turns, with its ends: the same line
/// drawn with fewer points (a planned path runs through every cell centre,
/// mostly in straight runs).
pub fn corners(points: &[DVec2]) -> impl Iterator<Item = DVec2> + '_ {
    let n = points.len();
    points.iter().enumerate().filter_map(move |(k, &p)| {
        if k == 0 || k + 1 == n {
            return Some(p);
        }
        let (a, b) = (p - points[k - 1], points[k + 1] - p);
        // Collinear and onward (to rounding): the point adds nothing to the line.
        let straight = a.perp_dot(b).abs() <= 1e-9 * a.length() * b.length() && a.dot(b) > 0.0;
        (!straight).then_some(p)
    })
}
