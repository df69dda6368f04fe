//! Traceability of a result directory: the exact case it ran (`case.toml`, after `--set`
//! overrides and study expansion) and, in `summary.json`, the brakefe version, the git
//! revision it was built from and, for a study case, the study and its axis values.

use serde::Serialize;
use std::path::Path;

/// The file every result directory holds: the case document as run.
pub const CASE_COPY: &str = "case.toml";

/// `brakefe` in `summary.json`: the crate version and the git revision of the build
/// (`"unknown"` outside a git checkout).
#[derive(Clone, Debug, Serialize)]
pub struct BuildInfo {
    pub version: &'static str,
    pub git_revision: &'static str,
}

/// The build this binary is.
pub fn build_info() -> BuildInfo {
    BuildInfo {
        version: env!("CARGO_PKG_VERSION"),
        git_revision: env!("BRAKEFE_GIT_REVISION"),
    }
}

/// `study` in `summary.json`: the study a generated case came from.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct StudyInfo {
    pub name: String,
    pub file: String,
    /// axis key → the value of this case (TOML values as JSON)
    pub values: serde_json::Map<String, serde_json::Value>,
}

/// What a runner records beside its results.
#[derive(Clone, Debug)]
pub struct Trace {
    /// The case document as run, TOML text.
    pub case_toml: String,
    pub study: Option<StudyInfo>,
}

impl Trace {
    /// The trace of a document run as it is (no study).
    pub fn of(doc: &toml::Table) -> Self {
        Trace {
            case_toml: toml_text(doc),
            study: None,
        }
    }
}

/// A document as TOML text (the serializer cannot fail on a parsed table; an empty text
/// would only lose the copy, never a result).
pub fn toml_text(doc: &toml::Table) -> String {
    toml::to_string(doc).unwrap_or_default()
}

/// A summary with the trace blocks appended: `brakefe`, `case_sha256` and (for a study
/// case) `study`.
#[derive(Serialize)]
pub struct Traced<'a, T: Serialize> {
    #[serde(flatten)]
    pub summary: &'a T,
    pub brakefe: BuildInfo,
    /// SHA-256 of `case.toml` (see [`crate::resume`]).
    pub case_sha256: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub study: Option<&'a StudyInfo>,
}

/// Write `summary.json` (the summary with the trace blocks) and `case.toml` into the
/// staging directory `dir`.
pub fn write_traced<T: Serialize>(
    dir: &Path,
    summary: &T,
    trace: &Trace,
) -> Result<(), output::OutputError> {
    let traced = Traced {
        summary,
        brakefe: build_info(),
        case_sha256: crate::resume::case_sha256(&trace.case_toml),
        study: trace.study.as_ref(),
    };
    output::write_json(&dir.join("summary.json"), &traced)?;
    output::atomic_write(&dir.join(CASE_COPY), trace.case_toml.as_bytes())
}
