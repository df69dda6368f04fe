//! Running a `frame2d` case end to end and writing its results: `history.csv`
//! (+ `history_reduced.csv`), `summary.json`, the VTK series and mode shapes, metrics.

use super::super::common::*;
use super::analysis::analyse_frame;
use super::model::build_frame_model;
use super::schema::parse_frame2d;
use super::vtk::write_frame_vtu;
use crate::{CaseContext, CaseError, CaseOutcome};
use serde_json::{json, Value};
use std::time::Instant;

/// Run a `frame2d` case: parse, analyse, write `history.csv` (+ `history_reduced.csv`),
/// `summary.json`, `frame.pvd` + `frame_NNNN.vtu`, `mode_N.vtu`.
pub fn run_frame2d(ctx: &CaseContext, text: &str) -> Result<CaseOutcome, CaseError> {
    let start = Instant::now();
    let case = parse_frame2d(ctx, text)?;
    let model = build_frame_model(ctx, &case)?;
    let res = analyse_frame(ctx, &case, &model)?;

    let staged =
        output::StagedDir::new(&ctx.out_dir).map_err(|e| output_err(ctx, &ctx.out_dir, e))?;
    let dir = staged.path().to_path_buf();
    let oe = |e| output_err(ctx, &ctx.out_dir, e);
    let step_ends: Vec<f64> = model
        .history
        .as_ref()
        .map(|h| h.steps().iter().map(|s| s.end_time).collect())
        .unwrap_or_default();
    let primary = res.full.as_ref().or(res.reduced.as_ref());
    if let Some(p) = primary {
        output::write_csv(&dir.join("history.csv"), &p.history.names, &p.history.rows)
            .map_err(oe)?;
        let every = case.transient.as_ref().map_or(0, |t| t.frame_every);
        if every > 0 {
            let mut entries = Vec::new();
            for (k, u) in p.displacements.iter().enumerate().step_by(every) {
                let file = format!("frame_{:04}.vtu", entries.len());
                write_frame_vtu(
                    &dir.join(&file),
                    &model.frame,
                    &model.frame.dofmap().expand_vec(u),
                )
                .map_err(oe)?;
                entries.push((p.history.rows[k][0], file));
            }
            output::write_pvd(&dir.join("frame.pvd"), &entries).map_err(oe)?;
        }
    }
    if let (Some(_), Some(r)) = (&res.full, &res.reduced) {
        output::write_csv(
            &dir.join("history_reduced.csv"),
            &r.history.names,
            &r.history.rows,
        )
        .map_err(oe)?;
    }
    for (j, s) in res.shapes.iter().enumerate() {
        write_frame_vtu(&dir.join(format!("mode_{}.vtu", j + 1)), &model.frame, s).map_err(oe)?;
    }

    let mut summary = serde_json::Map::new();
    summary.insert("case".into(), json!(case.name));
    summary.insert("model".into(), json!("frame2d"));
    if let Some(d) = &case.description {
        summary.insert("description".into(), json!(d));
    }
    summary.insert(
        "dofs".into(),
        json!({"total": model.frame.ndof(), "free": model.frame.dofmap().nfree()}),
    );
    crate::dynamics::common::insert_derived_inputs(
        &mut summary,
        model.braking.as_ref(),
        &model.derived,
    );
    if let Some(t) = &case.transient {
        let nm = newmark_from(ctx, t.integrator, t.amplitude_decay, t.gamma, t.beta)?;
        let mut tr = serde_json::Map::new();
        tr.insert(
            "method".into(),
            json!(format!("{:?}", t.method).to_lowercase()),
        );
        tr.insert(
            "newmark".into(),
            json!({"gamma": nm.gamma, "beta": nm.beta}),
        );
        tr.insert(
            "initial".into(),
            json!(format!("{:?}", t.initial).to_lowercase()),
        );
        if let Some(f) = &res.full {
            tr.insert(
                "full".into(),
                json!({"statistics": f.history.statistics(&step_ends), "seconds": f.seconds}),
            );
        }
        if let Some(r) = &res.reduced {
            tr.insert(
                "reduced".into(),
                json!({"statistics": r.history.statistics(&step_ends), "seconds": r.seconds}),
            );
        }
        if let (Some(f), Some(r)) = (&res.full, &res.reduced) {
            let (per, _) = f.history.max_difference(&r.history);
            tr.insert(
                "guyan_vs_full".into(),
                json!({
                    "max_rel_displacement_difference": res.guyan_rel_diff,
                    "max_abs_difference_per_output": Value::Object(per.into_iter().map(|(k, v)| (k, json!(v))).collect()),
                }),
            );
        }
        summary.insert("transient".into(), Value::Object(tr));
    }
    if case.modal.is_some() {
        let shapes: Vec<Value> = res
            .shapes
            .iter()
            .map(|s| {
                Value::Array(
                    model.frame.nodes().iter().enumerate().map(|(i, n)| json!({"node": n.id, "UX": s[3 * i], "UY": s[3 * i + 1], "ROTZ": s[3 * i + 2]})).collect(),
                )
            })
            .collect();
        summary.insert(
            "modal".into(),
            json!({
                "frequencies_hz": res.frequencies_hz,
                "mode_shapes_mass_normalised": shapes,
                "damped_modes": res.damped.iter().map(|(f, z, fd)| json!({"natural_hz": f, "damping_ratio": z, "damped_hz": fd})).collect::<Vec<_>>(),
                "damped_basis": res.damped_basis,
                "overdamped_real_roots": res.overdamped_roots,
                "seconds": res.modal_seconds,
            }),
        );
    }
    if let Some(l) = &res.lab {
        summary.insert("lab_reference".into(), l.clone());
    }
    summary.insert("seconds_total".into(), json!(start.elapsed().as_secs_f64()));
    output::write_json(&dir.join("summary.json"), &Value::Object(summary)).map_err(oe)?;
    let out_dir = staged
        .commit()
        .map_err(|e| output_err(ctx, &ctx.out_dir, e))?;

    let mut metrics = Vec::new();
    for (j, f) in res.frequencies_hz.iter().take(2).enumerate() {
        metrics.push((format!("mode{}_hz", j + 1), *f));
    }
    for (j, d) in res.damped.iter().take(2).enumerate() {
        metrics.push((format!("zeta{}", j + 1), d.1));
    }
    if let Some(p) = primary {
        for (j, name) in p.history.names.iter().enumerate().skip(1).take(2) {
            let peak = p
                .history
                .column(j)
                .fold(0.0_f64, |a, b| if b.abs() > a.abs() { b } else { a });
            metrics.push((format!("{name}_peak"), peak));
        }
    }
    if let Some(d) = res.guyan_rel_diff {
        metrics.push(("guyan_vs_full_rel".into(), d));
    }
    if let Some(l) = &res.lab {
        metrics.push((
            "fe_vs_lab_rel".into(),
            l["fe_vs_lab_rel_diff"].as_f64().unwrap_or(f64::NAN),
        ));
    }
    Ok(CaseOutcome {
        name: case.name,
        model: "frame2d".into(),
        out_dir,
        metrics,
    })
}
