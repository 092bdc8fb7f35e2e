//! Determinism against a committed state: `cordon run` ends a short plan in the state whose
//! hash is committed here (`state_hash`, docs/testing.md), in a fresh process each time. The
//! end-to-end runs check theirs in tier 2 (`e2e::`).

use std::process::Command;

/// `cordon run prebound --plan stage`'s world at the end (seed 1). It changes when the
/// physics or the staging changes; the failure prints the new one.
const PREBOUND_STAGE_HASH: &str = "cff2bd7e2f1159bc";

#[test]
fn a_short_run_ends_in_its_committed_state() {
    let out = Command::new(env!("CARGO_BIN_EXE_cordon"))
        .args(["run", "prebound", "--plan", "stage", "--json"])
        .output()
        .expect("cordon runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("stdout is JSON");
    assert_eq!(v["success"], true);
    assert_eq!(
        v["state_hash"], PREBOUND_STAGE_HASH,
        "the staging ended in another state"
    );
}
