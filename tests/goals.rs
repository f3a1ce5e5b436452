//! Goals next to obstacles (beyond the paper, `goal_repulsion_radius`): with
//! the fade of Ge and Cui alone the robot reaches a goal close to a wall or a
//! pillar, and with all the defaults too; with the paper's law it stops
//! short, as the goal warning says.
mod common;

use avi_playground::formats::scenario::Scenario;
use avi_playground::sim::world::World;

/// A 6 m x 3 m walled room; the robot starts 1 m from the left wall and
/// drives head-on towards a goal `gap` metres from the right wall's face
/// (or, with `pillar`, from the face of a 0.3 m pillar in the middle).
/// `fade` is the goal-repulsion radius; every other remedy beyond the paper
/// is off, unless `fade` is None (the defaults).
fn scene(gap: f64, pillar: bool, controller: &str, fade: Option<f64>) -> Scenario {
    let mut rows = common::room(120, 60);
    let face = if pillar {
        // Pillar cells 80..86 (x = 4.0-4.3 m), rows 27..33 (y = 1.35-1.65 m).
        for row in rows.iter_mut().take(33).skip(27) {
            row.replace_range(80..86, "######");
        }
        4.0
    } else {
        5.95
    };
    let rows: Vec<&str> = rows.iter().map(String::as_str).collect();
    let robots = format!(r#"[{{"start":[1.0,1.5,0.0],"goal":[{},1.5],"controller":"{controller}"}}]"#, face - gap);
    let params = match fade {
        Some(f) => format!(
            r#"{{"goal_repulsion_radius":{f},"known_wall_zone":0,"stall_time":0,"gain_leakage":0,"repulsion_filter_time":0,"keep_right_gain":0.5}}"#
        ),
        None => "{}".to_string(),
    };
    let extra = format!(r#","params":{params},"sim":{{"dt":0.02,"duration_s":90,"seed":1}}"#);
    common::inline(&rows, &robots, &extra)
}

fn outcome(sc: &Scenario) -> (bool, f64, f64, Vec<(usize, String)>) {
    let w = common::run(sc);
    let r = &w.reports()[0];
    let short = w.robots[0].pose.position.distance(w.robots[0].goal);
    (r.reached_goal, short, r.min_clearance_m, World::new(&sc.world_spec()).goal_warnings())
}

const CONTROLLERS: [&str; 3] = ["conventional", "adaptive", "goal_attracted"];

#[test]
fn a_goal_close_to_a_wall_is_reached_without_contact() {
    for (c, fade) in CONTROLLERS.iter().flat_map(|c| [(*c, Some(1.5)), (*c, None)]) {
        for gap in [0.25, 0.3] {
            let (reached, short, clearance, warnings) = outcome(&scene(gap, false, c, fade));
            assert!(reached && short < 0.1, "{c} {fade:?}, wall {gap} m beyond the goal: {short} m short");
            assert!(clearance > 0.1, "{c}: clearance {clearance}");
            assert!(warnings.is_empty(), "{c}: reachable, so no warning: {warnings:?}");
        }
    }
}

#[test]
fn a_goal_close_to_a_pillar_is_reached_without_contact() {
    for (c, fade) in CONTROLLERS.iter().flat_map(|c| [(*c, Some(1.5)), (*c, None)]) {
        let (reached, short, clearance, _) = outcome(&scene(0.25, true, c, fade));
        assert!(reached && short < 0.1, "{c} {fade:?}, pillar face 0.25 m beyond the goal: {short} m short");
        assert!(clearance > 0.1, "{c}: clearance {clearance}");
    }
}

#[test]
fn the_paper_law_stops_short_of_such_goals_and_warns() {
    for c in CONTROLLERS {
        for (gap, pillar) in [(0.3, false), (0.5, false), (0.25, true)] {
            let (reached, short, _, warnings) = outcome(&scene(gap, pillar, c, Some(0.0)));
            assert!(!reached && short > 0.15, "{c}, gap {gap}, pillar {pillar}: {short} m short");
            assert_eq!(warnings.len(), 1, "{c}: {warnings:?}");
        }
    }
}

#[test]
fn the_warning_estimates_the_paper_law_stop_in_front_of_a_wall() {
    // The static balance of the scan's rays against the spring, against
    // the conventional run: within 5 cm, from 0.25 to 0.7 m.
    for gap in [0.25, 0.3, 0.5, 0.7] {
        let sc = scene(gap, false, "conventional", Some(0.0));
        let (_, short, _, warnings) = outcome(&sc);
        let said: f64 = warnings[0].1.split("about ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
        assert!((said - short).abs() < 0.05, "gap {gap}: warned {said}, stopped {short} short");
    }
}
