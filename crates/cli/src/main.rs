//! `cordon`: the command-line face of the cordon toolkit.
//!
//! Exit codes: 0 success, 1 the command failed (or crashed), 2 bad input (a flag or file),
//! with the message naming the flag at fault, 3 a task plan ran and wrote its outputs but a
//! task failed (`run`, `demo`). Every command validates all its input before it writes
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
        Every command but scenarios and experiment takes --json for JSON on stdout (with a schema_version). Exit codes: 0 success, 1 failure or crash, 2 bad input \
        (the message names the flag), 3 a task plan ran but a task failed (run, demo).",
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
    /// The main job: the paper's experiment (bind, ratchet, floss) with the robots on the
    /// built-in `paper` scenario, then ratcheting and flossing on `prebound`; a summary
    /// table, and in an output folder the JSON summary, phase snapshots and HTML replays.
    Demo(commands::demo::DemoArgs),
    /// Run a scenario's plan once per seed, in parallel: one JSON line per trial (on stdout,
    /// or appended to `--out` and resumed), then each skill's successes out of attempts (the
    /// paper's Figure 9); `--shard I/N` for a cluster, `trials merge` to combine the shards.
    Trials(commands::trials::TrialsCommand),
    /// The paper's experiments as one command each: `reliability` (Figure 9 against the
    /// robots' starting battery level, with Wilson 95 % intervals).
    #[command(subcommand)]
    Experiment(commands::experiment::ExperimentCommand),
    /// Run a scenario's planar world (boxes, rope, pullers) for its duration and report it.
    Sim(commands::sim::SimArgs),
    /// Run a task plan (bind, stage, ratchet:N, floss:N) with a scenario's robots, signalling only
    /// through the rope; report each task's success, motion and events.
    Run(commands::run::RunArgs),
    /// List the built-in scenarios, or print one.
    Scenarios(commands::scenarios::ScenariosArgs),
    /// Check the physics engine against its analytic laws (friction, capstan, rope stretch,
    /// rest, energy, determinism), then its convergence at the scenes' resolution; exit 1 if
    /// a law fails (any row with --strict).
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
    /// The paper's analysis (section 3, Figures 6-8) on the built-in boxes: two-box minima,
    /// class census, three-box enumeration, slices and settling, into an output folder.
    Demo(commands::analyze_demo::AnalyzeDemoArgs),
}

fn main() {
    // Rust ignores SIGPIPE, so printing into a closed pipe (`cordon … --json | head`)
    // panics; a command-line tool should end quietly there, as the shell's tools do.
    #[cfg(unix)]
    // SAFETY: called first thing in main, before any thread exists; SIG_DFL is a valid
    // disposition for SIGPIPE.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    #[cfg(unix)]
    clean_up_on_signals();
    let cli = Cli::parse();
    // A panic is a crash, exit 1 like any failure (not Rust's 101); the hook has printed it.
    let result = std::panic::catch_unwind(|| dispatch(cli)).unwrap_or_else(|_| {
        Err(error::CliError::Failed(
            "cordon crashed (a bug: the panic above says where)".to_string(),
        ))
    });
    if let Err(e) = result {
        eprintln!("error: {e}");
        std::process::exit(e.exit_code());
    }
}

/// SIGINT, SIGTERM and SIGHUP end the process through one thread of its own, which first
/// removes this run's temporary files and staging folders ([`lab::atomic::remove_live_outputs`]):
/// an interrupted command leaves the earlier outputs as they were and nothing of its own.
/// Exit status 128 + the signal's number, as a shell reports a signal.
#[cfg(unix)]
fn clean_up_on_signals() {
    // SAFETY: plain libc calls on a zeroed, then initialised, signal set owned by this frame;
    // called before any other thread exists, so every later thread inherits the mask and
    // the signals reach only `sigwait` below.
    unsafe {
        let mut set: libc::sigset_t = std::mem::zeroed();
        libc::sigemptyset(&mut set);
        for sig in [libc::SIGINT, libc::SIGTERM, libc::SIGHUP] {
            libc::sigaddset(&mut set, sig);
        }
        if libc::pthread_sigmask(libc::SIG_BLOCK, &set, std::ptr::null_mut()) != 0 {
            return;
        }
        let spawned = std::thread::Builder::new()
            .name("signals".into())
            .spawn(move || {
                let mut sig: libc::c_int = 0;
                if libc::sigwait(&set, &mut sig) == 0 {
                    lab::atomic::remove_live_outputs();
                    eprintln!("cordon: interrupted (signal {sig}); its partial outputs removed");
                    std::process::exit(128 + sig);
                }
            });
        if spawned.is_err() {
            // No watcher: let the signals end the process as they would have.
            libc::pthread_sigmask(libc::SIG_UNBLOCK, &set, std::ptr::null_mut());
        }
    }
}

fn dispatch(cli: Cli) -> error::CliResult<()> {
    match cli.command {
        Command::Analyze(a) => match a {
            AnalyzeCommand::TwoBox(args) => commands::two_box::run_two_box(args),
            AnalyzeCommand::Classes(args) => commands::two_box::run_classes(args),
            AnalyzeCommand::TwoBoxMinima(args) => commands::two_box::run_minima(args),
            AnalyzeCommand::Enumerate(args) => commands::enumerate::run(args),
            AnalyzeCommand::Settle(args) => commands::settle::run(args),
            AnalyzeCommand::Slice(args) => commands::slice::run(args),
            AnalyzeCommand::Demo(args) => commands::analyze_demo::run(args),
        },
        Command::Demo(args) => commands::demo::run(args),
        Command::Trials(cmd) => commands::trials::dispatch(cmd),
        Command::Experiment(cmd) => commands::experiment::dispatch(cmd),
        Command::Sim(args) => commands::sim::run(args),
        Command::Run(args) => commands::run::run(args),
        Command::Scenarios(args) => commands::scenarios::run(args),
        Command::Validate(args) => commands::validate::run(args),
    }
}
