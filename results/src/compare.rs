//! `brakefe compare`: every row of a reported table against the results of its case.
//!
//! For a row with reported value r and brakefe value b, both brought to SI (absolute
//! temperatures in K; rises and differences in K whatever the row's unit, so a rise of
//! 1 °C is 1 K), the difference is d = b − r, shown in the row's unit. The row is within
//! tolerance when |d| ≤ a (absolute tolerance) or |d| ≤ f·|r| (relative); a row without
//! tolerance is informative and never fails.
//!
//! A reported curve r(t) against a history column b(t) (both piecewise linear) is compared
//! over the overlap [t_a, t_b] of their time ranges, on the union of both time grids in
//! it: max |d| and the time-weighted RMS, √((1/(t_b − t_a)) ∫ d² dt), exact for the
//! piecewise-linear d (d is linear between union grid points, so each interval adds
//! Δt (d₀² + d₀d₁ + d₁²)/3); and the difference at the reported peak,
//! b(t*) − r(t*) with t* the time of the largest reported value. Its tolerance applies to
//! max |d| (relative: to max |d_i| / |r_i|).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::case::{interpolate, CaseResult, Family};
use crate::reported::{Location, Quantity, Reported, ReportedTable, Row, Strip, TimeSel};
use crate::units::Tolerance;
use crate::ResultsError;

/// The result of one row.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The row as read.
    pub row: Row,
    /// Reported value in the row's unit (a curve: its peak).
    pub reported: f64,
    /// brakefe's value in the row's unit (a curve: at the reported peak's time).
    pub brakefe: f64,
    /// brakefe − reported, in the row's unit (as a difference).
    pub difference: f64,
    /// `Some(within)` when the row has a tolerance.
    pub within: Option<bool>,
    /// Curves: max |d| over the overlap, row unit.
    pub max_abs_difference: Option<f64>,
    /// Curves: time-weighted RMS of d over the overlap, row unit.
    pub rms_difference: Option<f64>,
    /// How the value was obtained when not read directly (field file, node, overlap…).
    pub note: String,
}

/// What [`compare`] returns: the outcomes in row order.
#[derive(Clone, Debug)]
pub struct Comparison {
    /// The reported table.
    pub file: PathBuf,
    /// One per row.
    pub outcomes: Vec<Outcome>,
}

impl Comparison {
    /// Whether every row with a tolerance is within it.
    pub fn all_within(&self) -> bool {
        self.outcomes.iter().all(|o| o.within != Some(false))
    }
}

/// Compare every row of `table` with the results under `results_dir` (one case directory
/// per row's `case`, read once each).
pub fn compare(results_dir: &Path, table: &ReportedTable) -> Result<Comparison, ResultsError> {
    let mut cases: BTreeMap<String, CaseResult> = BTreeMap::new();
    let mut outcomes = Vec::with_capacity(table.rows.len());
    for row in &table.rows {
        if !cases.contains_key(&row.case) {
            let dir = results_dir.join(&row.case);
            if row.case.contains(['/', '\\'])
                || row.case.starts_with('.')
                || !dir.join("summary.json").is_file()
            {
                return Err(row_err(
                    table,
                    row,
                    "case",
                    format!(
                        "no results for case {:?} in {} (no {}/summary.json)",
                        row.case,
                        results_dir.display(),
                        row.case
                    ),
                ));
            }
            cases.insert(row.case.clone(), CaseResult::load(&dir)?);
        }
        let case = &cases[&row.case];
        outcomes.push(evaluate(table, row, case)?);
    }
    Ok(Comparison {
        file: table.file.clone(),
        outcomes,
    })
}

pub(crate) fn row_err(
    table: &ReportedTable,
    row: &Row,
    column: &str,
    reason: String,
) -> ResultsError {
    ResultsError::Row {
        file: table.file.clone(),
        line: row.line,
        column: column.into(),
        reason,
    }
}

fn evaluate(table: &ReportedTable, row: &Row, case: &CaseResult) -> Result<Outcome, ResultsError> {
    let absolute =
        row.quantity.absolute_temperature() && row.unit.dim == crate::units::Dim::Temperature;
    let unit = row.unit;
    let reported = match &row.reported {
        Reported::Curve(curve) => return compare_curve(table, row, case, &curve.points),
        Reported::Number(v) => *v,
    };
    let (b_si, note) = brakefe_value(table, row, case)?;
    let r_si = unit.to_si(reported, absolute);
    let d_si = b_si - r_si;
    Ok(Outcome {
        row: row.clone(),
        reported,
        brakefe: unit.from_si(b_si, absolute),
        difference: d_si / unit.scale,
        within: row.tolerance.map(|t| t.accepts(d_si, r_si)),
        max_abs_difference: None,
        rms_difference: None,
        note,
    })
}

/// The family a quantity needs.
fn needs(q: &Quantity) -> Option<Family> {
    match q {
        Quantity::Output | Quantity::OutputTimeOf(_) | Quantity::Frequency => {
            Some(Family::Dynamics)
        }
        Quantity::History => None,
        _ => Some(Family::Thermal),
    }
}

/// brakefe's value of a number row, SI, and a note on how it was obtained.
fn brakefe_value(
    table: &ReportedTable,
    row: &Row,
    case: &CaseResult,
) -> Result<(f64, String), ResultsError> {
    let err = |column: &str, reason: String| row_err(table, row, column, reason);
    if let Some(f) = needs(&row.quantity) {
        if f != case.family() {
            return Err(err(
                "quantity",
                format!(
                    "{} does not exist for case {:?} (model {})",
                    row.quantity.name(),
                    case.name,
                    case.model()
                ),
            ));
        }
    }
    let key = |k: &str| {
        case.number(k).ok_or_else(|| {
            err(
                "quantity",
                format!(
                    "{} is not in the results of {:?} (no `{k}` in summary.json)",
                    row.quantity.name(),
                    case.name
                ),
            )
        })
    };
    let direct = |k: &str| key(k).map(|v| (v, String::new()));
    match &row.quantity {
        Quantity::PeakTemperature => direct("max_temperature.value"),
        Quantity::PeakTemperatureTime => direct("max_temperature.time"),
        Quantity::AvgSurfaceRise => direct("seed_check.fe_surface_avg_rise"),
        Quantity::SeedAvgRise => direct("seed_check.delta_t_avg_seed"),
        Quantity::PeakVonMises => direct("stress.max_von_mises.value"),
        Quantity::PeakVonMisesTime => direct("stress.max_von_mises.time"),
        Quantity::PeakHoopStress => crate::field::peak_hoop(case).map_err(|e| err("quantity", e)),
        Quantity::Diff2d3d(metric) => {
            let strip = match row.location_text.to_lowercase().as_str() {
                "planar" | "strip2d_planar" => Strip::Planar,
                "axisymmetric" | "axi" | "strip2d_axisymmetric" => Strip::Axisymmetric,
                other => {
                    return Err(err(
                        "location",
                        format!("{other:?}: allowed: planar, axisymmetric"),
                    ))
                }
            };
            let s = if strip == Strip::Planar {
                "strip2d_planar"
            } else {
                "strip2d_axisymmetric"
            };
            direct(&format!(
                "comparison_2d_3d.{s}.sector_minus_strip.{metric}_pct"
            ))
        }
        Quantity::Temperature | Quantity::TemperatureRise => {
            let (t, note) = temperature(table, row, case)?;
            if row.quantity == Quantity::TemperatureRise {
                Ok((t - key("initial_temperature")?, note))
            } else {
                Ok((t, note))
            }
        }
        Quantity::Output => {
            let curve = history_column(table, row, case)?;
            select(&curve, row.time, None, None, true).map_err(|r| err("time", r))
        }
        Quantity::OutputTimeOf(max) => {
            let curve = history_column(table, row, case)?;
            let pick = curve.iter().copied().reduce(|a, b| {
                if (*max && b.1 > a.1) || (!*max && b.1 < a.1) {
                    b
                } else {
                    a
                }
            });
            pick.map(|p| (p.0, String::new()))
                .ok_or_else(|| err("location", "empty history".into()))
        }
        Quantity::Frequency => {
            let n: usize = row
                .location_text
                .to_lowercase()
                .trim_start_matches("mode")
                .trim()
                .parse()
                .ok()
                .filter(|&n| n >= 1)
                .ok_or_else(|| {
                    err(
                        "location",
                        format!(
                            "{:?}: allowed: a mode number ≥ 1 (\"2\" or \"mode 2\")",
                            row.location_text
                        ),
                    )
                })?;
            let freqs = case
                .value("modal.frequencies_hz")
                .and_then(|v| v.as_array());
            let Some(freqs) = freqs else {
                return Err(err(
                    "quantity",
                    format!("case {:?} has no modal analysis", case.name),
                ));
            };
            freqs
                .get(n - 1)
                .and_then(|v| v.as_f64())
                .map(|v| (v, String::new()))
                .ok_or_else(|| {
                    err(
                        "location",
                        format!("mode {n} not computed ({} modes)", freqs.len()),
                    )
                })
        }
        Quantity::History => Err(err("value", "a history row needs a curve file".into())),
    }
}

/// The history column named by the row's location.
fn history_column(
    table: &ReportedTable,
    row: &Row,
    case: &CaseResult,
) -> Result<Vec<(f64, f64)>, ResultsError> {
    let name = match &row.location {
        Location::Name(n) => n.as_str(),
        _ => {
            return Err(row_err(
                table,
                row,
                "location",
                "give a history.csv column name".into(),
            ))
        }
    };
    let Some(h) = &case.history else {
        return Err(row_err(
            table,
            row,
            "case",
            format!("case {:?} has no history.csv", case.name),
        ));
    };
    h.curve(name).ok_or_else(|| {
        row_err(
            table,
            row,
            "location",
            format!(
                "case {:?} has no history column {name:?}; columns: {}",
                case.name,
                h.header[1..].join(", ")
            ),
        )
    })
}

/// The value of `curve` selected by `time` (`peak`/`stop` resolved to `peak_time` /
/// `stop_time` when given; for dynamics outputs `peak` is the value of largest magnitude).
fn select(
    curve: &[(f64, f64)],
    time: Option<TimeSel>,
    peak_time: Option<f64>,
    stop_time: Option<f64>,
    peak_is_magnitude: bool,
) -> Result<(f64, String), String> {
    let at = |t: f64, what: &str| {
        interpolate(curve, t)
            .map(|v| (v, String::new()))
            .ok_or_else(|| {
                format!(
                    "{what} {t} s is outside the history [{}, {}] s",
                    curve.first().map_or(0.0, |p| p.0),
                    curve.last().map_or(0.0, |p| p.0)
                )
            })
    };
    let fold = |better: fn(f64, f64) -> bool| {
        curve
            .iter()
            .map(|p| p.1)
            .reduce(|a, b| if better(b, a) { b } else { a })
            .map(|v| (v, String::new()))
            .ok_or_else(|| "empty history".to_string())
    };
    match time {
        Some(TimeSel::At(t)) => at(t, "time"),
        Some(TimeSel::Peak) if peak_is_magnitude => fold(|b, a| b.abs() > a.abs()),
        Some(TimeSel::Peak) => at(peak_time.ok_or("no peak time")?, "peak time"),
        Some(TimeSel::Stop) => at(
            stop_time.ok_or("\"stop\" applies to thermal cases only")?,
            "stop time",
        ),
        Some(TimeSel::Final) => curve
            .last()
            .map(|p| (p.1, String::new()))
            .ok_or_else(|| "empty history".into()),
        Some(TimeSel::Max) => fold(|b, a| b > a),
        Some(TimeSel::Min) => fold(|b, a| b < a),
        None => Err("required".into()),
    }
}

/// Temperature (K) at the row's probe or point and time.
fn temperature(
    table: &ReportedTable,
    row: &Row,
    case: &CaseResult,
) -> Result<(f64, String), ResultsError> {
    let err = |column: &str, reason: String| row_err(table, row, column, reason);
    let peak = case.number("max_temperature.time");
    let stop = case.number("load.stop_time");
    let probes = case
        .value("probes")
        .and_then(|p| p.as_array())
        .cloned()
        .unwrap_or_default();
    let probe_name = match &row.location {
        Location::Name(n) => {
            if !probes
                .iter()
                .any(|p| p.get("name").and_then(|v| v.as_str()) == Some(n))
            {
                let names: Vec<&str> = probes
                    .iter()
                    .filter_map(|p| p.get("name")?.as_str())
                    .collect();
                return Err(err(
                    "location",
                    format!(
                        "case {:?} has no probe {n:?}; probes: {}; or give a point \"r=… x=…\"",
                        case.name,
                        names.join(", ")
                    ),
                ));
            }
            Some(n.clone())
        }
        Location::Point { r, x, theta_deg } => probes
            .iter()
            .find(|p| {
                let l = |k: &str| {
                    p.get("location")
                        .and_then(|l| l.get(k))
                        .and_then(|v| v.as_f64())
                };
                let depth = l("x").filter(|_| case.model() == "strip2d").or(l("z"));
                let near = |a: Option<f64>, b: f64| a.is_some_and(|a| (a - b).abs() <= 1e-9);
                let r_ok = near(l("r"), *r) || near(Some(radius(p)), *r);
                let th_ok = theta_deg.is_none_or(|th| near(l("theta_deg"), th));
                r_ok && near(depth, *x) && th_ok
            })
            .and_then(|p| p.get("name")?.as_str().map(str::to_string)),
        Location::None => None,
    };
    if let Some(name) = probe_name {
        let curve = case
            .history
            .as_ref()
            .and_then(|h| h.curve(&name))
            .ok_or_else(|| {
                err(
                    "location",
                    format!("probe {name:?} has no column in {}/history.csv", case.name),
                )
            })?;
        return select(&curve, row.time, peak, stop, false).map_err(|r| err("time", r));
    }
    let Location::Point { r, x, theta_deg } = row.location else {
        return Err(err("location", "give a probe name or a point".into()));
    };
    let t = match row.time {
        Some(TimeSel::At(t)) => t,
        Some(TimeSel::Peak) => peak.unwrap_or(0.0),
        Some(TimeSel::Stop) => stop.unwrap_or(0.0),
        Some(TimeSel::Final) => case.number("end_time").unwrap_or(0.0),
        _ => return Err(err("time", "max/min at a point that is not a probe needs every step: add a [[probe]] there, or give a time".into())),
    };
    crate::field::temperature_at(case, r, x, theta_deg, t).map_err(|r| err("location", r))
}

/// Radius of a probe location (strip: `r`; sector: `r`, or √(x² + y²)).
fn radius(p: &serde_json::Value) -> f64 {
    let l = |k: &str| {
        p.get("location")
            .and_then(|l| l.get(k))
            .and_then(|v| v.as_f64())
    };
    l("r").unwrap_or_else(|| l("x").unwrap_or(0.0).hypot(l("y").unwrap_or(0.0)))
}

/// A reported curve (row unit) against the history column of the row's location.
fn compare_curve(
    table: &ReportedTable,
    row: &Row,
    case: &CaseResult,
    points: &[(f64, f64)],
) -> Result<Outcome, ResultsError> {
    let unit = row.unit;
    let absolute = unit.dim == crate::units::Dim::Temperature;
    let computed = history_column(table, row, case)?;
    let rep: Vec<(f64, f64)> = points
        .iter()
        .map(|&(t, v)| (t, unit.to_si(v, absolute)))
        .collect();
    let stats = curve_stats(&rep, &computed).ok_or_else(|| {
        row_err(
            table,
            row,
            "value",
            format!(
                "the reported curve [{}, {}] s does not overlap the history [{}, {}] s",
                rep[0].0,
                rep[rep.len() - 1].0,
                computed.first().map_or(0.0, |p| p.0),
                computed.last().map_or(0.0, |p| p.0)
            ),
        )
    })?;
    let within = row.tolerance.map(|t| match t {
        Tolerance::Absolute(a) => stats.max_abs <= a,
        Tolerance::Relative(f) => stats.max_rel <= f,
    });
    Ok(Outcome {
        row: row.clone(),
        reported: unit.from_si(stats.peak_reported, absolute),
        brakefe: unit.from_si(stats.peak_brakefe, absolute),
        difference: (stats.peak_brakefe - stats.peak_reported) / unit.scale,
        within,
        max_abs_difference: Some(stats.max_abs / unit.scale),
        rms_difference: Some(stats.rms / unit.scale),
        note: format!(
            "curve {} vs history {}: overlap [{:.6}, {:.6}] s, {} points; reported/brakefe at the reported peak t = {:.6} s",
            row.reported_file_name(),
            row.location_text,
            stats.overlap.0,
            stats.overlap.1,
            stats.points,
            stats.peak_time
        ),
    })
}

/// Differences of two piecewise-linear curves over their overlap.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurveStats {
    /// [t_a, t_b].
    pub overlap: (f64, f64),
    /// Grid points used.
    pub points: usize,
    /// max |b − r|.
    pub max_abs: f64,
    /// max |b − r| / |r|.
    pub max_rel: f64,
    /// √((1/(t_b − t_a)) ∫ (b − r)² dt), exact for the piecewise-linear curves.
    pub rms: f64,
    /// t* of the largest reported value in the overlap.
    pub peak_time: f64,
    /// r(t*).
    pub peak_reported: f64,
    /// b(t*).
    pub peak_brakefe: f64,
}

/// [`CurveStats`] of `computed` (b) against `reported` (r); `None` without overlap.
pub fn curve_stats(reported: &[(f64, f64)], computed: &[(f64, f64)]) -> Option<CurveStats> {
    let ta = reported.first()?.0.max(computed.first()?.0);
    let tb = reported.last()?.0.min(computed.last()?.0);
    if tb < ta {
        return None;
    }
    let mut grid: Vec<f64> = reported
        .iter()
        .chain(computed)
        .map(|p| p.0)
        .filter(|&t| t >= ta && t <= tb)
        .chain([ta, tb])
        .collect();
    grid.sort_by(f64::total_cmp);
    grid.dedup();
    let d: Vec<(f64, f64, f64)> = grid
        .iter()
        .filter_map(|&t| Some((t, interpolate(reported, t)?, interpolate(computed, t)?)))
        .collect();
    let max_abs = d.iter().map(|&(_, r, b)| (b - r).abs()).fold(0.0, f64::max);
    let max_rel = d
        .iter()
        .map(|&(_, r, b)| (b - r).abs() / r.abs())
        .fold(0.0, f64::max);
    let rms = if tb > ta {
        let integral: f64 = d
            .windows(2)
            .map(|w| {
                let (d0, d1) = (w[0].2 - w[0].1, w[1].2 - w[1].1);
                (w[1].0 - w[0].0) * (d0 * d0 + d0 * d1 + d1 * d1) / 3.0
            })
            .sum();
        (integral / (tb - ta)).sqrt()
    } else {
        max_abs
    };
    let peak = reported
        .iter()
        .filter(|p| p.0 >= ta && p.0 <= tb)
        .copied()
        .reduce(|a, b| if b.1 > a.1 { b } else { a })
        .unwrap_or((ta, interpolate(reported, ta)?));
    Some(CurveStats {
        overlap: (ta, tb),
        points: d.len(),
        max_abs,
        max_rel,
        rms,
        peak_time: peak.0,
        peak_reported: peak.1,
        peak_brakefe: interpolate(computed, peak.0)?,
    })
}

impl Row {
    /// The curve file name of a history row (for notes), or "".
    pub fn reported_file_name(&self) -> String {
        match &self.reported {
            Reported::Curve(c) => c
                .file
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default(),
            Reported::Number(_) => String::new(),
        }
    }
}

/// Shortest readable form of a number for the terminal (6 significant digits).
pub fn short(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if v.abs() >= 1e6 || v.abs() < 1e-3 {
        return format!("{v:.5e}");
    }
    let digits = (5 - v.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Header of `comparison.csv`.
pub const CSV_HEADER: [&str; 14] = [
    "case",
    "quantity",
    "location",
    "time",
    "unit",
    "reported",
    "brakefe",
    "difference",
    "tolerance",
    "within_tolerance",
    "max_abs_difference",
    "rms_difference",
    "source",
    "note",
];

impl Comparison {
    /// The rows of `comparison.csv` (numbers at full precision).
    pub fn csv_rows(&self) -> Vec<Vec<String>> {
        let opt = |v: Option<f64>| v.map(|v| format!("{v}")).unwrap_or_default();
        self.outcomes
            .iter()
            .map(|o| {
                vec![
                    o.row.case.clone(),
                    o.row.quantity.name(),
                    o.row.location_text.clone(),
                    o.row.time_text.clone(),
                    o.row.unit.name.to_string(),
                    format!("{}", o.reported),
                    format!("{}", o.brakefe),
                    format!("{}", o.difference),
                    o.row.tolerance_text.clone(),
                    match o.within {
                        Some(true) => "yes".into(),
                        Some(false) => "no".into(),
                        None => "-".into(),
                    },
                    opt(o.max_abs_difference),
                    opt(o.rms_difference),
                    o.row.source.clone(),
                    o.note.clone(),
                ]
            })
            .collect()
    }

    /// Write `comparison.csv` atomically.
    pub fn write_csv(&self, path: &Path) -> Result<(), ResultsError> {
        let header: Vec<String> = CSV_HEADER.iter().map(|s| s.to_string()).collect();
        output::write_csv_table(path, &header, &self.csv_rows())?;
        Ok(())
    }

    /// The terminal table: case, quantity, reported, brakefe, difference, within.
    pub fn terminal_table(&self) -> String {
        let mut rows = vec![[
            "case".to_string(),
            "quantity".into(),
            "reported".into(),
            "brakefe".into(),
            "difference".into(),
            "within tolerance".into(),
        ]];
        for o in &self.outcomes {
            let mut q = o.row.quantity.name();
            if !o.row.location_text.is_empty() {
                q.push_str(&format!(" @ {}", o.row.location_text));
            }
            if !o.row.time_text.is_empty() {
                q.push_str(&format!(", t = {}", o.row.time_text));
            }
            let u = o.row.unit.name;
            let mut diff = format!("{} {u}", short(o.difference));
            if let (Some(m), Some(r)) = (o.max_abs_difference, o.rms_difference) {
                diff.push_str(&format!(" (max {}, rms {})", short(m), short(r)));
            }
            rows.push([
                o.row.case.clone(),
                q,
                format!("{} {u}", short(o.reported)),
                format!("{} {u}", short(o.brakefe)),
                diff,
                match o.within {
                    Some(true) => format!("yes ({})", o.row.tolerance_text),
                    Some(false) => format!("NO ({})", o.row.tolerance_text),
                    None => "- (no tolerance)".into(),
                },
            ]);
        }
        let widths: Vec<usize> = (0..6)
            .map(|c| rows.iter().map(|r| r[c].chars().count()).max().unwrap_or(0))
            .collect();
        let mut out = String::new();
        for (k, r) in rows.iter().enumerate() {
            let line: Vec<String> = r
                .iter()
                .zip(&widths)
                .map(|(cell, w)| format!("{cell:<w$}"))
                .collect();
            out.push_str(line.join("  ").trim_end());
            out.push('\n');
            if k == 0 {
                out.push_str(&"-".repeat(widths.iter().sum::<usize>() + 10));
                out.push('\n');
            }
        }
        let failed = self
            .outcomes
            .iter()
            .filter(|o| o.within == Some(false))
            .count();
        let checked = self.outcomes.iter().filter(|o| o.within.is_some()).count();
        out.push_str(&format!(
            "{} rows: {} within tolerance, {failed} outside, {} without tolerance\n",
            self.outcomes.len(),
            checked - failed,
            self.outcomes.len() - checked
        ));
        out
    }
}
