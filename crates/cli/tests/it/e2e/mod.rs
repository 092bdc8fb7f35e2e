//! Tier 2: the end-to-end runs (whole plans and skills, minutes of simulated time). Every
//! test here is `#[ignore = "tier 2: ..."]`, so `cargo test` skips them; CI runs them with
//! `cargo test --profile ci --workspace -- --ignored e2e::` (docs/testing.md). A test that
//! fails today does not belong here (its `#[ignore = "fails: ..."]` keeps it out of both
//! tiers).

mod demo;
mod paper;
