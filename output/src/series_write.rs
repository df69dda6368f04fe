//! Writing a whole time series at once, with the invariant ParaView needs checked first:
//! every file has the same point, cell and field arrays.

use std::path::Path;

use rayon::prelude::*;

use crate::vtu::{Cells, Field, FieldData, VtuData, VtuOptions};
use crate::{write_pvd, write_vtu_with, OutputError};

/// One time (or mode) of a series.
#[derive(Clone, Copy, Debug)]
pub struct SeriesStep<'a> {
    /// The `.pvd` timestep, also written as `TimeValue` (seconds; the mode number for
    /// mode shapes).
    pub time: f64,
    /// The `.vtu` file name relative to the `.pvd`'s directory.
    pub file: &'a str,
    /// Point arrays; the same names, kinds and order in every step.
    pub point_data: &'a [Field<'a>],
    /// Cell arrays; the same names, kinds and order in every step.
    pub cell_data: &'a [Field<'a>],
    /// Field data besides `TimeValue` (e.g. `frequency_hz`); same names in every step.
    pub field_data: &'a [FieldData<'a>],
}

/// (name, components, is Int32) of each array: what must agree between steps.
fn signature(fields: &[Field]) -> Vec<(String, usize, bool)> {
    fields
        .iter()
        .map(|f| {
            let int = matches!(f, Field::Int { .. });
            (f.name().to_string(), f.num_components(), int)
        })
        .collect()
}

/// Write `steps` as `.vtu` files (in parallel) on one grid and the `.pvd` at `pvd` listing
/// them; each file gets `TimeValue` = its time and the `units`.
///
/// Checked before anything is written ([`OutputError::Invalid`] naming the step): at least
/// one step, times finite and strictly increasing, and every step with the same point
/// arrays, cell arrays (name, components, Int32 or Float64, order) and field-data names as
/// the first. The first failing file aborts the series with its error; run it inside a
/// [`crate::StagedDir`] so a failure publishes nothing.
pub fn write_series(
    pvd: &Path,
    points: &[[f64; 3]],
    blocks: &[Cells],
    steps: &[SeriesStep],
    units: &[(&str, &str)],
    options: &VtuOptions,
) -> Result<(), OutputError> {
    let Some(first) = steps.first() else {
        return Err(OutputError::invalid(
            pvd,
            "a series needs at least one step",
        ));
    };
    for (k, s) in steps.iter().enumerate() {
        let what = |kind: &str| {
            format!(
                "step {k} ({}, t = {}): {kind} arrays differ from step 0 ({})",
                s.file, s.time, first.file
            )
        };
        if signature(s.point_data) != signature(first.point_data) {
            return Err(OutputError::invalid(pvd, what("point")));
        }
        if signature(s.cell_data) != signature(first.cell_data) {
            return Err(OutputError::invalid(pvd, what("cell")));
        }
        if !s
            .field_data
            .iter()
            .map(|f| f.name)
            .eq(first.field_data.iter().map(|f| f.name))
        {
            return Err(OutputError::invalid(pvd, what("field-data")));
        }
        if !s.time.is_finite() {
            return Err(OutputError::NonFinite {
                path: pvd.to_path_buf(),
                what: format!("time of step {k} ({})", s.file),
                index: k,
                value: s.time,
            });
        }
        if k > 0 && s.time <= steps[k - 1].time {
            return Err(OutputError::invalid(
                pvd,
                format!(
                    "step {k} ({}): time {} not after the previous step's {}",
                    s.file,
                    s.time,
                    steps[k - 1].time
                ),
            ));
        }
    }
    let dir = pvd.parent().unwrap_or(Path::new("."));
    steps.par_iter().try_for_each(|s| {
        let data = VtuData {
            point_data: s.point_data,
            cell_data: s.cell_data,
            field_data: s.field_data,
            time: Some(s.time),
            units,
        };
        write_vtu_with(&dir.join(s.file), points, blocks, &data, options)
    })?;
    let entries: Vec<(f64, String)> = steps.iter().map(|s| (s.time, s.file.to_string())).collect();
    write_pvd(pvd, &entries)
}
