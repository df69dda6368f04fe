//! Export of a mesh with its sets to Gmsh MSH 4.1 (ASCII or binary) and to Abaqus /
//! CalculiX `.inp`, in the files' own node orders; [`super::gmsh`] and [`super::inp`]
//! read them back to the same mesh (tested on the strip and the sector).
//!
//! MSH layout: the cells are split into one entity of the mesh's dimension per distinct
//! combination of cell sets they belong to (so overlapping cell sets stay exact); each
//! face set is an entity of dimension − 1 holding its faces; a node set is written as a
//! dimension-0 entity of point elements only when it differs from the nodes of the
//! face or cell set of the same name (the reader merges the nodes of all groups of one
//! name). Node and element tags are the mesh indices + 1.
//!
//! INP layout: `*NODE`, one `*ELEMENT` block (CPS8, CPS6, C3D20 or C3D10; ≤ 16 numbers
//! per line, continued after a trailing comma), `*NSET` per node set, `*ELSET` per cell
//! set, `*SURFACE, TYPE=ELEMENT` per face set with element-face labels S1…S6 (local face
//! k of [`crate::shape::cell_faces`] is label S(k+1) for every kind).

use super::gmsh::{GMSH_TO_VTK_HEX20, GMSH_TO_VTK_TET10};
use super::FaceFinder;
use crate::{CellKind, Mesh};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// Numbers in ASCII tokens or binary little-endian bytes.
struct Out {
    binary: bool,
    buf: Vec<u8>,
}

impl Out {
    fn text(&mut self, s: &str) {
        self.buf.extend_from_slice(s.as_bytes());
    }
    fn size(&mut self, v: u64) {
        if self.binary {
            self.buf.extend_from_slice(&v.to_le_bytes());
        } else {
            self.text(&format!("{v} "));
        }
    }
    fn int(&mut self, v: i32) {
        if self.binary {
            self.buf.extend_from_slice(&v.to_le_bytes());
        } else {
            self.text(&format!("{v} "));
        }
    }
    fn double(&mut self, v: f64) {
        if self.binary {
            self.buf.extend_from_slice(&v.to_le_bytes());
        } else {
            // shortest representation that round-trips exactly
            self.text(&format!("{v:?} "));
        }
    }
    fn nl(&mut self) {
        if !self.binary {
            if self.buf.last() == Some(&b' ') {
                self.buf.pop();
            }
            self.buf.push(b'\n');
        }
    }
}

/// Gmsh element type and brakefe → Gmsh node order of a cell or face kind.
fn gmsh_type(nodes: usize, dim: usize) -> (i32, Vec<usize>) {
    match (nodes, dim) {
        (1, _) => (15, vec![0]),
        (3, _) => (8, (0..3).collect()),
        (6, _) => (9, (0..6).collect()),
        (8, _) => (16, (0..8).collect()),
        (10, _) => (11, inverse(&GMSH_TO_VTK_TET10)),
        _ => (17, inverse(&GMSH_TO_VTK_HEX20)),
    }
}

/// `inv[g] = k` where `perm[k] = g`: brakefe node of Gmsh position g.
fn inverse(perm: &[usize]) -> Vec<usize> {
    let mut inv = vec![0; perm.len()];
    for (k, &g) in perm.iter().enumerate() {
        inv[g] = k;
    }
    inv
}

/// The element entities of an MSH file: (dim, entity tag, physical tags, type, element
/// node lists in brakefe order).
struct Entity {
    dim: usize,
    tag: i32,
    phys: Vec<i32>,
    nodes_per: usize,
    elements: Vec<Vec<usize>>,
    /// Element tags (cells: index + 1, so the reader's tag order is the mesh order).
    tags: Vec<u64>,
}

/// Gmsh MSH 4.1 text (`binary = false`) or binary bytes of `mesh` with its sets.
pub fn to_msh(mesh: &Mesh, cell_sets: &BTreeMap<String, Vec<usize>>, binary: bool) -> Vec<u8> {
    let dim = mesh.dim();
    let mut names: Vec<(usize, i32, String)> = Vec::new();
    let tag_of = |d: usize, name: &str, names: &mut Vec<(usize, i32, String)>| -> i32 {
        let t = names.len() as i32 + 1;
        names.push((d, t, name.to_string()));
        t
    };
    let mut entities: Vec<Entity> = Vec::new();
    // cells grouped by the combination of sets they belong to
    let mut member: Vec<Vec<i32>> = vec![Vec::new(); mesh.num_cells()];
    for (name, cells) in cell_sets {
        let t = tag_of(dim, name, &mut names);
        for &e in cells {
            member[e].push(t);
        }
    }
    let mut classes: BTreeMap<Vec<i32>, Vec<usize>> = BTreeMap::new();
    for (e, m) in member.into_iter().enumerate() {
        classes.entry(m).or_default().push(e);
    }
    for (k, (phys, cells)) in classes.into_iter().enumerate() {
        entities.push(Entity {
            dim,
            tag: k as i32 + 1,
            phys,
            nodes_per: mesh.kind.nodes(),
            elements: cells.iter().map(|&e| mesh.cell(e).to_vec()).collect(),
            tags: cells.iter().map(|&e| e as u64 + 1).collect(),
        });
    }
    let fk = mesh.face_kind();
    for (k, (name, set)) in mesh.face_sets.iter().enumerate() {
        let t = tag_of(dim - 1, name, &mut names);
        entities.push(Entity {
            dim: dim - 1,
            tag: k as i32 + 1,
            phys: vec![t],
            nodes_per: fk.nodes(),
            elements: set.iter(fk).map(<[usize]>::to_vec).collect(),
            tags: Vec::new(),
        });
    }
    let mut points = 0;
    for (name, nodes) in &mesh.node_sets {
        let implied = implied_nodes(mesh, cell_sets, name);
        if implied.as_ref() == Some(nodes) {
            continue;
        }
        points += 1;
        let t = tag_of(0, name, &mut names);
        entities.push(Entity {
            dim: 0,
            tag: points,
            phys: vec![t],
            nodes_per: 1,
            elements: nodes.iter().map(|&p| vec![p]).collect(),
            tags: Vec::new(),
        });
    }
    let mut o = Out {
        binary: false,
        buf: Vec::new(),
    };
    o.text(&format!("$MeshFormat\n4.1 {} 8\n", binary as u8));
    if binary {
        o.buf.extend_from_slice(&1i32.to_le_bytes());
        o.text("\n");
    }
    o.text("$EndMeshFormat\n$PhysicalNames\n");
    o.text(&format!("{}\n", names.len()));
    for (d, t, n) in &names {
        o.text(&format!("{d} {t} \"{n}\"\n"));
    }
    o.text("$EndPhysicalNames\n$Entities\n");
    o.binary = binary;
    write_entities(&mut o, &entities);
    o.binary = false;
    o.text("\n$EndEntities\n$Nodes\n");
    o.binary = binary;
    write_nodes(&mut o, mesh);
    o.binary = false;
    o.text("\n$EndNodes\n$Elements\n");
    o.binary = binary;
    write_elements(&mut o, &entities);
    o.binary = false;
    o.text("\n$EndElements\n");
    o.buf
}

/// Nodes the reader derives for `name` from the face and cell sets of that name.
fn implied_nodes(
    mesh: &Mesh,
    cell_sets: &BTreeMap<String, Vec<usize>>,
    name: &str,
) -> Option<Vec<usize>> {
    let mut v: Vec<usize> = Vec::new();
    let mut any = false;
    if let Some(f) = mesh.face_sets.get(name) {
        v.extend(&f.nodes);
        any = true;
    }
    if let Some(c) = cell_sets.get(name) {
        for &e in c {
            v.extend(mesh.cell(e));
        }
        any = true;
    }
    v.sort_unstable();
    v.dedup();
    any.then_some(v)
}

fn write_entities(o: &mut Out, entities: &[Entity]) {
    let count = |d: usize| entities.iter().filter(|e| e.dim == d).count() as u64;
    for d in 0..4 {
        o.size(count(d));
    }
    o.nl();
    for d in 0..4 {
        for e in entities.iter().filter(|e| e.dim == d) {
            o.int(e.tag);
            for _ in 0..if d == 0 { 3 } else { 6 } {
                o.double(0.0);
            }
            o.size(e.phys.len() as u64);
            for &p in &e.phys {
                o.int(p);
            }
            if d > 0 {
                o.size(0);
            }
            o.nl();
        }
    }
}

fn write_nodes(o: &mut Out, mesh: &Mesh) {
    let n = mesh.num_nodes() as u64;
    o.size(1);
    o.size(n);
    o.size(1);
    o.size(n);
    o.nl();
    o.int(mesh.dim() as i32);
    o.int(1);
    o.int(0);
    o.size(n);
    o.nl();
    for i in 0..n {
        o.size(i + 1);
        o.nl();
    }
    for x in &mesh.coords {
        for v in x {
            o.double(*v);
        }
        o.nl();
    }
}

fn write_elements(o: &mut Out, entities: &[Entity]) {
    let total: usize = entities.iter().map(|e| e.elements.len()).sum();
    o.size(entities.len() as u64);
    o.size(total as u64);
    o.size(1);
    o.size(total as u64);
    o.nl();
    let mut tag = entities.iter().map(|e| e.tags.len() as u64).sum::<u64>() + 1;
    for e in entities {
        let (etype, order) = gmsh_type(e.nodes_per, e.dim);
        o.int(e.dim as i32);
        o.int(e.tag);
        o.int(etype);
        o.size(e.elements.len() as u64);
        o.nl();
        for (k, el) in e.elements.iter().enumerate() {
            match e.tags.get(k) {
                Some(&t) => o.size(t),
                None => {
                    o.size(tag);
                    tag += 1;
                }
            }
            for &k in &order {
                o.size(el[k] as u64 + 1);
            }
            o.nl();
        }
    }
}

/// Abaqus element type written for a cell kind.
pub fn inp_type(kind: CellKind) -> &'static str {
    match kind {
        CellKind::Quad8 => "CPS8",
        CellKind::Tri6 => "CPS6",
        CellKind::Hex20 => "C3D20",
        CellKind::Tet10 => "C3D10",
    }
}

/// Ids `v + 1`, at most 16 per line, as `.inp` data lines.
fn id_lines(out: &mut String, ids: impl Iterator<Item = usize>) {
    let ids: Vec<usize> = ids.collect();
    for chunk in ids.chunks(16) {
        let line: Vec<String> = chunk.iter().map(|v| (v + 1).to_string()).collect();
        let _ = writeln!(out, "{}", line.join(", "));
    }
}

/// Abaqus/CalculiX `.inp` text of `mesh` with its sets (ids are indices + 1). `None`
/// if a face of a face set is not a face of any cell.
pub fn to_inp(mesh: &Mesh, cell_sets: &BTreeMap<String, Vec<usize>>) -> Option<String> {
    to_inp_as(
        mesh,
        cell_sets,
        &InpOptions {
            element_type: inp_type(mesh.kind),
            all_nodes: None,
            all_cells: None,
        },
    )
}

/// How [`to_inp_as`] labels the mesh: the element type, and optional names of a node
/// set of all nodes (`*NODE, NSET=`) and an element set of all cells (`*ELEMENT, ELSET=`).
#[derive(Clone, Copy, Debug)]
pub struct InpOptions<'a> {
    pub element_type: &'a str,
    pub all_nodes: Option<&'a str>,
    pub all_cells: Option<&'a str>,
}

/// [`to_inp`] with the element type and the all-node / all-cell sets of `options` (an
/// analysis deck picks the element type of its analysis: `DC3D20`, `CPS8`, `CAX8`…).
pub fn to_inp_as(
    mesh: &Mesh,
    cell_sets: &BTreeMap<String, Vec<usize>>,
    options: &InpOptions,
) -> Option<String> {
    let mut s = String::from("** brakefe mesh export\n*NODE");
    if let Some(n) = options.all_nodes {
        let _ = write!(s, ", NSET={n}");
    }
    s.push('\n');
    for (i, x) in mesh.coords.iter().enumerate() {
        let c: Vec<String> = x[..3].iter().map(|v| format!("{v:?}")).collect();
        let _ = writeln!(s, "{}, {}", i + 1, c.join(", "));
    }
    let _ = write!(s, "*ELEMENT, TYPE={}", options.element_type);
    if let Some(e) = options.all_cells {
        let _ = write!(s, ", ELSET={e}");
    }
    s.push('\n');
    for (e, cell) in mesh.cell_iter().enumerate() {
        let mut nums: Vec<String> = vec![(e + 1).to_string()];
        nums.extend(cell.iter().map(|p| (p + 1).to_string()));
        let lines: Vec<String> = nums.chunks(16).map(|c| c.join(", ")).collect();
        let _ = writeln!(s, "{}", lines.join(",\n"));
    }
    for (name, nodes) in &mesh.node_sets {
        let _ = writeln!(s, "*NSET, NSET={name}");
        id_lines(&mut s, nodes.iter().copied());
    }
    for (name, cells) in cell_sets {
        let _ = writeln!(s, "*ELSET, ELSET={name}");
        id_lines(&mut s, cells.iter().copied());
    }
    let finder = FaceFinder::new(mesh);
    let fk = mesh.face_kind();
    for (name, set) in &mesh.face_sets {
        let _ = writeln!(s, "*SURFACE, NAME={name}, TYPE=ELEMENT");
        for f in set.iter(fk) {
            let (e, k) = finder.owner(f)?;
            let _ = writeln!(s, "{}, S{}", e + 1, k + 1);
        }
    }
    Some(s)
}

/// (cell, local face k) of every face of `set`, in the set's order: the face is label
/// S(k+1) of that cell in `.inp` terms. `None` if a face is not a face of any cell.
pub fn face_owners(mesh: &Mesh, set: &crate::FaceSet) -> Option<Vec<(usize, usize)>> {
    let finder = FaceFinder::new(mesh);
    set.iter(mesh.face_kind())
        .map(|f| finder.owner(f))
        .collect()
}
