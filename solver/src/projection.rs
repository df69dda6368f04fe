//! The projection predictor of CG for a sequence of solves with one SPD matrix A and
//! right-hand sides that change slowly, as the steps of a transient do (Fischer,
//! "Projection techniques for iterative solution of Ax = b with successive right-hand
//! sides", Comput. Methods Appl. Mech. Engrg. 163, 1998).
//!
//! Glossary: Q = [q₁ … q_m] an A-orthonormal basis (qᵢᵀ A qⱼ = δᵢⱼ) of the span of earlier
//! solutions, m ≤ `capacity`; c = Qᵀ b its coefficients for the right-hand side b.
//!
//! The initial guess of a solve is x₀ = Q c = Q Qᵀ b, the A-orthogonal projection of the
//! unknown solution x = A⁻¹b onto span Q: qⱼᵀ A x = qⱼᵀ b needs no x. Among all vectors of
//! span Q it has the least A-norm error, so when span Q holds the last three solutions it
//! is never worse (in that norm) than the quadratic extrapolation 3xₙ − 3xₙ₋₁ + xₙ₋₂,
//! which lies in the same span. After the solve, x − x₀ is A-orthogonal to Q (up to the
//! solve's tolerance) and, normalised, extends the basis. For a transient the solutions
//! lie close to a space of few dimensions (the slow thermal modes the load excites), so
//! the predicted residual falls step by step until CG has little or nothing left to do.
//!
//! Orthogonality: the increments shrink to ~1e-5 of the solution, so the A-orthogonality
//! of x − x₀, good to the solve's tolerance relative to x, is lost relative to the
//! increment itself (measured: |qᵢᵀ A q_new| grew to 1 within eight steps, and the
//! predictions got worse, not better). Each new vector is therefore A-orthogonalised
//! explicitly against Q by classical Gram–Schmidt, repeated once when the first pass
//! removed more than half of its A-norm² (Kahan's "twice is enough"; Giraud, Langou,
//! Rozložník, 2005): one product with A for the first pass and one after each pass.
//!
//! When the basis is full it is cleared, and the next solve rebuilds it from the last
//! three solutions (`Pcg` keeps them), so the prediction after a restart is still at
//! least the quadratic extrapolation.
//!
//! Memory: `capacity` n-vectors (buffers are recycled, never freed while the solver
//! lives). Work per solve with m vectors: about 4(m + 1) vector passes and two products
//! with A (three when the second Gram–Schmidt pass runs).
//!
//! Determinism: the m dot products run in one pass over fixed blocks of 16 384 (`BLOCK`)
//! entries, each block's partial sums in index order and the blocks summed in block
//! order, so the coefficients are the same bits for any thread count; each entry of a
//! combination Σ cⱼ qⱼ sums in j order.

use crate::sparse::SymMatrix;
use rayon::prelude::*;

/// Entries per block of the dot products (fixed, so the sums do not depend on the
/// threads).
const BLOCK: usize = 16_384;

/// Below this many entries the passes run sequentially.
const PARALLEL_ENTRIES: usize = 100_000;

/// The A-orthonormal basis of earlier solutions; see the module docs.
#[derive(Debug, Default)]
pub struct Projection {
    capacity: usize,
    basis: Vec<Vec<f64>>,
    /// Buffers of cleared basis vectors, reused before allocating.
    spare: Vec<Vec<f64>>,
    /// c = Qᵀ b of the last prediction.
    coeffs: Vec<f64>,
}

impl Projection {
    /// A predictor keeping at most `capacity` vectors (0: never predicts).
    pub fn new(capacity: usize) -> Self {
        Projection {
            capacity,
            ..Self::default()
        }
    }
    pub fn capacity(&self) -> usize {
        self.capacity
    }
    pub fn len(&self) -> usize {
        self.basis.len()
    }
    pub fn is_empty(&self) -> bool {
        self.basis.is_empty()
    }
    pub fn is_full(&self) -> bool {
        self.basis.len() >= self.capacity
    }

    /// Forget the basis (the matrix changed, or the basis is full); its buffers are kept.
    pub fn clear(&mut self) {
        self.spare.append(&mut self.basis);
        self.coeffs.clear();
    }

    /// x = Q Qᵀ b (requires a non-empty basis of b's length); keeps the coefficients for
    /// [`Projection::extend_with_increment`].
    pub fn predict(&mut self, b: &[f64], x: &mut [f64]) {
        self.coeffs = dots(&self.basis, b);
        combine(&self.basis, &self.coeffs, x, false);
    }

    /// After a solve that started from [`Projection::predict`]: extend the basis with the
    /// A-orthonormalised increment x − Q c. `w` is an n-vector of work.
    pub fn extend_with_increment(&mut self, a: &SymMatrix, x: &[f64], w: &mut [f64]) {
        let mut d = self.buffer(x.len());
        d.copy_from_slice(x);
        let coeffs = std::mem::take(&mut self.coeffs);
        combine(&self.basis, &coeffs, &mut d, true);
        self.push(a, d, w);
    }

    /// Extend the basis with `v` A-orthonormalised against it. `w` is an n-vector of work.
    pub fn extend_with(&mut self, a: &SymMatrix, v: &[f64], w: &mut [f64]) {
        let mut d = self.buffer(v.len());
        d.copy_from_slice(v);
        self.push(a, d, w);
    }

    /// A recycled (or new) buffer of length n.
    fn buffer(&mut self, n: usize) -> Vec<f64> {
        let mut d = self.spare.pop().unwrap_or_default();
        d.resize(n, 0.0);
        d
    }

    /// d −= Q (Qᵀ A d), repeated once when that removed more than half of d's A-norm²
    /// (Kahan's criterion: the second pass restores the orthogonality the first lost to
    /// cancellation; the increments of a converged solve rarely need it), then
    /// d /= ‖d‖_A. Dropped (back to the spare buffers) if the basis is full or what
    /// remains is below 1e-12 of d's A-norm (or not finite).
    fn push(&mut self, a: &SymMatrix, mut d: Vec<f64>, w: &mut [f64]) {
        if self.is_full() {
            self.spare.push(d);
            return;
        }
        a.mul_vec(&d, w);
        let first = a_norm2(&d, w);
        let mut norm2 = first;
        for _ in 0..2 {
            if self.basis.is_empty() {
                break;
            }
            let c = dots(&self.basis, w);
            combine(&self.basis, &c, &mut d, true);
            a.mul_vec(&d, w);
            let before = norm2;
            norm2 = a_norm2(&d, w);
            if norm2 >= 0.5 * before {
                break;
            }
        }
        // a remainder below 1e-12 of the vector's own A-norm is rounding noise of a vector
        // already in the span: normalised it would be a direction of noise
        if norm2 > 1e-24 * first && norm2.is_finite() {
            let s = 1.0 / norm2.sqrt();
            d.iter_mut().for_each(|v| *v *= s);
            self.basis.push(d);
        } else {
            self.spare.push(d);
        }
    }
}

/// dᵀ w with w = A d, in the blocks of [`dots`].
fn a_norm2(d: &[f64], w: &[f64]) -> f64 {
    dots(&[d], w)[0]
}

/// [qⱼᵀ w for each j], in fixed blocks (module docs).
fn dots<V: AsRef<[f64]> + Sync>(basis: &[V], w: &[f64]) -> Vec<f64> {
    let m = basis.len();
    let block = |k: usize| {
        let range = k * BLOCK..((k + 1) * BLOCK).min(w.len());
        basis
            .iter()
            .map(|q| {
                let mut s = 0.0;
                for (a, b) in q.as_ref()[range.clone()].iter().zip(&w[range.clone()]) {
                    s += a * b;
                }
                s
            })
            .collect::<Vec<f64>>()
    };
    let blocks = w.len().div_ceil(BLOCK);
    let partial: Vec<Vec<f64>> = if w.len() >= PARALLEL_ENTRIES {
        (0..blocks).into_par_iter().map(block).collect()
    } else {
        (0..blocks).map(block).collect()
    };
    let mut c = vec![0.0; m];
    for p in &partial {
        for (c, p) in c.iter_mut().zip(p) {
            *c += p;
        }
    }
    c
}

/// x = Σ cⱼ qⱼ, or with `subtract` x −= Σ cⱼ qⱼ; each entry sums in j order.
fn combine(basis: &[Vec<f64>], c: &[f64], x: &mut [f64], subtract: bool) {
    let chunk = |(k, out): (usize, &mut [f64])| {
        let start = k * BLOCK;
        for (i, xi) in out.iter_mut().enumerate() {
            let mut s = 0.0;
            for (q, c) in basis.iter().zip(c) {
                s += c * q[start + i];
            }
            *xi = if subtract { *xi - s } else { s };
        }
    };
    if x.len() >= PARALLEL_ENTRIES {
        x.par_chunks_mut(BLOCK).enumerate().for_each(chunk);
    } else {
        x.chunks_mut(BLOCK).enumerate().for_each(chunk);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sparse::{ElementDofs, SparsePattern};
    use std::sync::Arc;

    /// The 1D Laplacian plus a mass term on n nodes (two-node elements), upper triangle
    /// stored.
    fn laplacian(n: usize) -> SymMatrix {
        let dofs: Vec<usize> = (0..n - 1).flat_map(|e| [e, e + 1]).collect();
        let elements = ElementDofs::new(2, dofs);
        let pattern = Arc::new(SparsePattern::upper_from_elements(n, &elements).unwrap());
        let mut values = vec![0.0; pattern.nnz()];
        for i in 0..n {
            values[pattern.find(i, i).unwrap()] = 2.5;
            if i + 1 < n {
                values[pattern.find(i, i + 1).unwrap()] = -1.0;
            }
        }
        SymMatrix::new(pattern, values)
    }

    fn a_dot(a: &SymMatrix, x: &[f64], y: &[f64]) -> f64 {
        let mut ay = vec![0.0; y.len()];
        a.mul_vec(y, &mut ay);
        x.iter().zip(&ay).map(|(a, b)| a * b).sum()
    }

    fn pseudo_random(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            })
            .collect()
    }

    #[test]
    fn basis_is_a_orthonormal_and_the_prediction_is_exact_on_its_span() {
        let n = 200;
        let a = laplacian(n);
        let mut p = Projection::new(5);
        let mut w = vec![0.0; n];
        let vs: Vec<Vec<f64>> = (0..4).map(|k| pseudo_random(n, k + 1)).collect();
        for v in &vs {
            p.extend_with(&a, v, &mut w);
        }
        assert_eq!(p.len(), 4);
        for i in 0..4 {
            for j in 0..4 {
                let g = a_dot(&a, &p.basis[i], &p.basis[j]);
                let expected = if i == j { 1.0 } else { 0.0 };
                assert!((g - expected).abs() < 1e-12, "Q^T A Q [{i}][{j}] = {g}");
            }
        }
        // x in the span: b = A x is predicted back to x exactly
        let x: Vec<f64> = (0..n)
            .map(|i| 2.0 * vs[0][i] - 0.5 * vs[2][i] + 3.0 * vs[3][i])
            .collect();
        let mut b = vec![0.0; n];
        a.mul_vec(&x, &mut b);
        let mut x0 = vec![0.0; n];
        p.predict(&b, &mut x0);
        let err = x
            .iter()
            .zip(&x0)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-12, "prediction error {err}");
        // x outside the span: the error of the prediction is A-orthogonal to the span
        let y = pseudo_random(n, 99);
        a.mul_vec(&y, &mut b);
        p.predict(&b, &mut x0);
        let e: Vec<f64> = y.iter().zip(&x0).map(|(a, b)| a - b).collect();
        for q in &p.basis {
            assert!(a_dot(&a, q, &e).abs() < 1e-12);
        }
        // and the increment extends the basis, which then holds y
        p.extend_with_increment(&a, &y, &mut w);
        assert_eq!(p.len(), 5);
        p.predict(&b, &mut x0);
        let err = y
            .iter()
            .zip(&x0)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-12, "prediction error after extension {err}");
        // full: nothing more is added; cleared: empty, buffers kept
        assert!(p.is_full());
        p.extend_with(&a, &vs[0], &mut w);
        assert_eq!(p.len(), 5);
        p.clear();
        assert!(p.is_empty());
        assert_eq!(p.spare.len(), 6);
    }

    #[test]
    fn a_vector_in_the_span_is_not_added() {
        let n = 50;
        let a = laplacian(n);
        let mut p = Projection::new(4);
        let mut w = vec![0.0; n];
        let v = pseudo_random(n, 3);
        p.extend_with(&a, &v, &mut w);
        // a multiple of v leaves a remainder of rounding noise only
        let twice: Vec<f64> = v.iter().map(|x| 2.0 * x).collect();
        p.extend_with(&a, &twice, &mut w);
        assert_eq!(p.len(), 1);
        let zero = vec![0.0; n];
        let before = p.len();
        p.extend_with(&a, &zero, &mut w);
        assert_eq!(p.len(), before);
    }

    #[test]
    fn dots_and_combinations_do_not_depend_on_the_threads() {
        let n = 3 * BLOCK + 1234;
        let basis: Vec<Vec<f64>> = (0..6).map(|k| pseudo_random(n, k + 10)).collect();
        let w = pseudo_random(n, 77);
        let run = || {
            let c = dots(&basis, &w);
            let mut x = w.clone();
            combine(&basis, &c, &mut x, true);
            (c, x)
        };
        let many = run();
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(run);
        assert_eq!(many.0, one.0);
        assert_eq!(many.1, one.1);
    }
}
