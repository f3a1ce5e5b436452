//! The scene in words (`World::describe`), which the page reads out in a
//! live region: where each robot is going and what pushes or holds it.

use avi_playground::formats::presets;
use avi_playground::sim::world::World;

fn world(preset: &str) -> (World, f64) {
    let sc = presets::load(preset).unwrap();
    (World::new(&sc.world_spec()), sc.file.sim.dt)
}

#[test]
fn paper_sim1_in_words_from_start_to_goal() {
    let (mut w, dt) = world("paper-sim1");
    w.step(dt);
    let first = w.describe(8);
    assert!(
        first.starts_with(
            "At 0.0 s, 0 of 1 robot at its goal. Robot 0 (adaptive) is 6.9 m from its goal, following its path"
        ),
        "{first}"
    );
    // Round the box: the description names it and its side.
    let mut seen = None;
    while w.time() < 120.0 && !w.robots[0].reached {
        w.step(dt);
        let d = w.describe_robot(0);
        if d.contains("going round an unknown obstacle") {
            seen.get_or_insert(d);
        }
    }
    let seen = seen.expect("the box is named while it is inside the security zone");
    assert!(seen.contains(" on its left") || seen.contains(" on its right") || seen.contains(" ahead"), "{seen}");
    assert_eq!(w.describe_robot(0), "Robot 0 (adaptive) is at its goal.");
    assert!(w.describe(8).contains("1 of 1 robot at its goal"));
    assert_eq!(w.describe_robot(5), "There is no robot 5.");
}

#[test]
fn a_crowd_is_described_up_to_a_number_of_robots() {
    let (mut w, dt) = world("circle-swap-16");
    w.step(dt);
    let d = w.describe(3);
    assert!(d.starts_with("At 0.0 s, 0 of 16 robots at their goal. Robot 0 "), "{d}");
    assert!(d.contains("Robot 2 ") && !d.contains("Robot 3 "), "{d}");
    assert!(d.ends_with("13 more robots are not described."), "{d}");
}

#[test]
fn compare_mode_names_both_runs() {
    let (a, _) = world("paper-sim1");
    let (b, _) = world("paper-sim1");
    let d = avi_playground::sim::world::describe_runs(&a, Some((&b, ["adaptive", "conventional"])));
    assert!(d.starts_with("Run 1, adaptive: At 0.0 s, 0 of 1 robot at its goal."), "{d}");
    assert!(d.contains(" Run 2, conventional: At 0.0 s"), "{d}");
    assert_eq!(avi_playground::sim::world::describe_runs(&a, None), a.describe(8));
}
