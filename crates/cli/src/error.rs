//! Errors of the command-line tool and their exit codes.

use std::fmt;

/// What went wrong, and so which exit code the process ends with.
#[derive(Debug)]
pub enum CliError {
    /// Bad input: a flag or file the user gave. Exit code 2.
    Input {
        /// The flag or field at fault, as the user wrote it (`--w1`, `--boxes`).
        field: String,
        /// Why it was refused.
        reason: String,
    },
    /// The command could not complete for another reason (I/O, a numerical failure). Exit code 1.
    Failed(String),
    /// A task plan ran to its end and its outputs were written, but a task missed its success
    /// definition: an outcome of the experiment, not a fault of the tool. Exit code 3.
    Unsuccessful(String),
}

impl CliError {
    /// A bad-input error naming the flag.
    pub fn input(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::Input {
            field: field.into(),
            reason: reason.into(),
        }
    }

    /// The process exit code for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            Self::Input { .. } => 2,
            Self::Failed(_) => 1,
            Self::Unsuccessful(_) => 3,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Input { field, reason } => write!(f, "{field}: {reason}"),
            Self::Failed(msg) | Self::Unsuccessful(msg) => write!(f, "{msg}"),
        }
    }
}

/// Result of a command.
pub type CliResult<T> = Result<T, CliError>;

/// Checks that a flag's value is finite and strictly positive.
pub fn positive(flag: &str, value: f64) -> CliResult<f64> {
    if !value.is_finite() {
        return Err(CliError::input(
            flag,
            format!("must be a finite number, got {value}"),
        ));
    }
    if value <= 0.0 {
        return Err(CliError::input(
            flag,
            format!("must be positive, got {value}"),
        ));
    }
    Ok(value)
}

/// Checks that a flag's value is finite and within `[lo, hi]`.
pub fn in_range(flag: &str, value: f64, lo: f64, hi: f64) -> CliResult<f64> {
    if !value.is_finite() || value < lo || value > hi {
        return Err(CliError::input(
            flag,
            format!("must be a finite number in [{lo}, {hi}], got {value}"),
        ));
    }
    Ok(value)
}
