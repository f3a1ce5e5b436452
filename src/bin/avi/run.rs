//! `avi run`: one scenario file, every robot's metrics as a table or JSON,
//! the telemetry streamed to a CSV file.

use crate::cli::{bad, load_scenario, Fail};
use crate::help;
use avi_playground::sim::controller::ControllerKind;
use avi_playground::sim::metrics::{RobotReport, CSV_HEADER};
use avi_playground::sim::world::World;
use avi_playground::sweep::apply_setting;
use clap::Args;
use std::path::PathBuf;

/// `avi run`'s options.
#[derive(Args)]
#[command(allow_negative_numbers = true)]
pub struct RunArgs {
    /// The scenario file (.json).
    scenario: PathBuf,
    /// Runs every robot with this controller (a compare scene: one of its pair).
    #[arg(long, value_name = "NAME", value_parser = help::parse_controller, help = help::controller_help())]
    controller: Option<ControllerKind>,
    #[arg(long = "set", value_name = "NAME=VALUE", help = help::set_help("VALUE"), long_help = help::set_long_help("VALUE"))]
    set: Vec<String>,
    /// Simulated seconds (above 0, at most 86400; default: the scene's).
    #[arg(long, value_name = "S", value_parser = parse_duration)]
    duration: Option<f64>,
    /// Prints the metrics as one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// Writes the telemetry, a row per robot and step, to FILE.
    #[arg(long, value_name = "FILE")]
    csv: Option<String>,
}

fn parse_duration(d: &str) -> Result<f64, String> {
    d.parse::<f64>()
        .ok()
        .filter(|d| d.is_finite() && *d > 0.0 && *d <= 86_400.0)
        .ok_or_else(|| format!("{d:?} must be a number of seconds above 0 and at most 86400"))
}

/// Runs `avi run`.
pub fn run(a: &RunArgs) -> Result<(), Fail> {
    let path = &a.scenario;
    let mut sc = load_scenario(path)?;
    // Every --set first, then one check of the whole scene (so a pair that
    // is only valid together can be given in either order).
    for v in &a.set {
        let (name, value) = v.split_once('=').ok_or_else(|| bad(format!("--set {v:?}: expected NAME=VALUE")))?;
        apply_setting(&mut sc.file.params, sc.file.defaults, name, value).map_err(|e| bad(format!("--set {e}")))?;
    }
    sc.validate().map_err(|e| bad(format!("--set: {e}")))?;
    if let Some(kind) = a.controller {
        sc = sc.with_controller(kind);
    } else if let Some(c) = sc.file.compare {
        let [a, b] = c.controllers.map(|k| k.name());
        eprintln!("avi: note: the scene is in compare mode ({a} against {b}); this runs it as written, --controller {a} or --controller {b} runs one of the pair");
    }
    let duration = a.duration.unwrap_or(sc.file.sim.duration_s);
    let mut world = World::new(&sc.world_spec());
    if let Some((i, e)) = world.plan_errors().into_iter().next() {
        return Err(bad(format!("{}: robots[{i}]: {e}", path.display())));
    }
    for (i, w) in world.goal_warnings() {
        eprintln!("avi: warning: robots[{i}]: {w}");
    }
    match &a.csv {
        Some(csv) => run_streaming_csv(csv, &mut world, sc.file.sim.dt, duration)
            .map_err(|e| Fail(1, format!("--csv {csv}: {e}")))?,
        None => {
            world.telemetry_every = 0;
            world.run(sc.file.sim.dt, duration);
        }
    }
    let reports = world.reports();
    if a.json {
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

fn yes(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "no"
    }
}

fn print_table(name: &str, t: f64, reports: &[RobotReport]) {
    println!("scenario {name}: {t:.2} s simulated");
    println!(
        "{:>3} {:<14} {:>7} {:>7} {:>7} {:>8} {:>8} {:>8} {:>4} {:>7} {:>7} {:>5} {:>8} {:>7} {:>7} {:>8} {:>7} {:>8} {:>7} {:>5}",
        "id", "controller", "reached", "time_s", "path_m", "xte_rms", "xte_max", "min_clr", "coll", "zone_s",
        "recov_s", "w_rev", "wdot_rms", "excess", "spin_s", "noprog_s", "plan_m", "due_s", "in_time", "stuck"
    );
    for r in reports {
        println!(
            "{:>3} {:<14} {:>7} {:>7} {:>7.2} {:>8.3} {:>8.3} {:>8.3} {:>4} {:>7.2} {:>7} {:>5} {:>8.3} {:>7.3} {:>7.2} {:>8.2} {:>7} {:>8} {:>7} {:>5}",
            r.id,
            r.controller,
            yes(r.reached_goal),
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
            yes(r.arrived_in_time),
            yes(r.stuck)
        );
    }
}
