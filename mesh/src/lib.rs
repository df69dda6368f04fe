//! Meshes for brakefe: the data structure shared by every crate, the structured strip
//! mesher, the vented-sector mesher, quality metrics, and the element-geometry layer:
//! reference shapes ([`shape`]), Gauss rules ([`quadrature`]), the isoparametric map
//! ([`mapping`]) and its inverse, point location ([`locate`]).
//!
//! Glossary
//! - `dim`: spatial dimension (2 for the r–x strip, 3 for the sector).
//! - node: a point `[f64; 3]` (z = 0 in 2D). In the strip, coordinate 0 is the radius r
//!   and coordinate 1 the axial position x (0 = friction face).
//! - cell: a quadratic element, `Quad8` (8-node serendipity), `Hex20` (20-node
//!   serendipity), `Tri6` (6-node triangle) or `Tet10` (10-node tetrahedron). Node order
//!   is the VTK order (see [`CellKind`]). A mesh holds cells of one kind.
//! - face: a boundary entity of a cell, `Line3` in 2D, `Quad8` (of a Hex20) or `Tri6` (of
//!   a Tet10) in 3D, stored as its node ids in the order of the face kind (corners first,
//!   then mid-side nodes).
//! - set: a named list of nodes (`node_sets`) or faces (`face_sets`); boundary conditions
//!   are data on these names.

pub mod import;
pub mod locate;
pub mod mapping;
pub mod quadrature;
pub mod quality;
pub mod sector;
pub mod shape;
pub mod simplex;
pub mod strip;

use std::collections::BTreeMap;

/// The quadratic cell kinds brakefe meshes with.
///
/// Node order (the VTK order, which is also the solver's canonical order):
/// - `Quad8`: corners 0–3 counter-clockwise, then mid-side nodes 4 (0–1), 5 (1–2),
///   6 (2–3), 7 (3–0).
/// - `Hex20`: bottom corners 0–3, top corners 4–7, bottom mid-sides 8 (0–1), 9 (1–2),
///   10 (2–3), 11 (3–0), top mid-sides 12 (4–5), 13 (5–6), 14 (6–7), 15 (7–4), vertical
///   mid-sides 16 (0–4), 17 (1–5), 18 (2–6), 19 (3–7).
/// - `Tri6`: corners 0–2 counter-clockwise, then mid-side nodes 3 (0–1), 4 (1–2), 5 (2–0).
/// - `Tet10`: corners 0–3 with (x₁ − x₀) × (x₂ − x₀) · (x₃ − x₀) > 0, then mid-side
///   nodes 4 (0–1), 5 (1–2), 6 (2–0), 7 (0–3), 8 (1–3), 9 (2–3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CellKind {
    Quad8,
    Hex20,
    Tri6,
    Tet10,
}

impl CellKind {
    pub const fn nodes(self) -> usize {
        match self {
            CellKind::Quad8 => 8,
            CellKind::Hex20 => 20,
            CellKind::Tri6 => 6,
            CellKind::Tet10 => 10,
        }
    }
    /// Corner nodes, the first local nodes of a cell (the linear cell's nodes).
    pub const fn corners(self) -> usize {
        match self {
            CellKind::Quad8 => 4,
            CellKind::Hex20 => 8,
            CellKind::Tri6 => 3,
            CellKind::Tet10 => 4,
        }
    }
    pub const fn dim(self) -> usize {
        match self {
            CellKind::Quad8 | CellKind::Tri6 => 2,
            CellKind::Hex20 | CellKind::Tet10 => 3,
        }
    }
    pub const fn face_kind(self) -> FaceKind {
        match self {
            CellKind::Quad8 | CellKind::Tri6 => FaceKind::Line3,
            CellKind::Hex20 => FaceKind::Quad8,
            CellKind::Tet10 => FaceKind::Tri6,
        }
    }
}

/// Boundary face kinds. `Line3` order: end 0, end 1, middle. `Quad8` and `Tri6` order as
/// the cells of that name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FaceKind {
    Line3,
    Quad8,
    Tri6,
}

impl FaceKind {
    pub const fn nodes(self) -> usize {
        match self {
            FaceKind::Line3 => 3,
            FaceKind::Quad8 => 8,
            FaceKind::Tri6 => 6,
        }
    }
}

/// A named set of boundary faces, all of one kind, flat node ids.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FaceSet {
    /// `nodes.len() == count * kind.nodes()`.
    pub nodes: Vec<usize>,
}

impl FaceSet {
    pub fn iter(&self, kind: FaceKind) -> impl Iterator<Item = &[usize]> {
        self.nodes.chunks_exact(kind.nodes())
    }
    pub fn len(&self, kind: FaceKind) -> usize {
        self.nodes.len() / kind.nodes()
    }
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }
}

/// An unstructured mesh of one quadratic cell kind.
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    pub kind: CellKind,
    pub coords: Vec<[f64; 3]>,
    /// Flat connectivity, `kind.nodes()` ids per cell.
    pub cells: Vec<usize>,
    pub node_sets: BTreeMap<String, Vec<usize>>,
    pub face_sets: BTreeMap<String, FaceSet>,
}

impl Mesh {
    pub fn dim(&self) -> usize {
        self.kind.dim()
    }
    pub fn num_nodes(&self) -> usize {
        self.coords.len()
    }
    pub fn num_cells(&self) -> usize {
        self.cells.len() / self.kind.nodes()
    }
    pub fn cell(&self, e: usize) -> &[usize] {
        let n = self.kind.nodes();
        &self.cells[e * n..(e + 1) * n]
    }
    pub fn cell_iter(&self) -> impl Iterator<Item = &[usize]> {
        self.cells.chunks_exact(self.kind.nodes())
    }
    pub fn face_kind(&self) -> FaceKind {
        self.kind.face_kind()
    }
    /// Faces of a named set, or `None` if the set does not exist.
    pub fn faces(&self, name: &str) -> Option<impl Iterator<Item = &[usize]>> {
        let kind = self.face_kind();
        self.face_sets.get(name).map(|s| s.iter(kind))
    }
    /// Distinct node ids used by a face set, sorted.
    pub fn face_set_nodes(&self, name: &str) -> Option<Vec<usize>> {
        let set = self.face_sets.get(name)?;
        let mut v = set.nodes.clone();
        v.sort_unstable();
        v.dedup();
        Some(v)
    }
}

/// Errors of the meshers, naming the offending input.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum MeshError {
    #[error("invalid mesh input `{key}`: {reason}")]
    Input { key: String, reason: String },
    #[error("element {element} is inverted or degenerate (min det J = {min_det:.3e})")]
    Inverted { element: usize, min_det: f64 },
    #[error("meshing failed: {0}")]
    Failed(String),
}

/// Check a pad band [r1, r2] against the disc [r_inner, r_outer] (key `pad`).
pub fn check_pad_band(r_inner: f64, r_outer: f64, r1: f64, r2: f64) -> Result<(), MeshError> {
    if !(r1.is_finite() && r2.is_finite() && r1 < r2) {
        return Err(MeshError::input(
            "pad",
            format!("pad band [{r1}, {r2}] must have r1 < r2"),
        ));
    }
    if r1 < r_inner || r2 > r_outer {
        return Err(MeshError::input(
            "pad",
            format!("pad band [{r1}, {r2}] lies outside the disc [{r_inner}, {r_outer}]"),
        ));
    }
    Ok(())
}

impl MeshError {
    pub fn input(key: impl Into<String>, reason: impl Into<String>) -> Self {
        MeshError::Input {
            key: key.into(),
            reason: reason.into(),
        }
    }
}
