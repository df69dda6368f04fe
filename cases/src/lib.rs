//! brakefe cases: the case-file schema, the vehicle → load physics, and the runners that
//! turn a case into a finite-element analysis and its output files.
//!
//! A case file is TOML; its top-level `model` key picks the analysis:
//! `strip2d`, `sector3d`, `frame2d` or `bounce_pitch`.

pub mod batch;
pub mod coupled;
pub mod dynamics;
pub mod error;
pub mod load;
pub mod parse;
pub mod schema;
pub mod sector;
pub mod stress;
pub mod strip;
pub mod thermal;
pub mod write;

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

/// A case document parsed as a TOML table.
fn parse_table(file: &Path, text: &str) -> Result<toml::Table, CaseError> {
    text.parse::<toml::Table>()
        .map_err(|e: toml::de::Error| CaseError::File {
            file: file.to_path_buf(),
            reason: format!("not valid TOML: {}", e.message()),
        })
}

/// The `model` key of a case document, read leniently (the model's own schema checks the rest).
fn model_of(file: &Path, text: &str) -> Result<String, CaseError> {
    let doc = parse_table(file, text)?;
    match doc.get("model") {
        Some(toml::Value::String(m)) => Ok(m.clone()),
        Some(_) => Err(CaseError::input(file, "model", "must be a string")),
        None => Err(CaseError::input(
            file,
            "model",
            "missing; expected one of strip2d, sector3d, frame2d, bounce_pitch",
        )),
    }
}

fn read(file: &Path) -> Result<String, CaseError> {
    std::fs::read_to_string(file).map_err(|e| CaseError::File {
        file: file.to_path_buf(),
        reason: format!("cannot read: {e}"),
    })
}

/// Run one case file, writing its outputs to `out_dir` (replaced atomically).
pub fn run_case(file: &Path, out_dir: &Path) -> Result<CaseOutcome, CaseError> {
    let text = read(file)?;
    let ctx = CaseContext {
        file: file.to_path_buf(),
        out_dir: out_dir.to_path_buf(),
    };
    match model_of(file, &text)?.as_str() {
        "strip2d" => strip::run(&ctx, &text),
        "sector3d" => sector::run(&ctx, &text),
        "frame2d" => dynamics::run_frame2d(&ctx, parse_table(file, &text)?),
        "bounce_pitch" => dynamics::run_bounce_pitch(&ctx, parse_table(file, &text)?),
        other => Err(ctx.input_error(
            "model",
            format!("`{other}`: expected one of strip2d, sector3d, frame2d, bounce_pitch"),
        )),
    }
}

/// Mesh a thermal case and write only the mesh; returns the VTU path.
pub fn mesh_case(file: &Path, out_dir: &Path) -> Result<PathBuf, CaseError> {
    let text = read(file)?;
    let ctx = CaseContext {
        file: file.to_path_buf(),
        out_dir: out_dir.to_path_buf(),
    };
    match model_of(file, &text)?.as_str() {
        "strip2d" => strip::mesh_only(&ctx, &text),
        "sector3d" => sector::mesh_only(&ctx, &text),
        other => Err(ctx.input_error(
            "model",
            format!("`{other}` has no mesh to write; expected strip2d or sector3d"),
        )),
    }
}

/// The case name of a file (the `name` key), or the file stem.
pub fn case_name(file: &Path) -> String {
    let stem = file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "case".into());
    std::fs::read_to_string(file)
        .ok()
        .and_then(|t| t.parse::<toml::Table>().ok())
        .and_then(|d| d.get("name").and_then(|v| v.as_str()).map(str::to_string))
        .filter(|n| {
            !n.is_empty()
                && n.chars()
                    .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
        })
        .unwrap_or(stem)
}

/// A mesher error as a case error (input errors keep their key).
pub(crate) fn mesh_error(ctx: &CaseContext, e: mesh::MeshError) -> CaseError {
    match e {
        mesh::MeshError::Input { key, reason } => ctx.input_error(key, reason),
        other => CaseError::Analysis {
            file: ctx.file.clone(),
            reason: other.to_string(),
        },
    }
}
