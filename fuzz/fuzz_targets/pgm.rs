//! Fuzz target `pgm`: the body is `avi_playground_fuzz::targets::pgm`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| avi_playground_fuzz::targets::pgm(data));
