//! brakefe cases: the case-file schema, the vehicle → load physics, and the runners that
//! turn a case into a finite-element analysis and its output files.
//!
//! A case file is TOML; its top-level `model` key picks the analysis:
//! `strip2d`, `sector3d`, `frame2d` or `bounce_pitch`.

pub mod batch;
pub mod dynamics;
pub mod error;
pub mod parse;
#[cfg(test)]
mod proptests;
pub mod thermal;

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
    /// Warnings of a doubtful result, `kind: message` (empty when none).
    pub warnings: Vec<String>,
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

/// The analysis a case document asks for (its top-level `model` key).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelKind {
    Thermal(thermal::ThermalKind),
    Frame2d,
    BouncePitch,
}

impl ModelKind {
    const ALL: &'static str = "strip2d, sector3d, frame2d, bounce_pitch";

    /// Read the `model` key of a document.
    pub fn of(ctx: &CaseContext, doc: &toml::Table) -> Result<Self, CaseError> {
        use thermal::ThermalKind;
        match doc.get("model") {
            Some(toml::Value::String(m)) => {
                match m.as_str() {
                    "strip2d" => Ok(ModelKind::Thermal(ThermalKind::Strip)),
                    "sector3d" => Ok(ModelKind::Thermal(ThermalKind::Sector)),
                    "frame2d" => Ok(ModelKind::Frame2d),
                    "bounce_pitch" => Ok(ModelKind::BouncePitch),
                    other => Err(ctx
                        .input_error("model", format!("`{other}`: expected one of {}", Self::ALL))),
                }
            }
            Some(_) => Err(ctx.input_error("model", "must be a string")),
            None => {
                Err(ctx.input_error("model", format!("missing; expected one of {}", Self::ALL)))
            }
        }
    }
}

fn read(file: &Path) -> Result<String, CaseError> {
    std::fs::read_to_string(file).map_err(|e| CaseError::File {
        file: file.to_path_buf(),
        reason: format!("cannot read: {e}"),
    })
}

/// Run one case file, writing its outputs to `out_dir` (replaced atomically). The text
/// is parsed to a TOML table once; the model's runner takes it from there.
pub fn run_case(file: &Path, out_dir: &Path) -> Result<CaseOutcome, CaseError> {
    let started = std::time::Instant::now();
    let text = read(file)?;
    let ctx = CaseContext {
        file: file.to_path_buf(),
        out_dir: out_dir.to_path_buf(),
    };
    let doc = parse::parse_toml(&ctx, &text)?;
    match ModelKind::of(&ctx, &doc)? {
        ModelKind::Thermal(kind) => thermal::run(&ctx, kind, doc, started),
        ModelKind::Frame2d => dynamics::run_frame2d(&ctx, doc),
        ModelKind::BouncePitch => dynamics::run_bounce_pitch(&ctx, doc),
    }
}

/// Mesh a thermal case and write only the mesh; returns the VTU path.
pub fn mesh_case(file: &Path, out_dir: &Path) -> Result<PathBuf, CaseError> {
    let text = read(file)?;
    let ctx = CaseContext {
        file: file.to_path_buf(),
        out_dir: out_dir.to_path_buf(),
    };
    let doc = parse::parse_toml(&ctx, &text)?;
    match ModelKind::of(&ctx, &doc)? {
        ModelKind::Thermal(kind) => thermal::mesh_only(&ctx, kind, doc),
        _ => Err(ctx.input_error(
            "model",
            "this model has no mesh to write; expected strip2d or sector3d",
        )),
    }
}

/// The validated case name of a file: its `name` key, checked by
/// [`parse::check_name`] (the output directory is named after it). A file that cannot be
/// read, is not TOML, or has no valid `name` is an error naming the file (and the key).
pub fn case_name(file: &Path) -> Result<String, CaseError> {
    let text = read(file)?;
    let ctx = CaseContext {
        file: file.to_path_buf(),
        out_dir: PathBuf::new(),
    };
    let doc = parse::parse_toml(&ctx, &text)?;
    match doc.get("name") {
        Some(toml::Value::String(n)) => {
            parse::check_name(&ctx, n)?;
            Ok(n.clone())
        }
        Some(other) => Err(ctx.input_error(
            "name",
            format!("invalid type: {}, expected a string", other.type_str()),
        )),
        None => Err(ctx.input_error("name", "missing (the case and output directory name)")),
    }
}
