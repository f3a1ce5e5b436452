//! The bodies of the fuzz targets, one function a target, each taking the
//! fuzzer's bytes. This file is the only copy: the fuzz crate (`fuzz/`, run by
//! `scripts/fuzz.sh`) calls these functions from its `fuzz_targets/`, and the
//! ordinary test run replays the committed corpus through the same functions
//! (`tests/fuzz_corpus.rs` includes this file). Nothing here may panic on any
//! input; the few `assert!`s are invariants of the code under test (an
//! exported scene reloads, a link round trip gives the same scene, a PGM
//! re-encodes to itself, an edited scene validates).
//!
//! Worlds are stepped within a work budget (rays cast: at most 250 steps, fewer
//! with many robots or the 360-ray scan), and built only for maps of at most
//! [`WORLD_CELLS`] cells and [`PLAN_WORK`] robot-cells: a valid scene of a
//! 4096 x 4096 map with hundreds of robots legitimately takes longer than
//! libFuzzer's one-second limit, and that is not a hang.

use arbitrary::{Arbitrary, Unstructured};
use avi_playground::edit::editor::{Editor, Layer};
use avi_playground::formats::scenario::{NoFiles, Scenario};
use avi_playground::formats::{movingai, presets, ros, share};
use avi_playground::lesson::{Lesson, LessonState};
use avi_playground::sim::controller::ControllerKind;
use avi_playground::sim::grid::Grid;
use avi_playground::sim::obstacles::MotionMode;
use avi_playground::sim::params::{ScanKind, PARAM_TABLE};
use avi_playground::sim::world::World;
use glam::DVec2;

/// Most world steps a target takes.
pub const MAX_STEPS: usize = 250;
/// Largest map (cells) a target builds a world on.
pub const WORLD_CELLS: usize = 300 * 300;
/// Most planning work (robots x cells) of a world a target builds: every
/// robot's A* may search the whole map (when a wall cuts its goal off), which
/// for the 16 robots of circle-swap-16 on 220 x 220 cells takes a third of a
/// second with the fuzzer's instrumentation, over libFuzzer's one second on a
/// loaded machine. 400,000 keeps the 8 robots of circle-swap.
pub const PLAN_WORK: usize = 400_000;
/// Work budget of a run, rays cast (robots x rays x steps): 250 steps of one
/// robot with the paper's seven rays take 1,750.
pub const RAY_BUDGET: usize = 10_000;

/// A target's body: the fuzzer's bytes in, nothing out, never a panic.
pub type Target = fn(&[u8]);

/// Every target: (name as in `fuzz/fuzz_targets/`, body).
pub const TARGETS: &[(&str, Target)] = &[
    ("scenario_json", scenario_json),
    ("share_link", share_link),
    ("movingai_map", movingai_map),
    ("movingai_scen", movingai_scen),
    ("ros_yaml", ros_yaml),
    ("pgm", pgm),
    ("ros_pair", ros_pair),
    ("editor", editor),
    ("lesson", lesson),
];

/// True when a world of `sc` is within [`WORLD_CELLS`] and [`PLAN_WORK`].
fn world_in_budget(sc: &Scenario) -> bool {
    let cells = sc.known.width() * sc.known.height();
    cells <= WORLD_CELLS && cells * sc.file.robots.len() <= PLAN_WORK
}

/// Builds a world of `sc` (when it is in budget) and steps it within the
/// budget, then reads its reports and warnings.
fn run_world(sc: &Scenario) {
    if world_in_budget(sc) {
        let mut w = World::new(&sc.world_spec());
        step_world(&mut w, sc);
    }
}

/// Steps `w` within the budget and reads everything the page reads.
fn step_world(w: &mut World, sc: &Scenario) {
    let rays = match sc.file.params.sensing.scan {
        ScanKind::Paper7 => 7,
        ScanKind::Full360 => 360,
    };
    let steps = (RAY_BUDGET / (rays * sc.file.robots.len().max(1))).clamp(5, MAX_STEPS);
    for _ in 0..steps {
        w.step(sc.file.sim.dt);
    }
    let _ = w.plan_errors();
    let _ = w.goal_warnings();
    let _ = w.reports();
    let _ = w.all_reached();
}

/// Scenario JSON (`Scenario::from_json` with no file access): what loads
/// exports JSON that loads again, and runs.
pub fn scenario_json(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(sc) = Scenario::from_json(text, &NoFiles) else { return };
    let again = Scenario::from_json(&sc.to_json(), &NoFiles);
    assert!(again.is_ok(), "the export of a loaded scene does not load: {:?}", again.as_ref().err());
    run_world(&sc);
}

/// A share link (`share::decode`), and the same text as the link's JSON
/// (`share::from_link_json`): what decodes encodes to a link that decodes to
/// the same scene, and runs.
pub fn share_link(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    for decoded in [share::decode(&text), share::from_link_json(&text).map_err(String::from)] {
        let Ok(sc) = decoded else { continue };
        let back = share::decode(&share::encode(&sc));
        assert_eq!(back.as_ref().ok(), Some(&sc), "a decoded link does not round-trip: {:?}", back.as_ref().err());
        run_world(&sc);
    }
}

/// A Moving AI `.map`: what parses is as wide and high as its rows, its
/// rows parse back to it, and A* and Jump Point Search plan across it at
/// the same cost.
pub fn movingai_map(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let Ok(g) = movingai::parse_map(&text, 0.05, DVec2::new(-1.0, 2.0)) else { return };
    let back = Grid::from_rows(&g.to_rows(), g.resolution(), g.origin());
    assert_eq!(back.as_ref().ok(), Some(&g), "the rows of a parsed map do not parse back");
    let free: Vec<(i64, i64)> = (0..g.height() as i64)
        .flat_map(|y| (0..g.width() as i64).map(move |x| (x, y)))
        .filter(|&(x, y)| !g.blocked(x, y))
        .collect();
    if let (Some(&s), Some(&t)) = (free.first(), free.last()) {
        let a = avi_playground::sim::astar::astar(&g, s, t).map(|p| p.cost);
        let bits = avi_playground::sim::grid::BitGrid::new(&g);
        let j = avi_playground::sim::jps::Jps::new().plan(&bits, s, t).map(|p| p.cost);
        match (&a, &j) {
            (Ok(a), Ok(j)) => assert!((a - j).abs() < 1e-9, "A* {a} and JPS {j} differ"),
            _ => assert_eq!(a.err(), j.err(), "A* and JPS disagree on whether a path exists"),
        }
    }
    let _ = g.inflate(0.155);
}

/// A Moving AI `.scen` file.
pub fn movingai_scen(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let _ = movingai::parse_scen(&text);
}

/// A ROS map's YAML half.
pub fn ros_yaml(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let _ = ros::parse_ros_yaml(&text, "fuzz.yaml");
}

/// A PGM image: what decodes re-encodes (plain and binary) to the same image.
pub fn pgm(data: &[u8]) {
    let Ok(img) = ros::decode_pgm(data, "fuzz.pgm") else { return };
    for plain in [false, true] {
        let back = ros::decode_pgm(&img.encode(plain, "fuzz"), "fuzz.pgm");
        assert_eq!(back.as_ref().ok(), Some(&img), "a decoded PGM does not re-encode to itself (plain {plain})");
    }
}

/// A ROS map pair: the input split at its first NUL byte into the YAML text
/// and the image bytes, loaded with unknown cells blocked and free.
pub fn ros_pair(data: &[u8]) {
    let cut = data.iter().position(|&b| b == 0).unwrap_or(data.len());
    let yaml = String::from_utf8_lossy(&data[..cut]);
    let image = data.get(cut + 1..).unwrap_or(&[]);
    for unknown_as_free in [false, true] {
        let opts = ros::RosMapOptions { unknown_as_free };
        if let Ok(map) = ros::load_ros_map(&yaml, "fuzz.yaml", image, opts) {
            let g = &map.grid;
            let cells = g.width() * g.height();
            assert_eq!(map.free_cells + map.occupied_cells + map.unknown_cells, cells, "the counts cover the map");
        }
    }
}

/// A number the editor gets: mostly a fraction of a range, sometimes raw
/// (NaN, infinities, huge values).
#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum Num {
    /// `lo + f / 65535 * (hi - lo)` for the range at hand.
    Frac(u16),
    /// As given.
    Raw(f64),
}

impl Num {
    /// The value in `[lo, hi]` (or raw).
    fn in_range(self, lo: f64, hi: f64) -> f64 {
        match self {
            Num::Frac(f) => lo + f64::from(f) / 65535.0 * (hi - lo),
            Num::Raw(v) => v,
        }
    }
}

/// One of the three controllers.
#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum Controller {
    /// [`ControllerKind::Adaptive`].
    Adaptive,
    /// [`ControllerKind::Conventional`].
    Conventional,
    /// [`ControllerKind::GoalAttracted`].
    GoalAttracted,
}

impl From<Controller> for ControllerKind {
    fn from(c: Controller) -> Self {
        match c {
            Controller::Adaptive => ControllerKind::Adaptive,
            Controller::Conventional => ControllerKind::Conventional,
            Controller::GoalAttracted => ControllerKind::GoalAttracted,
        }
    }
}

/// One of the three motion modes.
#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum Mode {
    /// [`MotionMode::Loop`].
    Loop,
    /// [`MotionMode::PingPong`].
    PingPong,
    /// [`MotionMode::Once`].
    Once,
}

impl From<Mode> for MotionMode {
    fn from(m: Mode) -> Self {
        match m {
            Mode::Loop => MotionMode::Loop,
            Mode::PingPong => MotionMode::PingPong,
            Mode::Once => MotionMode::Once,
        }
    }
}

/// An editor command with its arguments: positions are fractions of the map's
/// extent (reaching a little past its edges), indices are taken modulo one
/// more than the number of robots, obstacles or waypoints.
#[derive(Arbitrary, Clone, Debug)]
pub enum Command {
    /// [`Editor::begin_stroke`].
    BeginStroke,
    /// [`Editor::end_stroke`].
    EndStroke,
    /// [`Editor::paint`].
    Paint {
        /// The unknown layer rather than the known one.
        unknown: bool,
        /// x.
        x: Num,
        /// y.
        y: Num,
        /// Brush radius, cells (0 to 12).
        radius: Num,
        /// Paint (true) or erase.
        blocked: bool,
    },
    /// [`Editor::erase`].
    Erase {
        /// x.
        x: Num,
        /// y.
        y: Num,
        /// Brush radius, cells.
        radius: Num,
    },
    /// [`Editor::set_robot_start`].
    SetRobotStart {
        /// Robot index.
        i: u8,
        /// x.
        x: Num,
        /// y.
        y: Num,
    },
    /// [`Editor::set_robot_heading`].
    SetRobotHeading {
        /// Robot index.
        i: u8,
        /// Heading (-10 to 10 rad).
        theta: Num,
    },
    /// [`Editor::set_robot_goal`].
    SetRobotGoal {
        /// Robot index.
        i: u8,
        /// x.
        x: Num,
        /// y.
        y: Num,
    },
    /// [`Editor::add_robot`].
    AddRobot {
        /// Start x.
        x: Num,
        /// Start y.
        y: Num,
        /// Start heading.
        theta: Num,
        /// Goal x.
        gx: Num,
        /// Goal y.
        gy: Num,
        /// Its controller.
        controller: Controller,
    },
    /// [`Editor::remove_robot`].
    RemoveRobot(u8),
    /// [`Editor::set_controller`].
    SetController {
        /// One robot, or all.
        which: Option<u8>,
        /// The controller.
        kind: Controller,
    },
    /// [`Editor::add_dynamic`].
    AddDynamic {
        /// x.
        x: Num,
        /// y.
        y: Num,
        /// Radius (0 to 1 m).
        radius: Num,
        /// Speed (0 to 1 m/s).
        speed: Num,
        /// Motion mode.
        mode: Mode,
    },
    /// [`Editor::add_waypoint`].
    AddWaypoint {
        /// Obstacle index.
        i: u8,
        /// x.
        x: Num,
        /// y.
        y: Num,
    },
    /// [`Editor::move_waypoint`].
    MoveWaypoint {
        /// Obstacle index.
        i: u8,
        /// Waypoint index.
        j: u8,
        /// x.
        x: Num,
        /// y.
        y: Num,
    },
    /// [`Editor::set_route`].
    SetRoute {
        /// Obstacle index.
        i: u8,
        /// The route.
        waypoints: Vec<(Num, Num)>,
    },
    /// [`Editor::set_dynamic`].
    SetDynamic {
        /// Obstacle index.
        i: u8,
        /// Radius.
        radius: Num,
        /// Speed.
        speed: Num,
        /// Motion mode.
        mode: Mode,
        /// Start delay (0 to 10 s).
        delay: Num,
    },
    /// [`Editor::remove_dynamic`].
    RemoveDynamic(u8),
    /// [`Editor::resize`], each side 0 to 300 cells.
    Resize {
        /// Width, cells.
        w: u16,
        /// Height, cells.
        h: u16,
    },
    /// [`Editor::clear_map`].
    ClearMap,
    /// [`Editor::replace_map`] with a grid of up to 64 x 64 cells from bits.
    ReplaceMap {
        /// Width, cells (0 to 63).
        w: u8,
        /// Height, cells (0 to 63).
        h: u8,
        /// Resolution (0.01 to 0.2 m, or raw).
        res: Num,
        /// Cell bits, row by row (repeated to fill the grid).
        bits: Vec<u8>,
    },
    /// [`Editor::set_param`] (and [`Editor::check_param`]) on the parameter of
    /// this index in the table, over a little more than its range.
    SetParam {
        /// Index into the parameter table.
        index: u8,
        /// The value.
        value: Num,
    },
    /// [`Editor::set_scan`].
    SetScan(bool),
    /// [`Editor::reset_params`].
    ResetParams,
    /// [`Editor::set_beyond_paper`].
    SetBeyondPaper(bool),
    /// [`Editor::set_sim`] (and [`Editor::check_sim`]).
    SetSim {
        /// Seed.
        seed: u64,
        /// Duration (0 to 1000 s).
        duration: Num,
        /// Step (0 to 0.25 s).
        dt: Num,
    },
    /// [`Editor::set_name`].
    SetName(String),
    /// [`Editor::load`] of a preset (index into the presets).
    Load(u8),
    /// [`Editor::undo`].
    Undo,
    /// [`Editor::redo`].
    Redo,
}

/// Most commands one input gives.
pub const MAX_COMMANDS: usize = 64;

/// The bytes as a preset index (the first byte) and commands, read one after
/// another until the bytes run out (a `Vec`'s own `arbitrary` stops at a
/// random "no more" bit, which gives one command on average).
pub fn session(data: &[u8]) -> (u8, Vec<Command>) {
    let mut u = Unstructured::new(data);
    let preset = u8::arbitrary(&mut u).unwrap_or(0);
    let mut commands = Vec::new();
    while !u.is_empty() && commands.len() < MAX_COMMANDS {
        match Command::arbitrary(&mut u) {
            Ok(c) => commands.push(c),
            Err(_) => break,
        }
    }
    (preset, commands)
}

/// The presets, loaded once, each with its world (the page's first world).
fn preset_scenes() -> &'static [(Scenario, World)] {
    static SCENES: std::sync::OnceLock<Vec<(Scenario, World)>> = std::sync::OnceLock::new();
    SCENES.get_or_init(|| {
        let loaded = presets::PRESETS.iter().filter_map(|(name, _)| presets::load(name).ok());
        loaded.map(|sc| (sc.clone(), World::new(&sc.world_spec()))).collect()
    })
}

/// Applies one command (its error, if any, is the editor's answer).
pub fn apply(ed: &mut Editor, cmd: &Command) {
    let g = ed.scenario().known.clone();
    let (o, e) = (g.origin(), g.extent());
    let px = |n: Num| n.in_range(o.x - 0.05 * e.x, o.x + 1.05 * e.x);
    let py = |n: Num| n.in_range(o.y - 0.05 * e.y, o.y + 1.05 * e.y);
    let layer = |unknown: bool| if unknown { Layer::Unknown } else { Layer::Known };
    // Indices: mostly of a robot or obstacle that exists, sometimes one past the end.
    let file = &ed.scenario().file;
    let robot = |i: u8| usize::from(i) % (file.robots.len() + 1);
    let obstacle = |i: u8| usize::from(i) % (file.dynamic_obstacles.len() + 1);
    let waypoint = |i: u8, j: u8| {
        let n = file.dynamic_obstacles.get(obstacle(i)).map_or(0, |d| d.waypoints.len());
        usize::from(j) % (n + 1)
    };
    let (robot, obstacle, waypoint) = (&robot, &obstacle, &waypoint);
    let _ = match *cmd {
        Command::BeginStroke => {
            ed.begin_stroke();
            Ok(())
        }
        Command::EndStroke => {
            ed.end_stroke();
            Ok(())
        }
        Command::Paint { unknown, x, y, radius, blocked } => {
            ed.paint(layer(unknown), px(x), py(y), radius.in_range(0.0, 12.0), blocked).map(|_| ())
        }
        Command::Erase { x, y, radius } => ed.erase(px(x), py(y), radius.in_range(0.0, 12.0)).map(|_| ()),
        Command::SetRobotStart { i, x, y } => ed.set_robot_start(robot(i), px(x), py(y)),
        Command::SetRobotHeading { i, theta } => ed.set_robot_heading(robot(i), theta.in_range(-10.0, 10.0)),
        Command::SetRobotGoal { i, x, y } => ed.set_robot_goal(robot(i), px(x), py(y)),
        Command::AddRobot { x, y, theta, gx, gy, controller } => {
            ed.add_robot([px(x), py(y), theta.in_range(-4.0, 4.0)], [px(gx), py(gy)], controller.into()).map(|_| ())
        }
        Command::RemoveRobot(i) => ed.remove_robot(robot(i)),
        Command::SetController { which, kind } => ed.set_controller(which.map(robot), kind.into()),
        Command::AddDynamic { x, y, radius, speed, mode } => {
            ed.add_dynamic(px(x), py(y), radius.in_range(0.0, 1.0), speed.in_range(0.0, 1.0), mode.into()).map(|_| ())
        }
        Command::AddWaypoint { i, x, y } => ed.add_waypoint(obstacle(i), px(x), py(y)),
        Command::MoveWaypoint { i, j, x, y } => ed.move_waypoint(obstacle(i), waypoint(i, j), px(x), py(y)),
        Command::SetRoute { i, ref waypoints } => {
            let route: Vec<[f64; 2]> = waypoints.iter().map(|&(x, y)| [px(x), py(y)]).collect();
            ed.set_route(obstacle(i), &route)
        }
        Command::SetDynamic { i, radius, speed, mode, delay } => ed.set_dynamic(
            obstacle(i),
            radius.in_range(0.0, 1.0),
            speed.in_range(0.0, 1.0),
            mode.into(),
            delay.in_range(0.0, 10.0),
        ),
        Command::RemoveDynamic(i) => ed.remove_dynamic(obstacle(i)),
        Command::Resize { w, h } => ed.resize(usize::from(w % 301), usize::from(h % 301)),
        Command::ClearMap => ed.clear_map(),
        Command::ReplaceMap { w, h, res, ref bits } => {
            let (w, h) = (usize::from(w % 64), usize::from(h % 64));
            match Grid::new(w, h, res.in_range(0.01, 0.2), DVec2::new(px(Num::Frac(0)), py(Num::Frac(0)))) {
                Ok(mut grid) => {
                    for i in 0..w * h {
                        let bit = bits.get(i / 8 % bits.len().max(1)).is_some_and(|b| (b >> (i % 8)) & 1 == 1);
                        grid.set((i % w) as i64, (i / w) as i64, bit);
                    }
                    ed.replace_map(grid, "fuzzed map")
                }
                Err(e) => Err(e.to_string()),
            }
        }
        Command::SetParam { index, value } => {
            let info = &PARAM_TABLE[usize::from(index) % PARAM_TABLE.len()];
            let span = info.max - info.min;
            let v = value.in_range(info.min - 0.1 * span, info.max + 0.1 * span);
            let checked = ed.check_param(info.name, v);
            let set = ed.set_param(info.name, v);
            assert_eq!(checked.is_ok(), set.is_ok(), "check_param and set_param disagree on {} = {v}", info.name);
            set
        }
        Command::SetScan(full) => ed.set_scan(if full { ScanKind::Full360 } else { ScanKind::Paper7 }),
        Command::ResetParams => ed.reset_params(),
        Command::SetBeyondPaper(on) => ed.set_beyond_paper(on),
        Command::SetSim { seed, duration, dt } => {
            let (seed, duration, dt) = (seed >> 10, duration.in_range(0.0, 1000.0), dt.in_range(0.0, 0.25));
            let checked = ed.check_sim(seed, duration, dt);
            let set = ed.set_sim(seed, duration, dt);
            assert_eq!(checked.is_ok(), set.is_ok(), "check_sim and set_sim disagree");
            set
        }
        Command::SetName(ref name) => ed.set_name(name),
        Command::Load(i) => {
            let scenes = preset_scenes();
            ed.load(scenes[usize::from(i) % scenes.len()].0.clone())
        }
        Command::Undo => {
            ed.undo();
            Ok(())
        }
        Command::Redo => {
            ed.redo();
            Ok(())
        }
    };
}

/// Editor commands (from the bytes, through `arbitrary`: [`session`]) applied to a preset:
/// every kept scene validates, and its world (rebuilt from the first one, as
/// the page does) runs.
pub fn editor(data: &[u8]) {
    let (preset, commands) = session(data);
    let scenes = preset_scenes();
    let (start, first) = &scenes[usize::from(preset) % scenes.len()];
    let mut ed = Editor::new(start.clone());
    for cmd in &commands {
        apply(&mut ed, cmd);
        let kept = ed.scenario().validate();
        assert!(kept.is_ok(), "after {cmd:?} the editor keeps an invalid scene: {:?}", kept.err());
    }
    let sc = ed.scenario().clone();
    if world_in_budget(&sc) {
        let mut w = World::rebuilt(&sc.world_spec(), first);
        step_world(&mut w, &sc);
    }
}

/// A lesson file (`Lesson::from_json`) or lesson link (`lesson::link::decode`):
/// what loads exports to JSON that loads to the same file, a link's lesson
/// and step encode to a link that decodes to them, and every step's status
/// (its parsed text and task) can be shown. Nothing is run: checks need
/// finished runs.
pub fn lesson(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok((lesson, from, step)) = avi_playground::lesson::link::decode(text) {
        let back = avi_playground::lesson::link::decode(&avi_playground::lesson::link::encode(&from, step));
        assert_eq!(back.map(|(l, f, k)| (l.file().clone(), f, k)).ok(), Some((lesson.file().clone(), from, step)));
    }
    let Ok(lesson) = Lesson::from_json(text) else { return };
    let again = Lesson::from_json(&lesson.to_json());
    assert_eq!(again.as_ref().map(|l| l.file()).ok(), Some(lesson.file()), "an exported lesson does not reload");
    let n = lesson.steps();
    let mut state = LessonState::new(lesson, 0);
    for k in 0..n {
        assert!(state.open(k).is_ok());
        let s = state.status();
        assert_eq!((s.step, s.of), (k, n));
        if let Some(task) = &state.lesson().file().steps[k].task {
            // No runs yet: the check says what is missing, whatever it names.
            let _ = task.check.describe();
            assert!(task.evaluate(&[], state.lesson().scene(k).expect("a step's scene")).is_err());
        }
    }
    assert!(state.open(n).is_err());
}
