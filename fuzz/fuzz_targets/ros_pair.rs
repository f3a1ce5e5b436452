//! Fuzz target `ros_pair`: the body is `avi_playground_fuzz::targets::ros_pair`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| avi_playground_fuzz::targets::ros_pair(data));
