//! `cordon`: the command-line face of the cordon toolkit.
//!
//! Exit codes: 0 success, 1 the command failed, 2 bad input (a flag or file), with the
//! message naming the flag at fault. Every command validates all its input before it writes
//! anything.

mod commands;
mod error;
mod output;

use clap::{Parser, Subcommand};

/// cordon: rope-based multi-robot manipulation (Donald, Gariepy, Rus), simulated and analysed.
///
/// Lengths are in metres, angles in degrees on the command line (`_deg` flags), perimeters in
/// metres. Every command takes `--json` for machine-readable output on stdout.
#[derive(Parser, Debug)]
#[command(
    name = "cordon",
    version,
    about = "cordon: rope-based multi-robot manipulation (Donald, Gariepy, Rus), simulated and analysed",
    long_about = "cordon: rope-based multi-robot manipulation (Donald, Gariepy, Rus), simulated and analysed.\n\n\
        Lengths are in metres, angles in degrees on the command line (flags ending -deg), perimeters in metres. \
        Every command takes --json for one JSON object on stdout. Exit codes: 0 success, 1 failure, 2 bad input \
        (the message names the flag).",
    propagate_version = true
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// The wrapping potential (paper section 3): two-box classes, N-box enumeration, settling, slices.
    #[command(subcommand)]
    Analyze(AnalyzeCommand),
    /// The main job on the built-in default: until the simulator lands, the paper's analysis
    /// (section 3, Figures 6-8) on its built-in boxes, with figures written to an output folder.
    Demo(commands::demo::DemoArgs),
    /// Run a scenario's planar world (boxes, rope, pullers) for its duration and report it.
    Sim(commands::sim::SimArgs),
    /// Run a task plan (stage, ratchet:N, floss:N) with a scenario's robots, signalling only
    /// through the rope; report each task's success, motion and events.
    Run(commands::run::RunArgs),
    /// List the built-in scenarios, or print one.
    Scenarios(commands::scenarios::ScenariosArgs),
    /// Check the physics engine against its analytic laws (friction, capstan, rope stretch,
    /// rest, energy, determinism); exit 1 if any fails.
    Validate(commands::validate::ValidateArgs),
}

#[derive(Subcommand, Debug)]
enum AnalyzeCommand {
    /// Hull, arrangement class and closed-form perimeter of two boxes in the paper's (p, θ) contact parametrisation.
    TwoBox(commands::two_box::TwoBoxArgs),
    /// Census of two-box arrangement classes over random box dimensions and contacts.
    Classes(commands::two_box::ClassesArgs),
    /// Local minima of the two-box perimeter over p ∈ [0, 1], θ ∈ [0°, 90°].
    TwoBoxMinima(commands::two_box::MinimaArgs),
    /// Analyze-Config (paper Figure 5) for N boxes: exhaustive enumeration of touching arrangements.
    Enumerate(commands::enumerate::EnumerateArgs),
    /// Descend the potential from a start arrangement to a local minimum (the paper's "simulation path").
    Settle(commands::settle::SettleArgs),
    /// Potential slices as figures (paper Figures 6, 7 and 8), SVG and PNG.
    Slice(commands::slice::SliceArgs),
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Analyze(a) => match a {
            AnalyzeCommand::TwoBox(args) => commands::two_box::run_two_box(args),
            AnalyzeCommand::Classes(args) => commands::two_box::run_classes(args),
            AnalyzeCommand::TwoBoxMinima(args) => commands::two_box::run_minima(args),
            AnalyzeCommand::Enumerate(args) => commands::enumerate::run(args),
            AnalyzeCommand::Settle(args) => commands::settle::run(args),
            AnalyzeCommand::Slice(args) => commands::slice::run(args),
        },
        Command::Demo(args) => commands::demo::run(args),
        Command::Sim(args) => commands::sim::run(args),
        Command::Run(args) => commands::run::run(args),
        Command::Scenarios(args) => commands::scenarios::run(args),
        Command::Validate(args) => commands::validate::run(args),
    };
    if let Err(e) = result {
        eprintln!("error: {e}");
        std::process::exit(e.exit_code());
    }
}
