//! The size and work of a sparse Cholesky factorisation, from faer's symbolic analysis
//! alone (no numeric values are allocated): used to estimate memory and run time before
//! a solve.

use crate::sparse::SparsePattern;
use crate::SolverError;
use faer::sparse::linalg::cholesky::{factorize_symbolic_cholesky, SymbolicCholeskyRaw};
use faer::Side;

/// What the symbolic analysis says about L in A = L Lᵀ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FactorSize {
    /// rows of A
    pub dofs: usize,
    /// stored entries of A (both triangles)
    pub matrix_values: usize,
    /// stored values of L (supernodal blocks included)
    pub factor_values: usize,
    /// faer's workspace of the numeric factorisation, bytes
    pub workspace_bytes: usize,
    /// Σⱼ cⱼ², cⱼ the number of entries of column j of L: the multiply–adds of the
    /// numeric factorisation, up to a constant
    pub flops: f64,
}

/// [`FactorSize`] of the Cholesky factor of a matrix with `pattern` (AMD ordering, as
/// [`crate::linsolve::Cholesky`] uses). Supernode s of width w with r rows below its
/// diagonal block has the column counts r + w, r + w − 1, …, r + 1.
pub fn cholesky_factor_size(pattern: &SparsePattern) -> Result<FactorSize, SolverError> {
    let sym = factorize_symbolic_cholesky(
        pattern.symbolic().as_ref(),
        Side::Lower,
        Default::default(),
        Default::default(),
    )
    .map_err(|e| {
        crate::linsolve::faer_error(
            e,
            &format!("the symbolic Cholesky analysis of {} dofs", pattern.n()),
        )
    })?;
    let flops = match sym.raw() {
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
    };
    let req = sym.factorize_numeric_llt_scratch::<f64>(faer::Par::Seq, Default::default());
    Ok(FactorSize {
        dofs: pattern.n(),
        matrix_values: pattern.nnz(),
        factor_values: sym.len_val(),
        workspace_bytes: req.size_bytes(),
        flops,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sparse::ElementDofs;

    /// A tridiagonal (chain) matrix factors with no fill: L has n + (n − 1) values and
    /// column counts 2, …, 2, 1, so Σ c² = 4 (n − 1) + 1.
    #[test]
    fn chain_has_no_fill() {
        let n = 50;
        let el = ElementDofs::new(2, (0..n - 1).flat_map(|i| [i, i + 1]).collect());
        let p = SparsePattern::from_elements(n, &el);
        let f = cholesky_factor_size(&p).unwrap();
        assert_eq!(f.dofs, n);
        assert_eq!(f.matrix_values, 3 * n - 2);
        assert!(f.factor_values >= 2 * n - 1, "{f:?}");
        assert_eq!(f.flops, (4 * (n - 1) + 1) as f64);
    }

    /// A dense block of m dofs (one element coupling all): column counts m, m − 1, …, 1.
    #[test]
    fn dense_block_counts() {
        let m = 40;
        let el = ElementDofs::new(m, (0..m).collect());
        let p = SparsePattern::from_elements(m, &el);
        let f = cholesky_factor_size(&p).unwrap();
        let exact: f64 = (1..=m).map(|c| (c * c) as f64).sum();
        assert_eq!(f.flops, exact);
        assert!(f.factor_values >= m * (m + 1) / 2, "{f:?}");
    }
}
