//! A lesson being followed: the step open, the runs done in it, and what
//! the page's lesson bar shows (step k of n, the text, the task, whether its
//! check passed, the reveal once it has).

use super::check::Outcome;
use super::markup::{parse, Paragraph};
use super::Lesson;
use crate::formats::scenario::Scenario;
use serde::Serialize;

/// A lesson and where the student is in it.
#[derive(Clone, Debug)]
pub struct LessonState {
    lesson: Lesson,
    step: usize,
    runs: Vec<Outcome>,
    passed: Vec<bool>,
}

/// What the lesson bar shows of the step open.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StepStatus {
    /// The lesson's title.
    pub lesson: String,
    /// The step open, from 0.
    pub step: usize,
    /// Steps in the lesson.
    pub of: usize,
    /// The step's title.
    pub title: String,
    /// Its text, parsed.
    pub text: Vec<Paragraph>,
    /// Its task, if it has one.
    pub task: Option<TaskStatus>,
}

/// A task's state.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TaskStatus {
    /// What to do, parsed.
    pub text: Vec<Paragraph>,
    /// The check in words.
    pub check: String,
    /// Whether it has passed in this step (it stays passed).
    pub passed: bool,
    /// What is still missing, when it has not.
    pub missing: Option<String>,
    /// The reveal, parsed, once it has passed (empty before).
    pub reveal: Vec<Paragraph>,
    /// Runs recorded in this step.
    pub runs: usize,
}

impl LessonState {
    /// Starts `lesson` at step `step` (clamped to its steps).
    pub fn new(lesson: Lesson, step: usize) -> LessonState {
        let n = lesson.steps();
        LessonState { lesson, step: step.min(n.saturating_sub(1)), runs: vec![], passed: vec![false; n] }
    }

    /// The lesson.
    pub fn lesson(&self) -> &Lesson {
        &self.lesson
    }

    /// The step open.
    pub fn step(&self) -> usize {
        self.step
    }

    /// Opens step `k` (an error past the last), forgetting the runs of the
    /// step left; its scene is what the page loads.
    pub fn open(&mut self, k: usize) -> Result<&Scenario, String> {
        let n = self.lesson.steps();
        let sc = self.lesson.scene(k).ok_or_else(|| format!("step {}: the lesson has {n} steps", k + 1))?;
        self.step = k;
        self.runs.clear();
        Ok(sc)
    }

    /// Opens the next step, if there is one.
    pub fn forward(&mut self) -> Result<&Scenario, String> {
        self.open(self.step + 1)
    }

    /// Opens the step before, if there is one.
    pub fn backward(&mut self) -> Result<&Scenario, String> {
        let k = self.step.checked_sub(1).ok_or("this is the first step")?;
        self.open(k)
    }

    /// Records a finished run of the step open, and evaluates its check.
    pub fn record(&mut self, outcome: Outcome) -> StepStatus {
        self.runs.push(outcome);
        if let (Some(task), Some(sc)) = (&self.lesson.file().steps[self.step].task, self.lesson.scene(self.step)) {
            if task.evaluate(&self.runs, sc).is_ok() {
                self.passed[self.step] = true;
            }
        }
        self.status()
    }

    /// What the lesson bar shows.
    pub fn status(&self) -> StepStatus {
        let step = &self.lesson.file().steps[self.step];
        let passed = self.passed[self.step];
        let opened = self.lesson.scene(self.step);
        let task = step.task.as_ref().map(|t| TaskStatus {
            text: parse(&t.text),
            check: t.check.describe(),
            passed,
            missing: if passed { None } else { opened.and_then(|sc| t.evaluate(&self.runs, sc).err()) },
            reveal: if passed { parse(&t.reveal) } else { vec![] },
            runs: self.runs.len(),
        });
        StepStatus {
            lesson: self.lesson.file().title.clone(),
            step: self.step,
            of: self.lesson.steps(),
            title: step.title.clone(),
            text: parse(&step.text),
            task,
        }
    }
}
