//! Trial files: JSON lines appended one `write` each as trials finish, read back to resume a
//! run or to merge shards. A last line without its newline is a torn write (the process was
//! killed, or the disk filled, mid-line): it is dropped, never parsed as data.

use super::line::{Identity, TrialLine, SCHEMA_VERSION};
use crate::error::{CliError, CliResult};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

/// A trial line read from a file, with where it was.
#[derive(Debug, Clone)]
pub struct Located {
    /// The line.
    pub line: TrialLine,
    /// Its 1-based line number in its file.
    pub number: usize,
}

/// A trial file read whole.
#[derive(Debug)]
pub struct TrialFile {
    /// Its complete lines, in file order.
    pub lines: Vec<Located>,
    /// Length of its complete lines, bytes (where a torn tail starts).
    pub complete_len: u64,
    /// Length of a torn last line, bytes (0: none).
    pub torn_len: u64,
}

/// Reads the trial file `path` (`flag` names it in errors). A line that ends in a newline but
/// is not a trial line of [`SCHEMA_VERSION`] is refused, with its number; a torn last line is
/// left out and measured.
pub fn read(path: &Path, flag: &str) -> CliResult<TrialFile> {
    let bytes = std::fs::read(path)
        .map_err(|e| CliError::input(flag, format!("cannot read {}: {e}", path.display())))?;
    let complete_len = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |k| k + 1);
    let text = std::str::from_utf8(&bytes[..complete_len]).map_err(|e| {
        CliError::input(
            flag,
            format!("{} is not UTF-8 text (a trial file?): {e}", path.display()),
        )
    })?;
    let mut lines = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        let number = k + 1;
        if raw.trim().is_empty() {
            continue;
        }
        let at = || format!("{} line {number}", path.display());
        let version: serde_json::Value = serde_json::from_str(raw)
            .map_err(|e| CliError::input(flag, format!("{} is not JSON: {e}", at())))?;
        match version.get("schema_version").and_then(|v| v.as_u64()) {
            Some(v) if v == u64::from(SCHEMA_VERSION) => {}
            Some(v) => {
                return Err(CliError::input(
                    flag,
                    format!(
                        "{} has schema_version {v}; this cordon reads version {SCHEMA_VERSION}",
                        at()
                    ),
                ))
            }
            None => {
                return Err(CliError::input(
                    flag,
                    format!("{} is not a trial line (no schema_version)", at()),
                ))
            }
        }
        let line: TrialLine = serde_json::from_value(version)
            .map_err(|e| CliError::input(flag, format!("{} is not a trial line: {e}", at())))?;
        lines.push(Located { line, number });
    }
    Ok(TrialFile {
        lines,
        complete_len: complete_len as u64,
        torn_len: (bytes.len() - complete_len) as u64,
    })
}

/// Checks that every line of `file` (read from `path`) belongs to the experiment `id` (whose
/// owner `whose` names in errors: `this run's`), lies in its seed range and has a seed of its
/// own; returns the lines by seed.
pub fn check(
    file: TrialFile,
    path: &Path,
    flag: &str,
    id: &Identity,
    whose: &str,
) -> CliResult<BTreeMap<u64, Located>> {
    let mut by_seed: BTreeMap<u64, Located> = BTreeMap::new();
    for l in file.lines {
        let at = format!("{} line {}", path.display(), l.number);
        if let Some((field, ours, theirs)) = id.difference(&l.line.identity()) {
            return Err(CliError::input(
                flag,
                format!(
                    "{at} is a trial of another experiment: its {field} is {theirs}, \
                     {whose} is {ours}"
                ),
            ));
        }
        if !(id.seed_start..=id.seed_end()).contains(&l.line.seed) {
            return Err(CliError::input(
                flag,
                format!(
                    "{at} has seed {}, outside its experiment's seeds {}..={}",
                    l.line.seed,
                    id.seed_start,
                    id.seed_end()
                ),
            ));
        }
        if let Some(first) = by_seed.get(&l.line.seed) {
            return Err(CliError::input(
                flag,
                format!("{at} repeats seed {} of line {}", l.line.seed, first.number),
            ));
        }
        by_seed.insert(l.line.seed, l);
    }
    Ok(by_seed)
}

/// A trial file open for appending, locked against a second writer.
pub struct Appender {
    file: File,
    path: PathBuf,
}

impl Appender {
    /// Opens (creating it if need be) `path` for appending and takes an exclusive lock on it:
    /// a second `trials --out` on the same file is refused while this one runs.
    pub fn open(path: &Path) -> CliResult<Appender> {
        let file = std::fs::OpenOptions::new()
            .read(true)
            .append(true)
            .create(true)
            .open(path)
            .map_err(|e| {
                CliError::input("--out", format!("cannot open {}: {e}", path.display()))
            })?;
        lock(&file).map_err(|e| CliError::input("--out", format!("{}: {e}", path.display())))?;
        Ok(Appender {
            file,
            path: path.to_path_buf(),
        })
    }

    /// Cuts the file to `len` bytes (drops a torn last line).
    pub fn truncate(&mut self, len: u64) -> CliResult<()> {
        self.file
            .set_len(len)
            .map_err(|e| CliError::Failed(format!("cannot truncate {}: {e}", self.path.display())))
    }

    /// Appends one line with a single `write` (the file is unbuffered and opened for
    /// appending), so a kill leaves whole lines and at most one torn one.
    pub fn append(&mut self, line: &TrialLine) -> CliResult<()> {
        self.file
            .write_all(line.to_json_line().as_bytes())
            .map_err(|e| CliError::Failed(format!("cannot write {}: {e}", self.path.display())))
    }
}

#[cfg(unix)]
fn lock(file: &File) -> Result<(), String> {
    use std::os::fd::AsRawFd;
    // SAFETY: flock on a file descriptor this process owns for the call's duration.
    let r = unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) };
    if r == 0 {
        return Ok(());
    }
    let e = std::io::Error::last_os_error();
    if e.kind() == std::io::ErrorKind::WouldBlock {
        Err("another `cordon trials --out` is writing this file".to_string())
    } else {
        Err(format!("cannot lock it: {e}"))
    }
}

#[cfg(not(unix))]
fn lock(_file: &File) -> Result<(), String> {
    Ok(())
}
