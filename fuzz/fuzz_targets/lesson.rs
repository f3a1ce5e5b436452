//! Fuzz target `lesson`: the body is `avi_playground_fuzz::targets::lesson`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| avi_playground_fuzz::targets::lesson(data));
