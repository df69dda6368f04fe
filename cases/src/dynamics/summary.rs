//! The typed pieces of a dynamics `summary.json` shared by `frame2d` and `bounce_pitch`:
//! per-column history statistics, Newmark parameters, damped modes, the braking
//! derivation and the derived inputs. Every float stays an `f64` until
//! `output::write_json`, which refuses NaN and ±∞ and names where they are.

use super::common::{Derived, History};
use super::vehicle::BrakingResult;
use serde::ser::{Serialize, SerializeMap, Serializer};

/// A JSON object whose keys keep the order given (history columns, derivation steps).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct NamedMap<T>(pub Vec<(String, T)>);

impl<T: Serialize> Serialize for NamedMap<T> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

/// A value of a history column at a time.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ValueAt {
    pub time: f64,
    pub value: f64,
}

/// Statistics of one history column: extremes with their times, the final value, and the
/// value at the end of each load step (the settled value when the step is long enough).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ColumnStats {
    pub max: f64,
    pub time_of_max: f64,
    pub min: f64,
    pub time_of_min: f64,
    #[serde(rename = "final")]
    pub final_value: f64,
    pub at_load_step_ends: Vec<ValueAt>,
}

/// Newmark γ and β as run.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct NewmarkSummary {
    pub gamma: f64,
    pub beta: f64,
}

impl From<dynamics::Newmark> for NewmarkSummary {
    fn from(nm: dynamics::Newmark) -> Self {
        Self {
            gamma: nm.gamma,
            beta: nm.beta,
        }
    }
}

/// One damped mode: natural frequency f_n, damping ratio ζ, damped frequency
/// f_d = f_n √(1 − ζ²).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct DampedModeSummary {
    pub natural_hz: f64,
    pub damping_ratio: f64,
    pub damped_hz: f64,
}

/// The damped modes `(f_n, ζ, f_d)` of a result as summary entries.
pub fn damped_summary(damped: &[(f64, f64, f64)]) -> Vec<DampedModeSummary> {
    damped
        .iter()
        .map(
            |&(natural_hz, damping_ratio, damped_hz)| DampedModeSummary {
                natural_hz,
                damping_ratio,
                damped_hz,
            },
        )
        .collect()
}

/// The `[braking]` derivation: `pitch_moment` first, then its intermediate values.
pub fn braking_summary(braking: Option<&BrakingResult>) -> Option<NamedMap<f64>> {
    braking.map(|b| {
        let mut entries = vec![("pitch_moment".to_string(), b.pitch_moment)];
        entries.extend(b.details.iter().cloned());
        NamedMap(entries)
    })
}

/// The named derived inputs (`pitch_moment`, `curb_force`), or `None` when there are none.
pub fn derived_summary(derived: &Derived) -> Option<NamedMap<f64>> {
    (!derived.values.is_empty()).then(|| NamedMap(derived.values.clone()))
}

impl History {
    /// Per column (except time): max and min with their times, the final value, and the
    /// value at the end of each load step (`step_ends`; the last row if a step end is not
    /// on the grid).
    pub fn statistics(&self, step_ends: &[f64]) -> NamedMap<ColumnStats> {
        NamedMap(
            (1..self.names.len())
                .map(|j| (self.names[j].clone(), self.column_stats(j, step_ends)))
                .collect(),
        )
    }

    fn column_stats(&self, j: usize, step_ends: &[f64]) -> ColumnStats {
        let (mut imax, mut imin) = (0, 0);
        for (i, r) in self.rows.iter().enumerate() {
            if r[j] > self.rows[imax][j] {
                imax = i;
            }
            if r[j] < self.rows[imin][j] {
                imin = i;
            }
        }
        let at_load_step_ends = step_ends
            .iter()
            .map(|&te| {
                let i = self
                    .rows
                    .iter()
                    .position(|r| (r[0] - te).abs() <= 1e-9 * te.max(1.0))
                    .unwrap_or(self.rows.len() - 1);
                ValueAt {
                    time: self.rows[i][0],
                    value: self.rows[i][j],
                }
            })
            .collect();
        ColumnStats {
            max: self.rows[imax][j],
            time_of_max: self.rows[imax][0],
            min: self.rows[imin][j],
            time_of_min: self.rows[imin][0],
            final_value: self.rows.last().map_or(0.0, |r| r[j]),
            at_load_step_ends,
        }
    }

    /// The value of column `j` largest in magnitude, with its sign (0 for no rows).
    pub fn peak(&self, j: usize) -> f64 {
        self.column(j)
            .fold(0.0_f64, |a, b| if b.abs() > a.abs() { b } else { a })
    }
}

/// `warnings[i]` of a dynamics `summary.json`: a doubtful aspect of the result
/// (`tyre_lift_off`: a tyre normal reaction below zero).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DynWarning {
    pub kind: &'static str,
    pub message: String,
    /// the history column
    pub column: String,
    /// s, the first time the column is negative
    pub time: f64,
    /// N, its lowest value
    pub min: f64,
}

/// Tyre lift-off in `history`: for each of `columns` (tyre normal reactions, N, positive
/// when the road pushes the tyre up), the first time t with R(t) < 0 and min R. A linear
/// model lets the reaction go negative, as if the road held the tyre down: past that time
/// the tyre has left the road and the results no longer describe the vehicle.
pub fn lift_offs(history: &History, columns: &[String]) -> Vec<DynWarning> {
    let mut out = Vec::new();
    for name in columns {
        let Some(j) = history.names.iter().position(|n| n == name) else {
            continue;
        };
        let first = history.rows.iter().find(|r| r[j] < 0.0);
        let min = history.column(j).fold(f64::INFINITY, f64::min);
        if let Some(row) = first {
            out.push(DynWarning {
                kind: "tyre_lift_off",
                message: format!(
                    "`{name}` is negative from {:.3} s (lowest {min:.1} N): the tyre lifts off \
                     the road, which the linear model does not represent",
                    row[0]
                ),
                column: name.clone(),
                time: row[0],
                min,
            });
        }
    }
    out
}

/// A dynamics summary with its `warnings` (left out when there are none).
#[derive(serde::Serialize)]
pub struct WithWarnings<'a, T: Serialize> {
    #[serde(flatten)]
    pub summary: &'a T,
    #[serde(skip_serializing_if = "<[DynWarning]>::is_empty")]
    pub warnings: &'a [DynWarning],
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lift-off: the first sample below zero and the lowest value, per column; a column
    /// that stays ≥ 0 or is not in the history gives nothing.
    #[test]
    fn lift_off_first_negative_time() {
        let h = History {
            names: vec!["time".into(), "rear".into(), "front".into()],
            rows: vec![
                vec![0.0, 10.0, 5.0],
                vec![0.5, 0.0, 5.0],
                vec![1.0, -2.0, 0.0],
                vec![1.5, -7.5, 1.0],
                vec![2.0, 3.0, 2.0],
            ],
        };
        let cols = ["rear", "front", "missing"].map(String::from);
        let w = lift_offs(&h, &cols);
        assert_eq!(w.len(), 1);
        assert_eq!(
            (w[0].column.as_str(), w[0].time, w[0].min),
            ("rear", 1.0, -7.5)
        );
        assert_eq!(w[0].kind, "tyre_lift_off");
        assert!(w[0].message.contains("from 1.000 s"), "{}", w[0].message);
    }
}
