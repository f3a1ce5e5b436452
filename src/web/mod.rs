//! The page's layer (wasm32 only): the wasm-bindgen handle, the renderer that
//! draws the scene through web-sys, and the conversions of values crossing
//! the boundary.

pub mod canvas;
pub mod compare;
pub mod convert;
pub mod editing;
pub mod forces;
pub mod handle;
pub mod render;
pub mod teach;
pub mod timeline;
pub mod view;
