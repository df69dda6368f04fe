//! brakefe cases: the case-file schema, the vehicle → load physics, and the runners that
//! turn a case into a finite-element analysis and its output files.
//!
//! A case file is TOML; its top-level `model` key picks the analysis:
//! `strip2d`, `sector3d`, `frame2d` or `bounce_pitch`.

pub mod batch;
pub mod dynamics;
pub mod error;
pub mod export;
pub mod merge;
pub mod parse;
pub mod progress;
#[cfg(test)]
mod proptests;
pub mod readout;
pub mod resume;
pub mod shard;
pub mod study;
pub mod thermal;
pub mod trace;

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
    /// The `model` keyword.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Thermal(thermal::ThermalKind::Strip) => "strip2d",
            ModelKind::Thermal(thermal::ThermalKind::Sector) => "sector3d",
            ModelKind::Thermal(thermal::ThermalKind::Mesh) => "mesh",
            ModelKind::Frame2d => "frame2d",
            ModelKind::BouncePitch => "bounce_pitch",
        }
    }

    const ALL: &'static str = "strip2d, sector3d, mesh, frame2d, bounce_pitch";

    /// Read the `model` key of a document.
    pub fn of(ctx: &CaseContext, doc: &toml::Table) -> Result<Self, CaseError> {
        use thermal::ThermalKind;
        match doc.get("model") {
            Some(toml::Value::String(m)) => {
                match m.as_str() {
                    "strip2d" => Ok(ModelKind::Thermal(ThermalKind::Strip)),
                    "sector3d" => Ok(ModelKind::Thermal(ThermalKind::Sector)),
                    "mesh" => Ok(ModelKind::Thermal(ThermalKind::Mesh)),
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

pub(crate) fn read(file: &Path) -> Result<String, CaseError> {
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
    let trace = trace::Trace::of(&doc);
    run_doc(&ctx, doc, &trace, started)
}

/// Run a case document already in memory (a study case, a case with `--set` overrides):
/// `ctx.file` is the file it came from (errors name it), `ctx.out_dir` where its outputs
/// go; `trace` is recorded beside them (`case.toml`, `summary.json`'s `brakefe` and
/// `study`). `started` is when the case began (for the timing).
pub fn run_doc(
    ctx: &CaseContext,
    doc: toml::Table,
    trace: &trace::Trace,
    started: std::time::Instant,
) -> Result<CaseOutcome, CaseError> {
    match ModelKind::of(ctx, &doc)? {
        ModelKind::Thermal(kind) => thermal::run(ctx, kind, doc, started, trace),
        ModelKind::Frame2d => dynamics::run_frame2d_traced(ctx, doc, trace),
        ModelKind::BouncePitch => dynamics::run_bounce_pitch_traced(ctx, doc, trace),
    }
}

/// Check a case document without running it: the typed schema of its model, the
/// budgets that are known before meshing (strip mesh size, output files), and for a
/// thermal case the resolved inputs (materials, pad band, load, time step); for a
/// dynamics case its model is built (no integration). Returns the model.
pub fn validate(ctx: &CaseContext, doc: toml::Table) -> Result<ModelKind, CaseError> {
    let kind = ModelKind::of(ctx, &doc)?;
    match kind {
        ModelKind::Thermal(k) => {
            let case = thermal::ThermalCase::parse(ctx, k, doc)?;
            thermal::resolve::resolve(ctx, &case.common)?;
        }
        ModelKind::Frame2d => {
            let case = dynamics::frame2d::parse_frame2d(ctx, doc)?;
            dynamics::frame2d::build_frame_model(ctx, &case)?;
        }
        ModelKind::BouncePitch => {
            let case = dynamics::bounce_pitch::parse_bounce_pitch(ctx, doc)?;
            dynamics::bounce_pitch::build_bp_model(ctx, &case)?;
        }
    }
    Ok(kind)
}

/// Read and parse a TOML file (syntax errors name the file, line and column).
pub fn read_doc(file: &Path) -> Result<toml::Table, CaseError> {
    let text = read(file)?;
    let ctx = CaseContext {
        file: file.to_path_buf(),
        out_dir: PathBuf::new(),
    };
    parse::parse_toml(&ctx, &text)
}

/// The case of `file` with `--set KEY=VALUE` overrides applied ([`apply_overrides`]).
pub fn with_overrides(file: &Path, sets: &[String]) -> Result<toml::Table, CaseError> {
    let doc = read_doc(file)?;
    let ctx = CaseContext {
        file: file.to_path_buf(),
        out_dir: PathBuf::new(),
    };
    apply_overrides(&ctx, doc, sets)
}

/// A case document (read from `ctx.file`) with `--set KEY=VALUE` overrides applied
/// ([`study::parse_set`]), then checked with [`validate`]; an error caused by an override
/// names its `--set` argument. Without overrides the document is returned unchecked.
pub fn apply_overrides(
    ctx: &CaseContext,
    mut doc: toml::Table,
    sets: &[String],
) -> Result<toml::Table, CaseError> {
    let file = &ctx.file;
    let mut keys = Vec::new();
    for arg in sets {
        let (key, value) = study::parse_set(arg).map_err(|e| ctx.input_error("--set", e))?;
        study::set_dotted(&mut doc, &key, value)
            .map_err(|e| ctx.input_error(key.clone(), format!("`--set {arg}`: {e}")))?;
        keys.push((key, arg.clone()));
    }
    if keys.is_empty() {
        return Ok(doc);
    }
    validate(ctx, doc.clone()).map_err(|e| {
        let set_keys: Vec<String> = keys.iter().map(|(k, _)| k.clone()).collect();
        let origin = format!("{} with --set", file.display());
        match study::blame(e, &set_keys, "--set", &origin) {
            CaseError::Derived { origin, inner } => {
                // name the whole argument, not just its key
                let origin = keys.iter().fold(origin, |o, (k, arg)| {
                    o.replace(&format!("--set `{k}`"), &format!("`--set {arg}`"))
                });
                CaseError::Derived { origin, inner }
            }
            other => other,
        }
    })?;
    Ok(doc)
}

/// Mesh a thermal case and write only the mesh; returns the VTU path.
pub fn mesh_case(file: &Path, out_dir: &Path) -> Result<PathBuf, CaseError> {
    let text = read(file)?;
    let ctx = CaseContext {
        file: file.to_path_buf(),
        out_dir: out_dir.to_path_buf(),
    };
    let doc = parse::parse_toml(&ctx, &text)?;
    mesh_doc(&ctx, doc)
}

/// Mesh a thermal case document (a study case, a case with overrides) into `ctx.out_dir`;
/// returns the VTU path.
pub fn mesh_doc(ctx: &CaseContext, doc: toml::Table) -> Result<PathBuf, CaseError> {
    match ModelKind::of(ctx, &doc)? {
        ModelKind::Thermal(kind) => thermal::mesh_only(ctx, kind, doc),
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
