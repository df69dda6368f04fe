//! Structured strip mesher: the radial–axial section of the disc (`docs/physics.md#strip`)
//! as a grid of 8-node serendipity quads.
//!
//! Glossary
//! - r: radius, `coords[n][0]`; x: axial position, `coords[n][1]` (0 = friction face,
//!   `half_thickness` = mid-plane); `coords[n][2] = 0`.
//! - n_r, n_x: element counts in r and x; the mesh has (2 n_r + 1)(2 n_x + 1) − n_r n_x
//!   nodes (the serendipity grid has no cell-centre nodes) and n_r n_x cells.
//! - pad band [r₁, r₂]: the flux area on the friction face; r₁ and r₂ are exact node lines.
//! - grading g = h_last / h_first along x: element sizes form a geometric progression
//!   hₖ = h₀ qᵏ with q = g^{1/(n_x − 1)}, so g > 1 puts the small elements at the friction
//!   face where the thermal gradient is steep.
//!
//! Approach: the radial line is split at the band edges into at most three segments, each
//! divided uniformly, element counts distributed by length (largest remainder, at least one
//! per non-empty segment). Mid-side nodes sit at the midpoint of each straight edge. Cells
//! are counter-clockwise in the (r, x) plane so det J > 0; boundary edges are stored as
//! Line3 (end, end, middle) in the cell's counter-clockwise edge order, i.e. with the
//! outward normal on the right.

use crate::{CellKind, FaceSet, Mesh, MeshError};
use std::collections::BTreeMap;

/// How a direction is divided: an element count, or a target element size in m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Divisions {
    Count(usize),
    Size(f64),
}

/// Input of [`strip`]. Lengths in m.
#[derive(Clone, Debug, PartialEq)]
pub struct StripSpec {
    pub r_inner: f64,
    pub r_outer: f64,
    pub half_thickness: f64,
    pub radial: Divisions,
    pub axial: Divisions,
    /// `[r1, r2]`: exact mesh lines at r1 and r2.
    pub pad_band: Option<(f64, f64)>,
    /// (size of the last element at the mid-plane) / (size of the first at the friction
    /// face); 1 = uniform, > 1 = finer at the friction face.
    pub axial_grading: f64,
}

/// Mesh the strip `[r_inner, r_outer] × [0, half_thickness]` with Quad8 cells.
///
/// Face sets (Line3) and node sets of the same names: `friction_face`, `pad_band`,
/// `friction_face_free`, `mid_plane`, `inner_rim`, `outer_rim`. Without a pad band,
/// `pad_band` is empty and `friction_face_free` equals `friction_face`.
///
/// With `Divisions::Count(n)` radially, the total is `n` unless there are more non-empty
/// segments than `n` (each segment gets at least one element). With `Divisions::Size(h)`
/// each segment gets `ceil(len / h)` elements; axially `ceil(half_thickness / h)` (the
/// mean size is h when graded).
pub fn strip(spec: &StripSpec) -> Result<Mesh, MeshError> {
    validate(spec)?;
    let r_lines = radial_lines(spec)?;
    let x_lines = axial_lines(spec)?;
    let lattice = Lattice::new(&r_lines, &x_lines);
    let cells = lattice.cells();
    let face_sets = lattice.boundary_edges(spec, &r_lines);
    let node_sets = node_sets_of(&face_sets);
    Ok(Mesh {
        kind: CellKind::Quad8,
        coords: lattice.coords,
        cells,
        node_sets,
        face_sets,
    })
}

/// Nodes on the doubled index lattice (I, J), I ∈ 0..=2nr, J ∈ 0..=2nx: even indices
/// on the grid lines, odd ones at the midpoints, without the cell centres (I, J both
/// odd).
struct Lattice {
    nr: usize,
    nx: usize,
    ni: usize,
    /// Node id at (I, J), row-major in J; `usize::MAX` at cell centres.
    id: Vec<usize>,
    coords: Vec<[f64; 3]>,
}

impl Lattice {
    fn new(r_lines: &[f64], x_lines: &[f64]) -> Self {
        let (nr, nx) = (r_lines.len() - 1, x_lines.len() - 1);
        let (ni, nj) = (2 * nr + 1, 2 * nx + 1);
        let mut id = vec![usize::MAX; ni * nj];
        let mut coords = Vec::with_capacity(ni * nj - nr * nx);
        let coord = |lines: &[f64], k: usize| {
            if k.is_multiple_of(2) {
                lines[k / 2]
            } else {
                0.5 * (lines[k / 2] + lines[k / 2 + 1])
            }
        };
        for j in 0..nj {
            for i in 0..ni {
                if i % 2 == 1 && j % 2 == 1 {
                    continue;
                }
                id[j * ni + i] = coords.len();
                coords.push([coord(r_lines, i), coord(x_lines, j), 0.0]);
            }
        }
        Lattice {
            nr,
            nx,
            ni,
            id,
            coords,
        }
    }

    fn at(&self, i: usize, j: usize) -> usize {
        self.id[j * self.ni + i]
    }

    /// Quad8 cells (corners counter-clockwise, then edge midpoints), radial index fastest.
    fn cells(&self) -> Vec<usize> {
        let at = |i, j| self.at(i, j);
        let mut cells = Vec::with_capacity(8 * self.nr * self.nx);
        for ex in 0..self.nx {
            for er in 0..self.nr {
                let (i, j) = (2 * er, 2 * ex);
                cells.extend_from_slice(&[
                    at(i, j),
                    at(i + 2, j),
                    at(i + 2, j + 2),
                    at(i, j + 2),
                    at(i + 1, j),
                    at(i + 2, j + 1),
                    at(i + 1, j + 2),
                    at(i, j + 1),
                ]);
            }
        }
        cells
    }

    /// Boundary edges as Line3 (end, end, middle), counter-clockwise with the cells:
    /// friction face (pad band or free, by the edge's mid radius), mid-plane, inner and
    /// outer rim; "pad_band" and "friction_face_free" exist even when empty.
    fn boundary_edges(&self, spec: &StripSpec, r_lines: &[f64]) -> BTreeMap<String, FaceSet> {
        let (nr, nx) = (self.nr, self.nx);
        let at = |i, j| self.at(i, j);
        let mut face_sets: BTreeMap<String, FaceSet> = BTreeMap::new();
        let mut push = |name: &str, f: [usize; 3]| {
            face_sets
                .entry(name.to_string())
                .or_default()
                .nodes
                .extend_from_slice(&f);
        };
        let band = spec.pad_band;
        for er in 0..nr {
            let i = 2 * er;
            let f = [at(i, 0), at(i + 2, 0), at(i + 1, 0)];
            push("friction_face", f);
            let rc = 0.5 * (r_lines[er] + r_lines[er + 1]);
            match band {
                Some((r1, r2)) if rc > r1 && rc < r2 => push("pad_band", f),
                _ => push("friction_face_free", f),
            }
            let jt = 2 * nx;
            push("mid_plane", [at(i + 2, jt), at(i, jt), at(i + 1, jt)]);
        }
        for ex in 0..nx {
            let j = 2 * ex;
            push("inner_rim", [at(0, j + 2), at(0, j), at(0, j + 1)]);
            let io = 2 * nr;
            push("outer_rim", [at(io, j), at(io, j + 2), at(io, j + 1)]);
        }
        for name in ["pad_band", "friction_face_free"] {
            face_sets.entry(name.to_string()).or_default();
        }
        face_sets
    }
}

/// Node sets named after the face sets: the sorted distinct node ids of each.
pub(crate) fn node_sets_of(face_sets: &BTreeMap<String, FaceSet>) -> BTreeMap<String, Vec<usize>> {
    face_sets
        .iter()
        .map(|(name, set)| {
            let mut v = set.nodes.clone();
            v.sort_unstable();
            v.dedup();
            (name.clone(), v)
        })
        .collect()
}

fn positive(key: &str, v: f64) -> Result<(), MeshError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(MeshError::input(
            key,
            format!("must be positive and finite, got {v}"),
        ))
    }
}

fn check_divisions(key: &str, d: Divisions) -> Result<(), MeshError> {
    match d {
        Divisions::Count(0) => Err(MeshError::input(key, "element count must be at least 1")),
        Divisions::Count(_) => Ok(()),
        Divisions::Size(h) => positive(key, h),
    }
}

fn validate(s: &StripSpec) -> Result<(), MeshError> {
    if !(s.r_inner.is_finite() && s.r_inner >= 0.0) {
        return Err(MeshError::input(
            "disc.inner_radius",
            format!("must be finite and non-negative, got {}", s.r_inner),
        ));
    }
    positive("disc.outer_radius", s.r_outer)?;
    if s.r_outer <= s.r_inner {
        return Err(MeshError::input(
            "disc.outer_radius",
            format!(
                "outer radius {} must exceed the inner radius {}",
                s.r_outer, s.r_inner
            ),
        ));
    }
    positive("disc.half_thickness", s.half_thickness)?;
    check_divisions("mesh.radial", s.radial)?;
    check_divisions("mesh.axial", s.axial)?;
    if !(s.axial_grading.is_finite() && s.axial_grading > 0.0) {
        return Err(MeshError::input(
            "mesh.axial_grading",
            format!("must be positive and finite, got {}", s.axial_grading),
        ));
    }
    if let Some((r1, r2)) = s.pad_band {
        crate::check_pad_band(s.r_inner, s.r_outer, r1, r2)?;
    }
    Ok(())
}

/// Split `total` elements over segments of the given lengths in proportion to length,
/// at least one per segment: floors first, then the largest remainders get the rest (or,
/// when the minimum of one pushed the sum over `total`, the smallest give one back).
pub(crate) fn distribute(total: usize, lengths: &[f64]) -> Vec<usize> {
    let sum: f64 = lengths.iter().sum();
    let total = total.max(lengths.len());
    let ideal: Vec<f64> = lengths.iter().map(|l| total as f64 * l / sum).collect();
    let mut counts: Vec<usize> = ideal.iter().map(|x| (x.floor() as usize).max(1)).collect();
    let rem = |c: &[usize], k: usize| ideal[k] - c[k] as f64;
    while counts.iter().sum::<usize>() < total {
        let k = (0..counts.len())
            .max_by(|&a, &b| rem(&counts, a).total_cmp(&rem(&counts, b)))
            .unwrap_or(0);
        counts[k] += 1;
    }
    while counts.iter().sum::<usize>() > total {
        let k = (0..counts.len())
            .filter(|&k| counts[k] > 1)
            .min_by(|&a, &b| rem(&counts, a).total_cmp(&rem(&counts, b)));
        match k {
            Some(k) => counts[k] -= 1,
            None => break,
        }
    }
    counts
}

fn count_for(key: &str, len: f64, h: f64) -> Result<usize, MeshError> {
    let n = (len / h * (1.0 - 1e-12)).ceil().max(1.0);
    if n > 1e7 {
        return Err(MeshError::input(
            key,
            format!("element size {h} gives {n:.0} elements"),
        ));
    }
    Ok(n as usize)
}

fn radial_lines(s: &StripSpec) -> Result<Vec<f64>, MeshError> {
    let mut breaks = vec![s.r_inner];
    if let Some((r1, r2)) = s.pad_band {
        breaks.extend([r1, r2]);
    }
    breaks.push(s.r_outer);
    breaks.dedup();
    let lengths: Vec<f64> = breaks.windows(2).map(|w| w[1] - w[0]).collect();
    let counts = match s.radial {
        Divisions::Count(n) => distribute(n, &lengths),
        Divisions::Size(h) => lengths
            .iter()
            .map(|&l| count_for("mesh.radial", l, h))
            .collect::<Result<_, _>>()?,
    };
    let mut lines = vec![s.r_inner];
    for (w, &n) in breaks.windows(2).zip(&counts) {
        for k in 1..n {
            lines.push(w[0] + (w[1] - w[0]) * k as f64 / n as f64);
        }
        lines.push(w[1]); // exact band line
    }
    Ok(lines)
}

fn axial_lines(s: &StripSpec) -> Result<Vec<f64>, MeshError> {
    let t = s.half_thickness;
    let n = match s.axial {
        Divisions::Count(n) => n,
        Divisions::Size(h) => count_for("mesh.axial", t, h)?,
    };
    let q = if n > 1 {
        s.axial_grading.powf(1.0 / (n - 1) as f64)
    } else {
        1.0
    };
    let sizes: Vec<f64> = (0..n).map(|k| q.powi(k as i32)).collect();
    let sum: f64 = sizes.iter().sum();
    let mut lines = vec![0.0];
    let mut acc = 0.0;
    for h in &sizes[..n - 1] {
        acc += h;
        lines.push(t * acc / sum);
    }
    lines.push(t);
    Ok(lines)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::{Shape, QUAD8_NODES};
    use crate::FaceKind;

    fn spec() -> StripSpec {
        StripSpec {
            r_inner: 0.040,
            r_outer: 0.125,
            half_thickness: 0.003,
            radial: Divisions::Count(20),
            axial: Divisions::Count(2),
            pad_band: Some((0.0425, 0.0675)),
            axial_grading: 1.0,
        }
    }

    fn polygon_area(m: &Mesh, c: &[usize]) -> f64 {
        // Boundary of a straight-sided Quad8: corners and mid-sides in cyclic order.
        let ring = [c[0], c[4], c[1], c[5], c[2], c[6], c[3], c[7]];
        let mut a = 0.0;
        for k in 0..8 {
            let (p, q) = (m.coords[ring[k]], m.coords[ring[(k + 1) % 8]]);
            a += p[0] * q[1] - q[0] * p[1];
        }
        0.5 * a
    }

    fn min_det(m: &Mesh) -> f64 {
        let mut dn = [[0.0; 3]; 8];
        let mut worst = f64::INFINITY;
        for c in m.cell_iter() {
            for p in QUAD8_NODES {
                Shape::Quad8.gradients([p[0], p[1], 0.0], &mut dn);
                let mut j = [[0.0; 2]; 2];
                for (i, &n) in c.iter().enumerate() {
                    for (a, row) in j.iter_mut().enumerate() {
                        for (b, v) in row.iter_mut().enumerate() {
                            *v += m.coords[n][a] * dn[i][b];
                        }
                    }
                }
                worst = worst.min(j[0][0] * j[1][1] - j[0][1] * j[1][0]);
            }
        }
        worst
    }

    #[test]
    fn counts_area_and_jacobians() {
        let m = strip(&spec()).unwrap();
        let (nr, nx) = (20, 2);
        assert_eq!(m.num_cells(), nr * nx);
        assert_eq!(m.num_nodes(), (2 * nr + 1) * (2 * nx + 1) - nr * nx);
        let area: f64 = m.cell_iter().map(|c| polygon_area(&m, c)).sum();
        assert!((area - 0.085 * 0.003).abs() < 1e-15, "area {area}");
        assert!(min_det(&m) > 0.0);
        // Every node is used by a cell.
        let mut used = vec![false; m.num_nodes()];
        m.cells.iter().for_each(|&n| used[n] = true);
        assert!(used.iter().all(|&u| u));
    }

    #[test]
    fn band_lines_are_exact_and_sets_consistent() {
        let m = strip(&spec()).unwrap();
        let k = FaceKind::Line3;
        for r in [0.0425, 0.0675] {
            assert!(
                m.coords.iter().any(|p| p[0] == r && p[1] == 0.0),
                "line {r}"
            );
        }
        let fs = |n: &str| m.face_sets[n].len(k);
        assert_eq!(fs("friction_face"), 20);
        assert_eq!(fs("mid_plane"), 20);
        assert_eq!(fs("inner_rim"), 2);
        assert_eq!(fs("outer_rim"), 2);
        assert_eq!(fs("pad_band") + fs("friction_face_free"), 20);
        // Band length 25 mm of 85 mm → 6 of 20 elements (5.88 rounded), plus one each
        // for the 2.5 mm inner segment.
        let band_len: f64 = m
            .faces("pad_band")
            .unwrap()
            .map(|f| (m.coords[f[1]][0] - m.coords[f[0]][0]).abs())
            .sum();
        assert!((band_len - 0.025).abs() < 1e-15);
        for f in m.faces("pad_band").unwrap() {
            for &n in f {
                let p = m.coords[n];
                assert!(p[1] == 0.0 && p[0] >= 0.0425 && p[0] <= 0.0675);
            }
            // middle node is the midpoint
            let mid = 0.5 * (m.coords[f[0]][0] + m.coords[f[1]][0]);
            assert!((m.coords[f[2]][0] - mid).abs() < 1e-16);
        }
        assert_eq!(m.node_sets["pad_band"].len(), 2 * fs("pad_band") + 1);
        assert_eq!(m.node_sets["friction_face"].len(), 41);
        assert_eq!(m.node_sets["inner_rim"].len(), 5);
        for (name, ids) in &m.node_sets {
            assert!(ids.windows(2).all(|w| w[0] < w[1]), "{name} sorted unique");
            assert_eq!(Some(ids.clone()), m.face_set_nodes(name));
        }
        // Friction-face edges run in +r (outward normal −x), mid-plane in −r.
        let f = m.faces("friction_face").unwrap().next().unwrap();
        assert!(m.coords[f[1]][0] > m.coords[f[0]][0]);
        let f = m.faces("mid_plane").unwrap().next().unwrap();
        assert!(m.coords[f[1]][0] < m.coords[f[0]][0]);
    }

    #[test]
    fn sizes_and_grading() {
        let mut s = spec();
        s.radial = Divisions::Size(0.005);
        s.axial = Divisions::Size(0.0005);
        s.axial_grading = 4.0;
        let m = strip(&s).unwrap();
        // Segments 2.5, 25, 57.5 mm → 1 + 5 + 12 = 18 radial, 6 axial.
        assert_eq!(m.num_cells(), 18 * 6);
        let mut xs: Vec<f64> = m.coords.iter().map(|p| p[1]).collect();
        xs.sort_by(f64::total_cmp);
        xs.dedup();
        // Corner lines are every second distinct x (mid-sides between).
        let lines: Vec<f64> = xs.iter().step_by(2).copied().collect();
        assert_eq!(lines.len(), 7);
        let first = lines[1] - lines[0];
        let last = lines[6] - lines[5];
        assert!(
            (last / first - 4.0).abs() < 1e-9,
            "grading {}",
            last / first
        );
        assert!((lines[6] - 0.003).abs() < 1e-18);
        assert!(min_det(&m) > 0.0);
        let area: f64 = m.cell_iter().map(|c| polygon_area(&m, c)).sum();
        assert!((area - 0.085 * 0.003).abs() < 1e-15);
    }

    #[test]
    fn count_distribution_and_degenerate_band() {
        assert_eq!(distribute(20, &[2.5, 25.0, 57.5]), vec![1, 6, 13]);
        assert_eq!(distribute(2, &[1.0, 1.0, 1.0]), vec![1, 1, 1]);
        // Band touching the inner rim: two segments only.
        let mut s = spec();
        s.pad_band = Some((0.040, 0.065));
        s.radial = Divisions::Count(1);
        let m = strip(&s).unwrap();
        assert_eq!(m.num_cells(), 2 * 2);
        assert_eq!(m.face_sets["pad_band"].len(FaceKind::Line3), 1);
        // No band: everything is free.
        s.pad_band = None;
        let m = strip(&s).unwrap();
        assert!(m.face_sets["pad_band"].is_empty());
        assert_eq!(
            m.face_sets["friction_face_free"],
            m.face_sets["friction_face"]
        );
    }

    #[test]
    fn bad_input_is_reported_with_its_key() {
        let key = |s: StripSpec| match strip(&s) {
            Err(MeshError::Input { key, .. }) => key,
            other => panic!("expected an input error, got {other:?}"),
        };
        let mut s = spec();
        s.r_outer = 0.03;
        assert_eq!(key(s), "disc.outer_radius");
        let mut s = spec();
        s.r_inner = -1.0;
        assert_eq!(key(s), "disc.inner_radius");
        let mut s = spec();
        s.half_thickness = 0.0;
        assert_eq!(key(s), "disc.half_thickness");
        let mut s = spec();
        s.radial = Divisions::Count(0);
        assert_eq!(key(s), "mesh.radial");
        let mut s = spec();
        s.axial = Divisions::Size(-1.0);
        assert_eq!(key(s), "mesh.axial");
        let mut s = spec();
        s.axial = Divisions::Size(f64::NAN);
        assert_eq!(key(s), "mesh.axial");
        let mut s = spec();
        s.pad_band = Some((0.1, 0.13));
        assert_eq!(key(s), "pad");
        let mut s = spec();
        s.pad_band = Some((0.07, 0.06));
        assert_eq!(key(s), "pad");
        let mut s = spec();
        s.axial_grading = 0.0;
        assert_eq!(key(s), "mesh.axial_grading");
        let mut s = spec();
        s.axial_grading = f64::INFINITY;
        assert_eq!(key(s), "mesh.axial_grading");
        let mut s = spec();
        s.radial = Divisions::Size(1e-12);
        assert_eq!(key(s), "mesh.radial");
    }
}
