//! Batches: many case files run in parallel, one output directory per case, and a
//! `summary.csv` with one row per case. A failing case is reported and the rest go on.

use crate::{case_name, run_case, CaseError, CaseOutcome};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// The seed cases shipped with brakefe (`cases/seeds/`).
pub fn seed_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("seeds")
}

/// Expand files and directories (recursively, `*.toml`, sorted) into case files; the
/// first input that does not exist or directory that cannot be listed is an error.
pub fn collect(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, CaseError> {
    let (files, mut errors) = collect_lenient(inputs);
    match errors.is_empty() {
        true => Ok(files),
        false => Err(errors.remove(0).1),
    }
}

/// Expand files and directories like [`collect`], but keep going: each input that does
/// not exist and each directory that cannot be listed is returned as an error with its
/// path, beside the case files that were found.
pub fn collect_lenient(inputs: &[PathBuf]) -> (Vec<PathBuf>, Vec<(PathBuf, CaseError)>) {
    let mut files = Vec::new();
    let mut errors = Vec::new();
    for p in inputs {
        if p.is_dir() {
            walk(p, &mut files, &mut errors);
        } else if p.is_file() {
            files.push(p.clone());
        } else {
            let e = CaseError::File {
                file: p.clone(),
                reason: "no such file or directory".into(),
            };
            errors.push((p.clone(), e));
        }
    }
    files.sort();
    files.dedup();
    (files, errors)
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>, errors: &mut Vec<(PathBuf, CaseError)>) {
    let rd = match std::fs::read_dir(dir) {
        Ok(rd) => rd,
        Err(e) => {
            let err = CaseError::File {
                file: dir.to_path_buf(),
                reason: format!("cannot list directory: {e}"),
            };
            errors.push((dir.to_path_buf(), err));
            return;
        }
    };
    let mut entries: Vec<PathBuf> = rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            walk(&p, out, errors);
        } else if p.extension().is_some_and(|e| e == "toml") {
            out.push(p);
        }
    }
}

/// One row of the batch: the case file and its outcome.
pub struct BatchRow {
    pub file: PathBuf,
    pub name: String,
    pub result: Result<CaseOutcome, CaseError>,
    pub seconds: f64,
}

impl BatchRow {
    /// A row for a case that failed before it ran, named after its file stem.
    pub fn failed(file: &Path, error: CaseError) -> Self {
        BatchRow {
            file: file.to_path_buf(),
            name: stem(file),
            result: Err(error),
            seconds: 0.0,
        }
    }
}

fn stem(file: &Path) -> String {
    file.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| file.display().to_string())
}

/// Prepare a batch's (or a run's) output directory before any case is computed: check
/// that files can be created there (an error naming the directory otherwise) and remove
/// the hidden staging directories and temporary files that killed runs left behind
/// (only those whose process is gone; see [`output::remove_stale`]).
pub fn prepare_out(out: &Path) -> Result<(), CaseError> {
    let err = |e: output::OutputError| CaseError::Output {
        file: out.to_path_buf(),
        dir: out.to_path_buf(),
        reason: e.to_string(),
    };
    output::check_writable(out).map_err(err)?;
    output::remove_stale(out).map_err(err)?;
    Ok(())
}

/// A whole batch: [`prepare_out`], expand `inputs` ([`collect_lenient`]: a missing input
/// or an unreadable directory is a failed row, not the end of the batch), then
/// [`run_batch`]. `progress` is called once per finished (or failed) row. Rows are
/// sorted by file.
pub fn batch(
    inputs: &[PathBuf],
    out: &Path,
    progress: &(dyn Fn(&BatchRow) + Sync),
) -> Result<Vec<BatchRow>, CaseError> {
    prepare_out(out)?;
    let (files, errors) = collect_lenient(inputs);
    let mut rows: Vec<BatchRow> = errors
        .into_iter()
        .map(|(p, e)| {
            let row = BatchRow::failed(&p, e);
            progress(&row);
            row
        })
        .collect();
    rows.extend(run_batch(&files, out, progress));
    rows.sort_by(|a, b| a.file.cmp(&b.file));
    Ok(rows)
}

/// The output directory name of each file: its validated `name`, or the error that
/// makes it a failed row (an invalid name, or a name already taken by an earlier file
/// of the batch: no case overwrites another).
fn batch_names(files: &[PathBuf]) -> Vec<Result<String, CaseError>> {
    let mut names: Vec<Result<String, CaseError>> =
        files.par_iter().map(|f| case_name(f)).collect();
    for i in 0..names.len() {
        let Ok(n) = &names[i] else { continue };
        let first = names[..i]
            .iter()
            .position(|m| m.as_ref().is_ok_and(|m| m == n));
        if let Some(j) = first {
            names[i] = Err(CaseError::input(
                &files[i],
                "name",
                format!(
                    "`{n}` is already the name of {} in this batch; case names must be unique",
                    files[j].display()
                ),
            ));
        }
    }
    names
}

/// Run `files` in parallel (in the current rayon pool), each into `out/<name>/`;
/// `progress` is called once per finished case. A file whose name is invalid or taken by
/// an earlier file is a failed row and is not run.
pub fn run_batch(
    files: &[PathBuf],
    out: &Path,
    progress: &(dyn Fn(&BatchRow) + Sync),
) -> Vec<BatchRow> {
    let names = batch_names(files);
    let mut rows: Vec<BatchRow> = files
        .par_iter()
        .zip(names.into_par_iter())
        .map(|(f, name)| {
            let row = match name {
                Err(e) => BatchRow::failed(f, e),
                Ok(name) => {
                    let clock = std::time::Instant::now();
                    let result = run_case(f, &out.join(&name));
                    BatchRow {
                        file: f.clone(),
                        name,
                        result,
                        seconds: clock.elapsed().as_secs_f64(),
                    }
                }
            };
            progress(&row);
            row
        })
        .collect();
    rows.sort_by(|a, b| a.file.cmp(&b.file));
    rows
}

/// Write `summary.csv`: case, model, status, seconds, error, warnings (their count; empty
/// for a failed case), then the union of metrics.
pub fn write_summary(rows: &[BatchRow], path: &Path) -> Result<(), output::OutputError> {
    let mut metric_names: Vec<String> = Vec::new();
    for r in rows {
        if let Ok(o) = &r.result {
            for (k, _) in &o.metrics {
                if !metric_names.contains(k) {
                    metric_names.push(k.clone());
                }
            }
        }
    }
    let mut header: Vec<String> = [
        "case", "file", "model", "status", "seconds", "error", "warnings",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    header.extend(metric_names.iter().cloned());
    let table: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            let mut v = vec![r.name.clone(), r.file.display().to_string()];
            match &r.result {
                Ok(o) => {
                    v.extend([
                        o.model.clone(),
                        "ok".into(),
                        format!("{:.4}", r.seconds),
                        String::new(),
                        o.warnings.len().to_string(),
                    ]);
                    for m in &metric_names {
                        v.push(
                            o.metrics
                                .iter()
                                .find(|(k, _)| k == m)
                                .map(|(_, x)| format!("{x}"))
                                .unwrap_or_default(),
                        );
                    }
                }
                Err(e) => {
                    v.extend([
                        String::new(),
                        "failed".into(),
                        format!("{:.4}", r.seconds),
                        e.to_string(),
                        String::new(),
                    ]);
                    v.extend(metric_names.iter().map(|_| String::new()));
                }
            }
            v
        })
        .collect();
    output::write_csv_table(path, &header, &table)
}
