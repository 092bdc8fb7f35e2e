//! The `physics` crate's integration tests, one test binary (docs/testing.md). Each file of
//! this folder is a module: a new test file `NAME.rs` here needs a `mod NAME;` line below.

mod laws;
mod resolution;
mod segment_contact;
mod stability;
mod varied_friction;
mod world_drive;
