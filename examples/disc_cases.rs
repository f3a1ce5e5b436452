//! Every collision of a set of scenes, with what the robot knew and did
//! before it, and the reason (docs/arrival.md, "The discs family's
//! collisions").
//!
//! ```text
//! cargo run --release --example disc_cases -- [--markdown] [--controllers adaptive,conventional] [--set NAME=VALUE]... SCENE.json...
//! ```
//!
//! Runs each scene under each controller as `avi sweep` runs it (the scene's
//! parameters, then each `--set`), and for every collision the metrics count
//! (a robot's clearance going below zero) prints one JSON line: the scene,
//! the controller, the robot, the time, what it touched (a moving disc, a
//! robot, a wall), the disc's speed and the robot's, whether the robot was
//! parked at its goal, the bearing of the disc from the robot's heading one
//! second before contact (+ is to the left; the paper's seven rays see from
//! -90 to +90 degrees), since when a ray the tracker reads saw the disc
//! without a gap of more than 0.5 s, since when the tracker held a moving
//! track on it that the crossing yield reckoned with, how much of the last
//! 2 s the yield drove the robot, and a reason (see `reason`). `--markdown`
//! prints instead the count of each reason per controller and the table of
//! every case. `DISC_TRACE=SCENE-STEM,CONTROLLER,ROBOT,FROM,TO` prints that
//! robot's steps between FROM and TO s to stderr: its pose and command, the
//! discs near it and its tracks.
//!
//! This is a diagnostic: it reads the discs' routes to say which disc a ray
//! saw, which no robot does. It changes nothing in the runs.

use avi_playground::formats::scenario::{DirSource, Scenario};
use avi_playground::sim::controller::ControllerKind;
use avi_playground::sim::lidar::RayHit;
use avi_playground::sim::world::World;
use avi_playground::sweep::apply_setting;
use glam::DVec2;
use std::path::Path;

/// What one robot did in one step.
#[derive(Clone, Copy)]
struct Sample {
    t: f64,
    position: DVec2,
    theta: f64,
    v: f64,
    yielding: bool,
    reached: bool,
}

/// One robot's history of one run.
#[derive(Default)]
struct History {
    samples: Vec<Sample>,
    /// Per disc, the times a ray of this robot's scan hit it.
    seen: Vec<Vec<f64>>,
    /// Per disc, the times a track the yield reckoned with lay on it.
    threat: Vec<Vec<f64>>,
}

fn main() {
    let mut controllers = vec![ControllerKind::Adaptive, ControllerKind::Conventional];
    let (mut sets, mut scenes, mut markdown_out) = (Vec::new(), Vec::new(), false);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--controllers" => {
                let list = args.next().unwrap_or_default();
                controllers = list.split(',').map(|c| ControllerKind::parse(c).unwrap_or_else(|e| fail(&e))).collect();
            }
            "--markdown" => markdown_out = true,
            "--set" => sets.push(args.next().unwrap_or_else(|| fail("--set needs NAME=VALUE"))),
            _ => scenes.push(a),
        }
    }
    if scenes.is_empty() {
        fail("give the scenes to run (see the comment at the top of examples/disc_cases.rs)");
    }
    let mut cases = Vec::new();
    for scene in &scenes {
        for &kind in &controllers {
            for (c, why) in run(scene, kind, &sets) {
                if !markdown_out {
                    println!("{}", json(&c, why));
                }
                cases.push((c, why));
            }
        }
    }
    if markdown_out {
        markdown(&cases, &controllers);
    }
}

fn fail(why: &str) -> ! {
    eprintln!("disc_cases: {why}");
    std::process::exit(2)
}

fn load(scene: &str, kind: ControllerKind, sets: &[String]) -> (Scenario, World) {
    let path = Path::new(scene);
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| fail(&format!("{scene}: {e}")));
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut sc = Scenario::from_json(&text, &DirSource(dir)).unwrap_or_else(|e| fail(&format!("{scene}: {e}")));
    for s in sets {
        let (name, value) = s.split_once('=').unwrap_or_else(|| fail(&format!("--set {s}: expected NAME=VALUE")));
        apply_setting(&mut sc.file.params, sc.file.defaults, name, value).unwrap_or_else(|e| fail(&e.to_string()));
    }
    let sc = sc.with_controller(kind);
    let mut world = World::new(&sc.world_spec());
    world.telemetry_every = 0;
    (sc, world)
}

fn run(scene: &str, kind: ControllerKind, sets: &[String]) -> Vec<(Case, &'static str)> {
    let (sc, mut world) = load(scene, kind, sets);
    let (dt, duration) = (sc.file.sim.dt, sc.file.sim.duration_s);
    let n = world.robots.len();
    let discs = world.dynamic.len();
    let mut hist: Vec<History> = (0..n)
        .map(|_| History { seen: vec![Vec::new(); discs], threat: vec![Vec::new(); discs], ..History::default() })
        .collect();
    let (fp, vmax) = (world.params.robot.footprint_radius, world.params.robot.max_linear_speed);
    let mut cases = Vec::new();
    // DISC_TRACE="SCENE-STEM,CONTROLLER,ROBOT,FROM,TO" prints that robot's steps from FROM to TO s.
    let trace = std::env::var("DISC_TRACE").ok().and_then(|v| {
        let f: Vec<&str> = v.split(',').collect();
        let stem = Path::new(scene).file_stem()?.to_str()?;
        (f.len() == 5 && f[0] == stem && f[1] == kind.name())
            .then(|| Some((f[2].parse().ok()?, f[3].parse().ok()?, f[4].parse().ok()?)))
            .flatten()
    });
    let trace: Option<(usize, f64, f64)> = trace;
    while !world.finished(dt, duration) {
        let before: Vec<u32> = world.robots.iter().map(|r| r.metrics.collisions).collect();
        world.step(dt);
        let t = world.time();
        // The scan of this step was cast at its start, with the discs where they were then.
        let at_scan: Vec<DVec2> = world.dynamic.iter().map(|d| d.position(t - dt)).collect();
        for (i, r) in world.robots.iter().enumerate() {
            let h = &mut hist[i];
            let (position, theta) = (r.pose.position, r.pose.theta);
            let yielding = r.yielding && !r.reached;
            h.samples.push(Sample { t, position, theta, v: r.cmd.v, yielding, reached: r.reached });
            for (k, c) in at_scan.iter().enumerate() {
                let radius = world.dynamic[k].radius;
                // The rays the tracker reads: the controller's, or its own all round (`tracking_rays`).
                let own =
                    world.params.beyond_paper.crossing_yield > 0.0 && world.params.beyond_paper.tracking_rays >= 0.5;
                let s = if own { &r.track_scan } else { &r.scan };
                let hit = (0..s.ranges.len()).any(|j| {
                    let point = s.pose.position + DVec2::from_angle(s.pose.theta + s.angles[j]) * s.ranges[j];
                    s.hit(j) == RayHit::Moving && point.distance(*c) < radius + 0.03
                });
                if hit {
                    h.seen[k].push(t);
                }
                let tracked =
                    r.control.tracker.tracks.iter().any(|q| q.threat && q.position.distance(*c) < radius + 0.3);
                if tracked {
                    h.threat[k].push(t);
                }
            }
            if trace.as_ref().is_some_and(|w| w.0 == i && t >= w.1 && t <= w.2) {
                trace_step(&world, i, t);
            }
            if r.metrics.collisions > before[i] {
                let c = case(scene, kind, &world, &hist, (i, fp));
                let why = reason(&c, vmax, fp);
                cases.push((c, why));
            }
        }
    }
    cases
}

/// What the robot touched: the disc (index) it is nearest inside, another robot, or a wall.
fn touched(world: &World, i: usize, fp: f64) -> (String, Option<usize>) {
    let (t, p) = (world.time(), world.robots[i].pose.position);
    let disc = (0..world.dynamic.len())
        .map(|k| (world.dynamic[k].position(t).distance(p) - world.dynamic[k].radius - fp, k))
        .min_by(|a, b| a.0.total_cmp(&b.0));
    if let Some((gap, k)) = disc.filter(|d| d.0 < 0.0) {
        return (format!("disc {k} ({gap:.3} m)"), Some(k));
    }
    let robot = world
        .robots
        .iter()
        .enumerate()
        .filter(|(j, _)| *j != i)
        .map(|(j, q)| (q.pose.position.distance(p) - 2.0 * fp, j))
        .min_by(|a, b| a.0.total_cmp(&b.0));
    match robot.filter(|r| r.0 < 0.0) {
        Some((gap, j)) => (format!("robot {j} ({gap:.3} m)"), None),
        None => ("a wall".into(), None),
    }
}

/// One collision and what came before it.
struct Case {
    scene: String,
    controller: &'static str,
    robot: usize,
    t: f64,
    touched: String,
    parked: bool,
    robot_v: f64,
    robot_v_1s: f64,
    yielded_2s: f64,
    disc: Option<DiscCase>,
}

/// What the robot knew of the disc it touched.
struct DiscCase {
    radius: f64,
    speed: f64,
    speed_now: f64,
    bearing_1s: f64,
    /// Since a ray last saw it, and since the start of the last run of sightings (gaps under 0.5 s), s.
    seen_last: Option<f64>,
    seen_run: Option<f64>,
    /// The same for the tracker's moving track of it that the yield reckoned with.
    threat_last: Option<f64>,
    threat_run: Option<f64>,
}

/// Why the robot was hit, from what it knew and did (docs/arrival.md).
fn reason(c: &Case, vmax: f64, fp: f64) -> &'static str {
    let Some(d) = &c.disc else { return "touched a robot or a wall, not a disc" };
    let recent = |x: Option<f64>| x.filter(|&x| x <= 10.0);
    if c.parked {
        "parked at its goal: it no longer senses or moves"
    } else if d.speed_now < 0.01 {
        "the disc stood at the end of its route"
    } else if recent(d.seen_last).is_none() {
        "never seen in the 10 s before: it came from outside the rays"
    } else if recent(d.threat_last).is_none() {
        "seen, never taken for moving"
    } else if d.threat_last.is_some_and(|x| x > 0.3) {
        "taken for moving, then lost before contact"
    } else if d.threat_run.unwrap_or(0.0) < (d.radius + fp) / vmax {
        "taken for moving too late: in less time than it takes to drive out of the disc's way"
    } else {
        "tracked in time, but the yield's way out did not clear it"
    }
}

fn case(scene: &str, kind: ControllerKind, world: &World, hist: &[History], (i, fp): (usize, f64)) -> Case {
    let t = world.time();
    let (touched, disc) = touched(world, i, fp);
    let h = &hist[i];
    let now = *h.samples.last().expect("a step was recorded");
    let at = |dt: f64| *h.samples.iter().rev().find(|s| s.t <= t - dt + 1e-9).unwrap_or(&h.samples[0]);
    let window = |from: f64| h.samples.iter().filter(move |s| s.t > t - from);
    let yielded_2s = window(2.0).filter(|s| s.yielding).count() as f64 / window(2.0).count().max(1) as f64;
    let robot_v_1s = window(1.0).map(|s| s.v).sum::<f64>() / window(1.0).count().max(1) as f64;
    let name = Path::new(scene).file_stem().and_then(|s| s.to_str()).unwrap_or(scene);
    let disc = disc.map(|k| {
        let d = &world.dynamic[k];
        let one = at(1.0);
        let c = d.position(one.t);
        let last = |times: &[f64]| times.iter().rev().find(|&&s| s <= t).map(|s| t - s);
        DiscCase {
            radius: d.radius,
            speed: d.speed,
            speed_now: d.velocity(t).length(),
            bearing_1s: wrap((c - one.position).to_angle() - one.theta).to_degrees(),
            seen_last: last(&h.seen[k]),
            seen_run: run_start(&h.seen[k], t).map(|s| t - s),
            threat_last: last(&h.threat[k]),
            threat_run: run_start(&h.threat[k], t).map(|s| t - s),
        }
    });
    Case {
        scene: name.to_string(),
        controller: kind.name(),
        robot: i,
        t,
        touched,
        parked: now.reached,
        robot_v: now.v,
        robot_v_1s,
        yielded_2s,
        disc,
    }
}

fn json(c: &Case, why: &str) -> String {
    let f = |x: Option<f64>| x.map_or("null".into(), |x| format!("{x:.2}"));
    let mut line = format!(
        "{{\"scene\":\"{}\",\"controller\":\"{}\",\"robot\":{},\"t\":{:.2},\"touched\":\"{}\",\"parked\":{},\"robot_v\":{:.3},\"robot_v_1s\":{:.3},\"yielded_2s\":{:.2}",
        c.scene, c.controller, c.robot, c.t, c.touched, c.parked, c.robot_v, c.robot_v_1s, c.yielded_2s
    );
    if let Some(d) = &c.disc {
        line += &format!(
            ",\"disc_radius\":{:.2},\"disc_v\":{:.3},\"disc_v_now\":{:.3},\"bearing_1s\":{:.0},\"seen_last_s\":{},\"seen_run_s\":{},\"threat_last_s\":{},\"threat_run_s\":{}",
            d.radius,
            d.speed,
            d.speed_now,
            d.bearing_1s,
            f(d.seen_last),
            f(d.seen_run),
            f(d.threat_last),
            f(d.threat_run)
        );
    }
    format!("{line},\"reason\":\"{why}\"}}")
}

/// The cases as markdown: the count of each reason per controller, then every case.
fn markdown(cases: &[(Case, &'static str)], controllers: &[ControllerKind]) {
    let mut reasons: Vec<&str> = cases.iter().map(|c| c.1).collect();
    reasons.sort_unstable();
    reasons.dedup();
    reasons.sort_by_key(|r| std::cmp::Reverse(cases.iter().filter(|c| c.1 == *r).count()));
    let names: Vec<&str> = controllers.iter().map(|k| k.name()).collect();
    println!("| reason | {} |", names.join(" | "));
    println!("|---|{}", "---|".repeat(names.len()));
    for r in &reasons {
        let n: Vec<String> = names
            .iter()
            .map(|k| cases.iter().filter(|c| c.1 == *r && c.0.controller == *k).count().to_string())
            .collect();
        println!("| {r} | {} |", n.join(" | "));
    }
    let all: Vec<String> =
        names.iter().map(|k| cases.iter().filter(|c| c.0.controller == *k).count().to_string()).collect();
    println!("| **all** | {} |", all.join(" | "));
    println!();
    println!("| scene | controller | robot | t (s) | disc speed (m/s) | robot speed (m/s) | bearing 1 s before | seen for (s) | taken for moving for (s) | yielding, last 2 s | reason |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    let f = |x: Option<f64>| match x {
        None => "-".into(),
        Some(x) if x > 10.0 => "> 10".into(),
        Some(x) => format!("{x:.1}"),
    };
    for (c, why) in cases {
        let (speed, bearing, seen, threat) = match &c.disc {
            Some(d) => (format!("{:.2}", d.speed), format!("{:+.0}°", d.bearing_1s), f(d.seen_run), f(d.threat_run)),
            None => ("-".into(), "-".into(), "-".into(), "-".into()),
        };
        println!(
            "| {} | {} | {} | {:.1} | {speed} | {:+.2} | {bearing} | {seen} | {threat} | {:.0} % | {why} |",
            c.scene,
            c.controller,
            c.robot,
            c.t,
            c.robot_v,
            100.0 * c.yielded_2s
        );
    }
}

/// The start of the last run of `times` up to `t` without a gap over 0.5 s (None when empty).
fn run_start(times: &[f64], t: f64) -> Option<f64> {
    let mut it = times.iter().rev().skip_while(|&&s| s > t);
    let mut start = *it.next()?;
    for &s in it {
        if start - s > 0.5 {
            break;
        }
        start = s;
    }
    Some(start)
}

/// The angle in (-π, π].
fn wrap(a: f64) -> f64 {
    avi_playground::sim::geometry::wrap_angle(a)
}

/// One step of one robot, for DISC_TRACE: its pose and command, and each
/// disc within 3 m (range, bearing from the heading, speed) and each track.
fn trace_step(world: &World, i: usize, t: f64) {
    let r = &world.robots[i];
    let (p, th) = (r.pose.position, r.pose.theta);
    let mut line = format!(
        "t {t:.2} pos ({:.2},{:.2}) th {:+.0} v {:+.2} w {:+.2} yield {} way {:?}",
        p.x,
        p.y,
        th.to_degrees(),
        r.cmd.v,
        r.cmd.w,
        r.yielding as u8,
        r.control.tracker.last_way.map(|(h, s)| (wrap(h - th).to_degrees().round(), s))
    );
    for (k, d) in world.dynamic.iter().enumerate() {
        let c = d.position(t);
        if c.distance(p) < 3.0 {
            let b = wrap((c - p).to_angle() - th).to_degrees();
            let v = d.velocity(t);
            line += &format!(" | disc {k} r {:.2} b {b:+.0} vel ({:+.2},{:+.2})", c.distance(p), v.x, v.y);
        }
    }
    for q in &r.control.tracker.tracks {
        let b = wrap((q.position - p).to_angle() - th).to_degrees();
        line += &format!(
            " | track r {:.2} b {b:+.0} vel ({:+.2},{:+.2}) unseen {:.2} thr {}",
            q.position.distance(p),
            q.velocity.x,
            q.velocity.y,
            q.unseen,
            q.threat as u8
        );
    }
    eprintln!("{line}");
}
