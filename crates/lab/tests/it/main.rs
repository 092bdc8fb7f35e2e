//! The `lab` crate's integration tests, one test binary (docs/testing.md). Each file of
//! this folder is a module: a new test file `NAME.rs` here needs a `mod NAME;` line below.
//! The end-to-end runs (tier 2) are in `e2e/`.

mod bind_arc;
mod bind_gaps;
mod bind_timing;
mod binding;
mod convergence;
mod e2e;
mod faults;
mod figures;
mod fuzz_parsers;
mod generated;
mod puller_body;
mod ratchet_tow;
mod replay;
mod robots_scenario;
mod scenario;
mod sensors_section;
mod tightening;
