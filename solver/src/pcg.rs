//! Preconditioned conjugate gradients for the symmetric positive-definite step matrices
//! A = C/Δt + θK of the transient heat problem, warm-started from the previous solution.
//!
//! Glossary: A the matrix of the last [`LinearSolver::factorize`] call, b the right-hand
//! side, x the iterate, r = b − A x the residual, M ≈ A the preconditioner, z = M⁻¹ r,
//! p the search direction; converged when ‖b − A x‖₂ ≤ tol · ‖b‖₂ for the TRUE residual.
//!
//! Algorithm (Saad, *Iterative Methods for Sparse Linear Systems*, alg. 9.1):
//!
//! ```text
//!     r = b − A x₀,  z = M⁻¹ r,  p = z
//!     repeat: α = (r·z)/(p·Ap);  x += α p;  r −= α Ap
//!             z = M⁻¹ r;  β = (r·z)_new/(r·z)_old;  p = z + β p
//! ```
//!
//! When the recursive residual meets the tolerance, the true residual b − A x is computed;
//! if it does not (recursive and true residuals drift apart in floating point) the
//! iteration restarts from the true residual, and if `max_iterations` runs out the solve is
//! an error — never a silently wrong answer. Three restarts in a row that do not halve
//! the true residual end the solve with the same error: the residual then sits at the
//! round-off floor of the system, above a tolerance too tight to reach, and more cycles
//! would only spin ([`SolverError::NotConverged`]; the case runner names the tolerance
//! key).
//!
//! Why a hand-written loop: faer's `conjugate_gradient` with `InitialGuessStatus::Zero`
//! never loads b into the residual and can report convergence after one iteration
//! (found with faer 0.24.4); a loop on [`SymMatrix::mul_vec`] is short and lets us control
//! the summation order. Every dot product and sweep is sequential in index order, and the
//! mat-vecs split their work into blocks fixed by the matrix alone
//! ([`SymMatrix::mul_vec`]), so the result is bit-identical for any thread count. CG
//! holds A's upper triangle (a matrix given with both triangles is converted once per
//! factorisation; its upper pattern is kept, so solvers that cache per pattern reuse
//! their analyses).
//!
//! Preconditioners ([`Preconditioner`]):
//! - `Jacobi` (default): M = diag(A); one multiply per iteration.
//! - `SymmetricGaussSeidel`: M = (D + L) D⁻¹ (D + Lᵀ), L the strict lower triangle. It is
//!   symmetric positive definite for every SPD A (unlike IC(0), which can break down on
//!   the non-M-matrices of quadratic elements with consistent capacity) and needs 2.7×
//!   fewer iterations than Jacobi on the Hex20 step matrices, but its two sequential
//!   sweeps made each iteration ~3.5× dearer, so it lost in time (bench `thermal`,
//!   default sector: 43 iterations 0.38 s vs Jacobi 117 iterations 0.28 s).
//!
//! Warm start: the transient loop factorises once and then solves with a new b every step;
//! the previous solution Tⁿ is the initial guess for Tⁿ⁺¹ (close, since Δt is small), or
//! its extrapolation (`extrapolate`), or with [`Pcg::set_projection`] the A-orthogonal
//! projection of Tⁿ⁺¹ on the span of earlier solutions ([`crate::projection`]).

use crate::linsolve::{CholeskyF32, LinearSolver};
use crate::pmg::TwoLevel;
use crate::projection::Projection;
use crate::sparse::{SparsePattern, SymMatrix, Triangles};
use crate::SolverError;
use std::sync::Arc;

/// The preconditioner of [`Pcg`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Preconditioner {
    /// M = diag(A).
    #[default]
    Jacobi,
    /// M = (D + L) D⁻¹ (D + Lᵀ) (symmetric Gauss–Seidel, SSOR with ω = 1).
    SymmetricGaussSeidel,
    /// M = L̃L̃ᵀ, the Cholesky factor of A computed in single precision
    /// ([`CholeskyF32`]): half the bytes of the f64 factor, a few iterations per solve.
    CholeskyF32,
    /// The two-level p-multigrid V-cycle of [`crate::pmg`]: Chebyshev smoothing on the
    /// quadratic cells' nodes, a Cholesky-factorised linear field on their corners.
    TwoLevel,
}

/// Jacobi-, SGS- or f32-Cholesky-preconditioned CG with warm start; see the module docs.
pub struct Pcg {
    /// Relative residual ‖b − A x‖₂ / ‖b‖₂ to reach (default 1e-10).
    pub tolerance: f64,
    /// Iteration limit per solve (default 10 000).
    pub max_iterations: usize,
    pub preconditioner: Preconditioner,
    /// Reuse the previous solution as the initial guess (default true).
    pub warm_start: bool,
    /// With `warm_start`: start from the extrapolation of the last solutions instead of
    /// xₙ (default false): of order `extrapolation_order`, 2 (default) for the quadratic
    /// 3xₙ − 3xₙ₋₁ + xₙ₋₂ once three solutions exist, else (or with 1) the linear
    /// 2xₙ − xₙ₋₁. For time steps: Tⁿ⁺¹ ≈ 3Tⁿ − 3Tⁿ⁻¹ + Tⁿ⁻², exact for a field
    /// quadratic in t.
    pub extrapolate: bool,
    pub extrapolation_order: usize,
    /// A, upper triangle stored.
    matrix: Option<SymMatrix>,
    /// The upper pattern of the last matrix given with both triangles.
    upper: Option<Arc<SparsePattern>>,
    factor32: Option<CholeskyF32>,
    two_level: Option<TwoLevel>,
    /// With the f32 factor: the two-level cycle that takes over if the factor breaks
    /// down ([`Pcg::or_two_level_on_breakdown`]), and the breakdown once it happened.
    fallback: Option<TwoLevel>,
    breakdown: Option<String>,
    /// The solution before `guess`, for `extrapolate`.
    previous: Option<Vec<f64>>,
    /// The solution before `previous`, for `extrapolation_order` 2.
    older: Option<Vec<f64>>,
    /// Position of each diagonal entry in the value array, and its inverse.
    diag_pos: Vec<usize>,
    inv_diag: Vec<f64>,
    guess: Option<Vec<f64>>,
    /// The CG vectors, kept between solves.
    work: Option<CgVectors>,
    /// Iterations of the last solve, and of all solves since `factorize`.
    last_iterations: usize,
    total_iterations: usize,
    solves: usize,
    last_residual: f64,
    /// Solves and iterations since the solver was made.
    all_solves: usize,
    all_iterations: usize,
    /// The projection predictor ([`Pcg::set_projection`]; capacity 0: off).
    projection: Projection,
}

impl Default for Pcg {
    fn default() -> Self {
        Pcg {
            tolerance: 1e-10,
            max_iterations: 10_000,
            preconditioner: Preconditioner::default(),
            warm_start: true,
            extrapolate: false,
            matrix: None,
            upper: None,
            factor32: None,
            two_level: None,
            fallback: None,
            breakdown: None,
            previous: None,
            older: None,
            extrapolation_order: 2,
            diag_pos: Vec::new(),
            inv_diag: Vec::new(),
            guess: None,
            work: None,
            last_iterations: 0,
            total_iterations: 0,
            solves: 0,
            last_residual: 0.0,
            all_solves: 0,
            all_iterations: 0,
            projection: Projection::default(),
        }
    }
}

/// Consecutive restarts without halving the true residual after which a solve is given
/// up as not converging (see [`Pcg`]'s iteration).
const STALLED_RESTARTS: usize = 3;

fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut s = 0.0;
    for (x, y) in a.iter().zip(b) {
        s += x * y;
    }
    s
}

/// The CG iterate x, residual r, preconditioned residual z, direction p and A·p.
struct CgVectors {
    x: Vec<f64>,
    r: Vec<f64>,
    z: Vec<f64>,
    p: Vec<f64>,
    ap: Vec<f64>,
}

impl CgVectors {
    fn new(x: Vec<f64>) -> Self {
        let n = x.len();
        CgVectors {
            x,
            r: vec![0.0; n],
            z: vec![0.0; n],
            p: vec![0.0; n],
            ap: vec![0.0; n],
        }
    }

    /// r = b − A x; returns |r|.
    fn true_residual(&mut self, a: &SymMatrix, b: &[f64]) -> f64 {
        a.mul_vec(&self.x, &mut self.ap);
        for i in 0..b.len() {
            self.r[i] = b[i] - self.ap[i];
        }
        dot(&self.r, &self.r).sqrt()
    }
}

impl Pcg {
    pub fn new() -> Self {
        Self::default()
    }
    pub fn with_preconditioner(preconditioner: Preconditioner) -> Self {
        Pcg {
            preconditioner,
            ..Self::default()
        }
    }
    /// CG preconditioned by the f32 factor `factor` (typically
    /// [`CholeskyF32::from_analysis`], so its symbolic analysis is not repeated).
    pub fn with_f32_factor(factor: CholeskyF32) -> Self {
        Pcg {
            preconditioner: Preconditioner::CholeskyF32,
            factor32: Some(factor),
            ..Self::default()
        }
    }
    /// CG preconditioned by the two-level V-cycle `two_level` ([`crate::pmg`]).
    pub fn with_two_level(two_level: TwoLevel) -> Self {
        Pcg {
            preconditioner: Preconditioner::TwoLevel,
            two_level: Some(two_level),
            ..Self::default()
        }
    }
    /// With the f32 factor: when its factorisation breaks down (a non-positive pivot in
    /// single precision, [`SolverError::SinglePrecision`]), continue with `two_level`
    /// as the preconditioner instead of failing. Nothing of it is set up before that.
    pub fn or_two_level_on_breakdown(mut self, two_level: TwoLevel) -> Self {
        self.fallback = Some(two_level);
        self
    }
    /// The message of the f32 factor's breakdown, when the two-level cycle took over.
    pub fn breakdown(&self) -> Option<&str> {
        self.breakdown.as_deref()
    }
    /// The two-level preconditioner, if that is the one used.
    pub fn two_level(&self) -> Option<&TwoLevel> {
        self.two_level.as_ref()
    }
    /// Iterations of the last solve (0: the initial guess already met the tolerance).
    pub fn last_iterations(&self) -> usize {
        self.last_iterations
    }
    /// Mean iterations per solve since the last factorisation.
    pub fn mean_iterations(&self) -> f64 {
        if self.solves == 0 {
            0.0
        } else {
            self.total_iterations as f64 / self.solves as f64
        }
    }
    /// True relative residual ‖b − A x‖ / ‖b‖ of the last solve.
    pub fn last_residual(&self) -> f64 {
        self.last_residual
    }
    /// With `capacity` > 0 and `warm_start`, the initial guess is the A-orthogonal
    /// projection of the solution onto the span of up to `capacity` earlier solutions
    /// ([`crate::projection`]) instead of the extrapolation; 0 (default) turns it off.
    /// It holds `capacity` n-vectors.
    pub fn set_projection(&mut self, capacity: usize) {
        self.projection = Projection::new(capacity);
    }
    /// Vectors in the projection basis now.
    pub fn projection_len(&self) -> usize {
        self.projection.len()
    }

    /// The solutions before the last two are kept: for the quadratic extrapolation and
    /// for rebuilding the projection basis.
    fn keeps_older(&self) -> bool {
        (self.extrapolate && self.extrapolation_order >= 2) || self.projection.capacity() > 0
    }

    /// Set the initial guess of the next solve (e.g. the state a benchmark restarts from);
    /// the earlier solutions are forgotten, the projection basis too (with a projection
    /// the next solve starts from the A-optimal multiple of `x`), so a restarted sequence
    /// does not profit from the one before.
    pub fn set_guess(&mut self, x: &[f64]) {
        self.guess = Some(x.to_vec());
        self.previous = None;
        self.older = None;
        self.projection.clear();
    }

    /// z = M⁻¹ r.
    fn precondition(&mut self, a: &SymMatrix, r: &[f64], z: &mut [f64]) -> Result<(), SolverError> {
        match self.preconditioner {
            Preconditioner::TwoLevel => {
                let t = self.two_level.as_mut().ok_or_else(|| {
                    SolverError::Input("two-level preconditioner used before factorize".into())
                })?;
                t.apply(&|x, y| a.mul_vec(x, y), r, z)?;
            }
            Preconditioner::CholeskyF32 => {
                let f = self.factor32.as_ref().ok_or_else(|| {
                    SolverError::Input("f32 preconditioner used before factorize".into())
                })?;
                f.apply(r, z)?;
            }
            Preconditioner::Jacobi => {
                for i in 0..r.len() {
                    z[i] = r[i] * self.inv_diag[i];
                }
            }
            Preconditioner::SymmetricGaussSeidel => {
                // Column i of the upper triangle holds row i's entries left of the
                // diagonal (A_ki = A_ik, k < i), the diagonal last.
                let (ri, v) = (a.pattern.row_idx(), &a.values);
                // forward: (D + L) y = r, row i's lower entries read down column i
                for i in 0..r.len() {
                    let (lo, d) = (a.pattern.column(i).start, self.diag_pos[i]);
                    let mut s = r[i];
                    for (a, &k) in v[lo..d].iter().zip(&ri[lo..d]) {
                        s -= a * z[k as usize];
                    }
                    z[i] = s * self.inv_diag[i];
                }
                // backward: (D + Lᵀ) z = D y by columns, z_i = y_i − Σ_{j>i} A_ij z_j / D_i:
                // once z_j is final, column j's rows i < j take their share
                for j in (0..r.len()).rev() {
                    let (lo, d) = (a.pattern.column(j).start, self.diag_pos[j]);
                    let zj = z[j];
                    for (a, &i) in v[lo..d].iter().zip(&ri[lo..d]) {
                        let i = i as usize;
                        z[i] -= a * zj * self.inv_diag[i];
                    }
                }
            }
        }
        Ok(())
    }
}

impl Pcg {
    /// `a` with its upper triangle stored: itself, or converted onto the upper pattern
    /// kept from the last conversion when that is equal.
    fn upper_of(&mut self, a: SymMatrix) -> SymMatrix {
        if a.pattern.triangles() == Triangles::Upper {
            return a;
        }
        let (pattern, source) = a.pattern.upper();
        let pattern = pattern.shared_with(self.upper.take());
        self.upper = Some(pattern.clone());
        a.into_upper(Some((&pattern, &source)))
    }

    /// Diagonal, checks and (for `CholeskyF32`) the f32 factor of `a`; the caller keeps
    /// the matrix.
    fn prepare(&mut self, a: &SymMatrix) -> Result<(), SolverError> {
        let n = a.n();
        let mut diag_pos = Vec::with_capacity(n);
        let mut inv_diag = Vec::with_capacity(n);
        for i in 0..n {
            let pos = a.pattern.find(i, i).ok_or_else(|| {
                SolverError::NotPositiveDefinite(format!("dof {i} has no diagonal entry"))
            })?;
            let d = a.values[pos];
            if !(d > 0.0 && d.is_finite()) {
                return Err(SolverError::NotPositiveDefinite(format!(
                    "diagonal entry {i} is {d:e}; CG needs a positive-definite matrix"
                )));
            }
            diag_pos.push(pos);
            inv_diag.push(1.0 / d);
        }
        if !(self.tolerance > 0.0 && self.tolerance.is_finite()) {
            return Err(SolverError::Input(format!(
                "PCG tolerance must be positive, got {}",
                self.tolerance
            )));
        }
        if self.preconditioner == Preconditioner::TwoLevel {
            self.two_level
                .as_mut()
                .ok_or_else(|| {
                    SolverError::Input("the two-level preconditioner needs its coarse map".into())
                })?
                .prepare(a, &inv_diag)?;
        }
        self.diag_pos = diag_pos;
        self.inv_diag = inv_diag;
        if self.preconditioner == Preconditioner::CholeskyF32 {
            match self
                .factor32
                .get_or_insert_with(CholeskyF32::new)
                .factorize(a)
            {
                Err(SolverError::SinglePrecision(msg)) if self.fallback.is_some() => {
                    // the failed factor's values go before the cycle is set up
                    self.factor32 = None;
                    let mut two_level = self.fallback.take().expect("checked");
                    two_level.prepare(a, &self.inv_diag)?;
                    self.two_level = Some(two_level);
                    self.preconditioner = Preconditioner::TwoLevel;
                    self.breakdown = Some(msg);
                }
                other => other?,
            }
        }
        if self.guess.as_ref().is_some_and(|g| g.len() != n) {
            self.guess = None;
            self.previous = None;
            self.older = None;
        }
        self.total_iterations = 0;
        self.solves = 0;
        // the basis is A-orthonormal for the previous matrix only
        self.projection.clear();
        Ok(())
    }
}

impl LinearSolver for Pcg {
    fn factorize(&mut self, a: &SymMatrix) -> Result<(), SolverError> {
        self.factorize_owned(a.clone())
    }

    /// Keeps `a` itself (or its upper triangle): one step matrix alive, never a copy
    /// beside it.
    fn factorize_owned(&mut self, a: SymMatrix) -> Result<(), SolverError> {
        // nothing of the previous matrix stays alive beside the new factorisation
        (self.matrix, self.work) = (None, None);
        let a = self.upper_of(a);
        self.prepare(&a)?;
        self.matrix = Some(a);
        Ok(())
    }

    fn solve_in_place(&mut self, b: &mut [f64]) -> Result<(), SolverError> {
        let a = self
            .matrix
            .take()
            .ok_or_else(|| SolverError::Input("PCG solve before factorize".into()))?;
        let out = self.iterate(&a, b);
        self.matrix = Some(a);
        out
    }

    fn name(&self) -> &'static str {
        match self.preconditioner {
            Preconditioner::Jacobi => "pcg-jacobi",
            Preconditioner::SymmetricGaussSeidel => "pcg-sgs",
            Preconditioner::CholeskyF32 => "pcg-cholesky-f32",
            Preconditioner::TwoLevel => "pcg-two-level",
        }
    }

    fn iteration_count(&self) -> Option<(usize, usize)> {
        Some((self.all_solves, self.all_iterations))
    }
}

impl Pcg {
    fn iterate(&mut self, a: &SymMatrix, b: &mut [f64]) -> Result<(), SolverError> {
        let n = a.n();
        if b.len() != n {
            return Err(SolverError::Input(format!(
                "right-hand side has {} values for {n} dofs",
                b.len()
            )));
        }
        let bnorm = dot(b, b).sqrt();
        if !bnorm.is_finite() {
            return Err(SolverError::Input("non-finite right-hand side".into()));
        }
        self.solves += 1;
        if bnorm == 0.0 {
            b.iter_mut().for_each(|v| *v = 0.0);
            self.last_iterations = 0;
            self.last_residual = 0.0;
            if self.keeps_older() {
                self.older = self.previous.take();
            }
            self.previous = self.guess.replace(b.to_vec());
            return Ok(());
        }
        let target = self.tolerance * bnorm;
        // the CG vectors of the previous solve, reused (sized once per dof count)
        let mut v = match self.work.take() {
            Some(v) if v.x.len() == n => v,
            _ => CgVectors::new(vec![0.0; n]),
        };
        match (&self.guess, &self.previous, self.warm_start) {
            (Some(g), Some(p), true)
                if self.extrapolate
                    && self.extrapolation_order >= 2
                    && self.older.as_ref().is_some_and(|q| q.len() == n)
                    && g.len() == n
                    && p.len() == n =>
            {
                let q = self.older.as_ref().unwrap();
                for i in 0..n {
                    v.x[i] = 3.0 * g[i] - 3.0 * p[i] + q[i];
                }
            }
            (Some(g), Some(p), true) if self.extrapolate && g.len() == n && p.len() == n => {
                for ((x, g), p) in v.x.iter_mut().zip(g).zip(p) {
                    *x = 2.0 * g - p;
                }
            }
            (Some(g), _, true) if g.len() == n => v.x.copy_from_slice(g),
            _ => v.x.iter_mut().for_each(|x| *x = 0.0),
        }
        let mut predicted = false;
        if self.projection.capacity() > 0 && self.warm_start {
            if self.projection.is_empty() {
                // (re)built from the last solutions, newest first
                for s in [&self.guess, &self.previous, &self.older] {
                    if let Some(s) = s.as_ref().filter(|s| s.len() == n) {
                        self.projection.extend_with(a, s, &mut v.ap);
                    }
                }
            }
            if !self.projection.is_empty() {
                self.projection.predict(b, &mut v.x);
                predicted = true;
            }
        }
        let mut iterations = 0;
        let mut rnorm = v.true_residual(a, b);
        // Outer loop: (re)start from the true residual until it meets the target. Cycles
        // that do not halve the true residual mean it sits at the round-off floor of the
        // system, above a tolerance too tight to reach: after STALLED_RESTARTS of them in
        // a row the solve stops (an error) instead of spinning to `max_iterations`.
        let mut stalled = 0;
        while rnorm > target {
            if iterations >= self.max_iterations || stalled >= STALLED_RESTARTS {
                break;
            }
            self.cg_cycle(a, &mut v, target, rnorm, &mut iterations)?;
            let new = v.true_residual(a, b);
            stalled = if new > 0.5 * rnorm { stalled + 1 } else { 0 };
            rnorm = new;
        }
        self.last_iterations = iterations;
        self.total_iterations += iterations;
        self.all_iterations += iterations;
        self.all_solves += 1;
        self.last_residual = rnorm / bnorm;
        if rnorm > target || !rnorm.is_finite() {
            return Err(SolverError::NotConverged {
                residual: rnorm / bnorm,
                tolerance: self.tolerance,
                iterations,
                max_iterations: self.max_iterations,
            });
        }
        b.copy_from_slice(&v.x);
        if predicted {
            if self.projection.is_full() {
                // rebuilt at the next solve from the newest solutions
                self.projection.clear();
            } else {
                self.projection.extend_with_increment(a, &v.x, &mut v.ap);
            }
        }
        // the oldest solution's buffer becomes the newest: no allocation per step
        let recycled = if self.keeps_older() {
            std::mem::replace(&mut self.older, self.previous.take())
        } else {
            self.previous.take()
        };
        let mut newest = recycled.filter(|p| p.len() == n).unwrap_or_default();
        newest.clear();
        newest.extend_from_slice(&v.x);
        self.previous = self.guess.replace(newest);
        self.work = Some(v);
        Ok(())
    }

    /// One preconditioned CG cycle from the current residual r (norm `rnorm`): z = M⁻¹r,
    /// p = z, then x += αp, r −= αAp with α = rᵀz / pᵀAp, β = r'ᵀz' / rᵀz, p = z' + βp,
    /// until the recursive residual meets `target` or the iteration budget is spent.
    /// A non-positive pᵀAp or rᵀz is a breakdown (A or M not positive definite).
    fn cg_cycle(
        &mut self,
        a: &SymMatrix,
        v: &mut CgVectors,
        target: f64,
        rnorm: f64,
        iterations: &mut usize,
    ) -> Result<(), SolverError> {
        let n = v.x.len();
        let CgVectors { x, r, z, p, ap } = v;
        self.precondition(a, r, z)?;
        p.copy_from_slice(z);
        let mut rz = dot(r, z);
        let mut recursive = rnorm;
        while recursive > target && *iterations < self.max_iterations {
            a.mul_vec(p, ap);
            let pap = dot(p, ap);
            if !(pap > 0.0 && pap.is_finite() && rz > 0.0) {
                return Err(SolverError::NotPositiveDefinite(format!(
                    "PCG breakdown at iteration {iterations}: pᵀAp = {pap:e}, rᵀz = {rz:e}"
                )));
            }
            let alpha = rz / pap;
            for i in 0..n {
                x[i] += alpha * p[i];
                r[i] -= alpha * ap[i];
            }
            *iterations += 1;
            recursive = dot(r, r).sqrt();
            if recursive <= target {
                break;
            }
            self.precondition(a, r, z)?;
            let rz_new = dot(r, z);
            let beta = rz_new / rz;
            rz = rz_new;
            for i in 0..n {
                p[i] = z[i] + beta * p[i];
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heat::{assemble_heat, ConvectionBc, FluxBc, HeatModel, ThermalMaterial};
    use crate::linsolve::Cholesky;
    use crate::mapping::Geometry;
    use crate::sparse::{assemble_matrix, ElementDofs, SparsePattern};
    use std::sync::Arc;

    /// A small 3D heat system: the default vented sector with a coarse mesh, cast iron,
    /// convection on the free faces, a flux on the pad band.
    /// BDF2 from a uniform 300 K on `grid` with `solver`: the report and the last field.
    fn bdf2_from_300(
        sys: &crate::heat::HeatSystem,
        grid: crate::transient::TimeGrid,
        prescribed: Option<&crate::transient::Prescribed>,
        solver: &mut dyn LinearSolver,
    ) -> (crate::transient::TransientReport, Vec<f64>) {
        let mut last = Vec::new();
        let rep = crate::transient::solve_transient(
            sys,
            &vec![300.0; sys.n()],
            crate::transient::Scheme::Bdf2,
            grid,
            prescribed,
            solver,
            &mut |st| {
                last = st.temperature.to_vec();
                Ok(())
            },
        )
        .unwrap();
        (rep, last)
    }

    fn heat_system() -> (crate::heat::HeatSystem, usize) {
        let (sys, n, _) = heat_system_and_mesh();
        (sys, n)
    }

    /// max |a − b| / max |a|: the difference of history `b` from the reference `a`.
    fn relative_difference(a: &[f64], b: &[f64]) -> f64 {
        let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let diff = a
            .iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        diff / scale
    }

    /// `f` on a rayon pool of one thread (in a thread of its own).
    fn on_one_thread<T: Send>(f: impl FnOnce() -> T + Send) -> T {
        std::thread::scope(|sc| {
            sc.spawn(|| {
                rayon::ThreadPoolBuilder::new()
                    .num_threads(1)
                    .build()
                    .unwrap()
                    .install(f)
            })
            .join()
            .unwrap()
        })
    }

    /// [`heat_system`] and its mesh.
    fn heat_system_and_mesh() -> (crate::heat::HeatSystem, usize, mesh::Mesh) {
        let mut spec = mesh::sector::SectorSpec::seed_default();
        spec.size = 0.008;
        spec.hole_size_ratio = 0.5;
        spec.chord_tolerance = 8e-5;
        spec.layers = 1;
        let (mesh, _) = mesh::sector::sector(&spec).unwrap();
        let model = HeatModel {
            mesh: &mesh,
            geometry: Geometry::Solid,
            material: ThermalMaterial {
                conductivity: 48.0,
                density: 7228.0,
                specific_heat: 419.0,
            },
            convection: ["friction_face_free", "inner_rim", "outer_rim", "hole_walls"]
                .iter()
                .map(|s| ConvectionBc {
                    set: s.to_string(),
                    film_coefficient: 12.0,
                    ambient: 300.0,
                })
                .collect(),
            fluxes: vec![FluxBc {
                set: "pad_band".into(),
                account: "heat_in".into(),
                spatial: Arc::new(|_| 1.0e6),
                time: Arc::new(|t| (1.0 - t / 3.0).max(0.0)),
            }],
            cell_points: 3,
            face_points: 3,
        };
        let n = mesh.num_nodes();
        let sys = assemble_heat(&model).unwrap();
        (sys, n, mesh)
    }

    /// Backward-Euler step matrix C/Δt + K and right-hand side C Tⁿ/Δt + f(t + Δt).
    fn step(sys: &crate::heat::HeatSystem, dt: f64, t: f64, tn: &[f64]) -> Vec<f64> {
        let n = sys.n();
        let (mut ct, mut f) = (vec![0.0; n], vec![0.0; n]);
        sys.capacity.mul_vec(tn, &mut ct);
        sys.load_at(t + dt, &mut f);
        (0..n).map(|i| ct[i] / dt + f[i]).collect()
    }

    #[test]
    fn pcg_agrees_with_cholesky_and_warm_start_helps() {
        let (sys, n) = heat_system();
        let dt = 3.0 / 40.0;
        let a = SymMatrix::combine(1.0 / dt, &sys.capacity, 1.0, &sys.stiffness);
        let mut chol = Cholesky::new();
        chol.factorize(&a).unwrap();
        let mut t = vec![300.0; n];
        let mut solvers = [
            Pcg::with_preconditioner(Preconditioner::Jacobi),
            Pcg::with_preconditioner(Preconditioner::SymmetricGaussSeidel),
        ];
        let mut cold = Pcg::new();
        cold.warm_start = false;
        for s in solvers.iter_mut().chain([&mut cold]) {
            s.factorize(&a).unwrap();
        }
        let mut first = [0; 3];
        let mut later = [0usize; 3];
        for k in 0..5 {
            let b = step(&sys, dt, k as f64 * dt, &t);
            let mut exact = b.clone();
            chol.solve_in_place(&mut exact).unwrap();
            let norm = dot(&exact, &exact).sqrt();
            for (j, s) in solvers.iter_mut().chain([&mut cold]).enumerate() {
                let mut x = b.clone();
                s.solve_in_place(&mut x).unwrap();
                let err = x
                    .iter()
                    .zip(&exact)
                    .map(|(p, q)| (p - q).powi(2))
                    .sum::<f64>()
                    .sqrt()
                    / norm;
                println!(
                    "step {k}, {} (warm {}): {} iterations, residual {:.2e}, |x − x_chol|/|x| {err:.2e}",
                    s.name(),
                    s.warm_start,
                    s.last_iterations(),
                    s.last_residual()
                );
                assert!(err < 1e-8, "{}: {err:e}", s.name());
                assert!(s.last_residual() <= 1e-10);
                if k == 0 {
                    first[j] = s.last_iterations();
                } else {
                    later[j] = later[j].max(s.last_iterations());
                }
            }
            t = exact;
        }
        println!(
            "n = {n}: first-solve / worst later iterations: jacobi {} / {}, sgs {} / {}, \
             jacobi cold {} / {}",
            first[0], later[0], first[1], later[1], first[2], later[2]
        );
        // warm start: later steps start from Tⁿ, closer than the cold zero guess
        assert!(
            later[0] < later[2],
            "warm {} vs cold {}",
            later[0],
            later[2]
        );
        // SGS needs fewer iterations than Jacobi
        assert!(later[1] < later[0]);
    }

    /// The transient loop (BDF2: a backward-Euler first step, then one more
    /// factorisation) with PCG gives the Cholesky history and closes the energy ledger.
    #[test]
    fn transient_with_pcg_matches_cholesky() {
        use crate::transient::TimeGrid;
        let (sys, n) = heat_system();
        let grid = TimeGrid {
            start: 0.0,
            dt: 3.0 / 40.0,
            steps: 40,
        };
        let run = |solver: &mut dyn LinearSolver| bdf2_from_300(&sys, grid, None, solver);
        let (rc, tc) = run(&mut Cholesky::new());
        let mut worst = 0.0f64;
        for tol in [1e-10, 1e-12] {
            let mut pcg = Pcg::new();
            pcg.tolerance = tol;
            let (rp, tp) = run(&mut pcg);
            let diff = tc
                .iter()
                .zip(&tp)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            println!(
                "40 BDF2 steps, n = {n}, tol {tol:.0e}: max |T_pcg − T_chol| = {diff:.2e} K, \
                 ledger residual pcg {:.2e} / cholesky {:.2e}, mean iterations {:.1}",
                rp.energy.residual(),
                rc.energy.residual(),
                pcg.mean_iterations()
            );
            assert!(diff < 1e-5 * (tol / 1e-10), "{diff}");
            worst = rp.energy.residual();
        }
        // ‖b‖ carries C·T/Δt with T ≈ 300 K, so 1e-10 of it is ~1e-5 K per step and the
        // ledger drifts by ~2e-10 per step; 1e-12 keeps it at the issue's 1e-8 over
        // hundreds of steps.
        assert!(worst < 1e-9, "{worst}");
    }

    #[test]
    fn non_convergence_is_an_error() {
        let (sys, n) = heat_system();
        let a = SymMatrix::combine(10.0, &sys.capacity, 1.0, &sys.stiffness);
        let mut s = Pcg::new();
        s.max_iterations = 2;
        s.factorize(&a).unwrap();
        let mut b = vec![1.0; n];
        let err = s.solve_in_place(&mut b).unwrap_err();
        assert!(err.to_string().contains("did not converge"), "{err}");
        assert!(
            matches!(err, SolverError::NotConverged { iterations: 2, .. }),
            "{err:?}"
        );
        // a tolerance below round-off stops after a few stalled restarts, not at the
        // iteration limit
        let mut s = Pcg::new();
        s.tolerance = 1e-19;
        s.factorize(&a).unwrap();
        let mut b = vec![1.0; n];
        match s.solve_in_place(&mut b) {
            Err(SolverError::NotConverged { iterations, .. }) => {
                assert!(iterations < s.max_iterations / 10, "{iterations}")
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn bar_solution_and_errors() {
        // 1D bar [1 −1; −1 1] per element plus a unit "capacity" diagonal: SPD tridiagonal.
        let el = ElementDofs::new(2, (0..9).flat_map(|i| [i, i + 1]).collect());
        let p = Arc::new(SparsePattern::from_elements(10, &el).unwrap());
        let a = assemble_matrix::<(), (), _>(&p, &el, |_, _, ae| {
            ae.copy_from_slice(&[1.5, -1.0, -1.0, 1.5]);
            Ok(())
        })
        .unwrap();
        let x_true: Vec<f64> = (0..10).map(|i| (i as f64).sin()).collect();
        let mut b = vec![0.0; 10];
        a.mul_vec(&x_true, &mut b);
        let mut s = Pcg::new();
        assert!(
            s.solve_in_place(&mut b.clone()).is_err(),
            "solve before factorize"
        );
        s.factorize(&a).unwrap();
        s.solve_in_place(&mut b).unwrap();
        for (x, y) in b.iter().zip(&x_true) {
            assert!((x - y).abs() < 1e-9, "{x} vs {y}");
        }
        // a zero right-hand side gives zero in no iterations
        let mut z = vec![0.0; 10];
        s.solve_in_place(&mut z).unwrap();
        assert!(z.iter().all(|v| *v == 0.0) && s.last_iterations() == 0);
        // indefinite diagonal is refused at factorisation
        let mut bad = a.clone();
        let d = bad.pattern.find(3, 3).unwrap();
        bad.values[d] = -1.0;
        assert!(matches!(
            s.factorize(&bad),
            Err(SolverError::NotPositiveDefinite(_))
        ));
    }

    /// Same inputs, same bits.
    #[test]
    fn deterministic() {
        let (sys, n) = heat_system();
        let a = SymMatrix::combine(20.0, &sys.capacity, 1.0, &sys.stiffness);
        let b: Vec<f64> = (0..n).map(|i| 1.0 + (i % 7) as f64).collect();
        let run = || {
            let mut s = Pcg::new();
            s.factorize(&a).unwrap();
            let mut x = b.clone();
            s.solve_in_place(&mut x).unwrap();
            x
        };
        let x1 = run();
        let x2 = std::thread::scope(|sc| sc.spawn(run).join().unwrap());
        assert_eq!(x1, x2);
    }

    /// The quadratic predictor 3Tⁿ − 3Tⁿ⁻¹ + Tⁿ⁻² starts each step closer than the linear
    /// one: on 200 BDF2 steps of the coarse sector, two-level CG needs at least 25 %
    /// fewer iterations per solve (measured 10.8 → 7.3) and Jacobi-PCG too (83 → 55),
    /// with the same temperatures to the tolerance.
    #[test]
    fn quadratic_predictor_saves_iterations() {
        use crate::pmg::{CoarseMap, TwoLevel};
        use crate::transient::TimeGrid;
        let (sys, _, mesh) = heat_system_and_mesh();
        let grid = TimeGrid {
            start: 0.0,
            dt: 3.0 / 200.0,
            steps: 200,
        };
        for two_level in [true, false] {
            let run = |order: usize| {
                let mut p = if two_level {
                    Pcg::with_two_level(TwoLevel::new(CoarseMap::from_mesh(&mesh).unwrap()))
                } else {
                    Pcg::new()
                };
                (p.tolerance, p.extrapolate, p.extrapolation_order) = (1e-12, true, order);
                let (_, t) = bdf2_from_300(&sys, grid, None, &mut p);
                let (solves, iterations) = p.iteration_count().unwrap();
                (iterations as f64 / solves as f64, t)
            };
            let ((linear, t1), (quadratic, t2)) = (run(1), run(2));
            println!("two-level {two_level}: iterations per solve {linear:.2} → {quadratic:.2}");
            assert!(quadratic <= 0.75 * linear, "{linear} → {quadratic}");
            let d = relative_difference(&t1, &t2);
            assert!(d < 1e-9, "{d}");
        }
    }

    /// Two-level (p-multigrid) CG, warm-started from the extrapolated previous step,
    /// reproduces the Cholesky history of a BDF2 run to 1e-9 relative, with and without
    /// prescribed dofs, keeps the energy ledger at round-off (≤ 1e-10), needs at most a
    /// quarter of Jacobi-CG's iterations, and gives the same bits on one thread.
    #[test]
    fn two_level_cg_reproduces_the_direct_solution() {
        use crate::pmg::{CoarseMap, TwoLevel};
        use crate::transient::{Prescribed, TimeGrid};
        let (sys, n, mesh) = heat_system_and_mesh();
        let grid = TimeGrid {
            start: 0.0,
            dt: 3.0 / 40.0,
            steps: 40,
        };
        let fixed: Vec<usize> = (0..n).step_by(97).collect();
        let held = Prescribed::constant(fixed.clone(), vec![310.0; fixed.len()]);
        let two_level = || {
            let mut p = Pcg::with_two_level(TwoLevel::new(CoarseMap::from_mesh(&mesh).unwrap()));
            p.tolerance = 1e-12;
            p.extrapolate = true;
            p
        };
        for prescribed in [None, Some(&held)] {
            let run = |solver: &mut dyn LinearSolver| bdf2_from_300(&sys, grid, prescribed, solver);
            let (rc, tc) = run(&mut Cholesky::new());
            let mut mg = two_level();
            let (rm, tm) = run(&mut mg);
            let mut jacobi = Pcg::new();
            jacobi.tolerance = 1e-12;
            jacobi.extrapolate = true;
            run(&mut jacobi);
            let d = relative_difference(&tc, &tm);
            let (im, ij) = (
                mg.iteration_count().unwrap(),
                jacobi.iteration_count().unwrap(),
            );
            let mean = |c: (usize, usize)| c.1 as f64 / c.0 as f64;
            println!(
                "two-level CG, 40 BDF2 steps, n = {n}, coarse {}, prescribed {}: max |T − \
                 T_chol| / max T = {:.2e}, ledger {:.2e} (cholesky {:.2e}), iterations per \
                 solve {:.2} (Jacobi {:.2})",
                mg.two_level().unwrap().map().n_coarse(),
                prescribed.is_some(),
                d,
                rm.energy.residual(),
                rc.energy.residual(),
                mean(im),
                mean(ij)
            );
            assert!(d < 1e-9, "{d}");
            assert!(rm.energy.residual() <= 1e-10, "{}", rm.energy.residual());
            assert!(mean(im) * 4.0 <= mean(ij), "{} vs {}", mean(im), mean(ij));
            assert_eq!(tm, on_one_thread(|| run(&mut two_level()).1));
        }
    }

    /// The projection predictor (crate::projection) on 80 BDF2 steps of the coarse test
    /// sector, with multigrid CG with and without prescribed dofs and Jacobi CG without:
    /// the history equals Cholesky's to 1e-9 relative, the ledger closes to 1e-10,
    /// the basis restarts (capacity 12 < 80 steps), the iterations fall at least 1.6×
    /// below the extrapolation's (measured 1.96× with multigrid, 2.03× with Jacobi), and
    /// one thread gives the same bits.
    #[test]
    fn projection_predictor_reproduces_the_direct_solution_in_fewer_iterations() {
        use crate::pmg::{CoarseMap, TwoLevel};
        use crate::transient::{Prescribed, TimeGrid};
        let (sys, n, mesh) = heat_system_and_mesh();
        let grid = TimeGrid {
            start: 0.0,
            dt: 3.0 / 80.0,
            steps: 80,
        };
        let fixed: Vec<usize> = (0..n).step_by(97).collect();
        let held = Prescribed::constant(fixed.clone(), vec![310.0; fixed.len()]);
        let make = |multigrid: bool, projection: usize| {
            let mut p = if multigrid {
                Pcg::with_two_level(TwoLevel::new(CoarseMap::from_mesh(&mesh).unwrap()))
            } else {
                Pcg::new()
            };
            p.tolerance = 1e-12;
            p.extrapolate = true;
            p.set_projection(projection);
            p
        };
        let mean = |c: (usize, usize)| c.1 as f64 / c.0 as f64;
        for prescribed in [None, Some(&held)] {
            let run = |solver: &mut dyn LinearSolver| bdf2_from_300(&sys, grid, prescribed, solver);
            let (_, tc) = run(&mut Cholesky::new());
            // Jacobi (slow in a debug build) on the free case only
            let solvers: &[bool] = if prescribed.is_some() {
                &[true]
            } else {
                &[true, false]
            };
            for &multigrid in solvers {
                let mut plain = make(multigrid, 0);
                run(&mut plain);
                let mut projected = make(multigrid, 12);
                let (rp, tp) = run(&mut projected);
                let d = relative_difference(&tc, &tp);
                let (ip, i0) = (
                    mean(projected.iteration_count().unwrap()),
                    mean(plain.iteration_count().unwrap()),
                );
                println!(
                    "projection 12, {} CG, prescribed {}: max |T − T_chol| / max T = {d:.2e}, \
                     ledger {:.2e}, iterations per solve {ip:.2} (extrapolation {i0:.2}), \
                     basis at the end {}",
                    if multigrid { "multigrid" } else { "Jacobi" },
                    prescribed.is_some(),
                    rp.energy.residual(),
                    projected.projection_len()
                );
                assert!(d < 1e-9, "{d}");
                assert!(rp.energy.residual() <= 1e-10, "{}", rp.energy.residual());
                assert!(ip * 1.6 <= i0, "{ip} vs {i0}");
                assert!(projected.projection_len() <= 12);
                if multigrid {
                    assert_eq!(tp, on_one_thread(|| run(&mut make(multigrid, 12)).1));
                }
            }
        }
    }

    /// The f32-Cholesky-preconditioned CG, warm-started from the extrapolated previous
    /// step, reproduces the f64 Cholesky history of a BDF2 run to 1e-9 K relative, keeps
    /// the energy ledger at round-off (≤ 1e-10), needs few iterations per step, and gives
    /// the same bits on another thread.
    /// With prescribed dofs (identity rows and columns in A) the f32-factor CG on the
    /// upper triangle gives the Cholesky history to 1e-9 relative and closes the ledger
    /// to 1e-10, the reaction heat included.
    #[test]
    fn f32_factor_with_prescribed_dofs_matches_cholesky() {
        use crate::transient::{Prescribed, TimeGrid};
        let (sys, n) = heat_system();
        let fixed: Vec<usize> = (0..n).step_by(97).collect();
        let prescribed = Prescribed::constant(fixed.clone(), vec![310.0; fixed.len()]);
        let grid = TimeGrid {
            start: 0.0,
            dt: 0.1,
            steps: 12,
        };
        let run =
            |solver: &mut dyn LinearSolver| bdf2_from_300(&sys, grid, Some(&prescribed), solver);
        let (rc, tc) = run(&mut Cholesky::new());
        let mut p = Pcg::with_preconditioner(Preconditioner::CholeskyF32);
        p.tolerance = 1e-12;
        p.extrapolate = true;
        let (rp, tp) = run(&mut p);
        assert!(rc.energy.prescribed.abs() > 0.0, "{:?}", rc.energy);
        let d = relative_difference(&tc, &tp);
        assert!(d < 1e-9, "{d}");
        assert!(rp.energy.residual() <= 1e-10, "{}", rp.energy.residual());
        assert!(p
            .matrix
            .as_ref()
            .is_some_and(|a| a.pattern.triangles() == Triangles::Upper));
        assert_eq!(p.iteration_count().map(|c| c.0), Some(12));
    }

    /// A step matrix whose entries overflow f32 (the sector's A scaled by 1e39): the f32
    /// factor breaks down with [`SolverError::SinglePrecision`]; with
    /// [`Pcg::or_two_level_on_breakdown`] the two-level cycle takes over and the solve
    /// equals Cholesky's to 1e-9 relative.
    #[test]
    fn f32_breakdown_falls_back_to_the_two_level_cycle() {
        use crate::pmg::{CoarseMap, TwoLevel};
        let (sys, n, mesh) = heat_system_and_mesh();
        let dt = 3.0 / 40.0;
        let mut a = SymMatrix::combine(1.0 / dt, &sys.capacity, 1.0, &sys.stiffness);
        a.values.iter_mut().for_each(|v| *v *= 1e39);
        let mut b = step(&sys, dt, 0.0, &vec![300.0; n]);
        b.iter_mut().for_each(|v| *v *= 1e39);
        let mut direct = b.clone();
        let mut chol = Cholesky::new();
        chol.factorize(&a).unwrap();
        chol.solve_in_place(&mut direct).unwrap();
        let mut bare = Pcg::with_preconditioner(Preconditioner::CholeskyF32);
        match bare.factorize(&a) {
            Err(SolverError::SinglePrecision(_)) => {}
            other => panic!("expected the f32 factor to break down, got {other:?}"),
        }
        let mut p = Pcg::with_preconditioner(Preconditioner::CholeskyF32)
            .or_two_level_on_breakdown(TwoLevel::new(CoarseMap::from_mesh(&mesh).unwrap()));
        p.tolerance = 1e-12;
        p.factorize(&a).unwrap();
        assert_eq!(p.name(), "pcg-two-level");
        assert!(p.breakdown().is_some() && p.factor32.is_none());
        let mut x = b.clone();
        p.solve_in_place(&mut x).unwrap();
        let d = relative_difference(&direct, &x);
        assert!(d < 1e-9, "{d}");
        // a factor that does not break down keeps the f32 preconditioner
        let a1 = SymMatrix::combine(1.0 / dt, &sys.capacity, 1.0, &sys.stiffness);
        let mut q = Pcg::with_preconditioner(Preconditioner::CholeskyF32)
            .or_two_level_on_breakdown(TwoLevel::new(CoarseMap::from_mesh(&mesh).unwrap()));
        q.factorize(&a1).unwrap();
        assert_eq!((q.name(), q.breakdown()), ("pcg-cholesky-f32", None));
    }

    #[test]
    fn f32_factor_preconditioner_reproduces_the_direct_solution() {
        use crate::transient::TimeGrid;
        let (sys, n) = heat_system();
        let grid = TimeGrid {
            start: 0.0,
            dt: 3.0 / 40.0,
            steps: 40,
        };
        let run = |solver: &mut dyn LinearSolver| bdf2_from_300(&sys, grid, None, solver);
        let mixed = || {
            let mut p = Pcg::with_preconditioner(Preconditioner::CholeskyF32);
            p.tolerance = 1e-12;
            p.extrapolate = true;
            p
        };
        let (rc, tc) = run(&mut Cholesky::new());
        let mut pcg = mixed();
        let (rp, tp) = run(&mut pcg);
        let d = relative_difference(&tc, &tp);
        println!(
            "f32-Cholesky PCG, 40 BDF2 steps, n = {n}: max |T − T_chol| / max T = {:.2e}, \
             ledger residual {:.2e} (cholesky {:.2e}), mean iterations {:.2}",
            d,
            rp.energy.residual(),
            rc.energy.residual(),
            pcg.mean_iterations()
        );
        assert!(d < 1e-9, "{d}");
        assert!(rp.energy.residual() <= 1e-10, "{}", rp.energy.residual());
        assert!(pcg.mean_iterations() < 10.0, "{}", pcg.mean_iterations());
        assert_eq!(tp, on_one_thread(|| run(&mut mixed()).1));
    }
}
