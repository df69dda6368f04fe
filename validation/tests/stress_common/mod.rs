//! Meshes and helpers shared by the `stress_*` validation tests.
#![allow(dead_code)]

use mesh::strip::{strip, Divisions, StripSpec};
use mesh::{CellKind, Mesh};
use solver::elastic::ElasticMaterial;
use std::collections::BTreeMap;

/// Cast iron (docs/physics.md#materials; ν = 0.3 assumed).
pub const CAST_IRON: ElasticMaterial = ElasticMaterial {
    young: 1.0e11,
    poisson: 0.3,
    expansion: 9e-6,
};

/// A structured Hex20 block [0, lx] × [0, ly] × [0, lz] with n = (nx, ny, nz) bricks,
/// straight edges, VTK node order. Node sets `x0`, `x1`, `y0`, `y1`, `z0`, `z1` (the six
/// faces) and `origin` (the node at 0).
pub fn hex20_block(l: [f64; 3], n: [usize; 3]) -> Mesh {
    let dims = [2 * n[0] + 1, 2 * n[1] + 1, 2 * n[2] + 1];
    let mut id = vec![usize::MAX; dims[0] * dims[1] * dims[2]];
    let mut coords = Vec::new();
    let at = |i: usize, j: usize, k: usize| (k * dims[1] + j) * dims[0] + i;
    let mut sets: BTreeMap<String, Vec<usize>> = BTreeMap::new();
    for k in 0..dims[2] {
        for j in 0..dims[1] {
            for i in 0..dims[0] {
                if (i % 2) + (j % 2) + (k % 2) > 1 {
                    continue;
                }
                let p = coords.len();
                id[at(i, j, k)] = p;
                let idx = [i, j, k];
                coords.push([0, 1, 2].map(|a| l[a] * idx[a] as f64 / (dims[a] - 1) as f64));
                for a in 0..3 {
                    let axis = ["x", "y", "z"][a];
                    if idx[a] == 0 {
                        sets.entry(format!("{axis}0")).or_default().push(p);
                    }
                    if idx[a] == dims[a] - 1 {
                        sets.entry(format!("{axis}1")).or_default().push(p);
                    }
                }
            }
        }
    }
    sets.insert("origin".into(), vec![0]);
    let mut cells = Vec::new();
    for ez in 0..n[2] {
        for ey in 0..n[1] {
            for ex in 0..n[0] {
                let (i, j, k) = (2 * ex, 2 * ey, 2 * ez);
                let c = |a: usize, b: usize, d: usize| id[at(i + a, j + b, k + d)];
                cells.extend_from_slice(&[
                    c(0, 0, 0),
                    c(2, 0, 0),
                    c(2, 2, 0),
                    c(0, 2, 0),
                    c(0, 0, 2),
                    c(2, 0, 2),
                    c(2, 2, 2),
                    c(0, 2, 2),
                    c(1, 0, 0),
                    c(2, 1, 0),
                    c(1, 2, 0),
                    c(0, 1, 0),
                    c(1, 0, 2),
                    c(2, 1, 2),
                    c(1, 2, 2),
                    c(0, 1, 2),
                    c(0, 0, 1),
                    c(2, 0, 1),
                    c(2, 2, 1),
                    c(0, 2, 1),
                ]);
            }
        }
    }
    Mesh {
        kind: CellKind::Hex20,
        coords,
        cells,
        node_sets: sets,
        face_sets: BTreeMap::new(),
    }
}

/// The strip r ∈ [a, b], x ∈ [0, h] with n_r × n_x uniform Quad8 cells.
pub fn strip_mesh(a: f64, b: f64, h: f64, nr: usize, nx: usize) -> Mesh {
    strip(&StripSpec {
        r_inner: a,
        r_outer: b,
        half_thickness: h,
        radial: Divisions::Count(nr),
        axial: Divisions::Count(nx),
        pad_band: None,
        axial_grading: 1.0,
    })
    .expect("strip mesh")
}

/// Add a node set holding the single node nearest to `x`; returns the node.
pub fn node_set_at(mesh: &mut Mesh, name: &str, x: [f64; 3]) -> usize {
    let p = (0..mesh.num_nodes())
        .min_by(|&i, &j| dist2(&mesh.coords[i], &x).total_cmp(&dist2(&mesh.coords[j], &x)))
        .unwrap();
    mesh.node_sets.insert(name.into(), vec![p]);
    p
}

fn dist2(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    (0..3).map(|k| (a[k] - b[k]).powi(2)).sum()
}

/// Largest |component| over all nodal tensors and the Gauss-point von Mises maximum.
pub fn max_stress(f: &solver::elastic::StressField) -> f64 {
    let nodal = f
        .nodal_stress
        .iter()
        .flat_map(|s| s.iter())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    nodal.max(f.max_element_von_mises.value)
}
