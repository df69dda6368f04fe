//! The volume terms of a problem whose only nonlinearity is on the boundary (radiation,
//! h(t)): with constant k and ρc the enthalpy form is linear,
//!
//! ```text
//!   Σ_q w_q N_i (a (H(T_q) − H(Tⁿ_q)) − b₂ (H(Tⁿ_q) − H(Tⁿ⁻¹_q)))/Δt = (C u)_i,
//!   u = (a (T − Tⁿ) − b₂ (Tⁿ − Tⁿ⁻¹))/Δt,   ∫ k ∇N_i·∇T dΩ = (K T)_i
//! ```
//!
//! with C = ∫ρc NᵀN dΩ and K = ∫ k ∇Nᵀ∇N dΩ assembled once (K T evaluated as K (T − T̄),
//! see `evaluate`) (the kernels of
//! [`crate::heat`]), so an iteration costs two matrix–vector products instead of a
//! loop over the cells' Gauss points; only the faces are integrated every iteration.
//! The tangent's volume part is a C/Δt + K. The totals are those of the cell loop:
//! capacity rate c1ᵀu, enthalpy E = c1ᵀT (H = ρc T up to a constant that cancels in
//! every difference), c1 = C·1; the magnitude (round-off scale of the rows) is
//! |C|(|a T| + |b₁ Tⁿ| + |b₂ Tⁿ⁻¹|)/Δt + |K| |T| with |·| taken entry-wise: T itself is
//! only resolved to ε|T|, so ε|K||T| is the residual no iteration can go below.

use super::assemble::{Capacity, Evaluation};
use crate::heat::{capacity_kernel, conduction_kernel};
use crate::mapping::{map_cell, Geometry, Mapped, ShapeTable};
use crate::sparse::{assemble_matrix, ElementDofs, SparsePattern, SymMatrix};
use crate::SolverError;
use mesh::Mesh;
use rayon::prelude::*;
use std::sync::Arc;

/// C, K and c1 = C·1, on the tangent's pattern.
pub(super) struct LinearVolume {
    capacity: SymMatrix,
    conduction: SymMatrix,
    c1: Vec<f64>,
}

#[derive(Default)]
struct Scratch {
    nodes: Vec<[f64; 3]>,
    mapped: Mapped,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl LinearVolume {
    /// Assemble C (ρc) and K (k) on `pattern`, `props(e)` = (k, ρc) of cell e.
    pub fn new(
        mesh: &Mesh,
        geometry: Geometry,
        (cells, table): (&ElementDofs, &ShapeTable),
        pattern: &Arc<SparsePattern>,
        props: &(dyn Fn(usize) -> (f64, f64) + Sync),
    ) -> Result<Self, SolverError> {
        let map = |s: &mut Scratch, e: usize| -> Result<(), SolverError> {
            s.nodes.clear();
            s.nodes
                .extend(cells.element(e).iter().map(|&i| mesh.coords[i]));
            map_cell(table, &s.nodes, geometry, &mut s.mapped)
                .map_err(|det| SolverError::InvertedElement { element: e, det })
        };
        let capacity = assemble_matrix(pattern, cells, |s: &mut Scratch, e, ae| {
            map(s, e)?;
            capacity_kernel(table, &s.mapped, props(e).1, ae);
            Ok(())
        })?;
        let conduction = assemble_matrix(pattern, cells, |s: &mut Scratch, e, ae| {
            map(s, e)?;
            conduction_kernel(table, &s.mapped, props(e).0, ae);
            Ok(())
        })?;
        Ok(LinearVolume {
            c1: capacity.row_sums(),
            capacity,
            conduction,
        })
    }

    /// The totals of [`LinearVolume::evaluate`] at `x`: capacity rate c1ᵀu, enthalpy
    /// c1ᵀT and its magnitude (three passes over the nodes, no matrix).
    pub fn totals(&self, x: &[f64], cap: &Capacity, ev: &mut Evaluation) {
        ev.capacity_rate = if cap.a != 0.0 {
            (x.iter().zip(cap.t_cur).zip(cap.t_prev).zip(&self.c1))
                .map(|(((t, tn), tp), c)| c * ((cap.a * (t - tn) - cap.b2 * (tn - tp)) / cap.dt))
                .sum()
        } else {
            0.0
        };
        ev.enthalpy = dot(&self.c1, x);
        ev.enthalpy_magnitude = self
            .c1
            .iter()
            .zip(x)
            .zip(cap.t_initial)
            .map(|((c, t), z)| (c * (t - z)).abs())
            .sum();
    }

    /// (C v, K v).
    pub fn products(&self, v: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let mut cv = vec![0.0; v.len()];
        let mut kv = vec![0.0; v.len()];
        self.capacity.mul_vec(v, &mut cv);
        self.conduction.mul_vec(v, &mut kv);
        (cv, kv)
    }

    /// Row `j` of (s C + K) times `v` (the volume part of the tangent for s = a/Δt).
    pub fn row_product(&self, s: f64, j: usize, v: &[f64]) -> f64 {
        let cp = self.capacity.pattern.col_ptr();
        let ri = self.capacity.pattern.row_idx();
        let (c, k) = (&self.capacity.values, &self.conduction.values);
        (cp[j] as usize..cp[j + 1] as usize)
            .map(|p| (s * c[p] + k[p]) * v[ri[p] as usize])
            .sum()
    }

    /// The volume part of [`super::assemble::Assembler::evaluate`]: residual,
    /// magnitude, totals, and the tangent a C/Δt + K if `tangent`.
    ///
    /// The four products C u, K (T − T̄), |C| u′ and |K| |T| (u′ the capacity magnitude
    /// below) are formed in one pass over the shared pattern, reading each row's indices
    /// once and taking |C|, |K| entry-wise on the fly: a residual is memory-bound, and
    /// this reads 24 bytes per stored entry instead of 64 for four separate products.
    /// Each row sums in the pattern's order as `SymMatrix::mul_vec` does, so the values
    /// are those of the separate products bit for bit; rows are split over the rayon pool
    /// but each row is one thread's sequential sum, so the result does not depend on the
    /// thread count.
    pub fn evaluate(&self, x: &[f64], cap: &Capacity, tangent: bool, ev: &mut Evaluation) {
        let n = x.len();
        // K (T − T̄) with T̄ the mean: equal to K T since K·1 = 0, but the sum of its rows
        // (which the ledger relies on) then carries round-off of the size of the
        // temperature differences, not of T itself, as the Gauss-point form k∇N·∇T does
        let mean = x.iter().sum::<f64>() / n as f64;
        let transient = cap.a != 0.0;
        // per node: [u, u′, T − T̄, |T|], gathered together (one cache line per entry)
        let mut v = vec![[0.0; 4]; n];
        for (i, vi) in v.iter_mut().enumerate() {
            if transient {
                vi[0] = (cap.a * (x[i] - cap.t_cur[i]) - cap.b2 * (cap.t_cur[i] - cap.t_prev[i]))
                    / cap.dt;
                vi[1] = ((cap.a * x[i]).abs()
                    + (cap.b1 * cap.t_cur[i]).abs()
                    + (cap.b2 * cap.t_prev[i]).abs())
                    / cap.dt;
            }
            vi[2] = x[i] - mean;
            vi[3] = x[i].abs();
        }
        let cp = self.capacity.pattern.col_ptr();
        let ri = self.capacity.pattern.row_idx();
        let (c, k) = (&self.capacity.values, &self.conduction.values);
        let rows = |j0: usize, res: &mut [f64], mag: &mut [f64], flow: &mut [f64]| {
            for (jj, ((r, m), f)) in res.iter_mut().zip(mag).zip(flow).enumerate() {
                let j = j0 + jj;
                let (mut cu, mut cm, mut kt, mut km) = (0.0, 0.0, 0.0, 0.0);
                if transient {
                    for p in cp[j] as usize..cp[j + 1] as usize {
                        let vi = &v[ri[p] as usize];
                        cu += c[p] * vi[0];
                        cm += c[p].abs() * vi[1];
                        kt += k[p] * vi[2];
                        km += k[p].abs() * vi[3];
                    }
                } else {
                    for p in cp[j] as usize..cp[j + 1] as usize {
                        let vi = &v[ri[p] as usize];
                        kt += k[p] * vi[2];
                        km += k[p].abs() * vi[3];
                    }
                }
                // as the separate products: (C u) + K(T − T̄), |C u| + |K(T − T̄)|,
                // |C| u′ + |K| |T| (C u and |C| u′ are exactly 0 at steady state)
                *r = cu + kt;
                *f = cu.abs() + kt.abs();
                *m = cm + km;
            }
        };
        const ROWS: usize = 2048;
        ev.residual
            .par_chunks_mut(ROWS)
            .zip(ev.magnitude.par_chunks_mut(ROWS))
            .zip(ev.flow.par_chunks_mut(ROWS))
            .enumerate()
            .for_each(|(b, ((r, m), f))| rows(b * ROWS, r, m, f));
        ev.volume.copy_from_slice(&ev.residual);
        ev.volume_flow.copy_from_slice(&ev.flow);
        ev.volume_magnitude.copy_from_slice(&ev.magnitude);
        self.totals(x, cap, ev);
        if tangent {
            let s = cap.a / cap.dt;
            let (c, k) = (&self.capacity.values, &self.conduction.values);
            for (j, v) in ev.tangent.values.iter_mut().enumerate() {
                *v = s * c[j] + k[j];
            }
        }
    }
}
