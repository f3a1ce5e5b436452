//! Lessons: a sequence of steps, each a scene with a short text and,
//! optionally, a task whose check Rust evaluates on the student's runs and a
//! reveal shown once it passes. The file format is JSON, versioned
//! (`"lesson": 1`) and validated like scenes, with messages that name the
//! field (`steps[2].task.check.robot: ...`). The page keeps the lesson's
//! state here ([`LessonState`]) and only draws it.
//!
//! A step's scene is a preset (`{"preset": "paper-sim1"}`) or a scene inline
//! (`{"inline": {...}}`, the scenario format). A task lists a `solution`:
//! the runs a student would do (another controller, a parameter, an edit
//! given as a JSON merge patch of the scene), which the tests play to show
//! that the check can pass, while [`Lesson::statement`] shows that it fails
//! on the step as it opens.

pub mod builder;
pub mod bundled;
pub mod check;
pub mod given;
pub mod link;
pub mod markup;
pub mod session;
mod state;

pub use check::{Check, Outcome};
pub use given::{Given, Part};
pub use state::{LessonState, StepStatus, TaskStatus};

use crate::formats::scenario::{parse_json, Scenario};
use crate::formats::{presets, share};
use crate::sim::controller::ControllerKind;
use crate::sweep::apply_setting;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The version of the lesson format this build reads and writes.
pub const LESSON_VERSION: u32 = 1;
/// Most steps of a lesson.
pub const MAX_STEPS: usize = 64;
/// Longest title, in characters.
pub const MAX_TITLE: usize = 200;
/// Longest text (a step's, a task's or a reveal), in characters.
pub const MAX_TEXT: usize = 4000;
/// Most runs of a task's solution.
pub const MAX_SOLUTION_RUNS: usize = 8;

/// A lesson file as written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LessonFile {
    /// The format's version ([`LESSON_VERSION`]).
    pub lesson: u32,
    /// The lesson's title.
    pub title: String,
    /// One or two sentences on what it teaches (markup).
    #[serde(default)]
    pub summary: String,
    /// The steps, in order.
    pub steps: Vec<StepFile>,
}

/// One step as written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepFile {
    /// The step's title.
    pub title: String,
    /// Its scene.
    pub scene: SceneRef,
    /// What the step says (markup).
    pub text: String,
    /// What the student is asked to do, if anything.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub task: Option<Task>,
}

/// A step's scene: a preset by name, or a scene inline.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum SceneRef {
    /// A bundled preset (`maps/`).
    Preset(String),
    /// A scene in the scenario format.
    Inline(serde_json::Value),
}

/// A task: its text, its check, what it reveals, and a solution.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Task {
    /// What to do (markup).
    pub text: String,
    /// What passes.
    pub check: Check,
    /// What the runs that count keep: parameters within bounds, parts of the
    /// scene unchanged (so that only the asked-for action passes).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub given: Vec<Given>,
    /// Shown once the check passes (markup).
    pub reveal: String,
    /// Runs that make the check pass, each on the step's scene as it opens.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub solution: Vec<Run>,
}

/// One run a student does: a controller for every robot, parameters, an edit.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Run {
    /// Every robot under this controller.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller: Option<String>,
    /// Parameters as `avi run --set` takes them (`beyond_paper: off`, ...).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub set: BTreeMap<String, String>,
    /// An edit of the scene, as a JSON merge patch (RFC 7386) of its file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub patch: Option<serde_json::Value>,
}

/// A validated lesson: every scene loaded and every check checked against it.
#[derive(Clone, Debug)]
pub struct Lesson {
    file: LessonFile,
    scenes: Vec<Scenario>,
}

impl Task {
    /// `Ok` when the check holds on the runs that meet the task's
    /// conditions, in a step that opened with `opened`; else what is missing.
    pub fn evaluate(&self, runs: &[Outcome], opened: &Scenario) -> Result<(), String> {
        given::evaluate(&self.check, &self.given, runs, opened)
    }
}

fn too_long(field: &str, text: &str, max: usize) -> Result<(), String> {
    let n = text.chars().count();
    if n > max {
        return Err(format!("{field}: {n} characters, at most {max}"));
    }
    Ok(())
}

impl Lesson {
    /// Reads and validates a lesson file.
    pub fn from_json(text: &str) -> Result<Lesson, String> {
        Lesson::from_file(parse_json::<LessonFile>(text)?)
    }

    /// Validates a lesson file and loads its scenes.
    pub fn from_file(file: LessonFile) -> Result<Lesson, String> {
        if file.lesson != LESSON_VERSION {
            return Err(format!(
                "lesson: version {} is not supported (this build reads {LESSON_VERSION})",
                file.lesson
            ));
        }
        too_long("title", &file.title, MAX_TITLE)?;
        too_long("summary", &file.summary, MAX_TEXT)?;
        if file.title.trim().is_empty() {
            return Err("title: empty".into());
        }
        if file.steps.is_empty() || file.steps.len() > MAX_STEPS {
            return Err(format!("steps: {} steps, between 1 and {MAX_STEPS} wanted", file.steps.len()));
        }
        let mut scenes = vec![];
        for (i, step) in file.steps.iter().enumerate() {
            scenes.push(validate_step(step).map_err(|e| format!("steps[{i}].{e}"))?);
        }
        Ok(Lesson { file, scenes })
    }

    /// The file it was read from.
    pub fn file(&self) -> &LessonFile {
        &self.file
    }

    /// Step `k`'s scene, loaded (None past the last step).
    pub fn scene(&self, k: usize) -> Option<&Scenario> {
        self.scenes.get(k)
    }

    /// Steps in the lesson (at least 1).
    pub fn steps(&self) -> usize {
        self.file.steps.len()
    }

    /// The lesson as JSON (what a teacher exports and shares).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(&self.file).unwrap_or_default()
    }

    /// The outcomes of step `k` as it opens, with no action: its scene run
    /// as written (both runs of compare mode when the scene has it on).
    pub fn opened_outcomes(&self, k: usize) -> Result<Vec<Outcome>, String> {
        let sc = self.scenes.get(k).ok_or_else(|| format!("no step {k}"))?;
        match &sc.file.compare {
            Some(c) => {
                [c.controllers[0], c.controllers[1]].iter().map(|kind| outcome(&sc.with_controller(*kind))).collect()
            }
            None => Ok(vec![outcome(sc)?]),
        }
    }

    /// Whether step `k`'s check already holds with no action from the
    /// student: then it is a statement, not a task. `None` for a step with
    /// no task.
    pub fn statement(&self, k: usize) -> Result<Option<bool>, String> {
        let Some(task) = self.file.steps.get(k).and_then(|s| s.task.as_ref()) else { return Ok(None) };
        Ok(Some(task.evaluate(&self.opened_outcomes(k)?, &self.scenes[k]).is_ok()))
    }

    /// The outcomes of step `k` opened and then its task's solution played.
    pub fn solved_outcomes(&self, k: usize) -> Result<Vec<Outcome>, String> {
        let mut runs = self.opened_outcomes(k)?;
        let task = self.file.steps[k].task.as_ref().ok_or_else(|| format!("step {k} has no task"))?;
        for (j, run) in task.solution.iter().enumerate() {
            let sc = apply(&self.scenes[k], run).map_err(|e| format!("steps[{k}].task.solution[{j}].{e}"))?;
            runs.push(outcome(&sc)?);
        }
        Ok(runs)
    }
}

/// Checks one step and loads its scene; errors start with the field.
fn validate_step(step: &StepFile) -> Result<Scenario, String> {
    too_long("title", &step.title, MAX_TITLE)?;
    too_long("text", &step.text, MAX_TEXT)?;
    let sc = match &step.scene {
        SceneRef::Preset(name) => presets::load(name).map_err(|e| format!("scene.preset: {e}"))?,
        SceneRef::Inline(v) => share::from_json(&v.to_string()).map_err(|e| format!("scene.inline.{e}"))?,
    };
    if let Some(task) = &step.task {
        validate_task(task, &sc).map_err(|e| format!("task.{e}"))?;
    }
    Ok(sc)
}

fn validate_task(task: &Task, sc: &Scenario) -> Result<(), String> {
    too_long("text", &task.text, MAX_TEXT)?;
    too_long("reveal", &task.reveal, MAX_TEXT)?;
    let robots = sc.file.robots.len();
    for r in task.check.robots() {
        if r >= robots {
            let s = if robots == 1 { "" } else { "s" };
            return Err(format!("check.robot: {r}, but the scene has {robots} robot{s}"));
        }
    }
    for c in task.check.controllers() {
        ControllerKind::parse(c).map_err(|e| format!("check: {e}"))?;
    }
    for (name, x) in task.check.numbers() {
        if !x.is_finite() || x < 0.0 {
            return Err(format!("check.{name}: {x} is not a finite number of at least 0"));
        }
    }
    if task.solution.len() > MAX_SOLUTION_RUNS {
        return Err(format!("solution: {} runs, at most {MAX_SOLUTION_RUNS}", task.solution.len()));
    }
    for (j, run) in task.solution.iter().enumerate() {
        apply(sc, run).map_err(|e| format!("solution[{j}].{e}"))?;
    }
    for (j, g) in task.given.iter().enumerate() {
        g.validate().map_err(|e| format!("given[{j}].{e}"))?;
    }
    Ok(())
}

/// A JSON merge patch (RFC 7386): objects merge key by key, `null` removes
/// a key, anything else replaces the value.
fn merge_patch(target: &mut serde_json::Value, patch: &serde_json::Value) {
    let serde_json::Value::Object(p) = patch else {
        *target = patch.clone();
        return;
    };
    if !target.is_object() {
        *target = serde_json::Value::Object(Default::default());
    }
    let t = target.as_object_mut().expect("made an object above");
    for (k, v) in p {
        if v.is_null() {
            t.remove(k);
        } else {
            merge_patch(t.entry(k.clone()).or_insert(serde_json::Value::Null), v);
        }
    }
}

/// The scene of a run: `sc` with the run's edit, controller and parameters,
/// checked as a scene is. Errors start with the field.
pub fn apply(sc: &Scenario, run: &Run) -> Result<Scenario, String> {
    let mut out = match &run.patch {
        Some(patch) => {
            let mut v: serde_json::Value = serde_json::from_str(&sc.to_json()).map_err(|e| format!("patch: {e}"))?;
            merge_patch(&mut v, patch);
            share::from_json(&v.to_string()).map_err(|e| format!("patch: {e}"))?
        }
        None => sc.clone(),
    };
    if let Some(c) = &run.controller {
        out = out.with_controller(ControllerKind::parse(c).map_err(|e| format!("controller: {e}"))?);
    }
    for (name, value) in &run.set {
        let defaults = out.file.defaults;
        apply_setting(&mut out.file.params, defaults, name, value).map_err(|e| format!("set.{e}"))?;
    }
    out.validate().map_err(|e| format!("set: {e}"))?;
    Ok(out)
}

/// Runs a scene to its time limit (or until every robot arrives) and keeps
/// what a check reads.
pub fn outcome(sc: &Scenario) -> Result<Outcome, String> {
    let (reports, _) = crate::sweep::simulate(sc, sc.file.sim.duration_s)?;
    Ok(outcome_of(sc, reports))
}

/// The outcome of a finished run of `sc` whose robots reported `reports`
/// (the page calls this with its world's reports).
pub fn outcome_of(sc: &Scenario, reports: Vec<crate::sim::metrics::RobotReport>) -> Outcome {
    let p = &sc.file.params;
    let off = p.with_beyond_paper_for(false, sc.file.defaults);
    Outcome {
        file: sc.file.clone(),
        known: sc.known.clone(),
        remedies_off: off.beyond_paper == p.beyond_paper,
        reports,
    }
}
