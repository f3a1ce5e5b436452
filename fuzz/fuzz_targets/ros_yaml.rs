//! Fuzz target `ros_yaml`: the body is `avi_playground_fuzz::targets::ros_yaml`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| avi_playground_fuzz::targets::ros_yaml(data));
