//! A frame of one run: the background and map, the dynamic obstacles, the
//! robots (the crowd and those drawn in full), their marks, the tool's
//! feedback, the forces and the scale bar, in drawing order.

use super::camera::Camera;
use super::frame::{dashed, fill, line, Align, Baseline, Fill, Frame, ImageId, Layer, Shape};
use super::input::RunView;
use super::palette::{self, BG, DYN, DYN_FILL, MAP_EDGE, PALETTE, ROUTE, ROUTE_SELECTED, TEXT, WHITE};
use super::ui::{Tool, Ui};
use super::{forces, legend, lod, marks, robots};
use crate::sim::obstacles::MotionMode;
use crate::sim::world::World;
use glam::DVec2;

/// Draws run `v` through `cam`, `ox` CSS px from the canvas's left edge.
pub fn draw(f: &mut Frame, v: &RunView, cam: &Camera, ox: f64) {
    // Lines, marks and text scale with the presentation zoom (1 but in the presenter view);
    // the offset `ox` is in the page's CSS px.
    let device_ox = ox * cam.dpr;
    let cam = &cam.drawing();
    f.push(Shape::Transform([cam.dpr, 0.0, 0.0, cam.dpr, device_ox, 0.0]));
    let size = DVec2::new(cam.css_w, cam.css_h);
    f.push(Shape::Rect { layer: Layer::Map, min: DVec2::ZERO, size, fill: fill(BG), stroke: None });
    // The map raster, scaled, pixels kept sharp.
    let g = v.world.known();
    let ext = g.extent();
    let top_left = cam.to_screen(DVec2::new(g.origin().x, g.origin().y + ext.y));
    let size = DVec2::new(ext.x * cam.scale, ext.y * cam.scale);
    f.push(Shape::Image { layer: Layer::Map, id: ImageId::Map, min: top_left, size });
    f.push(Shape::Rect { layer: Layer::Map, min: top_left, size, fill: None, stroke: line(MAP_EDGE, 1.0) });
    dynamic(f, v.world, cam, v.ui);
    if v.world.robots.len() > lod::CROWD {
        robots::crowd(f, v, cam);
    }
    robots::detailed(f, v, cam);
    f.stall_rings += marks::stall_rings(f, v, cam);
    f.stuck_marks += marks::stuck(f, v.world, cam);
    f.layer_badges = marks::layer_badges(f, v.world, cam);
    tool(f, v.world, cam, v.ui);
    f.forces_drawn = forces::draw(f, v, cam);
    if f.forces_drawn > 0 {
        legend::draw(f, v, cam);
    }
    scale_bar(f, cam);
}

/// Routes (dashed), route points, and the discs where they are now.
fn dynamic(f: &mut Frame, world: &World, cam: &Camera, ui: &Ui) {
    let sel = ui.selected_dynamic();
    const ROUTE_DASH: &[f64] = &[5.0, 4.0];
    for selected in [false, true] {
        f.begin();
        for (i, d) in world.dynamic.iter().enumerate() {
            if (sel == Some(i)) == selected {
                f.poly(d.waypoints.iter().map(|w| cam.to_screen(*w)), d.mode == MotionMode::Loop);
            }
        }
        let s = if selected { dashed(ROUTE_SELECTED, 2.0, ROUTE_DASH) } else { dashed(ROUTE, 1.3, ROUTE_DASH) };
        f.end(Layer::Dynamic, None, s);
    }
    for first in [true, false] {
        f.begin();
        for d in &world.dynamic {
            for (_, w) in d.waypoints.iter().enumerate().filter(|(j, _)| (*j == 0) == first) {
                f.square(cam.to_screen(*w), 3.5);
            }
        }
        f.end(Layer::Dynamic, fill(if first { DYN } else { WHITE }), line(DYN, 1.3));
    }
    let t = world.time();
    f.begin();
    for d in &world.dynamic {
        f.circle(cam.to_screen(d.position(t)), d.radius * cam.scale);
    }
    f.end(Layer::Dynamic, fill(DYN_FILL), line(DYN, 1.5));
}

/// Tool feedback: the brush outline under the pointer, the robot being placed.
fn tool(f: &mut Frame, world: &World, cam: &Camera, ui: &Ui) {
    let brush_color = match ui.tool {
        Tool::Wall => Some(palette::BRUSH_WALL),
        Tool::Unknown => Some(palette::BRUSH_UNKNOWN),
        Tool::Erase => Some(palette::BRUSH_ERASE),
        _ => None,
    };
    if let (Some(color), Some(h)) = (brush_color, ui.hover) {
        f.begin();
        f.circle(h, ((ui.brush + 0.5) * world.known().resolution() * cam.scale).max(2.0));
        f.end(Layer::Tool, None, dashed(color, 1.0, &[3.0, 3.0]));
    }
    if let Some(pl) = ui.placing {
        let (a, b) = (cam.to_screen(pl.start), cam.to_screen(pl.goal));
        f.begin();
        f.segment(a, b);
        f.end(Layer::Tool, None, dashed(PALETTE[0], 1.5, &[6.0, 4.0]));
        f.begin();
        f.circle(a, (world.params.robot.footprint_radius * cam.scale).max(4.0));
        f.circle(b, 6.0);
        f.end(Layer::Tool, None, line(PALETTE[0], 1.5));
    }
    super::keys::focus_ring(f, world, cam, ui);
}

/// The length of the scale bar at `scale` px per metre: 1, 2 or 5 times a power of ten metres, about 100 px long.
pub fn scale_bar_m(scale: f64) -> f64 {
    let target = 100.0 / scale;
    let pow = 10f64.powi(libm::floor(libm::log10(target)) as i32);
    [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * pow).find(|v| *v >= target).unwrap_or(target)
}

/// The scale bar, top right.
fn scale_bar(f: &mut Frame, cam: &Camera) {
    let len = scale_bar_m(cam.scale);
    let px = len * cam.scale;
    let (min, size) = (DVec2::new(cam.css_w - 20.0 - px, 16.0), DVec2::new(px, 3.0));
    f.push(Shape::Rect {
        layer: Layer::ScaleBar,
        min,
        size,
        fill: Some(Fill { color: TEXT, alpha: 1.0 }),
        stroke: None,
    });
    let text = if len >= 1.0 { format!("{len} m") } else { format!("{len:.2} m") };
    f.push(Shape::Text {
        layer: Layer::ScaleBar,
        at: DVec2::new(cam.css_w - 20.0, 22.0),
        text,
        font: "11px system-ui",
        align: Align::Right,
        baseline: Baseline::Top,
        color: TEXT,
    });
}
