//! `cordon scenarios [show NAME]`: the built-in scenarios.

use crate::error::{CliError, CliResult};

/// Flags of `scenarios`.
#[derive(clap::Args, Debug)]
pub struct ScenariosArgs {
    #[command(subcommand)]
    command: Option<ScenariosCommand>,
}

#[derive(clap::Subcommand, Debug)]
enum ScenariosCommand {
    /// Print a built-in scenario's TOML (a starting point for your own file).
    Show {
        /// Its name.
        name: String,
    },
}

/// Runs `scenarios`.
pub fn run(args: ScenariosArgs) -> CliResult<()> {
    match args.command {
        None => {
            for (name, text) in lab::scenario::BUILT_IN {
                let about = text
                    .lines()
                    .take_while(|l| l.starts_with('#'))
                    .map(|l| l.trim_start_matches('#').trim())
                    .collect::<Vec<_>>()
                    .join(" ");
                println!("{name:<12} {about}");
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
    }
}
