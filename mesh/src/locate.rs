//! Inverse isoparametric mapping (physical → reference) and point location in a mesh.
//!
//! A point x is located by solving `x(ξ) = Σ_i N_i(ξ) x_i = x` for ξ with Newton's method
//! (`ξ ← ξ + J(ξ)⁻¹ (x − x(ξ))`, from the reference centroid) in every cell whose node
//! bounding box contains x; the cell is accepted when ξ lies in the reference cell
//! ([−1, 1]^dim, or the unit triangle/tetrahedron). The
//! value interpolated with [`interpolation_weights`] is then the FE field itself, not
//! the nearest node.
//!
//! Glossary: "box" is the axis-aligned bounding box of a cell's nodes, padded by 1e-9 of
//! its extent per axis; "distance outside" of ξ is `max_a max(|ξ_a| − 1, 0)`.

// Index loops mirror the index notation of the formulas (r_a = x_a − x_a(ξ) …).
#![allow(clippy::needless_range_loop)]

use crate::mapping::{position, Jacobian};
use crate::shape::{cell_shape, Shape};
use crate::Mesh;

/// Newton iterations of the inverse mapping.
const NEWTON_ITERATIONS: usize = 30;
/// Newton stops when the largest component of the step is below this.
const NEWTON_STEP_TOL: f64 = 1e-13;
/// A point whose ξ is at most this far outside the reference cell is inside.
const INSIDE_TOL: f64 = 1e-9;
/// If no cell contains the point within `INSIDE_TOL`, the closest cell is accepted when
/// ξ is within this distance outside.
const NEAR_TOL: f64 = 1e-6;
/// Buckets per axis of the locator's grid at most.
const MAX_BUCKETS: usize = 256;

/// Reference coordinates ξ of the physical point `x` in the cell with `nodes` (Newton,
/// from the reference centroid, [`Shape::centre`]). The result may lie outside the reference cell when x is
/// outside the cell; it is NaN for a degenerate cell.
pub fn inverse_map(shape: Shape, nodes: &[[f64; 3]], x: [f64; 3]) -> [f64; 3] {
    let dim = shape.dim();
    let nn = shape.nnode();
    let mut n = [0.0; 20];
    let mut dn = [[0.0; 3]; 20];
    let mut xi = shape.centre();
    for _ in 0..NEWTON_ITERATIONS {
        shape.values(xi, &mut n[..nn]);
        shape.gradients(xi, &mut dn[..nn]);
        let p = position(nodes, &n[..nn]);
        let mut r = [0.0; 3];
        for a in 0..dim {
            r[a] = x[a] - p[a];
        }
        let d = Jacobian::new(dim, nodes, &dn[..nn]).solve(r);
        for a in 0..dim {
            xi[a] += d[a];
        }
        if d.iter().map(|v| v.abs()).fold(0.0, f64::max) < NEWTON_STEP_TOL {
            break;
        }
    }
    xi
}

/// How far ξ lies outside the reference cell [−1, 1]^dim: `max_a max(|ξ_a| − 1, 0)`
/// (for any shape, simplices included, use [`Shape::distance_outside`]).
pub fn distance_outside(dim: usize, xi: &[f64; 3]) -> f64 {
    xi[..dim]
        .iter()
        .map(|v| (v.abs() - 1.0).max(0.0))
        .fold(0.0, f64::max)
}

/// Point location in one mesh: the padded bounding box of every cell, and a uniform grid
/// of buckets listing, in ascending order, the cells whose box overlaps each bucket.
/// Build it once to locate many points.
pub struct PointLocator<'a> {
    mesh: &'a Mesh,
    shape: Shape,
    /// `boxes[e][a] = [lo − pad, hi + pad]` of cell e along axis a < dim.
    boxes: Vec<[[f64; 2]; 3]>,
    grid: Grid,
}

/// Uniform buckets over the union of the cell boxes (axes a < dim), compressed rows.
struct Grid {
    origin: [f64; 3],
    /// Bucket size per axis (unused when `count[a] == 1`).
    step: [f64; 3],
    count: [usize; 3],
    start: Vec<usize>,
    cells: Vec<usize>,
}

impl Grid {
    /// Bucket index along axis a of coordinate v, clamped to the grid. Monotone in v,
    /// so a box [lo, hi] containing v has bucket(lo) ≤ bucket(v) ≤ bucket(hi).
    fn bucket(&self, a: usize, v: f64) -> usize {
        if self.count[a] == 1 {
            return 0;
        }
        let k = ((v - self.origin[a]) / self.step[a]).floor();
        if k <= 0.0 {
            0
        } else {
            (k as usize).min(self.count[a] - 1)
        }
    }

    fn flat(&self, k: [usize; 3]) -> usize {
        (k[2] * self.count[1] + k[1]) * self.count[0] + k[0]
    }

    /// Bucket ranges `[first, last]` per axis covered by a box.
    fn range(&self, dim: usize, b: &[[f64; 2]; 3]) -> [[usize; 2]; 3] {
        let mut r = [[0, 0]; 3];
        for a in 0..dim {
            r[a] = [self.bucket(a, b[a][0]), self.bucket(a, b[a][1])];
        }
        r
    }

    fn build(dim: usize, boxes: &[[[f64; 2]; 3]]) -> Grid {
        let mut origin = [0.0; 3];
        let mut step = [1.0; 3];
        let mut count = [1; 3];
        for a in 0..dim {
            let lo = boxes.iter().map(|b| b[a][0]).fold(f64::INFINITY, f64::min);
            let hi = boxes
                .iter()
                .map(|b| b[a][1])
                .fold(f64::NEG_INFINITY, f64::max);
            // Buckets about as large as the mean cell box, so that a cell overlaps about
            // two per axis (a thin mesh gets few buckets across its thickness).
            let mean = boxes.iter().map(|b| b[a][1] - b[a][0]).sum::<f64>() / boxes.len() as f64;
            let c = ((hi - lo) / mean).floor();
            if c.is_finite() && c >= 2.0 {
                count[a] = (c as usize).min(MAX_BUCKETS);
                origin[a] = lo;
                step[a] = (hi - lo) / count[a] as f64;
            }
        }
        let mut grid = Grid {
            origin,
            step,
            count,
            start: vec![0; count[0] * count[1] * count[2] + 1],
            cells: Vec::new(),
        };
        // Two passes (count, then fill) over the cells in ascending order, so every
        // bucket lists its cells in ascending order.
        for pass in 0..2 {
            let mut fill = grid.start.clone();
            for (e, b) in boxes.iter().enumerate() {
                let r = grid.range(dim, b);
                for k2 in r[2][0]..=r[2][1] {
                    for k1 in r[1][0]..=r[1][1] {
                        for k0 in r[0][0]..=r[0][1] {
                            let f = grid.flat([k0, k1, k2]);
                            if pass == 0 {
                                grid.start[f + 1] += 1;
                            } else {
                                grid.cells[fill[f]] = e;
                                fill[f] += 1;
                            }
                        }
                    }
                }
            }
            if pass == 0 {
                for f in 1..grid.start.len() {
                    grid.start[f] += grid.start[f - 1];
                }
                grid.cells = vec![0; grid.start[grid.start.len() - 1]];
            }
        }
        grid
    }
}

impl<'a> PointLocator<'a> {
    /// Boxes and grid of `mesh`.
    pub fn new(mesh: &'a Mesh) -> Self {
        let shape = cell_shape(mesh.kind);
        let dim = shape.dim();
        let boxes: Vec<[[f64; 2]; 3]> = mesh
            .cell_iter()
            .map(|cell| {
                let mut b = [[0.0; 2]; 3];
                for a in 0..dim {
                    let lo = cell
                        .iter()
                        .map(|&i| mesh.coords[i][a])
                        .fold(f64::INFINITY, f64::min);
                    let hi = cell
                        .iter()
                        .map(|&i| mesh.coords[i][a])
                        .fold(f64::NEG_INFINITY, f64::max);
                    let pad = 1e-9 * (hi - lo).max(1e-12);
                    b[a] = [lo - pad, hi + pad];
                }
                b
            })
            .collect();
        let grid = Grid::build(dim, &boxes);
        PointLocator {
            mesh,
            shape,
            boxes,
            grid,
        }
    }

    /// The cell containing `x` and the reference coordinates ξ of x in it, or `None` if
    /// x is outside the mesh. Cells are tried in ascending order; the first whose ξ is
    /// inside the reference cell (within 1e-9) wins, else the one with ξ closest to it,
    /// if within 1e-6.
    pub fn locate(&self, x: [f64; 3]) -> Option<(usize, [f64; 3])> {
        let dim = self.shape.dim();
        if x[..dim].iter().all(|v| v.is_finite()) {
            let mut k = [0; 3];
            for a in 0..dim {
                k[a] = self.grid.bucket(a, x[a]);
            }
            let f = self.grid.flat(k);
            let cells = &self.grid.cells[self.grid.start[f]..self.grid.start[f + 1]];
            self.search(x, cells.iter().copied())
        } else {
            // Not in any bucket; the box test decides (as for a scan of every cell).
            self.search(x, 0..self.boxes.len())
        }
    }

    /// Newton inversion in the candidate cells (ascending) whose box contains x.
    fn search(
        &self,
        x: [f64; 3],
        candidates: impl Iterator<Item = usize>,
    ) -> Option<(usize, [f64; 3])> {
        let dim = self.shape.dim();
        let nn = self.shape.nnode();
        let mut nodes = [[0.0; 3]; 20];
        let mut best: Option<(f64, usize, [f64; 3])> = None;
        for e in candidates {
            let b = &self.boxes[e];
            if (0..dim).any(|a| x[a] < b[a][0] || x[a] > b[a][1]) {
                continue;
            }
            for (p, &i) in nodes.iter_mut().zip(self.mesh.cell(e)) {
                *p = self.mesh.coords[i];
            }
            let xi = inverse_map(self.shape, &nodes[..nn], x);
            let out = self.shape.distance_outside(&xi);
            if out < INSIDE_TOL {
                return Some((e, xi));
            }
            if best.as_ref().is_none_or(|b| out < b.0) {
                best = Some((out, e, xi));
            }
        }
        best.filter(|b| b.0 < NEAR_TOL).map(|b| (b.1, b.2))
    }
}

/// Locate one physical point: the containing cell and ξ (see [`PointLocator::locate`]).
/// Builds the boxes of every cell; use a [`PointLocator`] for many points.
pub fn locate(mesh: &Mesh, x: [f64; 3]) -> Option<(usize, [f64; 3])> {
    PointLocator::new(mesh).locate(x)
}

/// The interpolation weights `(node id, N_i(ξ))` of a located point: the field value
/// there is `Σ_i N_i(ξ) T_i`.
pub fn interpolation_weights(mesh: &Mesh, cell: usize, xi: [f64; 3]) -> Vec<(usize, f64)> {
    let shape = cell_shape(mesh.kind);
    let mut n = vec![0.0; shape.nnode()];
    shape.values(xi, &mut n);
    mesh.cell(cell).iter().copied().zip(n).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::{HEX20_NODES, QUAD8_NODES};
    use crate::CellKind;
    use std::collections::{BTreeMap, HashMap};

    /// A structured block of `n[0] × n[1] (× n[2])` quadratic cells on [0, 1]^dim, every
    /// node moved by a smooth warp (so the cells are curved).
    fn warped_block(kind: CellKind, n: [usize; 3]) -> Mesh {
        let refs: Vec<[f64; 3]> = match kind {
            CellKind::Quad8 => QUAD8_NODES.iter().map(|p| [p[0], p[1], 0.0]).collect(),
            CellKind::Hex20 => HEX20_NODES.to_vec(),
            other => panic!("{other:?}: use warped_simplex_block"),
        };
        let dim = kind.dim();
        let mut ids: HashMap<[i64; 3], usize> = HashMap::new();
        let mut coords = Vec::new();
        let mut cells = Vec::new();
        let nz = if dim == 3 { n[2] } else { 1 };
        for k in 0..nz {
            for j in 0..n[1] {
                for i in 0..n[0] {
                    for p in &refs {
                        let c = [i, j, k];
                        let mut l = [0i64; 3];
                        for a in 0..dim {
                            l[a] = 2 * c[a] as i64 + 1 + p[a] as i64;
                        }
                        let id = *ids.entry(l).or_insert_with(|| {
                            let mut x = [0.0; 3];
                            for a in 0..dim {
                                x[a] = l[a] as f64 / (2 * n[a]) as f64;
                            }
                            let (u, v) = (x[0], x[1]);
                            x[0] = u + 0.08 * (3.0 * v).sin() + 0.05 * u * x[2];
                            x[1] = v + 0.06 * (2.0 * u).cos() * u;
                            if dim == 3 {
                                x[2] += 0.04 * (u * v);
                            }
                            coords.push(x);
                            coords.len() - 1
                        });
                        cells.push(id);
                    }
                }
            }
        }
        Mesh {
            kind,
            coords,
            cells,
            node_sets: BTreeMap::new(),
            face_sets: BTreeMap::new(),
        }
    }

    /// The point location of brakefe before the locator: a scan over every cell with its
    /// bounding box computed on the fly, Newton written out.
    fn scan_every_cell(mesh: &Mesh, x: [f64; 3]) -> Option<(usize, [f64; 3])> {
        let shape = cell_shape(mesh.kind);
        let dim = shape.dim();
        let nn = shape.nnode();
        let mut n = vec![0.0; nn];
        let mut dn = vec![[0.0; 3]; nn];
        let mut best: Option<(f64, usize, [f64; 3])> = None;
        for (e, cell) in mesh.cell_iter().enumerate() {
            let mut inside = true;
            for a in 0..dim {
                let lo = cell
                    .iter()
                    .map(|&i| mesh.coords[i][a])
                    .fold(f64::INFINITY, f64::min);
                let hi = cell
                    .iter()
                    .map(|&i| mesh.coords[i][a])
                    .fold(f64::NEG_INFINITY, f64::max);
                let pad = 1e-9 * (hi - lo).max(1e-12);
                if x[a] < lo - pad || x[a] > hi + pad {
                    inside = false;
                }
            }
            if !inside {
                continue;
            }
            let mut xi = [0.0; 3];
            for _ in 0..30 {
                shape.values(xi, &mut n);
                shape.gradients(xi, &mut dn);
                let mut r = [0.0; 3];
                let mut j = [[0.0; 3]; 3];
                for i in 0..nn {
                    let p = mesh.coords[cell[i]];
                    for a in 0..dim {
                        r[a] += n[i] * p[a];
                        for b in 0..dim {
                            j[a][b] += p[a] * dn[i][b];
                        }
                    }
                }
                for a in 0..dim {
                    r[a] = x[a] - r[a];
                }
                let d = if dim == 2 {
                    let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
                    [
                        (j[1][1] * r[0] - j[0][1] * r[1]) / det,
                        (-j[1][0] * r[0] + j[0][0] * r[1]) / det,
                        0.0,
                    ]
                } else {
                    let (_, inv) = crate::mapping::invert3(&j);
                    let mut d = [0.0; 3];
                    for a in 0..3 {
                        d[a] = inv[a][0] * r[0] + inv[a][1] * r[1] + inv[a][2] * r[2];
                    }
                    d
                };
                for a in 0..dim {
                    xi[a] += d[a];
                }
                if d.iter().map(|v| v.abs()).fold(0.0, f64::max) < 1e-13 {
                    break;
                }
            }
            let out = xi[..dim]
                .iter()
                .map(|v| (v.abs() - 1.0).max(0.0))
                .fold(0.0, f64::max);
            if out < 1e-9 {
                return Some((e, xi));
            }
            if best.as_ref().is_none_or(|b| out < b.0) {
                best = Some((out, e, xi));
            }
        }
        best.filter(|b| b.0 < 1e-6).map(|b| (b.1, b.2))
    }

    /// Points on a lattice over (and beyond) the block, plus every node and a NaN.
    fn probe_points(mesh: &Mesh, per_axis: usize) -> Vec<[f64; 3]> {
        let dim = mesh.dim();
        let mut pts: Vec<[f64; 3]> = mesh.coords.clone();
        let m = per_axis;
        let nz = if dim == 3 { m } else { 1 };
        for k in 0..nz {
            for j in 0..m {
                for i in 0..m {
                    let t = |l: usize| -0.15 + 1.3 * l as f64 / (m - 1) as f64;
                    let z = if dim == 3 { t(k) } else { 0.0 };
                    pts.push([t(i), t(j), z]);
                }
            }
        }
        pts.push([f64::NAN, 0.5, 0.5]);
        pts
    }

    #[test]
    fn locator_matches_a_scan_of_every_cell_bit_for_bit() {
        for (kind, n, m) in [
            (CellKind::Quad8, [7, 5, 1], 41),
            (CellKind::Hex20, [4, 3, 3], 13),
        ] {
            let mesh = warped_block(kind, n);
            let loc = PointLocator::new(&mesh);
            let (mut found, mut outside) = (0, 0);
            for x in probe_points(&mesh, m) {
                let expect = scan_every_cell(&mesh, x);
                let got = loc.locate(x);
                match (expect, got) {
                    (Some((e0, xi0)), Some((e1, xi1))) => {
                        assert_eq!(e0, e1, "{kind:?} cell at {x:?}");
                        for a in 0..3 {
                            assert_eq!(xi0[a].to_bits(), xi1[a].to_bits(), "{kind:?} ξ at {x:?}");
                        }
                        found += 1;
                    }
                    (None, None) => outside += 1,
                    _ => panic!("{kind:?} at {x:?}: scan {expect:?}, locator {got:?}"),
                }
                assert_eq!(locate(&mesh, x).map(|r| r.0), got.map(|r| r.0));
            }
            assert!(
                found > 100 && outside > 10,
                "{kind:?}: {found} found, {outside} outside"
            );
        }
    }

    #[test]
    fn located_point_maps_back_and_weights_interpolate_coordinates() {
        let mesh = warped_block(CellKind::Hex20, [3, 2, 2]);
        let x = [0.41, 0.37, 0.52];
        let (e, xi) = locate(&mesh, x).expect("inside");
        assert!(distance_outside(3, &xi) == 0.0);
        let w = interpolation_weights(&mesh, e, xi);
        for a in 0..3 {
            let xa: f64 = w.iter().map(|&(i, wi)| wi * mesh.coords[i][a]).sum();
            assert!((xa - x[a]).abs() < 1e-12, "{xa} vs {}", x[a]);
        }
        assert!(locate(&mesh, [2.0, 0.5, 0.5]).is_none());
    }

    /// Tri6 and Tet10 blocks with every node moved by a smooth warp that keeps the box
    /// boundary in place: every probe point inside the box is found, its ξ lies in the
    /// reference simplex and maps back onto the point (x(ξ) = x to 1e-12), and the
    /// interpolation weights reproduce the coordinates (quadratic fields are exact).
    #[test]
    fn simplex_cells_are_located_and_map_back() {
        use crate::mapping::position;
        for (kind, n) in [(CellKind::Tri6, [5, 4, 0]), (CellKind::Tet10, [3, 3, 2])] {
            let mut mesh = crate::simplex::block(kind, n, [0.0; 3], [1.0; 3]).unwrap();
            let dim = kind.dim();
            for p in mesh.coords.iter_mut() {
                let w: f64 = (0..dim)
                    .map(|a| (std::f64::consts::PI * p[a]).sin())
                    .product();
                p[0] += 0.04 * w;
                p[1] -= 0.03 * w;
            }
            let loc = PointLocator::new(&mesh);
            let shape = cell_shape(kind);
            let nz = if dim == 3 { 6 } else { 1 };
            let mut found = 0;
            for k in 0..nz {
                for j in 0..6 {
                    for i in 0..6 {
                        let mut x = [0.03 + 0.188 * i as f64, 0.05 + 0.18 * j as f64, 0.0];
                        if dim == 3 {
                            x[2] = 0.07 + 0.17 * k as f64;
                        }
                        let (e, xi) = loc.locate(x).expect("inside the box");
                        assert!(shape.distance_outside(&xi) < 1e-9, "{kind:?} {xi:?}");
                        let nodes: Vec<[f64; 3]> =
                            mesh.cell(e).iter().map(|&q| mesh.coords[q]).collect();
                        let mut nv = vec![0.0; shape.nnode()];
                        shape.values(xi, &mut nv);
                        let back = position(&nodes, &nv);
                        let w = interpolation_weights(&mesh, e, xi);
                        for a in 0..dim {
                            assert!((back[a] - x[a]).abs() < 1e-12, "{kind:?} {x:?}");
                            let v: f64 = w.iter().map(|(q, wq)| wq * mesh.coords[*q][a]).sum();
                            assert!((v - x[a]).abs() < 1e-12);
                        }
                        found += 1;
                    }
                }
            }
            assert_eq!(found, 36 * nz);
            assert!(loc.locate([1.5, 0.5, 0.5]).is_none());
        }
    }
}
