//! Case-file errors: every one names the file, the key (dotted TOML path) and the reason,
//! including the allowed range where there is one.

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    /// A value in the case file is missing, unknown, of the wrong type or out of range.
    #[error("{file}: `{key}`: {reason}")]
    Input {
        file: PathBuf,
        key: String,
        reason: String,
    },
    /// The file is not valid TOML: the position (1-based line and column, in
    /// characters) of the offending text and the TOML parser's message.
    #[error("{file}:{line}:{column}: not valid TOML: {reason}")]
    Syntax {
        file: PathBuf,
        line: usize,
        column: usize,
        reason: String,
    },
    /// The file could not be read.
    #[error("{file}: {reason}")]
    File { file: PathBuf, reason: String },
    /// The model was valid input but the analysis failed (singular system, bad mesh…).
    #[error("{file}: analysis failed: {reason}")]
    Analysis { file: PathBuf, reason: String },
    /// A case derived from another file (a study case, a run with `--set`) was refused:
    /// where it came from (the study case and its axis values, or the `--set` argument)
    /// and the error of the derived document.
    #[error("{origin}: {inner}")]
    Derived {
        origin: String,
        inner: Box<CaseError>,
    },
    /// Writing results failed; nothing was left half-written.
    #[error("{file}: writing results to {dir}: {reason}")]
    Output {
        file: PathBuf,
        dir: PathBuf,
        reason: String,
    },
}

impl CaseError {
    pub fn input(
        file: impl Into<PathBuf>,
        key: impl Into<String>,
        reason: impl Into<String>,
    ) -> Self {
        CaseError::Input {
            file: file.into(),
            key: key.into(),
            reason: reason.into(),
        }
    }
}
