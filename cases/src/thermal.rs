//! The transient thermal analysis shared by the strip and sector models: a meshed
//! setup in, the temperature history, the energy ledger and the output files out.
//!
//! Stages: assemble (solver::heat) → integrate (solver::transient, with an observer that
//! records probes, extremes and the output fields in memory) → optional stress solves →
//! write everything into a staging directory → commit it atomically.

use crate::load::FluxLoad;
use crate::schema::{Band, LinearChoice, SeedCheck};
use crate::{CaseContext, CaseError, CaseOutcome};
use materials::Material;
use mesh::Mesh;
use serde_json::{json, Value};
use solver::heat::{
    assemble_heat, interpolation_weights, locate, ConvectionBc, FluxBc, HeatModel, ThermalMaterial,
};
use solver::linsolve::Cholesky;
use solver::mapping::Geometry;
use solver::transient::{solve_transient, Scheme, StepState, TimeGrid};
use std::sync::Arc;
use std::time::Instant;

/// A probe located in the mesh: interpolation weights of the FE field at its point.
#[derive(Clone, Debug)]
pub struct Probe {
    pub name: String,
    pub point: [f64; 3],
    pub weights: Vec<(usize, f64)>,
}

impl Probe {
    /// Locate `point` in `mesh`; `key` names the probe in errors.
    pub fn locate(
        ctx: &CaseContext,
        mesh: &Mesh,
        name: &str,
        point: [f64; 3],
        key: &str,
    ) -> Result<Probe, CaseError> {
        let (cell, xi) = locate(mesh, point).ok_or_else(|| {
            ctx.input_error(
                key,
                format!("probe `{name}` at {point:?} m lies outside the meshed domain"),
            )
        })?;
        Ok(Probe {
            name: name.to_string(),
            point,
            weights: interpolation_weights(mesh, cell, xi),
        })
    }
    pub fn value(&self, field: &[f64]) -> f64 {
        self.weights.iter().map(|(i, w)| w * field[*i]).sum()
    }
}

/// Locate the case's probes (or, without any, `surface`, `mid_depth` and `mid_plane`
/// at the effective radius r_e and depths 0, h/2, h) and the surface point at r_e used by
/// the seed check. `at(r, depth, θ)` maps a probe to mesh coordinates.
pub fn place_probes(
    ctx: &CaseContext,
    mesh: &Mesh,
    specs: &[crate::schema::ProbeSpec],
    re: f64,
    h: f64,
    at: impl Fn(f64, f64, Option<f64>) -> [f64; 3],
) -> Result<(Vec<Probe>, Probe), CaseError> {
    let mut probes = Vec::new();
    if specs.is_empty() {
        for (n, x) in [("surface", 0.0), ("mid_depth", 0.5 * h), ("mid_plane", h)] {
            probes.push(Probe::locate(ctx, mesh, n, at(re, x, None), "probe")?);
        }
    }
    for (i, p) in specs.iter().enumerate() {
        check_probe_name(ctx, i, &p.name, &probes)?;
        let point = at(p.r, p.x, p.theta_deg);
        probes.push(Probe::locate(
            ctx,
            mesh,
            &p.name,
            point,
            &format!("probe[{i}]"),
        )?);
    }
    let surface = Probe::locate(ctx, mesh, "surface_re", at(re, 0.0, None), "pad")?;
    Ok((probes, surface))
}

/// Probe names must be non-empty, unique and usable as CSV column names.
pub fn check_probe_name(
    ctx: &CaseContext,
    i: usize,
    name: &str,
    existing: &[Probe],
) -> Result<(), CaseError> {
    if name.is_empty()
        || name.contains([',', '"', '\n'])
        || name == "time"
        || existing.iter().any(|q| q.name == name)
    {
        return Err(ctx.input_error(
            format!("probe[{i}].name"),
            format!("`{name}` must be non-empty, unique, not `time` and without commas or quotes"),
        ));
    }
    Ok(())
}

/// Everything a thermal run needs, model-independent.
pub struct ThermalSetup {
    pub name: String,
    pub model: String,
    pub mesh: Mesh,
    pub geometry: Geometry,
    pub geometry_name: String,
    pub disc: Material,
    pub pad: Material,
    pub band: Band,
    pub load: FluxLoad,
    /// Convection on these face sets.
    pub convection_sets: Vec<String>,
    pub film_coefficient: f64,
    pub ambient: f64,
    pub initial_temperature: f64,
    pub end_time: f64,
    pub steps: usize,
    pub scheme: Scheme,
    pub output_every: usize,
    pub probes: Vec<Probe>,
    /// The friction-surface point at the effective radius (the seed's surface curve).
    pub surface_probe: Probe,
    pub seed_check: SeedCheck,
    pub cell_points: usize,
    pub face_points: usize,
    /// Extra JSON for the summary (mesh quality, mesh report…).
    pub mesh_info: Value,
    pub mesh_seconds: f64,
    /// Maps a node coordinate to the location reported in the summary.
    pub location: fn(&[f64; 3]) -> Value,
    /// The disc radius of a point (strip: x₀; sector: √(x² + y²)).
    pub radius_of: fn(&[f64; 3]) -> f64,
    /// The `[stress]` table (disabled by default).
    pub stress: crate::stress::StressSection,
    /// The linear solver of the time steps.
    pub linear: crate::schema::LinearChoice,
    /// ∫ q̂ dΓ over the pad band, exact from the geometry (W at g = 1), for the summary's
    /// `heat_in_exact`; None where no closed form is used.
    pub flux_integral_exact: Option<f64>,
}

/// What every thermal setup takes from its case document, borrowed (a strip case, a
/// sector case, or a sector case's 2D comparison strips).
pub struct CaseInputs<'a> {
    pub name: &'a str,
    pub disc: &'a crate::schema::Disc,
    pub convection: &'a crate::schema::ConvectionSpec,
    pub time: &'a crate::schema::TimeSpec,
    pub probes: &'a [crate::schema::ProbeSpec],
    pub seed_check: &'a SeedCheck,
    pub initial_temperature: f64,
    /// The raw `[stress]` table, if any.
    pub stress: Option<&'a toml::Value>,
    pub solver: &'a crate::schema::SolverSpec,
}

/// The model-specific part of a setup: the mesh and what depends on it.
pub struct Meshed {
    pub model: &'static str,
    pub mesh: Mesh,
    pub geometry: Geometry,
    pub geometry_name: String,
    pub convection_sets: Vec<String>,
    pub probes: Vec<Probe>,
    pub surface_probe: Probe,
    pub cell_points: usize,
    pub face_points: usize,
    pub mesh_info: Value,
    pub mesh_seconds: f64,
    pub location: fn(&[f64; 3]) -> Value,
    pub radius_of: fn(&[f64; 3]) -> f64,
    pub flux_integral_exact: Option<f64>,
}

impl ThermalSetup {
    /// Join the case inputs, the resolved load/time/materials and the meshed model;
    /// parses `[stress]` and picks the linear solver.
    pub fn new(
        ctx: &CaseContext,
        c: &CaseInputs,
        r: crate::schema::Resolved,
        m: Meshed,
    ) -> Result<Self, CaseError> {
        Ok(ThermalSetup {
            name: c.name.to_string(),
            model: m.model.to_string(),
            geometry: m.geometry,
            geometry_name: m.geometry_name,
            disc: r.disc,
            pad: r.pad,
            band: r.band,
            load: r.load,
            convection_sets: m.convection_sets,
            film_coefficient: c.convection.film_coefficient,
            ambient: c.convection.ambient,
            initial_temperature: c.initial_temperature,
            end_time: r.end_time,
            steps: c.time.steps,
            scheme: r.scheme,
            output_every: c.time.output_every,
            probes: m.probes,
            surface_probe: m.surface_probe,
            seed_check: c.seed_check.clone(),
            cell_points: m.cell_points,
            face_points: m.face_points,
            mesh_info: m.mesh_info,
            mesh_seconds: m.mesh_seconds,
            location: m.location,
            radius_of: m.radius_of,
            stress: crate::stress::parse_section(ctx, c.stress)?,
            linear: c.solver.resolve(ctx, m.mesh.num_nodes())?,
            flux_integral_exact: m.flux_integral_exact,
            mesh: m.mesh,
        })
    }
}

/// The temperature history of a run, kept in memory for the writers.
pub struct ThermalResult {
    pub times: Vec<f64>,
    /// (step, time, nodal temperature) at the output steps.
    pub fields: Vec<(usize, f64, Vec<f64>)>,
    /// One row per step: time, then each probe.
    pub history: Vec<Vec<f64>>,
    pub max_value: f64,
    pub max_time: f64,
    pub max_node: usize,
    /// Time average over [0, stop] of the surface-probe rise (trapezoid over all steps).
    pub surface_avg_rise: f64,
    pub summary: Value,
    /// Time step, s.
    pub dt: f64,
    /// Step and nodal field of the peak temperature (for stress at "peak").
    pub peak_step: usize,
    pub peak_field: Vec<f64>,
}

fn scheme_name(s: Scheme) -> String {
    match s {
        Scheme::Bdf2 => "bdf2".into(),
        Scheme::Theta { theta } => format!("theta({theta})"),
    }
}

/// Assemble and integrate; nothing is written here.
pub fn run_thermal(ctx: &CaseContext, s: &ThermalSetup) -> Result<ThermalResult, CaseError> {
    let analysis = |e: solver::SolverError| CaseError::Analysis {
        file: ctx.file.clone(),
        reason: e.to_string(),
    };
    let clock = Instant::now();
    let space = s.load.space.clone();
    let radius_of = s.radius_of;
    let model = HeatModel {
        mesh: &s.mesh,
        geometry: s.geometry,
        material: ThermalMaterial {
            conductivity: s.disc.conductivity,
            density: s.disc.density,
            specific_heat: s.disc.specific_heat,
        },
        convection: s
            .convection_sets
            .iter()
            .map(|set| ConvectionBc {
                set: set.clone(),
                film_coefficient: s.film_coefficient,
                ambient: s.ambient,
            })
            .collect(),
        fluxes: vec![FluxBc {
            set: "pad_band".into(),
            account: "heat_in".into(),
            spatial: Arc::new(move |x: &[f64; 3]| space.eval(radius_of(x))),
            time: s.load.time.to_fn(),
        }],
        cell_points: s.cell_points,
        face_points: s.face_points,
    };
    let system = assemble_heat(&model).map_err(analysis)?;
    let assemble_seconds = clock.elapsed().as_secs_f64();

    let dt = s.end_time / s.steps as f64;
    let grid = TimeGrid {
        start: 0.0,
        dt,
        steps: s.steps,
    };
    let initial = vec![s.initial_temperature; s.mesh.num_nodes()];
    let mut times = Vec::new();
    let mut fields = Vec::new();
    let mut history = Vec::new();
    let (mut max_value, mut max_time, mut max_node) = (f64::NEG_INFINITY, 0.0, 0);
    let stop = s.load.summary.stop_time;
    let (mut rise_integral, mut prev_rise, mut prev_t) = (0.0, 0.0, 0.0);
    let keep = stress_steps(s, dt);
    let (mut peak_field, mut peak_step) = (Vec::new(), 0);
    let mut solver: Box<dyn solver::linsolve::LinearSolver> = match s.linear {
        LinearChoice::Cholesky => Box::new(Cholesky::new()),
        LinearChoice::Pcg { tolerance } => {
            let mut pcg = solver::pcg::Pcg::new();
            pcg.tolerance = tolerance;
            Box::new(pcg)
        }
    };
    let mut observer = |st: &StepState| -> Result<(), solver::SolverError> {
        let mut row = Vec::with_capacity(s.probes.len() + 1);
        row.push(st.time);
        row.extend(s.probes.iter().map(|p| p.value(st.temperature)));
        history.push(row);
        let mut max_node_step = None;
        for (i, &t) in st.temperature.iter().enumerate() {
            if t > max_value {
                (max_value, max_time, max_node) = (t, st.time, i);
                max_node_step = Some(st.step);
            }
        }
        let rise = s.surface_probe.value(st.temperature) - s.initial_temperature;
        if st.step > 0 && prev_t < stop {
            let t1 = st.time.min(stop);
            rise_integral += 0.5 * (rise + prev_rise) * (t1 - prev_t);
        }
        (prev_rise, prev_t) = (rise, st.time);
        if s.stress.enabled && (max_node_step == Some(st.step) || peak_field.is_empty()) {
            peak_field.clear();
            peak_field.extend_from_slice(st.temperature);
            peak_step = st.step;
        }
        if st.step.is_multiple_of(s.output_every) || st.step == s.steps || keep.contains(&st.step) {
            times.push(st.time);
            fields.push((st.step, st.time, st.temperature.to_vec()));
        }
        Ok(())
    };
    let report = solve_transient(
        &system,
        &initial,
        s.scheme,
        grid,
        None,
        solver.as_mut(),
        &mut observer,
    )
    .map_err(analysis)?;
    let solve_seconds = clock.elapsed().as_secs_f64() - assemble_seconds;
    let surface_avg_rise = rise_integral / stop.min(s.end_time);

    let e = &report.energy;
    let heat_in = e.account_trapezoid("heat_in");
    let convection_out = e.boundary_exchange_trapezoid - e.account_trapezoid("convection");
    let lsum = &s.load.summary;
    let seed_rise = lsum.mass.zip(lsum.speed).map(|(m, v)| {
        crate::load::seed_average_rise(
            s.seed_check.k1,
            m,
            v,
            s.disc.density,
            s.disc.specific_heat,
            lsum.swept_area,
            s.seed_check.thickness,
        )
    });
    // Exact heat of the load model over [0, end] on the modelled face, in the units of
    // the geometry (planar: per metre of depth).
    let heat_exact = s
        .flux_integral_exact
        .map(|q| q * s.load.time.integral_to(s.end_time));
    let n = s.mesh.num_nodes();
    let summary = json!({
        "case": s.name,
        "model": s.model,
        "geometry": s.geometry_name,
        "nodes": n,
        "elements": s.mesh.num_cells(),
        "dofs": n,
        "steps": s.steps,
        "dt": dt,
        "end_time": s.end_time,
        "scheme": scheme_name(s.scheme),
        "linear_solver": solver.name(),
        "materials": { "disc": s.disc, "pad": s.pad },
        "pad_band": { "inner_radius": s.band.r1, "outer_radius": s.band.r2, "effective_radius": s.band.effective_radius, "width": s.band.width },
        "convection": { "film_coefficient": s.film_coefficient, "ambient": s.ambient, "sets": s.convection_sets },
        "initial_temperature": s.initial_temperature,
        "load": lsum,
        "max_temperature": { "value": max_value, "time": max_time, "location": (s.location)(&s.mesh.coords[max_node]) },
        "energy": {
            "heat_in": heat_in,
            "heat_in_exact": heat_exact,
            "convection_out": convection_out,
            "stored": e.stored,
            "balance_residual": e.residual(),
            "max_step_residual": report.max_residual,
            "time_discretisation_residual": e.physical_residual(),
            "scheme_ledger": {
                "heat_in": e.account("heat_in"),
                "convection_out": e.boundary_exchange - e.account("convection"),
                "stored": e.stored_scheme,
            },
        },
        "seed_check": {
            "delta_t_avg_seed": seed_rise,
            "fe_surface_avg_rise": surface_avg_rise,
            "k1": s.seed_check.k1,
            "thickness": s.seed_check.thickness,
        },
        "probes": s.probes.iter().enumerate().map(|(i, p)| json!({
            "name": p.name,
            "location": (s.location)(&p.point),
            "final": history.last().map(|r| r[i + 1]),
            "max": history.iter().map(|r| r[i + 1]).fold(f64::NEG_INFINITY, f64::max),
        })).collect::<Vec<_>>(),
        "mesh": s.mesh_info,
        "timing": {
            "mesh": s.mesh_seconds,
            "assemble": assemble_seconds,
            "factorize": report.factor_seconds,
            "steps": report.step_seconds,
            "solve": solve_seconds,
        },
    });
    Ok(ThermalResult {
        times,
        fields,
        history,
        max_value,
        max_time,
        max_node,
        surface_avg_rise,
        summary,
        dt,
        peak_step,
        peak_field,
    })
}

/// Steps whose fields the stress pass needs besides the output steps: the numeric
/// `[stress] times` and the stop time, each at its nearest step.
fn stress_steps(s: &ThermalSetup, dt: f64) -> Vec<usize> {
    if !s.stress.enabled {
        return Vec::new();
    }
    let mut steps = vec![nearest_step(
        s.load.summary.stop_time.min(s.end_time),
        dt,
        s.steps,
    )];
    for t in s.stress.times.iter().flatten() {
        if let crate::stress::TimeSpec::Seconds(x) = t {
            steps.push(nearest_step(*x, dt, s.steps));
        }
    }
    steps
}

/// The step of the grid nearest to time t.
pub fn nearest_step(t: f64, dt: f64, steps: usize) -> usize {
    ((t / dt).round().max(0.0) as usize).min(steps)
}

/// The per-model batch metrics of a thermal run.
pub fn thermal_metrics(r: &ThermalResult) -> Vec<(String, f64)> {
    let g = |path: &[&str]| {
        let mut v = &r.summary;
        for p in path {
            v = &v[*p];
        }
        v.as_f64().unwrap_or(f64::NAN)
    };
    vec![
        ("max_temperature".into(), r.max_value),
        ("max_temperature_time".into(), r.max_time),
        ("deceleration".into(), g(&["load", "deceleration"])),
        ("k1".into(), g(&["load", "k1"])),
        ("stop_time".into(), g(&["load", "stop_time"])),
        ("partition".into(), g(&["load", "partition"])),
        ("swept_area".into(), g(&["load", "swept_area"])),
        ("q0".into(), g(&["load", "q0"])),
        ("total_heat_face".into(), g(&["load", "total_heat_face"])),
        ("fe_surface_avg_rise".into(), r.surface_avg_rise),
        (
            "seed_delta_t_avg".into(),
            g(&["seed_check", "delta_t_avg_seed"]),
        ),
        (
            "balance_residual".into(),
            g(&["energy", "balance_residual"]),
        ),
    ]
    .into_iter()
    .filter(|(_, v)| v.is_finite())
    .collect()
}

/// Outcome for the batch table.
pub fn outcome(ctx: &CaseContext, s: &ThermalSetup, r: &ThermalResult) -> CaseOutcome {
    CaseOutcome {
        name: s.name.clone(),
        model: s.model.clone(),
        out_dir: ctx.out_dir.clone(),
        metrics: thermal_metrics(r),
    }
}

/// Run a thermal setup (with its stress pass) and write its result directory.
pub fn run_and_write(ctx: &CaseContext, setup: &ThermalSetup) -> Result<CaseOutcome, CaseError> {
    let total = Instant::now();
    let mut plan = crate::coupled::prepare(ctx, setup)?;
    let mut result = run_thermal(ctx, setup)?;
    let stress = match plan.as_mut() {
        Some(p) => Some(crate::coupled::stress_pass(ctx, setup, &mut result, p)?),
        None => None,
    };
    let mut summary = result.summary.clone();
    let mut o = outcome(ctx, setup, &result);
    if let Some(st) = &stress {
        summary["stress"] = st.summary.clone();
        o.metrics.extend(st.metrics.iter().cloned());
    }
    summary["timing"]["total"] = json!(total.elapsed().as_secs_f64() + setup.mesh_seconds);
    crate::write::write_thermal(ctx, setup, &result, stress.as_ref(), &summary)?;
    Ok(o)
}
