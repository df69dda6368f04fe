//! The error type of the `results` crate: every variant names the file, and for a reported
//! table the line and column, with what is allowed.

use std::path::PathBuf;

/// Why reading results, a reported table, or writing a comparison/report failed.
#[derive(Debug, thiserror::Error)]
pub enum ResultsError {
    /// Reading or writing a file failed (the output crate's error names the path).
    #[error(transparent)]
    Output(#[from] output::OutputError),
    /// A `summary.json` is not valid JSON.
    #[error("{}: not valid JSON: {source}", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// The parser's message.
        #[source]
        source: serde_json::Error,
    },
    /// A result file lacks a value brakefe always writes (an old or foreign file).
    #[error("{}: missing or non-numeric `{key}`", path.display())]
    Missing {
        /// The file.
        path: PathBuf,
        /// Dotted key or column name.
        key: String,
    },
    /// A results directory holds no case (no `*/summary.json`).
    #[error("{}: no case results (no <case>/summary.json); run `brakefe batch --out {}` first", dir.display(), dir.display())]
    NoResults {
        /// The directory.
        dir: PathBuf,
    },
    /// A row of a reported table is malformed or names something that does not exist.
    #[error("{}:{line}: column `{column}`: {reason}", file.display())]
    Row {
        /// The reported CSV (or curve) file.
        file: PathBuf,
        /// 1-based line of the row.
        line: usize,
        /// The column at fault.
        column: String,
        /// What is wrong and what is allowed.
        reason: String,
    },
    /// A reported table as a whole is unusable (no header, missing columns, no rows).
    #[error("{}: {reason}", file.display())]
    Table {
        /// The file.
        file: PathBuf,
        /// What is wrong.
        reason: String,
    },
}
