//! `avi`: the headless runner. `avi run`, `avi plan`, `avi scen`, `avi sweep`, `avi suite`; see `avi help`.

use avi_playground::formats::movingai::{parse_scen, ScenQuery};
use avi_playground::formats::scenario::{load_map, DirSource, MapSpec, Scenario};
use avi_playground::sim::astar::AStar;
use avi_playground::sim::controller::ControllerKind;
use avi_playground::sim::grid::Grid;
use avi_playground::sim::metrics::{RobotReport, CSV_HEADER};
use avi_playground::sim::world::World;
use avi_playground::sweep::rows::{read_rows, Format, Row, RowWriter};
use avi_playground::sweep::suite::{family_results, family_table, generate, Half, Manifest, Options, Split};
use avi_playground::sweep::summary::{summarize, summarize_arrived, Summary};
use avi_playground::sweep::variants::Drawn;
use avi_playground::sweep::{apply_setting, Job, Shard, Sweep, SweepSpec, MAX_RUNS_PER_PROCESS};
use glam::DVec2;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

const USAGE: &str = "usage:
  avi run SCENARIO.json [--controller adaptive|conventional|goal_attracted] [--set NAME=VALUE]... [--duration S] [--json] [--csv FILE]
  avi plan --map FILE --from X,Y --to X,Y [--cells] [--json]
  avi scen FILE.map.scen [--map FILE.map] [--json]
  avi sweep [SCENE...] [--file SWEEP.json] [--controllers C,C] [--seeds LIST] [--set NAME=V1,V2]... [--variants N --vary NAME=A]... [--variant-seed S] [--duration S] [--shard K/N] [--threads N] [--csv FILE|-] [--jsonl FILE|-] [--only-arrived] [--summary-json FILE] [--export-variants DIR] [--quiet]
  avi sweep --summarize FILE... [--only-arrived] [--summary-json FILE]
  avi suite generate --out DIR [--seed S] [--half choose|report|all] [--count N] [--max-robots N] [--max-plan M]
  avi suite summarize --manifest DIR/manifest.json ROWS... [--json FILE]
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
        Some("sweep") => sweep(&args[1..]),
        Some("suite") => suite(&args[1..]),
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
        apply_setting(&mut sc.file.params, sc.file.defaults, name, value).map_err(|e| bad(format!("--set {e}")))?;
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
    let mut world = World::new(&sc.world_spec());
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
        "{:>3} {:<14} {:>7} {:>7} {:>7} {:>8} {:>8} {:>8} {:>4} {:>7} {:>7} {:>5} {:>8} {:>7} {:>7} {:>8} {:>7} {:>8} {:>7} {:>5}",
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
        "excess",
        "spin_s",
        "noprog_s",
        "plan_m",
        "due_s",
        "in_time",
        "stuck"
    );
    for r in reports {
        println!(
            "{:>3} {:<14} {:>7} {:>7} {:>7.2} {:>8.3} {:>8.3} {:>8.3} {:>4} {:>7.2} {:>7} {:>5} {:>8.3} {:>7.3} {:>7.2} {:>8.2} {:>7} {:>8} {:>7} {:>5}",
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
            r.excess_turning_rad,
            r.turn_in_place_max_s,
            r.no_progress_max_s,
            opt(r.first_plan_length_m, 2),
            opt(r.arrival_deadline_s, 1),
            if r.arrived_in_time { "yes" } else { "no" },
            if r.stuck { "yes" } else { "no" }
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

/// The whole numbers of a list such as `1,2,5-8` (ranges inclusive, as a batch scheduler's arrays).
fn parse_list(s: &str, what: &str) -> Result<Vec<u64>, Fail> {
    let bad_item = |p: &str| bad(format!("{what}: {p:?} is not a whole number or a range A-B"));
    let mut out = vec![];
    for p in s.split(',').map(str::trim) {
        match p.split_once('-') {
            Some((a, b)) => {
                let (a, b): (u64, u64) =
                    (a.trim().parse().map_err(|_| bad_item(p))?, b.trim().parse().map_err(|_| bad_item(p))?);
                if a > b || b - a >= 1_000_000 {
                    return Err(bad(format!("{what}: {p:?} must be a range A-B with A <= B, at most a million long")));
                }
                out.extend(a..=b);
            }
            None => out.push(p.parse().map_err(|_| bad_item(p))?),
        }
    }
    Ok(out)
}

/// A scene of a sweep: a preset name, else a scenario file.
fn load_scene(name: &str) -> Result<Scenario, String> {
    if avi_playground::formats::presets::json(name).is_some() {
        return avi_playground::formats::presets::load(name);
    }
    let path = Path::new(name);
    if !path.exists() {
        let presets = avi_playground::formats::presets::names().join(", ");
        return Err(format!("no preset of that name ({presets}) and no such file"));
    }
    load_scenario(path).map_err(|Fail(_, m)| m)
}

/// A sweep from a sweep file and the command line (the command line's values replace the file's).
fn sweep_spec(o: &Opts) -> Result<SweepSpec, Fail> {
    let mut spec = match o.value("file") {
        Some(f) => avi_playground::formats::scenario::parse_json::<SweepSpec>(&read_text(Path::new(f))?)
            .map_err(|e| bad(format!("--file {f}: {e}")))?,
        None => SweepSpec::default(),
    };
    if !o.positional.is_empty() {
        spec.scenes = o.positional.clone();
    }
    if let Some(c) = o.value("controllers") {
        spec.controllers = c.split(',').map(|x| x.trim().to_string()).collect();
    }
    if let Some(s) = o.value("seeds") {
        spec.seeds = parse_list(s, "--seeds")?;
    }
    let sets: Vec<&str> = o.values.iter().filter(|(k, _)| k == "set").map(|(_, v)| v.as_str()).collect();
    if !sets.is_empty() {
        spec.set.clear();
    }
    for v in sets {
        let (name, values) = v.split_once('=').ok_or_else(|| bad(format!("--set {v:?}: expected NAME=V1,V2,...")))?;
        let name = name.trim().to_string();
        if spec.set.contains_key(&name) {
            return Err(bad(format!("--set {name}: given twice; list its values in one --set {name}=V1,V2")));
        }
        spec.set.insert(name, values.split(',').map(|x| serde_json::Value::String(x.trim().into())).collect());
    }
    if let Some(n) = o.value("variants") {
        spec.variants =
            Some(n.parse().map_err(|_| bad(format!("--variants: {n:?} is not a whole number of variants")))?);
    }
    let varies: Vec<&str> = o.values.iter().filter(|(k, _)| k == "vary").map(|(_, v)| v.as_str()).collect();
    if !varies.is_empty() {
        spec.vary = Default::default();
    }
    for item in varies.iter().flat_map(|v| v.split(',')) {
        let (name, a) = item.split_once('=').ok_or_else(|| bad(format!("--vary {item:?}: expected NAME=A")))?;
        let a: f64 = a.trim().parse().map_err(|_| bad(format!("--vary {}: {a:?} is not a number", name.trim())))?;
        spec.vary.set(name.trim(), a).map_err(|e| bad(format!("--{e}")))?;
    }
    if let Some(s) = o.value("variant-seed") {
        spec.variant_seed = s.parse().map_err(|_| bad(format!("--variant-seed: {s:?} is not a whole number")))?;
    }
    if let Some(d) = o.value("duration") {
        spec.duration_s = Some(d.parse().map_err(|_| bad(format!("--duration: {d:?} is not a number of seconds")))?);
    }
    Ok(spec)
}

/// Where rows go: a file, or stdout for `-`.
fn row_output(path: &str) -> Result<Box<dyn std::io::Write>, Fail> {
    if path == "-" {
        return Ok(Box::new(std::io::stdout()));
    }
    let f = std::fs::File::create(path).map_err(|e| Fail(1, format!("{path}: {e}")))?;
    Ok(Box::new(std::io::BufWriter::new(f)))
}

fn summary_of(rows: &[Row], o: &Opts) -> Result<Summary, String> {
    if o.flag("only-arrived") {
        summarize_arrived(rows)
    } else {
        summarize(rows)
    }
}

fn write_summary(s: &Summary, o: &Opts, to_stderr: bool) -> Result<(), Fail> {
    if to_stderr {
        eprint!("{}", s.table());
    } else {
        print!("{}", s.table());
    }
    if let Some(f) = o.value("summary-json") {
        let text = serde_json::to_string_pretty(s).map_err(|e| Fail(1, format!("--summary-json: {e}")))?;
        std::fs::write(f, text + "\n").map_err(|e| Fail(1, format!("--summary-json {f}: {e}")))?;
    }
    Ok(())
}

fn sweep(args: &[String]) -> Result<(), Fail> {
    let o = parse_opts(
        args,
        &["quiet", "summarize", "only-arrived"],
        &[
            "file",
            "controllers",
            "seeds",
            "set",
            "variants",
            "vary",
            "variant-seed",
            "duration",
            "shard",
            "threads",
            "csv",
            "jsonl",
            "summary-json",
            "export-variants",
        ],
    )?;
    if o.flag("summarize") {
        if let Some((k, _)) = o.values.iter().find(|(k, _)| k != "summary-json") {
            return Err(bad(format!("--summarize reads rows back; --{k} does not apply")));
        }
        if o.positional.is_empty() {
            return Err(bad("--summarize needs the CSV or JSON-lines files of a sweep"));
        }
        let mut rows = vec![];
        for f in &o.positional {
            rows.extend(read_rows(&read_text(Path::new(f))?, f).map_err(bad)?);
        }
        let s = summary_of(&rows, &o).map_err(bad)?;
        // Every row read counts (invalid and failed runs too, which --only-arrived leaves out of `s.rows`).
        if rows.len() < s.of {
            eprintln!("avi: warning: {} of the sweep's {} runs are in these files", rows.len(), s.of);
        }
        return write_summary(&s, &o, false);
    }
    let spec = sweep_spec(&o)?;
    let sweep = Sweep::new(&spec, load_scene).map_err(bad)?;
    let shard = match o.value("shard") {
        Some(s) => Shard::parse(s).map_err(|e| bad(format!("--shard {e}")))?,
        None => Shard { k: 1, n: 1 },
    };
    let threads = match o.value("threads") {
        Some(t) => t
            .parse::<usize>()
            .ok()
            .filter(|&t| (1..=1024).contains(&t))
            .ok_or_else(|| bad(format!("--threads: {t:?} must be a whole number from 1 to 1024")))?,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let mine = sweep.len() / shard.n + usize::from(shard.k - 1 < sweep.len() % shard.n);
    if mine > MAX_RUNS_PER_PROCESS {
        return Err(bad(format!(
            "this process would run {mine} runs, more than {MAX_RUNS_PER_PROCESS}: split the sweep with --shard K/N"
        )));
    }
    let jobs: Vec<Job> = sweep.shard_jobs(shard);
    debug_assert_eq!(jobs.len(), mine);
    let outputs: Vec<(Format, &str)> = [(Format::Csv, o.value("csv")), (Format::Jsonl, o.value("jsonl"))]
        .into_iter()
        .filter_map(|(f, p)| Some((f, p?)))
        .collect();
    if outputs.iter().filter(|(_, p)| *p == "-").count() > 1 {
        return Err(bad("--csv - and --jsonl -: only one of them can go to stdout"));
    }
    let mut writers = vec![];
    for (format, path) in &outputs {
        let w = RowWriter::new(*format, row_output(path)?, &sweep.set_names)
            .map_err(|e| Fail(1, format!("{path}: {e}")))?;
        writers.push((w, *path));
    }
    let quiet = o.flag("quiet");
    if !quiet {
        eprintln!(
            "avi: sweep of {} runs{}, on {threads} thread{}",
            sweep.len(),
            if shard.n > 1 {
                format!(", shard {}/{}: {} of them", shard.k, shard.n, jobs.len())
            } else {
                String::new()
            },
            if threads == 1 { "" } else { "s" }
        );
    }
    let started = std::time::Instant::now();
    let mut rows = Vec::with_capacity(jobs.len());
    let export = o.value("export-variants").map(PathBuf::from);
    if let Some(dir) = &export {
        std::fs::create_dir_all(dir).map_err(|e| Fail(1, format!("--export-variants {}: {e}", dir.display())))?;
    }
    let exporting = |d: &Drawn, label: &str| -> Result<(), Fail> {
        let (Some(dir), Ok(sc)) = (&export, &d.scene) else { return Ok(()) };
        let stem = Path::new(label).file_stem().map_or("scene".into(), |s| s.to_string_lossy().into_owned());
        let path = dir.join(format!("{stem}-{}.json", d.k));
        std::fs::write(&path, sc.to_json()).map_err(|e| Fail(1, format!("--export-variants {}: {e}", path.display())))
    };
    execute(&sweep, &jobs, threads, !quiet, &exporting, &mut |row: Row| {
        for (w, path) in writers.iter_mut() {
            w.write(&row).map_err(|e| Fail(1, format!("{path}: {e}")))?;
        }
        rows.push(row);
        Ok(())
    })?;
    let secs = started.elapsed().as_secs_f64();
    if !quiet {
        eprintln!("avi: {} runs in {secs:.2} s: {:.1} runs/s", rows.len(), rows.len() as f64 / secs.max(1e-9));
    }
    let s = summary_of(&rows, &o).map_err(|e| Fail(1, e))?;
    write_summary(&s, &o, outputs.iter().any(|(_, p)| *p == "-"))
}

/// Runs `jobs` on `threads` threads (rayon), variants drawn first, and hands
/// each row to `emit` in run-list order as soon as it and those before it are
/// done (so the output is the same for every thread count); a progress bar
/// on stderr when it is a terminal and `progress` is set.
#[cfg(not(target_arch = "wasm32"))]
fn execute(
    sweep: &Sweep,
    jobs: &[Job],
    threads: usize,
    progress: bool,
    export: &dyn Fn(&Drawn, &str) -> Result<(), Fail>,
    emit: &mut dyn FnMut(Row) -> Result<(), Fail>,
) -> Result<(), Fail> {
    use rayon::prelude::*;
    use std::io::IsTerminal;
    use std::sync::atomic::{AtomicBool, Ordering};
    let pool =
        rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| Fail(1, format!("--threads: {e}")))?;
    let mut needed: Vec<(usize, u32)> = jobs.iter().map(|j| (j.scene, j.variant)).collect();
    needed.sort_unstable();
    needed.dedup();
    let drawn: Vec<_> = pool.install(|| needed.par_iter().map(|&(s, k)| sweep.draw(s, k)).collect());
    for (d, &(s, _)) in drawn.iter().zip(&needed) {
        export(d, &sweep.scenes[s].label)?;
    }
    let variant = |j: &Job| &drawn[needed.binary_search(&(j.scene, j.variant)).unwrap_or_default()];
    let bar = if progress && std::io::stderr().is_terminal() {
        let b = indicatif::ProgressBar::new(jobs.len() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {per_sec}, {eta} left")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    } else {
        indicatif::ProgressBar::hidden()
    };
    let stop = AtomicBool::new(false);
    let (tx, rx) = std::sync::mpsc::channel::<(usize, Row)>();
    let result = std::thread::scope(|scope| {
        scope.spawn(|| {
            pool.install(|| {
                // par_bridge hands out the runs in order, so rows finish nearly in order.
                jobs.iter().enumerate().par_bridge().for_each_with(tx, |tx, (pos, job)| {
                    if !stop.load(Ordering::Relaxed) {
                        let _ = tx.send((pos, sweep.run(job, variant(job))));
                    }
                })
            })
        });
        let mut pending = std::collections::BTreeMap::new();
        let mut next = 0;
        for (pos, row) in rx {
            bar.inc(1);
            pending.insert(pos, row);
            while let Some(row) = pending.remove(&next) {
                if let Err(e) = emit(row) {
                    stop.store(true, Ordering::Relaxed);
                    return Err(e);
                }
                next += 1;
            }
        }
        Ok(())
    });
    bar.finish_and_clear();
    result
}

/// `avi sweep` runs natively only (the wasm32 build of the runner has no threads).
#[cfg(target_arch = "wasm32")]
fn execute(
    _: &Sweep,
    _: &[Job],
    _: usize,
    _: bool,
    _: &dyn Fn(&Drawn, &str) -> Result<(), Fail>,
    _: &mut dyn FnMut(Row) -> Result<(), Fail>,
) -> Result<(), Fail> {
    Err(bad("avi sweep runs natively only"))
}

fn suite(args: &[String]) -> Result<(), Fail> {
    match args.first().map(String::as_str) {
        Some("generate") => suite_generate(&args[1..]),
        Some("summarize") => suite_summarize(&args[1..]),
        Some(other) => Err(bad(format!("suite {other:?}: expected generate or summarize"))),
        None => Err(bad("suite: expected generate or summarize")),
    }
}

/// A whole number option: `--name N` with N at least 1.
fn whole(o: &Opts, name: &str) -> Result<Option<usize>, Fail> {
    o.value(name)
        .map(|v| {
            v.parse::<usize>()
                .ok()
                .filter(|&n| n >= 1)
                .ok_or_else(|| bad(format!("--{name}: {v:?} must be a whole number of at least 1")))
        })
        .transpose()
}

/// `avi suite generate`: the scenes of the split's halves in DIR/scenes (the
/// benchmark maps they name in DIR/scenes/maps), and DIR/manifest.json.
fn suite_generate(args: &[String]) -> Result<(), Fail> {
    let o = parse_opts(args, &["quiet"], &["out", "seed", "half", "count", "max-robots", "max-plan"])?;
    if let Some(p) = o.positional.first() {
        return Err(bad(format!("unexpected argument {p:?}")));
    }
    let out = PathBuf::from(o.value("out").ok_or_else(|| bad("--out DIR is required"))?);
    let mut opts = Options::default();
    if let Some(s) = o.value("seed") {
        opts.seed = s.parse().map_err(|_| bad(format!("--seed: {s:?} is not a whole number")))?;
    }
    if let Some(h) = o.value("half") {
        opts.halves = Half::parse_list(h).map_err(|e| bad(format!("--half: {e}")))?;
    }
    opts.count = whole(&o, "count")?;
    opts.max_robots = whole(&o, "max-robots")?;
    if let Some(m) = o.value("max-plan") {
        opts.max_plan_m = Some(m.parse().map_err(|_| bad(format!("--max-plan: {m:?} is not a number of metres")))?);
    }
    opts.validate().map_err(|e| bad(format!("--{e}")))?;
    let split = Split::committed().map_err(|e| Fail(1, e))?;
    let scenes = out.join("scenes");
    let held = std::fs::read_dir(&scenes)
        .map(|d| d.filter_map(Result::ok).any(|e| e.path().extension().is_some_and(|x| x == "json")))
        .unwrap_or(false);
    if held {
        return Err(bad(format!(
            "--out {}: {} holds scenes already; give a new or empty folder",
            out.display(),
            scenes.display()
        )));
    }
    let started = std::time::Instant::now();
    let suite = generate(&split, &opts).map_err(|e| Fail(1, e))?;
    let write = |path: &Path, text: &str| -> Result<(), Fail> {
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| Fail(1, format!("{}: {e}", dir.display())))?;
        }
        std::fs::write(path, text).map_err(|e| Fail(1, format!("{}: {e}", path.display())))
    };
    for (name, text) in &suite.map_files {
        write(&scenes.join(name), text)?;
    }
    for s in &suite.scenes {
        write(&scenes.join(s.file_name()), &s.json())?;
    }
    let manifest = suite.manifest();
    let text = serde_json::to_string_pretty(&manifest).map_err(|e| Fail(1, format!("manifest: {e}")))?;
    write(&out.join("manifest.json"), &(text + "\n"))?;
    if !o.flag("quiet") {
        print!("{}", manifest.totals_table());
        let robots: usize = manifest.scenes.iter().map(|s| s.robots).sum();
        eprintln!(
            "avi: {} scenes ({robots} robots) in {}, their manifest in {}, in {:.1} s; run them with avi sweep {}/*.json",
            suite.scenes.len(),
            scenes.display(),
            out.join("manifest.json").display(),
            started.elapsed().as_secs_f64(),
            scenes.display()
        );
    }
    Ok(())
}

/// `avi suite summarize`: a sweep's rows of suite scenes, per family (from the manifest) and controller.
fn suite_summarize(args: &[String]) -> Result<(), Fail> {
    let o = parse_opts(args, &[], &["manifest", "json"])?;
    let path = o.value("manifest").ok_or_else(|| bad("--manifest DIR/manifest.json is required"))?;
    let manifest = Manifest::parse(&read_text(Path::new(path))?).map_err(|e| bad(format!("{path}: {e}")))?;
    if o.positional.is_empty() {
        return Err(bad("suite summarize needs the CSV or JSON-lines rows of a sweep of the suite's scenes"));
    }
    let mut rows = vec![];
    for f in &o.positional {
        rows.extend(read_rows(&read_text(Path::new(f))?, f).map_err(bad)?);
    }
    let results = family_results(&rows, &manifest).map_err(bad)?;
    print!("{}", family_table(&results));
    if let Some(f) = o.value("json") {
        let text = serde_json::to_string_pretty(&results).map_err(|e| Fail(1, format!("--json: {e}")))?;
        std::fs::write(f, text + "\n").map_err(|e| Fail(1, format!("--json {f}: {e}")))?;
    }
    Ok(())
}
