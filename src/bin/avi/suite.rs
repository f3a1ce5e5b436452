//! `avi suite`: the generalisation suite's scenes generated to a folder, and
//! a sweep of them summarized per family.

use crate::cli::{bad, read_text, Fail};
use avi_playground::sweep::report::regroup;
use avi_playground::sweep::rows::read_rows;
use avi_playground::sweep::suite::{family_results, family_table, generate, Half, Manifest, Options, Split};
use avi_playground::sweep::summary::summarize;
use clap::{Args, Subcommand};
use std::path::{Path, PathBuf};

/// `avi suite`'s subcommands.
#[derive(Subcommand)]
pub enum SuiteCommand {
    /// Writes the scenes of the split's halves to DIR/scenes (the benchmark maps they name to DIR/scenes/maps) and DIR/manifest.json.
    Generate(GenerateArgs),
    /// Summarizes a sweep's rows of suite scenes per family (from the manifest) and controller.
    Summarize(SummarizeArgs),
}

/// `avi suite generate`'s options.
#[derive(Args)]
#[command(allow_negative_numbers = true)]
pub struct GenerateArgs {
    /// The folder to write to (new or empty of scenes).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// The seed of the scenes' draws.
    #[arg(long, value_name = "S")]
    seed: Option<String>,
    /// Which half of the split: choose, report or all.
    #[arg(long, value_name = "HALF")]
    half: Option<String>,
    /// Scenes per family and half (at least 1; default: the suite's).
    #[arg(long, value_name = "N", value_parser = whole)]
    count: Option<usize>,
    /// Most robots in a scene (at least 1).
    #[arg(long, value_name = "N", value_parser = whole)]
    max_robots: Option<usize>,
    /// Longest first plan of a robot, m.
    #[arg(long, value_name = "M")]
    max_plan: Option<String>,
    /// No table and no summary line.
    #[arg(long)]
    quiet: bool,
}

/// `avi suite summarize`'s options.
#[derive(Args)]
#[command(allow_negative_numbers = true)]
pub struct SummarizeArgs {
    /// The suite's manifest (DIR/manifest.json of `avi suite generate`).
    #[arg(long, value_name = "FILE")]
    manifest: PathBuf,
    /// The CSV or JSON-lines rows of a sweep of the suite's scenes.
    #[arg(value_name = "ROWS", required = true)]
    rows: Vec<String>,
    /// Writes the per-family results as JSON to FILE too.
    #[arg(long, value_name = "FILE")]
    json: Option<String>,
    /// Writes a report to DIR (as `avi sweep --report`), a row per family.
    #[arg(long, value_name = "DIR")]
    report: Option<PathBuf>,
}

/// A whole number of at least 1.
fn whole(v: &str) -> Result<usize, String> {
    v.parse::<usize>().ok().filter(|&n| n >= 1).ok_or_else(|| format!("{v:?} must be a whole number of at least 1"))
}

/// Runs `avi suite`.
pub fn suite(c: &SuiteCommand) -> Result<(), Fail> {
    match c {
        SuiteCommand::Generate(a) => suite_generate(a),
        SuiteCommand::Summarize(a) => suite_summarize(a),
    }
}

/// The generator's options from the command line, checked.
fn options(a: &GenerateArgs) -> Result<Options, Fail> {
    let mut opts = Options::default();
    if let Some(s) = &a.seed {
        opts.seed = s.parse().map_err(|_| bad(format!("--seed: {s:?} is not a whole number")))?;
    }
    if let Some(h) = &a.half {
        opts.halves = Half::parse_list(h).map_err(|e| bad(format!("--half: {e}")))?;
    }
    opts.count = a.count;
    opts.max_robots = a.max_robots;
    if let Some(m) = &a.max_plan {
        opts.max_plan_m = Some(m.parse().map_err(|_| bad(format!("--max-plan: {m:?} is not a number of metres")))?);
    }
    opts.validate().map_err(|e| bad(format!("--{e}")))?;
    Ok(opts)
}

/// Writes `text` to `path`, making its folder.
fn write(path: &Path, text: &str) -> Result<(), Fail> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| Fail(1, format!("{}: {e}", dir.display())))?;
    }
    std::fs::write(path, text).map_err(|e| Fail(1, format!("{}: {e}", path.display())))
}

/// `avi suite generate`.
fn suite_generate(a: &GenerateArgs) -> Result<(), Fail> {
    let opts = options(a)?;
    let out = &a.out;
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
    for (name, text) in &suite.map_files {
        write(&scenes.join(name), text)?;
    }
    for s in &suite.scenes {
        write(&scenes.join(s.file_name()), &s.json())?;
    }
    let manifest = suite.manifest();
    let text = serde_json::to_string_pretty(&manifest).map_err(|e| Fail(1, format!("manifest: {e}")))?;
    write(&out.join("manifest.json"), &(text + "\n"))?;
    if !a.quiet {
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

/// `avi suite summarize`.
fn suite_summarize(a: &SummarizeArgs) -> Result<(), Fail> {
    let path = &a.manifest;
    let manifest = Manifest::parse(&read_text(path)?).map_err(|e| bad(format!("{}: {e}", path.display())))?;
    let mut rows = vec![];
    for f in &a.rows {
        rows.extend(read_rows(&read_text(Path::new(f))?, f).map_err(bad)?);
    }
    let results = family_results(&rows, &manifest).map_err(bad)?;
    print!("{}", family_table(&results));
    if let Some(f) = &a.json {
        let text = serde_json::to_string_pretty(&results).map_err(|e| Fail(1, format!("--json: {e}")))?;
        std::fs::write(f, text + "\n").map_err(|e| Fail(1, format!("--json {f}: {e}")))?;
    }
    if let Some(dir) = &a.report {
        let family = |label: &str| {
            let file = label.rsplit(['/', '\\']).next().unwrap_or(label);
            let sc = manifest.scenes.iter().find(|s| s.file == file);
            sc.map(|s| s.family.name().to_string()).ok_or_else(|| format!("scene {file:?} is not in the manifest"))
        };
        let by_family = regroup(&rows, family).map_err(bad)?;
        let s = summarize(&by_family).map_err(bad)?;
        let versions = vec![("suite manifest".into(), manifest.version.to_string())];
        crate::report::write(dir, &by_family, &s, "avi suite report: per family", versions, false)?;
    }
    Ok(())
}
