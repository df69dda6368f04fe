//! Abaqus / CalculiX `.inp` reader: the mesh part of an input deck.
//!
//! Keywords (case-insensitive, parameters `NAME=value` after commas; `**` lines are
//! comments): `*HEADING` (text skipped), `*NODE` (`id, x, y[, z]`; `NSET=`), `*ELEMENT`
//! (`TYPE=` required, `ELSET=`; a line ending in a comma continues on the next),
//! `*NSET` and `*ELSET` (`NSET=`/`ELSET=`; ids or names of sets defined before;
//! `GENERATE`: `first, last[, step]`), `*SURFACE` (`NAME=`, `TYPE=ELEMENT` only: `element
//! or element set, S<k>`). Any other keyword is an error naming it and its line: this
//! reads meshes, not analysis steps.
//!
//! Element types → cell kinds (brakefe reads them for the geometry; the analysis type is
//! the case's): CPS8, CPE8, CAX8, DC2D8, DCAX8 and their `R` variants → Quad8; CPS6, CPE6,
//! CAX6, DC2D6, DCAX6 → Tri6; C3D20, C3D20R, DC3D20 → Hex20; C3D10, C3D10M, DC3D10 →
//! Tet10. Node orders equal VTK's for all of them (corners, then mid-sides in edge order;
//! C3D20 mid-sides 9–12 bottom, 13–16 top, 17–20 vertical; C3D10 mid-sides 5 (1–2),
//! 6 (2–3), 7 (3–1), 8 (1–4), 9 (2–4), 10 (3–4)). Face labels: S1…S4 of 2D elements are
//! the edges 1–2, 2–3, 3–4 (3–1), 4–1; C3D20 S1 = 1-2-3-4, S2 = 5-8-7-6, S3 = 1-5-6-2,
//! S4 = 2-6-7-3, S5 = 3-7-8-4, S6 = 4-8-5-1; C3D10 S1 = 1-2-3, S2 = 1-4-2, S3 = 2-4-3,
//! S4 = 3-4-1 — in each case local face k − 1 of [`crate::shape::cell_faces`].

use super::{build, ImportError, ImportedMesh, Raw, RawElement};
use crate::shape::cell_faces;
use crate::CellKind;
use std::collections::BTreeMap;

/// The cell kind of an Abaqus element type.
pub fn element_kind(t: &str) -> Option<CellKind> {
    let t = t.to_ascii_uppercase();
    Some(match t.as_str() {
        "CPS8" | "CPE8" | "CAX8" | "DC2D8" | "DCAX8" | "CPS8R" | "CPE8R" | "CAX8R" => {
            CellKind::Quad8
        }
        "CPS6" | "CPE6" | "CAX6" | "DC2D6" | "DCAX6" => CellKind::Tri6,
        "C3D20" | "C3D20R" | "DC3D20" => CellKind::Hex20,
        "C3D10" | "C3D10M" | "DC3D10" => CellKind::Tet10,
        _ => return None,
    })
}

/// A keyword line: the keyword (upper case) and its parameters (upper-case keys).
struct Keyword {
    name: String,
    params: BTreeMap<String, String>,
    line: usize,
}

/// What the data lines after the current keyword feed.
enum Block {
    None,
    Skip,
    Node(Option<String>),
    Element {
        kind: CellKind,
        elset: Option<String>,
    },
    Set {
        node: bool,
        name: String,
        generate: bool,
    },
    Surface(String),
}

struct Reader<'a> {
    file: &'a str,
    raw: Raw,
    /// Surface data: name → (element or set name, label, line).
    surfaces: BTreeMap<String, Vec<(String, usize, usize)>>,
    /// Element continuation: the numbers read so far and the line it began.
    pending: Vec<u64>,
    pending_line: usize,
}

/// Parse `.inp` bytes; `file` names the file in errors.
pub fn parse(file: &str, bytes: &[u8]) -> Result<ImportedMesh, ImportError> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = 1 + bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&c| c == b'\n')
            .count();
        ImportError::new(file, format!("line {line}"), "text is not valid UTF-8")
    })?;
    let mut r = Reader {
        file,
        raw: Raw::default(),
        surfaces: BTreeMap::new(),
        pending: Vec::new(),
        pending_line: 0,
    };
    let mut block = Block::None;
    for (k, line) in text.lines().enumerate() {
        let n = k + 1;
        let t = line.trim();
        if t.is_empty() || t.starts_with("**") {
            continue;
        }
        if t.starts_with('*') {
            r.finish_element(&block)?;
            let kw = keyword(file, t, n)?;
            block = r.open(kw)?;
            continue;
        }
        r.data(&mut block, t, n)?;
    }
    r.finish_element(&block)?;
    let Reader {
        mut raw, surfaces, ..
    } = r;
    let surfaces = resolve_surfaces(file, &raw, surfaces)?;
    raw.faces = BTreeMap::new();
    let mut imported = build(file, raw, &|line| format!("line {line}"))?;
    // faces from (cell, label): the cell's own local face, outward by construction
    let mesh = &mut imported.mesh;
    let local = cell_faces(mesh.kind);
    let index: std::collections::HashMap<u64, usize> = imported
        .cell_ids
        .iter()
        .enumerate()
        .map(|(e, &id)| (id, e))
        .collect();
    for (name, list) in surfaces {
        let mut set = crate::FaceSet::default();
        for (id, label, line) in list {
            let e = index[&id];
            let face = local.get(label - 1).ok_or_else(|| {
                ImportError::new(
                    file,
                    format!("line {line}"),
                    format!(
                        "face S{label} does not exist on a {:?} element (S1–S{})",
                        mesh.kind,
                        local.len()
                    ),
                )
            })?;
            let cell = mesh.cell(e);
            set.nodes.extend(face.iter().map(|&l| cell[l]));
        }
        if !mesh.node_sets.contains_key(&name) {
            let mut v = set.nodes.clone();
            v.sort_unstable();
            v.dedup();
            mesh.node_sets.insert(name.clone(), v);
        }
        mesh.face_sets.insert(name, set);
    }
    Ok(imported)
}

/// A surface face: (element id, face label k of S<k>, line).
type SurfaceFace = (u64, usize, usize);

/// Surfaces in element ids: an element set name expands to its elements.
fn resolve_surfaces(
    file: &str,
    raw: &Raw,
    surfaces: BTreeMap<String, Vec<(String, usize, usize)>>,
) -> Result<BTreeMap<String, Vec<SurfaceFace>>, ImportError> {
    let known: std::collections::HashSet<u64> = raw.cells.iter().map(|c| c.id).collect();
    let mut out = BTreeMap::new();
    for (name, list) in surfaces {
        let mut v = Vec::new();
        for (what, label, line) in list {
            let at = || format!("line {line}");
            if let Ok(id) = what.parse::<u64>() {
                if !known.contains(&id) {
                    return Err(ImportError::new(
                        file,
                        at(),
                        format!("surface `{name}`: element {id} is not defined"),
                    ));
                }
                v.push((id, label, line));
            } else if let Some(ids) = lookup(&raw.cell_sets, &what) {
                if let Some(id) = ids.iter().find(|id| !known.contains(id)) {
                    return Err(ImportError::new(
                        file,
                        at(),
                        format!("surface `{name}`: element {id} of set `{what}` is not defined"),
                    ));
                }
                v.extend(ids.iter().map(|&id| (id, label, line)));
            } else {
                return Err(ImportError::new(file, at(), format!("surface `{name}`: `{what}` is neither an element id nor an element set defined before")));
            }
        }
        out.insert(name, v);
    }
    Ok(out)
}

/// The set of a name, compared without case (Abaqus names are case-insensitive).
fn lookup<'m, V>(map: &'m BTreeMap<String, V>, name: &str) -> Option<&'m V> {
    map.iter()
        .find(|(k, _)| k.eq_ignore_ascii_case(name))
        .map(|(_, v)| v)
}

/// The spelling under which `name` is stored: an existing key equal without case, else
/// `name` as written.
fn canonical<V>(map: &BTreeMap<String, V>, name: &str) -> String {
    map.keys()
        .find(|k| k.eq_ignore_ascii_case(name))
        .cloned()
        .unwrap_or_else(|| name.to_string())
}

/// Parse `*KEYWORD, A=b, C` (keyword and keys upper case; values as written).
fn keyword(file: &str, t: &str, line: usize) -> Result<Keyword, ImportError> {
    let mut parts = t[1..].split(',');
    let name = parts.next().unwrap_or("").trim().to_ascii_uppercase();
    let mut params = BTreeMap::new();
    for p in parts {
        let p = p.trim();
        if p.is_empty() {
            continue;
        }
        let (k, v) = match p.split_once('=') {
            Some((k, v)) => (k.trim(), v.trim()),
            None => (p, ""),
        };
        params.insert(k.to_ascii_uppercase(), v.to_string());
    }
    if name.is_empty() {
        return Err(ImportError::new(
            file,
            format!("line {line}"),
            "a `*` line without a keyword",
        ));
    }
    Ok(Keyword { name, params, line })
}

const SUPPORTED: &str = "*HEADING, *NODE, *ELEMENT, *NSET, *ELSET, *SURFACE";

impl Reader<'_> {
    fn err(&self, line: usize, reason: impl Into<String>) -> ImportError {
        ImportError::new(self.file, format!("line {line}"), reason)
    }

    /// A name parameter as written, non-empty.
    fn name(&self, kw: &Keyword, key: &str) -> Result<String, ImportError> {
        match kw.params.get(key) {
            Some(v) if !v.is_empty() => Ok(v.clone()),
            _ => Err(self.err(kw.line, format!("*{} needs {key}=<name>", kw.name))),
        }
    }

    fn open(&mut self, kw: Keyword) -> Result<Block, ImportError> {
        let allowed: &[&str] = match kw.name.as_str() {
            "HEADING" => &[],
            "NODE" => &["NSET"],
            "ELEMENT" => &["TYPE", "ELSET"],
            "NSET" => &["NSET", "GENERATE", "UNSORTED"],
            "ELSET" => &["ELSET", "GENERATE", "UNSORTED"],
            "SURFACE" => &["NAME", "TYPE"],
            other => {
                return Err(self.err(
                    kw.line,
                    format!(
                        "keyword *{other} is not supported (brakefe reads the mesh: {SUPPORTED})"
                    ),
                ))
            }
        };
        if let Some(k) = kw.params.keys().find(|k| !allowed.contains(&k.as_str())) {
            return Err(self.err(
                kw.line,
                format!(
                    "*{}: parameter {k} is not supported (allowed: {})",
                    kw.name,
                    if allowed.is_empty() {
                        "none".to_string()
                    } else {
                        allowed.join(", ")
                    }
                ),
            ));
        }
        Ok(match kw.name.as_str() {
            "HEADING" => Block::Skip,
            "NODE" => Block::Node(
                kw.params
                    .get("NSET")
                    .map(|v| canonical(&self.raw.node_sets, v)),
            ),
            "ELEMENT" => {
                let t = self.name(&kw, "TYPE")?;
                let kind = element_kind(&t).ok_or_else(|| {
                    self.err(kw.line, format!("element type {t} is not supported (second-order 2D: CPS8, CPE8, CAX8, DC2D8, DCAX8, CPS6, CPE6, CAX6, DC2D6, DCAX6; 3D: C3D20, C3D20R, DC3D20, C3D10, C3D10M, DC3D10)"))
                })?;
                match self.raw.kind {
                    Some(k) if k != kind => {
                        return Err(self.err(kw.line, format!("mixed meshes are not supported: {k:?} and {kind:?} ({t}) cells in one file")))
                    }
                    _ => self.raw.kind = Some(kind),
                }
                let elset = kw
                    .params
                    .get("ELSET")
                    .map(|v| canonical(&self.raw.cell_sets, v));
                if let Some(s) = &elset {
                    self.raw.cell_sets.entry(s.clone()).or_default();
                }
                Block::Element { kind, elset }
            }
            "NSET" | "ELSET" => {
                let node = kw.name == "NSET";
                let name = self.name(&kw, if node { "NSET" } else { "ELSET" })?;
                let name = if node {
                    canonical(&self.raw.node_sets, &name)
                } else {
                    canonical(&self.raw.cell_sets, &name)
                };
                if node {
                    self.raw.node_sets.entry(name.clone()).or_default();
                } else {
                    self.raw.cell_sets.entry(name.clone()).or_default();
                }
                Block::Set {
                    node,
                    name,
                    generate: kw.params.contains_key("GENERATE"),
                }
            }
            _ => {
                let name = self.name(&kw, "NAME")?;
                if let Some(t) = kw.params.get("TYPE") {
                    if !t.eq_ignore_ascii_case("ELEMENT") {
                        return Err(self.err(
                            kw.line,
                            format!("*SURFACE, TYPE={t} is not supported (TYPE=ELEMENT only)"),
                        ));
                    }
                }
                if lookup(&self.surfaces, &name).is_some() {
                    return Err(self.err(kw.line, format!("surface {name} is defined twice")));
                }
                self.surfaces.insert(name.clone(), Vec::new());
                Block::Surface(name)
            }
        })
    }

    fn numbers(&self, t: &str, line: usize) -> Result<Vec<u64>, ImportError> {
        t.split(',')
            .map(str::trim)
            .filter(|v| !v.is_empty())
            .map(|v| {
                v.parse::<u64>().map_err(|_| {
                    self.err(
                        line,
                        format!(
                            "expected a positive integer id, found `{}`",
                            v.chars().take(30).collect::<String>()
                        ),
                    )
                })
            })
            .collect()
    }

    fn data(&mut self, block: &mut Block, t: &str, line: usize) -> Result<(), ImportError> {
        match block {
            Block::None => Err(self.err(line, "data line before any keyword")),
            Block::Skip => Ok(()),
            Block::Node(nset) => {
                let f: Vec<&str> = t
                    .split(',')
                    .map(str::trim)
                    .filter(|v| !v.is_empty())
                    .collect();
                if !(3..=4).contains(&f.len()) {
                    return Err(self.err(
                        line,
                        format!("a node line is `id, x, y[, z]`, found {} fields", f.len()),
                    ));
                }
                let id = f[0].parse::<u64>().map_err(|_| {
                    self.err(
                        line,
                        format!("node id `{}` is not a positive integer", f[0]),
                    )
                })?;
                let mut x = [0.0; 3];
                for (a, v) in f[1..].iter().enumerate() {
                    x[a] = v.parse::<f64>().map_err(|_| {
                        self.err(line, format!("node {id}: coordinate `{v}` is not a number"))
                    })?;
                }
                self.raw.nodes.push((id, x, line));
                if let Some(s) = nset {
                    self.raw.node_sets.entry(s.clone()).or_default().push(id);
                }
                Ok(())
            }
            Block::Element { kind, elset } => {
                if self.pending.is_empty() {
                    self.pending_line = line;
                }
                self.pending.extend(self.numbers(t, line)?);
                let want = kind.nodes() + 1;
                if self.pending.len() > want {
                    return Err(self.err(
                        self.pending_line,
                        format!(
                            "element line has {} numbers, a {kind:?} needs id + {} nodes",
                            self.pending.len(),
                            kind.nodes()
                        ),
                    ));
                }
                if self.pending.len() == want {
                    let id = self.pending[0];
                    let nodes = self.pending[1..].to_vec();
                    self.pending.clear();
                    if let Some(s) = elset {
                        self.raw.cell_sets.entry(s.clone()).or_default().push(id);
                    }
                    self.raw.cells.push(RawElement {
                        id,
                        at: self.pending_line,
                        nodes,
                    });
                } else if !t.ends_with(',') {
                    return Err(self.err(line, format!("element line has {} numbers, a {kind:?} needs id + {} nodes (continue a long line after a trailing comma)", self.pending.len(), kind.nodes())));
                }
                Ok(())
            }
            Block::Set {
                node,
                name,
                generate,
            } => {
                let ids = if *generate {
                    let v = self.numbers(t, line)?;
                    let (a, b, s) = match v[..] {
                        [a, b] => (a, b, 1),
                        [a, b, s] => (a, b, s),
                        _ => return Err(self.err(line, "GENERATE data is `first, last[, step]`")),
                    };
                    if s == 0 || b < a || (b - a) / s > 100_000_000 {
                        return Err(self.err(line, format!("GENERATE {a}, {b}, {s}: need first ≤ last, step ≥ 1 and at most 1e8 ids")));
                    }
                    (a..=b).step_by(s as usize).collect()
                } else {
                    let mut ids = Vec::new();
                    for v in t.split(',').map(str::trim).filter(|v| !v.is_empty()) {
                        if let Ok(id) = v.parse::<u64>() {
                            ids.push(id);
                        } else {
                            let set = if *node {
                                lookup(&self.raw.node_sets, v)
                            } else {
                                lookup(&self.raw.cell_sets, v)
                            };
                            let set = set.ok_or_else(|| {
                                self.err(
                                    line,
                                    format!("`{v}` is neither an id nor a set defined before"),
                                )
                            })?;
                            ids.extend(set.clone());
                        }
                    }
                    ids
                };
                let target = if *node {
                    &mut self.raw.node_sets
                } else {
                    &mut self.raw.cell_sets
                };
                target.entry(name.clone()).or_default().extend(ids);
                Ok(())
            }
            Block::Surface(name) => {
                let f: Vec<&str> = t
                    .split(',')
                    .map(str::trim)
                    .filter(|v| !v.is_empty())
                    .collect();
                let label = match f[..] {
                    [_, l] => l
                        .to_ascii_uppercase()
                        .strip_prefix('S')
                        .and_then(|v| v.parse::<usize>().ok())
                        .filter(|&k| (1..=6).contains(&k)),
                    _ => None,
                };
                let label = label.ok_or_else(|| {
                    self.err(
                        line,
                        "surface data is `element or element set, S<k>` with k in 1–6",
                    )
                })?;
                let entry = (f[0].to_string(), label, line);
                if let Some(v) = self.surfaces.get_mut(name.as_str()) {
                    v.push(entry);
                }
                Ok(())
            }
        }
    }

    /// An element whose continuation never came is an error at the next keyword / EOF.
    fn finish_element(&mut self, block: &Block) -> Result<(), ImportError> {
        if let Block::Element { kind, .. } = block {
            if !self.pending.is_empty() {
                let n = self.pending.len();
                self.pending.clear();
                return Err(self.err(
                    self.pending_line,
                    format!(
                        "element has {n} numbers, a {kind:?} needs id + {} nodes (truncated?)",
                        kind.nodes()
                    ),
                ));
            }
        }
        Ok(())
    }
}
