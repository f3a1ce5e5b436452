//! The layer beyond the paper that keeps robots getting on (issue 15), one
//! mechanism at a time, on scenes built here: the goal fade of still robots
//! (crowded goals, and a crowd converging on a lattice of them), the right
//! of way (a one-robot-wide passage) and one way at a time (doors), each on
//! and off. (The progress watch: tests/arrive.rs; the paper's controller
//! with everything off: tests/paper.rs.)
mod common;

use avi_playground::formats::scenario::Scenario;
use avi_playground::sim::defaults::CURRENT_DEFAULTS;
use avi_playground::sim::world::World;

/// A `w_m` x `h_m` m room (0.05 m cells) with the cells `blocked` says, and `robots` as JSON
/// (`extra` should name this build's defaults: an unversioned scene is version 1, without the layer).
fn scene(w_m: f64, h_m: f64, blocked: impl Fn(f64, f64) -> bool, robots: &str, extra: &str) -> Scenario {
    let (w, h) = ((w_m / 0.05) as usize, (h_m / 0.05) as usize);
    let rows: Vec<String> = (0..h)
        .map(|gy| {
            (0..w)
                .map(|gx| {
                    let (x, y) = ((gx as f64 + 0.5) * 0.05, ((h - 1 - gy) as f64 + 0.5) * 0.05);
                    let edge = gx == 0 || gy == 0 || gx == w - 1 || gy == h - 1;
                    if edge || blocked(x, y) {
                        '#'
                    } else {
                        '.'
                    }
                })
                .collect()
        })
        .collect();
    let rows: Vec<&str> = rows.iter().map(String::as_str).collect();
    common::inline(&rows, robots, extra)
}

/// One robot as scenario JSON: from (`sx`, `sy`) heading `th` to (`gx`, `gy`).
fn robot(controller: &str, (sx, sy, th): (f64, f64, f64), (gx, gy): (f64, f64)) -> String {
    format!(r#"{{"start":[{sx},{sy},{th}],"goal":[{gx},{gy}],"controller":"{controller}"}}"#)
}

fn arrived(w: &World) -> usize {
    w.reports().iter().filter(|r| r.reached_goal).count()
}

fn collisions(w: &World) -> u32 {
    w.reports().iter().map(|r| r.collisions).sum()
}

/// Three robots park first at goals 0.5 m round the fourth's goal, which comes last.
fn crowded_goals(controller: &str, fade: f64) -> Scenario {
    let r = |sx: f64, sy: f64, gx: f64, gy: f64| robot(controller, (sx, sy, 0.0), (gx, gy));
    let robots = [r(1.0, 1.0, 4.0, 1.5), r(1.0, 3.0, 4.0, 2.5), r(1.0, 2.0, 4.5, 2.0), r(0.6, 2.0, 4.0, 2.0)].join(",");
    let extra = format!(
        r#","defaults":{CURRENT_DEFAULTS},"params":{{"goal_fade_still_robots":{fade}}},"sim":{{"dt":0.02,"duration_s":200,"seed":1}}"#
    );
    scene(6.0, 4.0, |_, _| false, &format!("[{robots}]"), &extra)
}

#[test]
fn a_goal_half_a_metre_from_parked_neighbours_is_reached_with_the_still_robots_fade() {
    for c in ["adaptive", "conventional"] {
        let w = common::run(&crowded_goals(c, 0.02));
        assert_eq!(arrived(&w), 4, "{c}: {:?}", w.reports());
        assert_eq!(collisions(&w), 0, "{c}");
        // Off: the parked neighbours push the last robots out of the goal tolerance.
        let w = common::run(&crowded_goals(c, 0.0));
        assert!(arrived(&w) < 4, "{c}: without the fade the crowded goal is not reached: {:?}", w.reports());
    }
}

/// Two robots meet head-on in a 2 m passage 0.6 m wide (one robot wide for the planner),
/// with the right of way of `yield_time` and without the spin limit (which alone
/// also gets them past each other here) or one way at a time (which keeps them from meeting).
fn narrow_passage(controller: &str, yield_time: f64) -> Scenario {
    let robots = format!(
        r#"[{{"start":[0.8,1.5,0.0],"goal":[5.2,1.5],"controller":"{controller}"}},{{"start":[5.2,1.5,3.14159],"goal":[0.8,1.5],"controller":"{controller}"}}]"#
    );
    let extra = format!(
        r#","defaults":{CURRENT_DEFAULTS},"params":{{"yield_time":{yield_time},"spin_limit":0,"passage_width":0}},"sim":{{"dt":0.02,"duration_s":300,"seed":1}}"#
    );
    scene(6.0, 3.0, |x, y| x > 2.0 && x < 4.0 && (y - 1.5).abs() > 0.3, &robots, &extra)
}

#[test]
fn in_a_one_robot_passage_one_robot_backs_out_and_both_pass() {
    let w = common::run(&narrow_passage("conventional", 5.0));
    assert_eq!(arrived(&w), 2, "{:?}", w.reports());
    assert_eq!(collisions(&w), 0);
    assert!(w.robots.iter().map(|r| r.stall.yields).sum::<u32>() >= 1, "one of them gave way");
    // Off: nose to nose in the passage until the time limit.
    let w = common::run(&narrow_passage("conventional", 0.0));
    assert_eq!(arrived(&w), 0, "{:?}", w.reports());
}

/// Two rooms of 3 x 3 m joined by a door `door` m wide in a wall at x = 3 m; three robots
/// on each side swap rooms, with one way at a time through passages narrower than `width`.
/// At version `version` of the defaults.
fn doorway(controller: &str, door: f64, width: f64, version: u32) -> Scenario {
    let r = |sx: f64, sy: f64, gx: f64, gy: f64, th: f64| robot(controller, (sx, sy, th), (gx, gy));
    let robots = [
        r(1.8, 1.0, 4.2, 2.0, 0.0),
        r(1.8, 1.5, 4.2, 1.5, 0.0),
        r(1.8, 2.0, 4.2, 1.0, 0.0),
        r(4.2, 1.0, 1.8, 2.0, std::f64::consts::PI),
        r(4.2, 1.5, 1.8, 1.5, std::f64::consts::PI),
        r(4.2, 2.0, 1.8, 1.0, std::f64::consts::PI),
    ]
    .join(",");
    let extra = format!(
        r#","defaults":{version},"params":{{"passage_width":{width}}},"sim":{{"dt":0.02,"duration_s":150,"seed":1}}"#
    );
    scene(6.0, 3.0, |x, y| (x - 3.0).abs() < 0.1 && (y - 1.5).abs() > door / 2.0, &format!("[{robots}]"), &extra)
}

#[test]
fn through_a_door_robots_go_one_way_at_a_time_and_more_swap_rooms() {
    let (mut with, mut without) = (0, 0);
    // One way at a time holds at this build's defaults and at version 7's, which chose the
    // passages' settings; the arrivals are compared at version 7: from version 8 on, with the
    // push from all round, every robot swaps rooms with one way at a time or without (36 of
    // 36 either way when this was written).
    for (c, version) in
        [("adaptive", 7), ("conventional", 7), ("adaptive", CURRENT_DEFAULTS), ("conventional", CURRENT_DEFAULTS)]
    {
        for door in [0.5, 0.6, 0.7] {
            let mut w = World::new(&doorway(c, door, 0.75, version).world_spec());
            let (mut waits, mut head_on) = (0, 0);
            while w.time() < 150.0 && !w.robots.iter().all(|r| r.reached) {
                w.step(0.02);
                // Which ways the robots in the door (|x - 3| < 0.2 m) go.
                let ways: Vec<f64> = w
                    .robots
                    .iter()
                    .filter(|r| (r.pose.position.x - 3.0).abs() < 0.2 && !r.reached)
                    .map(|r| (r.goal.x - r.start.position.x).signum())
                    .collect();
                head_on += usize::from(ways.contains(&1.0) && ways.contains(&-1.0));
                waits += w.robots.iter().filter(|r| r.stall.yield_until > w.time()).count();
            }
            let who = format!("{c}, version {version}, door {door}");
            assert!(waits > 0, "{who}: some robot waited for the door");
            assert_eq!(head_on, 0, "{who}: never two robots going opposite ways in the door at once");
            assert_eq!(collisions(&w), 0, "{who}");
            if version == 7 {
                with += arrived(&w);
                // Off: the robots meet in the door.
                without += arrived(&common::run(&doorway(c, door, 0.0, 7)));
            }
        }
    }
    // Over the six scenes, more robots swap rooms in the time (not in every one: 32 of 36
    // against 23 when this was written; a scene may lose one).
    assert!(with > without, "{with} of 36 swapped rooms with one way at a time, {without} without");
}

/// Two rooms of 3.5 x 4 m joined by a door 0.5 m wide in a wall at x = 3.5 m, five robots
/// on each side swapping rooms in 150 s; one way at a time through passages under 0.85 m
/// with `rule`'s settings of `passage_follow` and `passage_aside` (0, 0: version 3's rule).
/// At version 7 of the defaults: from version 8 on, all 20 swap rooms under either rule.
fn crowded_door(controller: &str, (follow, aside): (f64, f64)) -> Scenario {
    let r = |sx: f64, sy: f64, gx: f64, gy: f64, th: f64| robot(controller, (sx, sy, th), (gx, gy));
    let pi = std::f64::consts::PI;
    let robots: Vec<String> = (0..5)
        .flat_map(|k| {
            let (y, gy) = (1.0 + 0.5 * k as f64, 3.0 - 0.5 * k as f64);
            let dx = 0.5 * (k % 2) as f64;
            [r(2.2 - dx, y, 4.8 + dx, gy, 0.0), r(4.8 + dx, y, 2.2 - dx, gy, pi)]
        })
        .collect();
    let extra = format!(
        r#","defaults":7,"params":{{"passage_width":0.85,"passage_follow":{follow},"passage_aside":{aside}}},"sim":{{"dt":0.02,"duration_s":150,"seed":1}}"#
    );
    scene(7.0, 4.0, |x, y| (x - 3.5).abs() < 0.1 && (y - 2.0).abs() > 0.25, &format!("[{}]", robots.join(",")), &extra)
}

#[test]
fn through_a_crowded_door_robots_follow_each_other_and_wait_aside() {
    // Each crossing of the door (x = 3.5 m) by a robot not yet arrived, in order: which way.
    let run = |c: &str, rule: (f64, f64)| {
        let mut w = World::new(&crowded_door(c, rule).world_spec());
        let (mut crossings, mut head_on, mut aside) = (Vec::new(), 0, 0);
        let mut side: Vec<bool> = w.robots.iter().map(|r| r.pose.position.x > 3.5).collect();
        while w.time() < 150.0 && !w.robots.iter().all(|r| r.reached) {
            // The holds settled at the end of the last step are this step's.
            let held: Vec<bool> = w
                .robots
                .iter()
                .map(|r| r.stall.yield_until > w.time() && r.stall.yield_aside != glam::DVec2::ZERO)
                .collect();
            w.step(0.02);
            let mut ways = [false; 2];
            for (k, r) in w.robots.iter().enumerate() {
                let way = r.goal.x > r.start.position.x;
                if (r.pose.position.x - 3.5).abs() < 0.2 && !r.reached {
                    ways[usize::from(way)] = true;
                }
                if (r.pose.position.x > 3.5) != side[k] {
                    side[k] = !side[k];
                    crossings.push(way);
                }
                // Held aside (where: the unit tests of src/sim/world/passage/queue.rs).
                if held[k] && !r.reached {
                    aside += 1;
                }
            }
            head_on += usize::from(ways[0] && ways[1]);
        }
        let turns = crossings.windows(2).filter(|p| p[0] != p[1]).count();
        (arrived(&w), collisions(&w), head_on, aside, crossings.len(), turns)
    };
    let (mut with, mut without) = (0, 0);
    for c in ["adaptive", "conventional"] {
        let (arrived, collided, head_on, aside, crossed, turns) = run(c, (45.0, 0.7));
        let old = run(c, (0.0, 0.0));
        println!("{c}: {arrived} of 10 swap rooms, {crossed} crossings, {turns} turns of the way, {aside} robot-steps aside; version 3's rule {old:?}");
        assert_eq!((collided, head_on), (0, 0), "{c}: no collision, never two ways in the door at once");
        assert!(aside > 0, "{c}: robots waited aside");
        assert!(turns + 2 <= crossed, "{c}: robots followed each other through ({crossed} crossings, {turns} turns)");
        with += arrived;
        without += old.0;
    }
    assert!(
        with > without,
        "{with} of 20 swapped rooms following through and waiting aside, {without} with version 3's rule"
    );
}

/// A small random scene: a 5 x 4 m room with up to two known boxes, 2 to 5 robots on free
/// starts and goals at least 0.5 m from each other and 0.3 m from every wall.
fn small_scene(seed: u64, controller: &str) -> Option<Scenario> {
    let mut rng = avi_playground::sim::rng::Rng::new(seed);
    let boxes: Vec<[f64; 4]> = (0..(rng.uniform() * 3.0) as usize)
        .map(|_| {
            let (x, y) = (1.0 + rng.uniform() * 3.0, 0.8 + rng.uniform() * 2.4);
            [x, y, x + 0.2 + rng.uniform() * 0.6, y + 0.2 + rng.uniform() * 0.6]
        })
        .collect();
    let inside =
        |x: f64, y: f64, m: f64| boxes.iter().any(|b| x > b[0] - m && x < b[2] + m && y > b[1] - m && y < b[3] + m);
    let n = 2 + (rng.uniform() * 4.0) as usize;
    let mut points: Vec<(f64, f64)> = Vec::new();
    for _ in 0..400 {
        if points.len() == 2 * n {
            break;
        }
        let (x, y) = (0.4 + rng.uniform() * 4.2, 0.4 + rng.uniform() * 3.2);
        if !inside(x, y, 0.3) && points.iter().all(|&(a, b)| (a - x).hypot(b - y) >= 0.5) {
            points.push((x, y));
        }
    }
    if points.len() < 2 * n {
        return None;
    }
    let robots: Vec<String> = (0..n)
        .map(|k| {
            let ((sx, sy), (gx, gy)) = (points[2 * k], points[2 * k + 1]);
            let th = (rng.uniform() - 0.5) * std::f64::consts::TAU;
            robot(controller, (sx, sy, th), (gx, gy))
        })
        .collect();
    let extra = format!(r#","defaults":{CURRENT_DEFAULTS},"sim":{{"dt":0.02,"duration_s":600,"seed":{seed}}}"#);
    Some(scene(5.0, 4.0, |x, y| inside(x, y, 0.0), &format!("[{}]", robots.join(",")), &extra))
}

#[test]
fn random_small_scenes_have_no_collision_and_arrive_in_bounded_time() {
    // Property over seeded random scenes (the layer on, both path followers): no collision,
    // at least 2 cm from everything, and every robot at its goal within 3 x its first
    // plan at 0.15 m/s plus 60 s (the issue's bound).
    let cases: u64 = std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(12);
    let mut ran = 0;
    for seed in 0..cases * 2 {
        for c in ["adaptive", "conventional"] {
            let Some(sc) = small_scene(seed, c) else { continue };
            let w = World::new(&sc.world_spec());
            if !w.plan_errors().is_empty() {
                continue;
            }
            let w = common::run(&sc);
            ran += 1;
            for r in w.reports() {
                assert_eq!(r.collisions, 0, "seed {seed} {c}: {r:?}");
                assert!(r.min_clearance_m >= 0.02, "seed {seed} {c}: {r:?}");
                assert!(r.arrived_in_time, "seed {seed} {c}: {r:?}");
            }
        }
        if ran >= 2 * cases {
            break;
        }
    }
    assert!(ran >= cases, "only {ran} scenes ran");
}

/// Sixteen robots from a ring round a 7 m room converge, all at once, on the goals of a 4 x 4
/// lattice 0.5 m apart in its middle (each on the point across the ring from its start, so the
/// paths cross in the block), under version `defaults` of the defaults with `params` (JSON
/// members, or empty) over them.
fn converging_lattice(controller: &str, defaults: u32, params: &str) -> Scenario {
    let mut robots = Vec::new();
    for k in 0..16 {
        let a = std::f64::consts::TAU * k as f64 / 16.0;
        let (sx, sy) = (3.5 + 3.0 * libm::cos(a), 3.5 + 3.0 * libm::sin(a));
        let (i, j) = ((k + 8) % 16 % 4, (k + 8) % 16 / 4);
        let (gx, gy) = (2.75 + 0.5 * i as f64, 2.75 + 0.5 * j as f64);
        let heading = libm::atan2(gy - sy, gx - sx);
        robots.push(robot(controller, (sx, sy, heading), (gx, gy)));
    }
    let extra =
        format!(r#","defaults":{defaults},"params":{{{params}}},"sim":{{"dt":0.02,"duration_s":250,"seed":1}}"#);
    scene(7.0, 7.0, |_, _| false, &format!("[{}]", robots.join(",")), &extra)
}

#[test]
fn a_crowd_converging_on_a_lattice_of_goals_gets_in_when_slowed_robots_fade_too() {
    // Version 5 fades robots slower than 0.1 m/s near one's goal; version 4 only those under 0.02 m/s.
    let (mut now, mut before) = (vec![], vec![]);
    for c in ["adaptive", "conventional"] {
        // Version 5's defaults, which brought the fade's 0.1 m/s (the measure below is of that version).
        let (w5, w4) = (
            common::run(&converging_lattice(c, 5, "")),
            common::run(&converging_lattice(c, 5, r#""goal_fade_still_robots":0.02"#)),
        );
        assert_eq!((collisions(&w5), collisions(&w4)), (0, 0), "{c}");
        now.push((arrived(&w5), w5.time()));
        before.push((arrived(&w4), w4.time()));
    }
    // Measured: adaptive 16 of 16 in 85 s against 16 in 189 s; conventional 15 of 16 against 10.
    let (a5, a4, c5, c4) = (now[0], before[0], now[1], before[1]);
    assert_eq!(a5.0, 16, "adaptive, version 5: {a5:?}");
    assert!(a5.1 < 0.75 * a4.1, "adaptive: all in sooner than with version 4's fade: {a5:?} against {a4:?}");
    assert!(c5.0 >= c4.0 + 3, "conventional: more get in than with version 4's fade: {c5:?} against {c4:?}");
}

/// Two rooms of 4.5 x 4.5 m joined by a door 0.6 m wide in the middle of a wall at x = 4.5 m;
/// seven robots on each side, 0.6 to 2.2 m from the wall, swap rooms onto the mirror images
/// of the other side's starts, with `hold` as `passage_hold` (none: version 5's, off).
fn two_rooms(controller: &str, hold: Option<f64>) -> Scenario {
    let r = |sx: f64, sy: f64, gx: f64, gy: f64, th: f64| robot(controller, (sx, sy, th), (gx, gy));
    let pi = std::f64::consts::PI;
    let spots = [(0.6, 1.6), (0.6, 2.9), (1.4, 1.0), (1.4, 2.25), (1.4, 3.5), (2.2, 1.6), (2.2, 2.9)];
    let robots: Vec<String> = (0..7)
        .flat_map(|k| {
            let (d, y) = spots[k];
            let (gd, gy) = spots[(k + 3) % 7];
            [r(4.5 - d, y, 4.5 + gd, gy, 0.0), r(4.5 + d, 4.5 - y, 4.5 - gd, 4.5 - gy, pi)]
        })
        .collect();
    let params = hold.map(|h| format!(r#","params":{{"passage_hold":{h}}}"#)).unwrap_or_default();
    // Version 5's defaults, on which `passage_hold` was tried (the measure below is of that version).
    let extra = format!(r#","defaults":5{params},"sim":{{"dt":0.02,"duration_s":200,"seed":1}}"#);
    scene(9.0, 4.5, |x, y| (x - 4.5).abs() < 0.1 && (y - 2.25).abs() > 0.3, &format!("[{}]", robots.join(",")), &extra)
}

#[test]
fn with_passage_hold_robots_that_wait_for_a_door_leave_room_for_the_one_coming_out() {
    // Robot-steps with a robot in the door (within 0.2 m of the wall's middle), and of those,
    // steps with a robot waiting for its turn inside the door robot's 1 m security zone.
    let run = |c: &str, hold: Option<f64>| {
        let mut w = World::new(&two_rooms(c, hold).world_spec());
        let (mut in_door, mut crowded) = (0usize, 0usize);
        while w.time() < 200.0 && !w.robots.iter().all(|r| r.reached) {
            let held: Vec<bool> = w.robots.iter().map(|r| r.stall.yield_until > w.time() && !r.reached).collect();
            w.step(0.02);
            for (k, r) in
                w.robots.iter().enumerate().filter(|(_, r)| (r.pose.position.x - 4.5).abs() < 0.2 && !r.reached)
            {
                in_door += 1;
                let near = |(j, o): (usize, &avi_playground::sim::world::Robot)| {
                    j != k && held[j] && o.pose.position.distance(r.pose.position) < 1.0
                };
                crowded += usize::from(w.robots.iter().enumerate().any(near));
            }
        }
        assert_eq!(collisions(&w), 0, "{c}, hold {hold:?}");
        (arrived(&w), in_door, crowded)
    };
    for c in ["adaptive", "conventional"] {
        // Held 1.5 m before the entry, against the defaults' hold at the yield distance, 0.8 m.
        let (now, before) = (run(c, Some(1.5)), run(c, None));
        println!("{c}: (arrived of 14, robot-steps in the door, with a waiting robot within 1 m): {now:?}, the defaults' hold {before:?}");
        // Measured: adaptive 27 % of 2,816 against 89 % of 3,482; conventional 42 % of 1,460 against 80 % of 2,333.
        let share = |(_, n, k): (usize, usize, usize)| k as f64 / n.max(1) as f64;
        assert!(
            share(now) < 0.6 * share(before),
            "{c}: the way out of the door is clear more often: {now:?} against {before:?}"
        );
        assert!(now.1 < before.1, "{c}: robots spend less time in the door: {now:?} against {before:?}");
    }
}

/// One robot just before a door 0.5 m wide in a wall 0.5 m thick (a MAPF room
/// map's door at 0.5 m a cell), its path through the door and down the far side,
/// with `keep_right_spares_walls` at `spare`: how long it takes to arrive (None: not in 300 s).
fn through_a_tunnel(controller: &str, spare: f64) -> Option<f64> {
    let rob = robot(controller, (2.37, 2.23, -1.63), (3.25, 0.35));
    let extra = format!(
        r#","defaults":{CURRENT_DEFAULTS},"params":{{"keep_right_spares_walls":{spare}}},"sim":{{"dt":0.02,"duration_s":300,"seed":1}}"#
    );
    let sc = scene(6.0, 3.0, |x, y| (2.5..3.0).contains(&x) && !(2.0..2.5).contains(&y), &format!("[{rob}]"), &extra);
    let mut w = World::new(&sc.world_spec());
    while w.time() < 300.0 && !w.robots[0].reached {
        w.step(0.02);
    }
    assert_eq!(collisions(&w), 0, "{controller}, spare {spare}");
    w.robots[0].reached.then(|| w.time())
}

#[test]
fn known_walls_spared_the_keep_right_push_let_a_robot_through_a_door_in_a_thick_wall() {
    for c in ["adaptive", "conventional"] {
        let (now, before) = (through_a_tunnel(c, 1.0), through_a_tunnel(c, 0.0));
        println!("{c}: arrived after {now:?} s, {before:?} s with the keep-right push on the door's frame");
        assert!(now.is_some_and(|t| t < 120.0), "{c}: through the door: {now:?}");
        assert!(before.is_none_or(|t| t > now.unwrap() + 20.0), "{c}: slid along the frame before: {before:?}");
    }
}
