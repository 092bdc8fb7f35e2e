//! The `robots` crate's integration tests, one test binary (docs/testing.md). Each file of
//! this folder is a module: a new test file `NAME.rs` here needs a `mod NAME;` line below.

mod battery;
mod calibrate;
mod drive;
mod failure_kind;
mod perception;
mod sensors;
mod strict;
