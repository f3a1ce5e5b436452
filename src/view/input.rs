//! What a frame is drawn from: the run(s), their trails, the camera, the
//! interaction state and a text measure.

use super::camera::Camera;
use super::frame::Measure;
use super::trails::Trails;
use super::ui::Ui;
use crate::formats::scenario::CompareLayout;
use crate::sim::world::World;

/// Everything a frame is drawn from.
pub struct Input<'a> {
    /// The run (the first run in compare mode).
    pub world: &'a World,
    /// Its trails.
    pub trails: &'a Trails,
    /// Compare mode's second run (None when it is off).
    pub twin: Option<Twin<'a>>,
    /// The camera.
    pub cam: &'a Camera,
    /// The interaction state.
    pub ui: &'a Ui,
    /// Measures text for the labels and the legend.
    pub measure: &'a dyn Measure,
    /// Leaves the stall rings out.
    pub hide_stall_rings: bool,
}

/// What a view of one run is drawn from.
pub struct RunView<'a> {
    /// The run.
    pub world: &'a World,
    /// Its trails.
    pub trails: &'a Trails,
    /// The interaction state.
    pub ui: &'a Ui,
    /// Measures text for the legend's layout.
    pub measure: &'a dyn Measure,
    /// True while compare mode's run names take the view's top-left corner.
    pub labelled: bool,
    /// Leaves the stall rings out (the page tests compare frames with and without them).
    pub hide_stall_rings: bool,
}

/// Compare mode's second run as the view needs it.
pub struct Twin<'a> {
    /// The second run.
    pub world: &'a World,
    /// Its trails.
    pub trails: &'a Trails,
    /// Overlay or split.
    pub layout: CompareLayout,
    /// The controllers of the first and second runs.
    pub names: [&'a str; 2],
}
