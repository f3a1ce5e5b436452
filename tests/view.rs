//! The view, natively: the camera's round trips, hit-testing's priorities,
//! the level-of-detail thresholds, the stall rings' batching counted from
//! the display list, and a frame per preset against its golden summary
//! (tests/golden/frames/*.txt; `AVI_GOLDEN=write cargo test --test view`
//! rewrites them).

use avi_playground::edit::editor::Editor;
use avi_playground::formats::{presets, share};
use avi_playground::sim::world::World;
use avi_playground::view::frame::{FixedWidth, Frame, Layer, Shape, Sub};
use avi_playground::view::lod::{self, corners};
use avi_playground::view::pick::{self, heading_handle, Pick};
use avi_playground::view::summary::summary;
use avi_playground::view::ui::{Selection, SelectionKind, Tool};
use avi_playground::view::{self, Camera, Input, Trails, Ui};
use glam::DVec2;
use std::path::PathBuf;

/// A 480 x 320 CSS px canvas at dpr 1, `world`'s map fitted.
fn camera(world: &World) -> Camera {
    let mut cam = Camera { css_w: 480.0, css_h: 320.0, ..Camera::default() };
    cam.fit(world.known().origin(), world.known().extent());
    cam
}

/// The frame of `world` through `cam` with `ui` (trails brought up to date).
fn frame_of(world: &World, cam: &Camera, ui: &Ui) -> Frame {
    let mut trails = Trails::default();
    trails.update(world, 1);
    let mut f = Frame::default();
    let input =
        Input { world, trails: &trails, twin: None, cam, ui, measure: &FixedWidth(0.55), hide_stall_rings: false };
    view::build(&mut f, &input);
    f
}

fn editor(name: &str) -> Editor {
    Editor::new(presets::load(name).unwrap())
}

fn stepped(mut world: World, dt: f64, steps: u32) -> World {
    for _ in 0..steps {
        world.step(dt);
    }
    world
}

#[test]
fn camera_round_trips_and_keeps_the_point_under_the_pointer() {
    let mut cam = Camera { cx: 3.0, cy: -2.0, scale: 37.5, css_w: 640.0, css_h: 410.0, dpr: 2.0, ..Camera::default() };
    for p in [DVec2::new(0.0, 0.0), DVec2::new(3.0, -2.0), DVec2::new(-17.25, 41.5)] {
        assert!(cam.to_world(cam.to_screen(p)).distance(p) < 1e-12, "{p}");
    }
    assert_eq!(cam.to_screen(DVec2::new(3.0, -2.0)), DVec2::new(320.0, 205.0), "the centre is at the canvas centre");
    assert!(cam.to_screen(DVec2::new(3.0, -1.0)).y < 205.0, "y up in the world is up on the screen");
    let under = cam.to_world(DVec2::new(100.0, 50.0));
    cam.zoom_at(100.0, 50.0, 1.7);
    assert!(cam.to_world(DVec2::new(100.0, 50.0)).distance(under) < 1e-12);
    assert!((cam.scale - 37.5 * 1.7).abs() < 1e-12 && cam.user_moved);
    let before = cam.to_screen(DVec2::ZERO);
    cam.pan_by(12.0, -7.0);
    assert!(cam.to_screen(DVec2::ZERO).distance(before + DVec2::new(12.0, -7.0)) < 1e-9);
    let unchanged = cam.clone();
    cam.zoom_at(f64::NAN, 0.0, 2.0);
    cam.zoom_at(0.0, 0.0, -1.0);
    cam.pan_by(f64::INFINITY, 0.0);
    assert_eq!(cam, unchanged, "bad input is ignored");
    // The presenter zoom's drawing camera: the same view in larger units.
    cam.zoom = 2.0;
    let d = cam.drawing();
    let p = DVec2::new(1.5, 2.5);
    assert!((d.to_screen(p) * 2.0).distance(cam.to_screen(p)) < 1e-9);
    assert_eq!(d.dpr, 4.0);
}

#[test]
fn fit_shows_the_whole_map_above_the_legend() {
    let mut cam = Camera { css_w: 480.0, css_h: 320.0, user_moved: true, ..Camera::default() };
    let (origin, extent) = (DVec2::new(-1.0, 2.0), DVec2::new(8.0, 3.0));
    cam.fit(origin, extent);
    assert!(!cam.user_moved);
    let (a, b) = (cam.to_screen(origin), cam.to_screen(origin + extent));
    let pad = view::camera::FIT_PAD_PX;
    assert!(a.x >= pad - 1e-9 && b.x <= 480.0 - pad + 1e-9 && b.y >= pad - 1e-9);
    assert!(a.y <= 320.0 - pad - view::camera::LEGEND_PX + 1e-9, "clear of the legend: {a}");
    assert!((b.x - a.x - (480.0 - 2.0 * pad)).abs() < 1e-9, "the wide map fills the width");
}

#[test]
fn hit_testing_tries_headings_then_goals_then_bodies_then_routes() {
    let mut ed = editor("paper-sim1");
    let w = ed.build_world();
    let (cam, ui) = (camera(&w), Ui::default());
    let r = &w.robots[0];
    let at = |p: DVec2| cam.to_screen(p);
    let handle = heading_handle(r.start.position, r.start.theta);
    assert_eq!(pick::pick(&w, &cam, &ui, at(handle)), Some(Pick::Heading { robot: 0 }));
    assert_eq!(pick::pick(&w, &cam, &ui, at(r.goal)), Some(Pick::Goal { robot: 0 }));
    assert_eq!(pick::pick(&w, &cam, &ui, at(r.start.position)), Some(Pick::Start { robot: 0 }));
    assert_eq!(pick::pick(&w, &cam, &ui, DVec2::new(f64::NAN, 1.0)), None);
    // The goal on the heading handle: the handle wins with the select tool, the goal with another.
    ed.set_robot_goal(0, handle.x, handle.y).unwrap();
    let w = ed.build_world();
    assert_eq!(pick::pick(&w, &cam, &ui, at(handle)), Some(Pick::Heading { robot: 0 }));
    let wall = Ui { tool: Tool::Wall, ..Ui::default() };
    assert_eq!(pick::pick(&w, &cam, &wall, at(handle)), Some(Pick::Goal { robot: 0 }));
    // Route points before the discs (paper-sim2's obstacle sits on its first route point until 24 s).
    let w = stepped(editor("paper-sim2").build_world(), 0.02, 1500);
    let cam = camera(&w);
    let route = w.dynamic[0].waypoints.clone();
    assert_eq!(pick::pick(&w, &cam, &ui, at(route[0])), Some(Pick::Waypoint { obstacle: 0, waypoint: 0 }));
    assert_eq!(pick::pick(&w, &cam, &ui, at(route[1])), Some(Pick::Waypoint { obstacle: 0, waypoint: 1 }));
    let disc = w.dynamic[0].position(w.time());
    assert!(route.iter().all(|p| cam.to_screen(*p).distance(at(disc)) > pick::WAYPOINT_PICK_PX), "moved off");
    assert_eq!(pick::pick(&w, &cam, &ui, at(disc)), Some(Pick::Dynamic { obstacle: 0 }));
    assert!(pick::near_route_end(&w, &cam, 0, at(route[1])));
    assert!(!pick::near_route_end(&w, &cam, 0, at(route[0])) && !pick::near_route_end(&w, &cam, 1, at(route[1])));
}

#[test]
fn an_unknown_cell_is_picked_with_the_select_tool_only() {
    let w = editor("paper-sim1").build_world();
    let cam = camera(&w);
    let (truth, known) = (w.truth(), w.known());
    let red = (0..known.height() as i64)
        .flat_map(|gy| (0..known.width() as i64).map(move |gx| (gx, gy)))
        .find(|&(gx, gy)| truth.blocked(gx, gy) && !known.blocked(gx, gy));
    let Some((gx, gy)) = red else { panic!("paper-sim1 has unknown cells") };
    let s = cam.to_screen(known.cell_center(gx, gy));
    let hit = pick::pick(&w, &cam, &Ui::default(), s);
    assert!(matches!(hit, Some(Pick::Blob { .. })), "{hit:?}");
    assert_eq!(pick::pick(&w, &cam, &Ui { tool: Tool::Erase, ..Ui::default() }, s), None);
}

#[test]
fn level_of_detail_thresholds() {
    let ui = Ui::default();
    assert!(lod::detailed(lod::CROWD, lod::CROWD - 1, &ui));
    assert!(!lod::detailed(lod::CROWD + 1, 3, &ui));
    let sel = Ui { selected: Some(Selection { kind: SelectionKind::Robot, index: 3 }), ..Ui::default() };
    assert!(lod::detailed(lod::CROWD + 1, 3, &sel) && !lod::detailed(lod::CROWD + 1, 4, &sel));
    assert!(!lod::start_handles_shown(1, 0, &Ui { tool: Tool::Robot, ..Ui::default() }));
    assert!(!lod::thin_lines(lod::THIN_LINES_ABOVE) && lod::thin_lines(lod::THIN_LINES_ABOVE + 1));
}

/// `n` robots in the arena (in place of its own), in rows of 17 at the
/// bottom (up to 68), each bound for the mirror point at the top.
fn crowd(n: usize) -> World {
    let mut scene: serde_json::Value = serde_json::from_str(&presets::load("arena").unwrap().to_json()).unwrap();
    let robots: Vec<serde_json::Value> = (0..n)
        .map(|k| {
            let (x, row) = (0.55 + 0.25 * (k % 17) as f64, k / 17);
            let (y, goal_y) = ([0.45, 0.68, 0.91, 1.12][row], [4.55, 4.32, 4.09, 3.86][row]);
            serde_json::json!({ "start": [x, y, 0.0], "goal": [x, goal_y], "controller": "adaptive" })
        })
        .collect();
    scene["robots"] = serde_json::Value::Array(robots);
    Editor::new(share::from_json(&scene.to_string()).unwrap()).build_world()
}

#[test]
fn a_crowd_is_drawn_light_above_twelve_robots() {
    let count = |f: &Frame, layer: Layer| {
        f.shapes
            .iter()
            .filter(|s| matches!(s, Shape::Path { layer: l, .. } | Shape::Text { layer: l, .. } if *l == layer))
            .count()
    };
    let w = crowd(lod::CROWD);
    let f = frame_of(&w, &camera(&w), &Ui::default());
    assert_eq!(count(&f, Layer::Crowd), 0);
    assert_eq!(count(&f, Layer::Labels), lod::CROWD, "one index label per robot");
    let w = crowd(lod::CROWD + 1);
    let f = frame_of(&w, &camera(&w), &Ui::default());
    assert!(count(&f, Layer::Crowd) > 0);
    assert_eq!(count(&f, Layer::Labels) + count(&f, Layer::Sensing) + count(&f, Layer::Starts), 0);
    let sel = Ui { selected: Some(Selection { kind: SelectionKind::Robot, index: 2 }), ..Ui::default() };
    let f = frame_of(&w, &camera(&w), &sel);
    assert_eq!(count(&f, Layer::Sensing), 2, "the selected robot's envelope and zone");
}

#[test]
fn the_crowd_s_rays_stop_above_sixty_robots() {
    // Robot 0 selected: its rays are drawn in full, the crowd's in the crowd's widths (0.7 and 1.1 px).
    let sel = Ui { selected: Some(Selection { kind: SelectionKind::Robot, index: 0 }), ..Ui::default() };
    let crowd_rays = |n: usize| {
        let w = stepped(crowd(n), 0.02, 5);
        let f = frame_of(&w, &camera(&w), &sel);
        let widths: Vec<f64> = f
            .shapes
            .iter()
            .filter_map(|s| match s {
                Shape::Path { layer: Layer::Rays, stroke: Some(st), .. } => Some(st.width),
                _ => None,
            })
            .collect();
        (widths.contains(&0.7) || widths.contains(&1.1), widths.contains(&0.8) || widths.contains(&1.3))
    };
    assert_eq!(crowd_rays(lod::RAYS_UP_TO), (true, true));
    assert_eq!(crowd_rays(lod::RAYS_UP_TO + 1), (false, true), "the selected robot keeps its rays");
}

#[test]
fn the_drawn_path_keeps_only_its_turns() {
    let mut pts = vec![DVec2::new(0.025, 0.025)];
    for (dx, dy, k) in [(0.05, 0.0, 5), (0.05, 0.05, 4), (0.0, 0.05, 3)] {
        for _ in 0..k {
            let p = *pts.last().unwrap();
            pts.push(p + DVec2::new(dx, dy));
        }
    }
    let c: Vec<DVec2> = corners(&pts).collect();
    assert_eq!(c.len(), 4, "ends and two turns: {c:?}");
    let on_line = |p: DVec2| {
        c.windows(2).any(|s| {
            let t = ((p - s[0]).dot(s[1] - s[0]) / (s[1] - s[0]).length_squared()).clamp(0.0, 1.0);
            (s[0] + (s[1] - s[0]) * t).distance(p) < 1e-9
        })
    };
    assert!(pts.iter().all(|&p| on_line(p)));
    assert_eq!(corners(&[DVec2::ZERO, DVec2::X, DVec2::ZERO]).count(), 3, "a path that doubles back keeps its turn");
    assert_eq!(corners(&[]).count(), 0);
}

/// Fourteen copies of a robot whose short way round is closed by an unknown box, in rows.
fn stalling_rows(rows_of: usize) -> World {
    let w = 160;
    let mut rows = Vec::new();
    let mut robots = Vec::new();
    let mut boxes = Vec::new();
    for k in 0..rows_of {
        for r in 0..20 {
            rows.push(if r == 0 { "#".repeat(w) } else { format!("#{}#", ".".repeat(w - 2)) });
        }
        let y = 0.5 + k as f64;
        robots.push(serde_json::json!({ "start": [1.0, y, 0.0], "goal": [7.0, y], "controller": "adaptive" }));
        boxes.push(serde_json::json!({ "box": [3.9, 0.05 + k as f64, 4.1, 0.95 + k as f64] }));
    }
    rows.push("#".repeat(w));
    let scene = serde_json::json!({
        "version": 1, "name": "stalls", "map": { "resolution": 0.05, "origin": [0, 0], "rows": rows },
        "robots": robots, "unknown_obstacles": boxes, "params": { "stall_time": 6 },
        "sim": { "dt": 0.02, "duration_s": 150, "seed": 1 },
    });
    let mut world = Editor::new(share::from_json(&scene.to_string()).unwrap()).build_world();
    let mut k = 0;
    while world.robots.iter().filter(|r| r.stall.stalled && !r.reached).count() < 2 && k < 20_000 {
        world.step(0.02);
        k += 1;
    }
    world
}

#[test]
fn stall_rings_are_batched_two_strokes_whatever_their_number() {
    let w = stalling_rows(14);
    let stalled = w.robots.iter().filter(|r| r.stall.stalled && !r.reached).count();
    assert!(stalled >= 2, "{stalled} stalled");
    let cam = camera(&w);
    let f = frame_of(&w, &cam, &Ui::default());
    assert_eq!(f.stall_rings as usize, stalled);
    assert_eq!(f.strokes(Layer::StallRings), 2, "an edge and the ring, one path each");
    let rings: usize = f
        .shapes
        .iter()
        .filter_map(|s| match s {
            Shape::Path { layer: Layer::StallRings, subs, .. } => Some(subs.len()),
            _ => None,
        })
        .sum();
    assert_eq!(rings, 2 * stalled);
    let mut trails = Trails::default();
    trails.update(&w, 1);
    let mut hidden = Frame::default();
    let ui = Ui::default();
    let input = Input {
        world: &w,
        trails: &trails,
        twin: None,
        cam: &cam,
        ui: &ui,
        measure: &FixedWidth(0.55),
        hide_stall_rings: true,
    };
    view::build(&mut hidden, &input);
    assert_eq!((hidden.strokes(Layer::StallRings), hidden.stall_rings), (0, 0));
    assert_eq!(hidden.shapes.len() + 2, f.shapes.len(), "only the rings differ");
}

/// The radii of the stall rings of a frame.
fn ring_radii(f: &Frame) -> Vec<f64> {
    let mut out = vec![];
    for s in &f.shapes {
        if let Shape::Path { layer: Layer::StallRings, subs, .. } = s {
            for sub in &f.subs[subs.start as usize..subs.end as usize] {
                if let Sub::Circle { r, .. } = sub {
                    out.push(*r);
                }
            }
        }
    }
    out
}

#[test]
fn with_reduced_motion_the_stall_rings_do_not_pulse() {
    let mut w = stalling_rows(14);
    let cam = camera(&w);
    let still = Ui { reduced_motion: true, ..Ui::default() };
    let (a, a_still) = (ring_radii(&frame_of(&w, &cam, &Ui::default())), ring_radii(&frame_of(&w, &cam, &still)));
    // A third of a pulse later (the stalled robots stay stalled).
    let dt = 0.02;
    for _ in 0..20 {
        w.step(dt);
    }
    let (b, b_still) = (ring_radii(&frame_of(&w, &cam, &Ui::default())), ring_radii(&frame_of(&w, &cam, &still)));
    assert!(!a.is_empty() && a.len() == b.len() && a.len() == a_still.len());
    assert_ne!(a[0], b[0], "the rings pulse");
    assert_eq!(a_still, b_still, "reduced motion: the rings stay");
    let mid = avi_playground::view::marks::stall_ring_radius(
        w.params.robot.footprint_radius * cam.scale,
        avi_playground::view::marks::STALL_PULSE_S / 4.0,
    );
    assert!(a_still.iter().all(|r| *r == mid));
}

fn golden(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden/frames").join(format!("{name}.txt"))
}

#[test]
fn every_preset_frame_matches_its_golden_summary() {
    let write = std::env::var("AVI_GOLDEN").is_ok_and(|v| v == "write");
    let mut differ = Vec::new();
    for name in presets::names() {
        let ed = editor(name);
        let dt = ed.scenario().file.sim.dt;
        let mut text = String::new();
        let mut world = ed.build_world();
        let mut done = 0;
        for to in [0, 300] {
            world = stepped(world, dt, to - done);
            done = to;
            let f = frame_of(&world, &camera(&world), &Ui::default());
            text += &format!("== step {to}\n{}", summary(&f));
        }
        let file = golden(name);
        if write {
            std::fs::create_dir_all(file.parent().unwrap()).unwrap();
            std::fs::write(&file, &text).unwrap();
        } else if std::fs::read_to_string(&file).ok().as_deref() != Some(text.as_str()) {
            let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("{name}.txt"));
            std::fs::write(&out, &text).unwrap();
            differ.push(format!("{name} (drawn now: {})", out.display()));
        }
    }
    assert!(differ.is_empty(), "frames unlike their golden summaries (AVI_GOLDEN=write rewrites them): {differ:?}");
}

#[test]
fn the_keyboard_steps_through_every_handle_and_leaves_at_either_end() {
    use avi_playground::view::keys;
    let w = editor("paper-sim2").build_world();
    let all = keys::handles(&w);
    let expected = 3 * w.robots.len() + w.dynamic.iter().map(|d| d.waypoints.len()).sum::<usize>();
    assert_eq!(all.len(), expected);
    assert!(!w.dynamic.is_empty(), "paper-sim2 has its person: route points are in the order");
    // Forward from none visits every handle once, then leaves the canvas; backward the reverse.
    let (mut at, mut seen) = (None, Vec::new());
    while let Some(h) = keys::step(&w, at, true) {
        seen.push(h);
        at = Some(h);
    }
    assert_eq!(seen, all);
    let (mut at, mut back) = (None, Vec::new());
    while let Some(h) = keys::step(&w, at, false) {
        back.push(h);
        at = Some(h);
    }
    back.reverse();
    assert_eq!(back, all);
    assert_eq!(keys::owner(Pick::Goal { robot: 0 }), Some(Selection { kind: SelectionKind::Robot, index: 0 }));
}

#[test]
fn an_arrow_moves_a_handle_one_cell_and_turns_a_heading() {
    use avi_playground::view::keys::{self, BIG_STEP_CELLS, TURN_STEP_RAD};
    let w = editor("paper-sim1").build_world();
    let res = w.known().resolution();
    let goal = w.robots[0].goal;
    let to = keys::arrow_target(&w, Pick::Goal { robot: 0 }, 1.0, 0.0, false).unwrap();
    assert!((to - goal - DVec2::new(res, 0.0)).length() < 1e-12);
    let big = keys::arrow_target(&w, Pick::Start { robot: 0 }, 0.0, -1.0, true).unwrap();
    assert!((big - w.robots[0].start.position - DVec2::new(0.0, -res * BIG_STEP_CELLS)).length() < 1e-12);
    let s = w.robots[0].start;
    let turned = keys::arrow_target(&w, Pick::Heading { robot: 0 }, -1.0, 0.0, false).unwrap() - s.position;
    let angle = libm::atan2(turned.y, turned.x);
    let want = avi_playground::sim::geometry::wrap_angle(s.theta + TURN_STEP_RAD);
    assert!((angle - want).abs() < 1e-9, "left turns anticlockwise by one step: {angle} against {want}");
    assert!(keys::arrow_target(&w, Pick::Goal { robot: 9 }, 1.0, 0.0, false).is_none());
    assert!(keys::describe(&w, Pick::Goal { robot: 0 }).starts_with("robot 0's goal at ("));
}

#[test]
fn the_focused_handle_is_ringed_and_only_then() {
    let w = editor("paper-sim1").build_world();
    let cam = camera(&w);
    let tool_paths = |ui: &Ui| frame_of(&w, &cam, ui).strokes(Layer::Tool);
    let mut ui = Ui::default();
    assert_eq!(tool_paths(&ui), 0);
    ui.keyboard = Some(Pick::Goal { robot: 0 });
    assert_eq!(tool_paths(&ui), 2, "a white ring under a dashed ink one");
    ui.keyboard = Some(Pick::Goal { robot: 5 });
    assert_eq!(tool_paths(&ui), 0, "a handle that names nothing draws nothing");
}

#[test]
fn on_a_phone_and_in_the_presenter_view_the_force_legend_is_one_line_under_the_map() {
    use avi_playground::view::camera::LEGEND_PX;
    use avi_playground::view::legend;
    let w = editor("paper-sim1").build_world();
    for (css_w, css_h, zoom) in [(390.0, 450.0, 1.0), (880.0, 620.0, 2.0), (880.0, 620.0, 1.2), (200.0, 320.0, 1.0)] {
        let mut cam = Camera { css_w, css_h, zoom, ..Camera::default() };
        cam.fit(w.known().origin(), w.known().extent());
        assert!(legend::folded(&cam), "{css_w} px at zoom {zoom}");
        let (at, size) = legend::folded_box(&cam.drawing(), &FixedWidth(0.55));
        // In CSS px: below the fitted map, above the page's legend (none in the presenter view), one line.
        let (top, bottom, right) = (at.y * zoom, (at.y + size.y) * zoom, (at.x + size.x) * zoom);
        let map_bottom = cam.to_screen(w.known().origin()).y;
        assert!(
            top >= map_bottom - 1e-9,
            "{css_w} px at zoom {zoom}: the legend's top {top} is over the map (bottom {map_bottom})"
        );
        let floor = css_h - if zoom > 1.0 { 0.0 } else { LEGEND_PX };
        assert!(bottom <= floor + 1e-9 && right <= css_w, "inside the canvas, clear of the page's legend");
        assert!(size.y * zoom <= 24.0, "one line: {} px", size.y * zoom);
        // The frame draws it: the five arrows' labels and the scale, no values.
        let moved = stepped(editor("paper-sim1").build_world(), 0.02, 200);
        let f = frame_of(&moved, &cam, &Ui::default());
        assert!(f.forces_drawn > 0);
        let texts = f.shapes.iter().filter(|s| matches!(s, Shape::Text { layer: Layer::Legend, .. })).count();
        assert_eq!(texts, 6);
    }
    assert!(
        !legend::folded(&Camera { css_w: 900.0, css_h: 600.0, ..Camera::default() }),
        "a desktop canvas keeps the whole legend"
    );
}

#[test]
fn the_layer_badges_differ_in_shape_as_well_as_colour() {
    use avi_playground::sim::world::LayerState;
    use avi_playground::view::marks::badge_sides;
    let sides: Vec<usize> =
        [LayerState::Waiting, LayerState::Replanning, LayerState::Yielding].into_iter().map(badge_sides).collect();
    assert_eq!(sides, [4, 0, 3], "a square, a circle, a triangle");
}

#[test]
fn the_force_arrows_are_named_at_their_tips_for_a_few_robots_only() {
    use avi_playground::view::ui::ForceView;
    let names = |f: &Frame| -> Vec<String> {
        f.shapes
            .iter()
            .filter_map(|s| match s {
                Shape::Text { layer: Layer::Forces, text, .. } => Some(text.clone()),
                _ => None,
            })
            .collect()
    };
    let w = stepped(editor("arena").build_world(), 0.02, 300);
    let cam = camera(&w);
    let f = frame_of(&w, &cam, &Ui::default());
    assert!(f.forces_drawn == 1 && names(&f).contains(&"v_c".to_string()), "{:?}", names(&f));
    let crowd = stepped(editor("circle-swap-16").build_world(), 0.02, 300);
    let ui = Ui { forces: ForceView::All, ..Ui::default() };
    let f = frame_of(&crowd, &camera(&crowd), &ui);
    assert!(f.forces_drawn > 3);
    assert!(names(&f).is_empty(), "a crowd's arrows go unnamed");
}
