//! Reference elements: node coordinates in the reference cell, shape functions N_i(ξ)
//! and their reference gradients ∂N_i/∂ξ_j, for the quadratic serendipity family
//! (Line3, Quad8, Hex20) and the quadratic simplices (Tri6, Tet10).
//!
//! Glossary: ξ, η, ζ are the reference coordinates, in [−1, 1] for the line, square and
//! cube, and ξ, η, ζ ≥ 0 with ξ + η (+ ζ) ≤ 1 for the unit triangle and tetrahedron;
//! `nnode` the node count. On simplices the barycentric coordinates are
//! L₀ = 1 − ξ − η (− ζ), L₁ = ξ, L₂ = η (, L₃ = ζ); the complete quadratic Lagrange
//! functions are N_c = L_c (2 L_c − 1) at corner c and N_m = 4 L_a L_b at the mid-side
//! node m of edge (a, b). Node order is the one documented on [`crate::CellKind`]
//! (VTK order).
//!
//! The geometry mapping x(ξ) = Σ N_i(ξ) x_i built on these shapes is
//! [`crate::mapping`]; this module only knows the reference cell.

/// A reference shape: `Line3`, `Quad8`, `Hex20`, `Tri6` or `Tet10`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Shape {
    Line3,
    Quad8,
    Hex20,
    Tri6,
    Tet10,
}

/// Reference coordinates of the Line3 nodes: ends, then middle.
pub const LINE3_NODES: [[f64; 1]; 3] = [[-1.0], [1.0], [0.0]];

/// Reference coordinates of the Quad8 nodes.
pub const QUAD8_NODES: [[f64; 2]; 8] = [
    [-1.0, -1.0],
    [1.0, -1.0],
    [1.0, 1.0],
    [-1.0, 1.0],
    [0.0, -1.0],
    [1.0, 0.0],
    [0.0, 1.0],
    [-1.0, 0.0],
];

/// Local node ids of the four Quad8 edges as Line3 (end, end, middle), counter-clockwise.
pub const QUAD8_EDGES: [[usize; 3]; 4] = [[0, 1, 4], [1, 2, 5], [2, 3, 6], [3, 0, 7]];

/// Local node ids of the twelve Hex20 edges as (end, end, middle): the bottom edges, the
/// top edges, then the vertical ones (the mid-side nodes 8..19 in order).
pub const HEX20_EDGES: [[usize; 3]; 12] = [
    [0, 1, 8],
    [1, 2, 9],
    [2, 3, 10],
    [3, 0, 11],
    [4, 5, 12],
    [5, 6, 13],
    [6, 7, 14],
    [7, 4, 15],
    [0, 4, 16],
    [1, 5, 17],
    [2, 6, 18],
    [3, 7, 19],
];

/// Reference coordinates of the Hex20 nodes.
pub const HEX20_NODES: [[f64; 3]; 20] = [
    [-1.0, -1.0, -1.0],
    [1.0, -1.0, -1.0],
    [1.0, 1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
    [1.0, -1.0, 1.0],
    [1.0, 1.0, 1.0],
    [-1.0, 1.0, 1.0],
    [0.0, -1.0, -1.0],
    [1.0, 0.0, -1.0],
    [0.0, 1.0, -1.0],
    [-1.0, 0.0, -1.0],
    [0.0, -1.0, 1.0],
    [1.0, 0.0, 1.0],
    [0.0, 1.0, 1.0],
    [-1.0, 0.0, 1.0],
    [-1.0, -1.0, 0.0],
    [1.0, -1.0, 0.0],
    [1.0, 1.0, 0.0],
    [-1.0, 1.0, 0.0],
];

/// Local node ids of the six Hex20 faces as Quad8 (4 corners, then 4 mid-sides), each
/// ordered so that the right-hand normal points out of the cell.
/// Order: ζ = −1, ζ = +1, η = −1, ξ = +1, η = +1, ξ = −1.
pub const HEX20_FACES: [[usize; 8]; 6] = [
    [0, 3, 2, 1, 11, 10, 9, 8],
    [4, 5, 6, 7, 12, 13, 14, 15],
    [0, 1, 5, 4, 8, 17, 12, 16],
    [1, 2, 6, 5, 9, 18, 13, 17],
    [2, 3, 7, 6, 10, 19, 14, 18],
    [3, 0, 4, 7, 11, 16, 15, 19],
];

impl Shape {
    pub const fn nnode(self) -> usize {
        match self {
            Shape::Line3 => 3,
            Shape::Quad8 => 8,
            Shape::Hex20 => 20,
            Shape::Tri6 => 6,
            Shape::Tet10 => 10,
        }
    }

    /// Reference dimension (1, 2 or 3).
    pub const fn dim(self) -> usize {
        match self {
            Shape::Line3 => 1,
            Shape::Quad8 | Shape::Tri6 => 2,
            Shape::Hex20 | Shape::Tet10 => 3,
        }
    }

    /// True for the unit triangle and tetrahedron.
    pub const fn is_simplex(self) -> bool {
        matches!(self, Shape::Tri6 | Shape::Tet10)
    }

    /// The centroid of the reference cell (ξ = 0 for [−1, 1]^dim, L_c = 1/(dim+1) on
    /// simplices): the start of the inverse-map Newton iteration.
    pub fn centre(self) -> [f64; 3] {
        match self {
            Shape::Tri6 => [1.0 / 3.0, 1.0 / 3.0, 0.0],
            Shape::Tet10 => [0.25; 3],
            _ => [0.0; 3],
        }
    }

    /// How far ξ lies outside the reference cell: `max_a max(|ξ_a| − 1, 0)` for
    /// [−1, 1]^dim, `max(−ξ_a, Σ_a ξ_a − 1, 0)` for a simplex.
    pub fn distance_outside(self, xi: &[f64; 3]) -> f64 {
        let d = self.dim();
        if self.is_simplex() {
            let sum: f64 = xi[..d].iter().sum();
            xi[..d]
                .iter()
                .map(|v| -v)
                .fold(sum - 1.0, f64::max)
                .max(0.0)
        } else {
            xi[..d]
                .iter()
                .map(|v| (v.abs() - 1.0).max(0.0))
                .fold(0.0, f64::max)
        }
    }

    /// Reference coordinates of node `i` (unused components are 0).
    pub fn node(self, i: usize) -> [f64; 3] {
        match self {
            Shape::Line3 => [LINE3_NODES[i][0], 0.0, 0.0],
            Shape::Quad8 => [QUAD8_NODES[i][0], QUAD8_NODES[i][1], 0.0],
            Shape::Hex20 => HEX20_NODES[i],
            Shape::Tri6 => [TRI6_NODES[i][0], TRI6_NODES[i][1], 0.0],
            Shape::Tet10 => TET10_NODES[i],
        }
    }

    /// Shape values `n[i] = N_i(ξ)`; `n.len() >= nnode`.
    pub fn values(self, xi: [f64; 3], n: &mut [f64]) {
        match self {
            Shape::Tri6 => simplex_values(&barycentric(2, xi).0[..3], &TRI6_EDGES, n),
            Shape::Tet10 => simplex_values(&barycentric(3, xi).0, &TET10_EDGES, n),
            Shape::Line3 => {
                let s = xi[0];
                n[0] = 0.5 * s * (s - 1.0);
                n[1] = 0.5 * s * (s + 1.0);
                n[2] = 1.0 - s * s;
            }
            Shape::Quad8 => {
                let (s, t) = (xi[0], xi[1]);
                for (i, p) in QUAD8_NODES.iter().enumerate() {
                    let (si, ti) = (p[0], p[1]);
                    n[i] = if si == 0.0 {
                        0.5 * (1.0 - s * s) * (1.0 + t * ti)
                    } else if ti == 0.0 {
                        0.5 * (1.0 + s * si) * (1.0 - t * t)
                    } else {
                        0.25 * (1.0 + s * si) * (1.0 + t * ti) * (s * si + t * ti - 1.0)
                    };
                }
            }
            Shape::Hex20 => {
                let (s, t, u) = (xi[0], xi[1], xi[2]);
                for (i, p) in HEX20_NODES.iter().enumerate() {
                    let (si, ti, ui) = (p[0], p[1], p[2]);
                    let (a, b, c) = (1.0 + s * si, 1.0 + t * ti, 1.0 + u * ui);
                    n[i] = if si == 0.0 {
                        0.25 * (1.0 - s * s) * b * c
                    } else if ti == 0.0 {
                        0.25 * a * (1.0 - t * t) * c
                    } else if ui == 0.0 {
                        0.25 * a * b * (1.0 - u * u)
                    } else {
                        0.125 * a * b * c * (s * si + t * ti + u * ui - 2.0)
                    };
                }
            }
        }
    }

    /// Reference gradients `dn[i][j] = ∂N_i/∂ξ_j`; components beyond `dim` are left 0.
    pub fn gradients(self, xi: [f64; 3], dn: &mut [[f64; 3]]) {
        match self {
            Shape::Tri6 => simplex_gradients(2, xi, &TRI6_EDGES, dn),
            Shape::Tet10 => simplex_gradients(3, xi, &TET10_EDGES, dn),
            Shape::Line3 => {
                let s = xi[0];
                dn[0] = [s - 0.5, 0.0, 0.0];
                dn[1] = [s + 0.5, 0.0, 0.0];
                dn[2] = [-2.0 * s, 0.0, 0.0];
            }
            Shape::Quad8 => {
                let (s, t) = (xi[0], xi[1]);
                for (i, p) in QUAD8_NODES.iter().enumerate() {
                    let (si, ti) = (p[0], p[1]);
                    dn[i] = if si == 0.0 {
                        [-s * (1.0 + t * ti), 0.5 * (1.0 - s * s) * ti, 0.0]
                    } else if ti == 0.0 {
                        [0.5 * si * (1.0 - t * t), -t * (1.0 + s * si), 0.0]
                    } else {
                        [
                            0.25 * si * (1.0 + t * ti) * (2.0 * s * si + t * ti),
                            0.25 * ti * (1.0 + s * si) * (s * si + 2.0 * t * ti),
                            0.0,
                        ]
                    };
                }
            }
            Shape::Hex20 => {
                let (s, t, u) = (xi[0], xi[1], xi[2]);
                for (i, p) in HEX20_NODES.iter().enumerate() {
                    let (si, ti, ui) = (p[0], p[1], p[2]);
                    let (a, b, c) = (1.0 + s * si, 1.0 + t * ti, 1.0 + u * ui);
                    dn[i] = if si == 0.0 {
                        [
                            -0.5 * s * b * c,
                            0.25 * (1.0 - s * s) * ti * c,
                            0.25 * (1.0 - s * s) * b * ui,
                        ]
                    } else if ti == 0.0 {
                        [
                            0.25 * si * (1.0 - t * t) * c,
                            -0.5 * t * a * c,
                            0.25 * a * (1.0 - t * t) * ui,
                        ]
                    } else if ui == 0.0 {
                        [
                            0.25 * si * b * (1.0 - u * u),
                            0.25 * a * ti * (1.0 - u * u),
                            -0.5 * u * a * b,
                        ]
                    } else {
                        let g = s * si + t * ti + u * ui - 2.0;
                        [
                            0.125 * si * b * c * (g + a),
                            0.125 * ti * a * c * (g + b),
                            0.125 * ui * a * b * (g + c),
                        ]
                    };
                }
            }
        }
    }
}

/// Reference coordinates of the Tri6 nodes on the unit triangle: corners (0, 0), (1, 0),
/// (0, 1), then the mid-sides of edges 0–1, 1–2, 2–0.
pub const TRI6_NODES: [[f64; 2]; 6] = [
    [0.0, 0.0],
    [1.0, 0.0],
    [0.0, 1.0],
    [0.5, 0.0],
    [0.5, 0.5],
    [0.0, 0.5],
];

/// Local node ids of the three Tri6 edges as Line3 (end, end, middle), counter-clockwise;
/// also the corner pair of each mid-side node 3, 4, 5.
pub const TRI6_EDGES: [[usize; 3]; 3] = [[0, 1, 3], [1, 2, 4], [2, 0, 5]];

/// Reference coordinates of the Tet10 nodes on the unit tetrahedron: corners (0, 0, 0),
/// (1, 0, 0), (0, 1, 0), (0, 0, 1), then the mid-sides of edges 0–1, 1–2, 2–0, 0–3, 1–3,
/// 2–3 (the VTK order).
pub const TET10_NODES: [[f64; 3]; 10] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
    [0.5, 0.0, 0.0],
    [0.5, 0.5, 0.0],
    [0.0, 0.5, 0.0],
    [0.0, 0.0, 0.5],
    [0.5, 0.0, 0.5],
    [0.0, 0.5, 0.5],
];

/// The six Tet10 edges as (end, end, middle).
pub const TET10_EDGES: [[usize; 3]; 6] = [
    [0, 1, 4],
    [1, 2, 5],
    [2, 0, 6],
    [0, 3, 7],
    [1, 3, 8],
    [2, 3, 9],
];

/// Local node ids of the four Tet10 faces as Tri6 (3 corners, then the mid-sides of
/// edges 0–1, 1–2, 2–0 of the face), each ordered so that the right-hand normal points
/// out of the cell. Order: ζ = 0, η = 0, the slanted face ξ + η + ζ = 1, ξ = 0.
pub const TET10_FACES: [[usize; 6]; 4] = [
    [0, 2, 1, 6, 5, 4],
    [0, 1, 3, 4, 8, 7],
    [1, 2, 3, 5, 9, 8],
    [0, 3, 2, 7, 9, 6],
];

/// Barycentric coordinates L_c(ξ) of a simplex of dimension `dim` (L₀ = 1 − Σ ξ_a,
/// L_{a+1} = ξ_a) and their constant reference gradients ∂L_c/∂ξ.
fn barycentric(dim: usize, xi: [f64; 3]) -> ([f64; 4], [[f64; 3]; 4]) {
    let mut l = [0.0; 4];
    let mut dl = [[0.0; 3]; 4];
    l[0] = 1.0 - xi[..dim].iter().sum::<f64>();
    for a in 0..dim {
        l[a + 1] = xi[a];
        dl[0][a] = -1.0;
        dl[a + 1][a] = 1.0;
    }
    (l, dl)
}

/// Quadratic Lagrange values on a simplex: N_c = L_c (2L_c − 1), N_m = 4 L_a L_b.
fn simplex_values(l: &[f64], edges: &[[usize; 3]], n: &mut [f64]) {
    for (c, &lc) in l.iter().enumerate() {
        n[c] = lc * (2.0 * lc - 1.0);
    }
    for &[a, b, m] in edges {
        n[m] = 4.0 * l[a] * l[b];
    }
}

/// Their gradients: ∇N_c = (4L_c − 1) ∇L_c, ∇N_m = 4 (L_a ∇L_b + L_b ∇L_a).
fn simplex_gradients(dim: usize, xi: [f64; 3], edges: &[[usize; 3]], dn: &mut [[f64; 3]]) {
    let (l, dl) = barycentric(dim, xi);
    for c in 0..=dim {
        dn[c] = dl[c].map(|g| (4.0 * l[c] - 1.0) * g);
    }
    for &[a, b, m] in edges {
        dn[m] = [0, 1, 2].map(|k| 4.0 * (l[a] * dl[b][k] + l[b] * dl[a][k]));
    }
}

/// The shape matching a cell kind.
pub fn cell_shape(kind: crate::CellKind) -> Shape {
    match kind {
        crate::CellKind::Quad8 => Shape::Quad8,
        crate::CellKind::Hex20 => Shape::Hex20,
        crate::CellKind::Tri6 => Shape::Tri6,
        crate::CellKind::Tet10 => Shape::Tet10,
    }
}

/// The shape matching a face kind.
pub fn face_shape(kind: crate::FaceKind) -> Shape {
    match kind {
        crate::FaceKind::Line3 => Shape::Line3,
        crate::FaceKind::Quad8 => Shape::Quad8,
        crate::FaceKind::Tri6 => Shape::Tri6,
    }
}

/// The local edges of a cell kind as (end, end, middle): every mid-side node once, with
/// the two corners it lies between. Corners are the local nodes `0..kind.corners()`.
pub fn cell_edges(kind: crate::CellKind) -> &'static [[usize; 3]] {
    match kind {
        crate::CellKind::Quad8 => &QUAD8_EDGES,
        crate::CellKind::Hex20 => &HEX20_EDGES,
        crate::CellKind::Tri6 => &TRI6_EDGES,
        crate::CellKind::Tet10 => &TET10_EDGES,
    }
}

/// The local faces of a cell kind (Line3 edges in 2D, Quad8 or Tri6 faces in 3D), each
/// in the order of its face kind with the outward normal by the right-hand rule (2D:
/// edges run counter-clockwise, so the outward normal is the tangent turned clockwise).
pub fn cell_faces(kind: crate::CellKind) -> Vec<&'static [usize]> {
    match kind {
        crate::CellKind::Quad8 => QUAD8_EDGES.iter().map(|f| &f[..]).collect(),
        crate::CellKind::Hex20 => HEX20_FACES.iter().map(|f| &f[..]).collect(),
        crate::CellKind::Tri6 => TRI6_EDGES.iter().map(|f| &f[..]).collect(),
        crate::CellKind::Tet10 => TET10_FACES.iter().map(|f| &f[..]).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every mid-side node is on exactly one edge, halfway between the edge's two corners.
    #[test]
    fn cell_edges_pair_each_midside_node_with_its_corners() {
        use crate::CellKind::*;
        for kind in [Quad8, Hex20, Tri6, Tet10] {
            let (shape, edges) = (cell_shape(kind), cell_edges(kind));
            let mut middles: Vec<usize> = edges.iter().map(|e| e[2]).collect();
            middles.sort_unstable();
            let expected: Vec<usize> = (kind.corners()..kind.nodes()).collect();
            assert_eq!(middles, expected, "{kind:?}");
            for &[a, b, m] in edges {
                assert!(a < kind.corners() && b < kind.corners(), "{kind:?}");
                let (pa, pb, pm) = (shape.node(a), shape.node(b), shape.node(m));
                for d in 0..3 {
                    assert_eq!(0.5 * (pa[d] + pb[d]), pm[d], "{kind:?} edge {a}-{b}");
                }
            }
        }
    }

    const SHAPES: [Shape; 5] = [
        Shape::Line3,
        Shape::Quad8,
        Shape::Hex20,
        Shape::Tri6,
        Shape::Tet10,
    ];

    fn sample_points(dim: usize) -> Vec<[f64; 3]> {
        let v = [-0.77, -0.3, 0.1, 0.55, 0.93];
        let mut pts = Vec::new();
        for &a in &v {
            for &b in &v {
                for &c in &v {
                    let mut p = [a, b, c];
                    for x in p.iter_mut().skip(dim) {
                        *x = 0.0;
                    }
                    pts.push(p);
                }
            }
        }
        pts
    }

    #[test]
    fn partition_of_unity_and_zero_gradient_sum() {
        for shape in SHAPES {
            let mut n = [0.0; 20];
            let mut dn = [[0.0; 3]; 20];
            for p in sample_points(shape.dim()) {
                shape.values(p, &mut n);
                shape.gradients(p, &mut dn);
                let sum: f64 = n[..shape.nnode()].iter().sum();
                assert!((sum - 1.0).abs() < 1e-14, "{shape:?} sum {sum}");
                for j in 0..3 {
                    let g: f64 = dn[..shape.nnode()].iter().map(|d| d[j]).sum();
                    assert!(g.abs() < 1e-13, "{shape:?} grad sum {g}");
                }
            }
        }
    }

    #[test]
    fn kronecker_property() {
        for shape in SHAPES {
            let mut n = [0.0; 20];
            for i in 0..shape.nnode() {
                shape.values(shape.node(i), &mut n);
                for (j, &nj) in n[..shape.nnode()].iter().enumerate() {
                    let expect = if i == j { 1.0 } else { 0.0 };
                    assert!((nj - expect).abs() < 1e-14, "{shape:?} N_{j}(x_{i}) = {nj}");
                }
            }
        }
    }

    #[test]
    fn gradients_match_central_differences() {
        let h = 1e-6;
        for shape in SHAPES {
            let mut dn = [[0.0; 3]; 20];
            let (mut np, mut nm) = ([0.0; 20], [0.0; 20]);
            for p in sample_points(shape.dim()) {
                shape.gradients(p, &mut dn);
                for j in 0..shape.dim() {
                    let (mut a, mut b) = (p, p);
                    a[j] += h;
                    b[j] -= h;
                    shape.values(a, &mut np);
                    shape.values(b, &mut nm);
                    for i in 0..shape.nnode() {
                        let fd = (np[i] - nm[i]) / (2.0 * h);
                        assert!((fd - dn[i][j]).abs() < 1e-8, "{shape:?} dN{i}/dξ{j}");
                    }
                }
            }
        }
    }

    /// Serendipity elements and quadratic simplices reproduce every complete quadratic
    /// polynomial exactly.
    #[test]
    fn reproduces_quadratics() {
        for shape in [Shape::Quad8, Shape::Hex20, Shape::Tri6, Shape::Tet10] {
            let f = |x: [f64; 3]| {
                1.0 + 2.0 * x[0] - x[1] + 0.5 * x[2] + x[0] * x[1] - 3.0 * x[1] * x[2] + x[0] * x[0]
                    - 2.0 * x[2] * x[2]
                    + 0.25 * x[0] * x[2]
            };
            let mut n = [0.0; 20];
            for p in sample_points(shape.dim()) {
                shape.values(p, &mut n);
                let interp: f64 = (0..shape.nnode()).map(|i| n[i] * f(shape.node(i))).sum();
                assert!((interp - f(p)).abs() < 1e-12, "{shape:?}");
            }
        }
    }

    #[test]
    fn hex20_faces_are_outward_and_on_their_plane() {
        // Face k's nodes share one reference coordinate at ±1, and the corner normal
        // (right-hand rule) points away from the cell centre.
        for face in HEX20_FACES {
            let p: Vec<[f64; 3]> = face.iter().map(|&i| HEX20_NODES[i]).collect();
            let axis = (0..3)
                .find(|&j| p.iter().all(|q| q[j] == p[0][j] && p[0][j].abs() == 1.0))
                .expect("face on a reference plane");
            let e1: Vec<f64> = (0..3).map(|j| p[1][j] - p[0][j]).collect();
            let e2: Vec<f64> = (0..3).map(|j| p[3][j] - p[0][j]).collect();
            let nrm = [
                e1[1] * e2[2] - e1[2] * e2[1],
                e1[2] * e2[0] - e1[0] * e2[2],
                e1[0] * e2[1] - e1[1] * e2[0],
            ];
            assert!(nrm[axis] * p[0][axis] > 0.0, "face {face:?} normal inward");
            for m in 4..8 {
                let (a, b) = (p[m - 4], p[(m - 3) % 4]);
                for j in 0..3 {
                    assert_eq!(p[m][j], 0.5 * (a[j] + b[j]), "mid-side of {face:?}");
                }
            }
        }
    }

    #[test]
    #[allow(clippy::needless_range_loop)]
    fn tet10_faces_are_outward_and_on_their_plane() {
        // The reference tet's faces: ζ = 0, η = 0, ξ + η + ζ = 1, ξ = 0, with outward
        // normals (0,0,−1), (0,−1,0), (1,1,1), (−1,0,0).
        let normals = [
            [0.0, 0.0, -1.0],
            [0.0, -1.0, 0.0],
            [1.0, 1.0, 1.0],
            [-1.0, 0.0, 0.0],
        ];
        for (face, want) in TET10_FACES.iter().zip(normals) {
            let p: Vec<[f64; 3]> = face.iter().map(|&i| TET10_NODES[i]).collect();
            let e1: Vec<f64> = (0..3).map(|j| p[1][j] - p[0][j]).collect();
            let e2: Vec<f64> = (0..3).map(|j| p[2][j] - p[0][j]).collect();
            let nrm = [
                e1[1] * e2[2] - e1[2] * e2[1],
                e1[2] * e2[0] - e1[0] * e2[2],
                e1[0] * e2[1] - e1[1] * e2[0],
            ];
            let dot: f64 = (0..3).map(|j| nrm[j] * want[j]).sum();
            let len = (nrm.iter().map(|v| v * v).sum::<f64>()
                * want.iter().map(|v| v * v).sum::<f64>())
            .sqrt();
            assert!((dot - len).abs() < 1e-14, "face {face:?} normal {nrm:?}");
            for m in 3..6 {
                let (a, b) = (p[m - 3], p[(m - 2) % 3]);
                for j in 0..3 {
                    assert_eq!(p[m][j], 0.5 * (a[j] + b[j]), "mid-side of {face:?}");
                }
            }
        }
        for [a, b, m] in TET10_EDGES {
            for j in 0..3 {
                assert_eq!(
                    TET10_NODES[m][j],
                    0.5 * (TET10_NODES[a][j] + TET10_NODES[b][j])
                );
            }
        }
        for [a, b, m] in TRI6_EDGES {
            for j in 0..2 {
                assert_eq!(
                    TRI6_NODES[m][j],
                    0.5 * (TRI6_NODES[a][j] + TRI6_NODES[b][j])
                );
            }
        }
    }

    #[test]
    fn distance_outside_of_simplices() {
        assert_eq!(Shape::Tri6.distance_outside(&[0.2, 0.3, 0.0]), 0.0);
        assert!((Shape::Tri6.distance_outside(&[0.7, 0.5, 0.0]) - 0.2).abs() < 1e-15);
        assert!((Shape::Tet10.distance_outside(&[-0.1, 0.2, 0.2]) - 0.1).abs() < 1e-15);
        assert!((Shape::Hex20.distance_outside(&[0.5, -1.25, 0.0]) - 0.25).abs() < 1e-15);
    }
}
