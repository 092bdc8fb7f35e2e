//! `cordon validate`: runs every physical law of the engine against its analytic value
//! (`physics::validation::all`: friction thresholds, kinetic deceleration, the capstan law,
//! rope stretch and tension, rest, energy, determinism) and reports one row per law.
//!
//! Exit code 0 when every law holds, 1 when any fails (after the full table or JSON is
//! printed; the error message names the failing laws).

use crate::error::{CliError, CliResult};
use crate::output::print_json;
use physics::validation::{self, LawRow};
use serde::Serialize;

/// Flags of `validate`.
#[derive(clap::Args, Debug)]
pub struct ValidateArgs {
    /// Print JSON on stdout (`{"rows": [...], "passed": N, "failed": M}`; a measurement that
    /// could not be made is `null`) instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// The JSON report.
#[derive(Serialize)]
struct Report<'a> {
    rows: &'a [LawRow],
    passed: usize,
    failed: usize,
}

/// Runs `cordon validate`.
pub fn run(args: ValidateArgs) -> CliResult<()> {
    let rows = validation::all();
    let failed: Vec<&LawRow> = rows.iter().filter(|r| !r.pass).collect();
    let passed = rows.len() - failed.len();
    if args.json {
        print_json(&Report {
            rows: &rows,
            passed,
            failed: failed.len(),
        })?;
    } else {
        print_table(&rows);
        println!(
            "{} laws: {passed} passed, {} failed",
            rows.len(),
            failed.len()
        );
    }
    if failed.is_empty() {
        Ok(())
    } else {
        let names: Vec<&str> = failed.iter().map(|r| r.law.as_str()).collect();
        Err(CliError::Failed(format!(
            "{} of {} laws failed: {}",
            failed.len(),
            rows.len(),
            names.join("; ")
        )))
    }
}

/// One line per law (law, expected, measured, error, tolerance, pass), then the notes of
/// the failing laws.
fn print_table(rows: &[LawRow]) {
    let width = rows
        .iter()
        .map(|r| r.law.chars().count())
        .max()
        .unwrap_or(0)
        .max(3);
    println!(
        "{:<width$}  {:>12}  {:>12}  {:>10}  {:>10}  pass",
        "law", "expected", "measured", "rel_error", "tolerance"
    );
    for r in rows {
        println!(
            "{:<width$}  {:>12}  {:>12}  {:>10}  {:>10}  {}",
            r.law,
            number(r.expected),
            number(r.measured),
            error(r.rel_error),
            error(r.tolerance),
            if r.pass { "yes" } else { "NO" }
        );
    }
    for r in rows.iter().filter(|r| !r.pass) {
        println!("NO: {}: {}", r.law, r.note);
    }
}

/// A value: fixed point in the everyday range, scientific outside it, "-" when not measured.
fn number(x: f64) -> String {
    if !x.is_finite() {
        "-".to_string()
    } else if x == 0.0 {
        "0".to_string()
    } else if (1e-2..1e5).contains(&x.abs()) {
        format!("{x:.6}")
    } else {
        format!("{x:.4e}")
    }
}

/// An error or tolerance, scientific, "-" when not measured.
fn error(x: f64) -> String {
    if !x.is_finite() {
        "-".to_string()
    } else if x == 0.0 {
        "0".to_string()
    } else {
        format!("{x:.3e}")
    }
}
