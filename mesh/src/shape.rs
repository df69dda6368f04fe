//! Reference elements: node coordinates in the reference cell, shape functions N_i(ξ)
//! and their reference gradients ∂N_i/∂ξ_j, for the serendipity family brakefe uses.
//!
//! Glossary: ξ, η, ζ ∈ [−1, 1] are the reference coordinates; `nnode` the node count.
//! Node order is the one documented on [`crate::CellKind`] (VTK order).
//!
//! The geometry mapping x(ξ) = Σ N_i(ξ) x_i built on these shapes is
//! [`crate::mapping`]; this module only knows the reference cell.

/// A reference shape: `Line3`, `Quad8` or `Hex20`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Shape {
    Line3,
    Quad8,
    Hex20,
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
        }
    }

    /// Reference dimension (1, 2 or 3).
    pub const fn dim(self) -> usize {
        match self {
            Shape::Line3 => 1,
            Shape::Quad8 => 2,
            Shape::Hex20 => 3,
        }
    }

    /// Reference coordinates of node `i` (unused components are 0).
    pub fn node(self, i: usize) -> [f64; 3] {
        match self {
            Shape::Line3 => [LINE3_NODES[i][0], 0.0, 0.0],
            Shape::Quad8 => [QUAD8_NODES[i][0], QUAD8_NODES[i][1], 0.0],
            Shape::Hex20 => HEX20_NODES[i],
        }
    }

    /// Shape values `n[i] = N_i(ξ)`; `n.len() >= nnode`.
    pub fn values(self, xi: [f64; 3], n: &mut [f64]) {
        match self {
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

/// The shape matching a cell kind.
pub fn cell_shape(kind: crate::CellKind) -> Shape {
    match kind {
        crate::CellKind::Quad8 => Shape::Quad8,
        crate::CellKind::Hex20 => Shape::Hex20,
    }
}

/// The shape matching a face kind.
pub fn face_shape(kind: crate::FaceKind) -> Shape {
    match kind {
        crate::FaceKind::Line3 => Shape::Line3,
        crate::FaceKind::Quad8 => Shape::Quad8,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SHAPES: [Shape; 3] = [Shape::Line3, Shape::Quad8, Shape::Hex20];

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

    /// Serendipity elements reproduce every complete quadratic polynomial exactly.
    #[test]
    fn reproduces_quadratics() {
        for shape in [Shape::Quad8, Shape::Hex20] {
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
}
