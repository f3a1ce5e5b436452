//! Compare mode: the scene's `compare` setting (parsed, refused with a
//! message when bad, carried by links and exports) and its two runs, stepped
//! in lockstep, each equal bit for bit to the single run of its controller.

mod common;

use avi_playground::formats::scenario::{CompareLayout, CompareSpec, NoFiles, Scenario};
use avi_playground::formats::share;
use avi_playground::sim::controller::ControllerKind::{self, *};
use avi_playground::sim::timeline::Timeline;
use avi_playground::sim::world::World;
use common::preset;

fn state(w: &World) -> String {
    format!("{w:?}")
}

/// The single run of `sc` with every robot under `kind`, `steps` steps at most (as the page and runner stop).
fn single(sc: &Scenario, kind: ControllerKind, steps: u64) -> World {
    let one = sc.with_controller(kind);
    let mut w = World::new(&one.world_spec());
    let (dt, d) = (one.file.sim.dt, one.file.sim.duration_s);
    for _ in 0..steps {
        if w.finished(dt, d) {
            break;
        }
        w.step(dt);
    }
    w
}

fn check_pair(mut sc: Scenario, pair: [ControllerKind; 2], seconds: f64) {
    sc.file.compare = Some(CompareSpec { controllers: pair, layout: CompareLayout::Overlay });
    sc.validate().unwrap();
    // As the page builds them: the scene's world, every controller replaced.
    let (mut wa, mut wb) =
        (World::new(&sc.world_spec()).with_controller(pair[0]), World::new(&sc.world_spec()).with_controller(pair[1]));
    assert!(wa.robots.iter().all(|r| r.controller == pair[0]) && wb.robots.iter().all(|r| r.controller == pair[1]));
    let (dt, d) = (sc.file.sim.dt, sc.file.sim.duration_s);
    let mut t = Timeline::new(&mut [&mut wa, &mut wb], dt, d);
    let mut done = 0;
    for chunk in [1, 49, 350, (seconds / dt) as u64] {
        done += t.step(&mut [&mut wa, &mut wb], chunk);
        for (w, k) in [(&wa, pair[0]), (&wb, pair[1])] {
            assert!(
                state(w) == state(&single(&sc, k, done)),
                "{}: the {} run of the pair differs from its single run after {done} steps",
                sc.file.name,
                k.name()
            );
        }
    }
    // Scrubbing both back: each again equals its single run there.
    t.seek(&mut [&mut wa, &mut wb], done / 3);
    assert!(state(&wa) == state(&single(&sc, pair[0], done / 3)));
    assert!(state(&wb) == state(&single(&sc, pair[1], done / 3)));
}

#[test]
fn each_run_of_a_pair_equals_its_single_run_bit_for_bit() {
    check_pair(preset("paper-sim2"), [Conventional, Adaptive], 40.0);
    check_pair(preset("paper-multi"), [Adaptive, Conventional], 40.0);
    check_pair(preset("arena"), [GoalAttracted, Adaptive], 30.0);
    let mut noisy = preset("circle-swap");
    noisy.file.params.sensing.range_noise_std = 0.02;
    check_pair(noisy, [Conventional, Adaptive], 30.0);
}

#[test]
fn a_pair_keeps_stepping_until_both_runs_are_over() {
    // One run may finish first; it waits, as its single run stops, while the other goes on.
    let mut sc = preset("paper-sim1");
    sc.file.sim.duration_s = 100.0;
    let (mut wa, mut wb) = (
        World::new(&sc.world_spec()).with_controller(Conventional),
        World::new(&sc.world_spec()).with_controller(Adaptive),
    );
    let (dt, d) = (sc.file.sim.dt, sc.file.sim.duration_s);
    let mut t = Timeline::new(&mut [&mut wa, &mut wb], dt, d);
    t.step(&mut [&mut wa, &mut wb], u64::MAX);
    assert!(wa.finished(dt, d) && wb.finished(dt, d));
    assert_eq!(t.at(), wa.steps().max(wb.steps()));
    assert!(state(&wa) == state(&single(&sc, Conventional, u64::MAX)));
    assert!(state(&wb) == state(&single(&sc, Adaptive, u64::MAX)));
}

const ROBOT: &str = r#"[{"start":[0.5,0.2,0],"goal":[1.5,0.2]}]"#;

fn scene(extra: &str) -> Result<Scenario, String> {
    let text = format!(
        r#"{{"version":1,"name":"t","map":{{"resolution":0.1,"rows":["....................","....................","....................","...................."]}},"robots":{ROBOT}{extra}}}"#
    );
    Scenario::from_json(&text, &NoFiles).map_err(String::from)
}

#[test]
fn the_compare_setting_parses_and_bad_values_are_named() {
    let sc = scene(r#","compare":{"controllers":["conventional","adaptive"],"layout":"split"}"#).unwrap();
    assert_eq!(
        sc.file.compare,
        Some(CompareSpec { controllers: [Conventional, Adaptive], layout: CompareLayout::Split })
    );
    // The layout defaults to overlay; absent, compare is off.
    let sc = scene(r#","compare":{"controllers":["adaptive","goal_attracted"]}"#).unwrap();
    assert_eq!(sc.file.compare.unwrap().layout, CompareLayout::Overlay);
    assert_eq!(scene("").unwrap().file.compare, None);
    let bad = |extra: &str| scene(extra).unwrap_err();
    let e = bad(r#","compare":{"controllers":["conventional","fuzzy"]}"#);
    assert!(e.starts_with("compare.controllers[1]: unknown variant `fuzzy`"), "{e}");
    let e = bad(r#","compare":{"controllers":["conventional"]}"#);
    assert!(e.starts_with("compare.controllers: invalid length 1, expected an array of length 2"), "{e}");
    let e = bad(r#","compare":{"controllers":["adaptive","adaptive","conventional"]}"#);
    assert!(e.contains("compare.controllers"), "{e}");
    let e = bad(r#","compare":{"controllers":["conventional","adaptive"],"layout":"mosaic"}"#);
    assert!(e.starts_with("compare.layout: unknown variant `mosaic`"), "{e}");
    let e = bad(r#","compare":{"controllers":["adaptive","adaptive"]}"#);
    assert_eq!(e, "compare.controllers: both are adaptive; compare needs two different controllers");
    let e = bad(r#","compare":{"controllers":["conventional","adaptive"],"colour":"red"}"#);
    assert!(e.starts_with("compare.colour: unknown field `colour`, expected `controllers` or `layout`"), "{e}");
    let e = bad(r#","compare":"on""#);
    assert!(e.starts_with("compare: invalid type: string \"on\""), "{e}");
}

#[test]
fn links_and_exports_carry_the_compare_setting() {
    for spec in [
        None,
        Some(CompareSpec { controllers: [Conventional, Adaptive], layout: CompareLayout::Overlay }),
        Some(CompareSpec { controllers: [GoalAttracted, Conventional], layout: CompareLayout::Split }),
    ] {
        let mut sc = share::normalized(preset("paper-sim2"));
        sc.file.compare = spec;
        let back = share::decode(&share::encode(&sc)).unwrap();
        assert_eq!(back.file.compare, spec);
        assert_eq!(share::normalized(back), sc);
        let json = sc.to_json();
        assert_eq!(json.contains("\"compare\""), spec.is_some());
        assert_eq!(share::from_json(&json).unwrap().file.compare, spec);
    }
}

#[test]
fn a_single_run_of_a_compare_scene_has_compare_off() {
    let sc = scene(r#","compare":{"controllers":["conventional","adaptive"]}"#).unwrap();
    let one = sc.with_controller(Conventional);
    assert_eq!(one.file.compare, None);
    assert!(one.file.robots.iter().all(|r| r.controller == Conventional));
}
