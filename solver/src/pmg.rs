//! A two-level p-multigrid preconditioner for CG on the step matrices of quadratic
//! elements: the coarse level is the linear field on the cells' corner nodes.
//!
//! Glossary: A the (fine) step matrix on all nodes of the quadratic cells, D its
//! diagonal; the coarse dofs are the corner nodes, numbered in node order; P the
//! prolongation from the coarse to the fine dofs (a corner takes its own value, a
//! mid-side node the mean of its edge's two corners: the linear cell's field evaluated at
//! the quadratic cell's nodes, exact for straight and curved edges alike, since the
//! mid-side node sits at the middle of its edge in reference coordinates);
//! A_c = Pᵀ A P the Galerkin coarse matrix, factorised once by sparse Cholesky;
//! S(r) a Chebyshev polynomial in D⁻¹A of degree `degree`, applied from a zero guess.
//!
//! One application z = M⁻¹ r is the symmetric V-cycle
//!
//! ```text
//!     z  = S(r)                          pre-smoothing
//!     z += P A_c⁻¹ Pᵀ (r − A z)          coarse correction
//!     z += S(r − A z)                    post-smoothing (the same polynomial)
//! ```
//!
//! which is symmetric positive definite when the smoother converges in the A-norm
//! (|1 − λ s(λ)| < 1 on the spectrum of D⁻¹A), so it can precondition CG.
//!
//! The Chebyshev interval is [λ_max / `ratio`, λ_max]: λ_max of D⁻¹A is estimated by
//! a few Jacobi-CG (Lanczos) steps and enlarged by [`LAMBDA_SAFETY`], since an
//! underestimate would amplify the modes above it. Modes below the interval are left
//! to the coarse level, which represents the smooth part of the field.
//!
//! Memory: the coarse matrix has the corner connectivity of the linear cells (for Hex20
//! a quarter of the dofs and ~27 entries per row) and its factor a small fraction of
//! the fine factor, beside seven n-vectors of work.
//!
//! Determinism: the Galerkin product splits the coarse columns among threads but sums
//! each entry in a fixed order; everything else is sequential.

use crate::linsolve::{Cholesky, FactorSize, LinearSolver};
use crate::sparse::{ElementDofs, SparsePattern, SymMatrix, Triangles};
use crate::SolverError;
use mesh::Mesh;
use rayon::prelude::*;
use std::sync::Arc;

/// The estimated λ_max of D⁻¹A is multiplied by this before the Chebyshev interval is
/// set.
pub const LAMBDA_SAFETY: f64 = 1.1;

/// The default degree of the Chebyshev smoother and λ_max / λ_min of its interval.
pub const DEFAULT_DEGREE: usize = 3;
pub const DEFAULT_RATIO: f64 = 30.0;

/// Lanczos (Jacobi-CG) steps of the λ_max estimate.
const LANCZOS_STEPS: usize = 16;

/// The prolongation P of the corner (linear) field onto all nodes: fine dof i takes
/// ½ (`x[first[i]] + x[second[i]]`) of the coarse vector x (a corner has first = second).
#[derive(Clone, Debug)]
pub struct CoarseMap {
    first: Vec<u32>,
    second: Vec<u32>,
    n_coarse: usize,
    /// The coarse dofs of each cell's corners, for the coarse pattern.
    cells: ElementDofs,
}

impl CoarseMap {
    /// The corner field of `mesh`'s quadratic cells; the dofs are the nodes.
    pub fn from_mesh(mesh: &Mesh) -> Result<Self, SolverError> {
        let n = mesh.num_nodes();
        if u32::try_from(n).is_err() {
            return Err(SolverError::Input(format!(
                "{n} nodes do not fit the two-level preconditioner's 32-bit indices"
            )));
        }
        let kind = mesh.kind;
        let (per_cell, corners) = (kind.nodes(), kind.corners());
        let none = u32::MAX;
        let mut coarse = vec![none; n];
        for cell in mesh.cells.chunks_exact(per_cell) {
            for &c in &cell[..corners] {
                coarse[c] = 0;
            }
        }
        let edges = mesh::shape::cell_edges(kind);
        let mut n_coarse = 0u32;
        for c in coarse.iter_mut().filter(|c| **c != none) {
            *c = n_coarse;
            n_coarse += 1;
        }
        let (mut first, mut second) = (coarse.clone(), coarse.clone());
        for cell in mesh.cells.chunks_exact(per_cell) {
            for &[a, b, m] in edges {
                let node = cell[m];
                // a node that is a corner of any cell stays a coarse dof
                if first[node] == none {
                    (first[node], second[node]) = (coarse[cell[a]], coarse[cell[b]]);
                }
            }
        }
        if let Some(i) = first.iter().position(|&f| f == none) {
            return Err(SolverError::Input(format!(
                "node {i} belongs to no cell; the two-level preconditioner needs every \
                 dof on a cell"
            )));
        }
        let cells = mesh
            .cells
            .chunks_exact(per_cell)
            .flat_map(|cell| cell[..corners].iter().map(|&c| coarse[c] as usize))
            .collect();
        Ok(CoarseMap {
            first,
            second,
            n_coarse: n_coarse as usize,
            cells: ElementDofs::new(corners, cells),
        })
    }
    /// This map for `dim` unknowns per node, numbered node-major (dof = node · dim +
    /// component, as the elastic system): each component prolongs on its own, from the
    /// same component of the corners.
    pub fn for_components(&self, dim: usize) -> Result<Self, SolverError> {
        let n = self.first.len() * dim;
        if dim == 0 || u32::try_from(n).is_err() {
            return Err(SolverError::Input(format!(
                "{n} dofs ({dim} per node) do not fit the two-level preconditioner's \
                 32-bit indices"
            )));
        }
        let spread = |v: &[u32]| -> Vec<u32> {
            v.iter()
                .flat_map(|&p| (0..dim as u32).map(move |c| p * dim as u32 + c))
                .collect()
        };
        let cells = self
            .cells
            .dofs
            .iter()
            .flat_map(|&p| (0..dim).map(move |c| p * dim + c))
            .collect();
        Ok(CoarseMap {
            first: spread(&self.first),
            second: spread(&self.second),
            n_coarse: self.n_coarse * dim,
            cells: ElementDofs::new(self.cells.per_element * dim, cells),
        })
    }
    pub fn n_fine(&self) -> usize {
        self.first.len()
    }
    pub fn n_coarse(&self) -> usize {
        self.n_coarse
    }

    /// rc = Pᵀ r.
    fn restrict(&self, r: &[f64], rc: &mut [f64]) {
        rc.iter_mut().for_each(|v| *v = 0.0);
        for ((&ri, &f), &s) in r.iter().zip(&self.first).zip(&self.second) {
            rc[f as usize] += 0.5 * ri;
            rc[s as usize] += 0.5 * ri;
        }
    }

    /// x += P xc.
    fn prolong_add(&self, xc: &[f64], x: &mut [f64]) {
        for ((xi, &f), &s) in x.iter_mut().zip(&self.first).zip(&self.second) {
            *xi += 0.5 * (xc[f as usize] + xc[s as usize]);
        }
    }

    /// The coarse pattern: the corner connectivity of the cells, upper triangle.
    fn pattern(&self) -> Result<Arc<SparsePattern>, SolverError> {
        Ok(Arc::new(SparsePattern::upper_from_elements(
            self.n_coarse,
            &self.cells,
        )?))
    }

    /// A_c = Pᵀ A P, upper triangle, on `pattern` (from [`CoarseMap::pattern`]). Each
    /// entry A_ij of the whole fine matrix adds ¼ A_ij to A_c(I, J) for I ∈ {first i,
    /// second i}, J ∈ {first j, second j}, kept where I ≤ J; a stored upper entry
    /// (i < j) stands for A_ij and its mirror A_ji.
    ///
    /// The coarse columns are split into one range per thread; each range scans every
    /// fine entry in storage order and adds the shares that land in it, so each coarse
    /// entry sums its shares in the same order whatever the split.
    fn galerkin(
        &self,
        a: &SymMatrix,
        pattern: &Arc<SparsePattern>,
    ) -> Result<SymMatrix, SolverError> {
        let (n, nc) = (self.n_fine(), self.n_coarse);
        if a.n() != n {
            return Err(SolverError::Input(format!(
                "two-level preconditioner built for {n} dofs, matrix has {}",
                a.n()
            )));
        }
        let fine_upper = a.pattern.triangles() == Triangles::Upper;
        let fri = a.pattern.row_idx();
        let ccp = pattern.col_ptr();
        let ranges = rayon::current_num_threads().clamp(1, nc.max(1));
        let bounds: Vec<usize> = (0..=ranges).map(|c| c * nc / ranges).collect();
        let mut values = vec![0.0; pattern.nnz()];
        let mut slices = Vec::with_capacity(ranges);
        let mut rest = &mut values[..];
        for c in 0..ranges {
            let len = (ccp[bounds[c + 1]] - ccp[bounds[c]]) as usize;
            let (head, tail) = rest.split_at_mut(len);
            slices.push(head);
            rest = tail;
        }
        slices
            .into_par_iter()
            .enumerate()
            .try_for_each(|(c, out)| -> Result<(), SolverError> {
                let (lo, hi) = (bounds[c], bounds[c + 1]);
                let base = ccp[lo] as usize;
                for j in 0..n {
                    let pj = [self.first[j] as usize, self.second[j] as usize];
                    for k in a.pattern.column(j) {
                        let i = fri[k] as usize;
                        let v = 0.25 * a.values[k];
                        let pi = [self.first[i] as usize, self.second[i] as usize];
                        let mirror = fine_upper && i != j;
                        for &p in &pi {
                            for &q in &pj {
                                // A_ij → A_c(p, q); its mirror A_ji → A_c(q, p)
                                for (r, col, on) in [(p, q, p <= q), (q, p, mirror && q <= p)] {
                                    if !on || col < lo || col >= hi {
                                        continue;
                                    }
                                    let pos = pattern.find(r, col).ok_or_else(|| {
                                        SolverError::Input(format!(
                                            "fine dofs {i} and {j} are coupled but their \
                                             corners are not (a non-conforming mesh?)"
                                        ))
                                    })?;
                                    out[pos - base] += v;
                                }
                            }
                        }
                    }
                }
                Ok(())
            })?;
        Ok(SymMatrix::new(pattern.clone(), values))
    }
}

/// The two-level V-cycle of the module docs, for [`crate::pcg::Pcg`].
pub struct TwoLevel {
    map: CoarseMap,
    pattern: Option<Arc<SparsePattern>>,
    coarse: Cholesky,
    inv_diag: Vec<f64>,
    /// λ_max of D⁻¹A, enlarged by [`LAMBDA_SAFETY`].
    lambda_max: f64,
    /// Degree of the Chebyshev smoother (1: a scaled Jacobi step; default
    /// [`DEFAULT_DEGREE`]).
    pub degree: usize,
    /// λ_max / λ_min of the smoothing interval (default [`DEFAULT_RATIO`]).
    pub ratio: f64,
    work: Work,
}

/// Work vectors, sized once.
#[derive(Default)]
struct Work {
    res: Vec<f64>,
    t: Vec<f64>,
    rc: Vec<f64>,
    /// the smoother's increment, its product with A, and its result
    d: Vec<f64>,
    st: Vec<f64>,
    sx: Vec<f64>,
}

impl TwoLevel {
    pub fn new(map: CoarseMap) -> Self {
        TwoLevel {
            map,
            pattern: None,
            coarse: Cholesky::new(),
            inv_diag: Vec::new(),
            lambda_max: 0.0,
            degree: DEFAULT_DEGREE,
            ratio: DEFAULT_RATIO,
            work: Work::default(),
        }
    }
    pub fn map(&self) -> &CoarseMap {
        &self.map
    }
    /// λ_max of D⁻¹A used by the smoother (after [`TwoLevel::prepare`]).
    pub fn lambda_max(&self) -> f64 {
        self.lambda_max
    }

    /// The coarse pattern, built at the first call.
    fn coarse_pattern(&mut self) -> Result<Arc<SparsePattern>, SolverError> {
        if let Some(p) = &self.pattern {
            return Ok(p.clone());
        }
        let p = self.map.pattern()?;
        self.pattern = Some(p.clone());
        Ok(p)
    }

    /// The symbolic analysis of the coarse pattern (kept for its factorisations) and the
    /// size of the coarse factor.
    pub fn analyse(&mut self) -> Result<FactorSize, SolverError> {
        let pattern = self.coarse_pattern()?;
        self.coarse.analyse(&pattern)
    }

    /// Coarse matrix and factor, diagonal and λ_max estimate for `a` (SPD, positive
    /// diagonal, checked by the caller).
    pub fn prepare(&mut self, a: &SymMatrix, inv_diag: &[f64]) -> Result<(), SolverError> {
        if !(self.degree >= 1 && self.ratio > 1.0 && self.ratio.is_finite()) {
            return Err(SolverError::Input(format!(
                "two-level smoother: degree {} must be ≥ 1 and ratio {} > 1",
                self.degree, self.ratio
            )));
        }
        let pattern = self.coarse_pattern()?;
        let coarse = self.map.galerkin(a, &pattern)?;
        // the previous coarse factor is replaced, never held beside the new one
        self.coarse.factorize_owned(coarse)?;
        self.inv_diag.clear();
        self.inv_diag.extend_from_slice(inv_diag);
        self.lambda_max = LAMBDA_SAFETY * lanczos_lambda_max(a, inv_diag);
        let (n, nc) = (self.map.n_fine(), self.map.n_coarse());
        let w = &mut self.work;
        for v in [&mut w.res, &mut w.t, &mut w.d, &mut w.st, &mut w.sx] {
            v.resize(n, 0.0);
        }
        w.rc.resize(nc, 0.0);
        Ok(())
    }

    /// z = M⁻¹ r, `mul(x, y)` computing y = A x.
    pub fn apply(
        &mut self,
        mul: &dyn Fn(&[f64], &mut [f64]),
        r: &[f64],
        z: &mut [f64],
    ) -> Result<(), SolverError> {
        let n = r.len();
        self.smooth(mul, r, z);
        let mut w = std::mem::take(&mut self.work);
        mul(z, &mut w.t);
        for i in 0..n {
            w.res[i] = r[i] - w.t[i];
        }
        self.map.restrict(&w.res, &mut w.rc);
        let solved = self.coarse.solve_in_place(&mut w.rc);
        if solved.is_ok() {
            self.map.prolong_add(&w.rc, z);
            mul(z, &mut w.t);
            for i in 0..n {
                w.res[i] = r[i] - w.t[i];
            }
        }
        let res = std::mem::take(&mut w.res);
        self.work = w;
        solved?;
        let mut sx = std::mem::take(&mut self.work.sx);
        self.smooth(mul, &res, &mut sx);
        for (zi, s) in z.iter_mut().zip(&sx) {
            *zi += s;
        }
        self.work.sx = sx;
        self.work.res = res;
        Ok(())
    }

    /// x = S(b): `degree` Chebyshev steps for A x = b from x = 0, preconditioned by D
    /// (Saad, *Iterative Methods for Sparse Linear Systems*, alg. 12.1).
    fn smooth(&mut self, mul: &dyn Fn(&[f64], &mut [f64]), b: &[f64], x: &mut [f64]) {
        let (hi, lo) = (self.lambda_max, self.lambda_max / self.ratio);
        let (theta, delta) = (0.5 * (hi + lo), 0.5 * (hi - lo));
        let sigma = theta / delta;
        let mut rho = 1.0 / sigma;
        let w = &mut self.work;
        let inv = &self.inv_diag;
        for i in 0..b.len() {
            w.d[i] = inv[i] * b[i] / theta;
            x[i] = w.d[i];
        }
        for _ in 1..self.degree {
            mul(x, &mut w.st);
            let rho_new = 1.0 / (2.0 * sigma - rho);
            let (c1, c2) = (rho_new * rho, 2.0 * rho_new / delta);
            for i in 0..b.len() {
                w.d[i] = c1 * w.d[i] + c2 * inv[i] * (b[i] - w.st[i]);
                x[i] += w.d[i];
            }
            rho = rho_new;
        }
    }
}

/// λ_max of D⁻¹A from [`LANCZOS_STEPS`] Jacobi-CG steps on A x = b for a fixed
/// pseudo-random b: the largest eigenvalue of the Lanczos tridiagonal matrix built from
/// the CG coefficients (a lower bound that converges quickly to λ_max).
fn lanczos_lambda_max(a: &SymMatrix, inv_diag: &[f64]) -> f64 {
    let n = a.n();
    // a fixed pseudo-random right-hand side (splitmix64), the same on every run
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    let mut r: Vec<f64> = (0..n)
        .map(|_| {
            state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^= z >> 31;
            (z >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        })
        .collect();
    let mut z: Vec<f64> = r.iter().zip(inv_diag).map(|(r, d)| r * d).collect();
    let mut p = z.clone();
    let mut ap = vec![0.0; n];
    let mut rz: f64 = r.iter().zip(&z).map(|(a, b)| a * b).sum();
    let (mut alphas, mut betas) = (Vec::new(), Vec::new());
    for _ in 0..LANCZOS_STEPS.min(n) {
        a.mul_vec(&p, &mut ap);
        let pap: f64 = p.iter().zip(&ap).map(|(a, b)| a * b).sum();
        if !(pap > 0.0 && rz > 0.0) {
            break;
        }
        let alpha = rz / pap;
        for i in 0..n {
            r[i] -= alpha * ap[i];
            z[i] = r[i] * inv_diag[i];
        }
        alphas.push(alpha);
        let rz_new: f64 = r.iter().zip(&z).map(|(a, b)| a * b).sum();
        let beta = rz_new / rz;
        rz = rz_new;
        if !(beta > 0.0 && beta.is_finite()) {
            break;
        }
        betas.push(beta);
        for i in 0..n {
            p[i] = z[i] + beta * p[i];
        }
    }
    let m = alphas.len();
    if m == 0 {
        return 1.0;
    }
    let mut t = nalgebra::DMatrix::<f64>::zeros(m, m);
    for k in 0..m {
        t[(k, k)] = 1.0 / alphas[k]
            + if k > 0 {
                betas[k - 1] / alphas[k - 1]
            } else {
                0.0
            };
        if k + 1 < m {
            let off = betas[k].sqrt() / alphas[k];
            t[(k, k + 1)] = off;
            t[(k + 1, k)] = off;
        }
    }
    nalgebra::SymmetricEigen::new(t)
        .eigenvalues
        .iter()
        .copied()
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heat::{assemble_heat, ConvectionBc, HeatModel, ThermalMaterial};
    use crate::mapping::Geometry;
    use mesh::CellKind;
    use std::collections::BTreeMap;

    /// C + K + H of `mesh` (cast iron, convection on `film` sets) on its own pattern.
    fn step_matrix(mesh: &Mesh, geometry: Geometry, film: &[&str]) -> SymMatrix {
        let model = HeatModel {
            mesh,
            geometry,
            material: ThermalMaterial {
                conductivity: 48.0,
                density: 7228.0,
                specific_heat: 419.0,
            },
            convection: film
                .iter()
                .map(|s| ConvectionBc {
                    set: s.to_string(),
                    film_coefficient: 12.0,
                    ambient: 300.0,
                })
                .collect(),
            fluxes: Vec::new(),
            cell_points: 3,
            face_points: 3,
        };
        let sys = assemble_heat(&model).unwrap();
        SymMatrix::combine(1.5 / 0.05, &sys.capacity, 1.0, &sys.stiffness)
    }

    fn meshes() -> Vec<(Mesh, Geometry, Vec<&'static str>)> {
        let strip = mesh::strip::strip(&mesh::strip::StripSpec {
            r_inner: 0.040,
            r_outer: 0.125,
            half_thickness: 0.003,
            radial: mesh::strip::Divisions::Count(7),
            axial: mesh::strip::Divisions::Count(3),
            pad_band: Some((0.055, 0.08)),
            axial_grading: 1.5,
        })
        .unwrap();
        let mut spec = mesh::sector::SectorSpec::seed_default();
        (
            spec.size,
            spec.hole_size_ratio,
            spec.chord_tolerance,
            spec.layers,
        ) = (0.008, 0.5, 8e-5, 1);
        let (sector, _) = mesh::sector::sector(&spec).unwrap();
        let lo = [0.0; 3];
        let tri = mesh::simplex::block(CellKind::Tri6, [3, 2, 0], lo, [0.02, 0.01, 0.0]).unwrap();
        let tet =
            mesh::simplex::block(CellKind::Tet10, [2, 2, 1], lo, [0.02, 0.01, 0.005]).unwrap();
        vec![
            (strip, Geometry::Axisymmetric, vec!["friction_face_free"]),
            (
                sector,
                Geometry::Solid,
                vec!["friction_face_free", "hole_walls"],
            ),
            (tri, Geometry::Planar { thickness: 0.01 }, vec!["xmax"]),
            (tet, Geometry::Solid, vec!["zmax"]),
        ]
    }

    /// P from the linear cell's shape functions at the quadratic cell's reference nodes
    /// (an independent route to the prolongation): row i lists (coarse dof, weight).
    fn prolongation_by_shape_functions(mesh: &Mesh) -> Vec<BTreeMap<usize, f64>> {
        let kind = mesh.kind;
        let (nodes, corners) = (kind.nodes(), kind.corners());
        let mut is_corner = vec![false; mesh.num_nodes()];
        for cell in mesh.cells.chunks_exact(nodes) {
            cell[..corners].iter().for_each(|&c| is_corner[c] = true);
        }
        let mut coarse = vec![usize::MAX; mesh.num_nodes()];
        let corner_nodes = (0..mesh.num_nodes()).filter(|&i| is_corner[i]);
        for (k, i) in corner_nodes.enumerate() {
            coarse[i] = k;
        }
        let shape = mesh::shape::cell_shape(kind);
        let linear = |c: usize, xi: [f64; 3]| -> f64 {
            let xc = shape.node(c);
            match kind {
                CellKind::Quad8 => (0..2).map(|d| 0.5 * (1.0 + xc[d] * xi[d])).product(),
                CellKind::Hex20 => (0..3).map(|d| 0.5 * (1.0 + xc[d] * xi[d])).product(),
                CellKind::Tri6 | CellKind::Tet10 => {
                    let dim = kind.dim();
                    if c == 0 {
                        1.0 - xi[..dim].iter().sum::<f64>()
                    } else {
                        xi[c - 1]
                    }
                }
            }
        };
        let mut rows = vec![BTreeMap::new(); mesh.num_nodes()];
        for cell in mesh.cells.chunks_exact(nodes) {
            for (l, &i) in cell.iter().enumerate() {
                let xi = shape.node(l);
                let mut row = BTreeMap::new();
                for (c, &node) in cell[..corners].iter().enumerate() {
                    let w = linear(c, xi);
                    if w.abs() > 1e-14 {
                        row.insert(coarse[node], w);
                    }
                }
                rows[i] = row;
            }
        }
        rows
    }

    /// A_c of [`CoarseMap::galerkin`] equals Σ P_iI A_ij P_jJ with P from the linear
    /// shape functions, on Quad8 (axisymmetric), Hex20, Tri6 and Tet10 meshes.
    #[test]
    fn galerkin_matches_the_product_with_the_linear_shape_functions() {
        for (mesh, geometry, film) in meshes() {
            let a = step_matrix(&mesh, geometry, &film);
            let map = CoarseMap::from_mesh(&mesh).unwrap();
            let p = prolongation_by_shape_functions(&mesh);
            let mut expected: BTreeMap<(usize, usize), f64> = BTreeMap::new();
            // every entry of the whole fine matrix, from its stored upper triangle
            let ri = a.pattern.row_idx();
            let mut whole = Vec::new();
            for j in 0..a.n() {
                for k in a.pattern.column(j) {
                    let i = ri[k] as usize;
                    whole.push((i, j, a.values[k]));
                    if i != j {
                        whole.push((j, i, a.values[k]));
                    }
                }
            }
            for &(i, j, v) in &whole {
                for (&ci, wi) in &p[i] {
                    for (&cj, wj) in &p[j] {
                        *expected.entry((ci, cj)).or_default() += wi * v * wj;
                    }
                }
            }
            let pattern = map.pattern().unwrap();
            let ac = map.galerkin(&a, &pattern).unwrap();
            let scale = ac.values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert_eq!(ac.n(), map.n_coarse());
            assert_eq!(
                map.n_coarse(),
                p.iter().flat_map(|r| r.keys()).max().unwrap() + 1
            );
            for (&(i, j), &v) in &expected {
                let pos = pattern.find(i, j);
                let got = pos.map_or(0.0, |pos| ac.values[pos]);
                assert!(
                    (got - v).abs() <= 1e-12 * scale,
                    "{:?} A_c({i},{j}) = {got:e}, expected {v:e}",
                    mesh.kind
                );
            }
            // and nothing else: the sums of all entries agree (the stored off-diagonal
            // entries count twice)
            let total: f64 = expected.values().sum();
            let got = 2.0 * ac.values.iter().sum::<f64>() - ac.diagonal().iter().sum::<f64>();
            assert!((total - got).abs() <= 1e-10 * scale, "{:?}", mesh.kind);
            // the same product from the matrix with both triangles stored
            let both = SparsePattern::from_elements(a.n(), &crate::heat::cell_dofs(&mesh));
            let mut full = SymMatrix::zeros(Arc::new(both.unwrap()));
            for &(i, j, v) in &whole {
                let k = full.pattern.find(i, j).unwrap();
                full.values[k] = v;
            }
            let again = map.galerkin(&full, &pattern).unwrap();
            for (x, y) in again.values.iter().zip(&ac.values) {
                assert!((x - y).abs() <= 1e-13 * scale, "{x} {y}");
            }
        }
    }

    /// P maps the corner values of a linear field to its values at every node of a
    /// straight-edged mesh (the strip and the blocks).
    #[test]
    fn prolongation_reproduces_linear_fields() {
        for (mesh, _, _) in meshes().into_iter().filter(|m| m.0.kind != CellKind::Hex20) {
            let map = CoarseMap::from_mesh(&mesh).unwrap();
            let f = |x: &[f64; 3]| 3.0 + 40.0 * x[0] - 70.0 * x[1] + 11.0 * x[2];
            let mut corner = vec![0.0; map.n_coarse()];
            for (i, x) in mesh.coords.iter().enumerate() {
                if map.first[i] == map.second[i] {
                    corner[map.first[i] as usize] = f(x);
                }
            }
            let mut fine = vec![0.0; map.n_fine()];
            map.prolong_add(&corner, &mut fine);
            for (i, x) in mesh.coords.iter().enumerate() {
                assert!((fine[i] - f(x)).abs() < 1e-12, "{:?} node {i}", mesh.kind);
            }
            // Pᵀ is the transpose: (P x)·y = x·(Pᵀ y)
            let y: Vec<f64> = (0..map.n_fine()).map(|i| (i as f64 * 0.37).sin()).collect();
            let mut pty = vec![0.0; map.n_coarse()];
            map.restrict(&y, &mut pty);
            let lhs: f64 = fine.iter().zip(&y).map(|(a, b)| a * b).sum();
            let rhs: f64 = corner.iter().zip(&pty).map(|(a, b)| a * b).sum();
            assert!((lhs - rhs).abs() < 1e-12 * lhs.abs().max(1.0));
        }
    }

    /// The map for three components per node prolongs three different linear fields,
    /// each from its own component of the corners, and its coarse cells list the
    /// corners' dofs node-major.
    #[test]
    fn component_map_prolongs_each_component_on_its_own() {
        let (mesh, _, _) = meshes()
            .into_iter()
            .find(|m| m.0.kind == CellKind::Tet10)
            .unwrap();
        let d = 3;
        let one = CoarseMap::from_mesh(&mesh).unwrap();
        let map = one.for_components(d).unwrap();
        assert_eq!(
            (map.n_fine(), map.n_coarse()),
            (d * one.n_fine(), d * one.n_coarse())
        );
        assert_eq!(map.cells.per_element, d * one.cells.per_element);
        assert_eq!(map.cells.element(0)[d + 2], one.cells.element(0)[1] * d + 2);
        let f = |c: usize, x: &[f64; 3]| 1.0 + c as f64 + 30.0 * x[c] - 7.0 * x[(c + 1) % 3];
        let mut corner = vec![0.0; map.n_coarse()];
        for (i, x) in mesh.coords.iter().enumerate() {
            if one.first[i] == one.second[i] {
                for c in 0..d {
                    corner[one.first[i] as usize * d + c] = f(c, x);
                }
            }
        }
        let mut fine = vec![0.0; map.n_fine()];
        map.prolong_add(&corner, &mut fine);
        for (i, x) in mesh.coords.iter().enumerate() {
            for c in 0..d {
                assert!(
                    (fine[i * d + c] - f(c, x)).abs() < 1e-12,
                    "node {i} component {c}"
                );
            }
        }
    }

    /// The V-cycle is a symmetric positive-definite operator: xᵀM⁻¹y = yᵀM⁻¹x to
    /// round-off and xᵀM⁻¹x > 0, for each mesh kind.
    #[test]
    fn v_cycle_is_symmetric_positive_definite() {
        for (mesh, geometry, film) in meshes() {
            let a = step_matrix(&mesh, geometry, &film);
            let inv: Vec<f64> = a.diagonal().iter().map(|d| 1.0 / d).collect();
            let mut t = TwoLevel::new(CoarseMap::from_mesh(&mesh).unwrap());
            t.prepare(&a, &inv).unwrap();
            let n = a.n();
            let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.71).sin()).collect();
            let y: Vec<f64> = (0..n).map(|i| (i as f64 * 1.3 + 0.2).cos()).collect();
            let (mut mx, mut my) = (vec![0.0; n], vec![0.0; n]);
            let mul = |u: &[f64], v: &mut [f64]| a.mul_vec(u, v);
            t.apply(&mul, &x, &mut mx).unwrap();
            t.apply(&mul, &y, &mut my).unwrap();
            let dot = |u: &[f64], v: &[f64]| u.iter().zip(v).map(|(a, b)| a * b).sum::<f64>();
            let (ymx, xmy) = (dot(&y, &mx), dot(&x, &my));
            assert!(
                (ymx - xmy).abs() <= 1e-10 * ymx.abs().max(xmy.abs()),
                "{:?}: {ymx:e} vs {xmy:e}",
                mesh.kind
            );
            assert!(dot(&x, &mx) > 0.0 && dot(&y, &my) > 0.0, "{:?}", mesh.kind);
        }
    }

    /// A node on no cell has no corner field: refused, naming the node.
    #[test]
    fn a_node_outside_every_cell_is_refused() {
        let (mut mesh, _, _) = meshes().swap_remove(2);
        mesh.coords.push([1.0, 1.0, 0.0]);
        let e = CoarseMap::from_mesh(&mesh).unwrap_err().to_string();
        assert!(e.contains(&format!("node {}", mesh.num_nodes() - 1)), "{e}");
    }
}
