//! The transient analysis of a thermal model: assemble (solver::heat), integrate
//! (solver::transient) with an observer that records the probes, the extremes and the
//! output fields in memory, and close the energy ledger. Nothing is written here.
//!
//! ```text
//!     C dT/dt + K T = f(t)       C = ∫ ρc NᵀN dΩ,  K = ∫ Bᵀ k B dΩ + ∫_Γc h NᵀN dΓ,
//!                                f = ∫_Γc h T∞ N dΓ + ∫_pad q̂ g(t) N dΓ
//! ```

use super::model::ThermalSetup;
use super::resolve::{CgSettings, LinearChoice, Segment};
use super::schema::StressTime;
use crate::progress::{self, Progress};
use crate::{CaseContext, CaseError};
use serde::Serialize;
use solver::heat::{assemble_heat, ConvectionBc, FluxBc, HeatModel, ThermalMaterial};
use solver::linsolve::{Cholesky, FactorSize, LinearSolver, FACTOR_MEMORY_LIMIT};
use solver::nonlinear::{
    solve_nonlinear_transient_with, FilmBc, NewtonOptions, NonlinearMaterial, NonlinearModel,
    NonlinearReport, NonlinearStepState, PiecewiseLinear, RadiationBc, TangentUpdate,
};
use solver::pmg::{CoarseMap, TwoLevel};
use solver::sparse::SparsePattern;
use solver::transient::Scheme;
use solver::transient::{solve_transient, StepState, TransientReport};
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
    /// heat out through prescribed temperatures (mesh cases with `[[temperature]]`), J
    /// (steady: W)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub prescribed_out: Option<f64>,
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
    /// K T = f̄ (analysis = "steady"; the energy ledger holds powers, W).
    Steady,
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
    /// The highest temperature of each node over the run (with `[[material_set]]`, for
    /// the checks per material; empty otherwise).
    pub node_max: Vec<f64>,
    pub energy: Energy,
    pub timing: AnalysisTiming,
    /// The linear solver used.
    pub linear_solver: &'static str,
    pub path: ThermalPath,
    /// How it was chosen.
    pub linear: LinearReport,
    /// The per-phase and per-repetition tables of a duty cycle.
    pub duty: Option<DutyResult>,
}

/// The step of the grid nearest to time t.
pub fn nearest_step(t: f64, dt: f64, steps: usize) -> usize {
    ((t / dt).round().max(0.0) as usize).min(steps)
}

/// The semi-discrete heat model of a setup: disc material, convection on its sets, the
/// load's flux q̂(r) g(t) on the pad band.
fn heat_model(s: &ThermalSetup, flux: solver::heat::TimeFn) -> HeatModel<'_> {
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
            .convection
            .iter()
            .map(|c| ConvectionBc {
                set: c.set.clone(),
                film_coefficient: c.film_coefficient,
                ambient: c.ambient,
            })
            .collect(),
        fluxes: vec![FluxBc {
            set: "pad_band".into(),
            account: "heat_in".into(),
            spatial: Arc::new(move |x: &[f64; 3]| space.eval(radius_of(x))),
            time: flux,
        }],
        cell_points: s.cell_points,
        face_points: s.face_points,
    }
}

/// The capacity matrix C = ∫ ρc NᵀN dΩ of the linear model (each cell's material), as
/// the time steps use it.
pub fn capacity_matrix(s: &ThermalSetup) -> Result<solver::sparse::SymMatrix, solver::SolverError> {
    Ok(assemble_setup(s, &heat_model(s, Arc::new(|_| 0.0)))?.capacity)
}

/// C, K and the loads of `model`, with each cell's material where the setup has them.
fn assemble_setup(
    s: &ThermalSetup,
    model: &HeatModel,
) -> Result<solver::heat::HeatSystem, solver::SolverError> {
    assemble_setup_on(s, model, None)
}

/// [`assemble_setup`] on `pattern` if it is the mesh's ([`solver::heat::assemble_heat_on`]).
fn assemble_setup_on(
    s: &ThermalSetup,
    model: &HeatModel,
    pattern: Option<Arc<SparsePattern>>,
) -> Result<solver::heat::HeatSystem, solver::SolverError> {
    let cells = s.cell_materials.as_ref().map(|c| c.thermal());
    solver::heat::assemble_heat_on(model, cells.as_deref(), pattern)
}

/// How the linear solver of a run was chosen (summary.json `linear_choice`); the rule is
/// in docs/physics.md#linear-solver-choice.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LinearReport {
    /// `solver.linear` as given: "auto", "cholesky", "cholesky_f32", "multigrid" or "pcg".
    pub requested: &'static str,
    /// The solver used (as `linear_solver`).
    pub method: &'static str,
    pub reason: String,
    pub dofs: usize,
    /// Nonzeros of the step matrix (both triangles; the upper one is stored).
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
    /// sweeps over L (values and 32-bit row indices), the capacity mat-vec of the
    /// right-hand side (its upper triangle, 12 B per stored entry; the θ-method adds the
    /// conduction mat-vec) and ~24 passes over n-vectors.
    pub cholesky_bytes_per_step: Option<u64>,
    /// Bytes of the single-precision factorisation (4 per value plus workspace).
    pub f32_factor_bytes: Option<u64>,
    /// Estimated bytes per step of CG preconditioned by the f32 factor
    /// ([`F32_ITERATIONS`] iterations).
    pub f32_bytes_per_step: Option<u64>,
    /// Estimated peak memory of the run with the f64 factor and with the f32 factor.
    pub cholesky_peak_bytes: Option<u64>,
    pub f32_peak_bytes: Option<u64>,
    /// `solver.memory_limit_gb` in bytes, when given.
    pub memory_limit: Option<u64>,
    /// Mean CG iterations per solve, for the iterative solvers (after the run).
    pub iterations_per_solve: Option<f64>,
    /// Bytes of earlier Cholesky factorisations the run may keep for reuse (a duty
    /// cycle's segments return to the same step sizes; [`kept_factor_budget`]).
    pub kept_factor_bytes: Option<u64>,
    /// Multigrid CG: the coarse dofs (the cells' corner nodes) and the values of their
    /// Cholesky factor.
    pub coarse_dofs: Option<usize>,
    pub coarse_factor_values: Option<usize>,
    /// Multigrid CG: the estimated peak memory of the run and bytes read per step
    /// ([`multigrid_peak_bytes`], [`multigrid_bytes_per_step`]).
    pub multigrid_peak_bytes: Option<u64>,
    pub multigrid_bytes_per_step: Option<u64>,
    /// `solver.projection`: the most earlier solutions the CG predictor projects on
    /// (none with `linear = "cholesky"`); the estimated CG peaks count their vectors.
    pub projection: Option<usize>,
}

/// Most bytes of earlier factorisations a duty cycle keeps: 1 GB.
pub const KEPT_FACTORS_LIMIT: u64 = 1_000_000_000;

/// The bytes of earlier factorisations a run of `segments` uniform segments keeps: none
/// for one segment (its backward-Euler start is not needed again, and keeping it would
/// hold two factors at once), else room for five more factors of `size` (a three-phase
/// cycle with BDF2 uses six step matrices), at most [`KEPT_FACTORS_LIMIT`] and at most
/// what `memory_limit` leaves beside the run's estimated peak.
pub fn kept_factor_budget(size: &FactorSize, segments: usize, memory_limit: Option<u64>) -> u64 {
    if segments <= 1 {
        return 0;
    }
    let budget = (5 * 8 * size.values as u64).min(KEPT_FACTORS_LIMIT);
    match memory_limit {
        Some(m) => budget.min(m.saturating_sub(size.peak_bytes(false))),
        None => budget,
    }
}

impl LinearReport {
    /// Bytes of the CG projection basis.
    fn basis_bytes(&self) -> u64 {
        super::resolve::projection_bytes(self.projection.unwrap_or(0), self.dofs)
    }

    /// Record the Cholesky factor of the symbolic analysis.
    fn set_factor(&mut self, size: &FactorSize, scheme: Scheme) {
        self.factor_values = Some(size.values);
        self.factor_row_indices = Some(size.row_indices);
        self.factor_bytes = Some(size.bytes());
        self.cholesky_bytes_per_step = Some(cholesky_bytes_per_step(size, self.matrix_nnz, scheme));
        self.f32_factor_bytes = Some(size.f32_bytes());
        self.f32_bytes_per_step = Some(f32_bytes_per_step(size, scheme));
        self.cholesky_peak_bytes = Some(size.peak_bytes(false));
        self.f32_peak_bytes = Some(size.f32_peak_bytes(self.basis_bytes()));
    }

    /// Record the coarse level of multigrid CG and its estimates.
    fn set_multigrid(&mut self, coarse: &FactorSize, scheme: Scheme) {
        self.coarse_dofs = Some(coarse.dofs);
        self.coarse_factor_values = Some(coarse.values);
        self.multigrid_peak_bytes = Some(multigrid_peak_bytes(
            self.dofs,
            self.matrix_nnz,
            coarse,
            self.basis_bytes(),
        ));
        self.multigrid_bytes_per_step = Some(multigrid_bytes_per_step(
            self.dofs,
            self.matrix_nnz,
            coarse,
            scheme,
        ));
    }
}

/// Estimated CG iterations per step of multigrid CG on `dofs` dofs, to the default
/// tolerance 1e-12, warm-started from the extrapolated previous steps: 10.4 (n / 36 916)^⅓,
/// through the 10.4 and 32.6 iterations measured on the vented sector at 36 916 and
/// 1 082 603 dofs with the linear predictor (14.4 at 222 584); with the quadratic one
/// 6.7, 9.5 and 29.3 (the last over 20 steps), so it errs high (README "Large models").
/// They grow with n because the
/// sector's bricks flatten as the mesh is refined at a fixed two layers, and the modes
/// that vary across a layer are neither smooth for the corner field nor stiff for the
/// smoother (docs/physics.md#linear-solver-choice).
pub fn multigrid_iterations(dofs: usize) -> u64 {
    (10.4 * (dofs as f64 / 36_916.0).cbrt()).ceil().max(1.0) as u64
}

/// Estimated peak bytes of a linear transient with multigrid CG, at the preconditioner's
/// setup: the upper-triangle pattern, C, K and A of [`FactorSize::peak_bytes`] (28 B
/// per stored entry), the coarse pattern and matrix (12 B per stored entry) and its
/// factor, the prolongation and its transpose (16 B per fine dof), 36 n-vectors (of
/// the stepping, CG, the cycle and the mat-vecs' block vectors) and the rest of the run
/// ([`solver::linsolve::run_bytes`]). The CG projection basis of `basis` bytes fills
/// during the stepping, after the coarse factorisation's workspace and the four vectors
/// of the λ_max estimate are freed: the peak holds the larger of the two.
pub fn multigrid_peak_bytes(
    dofs: usize,
    matrix_nnz: usize,
    coarse: &FactorSize,
    basis: u64,
) -> u64 {
    let (n, upper) = (dofs as u64, (matrix_nnz + dofs) as u64 / 2);
    let setup = coarse.workspace_bytes as u64 + 4 * 8 * n;
    28 * upper
        + 12 * coarse.upper_values()
        + 8 * coarse.values as u64
        + 16 * n
        + 32 * 8 * n
        + solver::linsolve::run_bytes(dofs)
        + setup.max(basis)
}

/// Bytes one step of multigrid CG reads: per iteration the CG mat-vec and the 2 · degree
/// mat-vecs of the cycle with A's upper triangle (12 B per stored entry), one coarse
/// solve and ~30 vector passes; the right-hand side's mat-vecs as with Cholesky.
pub fn multigrid_bytes_per_step(
    dofs: usize,
    matrix_nnz: usize,
    coarse: &FactorSize,
    scheme: Scheme,
) -> u64 {
    let (n, nnz) = (dofs as u64, matrix_nnz as u64);
    let matvecs = 1 + 2 * solver::pmg::DEFAULT_DEGREE as u64;
    let upper = (nnz + n) / 2;
    multigrid_iterations(dofs) * (matvecs * 12 * upper + coarse.solve_bytes() + 30 * 8 * n)
        + 2 * 12 * upper
        + rhs_matvecs(scheme) * 12 * upper
}

fn rhs_matvecs(scheme: Scheme) -> u64 {
    match scheme {
        Scheme::Bdf2 => 1,
        Scheme::Theta { .. } => 2,
    }
}

/// Bytes one time step with Cholesky reads, as [`LinearReport::cholesky_bytes_per_step`].
pub fn cholesky_bytes_per_step(factor: &FactorSize, matrix_nnz: usize, scheme: Scheme) -> u64 {
    let upper = (matrix_nnz + factor.dofs) as u64 / 2;
    factor.solve_bytes() + rhs_matvecs(scheme) * 12 * upper + 24 * 8 * factor.dofs as u64
}

/// CG iterations per step with the f32 factor as preconditioner, as the "auto" rule
/// weighs them: 2, as measured with the linear predictor 2Tⁿ − Tⁿ⁻¹ (vented sector,
/// 200 BDF2 steps). With the quadratic predictor it takes 1.06, but its steps are no
/// faster than the f64 factor's, so the weight is kept and "auto" prefers the f64 factor
/// whenever it fits (docs/physics.md#linear-solver-choice).
pub const F32_ITERATIONS: u64 = 2;

/// Bytes one time step of the f32-factor CG reads: per iteration both f32 sweeps and
/// one mat-vec with A's upper triangle (12 B per entry), two more mat-vecs for the
/// true residuals at the start and the end, the right-hand side's mat-vecs as with
/// Cholesky, and ~24 + 10 per iteration vector passes.
pub fn f32_bytes_per_step(factor: &FactorSize, scheme: Scheme) -> u64 {
    let (n, nnz, k) = (
        factor.dofs as u64,
        factor.matrix_values as u64,
        F32_ITERATIONS,
    );
    let upper = (nnz + n) / 2;
    k * factor.f32_solve_bytes()
        + (k + 2) * 12 * upper
        + rhs_matvecs(scheme) * 12 * upper
        + (24 + 10 * k) * 8 * n
}

/// The solver "auto" picks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AutoMethod {
    Cholesky,
    CholeskyF32,
    Multigrid,
}

/// The rule of `solver.linear = "auto"` (docs/physics.md#linear-solver-choice): of the
/// f64 and the f32 factor, those whose factorisation fits [`FACTOR_MEMORY_LIMIT`] and
/// whose estimated peak fits `memory_limit` (if given) qualify; the one with fewer
/// estimated bytes per step is taken (the f64 factor on a tie), multigrid-preconditioned
/// CG when neither qualifies. Also the reason, for `linear_choice.reason`.
pub fn auto_method(
    size: &FactorSize,
    scheme: Scheme,
    memory_limit: Option<u64>,
    basis: u64,
) -> (AutoMethod, String) {
    let gb = |b: u64| b as f64 / 1e9;
    let (peak64, peak32) = (size.peak_bytes(false), size.f32_peak_bytes(basis));
    let fits = |factor: u64, peak: u64| {
        factor <= FACTOR_MEMORY_LIMIT && memory_limit.is_none_or(|l| peak <= l)
    };
    let (ok64, ok32) = (fits(size.bytes(), peak64), fits(size.f32_bytes(), peak32));
    let (step64, step32) = (
        cholesky_bytes_per_step(size, size.matrix_values, scheme),
        f32_bytes_per_step(size, scheme),
    );
    let limit = match memory_limit {
        Some(l) => format!("the memory limit ({:.2} GB)", gb(l)),
        None => format!(
            "the factor memory limit ({:.0} GB)",
            gb(FACTOR_MEMORY_LIMIT)
        ),
    };
    let costs = format!(
        "f64 factor {:.2} GB, peak ≈ {:.2} GB, {:.0} MB/step; f32 factor {:.2} GB, \
         peak ≈ {:.2} GB, {:.0} MB/step",
        gb(size.bytes()),
        gb(peak64),
        step64 as f64 / 1e6,
        gb(size.f32_bytes()),
        gb(peak32),
        step32 as f64 / 1e6
    );
    match (ok64, ok32) {
        (true, ok32) if !ok32 || step64 <= step32 => (
            AutoMethod::Cholesky,
            format!("the f64 Cholesky factor fits {limit} and reads the fewest bytes per step ({costs})"),
        ),
        (_, true) => (
            AutoMethod::CholeskyF32,
            format!(
                "the single-precision factor, as preconditioner of f64 CG, {} ({costs})",
                if ok64 {
                    "reads fewer bytes per step".to_string()
                } else {
                    format!("fits {limit} where the f64 factor does not")
                }
            ),
        ),
        _ => (
            AutoMethod::Multigrid,
            format!(
                "neither factor fits {limit}; multigrid CG needs the matrix and the factor \
                 of the corner field only ({costs})"
            ),
        ),
    }
}

/// The solver for `choice` on the matrices of `pattern` (of `mesh`'s nodes), and why.
/// "auto" follows [`auto_method`]; an explicit `auto_cholesky_limit` below the dofs sends
/// it to multigrid CG without the fine analysis. The symbolic analysis done here is kept
/// by the Cholesky solver for its factorisations.
fn choose_solver(
    choice: LinearChoice,
    pattern: &Arc<SparsePattern>,
    mesh: &mesh::Mesh,
    (scheme, segments): (Scheme, usize),
    analysed: Option<Cholesky>,
) -> Result<(Box<dyn LinearSolver>, LinearReport), solver::SolverError> {
    // a Cholesky that analysed this very pattern `Arc` answers `analyse` from its cache
    let mut analysed = analysed;
    let mut cholesky = move || analysed.take().unwrap_or_default();
    let dofs = pattern.n();
    let mut report = LinearReport {
        requested: match choice {
            LinearChoice::Cholesky => "cholesky",
            LinearChoice::CholeskyF32 { .. } => "cholesky_f32",
            LinearChoice::Multigrid { .. } => "multigrid",
            LinearChoice::Pcg { .. } => "pcg",
            LinearChoice::Auto { .. } => "auto",
        },
        method: "",
        reason: String::new(),
        dofs,
        matrix_nnz: pattern.nonzeros(),
        factor_values: None,
        factor_row_indices: None,
        factor_bytes: None,
        factor_memory_limit: FACTOR_MEMORY_LIMIT,
        cholesky_bytes_per_step: None,
        f32_factor_bytes: None,
        f32_bytes_per_step: None,
        cholesky_peak_bytes: None,
        f32_peak_bytes: None,
        memory_limit: match choice {
            LinearChoice::Auto { memory_limit, .. } => memory_limit,
            _ => None,
        },
        iterations_per_solve: None,
        kept_factor_bytes: None,
        coarse_dofs: None,
        coarse_factor_values: None,
        multigrid_peak_bytes: None,
        multigrid_bytes_per_step: None,
        projection: choice.cg().map(|cg| cg.projection),
    };
    let keep = |chol: &mut Cholesky, size: &FactorSize, report: &mut LinearReport| {
        let bytes = kept_factor_budget(size, segments, report.memory_limit);
        chol.keep_factors(bytes);
        report.kept_factor_bytes = Some(bytes);
    };
    let pcg = |cg: CgSettings| -> Box<dyn LinearSolver> {
        let mut pcg = solver::pcg::Pcg::new();
        cg.configure(&mut pcg);
        Box::new(pcg)
    };
    // the f32 factor takes over the analysed `Cholesky` (no second AMD ordering); with
    // `fallback` ("auto"), the two-level cycle on the corner field of `mesh` takes over
    // if the f32 factor breaks down
    let f32_cg = |cg: CgSettings, analysed: Cholesky, fallback: bool| -> Box<dyn LinearSolver> {
        let mut pcg = solver::pcg::Pcg::with_f32_factor(
            solver::linsolve::CholeskyF32::from_analysis(analysed),
        );
        if fallback {
            if let Ok(map) = CoarseMap::from_mesh(mesh) {
                pcg = pcg.or_two_level_on_breakdown(TwoLevel::new(map));
            }
        }
        cg.configure(&mut pcg);
        pcg.extrapolate = true;
        Box::new(pcg)
    };
    // CG preconditioned by the two-level cycle on the corner field of `mesh`
    let multigrid = |cg: CgSettings,
                     report: &mut LinearReport|
     -> Result<Box<dyn LinearSolver>, solver::SolverError> {
        let mut two_level = TwoLevel::new(CoarseMap::from_mesh(mesh)?);
        let coarse = two_level.analyse()?;
        report.set_multigrid(&coarse, scheme);
        let mut pcg = solver::pcg::Pcg::with_two_level(two_level);
        cg.configure(&mut pcg);
        pcg.extrapolate = true;
        Ok(Box::new(pcg))
    };
    let solver: Box<dyn LinearSolver> = match choice {
        LinearChoice::Pcg { cg } => {
            report.reason = "solver.linear = \"pcg\"".into();
            pcg(cg)
        }
        LinearChoice::Multigrid { cg } => {
            report.reason = "solver.linear = \"multigrid\"".into();
            multigrid(cg, &mut report)?
        }
        LinearChoice::Auto {
            cg,
            dof_cap: Some(cap),
            ..
        } if dofs > cap => {
            report.reason = format!("{dofs} dofs > solver.auto_cholesky_limit = {cap}");
            multigrid(cg, &mut report)?
        }
        LinearChoice::CholeskyF32 { cg } => {
            let mut chol = cholesky();
            let size = chol.analyse(pattern)?;
            report.set_factor(&size, scheme);
            report.reason = "solver.linear = \"cholesky_f32\"".into();
            f32_cg(cg, chol, false)
        }
        LinearChoice::Cholesky => {
            let mut chol = cholesky();
            let size = chol.analyse(pattern)?;
            report.set_factor(&size, scheme);
            report.reason = "solver.linear = \"cholesky\"".into();
            keep(&mut chol, &size, &mut report);
            Box::new(chol)
        }
        LinearChoice::Auto {
            cg, memory_limit, ..
        } => {
            let mut chol = cholesky();
            let size = chol.analyse(pattern)?;
            report.set_factor(&size, scheme);
            let basis = cg.projection_bytes(dofs);
            let (method, reason) = auto_method(&size, scheme, memory_limit, basis);
            report.reason = reason;
            match method {
                AutoMethod::Cholesky => {
                    keep(&mut chol, &size, &mut report);
                    Box::new(chol)
                }
                AutoMethod::CholeskyF32 => f32_cg(cg, chol, true),
                AutoMethod::Multigrid => {
                    // the fine analysis is not needed any more
                    drop(chol);
                    multigrid(cg, &mut report)?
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
    /// per-node maxima (only with a material per cell)
    node_max: Vec<f64>,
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
        for (m, &t) in self.node_max.iter_mut().zip(st.temperature) {
            *m = m.max(t);
        }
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
fn stress_steps(s: &ThermalSetup) -> Vec<usize> {
    let i = &s.inputs;
    if !i.stress.enabled {
        return Vec::new();
    }
    let mut steps = vec![i.nearest_step(i.load.summary.stop_time.min(i.end_time))];
    for t in i.stress.times.iter().flatten() {
        if let StressTime::Seconds(x) = t {
            steps.push(i.nearest_step(*x));
        }
    }
    steps
}

/// The energy ledger of a finished run (or segment, whose ∫ g dt is `flux_integral`).
fn energy(s: &ThermalSetup, report: &TransientReport, flux_integral: f64) -> Energy {
    let e = &report.energy;
    Energy {
        heat_in: e.account_trapezoid("heat_in"),
        // exact heat of the load model over [0, end] on the modelled face, in the units
        // of the geometry (planar: per metre of depth)
        heat_in_exact: s.flux_integral_exact.map(|q| q * flux_integral),
        convection_out: e.boundary_exchange_trapezoid - e.account_trapezoid("convection"),
        radiation_out: None,
        prescribed_out: s.prescribed.as_ref().map(|_| -e.prescribed),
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

/// The ledger of a steady solve, in watts: heat in by the flux, out by convection, out
/// through the prescribed temperatures (the reactions), and the relative residual of
/// in − out (round-off when the solve is right). With K T = f and 1ᵀK_cond = 0,
/// 1ᵀ(K T − f_conv) is the convected power, and (K T − f) at the prescribed nodes is the
/// power they supply.
fn steady_energy(sys: &solver::heat::HeatSystem, t: &[f64]) -> Energy {
    let n = sys.n();
    let mut kt = vec![0.0; n];
    sys.stiffness.mul_vec(t, &mut kt);
    let mut heat_in = 0.0;
    let mut f_conv = 0.0;
    let mut f = vec![0.0; n];
    for l in &sys.loads {
        let g = (l.time)(0.0);
        let sum: f64 = l.vector.iter().sum::<f64>() * g;
        if l.account == "heat_in" {
            heat_in += sum;
        } else {
            f_conv += sum;
        }
        for (fi, v) in f.iter_mut().zip(&l.vector) {
            *fi += g * v;
        }
    }
    let total_kt: f64 = kt.iter().sum();
    let convection_out = total_kt - f_conv;
    // the residual of every equation: zero at free nodes, the reaction at prescribed ones
    // heat supplied at the prescribed nodes
    let supplied: f64 = kt.iter().zip(&f).map(|(a, b)| a - b).sum();
    let scale = heat_in
        .abs()
        .max(convection_out.abs())
        .max(supplied.abs())
        .max(1e-300);
    let residual = (heat_in + supplied - convection_out) / scale;
    Energy {
        heat_in,
        heat_in_exact: None,
        convection_out,
        radiation_out: None,
        prescribed_out: Some(-supplied),
        stored: 0.0,
        balance_residual: residual,
        max_step_residual: residual,
        time_discretisation_residual: 0.0,
        scheme_ledger: SchemeLedger {
            heat_in,
            convection_out,
            radiation_out: None,
            stored: 0.0,
        },
    }
}

/// The energy ledger of a finished nonlinear run.
fn energy_nonlinear(s: &ThermalSetup, report: &NonlinearReport, flux_integral: f64) -> Energy {
    let e = &report.energy;
    let radiates = !s.radiation.is_empty();
    Energy {
        heat_in: e.account_trapezoid("heat_in"),
        heat_in_exact: s.flux_integral_exact.map(|q| q * flux_integral),
        convection_out: e.convection_trapezoid,
        radiation_out: radiates.then_some(e.radiation_trapezoid),
        prescribed_out: s.prescribed.as_ref().map(|_| -e.prescribed),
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

/// The nonlinear model of a setup: the k(T) and ρc(T) tables of the disc's material and
/// of each `[[material_set]]`'s, convection and radiation on their sets, the load's flux
/// on the pad band.
fn nonlinear_model<'a>(
    s: &'a ThermalSetup,
    seg: &Segment,
) -> Result<NonlinearModel<'a>, solver::SolverError> {
    let lin = heat_model(s, seg.flux.clone());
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
    let material = |m: &materials::Material| -> Result<NonlinearMaterial, solver::SolverError> {
        Ok(NonlinearMaterial {
            conductivity: table(m.conductivity_rows())?,
            heat_capacity: table(m.heat_capacity_rows())?,
        })
    };
    // `CellMaterials::materials[0]` is the disc's, as `NonlinearModel::material`
    let cell_materials = match &s.cell_materials {
        Some(c) => Some(Arc::new(solver::nonlinear::CellMaterials {
            of_cell: c.of_cell.clone(),
            others: c.materials[1..]
                .iter()
                .map(material)
                .collect::<Result<_, _>>()?,
        })),
        None => None,
    };
    Ok(NonlinearModel {
        mesh: lin.mesh,
        geometry: lin.geometry,
        material: material(d)?,
        cell_materials,
        convection: s
            .convection
            .iter()
            .map(|c| FilmBc {
                set: c.set.clone(),
                film: match &s.model {
                    super::Model::Mesh(_) => match &c.speed_law {
                        // the segment's film is the vehicle speed V(t) here (the unit law
                        // of `MeshDoc::split`)
                        Some(law) => {
                            let (h, k, n, speed) = (
                                c.film_coefficient,
                                law.coefficient,
                                law.exponent,
                                seg.film.clone(),
                            );
                            Arc::new(move |t| {
                                let v = speed(t);
                                if v > 0.0 {
                                    h + k * v.powf(n)
                                } else {
                                    h
                                }
                            })
                        }
                        None => {
                            let h = c.film_coefficient;
                            Arc::new(move |_| h)
                        }
                    },
                    _ => seg.film.clone(),
                },
                ambient: c.ambient,
            })
            .collect(),
        radiation,
        fluxes: lin.fluxes,
        sources: Vec::new(),
        cell_points: lin.cell_points,
        face_points: lin.face_points,
    })
}

/// Sum the ledgers of consecutive segments: flows and stored energies add (each
/// segment's stored energy is relative to its own start), the residuals are recomputed
/// from the sums over the largest term.
pub fn sum_energy(parts: &[Energy]) -> Energy {
    let sum = |f: &dyn Fn(&Energy) -> f64| parts.iter().map(f).sum::<f64>();
    let opt = |f: &dyn Fn(&Energy) -> Option<f64>| -> Option<f64> {
        parts.iter().map(f).sum::<Option<f64>>()
    };
    let scheme = SchemeLedger {
        heat_in: sum(&|e| e.scheme_ledger.heat_in),
        convection_out: sum(&|e| e.scheme_ledger.convection_out),
        radiation_out: opt(&|e| e.scheme_ledger.radiation_out),
        stored: sum(&|e| e.scheme_ledger.stored),
    };
    let (heat_in, convection_out, radiation_out, stored) = (
        sum(&|e| e.heat_in),
        sum(&|e| e.convection_out),
        opt(&|e| e.radiation_out),
        sum(&|e| e.stored),
    );
    let relative = |net: f64, stored: f64, terms: &[f64]| {
        let scale = terms.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        if scale == 0.0 {
            0.0
        } else {
            (stored - net).abs() / scale
        }
    };
    // heat out through prescribed temperatures (one number for both ledgers)
    let prescribed_out = opt(&|e| e.prescribed_out);
    let p = prescribed_out.unwrap_or(0.0);
    let rs = scheme.radiation_out.unwrap_or(0.0);
    let balance_residual = relative(
        scheme.heat_in - scheme.convection_out - rs - p,
        scheme.stored,
        &[scheme.heat_in, scheme.convection_out, rs, p, scheme.stored],
    );
    let r = radiation_out.unwrap_or(0.0);
    let time_discretisation_residual = relative(
        heat_in - convection_out - r - p,
        stored,
        &[heat_in, convection_out, r, p, stored],
    );
    Energy {
        heat_in,
        heat_in_exact: opt(&|e| e.heat_in_exact),
        convection_out,
        radiation_out,
        prescribed_out,
        stored,
        balance_residual,
        max_step_residual: parts
            .iter()
            .map(|e| e.max_step_residual)
            .fold(0.0, f64::max),
        time_discretisation_residual,
        scheme_ledger: scheme,
    }
}

/// One phase of a duty cycle as run (summary.json `duty_cycle.phases`, `phases.csv`).
/// Heats are J on the modelled geometry (planar strip: per metre of depth).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PhaseRow {
    pub repetition: usize,
    pub phase: usize,
    pub kind: super::cycle::PhaseKind,
    pub start: f64,
    pub end: f64,
    pub speed_start_kmph: f64,
    pub speed_end_kmph: f64,
    pub steps: usize,
    /// the highest nodal temperature over the phase (its start included), K, and when
    pub peak_temperature: f64,
    pub peak_time: f64,
    /// at the end of the phase: the highest nodal, the volume-mean and the `surface`
    /// probe temperature, K
    pub end_max_temperature: f64,
    pub end_mean_temperature: f64,
    pub end_surface_temperature: f64,
    pub energy: Energy,
}

/// One repetition of a duty cycle (summary.json `duty_cycle.repetitions`): its peak and
/// the ledger summed over its phases.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RepetitionRow {
    pub repetition: usize,
    pub peak_temperature: f64,
    pub peak_time: f64,
    pub end_mean_temperature: f64,
    pub end_max_temperature: f64,
    pub energy: Energy,
}

/// The per-phase and per-repetition tables of a duty cycle.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DutyResult {
    pub repeat: usize,
    pub phases: Vec<PhaseRow>,
    pub repetitions: Vec<RepetitionRow>,
}

/// Group the phase rows by repetition.
fn repetitions(phases: &[PhaseRow]) -> Vec<RepetitionRow> {
    let mut out: Vec<RepetitionRow> = Vec::new();
    let mut start = 0;
    while start < phases.len() {
        let r = phases[start].repetition;
        let end = start
            + phases[start..]
                .iter()
                .take_while(|p| p.repetition == r)
                .count();
        let group = &phases[start..end];
        let peak = group
            .iter()
            .max_by(|a, b| a.peak_temperature.total_cmp(&b.peak_temperature))
            .expect("a repetition has a phase");
        let last = &group[group.len() - 1];
        let energies: Vec<Energy> = group.iter().map(|p| p.energy.clone()).collect();
        out.push(RepetitionRow {
            repetition: r,
            peak_temperature: peak.peak_temperature,
            peak_time: peak.peak_time,
            end_mean_temperature: last.end_mean_temperature,
            end_max_temperature: last.end_max_temperature,
            energy: sum_energy(&energies),
        });
        start = end;
    }
    out
}

/// ∫ N_i dΩ of every node (the volume weights of the mean temperature).
fn volume_weights(s: &ThermalSetup) -> Result<Vec<f64>, solver::SolverError> {
    let unit = HeatModel {
        material: ThermalMaterial {
            conductivity: 1.0,
            density: 1.0,
            specific_heat: 1.0,
        },
        convection: Vec::new(),
        fluxes: Vec::new(),
        ..heat_model(s, Arc::new(|_| 0.0))
    };
    Ok(assemble_heat(&unit)?.capacity.row_sums())
}

/// What one segment's solve hands back.
struct SegmentRun {
    energy: Energy,
    nonlinear: Option<NonlinearReport>,
    factorize: f64,
    steps: f64,
}

/// Assemble and integrate; nothing is written here. A duty cycle is integrated phase by
/// phase (one uniform segment each, restarting the scheme), the recorder seeing one
/// continuous run.
pub fn run_thermal(ctx: &CaseContext, s: &ThermalSetup) -> Result<ThermalResult, CaseError> {
    run_thermal_analysed(ctx, s, None)
}

/// [`run_thermal`] starting from the estimate's pattern and symbolic analysis (the same
/// mesh's; not repeated).
pub fn run_thermal_analysed(
    ctx: &CaseContext,
    s: &ThermalSetup,
    analysed: Option<super::estimate::Analysis>,
) -> Result<ThermalResult, CaseError> {
    let (hint, analysed) = match analysed {
        Some(a) => (Some(a.pattern), Some(a.cholesky)),
        None => (None, None),
    };
    let analysis = |e: solver::SolverError| super::model::solver_error(ctx, &s.model, e);
    let i = &s.inputs;
    let clock = Instant::now();
    // the linear path assembles once (timed here); the nonlinear path assembles at
    // every Newton iteration, inside its step time
    let mut assemble = 0.0;
    let segments = i.segments();
    // the step of the recorder: the largest of the segments with heat input (the one
    // the sanity checks judge), or of all
    let heated = segments.iter().any(|g| g.flux_integral != 0.0);
    let dt = segments
        .iter()
        .filter(|g| !heated || g.flux_integral != 0.0)
        .map(|g| g.grid.dt)
        .fold(0.0, f64::max);
    let mut rec = Recorder {
        s,
        keep: stress_steps(s),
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
        node_max: match s.cell_materials {
            Some(_) => vec![f64::NEG_INFINITY; s.mesh.num_nodes()],
            None => Vec::new(),
        },
    };
    let weights = match i.cycle {
        Some(_) => Some(volume_weights(s).map_err(analysis)?),
        None => None,
    };
    if s.steady {
        // K T = f̄: the steady model carries the load's mean over [0, end]
        let mean = i.load.time.integral_to(i.end_time) / i.end_time;
        let model = heat_model(s, Arc::new(move |_| mean));
        let system = assemble_setup_on(s, &model, hint).map_err(analysis)?;
        assemble = clock.elapsed().as_secs_f64();
        let (mut chosen, linear) = choose_solver(
            s.linear,
            &system.capacity.pattern,
            &s.mesh,
            (i.scheme, 1),
            analysed,
        )
        .map_err(analysis)?;
        let t0 = Instant::now();
        let field =
            solver::transient::solve_steady(&system, 0.0, s.prescribed.as_ref(), chosen.as_mut())
                .map_err(analysis)?;
        let factorize = t0.elapsed().as_secs_f64();
        rec.observe(&Step {
            step: 0,
            time: 0.0,
            temperature: &field,
        });
        rec.rise_integral =
            (s.surface_probe.value(&field) - i.initial_temperature) * rec.stop.min(i.end_time);
        let solve = clock.elapsed().as_secs_f64() - assemble;
        let timing = AnalysisTiming {
            assemble,
            factorize,
            steps: 0.0,
            solve,
        };
        let energy = steady_energy(&system, &field);
        return Ok(rec.into_result(
            dt,
            energy,
            timing,
            chosen.name(),
            ThermalPath::Steady,
            linear,
            None,
        ));
    }
    let mut field = vec![i.initial_temperature; s.mesh.num_nodes()];
    let nonlinear = s.nonlinear();
    // the Newton loop builds its tangent on the mesh's pattern; the same pattern gives
    // the solver choice and the factor estimate of the linear path
    let (mut system, pattern) = if nonlinear {
        let pattern =
            SparsePattern::from_elements(s.mesh.num_nodes(), &solver::heat::cell_dofs(&s.mesh))
                .map_err(analysis)?
                .shared_with(hint);
        (None, pattern)
    } else {
        let model = heat_model(s, i.load.time.to_fn());
        let sys = assemble_setup_on(s, &model, hint).map_err(analysis)?;
        assemble = clock.elapsed().as_secs_f64();
        let pattern = sys.capacity.pattern.clone();
        (Some(sys), pattern)
    };
    let (mut chosen, mut linear) = choose_solver(
        s.linear,
        &pattern,
        &s.mesh,
        (i.scheme, segments.len()),
        analysed,
    )
    .map_err(analysis)?;
    // the Newton setup builds its tangents on this very pattern (the solver's analysis
    // of it is cached by its `Arc`)
    let mut setup = solver::nonlinear::NonlinearSetup::with_pattern(pattern);
    let solver_name = chosen.name();

    let total_steps: usize = segments.iter().map(|g| g.grid.steps).sum();
    progress::report(Progress::Start {
        stage: "time steps",
        total: total_steps,
    });
    let mut offset = 0;
    let mut runs: Vec<SegmentRun> = Vec::with_capacity(segments.len());
    // the Newton loop's pattern and (constant properties) C and K, built once for all
    // segments
    let mut rows: Vec<PhaseRow> = Vec::new();
    for (k, seg) in segments.iter().enumerate() {
        let mut phase_peak = (f64::NEG_INFINITY, seg.grid.start);
        let last = seg.grid.steps;
        let mut end_field = Vec::new();
        let mut see = |step: usize, time: f64, temperature: &[f64]| {
            let top = temperature
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max);
            if top > phase_peak.0 {
                phase_peak = (top, time);
            }
            if step == last {
                end_field = temperature.to_vec();
            }
            // a later segment's initial state is the previous segment's last
            if step > 0 || k == 0 {
                rec.observe(&Step {
                    step: offset + step,
                    time,
                    temperature,
                });
            }
            progress::report(Progress::Done(offset + step));
        };
        let run = if nonlinear {
            let model = nonlinear_model(s, seg).map_err(analysis)?;
            let mut observer = |st: &NonlinearStepState| -> Result<(), solver::SolverError> {
                see(st.step, st.time, st.temperature);
                Ok(())
            };
            // modified Newton (the tangent is refactorised only when an iteration reduces
            // the residual by less than 10×). The ledger accumulates each step's
            // remaining Σ_free R_i: where the solver enforces that balance exactly (constant
            // k and ρc, a direct solver) the residual tolerance is 1e-10, elsewhere 1e-12,
            // tight enough for the ledger to stay at round-off over long runs
            let options = NewtonOptions {
                max_cuts: 6,
                residual_tolerance: 1e-12,
                tangent: TangentUpdate::Reuse {
                    max_contraction: 0.1,
                },
                balanced_residual_tolerance: Some(1e-10),
                ..Default::default()
            };
            let report = solve_nonlinear_transient_with(
                &mut setup,
                &model,
                &field,
                i.scheme,
                seg.grid,
                s.prescribed.as_ref(),
                options,
                chosen.as_mut(),
                &mut observer,
            )
            .map_err(analysis)?;
            SegmentRun {
                energy: energy_nonlinear(s, &report, seg.flux_integral),
                factorize: report.factor_seconds,
                steps: report.step_seconds,
                nonlinear: Some(report),
            }
        } else {
            let sys = system
                .as_mut()
                .expect("the linear path assembled its system");
            for l in sys.loads.iter_mut().filter(|l| l.account == "heat_in") {
                l.time = seg.flux.clone();
            }
            let mut observer = |st: &StepState| -> Result<(), solver::SolverError> {
                see(st.step, st.time, st.temperature);
                Ok(())
            };
            let report = solve_transient(
                sys,
                &field,
                i.scheme,
                seg.grid,
                s.prescribed.as_ref(),
                chosen.as_mut(),
                &mut observer,
            )
            .map_err(analysis)?;
            SegmentRun {
                energy: energy(s, &report, seg.flux_integral),
                factorize: report.factor_seconds,
                steps: report.step_seconds,
                nonlinear: None,
            }
        };
        field = end_field;
        offset += seg.grid.steps;
        if let (Some(cycle), Some(w)) = (&i.cycle, &weights) {
            let p = &cycle.phases[k];
            let volume: f64 = w.iter().sum();
            let mean = w.iter().zip(&field).map(|(w, t)| w * t).sum::<f64>() / volume;
            rows.push(PhaseRow {
                repetition: p.repetition,
                phase: p.phase,
                kind: p.kind,
                start: p.start,
                end: p.end,
                speed_start_kmph: p.speed_start * 3.6,
                speed_end_kmph: p.speed_end * 3.6,
                steps: p.steps,
                peak_temperature: phase_peak.0,
                peak_time: phase_peak.1,
                end_max_temperature: field.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                end_mean_temperature: mean,
                end_surface_temperature: s.surface_probe.value(&field),
                energy: run.energy.clone(),
            });
        }
        runs.push(run);
    }
    progress::report(Progress::Finish);
    let energies: Vec<Energy> = runs.iter().map(|r| r.energy.clone()).collect();
    let energy = if runs.len() == 1 {
        energies[0].clone()
    } else {
        sum_energy(&energies)
    };
    let reports: Vec<&NonlinearReport> = runs.iter().filter_map(|r| r.nonlinear.as_ref()).collect();
    let path = if nonlinear {
        ThermalPath::Nonlinear {
            newton_iterations: reports.iter().map(|r| r.iterations).sum(),
            max_step_iterations: reports
                .iter()
                .map(|r| r.max_step_iterations)
                .max()
                .unwrap_or(0),
            factorizations: reports.iter().map(|r| r.factorizations).sum(),
            step_cuts: reports.iter().map(|r| r.cuts).sum(),
        }
    } else {
        ThermalPath::Linear
    };
    let factorize = runs.iter().map(|r| r.factorize).sum();
    let steps = runs.iter().map(|r| r.steps).sum();
    let duty = i.cycle.as_ref().map(|c| DutyResult {
        repeat: c.repeat,
        repetitions: repetitions(&rows),
        phases: rows,
    });
    let solve = clock.elapsed().as_secs_f64() - assemble;
    let timing = AnalysisTiming {
        assemble,
        factorize,
        steps,
        solve,
    };
    linear.iterations_per_solve = chosen
        .iteration_count()
        .filter(|c| c.0 > 0)
        .map(|(solves, iterations)| iterations as f64 / solves as f64);
    // "auto"'s f32 factor broke down and the two-level cycle took over
    let solver_name = if chosen.name() != solver_name {
        linear.reason = format!(
            "{}; the single-precision factor broke down, so CG \
             continued with the two-level multigrid cycle",
            linear.reason
        );
        linear.method = chosen.name();
        chosen.name()
    } else {
        solver_name
    };
    Ok(rec.into_result(dt, energy, timing, solver_name, path, linear, duty))
}

impl Recorder<'_> {
    /// The result of a finished run: what the recorder saw, with the run's ledger, timing
    /// and solver.
    #[allow(clippy::too_many_arguments)]
    fn into_result(
        self,
        dt: f64,
        energy: Energy,
        timing: AnalysisTiming,
        linear_solver: &'static str,
        path: ThermalPath,
        linear: LinearReport,
        duty: Option<DutyResult>,
    ) -> ThermalResult {
        ThermalResult {
            surface_avg_rise: self.rise_integral / self.stop.min(self.s.inputs.end_time),
            times: self.times,
            fields: self.fields,
            history: self.history,
            max_value: self.max.0,
            max_time: self.max.1,
            max_node: self.max.2,
            min_value: self.min.0,
            min_time: self.min.1,
            dt,
            peak_step: self.peak_step,
            peak_field: self.peak_field,
            node_max: self.node_max,
            energy,
            timing,
            linear_solver,
            path,
            linear,
            duty,
        }
    }
}
