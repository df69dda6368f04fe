//! Batches: many case files run in parallel, one output directory per case, and a
//! `summary.csv` with one row per case. A failing case is reported and the rest go on.

use crate::{case_name, run_case, CaseError, CaseOutcome};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// The seed cases shipped with brakefe (`cases/seeds/`).
pub fn seed_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("seeds")
}

/// Expand files and directories (recursively, `*.toml`, sorted) into case files.
pub fn collect(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, CaseError> {
    let mut files = Vec::new();
    for p in inputs {
        if p.is_dir() {
            walk(p, &mut files)?;
        } else if p.is_file() {
            files.push(p.clone());
        } else {
            return Err(CaseError::File {
                file: p.clone(),
                reason: "no such file or directory".into(),
            });
        }
    }
    files.sort();
    files.dedup();
    Ok(files)
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>) -> Result<(), CaseError> {
    let rd = std::fs::read_dir(dir).map_err(|e| CaseError::File {
        file: dir.to_path_buf(),
        reason: e.to_string(),
    })?;
    let mut entries: Vec<PathBuf> = rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            walk(&p, out)?;
        } else if p.extension().is_some_and(|e| e == "toml") {
            out.push(p);
        }
    }
    Ok(())
}

/// One row of the batch: the case file and its outcome.
pub struct BatchRow {
    pub file: PathBuf,
    pub name: String,
    pub result: Result<CaseOutcome, CaseError>,
    pub seconds: f64,
}

/// Run `files` in parallel (in the current rayon pool), each into `out/<name>/`;
/// `progress` is called once per finished case.
pub fn run_batch(
    files: &[PathBuf],
    out: &Path,
    progress: &(dyn Fn(&BatchRow) + Sync),
) -> Vec<BatchRow> {
    let names: Vec<String> = files.iter().map(|f| case_name(f)).collect();
    let mut rows: Vec<BatchRow> = files
        .par_iter()
        .zip(names.par_iter())
        .enumerate()
        .map(|(i, (f, n))| {
            // duplicate names get the index appended so no case overwrites another
            let dup = names.iter().filter(|m| *m == n).count() > 1;
            let dir_name = if dup { format!("{n}-{i}") } else { n.clone() };
            let clock = std::time::Instant::now();
            let result = run_case(f, &out.join(&dir_name));
            let row = BatchRow {
                file: f.clone(),
                name: dir_name,
                result,
                seconds: clock.elapsed().as_secs_f64(),
            };
            progress(&row);
            row
        })
        .collect();
    rows.sort_by(|a, b| a.file.cmp(&b.file));
    rows
}

/// Write `summary.csv`: case, model, status, seconds, error, then the union of metrics.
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
    let mut header: Vec<String> = ["case", "file", "model", "status", "seconds", "error"]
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
                    ]);
                    v.extend(metric_names.iter().map(|_| String::new()));
                }
            }
            v
        })
        .collect();
    output::write_csv_table(path, &header, &table)
}
