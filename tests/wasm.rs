//! The exported wasm API, in headless Chromium (`wasm-pack test --headless --chrome`).
#![cfg(target_arch = "wasm32")]

use avi_playground::web::handle::{param_table, preset_names, Playground, ROBOT_STRIDE};
use wasm_bindgen::JsValue;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

fn message(e: JsValue) -> String {
    js_sys::Error::from(e).message().into()
}

#[wasm_bindgen_test]
fn opens_the_default_preset_and_steps() {
    let mut pg = Playground::new().unwrap();
    assert_eq!(pg.robot_count(), 1);
    let start = pg.robots().to_vec();
    assert_eq!(start.len(), ROBOT_STRIDE);
    let t = pg.step(100);
    assert!((t - 2.0).abs() < 1e-9, "{t}");
    let now = pg.robots().to_vec();
    assert_ne!(now[..2], start[..2], "the robot moved");
    assert_eq!(pg.scans().length() as usize, pg.ray_angles().len());
    assert!(pg.path(0).len() >= 4);
    assert_eq!(pg.map_layers().len(), pg.map_width() * pg.map_height());
    assert_eq!(pg.telemetry_len(0), 100);
    assert_eq!(pg.track(0, 90).len(), 20);
    assert!(pg.telemetry_csv().starts_with("robot,t,x"));
    assert!(pg.reports_json().contains("\"controller\":\"adaptive\""));
}

#[wasm_bindgen_test]
fn every_preset_loads() {
    let names: Vec<String> = serde_json::from_str(&preset_names()).unwrap();
    assert_eq!(names.len(), 6);
    let mut pg = Playground::new().unwrap();
    for n in names {
        pg.load_preset(&n).unwrap();
        pg.step(5);
    }
    let table: serde_json::Value = serde_json::from_str(&param_table()).unwrap();
    assert!(table.as_array().unwrap().iter().any(|p| p["name"] == "adaptation_rate"));
}

#[wasm_bindgen_test]
fn editing_resets_the_run_and_changes_the_plan() {
    let mut pg = Playground::new().unwrap();
    pg.step(50);
    let before = pg.path(0);
    let k = (before.len() / 2) & !1;
    let (x, y) = (before[k], before[k + 1]);
    assert!(pg.paint("known", x, y, 3.0, true).unwrap() > 0);
    assert_eq!(pg.time(), 0.0);
    assert_ne!(pg.path(0), before);
    assert!(pg.undo());
    assert_eq!(pg.path(0), before);
    assert!(pg.redo());
    // In a stroke the world catches up once, at sync or end_stroke.
    let planned = pg.path(0);
    pg.begin_stroke();
    assert!(pg.paint("known", x + 0.5, y, 2.0, true).unwrap() > 0);
    assert_eq!(pg.path(0), planned, "not rebuilt mid-stroke");
    assert!(pg.sync());
    assert!(!pg.sync());
    pg.end_stroke();
    let i = pg.add_robot(1.0, 1.0, 0.0, 2.0, 1.0, "conventional").unwrap();
    assert_eq!(i, 1);
    pg.set_controller(-1.0, "goal_attracted").unwrap();
    assert_eq!(pg.robots().to_vec()[ROBOT_STRIDE + 18], 2.0);
    let d = pg.add_dynamic(3.0, 1.0, 0.2, 0.1, "loop").unwrap();
    pg.add_waypoint(d as f64, 3.0, 3.0).unwrap();
    assert_eq!(pg.dynamic().length(), 3 * (d as u32 + 1));
}

#[wasm_bindgen_test]
fn errors_are_readable_and_change_nothing() {
    let mut pg = Playground::new().unwrap();
    let json = pg.to_json();
    assert!(message(pg.load_json("{not json").unwrap_err()).contains("not a valid scene"));
    assert!(message(pg.load_link("v1.@@").unwrap_err()).contains("not base64url"));
    assert!(message(pg.set_param("stiffness", -1.0).unwrap_err()).contains("params.stiffness"));
    assert!(message(pg.set_controller(0.0, "fast").unwrap_err()).contains("unknown controller"));
    assert!(message(pg.set_robot_goal(0.0, 99.0, 0.5).unwrap_err()).contains("off the map"));
    assert!(message(pg.remove_robot(0.0).unwrap_err()).contains("at least one robot"));
    // NaN, negative or fractional indices are refused, not read as robot 0.
    for bad in [f64::NAN, -1.0, 0.5, 1e12] {
        assert!(message(pg.remove_robot(bad).unwrap_err()).contains("whole number"));
        assert!(message(pg.set_robot_goal(bad, 1.0, 1.0).unwrap_err()).contains("whole number"));
    }
    assert!(message(pg.paint("known", 1.0, 1.0, f64::INFINITY, true).unwrap_err()).contains("brush radius"));
    assert!(pg.check_param("stiffness", 5.0).is_ok());
    assert_eq!(pg.to_json(), json);
    assert_eq!(pg.undo_len(), 0);
}

#[wasm_bindgen_test]
fn a_link_round_trip_gives_the_same_scene_and_run() {
    let mut a = Playground::new().unwrap();
    a.load_preset("paper-multi").unwrap();
    a.paint("unknown", 4.0, 4.0, 2.0, true).unwrap();
    let link = a.link();
    assert!(link.starts_with("v1.") && link.len() < 2000, "{}", link.len());
    let mut b = Playground::new().unwrap();
    b.load_link(&format!("http://127.0.0.1:8000/#{link}")).unwrap();
    assert_eq!(b.to_json(), a.to_json());
    a.step(400);
    b.step(400);
    assert_eq!(a.robots().to_vec(), b.robots().to_vec());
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
    let summary: serde_json::Value =
        serde_json::from_str(&pg.load_ros_map(yaml, "room.yaml", &pgm, false).unwrap()).unwrap();
    assert_eq!(summary["occupied"], 2 * (w + h) - 4);
    assert_eq!((pg.map_width(), pg.map_height()), (w, h));
    assert_eq!(pg.origin_x(), -1.0);
    assert!(pg.path(0).len() >= 4, "the robot has a path on the new map");
    let e = message(pg.load_ros_map(yaml, "room.yaml", &pgm[..40], false).unwrap_err());
    assert!(e.contains("room.pgm"), "{e}");
}
