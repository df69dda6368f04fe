//! Small meshes shared by the integration tests.
//!
//! Node orders follow VTK (= brakefe):
//! - Quad8: corners 0-3 counter-clockwise, then midsides of edges 0-1, 1-2, 2-3, 3-0.
//! - Hex20: bottom corners 0-3, top corners 4-7, bottom edge midpoints (01, 12, 23, 30),
//!   top edge midpoints (45, 56, 67, 74), vertical edge midpoints (04, 15, 26, 37).

#![allow(dead_code)]

/// Two Quad8 cells on [0,2]×[0,1] sharing the edge x = 1: 13 points, 16 connectivity entries.
pub fn quad8_mesh() -> (Vec<[f64; 3]>, Vec<usize>) {
    let points = vec![
        [0.0, 0.0, 0.0], // 0
        [1.0, 0.0, 0.0], // 1
        [2.0, 0.0, 0.0], // 2
        [0.0, 1.0, 0.0], // 3
        [1.0, 1.0, 0.0], // 4
        [2.0, 1.0, 0.0], // 5
        [0.5, 0.0, 0.0], // 6
        [1.5, 0.0, 0.0], // 7
        [0.5, 1.0, 0.0], // 8
        [1.5, 1.0, 0.0], // 9
        [0.0, 0.5, 0.0], // 10
        [1.0, 0.5, 0.0], // 11
        [2.0, 0.5, 0.0], // 12
    ];
    let connectivity = vec![
        0, 1, 4, 3, 6, 11, 8, 10, // left cell
        1, 2, 5, 4, 7, 12, 9, 11, // right cell
    ];
    (points, connectivity)
}

/// Reference coordinates of the 20 Hex20 nodes on [0,1]³ in VTK order.
pub fn hex20_reference() -> [[f64; 3]; 20] {
    [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [1.0, 0.0, 1.0],
        [1.0, 1.0, 1.0],
        [0.0, 1.0, 1.0],
        [0.5, 0.0, 0.0],
        [1.0, 0.5, 0.0],
        [0.5, 1.0, 0.0],
        [0.0, 0.5, 0.0],
        [0.5, 0.0, 1.0],
        [1.0, 0.5, 1.0],
        [0.5, 1.0, 1.0],
        [0.0, 0.5, 1.0],
        [0.0, 0.0, 0.5],
        [1.0, 0.0, 0.5],
        [1.0, 1.0, 0.5],
        [0.0, 1.0, 0.5],
    ]
}

/// One Hex20 on a stretched box [0,2]×[0,3]×[0,0.5], with the points stored in a
/// scrambled order so that an identity connectivity cannot pass by accident.
pub fn hex20_mesh() -> (Vec<[f64; 3]>, Vec<usize>) {
    let reference = hex20_reference();
    // storage position of node k: p(k) = (7k + 3) mod 20 (7 is coprime to 20).
    let mut points = vec![[0.0; 3]; 20];
    let mut connectivity = vec![0; 20];
    for (k, r) in reference.iter().enumerate() {
        let p = (7 * k + 3) % 20;
        points[p] = [2.0 * r[0], 3.0 * r[1], 0.5 * r[2]];
        connectivity[k] = p;
    }
    (points, connectivity)
}

/// A recognisable scalar per point: T = 300 + x + 10 y + 100 z.
pub fn temperature(points: &[[f64; 3]]) -> Vec<f64> {
    points
        .iter()
        .map(|p| 300.0 + p[0] + 10.0 * p[1] + 100.0 * p[2])
        .collect()
}

/// A displacement-like vector per point: u = (x/10, −y/10, z²).
pub fn displacement(points: &[[f64; 3]]) -> Vec<[f64; 3]> {
    points
        .iter()
        .map(|p| [0.1 * p[0], -0.1 * p[1], p[2] * p[2]])
        .collect()
}

/// A symmetric tensor per point with six distinct components (xx, yy, zz, xy, yz, xz).
pub fn stress(points: &[[f64; 3]]) -> Vec<[f64; 6]> {
    points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let s = i as f64;
            [
                1.0 + s,
                2.0 + s,
                3.0 + s,
                4.0 + p[0],
                5.0 + p[1],
                6.0 + p[2],
            ]
        })
        .collect()
}

/// One Tri6 on the triangle (0,0), (2,0), (0,1) in VTK order (corners, then the
/// mid-sides of 0-1, 1-2, 2-0), stored scrambled: position of node k is (5k + 1) mod 6.
pub fn tri6_mesh() -> (Vec<[f64; 3]>, Vec<usize>) {
    let reference = [
        [0.0, 0.0],
        [1.0, 0.0],
        [0.0, 1.0],
        [0.5, 0.0],
        [0.5, 0.5],
        [0.0, 0.5],
    ];
    let mut points = vec![[0.0; 3]; 6];
    let mut connectivity = vec![0; 6];
    for (k, r) in reference.iter().enumerate() {
        let p = (5 * k + 1) % 6;
        points[p] = [2.0 * r[0], r[1], 0.0];
        connectivity[k] = p;
    }
    (points, connectivity)
}

/// One Tet10 on the corners (0,0,0), (2,0,0), (0,3,0), (0,0,0.5) in VTK order (corners,
/// then the mid-sides of 0-1, 1-2, 2-0, 0-3, 1-3, 2-3), stored scrambled: position of
/// node k is (3k + 7) mod 10.
pub fn tet10_mesh() -> (Vec<[f64; 3]>, Vec<usize>) {
    let c = [
        [0.0, 0.0, 0.0],
        [2.0, 0.0, 0.0],
        [0.0, 3.0, 0.0],
        [0.0, 0.0, 0.5],
    ];
    let edges = [[0, 1], [1, 2], [2, 0], [0, 3], [1, 3], [2, 3]];
    let mut reference: Vec<[f64; 3]> = c.to_vec();
    for [a, b] in edges {
        reference.push([0, 1, 2].map(|d| 0.5 * (c[a][d] + c[b][d])));
    }
    let mut points = vec![[0.0; 3]; 10];
    let mut connectivity = vec![0; 10];
    for (k, r) in reference.iter().enumerate() {
        let p = (3 * k + 7) % 10;
        points[p] = *r;
        connectivity[k] = p;
    }
    (points, connectivity)
}
