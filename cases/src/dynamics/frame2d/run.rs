//! Running a `frame2d` case end to end and writing its results: `history.csv`
//! (+ `history_reduced.csv`), `summary.json`, the VTK series and mode shapes, metrics.

use super::super::common::*;
use super::analysis::{analyse_frame, FrameResults};
use super::model::{build_frame_model, FrameModel};
use super::schema::{parse_frame2d, Frame2dCase};
use super::summary::{frame_metrics, frame_summary};
use super::vtk::{write_frame_series, write_mode_series};
use crate::{CaseContext, CaseError, CaseOutcome};
use std::path::Path;
use std::time::Instant;

/// Run a `frame2d` case from its parsed document: analyse, write `history.csv`
/// (+ `history_reduced.csv`), `summary.json`, `frame.pvd` + `frame_NNNN.vtu`, `modes.pvd` +
/// `mode_N.vtu` into a staged directory that replaces `ctx.out_dir` when complete.
pub fn run_frame2d(ctx: &CaseContext, doc: toml::Table) -> Result<CaseOutcome, CaseError> {
    let trace = crate::trace::Trace::of(&doc);
    run_frame2d_traced(ctx, doc, &trace)
}

/// [`run_frame2d`] recording `trace` beside the results (`case.toml`, the `brakefe` and
/// `study` blocks of `summary.json`).
pub fn run_frame2d_traced(
    ctx: &CaseContext,
    doc: toml::Table,
    trace: &crate::trace::Trace,
) -> Result<CaseOutcome, CaseError> {
    let start = Instant::now();
    let case = parse_frame2d(ctx, doc)?;
    let model = build_frame_model(ctx, &case)?;
    let res = analyse_frame(ctx, &case, &model)?;
    let nm = match &case.transient {
        Some(t) => Some(newmark_from(
            ctx,
            t.integrator,
            t.amplitude_decay,
            t.gamma,
            t.beta,
        )?),
        None => None,
    };

    let oe = |e| output_err(ctx, &ctx.out_dir, e);
    let staged = output::StagedDir::new(&ctx.out_dir).map_err(oe)?;
    write_fields(staged.path(), &case, &model, &res).map_err(oe)?;
    let summary = frame_summary(&case, &model, &res, nm, start.elapsed().as_secs_f64());
    let warnings = frame_lift_offs(&case, &res);
    let traced = crate::dynamics::summary::WithWarnings {
        summary: &summary,
        warnings: &warnings,
    };
    crate::trace::write_traced(staged.path(), &traced, trace).map_err(oe)?;
    let out_dir = staged.commit().map_err(oe)?;
    Ok(CaseOutcome {
        name: case.name,
        model: "frame2d".into(),
        out_dir,
        metrics: frame_metrics(&res),
        warnings: warnings
            .iter()
            .map(|w| format!("{}: {}", w.kind, w.message))
            .collect(),
    })
}

/// Tyre lift-off of a frame: the vertical (`UY`) support reactions are the tyre normal
/// reactions; see [`crate::dynamics::summary::lift_offs`] (on the full model's history,
/// else the reduced one's).
fn frame_lift_offs(
    case: &Frame2dCase,
    res: &FrameResults,
) -> Vec<crate::dynamics::summary::DynWarning> {
    use super::schema::OutputSpec;
    let Some(p) = res.full.as_ref().or(res.reduced.as_ref()) else {
        return Vec::new();
    };
    let columns: Vec<String> = case
        .outputs
        .iter()
        .filter_map(|o| match o {
            OutputSpec::Reaction(r) if r.dof == "UY" && r.scale > 0.0 => Some(r.name.clone()),
            _ => None,
        })
        .collect();
    crate::dynamics::summary::lift_offs(&p.history, &columns)
}

/// The histories, the displacement series (every `frame_every`-th step, `frame.pvd`) and
/// the mode shapes (`modes.pvd`, the time of mode N is N) of a finished case, into `dir`.
fn write_fields(
    dir: &Path,
    case: &Frame2dCase,
    model: &FrameModel,
    res: &FrameResults,
) -> Result<(), output::OutputError> {
    let primary = res.full.as_ref().or(res.reduced.as_ref());
    if let Some(p) = primary {
        output::write_csv(&dir.join("history.csv"), &p.history.names, &p.history.rows)?;
        let every = case.transient.as_ref().map_or(0, |t| t.frame_every);
        if every > 0 && !p.displacements.is_empty() {
            let states: Vec<(f64, dynamics::Vector)> = p
                .displacements
                .iter()
                .zip(&p.history.rows)
                .step_by(every)
                .map(|(u, row)| (row[0], model.frame.dofmap().expand_vec(u)))
                .collect();
            write_frame_series(&dir.join("frame.pvd"), &model.frame, &states)?;
        }
    }
    if let (Some(_), Some(r)) = (&res.full, &res.reduced) {
        output::write_csv(
            &dir.join("history_reduced.csv"),
            &r.history.names,
            &r.history.rows,
        )?;
    }
    if !res.shapes.is_empty() {
        write_mode_series(
            &dir.join("modes.pvd"),
            &model.frame,
            &res.frequencies_hz,
            &res.shapes,
        )?;
    }
    Ok(())
}
