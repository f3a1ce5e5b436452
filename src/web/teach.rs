//! The handle's teaching views: whose forces the canvas shows (and what they
//! are, for the page and its tests), the presenter view's zoom of lines and
//! text, and each preset's line "what to look for".

use super::convert::{err, named, to_js};
use super::handle::Playground;
use crate::formats::presets;
use crate::sim::world::describe_runs;
use crate::view::forces;
use crate::view::ui::ForceView;
use wasm_bindgen::prelude::*;

/// The line "what to look for" of preset `name` (None for a name that is not a preset).
#[wasm_bindgen]
pub fn preset_look_for(name: &str) -> Option<String> {
    presets::look_for(name).map(str::to_string)
}

#[wasm_bindgen]
impl Playground {
    /// Follows the reader's `prefers-reduced-motion`: with it on, nothing on the canvas pulses.
    pub fn set_reduced_motion(&mut self, on: bool) {
        self.ui.reduced_motion = on;
    }

    /// The scene in words for the canvas's description (both runs in compare mode).
    pub fn describe(&self) -> String {
        let pair = self.editor.scenario().file.compare.map(|c| c.controllers.map(|k| k.name()));
        describe_runs(&self.world, self.twin.as_ref().zip(pair))
    }

    /// Shows the forces of nobody ("off"), of the selected robot ("selected";
    /// robot 0 while none is selected) or of every robot ("all").
    pub fn set_forces(&mut self, view: JsValue) -> Result<(), JsValue> {
        self.ui.forces = named(view, "forces view", "off, selected or all")?;
        Ok(())
    }

    /// Whose forces are shown: "off", "selected" or "all".
    pub fn forces(&self) -> String {
        match self.ui.forces {
            ForceView::Off => "off",
            ForceView::Selected => "selected",
            ForceView::All => "all",
        }
        .to_string()
    }

    /// Robot `i`'s forces in its last step, or `null` without such a robot:
    /// {robot, acting, attraction: [x, y], repulsion: [x, y], shares: [{ray, range, force: [x, y]}],
    /// v_c: [x, y], heading_error, held} (N, m/s, rad; all from the core).
    pub fn force_readout(&self, i: usize) -> Result<JsValue, JsValue> {
        to_js(&forces::readout(&self.world, i))
    }

    /// How many robots' force arrows the last frame drew.
    pub fn forces_drawn(&self) -> f64 {
        self.painter.as_ref().map_or(0.0, |r| f64::from(r.frame().forces_drawn))
    }

    /// Draws lines, marks and text `zoom` times larger (the presenter view; 1
    /// is the normal view) and refits the map unless the user moved the view.
    pub fn set_presentation_zoom(&mut self, zoom: f64) -> Result<(), JsValue> {
        self.cam.set_zoom(zoom).map_err(err)?;
        if !self.cam.user_moved {
            self.fit_view();
        }
        Ok(())
    }

    /// The zoom of lines and text (1 but in the presenter view).
    pub fn presentation_zoom(&self) -> f64 {
        self.cam.zoom
    }
}
