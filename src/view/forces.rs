//! The forces made visible (model.md §5.1-§5.3 at a glance): for the robots
//! whose forces are shown, arrows for the attraction U of Eq. (2), the
//! repulsion V of Eq. (4)-(5) (the sum applied, and each ray's share,
//! thinner), the command velocity v_c and the heading error e of §5.3 (an arc
//! from the heading to v_c's direction); the security zone and every ray that
//! pushes light up, and the block sector of Eq. (6) while it holds the robot.
//! A legend on the canvas gives the colours and the arrows' scale. Every
//! number comes from the core ([`ray_shares`], the robot's kept
//! [`crate::sim::controller::ForceInputs`]); nothing is re-derived here.

use super::camera::Camera;
use super::frame::{dashed, fill, line, Align, Baseline, Dash, Frame, Layer, Shape, SOLID};
use super::input::RunView;
use super::palette::{
    E_COLOR, E_FILL, HOLD_EDGE, HOLD_FILL, RAY_ACTIVE, SHARE_COLOR, U_COLOR, VC_COLOR, V_COLOR, ZONE_ACTIVE,
    ZONE_ACTIVE_FILL,
};
use crate::sim::controller::{ray_shares, RayShare};
use crate::sim::kinematics::heading_error;
use crate::sim::world::{Robot, World};
use glam::DVec2;
use serde::Serialize;

/// Metres of arrow per newton of force (U, V and the rays' shares): 5 N per
/// metre, so the 2-10 N a robot meets near obstacles (the presets' 50th to 90th
/// percentiles) are 0.4-2 m long.
pub const ARROW_M_PER_N: f64 = 0.2;
/// Metres of arrow per m/s of the command velocity v_c: 0.1 m/s per 0.3 m.
pub const ARROW_M_PER_MPS: f64 = 3.0;

/// True when the robot acted in the last step (its forces are those of a step, not stale).
fn acting(world: &World, r: &Robot) -> bool {
    world.steps() > 0 && r.path.is_some() && !r.reached
}
/// The forces of one robot in its last step, for the page and its tests (all from the core).
#[derive(Clone, Debug, Serialize)]
pub struct ForceReadout {
    /// The robot's index.
    pub robot: usize,
    /// False before the first step, at the goal and without a plan (nothing acts).
    pub acting: bool,
    /// The attraction U of Eq. (2), N.
    pub attraction: [f64; 2],
    /// The repulsion V applied (low-passed when `repulsion_filter_time` is on), N.
    pub repulsion: [f64; 2],
    /// Each pushing ray's share of the step's V (before the low-pass), N.
    pub shares: Vec<ShareReadout>,
    /// The other robots' share of the step's V from all round, with `mates_all_round` (zero when off), N.
    pub mates: [f64; 2],
    /// The command velocity v_c, m/s.
    pub v_c: [f64; 2],
    /// The heading error e of §5.3 now, rad (0 when v_c is zero).
    pub heading_error: f64,
    /// True while Eq. (6) holds the robot.
    pub held: bool,
}

/// One ray's share of V.
#[derive(Clone, Debug, Serialize)]
pub struct ShareReadout {
    /// The ray's index in the scan.
    pub ray: usize,
    /// Its range, m.
    pub range: f64,
    /// Its share of V, N.
    pub force: [f64; 2],
}

fn xy(v: DVec2) -> [f64; 2] {
    [v.x, v.y]
}

/// The rays' shares of robot `r`'s V in its last step.
fn shares<'a>(world: &'a World, r: &'a Robot) -> impl Iterator<Item = RayShare> + 'a {
    let f = &r.forces;
    ray_shares(&world.params, f.theta, &r.scan, f.v_c, f.fade)
}

/// The heading error e between `r`'s heading and v_c now (None when v_c is zero).
fn error_now(r: &Robot) -> Option<f64> {
    (r.control.v_c != DVec2::ZERO).then(|| heading_error(r.control.v_c, r.pose.theta))
}

/// Robot `i`'s forces (None without such a robot).
pub fn readout(world: &World, i: usize) -> Option<ForceReadout> {
    let r = world.robots.get(i)?;
    let acting = acting(world, r);
    Some(ForceReadout {
        robot: i,
        acting,
        attraction: xy(r.forces.attraction),
        repulsion: xy(r.control.repulsion),
        shares: if acting {
            shares(world, r)
                .map(|s| ShareReadout { ray: s.ray, range: r.scan.ranges[s.ray], force: xy(s.total()) })
                .collect()
        } else {
            Vec::new()
        },
        mates: xy(if acting { r.forces.mates } else { DVec2::ZERO }),
        v_c: xy(r.control.v_c),
        heading_error: error_now(r).unwrap_or(0.0),
        held: r.held,
    })
}

/// Adds an arrow from screen point `a` along the screen vector `d`: the
/// shaft to the open path, the head (a triangle of `head` px; arrows shorter
/// than a head get a smaller one) to `heads`.
pub fn arrow(f: &mut Frame, heads: &mut Vec<[DVec2; 3]>, a: DVec2, d: DVec2, head: f64) {
    let len = d.length();
    if !(len.is_finite() && len > 0.5) {
        return;
    }
    let u = d / len;
    let h = head.min(len * 0.6);
    let b = a + d;
    let base = b - u * h;
    f.segment(a, base);
    let side = DVec2::new(-u.y, u.x) * (h * 0.45);
    heads.push([b, base + side, base - side]);
}

/// The dash of the shafts of the arrows drawn in `color`: U solid, V dashed,
/// v_c dotted, so that the arrows differ in more than their colour (the
/// legend's samples too).
pub fn shaft_dash(color: &'static str) -> Dash {
    match color {
        V_COLOR => &[7.0, 3.0],
        VC_COLOR => &[2.0, 2.5],
        _ => SOLID,
    }
}

/// Ends the open path of arrow shafts with `stroke` (dashed as [`shaft_dash`] says), then fills the
/// heads `arrow` gathered.
pub fn end_arrows(f: &mut Frame, layer: Layer, heads: &[[DVec2; 3]], color: &'static str, width: f64) {
    f.end(layer, None, dashed(color, width, shaft_dash(color)));
    f.begin();
    for h in heads {
        f.poly(*h, true);
    }
    f.end(layer, fill(color), None);
}

/// A world vector `v` (y up) in screen px (y down) at `m_per_unit` metres per unit.
fn screen_vec(cam: &Camera, v: DVec2, m_per_unit: f64) -> DVec2 {
    DVec2::new(v.x, -v.y) * (m_per_unit * cam.scale)
}

/// Picks one of a robot's vectors.
type Pick = fn(&Robot) -> DVec2;

/// The forces of every robot `v.ui` shows (batched: a few paths per layer);
/// returns how many robots got arrows (the legend goes with them: [`super::legend`]).
pub fn draw(f: &mut Frame, v: &RunView, cam: &Camera) -> u32 {
    let world = v.world;
    let n = world.robots.len();
    let picked: Vec<usize> = (0..n).filter(|&i| v.ui.forces_shown(n, i) && acting(world, &world.robots[i])).collect();
    if picked.is_empty() {
        return 0;
    }
    let robots: Vec<&Robot> = picked.iter().map(|&i| &world.robots[i]).collect();
    zones_and_rays(f, world, cam, &robots);
    // The arrows, thinnest first: each ray's share, then V, U and v_c.
    let mut tips = Vec::new();
    f.begin();
    for r in &robots {
        let o = cam.to_screen(r.pose.position);
        for s in shares(world, r) {
            arrow(f, &mut tips, o, screen_vec(cam, s.total(), ARROW_M_PER_N), 7.0);
        }
        // The robots' push from all round (`mates_all_round`) is a share too.
        arrow(f, &mut tips, o, screen_vec(cam, r.forces.mates, ARROW_M_PER_N), 7.0);
    }
    end_arrows(f, Layer::Forces, &tips, SHARE_COLOR, 1.4);
    let vectors: [(Pick, f64, &'static str, &'static str); 3] = [
        (|r| r.control.repulsion, ARROW_M_PER_N, V_COLOR, "V"),
        (|r| r.forces.attraction, ARROW_M_PER_N, U_COLOR, "U"),
        (|r| r.control.v_c, ARROW_M_PER_MPS, VC_COLOR, "v_c"),
    ];
    for (get, scale, color, _) in vectors {
        tips.clear();
        f.begin();
        for r in &robots {
            arrow(f, &mut tips, cam.to_screen(r.pose.position), screen_vec(cam, get(r), scale), 11.0);
        }
        end_arrows(f, Layer::Forces, &tips, color, 3.0);
    }
    // Each arrow named at its tip, so that no arrow is told apart by its colour alone
    // (a few robots only: a crowd's names would hide the arrows).
    if robots.len() <= TIP_NAMES_UP_TO {
        for r in &robots {
            for (get, scale, color, name) in vectors {
                let d = screen_vec(cam, get(r), scale);
                if d.length() >= TIP_NAME_MIN_PX {
                    tip_name(f, cam.to_screen(r.pose.position) + d, d, name, color);
                }
            }
        }
    }
    picked.len() as u32
}

/// Up to this many robots with forces shown, their arrows are named at the tip.
pub const TIP_NAMES_UP_TO: usize = 3;
/// Arrows shorter than this are not named (the name would sit on the body), px.
const TIP_NAME_MIN_PX: f64 = 14.0;

/// The name of the arrow along `d` ending at `tip`, just past its tip.
fn tip_name(f: &mut Frame, tip: DVec2, d: DVec2, name: &str, color: &'static str) {
    let at = tip + d.normalize_or_zero() * 9.0;
    f.push(Shape::Text {
        layer: Layer::Forces,
        at,
        text: name.to_string(),
        font: "bold 11px system-ui",
        align: Align::Center,
        baseline: Baseline::Middle,
        color,
    });
}

/// The security zones lit while a ray inside pushes (or, with
/// `mates_all_round`, a robot inside), the block sectors of
/// Eq. (6) while they hold their robot, the rays that push and the heading errors.
fn zones_and_rays(f: &mut Frame, world: &World, cam: &Camera, robots: &[&Robot]) {
    let p = &world.params;
    let body = (p.robot.footprint_radius * cam.scale).max(3.5);
    f.begin();
    for r in robots.iter().filter(|r| shares(world, r).next().is_some() || r.forces.mates != DVec2::ZERO) {
        f.circle(cam.to_screen(r.pose.position), p.sensing.security_zone * cam.scale);
    }
    f.end(Layer::Forces, fill(ZONE_ACTIVE_FILL), line(ZONE_ACTIVE, 2.5));
    let c = &p.conventional;
    f.begin();
    for r in robots.iter().filter(|r| r.held) {
        let rad = (c.block_distance * cam.scale).max(body + 4.0);
        // Screen angles run clockwise (y down): the heading theta is at -theta.
        let a = (-r.pose.theta - c.block_half_angle, -r.pose.theta + c.block_half_angle);
        f.wedge(cam.to_screen(r.pose.position), rad, a, false);
    }
    f.end(Layer::Forces, fill(HOLD_FILL), line(HOLD_EDGE, 1.5));
    // The rays that push, from the body's edge to their hit.
    f.begin();
    for r in robots {
        let o = r.pose.position;
        for s in shares(world, r) {
            let dir = DVec2::from_angle(r.pose.theta + r.scan.angles[s.ray]);
            let range = r.scan.ranges[s.ray];
            f.segment(cam.to_screen(o + dir * p.robot.footprint_radius.min(range)), cam.to_screen(o + dir * range));
        }
    }
    f.end(Layer::Forces, None, line(RAY_ACTIVE, 3.0));
    // The heading error: a wedge from the heading to v_c's direction, under the arrows.
    let arc_r = (body * 2.4).max(18.0);
    f.begin();
    for r in robots {
        let Some(e) = error_now(r) else { continue };
        f.wedge(cam.to_screen(r.pose.position), arc_r, (-r.pose.theta, -(r.pose.theta + e)), e > 0.0);
    }
    f.end(Layer::Forces, fill(E_FILL), line(E_COLOR, 1.5));
}
