//! `brakefe merge`: the `summary.shard-<i>-of-<N>.csv` tables of a sharded batch joined
//! into the one `summary.csv` the unsharded batch writes: the same columns (the fixed
//! ones, then every extra metric column of any shard, sorted) and the same row order
//! (directory of the file, case name, file), so the two differ only in `seconds`.

use crate::CaseError;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The shard tables found in `inputs` (directories: their `summary.shard-*-of-*.csv`;
/// files: themselves), with their `(index, count)`.
fn shard_files(inputs: &[PathBuf]) -> Result<Vec<(PathBuf, usize, usize)>, CaseError> {
    let mut found = Vec::new();
    for p in inputs {
        let files: Vec<PathBuf> = if p.is_dir() {
            let rd = std::fs::read_dir(p).map_err(|e| CaseError::File {
                file: p.clone(),
                reason: format!("cannot list directory: {e}"),
            })?;
            rd.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| parse_name(f).is_some())
                .collect()
        } else if p.is_file() {
            vec![p.clone()]
        } else {
            return Err(CaseError::File {
                file: p.clone(),
                reason: "no such file or directory".into(),
            });
        };
        for f in files {
            let (i, n) = parse_name(&f).ok_or_else(|| CaseError::File {
                file: f.clone(),
                reason: "not a shard table (expected summary.shard-<i>-of-<N>.csv)".into(),
            })?;
            found.push((f, i, n));
        }
    }
    found.sort();
    found.dedup();
    Ok(found)
}

/// `summary.shard-<i>-of-<N>.csv` → `(i, N)`.
fn parse_name(f: &Path) -> Option<(usize, usize)> {
    let name = f.file_name()?.to_str()?;
    let rest = name.strip_prefix("summary.shard-")?.strip_suffix(".csv")?;
    let (i, n) = rest.split_once("-of-")?;
    Some((i.parse().ok()?, n.parse().ok()?))
}

/// Check that the tables are shards `0..N` of one `N`, each once.
fn check_complete(files: &[(PathBuf, usize, usize)], inputs: &[PathBuf]) -> Result<(), CaseError> {
    let where_ = || inputs.first().cloned().unwrap_or_default();
    let Some(&(_, _, n)) = files.first() else {
        return Err(CaseError::File {
            file: where_(),
            reason: "no summary.shard-<i>-of-<N>.csv found".into(),
        });
    };
    if let Some((f, _, m)) = files.iter().find(|(_, _, m)| *m != n) {
        return Err(CaseError::File {
            file: f.clone(),
            reason: format!("a shard of {m}, but another table is a shard of {n}"),
        });
    }
    let mut seen: BTreeMap<usize, &PathBuf> = BTreeMap::new();
    for (f, i, _) in files {
        if let Some(other) = seen.insert(*i, f) {
            return Err(CaseError::File {
                file: f.clone(),
                reason: format!("shard {i}/{n} is also {}", other.display()),
            });
        }
    }
    let missing: Vec<String> = (0..n)
        .filter(|i| !seen.contains_key(i))
        .map(|i| i.to_string())
        .collect();
    match missing.is_empty() {
        true => Ok(()),
        false => Err(CaseError::File {
            file: where_(),
            reason: format!("shards {} of {n} are missing", missing.join(", ")),
        }),
    }
}

/// The merged table of the shard tables in `inputs`: `(header, rows)` as the unsharded
/// batch's `summary.csv`. Errors: a missing or duplicate shard, shards of different
/// counts, a case in two shards, a table without the fixed columns.
pub fn merge(inputs: &[PathBuf]) -> Result<(Vec<String>, Vec<Vec<String>>), CaseError> {
    let files = shard_files(inputs)?;
    check_complete(&files, inputs)?;
    let mut fixed: Option<Vec<String>> = None;
    let mut extra: Vec<String> = Vec::new();
    let mut tables = Vec::new();
    for (f, _, _) in &files {
        let (header, rows) = output::read_csv_table(f).map_err(|e| CaseError::File {
            file: f.clone(),
            reason: e.to_string(),
        })?;
        let n_fixed = crate::batch::fixed_header().len();
        if header.len() < n_fixed || header[..n_fixed] != crate::batch::fixed_header()[..] {
            return Err(CaseError::File {
                file: f.clone(),
                reason: "not a brakefe summary table (its first columns differ)".into(),
            });
        }
        fixed.get_or_insert_with(|| header[..n_fixed].to_vec());
        for h in &header[n_fixed..] {
            if !extra.contains(h) {
                extra.push(h.clone());
            }
        }
        tables.push((f.clone(), header, rows));
    }
    extra.sort();
    let mut header = fixed.unwrap_or_default();
    header.extend(extra);
    let mut keyed: Vec<((PathBuf, String, PathBuf), Vec<String>)> = Vec::new();
    let mut owner: BTreeMap<(String, String), PathBuf> = BTreeMap::new();
    for (f, h, rows) in tables {
        for row in rows {
            let cell = |col: &str| {
                h.iter()
                    .position(|x| x == col)
                    .and_then(|k| row.get(k).cloned())
                    .unwrap_or_default()
            };
            let (case, file) = (cell("case"), cell("file"));
            if let Some(other) = owner.insert((case.clone(), file.clone()), f.clone()) {
                return Err(CaseError::File {
                    file: f.clone(),
                    reason: format!("case {case} ({file}) is also in {}", other.display()),
                });
            }
            let merged: Vec<String> = header.iter().map(|c| cell(c)).collect();
            let path = PathBuf::from(&file);
            let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
            keyed.push(((dir, case, path), merged));
        }
    }
    keyed.sort_by(|a, b| a.0.cmp(&b.0));
    Ok((header, keyed.into_iter().map(|(_, r)| r).collect()))
}
