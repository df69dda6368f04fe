//! The single error type of the `output` crate.
//!
//! Every variant carries the path of the file (or directory) being written or read, so a
//! message like `out/run1/temperature_0003.vtu: non-finite value NaN in point field "T"
//! at index 17` can be shown to the user without further context.

use std::io;
use std::path::{Path, PathBuf};

/// Why writing (or reading back) an output file failed; always names the path.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// An operating-system call failed; `action` says which one (`"create temp file"`,
    /// `"rename"`, …).
    #[error("{}: cannot {action}: {source}", path.display())]
    Io {
        /// The file or directory the operation was applied to.
        path: PathBuf,
        /// What was being attempted, in a few words.
        action: &'static str,
        /// The underlying I/O error.
        #[source]
        source: io::Error,
    },
    /// The data handed to a writer is inconsistent (wrong lengths, bad index, empty name, …).
    #[error("{}: invalid data: {reason}", path.display())]
    Invalid {
        /// The file that was to be written.
        path: PathBuf,
        /// A human-readable description of the inconsistency.
        reason: String,
    },
    /// A NaN or infinite number was about to be written.
    #[error("{}: non-finite value {value} in {what} at index {index}", path.display())]
    NonFinite {
        /// The file that was to be written.
        path: PathBuf,
        /// The column, field or JSON location holding the value, e.g. `column "T_max"`.
        what: String,
        /// Row (CSV), point/cell (VTK) or entry (PVD) index of the value; 0 for JSON.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// vtkio refused to encode the grid.
    #[error("{}: VTK encoding failed: {reason}", path.display())]
    Vtk {
        /// The `.vtu` file that was to be written.
        path: PathBuf,
        /// vtkio's error message.
        reason: String,
    },
    /// serde_json failed to serialize the value.
    #[error("{}: JSON serialization failed: {source}", path.display())]
    Json {
        /// The `.json` file that was to be written.
        path: PathBuf,
        /// serde_json's error.
        #[source]
        source: serde_json::Error,
    },
    /// A file being read back (see [`crate::read_csv`]) is malformed.
    #[error("{}:{line}: {reason}", path.display())]
    Parse {
        /// The file being read.
        path: PathBuf,
        /// 1-based line number where the problem was found.
        line: usize,
        /// What is wrong.
        reason: String,
    },
}

impl OutputError {
    /// The path of the file or directory the error is about.
    pub fn path(&self) -> &Path {
        match self {
            OutputError::Io { path, .. }
            | OutputError::Invalid { path, .. }
            | OutputError::NonFinite { path, .. }
            | OutputError::Vtk { path, .. }
            | OutputError::Json { path, .. }
            | OutputError::Parse { path, .. } => path,
        }
    }

    /// Shorthand for an [`OutputError::Io`].
    pub fn io(path: &Path, action: &'static str, source: io::Error) -> Self {
        OutputError::Io {
            path: path.to_path_buf(),
            action,
            source,
        }
    }

    /// Shorthand for an [`OutputError::Invalid`].
    pub(crate) fn invalid(path: &Path, reason: impl Into<String>) -> Self {
        OutputError::Invalid {
            path: path.to_path_buf(),
            reason: reason.into(),
        }
    }
}
