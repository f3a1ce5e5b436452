//! The lessons on the page: the handle's side of [`crate::lesson::session`]
//! (its commands in, a step's scene loaded, finished runs recorded for the check).

use super::convert::{err, from_js, to_js};
use super::handle::Playground;
use crate::lesson::{builder, link, session::Command};
use crate::view::run_data::lesson_runs;
use wasm_bindgen::prelude::*;

/// What the lesson menu and the builder offer: {lessons: [{name, title, steps}],
/// checks: [{kind, label, fields: [{name, label, kind, optional}]}], controllers, parts}.
#[wasm_bindgen]
pub fn lesson_catalog() -> Result<JsValue, JsValue> {
    to_js(&builder::catalog())
}

/// Whether a link fragment is a lesson link (`lesson=…`) rather than a scene link.
#[wasm_bindgen]
pub fn is_lesson_link(fragment: &str) -> bool {
    link::is_lesson_link(fragment)
}

#[wasm_bindgen]
impl Playground {
    /// Runs a lesson command (`{op: "open", name, step}`, `{op: "go", step}`,
    /// …: `lesson::session::Command`); a step it opens is loaded (undoable).
    /// Returns {bar, draft, note, export}; on error nothing changes.
    pub fn lesson(&mut self, command: JsValue) -> Result<JsValue, JsValue> {
        let command: Command = from_js(command, "lesson command")?;
        let (load, reply) = self.lessons.run(command, self.editor.scenario()).map_err(err)?;
        if let Some(sc) = load {
            self.blob = None;
            let r = self.editor.load(sc);
            self.done(r)?;
        }
        to_js(&reply)
    }

    /// Once the run (both, in compare mode) has finished, records it for the
    /// lesson's check and returns the lesson bar; else (no lesson, not
    /// finished, recorded already) null.
    pub fn lesson_record(&mut self) -> Result<JsValue, JsValue> {
        if !self.finished() {
            return Ok(JsValue::NULL);
        }
        let runs = || lesson_runs(self.editor.scenario(), &self.world, self.twin.as_ref());
        to_js(&self.lessons.record(self.epoch, runs))
    }
}
