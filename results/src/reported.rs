//! The reported-values table: `case, quantity, value, unit, time, location, tolerance,
//! source` (README "Comparing with reported values" is the user's reference).
//!
//! Columns may come in any order (header names case-insensitive); `case`, `quantity`,
//! `value` and `unit` are required, the other four optional (an empty cell means "not
//! given"). Lines whose first cell starts with `#` are comments. Every row is parsed and
//! checked here, before any result is read: a malformed row is an error naming the file,
//! the line and the column, with what is allowed.

use std::path::{Path, PathBuf};

use crate::units::{Dim, Tolerance, Unit};
use crate::ResultsError;

/// When a value is taken.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TimeSel {
    /// At this time (s), interpolated linearly in the history.
    At(f64),
    /// At the time of the case's peak temperature (`max_temperature.time`).
    Peak,
    /// At the stopping time (`load.stop_time`).
    Stop,
    /// The last value.
    Final,
    /// The largest value over the run.
    Max,
    /// The smallest value over the run.
    Min,
}

/// Where a temperature is taken.
#[derive(Clone, Debug, PartialEq)]
pub enum Location {
    /// Not given.
    None,
    /// A probe or history column by name (`surface`, `front_tyre_reaction`, `mode 2` …).
    Name(String),
    /// A point: r and depth x (m), and for a sector θ (degrees).
    Point {
        /// Radius r (m).
        r: f64,
        /// Depth below the friction face x (m).
        x: f64,
        /// Angle θ (degrees), sector only.
        theta_deg: Option<f64>,
    },
}

/// The 2D strip a 2D-vs-3D difference refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Strip {
    /// `strip2d_planar`.
    Planar,
    /// `strip2d_axisymmetric`.
    Axisymmetric,
}

/// What is compared.
#[derive(Clone, Debug, PartialEq)]
pub enum Quantity {
    /// `peak_temperature`: `max_temperature.value` (absolute).
    PeakTemperature,
    /// `peak_temperature_time`: `max_temperature.time`.
    PeakTemperatureTime,
    /// `temperature`: at a probe or point, at a time (absolute).
    Temperature,
    /// `temperature_rise`: the same, minus the initial temperature.
    TemperatureRise,
    /// `avg_surface_rise`: `seed_check.fe_surface_avg_rise`.
    AvgSurfaceRise,
    /// `seed_avg_rise`: `seed_check.delta_t_avg_seed` (the seed's formula).
    SeedAvgRise,
    /// `peak_von_mises`: `stress.max_von_mises.value`.
    PeakVonMises,
    /// `peak_von_mises_time`: `stress.max_von_mises.time`.
    PeakVonMisesTime,
    /// `peak_hoop_stress`: the hoop stress of largest magnitude (signed) in the stress
    /// series (`stress_hoop` of every `stress_NNNN.vtu`).
    PeakHoopStress,
    /// `diff_2d_3d_<metric>`: `comparison_2d_3d.<strip>.sector_minus_strip.<metric>_pct`.
    Diff2d3d(&'static str),
    /// `output`: a history column of a dynamics case at a time / max / min / final.
    Output,
    /// `output_time_of_max` / `output_time_of_min`: when the column is largest/smallest.
    OutputTimeOf(bool),
    /// `frequency`: modal frequency of mode N (`modal.frequencies_hz[N-1]`).
    Frequency,
    /// `history`: a reported curve against a history column.
    History,
}

/// The quantity names accepted, for error messages.
pub const QUANTITIES: &str = "peak_temperature, peak_temperature_time, temperature, \
temperature_rise, avg_surface_rise, seed_avg_rise, peak_von_mises, peak_von_mises_time, \
peak_hoop_stress, diff_2d_3d_peak_temperature, diff_2d_3d_surface_temperature_at_stop, \
diff_2d_3d_avg_surface_rise, output, output_time_of_max, output_time_of_min, frequency, history";

impl Quantity {
    fn parse(text: &str) -> Option<Quantity> {
        let t = text.trim().to_lowercase().replace([' ', '-'], "_");
        Some(match t.as_str() {
            "peak_temperature" => Quantity::PeakTemperature,
            "peak_temperature_time" => Quantity::PeakTemperatureTime,
            "temperature" => Quantity::Temperature,
            "temperature_rise" => Quantity::TemperatureRise,
            "avg_surface_rise" => Quantity::AvgSurfaceRise,
            "seed_avg_rise" => Quantity::SeedAvgRise,
            "peak_von_mises" => Quantity::PeakVonMises,
            "peak_von_mises_time" => Quantity::PeakVonMisesTime,
            "peak_hoop_stress" => Quantity::PeakHoopStress,
            "diff_2d_3d_peak_temperature" => Quantity::Diff2d3d("peak_temperature"),
            "diff_2d_3d_surface_temperature_at_stop" => {
                Quantity::Diff2d3d("surface_temperature_at_stop")
            }
            "diff_2d_3d_avg_surface_rise" => Quantity::Diff2d3d("avg_surface_rise"),
            "output" => Quantity::Output,
            "output_time_of_max" => Quantity::OutputTimeOf(true),
            "output_time_of_min" => Quantity::OutputTimeOf(false),
            "frequency" => Quantity::Frequency,
            "history" => Quantity::History,
            _ => return None,
        })
    }

    /// The name as written in `comparison.csv`.
    pub fn name(&self) -> String {
        match self {
            Quantity::PeakTemperature => "peak_temperature".into(),
            Quantity::PeakTemperatureTime => "peak_temperature_time".into(),
            Quantity::Temperature => "temperature".into(),
            Quantity::TemperatureRise => "temperature_rise".into(),
            Quantity::AvgSurfaceRise => "avg_surface_rise".into(),
            Quantity::SeedAvgRise => "seed_avg_rise".into(),
            Quantity::PeakVonMises => "peak_von_mises".into(),
            Quantity::PeakVonMisesTime => "peak_von_mises_time".into(),
            Quantity::PeakHoopStress => "peak_hoop_stress".into(),
            Quantity::Diff2d3d(m) => format!("diff_2d_3d_{m}"),
            Quantity::Output => "output".into(),
            Quantity::OutputTimeOf(true) => "output_time_of_max".into(),
            Quantity::OutputTimeOf(false) => "output_time_of_min".into(),
            Quantity::Frequency => "frequency".into(),
            Quantity::History => "history".into(),
        }
    }

    /// The dimension the unit must have (`None`: any, the unit decides — dynamics
    /// outputs and histories, whose column has the SI unit of the unit's dimension).
    pub fn dim(&self) -> Option<Dim> {
        match self {
            Quantity::PeakTemperature
            | Quantity::Temperature
            | Quantity::TemperatureRise
            | Quantity::AvgSurfaceRise
            | Quantity::SeedAvgRise => Some(Dim::Temperature),
            Quantity::PeakTemperatureTime
            | Quantity::PeakVonMisesTime
            | Quantity::OutputTimeOf(_) => Some(Dim::Time),
            Quantity::PeakVonMises | Quantity::PeakHoopStress => Some(Dim::Stress),
            Quantity::Diff2d3d(_) => Some(Dim::Percent),
            Quantity::Frequency => Some(Dim::Frequency),
            Quantity::Output | Quantity::History => None,
        }
    }

    /// Whether the value is an absolute temperature (°C offset applies), as opposed to a
    /// rise or difference (°C = K). Histories of probes are absolute temperatures.
    pub fn absolute_temperature(&self) -> bool {
        matches!(
            self,
            Quantity::PeakTemperature | Quantity::Temperature | Quantity::History
        )
    }
}

/// A reported curve: the CSV file and its time and value columns.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// The curve file (resolved against the reported table's directory).
    pub file: PathBuf,
    /// `(time s, value in the row's unit)` points, times increasing.
    pub points: Vec<(f64, f64)>,
}

/// The reported value of a row.
#[derive(Clone, Debug, PartialEq)]
pub enum Reported {
    /// A number in the row's unit.
    Number(f64),
    /// A curve (`history` rows).
    Curve(Curve),
}

/// One parsed row.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// 1-based line in the file.
    pub line: usize,
    /// Case name.
    pub case: String,
    /// Quantity.
    pub quantity: Quantity,
    /// Reported value.
    pub reported: Reported,
    /// Unit of `value`.
    pub unit: Unit,
    /// Time selector (`None` when not given).
    pub time: Option<TimeSel>,
    /// The `time` cell as written.
    pub time_text: String,
    /// Location.
    pub location: Location,
    /// The `location` cell as written.
    pub location_text: String,
    /// Tolerance (`None`: informative row, never fails).
    pub tolerance: Option<Tolerance>,
    /// The `tolerance` cell as written.
    pub tolerance_text: String,
    /// Where the reported value comes from.
    pub source: String,
}

/// A parsed reported table.
#[derive(Clone, Debug, PartialEq)]
pub struct ReportedTable {
    /// The file read.
    pub file: PathBuf,
    /// Its rows.
    pub rows: Vec<Row>,
}

const COLUMNS: [&str; 8] = [
    "case",
    "quantity",
    "value",
    "unit",
    "time",
    "location",
    "tolerance",
    "source",
];

/// Read and check a reported table (rows not yet matched against results).
pub fn read_reported(file: &Path) -> Result<ReportedTable, ResultsError> {
    let records = output::read_csv_records(file)?;
    let mut records = records
        .into_iter()
        .filter(|(_, r)| !r.first().is_some_and(|c| c.trim_start().starts_with('#')));
    let table_err = |reason: String| ResultsError::Table {
        file: file.to_path_buf(),
        reason,
    };
    let (hline, header) = records.next().ok_or_else(|| {
        table_err(
            "empty file; the header is: case,quantity,value,unit,time,location,tolerance,source"
                .into(),
        )
    })?;
    let mut col = [None; 8];
    for (k, h) in header.iter().enumerate() {
        let h = h.trim().to_lowercase();
        let Some(c) = COLUMNS.iter().position(|n| *n == h) else {
            return Err(ResultsError::Row {
                file: file.to_path_buf(),
                line: hline,
                column: h,
                reason: format!("unknown column; allowed: {}", COLUMNS.join(", ")),
            });
        };
        if col[c].replace(k).is_some() {
            return Err(table_err(format!("column `{h}` appears twice")));
        }
    }
    for (c, name) in COLUMNS.iter().enumerate().take(4) {
        if col[c].is_none() {
            return Err(table_err(format!(
                "no `{name}` column (required: case, quantity, value, unit)"
            )));
        }
    }
    let mut rows = Vec::new();
    for (line, record) in records {
        if record.len() != header.len() {
            return Err(ResultsError::Row {
                file: file.to_path_buf(),
                line,
                column: "*".into(),
                reason: format!("{} cells, the header has {}", record.len(), header.len()),
            });
        }
        let cell = |c: usize| col[c].map_or("", |k| record[k].trim());
        let cells: [&str; 8] = std::array::from_fn(cell);
        rows.push(parse_row(file, line, &cells)?);
    }
    if rows.is_empty() {
        return Err(table_err("no rows after the header".into()));
    }
    Ok(ReportedTable {
        file: file.to_path_buf(),
        rows,
    })
}

/// Parse one row's cells (in [`COLUMNS`] order).
fn parse_row(file: &Path, line: usize, c: &[&str; 8]) -> Result<Row, ResultsError> {
    let err = |column: &str, reason: String| ResultsError::Row {
        file: file.to_path_buf(),
        line,
        column: column.into(),
        reason,
    };
    if c[0].is_empty() {
        return Err(err(
            "case",
            "empty; give the case name (its result directory)".into(),
        ));
    }
    let quantity = Quantity::parse(c[1]).ok_or_else(|| {
        err(
            "quantity",
            format!("unknown quantity {:?}; allowed: {QUANTITIES}", c[1]),
        )
    })?;
    let unit = Unit::parse(c[3]).ok_or_else(|| {
        err(
            "unit",
            format!("unknown unit {:?}; allowed: K, °C, Pa, kPa, MPa, GPa, m, mm, s, ms, N, kN, N m, rad, deg, Hz, %", c[3]),
        )
    })?;
    if let Some(dim) = quantity.dim() {
        if unit.dim != dim {
            return Err(err(
                "unit",
                format!(
                    "{:?} does not fit {}; allowed: {}",
                    unit.name,
                    quantity.name(),
                    dim.allowed()
                ),
            ));
        }
    }
    let reported = match quantity {
        Quantity::History => Reported::Curve(read_curve(file, line, c[2])?),
        _ => Reported::Number(
            c[2].parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| err("value", format!("{:?} is not a finite number", c[2])))?,
        ),
    };
    let time = parse_time(c[4]).map_err(|r| err("time", r))?;
    let location = parse_location(c[5]).map_err(|r| err("location", r))?;
    let needs_location = matches!(
        quantity,
        Quantity::Temperature
            | Quantity::TemperatureRise
            | Quantity::Output
            | Quantity::OutputTimeOf(_)
            | Quantity::Frequency
            | Quantity::History
            | Quantity::Diff2d3d(_)
    );
    if needs_location && location == Location::None {
        return Err(err("location", location_help(&quantity)));
    }
    if matches!(
        quantity,
        Quantity::Temperature | Quantity::TemperatureRise | Quantity::Output
    ) && time.is_none()
    {
        return Err(err(
            "time",
            "required: seconds, \"peak\", \"stop\", \"final\", \"max\" or \"min\"".into(),
        ));
    }
    let dim = quantity.dim().unwrap_or(unit.dim);
    let tolerance = match c[6] {
        "" => None,
        t => Some(Tolerance::parse(t, dim, unit).map_err(|r| err("tolerance", r))?),
    };
    Ok(Row {
        line,
        case: c[0].to_string(),
        quantity,
        reported,
        unit,
        time,
        time_text: c[4].to_string(),
        location,
        location_text: c[5].to_string(),
        tolerance,
        tolerance_text: c[6].to_string(),
        source: c[7].to_string(),
    })
}

fn location_help(q: &Quantity) -> String {
    match q {
        Quantity::Diff2d3d(_) => "required: \"planar\" or \"axisymmetric\" (the strip compared with the sector)".into(),
        Quantity::Frequency => "required: the mode number, e.g. \"1\" or \"mode 1\"".into(),
        Quantity::Output | Quantity::OutputTimeOf(_) => "required: a history.csv column of the case (e.g. \"front_tyre_reaction\")".into(),
        _ => "required: a probe name (surface, mid_depth, mid_plane) or a point \"r=110mm x=0mm [theta=30deg]\"".into(),
    }
}

fn parse_time(text: &str) -> Result<Option<TimeSel>, String> {
    let t = text.trim().to_lowercase();
    Ok(Some(match t.as_str() {
        "" => return Ok(None),
        "peak" => TimeSel::Peak,
        "stop" => TimeSel::Stop,
        "final" | "end" => TimeSel::Final,
        "max" => TimeSel::Max,
        "min" => TimeSel::Min,
        _ => {
            let (num, scale) = match t.strip_suffix("ms") {
                Some(n) => (n, 1e-3),
                None => (t.strip_suffix('s').unwrap_or(&t), 1.0),
            };
            match num.trim().parse::<f64>() {
                Ok(v) if v.is_finite() && v >= 0.0 => TimeSel::At(v * scale),
                _ => {
                    return Err(format!(
                        "{text:?}: allowed: a time ≥ 0 in s (\"2.5\", \"2.5 s\", \"2500 ms\"), \"peak\", \"stop\", \"final\", \"max\", \"min\""
                    ))
                }
            }
        }
    }))
}

/// `r=110mm x=0 theta=30deg` (separators: space, `;` or `,`; lengths in m unless `mm`),
/// or a name.
fn parse_location(text: &str) -> Result<Location, String> {
    let t = text.trim();
    if t.is_empty() {
        return Ok(Location::None);
    }
    if !t.contains('=') {
        return Ok(Location::Name(t.to_string()));
    }
    let (mut r, mut x, mut theta) = (None, None, None);
    for part in t.split([' ', ';', ',']).filter(|p| !p.is_empty()) {
        let (key, val) = part
            .split_once('=')
            .ok_or_else(|| format!("{part:?}: expected key=value (r, x, theta)"))?;
        let val = val.trim().to_lowercase();
        let (num, scale) = if let Some(n) = val.strip_suffix("mm") {
            (n, 1e-3)
        } else if let Some(n) = val.strip_suffix("deg") {
            (n, 1.0)
        } else {
            (val.strip_suffix('m').unwrap_or(&val), 1.0)
        };
        let v = num
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("{part:?}: not a number"))?
            * scale;
        match key.trim().to_lowercase().as_str() {
            "r" => r = Some(v),
            "x" | "z" | "depth" => x = Some(v),
            "theta" | "theta_deg" => theta = Some(v),
            k => {
                return Err(format!(
                    "unknown coordinate {k:?}; allowed: r, x (depth), theta (deg)"
                ))
            }
        }
    }
    match (r, x) {
        (Some(r), Some(x)) => Ok(Location::Point {
            r,
            x,
            theta_deg: theta,
        }),
        _ => Err(format!(
            "{t:?}: a point needs r and x, e.g. \"r=110mm x=0mm\""
        )),
    }
}

/// `FILE.csv` or `FILE.csv[TIME_COLUMN, VALUE_COLUMN]` (default: the first two columns),
/// resolved against the directory of the reported table.
fn read_curve(table: &Path, line: usize, spec: &str) -> Result<Curve, ResultsError> {
    let err = |reason: String| ResultsError::Row {
        file: table.to_path_buf(),
        line,
        column: "value".into(),
        reason,
    };
    let (name, cols) = match spec.split_once('[') {
        Some((n, rest)) => {
            let inner = rest.strip_suffix(']').ok_or_else(|| {
                err(format!(
                    "{spec:?}: expected FILE.csv[TIME_COLUMN, VALUE_COLUMN]"
                ))
            })?;
            let (a, b) = inner
                .split_once(',')
                .ok_or_else(|| err(format!("{spec:?}: expected two column names in [...]")))?;
            (n.trim(), Some((a.trim().to_string(), b.trim().to_string())))
        }
        None => (spec.trim(), None),
    };
    if name.is_empty() {
        return Err(err(
            "a history row needs the curve file, FILE.csv[TIME_COLUMN, VALUE_COLUMN]".into(),
        ));
    }
    let file = table.parent().unwrap_or(Path::new(".")).join(name);
    let records = output::read_csv_records(&file).map_err(|e| err(format!("curve file: {e}")))?;
    let mut records = records
        .into_iter()
        .filter(|(_, r)| !r.first().is_some_and(|c| c.trim_start().starts_with('#')));
    let (_, header) = records
        .next()
        .ok_or_else(|| err(format!("{}: empty curve file", file.display())))?;
    let find = |c: &str| {
        header.iter().position(|h| h.trim() == c).ok_or_else(|| {
            err(format!(
                "{}: no column {c:?}; columns: {}",
                file.display(),
                header.join(", ")
            ))
        })
    };
    let (kt, kv) = match &cols {
        Some((a, b)) => (find(a)?, find(b)?),
        None if header.len() >= 2 => (0, 1),
        None => {
            return Err(err(format!(
                "{}: a curve needs two columns (time, value)",
                file.display()
            )))
        }
    };
    let mut points = Vec::new();
    for (l, rec) in records {
        let num = |k: usize| {
            rec.get(k)
                .and_then(|c| c.trim().parse::<f64>().ok())
                .filter(|v| v.is_finite())
        };
        let (Some(t), Some(v)) = (num(kt), num(kv)) else {
            return Err(ResultsError::Row {
                file: file.clone(),
                line: l,
                column: header
                    .get(if num(kt).is_none() { kt } else { kv })
                    .cloned()
                    .unwrap_or_default(),
                reason: "not a finite number".into(),
            });
        };
        if points.last().is_some_and(|p: &(f64, f64)| t <= p.0) {
            return Err(ResultsError::Row {
                file: file.clone(),
                line: l,
                column: header[kt].clone(),
                reason: format!(
                    "times must increase ({t} after {})",
                    points.last().map_or(0.0, |p| p.0)
                ),
            });
        }
        points.push((t, v));
    }
    if points.len() < 2 {
        return Err(err(format!(
            "{}: a curve needs at least 2 points",
            file.display()
        )));
    }
    Ok(Curve { file, points })
}
