//! A lesson built on the page: the teacher adds the scene on screen as a
//! step, writes its text, picks a check from [`CHECK_KINDS`] (every kind of
//! [`Check`] but `all`, with the fields its form asks for), and exports the
//! lesson as JSON or a link. Each step is validated as it is added, as a
//! lesson file's steps are when it loads.

use super::given::{Given, Part};
use super::{Check, Lesson, LessonFile, SceneRef, StepFile, Task, LESSON_VERSION};
use crate::formats::presets;
use crate::formats::scenario::Scenario;
use crate::sim::controller::ControllerKind;
use serde::{Deserialize, Serialize};

/// What a field of a check's form holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FieldKind {
    /// A robot's index (from 0).
    Robot,
    /// Metres.
    Metres,
    /// Seconds.
    Seconds,
    /// A controller's name.
    Controller,
}

/// One field of a check kind's form.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FieldInfo {
    /// The field's name in the file.
    pub name: &'static str,
    /// Its label on the form.
    pub label: &'static str,
    /// What it holds.
    pub kind: FieldKind,
    /// Whether it may be left empty.
    pub optional: bool,
}

/// A check kind a teacher picks from.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct KindInfo {
    /// Its `kind` in the file.
    pub kind: &'static str,
    /// What passes, in words (the list's label).
    pub label: &'static str,
    /// Its form's fields.
    pub fields: &'static [FieldInfo],
}

const fn field(name: &'static str, label: &'static str, kind: FieldKind, optional: bool) -> FieldInfo {
    FieldInfo { name, label, kind, optional }
}
const ROBOT: FieldInfo = field("robot", "robot", FieldKind::Robot, false);
const CONTROLLER: FieldInfo = field("controller", "only runs of the controller", FieldKind::Controller, true);

/// Every check kind but `all`, in the list's order.
pub const CHECK_KINDS: &[KindInfo] = &[
    KindInfo {
        kind: "arrives",
        label: "a robot arrives (with a clearance, in time)",
        fields: &[
            ROBOT,
            field("min_clearance_m", "least clearance, m", FieldKind::Metres, true),
            field("within_s", "latest arrival, s", FieldKind::Seconds, true),
            CONTROLLER,
        ],
    },
    KindInfo { kind: "all_arrive", label: "every robot arrives", fields: &[CONTROLLER] },
    KindInfo { kind: "does_not_arrive", label: "a robot does not arrive", fields: &[ROBOT, CONTROLLER] },
    KindInfo { kind: "collides", label: "something touches a robot", fields: &[ROBOT] },
    KindInfo {
        kind: "cross_track_under",
        label: "a robot arrives, its cross-track error under a bound",
        fields: &[ROBOT, field("max_m", "largest cross-track error, m", FieldKind::Metres, false)],
    },
    KindInfo {
        kind: "clearance_under",
        label: "a robot arrives, passing close to something",
        fields: &[ROBOT, field("max_m", "clearance to get under, m", FieldKind::Metres, false)],
    },
    KindInfo { kind: "no_excursion", label: "a robot arrives without leaving its path", fields: &[ROBOT] },
    KindInfo {
        kind: "sooner",
        label: "a robot arrives sooner with one controller than another",
        fields: &[
            ROBOT,
            field("faster", "faster controller", FieldKind::Controller, false),
            field("slower", "slower controller", FieldKind::Controller, false),
        ],
    },
    KindInfo {
        kind: "remedies_matter",
        label: "a robot stalls with the remedies off and arrives with them on",
        fields: &[ROBOT],
    },
    KindInfo {
        kind: "path_longer",
        label: "a robot's planned path is at least so long",
        fields: &[ROBOT, field("min_m", "shortest path, m", FieldKind::Metres, false)],
    },
];

/// What the builder's forms choose from: the check kinds, the controllers
/// and the parts of a scene a task can keep as the step opened.
#[derive(Clone, Debug, Serialize)]
pub struct Catalog {
    /// The bundled lessons: name, title and steps.
    pub lessons: Vec<LessonEntry>,
    /// The check kinds.
    pub checks: &'static [KindInfo],
    /// The controllers' names.
    pub controllers: Vec<&'static str>,
    /// The parts of the scene an `unchanged` condition keeps.
    pub parts: Vec<Part>,
}

/// A bundled lesson in the menu.
#[derive(Clone, Debug, Serialize)]
pub struct LessonEntry {
    /// Its name (in links).
    pub name: &'static str,
    /// Its title.
    pub title: String,
    /// Its steps.
    pub steps: usize,
}

/// The catalog (bundled lessons that do not load are left out; the tests load every one).
pub fn catalog() -> Catalog {
    let lessons = super::bundled::names()
        .into_iter()
        .filter_map(|name| super::bundled::load(name).ok().map(|l| (name, l)))
        .map(|(name, l)| LessonEntry { name, title: l.file().title.clone(), steps: l.steps() })
        .collect();
    let controllers = [ControllerKind::Adaptive, ControllerKind::Conventional, ControllerKind::GoalAttracted];
    Catalog {
        lessons,
        checks: CHECK_KINDS,
        controllers: controllers.map(ControllerKind::name).to_vec(),
        parts: vec![Part::Map, Part::Robots, Part::Obstacles],
    }
}

/// A step as the teacher writes it; its scene is the one on screen.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepDraft {
    /// The step's title.
    pub title: String,
    /// Its text (markup).
    #[serde(default)]
    pub text: String,
    /// Its task, if any.
    #[serde(default)]
    pub task: Option<TaskDraft>,
}

/// A task as the teacher writes it.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskDraft {
    /// What to do (markup).
    pub text: String,
    /// The check picked, with its fields.
    pub check: Check,
    /// The parts of the scene the runs that count keep as the step opened.
    #[serde(default)]
    pub keep: Vec<Part>,
    /// Shown once the check passes (markup).
    #[serde(default)]
    pub reveal: String,
}

/// The lesson being built.
#[derive(Clone, Debug, Default)]
pub struct Draft {
    title: String,
    steps: Vec<StepFile>,
}

/// What the builder shows of the draft.
#[derive(Clone, Debug, Serialize)]
pub struct DraftView {
    /// The lesson's title.
    pub title: String,
    /// Each step's title and check in words (None without a task).
    pub steps: Vec<(String, Option<String>)>,
}

/// A title for a draft that has none yet.
pub const UNTITLED: &str = "A lesson";

/// The scene as a step holds it: the preset's name while it is one,
/// unedited (and not in compare mode), else the scene inline.
pub fn scene_ref(sc: &Scenario) -> Result<SceneRef, String> {
    match presets::unedited(&sc.file) {
        Some(name) if sc.file.compare.is_none() => Ok(SceneRef::Preset(name.to_string())),
        _ => serde_json::from_str(&sc.to_json()).map(SceneRef::Inline).map_err(|e| format!("scene: {e}")),
    }
}

impl Draft {
    /// Adds `sc` as a step written as `step`; returns a note when its check
    /// already holds as the step opens (the step then shows it as a statement).
    pub fn add(&mut self, sc: &Scenario, step: StepDraft) -> Result<Option<String>, String> {
        if step.title.trim().is_empty() {
            return Err("the step needs a title".into());
        }
        let task = step.task.map(|t| Task {
            text: t.text,
            check: t.check,
            given: t.keep.into_iter().map(|part| Given::Unchanged { part }).collect(),
            reveal: t.reveal,
            solution: vec![],
        });
        let file = StepFile { title: step.title, scene: scene_ref(sc)?, text: step.text, task };
        let n = self.steps.len();
        let one =
            LessonFile { lesson: LESSON_VERSION, title: "step".into(), summary: String::new(), steps: vec![file] };
        let lesson =
            Lesson::from_file(one).map_err(|e| format!("step {}: {}", n + 1, e.trim_start_matches("steps[0].")))?;
        let statement = lesson.statement(0)? == Some(true);
        self.steps.extend(lesson.file.steps);
        Ok(statement.then(|| {
            format!(
                "Step {}: its check already holds as the step opens, so it is shown as a statement, not a task.",
                n + 1
            )
        }))
    }

    /// A draft holding a lesson file's title and steps.
    pub fn from_file(file: LessonFile) -> Draft {
        Draft { title: file.title, steps: file.steps }
    }

    /// Removes step `k` (from 0).
    pub fn remove(&mut self, k: usize) -> Result<(), String> {
        if k >= self.steps.len() {
            return Err(format!("step {}: the draft has {} steps", k + 1, self.steps.len()));
        }
        self.steps.remove(k);
        Ok(())
    }

    /// Names the lesson.
    pub fn set_title(&mut self, title: &str) {
        self.title = title.trim().to_string();
    }

    /// Starts again with no steps.
    pub fn clear(&mut self) {
        *self = Draft::default();
    }

    /// The draft as a lesson (an error while it has no steps).
    pub fn lesson(&self) -> Result<Lesson, String> {
        if self.steps.is_empty() {
            return Err("the lesson has no steps yet: add the scene on screen as a step".into());
        }
        let title = if self.title.is_empty() { UNTITLED.to_string() } else { self.title.clone() };
        Lesson::from_file(LessonFile {
            lesson: LESSON_VERSION,
            title,
            summary: String::new(),
            steps: self.steps.clone(),
        })
    }

    /// What the builder shows.
    pub fn view(&self) -> DraftView {
        let steps = self.steps.iter().map(|s| (s.title.clone(), s.task.as_ref().map(|t| t.check.describe()))).collect();
        DraftView { title: self.title.clone(), steps }
    }
}
