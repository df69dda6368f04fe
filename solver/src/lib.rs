//! brakefe solver: finite-element machinery that knows nothing about brakes.
//!
//! - [`quadrature`]: Gauss–Legendre rules; [`mapping`]: isoparametric mapping and the
//!   geometric measure (planar, axisymmetric, solid); both re-export the element-geometry
//!   layer of the `mesh` crate, which also does point location (see [`heat::locate`]);
//! - [`sparse`]: shared sparsity pattern, symmetric matrices, deterministic parallel
//!   assembly; [`linsolve`]: the linear-solver trait and the faer Cholesky behind it;
//!   [`pcg`]: conjugate gradients with Jacobi, f32-factor and [`pmg`] multigrid
//!   preconditioners and the [`projection`] predictor;
//! - [`heat`]: heat-conduction kernels and assembly of the semi-discrete system
//!   C·dT/dt + K·T = f(t); [`transient`]: θ-method, BDF2 and steady solves with an
//!   energy ledger and an observer; [`nonlinear`]: Newton per step for k(T), ρc(T),
//!   radiation and time-dependent film coefficients, with its own closed ledger;
//! - [`elastic`]: thermo-elastic statics K u = f_th (factorised once); [`recovery`]: stresses to nodes.

// Index loops mirror the index notation of the formulas (Σ_a Σ_b J⁻¹_ba ∂N/∂ξ_b …);
// iterator chains would hide it.
#![allow(clippy::needless_range_loop)]

pub mod elastic;
pub mod heat;
pub mod linsolve;
pub mod mapping;
pub mod nonlinear;
pub mod pcg;
pub mod pmg;
pub mod projection;
pub mod quadrature;
pub mod recovery;
pub mod sparse;
pub mod transient;

/// Errors of the solver, naming the element, set or dof concerned.
#[derive(Debug, thiserror::Error)]
pub enum SolverError {
    #[error("element {element} is inverted or degenerate (min det J = {det:.3e})")]
    InvertedElement { element: usize, det: f64 },
    #[error("face {face} of set `{set}` is degenerate (jacobian {jac:.3e})")]
    DegenerateFace { set: String, face: usize, jac: f64 },
    #[error("unknown node or face set `{0}`")]
    UnknownSet(String),
    #[error("the system matrix is singular or not positive definite ({0}); check the constraints: rigid-body or unconstrained modes left free?")]
    NotPositiveDefinite(String),
    #[error("invalid input: {0}")]
    Input(String),
    #[error("out of memory: {0}")]
    OutOfMemory(String),
    /// The memory estimated from the symbolic analysis exceeds the limit; refused before
    /// the numeric factorisation allocates anything.
    #[error(
        "out of memory (estimated before allocating): the Cholesky factorisation of {dofs} \
         dofs needs about {:.2} GB ({factor_values} factor values plus workspace), over the \
         limit of {:.0} GB",
        *bytes as f64 / 1e9,
        *limit as f64 / 1e9
    )]
    MemoryLimit {
        dofs: usize,
        factor_values: usize,
        bytes: u64,
        limit: u64,
    },
    /// The single-precision Cholesky factor met a non-positive pivot: the matrix is too
    /// ill-conditioned for f32 (its f64 factor may still exist).
    #[error(
        "the single-precision factor broke down ({0}): the matrix is too ill-conditioned \
         for f32 (e.g. cells of extreme aspect ratio)"
    )]
    SinglePrecision(String),
    /// CG stopped at its iteration limit above the tolerance (for a tolerance near the
    /// round-off of the system, the true residual may never get below it).
    #[error(
        "PCG did not converge: relative residual {residual:.3e} > {tolerance:.1e} after \
         {iterations} iterations (max_iterations = {max_iterations})"
    )]
    NotConverged {
        residual: f64,
        tolerance: f64,
        iterations: usize,
        max_iterations: usize,
    },
    #[error("non-finite value in the solution at step {step} (t = {time} s)")]
    NonFinite { step: usize, time: f64 },
    /// Newton's iterations of a nonlinear step did not meet the convergence criteria.
    #[error(
        "Newton did not converge at step {step} (t = {time} s) after {iterations} \
         iterations and {cuts} step halvings: relative residual {residual:.3e}, last update \
         {update:.3e} K; allow step cutting or use a smaller time step"
    )]
    NoConvergence {
        step: usize,
        time: f64,
        iterations: usize,
        residual: f64,
        update: f64,
        cuts: usize,
    },
}
