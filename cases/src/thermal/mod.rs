//! The thermal case pipeline of `strip2d`, `sector3d` and `mesh` (an imported mesh,
//! [`mesh_model`], [`mesh_schema`]), one way for all:
//!
//! ```text
//!   schema   the typed case file (parsed once from the document table)
//!   resolve  materials, pad band, the load's flux q(r, t), end time and scheme
//!   model    mesh, face sets, boundary conditions, probes (strip, sector or file)
//!   estimate run time, memory and output size from the mesh, refused over the limits
//!   analysis assemble C, K, f(t); integrate; record probes, extremes, fields, energy
//!   stress   optional one-way coupled elastic solves at chosen times
//!   compare  sector only: the planar and axisymmetric strips beside it
//!   sanity   physically doubtful results: an error (T < 0 K) or warnings
//!   summary  the typed summary.json and the batch metrics
//!   write    VTU series, history.csv, summary.json into a staging directory, committed
//! ```
//!
//! Each module imports only the ones above it.

pub mod analysis;
pub mod compare;
pub mod cycle;
pub mod elastic;
pub mod estimate;
pub mod load;
pub mod mesh_material;
pub mod mesh_model;
pub mod mesh_schema;
pub mod model;
pub mod pressure_phase;
pub mod resolve;
pub mod sanity;
pub mod schema;
pub mod stress;
pub mod summary;
pub mod write;

pub use analysis::{run_thermal, ThermalResult};
pub use model::{Model, ThermalSetup};
pub use schema::{ThermalCase, ThermalKind};
pub use summary::ThermalSummary;

use crate::{CaseContext, CaseError, CaseOutcome};
use model::{SectorModel, StripModel};
use schema::ModelSpec;
use std::time::Instant;

/// Resolve a parsed case and mesh its model.
pub fn setup_case(ctx: &CaseContext, case: &ThermalCase) -> Result<ThermalSetup, CaseError> {
    let model = match &case.model {
        ModelSpec::Mesh(spec) => {
            let mut common = case.common.clone();
            let m = mesh_model::prepare(ctx, &mut common, spec)?;
            let inputs = resolve::resolve(ctx, &common)?;
            return Model::Mesh(Box::new(m)).build(ctx, inputs);
        }
        ModelSpec::Strip { geometry, mesh } => Model::Strip(StripModel {
            geometry: *geometry,
            mesh: mesh.clone(),
        }),
        ModelSpec::Sector { sector, mesh, .. } => Model::Sector(SectorModel {
            sector: sector.clone(),
            mesh: mesh.clone(),
        }),
    };
    let inputs = resolve::resolve(ctx, &case.common)?;
    model.build(ctx, inputs)
}

/// Parse, resolve and mesh a thermal case from its TOML text (for tests and tools).
pub fn setup(ctx: &CaseContext, text: &str) -> Result<ThermalSetup, CaseError> {
    let doc = crate::parse::parse_toml(ctx, text)?;
    let kind = match crate::ModelKind::of(ctx, &doc)? {
        crate::ModelKind::Thermal(k) => k,
        _ => {
            return Err(ctx.input_error(
                "model",
                "expected a thermal model: strip2d, sector3d or mesh",
            ))
        }
    };
    setup_case(ctx, &ThermalCase::parse(ctx, kind, doc)?)
}

/// Run a thermal case end to end — model, transient, stress pass, 2D-vs-3D comparison,
/// summary — and write its result directory. `started` is when the case began (for
/// `timing.total`). `trace` is recorded beside the results (`case.toml`, the `brakefe` and
/// `study` blocks of `summary.json`).
pub fn run(
    ctx: &CaseContext,
    kind: ThermalKind,
    doc: toml::Table,
    started: Instant,
    trace: &crate::trace::Trace,
) -> Result<CaseOutcome, CaseError> {
    let case = ThermalCase::parse(ctx, kind, doc)?;
    let setup = setup_case(ctx, &case)?;
    let (estimate, analysis) = estimate::estimate_and_analysis(ctx, &setup)?;
    let mut plan = stress::prepare(ctx, &setup)?;
    let mut result = analysis::run_thermal_analysed(ctx, &setup, Some(analysis))?;
    let mut warnings = sanity::check(ctx, &setup, &result)?;
    let stress = match plan.as_mut() {
        Some(p) => {
            let estimated = estimate.stress.map(|st| st.solver);
            Some(stress::stress_pass(ctx, &setup, &mut result, p, estimated)?)
        }
        None => None,
    };
    if let Some(st) = &stress {
        let peak = &st.summary.max_von_mises;
        warnings.extend(sanity::check_strength(
            &setup.inputs.disc,
            peak.value,
            peak.time,
        ));
    }
    let comparison = match &case.model {
        ModelSpec::Sector { mesh, compare, .. } if compare.strip => {
            Some(compare::compare(ctx, &setup, mesh, compare, &result)?)
        }
        _ => None,
    };
    let mut summary = ThermalSummary::new(
        &setup,
        &result,
        stress.as_ref().map(|s| s.summary.clone()),
        comparison,
        warnings,
    );
    summary.timing.total = started.elapsed().as_secs_f64();
    summary
        .warnings
        .extend(sanity::check_estimate(&estimate, summary.timing.total));
    summary.estimate = Some(estimate);
    write::write_thermal(ctx, &setup, &result, stress.as_ref(), &summary, trace)?;
    Ok(CaseOutcome {
        name: summary.case.clone(),
        model: summary.model.to_string(),
        out_dir: ctx.out_dir.clone(),
        metrics: summary.metrics(),
        warnings: summary
            .warnings
            .iter()
            .map(|w| format!("{}: {}", w.kind, w.message))
            .collect(),
    })
}

/// Mesh only (for `brakefe mesh`).
pub fn mesh_only(
    ctx: &CaseContext,
    kind: ThermalKind,
    doc: toml::Table,
) -> Result<std::path::PathBuf, CaseError> {
    let case = ThermalCase::parse(ctx, kind, doc)?;
    let setup = setup_case(ctx, &case)?;
    write::write_mesh_only(ctx, &setup.mesh, &setup.inputs.name)
}

#[cfg(test)]
mod tests;
