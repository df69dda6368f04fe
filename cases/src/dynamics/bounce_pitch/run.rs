//! Running a `bounce_pitch` case end to end: `history.csv`, the typed `summary.json`
//! ([`BpSummary`]) and the batch metrics.

use super::super::common::*;
use super::super::summary::*;
use super::analysis::{analyse_bp, BpResults};
use super::model::{build_bp_model, BpModel};
use super::schema::{parse_bounce_pitch, BouncePitchCase};
use crate::{CaseContext, CaseError, CaseOutcome};
use dynamics::Newmark;
use serde::Serialize;

/// `summary.json` of a `bounce_pitch` case.
#[derive(Clone, Debug, Serialize)]
pub struct BpSummary {
    pub case: String,
    pub model: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub braking: Option<NamedMap<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub derived_inputs: Option<NamedMap<f64>>,
    pub transient: BpTransientSummary,
    pub modal: BpModalSummary,
}

/// `transient`: settings as run, per-column statistics, static responses, run time.
#[derive(Clone, Debug, Serialize)]
pub struct BpTransientSummary {
    pub newmark: NewmarkSummary,
    pub initial: InitialKind,
    pub statistics: NamedMap<ColumnStats>,
    pub static_response_at_load_step_ends: Vec<StaticResponse>,
    pub seconds: f64,
}

/// The static (y, θ) = K⁻¹ f for the inputs at a load step's end time.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct StaticResponse {
    pub time: f64,
    pub y: f64,
    pub theta: f64,
}

/// `modal`: undamped frequencies, mass-normalised (y, θ) shapes, damped modes.
#[derive(Clone, Debug, Serialize)]
pub struct BpModalSummary {
    pub frequencies_hz: Vec<f64>,
    pub mode_shapes_mass_normalised_y_theta: Vec<[f64; 2]>,
    pub damped_modes: Vec<DampedModeSummary>,
    pub overdamped_real_roots: Vec<f64>,
}

/// Run a `bounce_pitch` case from its parsed document: writes `history.csv` and
/// `summary.json` into a staged directory that replaces `ctx.out_dir` when complete.
pub fn run_bounce_pitch(ctx: &CaseContext, doc: toml::Table) -> Result<CaseOutcome, CaseError> {
    let trace = crate::trace::Trace::of(&doc);
    run_bounce_pitch_traced(ctx, doc, &trace)
}

/// [`run_bounce_pitch`] recording `trace` beside the results (`case.toml`, the `brakefe`
/// and `study` blocks of `summary.json`).
pub fn run_bounce_pitch_traced(
    ctx: &CaseContext,
    doc: toml::Table,
    trace: &crate::trace::Trace,
) -> Result<CaseOutcome, CaseError> {
    let case = parse_bounce_pitch(ctx, doc)?;
    let model = build_bp_model(ctx, &case)?;
    let res = analyse_bp(ctx, &case, &model)?;
    let t = case.transient.clone().unwrap_or_default();
    let nm = newmark_from(ctx, t.integrator, t.amplitude_decay, t.gamma, t.beta)?;
    let oe = |e| output_err(ctx, &ctx.out_dir, e);
    let staged = output::StagedDir::new(&ctx.out_dir).map_err(oe)?;
    let dir = staged.path();
    output::write_csv(
        &dir.join("history.csv"),
        &res.history.names,
        &res.history.rows,
    )
    .map_err(oe)?;
    let summary = bp_summary(&case, &model, &res, nm);
    // with gravity the support forces are the tyre normal reactions
    let reactions: Vec<String> = match case.gravity > 0.0 {
        true => case
            .supports
            .iter()
            .flat_map(|s| {
                [
                    format!("{}_force", s.name),
                    format!("{}_force_rigid", s.name),
                ]
            })
            .collect(),
        false => Vec::new(),
    };
    let warnings = lift_offs(&res.history, &reactions);
    let traced = WithWarnings {
        summary: &summary,
        warnings: &warnings,
    };
    crate::trace::write_traced(dir, &traced, trace).map_err(oe)?;
    let out_dir = staged.commit().map_err(oe)?;
    Ok(CaseOutcome {
        name: case.name,
        model: "bounce_pitch".into(),
        out_dir,
        metrics: bp_metrics(&res),
        warnings: warnings
            .iter()
            .map(|w| format!("{}: {}", w.kind, w.message))
            .collect(),
    })
}

/// Assemble the summary of a finished case (`nm`: the Newmark parameters as run).
pub fn bp_summary(
    case: &BouncePitchCase,
    model: &BpModel,
    res: &BpResults,
    nm: Newmark,
) -> BpSummary {
    let step_ends: Vec<f64> = model.history.steps().iter().map(|s| s.end_time).collect();
    let initial = case
        .transient
        .as_ref()
        .map(|t| t.initial)
        .unwrap_or_default();
    let static_response = res
        .static_at_step_ends
        .iter()
        .map(|&(time, y, theta)| StaticResponse { time, y, theta })
        .collect();
    BpSummary {
        case: case.name.clone(),
        model: "bounce_pitch",
        description: case.description.clone(),
        braking: braking_summary(model.braking.as_ref()),
        derived_inputs: derived_summary(&model.derived),
        transient: BpTransientSummary {
            newmark: nm.into(),
            initial,
            statistics: res.history.statistics(&step_ends),
            static_response_at_load_step_ends: static_response,
            seconds: res.seconds,
        },
        modal: BpModalSummary {
            frequencies_hz: res.frequencies_hz.clone(),
            mode_shapes_mass_normalised_y_theta: res.shapes.clone(),
            damped_modes: damped_summary(&res.damped),
            overdamped_real_roots: res.overdamped_roots.clone(),
        },
    }
}

/// The batch metrics (`summary.csv`): frequencies, damping ratios, signed peaks of y, θ.
pub fn bp_metrics(res: &BpResults) -> Vec<(String, f64)> {
    let mut metrics = Vec::new();
    for (j, f) in res.frequencies_hz.iter().enumerate() {
        metrics.push((format!("mode{}_hz", j + 1), *f));
    }
    for (j, d) in res.damped.iter().enumerate() {
        metrics.push((format!("zeta{}", j + 1), d.1));
    }
    for (j, name) in [(1, "y"), (2, "theta")] {
        metrics.push((format!("{name}_peak"), res.history.peak(j)));
    }
    metrics
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A NaN anywhere in a dynamics summary reaches the JSON writer as an f64 (not as an
    /// already-converted `null`), which refuses it and names where it is.
    #[test]
    fn nan_in_summary_is_refused() {
        let tmp = tempfile::tempdir().unwrap();
        let ctx = CaseContext {
            file: "nan.toml".into(),
            out_dir: tmp.path().join("nan"),
        };
        let doc: toml::Table = "name = 'nan'\nmodel = 'bounce_pitch'\n\
            [body]\nmass = 100.0\ninertia = 50.0\n\
            [[supports]]\nname = 'front'\nx = -1.0\nstiffness = 1000.0\n\
            [[supports]]\nname = 'rear'\nx = 1.0\nstiffness = 1000.0\n\
            [[load_steps]]\nend_time = 0.1\ntime_step = 0.01\npitch_moment = 10.0\n"
            .parse()
            .unwrap();
        let case = parse_bounce_pitch(&ctx, doc).unwrap();
        let model = build_bp_model(&ctx, &case).unwrap();
        let mut res = analyse_bp(&ctx, &case, &model).unwrap();
        let path = tmp.path().join("summary.json");
        let good = bp_summary(&case, &model, &res, Newmark::average_acceleration());
        output::write_json(&path, &good).unwrap();

        res.frequencies_hz[1] = f64::NAN;
        let bad = bp_summary(&case, &model, &res, Newmark::average_acceleration());
        let msg = output::write_json(&path, &bad).unwrap_err().to_string();
        assert!(msg.contains("modal.frequencies_hz[1]"), "{msg}");
        assert!(msg.to_lowercase().contains("nan"), "{msg}");

        res.frequencies_hz[1] = 1.0;
        res.history.rows[3][1] = f64::INFINITY;
        let bad = bp_summary(&case, &model, &res, Newmark::average_acceleration());
        let msg = output::write_json(&path, &bad).unwrap_err().to_string();
        assert!(msg.contains("transient.statistics.y.max"), "{msg}");
    }
}
