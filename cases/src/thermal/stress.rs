//! One-way thermo-mechanical coupling after the transient: a static elastic solve
//! K u = f_th(T(t)) at each requested time with that time's temperature field (stiffness
//! factorised once in [`prepare`], one solve per time; the glue is [`super::elastic`]).

use super::analysis::ThermalResult;
use super::elastic::{extra_fields, ElementMaximum, ExtraFields, StressPlan};
use super::model::{Location, ThermalSetup};
use crate::progress::{self, Progress};
use crate::{CaseContext, CaseError};
use serde::Serialize;
use solver::elastic::{Idealisation, StressField};
use std::time::Instant;

/// One stress solve in `summary.json` (`stress.times[i]`).
#[derive(Clone, Debug, Serialize)]
pub struct StressAtTime {
    pub time: f64,
    pub max_von_mises: NodalMaximum,
    pub max_element_von_mises: ElementMaximum,
    /// max over nodes of |u|, m
    pub max_displacement: f64,
    pub reaction_sum: [f64; 3],
}

/// The largest nodal (averaged) von Mises stress and where it is.
#[derive(Clone, Debug, Serialize)]
pub struct NodalMaximum {
    pub value: f64,
    pub location: Location,
}

/// The overall largest nodal von Mises stress, with its time.
#[derive(Clone, Debug, Serialize)]
pub struct TimedMaximum {
    pub value: f64,
    pub time: f64,
    pub location: Location,
}

/// Wall times of the stress pass, s.
#[derive(Clone, Debug, Serialize)]
pub struct StressTiming {
    pub setup: f64,
    pub solves: f64,
}

/// `summary.json` `stress`.
#[derive(Clone, Debug, Serialize)]
pub struct StressSummary {
    pub idealisation: String,
    pub reference_temperature: f64,
    pub constraints: Vec<String>,
    pub times: Vec<StressAtTime>,
    pub max_von_mises: TimedMaximum,
    pub max_element_von_mises: Option<ElementMaximum>,
    pub timing: StressTiming,
    /// The solver of K u = f (`stress.linear`): "cholesky" or "pcg-two-level".
    pub linear_solver: &'static str,
    /// Multigrid CG: the mean iterations per solve.
    pub iterations_per_solve: Option<f64>,
}

/// Everything the writers need from the stress pass.
pub struct StressOutputs {
    /// Point data per index of `ThermalResult::fields`.
    pub extra: Vec<(usize, ExtraFields)>,
    /// Probe stress columns for `stress_history.csv`, and their values at each solved
    /// step (in time order).
    pub columns: Vec<String>,
    pub rows: Vec<(usize, Vec<f64>)>,
    pub summary: StressSummary,
}

/// A factorised stress analysis and the seconds its setup took.
pub struct Prepared {
    plan: StressPlan,
    setup_seconds: f64,
}

/// Validate the `[stress]` table and factorise the stiffness, before the thermal run
/// (so bad input fails before any work). `None` when stress is disabled.
pub fn prepare(ctx: &CaseContext, s: &ThermalSetup) -> Result<Option<Prepared>, CaseError> {
    let i = &s.inputs;
    if !i.stress.enabled {
        return Ok(None);
    }
    let clock = Instant::now();
    let plan = super::elastic::prepare_cells(
        ctx,
        &i.stress,
        &s.mesh,
        s.geometry,
        &i.disc,
        s.cell_materials.as_ref(),
        i.initial_temperature,
    )?;
    Ok(Some(Prepared {
        plan,
        setup_seconds: clock.elapsed().as_secs_f64(),
    }))
}

/// The distinct steps to solve at; adds the fields of stress times that are not output
/// times (e.g. "peak") to `result.fields`.
fn solve_steps(
    ctx: &CaseContext,
    s: &ThermalSetup,
    result: &mut ThermalResult,
    plan: &StressPlan,
) -> Result<Vec<usize>, CaseError> {
    let output_times: Vec<f64> = result.fields.iter().map(|f| f.1).collect();
    let stop = s.inputs.load.summary.stop_time.min(s.inputs.end_time);
    let times = plan.resolve_times(ctx, &output_times, result.max_time, stop, s.inputs.end_time)?;
    let mut steps: Vec<usize> = times
        .iter()
        .map(|&t| {
            if (t - result.max_time).abs() <= 1e-12 * t.abs().max(1.0) {
                result.peak_step
            } else {
                s.inputs.nearest_step(t)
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
                (step, s.inputs.step_time(step), result.peak_field.clone()),
            );
        }
    }
    Ok(steps)
}

/// The summary row of one solve.
fn at_time(s: &ThermalSetup, field: &StressField, time: f64) -> StressAtTime {
    let (node, vm) =
        field
            .von_mises
            .iter()
            .copied()
            .enumerate()
            .fold(
                (0, f64::NEG_INFINITY),
                |a, (i, v)| if v > a.1 { (i, v) } else { a },
            );
    StressAtTime {
        time,
        max_von_mises: NodalMaximum {
            value: vm,
            location: s.location(&s.mesh.coords[node]),
        },
        max_element_von_mises: ElementMaximum::of(field, time),
        max_displacement: field
            .displacement
            .iter()
            .map(|u| (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt())
            .fold(0.0, f64::max),
        reaction_sum: field.reaction_sum,
    }
}

/// The stress components as named scalars for the `.vtu` (Pa).
///
/// Strip: the tensor slots xx, yy, zz, xy hold σ_rr, σ_axial, σ_hoop (axisymmetric) or
/// σ_zz (plane stress/strain, out of plane), σ_rx; they are written as `stress_rr`,
/// `stress_axial`, `stress_hoop`/`stress_zz`, `stress_rx`. Sector (x, y, z with the disc
/// axis along z through the origin): the in-plane polar components at each node, at
/// θ = atan2(y, x),
/// σ_radial = c²σ_xx + s²σ_yy + 2cs σ_xy and σ_hoop = s²σ_xx + c²σ_yy − 2cs σ_xy
/// (c = cos θ, s = sin θ); at a node on the axis θ = 0.
fn named_components(
    idealisation: Idealisation,
    coords: &[[f64; 3]],
    field: &StressField,
) -> Vec<(String, Vec<f64>)> {
    let slot = |c: usize| {
        field
            .nodal_stress
            .iter()
            .map(|s| s[c])
            .collect::<Vec<f64>>()
    };
    let strip = |third: &str| {
        vec![
            ("stress_rr".to_string(), slot(0)),
            ("stress_axial".to_string(), slot(1)),
            (third.to_string(), slot(2)),
            ("stress_rx".to_string(), slot(3)),
        ]
    };
    match idealisation {
        Idealisation::Axisymmetric => strip("stress_hoop"),
        Idealisation::PlaneStress { .. } | Idealisation::PlaneStrain { .. } => strip("stress_zz"),
        Idealisation::Solid => {
            let (radial, hoop): (Vec<f64>, Vec<f64>) = field
                .nodal_stress
                .iter()
                .zip(coords)
                .map(|(s, x)| {
                    let t = x[1].atan2(x[0]);
                    let (c, sn) = (t.cos(), t.sin());
                    (
                        c * c * s[0] + sn * sn * s[1] + 2.0 * c * sn * s[3],
                        sn * sn * s[0] + c * c * s[1] - 2.0 * c * sn * s[3],
                    )
                })
                .unzip();
            vec![
                ("stress_radial".to_string(), radial),
                ("stress_hoop".to_string(), hoop),
            ]
        }
    }
}

/// Solve the stress problem at the requested times, with the stress solver the
/// estimate chose (`estimated`, "cholesky" or "multigrid", for `stress.linear = "auto"`).
pub fn stress_pass(
    ctx: &CaseContext,
    s: &ThermalSetup,
    result: &mut ThermalResult,
    prepared: &mut Prepared,
    estimated: Option<&str>,
) -> Result<StressOutputs, CaseError> {
    let plan = &mut prepared.plan;
    plan.decide_linear(estimated);
    let clock = Instant::now();
    plan.factorise()?;
    prepared.setup_seconds += clock.elapsed().as_secs_f64();
    let clock = Instant::now();
    let steps = solve_steps(ctx, s, result, plan)?;
    let mut out = StressOutputs {
        extra: Vec::new(),
        columns: Vec::new(),
        rows: Vec::new(),
        summary: StressSummary {
            idealisation: format!("{:?}", plan.idealisation),
            reference_temperature: plan.reference_temperature,
            constraints: plan.constraint_summary.clone(),
            times: Vec::new(),
            max_von_mises: TimedMaximum {
                value: f64::NEG_INFINITY,
                time: 0.0,
                location: s.location(&s.mesh.coords[0]),
            },
            max_element_von_mises: None,
            timing: StressTiming {
                setup: prepared.setup_seconds,
                solves: 0.0,
            },
            linear_solver: "cholesky",
            iterations_per_solve: None,
        },
    };
    progress::report(Progress::Start {
        stage: "stress solves",
        total: steps.len(),
    });
    for (done, &step) in steps.iter().enumerate() {
        let Some(k) = result.fields.iter().position(|f| f.0 == step) else {
            return Err(CaseError::Analysis {
                file: ctx.file.clone(),
                reason: format!("internal: no temperature field kept for step {step}"),
            });
        };
        let (_, time, temp) = &result.fields[k];
        let field = plan.solve(temp)?;
        let row = at_time(s, &field, *time);
        let sm = &mut out.summary;
        if row.max_von_mises.value > sm.max_von_mises.value {
            sm.max_von_mises = TimedMaximum {
                value: row.max_von_mises.value,
                time: *time,
                location: row.max_von_mises.location,
            };
        }
        let el = &row.max_element_von_mises;
        if sm
            .max_element_von_mises
            .as_ref()
            .is_none_or(|m| el.value_pa > m.value_pa)
        {
            sm.max_element_von_mises = Some(el.clone());
        }
        sm.times.push(row);
        let (mut names, mut values) = (Vec::new(), Vec::new());
        for p in &s.probes {
            for (n, v) in plan.probe_columns(&field, &p.weights) {
                names.push(format!("{}_{n}", p.name));
                values.push(v);
            }
        }
        out.columns = names;
        out.rows.push((step, values));
        let mut arrays = extra_fields(&field);
        arrays
            .scalars
            .extend(named_components(plan.idealisation, &s.mesh.coords, &field));
        out.extra.push((k, arrays));
        progress::report(Progress::Done(done + 1));
    }
    progress::report(Progress::Finish);
    out.summary.timing.solves = clock.elapsed().as_secs_f64();
    let (name, count) = plan.factorise()?.linear_solver();
    out.summary.linear_solver = name;
    out.summary.iterations_per_solve = count
        .filter(|c| c.0 > 0)
        .map(|(solves, iterations)| iterations as f64 / solves as f64);
    Ok(out)
}
