//! The exported wasm API, in headless Chromium (`wasm-pack test --headless --chrome`).
#![cfg(target_arch = "wasm32")]

use avi_playground::web::handle::{param_defaults, param_table, preset_names, Playground};
use serde::Deserialize;
use wasm_bindgen::JsValue;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

fn message(e: JsValue) -> String {
    js_sys::Error::from(e).message().into()
}

fn s(v: &str) -> JsValue {
    JsValue::from_str(v)
}

/// A plain object, as the page would pass it.
fn obj(json: &str) -> JsValue {
    js_sys::JSON::parse(json).unwrap()
}

fn get(v: &JsValue, key: &str) -> JsValue {
    js_sys::Reflect::get(v, &s(key)).unwrap()
}

/// One row of `param_table()`, as the page reads it.
#[derive(Deserialize)]
struct ParamRow {
    name: String,
    label: String,
    min: f64,
    max: f64,
    min_exclusive: bool,
    group: String,
    note: String,
    off: Option<f64>,
}

#[wasm_bindgen_test]
fn opens_the_default_preset_and_steps() {
    let mut pg = Playground::new().unwrap();
    assert_eq!(pg.robot_count(), 1);
    let start = pg.poses();
    assert_eq!(start.len(), 3);
    let t = pg.step(100);
    assert!((t - 2.0).abs() < 1e-9, "{t}");
    let now = pg.poses();
    assert_ne!(now[..2], start[..2], "the robot moved");
    assert_eq!(pg.ray_angles().len(), 7);
    assert!(pg.path(0.0).unwrap().len() >= 4);
    assert_eq!(pg.map_layers().len(), pg.map_width() * pg.map_height());
    assert_eq!(pg.telemetry_len(0.0).unwrap(), 100);
    assert_eq!(pg.track(0.0, 90.0).unwrap().len(), 20);
    assert!(pg.telemetry_csv().starts_with("robot,t,x"));
    // The reports are typed objects: the §7 report plus the gains now.
    let reports = js_sys::Array::from(&pg.reports().unwrap());
    assert_eq!(reports.length(), 1);
    let r0 = reports.get(0);
    assert_eq!(get(&r0, "controller").as_string().as_deref(), Some("adaptive"));
    assert_eq!(get(&r0, "reached_goal").as_bool(), Some(false));
    assert!(get(&r0, "time_to_goal_s").is_null(), "None crosses as null");
    assert!(get(&r0, "k").as_f64().unwrap() > 0.0);
    assert_eq!(js_sys::Array::from(&get(&r0, "final_pose")).length(), 3);
}

#[wasm_bindgen_test]
fn every_preset_loads() {
    let names: Vec<String> = serde_wasm_bindgen::from_value(preset_names().unwrap()).unwrap();
    assert_eq!(names, avi_playground::formats::presets::names(), "the names, in menu order");
    assert!(names.len() >= 6);
    let mut pg = Playground::new().unwrap();
    for n in names {
        pg.load_preset(&n).unwrap();
        pg.step(5);
    }
    let table: Vec<ParamRow> = serde_wasm_bindgen::from_value(param_table().unwrap()).unwrap();
    let eta = table.iter().find(|p| p.name == "adaptation_rate").expect("adaptation_rate is in the table");
    assert_eq!(eta.group, "adaptive");
    assert!(!eta.label.is_empty() && eta.min <= eta.max && !eta.min_exclusive);
    assert!(table.iter().any(|p| p.group == "robot" && p.name == "footprint_radius"));
    let defaults = param_defaults().unwrap();
    assert_eq!(get(&defaults, "stiffness").as_f64(), Some(3.0));
    assert_eq!(get(&defaults, "scan").as_string().as_deref(), Some("paper7"));
    assert_eq!(get(&defaults, "planner").as_string().as_deref(), Some("jps"));
}

#[wasm_bindgen_test]
fn editing_resets_the_run_and_changes_the_plan() {
    let mut pg = Playground::new().unwrap();
    pg.step(50);
    let before = pg.path(0.0).unwrap();
    let k = (before.len() / 2) & !1;
    let (x, y) = (before[k], before[k + 1]);
    assert!(pg.paint(s("known"), x, y, 3.0, true).unwrap() > 0);
    assert_eq!(pg.time(), 0.0);
    assert_ne!(pg.path(0.0).unwrap(), before);
    assert!(pg.undo());
    assert_eq!(pg.path(0.0).unwrap(), before);
    assert!(pg.redo());
    // In a stroke the world catches up once, at sync or end_stroke.
    let planned = pg.path(0.0).unwrap();
    pg.begin_stroke();
    assert!(pg.paint(s("known"), x + 0.5, y, 2.0, true).unwrap() > 0);
    assert_eq!(pg.path(0.0).unwrap(), planned, "not rebuilt mid-stroke");
    assert!(pg.sync());
    assert!(!pg.sync());
    pg.end_stroke();
    let i = pg.add_robot(1.0, 0.5, 0.0, 2.0, 0.5, s("conventional")).unwrap();
    assert_eq!(i, 1);
    pg.set_controller(-1.0, s("goal_attracted")).unwrap();
    let robots = js_sys::Array::from(&get(&pg.scene_info().unwrap(), "robots"));
    assert_eq!(get(&robots.get(1), "controller").as_string().as_deref(), Some("goal_attracted"));
    let d = pg.add_dynamic(3.0, 1.0, 0.2, 0.1, s("loop")).unwrap();
    pg.add_waypoint(d as f64, 3.0, 3.0).unwrap();
    let dynamic = js_sys::Array::from(&get(&pg.scene_info().unwrap(), "dynamic_obstacles"));
    assert_eq!(dynamic.length(), d as u32 + 1);
    assert_eq!(get(&dynamic.get(d as u32), "mode").as_string().as_deref(), Some("loop"));
    pg.set_scan(s("full360")).unwrap();
    assert_eq!(pg.ray_angles().len(), 360);
}

#[wasm_bindgen_test]
fn errors_are_readable_and_change_nothing() {
    let mut pg = Playground::new().unwrap();
    let json = pg.to_json();
    assert!(message(pg.load_json("{not json").unwrap_err()).contains("not a valid scene"));
    assert!(message(pg.load_link("v1.@@").unwrap_err()).contains("not base64url"));
    assert!(message(pg.set_param("stiffness", -1.0).unwrap_err()).contains("params.stiffness"));
    assert_eq!(
        message(pg.set_controller(0.0, s("fast")).unwrap_err()),
        "unknown controller \"fast\" (expected adaptive, conventional or goal_attracted)"
    );
    assert!(message(pg.set_controller(0.0, JsValue::from_f64(1.0)).unwrap_err()).contains("not a name"));
    assert!(message(pg.add_dynamic(3.0, 1.0, 0.2, 0.1, s("zigzag")).unwrap_err()).contains("unknown mode \"zigzag\""));
    assert!(message(pg.set_scan(s("radar")).unwrap_err()).contains("unknown scan \"radar\""));
    assert!(message(pg.paint(s("sky"), 1.0, 1.0, 1.0, true).unwrap_err()).contains("unknown layer \"sky\""));
    assert!(message(pg.set_tool(s("lasso")).unwrap_err()).contains("unknown tool \"lasso\""));
    assert!(message(pg.select(s("robot")).unwrap_err()).contains("selection"));
    assert!(message(pg.render(false).unwrap_err()).contains("no canvas"));
    assert!(message(pg.set_robot_goal(0.0, 99.0, 0.5).unwrap_err()).contains("off the map"));
    assert!(message(pg.remove_robot(0.0).unwrap_err()).contains("at least one robot"));
    // NaN, negative or fractional indices are refused, not read as robot 0.
    for bad in [f64::NAN, -1.0, 0.5, 1e12] {
        assert!(message(pg.remove_robot(bad).unwrap_err()).contains("whole number"));
        assert!(message(pg.set_robot_goal(bad, 1.0, 1.0).unwrap_err()).contains("whole number"));
        assert!(message(pg.path(bad).unwrap_err()).contains("whole number"));
        assert!(message(pg.track(bad, 0.0).unwrap_err()).contains("whole number"));
    }
    // An index past the last robot names the count (it used to read as "no path").
    assert!(message(pg.path(7.0).unwrap_err()).contains("robot 7: no such robot (there are 1)"));
    assert!(message(pg.telemetry_len(1.0).unwrap_err()).contains("no such robot"));
    assert!(message(pg.track(0.0, -1.0).unwrap_err()).contains("from -1: must be a whole number"));
    assert!(message(pg.run_telemetry_len(-1.0, 0.0).unwrap_err()).contains("run -1: must be a whole number"));
    assert!(message(pg.run_time(2.0).unwrap_err()).contains("runs are 0 and 1"));
    assert!(message(pg.paint(s("known"), 1.0, 1.0, f64::INFINITY, true).unwrap_err()).contains("brush radius"));
    // A heading beyond scenario files' 1000 rad is refused (wrapped, it would be rounding noise).
    for bad in [f64::NAN, f64::INFINITY, 1e308, -1e20, 1000.5] {
        assert!(message(pg.set_robot_heading(0.0, bad).unwrap_err()).contains("at most 1000"), "{bad}");
    }
    assert!(pg.check_param("stiffness", 5.0).is_ok());
    assert_eq!(pg.to_json(), json);
    assert_eq!(pg.undo_len(), 0);
}

#[wasm_bindgen_test]
fn a_link_round_trip_gives_the_same_scene_and_run() {
    let mut a = Playground::new().unwrap();
    a.load_preset("paper-multi").unwrap();
    a.paint(s("unknown"), 4.0, 4.0, 2.0, true).unwrap();
    let link = a.link();
    assert!(link.starts_with("v1.") && link.len() < 2000, "{}", link.len());
    let mut b = Playground::new().unwrap();
    b.load_link(&format!("http://127.0.0.1:8000/#{link}")).unwrap();
    assert_eq!(b.to_json(), a.to_json());
    a.step(400);
    b.step(400);
    assert_eq!(a.poses(), b.poses());
}

#[wasm_bindgen_test]
fn a_ros_map_loads_and_plans() {
    let mut pg = Playground::new().unwrap();
    let (w, h) = (60usize, 40usize);
    let mut pgm = format!("P5\n{w} {h}\n255\n").into_bytes();
    for r in 0..h {
        for c in 0..w {
            pgm.push(if r == 0 || c == 0 || r == h - 1 || c == w - 1 { 0 } else { 254 });
        }
    }
    let yaml = "image: room.pgm\nresolution: 0.1\norigin: [-1.0, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    let summary = pg.load_ros_map(yaml, "room.yaml", &pgm, false).unwrap();
    assert_eq!(get(&summary, "occupied").as_f64(), Some((2 * (w + h) - 4) as f64));
    assert_eq!(get(&summary, "unknown_as_free").as_bool(), Some(false));
    assert_eq!((pg.map_width(), pg.map_height()), (w, h));
    assert_eq!(pg.origin_x(), -1.0);
    assert!(pg.path(0.0).unwrap().len() >= 4, "the robot has a path on the new map");
    let e = message(pg.load_ros_map(yaml, "room.yaml", &pgm[..40], false).unwrap_err());
    assert!(e.contains("room.pgm"), "{e}");
}

#[wasm_bindgen_test]
fn the_view_draws_hits_handles_and_rebuilds_the_raster_only_for_map_edits() {
    use wasm_bindgen::JsCast;
    let doc = web_sys::window().unwrap().document().unwrap();
    let canvas: web_sys::HtmlCanvasElement = doc.create_element("canvas").unwrap().dyn_into().unwrap();
    canvas.set_attribute("style", "width: 800px; height: 600px").unwrap();
    doc.body().unwrap().append_child(&canvas).unwrap();
    let mut pg = Playground::new().unwrap();
    pg.attach_canvas(canvas).unwrap();
    assert!(pg.render(false).unwrap(), "the first frame draws");
    assert!(!pg.render(false).unwrap(), "nothing changed: no redraw");
    assert_eq!(pg.raster_builds(), 1.0);
    // The goal of simulation 1 is at (7.0, 4.6): a typed hit there, then a drag.
    let at = |pg: &Playground, x: f64, y: f64| -> (f64, f64) {
        let p = js_sys::Array::from(&pg.to_screen(x, y).unwrap());
        (p.get(0).as_f64().unwrap(), p.get(1).as_f64().unwrap())
    };
    let (gx, gy) = at(&pg, 7.0, 4.6);
    let hit = pg.hit_test(gx, gy).unwrap();
    assert_eq!(get(&hit, "kind").as_string().as_deref(), Some("goal"));
    assert_eq!(get(&hit, "robot").as_f64(), Some(0.0));
    let (tx, ty) = at(&pg, 6.5, 4.0);
    let map_version = pg.map_version();
    pg.begin_stroke();
    pg.drag_handle(hit, tx, ty).unwrap();
    pg.end_stroke();
    let info = pg.scene_info().unwrap();
    let goal = js_sys::Array::from(&get(&js_sys::Array::from(&get(&info, "robots")).get(0), "goal"));
    assert!((goal.get(0).as_f64().unwrap() - 6.5).abs() < 0.05, "goal moved");
    assert!(pg.render(false).unwrap());
    assert_eq!(pg.map_version(), map_version);
    assert_eq!(pg.raster_builds(), 1.0, "a goal drag does not rebuild the raster");
    pg.paint(s("known"), 2.0, 4.0, 1.0, true).unwrap();
    assert!(pg.render(false).unwrap());
    assert_eq!(pg.raster_builds(), 2.0, "a paint does");
    // Off the map, NaN: nothing hit, no panic; a bad drag is an error.
    assert!(pg.hit_test(-1.0e9, 1.0e9).unwrap().is_null());
    assert!(pg.hit_test(f64::NAN, 0.0).unwrap().is_null());
    let bad = obj(r#"{"kind": "goal", "robot": 9}"#);
    assert!(message(pg.drag_handle(bad, 10.0, 10.0).unwrap_err()).contains("no such robot"));
    // Selection crosses as a typed value and is dropped when its robot goes.
    pg.select(obj(r#"{"kind": "robot", "index": 0}"#)).unwrap();
    let sel = pg.selection().unwrap();
    assert_eq!(get(&sel, "kind").as_string().as_deref(), Some("robot"));
    assert_eq!(get(&sel, "controller").as_string().as_deref(), Some("adaptive"));
    let bad = obj(r#"{"kind": "robot", "index": 4}"#);
    assert!(message(pg.select(bad).unwrap_err()).contains("no robot 4"));
    // Zoom and pan move the view; bad input is ignored.
    let before = at(&pg, 1.0, 1.0);
    pg.zoom_at(400.0, 300.0, f64::NAN);
    pg.pan_by(f64::INFINITY, 0.0);
    assert_eq!(at(&pg, 1.0, 1.0), before);
    pg.zoom_at(400.0, 300.0, 2.0);
    assert_ne!(at(&pg, 1.0, 1.0), before);
    assert!(pg.render(false).unwrap());
}

#[wasm_bindgen_test]
fn beyond_the_paper_switches_as_one_undoable_edit() {
    let table: Vec<ParamRow> = serde_wasm_bindgen::from_value(param_table().unwrap()).unwrap();
    let remedies: Vec<&ParamRow> = table.iter().filter(|p| p.group == "beyond_paper").collect();
    assert_eq!(remedies.len(), 26);
    for p in &remedies {
        let off = p.off.unwrap_or_else(|| panic!("{}: an off value", p.name));
        assert!(!p.note.is_empty() && off >= p.min && off <= p.max, "{}: note and off value", p.name);
    }
    assert!(table.iter().filter(|p| p.group != "beyond_paper").all(|p| p.off.is_none() && p.note.is_empty()));

    let mut pg = Playground::new().unwrap();
    assert_ne!(pg.beyond_paper(), Some(true), "the paper's presets switch remedies off");
    pg.load_preset("corridor").unwrap();
    assert_eq!(pg.beyond_paper(), Some(true));
    let undo0 = pg.undo_len();
    pg.step(50);
    pg.set_beyond_paper(false).unwrap();
    assert_eq!(pg.time(), 0.0, "the run restarts");
    assert_eq!(pg.beyond_paper(), Some(false));
    assert_eq!(pg.undo_len(), undo0 + 1, "one edit");
    for p in &remedies {
        assert_eq!(pg.param(&p.name), p.off, "{} is off", p.name);
    }
    assert_eq!(pg.param("stiffness"), Some(3.0), "the paper's own parameters stay");
    pg.step(1000);
    let off = pg.poses();
    assert!(pg.undo());
    assert_eq!(pg.beyond_paper(), Some(true));
    pg.step(1000);
    let on = pg.poses();
    assert_ne!(on, off, "the remedies change the run");
    assert!(pg.redo());
    assert_eq!(pg.beyond_paper(), Some(false));
    pg.step(1000);
    assert_eq!(pg.poses(), off, "redo gives the same run again");
    // One remedy set by hand: mixed (undefined in JavaScript); the switch puts all back.
    pg.set_param("stall_time", 2.0).unwrap();
    assert_eq!(pg.beyond_paper(), None);
    pg.set_beyond_paper(true).unwrap();
    assert_eq!(pg.beyond_paper(), Some(true));
    assert_eq!(pg.param("stall_time"), Some(6.0));
    assert!(pg.undo());
    assert_eq!(pg.beyond_paper(), None);
}

/// tests/arrive.rs `blocked_way`: a room round a known island, the short way closed by an unknown box.
fn blocked_way(stall_time: f64) -> String {
    let (w, h) = (160, 80);
    let rows: Vec<String> = (0..h)
        .map(|r| {
            let mut row: String =
                (0..w).map(|c| if r == 0 || r == h - 1 || c == 0 || c == w - 1 { '#' } else { '.' }).collect();
            if (24..56).contains(&r) {
                row.replace_range(40..120, &"#".repeat(80));
            }
            format!("\"{row}\"")
        })
        .collect();
    format!(
        r#"{{"version":1,"name":"blocked-way","map":{{"resolution":0.05,"rows":[{}]}},
        "robots":[{{"start":[1.0,0.65,0.0],"goal":[7.0,0.65],"controller":"adaptive"}}],
        "unknown_obstacles":[{{"box":[3.9,0.05,4.1,1.2]}}],"params":{{"stall_time":{stall_time}}},
        "sim":{{"dt":0.02,"duration_s":150,"seed":1}}}}"#,
        rows.join(",")
    )
}

#[wasm_bindgen_test]
fn a_stall_shows_in_the_selection_and_the_stalled_robots() {
    let mut pg = Playground::new().unwrap();
    pg.load_json(&blocked_way(6.0)).unwrap();
    pg.select(obj(r#"{"kind": "robot", "index": 0}"#)).unwrap();
    let sel = pg.selection().unwrap();
    assert_eq!(get(&sel, "stalls").as_f64(), Some(0.0));
    assert_eq!(get(&sel, "stalled").as_bool(), Some(false));
    let mut steps = 0;
    while pg.stalled_robots().is_empty() && !pg.finished() {
        pg.step(1);
        steps += 1;
    }
    assert_eq!(pg.stalled_robots(), vec![0], "stalled after {steps} steps");
    // Marked while it waits (from half the stall time), before the replan.
    let sel = pg.selection().unwrap();
    assert_eq!(get(&sel, "stalled").as_bool(), Some(true));
    assert_eq!(get(&sel, "stalls").as_f64(), Some(0.0));
    while get(&pg.selection().unwrap(), "stalls").as_f64() == Some(0.0) && !pg.finished() {
        pg.step(1);
    }
    let sel = pg.selection().unwrap();
    assert_eq!(get(&sel, "stalled").as_bool(), Some(true), "still marked at the replan");
    assert_eq!(get(&sel, "stalls").as_f64(), Some(1.0));
    assert_eq!(get(&sel, "replans").as_f64(), Some(1.0));
    pg.step(10_000);
    assert!(pg.finished() && pg.stalled_robots().is_empty());
    assert_eq!(get(&pg.selection().unwrap(), "stalled").as_bool(), Some(false));
    assert_eq!(pg.stall_rings_drawn(), 0.0, "no canvas, nothing drawn");
}

#[wasm_bindgen_test]
fn the_defaults_versions_cross_and_an_up_to_date_scene_has_nothing_to_upgrade() {
    use avi_playground::sim::defaults::CURRENT_DEFAULTS;
    let mut pg = Playground::new().unwrap();
    let d = pg.defaults_versions().unwrap();
    // The presets record no version: version 1.
    assert_eq!(get(&d, "scene").as_f64(), Some(1.0));
    assert_eq!(get(&d, "current").as_f64(), Some(f64::from(CURRENT_DEFAULTS)));
    let changes = js_sys::Array::from(&get(&d, "changes"));
    assert_eq!(changes.length(), CURRENT_DEFAULTS - 1, "a line per version after the scene's");
    let undo = pg.undo_len();
    let upgraded = pg.upgrade_defaults().unwrap();
    assert_eq!(upgraded, CURRENT_DEFAULTS > 1);
    assert_eq!(get(&pg.defaults_versions().unwrap(), "scene").as_f64(), Some(f64::from(CURRENT_DEFAULTS)));
    assert_eq!(pg.undo_len(), undo + usize::from(upgraded));
}

#[wasm_bindgen_test]
fn the_defaults_a_scene_shows_are_those_of_its_version() {
    let mut pg = Playground::new().unwrap();
    // The default preset is of version 1, without the layer beyond the paper (the page test
    // checks a version-2 scene, where the fade's default is 0.02).
    let fade = |d: &JsValue| get(d, "goal_fade_still_robots").as_f64();
    assert_eq!(fade(&pg.scene_param_defaults().unwrap()), Some(0.0));
    assert_eq!(fade(&param_defaults().unwrap()), Some(0.1), "this build's (version 5)");
    pg.upgrade_defaults().unwrap();
    assert_eq!(fade(&pg.scene_param_defaults().unwrap()), Some(0.1));
}

#[wasm_bindgen_test]
fn the_ui_state_is_the_handle_s_own() {
    let mut pg = Playground::new().unwrap();
    assert_eq!(pg.tool(), "select");
    pg.set_tool(s("erase")).unwrap();
    assert_eq!(pg.tool(), "erase");
    assert!(pg.set_tool(s("spray")).is_err());
    assert_eq!(pg.tool(), "erase", "a bad tool changes nothing");
    pg.set_brush(5.0);
    assert_eq!(pg.brush(), 5.0);
    assert_eq!(pg.focus_robot(), Some(0), "robot 0 while nothing is selected");
    let legend = pg.legend().unwrap();
    assert!(js_sys::Array::from(&legend).length() >= 10);
}

#[wasm_bindgen_test]
fn a_lesson_opens_a_step_records_a_finished_run_once_and_refuses_bad_commands() {
    let mut pg = Playground::new().unwrap();
    let catalog = avi_playground::web::lessons::lesson_catalog().unwrap();
    assert_eq!(js_sys::Array::from(&get(&catalog, "lessons")).length(), 2);
    assert!(avi_playground::web::lessons::is_lesson_link("#lesson=paper&step=3"));
    let reply = pg.lesson(obj(r#"{"op": "open", "name": "paper", "step": 2}"#)).unwrap();
    let bar = get(&reply, "bar");
    assert_eq!(get(&bar, "step").as_f64(), Some(2.0));
    assert_eq!(get(&bar, "check_state").as_string().as_deref(), Some("pending"));
    assert_eq!(get(&bar, "link").as_string().as_deref(), Some("lesson=paper&step=3"));
    assert_eq!(pg.undo_len(), 1, "the step's scene is loaded, undoably");
    assert!(pg.lesson_record().unwrap().is_null(), "not finished");
    pg.set_param("security_zone", 0.5).unwrap();
    pg.step(u32::MAX);
    let bar = pg.lesson_record().unwrap();
    assert_eq!(get(&bar, "check_state").as_string().as_deref(), Some("passed"));
    assert_eq!(get(&get(&bar, "task"), "runs").as_f64(), Some(1.0));
    assert!(pg.lesson_record().unwrap().is_null(), "recorded once");
    let json = pg.to_json();
    let e = message(pg.lesson(obj(r#"{"op": "fly"}"#)).unwrap_err());
    assert!(e.starts_with("lesson command: unknown variant `fly`"), "{e}");
    let e = message(pg.lesson(obj(r#"{"op": "open_link", "fragment": "lesson=paper&step=99"}"#)).unwrap_err());
    assert_eq!(e, "step 99: the lesson has steps 1 to 8");
    assert_eq!(pg.to_json(), json, "nothing changed");
    assert!(get(&pg.lesson(obj(r#"{"op": "close"}"#)).unwrap(), "bar").is_null());
}
