//! `cordon demo` with its defaults, end to end: the paper's experiment on `paper`, then the
//! manipulation act on `prebound`.

use crate::common::cordon;
use crate::demo_cli::scratch;

/// The state hashes of the default demo's acts at their ends (`state_hash` in each act's
/// report): `paper` seed 1 and `prebound` seed 1. They change when the physics, a robot or a
/// controller changes; the failure prints the new ones.
const ACT_HASHES: [&str; 2] = ["29d9375746ab31d8", "f203ac9ace805d42"];

/// The default demo runs the paper's experiment on `paper` and the manipulation act on
/// `prebound`, every task succeeding (exit status 0), each act ending in its committed state.
#[test]
#[ignore = "tier 2: the default demo, two whole plans"]
fn the_default_demo_binds_ratchets_and_flosses_deterministically() {
    let dir = scratch("demo-default");
    let out = dir.join("out");
    let run = cordon(&["demo", "--json", "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&run.stderr);
    let v: serde_json::Value =
        serde_json::from_slice(&run.stdout).unwrap_or_else(|e| panic!("{e}: {err}"));
    assert_eq!(run.status.code(), Some(0), "{err}");
    assert_eq!(v["success"], true);
    let acts = v["acts"].as_array().unwrap();
    assert_eq!(acts.len(), 2);
    assert_eq!(acts[0]["scenario"], "paper");
    assert_eq!(acts[1]["scenario"], "prebound");
    let skills: Vec<&str> = acts
        .iter()
        .flat_map(|a| a["tasks"].as_array().unwrap())
        .map(|t| t["skill"].as_str().unwrap())
        .collect();
    assert_eq!(
        skills,
        [
            "bind", "ratchet", "ratchet", "ratchet", "floss", "floss", "stage", "ratchet",
            "ratchet", "ratchet", "floss", "floss"
        ]
    );
    for a in acts {
        let tasks = a["tasks"].as_array().unwrap();
        assert!(
            tasks.iter().all(|t| t["success"] == true),
            "{}: {}",
            a["scenario"],
            a["tasks"]
        );
    }
    let hashes: Vec<&str> = acts
        .iter()
        .map(|a| a["state_hash"].as_str().unwrap())
        .collect();
    assert_eq!(hashes, ACT_HASHES, "the acts ended in other states");
    let _ = std::fs::remove_dir_all(&dir);
}
