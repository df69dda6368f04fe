//! One case's result directory as `brakefe run`/`batch` wrote it: `summary.json`, the
//! histories (`history.csv`, `stress_history.csv`) and the field series (`result.pvd`,
//! `stress.pvd`), read on demand.

use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde_json::Value;

use crate::ResultsError;

/// A numeric CSV: header and rows (first column time in s).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    /// Column names.
    pub header: Vec<String>,
    /// Rows, each `header.len()` numbers.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// Index of column `name`.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// Values of column `k`.
    pub fn column(&self, k: usize) -> Vec<f64> {
        self.rows.iter().map(|r| r[k]).collect()
    }

    /// `(time, value)` pairs of column `name` (time = column 0).
    pub fn curve(&self, name: &str) -> Option<Vec<(f64, f64)>> {
        let k = self.index(name)?;
        Some(self.rows.iter().map(|r| (r[0], r[k])).collect())
    }
}

/// Linear interpolation of the curve `(t_i, v_i)` (times increasing) at `t`; `None`
/// outside `[t_0, t_n]` (no extrapolation).
pub fn interpolate(curve: &[(f64, f64)], t: f64) -> Option<f64> {
    let first = curve.first()?;
    let last = curve.last()?;
    if !(t >= first.0 && t <= last.0) {
        return None;
    }
    let k = curve.partition_point(|p| p.0 < t);
    if k == 0 {
        return Some(first.1);
    }
    let (a, b) = (curve[k - 1], curve[k]);
    if b.0 == a.0 {
        return Some(b.1);
    }
    Some(a.1 + (b.1 - a.1) * (t - a.0) / (b.0 - a.0))
}

/// The results of one case.
#[derive(Clone, Debug)]
pub struct CaseResult {
    /// Case name (the directory name).
    pub name: String,
    /// The case directory.
    pub dir: PathBuf,
    /// `summary.json` as written.
    pub summary: Value,
    /// `history.csv` (thermal: time + probe temperatures; dynamics: time + outputs).
    pub history: Option<Table>,
    /// `stress_history.csv`, when stress was solved.
    pub stress_history: Option<Table>,
}

/// The family of a case, from `summary.json` `model`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// `strip2d` or `sector3d`.
    Thermal,
    /// `frame2d` or `bounce_pitch`.
    Dynamics,
}

impl CaseResult {
    /// Read `dir/summary.json` and the histories next to it.
    pub fn load(dir: &Path) -> Result<CaseResult, ResultsError> {
        let path = dir.join("summary.json");
        let text = std::fs::read_to_string(&path)
            .map_err(|e| output::OutputError::io(&path, "read", e))?;
        let summary: Value = serde_json::from_str(&text).map_err(|source| ResultsError::Json {
            path: path.clone(),
            source,
        })?;
        let table = |file: &str| -> Result<Option<Table>, ResultsError> {
            let p = dir.join(file);
            if !p.is_file() {
                return Ok(None);
            }
            let (header, rows) = output::read_csv(&p)?;
            Ok(Some(Table { header, rows }))
        };
        let name = summary
            .get("case")
            .and_then(Value::as_str)
            .map(str::to_string)
            .unwrap_or_else(|| dir.file_name().unwrap_or_default().to_string_lossy().into());
        Ok(CaseResult {
            name,
            dir: dir.to_path_buf(),
            history: table("history.csv")?,
            stress_history: table("stress_history.csv")?,
            summary,
        })
    }

    /// `model` of the summary (`strip2d`, `sector3d`, `frame2d`, `bounce_pitch`).
    pub fn model(&self) -> &str {
        self.summary
            .get("model")
            .and_then(Value::as_str)
            .unwrap_or("")
    }

    /// Thermal or dynamics.
    pub fn family(&self) -> Family {
        match self.model() {
            "strip2d" | "sector3d" => Family::Thermal,
            _ => Family::Dynamics,
        }
    }

    /// The number at the dotted `key` of the summary (`max_temperature.value`).
    pub fn number(&self, key: &str) -> Option<f64> {
        self.value(key).and_then(Value::as_f64)
    }

    /// The JSON value at the dotted `key`.
    pub fn value(&self, key: &str) -> Option<&Value> {
        key.split('.').try_fold(&self.summary, |v, k| v.get(k))
    }

    /// Like [`CaseResult::number`], an error naming the file and key when absent.
    pub fn require(&self, key: &str) -> Result<f64, ResultsError> {
        self.number(key).ok_or_else(|| ResultsError::Missing {
            path: self.dir.join("summary.json"),
            key: key.to_string(),
        })
    }

    /// The string at the dotted `key`, or "".
    pub fn text(&self, key: &str) -> &str {
        self.value(key).and_then(Value::as_str).unwrap_or("")
    }

    /// The optional study of the case: `study.name` when present.
    pub fn study(&self) -> Option<&str> {
        self.value("study.name").and_then(Value::as_str)
    }

    /// The `(time, file)` entries of `result.pvd` (`"result"`) or `stress.pvd`.
    pub fn series(&self, stem: &str) -> Result<Vec<output::PvdEntry>, ResultsError> {
        let pvd = self.dir.join(format!("{stem}.pvd"));
        if !pvd.is_file() {
            return Ok(Vec::new());
        }
        Ok(output::read_pvd(&pvd)?)
    }

    /// The initial speed V₁ in km/h (thermal cases).
    pub fn speed_kmph(&self) -> Option<f64> {
        self.number("load.speed").map(|v| v * 3.6)
    }
}

/// Every case of a results directory (each sub-directory with a `summary.json`), sorted by
/// name, read in parallel.
pub fn load_dir(dir: &Path) -> Result<Vec<CaseResult>, ResultsError> {
    let entries = std::fs::read_dir(dir).map_err(|e| output::OutputError::io(dir, "list", e))?;
    let mut dirs: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.join("summary.json").is_file())
        .filter(|p| {
            !p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with('.'))
        })
        .collect();
    dirs.sort();
    if dirs.is_empty() {
        return Err(ResultsError::NoResults {
            dir: dir.to_path_buf(),
        });
    }
    dirs.par_iter().map(|d| CaseResult::load(d)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_is_linear_and_bounded() {
        let c = [(0.0, 300.0), (1.0, 310.0), (3.0, 330.0)];
        assert_eq!(interpolate(&c, 0.5), Some(305.0));
        assert_eq!(interpolate(&c, 2.0), Some(320.0));
        assert_eq!(interpolate(&c, 3.0), Some(330.0));
        assert_eq!(interpolate(&c, 0.0), Some(300.0));
        assert_eq!(interpolate(&c, 3.0001), None);
        assert_eq!(interpolate(&c, -1e-9), None);
    }
}
