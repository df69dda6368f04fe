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
use std::sync::Arc;

/// C, K, their entry-wise absolute values and c1 = C·1, on the tangent's pattern.
pub(super) struct LinearVolume {
    capacity: SymMatrix,
    conduction: SymMatrix,
    abs_capacity: SymMatrix,
    abs_conduction: SymMatrix,
    c1: Vec<f64>,
}

#[derive(Default)]
struct Scratch {
    nodes: Vec<[f64; 3]>,
    mapped: Mapped,
}

fn abs(m: &SymMatrix) -> SymMatrix {
    SymMatrix {
        pattern: m.pattern.clone(),
        values: m.values.iter().map(|v| v.abs()).collect(),
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl LinearVolume {
    /// Assemble C (ρc) and K (k) on `pattern`.
    pub fn new(
        mesh: &Mesh,
        geometry: Geometry,
        (cells, table): (&ElementDofs, &ShapeTable),
        pattern: &Arc<SparsePattern>,
        (k, rho_c): (f64, f64),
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
            capacity_kernel(table, &s.mapped, rho_c, ae);
            Ok(())
        })?;
        let conduction = assemble_matrix(pattern, cells, |s: &mut Scratch, e, ae| {
            map(s, e)?;
            conduction_kernel(table, &s.mapped, k, ae);
            Ok(())
        })?;
        Ok(LinearVolume {
            c1: capacity.row_sums(),
            abs_capacity: abs(&capacity),
            abs_conduction: abs(&conduction),
            capacity,
            conduction,
        })
    }

    /// The volume part of [`super::assemble::Assembler::evaluate`]: residual,
    /// magnitude, totals, and the tangent a C/Δt + K if `tangent`.
    pub fn evaluate(&self, x: &[f64], cap: &Capacity, tangent: bool, ev: &mut Evaluation) {
        let n = x.len();
        let mut u = vec![0.0; n];
        let mut tmp = vec![0.0; n];
        ev.capacity_rate = 0.0;
        if cap.a != 0.0 {
            for i in 0..n {
                u[i] = (cap.a * (x[i] - cap.t_cur[i]) - cap.b2 * (cap.t_cur[i] - cap.t_prev[i]))
                    / cap.dt;
            }
            self.capacity.mul_vec(&u, &mut ev.residual);
            ev.flow
                .iter_mut()
                .zip(&ev.residual)
                .for_each(|(f, r)| *f = r.abs());
            ev.capacity_rate = dot(&self.c1, &u);
            for i in 0..n {
                u[i] = ((cap.a * x[i]).abs()
                    + (cap.b1 * cap.t_cur[i]).abs()
                    + (cap.b2 * cap.t_prev[i]).abs())
                    / cap.dt;
            }
            self.abs_capacity.mul_vec(&u, &mut ev.magnitude);
        } else {
            ev.residual.iter_mut().for_each(|v| *v = 0.0);
            ev.magnitude.iter_mut().for_each(|v| *v = 0.0);
            ev.flow.iter_mut().for_each(|v| *v = 0.0);
        }
        // K (T − T̄) with T̄ the mean: equal to K T since K·1 = 0, but the sum of its rows
        // (which the ledger relies on) then carries round-off of the size of the
        // temperature differences, not of T itself, as the Gauss-point form k∇N·∇T does
        let mean = x.iter().sum::<f64>() / n as f64;
        u.iter_mut().zip(x).for_each(|(a, b)| *a = b - mean);
        self.conduction.mul_vec(&u, &mut tmp);
        ev.residual.iter_mut().zip(&tmp).for_each(|(r, t)| *r += t);
        ev.flow
            .iter_mut()
            .zip(&tmp)
            .for_each(|(f, t)| *f += t.abs());
        u.iter_mut().zip(x).for_each(|(a, b)| *a = b.abs());
        self.abs_conduction.mul_vec(&u, &mut tmp);
        ev.magnitude.iter_mut().zip(&tmp).for_each(|(r, t)| *r += t);
        ev.enthalpy = dot(&self.c1, x);
        ev.enthalpy_magnitude = self
            .c1
            .iter()
            .zip(x)
            .zip(cap.t_initial)
            .map(|((c, t), z)| (c * (t - z)).abs())
            .sum();
        if tangent {
            let s = cap.a / cap.dt;
            let (c, k) = (&self.capacity.values, &self.conduction.values);
            for (j, v) in ev.tangent.values.iter_mut().enumerate() {
                *v = s * c[j] + k[j];
            }
        }
    }
}
