//! The view, for every target: what the canvas shows, decided without a
//! platform. From the world(s), the camera and the page's interaction state
//! it builds a [`Frame`], a display list of styled batches (as egui's epaint
//! `Shape`s), that a painter replays (the page's is `crate::web::painter`).
//! The layers, level of detail, colours, compare mode's ghost and split, the
//! forces and their legend, the marks and badges are all decided here; the
//! camera and hit-testing live here too, so that all of it is tested natively.
//!
//! Screen positions are canvas CSS pixels, y down; world positions metres, y up.

pub mod camera;
pub mod compare_layout;
pub mod forces;
pub mod frame;
pub mod info;
pub mod input;
pub mod keys;
pub mod legend;
pub mod lod;
pub mod marks;
pub mod names;
pub mod palette;
pub mod pick;
pub mod plots;
pub mod robots;
pub mod run_data;
pub mod scene;
pub mod summary;
pub mod svg;
pub mod trails;
pub mod ui;

pub use camera::Camera;
pub use frame::{Frame, Measure};
pub use input::{Input, RunView, Twin};
pub use trails::Trails;
pub use ui::Ui;

use crate::sim::world::World;

/// Builds the frame `input` shows into `f` (cleared first).
pub fn build(f: &mut Frame, input: &Input) {
    f.clear();
    let run = RunView {
        world: input.world,
        trails: input.trails,
        ui: input.ui,
        measure: input.measure,
        labelled: input.twin.is_some(),
        hide_stall_rings: input.hide_stall_rings,
    };
    match &input.twin {
        Some(twin) => compare_layout::draw(f, &run, twin, input.cam),
        None => scene::draw(f, &run, input.cam, 0.0),
    }
}

/// The RGBA pixels of the map raster ([`frame::ImageId::Map`]), one a cell:
/// image rows from the top, grid rows from the bottom.
pub fn map_pixels(world: &World) -> Vec<u8> {
    use palette::{FREE, INFLATE, UNKNOWN, WALL};
    let (known, truth, inflated) = (world.known(), world.truth(), world.inflated());
    let (w, h) = (known.width(), known.height());
    let (k, t, f) = (known.cells(), truth.cells(), inflated.cells());
    let mut px = vec![255u8; w * h * 4];
    for gy in 0..h {
        let row = (h - 1 - gy) * w;
        for gx in 0..w {
            let c = gy * w + gx;
            let rgb = if k[c] {
                WALL
            } else if t.get(c).copied().unwrap_or(false) {
                UNKNOWN
            } else if f.get(c).copied().unwrap_or(false) {
                INFLATE
            } else {
                FREE
            };
            let o = (row + gx) * 4;
            px[o..o + 3].copy_from_slice(&rgb);
        }
    }
    px
}

/// One byte per cell of `world`'s map, row 0 = bottom: bit 0 known wall, bit 1
/// unknown obstacle, bit 2 inflation band.
pub fn map_layers(world: &World) -> Vec<u8> {
    let (k, t, f) = (world.known().cells(), world.truth().cells(), world.inflated().cells());
    k.iter().zip(t).zip(f).map(|((&k, &t), &f)| u8::from(k) | (u8::from(t && !k) << 1) | (u8::from(f) << 2)).collect()
}
