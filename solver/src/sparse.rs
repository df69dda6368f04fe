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

use crate::SolverError;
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

/// Which entries of a symmetric pattern are stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Triangles {
    /// Both triangles: row j of the matrix is its column j. Needed where the values
    /// are not symmetric (the Newton tangent with k(T), solved by LU).
    Both,
    /// The upper triangle and the diagonal (rows ≤ j in column j, the diagonal last):
    /// about half the memory and the bytes of a mat-vec. Every symmetric matrix of the
    /// linear heat and elastic paths is stored so.
    Upper,
}

/// A symmetric sparsity pattern (compressed columns, rows sorted, 32-bit indices).
#[derive(Debug)]
pub struct SparsePattern {
    symbolic: SymbolicSparseColMat<u32>,
    triangles: Triangles,
    /// [`Triangles::Upper`]: the first column of each of the [`MATVEC_BLOCKS`] blocks of
    /// the mat-vec, and n.
    blocks: Vec<usize>,
}

impl SparsePattern {
    /// This pattern as `hint` (the same `Arc`) when `hint` is equal to it, entry by
    /// entry; otherwise in a new `Arc`. Solvers cache their symbolic analysis per
    /// pattern `Arc`, so a pattern already analysed is worth keeping.
    pub fn shared_with(self, hint: Option<Arc<SparsePattern>>) -> Arc<SparsePattern> {
        match hint {
            Some(p)
                if p.triangles == self.triangles
                    && p.col_ptr() == self.col_ptr()
                    && p.row_idx() == self.row_idx() =>
            {
                p
            }
            _ => Arc::new(self),
        }
    }

    /// The pattern coupling every pair of dofs that share an element (and every
    /// diagonal entry), both triangles stored.
    pub fn from_elements(n: usize, elements: &ElementDofs) -> Result<Self, SolverError> {
        Self::build(n, elements, Triangles::Both)
    }

    /// [`SparsePattern::from_elements`], the upper triangle and the diagonal only.
    pub fn upper_from_elements(n: usize, elements: &ElementDofs) -> Result<Self, SolverError> {
        Self::build(n, elements, Triangles::Upper)
    }

    /// Built from the dof → element incidence in two passes over the columns, a count
    /// and a fill, into arrays of their exact final size: no per-dof lists (which left
    /// ~0.5 kB of freed, fragmented heap per dof behind, ~0.5 GB at 1 M dofs).
    fn build(n: usize, elements: &ElementDofs, triangles: Triangles) -> Result<Self, SolverError> {
        let too_large = |what: &str| {
            SolverError::Input(format!(
                "the sparsity pattern of {n} dofs has more {what} than 32-bit indices address \
                 ({})",
                u32::MAX
            ))
        };
        u32::try_from(n).map_err(|_| too_large("dofs"))?;
        let inc = incidence(n, elements);
        // `mark[i] == tag`: row i already collected for the column of that tag.
        let mut mark = vec![0usize; n];
        let mut rows: Vec<usize> = Vec::new();
        let kept = |rows: &[usize], j: usize| match triangles {
            Triangles::Both => rows.len(),
            Triangles::Upper => rows.partition_point(|&i| i <= j),
        };
        let mut col_ptr: Vec<u32> = Vec::with_capacity(n + 1);
        col_ptr.push(0);
        let mut total = 0usize;
        for j in 0..n {
            inc.column(elements, j, j + 1, &mut mark, &mut rows);
            total += kept(&rows, j);
            col_ptr.push(u32::try_from(total).map_err(|_| too_large("entries"))?);
        }
        let mut row_idx: Vec<u32> = Vec::with_capacity(total);
        for j in 0..n {
            inc.column(elements, j, n + j + 1, &mut mark, &mut rows);
            let k = kept(&rows, j);
            row_idx.extend(rows[..k].iter().map(|&i| i as u32));
        }
        let blocks = match triangles {
            Triangles::Both => Vec::new(),
            Triangles::Upper => matvec_blocks(&col_ptr),
        };
        Ok(SparsePattern {
            symbolic: SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx),
            triangles,
            blocks,
        })
    }

    /// The upper triangle (and diagonal) of this pattern, as its own pattern, and for
    /// each of its entries the position of the same entry in this one.
    pub fn upper(&self) -> (SparsePattern, Vec<usize>) {
        let (cp, ri) = (self.col_ptr(), self.row_idx());
        let mut col_ptr: Vec<u32> = Vec::with_capacity(cp.len());
        let mut row_idx = Vec::new();
        let mut source = Vec::new();
        col_ptr.push(0);
        for j in 0..self.n() {
            for k in cp[j] as usize..cp[j + 1] as usize {
                if ri[k] as usize <= j {
                    row_idx.push(ri[k]);
                    source.push(k);
                }
            }
            // no more entries than this pattern's, which fit u32
            col_ptr.push(row_idx.len() as u32);
        }
        let blocks = matvec_blocks(&col_ptr);
        let n = self.n();
        let upper = SparsePattern {
            symbolic: SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx),
            triangles: Triangles::Upper,
            blocks,
        };
        (upper, source)
    }

    pub fn n(&self) -> usize {
        self.symbolic.nrows()
    }
    /// Stored entries.
    pub fn nnz(&self) -> usize {
        self.symbolic.row_idx().len()
    }
    /// Nonzeros of the whole symmetric matrix (both triangles), stored or not.
    pub fn nonzeros(&self) -> usize {
        match self.triangles {
            Triangles::Both => self.nnz(),
            Triangles::Upper => 2 * self.nnz() - self.n(),
        }
    }
    pub fn triangles(&self) -> Triangles {
        self.triangles
    }
    /// The triangle faer reads of a matrix on this pattern.
    pub fn side(&self) -> faer::Side {
        match self.triangles {
            Triangles::Both => faer::Side::Lower,
            Triangles::Upper => faer::Side::Upper,
        }
    }
    pub fn col_ptr(&self) -> &[u32] {
        self.symbolic.col_ptr()
    }
    pub fn row_idx(&self) -> &[u32] {
        self.symbolic.row_idx()
    }
    /// The stored entries of column j: `col_ptr[j]..col_ptr[j + 1]`.
    #[inline]
    pub fn column(&self, j: usize) -> std::ops::Range<usize> {
        let cp = self.col_ptr();
        cp[j] as usize..cp[j + 1] as usize
    }
    pub fn symbolic(&self) -> &SymbolicSparseColMat<u32> {
        &self.symbolic
    }
    /// Position of entry (row, col) in the value array, if it is in the pattern (for
    /// [`Triangles::Upper`], of its mirror when row > col).
    #[inline]
    pub fn find(&self, row: usize, col: usize) -> Option<usize> {
        let (row, col) = match self.triangles {
            Triangles::Upper if row > col => (col, row),
            _ => (row, col),
        };
        let range = self.column(col);
        let start = range.start;
        self.row_idx()[range]
            .binary_search(&(row as u32))
            .ok()
            .map(|k| start + k)
    }
}

/// The column blocks of an upper-triangle mat-vec: block b starts at the first column
/// whose entries reach b/B of the total; `MATVEC_BLOCKS + 1` bounds, ascending.
fn matvec_blocks(col_ptr: &[u32]) -> Vec<usize> {
    let n = col_ptr.len() - 1;
    let nnz = col_ptr[n] as usize;
    let mut blocks: Vec<usize> = (0..MATVEC_BLOCKS)
        .map(|b| {
            col_ptr
                .partition_point(|&p| (p as usize) * MATVEC_BLOCKS < b * nnz)
                .min(n)
        })
        .collect();
    blocks[0] = 0;
    blocks.push(n);
    for b in 1..blocks.len() {
        blocks[b] = blocks[b].max(blocks[b - 1]);
    }
    blocks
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
///
/// The product of an upper-triangle matrix is hand-written because faer's sparse
/// product needs both triangles: column j adds A_ij x_j to y_i (i < j) and
/// Σ_{i ≤ j} A_ij x_i to y_j. It splits the columns into [`MATVEC_BLOCKS`] fixed blocks
/// of about equal entries, run in parallel, each in column order into its own vector,
/// and sums the blocks' vectors in block order: the sums are the same for any thread
/// count.
pub struct SymMatrix {
    pub pattern: Arc<SparsePattern>,
    pub values: Vec<f64>,
    /// The partial products of blocks 1.. of the upper-triangle mat-vec (block 0 writes
    /// into y), sized at the first product and kept.
    partial: std::sync::Mutex<Vec<Vec<f64>>>,
}

/// Column blocks of an upper-triangle mat-vec: fixed, so that its sums do not depend on
/// the thread count.
pub const MATVEC_BLOCKS: usize = 4;

/// Below this many stored entries a mat-vec runs on the calling thread (the same sums,
/// without the cost of scheduling).
const PARALLEL_MATVEC_ENTRIES: usize = 200_000;

impl Clone for SymMatrix {
    fn clone(&self) -> Self {
        SymMatrix::new(self.pattern.clone(), self.values.clone())
    }
}

impl std::fmt::Debug for SymMatrix {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SymMatrix")
            .field("pattern", &self.pattern)
            .field("values", &self.values)
            .finish()
    }
}

impl SymMatrix {
    /// `values` on `pattern` (one per stored entry).
    pub fn new(pattern: Arc<SparsePattern>, values: Vec<f64>) -> Self {
        debug_assert_eq!(values.len(), pattern.nnz());
        SymMatrix {
            pattern,
            values,
            partial: std::sync::Mutex::new(Vec::new()),
        }
    }
    pub fn zeros(pattern: Arc<SparsePattern>) -> Self {
        let values = vec![0.0; pattern.nnz()];
        SymMatrix::new(pattern, values)
    }
    pub fn n(&self) -> usize {
        self.pattern.n()
    }
    /// `y = A x`, the same bits for any thread count: both triangles by rows in
    /// parallel, each row's sum in column order; the upper triangle in fixed column
    /// blocks (see the type's docs). Sequential below 200 000 stored entries.
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        match self.pattern.triangles {
            Triangles::Both => self.mul_vec_both(x, y),
            Triangles::Upper => self.mul_vec_upper(x, y),
        }
    }

    fn mul_vec_both(&self, x: &[f64], y: &mut [f64]) {
        let cp = self.pattern.col_ptr();
        let ri = self.pattern.row_idx();
        // Symmetric: row j of A equals column j, so y_j = Σ_k A_{r_k j} x_{r_k}.
        let rows = |start: usize, out: &mut [f64]| {
            for (k, yj) in out.iter_mut().enumerate() {
                let j = start + k;
                let mut s = 0.0;
                for k in cp[j] as usize..cp[j + 1] as usize {
                    s += self.values[k] * x[ri[k] as usize];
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

    /// Block b of columns [c_b, c_b+1) writes rows below c_b+1 of its own vector, and y_i
    /// is the sum of the blocks' values in block order.
    fn mul_vec_upper(&self, x: &[f64], y: &mut [f64]) {
        let n = self.n();
        let (cp, ri, blocks) = (
            self.pattern.col_ptr(),
            self.pattern.row_idx(),
            &self.pattern.blocks,
        );
        // the kept vectors, or (another product of this matrix running: a caller in a
        // parallel loop) vectors of this call's own
        let mut own = Vec::new();
        let mut guard = self.partial.try_lock().ok();
        let partial: &mut Vec<Vec<f64>> = match guard.as_deref_mut() {
            Some(kept) => kept,
            None => &mut own,
        };
        partial.resize_with(MATVEC_BLOCKS - 1, Vec::new);
        let (y0, _) = y.split_at_mut(blocks[1]);
        let block = |b: usize, out: &mut [f64]| {
            out.iter_mut().for_each(|v| *v = 0.0);
            for j in blocks[b]..blocks[b + 1] {
                let (lo, hi) = (cp[j] as usize, cp[j + 1] as usize - 1);
                let xj = x[j];
                let mut s = self.values[hi] * xj;
                for (v, &i) in self.values[lo..hi].iter().zip(&ri[lo..hi]) {
                    let i = i as usize;
                    s += v * x[i];
                    out[i] += v * xj;
                }
                out[j] += s;
            }
        };
        for (b, p) in partial.iter_mut().enumerate() {
            p.resize(blocks[b + 2], 0.0);
        }
        let parallel = self.values.len() >= PARALLEL_MATVEC_ENTRIES;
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
        let c1 = blocks[1];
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
        SymMatrix::new(am.pattern.clone(), values)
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
    /// The whole columns `dofs` (every row, both triangles, whatever is stored), each as
    /// (row, value) in ascending rows.
    pub fn columns(&self, dofs: &[usize]) -> Vec<Vec<(usize, f64)>> {
        let n = self.n();
        let mut slot = vec![usize::MAX; n];
        for (k, &d) in dofs.iter().enumerate() {
            slot[d] = k;
        }
        let mut out = vec![Vec::new(); dofs.len()];
        let ri = self.pattern.row_idx();
        match self.pattern.triangles {
            Triangles::Both => {
                for (k, &d) in dofs.iter().enumerate() {
                    out[k] = self
                        .pattern
                        .column(d)
                        .map(|p| (ri[p] as usize, self.values[p]))
                        .collect();
                }
            }
            Triangles::Upper => {
                // column j's rows ≤ j when j is wanted; the rows > i of a wanted i come
                // from the later columns, in ascending order
                for j in 0..n {
                    for p in self.pattern.column(j) {
                        let (i, v) = (ri[p] as usize, self.values[p]);
                        if slot[j] != usize::MAX {
                            out[slot[j]].push((i, v));
                        }
                        if i != j && slot[i] != usize::MAX {
                            out[slot[i]].push((j, v));
                        }
                    }
                }
            }
        }
        out
    }
    /// This matrix with its upper triangle stored, on `pattern` if given (the
    /// [`SparsePattern::upper`] of this matrix's pattern, with its source positions),
    /// else on a new one. An upper-triangle matrix is returned as it is.
    pub fn into_upper(self, pattern: Option<(&Arc<SparsePattern>, &[usize])>) -> SymMatrix {
        if self.pattern.triangles == Triangles::Upper {
            return self;
        }
        match pattern {
            Some((p, source)) => {
                let values = source.iter().map(|&k| self.values[k]).collect();
                SymMatrix::new(p.clone(), values)
            }
            None => {
                let (p, source) = self.pattern.upper();
                let values = source.iter().map(|&k| self.values[k]).collect();
                SymMatrix::new(Arc::new(p), values)
            }
        }
    }
    /// A faer view for the linear solvers (read on [`SparsePattern::side`]).
    pub fn as_faer(&self) -> SparseColMatRef<'_, u32, f64> {
        SparseColMatRef::new(self.pattern.symbolic().as_ref(), &self.values)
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

/// Add `Σ_e Aᵉ` into an existing matrix (e.g. boundary terms onto a volume matrix). On
/// a [`Triangles::Upper`] pattern the element matrices must be symmetric (their entries
/// below the diagonal are not read).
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
        let upper = m.pattern.triangles == Triangles::Upper;
        for k in 0..count {
            let dofs = elements.element(start + k);
            let ae = &buf[k * size..(k + 1) * size];
            for (a, &ca) in dofs.iter().enumerate() {
                for (b, &rb) in dofs.iter().enumerate() {
                    // the element matrix is symmetric: its lower entries are mirrors
                    if upper && rb > ca {
                        continue;
                    }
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

    /// The upper-triangle matrix assembled on its own pattern equals the upper triangle
    /// of the full one, its product equals the full product (to round-off: the sums run
    /// in a different order) and its whole columns are the full matrix's, on an
    /// irregular pattern.
    #[test]
    fn upper_triangle_matrix_matches_the_full_one() {
        let dofs: Vec<usize> = (0..40)
            .flat_map(|e| [e, (e * 7 + 3) % 43, (e * 5 + 11) % 43])
            .collect();
        let el = ElementDofs::new(3, dofs);
        let kernel = |_: &mut (), e: usize, ae: &mut [f64]| -> Result<(), ()> {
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
        };
        let p = Arc::new(SparsePattern::from_elements(43, &el).unwrap());
        let pu = Arc::new(SparsePattern::upper_from_elements(43, &el).unwrap());
        let a = assemble_matrix(&p, &el, kernel).unwrap();
        let u = assemble_matrix(&pu, &el, kernel).unwrap();
        assert_eq!(pu.nnz(), (p.nnz() + 43) / 2);
        assert_eq!(pu.nonzeros(), p.nnz());
        let (up, source) = p.upper();
        assert_eq!((up.col_ptr(), up.row_idx()), (pu.col_ptr(), pu.row_idx()));
        let converted = a.clone().into_upper(Some((&pu, &source)));
        assert_eq!(converted.values, u.values);
        let x: Vec<f64> = (0..43).map(|i| (i as f64 * 0.37).sin()).collect();
        let (mut y, mut z) = (vec![0.0; 43], vec![0.0; 43]);
        a.mul_vec(&x, &mut y);
        u.mul_vec(&x, &mut z);
        for (p, q) in y.iter().zip(&z) {
            assert!((p - q).abs() <= 1e-13 * (1.0 + p.abs()), "{p} {q}");
        }
        let wanted = [0, 5, 17, 42, 3];
        assert_eq!(a.columns(&wanted), u.columns(&wanted));
        assert_eq!(a.diagonal(), u.diagonal());
        for (i, j) in [(3, 17), (17, 3), (5, 5)] {
            assert_eq!(
                a.pattern.find(i, j).map(|k| a.values[k]),
                u.pattern.find(i, j).map(|k| u.values[k])
            );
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
        let kernel = |_: &mut (), e: usize, ae: &mut [f64]| -> Result<(), ()> {
            for r in 0..4 {
                for c in 0..4 {
                    ae[4 * r + c] = if r == c { 5.0 + (e % 7) as f64 } else { -1.0 };
                }
            }
            Ok(())
        };
        let p = Arc::new(SparsePattern::from_elements(n, &el).unwrap());
        let a = assemble_matrix(&p, &el, kernel).unwrap();
        let u = a.clone().into_upper(None);
        assert!(
            u.pattern.nnz() >= PARALLEL_MATVEC_ENTRIES,
            "{}",
            u.pattern.nnz()
        );
        let blocks = &u.pattern.blocks;
        assert_eq!(blocks.len(), MATVEC_BLOCKS + 1);
        assert!(blocks.windows(2).all(|w| w[0] < w[1]), "{blocks:?}");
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
        // while the kept block vectors are in use, a product uses vectors of its own
        let held = u.partial.lock().unwrap();
        let mut busy = vec![1.0; n];
        u.mul_vec(&x, &mut busy);
        drop(held);
        assert_eq!(z, busy);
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
        let p = Arc::new(SparsePattern::from_elements(3, &el).unwrap());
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
            SparsePattern::from_elements(6, &ElementDofs::new(2, dofs)).unwrap()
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
        // the upper triangle of the same elements is another pattern
        let dofs: Vec<usize> = straight.windows(2).flat_map(|w| [w[0], w[1]]).collect();
        let upper = SparsePattern::upper_from_elements(6, &ElementDofs::new(2, dofs)).unwrap();
        assert!(!Arc::ptr_eq(&upper.shared_with(Some(hint.clone())), &hint));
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
                let p = SparsePattern::from_elements(n, &el).unwrap();
                let pu = SparsePattern::upper_from_elements(n, &el).unwrap();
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
                let (cpu, riu): (Vec<u32>, Vec<u32>) = {
                    let (mut cpu, mut riu) = (vec![0u32], Vec::new());
                    for (j, a) in adj.iter().enumerate() {
                        riu.extend(a.iter().filter(|&&i| i <= j).map(|&i| i as u32));
                        cpu.push(riu.len() as u32);
                    }
                    (cpu, riu)
                };
                let cp: Vec<u32> = cp.iter().map(|&k| k as u32).collect();
                let ri: Vec<u32> = ri.iter().map(|&k| k as u32).collect();
                prop_assert_eq!(p.col_ptr(), &cp[..]);
                prop_assert_eq!(p.row_idx(), &ri[..]);
                prop_assert_eq!(pu.col_ptr(), &cpu[..]);
                prop_assert_eq!(pu.row_idx(), &riu[..]);
                Ok(())
            })
            .unwrap();
    }
}
