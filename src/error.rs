//! One error type for the whole crate.
//!
//! Input errors name the file, the key, the value and what was expected; numerical failures
//! carry the context (what was being solved) so that a failed job can be reported as a row.

use std::fmt;

/// Every error vbisweep reports.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A value in an input file (or a `--set` override) is wrong.
    #[error("{file}: key `{key}` = {value}: expected {expected}")]
    Input {
        /// File the value came from (or `--set` / `--axis` for command-line input).
        file: String,
        /// Dotted key path, e.g. `bridge.span_length_m`.
        key: String,
        /// The offending value as written (or `<missing>`).
        value: String,
        /// What would have been accepted.
        expected: String,
    },
    /// The file could not be parsed at all (syntax error).
    #[error("{file}: {message}")]
    Parse {
        /// File being parsed.
        file: String,
        /// Parser message (includes line and column where known).
        message: String,
    },
    /// An operating-system I/O error on a path.
    #[error("{path}: {source}")]
    Io {
        /// Path being read or written.
        path: String,
        /// Underlying error.
        #[source]
        source: std::io::Error,
    },
    /// Writing or reading a table failed.
    #[error("{path}: {message}")]
    Output {
        /// Table file.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// A numerical failure inside a job (singular matrix, non-finite state, no convergence).
    #[error("numerical failure in {context}: {message}")]
    Numerical {
        /// What was being computed (e.g. `modal analysis`, `time step 1234 at t = 1.234 s`).
        context: String,
        /// What went wrong.
        message: String,
    },
    /// An invalid combination of otherwise valid inputs.
    #[error("{0}")]
    Invalid(String),
}

/// A number written out in hundreds of digits (`1e300` as Rust and TOML display it) in
/// exponent form, so that a message stays one readable line; anything else unchanged.
fn compact_number(text: String) -> String {
    if text.len() > 24 {
        if let Ok(x) = text.parse::<f64>() {
            return format!("{x:e}");
        }
    }
    text
}

/// Crate-wide result type.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// Input error helper: `file`, dotted `key`, offending `value`, and what was `expected`.
    pub fn input(
        file: impl Into<String>,
        key: impl Into<String>,
        value: impl fmt::Display,
        expected: impl Into<String>,
    ) -> Self {
        Error::Input {
            file: file.into(),
            key: key.into(),
            value: compact_number(value.to_string()),
            expected: expected.into(),
        }
    }

    /// Numerical failure helper.
    pub fn numerical(context: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Numerical {
            context: context.into(),
            message: message.into(),
        }
    }

    /// I/O error helper naming the path.
    pub fn io(path: impl AsRef<std::path::Path>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.as_ref().display().to_string(),
            source,
        }
    }

    /// The same error, saying which input it came from (a scenario file, `--set`, an axis):
    /// numerical failures and invalid combinations carry no source of their own.
    pub fn in_source(self, source: &str) -> Self {
        match self {
            Error::Numerical { context, message } => Error::Numerical {
                context: format!("{source}: {context}"),
                message,
            },
            Error::Invalid(m) => Error::Invalid(format!("{source}: {m}")),
            other => other,
        }
    }

    /// A numerical failure with the input keys that set the failing quantity appended, so the
    /// message says what to look at.
    pub fn with_keys(self, keys: &str) -> Self {
        match self {
            Error::Numerical { context, message } => Error::Numerical {
                context,
                message: format!("{message} (set by {keys})"),
            },
            other => other,
        }
    }

    /// Table read/write error helper.
    pub fn output(path: impl AsRef<std::path::Path>, message: impl fmt::Display) -> Self {
        Error::Output {
            path: path.as_ref().display().to_string(),
            message: message.to_string(),
        }
    }
}
