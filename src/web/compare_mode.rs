//! Compare mode on the page: the scene run under two controllers at once,
//! two worlds stepped in lockstep (see [`crate::sim::timeline`]); turning it
//! on or off, changing the pair or the layout is an undoable edit of the
//! scene (links and exports carry it). The second run's poses, telemetry
//! length and metrics cross as the first run's do.

use super::convert::{err, to_js};
use super::handle::{poses_of, reports_of, Playground};
use super::painter::CompareView;
use crate::formats::scenario::{CompareLayout, CompareSpec, Scenario};
use crate::sim::controller::ControllerKind;
use crate::sim::world::World;
use wasm_bindgen::prelude::*;

/// What the painter needs of compare mode (None when it is off).
pub(super) fn compare_view<'a>(twin: &'a Option<World>, sc: &Scenario) -> Option<CompareView<'a>> {
    let (twin, c) = (twin.as_ref()?, sc.file.compare?);
    Some(CompareView { twin, layout: c.layout, names: c.controllers.map(ControllerKind::name) })
}

impl Playground {
    /// True in compare mode's split layout (the views share the camera, each half the canvas).
    pub(super) fn split(&self) -> bool {
        self.twin.is_some() && self.editor.scenario().file.compare.is_some_and(|c| c.layout == CompareLayout::Split)
    }

    /// Run `which`: 0 the first (the only one outside compare mode), 1 compare mode's second.
    fn run(&self, which: f64) -> Result<&World, JsValue> {
        match super::convert::index(which, "run")? {
            0 => Ok(&self.world),
            1 => self.twin.as_ref().ok_or_else(|| err("run 1: compare mode is off (there is one run)")),
            _ => Err(err(format!("run {which}: runs are 0 and 1"))),
        }
    }
}

#[wasm_bindgen]
impl Playground {
    /// Compare mode's controllers, first run first (the presenter view shows them), or null when it is off.
    pub fn compare_pair(&self) -> Result<JsValue, JsValue> {
        to_js(&self.editor.scenario().file.compare.map(|c| c.controllers.map(ControllerKind::name)))
    }

    /// Compare mode's layout, "overlay" or "split", or null when it is off.
    pub fn compare_layout(&self) -> Option<String> {
        self.editor.scenario().file.compare.map(|c| c.layout.name().to_string())
    }

    /// Turns compare mode on (or changes it): every robot under `first` in one
    /// run and under `second` in the other, drawn in `layout` (overlay or
    /// split). Undoable; the runs restart.
    pub fn set_compare(&mut self, first: &str, second: &str, layout: &str) -> Result<(), JsValue> {
        let a = ControllerKind::parse(first).map_err(|e| err(format!("compare, first controller: {e}")))?;
        let b = ControllerKind::parse(second).map_err(|e| err(format!("compare, second controller: {e}")))?;
        let layout = CompareLayout::parse(layout).map_err(|e| err(format!("compare: {e}")))?;
        let r = self.editor.set_compare(Some(CompareSpec { controllers: [a, b], layout }));
        self.done(r)
    }

    /// Turns compare mode off (undoable; the scene runs its robots' own controllers again).
    pub fn compare_off(&mut self) -> Result<(), JsValue> {
        if self.editor.scenario().file.compare.is_none() {
            return Ok(());
        }
        let r = self.editor.set_compare(None);
        self.done(r)
    }

    /// How many runs there are: 2 in compare mode, else 1.
    pub fn run_count(&self) -> usize {
        1 + usize::from(self.twin.is_some())
    }

    /// Run `which`'s robot poses: x, y, theta per robot (a copy).
    pub fn run_poses(&self, which: f64) -> Result<Vec<f64>, JsValue> {
        Ok(poses_of(self.run(which)?))
    }

    /// Run `which`'s sim time, s.
    pub fn run_time(&self, which: f64) -> Result<f64, JsValue> {
        Ok(self.run(which)?.time())
    }

    /// Number of run `which`'s telemetry rows of robot `i`.
    pub fn run_telemetry_len(&self, which: f64, i: f64) -> Result<usize, JsValue> {
        Ok(super::handle::robot_of(self.run(which)?, i)?.telemetry.len())
    }

    /// Run `which`'s §7 metrics (as [`Playground::reports`]).
    pub fn run_reports(&self, which: f64) -> Result<JsValue, JsValue> {
        reports_of(self.run(which)?)
    }

    /// Run `which`'s whole state as text, every number exact (test builds
    /// only: the page tests compare states reached by scrubbing).
    #[cfg(feature = "test-hooks")]
    pub fn run_state(&self, which: f64) -> Result<String, JsValue> {
        Ok(self.run(which)?.state_text())
    }
}
