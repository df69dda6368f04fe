//! The sector's 2D-vs-3D comparison (seed Table 6.10): the planar and axisymmetric strips
//! of the same section, with the sector's own inputs (thermal only, default probes at
//! r_e), solved beside the sector; each row holds the peak temperature, the surface
//! temperature at the stop and the average surface rise, and the strips' rows the
//! differences sector − strip in % of the strip.

use super::analysis::{run_thermal, ThermalResult};
use super::model::{Model, StripModel, ThermalSetup};
use super::schema::{Compare, SectorMesh, StressSection, StripGeometry, StripMesh};
use crate::{CaseContext, CaseError};
use serde::Serialize;

/// One model's row of the comparison.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CompareRow {
    pub peak_temperature: f64,
    pub peak_time: f64,
    pub surface_temperature_at_stop: Option<f64>,
    pub avg_surface_rise: f64,
}

/// sector − strip, in % of the strip.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Differences {
    pub peak_temperature_pct: Option<f64>,
    pub surface_temperature_at_stop_pct: Option<f64>,
    pub avg_surface_rise_pct: Option<f64>,
}

/// A strip's row with its differences to the sector.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StripRow {
    #[serde(flatten)]
    pub row: CompareRow,
    pub sector_minus_strip: Differences,
}

/// `summary.json` `comparison_2d_3d`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comparison {
    pub sector3d: CompareRow,
    pub strip2d_planar: StripRow,
    pub strip2d_axisymmetric: StripRow,
}

/// The comparison row of one model: the history row closest to the stop time (the grid
/// hits it when end = "stop") gives the `surface` probe at the stop.
fn compare_row(setup: &ThermalSetup, r: &ThermalResult) -> CompareRow {
    let stop = setup.inputs.load.summary.stop_time;
    let row = r
        .history
        .iter()
        .min_by(|a, b| (a[0] - stop).abs().total_cmp(&(b[0] - stop).abs()));
    let surface = setup.probes.iter().position(|p| p.name == "surface");
    CompareRow {
        peak_temperature: r.max_value,
        peak_time: r.max_time,
        surface_temperature_at_stop: row.zip(surface).map(|(row, i)| row[i + 1]),
        avg_surface_rise: r.surface_avg_rise,
    }
}

/// 100 (a − b)/b, where both exist and b ≠ 0.
fn pct(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(a), Some(b)) if b != 0.0 => Some(100.0 * (a - b) / b),
        _ => None,
    }
}

fn strip_row(three: &CompareRow, two: CompareRow) -> StripRow {
    StripRow {
        sector_minus_strip: Differences {
            peak_temperature_pct: pct(Some(three.peak_temperature), Some(two.peak_temperature)),
            surface_temperature_at_stop_pct: pct(
                three.surface_temperature_at_stop,
                two.surface_temperature_at_stop,
            ),
            avg_surface_rise_pct: pct(Some(three.avg_surface_rise), Some(two.avg_surface_rise)),
        },
        row: two,
    }
}

/// Solve the planar and axisymmetric strips of the sector's section (radial elements from
/// `[compare]`, axial = the sector's layers) and compare them with the sector's result.
pub fn compare(
    ctx: &CaseContext,
    sector: &ThermalSetup,
    sector_mesh: &SectorMesh,
    compare: &Compare,
    result: &ThermalResult,
) -> Result<Comparison, CaseError> {
    let three = compare_row(sector, result);
    let strip = |geometry| -> Result<StripRow, CaseError> {
        let mut inputs = sector.inputs.clone();
        inputs.probes.clear();
        inputs.stress = StressSection::default();
        let model = Model::Strip(StripModel {
            geometry,
            mesh: StripMesh {
                radial_elements: Some(compare.radial_elements),
                axial_elements: Some(sector_mesh.layers),
                cell_points: sector_mesh.cell_points,
                face_points: sector_mesh.face_points,
                ..StripMesh::default()
            },
        });
        let setup = model.build(ctx, inputs)?;
        let r = run_thermal(ctx, &setup)?;
        Ok(strip_row(&three, compare_row(&setup, &r)))
    };
    Ok(Comparison {
        strip2d_planar: strip(StripGeometry::Planar)?,
        strip2d_axisymmetric: strip(StripGeometry::Axisymmetric)?,
        sector3d: three,
    })
}
