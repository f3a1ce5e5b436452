//! Editing a scene: the undoable edits the page makes, and the brush geometry
//! they paint with.

pub mod blob;
pub mod brush;
pub mod editor;
