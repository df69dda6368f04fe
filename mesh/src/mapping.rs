//! Isoparametric mapping x(ξ) = Σ_i N_i(ξ) x_i of reference cells and faces, and the
//! geometric measure of the analysis (planar with a thickness, axisymmetric, solid).
//!
//! This is the one element-geometry layer of brakefe: the solver's assembly, the mesh
//! quality metrics ([`crate::quality`]) and point location ([`crate::locate`]) all build
//! the Jacobian, its determinant and inverse here, on the reference shapes of
//! [`crate::shape`] and the Gauss rules of [`crate::quadrature`].
//!
//! Glossary: `J = ∂x/∂ξ` (dim × dim for cells), `det J` its determinant, `B_i = ∇N_i`
//! the physical gradient `J⁻ᵀ ∂N_i/∂ξ`, `dΩ = w_q · det J · g(x)` the weighted measure at
//! quadrature point q, where `g` is the geometry factor: the thickness t for planar 2D,
//! `2π r` (r = x₀) for axisymmetric 2D, 1 in 3D. Faces use `dΓ = w_q · |∂x/∂ξ| · g(x)`
//! (Line3 in 2D) or `w_q · |∂x/∂ξ × ∂x/∂η|` (Quad8 face in 3D).

// Index loops mirror the index notation of the formulas (J_ab = Σ_i x_ia ∂N_i/∂ξ_b …).
#![allow(clippy::needless_range_loop)]

use crate::quadrature::Rule;
use crate::shape::Shape;
use std::f64::consts::PI;

/// How a 2D section stands for a body; 3D meshes are always `Solid`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Geometry {
    /// A slab of the given thickness (m) normal to the plane.
    Planar { thickness: f64 },
    /// A body of revolution about the axis r = 0; coordinate 0 is the radius.
    Axisymmetric,
    /// A 3D body.
    Solid,
}

impl Geometry {
    /// The factor g(x) multiplying the reference measure.
    #[inline]
    pub fn factor(self, x: &[f64; 3]) -> f64 {
        match self {
            Geometry::Planar { thickness } => thickness,
            Geometry::Axisymmetric => 2.0 * PI * x[0],
            Geometry::Solid => 1.0,
        }
    }
}

/// Physical position `x(ξ) = Σ_i N_i(ξ) x_i` from the shape values `n` at ξ.
#[inline]
pub fn position(nodes: &[[f64; 3]], n: &[f64]) -> [f64; 3] {
    let mut x = [0.0; 3];
    for (p, ni) in nodes.iter().zip(n) {
        for a in 0..3 {
            x[a] += ni * p[a];
        }
    }
    x
}

/// The Jacobian `J_ab = ∂x_a/∂ξ_b = Σ_i x_ia ∂N_i/∂ξ_b` of a cell at one reference point
/// (a, b < `dim`; the other entries are 0). Cells have `dim` 2 (Quad8, coordinates 0
/// and 1) or 3 (Hex20).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jacobian {
    pub dim: usize,
    /// `j[a][b] = ∂x_a/∂ξ_b`.
    pub j: [[f64; 3]; 3],
}

impl Jacobian {
    /// J from the node coordinates and the reference gradients `dn[i] = ∂N_i/∂ξ` at ξ.
    #[inline]
    pub fn new(dim: usize, nodes: &[[f64; 3]], dn: &[[f64; 3]]) -> Self {
        let mut j = [[0.0; 3]; 3];
        for (p, d) in nodes.iter().zip(dn) {
            for a in 0..dim {
                for b in 0..dim {
                    j[a][b] += p[a] * d[b];
                }
            }
        }
        Jacobian { dim, j }
    }

    /// det J.
    #[inline]
    pub fn det(&self) -> f64 {
        let j = &self.j;
        if self.dim == 2 {
            j[0][0] * j[1][1] - j[0][1] * j[1][0]
        } else {
            det3(j)
        }
    }

    /// det J and J⁻¹ (`inv[a][b] = ∂ξ_a/∂x_b`; zero rows and columns beyond `dim`).
    #[inline]
    pub fn det_inverse(&self) -> (f64, [[f64; 3]; 3]) {
        let j = &self.j;
        if self.dim == 2 {
            let det = self.det();
            let inv = [
                [j[1][1] / det, -j[0][1] / det, 0.0],
                [-j[1][0] / det, j[0][0] / det, 0.0],
                [0.0, 0.0, 0.0],
            ];
            (det, inv)
        } else {
            invert3(j)
        }
    }

    /// The solution d of `J d = r` (Cramer's rule in 2D, the cofactor inverse in 3D): the
    /// Newton step of the inverse mapping.
    #[inline]
    pub fn solve(&self, r: [f64; 3]) -> [f64; 3] {
        let j = &self.j;
        if self.dim == 2 {
            let det = self.det();
            [
                (j[1][1] * r[0] - j[0][1] * r[1]) / det,
                (-j[1][0] * r[0] + j[0][0] * r[1]) / det,
                0.0,
            ]
        } else {
            let (_, inv) = invert3(j);
            let mut d = [0.0; 3];
            for a in 0..3 {
                d[a] = inv[a][0] * r[0] + inv[a][1] * r[1] + inv[a][2] * r[2];
            }
            d
        }
    }
}

/// The tangents `t_k = ∂x/∂ξ_k = Σ_i ∂N_i/∂ξ_k x_i` (k = 0, 1) of a face at one point.
#[inline]
pub fn face_tangents(nodes: &[[f64; 3]], dn: &[[f64; 3]]) -> ([f64; 3], [f64; 3]) {
    let mut t1 = [0.0; 3];
    let mut t2 = [0.0; 3];
    for (p, d) in nodes.iter().zip(dn) {
        for a in 0..3 {
            t1[a] += d[0] * p[a];
            t2[a] += d[1] * p[a];
        }
    }
    (t1, t2)
}

/// The length element `|t₁|` of a Line3 face (`dim` 1) or the area element `|t₁ × t₂|`
/// of a Quad8 face (`dim` 2).
#[inline]
pub fn face_jacobian(dim: usize, t1: &[f64; 3], t2: &[f64; 3]) -> f64 {
    if dim == 1 {
        norm(t1)
    } else {
        norm(&cross(t1, t2))
    }
}

/// Shape values and reference gradients tabulated at the points of a rule.
#[derive(Clone, Debug)]
pub struct ShapeTable {
    pub shape: Shape,
    pub rule: Rule,
    /// `n[q * nnode + i] = N_i(ξ_q)`.
    pub n: Vec<f64>,
    /// `dn[q * nnode + i] = ∂N_i/∂ξ (ξ_q)`.
    pub dn: Vec<[f64; 3]>,
}

impl ShapeTable {
    /// Tabulate `shape` at the points of `rule`.
    pub fn new(shape: Shape, rule: Rule) -> Self {
        let nn = shape.nnode();
        let mut n = vec![0.0; rule.len() * nn];
        let mut dn = vec![[0.0; 3]; rule.len() * nn];
        for (q, p) in rule.points.iter().enumerate() {
            shape.values(*p, &mut n[q * nn..(q + 1) * nn]);
            shape.gradients(*p, &mut dn[q * nn..(q + 1) * nn]);
        }
        ShapeTable { shape, rule, n, dn }
    }
    /// Nodes of the shape.
    pub fn nnode(&self) -> usize {
        self.shape.nnode()
    }
    /// Points of the rule.
    pub fn npoints(&self) -> usize {
        self.rule.len()
    }
    /// Shape values at point q.
    pub fn values(&self, q: usize) -> &[f64] {
        let nn = self.nnode();
        &self.n[q * nn..(q + 1) * nn]
    }
    /// Reference gradients at point q.
    pub fn gradients(&self, q: usize) -> &[[f64; 3]] {
        let nn = self.nnode();
        &self.dn[q * nn..(q + 1) * nn]
    }
}

/// Mapped quantities of one cell or face at every quadrature point (reused scratch).
#[derive(Clone, Debug, Default)]
pub struct Mapped {
    /// Physical gradients, `grad[q * nnode + i] = ∇N_i(x_q)` (cells only).
    pub grad: Vec<[f64; 3]>,
    /// Physical position of each point.
    pub x: Vec<[f64; 3]>,
    /// Weighted measure dΩ or dΓ of each point, geometry factor included.
    pub dmeasure: Vec<f64>,
    /// det J (cells) or the surface/line Jacobian (faces), without weight or factor.
    pub det: Vec<f64>,
}

impl Mapped {
    fn reset(&mut self, npts: usize, nnode: usize, cell: bool) {
        self.x.clear();
        self.x.resize(npts, [0.0; 3]);
        self.dmeasure.clear();
        self.dmeasure.resize(npts, 0.0);
        self.det.clear();
        self.det.resize(npts, 0.0);
        self.grad.clear();
        if cell {
            self.grad.resize(npts * nnode, [0.0; 3]);
        }
    }
}

/// Map a cell (Quad8 in the plane of coordinates 0, 1, or Hex20) at the table's points:
/// x_q, det J_q, `∇N_i = J⁻ᵀ ∂N_i/∂ξ` and `dΩ_q = w_q · det J_q · g(x_q)`.
/// Returns `Err(min det J)` if the cell is inverted or degenerate at a point
/// (det J ≤ 1e-14 · scale^dim, with `scale` the node bounding-box size).
pub fn map_cell(
    table: &ShapeTable,
    nodes: &[[f64; 3]],
    geometry: Geometry,
    out: &mut Mapped,
) -> Result<(), f64> {
    let nn = table.nnode();
    let dim = table.shape.dim();
    let np = table.npoints();
    out.reset(np, nn, true);
    let scale = bounding_size(nodes);
    let tol = 1e-14 * scale.powi(dim as i32);
    let mut min_det = f64::INFINITY;
    for q in 0..np {
        let dq = table.gradients(q);
        let x = position(nodes, table.values(q));
        let (det, inv) = Jacobian::new(dim, nodes, dq).det_inverse();
        min_det = min_det.min(det);
        if det.is_nan() || det <= tol {
            return Err(min_det);
        }
        // ∇N_i = J⁻ᵀ ∂N_i/∂ξ, i.e. (∇N_i)_a = Σ_b inv[b][a] ∂N_i/∂ξ_b
        for i in 0..nn {
            let mut g = [0.0; 3];
            for a in 0..dim {
                for b in 0..dim {
                    g[a] += inv[b][a] * dq[i][b];
                }
            }
            out.grad[q * nn + i] = g;
        }
        out.x[q] = x;
        out.det[q] = det;
        out.dmeasure[q] = table.rule.weights[q] * det * geometry.factor(&x);
    }
    Ok(())
}

/// Map a boundary face (Line3 in 2D, Quad8 in 3D) at the table's points: x_q, the
/// length/area element j_q and `dΓ_q = w_q · j_q · g(x_q)`. Returns `Err(min jacobian)`
/// for a degenerate face.
pub fn map_face(
    table: &ShapeTable,
    nodes: &[[f64; 3]],
    geometry: Geometry,
    out: &mut Mapped,
) -> Result<(), f64> {
    let nn = table.nnode();
    let np = table.npoints();
    out.reset(np, nn, false);
    let scale = bounding_size(nodes);
    let tol = 1e-14 * scale.powi(table.shape.dim() as i32);
    let mut min_j = f64::INFINITY;
    for q in 0..np {
        let x = position(nodes, table.values(q));
        let (t1, t2) = face_tangents(nodes, table.gradients(q));
        let jac = face_jacobian(table.shape.dim(), &t1, &t2);
        min_j = min_j.min(jac);
        if jac.is_nan() || jac <= tol {
            return Err(min_j);
        }
        out.x[q] = x;
        out.det[q] = jac;
        out.dmeasure[q] = table.rule.weights[q] * jac * geometry.factor(&x);
    }
    Ok(())
}

/// The largest extent of the nodes' bounding box over the three coordinates.
fn bounding_size(nodes: &[[f64; 3]]) -> f64 {
    let mut s: f64 = 0.0;
    for a in 0..3 {
        let lo = nodes.iter().map(|p| p[a]).fold(f64::INFINITY, f64::min);
        let hi = nodes.iter().map(|p| p[a]).fold(f64::NEG_INFINITY, f64::max);
        s = s.max(hi - lo);
    }
    s
}

#[inline]
fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline]
fn norm(a: &[f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// First-row cofactors `c0b` of a 3×3 matrix.
#[inline]
fn cofactors0(m: &[[f64; 3]; 3]) -> [f64; 3] {
    [
        m[1][1] * m[2][2] - m[1][2] * m[2][1],
        m[1][2] * m[2][0] - m[1][0] * m[2][2],
        m[1][0] * m[2][1] - m[1][1] * m[2][0],
    ]
}

/// Determinant of a 3×3 matrix, expanded along the first row.
#[inline]
pub fn det3(m: &[[f64; 3]; 3]) -> f64 {
    let [c00, c01, c02] = cofactors0(m);
    m[0][0] * c00 + m[0][1] * c01 + m[0][2] * c02
}

/// Determinant and inverse of a 3×3 matrix (cofactors).
pub fn invert3(m: &[[f64; 3]; 3]) -> (f64, [[f64; 3]; 3]) {
    let [c00, c01, c02] = cofactors0(m);
    let det = m[0][0] * c00 + m[0][1] * c01 + m[0][2] * c02;
    let d = 1.0 / det;
    let inv = [
        [
            c00 * d,
            (m[0][2] * m[2][1] - m[0][1] * m[2][2]) * d,
            (m[0][1] * m[1][2] - m[0][2] * m[1][1]) * d,
        ],
        [
            c01 * d,
            (m[0][0] * m[2][2] - m[0][2] * m[2][0]) * d,
            (m[0][2] * m[1][0] - m[0][0] * m[1][2]) * d,
        ],
        [
            c02 * d,
            (m[0][1] * m[2][0] - m[0][0] * m[2][1]) * d,
            (m[0][0] * m[1][1] - m[0][1] * m[1][0]) * d,
        ],
    ];
    (det, inv)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn invert3_is_an_inverse() {
        let m = [[2.0, 0.3, -0.1], [0.2, 1.5, 0.4], [-0.3, 0.1, 3.0]];
        let (det, inv) = invert3(&m);
        assert!(det > 0.0);
        for i in 0..3 {
            for j in 0..3 {
                let p: f64 = (0..3).map(|k| m[i][k] * inv[k][j]).sum();
                assert!((p - if i == j { 1.0 } else { 0.0 }).abs() < 1e-14);
            }
        }
    }

    /// A curved Quad8 (mid-side node pushed out) maps its area correctly to the exact
    /// integral of the parabolic boundary, and axisymmetric measure gives 2π r̄ A.
    #[test]
    fn curved_quad_area_and_axisymmetric_volume() {
        let table = ShapeTable::new(Shape::Quad8, Rule::gauss(Shape::Quad8, 3));
        let bump = 0.1;
        let nodes = [
            [1.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [2.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
            [1.5, -bump, 0.0],
            [2.0, 0.5, 0.0],
            [1.5, 1.0, 0.0],
            [1.0, 0.5, 0.0],
        ];
        let mut m = Mapped::default();
        map_cell(&table, &nodes, Geometry::Planar { thickness: 1.0 }, &mut m).unwrap();
        let area: f64 = m.dmeasure.iter().sum();
        // bottom edge is the parabola y = −bump·(1 − s²), s ∈ [−1, 1] over a unit length: extra area 2/3·bump
        assert!((area - (1.0 + 2.0 / 3.0 * bump)).abs() < 1e-13, "{area}");
        let square = [
            [1.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [2.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
            [1.5, 0.0, 0.0],
            [2.0, 0.5, 0.0],
            [1.5, 1.0, 0.0],
            [1.0, 0.5, 0.0],
        ];
        map_cell(&table, &square, Geometry::Axisymmetric, &mut m).unwrap();
        let vol: f64 = m.dmeasure.iter().sum();
        assert!((vol - 2.0 * PI * 1.5).abs() < 1e-12);
    }

    #[test]
    fn inverted_cell_is_rejected() {
        let table = ShapeTable::new(Shape::Quad8, Rule::gauss(Shape::Quad8, 3));
        // clockwise numbering → negative det J everywhere
        let nodes = [
            [0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 0.5, 0.0],
            [0.5, 1.0, 0.0],
            [1.0, 0.5, 0.0],
            [0.5, 0.0, 0.0],
        ];
        let mut m = Mapped::default();
        let e = map_cell(&table, &nodes, Geometry::Solid, &mut m).unwrap_err();
        assert!(e < 0.0);
    }
}
