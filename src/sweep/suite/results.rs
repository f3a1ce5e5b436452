//! What the suite's runs give, per family and controller, as rows and a table.

use super::manifest::{Manifest, ManifestScene};
use super::{Family, FAMILIES};
use crate::sim::controller::ControllerKind;
use crate::sweep::rows::{Row, Status};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Per family and controller: what the suite's runs give.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FamilyResult {
    /// Family.
    pub family: Family,
    /// Controller.
    pub controller: String,
    /// Runs (scene rows).
    pub runs: usize,
    /// Runs that ran.
    pub ok: usize,
    /// Robots in all the runs (those of runs that did not run included).
    pub robots: usize,
    /// Robots that arrived.
    pub arrived: usize,
    /// Runs in which every robot arrived.
    pub all_arrived: usize,
    /// Collisions, summed.
    pub collisions: f64,
    /// Runs with a collision.
    pub runs_with_collision: usize,
    /// Smallest clearance of any run, m.
    pub min_clearance_m: Option<f64>,
    /// Runs whose smallest clearance is under 2 cm.
    pub runs_under_2cm: usize,
    /// Mean over runs of the robots' mean excess turning, rad.
    pub excess_turning_rad: Option<f64>,
    /// Draws the generator refused for these scenes.
    pub draws_refused: u32,
}

impl FamilyResult {
    /// No runs yet of `family` under `controller`.
    fn none(family: Family, controller: &str) -> FamilyResult {
        FamilyResult {
            family,
            controller: controller.to_string(),
            runs: 0,
            ok: 0,
            robots: 0,
            arrived: 0,
            all_arrived: 0,
            collisions: 0.0,
            runs_with_collision: 0,
            min_clearance_m: None,
            runs_under_2cm: 0,
            excess_turning_rad: None,
            draws_refused: 0,
        }
    }

    /// Robots that arrived, percent of all.
    pub fn arrived_percent(&self) -> f64 {
        if self.robots == 0 {
            0.0
        } else {
            100.0 * self.arrived as f64 / self.robots as f64
        }
    }
}

/// The file name of a row's scene label.
pub(super) fn base_name(label: &str) -> &str {
    label.rsplit(['/', '\\']).next().unwrap_or(label)
}

/// Groups sweep rows by the manifest's family and the controller. Every row
/// must be of a scene of the manifest; a run that did not run counts its
/// robots as not arrived.
pub fn family_results(rows: &[Row], manifest: &Manifest) -> Result<Vec<FamilyResult>, String> {
    let by_file: BTreeMap<&str, &ManifestScene> = manifest.scenes.iter().map(|s| (s.file.as_str(), s)).collect();
    let mut sorted: Vec<&Row> = rows.iter().collect();
    sorted.sort_by_key(|r| r.index);
    let mut out: Vec<FamilyResult> = vec![];
    let mut turning: Vec<Vec<f64>> = vec![];
    for row in sorted {
        let file = base_name(&row.scene);
        let sc =
            by_file.get(file).ok_or_else(|| format!("row {}: scene {file:?} is not in the manifest", row.index))?;
        let i = match out.iter().position(|f| f.family == sc.family && f.controller == row.controller) {
            Some(i) => i,
            None => {
                out.push(FamilyResult::none(sc.family, &row.controller));
                turning.push(vec![]);
                out.len() - 1
            }
        };
        let f = &mut out[i];
        f.runs += 1;
        f.robots += sc.robots;
        f.draws_refused += sc.draws_refused;
        if row.status != Status::Ok {
            continue;
        }
        f.ok += 1;
        let arrived = row.metric("reached").unwrap_or(0.0) as usize;
        f.arrived += arrived;
        f.all_arrived += usize::from(arrived == sc.robots);
        let c = row.metric("collisions").unwrap_or(0.0);
        f.collisions += c;
        f.runs_with_collision += usize::from(c > 0.0);
        if let Some(m) = row.metric("min_clearance_m") {
            f.min_clearance_m = Some(f.min_clearance_m.map_or(m, |x: f64| x.min(m)));
            f.runs_under_2cm += usize::from(m < 0.02);
        }
        if let Some(t) = row.metric("excess_turning_rad") {
            turning[i].push(t);
        }
    }
    for (f, t) in out.iter_mut().zip(&turning) {
        f.excess_turning_rad = (!t.is_empty()).then(|| t.iter().sum::<f64>() / t.len() as f64);
    }
    let rank = |f: &FamilyResult| {
        (FAMILIES.iter().position(|x| *x == f.family), ControllerKind::parse(&f.controller).map(|c| c as usize).ok())
    };
    out.sort_by_key(rank);
    Ok(out)
}

/// The per-family results as a text table.
pub fn family_table(results: &[FamilyResult]) -> String {
    let mut s = format!(
        "{:<11} {:<13} {:>5} {:>4} {:>7} {:>8} {:>9} {:>7} {:>6} {:>9} {:>9} {:>8} {:>9} {:>8}\n",
        "family",
        "controller",
        "runs",
        "ok",
        "robots",
        "arrived",
        "arrived%",
        "all_in",
        "coll",
        "coll_runs",
        "min_clr_m",
        "clr<2cm",
        "excess_rad",
        "refused"
    );
    for f in results {
        s.push_str(&format!(
            "{:<11} {:<13} {:>5} {:>4} {:>7} {:>8} {:>9.1} {:>7} {:>6} {:>9} {:>9} {:>8} {:>9} {:>8}\n",
            f.family.name(),
            f.controller,
            f.runs,
            f.ok,
            f.robots,
            f.arrived,
            f.arrived_percent(),
            f.all_arrived,
            f.collisions,
            f.runs_with_collision,
            f.min_clearance_m.map_or("-".into(), |m| format!("{m:.3}")),
            f.runs_under_2cm,
            f.excess_turning_rad.map_or("-".into(), |m| format!("{m:.1}")),
            f.draws_refused
        ));
    }
    s
}
