//! `cordon scenarios [show NAME | generate --seed N ...]`: the built-in scenarios, and
//! generated scenes (`docs/generated-scenes.md`).

use crate::error::{CliError, CliResult};
use lab::scenario::{GenerateParams, GeneratedScene};
use std::path::PathBuf;

/// Flags of `scenarios`.
#[derive(clap::Args, Debug)]
pub struct ScenariosArgs {
    #[command(subcommand)]
    command: Option<ScenariosCommand>,
}

// Parsed once per process: the size of the largest variant costs nothing.
#[allow(clippy::large_enum_variant)]
#[derive(clap::Subcommand, Debug)]
enum ScenariosCommand {
    /// Print a built-in scenario's TOML (a starting point for your own file).
    Show {
        /// Its name.
        name: String,
    },
    /// Print a generated scene's TOML: a group of boxes in general position at any heading
    /// and place, Bonnie, Clyde and Ben placed round it as in `paper`
    /// (docs/generated-scenes.md states the distribution).
    Generate(GenerateArgs),
}

/// Flags of `scenarios generate`.
#[derive(clap::Args, Debug)]
pub struct GenerateArgs {
    /// Seed of the generator (and the scene's sensor-noise `seed`).
    #[arg(long, value_name = "N")]
    pub seed: u64,
    /// The task plan, comma-separated. Default: bind,ratchet:3,floss:2.
    #[arg(long, value_name = "PLAN")]
    pub plan: Option<String>,
    /// Write the TOML to this file instead of stdout.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// The distribution's flags.
    #[command(flatten)]
    pub scene: SceneFlags,
}

/// The generator's distribution, as flags (shared by `scenarios generate` and `trials
/// --generated`). A range is `A..B` (both included) or one value `A`.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct SceneFlags {
    /// Number of boxes, MIN..MAX within 1..=8. Default 2..5.
    #[arg(long, value_name = "MIN..MAX", allow_hyphen_values = true)]
    pub boxes: Option<String>,
    /// Exactly K boxes (the same as --boxes K..K).
    #[arg(long, value_name = "K", conflicts_with = "boxes")]
    pub box_count: Option<usize>,
    /// Each box's length and width, m, within [0.05, 2]. Default 0.2..0.6.
    #[arg(long, value_name = "A..B", allow_hyphen_values = true)]
    pub side_m: Option<String>,
    /// Each box's mass, kg, within (0, 1000]. Default 1.5..6.
    #[arg(long, value_name = "A..B", allow_hyphen_values = true)]
    pub mass_kg: Option<String>,
    /// Gap between a new box and the box it is placed beside, m, within [0, 0.5]. Default 0..0.1.
    #[arg(long, value_name = "A..B", allow_hyphen_values = true)]
    pub gap_m: Option<String>,
    /// Largest difference between two boxes' headings, degrees, in [0, 90]. Default 25.
    #[arg(long, value_name = "D", allow_hyphen_values = true)]
    pub spread_deg: Option<f64>,
    /// The group's heading, degrees, within [-360, 720]. Default 0..360.
    #[arg(long, value_name = "A..B", allow_hyphen_values = true)]
    pub heading_deg: Option<String>,
    /// The group's centre, x and y each, m, within [-1000, 1000]. Default -5..5.
    #[arg(long, value_name = "A..B", allow_hyphen_values = true)]
    pub centre_m: Option<String>,
}

/// Parses `A..B` or `A` into (A, B) for `flag`.
fn parse_range<T: std::str::FromStr + Copy>(flag: &str, text: &str) -> CliResult<(T, T)> {
    let bad = || {
        CliError::input(
            flag,
            format!("`{text}` is not a range `A..B` or a single value `A`"),
        )
    };
    let one = |s: &str| s.trim().parse::<T>().map_err(|_| bad());
    match text.split_once("..") {
        Some((a, b)) => Ok((one(a)?, one(b)?)),
        None => {
            let v = one(text)?;
            Ok((v, v))
        }
    }
}

impl SceneFlags {
    /// The generator's parameters for `seed` and `plan` (default when `None`); every range
    /// checked, errors naming the flag.
    pub fn params(&self, seed: u64, plan: Option<&str>) -> CliResult<GenerateParams> {
        let mut p = GenerateParams {
            seed,
            ..GenerateParams::default()
        };
        if let Some(b) = &self.boxes {
            p.boxes = parse_range("--boxes", b)?;
        }
        if let Some(k) = self.box_count {
            p.boxes = (k, k);
        }
        if let Some(s) = &self.side_m {
            p.side_m = parse_range("--side-m", s)?;
        }
        if let Some(s) = &self.mass_kg {
            p.mass_kg = parse_range("--mass-kg", s)?;
        }
        if let Some(s) = &self.gap_m {
            p.gap_m = parse_range("--gap-m", s)?;
        }
        if let Some(d) = self.spread_deg {
            p.spread_deg = d;
        }
        if let Some(s) = &self.heading_deg {
            p.heading_deg = parse_range("--heading-deg", s)?;
        }
        if let Some(s) = &self.centre_m {
            p.centre_m = parse_range("--centre-m", s)?;
        }
        if let Some(plan) = plan {
            p.plan = plan.split(',').map(|s| s.trim().to_string()).collect();
        }
        p.check().map_err(|e| {
            let flag = if e.field == "boxes" && self.box_count.is_some() {
                "--box-count".to_string()
            } else {
                format!("--{}", e.field)
            };
            CliError::input(flag, e.reason)
        })?;
        Ok(p)
    }

    /// Generates the scene of `p` (already checked).
    pub fn generate(p: &GenerateParams) -> CliResult<GeneratedScene> {
        lab::scenario::generate(p).map_err(|e| {
            CliError::Failed(format!(
                "scenarios generate --seed {}: {}: {}",
                p.seed, e.field, e.reason
            ))
        })
    }
}

/// Width the listing is wrapped to, columns: the name column, two spaces, the description.
const LINE_WIDTH: usize = 100;

/// `text` broken at spaces into lines of at most `width` characters (a longer word gets a
/// line of its own).
fn wrap(text: &str, width: usize) -> Vec<String> {
    let width = width.max(20);
    let mut lines = vec![String::new()];
    for word in text.split_whitespace() {
        let cur = lines.last_mut().expect("one line at least");
        if !cur.is_empty() && cur.chars().count() + 1 + word.chars().count() > width {
            lines.push(word.to_string());
        } else {
            if !cur.is_empty() {
                cur.push(' ');
            }
            cur.push_str(word);
        }
    }
    lines
}

/// Runs `scenarios`.
pub fn run(args: ScenariosArgs) -> CliResult<()> {
    match args.command {
        None => {
            let width = lab::scenario::BUILT_IN
                .iter()
                .map(|(n, _)| n.chars().count())
                .max()
                .unwrap_or(0);
            for (name, text) in lab::scenario::BUILT_IN {
                let about = text
                    .lines()
                    .take_while(|l| l.starts_with('#'))
                    .map(|l| l.trim_start_matches('#').trim())
                    .collect::<Vec<_>>()
                    .join(" ");
                for (k, line) in wrap(&about, LINE_WIDTH.saturating_sub(width + 2))
                    .iter()
                    .enumerate()
                {
                    let label = if k == 0 { *name } else { "" };
                    println!("{label:<width$}  {line}");
                }
            }
            Ok(())
        }
        Some(ScenariosCommand::Show { name }) => match lab::scenario::built_in(&name) {
            Some(text) => {
                print!("{text}");
                Ok(())
            }
            None => Err(CliError::input(
                "NAME",
                format!(
                    "no built-in scenario `{name}`; there are: {}",
                    lab::scenario::BUILT_IN
                        .iter()
                        .map(|(n, _)| *n)
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )),
        },
        Some(ScenariosCommand::Generate(g)) => {
            let p = g.scene.params(g.seed, g.plan.as_deref())?;
            let scene = SceneFlags::generate(&p)?;
            match &g.out {
                Some(path) => {
                    crate::output::check_outputs(&[("--out", Some(path))])?;
                    lab::atomic::write_atomic(path, scene.text.as_bytes())
                        .map_err(|e| CliError::Failed(format!("cannot write {e}")))
                }
                None => {
                    print!("{}", scene.text);
                    Ok(())
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::wrap;

    #[test]
    fn wrapping_keeps_lines_within_the_width() {
        let text = "one two three four five six seven eight nine ten eleven twelve thirteen";
        let lines = wrap(text, 20);
        assert!(lines.len() > 2);
        assert!(lines.iter().all(|l| l.chars().count() <= 20), "{lines:?}");
        assert_eq!(lines.join(" "), text);
        assert_eq!(wrap("", 20), vec![String::new()]);
    }
}
