//! Linear solvers behind one small trait, and Dirichlet constraints by elimination.
//!
//! The default solver is faer's sparse supernodal Cholesky: the symbolic analysis (AMD
//! ordering, elimination tree) is done once per pattern and reused for every numeric
//! factorisation; each time step is then one forward/back substitution.
//!
//! Determinism: every faer call here is given `Par::Seq` explicitly, so the dense kernels
//! inside the factorisation never split their sums by thread count, and the solver has no
//! process-wide side effect (faer's global parallelism setting is left alone).

use crate::sparse::{SparsePattern, SymMatrix};
use crate::SolverError;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, LltRef, SymbolicCholesky, SymbolicCholeskyRaw,
};
use faer::sparse::{FaerError, SparseColMatRef};
use faer::{Conj, MatMut, Par};
use std::sync::Arc;

/// A solver for symmetric positive-definite systems A x = b.
pub trait LinearSolver: Send {
    /// Factorise (or otherwise prepare for) `a`; called once per distinct matrix.
    fn factorize(&mut self, a: &SymMatrix) -> Result<(), SolverError>;
    /// [`LinearSolver::factorize`] for a matrix the caller no longer needs: a solver
    /// that keeps A (PCG, for its mat-vecs) takes it instead of copying it.
    fn factorize_owned(&mut self, a: SymMatrix) -> Result<(), SolverError> {
        self.factorize(&a)
    }
    /// Overwrite `b` with A⁻¹ b for the last factorised A.
    fn solve_in_place(&mut self, b: &mut [f64]) -> Result<(), SolverError>;
    fn name(&self) -> &'static str;
    /// (solves, iterations) since the solver was made, for an iterative solver.
    fn iteration_count(&self) -> Option<(usize, usize)> {
        None
    }
    /// Whether a solve is exact up to round-off (a direct factorisation): A x = b then
    /// holds to the backward error of the factor, which callers may rely on to update
    /// A x without a product. False for an iterative solver (its solves stop at a
    /// tolerance).
    fn is_direct(&self) -> bool {
        false
    }
    /// [`LinearSolver::factorize`], naming the matrix by `key` (a fingerprint of its
    /// values) so that a solver that keeps earlier factorisations
    /// ([`Cholesky::keep_factors`]) can [`LinearSolver::recall`] it later.
    fn factorize_keyed(&mut self, key: u64, a: SymMatrix) -> Result<(), SolverError> {
        let _ = key;
        self.factorize_owned(a)
    }
    /// Make the factorisation made under `key` the current one, if the solver still
    /// holds it; false otherwise (the caller then factorises).
    fn recall(&mut self, key: u64) -> bool {
        let _ = key;
        false
    }
}

/// A fingerprint of a matrix (its values' bits, its indices, anything else the caller
/// mixes in): a multiply–rotate fold, fast enough to run over every value when a
/// factorisation might be reused (a keyed hash such as SipHash takes ~10× longer).
pub fn fingerprint(seed: u64, words: impl IntoIterator<Item = u64>) -> u64 {
    const K: u64 = 0x9E37_79B9_7F4A_7C15;
    words
        .into_iter()
        .fold(seed, |h, w| (h.rotate_left(5) ^ w).wrapping_mul(K))
}

/// Largest memory, in bytes, the numeric Cholesky factorisation may take (the factor
/// values, 8 B each, plus faer's workspace), checked from the symbolic analysis before
/// anything is allocated: 8 GB.
pub const FACTOR_MEMORY_LIMIT: u64 = 8_000_000_000;

/// The parallelism of every faer call: sequential, for results independent of the
/// thread count.
const PAR: Par = Par::Seq;

/// Sparse Cholesky LLᵀ (faer), symbolic analysis cached across factorisations.
///
/// The cache holds the `Arc` of the pattern it was computed for and is reused only for
/// the same `Arc` (`Arc::ptr_eq`): holding it keeps the pattern alive, so a new pattern
/// can never be mistaken for it by sharing its address.
#[derive(Default)]
pub struct Cholesky {
    symbolic: Option<(Arc<SparsePattern>, SymbolicCholesky<u32>)>,
    /// Numeric values of L on the symbolic structure, valid when `factored`.
    values: Vec<f64>,
    factored: bool,
    /// The key of `values` ([`LinearSolver::factorize_keyed`]).
    key: Option<u64>,
    /// Earlier factorisations on the same symbolic structure, most recent last, and the
    /// bytes they may take ([`Cholesky::keep_factors`]).
    kept: Vec<(u64, Vec<f64>)>,
    keep_bytes: u64,
}

impl Cholesky {
    pub fn new() -> Self {
        Self::default()
    }

    /// Keep up to `bytes` of earlier factorisations (8 B per value of L) for
    /// [`LinearSolver::recall`]; 0 (the default) keeps none. The least recently used
    /// are dropped first.
    pub fn keep_factors(&mut self, bytes: u64) {
        self.keep_bytes = bytes;
        self.trim_kept(0);
    }

    /// Drop kept factors, oldest first, until `extra` more values fit the budget.
    fn trim_kept(&mut self, extra: usize) {
        let bytes = |kept: &[(u64, Vec<f64>)]| {
            8 * (kept.iter().map(|k| k.1.len()).sum::<usize>() + extra) as u64
        };
        while !self.kept.is_empty() && bytes(&self.kept) > self.keep_bytes {
            self.kept.remove(0);
        }
    }

    /// The current factorisation moves to the kept ones (if it has a key and fits).
    fn retire_current(&mut self) {
        if let (true, Some(key)) = (self.factored, self.key.take()) {
            let len = self.values.len();
            if 8 * len as u64 <= self.keep_bytes {
                self.trim_kept(len);
                self.kept.push((key, std::mem::take(&mut self.values)));
            }
        }
        self.factored = false;
    }

    /// The symbolic factor of `pattern`: the cached one if computed for this very pattern,
    /// else a new AMD analysis (which replaces the cache).
    pub(crate) fn symbolic_for(
        &mut self,
        pattern: &Arc<SparsePattern>,
    ) -> Result<&SymbolicCholesky<u32>, SolverError> {
        let cached = matches!(&self.symbolic, Some((p, _)) if Arc::ptr_eq(p, pattern));
        if !cached {
            self.symbolic = None;
            // kept factors belong to the old structure
            self.kept.clear();
            self.key = None;
            let s = factorize_symbolic_cholesky(
                pattern.symbolic().as_ref(),
                pattern.side(),
                Default::default(),
                Default::default(),
            )
            .map_err(|e| {
                faer_error(
                    e,
                    &format!("the symbolic Cholesky analysis of {} dofs", pattern.n()),
                )
            })?;
            return Ok(&self.symbolic.insert((pattern.clone(), s)).1);
        }
        self.symbolic
            .as_ref()
            .map(|(_, s)| s)
            .ok_or_else(|| SolverError::Input("no symbolic factor".into()))
    }
}

/// The size and work of a Cholesky factor from faer's symbolic analysis, before any
/// numeric work (used to choose the solver and to estimate memory and run time).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FactorSize {
    pub dofs: usize,
    /// Nonzeros of A (both triangles, whichever the pattern stores).
    pub matrix_values: usize,
    /// Stored values of L (structural nonzeros, including the explicit zeros of relaxed
    /// supernodes), 8 B each.
    pub values: usize,
    /// Row indices of L's structure (one per row of each supernode), 4 B each.
    pub row_indices: usize,
    /// Bytes of faer's scratch for the numeric factorisation.
    pub workspace_bytes: usize,
    /// Σⱼ cⱼ², cⱼ the number of entries of column j of L: the multiply–adds of the
    /// numeric factorisation, up to a constant.
    pub flops: f64,
}

impl FactorSize {
    /// Bytes the numeric factorisation needs, as [`check_factor_memory`] counts them:
    /// 8 · values + workspace.
    pub fn bytes(&self) -> u64 {
        (self.values as u64)
            .saturating_mul(8)
            .saturating_add(self.workspace_bytes as u64)
    }
    /// Bytes the two triangular sweeps of one solve read: L's values and row indices
    /// twice (forward and back substitution), 2 · (8 · values + 4 · row indices).
    pub fn solve_bytes(&self) -> u64 {
        16 * self.values as u64 + 8 * self.row_indices as u64
    }
    /// Bytes of the single-precision numeric factorisation ([`CholeskyF32`]): 4 · values
    /// plus about half of the f64 workspace (its largest part is a permuted copy of A's
    /// values and row indices, 12 B per entry in f64, 8 B in f32).
    pub fn f32_bytes(&self) -> u64 {
        4 * self.values as u64 + self.workspace_bytes as u64 / 2
    }
    /// Bytes one application of the f32 factor reads: both sweeps over 4-byte values and
    /// 4-byte row indices.
    pub fn f32_solve_bytes(&self) -> u64 {
        8 * (self.values as u64 + self.row_indices as u64)
    }
    /// The entries of A's upper triangle and diagonal, (nonzeros + n) / 2: what a
    /// symmetric matrix of the linear paths stores.
    pub fn upper_values(&self) -> u64 {
        (self.matrix_values as u64 + self.dofs as u64) / 2
    }
    /// Estimated peak bytes of a linear transient on this factor, at its numeric
    /// factorisation: the upper-triangle pattern (4 B per stored entry), C and K (8 B
    /// each), the step matrix A (8 B), 24 n-vectors (16 of the stepping, the mat-vecs'
    /// block vectors), the rest of the run ([`run_bytes`]), and the factorisation
    /// itself: 8 · values plus faer's workspace with `f32 = false`; its f32 copy of A
    /// (4 B per stored entry), [`FactorSize::f32_bytes`] with `f32 = true`.
    pub fn peak_bytes(&self, f32: bool) -> u64 {
        if f32 {
            self.f32_peak_bytes(0)
        } else {
            self.common_bytes() + self.bytes()
        }
    }
    /// [`FactorSize::peak_bytes`] of the f32 factor with a CG projection basis of `basis`
    /// bytes ([`crate::pcg::Pcg::set_projection`]): the basis fills during the stepping,
    /// after the factorisation's f32 copy of A and half workspace are freed, so the peak
    /// holds L and the larger of the two.
    pub fn f32_peak_bytes(&self, basis: u64) -> u64 {
        let temporaries = 4 * self.upper_values() + self.workspace_bytes as u64 / 2;
        self.common_bytes() + 4 * self.values as u64 + temporaries.max(basis)
    }
    /// The pattern, C, K, A, 24 n-vectors and the rest of the run, beside the solver.
    fn common_bytes(&self) -> u64 {
        28 * self.upper_values() + 24 * 8 * self.dofs as u64 + run_bytes(self.dofs)
    }
}

/// The bytes of a run on `dofs` dofs beside its matrices and solver: the process and
/// its libraries (20 MB) and 40 n-vectors for the mesh, the output fields kept and the
/// writers' buffers. With it the peaks of [`FactorSize::peak_bytes`] and of multigrid CG
/// came within −8 % to +8 % of the peak RSS measured on the vented sector at 37 k, 222 k
/// and 1.08 M dofs (README "Large models"); without it they were 4–47 % low.
pub fn run_bytes(dofs: usize) -> u64 {
    20_000_000 + 40 * 8 * dofs as u64
}

/// Bytes of the numeric factorisation: 8 · `factor_values` (the values of L) plus the
/// `workspace` bytes; an error above `limit` naming the estimate.
pub fn check_factor_memory(
    dofs: usize,
    factor_values: usize,
    workspace: usize,
    limit: u64,
) -> Result<(), SolverError> {
    let bytes = (factor_values as u64)
        .saturating_mul(8)
        .saturating_add(workspace as u64);
    if bytes > limit {
        return Err(SolverError::MemoryLimit {
            dofs,
            factor_values,
            bytes,
            limit,
        });
    }
    Ok(())
}

/// A non-algorithmic faer failure during `what` as a solver error: an allocation failure
/// is [`SolverError::OutOfMemory`] (never "singular"), an index overflow an input error.
pub fn faer_error(e: FaerError, what: &str) -> SolverError {
    match e {
        FaerError::OutOfMemory => SolverError::OutOfMemory(format!("allocation failed in {what}")),
        FaerError::IndexOverflow => SolverError::Input(format!("index overflow in {what}")),
        // `FaerError` is non-exhaustive.
        other => SolverError::Input(format!("{what}: {other:?}")),
    }
}

fn scratch(req: faer::dyn_stack::StackReq) -> Result<MemBuffer, SolverError> {
    MemBuffer::try_new(req).map_err(|_| {
        SolverError::OutOfMemory(format!("{} bytes of Cholesky workspace", req.size_bytes()))
    })
}

impl Cholesky {
    /// The symbolic analysis of `pattern` (kept for the factorisations of matrices on
    /// it) and the size of the factor it gives.
    pub fn analyse(&mut self, pattern: &Arc<SparsePattern>) -> Result<FactorSize, SolverError> {
        let sym = self.symbolic_for(pattern)?;
        let row_indices = match sym.raw() {
            SymbolicCholeskyRaw::Simplicial(s) => s.row_idx().len(),
            SymbolicCholeskyRaw::Supernodal(s) => s.row_idx().len(),
        };
        Ok(FactorSize {
            dofs: sym.nrows(),
            matrix_values: pattern.nonzeros(),
            flops: factor_flops(sym.raw()),
            values: sym.len_val(),
            row_indices,
            workspace_bytes: sym
                .factorize_numeric_llt_scratch::<f64>(PAR, Default::default())
                .size_bytes(),
        })
    }
}

/// Σⱼ cⱼ² over the columns of L. Supernode s of width w with r rows below its diagonal
/// block has the column counts r + w, r + w − 1, …, r + 1.
fn factor_flops(raw: &SymbolicCholeskyRaw<u32>) -> f64 {
    match raw {
        SymbolicCholeskyRaw::Simplicial(s) => s
            .col_ptr()
            .windows(2)
            .map(|w| ((w[1] - w[0]) as f64).powi(2))
            .sum(),
        SymbolicCholeskyRaw::Supernodal(s) => {
            let (begin, end, rows) = (
                s.supernode_begin(),
                s.supernode_end(),
                s.col_ptr_for_row_idx(),
            );
            (0..s.n_supernodes())
                .map(|k| {
                    let w = (end[k] - begin[k]) as f64;
                    let r = (rows[k + 1] - rows[k]) as f64;
                    // Σ_{m=1..w} (r + m)²
                    w * r * r + r * w * (w + 1.0) + w * (w + 1.0) * (2.0 * w + 1.0) / 6.0
                })
                .sum()
        }
    }
}

impl LinearSolver for Cholesky {
    fn factorize(&mut self, a: &SymMatrix) -> Result<(), SolverError> {
        self.factored = false;
        self.key = None;
        let mut values = std::mem::take(&mut self.values);
        let sym = self.symbolic_for(&a.pattern)?;
        let len = sym.len_val();
        let req = sym.factorize_numeric_llt_scratch::<f64>(PAR, Default::default());
        check_factor_memory(sym.nrows(), len, req.size_bytes(), FACTOR_MEMORY_LIMIT)?;
        values.clear();
        values.try_reserve_exact(len).map_err(|_| {
            SolverError::OutOfMemory(format!(
                "{len} values ({:.2} GB) of the Cholesky factor",
                len as f64 * 8.0 / 1e9
            ))
        })?;
        values.resize(len, 0.0);
        let mut buf = scratch(req)?;
        let result = sym
            .factorize_numeric_llt(
                &mut values,
                a.as_faer(),
                a.pattern.side(),
                Default::default(),
                PAR,
                MemStack::new(&mut buf),
                Default::default(),
            )
            .map(|_| ())
            .map_err(|e| SolverError::NotPositiveDefinite(format!("{e:?}")));
        self.values = values;
        result?;
        self.factored = true;
        Ok(())
    }

    fn solve_in_place(&mut self, b: &mut [f64]) -> Result<(), SolverError> {
        let sym = match &self.symbolic {
            Some((_, s)) if self.factored => s,
            _ => return Err(SolverError::Input("solve before factorisation".into())),
        };
        let n = b.len();
        if n != sym.nrows() {
            return Err(SolverError::Input(format!(
                "right-hand side of length {n} for a {} × {} factor",
                sym.nrows(),
                sym.ncols()
            )));
        }
        let mut buf = scratch(sym.solve_in_place_scratch::<f64>(1, PAR))?;
        LltRef::<'_, u32, f64>::new(sym, &self.values).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(b, n, 1),
            PAR,
            MemStack::new(&mut buf),
        );
        Ok(())
    }

    fn name(&self) -> &'static str {
        "cholesky"
    }
    fn is_direct(&self) -> bool {
        true
    }
    fn factorize_keyed(&mut self, key: u64, a: SymMatrix) -> Result<(), SolverError> {
        // a refactorisation under a key replaces what was kept under it
        self.kept.retain(|k| k.0 != key);
        self.retire_current();
        self.factorize(&a)?;
        self.key = Some(key);
        Ok(())
    }
    fn recall(&mut self, key: u64) -> bool {
        if self.factored && self.key == Some(key) {
            return true;
        }
        let Some(pos) = self.kept.iter().position(|k| k.0 == key) else {
            return false;
        };
        let (_, values) = self.kept.remove(pos);
        self.retire_current();
        self.values = values;
        self.key = Some(key);
        self.factored = true;
        true
    }
}

/// Subnormal f32 numbers flushed to zero (x86-64 MXCSR FTZ and DAZ) on this thread while
/// the guard lives, restored on drop. The fill of an f32 factor decays through the
/// subnormal range (below 1.2e-38), where each operation costs ~100 ordinary ones:
/// measured on the 222 k-dof vented sector, the f32 factorisation took 89.5 s against
/// 4.5 s for f64. Values that small are far below the preconditioner's own rounding
/// (6e-8), and the flush is the same on every run, so results stay deterministic.
struct FlushSubnormals {
    #[cfg(target_arch = "x86_64")]
    saved: u32,
}

impl FlushSubnormals {
    #[allow(deprecated)] // the intrinsics are the documented way to set MXCSR
    fn new() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: SSE is part of x86-64; only the FTZ (bit 15) and DAZ (bit 6) modes
            // change, no exception is unmasked.
            let saved = unsafe { std::arch::x86_64::_mm_getcsr() };
            unsafe { std::arch::x86_64::_mm_setcsr(saved | 0x8040) };
            FlushSubnormals { saved }
        }
        #[cfg(not(target_arch = "x86_64"))]
        FlushSubnormals {}
    }
}

impl Drop for FlushSubnormals {
    #[allow(deprecated)]
    fn drop(&mut self) {
        // SAFETY: restores the value read in `new`.
        #[cfg(target_arch = "x86_64")]
        unsafe {
            std::arch::x86_64::_mm_setcsr(self.saved)
        };
    }
}

/// A single-precision Cholesky factor LLᵀ ≈ A of an f64 matrix (4 B per value of L, half
/// of [`Cholesky`]), for use as a preconditioner: z = (LLᵀ)⁻¹ r is computed in f32 from r
/// scaled by 1/‖r‖∞ (so no residual under- or overflows f32) and scaled back. Same
/// symbolic analysis (AMD, supernodal) as [`Cholesky`], sequential.
#[derive(Default)]
pub struct CholeskyF32 {
    /// Holds the cached symbolic analysis only.
    analysis: Cholesky,
    values: Vec<f32>,
    factored: bool,
    /// The scaled right-hand side in f32 and faer's solve workspace, kept between
    /// applications (sized once).
    work: std::sync::Mutex<(Vec<f32>, Option<MemBuffer>)>,
}

impl CholeskyF32 {
    pub fn new() -> Self {
        Self::default()
    }

    /// A factor that reuses the symbolic analysis `analysis` already holds (from
    /// [`Cholesky::analyse`] on the pattern it will factorise), instead of repeating the
    /// AMD ordering: the same analysis, so the same factor.
    pub fn from_analysis(mut analysis: Cholesky) -> Self {
        analysis.values = Vec::new();
        analysis.factored = false;
        CholeskyF32 {
            analysis,
            ..Self::default()
        }
    }

    /// The symbolic analysis of `pattern` (kept for the factorisation) and its factor size
    /// (its `bytes()` count 8 B per value; this factor stores 4).
    pub fn analyse(&mut self, pattern: &Arc<SparsePattern>) -> Result<FactorSize, SolverError> {
        self.analysis.analyse(pattern)
    }

    /// Factorise `a` rounded to f32; refused above [`FACTOR_MEMORY_LIMIT`] (4 B per
    /// value plus workspace) before the numeric work.
    pub fn factorize(&mut self, a: &SymMatrix) -> Result<(), SolverError> {
        self.factored = false;
        let mut values = std::mem::take(&mut self.values);
        let sym = self.analysis.symbolic_for(&a.pattern)?;
        let len = sym.len_val();
        let req = sym.factorize_numeric_llt_scratch::<f32>(PAR, Default::default());
        let bytes = 4 * len as u64 + req.size_bytes() as u64;
        if bytes > FACTOR_MEMORY_LIMIT {
            return Err(SolverError::MemoryLimit {
                dofs: sym.nrows(),
                factor_values: len,
                bytes,
                limit: FACTOR_MEMORY_LIMIT,
            });
        }
        let a32: Vec<f32> = a.values.iter().map(|&v| v as f32).collect();
        values.clear();
        values.try_reserve_exact(len).map_err(|_| {
            SolverError::OutOfMemory(format!(
                "{len} values ({:.2} GB) of the f32 Cholesky factor",
                len as f64 * 4.0 / 1e9
            ))
        })?;
        values.resize(len, 0.0);
        let mut buf = scratch(req)?;
        let flush = FlushSubnormals::new();
        let result = sym
            .factorize_numeric_llt(
                &mut values,
                SparseColMatRef::new(a.pattern.symbolic().as_ref(), &a32),
                a.pattern.side(),
                Default::default(),
                PAR,
                MemStack::new(&mut buf),
                Default::default(),
            )
            .map(|_| ())
            .map_err(|e| SolverError::SinglePrecision(format!("{e:?}")));
        drop(flush);
        drop(a32);
        self.values = values;
        result?;
        self.factored = true;
        Ok(())
    }

    /// z = (LLᵀ)⁻¹ r, in f32 on r/‖r‖∞, scaled back (z = 0 for r = 0).
    pub fn apply(&self, r: &[f64], z: &mut [f64]) -> Result<(), SolverError> {
        let sym = match &self.analysis.symbolic {
            Some((_, s)) if self.factored && s.nrows() == r.len() => s,
            _ => {
                return Err(SolverError::Input(
                    "f32 factor applied before factorisation".into(),
                ))
            }
        };
        let scale = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if scale == 0.0 {
            z.iter_mut().for_each(|v| *v = 0.0);
            return Ok(());
        }
        let mut guard = self.work.lock().unwrap_or_else(|e| e.into_inner());
        let (w, buf) = &mut *guard;
        w.clear();
        w.extend(r.iter().map(|&v| (v / scale) as f32));
        let n = w.len();
        let req = sym.solve_in_place_scratch::<f32>(1, PAR);
        let buf = match buf {
            Some(b) if b.len() >= req.size_bytes() => b,
            _ => buf.insert(scratch(req)?),
        };
        let flush = FlushSubnormals::new();
        LltRef::<'_, u32, f32>::new(sym, &self.values).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(w, n, 1),
            PAR,
            MemStack::new(buf),
        );
        drop(flush);
        for (zi, wi) in z.iter_mut().zip(w.iter()) {
            *zi = f64::from(*wi) * scale;
        }
        Ok(())
    }
}

/// Prescribed values on some dofs, applied by elimination: the constrained rows and
/// columns of A are replaced by the identity and the known values are moved to the
/// right-hand side (`b -= A[:, p] v_p`, `b_p = v_p`), which keeps A symmetric positive
/// definite.
#[derive(Clone, Debug, Default)]
pub struct Dirichlet {
    /// Sorted, unique constrained dofs.
    pub dofs: Vec<usize>,
    mask: Vec<bool>,
    /// For each constrained dof p: the (row, value) entries of the original column p
    /// at free rows (filled by `apply_to_matrix`).
    columns: Vec<Vec<(usize, f64)>>,
}

impl Dirichlet {
    pub fn new(n: usize, mut dofs: Vec<usize>) -> Self {
        dofs.sort_unstable();
        dofs.dedup();
        let mut mask = vec![false; n];
        for &d in &dofs {
            mask[d] = true;
        }
        Dirichlet {
            dofs,
            mask,
            columns: Vec::new(),
        }
    }
    pub fn is_empty(&self) -> bool {
        self.dofs.is_empty()
    }
    pub fn is_constrained(&self, dof: usize) -> bool {
        self.mask.get(dof).copied().unwrap_or(false)
    }

    /// Replace constrained rows/columns of `a` by the identity, remembering the columns.
    pub fn apply_to_matrix(&mut self, a: &mut SymMatrix) {
        if self.dofs.is_empty() {
            return;
        }
        self.columns = a.columns(&self.dofs);
        for col in &mut self.columns {
            col.retain(|&(i, _)| !self.mask[i]);
        }
        let ri = a.pattern.row_idx();
        for j in 0..a.n() {
            for idx in a.pattern.column(j) {
                let i = ri[idx] as usize;
                if self.mask[i] || self.mask[j] {
                    a.values[idx] = if i == j { 1.0 } else { 0.0 };
                }
            }
        }
    }

    /// Lift the right-hand side for prescribed `values` (one per constrained dof).
    pub fn apply_to_rhs(&self, b: &mut [f64], values: &[f64]) {
        for (k, col) in self.columns.iter().enumerate() {
            for &(i, aip) in col {
                b[i] -= aip * values[k];
            }
        }
        for (k, &p) in self.dofs.iter().enumerate() {
            b[p] = values[k];
        }
    }
}

#[cfg(test)]
mod tests {
    /// A tridiagonal (chain) matrix factors with no fill: L has n + (n − 1) values and
    /// column counts 2, …, 2, 1, so Σ c² = 4 (n − 1) + 1.
    #[test]
    fn chain_has_no_fill() {
        let n = 50;
        let el = ElementDofs::new(2, (0..n - 1).flat_map(|i| [i, i + 1]).collect());
        let p = Arc::new(SparsePattern::upper_from_elements(n, &el).unwrap());
        let f = Cholesky::new().analyse(&p).unwrap();
        assert_eq!(f.dofs, n);
        assert_eq!(
            (f.matrix_values, f.upper_values()),
            (3 * n - 2, 2 * n as u64 - 1)
        );
        assert_eq!(p.nnz(), 2 * n - 1);
        // both triangles stored give the same factor
        let both = Arc::new(SparsePattern::from_elements(n, &el).unwrap());
        let g = Cholesky::new().analyse(&both).unwrap();
        assert_eq!((both.nnz(), g.matrix_values), (3 * n - 2, 3 * n - 2));
        assert_eq!((g.values, g.flops), (f.values, f.flops));
        assert!(f.values >= 2 * n - 1, "{f:?}");
        assert_eq!(f.flops, (4 * (n - 1) + 1) as f64);
    }

    /// A dense block of m dofs (one element coupling all): column counts m, m − 1, …, 1.
    #[test]
    fn dense_block_counts() {
        let m = 40;
        let el = ElementDofs::new(m, (0..m).collect());
        let p = Arc::new(SparsePattern::upper_from_elements(m, &el).unwrap());
        let f = Cholesky::new().analyse(&p).unwrap();
        let exact: f64 = (1..=m).map(|c| (c * c) as f64).sum();
        assert_eq!(f.flops, exact);
        assert!(f.values >= m * (m + 1) / 2, "{f:?}");
    }

    use super::*;
    use crate::sparse::{assemble_matrix, ElementDofs, SparsePattern};
    use std::sync::Arc;

    /// Bar of 4 linear elements with u(0) = 0, u(4) = 2: the solution is linear, with
    /// the matrix stored in both triangles or in the upper one.
    #[test]
    fn cholesky_with_dirichlet_solves_a_bar() {
        let el = ElementDofs::new(2, vec![0, 1, 1, 2, 2, 3, 3, 4]);
        for p in [
            SparsePattern::from_elements(5, &el).unwrap(),
            SparsePattern::upper_from_elements(5, &el).unwrap(),
        ] {
            let p = Arc::new(p);
            let mut a = assemble_matrix::<(), (), _>(&p, &el, |_, _, ae| {
                ae.copy_from_slice(&[1.0, -1.0, -1.0, 1.0]);
                Ok(())
            })
            .unwrap();
            let mut bc = Dirichlet::new(5, vec![4, 0]);
            bc.apply_to_matrix(&mut a);
            assert_eq!(bc.columns, vec![vec![(1, -1.0)], vec![(3, -1.0)]]);
            let mut b = vec![0.0; 5];
            bc.apply_to_rhs(&mut b, &[0.0, 2.0]);
            let mut s = Cholesky::new();
            s.factorize(&a).unwrap();
            s.solve_in_place(&mut b).unwrap();
            for (i, v) in b.iter().enumerate() {
                assert!((v - 0.5 * i as f64).abs() < 1e-14, "{b:?}");
            }
        }
    }

    #[test]
    fn singular_matrix_is_an_error_not_a_panic() {
        let el = ElementDofs::new(2, vec![0, 1]);
        let p = Arc::new(SparsePattern::upper_from_elements(2, &el).unwrap());
        let a = assemble_matrix::<(), (), _>(&p, &el, |_, _, ae| {
            ae.copy_from_slice(&[1.0, -1.0, -1.0, 1.0]);
            Ok(())
        })
        .unwrap();
        let mut s = Cholesky::new();
        assert!(matches!(
            s.factorize(&a),
            Err(SolverError::NotPositiveDefinite(_))
        ));
    }

    /// The pattern of a chain of 2-node elements through the nodes in `order`.
    fn chain_pattern(n: usize, order: &[usize]) -> (ElementDofs, SparsePattern) {
        let dofs: Vec<usize> = order.windows(2).flat_map(|w| [w[0], w[1]]).collect();
        let el = ElementDofs::new(2, dofs);
        let p = SparsePattern::upper_from_elements(n, &el).unwrap();
        (el, p)
    }

    /// Unit springs along the chain, each node also tied to ground by a unit spring (so A
    /// is positive definite), and a right-hand side.
    fn chain_matrix(el: &ElementDofs, p: Arc<SparsePattern>) -> (SymMatrix, Vec<f64>) {
        let n = p.n();
        let mut a = assemble_matrix::<(), (), _>(&p, el, |_, _, ae| {
            ae.copy_from_slice(&[1.0, -1.0, -1.0, 1.0]);
            Ok(())
        })
        .unwrap();
        for i in 0..n {
            let k = a.pattern.find(i, i).unwrap();
            a.values[k] += 1.0;
        }
        let b = (0..n).map(|i| 1.0 + i as f64).collect();
        (a, b)
    }

    fn chain(n: usize, order: &[usize]) -> (SymMatrix, Vec<f64>) {
        let (el, p) = chain_pattern(n, order);
        chain_matrix(&el, Arc::new(p))
    }

    fn residual(a: &SymMatrix, x: &[f64], b: &[f64]) -> f64 {
        let mut ax = vec![0.0; b.len()];
        a.mul_vec(x, &mut ax);
        ax.iter()
            .zip(b)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max)
    }

    /// Kept factorisations: a recalled one solves as the fresh factorisation of its
    /// matrix did (bit for bit), an unknown key is not recalled, a refactorisation under
    /// a key replaces what was kept under it, the budget drops the least recently used,
    /// and a new pattern empties the store.
    #[test]
    fn kept_factors_are_recalled_by_key() {
        let order: Vec<usize> = (0..30).collect();
        let (a, b) = chain(30, &order);
        let scaled = |s: f64| {
            let mut m = a.clone();
            m.values.iter_mut().for_each(|v| *v *= s);
            m
        };
        let solve = |c: &mut Cholesky| {
            let mut x = b.clone();
            c.solve_in_place(&mut x).unwrap();
            x
        };
        let fresh: Vec<Vec<f64>> = [1.0, 2.0, 3.0]
            .iter()
            .map(|&s| {
                let mut c = Cholesky::new();
                c.factorize(&scaled(s)).unwrap();
                solve(&mut c)
            })
            .collect();
        let mut c = Cholesky::new();
        let len = c.analyse(&a.pattern).unwrap().values;
        // room for two kept factors beside the current one
        c.keep_factors(2 * 8 * len as u64);
        for (k, s) in [1.0, 2.0, 3.0].iter().enumerate() {
            c.factorize_keyed(k as u64, scaled(*s)).unwrap();
        }
        assert_eq!(solve(&mut c), fresh[2]);
        assert!(c.recall(0) && solve(&mut c) == fresh[0]);
        assert!(c.recall(1) && solve(&mut c) == fresh[1]);
        assert!(c.recall(2) && solve(&mut c) == fresh[2]);
        assert!(!c.recall(7));
        // key 1 refactorised as 3·A: recalling it gives the new factor
        c.factorize_keyed(1, scaled(3.0)).unwrap();
        assert!(c.recall(0) && solve(&mut c) == fresh[0]);
        assert!(c.recall(1) && solve(&mut c) == fresh[2]);
        // a fourth key: the least recently used (2) goes
        c.factorize_keyed(3, scaled(2.0)).unwrap();
        assert!(!c.recall(2));
        assert!(c.recall(0) && c.recall(1) && c.recall(3));
        // no budget: nothing kept
        c.keep_factors(0);
        assert!(!c.recall(0) && c.recall(3));
        // a plain factorisation has no key
        c.factorize(&scaled(1.0)).unwrap();
        assert!(!c.recall(3));
        // a new pattern: kept factors of the old one are dropped
        c.keep_factors(u64::MAX);
        c.factorize_keyed(4, scaled(1.0)).unwrap();
        c.factorize_keyed(5, scaled(2.0)).unwrap();
        let (a2, _) = chain(30, &order);
        c.factorize_keyed(6, a2).unwrap();
        assert!(!c.recall(4) && !c.recall(5) && c.recall(6));
    }

    /// A pattern dropped before the next one is created may get the same address (the
    /// patterns are built beforehand, so the `Arc` allocation directly follows the drop
    /// and the allocator tends to hand the freed block out again); the cached symbolic
    /// factor must not be reused for the new, different pattern.
    #[test]
    fn new_pattern_at_a_freed_address_gets_its_own_symbolic_factor() {
        let n = 12;
        let straight: Vec<usize> = (0..n).collect();
        let shuffled: Vec<usize> = (0..n).map(|i| (i * 5) % n).collect();
        let mut built: Vec<(ElementDofs, SparsePattern)> = (0..6)
            .map(|r| chain_pattern(n, if r % 2 == 0 { &straight } else { &shuffled }))
            .collect();
        built.reverse();
        let mut s = Cholesky::new();
        while let Some((el, p)) = built.pop() {
            let p = Arc::new(p);
            let (a, b) = chain_matrix(&el, p);
            let mut x = b.clone();
            s.factorize(&a).unwrap();
            s.solve_in_place(&mut x).unwrap();
            assert!(residual(&a, &x, &b) < 1e-12, "{x:?}");
            // `a` and its pattern are dropped here, before the next pattern's `Arc`.
        }
    }

    /// Refactorising on the same pattern reuses the symbolic factor and solves the new
    /// values; the solver leaves faer's process-wide parallelism setting alone.
    #[test]
    fn same_pattern_new_values_and_no_global_side_effect() {
        let before = faer::get_global_parallelism();
        let order: Vec<usize> = (0..8).collect();
        let (mut a, b) = chain(8, &order);
        let mut s = Cholesky::new();
        s.factorize(&a).unwrap();
        a.values.iter_mut().for_each(|v| *v *= 3.0);
        s.factorize(&a).unwrap();
        let mut x = b.clone();
        s.solve_in_place(&mut x).unwrap();
        assert!(residual(&a, &x, &b) < 1e-12);
        assert!(s.solve_in_place(&mut [0.0; 3]).is_err());
        assert_eq!(faer::get_global_parallelism(), before);
    }

    /// The f32 factor flushes subnormals only inside its own kernels: the thread's
    /// floating-point mode is the same after factorising and applying it, so f64 code
    /// elsewhere still sees subnormal numbers.
    #[test]
    #[allow(deprecated)] // reading MXCSR
    fn f32_factor_restores_the_floating_point_mode() {
        let order: Vec<usize> = (0..30).collect();
        let (a, b) = chain(30, &order);
        #[allow(deprecated)]
        #[cfg(target_arch = "x86_64")]
        // the modes; the low six bits are sticky exception flags, set by any inexact
        // operation
        let before = unsafe { std::arch::x86_64::_mm_getcsr() } & !0x3f;
        let mut f = CholeskyF32::new();
        f.factorize(&a).unwrap();
        let mut z = vec![0.0; 30];
        f.apply(&b, &mut z).unwrap();
        #[cfg(target_arch = "x86_64")]
        assert_eq!(unsafe { std::arch::x86_64::_mm_getcsr() } & !0x3f, before);
        let tiny = std::hint::black_box(f64::MIN_POSITIVE);
        assert!(tiny / 4.0 > 0.0, "subnormal f64 flushed to zero");
        // z ≈ A⁻¹ b to f32 accuracy
        let mut az = vec![0.0; 30];
        a.mul_vec(&z, &mut az);
        for (p, q) in az.iter().zip(&b) {
            assert!((p - q).abs() < 1e-5 * q.abs(), "{p} {q}");
        }
    }

    /// [`CholeskyF32::from_analysis`] factorises on the analysis it was handed (the same
    /// pattern `Arc`, no second AMD ordering) and applies bit for bit as a fresh factor.
    #[test]
    fn f32_factor_reuses_the_handed_analysis() {
        let order: Vec<usize> = (0..40).rev().collect();
        let (a, b) = chain(40, &order);
        let mut chol = Cholesky::new();
        chol.analyse(&a.pattern).unwrap();
        // the AMD permutation lives on the heap: its address survives the move into the
        // f32 factor, and a second analysis would allocate a new one
        let perm = |s: &SymbolicCholesky<u32>| s.perm().unwrap().arrays().0.as_ptr();
        let before = perm(&chol.symbolic.as_ref().unwrap().1);
        let mut reused = CholeskyF32::from_analysis(chol);
        reused.factorize(&a).unwrap();
        let (p, sym) = reused.analysis.symbolic.as_ref().unwrap();
        assert!(Arc::ptr_eq(p, &a.pattern));
        assert!(
            std::ptr::eq(perm(sym), before),
            "the analysis was recomputed"
        );
        let mut fresh = CholeskyF32::new();
        fresh.factorize(&a).unwrap();
        let (mut z1, mut z2) = (vec![0.0; 40], vec![0.0; 40]);
        reused.apply(&b, &mut z1).unwrap();
        fresh.apply(&b, &mut z2).unwrap();
        assert_eq!(z1, z2);
    }

    /// An allocation failure in faer is "out of memory" with what was being done, never
    /// "singular".
    #[test]
    fn allocation_failure_maps_to_out_of_memory() {
        let e = faer_error(
            FaerError::OutOfMemory,
            "the symbolic Cholesky analysis of 7 dofs",
        );
        assert!(matches!(e, SolverError::OutOfMemory(_)), "{e:?}");
        let msg = e.to_string();
        assert!(msg.starts_with("out of memory"), "{msg}");
        assert!(msg.contains("7 dofs") && !msg.contains("singular"), "{msg}");
    }

    /// The factor estimate of the symbolic analysis is refused above the limit, with the
    /// estimate and the limit in the message; the real factor of a small chain is far below
    /// the default limit.
    #[test]
    fn factor_memory_estimate_is_checked_before_allocating() {
        let order: Vec<usize> = (0..8).collect();
        let (a, _) = chain(8, &order);
        let mut s = Cholesky::new();
        let sym = s.symbolic_for(&a.pattern).unwrap();
        let (n, len) = (sym.nrows(), sym.len_val());
        let req = sym.factorize_numeric_llt_scratch::<f64>(PAR, Default::default());
        assert!(check_factor_memory(n, len, req.size_bytes(), FACTOR_MEMORY_LIMIT).is_ok());
        let e = check_factor_memory(n, len, req.size_bytes(), 8).unwrap_err();
        let SolverError::MemoryLimit {
            dofs, bytes, limit, ..
        } = e
        else {
            panic!("{e:?}");
        };
        assert_eq!((dofs, limit), (8, 8));
        assert_eq!(bytes, 8 * len as u64 + req.size_bytes() as u64);
        // 3e9 factor values: 24 GB over the 8 GB limit.
        let e = check_factor_memory(1_000_000, 3_000_000_000, 0, FACTOR_MEMORY_LIMIT).unwrap_err();
        let msg = e.to_string();
        assert!(msg.starts_with("out of memory"), "{msg}");
        assert!(
            msg.contains("24.00 GB") && msg.contains("limit of 8 GB"),
            "{msg}"
        );
    }
}
