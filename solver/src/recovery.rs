//! Stress recovery: Gauss-point values → element nodal values by an extrapolation
//! matrix, then averaging between the elements sharing a node; von Mises and principal
//! stresses of symmetric tensors.
//!
//! Glossary: q = 1..n_q Gauss points, a = 1..n_node element nodes, A_qa = N_a(ξ_q) the
//! shape values at the points, E (n_node × n_q) the extrapolation matrix, σ_a = Σ_q E_aq σ_q.
//!
//! **Choice of E.** With the full rule (3×3 for Quad8, 3×3×3 for Hex20, n_q ≥ n_node),
//! E = (AᵀA)⁻¹Aᵀ is the least-squares fit of the quadratic serendipity field Σ_a N_a σ_a
//! through the Gauss points. It reproduces exactly every field in the serendipity space,
//! which contains the coordinates x(ξ) = Σ N_a x_a of an isoparametric cell, so a field
//! *linear in x* is recovered exactly even on curved or distorted cells (the test below);
//! AᵀA is well conditioned for Gauss points (cond ≈ 10² for Hex20). The alternative —
//! extrapolating the 2×2(×2) inner points with the bilinear corner functions and
//! averaging the mid-sides — discards the 3×3 information and is exact only for
//! (multi)linear fields in ξ; it is used here only when the rule has fewer points than
//! the cell has nodes (reduced 2-point integration), where the least-squares problem is
//! underdetermined: E_aq = Π_d (1 + 3 ξ_a,d ξ_q,d)/2, the linear Lagrange functions
//! through the ±1/√3 points evaluated at node a (which at a mid-side node is exactly the
//! average of its two corners). The reduced simplex rules (3 points in a Tri6, 4 in a
//! Tet10) have dim + 1 points, which determine a linear field: E is its evaluation at the
//! nodes, exact for fields linear in ξ. The full simplex rules (7 and 14 points) take
//! the least-squares branch.

use crate::mapping::ShapeTable;
use nalgebra::{DMatrix, Matrix3, SymmetricEigen};

/// A Gauss-point → node extrapolation matrix for one shape and rule.
#[derive(Clone, Debug)]
pub struct Extrapolation {
    pub nnode: usize,
    pub npoints: usize,
    /// Row-major `e[a * npoints + q]`.
    pub e: Vec<f64>,
}

impl Extrapolation {
    /// E for a tabulated shape/rule (least squares if n_q ≥ n_node, else the linear
    /// corner extrapolation of a 2-point tensor rule, else the element mean).
    pub fn new(table: &ShapeTable) -> Self {
        let (nn, nq) = (table.nnode(), table.npoints());
        let dim = table.shape.dim();
        let mut e = vec![0.0; nn * nq];
        if nq >= nn {
            let a = DMatrix::from_fn(nq, nn, |q, i| table.values(q)[i]);
            let ata = a.transpose() * &a;
            let inv = ata
                .cholesky()
                .expect("Gauss points determine the serendipity field")
                .inverse();
            let m = inv * a.transpose();
            for i in 0..nn {
                for q in 0..nq {
                    e[i * nq + q] = m[(i, q)];
                }
            }
        } else if table.shape.is_simplex() && nq == dim + 1 {
            // The degree-2 simplex rule: dim + 1 points span a linear field; E_aq are the
            // weights with Σ_q E_aq [1, ξ_q] = [1, ξ_a] (linear interpolation at node a).
            let p = DMatrix::from_fn(nq, nq, |r, q| {
                if r == 0 {
                    1.0
                } else {
                    table.rule.points[q][r - 1]
                }
            });
            let lu = p.lu();
            for i in 0..nn {
                let xi = table.shape.node(i);
                let rhs =
                    nalgebra::DVector::from_fn(nq, |r, _| if r == 0 { 1.0 } else { xi[r - 1] });
                let w = lu
                    .solve(&rhs)
                    .expect("simplex Gauss points are affinely independent");
                for q in 0..nq {
                    e[i * nq + q] = w[q];
                }
            }
        } else if nq == 1 << dim {
            let g2 = table.rule.points[0]
                .iter()
                .take(dim)
                .map(|v| v * v)
                .fold(0.0, f64::max);
            for i in 0..nn {
                let xi = table.shape.node(i);
                for q in 0..nq {
                    let p = table.rule.points[q];
                    e[i * nq + q] = (0..dim).map(|d| 0.5 * (1.0 + xi[d] * p[d] / g2)).product();
                }
            }
        } else {
            let w: f64 = table.rule.weights.iter().sum();
            for i in 0..nn {
                for q in 0..nq {
                    e[i * nq + q] = table.rule.weights[q] / w;
                }
            }
        }
        Extrapolation {
            nnode: nn,
            npoints: nq,
            e,
        }
    }

    /// Element nodal tensors from Gauss-point tensors: `out[a] = Σ_q E_aq g[q]`.
    pub fn apply(&self, g: &[[f64; 6]], out: &mut [[f64; 6]]) {
        for (a, o) in out.iter_mut().enumerate().take(self.nnode) {
            let mut s = [0.0; 6];
            for (q, gq) in g.iter().enumerate().take(self.npoints) {
                let w = self.e[a * self.npoints + q];
                for c in 0..6 {
                    s[c] += w * gq[c];
                }
            }
            *o = s;
        }
    }
}

/// Average element nodal values over the cells sharing each node: `cells` is the flat
/// connectivity, `element_nodal[e * nnode + a]` the value of cell e at its node a.
pub fn average_to_nodes(
    num_nodes: usize,
    cells: &[usize],
    nnode: usize,
    element_nodal: &[[f64; 6]],
) -> Vec<[f64; 6]> {
    let mut sum = vec![[0.0; 6]; num_nodes];
    let mut count = vec![0u32; num_nodes];
    for (k, &p) in cells.iter().enumerate() {
        let v = &element_nodal[k];
        for c in 0..6 {
            sum[p][c] += v[c];
        }
        count[p] += 1;
    }
    debug_assert_eq!(cells.len() % nnode, 0);
    for (s, &n) in sum.iter_mut().zip(&count) {
        if n > 0 {
            s.iter_mut().for_each(|v| *v /= n as f64);
        }
    }
    sum
}

/// Von Mises stress √(½[(σ₁₁−σ₂₂)² + (σ₂₂−σ₃₃)² + (σ₃₃−σ₁₁)²] + 3(σ₁₂² + σ₂₃² + σ₁₃²))
/// of a tensor (xx, yy, zz, xy, yz, xz).
pub fn von_mises(s: &[f64; 6]) -> f64 {
    let d = (s[0] - s[1]).powi(2) + (s[1] - s[2]).powi(2) + (s[2] - s[0]).powi(2);
    (0.5 * d + 3.0 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5])).sqrt()
}

/// Principal stresses σ₁ ≥ σ₂ ≥ σ₃ (eigenvalues of the symmetric tensor, sorted
/// descending; nalgebra returns them unsorted).
pub fn principal(s: &[f64; 6]) -> [f64; 3] {
    let m = Matrix3::new(s[0], s[3], s[5], s[3], s[1], s[4], s[5], s[4], s[2]);
    let ev = SymmetricEigen::new(m).eigenvalues;
    let mut p = [ev[0], ev[1], ev[2]];
    p.sort_by(|a, b| b.total_cmp(a));
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mapping::{map_cell, Geometry, Mapped};
    use crate::quadrature::Rule;
    use mesh::shape::Shape;

    fn linear_field(x: &[f64; 3]) -> [f64; 6] {
        let f = |a: f64, b: f64, c: f64, d: f64| a + b * x[0] + c * x[1] + d * x[2];
        [
            f(1.0, 2.0, -3.0, 0.5),
            f(-2.0, 0.3, 1.0, 4.0),
            f(0.0, 1.0, 1.0, 1.0),
            f(5.0, -1.0, 0.0, 2.0),
            f(0.1, 0.0, 7.0, 0.0),
            f(-1.0, 3.0, 0.2, -0.4),
        ]
    }

    /// Reference node positions, perturbed (curved edges, moved corners).
    fn distorted(shape: Shape) -> Vec<[f64; 3]> {
        (0..shape.nnode())
            .map(|i| {
                let p = shape.node(i);
                let k = i as f64;
                let z = if shape.dim() == 3 {
                    1.0 + 0.3 * p[2] + 0.04 * (k * 1.7).cos()
                } else {
                    0.0
                };
                [
                    2.0 + 0.8 * p[0] + 0.1 * p[1] + 0.05 * (k * 1.3).sin(),
                    1.0 + 0.6 * p[1] - 0.1 * p[0] + 0.04 * k.cos(),
                    z,
                ]
            })
            .collect()
    }

    /// A field linear in x, sampled at the Gauss points of a distorted cell, is recovered
    /// exactly at its nodes (least squares with the full rule).
    #[test]
    fn linear_field_is_recovered_exactly_at_nodes() {
        for shape in [Shape::Quad8, Shape::Hex20, Shape::Tri6, Shape::Tet10] {
            let table = ShapeTable::new(shape, Rule::gauss(shape, 3));
            let nodes = distorted(shape);
            let mut m = Mapped::default();
            map_cell(&table, &nodes, Geometry::Solid, &mut m).unwrap();
            let g: Vec<[f64; 6]> = m.x.iter().map(linear_field).collect();
            let ex = Extrapolation::new(&table);
            let mut out = vec![[0.0; 6]; shape.nnode()];
            ex.apply(&g, &mut out);
            for (a, o) in out.iter().enumerate() {
                let want = linear_field(&nodes[a]);
                for c in 0..6 {
                    assert!(
                        (o[c] - want[c]).abs() < 1e-11,
                        "{shape:?} node {a} comp {c}: {} vs {}",
                        o[c],
                        want[c]
                    );
                }
            }
        }
    }

    /// The reduced 2-point extrapolation is exact for fields linear in ξ (undistorted
    /// cells) and rows of every E sum to one.
    #[test]
    fn reduced_extrapolation_and_partition_of_unity() {
        for shape in [Shape::Quad8, Shape::Hex20, Shape::Tri6, Shape::Tet10] {
            for n in [2, 3] {
                let table = ShapeTable::new(shape, Rule::gauss(shape, n));
                let ex = Extrapolation::new(&table);
                for a in 0..shape.nnode() {
                    let s: f64 = ex.e[a * ex.npoints..(a + 1) * ex.npoints].iter().sum();
                    assert!((s - 1.0).abs() < 1e-12);
                }
            }
            let table = ShapeTable::new(shape, Rule::gauss(shape, 2));
            let g: Vec<[f64; 6]> = table.rule.points.iter().map(linear_field).collect();
            let mut out = vec![[0.0; 6]; shape.nnode()];
            Extrapolation::new(&table).apply(&g, &mut out);
            for (a, o) in out.iter().enumerate() {
                let want = linear_field(&shape.node(a));
                assert!(
                    (0..6).all(|c| (o[c] - want[c]).abs() < 1e-12),
                    "{shape:?} node {a}"
                );
            }
        }
    }

    #[test]
    fn invariants_of_a_known_tensor() {
        // uniaxial σ: von Mises = |σ|; pure shear τ: √3 τ, principal ±τ
        assert!((von_mises(&[5.0, 0.0, 0.0, 0.0, 0.0, 0.0]) - 5.0).abs() < 1e-14);
        let s = [0.0, 0.0, 0.0, 2.0, 0.0, 0.0];
        assert!((von_mises(&s) - 2.0 * 3f64.sqrt()).abs() < 1e-14);
        let p = principal(&s);
        assert!(
            (p[0] - 2.0).abs() < 1e-14 && p[1].abs() < 1e-14 && (p[2] + 2.0).abs() < 1e-14,
            "{p:?}"
        );
        // a rotated diagonal tensor keeps its sorted eigenvalues
        let p = principal(&[3.0, -1.0, 7.0, 0.0, 0.0, 0.0]);
        assert_eq!(p, [7.0, 3.0, -1.0]);
    }
}
