//! Writing a thermal (and stress) run into a staging directory that is committed only when
//! every file is written (a failed case leaves no half-written result directory):
//!
//! - `result.pvd` over `result_NNNN.vtu`: `temperature`, `temperature_rise` at every kept
//!   time (the output times and any stress time that is not one, e.g. the peak);
//! - with stress, `stress.pvd` over `stress_NNNN.vtu` at the stress times only: the
//!   temperatures again, `displacement`, the `stress` tensor, `von_mises`,
//!   `principal_1..3` and named components (strip: `stress_rr`, `stress_axial`,
//!   `stress_hoop`/`stress_zz`, `stress_rx`; sector: `stress_radial`, `stress_hoop`);
//! - `history.csv` (time and probe temperatures at every step), with stress
//!   `stress_history.csv` (time and the probe stress columns, one row per stress solve);
//! - `summary.json`.
//!
//! Every `.vtu` carries `TimeValue` (s) and a unit on each array; each series has one
//! array set in all of its files ([`output::write_series`] checks it before writing).

use super::analysis::ThermalResult;
use super::model::ThermalSetup;
use super::stress::StressOutputs;
use super::summary::ThermalSummary;
use crate::{CaseContext, CaseError};
use mesh::{CellKind, Mesh};
use output::{CellType, Cells, Field, SeriesStep, StagedDir, VtuOptions};
use std::path::{Path, PathBuf};

fn out_err(ctx: &CaseContext, e: output::OutputError) -> CaseError {
    CaseError::Output {
        file: ctx.file.clone(),
        dir: ctx.out_dir.clone(),
        reason: e.to_string(),
    }
}

/// The VTK cell type of a mesh.
pub fn cell_type(mesh: &Mesh) -> CellType {
    match mesh.kind {
        CellKind::Quad8 => CellType::Quad8,
        CellKind::Hex20 => CellType::Hex20,
        CellKind::Tri6 => CellType::Tri6,
        CellKind::Tet10 => CellType::Tet10,
    }
}

/// Write a mesh alone (for `brakefe mesh`), with node-set membership as point data.
pub fn write_mesh_only(ctx: &CaseContext, mesh: &Mesh, name: &str) -> Result<PathBuf, CaseError> {
    let staged = StagedDir::new(&ctx.out_dir).map_err(|e| out_err(ctx, e))?;
    let sets: Vec<(String, Vec<f64>)> = mesh
        .node_sets
        .iter()
        .map(|(k, nodes)| {
            let mut v = vec![0.0; mesh.num_nodes()];
            for &n in nodes {
                v[n] = 1.0;
            }
            (format!("set_{k}"), v)
        })
        .collect();
    let fields: Vec<Field> = sets
        .iter()
        .map(|(n, v)| Field::Scalar { name: n, values: v })
        .collect();
    let path = staged.path().join(format!("{name}_mesh.vtu"));
    output::write_vtu(
        &path,
        &mesh.coords,
        &Cells {
            cell_type: cell_type(mesh),
            connectivity: &mesh.cells,
        },
        &fields,
        &[],
    )
    .map_err(|e| out_err(ctx, e))?;
    let dir = staged.commit().map_err(|e| out_err(ctx, e))?;
    Ok(dir.join(format!("{name}_mesh.vtu")))
}

/// Units of every array a thermal run writes: [`output::STANDARD_UNITS`] and the named
/// stress components that table lacks.
fn units() -> Vec<(&'static str, &'static str)> {
    let extra = [("stress_zz", "Pa"), ("stress_radial", "Pa")];
    output::STANDARD_UNITS
        .iter()
        .copied()
        .chain(extra)
        .collect()
}

/// The file names a thermal run writes (also listed in `summary.json` `outputs`).
pub const RESULT_SERIES: &str = "result.pvd";
/// The stress series (stress runs only).
pub const STRESS_SERIES: &str = "stress.pvd";
/// The probe temperatures at every step.
pub const HISTORY: &str = "history.csv";
/// The probe stresses at every stress solve (stress runs only).
pub const STRESS_HISTORY: &str = "stress_history.csv";

/// The per-phase table of a duty cycle.
pub const PHASES: &str = "phases.csv";

/// `phases.csv`: one row per phase of a duty cycle, the columns of
/// [`super::analysis::PhaseRow`] with its energy flattened.
fn write_phases(dir: &Path, duty: &super::analysis::DutyResult) -> Result<(), output::OutputError> {
    let header: Vec<String> = [
        "repetition",
        "phase",
        "kind",
        "start",
        "end",
        "speed_start_kmph",
        "speed_end_kmph",
        "steps",
        "peak_temperature",
        "peak_time",
        "end_max_temperature",
        "end_mean_temperature",
        "end_surface_temperature",
        "heat_in",
        "heat_in_exact",
        "convection_out",
        "radiation_out",
        "stored",
        "balance_residual",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let num = |v: f64| format!("{v:e}");
    let opt = |v: Option<f64>| v.map(num).unwrap_or_default();
    let rows: Vec<Vec<String>> = duty
        .phases
        .iter()
        .map(|p| {
            let e = &p.energy;
            vec![
                p.repetition.to_string(),
                p.phase.to_string(),
                serde_json::to_value(p.kind)
                    .ok()
                    .and_then(|v| v.as_str().map(str::to_string))
                    .unwrap_or_default(),
                num(p.start),
                num(p.end),
                num(p.speed_start_kmph),
                num(p.speed_end_kmph),
                p.steps.to_string(),
                num(p.peak_temperature),
                num(p.peak_time),
                num(p.end_max_temperature),
                num(p.end_mean_temperature),
                num(p.end_surface_temperature),
                num(e.heat_in),
                opt(e.heat_in_exact),
                num(e.convection_out),
                // no radiation boundary: none left by radiation
                num(e.radiation_out.unwrap_or(0.0)),
                num(e.stored),
                num(e.balance_residual),
            ]
        })
        .collect();
    output::write_csv_table(&dir.join(PHASES), &header, &rows)
}

/// Write all outputs of a thermal run: the thermal series and `history.csv`, with the
/// stress series and `stress_history.csv` when there is a stress pass, and the summary.
pub fn write_thermal(
    ctx: &CaseContext,
    setup: &ThermalSetup,
    result: &ThermalResult,
    stress: Option<&StressOutputs>,
    summary: &ThermalSummary,
    trace: &crate::trace::Trace,
) -> Result<PathBuf, CaseError> {
    let staged = StagedDir::new(&ctx.out_dir).map_err(|e| out_err(ctx, e))?;
    let dir = staged.path().to_path_buf();
    write_result_series(&dir, setup, result).map_err(|e| out_err(ctx, e))?;
    let mut header = vec!["time".to_string()];
    header.extend(setup.probes.iter().map(|p| p.name.clone()));
    output::write_csv(&dir.join(HISTORY), &header, &result.history).map_err(|e| out_err(ctx, e))?;
    if let Some(duty) = &result.duty {
        write_phases(&dir, duty).map_err(|e| out_err(ctx, e))?;
    }
    if let Some(st) = stress {
        write_stress_series(ctx, &dir, setup, result, st)?;
        write_stress_history(ctx, &dir, result, st)?;
    }
    crate::trace::write_traced(&dir, summary, trace).map_err(|e| out_err(ctx, e))?;
    staged.commit().map_err(|e| out_err(ctx, e))
}

/// `temperature_rise` = T − T₀ of a nodal field.
fn rise(setup: &ThermalSetup, temp: &[f64]) -> Vec<f64> {
    let t0 = setup.inputs.initial_temperature;
    temp.iter().map(|t| t - t0).collect()
}

/// `result.pvd` over `result_NNNN.vtu` (NNNN = index in `result.fields`): temperature and
/// its rise at every kept time.
fn write_result_series(
    dir: &Path,
    setup: &ThermalSetup,
    result: &ThermalResult,
) -> Result<(), output::OutputError> {
    let mesh = &setup.mesh;
    let rises: Vec<Vec<f64>> = result.fields.iter().map(|f| rise(setup, &f.2)).collect();
    let files: Vec<String> = (0..result.fields.len())
        .map(|k| format!("result_{k:04}.vtu"))
        .collect();
    let point_data: Vec<[Field; 2]> = result
        .fields
        .iter()
        .zip(&rises)
        .map(|((_, _, temp), rise)| {
            [
                Field::Scalar {
                    name: "temperature",
                    values: temp,
                },
                Field::Scalar {
                    name: "temperature_rise",
                    values: rise,
                },
            ]
        })
        .collect();
    let times = result.fields.iter().map(|(_, time, _)| *time);
    write_mesh_series(&dir.join(RESULT_SERIES), mesh, times, &files, &point_data)
}

/// One `.pvd` series on the case mesh: a file per (time, name, point arrays), the same
/// arrays in every file (checked by `output::write_series` before anything is written).
fn write_mesh_series<'a, F: AsRef<[Field<'a>]>>(
    pvd: &Path,
    mesh: &Mesh,
    times: impl Iterator<Item = f64>,
    files: &[String],
    point_data: &[F],
) -> Result<(), output::OutputError> {
    let steps: Vec<SeriesStep> = times
        .zip(files)
        .zip(point_data)
        .map(|((time, file), pd)| SeriesStep {
            time,
            file,
            point_data: pd.as_ref(),
            cell_data: &[],
            field_data: &[],
        })
        .collect();
    let cells = [Cells {
        cell_type: cell_type(mesh),
        connectivity: &mesh.cells,
    }];
    output::write_series(
        pvd,
        &mesh.coords,
        &cells,
        &steps,
        &units(),
        &VtuOptions::default(),
    )
}

/// `stress.pvd` over `stress_NNNN.vtu` (NNNN = index of the stress solve, in time order):
/// the temperatures and every stress array at each stress time.
fn write_stress_series(
    ctx: &CaseContext,
    dir: &Path,
    setup: &ThermalSetup,
    result: &ThermalResult,
    st: &StressOutputs,
) -> Result<(), CaseError> {
    let mesh = &setup.mesh;
    let field_of = |k: usize| {
        result.fields.get(k).ok_or_else(|| CaseError::Analysis {
            file: ctx.file.clone(),
            reason: format!("internal: stress fields refer to missing output {k}"),
        })
    };
    let mut temps = Vec::with_capacity(st.extra.len());
    for (k, _) in &st.extra {
        let (_, time, temp) = field_of(*k)?;
        temps.push((*time, temp.as_slice(), rise(setup, temp)));
    }
    let files: Vec<String> = (0..st.extra.len())
        .map(|j| format!("stress_{j:04}.vtu"))
        .collect();
    let point_data: Vec<Vec<Field>> = st
        .extra
        .iter()
        .zip(&temps)
        .map(|((_, x), (_, temp, rise))| {
            let mut fields = vec![
                Field::Scalar {
                    name: "temperature",
                    values: temp,
                },
                Field::Scalar {
                    name: "temperature_rise",
                    values: rise,
                },
            ];
            fields.extend(
                x.vectors
                    .iter()
                    .map(|(n, v)| Field::Vector { name: n, values: v }),
            );
            fields.extend(
                x.tensors
                    .iter()
                    .map(|(n, v)| Field::Tensor { name: n, values: v }),
            );
            fields.extend(
                x.scalars
                    .iter()
                    .map(|(n, v)| Field::Scalar { name: n, values: v }),
            );
            fields
        })
        .collect();
    let times = temps.iter().map(|(time, _, _)| *time);
    write_mesh_series(&dir.join(STRESS_SERIES), mesh, times, &files, &point_data)
        .map_err(|e| out_err(ctx, e))
}

/// `stress_history.csv`: `time` and the probe stress columns, one row per stress solve.
fn write_stress_history(
    ctx: &CaseContext,
    dir: &Path,
    result: &ThermalResult,
    st: &StressOutputs,
) -> Result<(), CaseError> {
    let mut header = vec!["time".to_string()];
    header.extend(st.columns.iter().cloned());
    let mut rows = Vec::with_capacity(st.rows.len());
    for (step, values) in &st.rows {
        let Some((_, time, _)) = result.fields.iter().find(|f| f.0 == *step) else {
            return Err(CaseError::Analysis {
                file: ctx.file.clone(),
                reason: format!("internal: no temperature field kept for stress step {step}"),
            });
        };
        let mut row = vec![*time];
        row.extend(values);
        rows.push(row);
    }
    output::write_csv(&dir.join(STRESS_HISTORY), &header, &rows).map_err(|e| out_err(ctx, e))
}
