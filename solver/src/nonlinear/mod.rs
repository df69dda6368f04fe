//! Nonlinear heat conduction: temperature-dependent k(T) and ρc(T), radiation
//! εσ(T⁴ − T_sur⁴) and time-dependent film coefficients h(t), solved by Newton's method
//! per time step (backward Euler or BDF2) or at steady state.
//!
//! ```text
//!   ∂H(T)/∂t = ∇·(k(T)∇T) + q_v(x, t),   H(T) = ∫ ρc(s) ds   (enthalpy per volume)
//!   −k∂T/∂n = h(t)(T − T∞) on Γc,   −k∂T/∂n = εσ(T⁴ − T_sur⁴) on Γr,   k∂T/∂n = q on Γq
//! ```
//!
//! The capacity term is written in **enthalpy form**, (a H(Tⁿ⁺¹) − b₁ H(Tⁿ) + b₂ H(Tⁿ⁻¹))/Δt
//! at each Gauss point, rather than ρc(T)·(Tⁿ⁺¹ − Tⁿ)/Δt: summed over the nodes it is
//! exactly the change of the discrete stored energy E(T) = Σ_q w_q H(T_q), so the
//! energy ledger (heat in − convection − radiation + heat at prescribed dofs = change of
//! E) closes to the Newton tolerance, whatever the tables. For constant properties it
//! is the linear path's C·(Tⁿ⁺¹ − Tⁿ)/Δt exactly.
//!
//! Glossary: N_i shape functions; T_q, ∇T_q the interpolated field at Gauss point q; w_q
//! the weighted measure of [`crate::mapping`]; (a, b₁, b₂) = (1, 1, 0) backward Euler,
//! (3/2, 2, 1/2) BDF2 (started by one backward-Euler step, as in [`crate::transient`]).
//!
//! Tables are clamped outside their range ([`PiecewiseLinear`]). Newton uses the
//! consistent tangent (module `assemble`); it is symmetric when k is constant (then the
//! caller's [`LinearSolver`](crate::linsolve::LinearSolver), e.g. Cholesky, solves it)
//! and unsymmetric otherwise ([`SparseLu`]). With constant k and ρc (radiation or h(t)
//! the only nonlinearity) the volume terms come from C and K assembled once and only the
//! faces are integrated per iteration. Linear problems should keep using
//! [`crate::transient`], which factorises once.

mod assemble;
mod linear_volume;
mod lu;
mod step;
pub mod table;

pub use lu::SparseLu;
pub use step::{solve_nonlinear_steady, solve_nonlinear_transient, solve_nonlinear_transient_with};
pub use table::PiecewiseLinear;

use crate::heat::{FluxBc, TimeFn};
use crate::mapping::Geometry;
use crate::sparse::SparsePattern;
use mesh::Mesh;
use std::sync::Arc;

/// The mesh-dependent setup of the Newton loop (sparsity pattern; with constant k and ρc
/// the assembled C and K; the LU with its symbolic analysis), kept between calls of
/// [`solve_nonlinear_transient_with`] while the mesh, geometry, cell rule and properties
/// stay the same.
#[derive(Default)]
pub struct NonlinearSetup {
    prepared: Option<step::Prepared>,
    lu: SparseLu,
    /// The face weights of the tangents factorised under each key (see
    /// [`crate::linsolve::LinearSolver::recall`]), for the next segment.
    held: Vec<(u64, Vec<Vec<f64>>)>,
    /// A pattern the caller already has (and may have analysed for the solver), used
    /// when it equals the mesh's ([`NonlinearSetup::with_pattern`]).
    pattern: Option<Arc<SparsePattern>>,
}

impl NonlinearSetup {
    /// A setup that builds its tangents on `pattern` when it equals the pattern of the
    /// mesh's cells (checked), so that a solver that analysed `pattern` (its symbolic
    /// Cholesky is cached per pattern `Arc`) does not repeat the fill-reducing ordering.
    pub fn with_pattern(pattern: Arc<SparsePattern>) -> Self {
        NonlinearSetup {
            pattern: Some(pattern),
            ..Default::default()
        }
    }
}

/// Stefan–Boltzmann constant σ, W/(m² K⁴) (CODATA 2018, exact in the SI since 2019).
pub const STEFAN_BOLTZMANN: f64 = 5.670374419e-8;

/// Temperature-dependent thermal properties.
#[derive(Clone, Debug, PartialEq)]
pub struct NonlinearMaterial {
    /// k(T), W/(m K); positive.
    pub conductivity: PiecewiseLinear,
    /// Volumetric heat capacity ρc(T), J/(m³ K); positive.
    pub heat_capacity: PiecewiseLinear,
}

/// Materials per cell: cell e takes [`NonlinearModel::material`] where `of_cell[e]` is
/// 0 and `others[of_cell[e] − 1]` otherwise (a material per element set).
#[derive(Clone, Debug, PartialEq)]
pub struct CellMaterials {
    /// One index per cell, ≤ `others.len()`.
    pub of_cell: Vec<usize>,
    pub others: Vec<NonlinearMaterial>,
}

/// Radiation εσ(T⁴ − T_sur⁴) from a face set to surroundings at T_sur.
#[derive(Clone, Debug, PartialEq)]
pub struct RadiationBc {
    pub set: String,
    /// ε ∈ (0, 1].
    pub emissivity: f64,
    /// T_sur, K (> 0).
    pub surroundings: f64,
}

/// Convection h(t)(T − T∞) on a face set, with a film coefficient that may vary in time.
#[derive(Clone)]
pub struct FilmBc {
    pub set: String,
    /// h(t), W/(m² K), ≥ 0.
    pub film: TimeFn,
    /// T∞, K.
    pub ambient: f64,
}

/// A function of position and time q(x, t).
pub type SpaceTimeFn = Arc<dyn Fn(&[f64; 3], f64) -> f64 + Send + Sync>;

/// A volumetric heat source q_v(x, t), W/m³, booked in an energy account.
#[derive(Clone)]
pub struct VolumeSource {
    pub account: String,
    pub density: SpaceTimeFn,
}

/// What to solve.
#[derive(Clone)]
pub struct NonlinearModel<'a> {
    pub mesh: &'a Mesh,
    pub geometry: Geometry,
    pub material: NonlinearMaterial,
    /// A material per cell; None: `material` in every cell.
    pub cell_materials: Option<Arc<CellMaterials>>,
    pub convection: Vec<FilmBc>,
    pub radiation: Vec<RadiationBc>,
    pub fluxes: Vec<FluxBc>,
    pub sources: Vec<VolumeSource>,
    /// Gauss points per direction in cells (3 = full).
    pub cell_points: usize,
    /// Gauss points per direction on faces.
    pub face_points: usize,
}

impl NonlinearModel<'_> {
    /// The material of cell `e`.
    pub fn material_of(&self, e: usize) -> &NonlinearMaterial {
        match &self.cell_materials {
            Some(c) if c.of_cell[e] > 0 => &c.others[c.of_cell[e] - 1],
            _ => &self.material,
        }
    }
    /// `material` and the other materials of the cells.
    pub fn materials(&self) -> impl Iterator<Item = &NonlinearMaterial> {
        std::iter::once(&self.material).chain(self.cell_materials.iter().flat_map(|c| &c.others))
    }
}

/// When Newton rebuilds and refactorises the tangent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TangentUpdate {
    /// Every iteration (full Newton: quadratic convergence).
    EveryIteration,
    /// Keep the last factorisation (across iterations and steps, while the step's
    /// capacity coefficient is unchanged) as long as each iteration reduces the residual
    /// by at least the factor `max_contraction` (< 1); refactorise at the current
    /// iterate otherwise. Converges linearly, but most iterations are one solve.
    Reuse { max_contraction: f64 },
}

/// Newton's convergence criteria and safeguards.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewtonOptions {
    /// Converged when ‖R‖₂ ≤ `residual_tolerance` · ‖|R|‖₂ (the norm of the sum of the
    /// absolute values of every term of the residual, i.e. relative to the heat flows
    /// that balance, over the free dofs) …
    pub residual_tolerance: f64,
    /// … and the last update satisfies max_i |δT_i| ≤ `update_tolerance` (K).
    pub update_tolerance: f64,
    /// Iterations per step before the step fails.
    pub max_iterations: usize,
    /// How often a failed step may be halved (0: a failure is an error). A cut interval
    /// is integrated by backward-Euler sub-steps; the observer still sees the grid.
    pub max_cuts: usize,
    pub tangent: TangentUpdate,
    /// Enforce the discrete global heat balance at every converged step, where that is
    /// cheap (constant k and ρc, a direct solver, `TangentUpdate::Reuse`): a uniform
    /// shift of the free temperatures sets Σ_free R_i, the step's contribution to the
    /// energy ledger's imbalance, to zero up to round-off. The residual then only
    /// measures the accuracy of the field, so this tolerance (if Some) replaces
    /// `residual_tolerance` there, and an update also passes when the estimated
    /// remaining error (the last update times the residual's contraction ρ, over
    /// 1 − ρ) is below `update_tolerance`. Elsewhere it is ignored.
    pub balanced_residual_tolerance: Option<f64>,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        NewtonOptions {
            residual_tolerance: 1e-10,
            update_tolerance: 1e-6,
            max_iterations: 25,
            max_cuts: 0,
            tangent: TangentUpdate::EveryIteration,
            balanced_residual_tolerance: None,
        }
    }
}

/// The Newton history of one step.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct NewtonStats {
    /// Iterations (updates applied) over the step, sub-steps included.
    pub iterations: usize,
    /// Relative residual ‖R‖₂/‖|R|‖₂ at each evaluation of the last (sub-)step.
    pub residuals: Vec<f64>,
    /// max |δT| of each update of the last (sub-)step, K.
    pub updates: Vec<f64>,
    /// Tangent factorisations over the step.
    pub factorizations: usize,
    /// Halvings used by the step.
    pub cuts: usize,
}

/// Cumulative heat (J, or J per unit depth in planar 2D) since t⁰, as the scheme
/// samples it (at tⁿ⁺¹ for backward Euler and BDF2).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct NonlinearLedger {
    /// Heat brought in by each flux/source account.
    pub accounts: Vec<(String, f64)>,
    /// Heat out by convection, Σ Δt ∫ h (T − T∞) dΓ.
    pub convection_out: f64,
    /// Heat out by radiation, Σ Δt ∫ εσ(T⁴ − T_sur⁴) dΓ.
    pub radiation_out: f64,
    /// Heat supplied at prescribed-temperature dofs.
    pub prescribed: f64,
    /// Physical stored energy E(Tⁿ) − E(T⁰), E(T) = Σ_q w_q H(T_q).
    pub stored: f64,
    /// The scheme's stored energy Σ Δt Σ_q w_q (a H(Tⁿ⁺¹_q) − b₁ H(Tⁿ_q) + b₂ H(Tⁿ⁻¹_q))/Δt
    /// (equal to `stored` for backward Euler).
    pub stored_scheme: f64,
    /// The largest Σ_q w_q |H(T_q) − H(T⁰_q)| so far (scale of the stored energy).
    pub stored_magnitude: f64,
    /// The same flows by the trapezoidal rule in time (½ of the rates at the two ends of
    /// each step): the physical heat to O(Δt²) whatever the scheme.
    pub accounts_trapezoid: Vec<(String, f64)>,
    pub convection_trapezoid: f64,
    pub radiation_trapezoid: f64,
}

impl NonlinearLedger {
    pub fn account(&self, name: &str) -> f64 {
        self.accounts
            .iter()
            .filter(|(n, _)| n == name)
            .map(|(_, v)| v)
            .sum()
    }
    /// An account integrated by the trapezoidal rule.
    pub fn account_trapezoid(&self, name: &str) -> f64 {
        self.accounts_trapezoid
            .iter()
            .filter(|(n, _)| n == name)
            .map(|(_, v)| v)
            .sum()
    }
    /// |stored − (trapezoidal heat in − convection − radiation + prescribed)| over the
    /// largest term: the time-discretisation error of the energy.
    pub fn physical_residual(&self) -> f64 {
        let net = self.accounts_trapezoid.iter().map(|(_, v)| v).sum::<f64>()
            - self.convection_trapezoid
            - self.radiation_trapezoid
            + self.prescribed;
        let scale = self
            .accounts_trapezoid
            .iter()
            .map(|a| a.1.abs())
            .chain([
                self.convection_trapezoid.abs(),
                self.radiation_trapezoid.abs(),
                self.prescribed.abs(),
                self.stored.abs(),
            ])
            .fold(self.stored_magnitude, f64::max);
        if scale == 0.0 {
            0.0
        } else {
            (self.stored - net).abs() / scale
        }
    }
    /// Heat in − convection − radiation + prescribed.
    pub fn net_in(&self) -> f64 {
        self.accounts.iter().map(|(_, v)| v).sum::<f64>() - self.convection_out - self.radiation_out
            + self.prescribed
    }
    /// |stored_scheme − net_in| over the largest energy term.
    pub fn residual(&self) -> f64 {
        let scale = self
            .accounts
            .iter()
            .map(|a| a.1.abs())
            .chain([
                self.convection_out.abs(),
                self.radiation_out.abs(),
                self.prescribed.abs(),
                self.stored_scheme.abs(),
            ])
            .fold(self.stored_magnitude, f64::max);
        if scale == 0.0 {
            0.0
        } else {
            (self.stored_scheme - self.net_in()).abs() / scale
        }
    }
}

/// What the observer sees after each grid step (and once for the initial state).
pub struct NonlinearStepState<'a> {
    pub step: usize,
    pub time: f64,
    pub temperature: &'a [f64],
    pub energy: &'a NonlinearLedger,
    pub newton: &'a NewtonStats,
}

/// Summary of a nonlinear run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct NonlinearReport {
    pub energy: NonlinearLedger,
    /// Largest energy-ledger residual over the steps.
    pub max_residual: f64,
    /// Newton iterations over the run and the most in one grid step.
    pub iterations: usize,
    pub max_step_iterations: usize,
    pub factorizations: usize,
    pub cuts: usize,
    /// Wall time of tangent factorisations, s.
    pub factor_seconds: f64,
    /// Wall time of all steps (assembly, factorisations, solves, bookkeeping), s.
    pub step_seconds: f64,
}
