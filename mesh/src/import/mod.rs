//! Mesh import and export: Gmsh `.msh` 4.1 (ASCII and binary, [`gmsh`]) and Abaqus /
//! CalculiX `.inp` ([`inp`]), both read into a [`Mesh`] in brakefe's (VTK) node order
//! with the file's named sets, and written back by [`mod@write`].
//!
//! Glossary
//! - tag / id: the number a file gives a node or element (any positive integer, not
//!   necessarily dense); `node_ids[i]` and `cell_ids[e]` keep them for messages and export.
//! - cell: an element of the mesh's dimension (Tri6, Quad8 in 2D; Tet10, Hex20 in 3D);
//!   one cell kind per mesh (mixed meshes are refused with the two kinds named).
//! - face: a boundary element (Line3 in 2D; Tri6, Quad8 in 3D), matched to the face of
//!   a cell with the same corner nodes and stored in that cell's outward order
//!   ([`crate::shape::cell_faces`]); a face shared by two cells takes the first.
//! - sets: `node_sets` (by name), `face_sets` (by name), and [`ImportedMesh::cell_sets`]
//!   (cell indices by name, Gmsh physical groups of the mesh's dimension or `*ELSET`).
//!
//! Checks common to both readers (`build`): every referenced node defined, no duplicate
//! node or element ids, 2D meshes in the plane z = 0, no inverted or degenerate cell
//! (det J > 0 at the nodes and Gauss points), faces that match a cell face node for node.
//! Nodes that no cell uses are dropped (they would make the conduction matrix singular).

pub mod gmsh;
pub mod inp;
pub mod write;

use crate::shape::cell_faces;
use crate::{CellKind, FaceSet, Mesh};
use std::collections::{BTreeMap, HashMap};
use std::path::Path;

/// An imported mesh: the mesh, its element sets and the file's ids.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportedMesh {
    pub mesh: Mesh,
    /// Cell indices (ascending) by set name.
    pub cell_sets: BTreeMap<String, Vec<usize>>,
    /// File id of each mesh node.
    pub node_ids: Vec<u64>,
    /// File id of each cell.
    pub cell_ids: Vec<u64>,
}

/// A reading error: the file, where in it (line, byte offset or entity) and what is
/// wrong.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}: {at}: {reason}")]
pub struct ImportError {
    pub file: String,
    /// `line 12`, `byte 4711`, `element 17`, `node 3`, `set "hub"` …
    pub at: String,
    pub reason: String,
}

impl ImportError {
    pub(crate) fn new(file: &str, at: impl Into<String>, reason: impl Into<String>) -> Self {
        ImportError {
            file: file.to_string(),
            at: at.into(),
            reason: reason.into(),
        }
    }
}

/// Read a mesh file by its extension: `.msh` (Gmsh 4.1) or `.inp` (Abaqus/CalculiX).
pub fn read_mesh(path: &Path) -> Result<ImportedMesh, ImportError> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path)
        .map_err(|e| ImportError::new(&name, "file", format!("cannot read: {e}")))?;
    match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("msh") => gmsh::parse(&name, &bytes),
        Some(e) if e.eq_ignore_ascii_case("inp") => inp::parse(&name, &bytes),
        _ => Err(ImportError::new(
            &name,
            "file name",
            "unknown mesh format: the extension must be .msh (Gmsh 4.1) or .inp (Abaqus/CalculiX)",
        )),
    }
}

/// One element as read: file id, where it was read (a position the reader's `locate`
/// turns into `line N` / `byte N` only for a message, so reading stays linear in the
/// file size), node ids in brakefe order.
#[derive(Clone, Debug)]
pub(crate) struct RawElement {
    pub id: u64,
    pub at: usize,
    pub nodes: Vec<u64>,
}

/// Everything a reader collected, in file ids, before the common checks.
#[derive(Debug, Default)]
pub(crate) struct Raw {
    /// (id, coordinates, where read).
    pub nodes: Vec<(u64, [f64; 3], usize)>,
    pub kind: Option<CellKind>,
    pub cells: Vec<RawElement>,
    /// Face sets: name → faces (node ids in brakefe order of the face kind, or only the
    /// corners when `corner_only`), where read.
    pub faces: BTreeMap<String, Vec<RawElement>>,
    /// Cell sets by name: cell file ids.
    pub cell_sets: BTreeMap<String, Vec<u64>>,
    /// Node sets by name: node file ids.
    pub node_sets: BTreeMap<String, Vec<u64>>,
}

/// Map from file ids to indices: a dense table when the ids are compact, else a hash map.
pub(crate) enum IdMap {
    Dense(Vec<usize>),
    Sparse(HashMap<u64, usize>),
}

impl IdMap {
    /// Build from ids in order; `Err(id)` for the first duplicate.
    pub fn new(ids: impl Iterator<Item = u64> + Clone, count: usize) -> Result<IdMap, u64> {
        let max = ids.clone().max().unwrap_or(0);
        if max <= 4 * count as u64 + 1024 {
            let mut v = vec![usize::MAX; max as usize + 1];
            for (i, id) in ids.enumerate() {
                let slot = &mut v[id as usize];
                if *slot != usize::MAX {
                    return Err(id);
                }
                *slot = i;
            }
            Ok(IdMap::Dense(v))
        } else {
            let mut m = HashMap::with_capacity(count);
            for (i, id) in ids.enumerate() {
                if m.insert(id, i).is_some() {
                    return Err(id);
                }
            }
            Ok(IdMap::Sparse(m))
        }
    }
    pub fn get(&self, id: u64) -> Option<usize> {
        match self {
            IdMap::Dense(v) => v.get(id as usize).copied().filter(|&i| i != usize::MAX),
            IdMap::Sparse(m) => m.get(&id).copied(),
        }
    }
}

/// The checks and renumbering common to both readers: `Raw` (file ids) → `ImportedMesh`;
/// `locate` turns a recorded position into `line N` / `byte N`.
pub(crate) fn build(
    file: &str,
    raw: Raw,
    locate: &dyn Fn(usize) -> String,
) -> Result<ImportedMesh, ImportError> {
    let err = |at: &str, reason: String| ImportError::new(file, at, reason);
    let kind = raw.kind.ok_or_else(|| {
        err(
            "elements",
            "no Tri6, Quad8, Tet10 or Hex20 cells in the file".into(),
        )
    })?;
    let node_index = IdMap::new(raw.nodes.iter().map(|n| n.0), raw.nodes.len())
        .map_err(|id| err(&format!("node {id}"), "node id defined twice".into()))?;
    IdMap::new(raw.cells.iter().map(|c| c.id), raw.cells.len())
        .map_err(|id| err(&format!("element {id}"), "element id defined twice".into()))?;
    // cells in file node indices; keep only the nodes cells use, in file order
    let mut file_cells = Vec::with_capacity(raw.cells.len() * kind.nodes());
    let mut used = vec![usize::MAX; raw.nodes.len()];
    for c in &raw.cells {
        for &id in &c.nodes {
            let i = node_index.get(id).ok_or_else(|| {
                err(
                    &locate(c.at),
                    format!("element {} uses node {id}, which is not defined", c.id),
                )
            })?;
            used[i] = 0;
            file_cells.push(i);
        }
    }
    let mut order: Vec<usize> = Vec::new();
    for (i, u) in used.iter_mut().enumerate() {
        if *u == 0 {
            *u = order.len();
            order.push(i);
        }
    }
    let cells: Vec<usize> = file_cells.iter().map(|&i| used[i]).collect();
    let dim = kind.dim();
    let mut coords = Vec::with_capacity(order.len());
    for &i in &order {
        let (id, x, at) = &raw.nodes[i];
        if x.iter().any(|v| !v.is_finite()) {
            return Err(err(
                &locate(*at),
                format!("node {id} has a non-finite coordinate {x:?}"),
            ));
        }
        if dim == 2 && x[2] != 0.0 {
            return Err(err(
                &locate(*at),
                format!(
                    "node {id} has z = {} but a 2D mesh must lie in the plane z = 0",
                    x[2]
                ),
            ));
        }
        coords.push(*x);
    }
    let node_ids: Vec<u64> = order.iter().map(|&i| raw.nodes[i].0).collect();
    let cell_ids: Vec<u64> = raw.cells.iter().map(|c| c.id).collect();
    let mut mesh = Mesh {
        kind,
        coords,
        cells,
        node_sets: BTreeMap::new(),
        face_sets: BTreeMap::new(),
    };
    if let Err(crate::MeshError::Inverted { element, min_det }) =
        crate::quality::check_not_inverted(&mesh)
    {
        return Err(err(
            &locate(raw.cells[element].at),
            format!(
                "element {} is inverted or degenerate (min det J = {min_det:.3e}); \
                 check its node order ({kind:?} corners must be counter-clockwise in 2D, \
                 positively oriented in 3D)",
                cell_ids[element]
            ),
        ));
    }
    let to_mesh = |id: u64| {
        node_index
            .get(id)
            .map(|i| used[i])
            .filter(|&m| m != usize::MAX)
    };
    for (name, ids) in &raw.node_sets {
        let mut v = Vec::with_capacity(ids.len());
        for &id in ids {
            match to_mesh(id) {
                Some(m) => v.push(m),
                None if node_index.get(id).is_some() => {} // a node no cell uses
                None => {
                    return Err(err(
                        &format!("set \"{name}\""),
                        format!("node {id} is not defined"),
                    ))
                }
            }
        }
        v.sort_unstable();
        v.dedup();
        mesh.node_sets.insert(name.clone(), v);
    }
    let faces = if raw.faces.values().any(|l| !l.is_empty()) {
        // only cell faces whose corners all lie on some face element are candidates
        let mut mask = vec![false; mesh.num_nodes()];
        for f in raw.faces.values().flatten() {
            for &id in &f.nodes {
                if let Some(m) = to_mesh(id) {
                    mask[m] = true;
                }
            }
        }
        Some(FaceFinder::restricted(&mesh, Some(&mask)))
    } else {
        None
    };
    for (name, list) in &raw.faces {
        let mut set = FaceSet::default();
        for f in list {
            let ids: Option<Vec<usize>> = f.nodes.iter().map(|&id| to_mesh(id)).collect();
            let ids = ids.ok_or_else(|| {
                err(
                    &locate(f.at),
                    format!("face element {} uses a node no cell has", f.id),
                )
            })?;
            let face = faces
                .as_ref()
                .and_then(|f| f.find(&mesh, &ids))
                .ok_or_else(|| {
                    err(
                        &locate(f.at),
                        format!(
                            "face element {} (nodes {:?}) is not a face of any {kind:?} cell",
                            f.id, f.nodes
                        ),
                    )
                })?;
            set.nodes.extend(face);
        }
        if !mesh.node_sets.contains_key(name) {
            let mut v = set.nodes.clone();
            v.sort_unstable();
            v.dedup();
            mesh.node_sets.insert(name.clone(), v);
        }
        mesh.face_sets.insert(name.clone(), set);
    }
    let cell_index = IdMap::new(cell_ids.iter().copied(), cell_ids.len())
        .map_err(|id| err(&format!("element {id}"), "element id defined twice".into()))?;
    let mut cell_sets = BTreeMap::new();
    for (name, ids) in &raw.cell_sets {
        let mut v = Vec::with_capacity(ids.len());
        for &id in ids {
            v.push(cell_index.get(id).ok_or_else(|| {
                err(
                    &format!("set \"{name}\""),
                    format!("element {id} is not a {kind:?} cell of the mesh"),
                )
            })?);
        }
        v.sort_unstable();
        v.dedup();
        cell_sets.insert(name.clone(), v);
    }
    Ok(ImportedMesh {
        mesh,
        cell_sets,
        node_ids,
        cell_ids,
    })
}

/// Lookup of cell faces by their sorted corner nodes.
pub(crate) struct FaceFinder {
    map: HashMap<[usize; 4], (usize, usize)>,
    ncorner: usize,
}

/// Sorted corner ids padded with `usize::MAX`: the key of a face.
fn face_key(corners: &[usize]) -> [usize; 4] {
    let mut k = [usize::MAX; 4];
    k[..corners.len()].copy_from_slice(corners);
    k.sort_unstable();
    k
}

impl FaceFinder {
    /// Every cell face.
    pub fn new(mesh: &Mesh) -> Self {
        Self::restricted(mesh, None)
    }

    /// The cell faces whose corners are all in `mask` (all faces for `None`).
    pub fn restricted(mesh: &Mesh, mask: Option<&[bool]>) -> Self {
        let local = cell_faces(mesh.kind);
        let ncorner = match mesh.kind {
            CellKind::Quad8 | CellKind::Tri6 => 2,
            CellKind::Tet10 => 3,
            CellKind::Hex20 => 4,
        };
        let mut map = HashMap::new();
        for (e, cell) in mesh.cell_iter().enumerate() {
            for (k, f) in local.iter().enumerate() {
                let mut c = [0usize; 4];
                for (slot, &l) in c.iter_mut().zip(&f[..ncorner]) {
                    *slot = cell[l];
                }
                if mask.is_some_and(|m| c[..ncorner].iter().any(|&p| !m[p])) {
                    continue;
                }
                map.entry(face_key(&c[..ncorner])).or_insert((e, k));
            }
        }
        FaceFinder { map, ncorner }
    }

    /// The cell face with the corners of `ids` (corners first, then mid-sides, as every
    /// face kind stores them), in the cell's outward order; `None` if there is none or
    /// its mid-side nodes differ.
    pub fn find(&self, mesh: &Mesh, ids: &[usize]) -> Option<Vec<usize>> {
        if ids.len() < self.ncorner {
            return None;
        }
        let &(e, k) = self.map.get(&face_key(&ids[..self.ncorner]))?;
        let cell = mesh.cell(e);
        let face: Vec<usize> = cell_faces(mesh.kind)[k].iter().map(|&l| cell[l]).collect();
        let mut a = face.clone();
        let mut b = ids.to_vec();
        a.sort_unstable();
        b.sort_unstable();
        (a == b).then_some(face)
    }

    /// (cell, local face index) of the face with these corners, if any.
    pub fn owner(&self, corners: &[usize]) -> Option<(usize, usize)> {
        if corners.len() < self.ncorner {
            return None;
        }
        self.map.get(&face_key(&corners[..self.ncorner])).copied()
    }
}

#[cfg(test)]
mod tests;
