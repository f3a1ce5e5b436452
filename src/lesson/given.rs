//! What a task takes as given, so that its check passes only for the action
//! it asks for: a parameter within bounds, or a part of the scene left as
//! the step opened it. A run that breaks a condition does not count.

use super::check::{Check, Outcome};
use crate::formats::scenario::{Scenario, ScenarioFile};
use crate::sim::params::PARAM_TABLE;
use serde::{Deserialize, Serialize};

/// A part of the scene a condition keeps as the step opened it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Part {
    /// The known map.
    Map,
    /// The robots' starts and goals (their controllers may change).
    Robots,
    /// The unknown and the moving obstacles.
    Obstacles,
}

/// A condition on the runs that count.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Given {
    /// A numeric parameter (by its `--set` name) within bounds.
    Param {
        /// The parameter.
        name: String,
        /// Its least value.
        #[serde(default)]
        at_least: Option<f64>,
        /// Its largest value.
        #[serde(default)]
        at_most: Option<f64>,
    },
    /// A part of the scene as the step opened it.
    Unchanged {
        /// The part.
        part: Part,
    },
}

fn starts_and_goals(f: &ScenarioFile) -> Vec<([f64; 3], [f64; 2])> {
    f.robots.iter().map(|r| (r.start, r.goal)).collect()
}

impl Given {
    /// `Ok` when the condition holds for run `outcome` in a step that opened
    /// with `opened`, else why not.
    pub fn holds(&self, outcome: &Outcome, opened: &Scenario) -> Result<(), String> {
        let (run, known) = (&outcome.file, &outcome.known);
        let opened_known = &opened.known;
        let opened = &opened.file;
        match self {
            Given::Param { name, at_least, at_most } => {
                let info = PARAM_TABLE.iter().find(|p| p.name == name).ok_or_else(|| format!("no parameter {name}"))?;
                let x = (info.get)(&run.params);
                match (at_least.filter(|lo| x < *lo), at_most.filter(|hi| x > *hi)) {
                    (Some(lo), _) => Err(format!("{name} was {x} (at least {lo} wanted)")),
                    (_, Some(hi)) => Err(format!("{name} was {x} (at most {hi} wanted)")),
                    _ => Ok(()),
                }
            }
            Given::Unchanged { part } => {
                let same = match part {
                    Part::Map => known == opened_known && run.map == opened.map,
                    Part::Robots => starts_and_goals(run) == starts_and_goals(opened),
                    Part::Obstacles => {
                        run.unknown_obstacles == opened.unknown_obstacles
                            && run.dynamic_obstacles == opened.dynamic_obstacles
                    }
                };
                let what = match part {
                    Part::Map => "the map",
                    Part::Robots => "the robots' starts and goals",
                    Part::Obstacles => "the obstacles",
                };
                if same {
                    Ok(())
                } else {
                    Err(format!("{what} changed: this task keeps {what} as the step opened (undo, or reopen the step)"))
                }
            }
        }
    }

    /// Checks the condition itself (a known parameter, finite bounds).
    pub fn validate(&self) -> Result<(), String> {
        if let Given::Param { name, at_least, at_most } = self {
            if !PARAM_TABLE.iter().any(|p| p.name == name) {
                return Err(format!("name: {name:?} is not a numeric parameter"));
            }
            for (field, v) in [("at_least", at_least), ("at_most", at_most)] {
                if v.is_some_and(|x| !x.is_finite()) {
                    return Err(format!("{field}: not a finite number"));
                }
            }
        }
        Ok(())
    }
}

/// `check` on the runs that meet every condition of `given`; when none
/// does and the last run breaks one, says which.
pub fn evaluate(check: &Check, given: &[Given], runs: &[Outcome], opened: &Scenario) -> Result<(), String> {
    let broken = |o: &Outcome| given.iter().find_map(|g| g.holds(o, opened).err());
    let counted: Vec<Outcome> = runs.iter().filter(|o| broken(o).is_none()).cloned().collect();
    match check.evaluate(&counted) {
        Ok(()) => Ok(()),
        Err(e) => Err(runs.last().and_then(broken).unwrap_or(e)),
    }
}
