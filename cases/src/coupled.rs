//! One-way thermo-mechanical coupling: after the thermal transient, a static elastic
//! solve at each requested time with that time's temperature field (stiffness factorised
//! once, one solve per time; SPEC §5, issue 3).

use crate::stress::StressPlan;
use crate::thermal::{nearest_step, ThermalResult, ThermalSetup};
use crate::write::ExtraFields;
use crate::{CaseContext, CaseError};
use serde_json::{json, Value};
use std::time::Instant;

/// Everything the writers need from the stress pass.
pub struct StressOutputs {
    /// Point data per index of `ThermalResult::fields`.
    pub extra: Vec<(usize, ExtraFields)>,
    /// Probe stress columns for history.csv, and their values at the solved steps.
    pub columns: Vec<String>,
    pub rows: Vec<(usize, Vec<f64>)>,
    pub summary: Value,
    pub metrics: Vec<(String, f64)>,
}

/// Validate the `[stress]` table and factorise the stiffness, before the thermal run
/// (so bad input fails before any work). `None` when stress is disabled.
pub fn prepare(
    ctx: &CaseContext,
    s: &ThermalSetup,
) -> Result<Option<(StressPlan, f64)>, CaseError> {
    if !s.stress.enabled {
        return Ok(None);
    }
    let clock = Instant::now();
    let plan = crate::stress::prepare(
        ctx,
        &s.stress,
        &s.mesh,
        s.geometry,
        &s.disc,
        s.initial_temperature,
    )?;
    Ok(Some((plan, clock.elapsed().as_secs_f64())))
}

/// Solve the stress problem at the requested times; adds the fields of stress times
/// that are not output times (e.g. "peak") to `result.fields`.
pub fn stress_pass(
    ctx: &CaseContext,
    s: &ThermalSetup,
    result: &mut ThermalResult,
    prepared: &mut (StressPlan, f64),
) -> Result<StressOutputs, CaseError> {
    let (plan, setup_seconds) = prepared;
    let clock = Instant::now();
    let output_times: Vec<f64> = result.fields.iter().map(|f| f.1).collect();
    let stop = s.load.summary.stop_time.min(s.end_time);
    let times = plan.resolve_times(ctx, &output_times, result.max_time, stop)?;
    let mut steps: Vec<usize> = times
        .iter()
        .map(|&t| {
            if (t - result.max_time).abs() <= 1e-12 * t.abs().max(1.0) {
                result.peak_step
            } else {
                nearest_step(t, result.dt, s.steps)
            }
        })
        .collect();
    steps.sort_unstable();
    steps.dedup();
    for &step in &steps {
        if !result.fields.iter().any(|f| f.0 == step) {
            if step != result.peak_step {
                return Err(CaseError::Analysis {
                    file: ctx.file.clone(),
                    reason: format!("internal: no temperature field kept for step {step}"),
                });
            }
            let at = result.fields.partition_point(|f| f.0 < step);
            result.fields.insert(
                at,
                (step, step as f64 * result.dt, result.peak_field.clone()),
            );
        }
    }
    let mut extra = Vec::new();
    let mut rows = Vec::new();
    let mut columns = Vec::new();
    let mut per_time = Vec::new();
    let (mut vm_max, mut vm_time, mut vm_node) = (f64::NEG_INFINITY, 0.0, 0);
    let mut el_max = (f64::NEG_INFINITY, 0.0, Value::Null);
    for &step in &steps {
        let k = result
            .fields
            .iter()
            .position(|f| f.0 == step)
            .expect("field kept above");
        let (_, time, temp) = &result.fields[k];
        let field = plan.solve(temp)?;
        let (node, vm) = field.von_mises.iter().copied().enumerate().fold(
            (0, f64::NEG_INFINITY),
            |a, (i, v)| if v > a.1 { (i, v) } else { a },
        );
        if vm > vm_max {
            (vm_max, vm_time, vm_node) = (vm, *time, node);
        }
        let em = crate::stress::max_von_mises_json(&field, *time);
        if field.max_element_von_mises.value > el_max.0 {
            el_max = (field.max_element_von_mises.value, *time, em.clone());
        }
        per_time.push(json!({
            "time": time,
            "max_von_mises": { "value": vm, "location": (s.location)(&s.mesh.coords[node]) },
            "max_element_von_mises": em,
            "max_displacement": field.displacement.iter().map(|u| (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt()).fold(0.0, f64::max),
            "reaction_sum": field.reaction_sum,
        }));
        let mut row = Vec::new();
        let mut names = Vec::new();
        for p in &s.probes {
            for (n, v) in plan.probe_columns(&field, &p.weights) {
                names.push(format!("{}_{n}", p.name));
                row.push(v);
            }
        }
        columns = names;
        rows.push((step, row));
        extra.push((k, crate::stress::extra_fields(&field)));
    }
    let solve_seconds = clock.elapsed().as_secs_f64();
    let summary = json!({
        "idealisation": format!("{:?}", plan.idealisation),
        "reference_temperature": plan.reference_temperature,
        "constraints": plan.constraint_summary,
        "times": per_time,
        "max_von_mises": { "value": vm_max, "time": vm_time, "location": (s.location)(&s.mesh.coords[vm_node]) },
        "max_element_von_mises": el_max.2,
        "timing": { "setup": *setup_seconds, "solves": solve_seconds },
    });
    let metrics = vec![
        ("max_von_mises".into(), vm_max),
        ("max_von_mises_time".into(), vm_time),
    ];
    Ok(StressOutputs {
        extra,
        columns,
        rows,
        summary,
        metrics,
    })
}
