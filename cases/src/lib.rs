//! brakefe cases: the case-file schema, the vehicle → load physics, and the runners that
//! turn a case into a finite-element analysis and its output files.
//!
//! A case file is TOML; its top-level `model` key picks the analysis:
//! `strip2d`, `sector3d`, `frame2d` or `bounce_pitch`.

pub mod dynamics;
pub mod error;
pub mod parse;

pub use error::CaseError;

use std::path::{Path, PathBuf};

/// What a finished case reports to the batch table (`summary.csv`): the case name, the
/// model, where its outputs are, and named scalar metrics in a fixed order.
#[derive(Clone, Debug)]
pub struct CaseOutcome {
    pub name: String,
    pub model: String,
    pub out_dir: PathBuf,
    pub metrics: Vec<(String, f64)>,
}

/// Where a runner finds its input and writes its output.
#[derive(Clone, Debug)]
pub struct CaseContext {
    /// The case file (for error messages and relative paths).
    pub file: PathBuf,
    /// The directory the finished case's output directory must end up as.
    pub out_dir: PathBuf,
}

impl CaseContext {
    pub fn input_error(&self, key: impl Into<String>, reason: impl Into<String>) -> CaseError {
        CaseError::input(&self.file, key, reason)
    }
    pub fn file(&self) -> &Path {
        &self.file
    }
}
