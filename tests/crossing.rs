//! The crossing yield (beyond the paper, `crossing_yield`): moving discs
//! tracked from the robot's own scans, the robot kept out of the way of one
//! that does not avoid it, teammates told apart by what they share, and
//! nothing of it when it is off.
mod common;

use avi_playground::formats::scenario::Scenario;
use avi_playground::sim::crossing::Tracker;
use avi_playground::sim::defaults::CURRENT_DEFAULTS;
use avi_playground::sim::discs::{Disc, DiscSet};
use avi_playground::sim::grid::Grid;
use avi_playground::sim::kinematics::Pose;
use avi_playground::sim::lidar::{cast_scan, range_limits, scan_angles, Scan};
use avi_playground::sim::params::{Params, ScanKind};
use avi_playground::sim::world::World;
use glam::DVec2;

/// An open 8 m x 4 m room; a robot from (1, 2) to (7, 2), heading +x, and a
/// disc of radius 0.25 m crossing its way at right angles along x = 3.5, at
/// 0.4 m/s, from below (`up`) or from above, after `delay` s.
fn crossing(controller: &str, up: bool, delay: f64) -> Scenario {
    let rows = common::room(160, 80);
    let rows: Vec<&str> = rows.iter().map(String::as_str).collect();
    let robots = format!(r#"[{{"start":[1.0,2.0,0.0],"goal":[7.0,2.0],"controller":"{controller}"}}]"#);
    let (from, to) = if up { (0.3, 3.7) } else { (3.7, 0.3) };
    let extra = format!(
        r#","defaults":{CURRENT_DEFAULTS},"dynamic_obstacles":[{{"radius":0.25,"speed":0.4,"mode":"once","start_delay_s":{delay},"waypoints":[[3.5,{from}],[3.5,{to}]]}}],"sim":{{"dt":0.02,"duration_s":90,"seed":1}}"#
    );
    common::inline(&rows, &robots, &extra)
}

/// Runs `sc` to its end, and whether the robot yielded at any step.
fn run_watching(sc: &Scenario) -> (World, bool) {
    let mut w = World::new(&sc.world_spec());
    let (dt, mut yielded) = (sc.file.sim.dt, false);
    while !w.finished(dt, sc.file.sim.duration_s) {
        w.step(dt);
        yielded |= w.robots[0].yielding;
    }
    (w, yielded)
}

#[test]
fn a_disc_crossing_at_right_angles_is_yielded_to_without_contact() {
    // Timings at which the disc walks into the robot with the yield off.
    // (Of the 32 runs started 8 to 15 s in, both ways, both controllers, 12
    // hit with the yield off and 3 with it on, all three started at 14 s:
    // docs/remedies.md, "Moving things that do not avoid".)
    for controller in ["conventional", "adaptive"] {
        for (up, delay) in [(true, 12.0), (true, 13.0), (false, 13.0)] {
            let sc = crossing(controller, up, delay);
            let mut off = sc.clone();
            off.file.params.beyond_paper.crossing_yield = 0.0;
            let r = common::run(&off).reports()[0].clone();
            assert!(r.collisions > 0, "{controller} up={up} {delay} s: the scene is a test: {r:?}");
            let (w, yielded) = run_watching(&sc);
            let r = &w.reports()[0];
            assert!(yielded, "{controller} up={up} {delay} s: it yielded");
            assert!(r.collisions == 0 && r.min_clearance_m > 0.0, "{controller} up={up} {delay} s: {r:?}");
            assert!(r.reached_goal, "{controller} up={up} {delay} s: and went on to its goal: {r:?}");
        }
    }
}

/// The room of [`crossing`]; a disc of radius 0.15 m, faster than the robot
/// (0.45 m/s), from `from` to `to` after `delay` s: it comes from behind the
/// robot's left, where the paper's seven rays do not look.
fn overtaking(controller: &str, from: [f64; 2], to: [f64; 2], delay: f64, rays: f64) -> Scenario {
    let rows = common::room(160, 80);
    let rows: Vec<&str> = rows.iter().map(String::as_str).collect();
    let robots = format!(r#"[{{"start":[1.0,2.0,0.0],"goal":[7.0,2.0],"controller":"{controller}"}}]"#);
    let extra = format!(
        r#","defaults":{CURRENT_DEFAULTS},"params":{{"tracking_rays":{rays}}},"dynamic_obstacles":[{{"radius":0.15,"speed":0.45,"mode":"once","start_delay_s":{delay},"waypoints":[[{},{}],[{},{}]]}}],"sim":{{"dt":0.02,"duration_s":90,"seed":1}}"#,
        from[0], from[1], to[0], to[1]
    );
    common::inline(&rows, &robots, &extra)
}

#[test]
fn with_rays_all_round_the_yield_sees_a_faster_disc_from_behind() {
    // Crossings that hit the robot when the tracker reads the paper's seven
    // rays (versions 1 to 6 of the defaults), found by trying delays of 2 to
    // 12 s; with 360 rays round the robot (`tracking_rays`, the defaults since
    // version 7) it keeps out of the way.
    for controller in ["conventional", "adaptive"] {
        for (from, to, delay) in
            [([2.0, 0.3], [5.0, 3.7], 12.0), ([1.0, 0.5], [6.0, 3.5], 10.0), ([1.0, 0.5], [6.0, 3.5], 12.0)]
        {
            let seven = common::run(&overtaking(controller, from, to, delay, 0.0)).reports()[0].clone();
            assert!(seven.collisions > 0, "{controller} {from:?} {delay} s: the scene is a test: {seven:?}");
            let all = overtaking(controller, from, to, delay, 360.0);
            let r = common::run(&all).reports()[0].clone();
            assert!(r.collisions == 0 && r.min_clearance_m > 0.0, "{controller} {from:?} {delay} s: {r:?}");
            assert!(r.reached_goal, "{controller} {from:?} {delay} s: {r:?}");
            // Its own rays are cast (the disc starts within range: its edge is
            // about 1.8 m away), and the controller's scan is still the paper's seven.
            let mut w = World::new(&all.world_spec());
            w.step(0.02);
            assert_eq!((w.robots[0].scan.ranges.len(), w.robots[0].track_scan.ranges.len()), (7, 360));
        }
    }
}

#[test]
fn the_rays_all_round_follow_the_parameters_of_a_running_world() {
    // A world's parameters may change between steps (the page's panel does
    // it): the crossing yield's own rays are cast as the parameters now say.
    // The disc starts within range (its edge about 1.8 m away), so rays are cast.
    let scene = overtaking("adaptive", [2.0, 0.3], [5.0, 3.7], 0.0, 360.0);
    let mut w = World::new(&scene.world_spec());
    w.params.beyond_paper.crossing_yield = 0.0;
    w.step(0.02);
    assert!(w.robots[0].track_scan.ranges.is_empty(), "the yield off: no rays of its own");
    w.params.beyond_paper.crossing_yield = 4.0;
    w.step(0.02);
    assert_eq!(w.robots[0].track_scan.ranges.len(), 360, "on again: its 360 rays");
    w.params.beyond_paper.tracking_rays = 90.0;
    w.step(0.02);
    assert_eq!(w.robots[0].track_scan.ranges.len(), 90);
}

#[test]
fn with_the_yield_off_nothing_of_it_runs_and_the_paper_law_is_untouched() {
    // The paper's law, and the paper's law with only the new switch changed,
    // step for step the same, with every tracker empty.
    for controller in ["conventional", "adaptive"] {
        let mut paper = crossing(controller, true, 12.0);
        paper.file.params = paper.file.params.with_beyond_paper(false);
        assert_eq!(
            (paper.file.params.beyond_paper.crossing_yield, paper.file.params.beyond_paper.share_state),
            (0.0, 0.0)
        );
        let mut shared = paper.clone();
        shared.file.params.beyond_paper.share_state = 1.0;
        let (mut a, mut b) = (World::new(&paper.world_spec()), World::new(&shared.world_spec()));
        for _ in 0..2000 {
            a.step(0.02);
            b.step(0.02);
            assert!(a.robots.iter().all(|r| r.control.tracker.tracks.is_empty() && !r.yielding));
            assert!(a.robots.iter().all(|r| r.track_scan.ranges.is_empty()), "no rays of its own are cast");
        }
        assert_eq!(a.state_text(), b.state_text(), "{controller}");
        // The defaults with the yield at 0: the same with or without sharing (one way at a
        // time, which finds a robot's passages only when robots share their state, off too).
        let mut on = crossing(controller, true, 12.0);
        (on.file.params.beyond_paper.crossing_yield, on.file.params.beyond_paper.passage_width) = (0.0, 0.0);
        let mut lidar = on.clone();
        lidar.file.params.beyond_paper.share_state = 0.0;
        assert_eq!(common::run(&on).state_text(), common::run(&lidar).state_text(), "{controller}");
    }
}

/// Feeds `tracker` `steps` scans of `dt` from `pose` (turning at `w`) of one
/// disc of radius 0.25 m starting at `at` and moving at `v`, in an empty
/// 10 m room; the scan of the last step is returned.
fn track_disc(tracker: &mut Tracker, kind: ScanKind, pose: Pose, w: f64, at: DVec2, v: DVec2, steps: usize) -> Scan {
    let mut p = Params::default();
    p.sensing.scan = kind;
    let grid = Grid::new(200, 200, 0.05, DVec2::new(-5.0, -5.0)).unwrap();
    let (angles, limits) = (scan_angles(kind), range_limits(&p));
    let mut scan = Scan::default();
    let dt = 0.02;
    for k in 0..steps {
        let t = k as f64 * dt;
        let discs = DiscSet::new(vec![Disc { center: at + v * t, radius: 0.25, velocity: v }]);
        let pose = Pose { position: pose.position, theta: pose.theta + w * t };
        cast_scan(&grid, &discs, None, pose, (&angles, limits), &mut scan);
        tracker.update(&scan, p.sensing.sensing_envelope, dt, None);
    }
    scan
}

#[test]
fn a_walking_disc_is_tracked_from_the_scans_alone() {
    // Straight at the robot, and across in front of it, with the full scan:
    // within 0.1 m/s after 1.5 s.
    for v in [DVec2::new(-0.4, 0.0), DVec2::new(0.0, 0.4)] {
        let mut tracker = Tracker::with_capacity(360);
        let start = DVec2::new(1.8, -0.3 * v.y / 0.4);
        track_disc(&mut tracker, ScanKind::Full360, Pose::default(), 0.0, start, v, 75);
        let moving: Vec<_> = tracker.tracks.iter().filter(|t| t.moving()).collect();
        assert_eq!(moving.len(), 1, "{v:?}: {:?}", tracker.tracks);
        assert!(moving[0].velocity.distance(v) < 0.1, "{v:?}: {:?}", moving[0]);
    }
    // With the paper's seven rays, the part along the line of sight.
    let mut tracker = Tracker::with_capacity(7);
    let v = DVec2::new(-0.4, 0.0);
    track_disc(&mut tracker, ScanKind::Paper7, Pose::default(), 0.0, DVec2::new(1.8, 0.0), v, 75);
    let t = tracker.tracks.iter().find(|t| t.moving()).expect("tracked");
    assert!((t.velocity.x - v.x).abs() < 0.1, "{t:?}");
}

#[test]
fn a_standing_disc_is_not_taken_for_a_moving_one() {
    // Seen from a robot that stands, and from one that turns slowly.
    for (kind, w) in [(ScanKind::Full360, 0.0), (ScanKind::Full360, 0.3), (ScanKind::Paper7, 0.0)] {
        let mut tracker = Tracker::with_capacity(360);
        track_disc(&mut tracker, kind, Pose::default(), w, DVec2::new(1.2, 0.3), DVec2::ZERO, 150);
        assert!(tracker.tracks.iter().all(|t| !t.moving()), "{kind:?} turning {w}: {:?}", tracker.tracks);
    }
}

#[test]
fn teammates_that_share_their_poses_make_no_tracks() {
    // The head-on corridor and the eight-robot swap: with sharing on (the
    // default) no robot tracks another, so the yield leaves them to the
    // impedance law.
    for name in ["corridor", "circle-swap"] {
        let sc = common::preset(name);
        assert_eq!(sc.file.params.beyond_paper.share_state, 1.0);
        let mut w = World::new(&sc.world_spec());
        let mut saw_robots = false;
        while !w.finished(sc.file.sim.dt, sc.file.sim.duration_s) {
            w.step(sc.file.sim.dt);
            saw_robots |= w.robots.iter().any(|r| r.scan.hits.contains(&avi_playground::sim::lidar::RayHit::Robot));
            assert!(
                w.robots.iter().all(|r| r.control.tracker.tracks.is_empty() && !r.yielding),
                "{name} at {}",
                w.time()
            );
        }
        assert!(saw_robots, "{name}: the robots did see one another");
    }
}

#[test]
fn sharing_is_a_switch() {
    let p = Params::default();
    let e = p.with("share_state", 0.5).unwrap_err();
    assert_eq!(e.path.as_deref(), Some("params.share_state"), "{e}");
    assert_eq!(e.problem, "0.5 must be 0 (LiDAR only) or 1 (shared)");
    assert_eq!(p.with("share_state", 0.0).unwrap().beyond_paper.share_state, 0.0);
    assert_eq!(p.with_beyond_paper(false).beyond_paper.share_state, 0.0, "the paper's robots share nothing");
}

/// A robot from (1, 2) parked at its goal (3.5, 2); a disc of radius 0.25 m
/// crosses the goal along x = 3.5 from below at 0.4 m/s 30 s in, when it has
/// long arrived; `parked_yield` at `on`. Stepped to 60 s (a run would end
/// when the one robot arrives): its collisions, whether it yielded after
/// arriving, and how far from its goal it ends.
fn parked_in_the_way(controller: &str, on: f64) -> (u32, bool, f64) {
    let rows = common::room(160, 80);
    let rows: Vec<&str> = rows.iter().map(String::as_str).collect();
    let robots = format!(r#"[{{"start":[1.0,2.0,0.0],"goal":[3.5,2.0],"controller":"{controller}"}}]"#);
    let extra = format!(
        r#","defaults":{CURRENT_DEFAULTS},"params":{{"parked_yield":{on}}},"dynamic_obstacles":[{{"radius":0.25,"speed":0.4,"mode":"once","start_delay_s":30,"waypoints":[[3.5,0.3],[3.5,3.7]]}}],"sim":{{"dt":0.02,"duration_s":60,"seed":1}}"#
    );
    let mut w = World::new(&common::inline(&rows, &robots, &extra).world_spec());
    let mut yielded = false;
    while w.time() < 60.0 {
        w.step(0.02);
        yielded |= w.robots[0].reached && w.robots[0].yielding;
    }
    assert!(w.robots[0].reached, "{controller}: it arrived before the disc came");
    (w.reports()[0].collisions, yielded, w.robots[0].pose.position.distance(w.robots[0].goal))
}

#[test]
fn a_robot_parked_in_a_discs_way_steps_aside_and_comes_back() {
    for c in ["adaptive", "conventional"] {
        let (hits, yielded, _) = parked_in_the_way(c, 0.0);
        assert!(hits > 0 && !yielded, "{c}: the scene is a test: parked robots neither sense nor move when it is off");
        let (hits, yielded, off_goal) = parked_in_the_way(c, 1.0);
        assert!(hits == 0 && yielded, "{c}: it stepped out of the disc's way ({hits} collisions)");
        let tolerance = avi_playground::sim::params::Params::default().evaluation.goal_tolerance;
        assert!(off_goal <= tolerance + 0.01, "{c}: and came back to its goal: {off_goal:.3} m off");
    }
}
