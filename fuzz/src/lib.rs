//! The fuzz targets' bodies (see `targets.rs`), shared with the main crate's
//! `tests/fuzz_corpus.rs`, which replays the committed corpus through them.

#![warn(missing_docs)]

pub mod targets;
