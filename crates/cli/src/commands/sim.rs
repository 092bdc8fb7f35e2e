//! `cordon sim`: run a scenario's world for its duration.

use crate::error::{CliError, CliResult};
use crate::output::print_json;
use lab::figures::{self, Shape};
use lab::scenario::{self, Scenario};
use lab::sim::{run_with_replay as simulate, SimError};
use std::path::{Path, PathBuf};

/// Flags of `sim`.
#[derive(clap::Args, Debug)]
pub struct SimArgs {
    /// A scenario TOML file, or the name of a built-in scenario (`cordon scenarios` lists them).
    #[arg(value_name = "SCENARIO", default_value = "tightening")]
    pub scenario: String,
    /// Override a field by its dotted path, validated like the file: `rope.friction=0`,
    /// `box.2.mass=8` (boxes and pullers numbered from 1). Repeatable.
    #[arg(long = "set", value_name = "FIELD=VALUE")]
    pub set: Vec<String>,
    /// Write the run as JSON lines (time, box poses, pullers, rope nodes, largest tension)
    /// to this file; it appears only if the run succeeds.
    #[arg(long, value_name = "FILE")]
    pub trace: Option<PathBuf>,
    /// Trace every N-th step.
    #[arg(long, value_name = "N", default_value_t = 6)]
    pub trace_every: u64,
    /// Draw the final scene to this .svg or .png file.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// Write a self-contained HTML replay of the run (play, pause, scrub, the rope coloured
    /// by tension) to this .html file; it appears only if the run succeeds.
    #[arg(long, value_name = "FILE")]
    pub html: Option<PathBuf>,
    /// Print the report as JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Reads a scenario from a file or the built-ins, with overrides; errors name the field.
pub fn load(name_or_path: &str, set: &[String]) -> CliResult<Scenario> {
    validate(name_or_path, read(name_or_path, set)?)
}

/// Validates a scenario read by [`read`]; errors name the field (`paper: box.2.mass`).
pub fn validate(name_or_path: &str, file: scenario::ScenarioFile) -> CliResult<Scenario> {
    file.validate()
        .map_err(|e| CliError::input(format!("{name_or_path}: {}", e.field), e.reason))
}

/// Reads a scenario from a file or the built-ins, with overrides, not yet validated.
pub fn read(name_or_path: &str, set: &[String]) -> CliResult<scenario::ScenarioFile> {
    let text = match scenario::built_in(name_or_path) {
        Some(t) => t.to_string(),
        None => std::fs::read_to_string(name_or_path).map_err(|e| {
            CliError::input(
                "SCENARIO",
                format!("`{name_or_path}` is neither a built-in scenario nor a readable file: {e}"),
            )
        })?,
    };
    scenario::parse(&text, set).map_err(|e| {
        if e.field == "--set" {
            CliError::input("--set", e.reason)
        } else {
            CliError::input(format!("{name_or_path}: {}", e.field), e.reason)
        }
    })
}

/// Runs `sim`.
pub fn run(args: SimArgs) -> CliResult<()> {
    let sc = load(&args.scenario, &args.set)?;
    if let Some(p) = &args.svg {
        figures::Format::from_path(p).map_err(|e| CliError::input("--svg", e.to_string()))?;
    }
    if let Some(p) = &args.html {
        if p.extension().and_then(|e| e.to_str()) != Some("html") {
            return Err(CliError::input(
                "--html",
                "the replay file must end in .html",
            ));
        }
    }
    if args.trace_every == 0 {
        return Err(CliError::input("--trace-every", "must be at least 1"));
    }
    crate::output::check_outputs(&[
        ("--trace", args.trace.as_deref()),
        ("--svg", args.svg.as_deref()),
        ("--html", args.html.as_deref()),
    ])?;
    // Every output waits in the batch until the whole command has succeeded.
    let batch = lab::atomic::Batch::begin();
    let (report, world) = simulate(
        &sc,
        args.trace.as_deref(),
        args.trace_every,
        args.html.as_deref(),
    )
    .map_err(|e| match e {
        SimError::Scenario(s) => {
            CliError::input(format!("{}: {}", args.scenario, s.field), s.reason)
        }
        other => CliError::Failed(other.to_string()),
    })?;
    if let Some(p) = &args.svg {
        draw(p, &sc, &world)?;
    }
    crate::output::commit(batch)?;
    if args.json {
        return print_json(&report);
    }
    println!(
        "{}: {:.2} s simulated in {:.3} s (real-time factor {:.1}), max stretch {:.3} %",
        report.scenario,
        report.sim_seconds,
        report.wall_seconds,
        report.real_time_factor,
        100.0 * report.max_stretch
    );
    println!(
        "hull perimeter {:.4} m -> {:.4} m; fastest box at the end {:.2e} m/s",
        report.hull_perimeter_start, report.hull_perimeter_end, report.max_box_speed_end
    );
    crate::output::print_poses(&report.final_poses);
    Ok(())
}

/// The final scene: boxes filled, the rope as a line, point pullers as small squares and
/// puller bodies as their disks.
fn draw(path: &Path, sc: &Scenario, world: &physics::World) -> CliResult<()> {
    let s = world.state();
    let mut shapes: Vec<Shape> = sc
        .box_dims()
        .iter()
        .enumerate()
        .map(|(i, d)| Shape {
            vertices: d
                .corners(&geom::Pose {
                    position: s.body_position[i],
                    heading: s.body_angle[i],
                })
                .iter()
                .map(|v| (v.x, v.y))
                .collect(),
            label: format!("{}", i + 1),
            color: i,
            filled: true,
        })
        .collect();
    let slots = sc.puller_slots();
    let positions = lab::sim::puller_positions(&slots, world);
    for (k, (p, f)) in positions.iter().zip(&sc.file.pullers).enumerate() {
        let vertices = match f.radius {
            // A 32-gon: round to the eye at any size the figure draws a drive.
            Some(r) => (0..32)
                .map(|i| {
                    let a = std::f64::consts::TAU * i as f64 / 32.0;
                    (p.x + r * a.cos(), p.y + r * a.sin())
                })
                .collect(),
            None => {
                let h = 0.04;
                vec![
                    (p.x - h, p.y - h),
                    (p.x + h, p.y - h),
                    (p.x + h, p.y + h),
                    (p.x - h, p.y + h),
                ]
            }
        };
        shapes.push(Shape {
            vertices,
            label: format!("P{}", k + 1),
            color: 6,
            filled: true,
        });
    }
    let rope: Vec<(f64, f64)> = s.particle_position.iter().map(|v| (v.x, v.y)).collect();
    let title = format!("{} at t = {:.1} s", sc.file.name, s.time);
    figures::scene(path, &shapes, &[rope], &title)
        .map_err(|e| CliError::Failed(format!("cannot write figure: {e}")))
}
