//! The page's layer (wasm32 only): the wasm-bindgen handle, the painter that
//! replays the view's frames ([`crate::view`]) through web-sys, and the
//! conversions of values crossing the boundary.

pub mod canvas;
pub mod compare_mode;
pub mod convert;
pub mod editing;
pub mod handle;
pub mod lessons;
pub mod painter;
pub mod scene_files;
pub mod seek;
pub mod teach;
