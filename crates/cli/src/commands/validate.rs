//! `cordon validate`: runs every physical law of the engine against its analytic value
//! (`physics::validation::all`: friction thresholds, kinetic deceleration, the capstan law,
//! rope stretch and tension, rest, energy, determinism) and reports one row per law.
//!
//! The rows come in two groups (`physics::validation::Group`): the engine's validated
//! *laws*, and the *resolution* rows that measure whether the rope is converged at the
//! resolution the scenes run (the tightening scene against 4× the substeps and half the
//! segment length, the worst segment strain in a wrap, the capstan round a box at the
//! scenes' segment lengths; issue 15, open).
//!
//! Exit code 0 when every law holds, 1 when any law fails (after the full table or JSON is
//! printed; the error message names the failing laws). A failing resolution row is shown
//! with its measured value and counted, but exits 1 only under `--strict`: those rows are
//! known open gaps, and failing on them would make the exit code report nothing about a
//! law that regresses.

use crate::error::{CliError, CliResult};
use crate::output::print_json;
use physics::validation::{self, Group, LawRow};
use serde::Serialize;

/// Flags of `validate`.
#[derive(clap::Args, Debug)]
pub struct ValidateArgs {
    /// Print JSON on stdout (`{"rows": [...], "passed": N, "failed": M, "laws": {...},
    /// "resolution": {...}}`; a measurement that could not be made is `null`) instead of a
    /// table.
    #[arg(long)]
    pub json: bool,
    /// Exit 1 when any row fails, the resolution rows included (by default only a failing
    /// law exits 1).
    #[arg(long)]
    pub strict: bool,
    /// Run the laws only, not the resolution rows (they take a few seconds more).
    #[arg(long)]
    pub laws_only: bool,
    /// Measure the resolution rows with the rope's friction outside the chain solve (the
    /// scenario field `world.rope_hold_resting = false`, the model the default replaced), to
    /// compare; the laws stay at the defaults.
    #[arg(long)]
    pub outside_friction: bool,
}

/// The JSON report.
#[derive(Serialize)]
struct Report<'a> {
    rows: &'a [LawRow],
    /// Whether the resolution rows ran with the rope's friction outside the chain solve
    /// (`--outside-friction`).
    outside_friction: bool,
    passed: usize,
    failed: usize,
    /// Passed and failed rows of the laws.
    laws: Tally,
    /// Passed and failed rows of the resolution group.
    resolution: Tally,
}

/// Rows passed and failed in one group.
#[derive(Serialize, Clone, Copy)]
struct Tally {
    passed: usize,
    failed: usize,
}

fn tally(rows: &[LawRow], group: Group) -> Tally {
    let (mut passed, mut failed) = (0, 0);
    for r in rows.iter().filter(|r| r.group == group) {
        if r.pass {
            passed += 1;
        } else {
            failed += 1;
        }
    }
    Tally { passed, failed }
}

/// Runs `cordon validate`.
pub fn run(args: ValidateArgs) -> CliResult<()> {
    let mut rows = validation::all();
    if !args.laws_only {
        let base = physics::SolverParams {
            rope_hold_resting: !args.outside_friction,
            ..physics::SolverParams::default()
        };
        rows.extend(validation::resolution_rows(&base));
    }
    let failed = rows.iter().filter(|r| !r.pass).count();
    let (laws, resolution) = (tally(&rows, Group::Law), tally(&rows, Group::Resolution));
    if args.json {
        print_json(&Report {
            rows: &rows,
            outside_friction: args.outside_friction,
            passed: rows.len() - failed,
            failed,
            laws,
            resolution,
        })?;
    } else {
        let (law_rows, open_rows): (Vec<LawRow>, Vec<LawRow>) =
            rows.iter().cloned().partition(|r| r.group == Group::Law);
        println!("Laws: the engine's validated laws (a failure exits 1)");
        print_table(&law_rows);
        println!(
            "{} laws: {} passed, {} failed",
            law_rows.len(),
            laws.passed,
            laws.failed
        );
        if !open_rows.is_empty() {
            println!();
            println!(
                "Resolution: convergence at the scenes' 16 substeps and 4-6 cm segments \
                 (issue 15, open; a failure exits 1 only with --strict)"
            );
            print_table(&open_rows);
            println!(
                "{} resolution rows{}: {} passed, {} failed",
                open_rows.len(),
                if args.outside_friction {
                    " (friction outside the chain solve)"
                } else {
                    ""
                },
                resolution.passed,
                resolution.failed
            );
        }
    }
    let fatal: Vec<&LawRow> = rows
        .iter()
        .filter(|r| !r.pass && (args.strict || r.group == Group::Law))
        .collect();
    if fatal.is_empty() {
        Ok(())
    } else {
        let names: Vec<&str> = fatal.iter().map(|r| r.law.as_str()).collect();
        Err(CliError::Failed(format!(
            "{} of {} rows failed: {}",
            fatal.len(),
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
