//! The view model of the canvas: the camera (pan, zoom, fit, high-DPI), the
//! page's interaction state the drawing shows (tool, brush, hover, the robot
//! being placed, the selection), the robots' trails, and in one place the
//! geometry of every handle and the hit-testing of pointer positions.
//! Screen positions are canvas CSS pixels, y down; world positions metres, y up.

use super::convert::{Hit, Selection, SelectionKind, Tool};
use crate::sim::world::World;
use glam::DVec2;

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
/// Above this many robots the canvas draws a crowd: full detail for the selected robot only.
pub const CROWD: usize = 12;
/// Up to this many robots every robot's rays are drawn.
pub const RAYS_UP_TO: usize = 60;
/// Up to this many robots every robot's path is drawn; above, the selected robot's only.
pub const PATHS_UP_TO: usize = 250;
/// Above this many robots the crowd's lines (trails, goals, headings, stall rings) are hairlines.
pub const THIN_LINES_ABOVE: usize = 250;
/// True when a crowd of `n` robots is drawn with hairlines (level of detail).
pub fn thin_lines(n: usize) -> bool {
    n > THIN_LINES_ABOVE
}
/// Above this many robots the trails keep a point every [`CROWD_TRAIL_STEP_M`].
pub const FINE_TRAILS_UP_TO: usize = 250;
/// Room kept free for the legend under the map when fitting, CSS px.
const LEGEND_PX: f64 = 46.0;
/// Margin round the map when fitting, CSS px.
const FIT_PAD_PX: f64 = 24.0;

/// The camera: the world point at the canvas centre and the scale, plus the canvas size.
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    /// World x at the centre of the canvas, m.
    pub cx: f64,
    /// World y at the centre of the canvas, m.
    pub cy: f64,
    /// CSS pixels per metre.
    pub scale: f64,
    /// True once the user panned or zoomed (a resize then keeps the view).
    pub user_moved: bool,
    /// Canvas width, CSS px.
    pub css_w: f64,
    /// Canvas height, CSS px.
    pub css_h: f64,
    /// Device pixels per CSS pixel.
    pub dpr: f64,
    /// How much larger lines, marks and text are drawn (the presenter view's; 1 otherwise).
    pub zoom: f64,
}

impl Default for Camera {
    fn default() -> Self {
        Camera { cx: 0.0, cy: 0.0, scale: 50.0, user_moved: false, css_w: 300.0, css_h: 150.0, dpr: 1.0, zoom: 1.0 }
    }
}

impl Camera {
    /// World to screen.
    pub fn to_screen(&self, p: DVec2) -> DVec2 {
        DVec2::new((p.x - self.cx) * self.scale + self.css_w / 2.0, self.css_h / 2.0 - (p.y - self.cy) * self.scale)
    }

    /// Screen to world.
    pub fn to_world(&self, s: DVec2) -> DVec2 {
        DVec2::new((s.x - self.css_w / 2.0) / self.scale + self.cx, self.cy - (s.y - self.css_h / 2.0) / self.scale)
    }

    /// The camera the renderer draws with: the same view in units `zoom`
    /// CSS px large, so that every line width, mark and font grows by `zoom`.
    pub fn drawing(&self) -> Camera {
        let z = self.zoom;
        Camera {
            scale: self.scale / z,
            css_w: self.css_w / z,
            css_h: self.css_h / z,
            dpr: self.dpr * z,
            ..self.clone()
        }
    }

    /// Shows the whole map (`origin` its bottom-left corner, `extent` its size in m) above the legend
    /// (the presenter view's has no legend).
    pub fn fit(&mut self, origin: DVec2, extent: DVec2) {
        let (w, h) = (extent.x.max(1e-6), extent.y.max(1e-6));
        self.cx = origin.x + w / 2.0;
        self.cy = origin.y + h / 2.0;
        let sx = (self.css_w - 2.0 * FIT_PAD_PX) / w;
        // The presenter view (zoom above 1) hides the page's legend: no room for it.
        let legend = if self.zoom > 1.0 { 0.0 } else { LEGEND_PX };
        let sy = (self.css_h - 2.0 * FIT_PAD_PX - legend) / h;
        self.scale = sx.min(sy).max(1e-3);
        self.cy -= legend / 2.0 / self.scale;
        self.user_moved = false;
    }

    /// Zooms by `factor` keeping the world point under (sx, sy) in place; bad input is ignored.
    pub fn zoom_at(&mut self, sx: f64, sy: f64, factor: f64) {
        if !(sx.is_finite() && sy.is_finite() && factor.is_finite() && factor > 0.0) {
            return;
        }
        let s = DVec2::new(sx, sy);
        let before = self.to_world(s);
        self.scale = (self.scale * factor).clamp(0.5, 2000.0);
        let after = self.to_world(s);
        self.cx += before.x - after.x;
        self.cy += before.y - after.y;
        self.user_moved = true;
    }

    /// Moves the view by a pointer drag of (dx, dy) CSS px; bad input is ignored.
    pub fn pan_by(&mut self, dx: f64, dy: f64) {
        if !(dx.is_finite() && dy.is_finite()) {
            return;
        }
        self.cx -= dx / self.scale;
        self.cy += dy / self.scale;
        self.user_moved = true;
    }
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
    pub forces: super::forces::ForceView,
}

impl Default for Ui {
    fn default() -> Self {
        Ui { tool: Tool::Select, brush: 2.0, hover: None, placing: None, selected: None, forces: Default::default() }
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
}

/// True when robot `i` of `n` is drawn in full (envelope, zone, start ghost and handle).
pub fn detailed(n: usize, i: usize, ui: &Ui) -> bool {
    n <= CROWD || ui.selected_robot() == Some(i)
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

/// True when robot `i`'s start ghost and heading handle are shown (and so can be picked).
pub fn start_handles_shown(n: usize, i: usize, ui: &Ui) -> bool {
    ui.tool == Tool::Select && detailed(n, i, ui)
}

/// Where the heading handle of a robot starting at `start` with heading `theta` sits, m.
pub fn heading_handle(start: DVec2, theta: f64) -> DVec2 {
    start + DVec2::new(libm::cos(theta), libm::sin(theta)) * HEADING_HANDLE_M
}

/// The handle under the pointer at `s` (CSS px), by priority: heading handles,
/// goals, starts and bodies, route points, dynamic obstacles (the last drawn
/// first); then, with the select tool, an unknown (red) cell of the map.
pub fn hit_test(world: &World, cam: &Camera, ui: &Ui, s: DVec2) -> Option<Hit> {
    if !s.is_finite() {
        return None;
    }
    let near = |p: DVec2, r: f64| cam.to_screen(p).distance(s) <= r;
    let robots = &world.robots;
    let n = robots.len();
    for (i, r) in robots.iter().enumerate().rev() {
        if start_handles_shown(n, i, ui) && near(heading_handle(r.start.position, r.start.theta), HEADING_PICK_PX) {
            return Some(Hit::Heading { robot: i });
        }
    }
    for (i, r) in robots.iter().enumerate().rev() {
        if near(r.goal, GOAL_PICK_PX) {
            return Some(Hit::Goal { robot: i });
        }
    }
    let body = (world.params.robot.footprint_radius * cam.scale).max(BODY_PICK_MIN_PX) + BODY_PICK_SLACK_PX;
    for (i, r) in robots.iter().enumerate().rev() {
        if near(r.pose.position, body) || (start_handles_shown(n, i, ui) && near(r.start.position, body)) {
            return Some(Hit::Start { robot: i });
        }
    }
    for (i, d) in world.dynamic.iter().enumerate().rev() {
        for (j, w) in d.waypoints.iter().enumerate().rev() {
            if near(*w, WAYPOINT_PICK_PX) {
                return Some(Hit::Waypoint { obstacle: i, waypoint: j });
            }
        }
    }
    let t = world.time();
    for (i, d) in world.dynamic.iter().enumerate().rev() {
        if near(d.position(t), (d.radius * cam.scale).max(DYNAMIC_PICK_MIN_PX)) {
            return Some(Hit::Dynamic { obstacle: i });
        }
    }
    let (gx, gy) = world.known().cell_of(cam.to_world(s));
    let red = world.truth().contains_cell(gx, gy) && world.truth().blocked(gx, gy) && !world.known().blocked(gx, gy);
    (ui.tool == Tool::Select && red).then_some(Hit::Blob { gx, gy })
}

/// True when `s` (CSS px) is on the last route point of dynamic obstacle `i`.
pub fn near_route_end(world: &World, cam: &Camera, i: usize, s: DVec2) -> bool {
    let last = world.dynamic.get(i).and_then(|d| d.waypoints.last());
    last.is_some_and(|w| s.is_finite() && cam.to_screen(*w).distance(s) < ROUTE_END_PX)
}

/// Trails drawn behind the robots: their recorded positions, thinned.
#[derive(Clone, Debug, Default)]
pub struct Trails {
    /// Per robot, the points so far.
    pub points: Vec<Vec<DVec2>>,
    rows: Vec<usize>,
    epoch: u64,
    steps: u64,
}

/// Points of a trail closer than this to the last one are skipped, m.
const TRAIL_STEP_M: f64 = 0.02;
/// The trail spacing of a crowd of more than [`FINE_TRAILS_UP_TO`] robots, m.
pub const CROWD_TRAIL_STEP_M: f64 = 0.1;
/// A trail longer than this many points is thinned to every other point.
const TRAIL_MAX_POINTS: usize = 2000;

impl Trails {
    /// Brings the trails up to the world's telemetry; `epoch` changes with every new world.
    pub fn update(&mut self, world: &World, epoch: u64) {
        let n = world.robots.len();
        if self.points.len() != n || self.epoch != epoch || world.steps() < self.steps {
            self.points = vec![Vec::new(); n];
            self.rows = vec![0; n];
            self.epoch = epoch;
        }
        self.steps = world.steps();
        let spacing = if n > FINE_TRAILS_UP_TO { CROWD_TRAIL_STEP_M } else { TRAIL_STEP_M };
        for (i, r) in world.robots.iter().enumerate() {
            let total = r.telemetry.len();
            if total < self.rows[i] {
                self.points[i].clear();
                self.rows[i] = 0;
            }
            let t = &mut self.points[i];
            for row in &r.telemetry[self.rows[i]..] {
                let p = DVec2::new(row.x, row.y);
                if t.last().is_none_or(|q| q.distance(p) > spacing) {
                    t.push(p);
                }
            }
            self.rows[i] = total;
            if t.len() > TRAIL_MAX_POINTS {
                let last = t.len() - 1;
                let mut k = 0;
                t.retain(|_| {
                    let keep = k % 2 == 0 || k == last;
                    k += 1;
                    keep
                });
            }
        }
    }
}
