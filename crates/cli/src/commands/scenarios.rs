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
