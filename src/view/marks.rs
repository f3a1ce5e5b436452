//! The marks over the robots: the stall ring's pulse, the stuck square and
//! the layer badges, each one path (or two) whatever the number of robots.

use super::camera::Camera;
use super::frame::{fill, line, Frame, Layer};
use super::input::RunView;
use super::lod;
use super::palette::{LAYER_BADGES, STALL, STALL_EDGE, STUCK, STUCK_EDGE};
use crate::sim::world::{LayerState, World};
use glam::DVec2;
use std::f64::consts::TAU;

/// The stall ring's radius pulses between these multiples of the footprint.
pub const STALL_RING_MIN: f64 = 1.3;
/// See [`STALL_RING_MIN`].
pub const STALL_RING_MAX: f64 = 1.8;
/// Period of the stall ring's pulse, s of sim time (so a frame at a given time always looks the same).
pub const STALL_PULSE_S: f64 = 1.2;
/// The stuck square's half-side, in footprints (outside the stall ring's largest radius).
pub const STUCK_SQUARE: f64 = 2.0;

/// The stall ring's radius, px, for a footprint of `footprint_px` at sim time `t`: from
/// [`STALL_RING_MIN`] to [`STALL_RING_MAX`] times the footprint (drawn at least 3.5 px, as the
/// bodies are), and clear of the body by 3 to 7 px when zoomed far out.
pub fn stall_ring_radius(footprint_px: f64, t: f64) -> f64 {
    let pulse = 0.5 - 0.5 * libm::cos(TAU * t / STALL_PULSE_S);
    let body = footprint_px.max(3.5);
    (body * (STALL_RING_MIN + (STALL_RING_MAX - STALL_RING_MIN) * pulse)).max(body + 3.0 + 4.0 * pulse)
}

/// Outlines a mark at every point of `at`, once a pass of (colour, width): one
/// path a pass whatever the number of marks; returns how many marks a pass drew.
fn outline_marks(
    f: &mut Frame,
    layer: Layer,
    passes: &[(&'static str, f64)],
    at: &[DVec2],
    mark: impl Fn(&mut Frame, DVec2),
) -> u32 {
    for &(color, width) in passes {
        f.begin();
        for &p in at {
            mark(f, p);
        }
        f.end(layer, None, line(color, width));
    }
    at.len() as u32
}

/// A pulsing amber ring round every stalled robot (not yet at its goal),
/// its radius from the sim time (steady with [`super::ui::Ui::reduced_motion`]); two paths whatever the number of robots
/// (one hairline each in a big crowd: thick strokes cost most of a
/// software-rendered frame). Returns how many rings it drew.
pub fn stall_rings(f: &mut Frame, v: &RunView, cam: &Camera) -> u32 {
    let world = v.world;
    let at: Vec<DVec2> =
        world.robots.iter().filter(|r| r.stall.stalled && !r.reached).map(|r| cam.to_screen(r.pose.position)).collect();
    if v.hide_stall_rings || at.is_empty() {
        return 0;
    }
    // With reduced motion the ring stays at the middle of its pulse.
    let t = if v.ui.reduced_motion { STALL_PULSE_S / 4.0 } else { world.time() };
    let radius = stall_ring_radius(world.params.robot.footprint_radius * cam.scale, t);
    let passes: &[(&str, f64)] =
        if lod::thin_lines(world.robots.len()) { &[(STALL, 1.0)] } else { &[(STALL_EDGE, 4.5), (STALL, 2.5)] };
    outline_marks(f, Layer::StallRings, passes, &at, |f, p| f.circle(p, radius))
}

/// A magenta square round every robot that is stuck now, whatever holds
/// it ([`crate::sim::world::Robot::stuck`]); steady, so that it reads apart
/// from the stall ring's pulse. Returns how many squares it drew.
pub fn stuck(f: &mut Frame, world: &World, cam: &Camera) -> u32 {
    let t = world.time();
    let at: Vec<DVec2> = world.robots.iter().filter(|r| r.stuck(t)).map(|r| cam.to_screen(r.pose.position)).collect();
    if at.is_empty() {
        return 0;
    }
    let body = (world.params.robot.footprint_radius * cam.scale).max(3.5);
    let half = (body * STUCK_SQUARE).max(body + 8.0);
    let passes: &[(&str, f64)] =
        if lod::thin_lines(world.robots.len()) { &[(STUCK, 1.0)] } else { &[(STUCK_EDGE, 4.0), (STUCK, 2.0)] };
    outline_marks(f, Layer::Stuck, passes, &at, |f, p| f.square(p, half))
}

/// A small dot at every robot's upper right in the colour of what the
/// layer beyond the paper is doing with it ([`LAYER_BADGES`]; none while it
/// simply follows its path): one path per state. Returns how many it drew.
pub fn layer_badges(f: &mut Frame, world: &World, cam: &Camera) -> u32 {
    let (t, p) = (world.time(), &world.params);
    let body = (p.robot.footprint_radius * cam.scale).max(3.5);
    let (offset, radius) = (DVec2::new(body * 0.9, -body * 0.9), (body * 0.35).clamp(2.5, 6.0));
    let mut drawn = 0;
    for (state, color) in LAYER_BADGES {
        f.begin();
        for r in world.robots.iter().filter(|r| r.layer_state(p, t) == state) {
            badge(f, state, cam.to_screen(r.pose.position) + offset, radius);
        }
        drawn += f.end(Layer::Badges, fill(color), None);
    }
    drawn
}

/// The sides of the badge of `state`: 4 (waiting, a square), 3 (yielding, a
/// triangle), 0 (a circle: replanning).
pub fn badge_sides(state: LayerState) -> usize {
    match state {
        LayerState::Waiting => 4,
        LayerState::Yielding => 3,
        _ => 0,
    }
}

/// One badge of `state` at `c`: a square (waiting), a circle (replanning) or a
/// triangle (yielding), so that the states differ in shape as well as colour.
fn badge(f: &mut Frame, state: LayerState, c: DVec2, r: f64) {
    match badge_sides(state) {
        4 => f.square(c, r * 0.85),
        3 => {
            let (h, w) = (r * 1.15, r * 1.1);
            f.poly([c + DVec2::new(0.0, -h), c + DVec2::new(w, h * 0.8), c + DVec2::new(-w, h * 0.8)], true);
        }
        _ => f.circle(c, r),
    }
}
