//! Sparse LU with partial pivoting (faer) for the non-symmetric Newton tangent.
//!
//! With a temperature-dependent conductivity the consistent tangent carries the term
//! `∫ k'(T) N_j ∇N_i·∇T dΩ`, which is not symmetric, so Cholesky does not apply. The
//! matrix keeps the symmetric sparsity pattern of the mesh (both triangles stored), only
//! its values are unsymmetric, so the [`SymMatrix`] container is reused as a general
//! matrix on that pattern. As in [`crate::linsolve`], every faer call runs with
//! `Par::Seq` (results independent of the thread count) and the symbolic analysis
//! (COLAMD ordering) is cached per pattern.

use crate::linsolve::{faer_error, LinearSolver};
use crate::sparse::{SparsePattern, SymMatrix, Triangles};
use crate::SolverError;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::lu::{factorize_symbolic_lu, LuRef, NumericLu, SymbolicLu};
use faer::{Conj, MatMut, Par};
use std::sync::Arc;

const PAR: Par = Par::Seq;

/// Sparse LU (faer), symbolic analysis cached for one pattern (`Arc::ptr_eq`).
#[derive(Default)]
pub struct SparseLu {
    symbolic: Option<(Arc<SparsePattern>, SymbolicLu<u32>)>,
    numeric: NumericLu<u32, f64>,
    factored: bool,
}

impl SparseLu {
    pub fn new() -> Self {
        Self::default()
    }
}

fn buffer(req: faer::dyn_stack::StackReq) -> Result<MemBuffer, SolverError> {
    MemBuffer::try_new(req).map_err(|_| {
        SolverError::OutOfMemory(format!("{} bytes of LU workspace", req.size_bytes()))
    })
}

impl LinearSolver for SparseLu {
    /// Factorise the general matrix held in `a` (values need not be symmetric).
    fn factorize(&mut self, a: &SymMatrix) -> Result<(), SolverError> {
        self.factored = false;
        if a.pattern.triangles() != Triangles::Both {
            return Err(SolverError::Input(
                "the LU of a general matrix needs both triangles stored".into(),
            ));
        }
        let cached = matches!(&self.symbolic, Some((p, _)) if Arc::ptr_eq(p, &a.pattern));
        if !cached {
            let s = factorize_symbolic_lu(a.pattern.symbolic().as_ref(), Default::default())
                .map_err(|e| faer_error(e, "the symbolic LU analysis"))?;
            self.symbolic = Some((a.pattern.clone(), s));
        }
        let Some((_, sym)) = &self.symbolic else {
            return Err(SolverError::Input("no symbolic LU factor".into()));
        };
        let mut buf = buffer(sym.factorize_numeric_lu_scratch::<f64>(PAR, Default::default()))?;
        sym.factorize_numeric_lu(
            &mut self.numeric,
            a.as_faer(),
            PAR,
            MemStack::new(&mut buf),
            Default::default(),
        )
        .map_err(|e| SolverError::NotPositiveDefinite(format!("singular Newton tangent: {e:?}")))?;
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
                "right-hand side of length {n} for a {} × {} LU factor",
                sym.nrows(),
                sym.ncols()
            )));
        }
        let mut buf = buffer(sym.solve_in_place_scratch::<f64>(1, PAR))?;
        // `new_unchecked` skips the check that `numeric` was computed from `sym`, which
        // holds here: both are set together in `factorize`.
        LuRef::<'_, u32, f64>::new_unchecked(sym, &self.numeric).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(b, n, 1),
            PAR,
            MemStack::new(&mut buf),
        );
        Ok(())
    }

    fn name(&self) -> &'static str {
        "lu"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sparse::ElementDofs;

    /// A non-symmetric 3 × 3 system on the tridiagonal pattern, solved exactly.
    #[test]
    fn solves_an_unsymmetric_system() {
        let el = ElementDofs::new(2, vec![0, 1, 1, 2]);
        let p = Arc::new(SparsePattern::from_elements(3, &el).unwrap());
        let mut a = SymMatrix::zeros(p.clone());
        // A = [4 1 0; 2 5 1; 0 3 6]
        for (r, c, v) in [
            (0, 0, 4.0),
            (0, 1, 1.0),
            (1, 0, 2.0),
            (1, 1, 5.0),
            (1, 2, 1.0),
        ]
        .into_iter()
        .chain([(2, 1, 3.0), (2, 2, 6.0)])
        {
            a.values[p.find(r, c).unwrap()] = v;
        }
        let x = [1.0, -2.0, 3.0];
        let mut b = vec![4.0 * 1.0 - 2.0, 2.0 - 10.0 + 3.0, -6.0 + 18.0];
        let mut lu = SparseLu::new();
        lu.factorize(&a).unwrap();
        lu.solve_in_place(&mut b).unwrap();
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-14, "{b:?}");
        }
    }
}
