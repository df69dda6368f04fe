//! Linear solvers behind one small trait, and Dirichlet constraints by elimination.
//!
//! The default solver is faer's sparse supernodal Cholesky: the symbolic analysis (AMD
//! ordering, elimination tree) is done once per pattern and reused for every numeric
//! factorisation; each time step is then one forward/back substitution.
//!
//! Determinism: faer runs with `Par::Seq` here so that dense kernels inside the
//! factorisation do not split their sums by thread count.

use crate::sparse::SymMatrix;
use crate::SolverError;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::{MatMut, Side};

/// A solver for symmetric positive-definite systems A x = b.
pub trait LinearSolver: Send {
    /// Factorise (or otherwise prepare for) `a`; called once per distinct matrix.
    fn factorize(&mut self, a: &SymMatrix) -> Result<(), SolverError>;
    /// Overwrite `b` with A⁻¹ b for the last factorised A.
    fn solve_in_place(&mut self, b: &mut [f64]) -> Result<(), SolverError>;
    fn name(&self) -> &'static str;
}

/// Sparse Cholesky LLᵀ (faer), symbolic analysis cached across factorisations.
#[derive(Default)]
pub struct Cholesky {
    symbolic: Option<(usize, SymbolicLlt<usize>)>,
    factor: Option<Llt<usize, f64>>,
}

impl Cholesky {
    pub fn new() -> Self {
        Self::default()
    }
}

impl LinearSolver for Cholesky {
    fn factorize(&mut self, a: &SymMatrix) -> Result<(), SolverError> {
        faer::set_global_parallelism(faer::Par::Seq);
        let key = std::sync::Arc::as_ptr(&a.pattern) as usize;
        let sym = match &self.symbolic {
            Some((k, s)) if *k == key => s.clone(),
            _ => {
                let s = SymbolicLlt::try_new(a.pattern.symbolic().as_ref(), Side::Lower).map_err(
                    |e| SolverError::NotPositiveDefinite(format!("symbolic analysis: {e:?}")),
                )?;
                self.symbolic = Some((key, s.clone()));
                s
            }
        };
        let llt = Llt::try_new_with_symbolic(sym, a.as_faer(), Side::Lower)
            .map_err(|e| SolverError::NotPositiveDefinite(format!("{e:?}")))?;
        self.factor = Some(llt);
        Ok(())
    }

    fn solve_in_place(&mut self, b: &mut [f64]) -> Result<(), SolverError> {
        let f = self
            .factor
            .as_ref()
            .ok_or_else(|| SolverError::Input("solve before factorisation".into()))?;
        let n = b.len();
        f.solve_in_place(MatMut::from_column_major_slice_mut(b, n, 1));
        Ok(())
    }

    fn name(&self) -> &'static str {
        "cholesky"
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
        let cp = a.pattern.col_ptr().to_vec();
        let ri = a.pattern.row_idx().to_vec();
        self.columns = vec![Vec::new(); self.dofs.len()];
        for (k, &p) in self.dofs.iter().enumerate() {
            for idx in cp[p]..cp[p + 1] {
                if !self.mask[ri[idx]] {
                    self.columns[k].push((ri[idx], a.values[idx]));
                }
            }
        }
        for j in 0..a.n() {
            for idx in cp[j]..cp[j + 1] {
                let i = ri[idx];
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
    use super::*;
    use crate::sparse::{assemble_matrix, ElementDofs, SparsePattern};
    use std::sync::Arc;

    /// Bar of 4 linear elements with u(0) = 0, u(4) = 2: the solution is linear.
    #[test]
    fn cholesky_with_dirichlet_solves_a_bar() {
        let el = ElementDofs::new(2, vec![0, 1, 1, 2, 2, 3, 3, 4]);
        let p = Arc::new(SparsePattern::from_elements(5, &el));
        let mut a = assemble_matrix::<(), (), _>(&p, &el, |_, _, ae| {
            ae.copy_from_slice(&[1.0, -1.0, -1.0, 1.0]);
            Ok(())
        })
        .unwrap();
        let mut bc = Dirichlet::new(5, vec![4, 0]);
        bc.apply_to_matrix(&mut a);
        let mut b = vec![0.0; 5];
        bc.apply_to_rhs(&mut b, &[0.0, 2.0]);
        let mut s = Cholesky::new();
        s.factorize(&a).unwrap();
        s.solve_in_place(&mut b).unwrap();
        for (i, v) in b.iter().enumerate() {
            assert!((v - 0.5 * i as f64).abs() < 1e-14, "{b:?}");
        }
    }

    #[test]
    fn singular_matrix_is_an_error_not_a_panic() {
        let el = ElementDofs::new(2, vec![0, 1]);
        let p = Arc::new(SparsePattern::from_elements(2, &el));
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
}
