//! `avi scen`: a planner against a Moving AI scenario file. Each query's
//! path is counted in straight and diagonal steps and judged against the
//! file's printed length with the tolerance of
//! `avi_playground::formats::movingai` (the print's half unit and the
//! generator's shortened sqrt 2 per diagonal step). Mismatches are reported
//! by direction with the worst five lines, and the report says when they
//! point at the file (another move model, another map) rather than at the
//! planner.

use crate::cli::{bad, dir_of, read_text, Fail};
use crate::help;
use crate::plan::Planner;
use avi_playground::formats::movingai::{parse_map, parse_scen, ScenQuery, Steps, Verdict, SQRT2_SHORTFALL};
use avi_playground::sim::grid::Grid;
use avi_playground::sim::params::PlannerKind;
use clap::Args;
use glam::DVec2;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::path::{Path, PathBuf};

/// `avi scen`'s options.
#[derive(Args)]
#[command(allow_negative_numbers = true)]
pub struct ScenArgs {
    /// The scenario file (.scen, version 1).
    scen: PathBuf,
    /// The map (default: the map the queries name, in the scenario file's folder).
    #[arg(long, value_name = "FILE.map")]
    map: Option<PathBuf>,
    #[arg(long, value_name = "NAME", default_value = "jps", value_parser = help::parse_planner, help = help::planner_help())]
    planner: PlannerKind,
    /// Prints the report as one JSON object.
    #[arg(long)]
    json: bool,
}

/// How `avi scen` decides a match (the output says it).
fn rule() -> String {
    format!(
        "a path of s straight and d diagonal steps matches when |s + d sqrt 2 - printed| <= half a unit in the last printed decimal + d x {SQRT2_SHORTFALL:e} (the generator's shortened sqrt 2); it is pinned when no other octile length the query allows is as close"
    )
}

/// One query that does not match: its line, the file's length and ours (None: no path).
struct Mismatch<'a> {
    q: &'a ScenQuery,
    ours: Option<Steps>,
}

impl Mismatch<'_> {
    fn diff(&self) -> f64 {
        self.ours.map_or(f64::INFINITY, |s| s.length() - self.q.optimal)
    }

    fn json(&self) -> serde_json::Value {
        serde_json::json!({
            "line": self.q.line,
            "start": [self.q.start.0, self.q.start.1],
            "goal": [self.q.goal.0, self.q.goal.1],
            "file": self.q.optimal,
            "ours": self.ours.map(Steps::length),
            "straight": self.ours.map(|s| s.straight),
            "diagonal": self.ours.map(|s| s.diagonal),
            "diff": self.ours.map(|_| self.diff()),
        })
    }

    fn line(&self) -> String {
        let q = self.q;
        let ours = self.ours.map_or("no path".into(), |s| {
            format!("{:.8} ({} straight, {} diagonal), {:+.3e}", s.length(), s.straight, s.diagonal, self.diff())
        });
        format!(
            "    line {}: ({}, {}) to ({}, {}): file {}, ours {ours}",
            q.line, q.start.0, q.start.1, q.goal.0, q.goal.1, q.optimal
        )
    }
}

/// What a run of the queries found.
#[derive(Default)]
struct Tally<'a> {
    optimal: usize,
    pinned: usize,
    worst_abs_error: f64,
    shorter: Vec<Mismatch<'a>>,
    longer: Vec<Mismatch<'a>>,
    unreachable: Vec<Mismatch<'a>>,
    plan_s: f64,
    /// The planner's set-up on the map (JPS+'s jump table), s.
    setup_s: f64,
}

/// Loads the queries and their map, checking that they fit it.
fn load(a: &ScenArgs) -> Result<(Vec<ScenQuery>, Grid, PathBuf), Fail> {
    let path = &a.scen;
    let queries = parse_scen(&read_text(path)?).map_err(|e| bad(format!("{}: {e}", path.display())))?;
    let map_path = match &a.map {
        Some(m) => m.clone(),
        None => {
            let named = queries.first().map(|q| q.map.clone()).unwrap_or_default();
            let base = Path::new(&named).file_name().map(|f| f.to_os_string()).unwrap_or_default();
            dir_of(path).join(base)
        }
    };
    let grid =
        parse_map(&read_text(&map_path)?, 1.0, DVec2::ZERO).map_err(|e| bad(format!("{}: {e}", map_path.display())))?;
    let (w, h) = (grid.width(), grid.height());
    for q in &queries {
        let on_map = |c: (i64, i64)| c.0 >= 0 && c.1 >= 0 && c.0 < w as i64 && c.1 < h as i64;
        if q.width != w || q.height != h || !on_map(q.start) || !on_map(q.goal) {
            return Err(bad(format!(
                "{}: line {} is for a {}x{} map with start ({}, {}) and goal ({}, {}); {} is {w}x{h}: the file does not fit the map",
                path.display(),
                q.line,
                q.width,
                q.height,
                q.start.0,
                q.start.1,
                q.goal.0,
                q.goal.1,
                map_path.display()
            )));
        }
    }
    Ok((queries, grid, map_path))
}

/// Plans every query and judges it.
fn check<'a>(queries: &'a [ScenQuery], grid: &Grid, kind: PlannerKind) -> Tally<'a> {
    let h = grid.height() as i64;
    let started = std::time::Instant::now();
    let mut planner = Planner::new(kind, grid);
    let mut t = Tally { setup_s: started.elapsed().as_secs_f64(), ..Tally::default() };
    for q in queries {
        let started = std::time::Instant::now();
        let plan = planner.plan(grid, (q.start.0, h - 1 - q.start.1), (q.goal.0, h - 1 - q.goal.1));
        t.plan_s += started.elapsed().as_secs_f64();
        let Ok(plan) = plan else {
            t.unreachable.push(Mismatch { q, ours: None });
            continue;
        };
        let steps = Steps::of_cells(&plan.cells);
        t.worst_abs_error = t.worst_abs_error.max((steps.length() - q.optimal).abs());
        match q.judge(steps) {
            Verdict::Optimal => {
                t.optimal += 1;
                t.pinned += usize::from(q.lengths_within() == [steps]);
            }
            Verdict::Shorter => t.shorter.push(Mismatch { q, ours: Some(steps) }),
            Verdict::Longer => t.longer.push(Mismatch { q, ours: Some(steps) }),
        }
    }
    for list in [&mut t.shorter, &mut t.longer] {
        list.sort_by(|a, b| b.diff().abs().total_cmp(&a.diff().abs()));
    }
    t
}

/// The length of a shortest path that may cut corners: a diagonal step
/// needs `sides` of its two side cells free (1: past a corner, 0: between
/// two blocked cells). Dijkstra on whole (straight, diagonal) counts.
fn corner_cutting(grid: &Grid, s: (i64, i64), t: (i64, i64), sides: u8) -> Option<Steps> {
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let free = |x: i64, y: i64| x >= 0 && y >= 0 && x < w && y < h && !grid.blocked(x, y);
    let mut best = vec![u64::MAX; (w * h) as usize];
    let mut steps = vec![Steps::default(); (w * h) as usize];
    let key = |st: Steps| (st.length() * 1e9) as u64;
    let mut open = BinaryHeap::from([Reverse((0u64, s.0, s.1))]);
    best[(s.1 * w + s.0) as usize] = 0;
    while let Some(Reverse((k, x, y))) = open.pop() {
        let i = (y * w + x) as usize;
        if k > best[i] {
            continue;
        }
        if (x, y) == t {
            return Some(steps[i]);
        }
        for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)] {
            let (nx, ny) = (x + dx, y + dy);
            let diagonal = dx != 0 && dy != 0;
            if !free(nx, ny) || (diagonal && u8::from(free(x + dx, y)) + u8::from(free(x, y + dy)) < sides) {
                continue;
            }
            let mut st = steps[i];
            *(if diagonal { &mut st.diagonal } else { &mut st.straight }) += 1;
            let j = (ny * w + nx) as usize;
            if key(st) < best[j] {
                (best[j], steps[j]) = (key(st), st);
                open.push(Reverse((key(st), nx, ny)));
            }
        }
    }
    None
}

/// Whether most of `sample` (queries where our path is longer than the
/// file's length) match paths that may cut corners with `sides` side cells free.
fn fits_corner_cutting(sample: &[&Mismatch], grid: &Grid, sides: u8) -> usize {
    let h = grid.height() as i64;
    sample
        .iter()
        .filter(|m| {
            let (s, g) = ((m.q.start.0, h - 1 - m.q.start.1), (m.q.goal.0, h - 1 - m.q.goal.1));
            corner_cutting(grid, s, g, sides).is_some_and(|st| m.q.judge(st) == Verdict::Optimal)
        })
        .count()
}

/// What the mismatches say about the file, one sentence each.
fn diagnosis(t: &Tally, grid: &Grid, map_path: &Path) -> Vec<String> {
    let mut out = vec![];
    if !t.unreachable.is_empty() {
        out.push(format!("{} queries have no path on {} (a blocked start or goal, or no way through): the file does not fit this map", t.unreachable.len(), map_path.display()));
    }
    if !t.shorter.is_empty() {
        out.push(format!("{} paths are shorter than the file's length, though the file's is meant to be optimal: the file was made for another map or a stricter move model", t.shorter.len()));
    }
    // The file's lengths shorter than ours: a looser move model would explain
    // it. The worst 50 are checked (a search each, over the whole map).
    let sample: Vec<&Mismatch> = t.longer.iter().take(50).collect();
    let models =
        [(1, "cut corners (a diagonal step past one blocked side cell)"), (0, "squeeze between two blocked cells")];
    let looser = models.iter().find_map(|&(sides, what)| {
        let fits = fits_corner_cutting(&sample, grid, sides);
        (fits * 2 > sample.len()).then_some((fits, what))
    });
    match looser {
        Some((fits, what)) if !sample.is_empty() => out.push(format!("{fits} of {} queries checked where the file is shorter match paths that {what}: the file comes from another move model, not a planner error (this planner does not cut corners)", sample.len())),
        _ if !t.longer.is_empty() => out.push(format!("{} paths are longer than the file's length, and cutting corners does not explain it: a planner error, or a file made for another map", t.longer.len())),
        _ => {}
    }
    out
}

/// Runs `avi scen`.
pub fn scen(a: &ScenArgs) -> Result<(), Fail> {
    let (queries, grid, map_path) = load(a)?;
    let t = check(&queries, &grid, a.planner);
    let notes = diagnosis(&t, &grid, &map_path);
    let planner = help::planner_name(a.planner);
    let n = queries.len();
    let ms = t.plan_s * 1e3;
    if a.json {
        let worst = |l: &[Mismatch]| l.iter().take(5).map(Mismatch::json).collect::<Vec<_>>();
        let v = serde_json::json!({
            "queries": n, "planner": planner, "map": map_path.display().to_string(),
            "optimal": t.optimal, "matched": t.optimal, "pinned": t.pinned,
            "shorter": t.shorter.len(), "longer": t.longer.len(), "unreachable": t.unreachable.len(),
            "worst_shorter": worst(&t.shorter), "worst_longer": worst(&t.longer), "worst_unreachable": worst(&t.unreachable),
            "worst_abs_error": t.worst_abs_error, "plan_ms_total": ms, "setup_ms": t.setup_s * 1e3, "rule": rule(), "diagnosis": notes,
        });
        println!("{v}");
        return Ok(());
    }
    println!(
        "{}: {n} queries on {} ({}x{}), planner {planner}",
        a.scen.display(),
        map_path.display(),
        grid.width(),
        grid.height()
    );
    println!(
        "  {} optimal ({} pinned to one octile length, {} only to the printed precision)",
        t.optimal,
        t.pinned,
        t.optimal - t.pinned
    );
    for (list, what) in
        [(&t.shorter, "shorter than the file"), (&t.longer, "longer than the file"), (&t.unreachable, "without a path")]
    {
        println!("  {} {what}{}", list.len(), if list.is_empty() { "" } else { "; the worst:" });
        for m in list.iter().take(5) {
            println!("{}", m.line());
        }
    }
    for note in &notes {
        println!("  note: {note}");
    }
    println!(
        "  worst error {:.3e}, planning {ms:.2} ms in all, after {:.2} ms of set-up (the bit grid and JPS+'s jump table)",
        t.worst_abs_error,
        t.setup_s * 1e3
    );
    println!("  rule: {}", rule());
    Ok(())
}
