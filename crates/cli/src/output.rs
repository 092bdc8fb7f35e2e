//! Printing results: JSON on `--json`, a short human summary otherwise.

use crate::error::{CliError, CliResult};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Checks output files named by flags before a command runs (`(flag, path)` pairs): each
/// must be a file this process can write (a symlink is followed, a device written to); no
/// two may name the same file. Exit 2 naming the flag otherwise.
pub fn check_outputs(outputs: &[(&str, Option<&Path>)]) -> CliResult<()> {
    let mut seen: Vec<(&str, PathBuf)> = Vec::new();
    for (flag, path) in outputs {
        let Some(path) = path else { continue };
        let target = lab::atomic::check_output(path).map_err(|e| CliError::input(*flag, e))?;
        let file = match target {
            lab::atomic::Target::File(p) | lab::atomic::Target::Device(p) => p,
        };
        // The same file under two spellings: compare the folder's canonical path.
        let key = std::fs::canonicalize(lab::atomic::parent_of(&file))
            .map(|d| d.join(file.file_name().unwrap_or_default()))
            .unwrap_or(file);
        if let Some((other, _)) = seen.iter().find(|(_, k)| *k == key) {
            return Err(CliError::input(
                *flag,
                format!("names the same file as {other}: {}", path.display()),
            ));
        }
        seen.push((flag, key));
    }
    Ok(())
}

/// Checks an output folder before a command runs: it may exist (as a folder) or not yet;
/// its nearest existing ancestor must be a folder. Exit 2 naming `flag` otherwise.
pub fn check_out_dir(flag: &str, dir: &Path) -> CliResult<()> {
    if dir.as_os_str().is_empty() {
        return Err(CliError::input(flag, "is empty: give a folder"));
    }
    let mut at = dir;
    loop {
        match std::fs::metadata(at) {
            Ok(md) if md.is_dir() => return Ok(()),
            Ok(_) if at == dir => {
                return Err(CliError::input(
                    flag,
                    format!("{} is not a folder", dir.display()),
                ))
            }
            Ok(_) => {
                return Err(CliError::input(
                    flag,
                    format!(
                        "{} is not a folder, so {} cannot be made",
                        at.display(),
                        dir.display()
                    ),
                ))
            }
            Err(_) => match at.parent() {
                Some(p) if !p.as_os_str().is_empty() => at = p,
                _ => return Ok(()),
            },
        }
    }
}

/// Creates the output folder `dir` (checked by [`check_out_dir`]) with its missing parents;
/// returns the outermost folder it created, which the command removes again (if still empty)
/// when it fails. Exit 1 if it cannot be created.
pub fn create_out_dir(flag: &str, dir: &Path) -> CliResult<Option<PathBuf>> {
    let mut first_missing = None;
    let mut at = Some(dir);
    while let Some(p) = at.filter(|p| !p.as_os_str().is_empty() && !p.exists()) {
        first_missing = Some(p.to_path_buf());
        at = p.parent();
    }
    std::fs::create_dir_all(dir)
        .map_err(|e| CliError::Failed(format!("{flag}: cannot create {}: {e}", dir.display())))?;
    Ok(first_missing)
}

/// Removes the empty folders from `dir` up to `created` (what [`create_out_dir`] made),
/// after a failed command. Folders that hold anything stay.
pub fn remove_created_dirs(dir: &Path, created: &Path) {
    let mut at = Some(dir);
    while let Some(p) = at {
        if std::fs::remove_dir(p).is_err() || p == created {
            break;
        }
        at = p.parent();
    }
}

/// Commits the command's output batch: exit 1 if a file cannot be put in place.
pub fn commit(batch: lab::atomic::Batch) -> CliResult<()> {
    batch
        .commit()
        .map_err(|e| CliError::Failed(format!("cannot write {e}")))
}

/// The version of every JSON document cordon writes: each command's `--json` output, the
/// `summary.json` files, trial lines and their summary carry it as `schema_version`
/// (docs/cli.md, *JSON output*). A change that removes or renames a field, or changes a
/// field's meaning or unit, comes with a new version; added fields do not.
pub const SCHEMA_VERSION: u32 = 1;

/// A JSON object with `schema_version` first, then `value`'s own fields.
#[derive(Serialize)]
struct Versioned<'a, T: Serialize> {
    schema_version: u32,
    #[serde(flatten)]
    value: &'a T,
}

/// `value` (a struct or map) as pretty JSON, `schema_version` its first field.
pub fn to_json_pretty<T: Serialize>(value: &T) -> CliResult<String> {
    serde_json::to_string_pretty(&Versioned {
        schema_version: SCHEMA_VERSION,
        value,
    })
    .map_err(|e| CliError::Failed(format!("cannot encode JSON: {e}")))
}

/// Prints `value` as pretty JSON on stdout ([`to_json_pretty`]).
pub fn print_json<T: Serialize>(value: &T) -> CliResult<()> {
    let text = to_json_pretty(value)?;
    println!("{text}");
    Ok(())
}

/// Prints one line per box: centre (m) and heading (degrees).
pub fn print_poses(poses: &[analysis::boxes::PoseReport]) {
    for (k, p) in poses.iter().enumerate() {
        println!(
            "  box {}: x {:.4} m, y {:.4} m, heading {:.2}°",
            k + 1,
            p.x,
            p.y,
            p.heading_deg
        );
    }
}
