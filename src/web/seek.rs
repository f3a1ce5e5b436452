//! The timeline on the page: seeking the run (both runs in compare mode) to
//! any step reached so far, exactly (see [`crate::sim::timeline`]), and the
//! figures of its snapshots.

use super::handle::{runs, Playground};
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
impl Playground {
    /// Shows the run at `steps` lockstep steps (clamped to 0 and the furthest
    /// reached): the same state as the first pass there, bit for bit. Returns the sim time.
    pub fn seek(&mut self, steps: f64) -> f64 {
        let target = if steps.is_finite() { steps.max(0.0).round() as u64 } else { 0 };
        self.timeline.seek(&mut runs(&mut self.world, &mut self.twin), target);
        self.time()
    }

    /// The most steps reached since the last reset (the timeline's end).
    pub fn furthest_steps(&self) -> f64 {
        self.timeline.furthest() as f64
    }

    /// Snapshots the timeline keeps now.
    pub fn snapshot_count(&self) -> usize {
        self.timeline.snapshots()
    }

    /// Steps between snapshots now.
    pub fn snapshot_every(&self) -> f64 {
        self.timeline.every() as f64
    }

    /// The snapshots' estimated memory, bytes.
    pub fn snapshot_bytes(&self) -> f64 {
        self.timeline.snapshot_bytes() as f64
    }
}
