//! The `cli` crate's integration tests, one test binary (docs/testing.md). Each file of
//! this folder is a module: a new test file `NAME.rs` here needs a `mod NAME;` line below.
//! The end-to-end runs (tier 2) are in `e2e/`.

mod analysis_cli;
mod common;
mod demo_cli;
mod determinism;
mod e2e;
mod experiment_binding_cli;
mod experiment_cli;
mod generated_cli;
mod issue_19_hostile_input;
mod puller_cli;
mod run_cli;
mod schema_version;
mod trials_cli;
mod two_box_cli;
