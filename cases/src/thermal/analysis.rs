//! The transient analysis of a thermal model: assemble (solver::heat), integrate
//! (solver::transient) with an observer that records the probes, the extremes and the
//! output fields in memory, and close the energy ledger. Nothing is written here.
//!
//! ```text
//!     C dT/dt + K T = f(t)       C = ∫ ρc NᵀN dΩ,  K = ∫ Bᵀ k B dΩ + ∫_Γc h NᵀN dΓ,
//!                                f = ∫_Γc h T∞ N dΓ + ∫_pad q̂ g(t) N dΓ
//! ```

use super::model::ThermalSetup;
use super::resolve::LinearChoice;
use super::schema::StressTime;
use crate::progress::{self, Progress};
use crate::{CaseContext, CaseError};
use serde::Serialize;
use solver::heat::{assemble_heat, ConvectionBc, FluxBc, HeatModel, ThermalMaterial};
use solver::linsolve::{Cholesky, FactorSize, LinearSolver, FACTOR_MEMORY_LIMIT};
use solver::nonlinear::{
    solve_nonlinear_transient, FilmBc, NewtonOptions, NonlinearMaterial, NonlinearModel,
    NonlinearReport, NonlinearStepState, PiecewiseLinear, RadiationBc, TangentUpdate,
};
use solver::pcg::Preconditioner;
use solver::sparse::SparsePattern;
use solver::transient::Scheme;
use solver::transient::{solve_transient, StepState, TimeGrid, TransientReport};
use std::sync::Arc;
use std::time::Instant;

/// The heat ledger of a run (summary.json `energy`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Energy {
    /// heat through the flux boundary, trapezoidal in time, J
    pub heat_in: f64,
    /// the exact integral of the load model over the modelled band and [0, end], J
    pub heat_in_exact: Option<f64>,
    pub convection_out: f64,
    /// heat out by radiation, trapezoidal in time, J (nonlinear path with radiation)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub radiation_out: Option<f64>,
    /// ∫ρc(T − T₀)dΩ at the end (nonlinear path: ∫(H(T) − H(T₀))dΩ), J
    pub stored: f64,
    pub balance_residual: f64,
    pub max_step_residual: f64,
    pub time_discretisation_residual: f64,
    pub scheme_ledger: SchemeLedger,
}

/// Heat in / out / stored as the time scheme samples them.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SchemeLedger {
    pub heat_in: f64,
    pub convection_out: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub radiation_out: Option<f64>,
    pub stored: f64,
}

/// Which thermal solve ran (summary.json `thermal_solver`).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "path", rename_all = "snake_case")]
pub enum ThermalPath {
    /// C dT/dt + K T = f, factorised once per step size.
    Linear,
    /// Newton per step (temperature tables or radiation).
    Nonlinear {
        newton_iterations: usize,
        max_step_iterations: usize,
        factorizations: usize,
        step_cuts: usize,
    },
}

/// Wall times of the analysis stages, s.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AnalysisTiming {
    pub assemble: f64,
    pub factorize: f64,
    pub steps: f64,
    pub solve: f64,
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
    /// The lowest nodal temperature over all nodes and steps, K, and its time, s.
    pub min_value: f64,
    pub min_time: f64,
    /// Time average over [0, stop] of the surface-probe rise (trapezoid over all steps).
    pub surface_avg_rise: f64,
    /// Time step, s.
    pub dt: f64,
    /// Step and nodal field of the peak temperature (for stress at "peak").
    pub peak_step: usize,
    pub peak_field: Vec<f64>,
    pub energy: Energy,
    pub timing: AnalysisTiming,
    /// The linear solver used.
    pub linear_solver: &'static str,
    pub path: ThermalPath,
    /// How it was chosen.
    pub linear: LinearReport,
}

/// The step of the grid nearest to time t.
pub fn nearest_step(t: f64, dt: f64, steps: usize) -> usize {
    ((t / dt).round().max(0.0) as usize).min(steps)
}

/// The semi-discrete heat model of a setup: disc material, convection on its sets, the
/// load's flux q̂(r) g(t) on the pad band.
fn heat_model(s: &ThermalSetup) -> HeatModel<'_> {
    let i = &s.inputs;
    let space = i.load.space.clone();
    let radius_of = s.model.radius_of();
    HeatModel {
        mesh: &s.mesh,
        geometry: s.geometry,
        material: ThermalMaterial {
            conductivity: i.disc.conductivity,
            density: i.disc.density,
            specific_heat: i.disc.specific_heat,
        },
        convection: s
            .convection_sets
            .iter()
            .map(|set| ConvectionBc {
                set: set.clone(),
                film_coefficient: i.convection.film_coefficient,
                ambient: i.convection.ambient,
            })
            .collect(),
        fluxes: vec![FluxBc {
            set: "pad_band".into(),
            account: "heat_in".into(),
            spatial: Arc::new(move |x: &[f64; 3]| space.eval(radius_of(x))),
            time: i.load.time.to_fn(),
        }],
        cell_points: s.cell_points,
        face_points: s.face_points,
    }
}

/// How the linear solver of a run was chosen (summary.json `linear_choice`); the rule is
/// in docs/physics.md#linear-solver-choice.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LinearReport {
    /// `solver.linear` as given: "auto", "cholesky" or "pcg".
    pub requested: &'static str,
    /// The solver used (as `linear_solver`).
    pub method: &'static str,
    pub reason: String,
    pub dofs: usize,
    /// Stored entries of the step matrix (both triangles).
    pub matrix_nnz: usize,
    /// Values of the Cholesky factor L from the symbolic analysis (none when it was not
    /// analysed: `linear = "pcg"`, or "auto" above `auto_cholesky_limit`).
    pub factor_values: Option<usize>,
    /// Row indices of L's supernodal structure.
    pub factor_row_indices: Option<usize>,
    /// Bytes of the numeric factorisation: 8 per value plus faer's workspace.
    pub factor_bytes: Option<u64>,
    /// The largest factorisation allowed, bytes.
    pub factor_memory_limit: u64,
    /// Estimated bytes read from memory per time step with Cholesky: both triangular
    /// sweeps over L (values and row indices), the capacity mat-vec of the right-hand side
    /// (values and row indices; the θ-method adds the conduction mat-vec) and ~24 passes
    /// over n-vectors.
    pub cholesky_bytes_per_step: Option<u64>,
}

impl LinearReport {
    /// Record the Cholesky factor of the symbolic analysis.
    fn set_factor(&mut self, size: &FactorSize, scheme: Scheme) {
        self.factor_values = Some(size.values);
        self.factor_row_indices = Some(size.row_indices);
        self.factor_bytes = Some(size.bytes());
        self.cholesky_bytes_per_step = Some(cholesky_bytes_per_step(size, self.matrix_nnz, scheme));
    }
}

/// Bytes one time step with Cholesky reads, as [`LinearReport::cholesky_bytes_per_step`].
pub fn cholesky_bytes_per_step(factor: &FactorSize, matrix_nnz: usize, scheme: Scheme) -> u64 {
    let matvecs = match scheme {
        Scheme::Bdf2 => 1,
        Scheme::Theta { .. } => 2,
    };
    factor.solve_bytes() + matvecs * 16 * matrix_nnz as u64 + 24 * 8 * factor.dofs as u64
}

/// The solver for `choice` on the matrices of `pattern`, and why. "auto" takes Cholesky
/// whenever its factor fits [`FACTOR_MEMORY_LIMIT`] (measured 22–106× faster per step
/// than Jacobi-PCG from 37 k to 1.08 M dofs), PCG only when it does not fit or above an
/// explicit `auto_cholesky_limit`. The symbolic analysis done here is kept by the
/// Cholesky solver for its factorisations.
fn choose_solver(
    choice: LinearChoice,
    pattern: &Arc<SparsePattern>,
    scheme: Scheme,
) -> Result<(Box<dyn LinearSolver>, LinearReport), solver::SolverError> {
    let dofs = pattern.n();
    let mut report = LinearReport {
        requested: match choice {
            LinearChoice::Cholesky => "cholesky",
            LinearChoice::CholeskyF32 { .. } => "cholesky_f32",
            LinearChoice::Pcg { .. } => "pcg",
            LinearChoice::Auto { .. } => "auto",
        },
        method: "",
        reason: String::new(),
        dofs,
        matrix_nnz: pattern.nnz(),
        factor_values: None,
        factor_row_indices: None,
        factor_bytes: None,
        factor_memory_limit: FACTOR_MEMORY_LIMIT,
        cholesky_bytes_per_step: None,
    };
    let pcg = |tolerance: f64| -> Box<dyn LinearSolver> {
        let mut pcg = solver::pcg::Pcg::new();
        pcg.tolerance = tolerance;
        Box::new(pcg)
    };
    let f32_cg = |tolerance: f64| -> Box<dyn LinearSolver> {
        let mut pcg = solver::pcg::Pcg::with_preconditioner(Preconditioner::CholeskyF32);
        pcg.tolerance = tolerance;
        pcg.extrapolate = true;
        Box::new(pcg)
    };
    let gb = |b: u64| b as f64 / 1e9;
    let solver: Box<dyn LinearSolver> = match choice {
        LinearChoice::Pcg { tolerance } => {
            report.reason = "solver.linear = \"pcg\"".into();
            pcg(tolerance)
        }
        LinearChoice::Auto {
            tolerance,
            dof_cap: Some(cap),
        } if dofs > cap => {
            report.reason = format!("{dofs} dofs > solver.auto_cholesky_limit = {cap}");
            pcg(tolerance)
        }
        LinearChoice::CholeskyF32 { tolerance } => {
            let size = Cholesky::new().analyse(pattern)?;
            report.set_factor(&size, scheme);
            report.reason = "solver.linear = \"cholesky_f32\"".into();
            f32_cg(tolerance)
        }
        LinearChoice::Cholesky | LinearChoice::Auto { .. } => {
            let mut chol = Cholesky::new();
            let size = chol.analyse(pattern)?;
            report.set_factor(&size, scheme);
            let fits = size.bytes() <= FACTOR_MEMORY_LIMIT;
            // the f32 factor: half the values' bytes, about half the workspace
            let f32_bytes = 4 * size.values as u64 + size.workspace_bytes as u64 / 2;
            match choice {
                LinearChoice::Auto { tolerance, .. }
                    if !fits && f32_bytes <= FACTOR_MEMORY_LIMIT =>
                {
                    report.reason = format!(
                        "the Cholesky factor ({:.2} GB) exceeds the factor memory limit \
                         ({:.0} GB); its single-precision copy ({:.2} GB) fits and \
                         preconditions f64 CG",
                        gb(size.bytes()),
                        gb(FACTOR_MEMORY_LIMIT),
                        gb(f32_bytes)
                    );
                    f32_cg(tolerance)
                }
                LinearChoice::Auto { tolerance, .. } if !fits => {
                    report.reason = format!(
                        "the Cholesky factor ({:.2} GB) and its single-precision copy exceed \
                         the factor memory limit ({:.0} GB); PCG needs only the matrix",
                        gb(size.bytes()),
                        gb(FACTOR_MEMORY_LIMIT)
                    );
                    pcg(tolerance)
                }
                LinearChoice::Auto { .. } => {
                    report.reason = format!(
                        "the Cholesky factor ({:.2} GB) fits the factor memory limit \
                         ({:.0} GB)",
                        gb(size.bytes()),
                        gb(FACTOR_MEMORY_LIMIT)
                    );
                    Box::new(chol)
                }
                _ => {
                    report.reason = "solver.linear = \"cholesky\"".into();
                    Box::new(chol)
                }
            }
        }
    };
    report.method = solver.name();
    Ok((solver, report))
}

/// What the observer records at every step.
struct Recorder<'a> {
    s: &'a ThermalSetup,
    /// steps whose fields the stress pass needs besides the output steps
    keep: Vec<usize>,
    stop: f64,
    times: Vec<f64>,
    fields: Vec<(usize, f64, Vec<f64>)>,
    history: Vec<Vec<f64>>,
    max: (f64, f64, usize),
    /// the lowest nodal temperature over all steps and its time
    min: (f64, f64),
    /// ∫₀^stop (T_surface − T₀) dt by the trapezoid rule, and the previous sample
    rise_integral: f64,
    prev: (f64, f64),
    peak_field: Vec<f64>,
    peak_step: usize,
}

/// One step as the recorder sees it (from either path).
struct Step<'a> {
    step: usize,
    time: f64,
    temperature: &'a [f64],
}

impl Recorder<'_> {
    fn observe(&mut self, st: &Step) {
        let s = self.s;
        let mut row = Vec::with_capacity(s.probes.len() + 1);
        row.push(st.time);
        row.extend(s.probes.iter().map(|p| p.value(st.temperature)));
        self.history.push(row);
        let mut max_node_step = None;
        for (i, &t) in st.temperature.iter().enumerate() {
            if t > self.max.0 {
                self.max = (t, st.time, i);
                max_node_step = Some(st.step);
            }
            if t < self.min.0 {
                self.min = (t, st.time);
            }
        }
        let rise = s.surface_probe.value(st.temperature) - s.inputs.initial_temperature;
        let (prev_rise, prev_t) = self.prev;
        if st.step > 0 && prev_t < self.stop {
            let t1 = st.time.min(self.stop);
            self.rise_integral += 0.5 * (rise + prev_rise) * (t1 - prev_t);
        }
        self.prev = (rise, st.time);
        if s.inputs.stress.enabled && (max_node_step == Some(st.step) || self.peak_field.is_empty())
        {
            self.peak_field.clear();
            self.peak_field.extend_from_slice(st.temperature);
            self.peak_step = st.step;
        }
        if st.step.is_multiple_of(s.inputs.output_every)
            || st.step == s.inputs.steps
            || self.keep.contains(&st.step)
        {
            self.times.push(st.time);
            self.fields
                .push((st.step, st.time, st.temperature.to_vec()));
        }
    }
}

/// Steps whose fields the stress pass needs besides the output steps: the numeric
/// `[stress] times` and the stop time, each at its nearest step.
fn stress_steps(s: &ThermalSetup, dt: f64) -> Vec<usize> {
    let i = &s.inputs;
    if !i.stress.enabled {
        return Vec::new();
    }
    let mut steps = vec![nearest_step(
        i.load.summary.stop_time.min(i.end_time),
        dt,
        i.steps,
    )];
    for t in i.stress.times.iter().flatten() {
        if let StressTime::Seconds(x) = t {
            steps.push(nearest_step(*x, dt, i.steps));
        }
    }
    steps
}

/// The energy ledger of a finished run.
fn energy(s: &ThermalSetup, report: &TransientReport) -> Energy {
    let e = &report.energy;
    let i = &s.inputs;
    Energy {
        heat_in: e.account_trapezoid("heat_in"),
        // exact heat of the load model over [0, end] on the modelled face, in the units
        // of the geometry (planar: per metre of depth)
        heat_in_exact: s
            .flux_integral_exact
            .map(|q| q * i.load.time.integral_to(i.end_time)),
        convection_out: e.boundary_exchange_trapezoid - e.account_trapezoid("convection"),
        radiation_out: None,
        stored: e.stored,
        balance_residual: e.residual(),
        max_step_residual: report.max_residual,
        time_discretisation_residual: e.physical_residual(),
        scheme_ledger: SchemeLedger {
            heat_in: e.account("heat_in"),
            convection_out: e.boundary_exchange - e.account("convection"),
            radiation_out: None,
            stored: e.stored_scheme,
        },
    }
}

/// The energy ledger of a finished nonlinear run.
fn energy_nonlinear(s: &ThermalSetup, report: &NonlinearReport) -> Energy {
    let e = &report.energy;
    let i = &s.inputs;
    let radiates = !s.radiation.is_empty();
    Energy {
        heat_in: e.account_trapezoid("heat_in"),
        heat_in_exact: s
            .flux_integral_exact
            .map(|q| q * i.load.time.integral_to(i.end_time)),
        convection_out: e.convection_trapezoid,
        radiation_out: radiates.then_some(e.radiation_trapezoid),
        stored: e.stored,
        balance_residual: e.residual(),
        max_step_residual: report.max_residual,
        time_discretisation_residual: e.physical_residual(),
        scheme_ledger: SchemeLedger {
            heat_in: e.account("heat_in"),
            convection_out: e.convection_out,
            radiation_out: radiates.then_some(e.radiation_out),
            stored: e.stored_scheme,
        },
    }
}

/// The nonlinear model of a setup: the disc's k(T) and ρc(T) tables, convection and
/// radiation on their sets, the load's flux on the pad band.
fn nonlinear_model(s: &ThermalSetup) -> Result<NonlinearModel<'_>, solver::SolverError> {
    let lin = heat_model(s);
    let d = &s.inputs.disc;
    let table = |rows: Vec<[f64; 2]>| {
        let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r[0], r[1])).collect();
        PiecewiseLinear::new(&pts)
    };
    let mut radiation = Vec::new();
    for (emissivity, surroundings, sets) in &s.radiation {
        radiation.extend(sets.iter().map(|set| RadiationBc {
            set: set.clone(),
            emissivity: *emissivity,
            surroundings: *surroundings,
        }));
    }
    Ok(NonlinearModel {
        mesh: lin.mesh,
        geometry: lin.geometry,
        material: NonlinearMaterial {
            conductivity: table(d.conductivity_rows())?,
            heat_capacity: table(d.heat_capacity_rows())?,
        },
        convection: s
            .convection_sets
            .iter()
            .map(|set| FilmBc {
                set: set.clone(),
                film: s.inputs.film(),
                ambient: s.inputs.convection.ambient,
            })
            .collect(),
        radiation,
        fluxes: lin.fluxes,
        sources: Vec::new(),
        cell_points: lin.cell_points,
        face_points: lin.face_points,
    })
}

/// Assemble and integrate; nothing is written here.
pub fn run_thermal(ctx: &CaseContext, s: &ThermalSetup) -> Result<ThermalResult, CaseError> {
    let analysis = |e: solver::SolverError| super::model::solver_error(ctx, &s.model, e);
    let i = &s.inputs;
    let clock = Instant::now();
    // the linear path assembles once (timed here); the nonlinear path assembles at
    // every Newton iteration, inside its step time
    let mut assemble = 0.0;

    let dt = i.end_time / i.steps as f64;
    let grid = TimeGrid {
        start: 0.0,
        dt,
        steps: i.steps,
    };
    let initial = vec![i.initial_temperature; s.mesh.num_nodes()];
    let mut rec = Recorder {
        s,
        keep: stress_steps(s, dt),
        stop: i.load.summary.stop_time,
        times: Vec::new(),
        fields: Vec::new(),
        history: Vec::new(),
        max: (f64::NEG_INFINITY, 0.0, 0),
        min: (f64::INFINITY, 0.0),
        rise_integral: 0.0,
        prev: (0.0, 0.0),
        peak_field: Vec::new(),
        peak_step: 0,
    };
    let solver_name: &'static str;
    let linear: LinearReport;
    let (energy, path, factorize, steps) = if i.nonlinear() {
        let model = nonlinear_model(s).map_err(analysis)?;
        // the Newton loop builds its tangent on the mesh's pattern; the same pattern
        // here gives the solver choice and the factor estimate of the linear path
        let pattern = Arc::new(SparsePattern::from_elements(
            s.mesh.num_nodes(),
            &solver::heat::cell_dofs(&s.mesh),
        ));
        let (mut chosen, report) = choose_solver(s.linear, &pattern, i.scheme).map_err(analysis)?;
        drop(pattern);
        solver_name = chosen.name();
        linear = report;
        progress::report(Progress::Start {
            stage: "time steps",
            total: i.steps,
        });
        let mut observer = |st: &NonlinearStepState| -> Result<(), solver::SolverError> {
            rec.observe(&Step {
                step: st.step,
                time: st.time,
                temperature: st.temperature,
            });
            progress::report(Progress::Done(st.step));
            Ok(())
        };
        // modified Newton (the tangent is refactorised only when an iteration reduces
        // the residual by less than 10×), with a residual tolerance tight enough that
        // the ledger, which accumulates each step's remaining residual, stays at
        // round-off over long runs
        let options = NewtonOptions {
            max_cuts: 6,
            residual_tolerance: 1e-12,
            tangent: TangentUpdate::Reuse {
                max_contraction: 0.1,
            },
            ..Default::default()
        };
        let report = solve_nonlinear_transient(
            &model,
            &initial,
            i.scheme,
            grid,
            None,
            options,
            chosen.as_mut(),
            &mut observer,
        )
        .map_err(analysis)?;
        let path = ThermalPath::Nonlinear {
            newton_iterations: report.iterations,
            max_step_iterations: report.max_step_iterations,
            factorizations: report.factorizations,
            step_cuts: report.cuts,
        };
        let t = (report.factor_seconds, report.step_seconds);
        (energy_nonlinear(s, &report), path, t.0, t.1)
    } else {
        let system = assemble_heat(&heat_model(s)).map_err(analysis)?;
        assemble = clock.elapsed().as_secs_f64();
        let (mut chosen, report) =
            choose_solver(s.linear, &system.capacity.pattern, i.scheme).map_err(analysis)?;
        solver_name = chosen.name();
        linear = report;
        progress::report(Progress::Start {
            stage: "time steps",
            total: i.steps,
        });
        let mut observer = |st: &StepState| -> Result<(), solver::SolverError> {
            rec.observe(&Step {
                step: st.step,
                time: st.time,
                temperature: st.temperature,
            });
            progress::report(Progress::Done(st.step));
            Ok(())
        };
        let report = solve_transient(
            &system,
            &initial,
            i.scheme,
            grid,
            None,
            chosen.as_mut(),
            &mut observer,
        )
        .map_err(analysis)?;
        let t = (report.factor_seconds, report.step_seconds);
        (energy(s, &report), ThermalPath::Linear, t.0, t.1)
    };
    progress::report(Progress::Finish);
    let solve = clock.elapsed().as_secs_f64() - assemble;
    Ok(ThermalResult {
        surface_avg_rise: rec.rise_integral / rec.stop.min(i.end_time),
        times: rec.times,
        fields: rec.fields,
        history: rec.history,
        max_value: rec.max.0,
        max_time: rec.max.1,
        max_node: rec.max.2,
        min_value: rec.min.0,
        min_time: rec.min.1,
        dt,
        peak_step: rec.peak_step,
        peak_field: rec.peak_field,
        energy,
        timing: AnalysisTiming {
            assemble,
            factorize,
            steps,
            solve,
        },
        linear_solver: solver_name,
        path,
        linear,
    })
}
