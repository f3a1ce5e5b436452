//! Fuzz target `movingai_map`: the body is `avi_playground_fuzz::targets::movingai_map`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| avi_playground_fuzz::targets::movingai_map(data));
