//! Scene links: round trips, size of a typical scene, corrupt links.

use avi_playground::edit::editor::{Editor, Layer};
use avi_playground::formats::scenario::{
    DynamicSpec, MapSpec, RobotSpec, Scenario, ScenarioFile, SimSpec, UnknownObstacle,
};
use avi_playground::formats::{presets, share};
use avi_playground::sim::controller::ControllerKind;
use avi_playground::sim::grid::Grid;
use avi_playground::sim::obstacles::MotionMode;
use avi_playground::sim::world::World;
use glam::DVec2;

/// 200x200 cells (10 m at 5 cm), border and three walls, two unknown boxes,
/// four robots, two dynamic obstacles, two changed parameters, a painted blob.
fn typical_scene() -> Scenario {
    let mut g = Grid::new(200, 200, 0.05, DVec2::ZERO).unwrap();
    for i in 0..200 {
        for (x, y) in [(i, 0), (i, 199), (0, i), (199, i)] {
            g.set(x, y, true);
        }
    }
    g.fill_box(3.0, 0.0, 3.3, 6.0);
    g.fill_box(6.5, 4.0, 6.8, 10.0);
    g.fill_box(1.0, 8.0, 5.0, 8.3);
    let robots = [
        ([1.0, 1.0, 0.0], [9.0, 9.0]),
        ([9.0, 1.0, 1.57], [1.0, 9.0]),
        ([5.0, 2.0, 0.5], [5.0, 9.5]),
        ([1.5, 5.0, -0.7], [8.5, 2.5]),
    ]
    .iter()
    .map(|&(start, goal)| RobotSpec { start, goal, controller: ControllerKind::Adaptive })
    .collect();
    let dyn_obs = vec![
        DynamicSpec {
            radius: 0.2,
            speed: 0.15,
            mode: MotionMode::PingPong,
            start_delay_s: 1.0,
            waypoints: vec![[4.5, 1.0], [4.5, 7.0]],
        },
        DynamicSpec {
            radius: 0.25,
            speed: 0.1,
            mode: MotionMode::Loop,
            start_delay_s: 0.0,
            waypoints: vec![[7.5, 1.0], [9.0, 1.0], [9.0, 3.0], [7.5, 3.0]],
        },
    ];
    let mut params = avi_playground::sim::params::Params::default();
    (params.conventional.stiffness, params.adaptive.adaptation_rate) = (4.0, 0.8);
    let file = ScenarioFile {
        version: 1,
        defaults: avi_playground::sim::defaults::CURRENT_DEFAULTS,
        name: "typical".into(),
        description: "A 10 m room with three walls.".into(),
        map: MapSpec::default(),
        unknown_obstacles: vec![
            UnknownObstacle { bbox: [2.0, 2.0, 2.4, 2.6] },
            UnknownObstacle { bbox: [7.0, 6.0, 7.5, 6.4] },
        ],
        dynamic_obstacles: dyn_obs,
        robots,
        params,
        sim: SimSpec { dt: 0.02, duration_s: 120.0, seed: 7 },
        compare: None,
    };
    let sc = share::normalized(Scenario { file, known: g });
    sc.validate().unwrap();
    let mut ed = Editor::new(sc);
    ed.paint(Layer::Known, 5.0, 5.0, 3.0, true).unwrap();
    ed.paint(Layer::Unknown, 8.0, 8.0, 2.0, true).unwrap();
    ed.scenario().clone()
}

#[test]
fn typical_scene_link_is_under_2000_chars() {
    let sc = typical_scene();
    let link = share::encode(&sc);
    eprintln!("typical scene link: {} characters", link.len());
    assert!(link.len() < 2000, "link is {} chars", link.len());
    assert!(link.starts_with("v1."));
    assert!(link.bytes().all(|c| c.is_ascii_alphanumeric() || b".-_".contains(&c)), "not URL-safe: {link}");
}

#[test]
fn link_round_trip_gives_an_equal_scene() {
    let sc = typical_scene();
    let back = share::decode(&share::encode(&sc)).unwrap();
    assert_eq!(back, sc);
}

#[test]
fn link_round_trip_gives_the_same_run() {
    let sc = typical_scene();
    let back = share::decode(&format!("http://127.0.0.1:8000/#{}", share::encode(&sc))).unwrap();
    let (mut a, mut b) = (World::new(&sc.world_spec()), World::new(&back.world_spec()));
    for _ in 0..500 {
        a.step(sc.file.sim.dt);
        b.step(back.file.sim.dt);
    }
    for (ra, rb) in a.robots.iter().zip(&b.robots) {
        assert_eq!(ra.pose, rb.pose);
    }
}

#[test]
fn every_preset_round_trips_through_a_link() {
    for name in presets::names() {
        let sc = presets::load(name).unwrap();
        let link = share::encode(&sc);
        assert_eq!(share::decode(&link).unwrap(), sc, "{name}");
        eprintln!("preset {name}: link of {} characters", link.len());
        assert!(link.len() < 2000, "{name}: {} chars", link.len());
    }
}

#[test]
fn exported_json_round_trips() {
    let sc = typical_scene();
    assert_eq!(share::from_json(&sc.to_json()).unwrap(), sc);
}

#[test]
fn corrupt_links_give_readable_errors() {
    let good = share::encode(&typical_scene());
    let cases = [
        ("".to_string(), "nothing after"),
        ("v9.abc".to_string(), "does not start with"),
        ("v1.@@@".to_string(), "not base64url"),
        (good[..good.len() / 2].to_string(), "damaged"),
        (format!("v1.{}", share::base64url_encode(b"hello")), "damaged"),
        (
            format!("v1.{}", share::base64url_encode(&miniz_oxide::deflate::compress_to_vec(b"{\"grid\":1}", 6))),
            "invalid",
        ),
    ];
    for (link, want) in cases {
        let e = share::decode(&link).unwrap_err();
        assert!(e.contains(want), "{link:?}: {e}");
    }
}

#[test]
fn link_with_robot_off_the_map_is_rejected() {
    let mut sc = typical_scene();
    sc.file.robots[0].start = [50.0, 1.0, 0.0];
    let e = share::decode(&share::encode(&sc)).unwrap_err();
    assert!(e.contains("robots[0].start"), "{e}");
}

#[test]
fn regression_huge_run_lengths_are_an_error_not_a_panic() {
    // `len + n` wrapped on wasm32 and the repeat then panicked with a capacity overflow.
    for n in ["4294967295", "18446744073709551615"] {
        let json = format!(r#"{{"grid":{{"w":2,"h":1,"res":0.05,"org":[0,0],"rle":"1,{n}"}}}}"#);
        let e = avi_playground::formats::share::from_link_json(&json).unwrap_err();
        assert_eq!(e.path.as_deref(), Some("grid.rle"), "{e}");
    }
}

#[test]
fn regression_padding_in_the_middle_of_a_link_is_refused() {
    let good = avi_playground::formats::share::encode(&avi_playground::formats::presets::load("paper-sim1").unwrap());
    let bad = format!("{good}=garbage");
    assert!(avi_playground::formats::share::decode(&bad).is_err());
}

#[test]
fn a_link_from_before_the_defaults_had_versions_opens_with_version_1() {
    let text = include_str!("data/link-before-defaults.txt");
    let sc = share::decode(text.trim()).unwrap();
    assert_eq!(sc.file.defaults, 1);
    let mut want = avi_playground::sim::params::Params::defaults(1).unwrap();
    (want.conventional.stiffness, want.beyond_paper.stall_time) = (4.5, 3.0);
    assert_eq!(sc.file.params, want);
    // Links and exports made now record the version.
    assert!(share::link_json(&sc).contains("\"defaults\":1"));
    assert!(sc.to_json().contains("\"defaults\": 1"));
}
