//! Fuzz target `movingai_scen`: the body is `avi_playground_fuzz::targets::movingai_scen`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| avi_playground_fuzz::targets::movingai_scen(data));
