//! Fuzz target `editor`: the body is `avi_playground_fuzz::targets::editor`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| avi_playground_fuzz::targets::editor(data));
