//! Structured meshes of quadratic simplices on a box: a `Tri6` mesh of
//! `n₀ × n₁` squares each split into 2 triangles, or a `Tet10` mesh of `n₀ × n₁ × n₂`
//! cubes each split into the 6 tetrahedra of the Kuhn (Freudenthal) subdivision, which
//! share the main diagonal (0,0,0)–(1,1,1) of every cube and therefore conform across
//! cubes. Used by the validation suite and the mesh round-trip tests; real geometry is
//! imported from Gmsh or Abaqus files.
//!
//! Glossary: lattice point `(i, j, k)` on the doubled grid (`0..=2n_a`), so corners sit
//! at even and mid-side nodes at odd indices; x = lo + (hi − lo) · i / (2n).
//!
//! Sets (node sets and face sets of the boundary): `xmin`, `xmax`, `ymin`, `ymax`
//! (and `zmin`, `zmax` in 3D), the faces lying on each side of the box.

use crate::shape::{cell_faces, TET10_EDGES, TRI6_EDGES};
use crate::{CellKind, FaceSet, Mesh, MeshError};
use std::collections::{BTreeMap, HashMap};

/// A box [lo, hi] meshed with `n[a]` divisions per axis (a < dim of `kind`), in Tri6
/// or Tet10 (any other kind is an input error).
pub fn block(kind: CellKind, n: [usize; 3], lo: [f64; 3], hi: [f64; 3]) -> Result<Mesh, MeshError> {
    let dim = kind.dim();
    if !matches!(kind, CellKind::Tri6 | CellKind::Tet10) {
        return Err(MeshError::input(
            "kind",
            format!("{kind:?} is not a simplex"),
        ));
    }
    let ordered = (0..dim).all(|a| hi[a].partial_cmp(&lo[a]) == Some(std::cmp::Ordering::Greater));
    if n[..dim].contains(&0) || !ordered {
        return Err(MeshError::input(
            "n",
            format!("divisions {n:?} must be ≥ 1 and lo {lo:?} < hi {hi:?}"),
        ));
    }
    let mut ids: HashMap<[usize; 3], usize> = HashMap::new();
    let mut coords = Vec::new();
    let mut node = |l: [usize; 3], coords: &mut Vec<[f64; 3]>| -> usize {
        *ids.entry(l).or_insert_with(|| {
            let mut x = [0.0; 3];
            for a in 0..dim {
                x[a] = lo[a] + (hi[a] - lo[a]) * l[a] as f64 / (2 * n[a]) as f64;
            }
            coords.push(x);
            coords.len() - 1
        })
    };
    let (corners, edges): (Vec<Vec<[usize; 3]>>, &[[usize; 3]]) = if dim == 2 {
        (
            vec![
                vec![[0, 0, 0], [1, 0, 0], [1, 1, 0]],
                vec![[0, 0, 0], [1, 1, 0], [0, 1, 0]],
            ],
            &TRI6_EDGES,
        )
    } else {
        (kuhn_tets(), &TET10_EDGES)
    };
    let nz = if dim == 3 { n[2] } else { 1 };
    let mut cells = Vec::new();
    for k in 0..nz {
        for j in 0..n[1] {
            for i in 0..n[0] {
                let base = [2 * i, 2 * j, 2 * k];
                for simplex in &corners {
                    let lat: Vec<[usize; 3]> = simplex
                        .iter()
                        .map(|c| [0, 1, 2].map(|a| base[a] + 2 * c[a]))
                        .collect();
                    let mut cell: Vec<usize> = lat.iter().map(|l| node(*l, &mut coords)).collect();
                    for &[a, b, _] in edges {
                        let mid = [0, 1, 2].map(|d| (lat[a][d] + lat[b][d]) / 2);
                        cell.push(node(mid, &mut coords));
                    }
                    cells.extend(cell);
                }
            }
        }
    }
    let mut mesh = Mesh {
        kind,
        coords,
        cells,
        node_sets: BTreeMap::new(),
        face_sets: BTreeMap::new(),
    };
    add_box_sets(&mut mesh, lo, hi);
    Ok(mesh)
}

/// The 6 Kuhn tetrahedra of the unit cube as corner offsets, each positively oriented:
/// 0 → e_π(0) → e_π(0) + e_π(1) → (1, 1, 1) for the permutations π, with two corners
/// swapped where the permutation is odd.
fn kuhn_tets() -> Vec<Vec<[usize; 3]>> {
    let perms = [
        [0, 1, 2],
        [1, 2, 0],
        [2, 0, 1],
        [0, 2, 1],
        [2, 1, 0],
        [1, 0, 2],
    ];
    perms
        .iter()
        .enumerate()
        .map(|(p, pi)| {
            let mut v = vec![[0usize; 3]];
            let mut c = [0usize; 3];
            for &axis in pi.iter().take(2) {
                c[axis] = 1;
                v.push(c);
            }
            v.push([1, 1, 1]);
            if p >= 3 {
                v.swap(1, 2);
            }
            v
        })
        .collect()
}

/// Boundary faces on each side of the box as face and node sets `xmin` … `zmax`.
fn add_box_sets(mesh: &mut Mesh, lo: [f64; 3], hi: [f64; 3]) {
    let dim = mesh.dim();
    let names = [["xmin", "xmax"], ["ymin", "ymax"], ["zmin", "zmax"]];
    let local = cell_faces(mesh.kind);
    for a in 0..dim {
        for (side, bound) in [lo[a], hi[a]].into_iter().enumerate() {
            let tol = 1e-12 * (hi[a] - lo[a]);
            let mut set = FaceSet::default();
            for cell in mesh.cell_iter() {
                for f in &local {
                    if f.iter()
                        .all(|&l| (mesh.coords[cell[l]][a] - bound).abs() <= tol)
                    {
                        set.nodes.extend(f.iter().map(|&l| cell[l]));
                    }
                }
            }
            let mut nodes = set.nodes.clone();
            nodes.sort_unstable();
            nodes.dedup();
            mesh.node_sets.insert(names[a][side].to_string(), nodes);
            mesh.face_sets.insert(names[a][side].to_string(), set);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quality::{check_not_inverted, face_set_measure, total_measure};

    #[test]
    fn blocks_have_the_box_measure_and_positive_cells() {
        let m = block(
            CellKind::Tet10,
            [2, 3, 2],
            [0.0, 1.0, -1.0],
            [1.0, 2.5, 1.0],
        )
        .unwrap();
        assert_eq!(m.num_cells(), 6 * 12);
        // (2·2+1)(2·3+1)(2·2+1) lattice points
        assert_eq!(m.num_nodes(), 5 * 7 * 5);
        check_not_inverted(&m).unwrap();
        assert!((total_measure(&m) - 3.0).abs() < 1e-13);
        assert!((face_set_measure(&m, "zmax").unwrap() - 1.5).abs() < 1e-13);
        assert!((face_set_measure(&m, "xmin").unwrap() - 3.0).abs() < 1e-13);
        let t = block(CellKind::Tri6, [3, 2, 0], [1.0, 0.0, 0.0], [2.0, 0.5, 0.0]).unwrap();
        assert_eq!(t.num_cells(), 12);
        assert_eq!(t.num_nodes(), 7 * 5);
        check_not_inverted(&t).unwrap();
        assert!((total_measure(&t) - 0.5).abs() < 1e-14);
        assert!((face_set_measure(&t, "ymax").unwrap() - 1.0).abs() < 1e-14);
        assert!(block(CellKind::Hex20, [1, 1, 1], [0.0; 3], [1.0; 3]).is_err());
        assert!(block(CellKind::Tri6, [0, 1, 1], [0.0; 3], [1.0; 3]).is_err());
    }
}
