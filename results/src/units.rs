//! Units of reported values and tolerances.
//!
//! A value v given in unit u is brought to SI by v_SI = s_u · v + o_u. The offset o_u is
//! non-zero only for an *absolute* temperature in °C (o = 273.15 K); a temperature
//! *difference* (a rise, a tolerance, a history difference) in °C equals the same number of
//! kelvin, so for those o = 0. Which applies is a property of the quantity
//! ([`crate::reported::Quantity::absolute_temperature`]), never of the unit text.

/// Physical dimension of a quantity or unit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dim {
    /// K or °C.
    Temperature,
    /// Pa, kPa, MPa, GPa.
    Stress,
    /// m, mm.
    Length,
    /// s, ms.
    Time,
    /// N, kN.
    Force,
    /// N m.
    Moment,
    /// rad, deg.
    Angle,
    /// Hz.
    Frequency,
    /// Percent (the 2D-vs-3D differences).
    Percent,
}

impl Dim {
    /// The units accepted for this dimension, for error messages.
    pub fn allowed(self) -> &'static str {
        match self {
            Dim::Temperature => "K, °C (also C, degC)",
            Dim::Stress => "Pa, kPa, MPa, GPa",
            Dim::Length => "m, mm",
            Dim::Time => "s, ms",
            Dim::Force => "N, kN",
            Dim::Moment => "N m (Nm), kN m",
            Dim::Angle => "rad, deg",
            Dim::Frequency => "Hz",
            Dim::Percent => "%",
        }
    }
}

/// A unit: its dimension, scale to SI and (°C only) the offset of absolute values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unit {
    /// As written in output (`"K"`, `"°C"`, `"MPa"`, …).
    pub name: &'static str,
    /// Dimension.
    pub dim: Dim,
    /// s_u: SI value of one unit.
    pub scale: f64,
    /// o_u of an absolute value (273.15 for °C, else 0).
    pub offset: f64,
}

const UNITS: &[(&[&str], Unit)] = &[
    (&["k", "kelvin"], unit("K", Dim::Temperature, 1.0, 0.0)),
    (
        &["°c", "c", "degc", "deg c", "celsius", "ºc", "℃"],
        unit("°C", Dim::Temperature, 1.0, 273.15),
    ),
    (&["pa"], unit("Pa", Dim::Stress, 1.0, 0.0)),
    (&["kpa"], unit("kPa", Dim::Stress, 1e3, 0.0)),
    (
        &["mpa", "n/mm2", "n/mm^2", "n/mm²"],
        unit("MPa", Dim::Stress, 1e6, 0.0),
    ),
    (&["gpa"], unit("GPa", Dim::Stress, 1e9, 0.0)),
    (&["m"], unit("m", Dim::Length, 1.0, 0.0)),
    (&["mm"], unit("mm", Dim::Length, 1e-3, 0.0)),
    (&["s", "sec"], unit("s", Dim::Time, 1.0, 0.0)),
    (&["ms"], unit("ms", Dim::Time, 1e-3, 0.0)),
    (&["n"], unit("N", Dim::Force, 1.0, 0.0)),
    (&["kn"], unit("kN", Dim::Force, 1e3, 0.0)),
    (
        &["n m", "nm", "n·m", "n.m"],
        unit("N m", Dim::Moment, 1.0, 0.0),
    ),
    (&["kn m", "knm"], unit("kN m", Dim::Moment, 1e3, 0.0)),
    (&["rad"], unit("rad", Dim::Angle, 1.0, 0.0)),
    (
        &["deg", "°", "degree", "degrees"],
        unit("deg", Dim::Angle, std::f64::consts::PI / 180.0, 0.0),
    ),
    (&["hz"], unit("Hz", Dim::Frequency, 1.0, 0.0)),
    (&["%", "percent"], unit("%", Dim::Percent, 1.0, 0.0)),
];

const fn unit(name: &'static str, dim: Dim, scale: f64, offset: f64) -> Unit {
    Unit {
        name,
        dim,
        scale,
        offset,
    }
}

impl Unit {
    /// Parse a unit symbol (case-insensitive, surrounding spaces ignored).
    pub fn parse(text: &str) -> Option<Unit> {
        let t = text.trim().to_lowercase();
        UNITS
            .iter()
            .find(|(names, _)| names.contains(&t.as_str()))
            .map(|(_, u)| *u)
    }

    /// SI value of `v`: s·v + o for an absolute value, s·v for a difference.
    pub fn to_si(self, v: f64, absolute: bool) -> f64 {
        self.scale * v + if absolute { self.offset } else { 0.0 }
    }

    /// Value in this unit of the SI value `si` (inverse of [`Unit::to_si`]).
    pub fn from_si(self, si: f64, absolute: bool) -> f64 {
        (si - if absolute { self.offset } else { 0.0 }) / self.scale
    }
}

/// A tolerance: absolute (in SI units of the quantity) or relative.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Tolerance {
    /// |brakefe − reported| ≤ this (SI units; temperatures as differences, K).
    Absolute(f64),
    /// |brakefe − reported| ≤ fraction · |reported| (reported in SI: K for temperatures).
    Relative(f64),
}

impl Tolerance {
    /// Parse `"0.5 K"`, `"0.5 °C"` (= 0.5 K), `"2 %"`, `"1 MPa"`, or a bare number in the
    /// row's unit `row_unit`. For a quantity measured in % itself, `%` means percentage
    /// points (absolute). Returns the reason on error.
    pub fn parse(text: &str, dim: Dim, row_unit: Unit) -> Result<Tolerance, String> {
        let t = text.trim();
        let split = t
            .find(|c: char| {
                !(c.is_ascii_digit() || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-')
            })
            .unwrap_or(t.len());
        let (num, unit_text) = t.split_at(split);
        let value: f64 = num
            .trim()
            .parse()
            .map_err(|_| format!("{t:?} is not a tolerance; write e.g. \"0.5 K\", \"2 %\" or a number in the row's unit"))?;
        if !(value.is_finite() && value >= 0.0) {
            return Err(format!("tolerance {t:?} must be a finite number ≥ 0"));
        }
        let unit_text = unit_text.trim();
        if unit_text.is_empty() {
            return Ok(Tolerance::Absolute(row_unit.to_si(value, false)));
        }
        let unit = Unit::parse(unit_text).ok_or_else(|| {
            format!(
                "unknown tolerance unit {unit_text:?}; allowed: {}, or %",
                dim.allowed()
            )
        })?;
        if unit.dim == Dim::Percent && dim != Dim::Percent {
            return Ok(Tolerance::Relative(value / 100.0));
        }
        if unit.dim != dim {
            return Err(format!(
                "tolerance unit {:?} does not fit this quantity; allowed: {}, or %",
                unit.name,
                dim.allowed()
            ));
        }
        Ok(Tolerance::Absolute(unit.to_si(value, false)))
    }

    /// Whether `difference` (SI) is within the tolerance of `reported` (SI).
    pub fn accepts(self, difference: f64, reported: f64) -> bool {
        match self {
            Tolerance::Absolute(a) => difference.abs() <= a,
            Tolerance::Relative(f) => difference.abs() <= f * reported.abs(),
        }
    }
}
