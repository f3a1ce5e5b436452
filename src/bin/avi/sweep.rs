//! `avi sweep`: scenes x controllers x seeds x parameter values x variants,
//! run on every core, their rows streamed to CSV or JSON lines and their
//! summary printed; `--summarize` reads rows back.

use crate::cli::{bad, load_scenario, read_text, Fail};
use crate::help;
use avi_playground::formats::scenario::Scenario;
use avi_playground::sweep::rows::{read_rows, Format, Row, RowWriter};
use avi_playground::sweep::summary::{all_arrived, summarize, summarize_arrived, Summary};
use avi_playground::sweep::variants::Drawn;
use avi_playground::sweep::{Job, Shard, Sweep, SweepSpec, MAX_RUNS_PER_PROCESS};
use clap::Args;
use std::path::{Path, PathBuf};

/// `avi sweep`'s options. A sweep file's values are replaced by those given here.
#[derive(Args)]
#[command(allow_negative_numbers = true)]
pub struct SweepArgs {
    /// Scenes: preset names (paper-sim1, ...) or scenario files; with --summarize, the rows files to read back.
    #[arg(value_name = "SCENE")]
    pub scenes: Vec<String>,
    /// A sweep file (JSON) describing the sweep.
    #[arg(long, value_name = "SWEEP.json")]
    pub file: Option<PathBuf>,
    #[arg(long, value_name = "C,C", help = controllers_help())]
    pub controllers: Option<String>,
    /// Seeds: whole numbers and ranges, e.g. 1,2,5-8.
    #[arg(long, value_name = "LIST")]
    pub seeds: Option<String>,
    #[arg(long = "set", value_name = "NAME=V1,V2", help = help::set_help("V1,V2,..."), long_help = help::set_long_help("V1,V2,... (one run per value; several --set make a grid)"))]
    pub set: Vec<String>,
    /// Variants of each scene drawn at random (with --vary).
    #[arg(long, value_name = "N")]
    pub variants: Option<String>,
    #[arg(long, value_name = "NAME=A", help = help::vary_help(), long_help = help::vary_long_help())]
    pub vary: Vec<String>,
    /// Seed of the variants' draws.
    #[arg(long, value_name = "S")]
    pub variant_seed: Option<String>,
    /// Simulated seconds of every run (default: each scene's).
    #[arg(long, value_name = "S")]
    pub duration: Option<String>,
    /// Runs shard K of N (1 <= K <= N) of the run list.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Threads (1 to 1024; default: every core).
    #[arg(long, value_name = "N", value_parser = parse_threads)]
    pub threads: Option<usize>,
    /// Writes the rows as CSV to FILE (- for stdout).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<String>,
    /// Writes the rows as JSON lines to FILE (- for stdout).
    #[arg(long, value_name = "FILE")]
    pub jsonl: Option<String>,
    /// Summarizes the runs that arrived only.
    #[arg(long)]
    pub only_arrived: bool,
    /// Writes the summary as JSON to FILE too.
    #[arg(long, value_name = "FILE")]
    pub summary_json: Option<String>,
    /// Writes each drawn variant as a scenario file to DIR.
    #[arg(long, value_name = "DIR")]
    pub export_variants: Option<PathBuf>,
    /// No progress on stderr.
    #[arg(long)]
    pub quiet: bool,
    /// Reads the rows files given as SCENEs back and summarizes them (with --only-arrived and --summary-json only).
    #[arg(long)]
    pub summarize: bool,
    /// Writes a report to DIR: index.html with SVG figures (paired differences as forest plots, each controller's runs as box plots, arrivals and collisions per scene), and each figure as an SVG file.
    #[arg(long, value_name = "DIR")]
    pub report: Option<PathBuf>,
}

fn controllers_help() -> String {
    format!(
        "Controllers, comma-separated, among {} (default: adaptive and conventional)",
        help::controller_names().join(", ")
    )
}

fn parse_threads(t: &str) -> Result<usize, String> {
    t.parse::<usize>()
        .ok()
        .filter(|&t| (1..=1024).contains(&t))
        .ok_or_else(|| format!("{t:?} must be a whole number from 1 to 1024"))
}

impl SweepArgs {
    /// The options given that `--summarize` does not take, by name.
    fn run_only_options(&self) -> Vec<&'static str> {
        let given = [
            ("--file", self.file.is_some()),
            ("--controllers", self.controllers.is_some()),
            ("--seeds", self.seeds.is_some()),
            ("--set", !self.set.is_empty()),
            ("--variants", self.variants.is_some()),
            ("--vary", !self.vary.is_empty()),
            ("--variant-seed", self.variant_seed.is_some()),
            ("--duration", self.duration.is_some()),
            ("--shard", self.shard.is_some()),
            ("--threads", self.threads.is_some()),
            ("--csv", self.csv.is_some()),
            ("--jsonl", self.jsonl.is_some()),
            ("--export-variants", self.export_variants.is_some()),
        ];
        given.iter().filter(|(_, on)| *on).map(|(n, _)| *n).collect()
    }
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

/// The `--set NAME=V1,V2` grid of the command line into `spec`.
fn set_grid(spec: &mut SweepSpec, sets: &[String]) -> Result<(), Fail> {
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
    Ok(())
}

/// The `--variants N --vary NAME=A` of the command line into `spec`.
fn variants(spec: &mut SweepSpec, a: &SweepArgs) -> Result<(), Fail> {
    if let Some(n) = &a.variants {
        spec.variants =
            Some(n.parse().map_err(|_| bad(format!("--variants: {n:?} is not a whole number of variants")))?);
    }
    if !a.vary.is_empty() {
        spec.vary = Default::default();
    }
    for item in a.vary.iter().flat_map(|v| v.split(',')) {
        let (name, x) = item.split_once('=').ok_or_else(|| bad(format!("--vary {item:?}: expected NAME=A")))?;
        let x: f64 = x.trim().parse().map_err(|_| bad(format!("--vary {}: {x:?} is not a number", name.trim())))?;
        spec.vary.set(name.trim(), x).map_err(|e| bad(format!("--{e}")))?;
    }
    if let Some(s) = &a.variant_seed {
        spec.variant_seed = s.parse().map_err(|_| bad(format!("--variant-seed: {s:?} is not a whole number")))?;
    }
    Ok(())
}

/// A sweep from a sweep file and the command line (the command line's values replace the file's).
fn sweep_spec(a: &SweepArgs) -> Result<SweepSpec, Fail> {
    let mut spec = match &a.file {
        Some(f) => avi_playground::formats::scenario::parse_json::<SweepSpec>(&read_text(f)?)
            .map_err(|e| bad(format!("--file {}: {e}", f.display())))?,
        None => SweepSpec::default(),
    };
    if !a.scenes.is_empty() {
        spec.scenes = a.scenes.clone();
    }
    if let Some(c) = &a.controllers {
        spec.controllers = c.split(',').map(|x| x.trim().to_string()).collect();
    }
    if let Some(s) = &a.seeds {
        spec.seeds = parse_list(s, "--seeds")?;
    }
    set_grid(&mut spec, &a.set)?;
    variants(&mut spec, a)?;
    if let Some(d) = &a.duration {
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

fn summary_of(rows: &[Row], a: &SweepArgs) -> Result<Summary, String> {
    if a.only_arrived {
        summarize_arrived(rows)
    } else {
        summarize(rows)
    }
}

fn write_summary(s: &Summary, a: &SweepArgs, to_stderr: bool) -> Result<(), Fail> {
    if to_stderr {
        eprint!("{}", s.table());
    } else {
        print!("{}", s.table());
    }
    if let Some(f) = &a.summary_json {
        let text = serde_json::to_string_pretty(s).map_err(|e| Fail(1, format!("--summary-json: {e}")))?;
        std::fs::write(f, text + "\n").map_err(|e| Fail(1, format!("--summary-json {f}: {e}")))?;
    }
    Ok(())
}

/// `avi sweep --summarize`: rows read back and summarized.
fn summarize_files(a: &SweepArgs) -> Result<(), Fail> {
    if let Some(k) = a.run_only_options().first() {
        return Err(bad(format!("--summarize reads rows back; {k} does not apply")));
    }
    if a.scenes.is_empty() {
        return Err(bad("--summarize needs the CSV or JSON-lines files of a sweep"));
    }
    let mut rows = vec![];
    for f in &a.scenes {
        rows.extend(read_rows(&read_text(Path::new(f))?, f).map_err(bad)?);
    }
    let s = summary_of(&rows, a).map_err(bad)?;
    // Every row read counts (invalid and failed runs too, which --only-arrived leaves out of `s.rows`).
    if rows.len() < s.of {
        eprintln!("avi: warning: {} of the sweep's {} runs are in these files", rows.len(), s.of);
    }
    write_summary(&s, a, false)?;
    report(a, &rows, &s, vec![])
}

/// `--report DIR`, when given; `defaults` are the scenes' versions of the defaults (when known).
fn report(a: &SweepArgs, rows: &[Row], s: &Summary, defaults: Vec<(String, String)>) -> Result<(), Fail> {
    let Some(dir) = &a.report else { return Ok(()) };
    // With --only-arrived every figure shows the runs the summary kept.
    let kept: Vec<Row>;
    let rows = if a.only_arrived {
        kept = rows.iter().filter(|r| all_arrived(r)).cloned().collect();
        &kept
    } else {
        rows
    };
    crate::report::write(dir, rows, s, "avi sweep report", defaults, a.quiet)
}

/// A row that could not be written: to stdout whose reader stopped reading
/// (`avi sweep --jsonl - | head`), a quiet end as the panic hook's;
/// otherwise exit 1 naming the output.
fn write_failure(path: &str, e: &std::io::Error) -> Fail {
    if path == "-" && e.kind() == std::io::ErrorKind::BrokenPipe {
        crate::cli::end_for_closed_pipe();
    }
    Fail(1, format!("{path}: {e}"))
}

/// The row writers of `--csv` and `--jsonl`, with their paths.
fn writers(a: &SweepArgs, sweep: &Sweep) -> Result<Vec<(RowWriter, String)>, Fail> {
    let outputs: Vec<(Format, &String)> = [(Format::Csv, a.csv.as_ref()), (Format::Jsonl, a.jsonl.as_ref())]
        .into_iter()
        .filter_map(|(f, p)| Some((f, p?)))
        .collect();
    if outputs.iter().filter(|(_, p)| p.as_str() == "-").count() > 1 {
        return Err(bad("--csv - and --jsonl -: only one of them can go to stdout"));
    }
    let mut out = vec![];
    for (format, path) in outputs {
        let w =
            RowWriter::new(format, row_output(path)?, &sweep.set_names).map_err(|e| Fail(1, format!("{path}: {e}")))?;
        out.push((w, path.clone()));
    }
    Ok(out)
}

/// The shard of `--shard` and the thread count of `--threads`, checked against the per-process cap.
fn shard_and_threads(a: &SweepArgs, sweep: &Sweep) -> Result<(Shard, usize), Fail> {
    let shard = match &a.shard {
        Some(s) => Shard::parse(s).map_err(|e| bad(format!("--shard {e}")))?,
        None => Shard { k: 1, n: 1 },
    };
    let threads = a.threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let mine = sweep.len() / shard.n + usize::from(shard.k - 1 < sweep.len() % shard.n);
    if mine > MAX_RUNS_PER_PROCESS {
        return Err(bad(format!(
            "this process would run {mine} runs, more than {MAX_RUNS_PER_PROCESS}: split the sweep with --shard K/N"
        )));
    }
    Ok((shard, threads))
}

/// Runs `avi sweep`.
pub fn sweep(a: &SweepArgs) -> Result<(), Fail> {
    if a.summarize {
        return summarize_files(a);
    }
    let spec = sweep_spec(a)?;
    let sweep = Sweep::new(&spec, load_scene).map_err(bad)?;
    let (shard, threads) = shard_and_threads(a, &sweep)?;
    let jobs: Vec<Job> = sweep.shard_jobs(shard);
    let mut writers = writers(a, &sweep)?;
    if !a.quiet {
        let part = if shard.n > 1 {
            format!(", shard {}/{}: {} of them", shard.k, shard.n, jobs.len())
        } else {
            String::new()
        };
        eprintln!(
            "avi: sweep of {} runs{part}, on {threads} thread{}",
            sweep.len(),
            if threads == 1 { "" } else { "s" }
        );
    }
    let started = std::time::Instant::now();
    let mut rows = Vec::with_capacity(jobs.len());
    let export = a.export_variants.clone();
    if let Some(dir) = &export {
        std::fs::create_dir_all(dir).map_err(|e| Fail(1, format!("--export-variants {}: {e}", dir.display())))?;
    }
    let exporting = |d: &Drawn, label: &str| -> Result<(), Fail> {
        let (Some(dir), Ok(sc)) = (&export, &d.scene) else { return Ok(()) };
        let stem = Path::new(label).file_stem().map_or("scene".into(), |s| s.to_string_lossy().into_owned());
        let path = dir.join(format!("{stem}-{}.json", d.k));
        std::fs::write(&path, sc.to_json()).map_err(|e| Fail(1, format!("--export-variants {}: {e}", path.display())))
    };
    execute(&sweep, &jobs, threads, !a.quiet, &exporting, &mut |row: Row| {
        for (w, path) in writers.iter_mut() {
            w.write(&row).map_err(|e| write_failure(path, &e))?;
        }
        rows.push(row);
        Ok(())
    })?;
    let secs = started.elapsed().as_secs_f64();
    if !a.quiet {
        eprintln!("avi: {} runs in {secs:.2} s: {:.1} runs/s", rows.len(), rows.len() as f64 / secs.max(1e-9));
    }
    let s = summary_of(&rows, a).map_err(|e| Fail(1, e))?;
    let stdout_taken = [&a.csv, &a.jsonl].iter().any(|p| p.as_deref() == Some("-"));
    write_summary(&s, a, stdout_taken)?;
    let defaults =
        sweep.scenes.iter().map(|sc| (format!("defaults of {}", sc.label), sc.scenario.file.defaults.to_string()));
    report(a, &rows, &s, defaults.collect())
}

/// A progress bar of `n` runs on stderr when it is a terminal and `progress` is set; else a hidden one.
fn progress_bar(progress: bool, n: usize) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if !(progress && std::io::stderr().is_terminal()) {
        return indicatif::ProgressBar::hidden();
    }
    let b = indicatif::ProgressBar::new(n as u64);
    b.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {per_sec}, {eta} left")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    b
}

/// Runs `jobs` on `threads` threads (rayon), variants drawn first, and hands
/// each row to `emit` in run-list order as soon as it and those before it are
/// done (so the output is the same for every thread count); a progress bar
/// on stderr when it is a terminal and `progress` is set.
fn execute(
    sweep: &Sweep,
    jobs: &[Job],
    threads: usize,
    progress: bool,
    export: &dyn Fn(&Drawn, &str) -> Result<(), Fail>,
    emit: &mut dyn FnMut(Row) -> Result<(), Fail>,
) -> Result<(), Fail> {
    use rayon::prelude::*;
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
    let bar = progress_bar(progress, jobs.len());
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
