//! Schema pieces and result bookkeeping shared by the `frame2d` and `bounce_pitch` runners.

use crate::parse::check_range;
use crate::{CaseContext, CaseError};
use dynamics::{Application, DynError, LoadHistory, LoadStep, Newmark};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A load value: a number, or the name of a derived input (`"pitch_moment"` from
/// `[braking]`, `"curb_force"` from `[curb]`).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum LoadValue {
    Number(f64),
    Derived(String),
}

/// Named derived inputs available to [`LoadValue::Derived`].
#[derive(Clone, Debug, Default)]
pub struct Derived {
    pub values: Vec<(String, f64)>,
}

impl Derived {
    pub fn resolve(&self, ctx: &CaseContext, key: &str, v: &LoadValue) -> Result<f64, CaseError> {
        match v {
            LoadValue::Number(x) => {
                if x.is_finite() {
                    Ok(*x)
                } else {
                    Err(ctx.input_error(key, format!("{x} is not a finite number")))
                }
            }
            LoadValue::Derived(name) => self
                .values
                .iter()
                .find(|(n, _)| n == name)
                .map(|(_, x)| *x)
                .ok_or_else(|| {
                    let known: Vec<&str> = self.values.iter().map(|(n, _)| n.as_str()).collect();
                    ctx.input_error(
                        key,
                        format!(
                            "\"{name}\" is not a derived input of this case (available: {}; \
                             `pitch_moment` needs a [braking] table, `curb_force` a [curb] table)",
                            if known.is_empty() {
                                "none".to_string()
                            } else {
                                known.join(", ")
                            }
                        ),
                    )
                }),
        }
    }
}

#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ApplicationSpec {
    #[default]
    Stepped,
    Ramped,
}

impl From<ApplicationSpec> for Application {
    fn from(a: ApplicationSpec) -> Self {
        match a {
            ApplicationSpec::Stepped => Application::Stepped,
            ApplicationSpec::Ramped => Application::Ramped,
        }
    }
}

/// Which Newmark parameters (`transient.integrator`).
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum IntegratorKind {
    /// γ = ½, β = ¼ (default).
    #[default]
    AverageAcceleration,
    /// ANSYS default: γ = ½ + δ, β = ¼(1 + δ)², δ = `amplitude_decay` (default 0.005).
    AnsysDefault,
    /// γ and β given as `gamma`, `beta`.
    Custom,
}

/// Initial state (`transient.initial`).
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum InitialKind {
    /// Static equilibrium under gravity (the seed's initial sag), at rest (default).
    #[default]
    Static,
    /// u = 0, u̇ = 0: gravity, if on, is applied suddenly at t = 0.
    Rest,
}

/// Resolve the Newmark parameters, with errors naming `transient.*` keys.
pub fn newmark_from(
    ctx: &CaseContext,
    kind: IntegratorKind,
    delta: Option<f64>,
    gamma: Option<f64>,
    beta: Option<f64>,
) -> Result<Newmark, CaseError> {
    let nm = match kind {
        IntegratorKind::AverageAcceleration => Newmark::average_acceleration(),
        IntegratorKind::AnsysDefault => {
            let d = delta.unwrap_or(0.005);
            check_range(ctx, "transient.amplitude_decay", d, 0.0, 1.0, "")?;
            Newmark::amplitude_decay(d)
        }
        IntegratorKind::Custom => {
            let g = gamma.ok_or_else(|| {
                ctx.input_error(
                    "transient.gamma",
                    "required for integrator = \"custom\" (range [0.5, 1])",
                )
            })?;
            let b = beta.ok_or_else(|| {
                ctx.input_error(
                    "transient.beta",
                    "required for integrator = \"custom\" (range (0, 1])",
                )
            })?;
            check_range(ctx, "transient.gamma", g, 0.5, 1.0, "")?;
            check_pos_max(ctx, "transient.beta", b, 1.0, "")?;
            Newmark { gamma: g, beta: b }
        }
    };
    Ok(nm)
}

/// The time histories of one solution: `names[0] = "time"`, one row per grid point.
#[derive(Clone, Debug, Default)]
pub struct History {
    pub names: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl History {
    pub fn column(&self, j: usize) -> impl Iterator<Item = f64> + '_ {
        self.rows.iter().map(move |r| r[j])
    }

    /// Largest |a − b| per column and the largest over all columns relative to the
    /// largest |a| of that column.
    pub fn max_difference(&self, other: &History) -> (Vec<(String, f64)>, f64) {
        let mut per = Vec::new();
        let mut rel: f64 = 0.0;
        for j in 1..self.names.len() {
            let d = self
                .rows
                .iter()
                .zip(&other.rows)
                .map(|(a, b)| (a[j] - b[j]).abs())
                .fold(0.0, f64::max);
            let s = self.column(j).map(f64::abs).fold(0.0, f64::max);
            if s > 0.0 {
                rel = rel.max(d / s);
            }
            per.push((self.names[j].clone(), d));
        }
        (per, rel)
    }
}

/// Check `0 < value <= max`, naming the key and the range otherwise.
pub fn check_pos_max(
    ctx: &CaseContext,
    key: &str,
    value: f64,
    max: f64,
    unit: &str,
) -> Result<(), CaseError> {
    if value.is_finite() && value > 0.0 && value <= max {
        Ok(())
    } else {
        Err(ctx.input_error(
            key,
            format!("{value} {unit} is outside the allowed range (0, {max}] {unit}"),
        ))
    }
}

/// Map a solver error to a case error under `key`.
pub fn dyn_err(ctx: &CaseContext, key: &str, e: DynError) -> CaseError {
    ctx.input_error(key, e.to_string())
}

pub fn output_err(ctx: &CaseContext, dir: &Path, e: output::OutputError) -> CaseError {
    CaseError::Output {
        file: ctx.file.clone(),
        dir: dir.to_path_buf(),
        reason: e.to_string(),
    }
}

/// Check the case's top-level `model` key.
pub fn check_model(ctx: &CaseContext, model: &str, expected: &str) -> Result<(), CaseError> {
    if model == expected {
        Ok(())
    } else {
        Err(ctx.input_error(
            "model",
            format!("this runner handles model = \"{expected}\", not \"{model}\""),
        ))
    }
}

/// Upper bound on the number of time steps of one run (guards against a Δt typo).
pub const MAX_STEPS: usize = 2_000_000;

/// Check the grid size.
pub fn check_grid_len(ctx: &CaseContext, n: usize) -> Result<(), CaseError> {
    if n > MAX_STEPS + 1 {
        Err(ctx.input_error(
            "load_steps",
            format!(
                "{} time steps requested; at most {MAX_STEPS} are allowed (check time_step)",
                n - 1
            ),
        ))
    } else {
        Ok(())
    }
}

/// `[curb]`: road curb of height R_h, giving the `"curb_force"` load value
/// `F_y = (Σ k) R_h` (seed eq. 6.5; Σ k over the listed spring elements in `frame2d`, over
/// all supports × count in `bounce_pitch`).
///
/// | key | unit | default | range |
/// |---|---|---|---|
/// | `height` | m | required | [−1, 1] (seed: 0.0853) |
/// | `elements` | element ids | required in `frame2d`, not allowed in `bounce_pitch` | spring_damper ids |
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CurbSpec {
    pub height: f64,
    pub elements: Option<Vec<usize>>,
}

/// Evaluate `[braking]` (if given) and make its pitch moment the derived input
/// `"pitch_moment"`.
pub fn derive_braking(
    ctx: &CaseContext,
    braking: Option<&super::vehicle::BrakingSpec>,
    derived: &mut Derived,
) -> Result<Option<super::vehicle::BrakingResult>, CaseError> {
    let Some(b) = braking else {
        return Ok(None);
    };
    let r = b.evaluate(ctx)?;
    derived.values.push(("pitch_moment".into(), r.pitch_moment));
    Ok(Some(r))
}

/// Build the load history of `[[load_steps]]`, naming the offending step by its array
/// index (`load_steps[i]`; the solver counts steps from 1).
pub fn load_history(
    ctx: &CaseContext,
    nchannels: usize,
    steps: Vec<LoadStep>,
) -> Result<LoadHistory, CaseError> {
    let history = LoadHistory::new(nchannels, steps).map_err(|e| match e {
        DynError::BadLoadStep { step, reason } => {
            ctx.input_error(format!("load_steps[{}]", step.saturating_sub(1)), reason)
        }
        other => dyn_err(ctx, "load_steps", other),
    })?;
    check_grid_len(ctx, history.grid().len())?;
    Ok(history)
}
