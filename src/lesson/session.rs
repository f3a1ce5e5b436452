//! The lessons on the page, platform-free: the lesson being followed (a
//! [`LessonState`]), where it came from (for its link), which of its steps
//! are statements, the runs recorded, and the teacher's [`Draft`]. The page's
//! handle passes it [`Command`]s and finished runs and loads the scenes it
//! returns; the page draws the [`Reply`].

use super::builder::{Draft, DraftView, StepDraft};
use super::link::{self, LinkLesson};
use super::markup::{parse, Paragraph};
use super::{apply, bundled, outcome_of, Lesson, LessonState, Outcome, StepStatus};
use crate::formats::scenario::Scenario;
use crate::formats::share::COMFORTABLE_LINK_CHARS;
use crate::sim::metrics::RobotReport;
use serde::{Deserialize, Serialize};

/// What the page asks of the lessons.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "op", rename_all = "snake_case", deny_unknown_fields)]
pub enum Command {
    /// Opens a bundled lesson by name at `step` (from 0).
    Open {
        /// The lesson's name.
        name: String,
        /// The step.
        #[serde(default)]
        step: usize,
    },
    /// Opens a lesson file's JSON at its first step.
    OpenFile {
        /// The file's text.
        text: String,
    },
    /// Opens a lesson link (`lesson=…&step=…`, with or without `#`).
    OpenLink {
        /// The fragment.
        fragment: String,
    },
    /// Reopens a lesson link's lesson at its step with the scene on screen
    /// kept (the page, reloaded, resumes the lesson over its autosaved scene).
    Resume {
        /// The fragment.
        fragment: String,
    },
    /// Opens step `step` (from 0) of the lesson open.
    Go {
        /// The step.
        step: usize,
    },
    /// Closes the lesson (the scene on screen stays).
    Close,
    /// Loads the step's scene as it opened with run `run` of its task's
    /// solution done (the runs recorded stay; the tests do a task this way).
    Solution {
        /// The run of the solution.
        run: usize,
    },
    /// Opens the teacher's draft as a lesson, at its first step.
    Try,
    /// Adds the scene on screen to the draft as a step.
    AddStep {
        /// The step as written.
        step: StepDraft,
    },
    /// Removes step `step` (from 0) of the draft.
    RemoveStep {
        /// The step.
        step: usize,
    },
    /// Names the draft.
    SetTitle {
        /// The title.
        title: String,
    },
    /// Empties the draft.
    ClearDraft,
    /// Replaces the draft by a lesson file's steps and title (the page's autosave of it).
    LoadDraft {
        /// The file's text.
        text: String,
    },
    /// Exports the draft: its JSON and its link, in the reply.
    Export,
    /// Changes nothing (the page reads the reply).
    Show,
}

/// The state of a step's check, as the bar shows it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CheckState {
    /// Not passed yet.
    Pending,
    /// Passed in this step.
    Passed,
    /// It holds as the step opens, with nothing done: a statement, not a task.
    Statement,
}

/// What the lesson bar shows.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Bar {
    /// The step open and its task.
    #[serde(flatten)]
    pub status: StepStatus,
    /// The check's state (None without a task).
    pub check_state: Option<CheckState>,
    /// The lesson's summary, parsed.
    pub summary: Vec<Paragraph>,
    /// The fragment (no `#`) that opens the lesson at this step.
    pub link: String,
    /// Whether the link is short enough to share comfortably.
    pub link_ok: bool,
}

/// What the page draws after a command.
#[derive(Clone, Debug, Serialize)]
pub struct Reply {
    /// The lesson bar, or None when no lesson is open.
    pub bar: Option<Bar>,
    /// The teacher's draft.
    pub draft: DraftView,
    /// A note for the page's messages.
    pub note: Option<String>,
    /// The draft exported (after [`Command::Export`]).
    pub export: Option<Export>,
}

/// A lesson exported from the draft.
#[derive(Clone, Debug, Serialize)]
pub struct Export {
    /// The lesson file (JSON).
    pub json: String,
    /// The fragment (no `#`) that opens it at its first step.
    pub link: String,
    /// Whether the link is short enough to share comfortably.
    pub link_ok: bool,
}

/// The lessons on the page.
#[derive(Clone, Debug, Default)]
pub struct Session {
    open: Option<Open>,
    draft: Draft,
}

#[derive(Clone, Debug)]
struct Open {
    state: LessonState,
    from: LinkLesson,
    statements: Vec<Option<bool>>,
    /// The run (the handle's world count) recorded last.
    recorded: Option<u64>,
}

impl Session {
    /// Runs `command` with `sc` on screen; returns the scene to load (a step's) and the reply.
    pub fn run(&mut self, command: Command, sc: &Scenario) -> Result<(Option<Scenario>, Reply), String> {
        let packed = |lesson: Lesson| {
            let file = lesson.file().clone();
            (lesson, LinkLesson::Packed(file), 0)
        };
        let (lesson, from, step) = match command {
            Command::Open { name, step } => (bundled::load(&name)?, LinkLesson::Bundled(name), step),
            Command::OpenFile { text } => {
                packed(Lesson::from_json(&text).map_err(|e| format!("this file is not a valid lesson: {e}"))?)
            }
            Command::OpenLink { fragment } => link::decode(&fragment)?,
            Command::Try => packed(self.draft.lesson()?),
            Command::Resume { fragment } => {
                let (lesson, from, step) = link::decode(&fragment)?;
                self.start(lesson, from, step)?;
                return Ok((None, self.reply(None)));
            }
            Command::Go { step } => return Ok((Some(self.go(step)?), self.reply(None))),
            Command::Solution { run } => return Ok((Some(self.solution(run)?), self.reply(None))),
            Command::Close => {
                self.open = None;
                return Ok((None, self.reply(None)));
            }
            other => return Ok((None, self.edit_draft(other, sc)?)),
        };
        let sc = self.start(lesson, from, step)?;
        Ok((Some(sc), self.reply(None)))
    }

    /// The commands on the teacher's draft (and [`Command::Show`]).
    fn edit_draft(&mut self, command: Command, sc: &Scenario) -> Result<Reply, String> {
        let mut note = None;
        match command {
            Command::AddStep { step } => note = self.draft.add(sc, step)?,
            Command::RemoveStep { step } => self.draft.remove(step)?,
            Command::SetTitle { title } => self.draft.set_title(&title),
            Command::ClearDraft => self.draft.clear(),
            Command::LoadDraft { text } => self.draft = Draft::from_file(Lesson::from_json(&text)?.file().clone()),
            Command::Export => {
                let lesson = self.draft.lesson()?;
                let link = link::encode(&LinkLesson::Packed(lesson.file().clone()), 0);
                let export = Export { json: lesson.to_json(), link_ok: link.len() <= COMFORTABLE_LINK_CHARS, link };
                return Ok(Reply { export: Some(export), ..self.reply(None) });
            }
            _ => {}
        }
        Ok(self.reply(note))
    }

    /// The reply to the page now.
    pub fn reply(&self, note: Option<String>) -> Reply {
        Reply { bar: self.bar(), draft: self.draft.view(), note, export: None }
    }

    fn start(&mut self, lesson: Lesson, from: LinkLesson, step: usize) -> Result<Scenario, String> {
        let n = lesson.steps();
        if step >= n {
            return Err(format!("step {}: the lesson has steps 1 to {n}", step + 1));
        }
        let state = LessonState::new(lesson, step);
        self.open = Some(Open { state, from, statements: vec![None; n], recorded: None });
        self.go(step)
    }

    fn open_mut(&mut self) -> Result<&mut Open, String> {
        self.open.as_mut().ok_or_else(|| "no lesson is open".to_string())
    }

    fn go(&mut self, step: usize) -> Result<Scenario, String> {
        let open = self.open_mut()?;
        let sc = open.state.open(step)?.clone();
        if open.statements[step].is_none() {
            let statement = open.state.lesson().statement(step)?;
            open.statements[step] = Some(statement == Some(true));
        }
        Ok(sc)
    }

    fn solution(&mut self, run: usize) -> Result<Scenario, String> {
        let open = self.open_mut()?;
        let k = open.state.step();
        let lesson = open.state.lesson();
        let task = lesson.file().steps[k].task.as_ref().ok_or_else(|| format!("step {} has no task", k + 1))?;
        let r = task
            .solution
            .get(run)
            .ok_or_else(|| format!("run {run}: the solution has {} runs", task.solution.len()))?;
        let opened = lesson.scene(k).ok_or("no such step")?;
        apply(opened, r).map_err(|e| format!("solution[{run}].{e}"))
    }

    /// Records the finished runs of world count `epoch` (`runs` gives one, or
    /// compare mode's two: each with the scene it ran and its robots' reports) and
    /// evaluates the check. None when no lesson is open or that run is
    /// recorded already.
    pub fn record(&mut self, epoch: u64, runs: impl FnOnce() -> Vec<(Scenario, Vec<RobotReport>)>) -> Option<Bar> {
        let open = self.open.as_mut()?;
        if open.recorded == Some(epoch) {
            return None;
        }
        open.recorded = Some(epoch);
        for (sc, reports) in runs() {
            let outcome: Outcome = outcome_of(&sc, reports);
            open.state.record(outcome);
        }
        self.bar()
    }

    /// The lesson bar, or None when no lesson is open.
    pub fn bar(&self) -> Option<Bar> {
        let open = self.open.as_ref()?;
        let mut status = open.state.status();
        let k = status.step;
        let statement = open.statements[k] == Some(true);
        let check_state = status.task.as_mut().map(|t| match (statement, t.passed) {
            (true, _) => {
                let reveal = &open.state.lesson().file().steps[k].task.as_ref().map_or("", |t| &t.reveal);
                t.reveal = parse(reveal);
                t.missing = None;
                CheckState::Statement
            }
            (false, true) => CheckState::Passed,
            (false, false) => CheckState::Pending,
        });
        let link = link::encode(&open.from, k);
        let summary = parse(&open.state.lesson().file().summary);
        Some(Bar { status, check_state, summary, link_ok: link.len() <= COMFORTABLE_LINK_CHARS, link })
    }
}
