//! Schema pieces and result bookkeeping shared by the `frame2d` and `bounce_pitch` runners.

use crate::parse::{check_pos_max, check_range};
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

/// The largest load value accepted (force N, moment N m, displacement m): 1e12.
pub const MAX_LOAD: f64 = 1e12;

/// Named derived inputs available to [`LoadValue::Derived`].
#[derive(Clone, Debug, Default)]
pub struct Derived {
    pub values: Vec<(String, f64)>,
}

impl Derived {
    /// A load value as given, or the derived input it names; a number outside
    /// ±[`MAX_LOAD`] is an error naming `key`.
    pub fn resolve(&self, ctx: &CaseContext, key: &str, v: &LoadValue) -> Result<f64, CaseError> {
        match v {
            // a bound far beyond any vehicle load (N, N m, m) keeps the response finite
            // over any admitted time (1.8e308 N m overflowed the states to -inf)
            LoadValue::Number(x) => {
                crate::parse::check_range(ctx, key, *x, -MAX_LOAD, MAX_LOAD, "")?;
                Ok(*x)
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

/// Upper bound on the number of time steps of one run (guards against a Δt typo: the
/// run keeps a state per step, ~100 B per DOF and step).
pub const MAX_STEPS: usize = 2_000_000;

pub use crate::parse::MAX_FILES;

/// The number of time steps of `steps` (each load step is cut into
/// n = ⌈(t_end − t_prev)/Δt⌉ ≥ 1 equal substeps, as the time grid does), counted in
/// floating point without building the grid; with the index of the load step that
/// contributes most.
pub fn count_steps(steps: &[LoadStep]) -> (f64, usize) {
    let mut t0 = 0.0;
    let (mut total, mut worst, mut worst_n) = (0.0, 0, 0.0);
    for (i, s) in steps.iter().enumerate() {
        let n = ((s.end_time - t0) / s.time_step - 1e-9).ceil().max(1.0);
        if n > worst_n {
            (worst, worst_n) = (i, n);
        }
        total += n;
        t0 = s.end_time;
    }
    (total, worst)
}

/// Refuse more than [`MAX_STEPS`] time steps before anything is allocated, naming the
/// load step whose `time_step` (or `end_time`) makes the most.
pub fn check_step_budget(ctx: &CaseContext, steps: &[LoadStep]) -> Result<usize, CaseError> {
    let (total, worst) = count_steps(steps);
    if total.is_finite() && total <= MAX_STEPS as f64 {
        return Ok(total as usize);
    }
    let s = &steps[worst];
    Err(ctx.input_error(
        format!("load_steps[{worst}].time_step"),
        format!(
            "{total:.3e} time steps requested (this load step: end_time {} s, time_step {} s); \
             at most {MAX_STEPS} are allowed: raise time_step or shorten end_time",
            s.end_time, s.time_step
        ),
    ))
}

/// Refuse a case that would write more than [`MAX_FILES`] files; `key` is the input
/// that drives the count.
pub fn check_file_budget(
    ctx: &CaseContext,
    key: &str,
    files: f64,
    why: &str,
) -> Result<(), CaseError> {
    if files <= MAX_FILES as f64 {
        Ok(())
    } else {
        Err(ctx.input_error(
            key,
            format!("would write {files:.0} files ({why}); at most {MAX_FILES} per case"),
        ))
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
    // the history's own checks (increasing times, Δt > 0), then the step budget; the
    // time grid is built later, by the runner
    let history = LoadHistory::new(nchannels, steps).map_err(|e| match e {
        DynError::BadLoadStep { step, reason } => {
            ctx.input_error(format!("load_steps[{}]", step.saturating_sub(1)), reason)
        }
        other => dyn_err(ctx, "load_steps", other),
    })?;
    check_step_budget(ctx, history.steps())?;
    Ok(history)
}
