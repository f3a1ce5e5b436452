//! `avi`: the headless runner. `avi run`, `avi plan`, `avi scen`; see `avi help`.

use avi_playground::formats::movingai::{parse_scen, ScenQuery};
use avi_playground::formats::scenario::{load_map, DirSource, MapSpec, Scenario};
use avi_playground::sim::astar::AStar;
use avi_playground::sim::controller::ControllerKind;
use avi_playground::sim::grid::Grid;
use avi_playground::sim::metrics::{RobotReport, CSV_HEADER};
use avi_playground::sim::world::World;
use glam::DVec2;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

const USAGE: &str = "usage:
  avi run SCENARIO.json [--controller adaptive|conventional|goal_attracted] [--set NAME=VALUE]... [--duration S] [--json] [--csv FILE]
  avi plan --map FILE --from X,Y --to X,Y [--cells] [--json]
  avi scen FILE.map.scen [--map FILE.map] [--json]
  avi help";

/// How `avi scen` decides a match.
const RULE: &str = "within half a unit in the last decimal the file prints";

/// A failure: exit code and one line for stderr.
struct Fail(u8, String);

fn bad(msg: impl Into<String>) -> Fail {
    Fail(2, msg.into())
}

fn main() -> ExitCode {
    std::panic::set_hook(Box::new(|info| {
        let msg = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned());
        eprintln!("avi: internal error: {} (please report it)", msg.unwrap_or_else(|| "panic".into()));
    }));
    let args: Vec<String> = std::env::args().skip(1).collect();
    match dispatch(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Fail(code, msg)) => {
            eprintln!("avi: {msg}");
            ExitCode::from(code)
        }
    }
}

fn dispatch(args: &[String]) -> Result<(), Fail> {
    match args.first().map(String::as_str) {
        Some("run") => run(&args[1..]),
        Some("plan") => plan(&args[1..]),
        Some("scen") => scen(&args[1..]),
        Some("help") | Some("--help") | Some("-h") => {
            println!("{USAGE}");
            Ok(())
        }
        Some(other) => Err(bad(format!("unknown command {other:?}; {}", USAGE.replace('\n', " ")))),
        None => Err(bad(format!("no command given; {}", USAGE.replace('\n', " ")))),
    }
}

/// Parsed options: positional arguments, `--flag`s and `--key value`s.
struct Opts {
    positional: Vec<String>,
    flags: Vec<String>,
    values: Vec<(String, String)>,
}

fn parse_opts(args: &[String], flags: &[&str], keys: &[&str]) -> Result<Opts, Fail> {
    let mut o = Opts { positional: vec![], flags: vec![], values: vec![] };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        if let Some(name) = a.strip_prefix("--") {
            if flags.contains(&name) {
                o.flags.push(name.into());
            } else if keys.contains(&name) {
                let v = it.next().ok_or_else(|| bad(format!("--{name} needs a value")))?;
                o.values.push((name.into(), v.clone()));
            } else {
                return Err(bad(format!("unknown option --{name}")));
            }
        } else {
            o.positional.push(a.clone());
        }
    }
    Ok(o)
}

impl Opts {
    fn flag(&self, f: &str) -> bool {
        self.flags.iter().any(|x| x == f)
    }
    fn value(&self, k: &str) -> Option<&str> {
        self.values.iter().rev().find(|(n, _)| n == k).map(|(_, v)| v.as_str())
    }
    fn one_positional(&self, what: &str) -> Result<&str, Fail> {
        match self.positional.as_slice() {
            [one] => Ok(one),
            [] => Err(bad(format!("missing {what}"))),
            more => Err(bad(format!("expected one {what}, got {}", more.len()))),
        }
    }
}

fn read_text(path: &Path) -> Result<String, Fail> {
    std::fs::read_to_string(path).map_err(|e| bad(format!("{}: {e}", path.display())))
}

fn dir_of(path: &Path) -> PathBuf {
    path.parent().map(Path::to_path_buf).unwrap_or_default()
}

fn load_scenario(path: &Path) -> Result<Scenario, Fail> {
    let text = read_text(path)?;
    Scenario::from_json(&text, &DirSource(dir_of(path))).map_err(|e| bad(format!("{}: {e}", path.display())))
}

fn run(args: &[String]) -> Result<(), Fail> {
    let o = parse_opts(args, &["json"], &["controller", "duration", "csv", "set"])?;
    let path = PathBuf::from(o.one_positional("scenario file")?);
    let mut sc = load_scenario(&path)?;
    // Every --set first, then one check of the whole scene (so a pair that
    // is only valid together can be given in either order).
    for (k, v) in o.values.iter().filter(|(k, _)| k == "set") {
        let (name, value) = v.split_once('=').ok_or_else(|| bad(format!("--{k} {v:?}: expected NAME=VALUE")))?;
        let (name, value) = (name.trim(), value.trim());
        if name == "scan" {
            sc.file.params.sensing.scan = match value {
                "paper7" => avi_playground::sim::params::ScanKind::Paper7,
                "full360" => avi_playground::sim::params::ScanKind::Full360,
                _ => return Err(bad(format!("--set scan: {value:?} is not paper7 or full360"))),
            };
            continue;
        }
        let info = avi_playground::sim::params::PARAM_TABLE
            .iter()
            .find(|p| p.name == name)
            .ok_or_else(|| bad(format!("--set {name}: no such parameter")))?;
        let x: f64 = value.parse().map_err(|_| bad(format!("--set {name}: {value:?} is not a number")))?;
        (info.set)(&mut sc.file.params, x);
    }
    sc.validate().map_err(|e| bad(format!("--set: {e}")))?;
    if let Some(c) = o.value("controller") {
        let kind = ControllerKind::parse(c).map_err(|e| bad(format!("--controller: {e}")))?;
        sc = sc.with_controller(kind);
    } else if let Some(c) = sc.file.compare {
        let [a, b] = c.controllers.map(|k| k.name());
        eprintln!("avi: note: the scene is in compare mode ({a} against {b}); this runs it as written, --controller {a} or --controller {b} runs one of the pair");
    }
    let mut duration = sc.file.sim.duration_s;
    if let Some(d) = o.value("duration") {
        duration =
            d.parse::<f64>().ok().filter(|d| d.is_finite() && *d > 0.0 && *d <= 86_400.0).ok_or_else(|| {
                bad(format!("--duration: {d:?} must be a number of seconds above 0 and at most 86400"))
            })?;
    }
    let mut world = World::new(&sc);
    if let Some((i, e)) = world.plan_errors().into_iter().next() {
        return Err(bad(format!("{}: robots[{i}]: {e}", path.display())));
    }
    for (i, w) in world.goal_warnings() {
        eprintln!("avi: warning: robots[{i}]: {w}");
    }
    match o.value("csv") {
        Some(csv) => run_streaming_csv(csv, &mut world, sc.file.sim.dt, duration)
            .map_err(|e| Fail(1, format!("--csv {csv}: {e}")))?,
        None => {
            world.telemetry_every = 0;
            world.run(sc.file.sim.dt, duration);
        }
    }
    let reports = world.reports();
    if o.flag("json") {
        let v = serde_json::json!({ "scenario": sc.file.name, "sim_time_s": world.time(), "robots": reports });
        println!("{v}");
    } else {
        print_table(&sc.file.name, world.time(), &reports);
    }
    Ok(())
}

/// Runs the world and streams its telemetry to `path` as it goes, a row per
/// robot and step in time order: memory stays that of one step's rows, however
/// long the run.
fn run_streaming_csv(path: &str, world: &mut World, dt: f64, duration: f64) -> std::io::Result<()> {
    use std::io::Write;
    let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(out, "{CSV_HEADER}")?;
    world.telemetry_every = 1;
    while !world.finished(dt, duration) {
        world.step(dt);
        for (i, r) in world.robots.iter_mut().enumerate() {
            for row in r.telemetry.drain(..) {
                writeln!(out, "{}", row.csv(i))?;
            }
        }
    }
    out.flush()
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("-".into(), |x| format!("{x:.digits$}"))
}

fn print_table(name: &str, t: f64, reports: &[RobotReport]) {
    println!("scenario {name}: {t:.2} s simulated");
    println!(
        "{:>3} {:<14} {:>7} {:>7} {:>7} {:>8} {:>8} {:>8} {:>4} {:>7} {:>7} {:>5} {:>8} {:>7}",
        "id",
        "controller",
        "reached",
        "time_s",
        "path_m",
        "xte_rms",
        "xte_max",
        "min_clr",
        "coll",
        "zone_s",
        "recov_s",
        "w_rev",
        "wdot_rms",
        "excess"
    );
    for r in reports {
        println!(
            "{:>3} {:<14} {:>7} {:>7} {:>7.2} {:>8.3} {:>8.3} {:>8.3} {:>4} {:>7.2} {:>7} {:>5} {:>8.3} {:>7.3}",
            r.id,
            r.controller,
            if r.reached_goal { "yes" } else { "no" },
            opt(r.time_to_goal_s, 2),
            r.path_length_m,
            r.cross_track_rms_m,
            r.cross_track_max_m,
            r.min_clearance_m,
            r.collisions,
            r.security_zone_time_s,
            opt(r.recovery_time_s, 2),
            r.omega_sign_reversals,
            r.omega_dot_rms,
            r.excess_turning_rad
        );
    }
}

fn parse_xy(s: &str, what: &str) -> Result<DVec2, Fail> {
    let parts: Vec<&str> = s.split(',').collect();
    let nums: Vec<f64> = parts.iter().filter_map(|p| p.trim().parse::<f64>().ok()).filter(|x| x.is_finite()).collect();
    if parts.len() != 2 || nums.len() != 2 {
        return Err(bad(format!("{what}: {s:?} must be two numbers X,Y")));
    }
    Ok(DVec2::new(nums[0], nums[1]))
}

/// Loads any map the runner knows: a scenario (.json), Moving AI (.map) or ROS (.yaml).
fn load_any_map(path: &Path) -> Result<(Grid, f64), Fail> {
    let name = path.to_string_lossy().to_ascii_lowercase();
    if name.ends_with(".json") {
        let sc = load_scenario(path)?;
        let p = &sc.file.params;
        return Ok((sc.known, p.inflation_radius()));
    }
    let file = path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
    let spec = MapSpec { file: Some(file), ..Default::default() };
    let grid = load_map(&spec, &DirSource(dir_of(path))).map_err(bad)?;
    let p = avi_playground::sim::params::Params::default();
    Ok((grid, p.inflation_radius()))
}

fn plan(args: &[String]) -> Result<(), Fail> {
    let o = parse_opts(args, &["cells", "json"], &["map", "from", "to"])?;
    if let Some(p) = o.positional.first() {
        return Err(bad(format!("unexpected argument {p:?}")));
    }
    let map = o.value("map").ok_or_else(|| bad("--map FILE is required"))?;
    let from = parse_xy(o.value("from").ok_or_else(|| bad("--from X,Y is required"))?, "--from")?;
    let to = parse_xy(o.value("to").ok_or_else(|| bad("--to X,Y is required"))?, "--to")?;
    let (grid, inflation) = load_any_map(Path::new(map))?;
    let cells_mode = o.flag("cells");
    let h = grid.height() as i64;
    // Moving AI cell convention: x = column, y = row from the top.
    let to_cell = |p: DVec2| -> Result<(i64, i64), Fail> {
        if p.x.fract() != 0.0 || p.y.fract() != 0.0 {
            return Err(bad(format!("--cells: ({}, {}) must be whole cell coordinates", p.x, p.y)));
        }
        if p.x < 0.0 || p.y < 0.0 || p.x >= grid.width() as f64 || p.y >= h as f64 {
            return Err(bad(format!("--cells: cell ({}, {}) is off the {}x{} map", p.x, p.y, grid.width(), h)));
        }
        Ok((p.x as i64, h - 1 - p.y as i64))
    };
    let (g, s, t) = if cells_mode {
        (grid.clone(), to_cell(from)?, to_cell(to)?)
    } else {
        for (p, what) in [(from, "--from"), (to, "--to")] {
            if !grid.contains(p) {
                return Err(bad(format!("{what}: ({}, {}) is off the map", p.x, p.y)));
            }
        }
        (grid.inflate(inflation), grid.cell_of(from), grid.cell_of(to))
    };
    for (c, what) in [(s, "--from"), (t, "--to")] {
        if !g.contains_cell(c.0, c.1) {
            return Err(bad(format!(
                "{what}: cell ({}, {}) is off the {}x{} map",
                c.0,
                h - 1 - c.1,
                g.width(),
                g.height()
            )));
        }
    }
    let result = AStar::new().plan(&g, s, t);
    let scale = if cells_mode { 1.0 } else { g.resolution() };
    let json = o.flag("json");
    match result {
        Ok(p) => {
            let cells: Vec<[i64; 2]> = p.cells.iter().map(|&(x, y)| [x, h - 1 - y]).collect();
            if json {
                let mut v = serde_json::json!({ "found": true, "cost": p.cost * scale, "cells": cells });
                if !cells_mode {
                    let pts: Vec<[f64; 2]> = p
                        .cells
                        .iter()
                        .map(|&(x, y)| {
                            let c = g.cell_center(x, y);
                            [c.x, c.y]
                        })
                        .collect();
                    v["points"] = serde_json::json!(pts);
                }
                println!("{v}");
            } else {
                let unit = if cells_mode { "cells" } else { "m" };
                println!("path found: cost {:.5} {unit}, {} cells", p.cost * scale, cells.len());
            }
            Ok(())
        }
        Err(e) => {
            if json {
                println!(
                    "{}",
                    serde_json::json!({ "found": false, "cost": null, "cells": [], "reason": e.to_string() })
                );
            } else {
                println!("no path: {e}");
            }
            Err(Fail(1, "no path found".into()))
        }
    }
}

fn scen(args: &[String]) -> Result<(), Fail> {
    let o = parse_opts(args, &["json"], &["map"])?;
    let path = PathBuf::from(o.one_positional("scenario (.scen) file")?);
    let text = read_text(&path)?;
    let queries: Vec<ScenQuery> = parse_scen(&text).map_err(|e| bad(format!("{}: {e}", path.display())))?;
    let map_path = match o.value("map") {
        Some(m) => PathBuf::from(m),
        None => {
            let named = queries.first().map(|q| q.map.clone()).unwrap_or_default();
            let base = Path::new(&named).file_name().map(|f| f.to_os_string()).unwrap_or_default();
            dir_of(&path).join(base)
        }
    };
    let grid = avi_playground::formats::movingai::parse_map(&read_text(&map_path)?, 1.0, DVec2::ZERO)
        .map_err(|e| bad(format!("{}: {e}", map_path.display())))?;
    let h = grid.height() as i64;
    let mut astar = AStar::new();
    let (mut matched, mut worst) = (0usize, 0.0f64);
    let started = std::time::Instant::now();
    for (i, q) in queries.iter().enumerate() {
        if q.width != grid.width() || q.height != grid.height() {
            return Err(bad(format!(
                "{}: query {i} is for a {}x{} map, {} is {}x{}",
                path.display(),
                q.width,
                q.height,
                map_path.display(),
                grid.width(),
                grid.height()
            )));
        }
        let on_map = |c: (i64, i64)| c.0 >= 0 && c.1 >= 0 && c.0 < grid.width() as i64 && c.1 < h;
        if !on_map(q.start) || !on_map(q.goal) {
            return Err(bad(format!("{}: query {i} has a start or goal off the map", path.display())));
        }
        let cost = astar
            .plan(&grid, (q.start.0, h - 1 - q.start.1), (q.goal.0, h - 1 - q.goal.1))
            .map(|p| p.cost)
            .unwrap_or(f64::INFINITY);
        let err = (cost - q.optimal).abs();
        if err <= q.tolerance() {
            matched += 1;
        }
        worst = worst.max(err);
    }
    let ms = started.elapsed().as_secs_f64() * 1e3;
    if o.flag("json") {
        println!(
            "{}",
            serde_json::json!({ "queries": queries.len(), "matched": matched, "worst_abs_error": worst, "plan_ms_total": ms, "rule": RULE })
        );
    } else {
        println!("{} queries, {matched} matched the published optimum ({RULE}), worst error {worst:.6}, planning {ms:.2} ms in all", queries.len());
    }
    Ok(())
}
