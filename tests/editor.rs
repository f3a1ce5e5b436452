//! The scene editor: each edit command, validation, undo/redo, world rebuild.

use avi_playground::edit::brush::brush_cells;
use avi_playground::edit::editor::{Editor, Layer};
use avi_playground::formats::presets;
use avi_playground::sim::controller::ControllerKind;
use avi_playground::sim::obstacles::MotionMode;
use glam::DVec2;

fn editor() -> Editor {
    Editor::new(presets::load("paper-sim1").unwrap())
}

fn path_of(ed: &Editor) -> Vec<DVec2> {
    ed.build_world().robots[0].path.as_ref().expect("a path").points().to_vec()
}

#[test]
fn painting_a_wall_on_the_path_changes_the_plan() {
    let mut ed = editor();
    let before = path_of(&ed);
    let mid = before[before.len() / 2];
    let n = ed.paint(Layer::Known, mid.x, mid.y, 4.0, true).unwrap();
    assert!(n > 0);
    assert!(ed.scenario().known.blocked(ed.scenario().known.cell_of(mid).0, ed.scenario().known.cell_of(mid).1));
    assert_ne!(path_of(&ed), before);
    assert!(ed.undo());
    assert_eq!(path_of(&ed), before);
    assert!(ed.redo());
    assert_ne!(path_of(&ed), before);
}

#[test]
fn painting_unknown_cells_leaves_the_plan_but_changes_the_truth() {
    let mut ed = editor();
    let before = path_of(&ed);
    let mid = before[before.len() / 3];
    let n0 = ed.scenario().file.unknown_obstacles.len();
    ed.paint(Layer::Unknown, mid.x, mid.y, 2.0, true).unwrap();
    assert!(ed.scenario().file.unknown_obstacles.len() > n0);
    assert_eq!(path_of(&ed), before);
    let w = ed.build_world();
    let (cx, cy) = w.truth().cell_of(mid);
    assert!(w.truth().blocked(cx, cy));
    // Erasing cuts the cells out again.
    ed.paint(Layer::Unknown, mid.x, mid.y, 2.0, false).unwrap();
    let w = ed.build_world();
    assert!(!w.truth().blocked(cx, cy));
}

#[test]
fn erasing_part_of_an_unknown_box_splits_it() {
    let mut ed = editor();
    let b = ed.scenario().file.unknown_obstacles[0].bbox;
    let c = DVec2::new((b[0] + b[2]) / 2.0, (b[1] + b[3]) / 2.0);
    ed.erase(c.x, c.y, 0.0).unwrap();
    let w = ed.build_world();
    let (cx, cy) = w.truth().cell_of(c);
    assert!(!w.truth().blocked(cx, cy));
    assert!(w.truth().blocked(cx + 1, cy) || w.truth().blocked(cx - 1, cy));
    assert_eq!(ed.undo_len(), 1, "erase is one undo step");
}

#[test]
fn a_stroke_is_one_undo_step() {
    let mut ed = editor();
    ed.begin_stroke();
    for i in 0..10 {
        ed.paint(Layer::Known, 2.0 + 0.1 * i as f64, 3.0, 1.0, true).unwrap();
    }
    ed.end_stroke();
    assert_eq!(ed.undo_len(), 1);
    assert!(ed.undo());
    assert_eq!(ed.scenario(), editor().scenario());
}

#[test]
fn brush_radius_zero_is_one_cell_and_off_map_is_an_error() {
    let ed = editor();
    assert_eq!(brush_cells(&ed.scenario().known, 1.0, 1.0, 0.0).len(), 1);
    assert_eq!(brush_cells(&ed.scenario().known, 1.0, 1.0, 1.0).len(), 5);
    let mut ed = editor();
    assert!(ed.paint(Layer::Known, -5.0, 1.0, 1.0, true).unwrap_err().contains("off the map"));
}

#[test]
fn moving_start_heading_and_goal() {
    let mut ed = editor();
    ed.set_robot_start(0, 1.2345678, 1.5).unwrap();
    ed.set_robot_heading(0, 7.0).unwrap();
    ed.set_robot_goal(0, 6.0, 4.0).unwrap();
    let r = &ed.scenario().file.robots[0];
    assert_eq!(r.start[0], 1.235, "snapped to 1 mm");
    assert!(r.start[2].abs() <= std::f64::consts::PI);
    assert_eq!(r.goal, [6.0, 4.0]);
    let w = ed.build_world();
    assert_eq!(w.robots[0].pose.position, DVec2::new(1.235, 1.5));
}

#[test]
fn an_invalid_edit_is_refused_and_changes_nothing() {
    let mut ed = editor();
    let before = ed.scenario().clone();
    let e = ed.set_robot_goal(0, 100.0, 1.0).unwrap_err();
    assert!(e.contains("robots[0].goal"), "{e}");
    assert!(ed.set_robot_start(3, 1.0, 1.0).unwrap_err().contains("no such robot"));
    assert!(ed.remove_robot(0).unwrap_err().contains("at least one robot"));
    assert!(ed.set_param("stiffness", -1.0).unwrap_err().contains("params.stiffness"));
    assert!(ed.set_param("nope", 1.0).unwrap_err().contains("no such parameter"));
    assert_eq!(ed.scenario(), &before);
    assert_eq!(ed.undo_len(), 0);
}

#[test]
fn add_and_remove_robots() {
    let mut ed = editor();
    let i = ed.add_robot([1.0, 0.6, 0.0], [2.0, 1.0], ControllerKind::Conventional).unwrap();
    assert_eq!(i, 1);
    assert_eq!(ed.build_world().robots.len(), 2);
    ed.remove_robot(0).unwrap();
    assert_eq!(ed.scenario().file.robots[0].controller, ControllerKind::Conventional);
}

#[test]
fn controller_for_one_or_all() {
    let mut ed = editor();
    ed.add_robot([1.0, 0.6, 0.0], [2.0, 1.0], ControllerKind::Adaptive).unwrap();
    ed.set_controller(Some(1), ControllerKind::GoalAttracted).unwrap();
    let kinds: Vec<_> = ed.scenario().file.robots.iter().map(|r| r.controller).collect();
    assert_eq!(kinds, [ControllerKind::Adaptive, ControllerKind::GoalAttracted]);
    ed.set_controller(None, ControllerKind::Conventional).unwrap();
    assert!(ed.scenario().file.robots.iter().all(|r| r.controller == ControllerKind::Conventional));
}

#[test]
fn switching_controller_changes_the_run() {
    let mut ed = editor();
    let run = |ed: &Editor| {
        let mut w = ed.build_world();
        for _ in 0..1500 {
            w.step(0.02);
        }
        w.robots[0].pose
    };
    let a = run(&ed);
    ed.set_controller(None, ControllerKind::Conventional).unwrap();
    assert_ne!(run(&ed), a);
}

#[test]
fn dynamic_obstacle_placement_route_and_settings() {
    let mut ed = editor();
    let n = ed.scenario().file.dynamic_obstacles.len();
    let i = ed.add_dynamic(2.0, 2.0, 0.2, 0.1, MotionMode::PingPong).unwrap();
    assert_eq!(i, n);
    ed.add_waypoint(i, 4.0, 2.0).unwrap();
    ed.add_waypoint(i, 4.0, 4.0).unwrap();
    ed.move_waypoint(i, 1, 4.5, 2.0).unwrap();
    ed.set_dynamic(i, 0.3, 0.2, MotionMode::Loop, 1.5).unwrap();
    let d = &ed.scenario().file.dynamic_obstacles[i];
    assert_eq!(d.waypoints, vec![[2.0, 2.0], [4.5, 2.0], [4.0, 4.0]]);
    assert_eq!((d.radius, d.speed, d.mode, d.start_delay_s), (0.3, 0.2, MotionMode::Loop, 1.5));
    assert!(ed.set_dynamic(i, -1.0, 0.2, MotionMode::Loop, 0.0).unwrap_err().contains("radius"));
    ed.set_route(i, &[[1.0, 2.0], [2.0, 2.0]]).unwrap();
    let w = ed.build_world();
    assert_eq!(w.dynamic[i].position(0.0), DVec2::new(1.0, 2.0));
    ed.remove_dynamic(i).unwrap();
    assert_eq!(ed.scenario().file.dynamic_obstacles.len(), n);
}

#[test]
fn resize_keeps_the_bottom_left_and_refuses_to_drop_robots() {
    let mut ed = editor();
    let g0 = ed.scenario().known.clone();
    ed.resize(200, 150).unwrap();
    let g = &ed.scenario().known;
    assert_eq!((g.width(), g.height()), (200, 150));
    assert_eq!(g.blocked(0, 0), g0.blocked(0, 0));
    assert!(!g.blocked(199, 149));
    let e = ed.resize(20, 20).unwrap_err();
    assert!(e.contains("off the map"), "{e}");
}

#[test]
fn clear_map_removes_walls_and_unknown_obstacles() {
    let mut ed = editor();
    ed.clear_map().unwrap();
    assert_eq!(ed.scenario().known.blocked_count(), 0);
    assert!(ed.scenario().file.unknown_obstacles.is_empty());
    assert_eq!(ed.scenario().file.robots.len(), 1);
}

#[test]
fn params_set_and_restore_defaults() {
    let mut ed = editor();
    ed.set_param("stiffness", 5.5).unwrap();
    assert_eq!(ed.build_world().params.conventional.stiffness, 5.5);
    ed.reset_params().unwrap();
    // The defaults of the scene's own version (src/sim/defaults.rs).
    let version = ed.scenario().file.defaults;
    assert_eq!(ed.scenario().file.params, avi_playground::sim::params::Params::defaults(version).unwrap());
}

#[test]
fn undo_depth_is_bounded_and_redo_clears_on_edit() {
    let mut ed = editor();
    for i in 0..150 {
        ed.set_robot_goal(0, 2.0 + 0.01 * i as f64, 2.0).unwrap();
    }
    assert!(ed.undo_len() <= avi_playground::edit::editor::MAX_UNDO);
    ed.undo();
    assert_eq!(ed.redo_len(), 1);
    ed.set_robot_goal(0, 3.0, 3.0).unwrap();
    assert_eq!(ed.redo_len(), 0);
}

#[test]
fn replace_map_keeps_fitting_robots_or_places_one() {
    let mut ed = editor();
    let g = avi_playground::sim::grid::Grid::new(40, 30, 0.1, DVec2::ZERO).unwrap();
    ed.replace_map(g, "small").unwrap();
    let sc = ed.scenario();
    assert_eq!(sc.known.width(), 40);
    assert_eq!(sc.file.robots.len(), 1);
    assert!(sc.file.unknown_obstacles.is_empty(), "the old scene's obstacles do not carry over");
    assert_eq!(sc.file.name, "small");
    assert!(ed.build_world().robots[0].path.is_some());
    let tiny = avi_playground::sim::grid::Grid::from_rows(&["##", "##"], 0.05, DVec2::ZERO).unwrap();
    assert!(ed.replace_map(tiny, "tiny").unwrap_err().contains("no free cell"));
}

#[test]
fn version_moves_on_every_change() {
    let mut ed = editor();
    let v = ed.version();
    ed.set_robot_goal(0, 2.0, 2.0).unwrap();
    assert!(ed.version() > v);
    let v = ed.version();
    ed.undo();
    assert!(ed.version() > v);
}

#[test]
fn regression_unknown_cells_on_an_odd_origin_block_exactly_one_cell() {
    // A gmapping-style origin (-51.224998): snapped box edges reached into the next column.
    let rows: Vec<String> = (0..20).map(|_| ".".repeat(40)).collect();
    let text = format!(
        r#"{{"version":1,"name":"o","map":{{"resolution":0.05,"origin":[-51.224998,-3.000001],"rows":{}}},
        "robots":[{{"start":[-50.9,-2.7,0],"goal":[-49.9,-2.7]}}]}}"#,
        serde_json::to_string(&rows).unwrap()
    );
    let sc = avi_playground::formats::scenario::Scenario::from_json(&text, &avi_playground::formats::scenario::NoFiles)
        .unwrap();
    let mut ed = avi_playground::edit::editor::Editor::new(sc);
    let c = ed.scenario().known.cell_center(17, 9);
    ed.paint(avi_playground::edit::editor::Layer::Unknown, c.x, c.y, 0.0, true).unwrap();
    let w = avi_playground::sim::world::World::new(&ed.scenario().world_spec());
    assert_eq!(w.truth().blocked_count(), 1, "one painted cell, one blocked cell");
    assert!(w.truth().blocked(17, 9));
    ed.erase(c.x, c.y, 0.0).unwrap();
    assert!(ed.scenario().file.unknown_obstacles.is_empty(), "and the eraser removes it");
}

#[test]
fn regression_a_huge_brush_is_refused_not_looped() {
    let mut ed =
        avi_playground::edit::editor::Editor::new(avi_playground::formats::presets::load("paper-sim1").unwrap());
    for r in [f64::INFINITY, f64::NAN, 1e9, -1.0] {
        let e = ed.paint(avi_playground::edit::editor::Layer::Known, 1.0, 1.0, r, true).unwrap_err();
        assert!(e.contains("brush radius"), "{e}");
    }
}

#[test]
fn regression_undo_during_a_stroke_keeps_the_scene_before_the_stroke_reachable() {
    let mut ed =
        avi_playground::edit::editor::Editor::new(avi_playground::formats::presets::load("paper-sim1").unwrap());
    let before = ed.scenario().known.clone();
    ed.begin_stroke();
    ed.paint(avi_playground::edit::editor::Layer::Known, 4.0, 1.0, 1.0, true).unwrap();
    assert!(ed.undo());
    ed.paint(avi_playground::edit::editor::Layer::Known, 4.0, 2.0, 1.0, true).unwrap();
    ed.end_stroke();
    assert!(ed.undo(), "the edit after the undo is a step of its own");
    assert_eq!(ed.scenario().known, before);
}

#[test]
fn map_version_moves_with_the_map_only() {
    let mut ed = editor();
    let (v0, m0) = (ed.version(), ed.map_version());
    // A goal drag (several moves in one stroke) and a parameter change leave the map alone.
    ed.begin_stroke();
    for k in 0..5 {
        ed.set_robot_goal(0, 6.8 + 0.05 * f64::from(k), 4.6).unwrap();
    }
    ed.end_stroke();
    ed.set_param("stiffness", 5.0).unwrap();
    assert!(ed.version() > v0, "the scene version moves");
    assert_eq!(ed.map_version(), m0, "a goal drag and a parameter do not move map_version");
    // A paint does, and so do its undo and redo; undoing the goal drag does not.
    let n = ed.paint(Layer::Known, 1.0, 3.0, 2.0, true).unwrap();
    assert!(n > 0);
    let m1 = ed.map_version();
    assert!(m1 > m0, "a paint moves map_version");
    assert!(ed.undo());
    let m2 = ed.map_version();
    assert!(m2 > m1, "undoing a paint moves it");
    assert!(ed.undo());
    assert_eq!(ed.map_version(), m2, "undoing a parameter change does not");
    assert!(ed.redo());
    assert!(ed.redo());
    assert!(ed.map_version() > m2, "redoing the paint moves it");
    // Painting what is already there changes nothing.
    let m3 = ed.map_version();
    assert_eq!(ed.paint(Layer::Known, 1.0, 3.0, 2.0, true).unwrap(), 0);
    assert_eq!(ed.map_version(), m3);
    ed.resize(170, 130).unwrap();
    assert!(ed.map_version() > m3, "a resize moves it");
}

#[test]
fn beyond_the_paper_switches_off_and_back_as_one_undoable_edit() {
    let mut ed = Editor::new(avi_playground::formats::presets::load("corridor").unwrap());
    // All on, as the scene's version of the defaults has them (as the page's switch reads them).
    let on = |ed: &Editor| ed.scenario().file.params.beyond_paper_for(ed.scenario().file.defaults);
    assert_eq!(on(&ed), Some(true));
    ed.set_beyond_paper(false).unwrap();
    let p = &ed.scenario().file.params;
    assert_eq!((on(&ed), p.beyond_paper.known_wall_zone), (Some(false), 0.0));
    assert_eq!(ed.undo_len(), 1);
    assert!(ed.undo());
    assert_eq!(on(&ed), Some(true));
}

#[test]
fn regression_a_huge_heading_is_refused_not_wrapped() {
    let mut ed = Editor::new(avi_playground::formats::presets::load("paper-sim1").unwrap());
    let before = ed.scenario().clone();
    for bad in [1e308, f64::NAN, -1001.0] {
        assert!(ed.set_robot_heading(0, bad).unwrap_err().contains("heading"), "{bad}");
    }
    assert_eq!(ed.scenario(), &before);
    ed.set_robot_heading(0, 7.0).unwrap();
    assert!((ed.scenario().file.robots[0].start[2] - (7.0 - 2.0 * std::f64::consts::PI)).abs() < 1e-3);
}

#[test]
fn an_edit_that_would_overlap_is_refused_with_the_scenario_message_and_nothing_is_lost() {
    let mut ed = editor();
    // paper-sim1's robot starts at (1.0, 1.2) and heads for (7.0, 4.6).
    ed.add_robot([1.0, 0.6, 0.0], [2.0, 1.0], ControllerKind::Adaptive).unwrap();
    let (before, undo, version) = (ed.scenario().clone(), ed.undo_len(), ed.version());
    let refused = |ed: &mut Editor, r: Result<(), String>, want: &str| {
        let e = r.unwrap_err();
        assert!(e.starts_with(want), "expected {want:?}, got {e:?}");
        assert_eq!(ed.scenario(), &before, "{want}: the scene is as it was");
        assert_eq!((ed.undo_len(), ed.version()), (undo, version), "{want}: nothing recorded");
    };
    let r = ed.set_robot_start(1, 1.0, 1.1);
    refused(&mut ed, r, "robots[0].start: overlaps robots[1].start (0.1 m apart; robot discs need 0.21 m)");
    let r = ed.add_robot([1.05, 1.25, 0.0], [3.0, 1.0], ControllerKind::Adaptive).map(|_| ());
    refused(&mut ed, r, "robots[0].start: overlaps robots[2].start");
    let r = ed.set_robot_goal(1, 7.0, 4.5);
    refused(&mut ed, r, "robots[0].goal: overlaps robots[1].goal (0.1 m apart; goals need two footprints, 0.21 m)");
    let r = ed.paint(Layer::Known, 1.0, 1.2, 0.0, true).map(|_| ());
    refused(&mut ed, r, "robots[0].start: the robot's disc overlaps a wall of the map");
    let r = ed.paint(Layer::Unknown, 1.1, 1.2, 0.0, true).map(|_| ());
    refused(&mut ed, r, "robots[0].start: overlaps unknown_obstacles[");
    let r = ed.add_dynamic(1.2, 1.2, 0.2, 0.1, MotionMode::Loop).map(|_| ());
    refused(&mut ed, r, "robots[0].start: overlaps dynamic_obstacles[");
    let want = "robots[0].start: overlaps robots[1].start (0.6 m apart; robot discs need 0.8 m)";
    assert!(ed.check_param("footprint_radius", 0.4).unwrap_err().starts_with(want));
    let r = ed.set_param("footprint_radius", 0.4);
    refused(&mut ed, r, want);
    // A drag stops where it would overlap: the last good position stays, one undo step.
    ed.begin_stroke();
    ed.set_robot_start(1, 1.0, 0.8).unwrap();
    assert!(ed.set_robot_start(1, 1.0, 1.0).unwrap_err().contains("overlaps robots[1].start"));
    ed.end_stroke();
    assert_eq!(ed.scenario().file.robots[1].start[..2], [1.0, 0.8]);
    assert!(ed.undo());
    assert_eq!(ed.scenario(), &before);
}
