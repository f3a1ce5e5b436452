//! The metrics that see a robot that does not get on (issue 15, step 7):
//! turning in place, no progress along the path, the arrival deadline, and
//! clearance and collisions counted for every robot, parked and unplanned ones
//! included. Each on a scene the test builds. And the telemetry's CSV and
//! how thin the page keeps it.
mod common;

use avi_playground::formats::scenario::Scenario;
use avi_playground::sim::metrics::{arrival_deadline, STUCK_NO_PROGRESS_S, TURN_IN_PLACE_RATE, TURN_IN_PLACE_SPEED};
use avi_playground::sim::world::World;

const PATH_FOLLOWERS: [&str; 2] = ["conventional", "adaptive"];

/// A room of `w` x `h` m (0.05 m cells, a wall border) with `robots` and the extra fields `extra`.
fn scene(w: f64, h: f64, robots: &str, extra: &str) -> Scenario {
    let rows = common::room((w / 0.05) as usize, (h / 0.05) as usize);
    let rows: Vec<&str> = rows.iter().map(String::as_str).collect();
    common::inline(&rows, robots, extra)
}

/// The scene with every remedy beyond the paper on or off.
fn remedies(mut sc: Scenario, on: bool) -> Scenario {
    sc.file.params = sc.file.params.with_beyond_paper(on);
    sc
}

/// The longest run of telemetry rows turning in place, s (rows are a step apart).
fn spin_in_telemetry(w: &World, i: usize, dt: f64) -> f64 {
    let (mut run, mut best) = (0.0, 0.0_f64);
    for t in &w.robots[i].telemetry {
        if t.v.abs() < TURN_IN_PLACE_SPEED && t.w.abs() > TURN_IN_PLACE_RATE {
            run += dt;
            best = best.max(run);
        } else {
            run = 0.0;
        }
    }
    best
}

#[test]
fn a_robot_that_starts_facing_away_turns_in_place_and_the_stretch_is_counted() {
    for c in PATH_FOLLOWERS {
        for on in [false, true] {
            // Facing -x, its path runs +x: it turns round where it stands (it
            // never drives backwards) before it sets off.
            let robots = format!(r#"[{{"start":[1.0,1.0,3.14159],"goal":[2.5,1.0],"controller":"{c}"}}]"#);
            let sc = remedies(scene(3.5, 2.0, &robots, r#","sim":{"dt":0.02,"duration_s":60,"seed":1}"#), on);
            let w = common::run(&sc);
            let r = &w.reports()[0];
            assert!(r.reached_goal, "{c} remedies {on}: {r:?}");
            let seen = spin_in_telemetry(&w, 0, sc.file.sim.dt);
            assert!(seen > 0.3, "{c} remedies {on}: it turned in place for {seen} s");
            assert!(
                (r.turn_in_place_max_s - seen).abs() < 1e-9,
                "{c} remedies {on}: {} against {seen}",
                r.turn_in_place_max_s
            );
            assert!(!r.stuck, "{c} remedies {on}: {r:?}");
        }
    }
}

#[test]
fn a_robot_whose_way_is_walled_off_counts_no_progress_and_is_stuck() {
    for c in PATH_FOLLOWERS {
        for on in [false, true] {
            // An unknown wall right across the room: the known map has a
            // straight path, the true world no way through at all (a replan
            // finds none either).
            let robots = format!(r#"[{{"start":[1.0,1.0,0.0],"goal":[5.0,1.0],"controller":"{c}"}}]"#);
            let extra =
                r#","unknown_obstacles":[{"box":[3.0,0.0,3.2,2.0]}],"sim":{"dt":0.02,"duration_s":120,"seed":1}"#;
            let mut sc = remedies(scene(6.0, 2.0, &robots, extra), on);
            // The crossing yield takes the unknown wall's edge for a moving thing now and
            // then (docs/arrival.md) and moves the robot about: the metric is the subject here.
            sc.file.params.beyond_paper.crossing_yield = 0.0;
            let w = common::run(&sc);
            let r = &w.reports()[0];
            assert!(!r.reached_goal, "{c} remedies {on}: {r:?}");
            // It reaches the wall within about 20 s (1.5 m at up to 0.15 m/s,
            // slowed by the wall's push) and gets no further.
            assert!(r.no_progress_max_s > 80.0 && r.no_progress_max_s <= 120.0, "{c} remedies {on}: {r:?}");
            assert!(r.stuck, "{c} remedies {on}: {r:?}");
            assert!(w.robots[0].stuck(w.time()));
            // The same robot in the open room is never without progress for long.
            let open = remedies(scene(6.0, 2.0, &robots, r#","sim":{"dt":0.02,"duration_s":120,"seed":1}"#), on);
            let o = &common::run(&open).reports()[0];
            assert!(o.reached_goal && o.no_progress_max_s < 10.0 && !o.stuck, "{c} remedies {on}: {o:?}");
        }
    }
}

#[test]
fn the_arrival_deadline_is_three_times_the_first_plan_at_the_reference_speed_plus_a_minute() {
    let robots = r#"[{"start":[1.0,1.0,0.0],"goal":[5.0,1.0],"controller":"adaptive"}]"#;
    let w = common::run(&scene(6.0, 2.0, robots, r#","sim":{"dt":0.02,"duration_s":120,"seed":1}"#));
    let r = &w.reports()[0];
    let l = w.robots[0].planned.as_ref().unwrap().length();
    assert!((l - 4.0).abs() < 0.05, "a straight plan of about 4 m (through cell centres): {l}");
    assert_eq!(r.first_plan_length_m, Some(l));
    assert_eq!(r.arrival_deadline_s, Some(arrival_deadline(l)));
    assert!((arrival_deadline(l) - (3.0 * l / 0.15 + 60.0)).abs() < 1e-9);
    assert!(r.reached_goal && r.arrived_in_time, "{r:?}");
}

/// Robot 0 parks at its goal 0.3 m from its start; robot 1's goal is in the
/// top wall, so it cannot plan and stays at its start. A disc that does not
/// avoid drives through both after 15 s.
fn disc_through_parked_and_unplanned(c: &str) -> Scenario {
    let robots = format!(
        r#"[{{"start":[1.0,1.5,0.0],"goal":[1.3,1.5],"controller":"{c}"}},{{"start":[1.3,3.2,0.0],"goal":[3.5,3.98],"controller":"{c}"}}]"#
    );
    let extra = r#","dynamic_obstacles":[{"radius":0.2,"speed":0.5,"mode":"once","start_delay_s":15,"waypoints":[[1.3,0.3],[1.3,3.7]]}],"sim":{"dt":0.02,"duration_s":30,"seed":1}"#;
    // The paper's controller: a parked robot never moves again.
    remedies(scene(4.0, 4.0, &robots, extra), false)
}

#[test]
fn a_disc_that_drives_through_a_parked_robot_and_an_unplanned_one_collides_with_both() {
    for c in PATH_FOLLOWERS {
        let sc = disc_through_parked_and_unplanned(c);
        let mut w = World::new(&sc.world_spec());
        assert_eq!(w.plan_errors().len(), 1, "robot 1 cannot plan");
        assert_eq!(w.plan_errors()[0].0, 1);
        // Before the disc sets off: parked, no collision.
        while w.time() < 14.0 {
            w.step(sc.file.sim.dt);
        }
        let before = w.reports();
        assert!(before[0].reached_goal, "{c}: {:?}", before[0]);
        assert!(before.iter().all(|r| r.collisions == 0 && r.min_clearance_m > 0.0), "{c}: {before:?}");
        let parked_at = w.robots[0].pose;
        // Stepped by hand: `World::run` would stop here, every robot with a plan being at its goal.
        while w.time() < sc.file.sim.duration_s {
            w.step(sc.file.sim.dt);
        }
        let rs = w.reports();
        assert_eq!(w.robots[0].pose, parked_at, "{c}: the parked robot stayed");
        for r in &rs {
            assert_eq!(r.collisions, 1, "{c}: robot {}: {r:?}", r.id);
            assert!(r.min_clearance_m < -0.2, "{c}: robot {}: {r:?}", r.id);
        }
        // The unplanned robot never progressed: it is stuck, the parked one is not.
        assert!(rs[1].no_progress_max_s > STUCK_NO_PROGRESS_S && rs[1].stuck, "{c}: {:?}", rs[1]);
        assert!(!rs[0].stuck && rs[0].arrived_in_time, "{c}: {:?}", rs[0]);
        assert_eq!((rs[1].first_plan_length_m, rs[1].arrival_deadline_s, rs[1].arrived_in_time), (None, None, false));
    }
}

#[test]
fn the_page_thins_telemetry_for_crowds_and_long_runs_within_its_budget() {
    use avi_playground::sim::metrics::telemetry::{every, TELEMETRY_ROW_BUDGET};
    assert_eq!(every(1, 1, 6000.0), 1, "a few robots: every step");
    assert_eq!(every(0, 1, 6000.0), 1, "no robots counts as one");
    assert_eq!(every(50, 2, 6000.0), 5, "up to 100 robots: every 5th");
    assert_eq!(every(1000, 1, 6000.0), 25, "a crowd: every 25th");
    // 4 robots in two runs of 1,000,000 steps: 8,000,000 samples, within the budget at every 8th.
    assert_eq!(every(4, 2, 1.0e6), 8);
    for (n, runs, steps) in [(4, 2, 1.0e6), (16, 1, 90_000.0), (300, 2, 2.0e5)] {
        let rows = steps * n as f64 * runs as f64 / f64::from(every(n, runs, steps));
        assert!(rows <= TELEMETRY_ROW_BUDGET, "{n} robots, {runs} runs, {steps} steps: {rows} rows");
    }
}

#[test]
fn telemetry_csv_has_its_header_and_a_row_per_robot_and_sample() {
    use avi_playground::sim::metrics::telemetry::csv;
    use avi_playground::sim::metrics::{TelemetryRow, CSV_HEADER};
    let rows = [TelemetryRow { t: 0.5, ..TelemetryRow::default() }; 3];
    let text = csv([&rows[..2], &rows[..1]]);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 4);
    assert_eq!(lines[0], CSV_HEADER);
    assert!(lines[1].starts_with("0,0.5000,") && lines[3].starts_with("1,0.5000,"), "{text}");
}
