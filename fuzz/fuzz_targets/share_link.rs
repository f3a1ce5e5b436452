//! Fuzz target `share_link`: the body is `avi_playground_fuzz::targets::share_link`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| avi_playground_fuzz::targets::share_link(data));
