//! `cordon sim`: run a scenario's world for its duration.

use crate::error::{CliError, CliResult};
use crate::output::print_json;
use lab::figures;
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

/// The final scene as the replay shows it: tan boxes, the rope coloured by tension (the
/// scale fitted to this snapshot), point pullers as small disks and puller bodies as theirs.
fn draw(path: &Path, sc: &Scenario, world: &physics::World) -> CliResult<()> {
    let s = world.state();
    let boxes = sc
        .box_dims()
        .iter()
        .enumerate()
        .map(|(i, d)| figures::FloorBox {
            corners: d
                .corners(&geom::Pose {
                    position: s.body_position[i],
                    heading: s.body_angle[i],
                })
                .iter()
                .map(|v| (v.x, v.y))
                .collect(),
            label: format!("box {}", i + 1),
        })
        .collect();
    let slots = sc.puller_slots();
    let positions = lab::sim::puller_positions(&slots, world);
    let robots = positions
        .iter()
        .zip(&sc.file.pullers)
        .enumerate()
        .map(|(k, (p, f))| {
            let r = f.radius.unwrap_or(lab::replay::PULLER_RADIUS_M);
            figures::FloorRobot {
                name: format!("puller {}", k + 1),
                state: String::new(),
                // A 48-gon: round to the eye at any size the figure draws it.
                outline: (0..48)
                    .map(|i| {
                        let a = std::f64::consts::TAU * i as f64 / 48.0;
                        (p.x + r * a.cos(), p.y + r * a.sin())
                    })
                    .collect(),
                centre: (p.x, p.y),
                heading_rad: 0.0,
                front_m: 0.0,
                colour: figures::hex_colour(lab::replay::robot_colour(k)),
            }
        })
        .collect();
    let mut ropes = Vec::new();
    let mut max_t = 0.0f64;
    for rope in world.rope_ids() {
        let t = world.segment_tension(rope);
        max_t = t.iter().fold(max_t, |m, &x| m.max(x));
        ropes.push(figures::FloorRope {
            nodes: world.rope_nodes(rope).iter().map(|v| (v.x, v.y)).collect(),
            tensions_n: t.to_vec(),
        });
    }
    let scale = nice_ceil(max_t.max(1.0));
    let floor = figures::Floor {
        title: format!("{} at t = {:.1} s", sc.file.name, s.time),
        boxes,
        robots,
        ropes,
        tension_scale_n: scale,
        tension_scale_note: format!("scale fitted to this snapshot (max {max_t:.1} N)"),
    };
    figures::floor(path, &floor).map_err(|e| CliError::Failed(format!("cannot write figure: {e}")))
}

/// The smallest of 1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8 × 10ᵏ that is at least `x` (> 0): the
/// replay page's rule for the top of a fitted tension scale.
fn nice_ceil(x: f64) -> f64 {
    let p = 10f64.powf(x.log10().floor());
    for m in [1.0, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0] {
        if m * p >= x * (1.0 - 1e-9) {
            return m * p;
        }
    }
    10.0 * p
}
