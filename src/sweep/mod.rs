//! Experiments over many runs: a grid of scenes x parameter values x
//! randomised variants x seeds x controllers, expanded into a numbered run
//! list, cut into interleaved shards, each run turned into one row of
//! metrics, and the rows summarised per controller with 95% confidence
//! intervals and paired differences. Pure and deterministic: the runner
//! (`avi sweep`) adds the threads, the progress bar and the files.

#[cfg(not(target_arch = "wasm32"))]
pub mod report;
pub mod rows;
pub mod stats;
pub mod suite;
pub mod summary;
pub mod variants;

use crate::formats::scenario::{Scenario, MAX_SEED};
use crate::sim::controller::ControllerKind;
use crate::sim::metrics::RobotReport;
use crate::sim::params::{Params, PlannerKind, ScanKind, PARAM_TABLE};
use crate::sim::world::World;
use rows::{Row, Status};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use variants::{Drawn, Vary};

/// Most runs one sweep may expand to.
pub const MAX_RUNS: usize = 1_000_000_000;
/// Most points of a parameter grid (every point is held in memory, in every shard).
pub const MAX_GRID_POINTS: usize = 1_000_000;
/// Most runs one process runs (it keeps their rows for the summary): more are split with shards.
pub const MAX_RUNS_PER_PROCESS: usize = 2_000_000;

/// Sets one parameter of `params` from text, as `--set NAME=VALUE` and a
/// sweep's grid do (`scan` takes `paper7` or `full360`; `planner` takes `jps`
/// or `astar`; `beyond_paper` takes
/// `on`, every remedy at its default in version `defaults` of the defaults
/// (the scene's), or `off`, the paper's law); the caller checks
/// the whole scene afterwards, so pairs valid only together can come in any order.
pub fn apply_setting(params: &mut Params, defaults: u32, name: &str, value: &str) -> Result<(), String> {
    let (name, value) = (name.trim(), value.trim());
    if name == "scan" {
        params.sensing.scan = match value {
            "paper7" => ScanKind::Paper7,
            "full360" => ScanKind::Full360,
            _ => return Err(format!("scan: {value:?} is not paper7 or full360")),
        };
        return Ok(());
    }
    if name == "planner" {
        params.planner = match value {
            "jps" => PlannerKind::Jps,
            "astar" => PlannerKind::Astar,
            _ => return Err(format!("planner: {value:?} is not jps or astar")),
        };
        return Ok(());
    }
    if name == "beyond_paper" {
        *params = match value {
            "on" => params.with_beyond_paper_for(true, defaults),
            "off" => params.with_beyond_paper_for(false, defaults),
            _ => return Err(format!("beyond_paper: {value:?} is not on or off")),
        };
        return Ok(());
    }
    let info = PARAM_TABLE.iter().find(|p| p.name == name).ok_or_else(|| format!("{name}: no such parameter"))?;
    let x: f64 = value.parse().map_err(|_| format!("{name}: {value:?} is not a number"))?;
    (info.set)(params, x);
    Ok(())
}

/// A sweep as described by a sweep file (JSON) or the command line, before
/// its scenes are loaded and its values checked.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SweepSpec {
    /// Scenes: preset names or scenario files.
    pub scenes: Vec<String>,
    /// Controllers (default: adaptive and conventional).
    pub controllers: Vec<String>,
    /// World seeds (default: each scene's own).
    pub seeds: Vec<u64>,
    /// Parameter grid: name to the values it takes (`--set NAME=V1,V2`).
    pub set: BTreeMap<String, Vec<serde_json::Value>>,
    /// Randomised variants per scene (None: the scenes as written).
    pub variants: Option<u32>,
    /// What the variants vary.
    pub vary: Vary,
    /// Seed of the variants' draws.
    pub variant_seed: u64,
    /// Simulated time limit, s (default: each scene's own).
    pub duration_s: Option<f64>,
}

/// A scene of a sweep: its label as given and the scenario.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The preset name or file path as given.
    pub label: String,
    /// The loaded scenario.
    pub scenario: Scenario,
}

/// A checked sweep, ready to expand into runs.
#[derive(Clone, Debug)]
pub struct Sweep {
    /// The scenes.
    pub scenes: Vec<Scene>,
    /// Names of the grid's parameters, in column order.
    pub set_names: Vec<String>,
    /// Every point of the grid (one empty point when there is no grid).
    pub points: Vec<Vec<String>>,
    /// Variant numbers: `[0]` for the scenes as written, else 1..=N.
    pub variants: Vec<u32>,
    /// World seeds (None: the scene's own).
    pub seeds: Vec<Option<u64>>,
    /// Controllers.
    pub controllers: Vec<ControllerKind>,
    /// What the variants vary.
    pub vary: Vary,
    /// Seed of the variants' draws.
    pub variant_seed: u64,
    /// Simulated time limit, s (None: each scene's own).
    pub duration_s: Option<f64>,
}

/// One run of a sweep.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Job {
    /// Its number in the whole sweep's run list, from 0.
    pub index: usize,
    /// Index into [`Sweep::scenes`].
    pub scene: usize,
    /// Index into [`Sweep::points`].
    pub point: usize,
    /// Variant number (0: as written).
    pub variant: u32,
    /// World seed (None: the scene's own).
    pub seed: Option<u64>,
    /// Controller of every robot.
    pub controller: ControllerKind,
}

/// The K-th of N interleaved slices of a run list (`--shard K/N`): runs K-1, K-1+N, ...
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// K, from 1.
    pub k: usize,
    /// N, at least 1.
    pub n: usize,
}

impl Shard {
    /// Parses `K/N` with 1 <= K <= N.
    pub fn parse(s: &str) -> Result<Shard, String> {
        let bad = || format!("{s:?} must be K/N with whole numbers 1 <= K <= N, e.g. 1/4");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n): (usize, usize) = (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        if k == 0 || n == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }

    /// True when run `index` belongs to this shard.
    pub fn has(&self, index: usize) -> bool {
        index % self.n == self.k - 1
    }
}

impl Sweep {
    /// Checks a spec and loads its scenes with `load` (preset name or file
    /// to scenario): every value, every grid point on every scene, and the
    /// size of the run list. The message names what is wrong.
    pub fn new(spec: &SweepSpec, load: impl Fn(&str) -> Result<Scenario, String>) -> Result<Sweep, String> {
        if spec.scenes.is_empty() {
            return Err("no scene given (a preset name or a scenario file)".into());
        }
        let mut scenes: Vec<Scene> = vec![];
        for label in &spec.scenes {
            if scenes.iter().any(|s| &s.label == label) {
                return Err(format!("scene {label:?} is given twice"));
            }
            let scenario = load(label).map_err(|e| format!("scene {label:?}: {e}"))?;
            scenes.push(Scene { label: label.clone(), scenario });
        }
        let names: Vec<&str> = if spec.controllers.is_empty() {
            vec!["adaptive", "conventional"]
        } else {
            spec.controllers.iter().map(String::as_str).collect()
        };
        let mut controllers = vec![];
        for n in names {
            let c = ControllerKind::parse(n.trim()).map_err(|e| format!("controllers: {e}"))?;
            if controllers.contains(&c) {
                return Err(format!("controllers: {} is given twice", c.name()));
            }
            controllers.push(c);
        }
        let mut seeds = vec![];
        let mut seen = std::collections::BTreeSet::new();
        for &s in &spec.seeds {
            if s > MAX_SEED {
                return Err(format!("seeds: {s} is above the largest seed, 2^53 - 1"));
            }
            if !seen.insert(s) {
                return Err(format!("seeds: {s} is given twice"));
            }
            seeds.push(Some(s));
        }
        if seeds.is_empty() {
            seeds.push(None);
        }
        spec.vary.validate()?;
        let variants = match spec.variants {
            None if !spec.vary.is_none() => {
                return Err("vary: the randomisations need a number of variants (--variants N)".into())
            }
            None => vec![0],
            Some(0) => return Err("variants: 0; give at least 1 (or leave it out to run the scenes as written)".into()),
            Some(_) if spec.vary.is_none() => {
                return Err(
                    "variants: nothing is varied, so every variant would be the scene as written; add --vary NAME=A"
                        .into(),
                )
            }
            Some(n) => (1..=n).collect(),
        };
        if let Some(d) = spec.duration_s {
            if !(d.is_finite() && d > 0.0 && d <= crate::formats::scenario::MAX_DURATION_S) {
                return Err(format!("duration: {d} must be a number of seconds above 0 and at most 86400"));
            }
        }
        let (set_names, points) = grid(&spec.set)?;
        for s in &scenes {
            for p in &points {
                let mut sc = s.scenario.clone();
                for (name, value) in set_names.iter().zip(p) {
                    apply_setting(&mut sc.file.params, sc.file.defaults, name, value)
                        .map_err(|e| format!("set {e}"))?;
                }
                sc.validate().map_err(|e| format!("set {}: {}: {e}", describe_point(&set_names, p), s.label))?;
            }
        }
        let sweep = Sweep {
            scenes,
            set_names,
            points,
            variants,
            seeds,
            controllers,
            vary: spec.vary.clone(),
            variant_seed: spec.variant_seed,
            duration_s: spec.duration_s,
        };
        let runs = sweep.len();
        if runs > MAX_RUNS {
            return Err(format!("the sweep expands to {runs} runs, more than {MAX_RUNS}"));
        }
        Ok(sweep)
    }

    /// Number of runs in the whole sweep.
    pub fn len(&self) -> usize {
        [self.scenes.len(), self.points.len(), self.variants.len(), self.seeds.len(), self.controllers.len()]
            .iter()
            .fold(1usize, |a, &b| a.saturating_mul(b))
    }

    /// True when the sweep has no runs (never, once built by [`Sweep::new`]).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The whole run list, numbered, in its fixed order: scene, grid point,
    /// variant, seed, controller (innermost, so a variant's pair is adjacent).
    pub fn jobs(&self) -> Vec<Job> {
        (0..self.len()).map(|i| self.job(i)).collect()
    }

    /// The runs of one shard, in order (made from their numbers, without the whole list).
    pub fn shard_jobs(&self, shard: Shard) -> Vec<Job> {
        (shard.k - 1..self.len()).step_by(shard.n).map(|i| self.job(i)).collect()
    }

    /// Run `index` of the list (below [`Sweep::len`]): its digits in the
    /// mixed radix of the list's dimensions, the controller the last digit.
    pub fn job(&self, index: usize) -> Job {
        let mut rest = index;
        let mut digit = |n: usize| {
            let d = rest % n;
            rest /= n;
            d
        };
        let controller = self.controllers[digit(self.controllers.len())];
        let seed = self.seeds[digit(self.seeds.len())];
        let variant = self.variants[digit(self.variants.len())];
        let point = digit(self.points.len());
        let scene = digit(self.scenes.len());
        Job { index, scene, point, variant, seed, controller }
    }

    /// The variant a job runs on (drawn from the scene as written, the same
    /// for every grid point, seed and controller).
    pub fn draw(&self, scene: usize, variant: u32) -> Drawn {
        let base = &self.scenes[scene].scenario;
        if variant == 0 {
            variants::as_written(base)
        } else {
            variants::draw(base, &self.vary, self.variant_seed, variant)
        }
    }

    /// Runs one job on its drawn variant, a panic inside caught and reported as a row.
    pub fn run(&self, job: &Job, drawn: &Drawn) -> Row {
        self.run_with(job, drawn, simulate)
    }

    /// [`Sweep::run`] with the simulation given (`sim` runs a scene for a
    /// duration and returns the robots' reports and the simulated time).
    pub fn run_with(
        &self,
        job: &Job,
        drawn: &Drawn,
        sim: impl FnOnce(&Scenario, f64) -> Result<(Vec<RobotReport>, f64), String>,
    ) -> Row {
        let scene = &self.scenes[job.scene];
        let mut row = Row {
            index: job.index,
            of: self.len(),
            scene: scene.label.clone(),
            variant: job.variant,
            draws: drawn.draws,
            controller: job.controller.name().to_string(),
            seed: job.seed.unwrap_or(scene.scenario.file.sim.seed),
            set: self.set_names.iter().cloned().zip(self.points[job.point].iter().cloned()).collect(),
            status: Status::Ok,
            error: String::new(),
            metrics: vec![],
        };
        let mut sc = match &drawn.scene {
            Ok(sc) => sc.clone(),
            Err(e) => {
                row.status = Status::Invalid;
                row.error = e.clone();
                return row;
            }
        };
        for (name, value) in self.set_names.iter().zip(&self.points[job.point]) {
            // Checked on every scene by Sweep::new.
            if let Err(e) = apply_setting(&mut sc.file.params, sc.file.defaults, name, value) {
                row.status = Status::Failed;
                row.error = e;
                return row;
            }
        }
        sc.file.robots.iter_mut().for_each(|r| r.controller = job.controller);
        sc.file.sim.seed = row.seed;
        let duration = self.duration_s.unwrap_or(sc.file.sim.duration_s);
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| sim(&sc, duration)));
        match outcome {
            Ok(Ok((reports, t))) => row.metrics = rows::metrics_of(&reports, t),
            Ok(Err(e)) => {
                row.status = Status::Failed;
                row.error = e;
            }
            Err(payload) => {
                let msg = payload
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| payload.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "panic".into());
                row.status = Status::Panicked;
                row.error = format!("internal error: {msg}");
            }
        }
        row
    }
}

/// Runs a scene for `duration` seconds (or until every robot arrives); a
/// robot that cannot plan (with the grid's parameters) is an error.
pub fn simulate(sc: &Scenario, duration: f64) -> Result<(Vec<RobotReport>, f64), String> {
    let mut world = World::new(&sc.world_spec());
    if let Some((i, e)) = world.plan_errors().into_iter().next() {
        return Err(format!("robots[{i}]: {e}"));
    }
    world.telemetry_every = 0;
    world.run(sc.file.sim.dt, duration);
    Ok((world.reports(), world.time()))
}

/// `NAME=V, ...` of a grid point.
pub fn describe_point(names: &[String], values: &[String]) -> String {
    names.iter().zip(values).map(|(n, v)| format!("{n}={v}")).collect::<Vec<_>>().join(", ")
}

/// The grid's parameter names and every point (the product of the values,
/// the last name varying fastest).
fn grid(set: &BTreeMap<String, Vec<serde_json::Value>>) -> Result<(Vec<String>, Vec<Vec<String>>), String> {
    let mut names = vec![];
    let mut points: Vec<Vec<String>> = vec![vec![]];
    for (name, values) in set {
        if values.is_empty() {
            return Err(format!("set {name}: no values"));
        }
        let mut texts: Vec<String> = vec![];
        for v in values {
            let t = match v {
                serde_json::Value::Number(n) => n.to_string(),
                serde_json::Value::String(s) => s.trim().to_string(),
                other => return Err(format!("set {name}: {other} is neither a number nor a name")),
            };
            if texts.contains(&t) {
                return Err(format!("set {name}: {t} is given twice"));
            }
            texts.push(t);
        }
        names.push(name.clone());
        // Refused before it is built: a few long lists would fill the memory first.
        if points.len().checked_mul(texts.len()).is_none_or(|n| n > MAX_GRID_POINTS) {
            return Err(format!("set: the grid has more than {MAX_GRID_POINTS} points"));
        }
        points = points.iter().flat_map(|p| texts.iter().map(move |t| [p.clone(), vec![t.clone()]].concat())).collect();
    }
    Ok((names, points))
}
