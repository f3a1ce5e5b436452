//! The summary of a sweep's rows: per scene, grid point and controller the
//! mean and 95% interval of every metric, and per pair of controllers the
//! paired differences on the same variant and seed, with which way they fall.

use super::rows::{Row, Status, METRICS};
use super::stats::{Estimate, Verdict};
use crate::sim::controller::ControllerKind;
use serde::Serialize;
use std::collections::{BTreeMap, BTreeSet};

/// One metric's estimate.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MetricEstimate {
    /// Metric name (see [`METRICS`]).
    pub metric: &'static str,
    /// Its estimate over the runs where it is defined.
    #[serde(flatten)]
    pub estimate: Estimate,
}

/// One metric's paired difference.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MetricDifference {
    /// Metric name (see [`METRICS`]).
    pub metric: &'static str,
    /// The estimate of `a - b` over the pairs where both are defined.
    #[serde(flatten)]
    pub estimate: Estimate,
    /// Which way it falls.
    pub verdict: Verdict,
}

/// The runs of one scene, grid point and controller.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Group {
    /// Scene label.
    pub scene: String,
    /// Grid point.
    pub set: Vec<(String, String)>,
    /// Controller.
    pub controller: String,
    /// Rows in the group.
    pub runs: usize,
    /// Rows that ran.
    pub ok: usize,
    /// Every metric.
    pub metrics: Vec<MetricEstimate>,
}

/// Paired differences `a - b` of two controllers on one scene and grid point.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Paired {
    /// Scene label.
    pub scene: String,
    /// Grid point.
    pub set: Vec<(String, String)>,
    /// The first controller.
    pub a: String,
    /// The second controller.
    pub b: String,
    /// Variant and seed pairs where both ran.
    pub pairs: usize,
    /// Every metric.
    pub metrics: Vec<MetricDifference>,
}

/// The version of the summary's JSON layout (its `schema` field).
pub const SUMMARY_SCHEMA: u32 = 1;

/// The summary of a sweep.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// The layout's version, [`SUMMARY_SCHEMA`].
    pub schema: u32,
    /// Rows read.
    pub rows: usize,
    /// Runs in the whole sweep (the rows' `of`).
    pub of: usize,
    /// Rows by status.
    pub ok: usize,
    /// Rows whose variant had no valid draw.
    pub invalid: usize,
    /// Rows that could not run.
    pub failed: usize,
    /// Rows whose run panicked.
    pub panicked: usize,
    /// Distinct (scene, variant) drawn more than once before a valid draw.
    pub redrawn_variants: usize,
    /// Distinct (scene, variant) with no valid draw.
    pub invalid_variants: usize,
    /// Per scene, grid point and controller.
    pub groups: Vec<Group>,
    /// Per scene, grid point and pair of controllers.
    pub paired: Vec<Paired>,
    /// Runs left out because not every robot arrived (with [`summarize_arrived`]; else 0).
    pub left_out_not_arrived: usize,
}

type GroupKey = (String, Vec<(String, String)>);

/// Controller order of the pairs: the kinds' order, then any other name.
fn controller_rank(name: &str) -> usize {
    [ControllerKind::Adaptive, ControllerKind::Conventional, ControllerKind::GoalAttracted]
        .iter()
        .position(|c| c.name() == name)
        .unwrap_or(usize::MAX)
}

/// Summarises rows in any order (they are sorted by index first, so the
/// sums, and so the summary, do not depend on the order or the sharding).
/// A run index seen twice, or rows of different sweeps, is an error.
pub fn summarize(rows: &[Row]) -> Result<Summary, String> {
    let mut sorted: Vec<&Row> = rows.iter().collect();
    sorted.sort_by_key(|r| r.index);
    for w in sorted.windows(2) {
        if w[0].index == w[1].index {
            return Err(format!("run {} appears twice (overlapping shards or a file given twice?)", w[0].index));
        }
    }
    let of = sorted.first().map_or(0, |r| r.of);
    if let Some(r) = sorted.iter().find(|r| r.of != of) {
        return Err(format!(
            "run {} is of a sweep of {} runs, the first row's of {of}: rows of two sweeps",
            r.index, r.of
        ));
    }
    if let Some(r) = sorted.iter().find(|r| r.index >= of) {
        return Err(format!("run {} is beyond the sweep's {of} runs", r.index));
    }
    let count = |s: Status| sorted.iter().filter(|r| r.status == s).count();
    let variants = |f: &dyn Fn(&Row) -> bool| {
        sorted.iter().filter(|r| f(r)).map(|r| (r.scene.as_str(), r.variant)).collect::<BTreeSet<_>>().len()
    };
    // Groups and blocks in the order of their first run.
    let mut blocks: Vec<GroupKey> = vec![];
    let mut by_group: BTreeMap<(GroupKey, String), Vec<&Row>> = BTreeMap::new();
    let mut group_order: Vec<(GroupKey, String)> = vec![];
    for r in &sorted {
        let block = (r.scene.clone(), r.set.clone());
        if !blocks.contains(&block) {
            blocks.push(block.clone());
        }
        let key = (block, r.controller.clone());
        let entry = by_group.entry(key.clone()).or_default();
        if entry.is_empty() {
            group_order.push(key);
        }
        entry.push(r);
    }
    let groups = group_order
        .iter()
        .map(|key| {
            let rs = &by_group[key];
            Group {
                scene: key.0 .0.clone(),
                set: key.0 .1.clone(),
                controller: key.1.clone(),
                runs: rs.len(),
                ok: rs.iter().filter(|r| r.status == Status::Ok).count(),
                metrics: METRICS
                    .iter()
                    .map(|(m, _)| {
                        let xs: Vec<f64> = rs.iter().filter_map(|r| r.metric(m)).collect();
                        MetricEstimate { metric: m, estimate: Estimate::of(&xs) }
                    })
                    .collect(),
            }
        })
        .collect();
    let mut paired = vec![];
    for block in &blocks {
        let mut cs: Vec<&String> = group_order.iter().filter(|(b, _)| b == block).map(|(_, c)| c).collect();
        cs.sort_by_key(|c| controller_rank(c));
        for (i, a) in cs.iter().enumerate() {
            for b in &cs[i + 1..] {
                paired.push(pair(block, a, b, &by_group));
            }
        }
    }
    Ok(Summary {
        schema: SUMMARY_SCHEMA,
        rows: sorted.len(),
        of,
        ok: count(Status::Ok),
        invalid: count(Status::Invalid),
        failed: count(Status::Failed),
        panicked: count(Status::Panicked),
        redrawn_variants: variants(&|r| r.draws > 1 && r.status != Status::Invalid),
        invalid_variants: variants(&|r| r.status == Status::Invalid),
        groups,
        paired,
        left_out_not_arrived: 0,
    })
}

/// True when the run went through and every robot reached its goal (the
/// runs [`summarize_arrived`] keeps).
pub fn all_arrived(r: &Row) -> bool {
    r.status == Status::Ok && r.metric("reached").is_some() && r.metric("reached") == r.metric("robots")
}

/// [`summarize`] of only the runs in which every robot arrived: the groups'
/// statistics are over those runs and the pairs are those where both arrived,
/// so a run held for the whole time limit does not weigh in with its stall.
pub fn summarize_arrived(rows: &[Row]) -> Result<Summary, String> {
    let all = summarize(rows)?;
    let kept: Vec<Row> = rows.iter().filter(|r| all_arrived(r)).cloned().collect();
    let mut s = summarize(&kept)?;
    s.of = all.of;
    (s.invalid, s.failed, s.panicked, s.invalid_variants) =
        (all.invalid, all.failed, all.panicked, all.invalid_variants);
    s.left_out_not_arrived = all.ok - kept.len();
    Ok(s)
}

/// The paired differences of controllers `a` and `b` in one block.
fn pair(block: &GroupKey, a: &str, b: &str, by_group: &BTreeMap<(GroupKey, String), Vec<&Row>>) -> Paired {
    let runs = |c: &str| -> BTreeMap<(u32, u64), &Row> {
        by_group[&(block.clone(), c.to_string())]
            .iter()
            .filter(|r| r.status == Status::Ok)
            .map(|r| ((r.variant, r.seed), *r))
            .collect()
    };
    let (ra, rb) = (runs(a), runs(b));
    // Pairs in the order of the first controller's runs (index order within a variant and seed).
    let mut both: Vec<(&Row, &Row)> = ra.iter().filter_map(|(k, x)| rb.get(k).map(|y| (*x, *y))).collect();
    both.sort_by_key(|(x, _)| x.index);
    Paired {
        scene: block.0.clone(),
        set: block.1.clone(),
        a: a.to_string(),
        b: b.to_string(),
        pairs: both.len(),
        metrics: METRICS
            .iter()
            .map(|(m, _)| {
                let ds: Vec<f64> = both.iter().filter_map(|(x, y)| Some(x.metric(m)? - y.metric(m)?)).collect();
                let estimate = Estimate::of(&ds);
                MetricDifference { metric: m, estimate, verdict: estimate.verdict() }
            })
            .collect(),
    }
}

/// The metrics the table shows (the JSON has them all).
pub const TABLE_METRICS: &[&str] = &[
    "reached",
    "arrived_in_time",
    "stuck",
    "collisions",
    "time_s",
    "cross_track_rms_m",
    "cross_track_max_m",
    "min_clearance_m",
    "omega_sign_reversals",
    "omega_dot_rms",
    "excess_turning_rad",
    "turn_in_place_max_s",
    "no_progress_max_s",
];

fn cell(e: &Estimate) -> String {
    match (e.mean, e.lo, e.hi) {
        (Some(m), Some(lo), Some(hi)) => format!("{m:.3} [{lo:.3}, {hi:.3}]"),
        (Some(m), _, _) => format!("{m:.3}"),
        _ => "-".into(),
    }
}

impl Summary {
    /// The summary as a text table: per scene and grid point, a line per
    /// metric with each controller's mean [95% interval] and the paired differences.
    pub fn table(&self) -> String {
        let mut s = format!(
            "{} of {} runs: {} ok, {} invalid, {} failed, {} panicked; {} variants re-drawn, {} with no valid draw\n",
            self.rows,
            self.of,
            self.ok,
            self.invalid,
            self.failed,
            self.panicked,
            self.redrawn_variants,
            self.invalid_variants
        );
        if self.left_out_not_arrived > 0 {
            s.push_str(&format!(
                "only the runs in which every robot arrived: {} runs that ran are left out\n",
                self.left_out_not_arrived
            ));
        }
        let mut blocks: Vec<GroupKey> = vec![];
        for g in &self.groups {
            let b = (g.scene.clone(), g.set.clone());
            if !blocks.contains(&b) {
                blocks.push(b);
            }
        }
        for b in &blocks {
            let gs: Vec<&Group> = self.groups.iter().filter(|g| g.scene == b.0 && g.set == b.1).collect();
            let ps: Vec<&Paired> = self.paired.iter().filter(|p| p.scene == b.0 && p.set == b.1).collect();
            let point: Vec<String> = b.1.iter().map(|(n, v)| format!("{n}={v}")).collect();
            s.push_str(&format!(
                "\n{}{}\n",
                b.0,
                if point.is_empty() { String::new() } else { format!(" ({})", point.join(", ")) }
            ));
            let mut head = vec![format!("{:<22}", "metric")];
            head.extend(gs.iter().map(|g| format!("{:<28}", format!("{} ({}/{} ok)", g.controller, g.ok, g.runs))));
            head.extend(ps.iter().map(|p| format!("{:<42}", format!("{} - {} ({} pairs)", p.a, p.b, p.pairs))));
            s.push_str(head.join(" ").trim_end());
            s.push('\n');
            for m in TABLE_METRICS {
                let mut line = vec![format!("{m:<22}")];
                for g in &gs {
                    let e = g.metrics.iter().find(|x| x.metric == *m).map(|x| x.estimate);
                    line.push(format!("{:<28}", e.map_or("-".into(), |e| cell(&e))));
                }
                for p in &ps {
                    let d = p.metrics.iter().find(|x| x.metric == *m);
                    let text = d.map_or("-".into(), |d| format!("{} {}", cell(&d.estimate), d.verdict.words()));
                    line.push(format!("{text:<42}"));
                }
                s.push_str(line.join(" ").trim_end());
                s.push('\n');
            }
        }
        s
    }
}
