//! Fuzz target `scenario_json`: the body is `avi_playground_fuzz::targets::scenario_json`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| avi_playground_fuzz::targets::scenario_json(data));
