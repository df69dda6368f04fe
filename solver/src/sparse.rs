//! Symmetric sparse matrices on a fixed pattern, and deterministic parallel assembly.
//!
//! The pattern (compressed sparse columns, both triangles stored, rows sorted) is built
//! once from the element → dof lists; every matrix of an analysis (capacity,
//! conduction, stiffness, their combinations) shares it, so combining matrices is a
//! loop over value arrays and the Cholesky symbolic analysis is done once.
//!
//! Assembly computes element matrices in parallel (rayon) in fixed-size batches and
//! scatters them **sequentially in element order**, so the floating-point sums are the
//! same for any thread count (bit-identical results).

use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use rayon::prelude::*;
use std::sync::Arc;

/// Dof lists of a family of elements (cells or faces): `dofs.len() = count · per_element`.
#[derive(Clone, Debug, Default)]
pub struct ElementDofs {
    pub per_element: usize,
    pub dofs: Vec<usize>,
}

impl ElementDofs {
    pub fn new(per_element: usize, dofs: Vec<usize>) -> Self {
        debug_assert!(per_element > 0 && dofs.len().is_multiple_of(per_element));
        ElementDofs { per_element, dofs }
    }
    pub fn count(&self) -> usize {
        self.dofs.len().checked_div(self.per_element).unwrap_or(0)
    }
    pub fn element(&self, e: usize) -> &[usize] {
        &self.dofs[e * self.per_element..(e + 1) * self.per_element]
    }
}

/// A symmetric sparsity pattern (both triangles).
#[derive(Debug)]
pub struct SparsePattern {
    symbolic: SymbolicSparseColMat<usize>,
}

impl SparsePattern {
    /// This pattern as `hint` (the same `Arc`) when `hint` is equal to it, entry by
    /// entry; otherwise in a new `Arc`. Solvers cache their symbolic analysis per
    /// pattern `Arc`, so a pattern already analysed is worth keeping.
    pub fn shared_with(self, hint: Option<Arc<SparsePattern>>) -> Arc<SparsePattern> {
        match hint {
            Some(p) if p.col_ptr() == self.col_ptr() && p.row_idx() == self.row_idx() => p,
            _ => Arc::new(self),
        }
    }

    /// The pattern coupling every pair of dofs that share an element (and every
    /// diagonal entry).
    ///
    /// Built from the dof → element incidence in two passes over the columns, a count
    /// and a fill, into arrays of their exact final size: no per-dof lists (which left
    /// ~0.5 kB of freed, fragmented heap per dof behind, ~0.5 GB at 1 M dofs).
    pub fn from_elements(n: usize, elements: &ElementDofs) -> Self {
        let inc = incidence(n, elements);
        // `mark[i] == tag`: row i already collected for the column of that tag.
        let mut mark = vec![0usize; n];
        let mut rows: Vec<usize> = Vec::new();
        let mut col_ptr = Vec::with_capacity(n + 1);
        col_ptr.push(0);
        for j in 0..n {
            inc.column(elements, j, j + 1, &mut mark, &mut rows);
            col_ptr.push(col_ptr[j] + rows.len());
        }
        let mut row_idx = Vec::with_capacity(col_ptr[n]);
        for j in 0..n {
            inc.column(elements, j, n + j + 1, &mut mark, &mut rows);
            row_idx.extend_from_slice(&rows);
        }
        SparsePattern {
            symbolic: SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx),
        }
    }
    pub fn n(&self) -> usize {
        self.symbolic.nrows()
    }
    pub fn nnz(&self) -> usize {
        self.symbolic.row_idx().len()
    }
    pub fn col_ptr(&self) -> &[usize] {
        self.symbolic.col_ptr()
    }
    pub fn row_idx(&self) -> &[usize] {
        self.symbolic.row_idx()
    }
    pub fn symbolic(&self) -> &SymbolicSparseColMat<usize> {
        &self.symbolic
    }
    /// Position of entry (row, col) in the value array, if it is in the pattern.
    #[inline]
    pub fn find(&self, row: usize, col: usize) -> Option<usize> {
        let cp = self.col_ptr();
        let rows = &self.row_idx()[cp[col]..cp[col + 1]];
        rows.binary_search(&row).ok().map(|k| cp[col] + k)
    }
}

/// The elements incident to each dof, as compressed lists: the elements of dof i are
/// `incident[start[i]..start[i + 1]]`, in ascending order.
struct Incidence {
    start: Vec<usize>,
    incident: Vec<usize>,
}

fn incidence(n: usize, elements: &ElementDofs) -> Incidence {
    let mut start = vec![0usize; n + 1];
    for &d in &elements.dofs {
        start[d + 1] += 1;
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut incident = vec![0usize; elements.dofs.len()];
    for e in 0..elements.count() {
        for &d in elements.element(e) {
            incident[fill[d]] = e;
            fill[d] += 1;
        }
    }
    Incidence { start, incident }
}

impl Incidence {
    /// The sorted, unique rows of column j (j itself and every dof sharing an element
    /// with it) into `rows`; `mark` holds the tag of the column that last saw each row,
    /// `tag` is unique to this call.
    fn column(
        &self,
        elements: &ElementDofs,
        j: usize,
        tag: usize,
        mark: &mut [usize],
        rows: &mut Vec<usize>,
    ) {
        rows.clear();
        mark[j] = tag;
        rows.push(j);
        for &e in &self.incident[self.start[j]..self.start[j + 1]] {
            for &i in elements.element(e) {
                if mark[i] != tag {
                    mark[i] = tag;
                    rows.push(i);
                }
            }
        }
        rows.sort_unstable();
    }
}

/// A symmetric matrix on a shared pattern.
#[derive(Clone, Debug)]
pub struct SymMatrix {
    pub pattern: Arc<SparsePattern>,
    pub values: Vec<f64>,
}

impl SymMatrix {
    pub fn zeros(pattern: Arc<SparsePattern>) -> Self {
        let values = vec![0.0; pattern.nnz()];
        SymMatrix { pattern, values }
    }
    pub fn n(&self) -> usize {
        self.pattern.n()
    }
    /// `y = A x`; rows in parallel above 200 000 stored entries, each row's
    /// sum in column order (the same bits for any thread count).
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        let cp = self.pattern.col_ptr();
        let ri = self.pattern.row_idx();
        // Symmetric: row j of A equals column j, so y_j = Σ_k A_{r_k j} x_{r_k}.
        let rows = |start: usize, out: &mut [f64]| {
            for (k, yj) in out.iter_mut().enumerate() {
                let j = start + k;
                let mut s = 0.0;
                for k in cp[j]..cp[j + 1] {
                    s += self.values[k] * x[ri[k]];
                }
                *yj = s;
            }
        };
        const CHUNK: usize = 4096;
        if self.values.len() >= PARALLEL_MATVEC_ENTRIES {
            y.par_chunks_mut(CHUNK)
                .enumerate()
                .for_each(|(c, out)| rows(c * CHUNK, out));
        } else {
            rows(0, y);
        }
    }
    /// `A 1`, the row sums.
    pub fn row_sums(&self) -> Vec<f64> {
        let ones = vec![1.0; self.n()];
        let mut y = vec![0.0; self.n()];
        self.mul_vec(&ones, &mut y);
        y
    }
    /// `a·A + b·B` on the same pattern.
    pub fn combine(a: f64, am: &SymMatrix, b: f64, bm: &SymMatrix) -> SymMatrix {
        assert!(
            Arc::ptr_eq(&am.pattern, &bm.pattern),
            "matrices must share a pattern"
        );
        let values = am
            .values
            .iter()
            .zip(&bm.values)
            .map(|(x, y)| a * x + b * y)
            .collect();
        SymMatrix {
            pattern: am.pattern.clone(),
            values,
        }
    }
    /// `self += s·other`.
    pub fn add_scaled(&mut self, s: f64, other: &SymMatrix) {
        assert!(
            Arc::ptr_eq(&self.pattern, &other.pattern),
            "matrices must share a pattern"
        );
        self.values
            .iter_mut()
            .zip(&other.values)
            .for_each(|(x, y)| *x += s * y);
    }
    pub fn diagonal(&self) -> Vec<f64> {
        (0..self.n())
            .map(|i| self.values[self.pattern.find(i, i).expect("diagonal in pattern")])
            .collect()
    }
    /// A faer view for the linear solvers.
    pub fn as_faer(&self) -> SparseColMatRef<'_, usize, f64> {
        SparseColMatRef::new(self.pattern.symbolic().as_ref(), &self.values)
    }
}

/// The upper triangle (diagonal included) of a symmetric matrix, by columns, with 32-bit
/// row indices: 12 B per stored entry instead of 16 B for each entry of both triangles,
/// so a mat-vec reads ≈ 0.38× the bytes of [`SymMatrix::mul_vec`] and the matrix takes
/// ≈ 0.77× the memory of a [`SymMatrix`]'s values alone (and needs no shared pattern).
///
/// Hand-written because faer's sparse product takes both triangles or a triangle with
/// `usize`/`u32` index arrays of the pattern's type, not a triangle beside a `usize`
/// pattern. The product splits the columns into [`MATVEC_BLOCKS`] fixed blocks of about
/// equal entries, run in parallel, each in column order into its own vector, and sums
/// the blocks' vectors in block order: the sums are the same for any thread count.
#[derive(Debug)]
pub struct UpperTriangle {
    col_ptr: Vec<usize>,
    /// Rows of each column, ascending, the diagonal last.
    row_idx: Vec<u32>,
    values: Vec<f64>,
    /// First column of each block, and n.
    blocks: Vec<usize>,
    /// The partial products of blocks 1.. (block 0 writes into y), sized once.
    partial: std::sync::Mutex<Vec<Vec<f64>>>,
}

/// Column blocks of [`UpperTriangle::mul_vec`]: fixed, so that its sums do not depend on
/// the thread count.
pub const MATVEC_BLOCKS: usize = 4;

/// Below this many stored entries the blocks of a mat-vec run on the calling thread (the
/// same sums, without the cost of scheduling).
const PARALLEL_MATVEC_ENTRIES: usize = 200_000;

impl Clone for UpperTriangle {
    fn clone(&self) -> Self {
        UpperTriangle {
            col_ptr: self.col_ptr.clone(),
            row_idx: self.row_idx.clone(),
            values: self.values.clone(),
            blocks: self.blocks.clone(),
            partial: std::sync::Mutex::new(Vec::new()),
        }
    }
}

impl UpperTriangle {
    /// The upper triangle of `a`; `None` when a row index does not fit 32 bits or a
    /// column lacks its diagonal entry.
    pub fn from_symmetric(a: &SymMatrix) -> Option<Self> {
        let n = a.n();
        u32::try_from(n).ok()?;
        let (cp, ri) = (a.pattern.col_ptr(), a.pattern.row_idx());
        let upper = |j: usize| cp[j]..cp[j] + ri[cp[j]..cp[j + 1]].partition_point(|&i| i <= j);
        let nnz: usize = (0..n).map(|j| upper(j).len()).sum();
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::with_capacity(nnz);
        let mut values = Vec::with_capacity(nnz);
        col_ptr.push(0);
        for j in 0..n {
            let r = upper(j);
            if r.is_empty() || ri[r.end - 1] != j {
                return None;
            }
            row_idx.extend(ri[r.clone()].iter().map(|&i| i as u32));
            values.extend_from_slice(&a.values[r]);
            col_ptr.push(row_idx.len());
        }
        // block b starts at the first column whose entries reach b/B of the total
        let mut blocks: Vec<usize> = (0..MATVEC_BLOCKS)
            .map(|b| {
                col_ptr
                    .partition_point(|&p| p * MATVEC_BLOCKS < b * nnz)
                    .min(n)
            })
            .collect();
        blocks[0] = 0;
        blocks.push(n);
        for b in 1..blocks.len() {
            blocks[b] = blocks[b].max(blocks[b - 1]);
        }
        Some(UpperTriangle {
            col_ptr,
            row_idx,
            values,
            blocks,
            partial: std::sync::Mutex::new(Vec::new()),
        })
    }
    pub fn n(&self) -> usize {
        self.col_ptr.len() - 1
    }
    /// Stored entries (the upper triangle and the diagonal).
    pub fn nnz(&self) -> usize {
        self.values.len()
    }
    /// `y = A x`: column j adds A_ij x_j to y_i (i < j) and Σ_{i ≤ j} A_ij x_i to y_j;
    /// block b of columns [c_b, c_b+1) writes rows below c_b+1 of its own vector, and
    /// y_i is the sum of the blocks' values in block order.
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        let n = self.n();
        let mut guard = self.partial.lock().unwrap_or_else(|e| e.into_inner());
        let partial: &mut Vec<Vec<f64>> = &mut guard;
        partial.resize_with(MATVEC_BLOCKS - 1, Vec::new);
        let (y0, _) = y.split_at_mut(self.blocks[1]);
        let block = |b: usize, out: &mut [f64]| {
            out.iter_mut().for_each(|v| *v = 0.0);
            for j in self.blocks[b]..self.blocks[b + 1] {
                let (lo, hi) = (self.col_ptr[j], self.col_ptr[j + 1] - 1);
                let xj = x[j];
                let mut s = self.values[hi] * xj;
                for (v, &i) in self.values[lo..hi].iter().zip(&self.row_idx[lo..hi]) {
                    let i = i as usize;
                    s += v * x[i];
                    out[i] += v * xj;
                }
                out[j] += s;
            }
        };
        for (b, p) in partial.iter_mut().enumerate() {
            p.resize(self.blocks[b + 2], 0.0);
        }
        let parallel = self.nnz() >= PARALLEL_MATVEC_ENTRIES;
        if parallel {
            rayon::join(
                || block(0, y0),
                || {
                    partial
                        .par_iter_mut()
                        .enumerate()
                        .for_each(|(b, p)| block(b + 1, p))
                },
            );
        } else {
            block(0, y0);
            for (b, p) in partial.iter_mut().enumerate() {
                block(b + 1, p);
            }
        }
        let c1 = self.blocks[1];
        let sum = |start: usize, out: &mut [f64]| {
            for (k, yi) in out.iter_mut().enumerate() {
                let i = start + k;
                let mut s = if i < c1 { *yi } else { 0.0 };
                for p in partial.iter() {
                    if let Some(v) = p.get(i) {
                        s += v;
                    }
                }
                *yi = s;
            }
        };
        const CHUNK: usize = 1 << 15;
        if parallel {
            y.par_chunks_mut(CHUNK)
                .enumerate()
                .for_each(|(c, out)| sum(c * CHUNK, out));
        } else {
            sum(0, &mut y[..n]);
        }
    }
}

/// Elements per parallel batch: large enough to amortise rayon, small enough to bound
/// the memory of the batch's element matrices.
const BATCH: usize = 2048;

/// Assemble `Σ_e Aᵉ` into a matrix on `pattern`. `kernel(scratch, e, ae)` fills the
/// row-major `per_element²` element matrix `ae` (zeroed before the call).
pub fn assemble_matrix<S, E, F>(
    pattern: &Arc<SparsePattern>,
    elements: &ElementDofs,
    kernel: F,
) -> Result<SymMatrix, E>
where
    S: Default + Send,
    E: Send,
    F: Fn(&mut S, usize, &mut [f64]) -> Result<(), E> + Sync,
{
    let mut m = SymMatrix::zeros(pattern.clone());
    add_matrix(&mut m, elements, kernel)?;
    Ok(m)
}

/// Add `Σ_e Aᵉ` into an existing matrix (e.g. boundary terms onto a volume matrix).
pub fn add_matrix<S, E, F>(m: &mut SymMatrix, elements: &ElementDofs, kernel: F) -> Result<(), E>
where
    S: Default + Send,
    E: Send,
    F: Fn(&mut S, usize, &mut [f64]) -> Result<(), E> + Sync,
{
    let nd = elements.per_element;
    let size = nd * nd;
    let mut buf = vec![0.0; BATCH.min(elements.count()) * size];
    let mut start = 0;
    while start < elements.count() {
        let count = BATCH.min(elements.count() - start);
        buf[..count * size]
            .par_chunks_mut(size)
            .enumerate()
            .try_for_each_init(S::default, |s, (k, ae)| {
                ae.iter_mut().for_each(|v| *v = 0.0);
                kernel(s, start + k, ae)
            })?;
        for k in 0..count {
            let dofs = elements.element(start + k);
            let ae = &buf[k * size..(k + 1) * size];
            for (a, &ca) in dofs.iter().enumerate() {
                for (b, &rb) in dofs.iter().enumerate() {
                    let pos = m
                        .pattern
                        .find(rb, ca)
                        .expect("element entry outside the pattern");
                    m.values[pos] += ae[b * nd + a];
                }
            }
        }
        start += count;
    }
    Ok(())
}

/// Assemble `Σ_e fᵉ` into a vector of length n. `kernel(scratch, e, fe)` fills `fe`.
pub fn assemble_vector<S, E, F>(n: usize, elements: &ElementDofs, kernel: F) -> Result<Vec<f64>, E>
where
    S: Default + Send,
    E: Send,
    F: Fn(&mut S, usize, &mut [f64]) -> Result<(), E> + Sync,
{
    let nd = elements.per_element;
    let mut f = vec![0.0; n];
    let mut buf = vec![0.0; BATCH.min(elements.count()) * nd];
    let mut start = 0;
    while start < elements.count() {
        let count = BATCH.min(elements.count() - start);
        buf[..count * nd]
            .par_chunks_mut(nd)
            .enumerate()
            .try_for_each_init(S::default, |s, (k, fe)| {
                fe.iter_mut().for_each(|v| *v = 0.0);
                kernel(s, start + k, fe)
            })?;
        for k in 0..count {
            for (a, &d) in elements.element(start + k).iter().enumerate() {
                f[d] += buf[k * nd + a];
            }
        }
        start += count;
    }
    Ok(f)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The upper-triangle product equals the full product of the same matrix (to
    /// round-off: the sums run in a different order) on an irregular pattern.
    #[test]
    fn upper_triangle_product_matches_the_full_one() {
        let dofs: Vec<usize> = (0..40)
            .flat_map(|e| [e, (e * 7 + 3) % 43, (e * 5 + 11) % 43])
            .collect();
        let el = ElementDofs::new(3, dofs);
        let p = Arc::new(SparsePattern::from_elements(43, &el));
        let a = assemble_matrix::<(), (), _>(&p, &el, |_, e, ae| {
            for r in 0..3 {
                for c in 0..3 {
                    ae[3 * r + c] = if r == c {
                        4.0 + e as f64
                    } else {
                        -1.0 - 0.1 * (r + c) as f64
                    };
                }
            }
            Ok(())
        })
        .unwrap();
        let u = UpperTriangle::from_symmetric(&a).unwrap();
        assert_eq!(u.nnz(), (a.pattern.nnz() + 43) / 2);
        let x: Vec<f64> = (0..43).map(|i| (i as f64 * 0.37).sin()).collect();
        let (mut y, mut z) = (vec![0.0; 43], vec![0.0; 43]);
        a.mul_vec(&x, &mut y);
        u.mul_vec(&x, &mut z);
        for (p, q) in y.iter().zip(&z) {
            assert!((p - q).abs() <= 1e-13 * (1.0 + p.abs()), "{p} {q}");
        }
    }

    /// Above the parallel threshold the blocked upper-triangle product still equals the
    /// full product to round-off, gives the same bits on one thread as on the pool, and
    /// the same bits again when repeated (its block vectors are reused).
    #[test]
    fn blocked_upper_triangle_product_is_independent_of_the_threads() {
        let n = 30_000;
        let dofs: Vec<usize> = (0..n)
            .flat_map(|e| [e, (e * 7 + 3) % n, (e * 13 + 1) % n, (e + 17) % n])
            .collect();
        let el = ElementDofs::new(4, dofs);
        let p = Arc::new(SparsePattern::from_elements(n, &el));
        let a = assemble_matrix::<(), (), _>(&p, &el, |_, e, ae| {
            for r in 0..4 {
                for c in 0..4 {
                    ae[4 * r + c] = if r == c { 5.0 + (e % 7) as f64 } else { -1.0 };
                }
            }
            Ok(())
        })
        .unwrap();
        let u = UpperTriangle::from_symmetric(&a).unwrap();
        assert!(u.nnz() >= PARALLEL_MATVEC_ENTRIES, "{}", u.nnz());
        assert_eq!(u.blocks.len(), MATVEC_BLOCKS + 1);
        assert!(u.blocks.windows(2).all(|w| w[0] < w[1]), "{:?}", u.blocks);
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let (mut y, mut z) = (vec![0.0; n], vec![0.0; n]);
        a.mul_vec(&x, &mut y);
        u.mul_vec(&x, &mut z);
        for (p, q) in y.iter().zip(&z) {
            assert!((p - q).abs() <= 1e-13 * (1.0 + p.abs()), "{p} {q}");
        }
        let mut again = vec![1.0; n];
        u.mul_vec(&x, &mut again);
        assert_eq!(z, again);
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| {
                let mut w = vec![0.0; n];
                u.clone().mul_vec(&x, &mut w);
                w
            });
        assert_eq!(z, one);
    }

    /// Two 1D linear elements (bar stiffness [1 −1; −1 1]) assemble to the tridiagonal
    /// matrix [1 −1 0; −1 2 −1; 0 −1 1].
    #[test]
    fn assembles_and_multiplies() {
        let el = ElementDofs::new(2, vec![0, 1, 1, 2]);
        let p = Arc::new(SparsePattern::from_elements(3, &el));
        assert_eq!(p.nnz(), 7);
        let m = assemble_matrix::<(), (), _>(&p, &el, |_, _, ae| {
            ae.copy_from_slice(&[1.0, -1.0, -1.0, 1.0]);
            Ok(())
        })
        .unwrap();
        let mut y = vec![0.0; 3];
        m.mul_vec(&[1.0, 2.0, 4.0], &mut y);
        assert_eq!(y, vec![-1.0, -1.0, 2.0]);
        assert_eq!(m.diagonal(), vec![1.0, 2.0, 1.0]);
        let f = assemble_vector::<(), (), _>(3, &el, |_, e, fe| {
            fe[0] = e as f64 + 1.0;
            fe[1] = 10.0;
            Ok(())
        })
        .unwrap();
        assert_eq!(f, vec![1.0, 12.0, 10.0]);
    }

    /// `shared_with` keeps the hint's `Arc` for an equal pattern (so a solver's cached
    /// analysis of it applies) and never for a different one, even of the same size.
    #[test]
    fn shared_with_keeps_an_equal_pattern_only() {
        let chain = |order: &[usize]| {
            let dofs: Vec<usize> = order.windows(2).flat_map(|w| [w[0], w[1]]).collect();
            SparsePattern::from_elements(6, &ElementDofs::new(2, dofs))
        };
        let straight = [0, 1, 2, 3, 4, 5];
        let hint = Arc::new(chain(&straight));
        let same = chain(&straight).shared_with(Some(hint.clone()));
        assert!(Arc::ptr_eq(&same, &hint));
        let other = chain(&[0, 2, 4, 1, 3, 5]);
        assert_eq!((other.n(), other.nnz()), (hint.n(), hint.nnz()));
        let other = other.shared_with(Some(hint.clone()));
        assert!(!Arc::ptr_eq(&other, &hint));
        assert_ne!(other.row_idx(), hint.row_idx());
        assert!(!Arc::ptr_eq(&chain(&straight).shared_with(None), &hint));
    }

    /// The two-pass pattern equals the direct definition (every pair of dofs sharing an
    /// element, the diagonal, rows sorted and unique) on random element lists, including
    /// dofs in no element and dofs repeated within an element.
    #[test]
    fn pattern_matches_the_definition() {
        use proptest::prelude::*;
        use proptest::test_runner::TestRunner;
        let mut runner = TestRunner::default();
        let strategy = (1usize..40, 1usize..6).prop_flat_map(|(n, per)| {
            (
                Just(n),
                Just(per),
                proptest::collection::vec(0..n, 0..(8 * per)),
            )
        });
        runner
            .run(&strategy, |(n, per, mut dofs)| {
                dofs.truncate(dofs.len() / per * per);
                let el = ElementDofs::new(per, dofs);
                let p = SparsePattern::from_elements(n, &el);
                let mut adj: Vec<Vec<usize>> = (0..n).map(|i| vec![i]).collect();
                for e in 0..el.count() {
                    for &i in el.element(e) {
                        adj[i].extend_from_slice(el.element(e));
                    }
                }
                let mut cp = vec![0];
                let mut ri = Vec::new();
                for a in &mut adj {
                    a.sort_unstable();
                    a.dedup();
                    ri.extend_from_slice(a);
                    cp.push(ri.len());
                }
                prop_assert_eq!(p.col_ptr(), &cp[..]);
                prop_assert_eq!(p.row_idx(), &ri[..]);
                Ok(())
            })
            .unwrap();
    }
}
