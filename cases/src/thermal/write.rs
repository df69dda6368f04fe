//! Writing a thermal (and stress) run: `result.pvd` over `result_NNNN.vtu`, `history.csv`
//! and `summary.json`, all into a staging directory that is committed only when every
//! file is written (a failed case leaves no half-written result directory).

use super::analysis::ThermalResult;
use super::elastic::ExtraFields;
use super::model::ThermalSetup;
use super::stress::StressOutputs;
use super::summary::ThermalSummary;
use crate::{CaseContext, CaseError};
use mesh::{CellKind, Mesh};
use output::{CellType, Cells, Field, StagedDir};
use rayon::prelude::*;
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

/// Write all outputs of a thermal run, with the stress fields and probe columns of the
/// stress pass when there is one (history.csv then leaves the stress cells of steps
/// without a stress solve empty).
pub fn write_thermal(
    ctx: &CaseContext,
    setup: &ThermalSetup,
    result: &ThermalResult,
    stress: Option<&StressOutputs>,
    summary: &ThermalSummary,
) -> Result<PathBuf, CaseError> {
    let staged = StagedDir::new(&ctx.out_dir).map_err(|e| out_err(ctx, e))?;
    let dir = staged.path().to_path_buf();
    let extra = stress.map(|s| s.extra.as_slice()).unwrap_or(&[]);
    write_series(ctx, &dir, setup, result, extra)?;
    let mut header = vec!["time".to_string()];
    header.extend(setup.probes.iter().map(|p| p.name.clone()));
    let path = dir.join("history.csv");
    match stress {
        None => output::write_csv(&path, &header, &result.history),
        Some(st) => {
            header.extend(st.columns.iter().cloned());
            let rows: Vec<Vec<String>> = result
                .history
                .iter()
                .enumerate()
                .map(|(step, r)| {
                    let mut v: Vec<String> = r.iter().map(|x| format!("{x}")).collect();
                    match st.rows.iter().find(|(s, _)| *s == step) {
                        Some((_, vals)) => v.extend(vals.iter().map(|x| format!("{x}"))),
                        None => v.extend(st.columns.iter().map(|_| String::new())),
                    }
                    v
                })
                .collect();
            output::write_csv_table(&path, &header, &rows)
        }
    }
    .map_err(|e| out_err(ctx, e))?;
    output::write_json(&dir.join("summary.json"), summary).map_err(|e| out_err(ctx, e))?;
    staged.commit().map_err(|e| out_err(ctx, e))
}

fn write_series(
    ctx: &CaseContext,
    dir: &Path,
    setup: &ThermalSetup,
    result: &ThermalResult,
    extra: &[(usize, ExtraFields)],
) -> Result<(), CaseError> {
    let mesh = &setup.mesh;
    let cells = Cells {
        cell_type: cell_type(mesh),
        connectivity: &mesh.cells,
    };
    // One file per output time, written in parallel (each file is independent; the
    // bytes do not depend on the thread count).
    let entries: Vec<(f64, String)> = result
        .fields
        .par_iter()
        .enumerate()
        .map(|(k, (_step, time, temp))| {
            let t0 = setup.inputs.initial_temperature;
            let rise: Vec<f64> = temp.iter().map(|t| t - t0).collect();
            let mut fields = vec![
                Field::Scalar {
                    name: "temperature",
                    values: temp,
                },
                Field::Scalar {
                    name: "temperature_rise",
                    values: &rise,
                },
            ];
            if let Some((_, x)) = extra.iter().find(|(i, _)| *i == k) {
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
            }
            let file = format!("result_{k:04}.vtu");
            output::write_vtu(&dir.join(&file), &mesh.coords, &cells, &fields, &[])
                .map_err(|e| out_err(ctx, e))?;
            Ok((*time, file))
        })
        .collect::<Result<_, CaseError>>()?;
    output::write_pvd(&dir.join("result.pvd"), &entries).map_err(|e| out_err(ctx, e))
}
