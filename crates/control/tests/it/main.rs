//! The `control` crate's integration tests, one test binary (docs/testing.md). Each file of
//! this folder is a module: a new test file `NAME.rs` here needs a `mod NAME;` line below.

mod machines;
mod perception_grazing;
mod sonar_bearing;
