//! Resuming a batch: a case whose complete result directory is already in the output
//! directory, run from the same case text, is not run again (unless `--force`).
//!
//! "The same case text" is the SHA-256 of the case as run (`case.toml`: after study
//! expansion and overrides), recorded as `case_sha256` in `summary.json`. "Complete" is
//! a committed result directory (results are committed atomically, so a killed run
//! leaves none) holding `summary.json` with that hash and the batch's row file
//! [`ROW_FILE`] (the model, the `summary.csv` metrics and the warnings, written by the
//! batch after the case committed). A skipped case's `summary.csv` row is read back from
//! these files, so a resumed batch's table equals a full run's apart from `seconds`.

use crate::CaseOutcome;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::Path;

/// The batch's row file in a finished case's result directory.
pub const ROW_FILE: &str = "batch.json";

/// SHA-256 of a case text, lowercase hex.
pub fn case_sha256(case_toml: &str) -> String {
    Sha256::digest(case_toml.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// What the batch records of a finished case ([`ROW_FILE`]).
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RowRecord {
    pub case_sha256: String,
    pub model: String,
    /// `summary.csv` metrics, `[name, value]` in the case's order; the value as text
    /// (Rust's shortest round-trip form, read back exactly: JSON numbers are not).
    pub metrics: Vec<(String, String)>,
    pub warnings: Vec<String>,
    /// Wall time of the run that made the result (s).
    pub seconds: f64,
}

/// Record a finished case beside its results (atomically; a failure only costs a rerun
/// on the next resume).
pub fn record(o: &CaseOutcome, hash: &str, seconds: f64) -> Result<(), output::OutputError> {
    let rec = RowRecord {
        case_sha256: hash.to_string(),
        model: o.model.clone(),
        metrics: o
            .metrics
            .iter()
            .map(|(k, v)| (k.clone(), format!("{v}")))
            .collect(),
        warnings: o.warnings.clone(),
        seconds,
    };
    output::write_json(&o.out_dir.join(ROW_FILE), &rec)
}

/// The finished case in `dir` if it is complete and was run from the case text with
/// hash `hash`: its outcome (named `name`) and the seconds of that run; `None` when it
/// must run.
pub fn finished(dir: &Path, name: &str, hash: &str) -> Option<(CaseOutcome, f64)> {
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).ok()?).ok()?;
    if summary.get("case_sha256").and_then(|h| h.as_str()) != Some(hash) {
        return None;
    }
    let rec: RowRecord =
        serde_json::from_str(&std::fs::read_to_string(dir.join(ROW_FILE)).ok()?).ok()?;
    if rec.case_sha256 != hash || !dir.join(crate::trace::CASE_COPY).is_file() {
        return None;
    }
    let metrics = rec
        .metrics
        .iter()
        .map(|(k, v)| v.parse::<f64>().ok().map(|v| (k.clone(), v)))
        .collect::<Option<Vec<_>>>()?;
    let o = CaseOutcome {
        name: name.to_string(),
        model: rec.model,
        out_dir: dir.to_path_buf(),
        metrics,
        warnings: rec.warnings,
    };
    Some((o, rec.seconds))
}

#[cfg(test)]
mod tests {
    /// FIPS 180-2 test vector: SHA-256("abc").
    #[test]
    fn sha256_of_abc() {
        assert_eq!(
            super::case_sha256("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }
}
