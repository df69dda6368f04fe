//! The `summary.json` of a `frame2d` case as typed structs, and the batch metrics taken
//! from the same fields.

use super::super::summary::*;
use super::analysis::{FrameResults, FrameSolution};
use super::lab::LabComparison;
use super::model::FrameModel;
use super::schema::{Frame2dCase, FrameTransientSpec, Method};
use crate::dynamics::common::InitialKind;
use dynamics::Newmark;
use serde::Serialize;

/// `summary.json` of a `frame2d` case.
#[derive(Clone, Debug, Serialize)]
pub struct FrameSummary {
    pub case: String,
    pub model: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    pub dofs: DofCount,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub braking: Option<NamedMap<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub derived_inputs: Option<NamedMap<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub transient: Option<TransientSummary>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub modal: Option<ModalSummary>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lab_reference: Option<LabComparison>,
    pub seconds_total: f64,
}

/// Number of DOFs, all and free (after constraints).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct DofCount {
    pub total: usize,
    pub free: usize,
}

/// `transient`: the settings as run and the statistics of each solution.
#[derive(Clone, Debug, Serialize)]
pub struct TransientSummary {
    pub method: Method,
    pub newmark: NewmarkSummary,
    pub initial: InitialKind,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub full: Option<RunSummary>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reduced: Option<RunSummary>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub guyan_vs_full: Option<GuyanVsFull>,
}

/// One transient solution: per-column statistics and the run time.
#[derive(Clone, Debug, Serialize)]
pub struct RunSummary {
    pub statistics: NamedMap<ColumnStats>,
    pub seconds: f64,
}

/// The Guyan-reduced solution against the full one.
#[derive(Clone, Debug, Serialize)]
pub struct GuyanVsFull {
    /// max |u_full − u_reduced| / max |u_full| over all free DOFs and steps.
    pub max_rel_displacement_difference: f64,
    /// max over time of |full − reduced| per output column.
    pub max_abs_difference_per_output: NamedMap<f64>,
}

/// `modal`: undamped frequencies and mass-normalised shapes, damped modes.
#[derive(Clone, Debug, Serialize)]
pub struct ModalSummary {
    pub frequencies_hz: Vec<f64>,
    pub mode_shapes_mass_normalised: Vec<Vec<NodeShape>>,
    pub damped_modes: Vec<DampedModeSummary>,
    pub damped_basis: String,
    pub overdamped_real_roots: Vec<f64>,
    pub seconds: f64,
}

/// A mode shape's values at one node.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct NodeShape {
    pub node: usize,
    #[serde(rename = "UX")]
    pub ux: f64,
    #[serde(rename = "UY")]
    pub uy: f64,
    #[serde(rename = "ROTZ")]
    pub rotz: f64,
}

/// Assemble the summary of a finished case (`nm`: the Newmark parameters of
/// `[transient]`, if any).
pub fn frame_summary(
    case: &Frame2dCase,
    model: &FrameModel,
    res: &FrameResults,
    nm: Option<Newmark>,
    seconds_total: f64,
) -> FrameSummary {
    FrameSummary {
        case: case.name.clone(),
        model: "frame2d",
        description: case.description.clone(),
        dofs: DofCount {
            total: model.frame.ndof(),
            free: model.frame.dofmap().nfree(),
        },
        braking: braking_summary(model.braking.as_ref()),
        derived_inputs: derived_summary(&model.derived),
        transient: case
            .transient
            .as_ref()
            .zip(nm)
            .map(|(t, nm)| transient_summary(t, nm, model, res)),
        modal: case.modal.as_ref().map(|_| modal_summary(model, res)),
        lab_reference: res.lab.clone(),
        seconds_total,
    }
}

fn transient_summary(
    t: &FrameTransientSpec,
    nm: Newmark,
    model: &FrameModel,
    res: &FrameResults,
) -> TransientSummary {
    let step_ends: Vec<f64> = model
        .history
        .as_ref()
        .map(|h| h.steps().iter().map(|s| s.end_time).collect())
        .unwrap_or_default();
    let run = |s: &FrameSolution| RunSummary {
        statistics: s.history.statistics(&step_ends),
        seconds: s.seconds,
    };
    let guyan_vs_full = match (&res.full, &res.reduced, res.guyan_rel_diff) {
        (Some(f), Some(r), Some(rel)) => Some(GuyanVsFull {
            max_rel_displacement_difference: rel,
            max_abs_difference_per_output: NamedMap(f.history.max_difference(&r.history).0),
        }),
        _ => None,
    };
    TransientSummary {
        method: t.method,
        newmark: nm.into(),
        initial: t.initial,
        full: res.full.as_ref().map(run),
        reduced: res.reduced.as_ref().map(run),
        guyan_vs_full,
    }
}

fn modal_summary(model: &FrameModel, res: &FrameResults) -> ModalSummary {
    let shapes = res
        .shapes
        .iter()
        .map(|s| {
            let nodes = model.frame.nodes().iter().enumerate();
            nodes
                .map(|(i, n)| NodeShape {
                    node: n.id,
                    ux: s[3 * i],
                    uy: s[3 * i + 1],
                    rotz: s[3 * i + 2],
                })
                .collect()
        })
        .collect();
    ModalSummary {
        frequencies_hz: res.frequencies_hz.clone(),
        mode_shapes_mass_normalised: shapes,
        damped_modes: damped_summary(&res.damped),
        damped_basis: res.damped_basis.clone(),
        overdamped_real_roots: res.overdamped_roots.clone(),
        seconds: res.modal_seconds,
    }
}

/// The batch metrics (`summary.csv`): the first two frequencies and damping ratios, the
/// signed peaks of the first two output columns, the Guyan and lab differences.
pub fn frame_metrics(res: &FrameResults) -> Vec<(String, f64)> {
    let mut metrics = Vec::new();
    for (j, f) in res.frequencies_hz.iter().take(2).enumerate() {
        metrics.push((format!("mode{}_hz", j + 1), *f));
    }
    for (j, d) in res.damped.iter().take(2).enumerate() {
        metrics.push((format!("zeta{}", j + 1), d.1));
    }
    if let Some(p) = res.full.as_ref().or(res.reduced.as_ref()) {
        for (j, name) in p.history.names.iter().enumerate().skip(1).take(2) {
            metrics.push((format!("{name}_peak"), p.history.peak(j)));
        }
    }
    if let Some(d) = res.guyan_rel_diff {
        metrics.push(("guyan_vs_full_rel".into(), d));
    }
    if let Some(l) = &res.lab {
        metrics.push(("fe_vs_lab_rel".into(), l.fe_vs_lab_rel_diff));
    }
    metrics
}

#[cfg(test)]
mod tests {
    use super::super::{analyse_frame, build_frame_model, parse_frame2d};
    use super::*;
    use crate::CaseContext;

    /// A NaN in a frame summary (a frequency, the Guyan difference) is refused by the JSON
    /// writer, which names its location.
    #[test]
    fn nan_in_frame_summary_is_refused() {
        let tmp = tempfile::tempdir().unwrap();
        let ctx = CaseContext {
            file: "nan.toml".into(),
            out_dir: tmp.path().join("nan"),
        };
        let doc: toml::Table = "name = 'nan'\nmodel = 'frame2d'\n\
            nodes = [{ id = 1, x = 0.0, y = 0.0 }, { id = 2, x = 0.0, y = 1.0 }]\n\
            elements = [\n\
              { id = 1, type = 'spring_damper', nodes = [1, 2], action = 'UY', stiffness = 100.0, damping = 1.0 },\n\
              { id = 2, type = 'mass', node = 2, mass = 1.0 },\n]\n\
            constraints = [{ node = 1, dofs = ['ALL'] }, { node = 2, dofs = ['UX', 'ROTZ'] }]\n\
            [[load_steps]]\nend_time = 0.1\ntime_step = 0.01\nloads = [{ node = 2, dof = 'UY', value = 1.0 }]\n\
            [transient]\nmethod = 'both'\nmasters = [{ node = 2, dof = 'UY' }]\nframe_every = 0\n\
            [modal]\nmodes = 1\n"
            .parse()
            .unwrap();
        let case = parse_frame2d(&ctx, doc).unwrap();
        let model = build_frame_model(&ctx, &case).unwrap();
        let mut res = analyse_frame(&ctx, &case, &model).unwrap();
        let nm = Some(Newmark::average_acceleration());
        let path = tmp.path().join("summary.json");
        output::write_json(&path, &frame_summary(&case, &model, &res, nm, 0.0)).unwrap();

        res.guyan_rel_diff = Some(f64::NAN);
        let msg = output::write_json(&path, &frame_summary(&case, &model, &res, nm, 0.0))
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("transient.guyan_vs_full.max_rel_displacement_difference"),
            "{msg}"
        );
        res.guyan_rel_diff = Some(0.0);
        res.frequencies_hz[0] = f64::NAN;
        let msg = output::write_json(&path, &frame_summary(&case, &model, &res, nm, 0.0))
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("modal.frequencies_hz[0]") && msg.contains("NaN"),
            "{msg}"
        );
    }
}
