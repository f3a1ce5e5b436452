//! A lesson task's check, evaluated in Rust on the runs of its step.
//!
//! Each run the student finishes in a step (one, or two in compare mode)
//! leaves an [`Outcome`]: which controllers, planner and remedies it ran
//! with, and every robot's report. A check passes on the outcomes of the
//! step so far. It is a *task* only if it fails on the step as it opens,
//! with no action from the student (see [`super::Lesson::statement`]);
//! otherwise it is a statement and the page shows it as one.

use crate::formats::scenario::ScenarioFile;
use crate::sim::grid::Grid;
use crate::sim::metrics::RobotReport;
use serde::{Deserialize, Serialize};

/// What one finished run of a step showed.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// The scene it ran (with the student's edits, controllers and parameters).
    pub file: ScenarioFile,
    /// The known map it ran on (the file holds only its resolution and origin).
    pub known: Grid,
    /// Every remedy beyond the paper at its off setting (the paper's law).
    pub remedies_off: bool,
    /// Every robot's report; its controller is in the report.
    pub reports: Vec<RobotReport>,
}

/// A check on the runs of a step. Robots are numbered from 0; a controller
/// filter takes a run only if every robot ran with that controller.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Check {
    /// The last run (of `controller`, when given): `robot` reached its goal,
    /// with at least `min_clearance_m` to everything and within `within_s`.
    Arrives {
        /// The robot.
        robot: usize,
        /// Least clearance over the run, m.
        #[serde(default)]
        min_clearance_m: Option<f64>,
        /// Latest arrival, s.
        #[serde(default)]
        within_s: Option<f64>,
        /// Only runs of this controller.
        #[serde(default)]
        controller: Option<String>,
    },
    /// The last run (of `controller`, when given): every robot reached its goal.
    AllArrive {
        /// Only runs of this controller.
        #[serde(default)]
        controller: Option<String>,
    },
    /// The last run (of `controller`, when given): `robot` did not reach its goal.
    DoesNotArrive {
        /// The robot.
        robot: usize,
        /// Only runs of this controller.
        #[serde(default)]
        controller: Option<String>,
    },
    /// The last run: `robot` touched something (its clearance went below 0).
    Collides {
        /// The robot.
        robot: usize,
    },
    /// The last run: `robot` arrived and its cross-track error never passed `max_m`.
    CrossTrackUnder {
        /// The robot.
        robot: usize,
        /// Largest cross-track error allowed, m.
        max_m: f64,
    },
    /// The last runs of `faster` and of `slower` (compare mode gives both):
    /// `robot` arrived in both, sooner with `faster`.
    Sooner {
        /// The robot.
        robot: usize,
        /// The controller that should arrive first.
        faster: String,
        /// The other controller.
        slower: String,
    },
    /// A run with the remedies off in which `robot` did not arrive, and one
    /// with them on in which it did.
    RemediesMatter {
        /// The robot.
        robot: usize,
    },
    /// The last run: `robot`'s first plan is at least `min_m` long.
    PathLonger {
        /// The robot.
        robot: usize,
        /// Shortest plan that passes, m.
        min_m: f64,
    },
    /// The last run: `robot` arrived without leaving its path for anything
    /// the planner did not know (no excursion, §7).
    NoExcursion {
        /// The robot.
        robot: usize,
    },
    /// The last run: `robot` arrived, passing within `max_m` of something.
    ClearanceUnder {
        /// The robot.
        robot: usize,
        /// The clearance to get under, m.
        max_m: f64,
    },
    /// Every one of `checks` holds (each on the runs so far).
    All {
        /// The checks.
        checks: Vec<Check>,
    },
}

impl Check {
    /// Every robot the check names.
    pub fn robots(&self) -> Vec<usize> {
        match self {
            Check::AllArrive { .. } => vec![],
            Check::All { checks } => checks.iter().flat_map(Check::robots).collect(),
            Check::Arrives { robot, .. }
            | Check::DoesNotArrive { robot, .. }
            | Check::Collides { robot }
            | Check::CrossTrackUnder { robot, .. }
            | Check::Sooner { robot, .. }
            | Check::RemediesMatter { robot }
            | Check::PathLonger { robot, .. }
            | Check::NoExcursion { robot }
            | Check::ClearanceUnder { robot, .. } => vec![*robot],
        }
    }

    /// The controller names the check names.
    pub fn controllers(&self) -> Vec<&str> {
        match self {
            Check::Arrives { controller, .. }
            | Check::AllArrive { controller }
            | Check::DoesNotArrive { controller, .. } => controller.iter().map(String::as_str).collect(),
            Check::Sooner { faster, slower, .. } => vec![faster, slower],
            Check::All { checks } => checks.iter().flat_map(Check::controllers).collect(),
            _ => vec![],
        }
    }

    /// Its numbers, by field name, for validation.
    pub fn numbers(&self) -> Vec<(&'static str, f64)> {
        match self {
            Check::Arrives { min_clearance_m, within_s, .. } => {
                let mut v = vec![];
                v.extend(min_clearance_m.map(|x| ("min_clearance_m", x)));
                v.extend(within_s.map(|x| ("within_s", x)));
                v
            }
            Check::CrossTrackUnder { max_m, .. } => vec![("max_m", *max_m)],
            Check::PathLonger { min_m, .. } => vec![("min_m", *min_m)],
            Check::ClearanceUnder { max_m, .. } => vec![("max_m", *max_m)],
            Check::All { checks } => checks.iter().flat_map(Check::numbers).collect(),
            _ => vec![],
        }
    }

    /// The check in words, as the page's task line shows it.
    pub fn describe(&self) -> String {
        let of = |c: &Option<String>| c.as_ref().map_or(String::new(), |c| format!(" with the {c} controller"));
        match self {
            Check::Arrives { robot, min_clearance_m, within_s, controller } => {
                let mut s = format!("robot {robot} arrives{}", of(controller));
                if let Some(c) = min_clearance_m {
                    s.push_str(&format!(" with at least {c} m clearance"));
                }
                if let Some(t) = within_s {
                    s.push_str(&format!(" within {t} s"));
                }
                s
            }
            Check::AllArrive { controller } => format!("every robot arrives{}", of(controller)),
            Check::DoesNotArrive { robot, controller } => format!("robot {robot} does not arrive{}", of(controller)),
            Check::Collides { robot } => format!("something touches robot {robot}"),
            Check::CrossTrackUnder { robot, max_m } => {
                format!("robot {robot} arrives with its cross-track error under {max_m} m")
            }
            Check::Sooner { robot, faster, slower } => {
                format!("robot {robot} arrives sooner with {faster} than with {slower}")
            }
            Check::RemediesMatter { robot } => {
                format!("robot {robot} does not arrive with the remedies off, and arrives with them on")
            }
            Check::PathLonger { robot, min_m } => format!("robot {robot}'s planned path is at least {min_m} m long"),
            Check::NoExcursion { robot } => {
                format!("robot {robot} arrives without leaving its path for anything unforeseen")
            }
            Check::ClearanceUnder { robot, max_m } => {
                format!("robot {robot} arrives, passing within {max_m} m of something")
            }
            Check::All { checks } => checks.iter().map(Check::describe).collect::<Vec<_>>().join("; and "),
        }
    }

    /// `Ok` when the check holds on `runs`, else what is still missing, in words.
    pub fn evaluate(&self, runs: &[Outcome]) -> Result<(), String> {
        match self {
            Check::Arrives { robot, min_clearance_m, within_s, controller } => {
                arrives(robot_of(last(runs, controller.as_deref())?, *robot)?, *min_clearance_m, *within_s)
            }
            Check::AllArrive { controller } => all_arrive(last(runs, controller.as_deref())?),
            Check::DoesNotArrive { robot, controller } => {
                match robot_of(last(runs, controller.as_deref())?, *robot)?.reached_goal {
                    true => Err(format!("robot {robot} arrived")),
                    false => Ok(()),
                }
            }
            Check::Collides { robot } => match robot_of(last(runs, None)?, *robot)?.collisions {
                0 => Err(format!("nothing touched robot {robot}")),
                _ => Ok(()),
            },
            Check::Sooner { robot, faster, slower } => sooner(runs, *robot, faster, slower),
            Check::RemediesMatter { robot } => remedies_matter(runs, *robot),
            Check::All { checks } => checks.iter().try_for_each(|c| c.evaluate(runs)),
            _ => self.evaluate_last(runs),
        }
    }

    /// The checks of the last run's report of one robot.
    fn evaluate_last(&self, runs: &[Outcome]) -> Result<(), String> {
        let (robot, r) = match self.robots().first() {
            Some(&i) => (i, robot_of(last(runs, None)?, i)?),
            None => return Ok(()),
        };
        match self {
            Check::CrossTrackUnder { max_m, .. } => {
                arrived(r)?;
                match r.cross_track_max_m < *max_m {
                    true => Ok(()),
                    false => Err(format!("robot {robot}'s cross-track error reached {:.3} m", r.cross_track_max_m)),
                }
            }
            Check::PathLonger { min_m, .. } => {
                let len = r.first_plan_length_m.ok_or_else(|| format!("robot {robot} could not plan"))?;
                match len >= *min_m {
                    true => Ok(()),
                    false => Err(format!("robot {robot}'s path is {len:.2} m long")),
                }
            }
            Check::NoExcursion { .. } => {
                arrived(r)?;
                match (r.excursions, r.recovery_unfinished) {
                    (0, false) => Ok(()),
                    (n, _) => Err(format!("robot {robot} left its path {} times", n.max(1))),
                }
            }
            Check::ClearanceUnder { max_m, .. } => {
                arrived(r)?;
                match r.min_clearance_m < *max_m {
                    true => Ok(()),
                    false => Err(format!("robot {robot} kept {:.3} m from everything", r.min_clearance_m)),
                }
            }
            _ => Ok(()),
        }
    }
}

fn arrives(r: &RobotReport, min_clearance_m: Option<f64>, within_s: Option<f64>) -> Result<(), String> {
    arrived(r)?;
    if let Some(c) = min_clearance_m.filter(|c| r.min_clearance_m < *c) {
        return Err(format!("robot {} came within {:.3} m (at least {c} m wanted)", r.id, r.min_clearance_m));
    }
    match (within_s, r.time_to_goal_s) {
        (Some(t), Some(at)) if at > t => Err(format!("robot {} arrived at {at:.1} s, after {t} s", r.id)),
        _ => Ok(()),
    }
}

fn all_arrive(run: &Outcome) -> Result<(), String> {
    match run.reports.iter().filter(|r| !r.reached_goal).count() {
        0 => Ok(()),
        missing => Err(format!("{missing} of {} robots did not arrive", run.reports.len())),
    }
}

/// Every robot of `run` ran under `controller`.
fn all_under(run: &Outcome, controller: &str) -> bool {
    !run.reports.is_empty() && run.reports.iter().all(|r| r.controller == controller)
}

/// The last run, of `controller` when given.
fn last<'a>(runs: &'a [Outcome], controller: Option<&str>) -> Result<&'a Outcome, String> {
    let found = runs.iter().rev().find(|o| controller.is_none_or(|c| all_under(o, c)));
    found.ok_or_else(|| match controller {
        Some(c) => format!("no run with the {c} controller yet"),
        None => "no run yet: play the scene to its end".to_string(),
    })
}

fn robot_of(run: &Outcome, robot: usize) -> Result<&RobotReport, String> {
    run.reports.get(robot).ok_or_else(|| format!("the scene has no robot {robot}"))
}

fn arrived(r: &RobotReport) -> Result<(), String> {
    match r.reached_goal {
        true => Ok(()),
        false => Err(format!("robot {} did not arrive", r.id)),
    }
}

fn sooner(runs: &[Outcome], robot: usize, faster: &str, slower: &str) -> Result<(), String> {
    let time = |c: &str| -> Result<f64, String> {
        let r = robot_of(last(runs, Some(c))?, robot)?;
        r.time_to_goal_s.filter(|_| r.reached_goal).ok_or_else(|| format!("robot {robot} did not arrive with {c}"))
    };
    let (a, b) = (time(faster)?, time(slower)?);
    match a < b {
        true => Ok(()),
        false => Err(format!("robot {robot} arrived at {a:.1} s with {faster} and {b:.1} s with {slower}")),
    }
}

fn remedies_matter(runs: &[Outcome], robot: usize) -> Result<(), String> {
    let reached = |o: &Outcome| o.reports.get(robot).is_some_and(|r| r.reached_goal);
    let stalled_off = runs.iter().any(|o| o.remedies_off && !reached(o));
    let arrived_on = runs.iter().any(|o| !o.remedies_off && reached(o));
    match (stalled_off, arrived_on) {
        (true, true) => Ok(()),
        (false, _) => Err(format!("no run yet with the remedies off in which robot {robot} does not arrive")),
        (_, false) => Err(format!("no run yet with the remedies on in which robot {robot} arrives")),
    }
}
