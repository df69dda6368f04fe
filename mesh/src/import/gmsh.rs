//! Gmsh MSH 4.1 reader, ASCII and binary (either byte order, 4- or 8-byte `size_t`).
//!
//! Written here rather than taken from the `mshio` crate (0.4.2, the maintained Rust
//! reader of MSH 4.1, checked in 2026-12): it parses `$Entities`, `$Nodes` and
//! `$Elements` but silently skips `$PhysicalNames`, which brakefe needs to name its sets,
//! and its errors borrow the input and give byte positions, not lines. The format is
//! small; one parser serves both encodings because binary files store the same numbers
//! in the same order as ASCII files (only `$MeshFormat` and `$PhysicalNames` stay text).
//!
//! Read: `$MeshFormat` (version 4.1 only), `$PhysicalNames`, `$Entities` (physical tags
//! of each entity), `$Nodes`, `$Elements`; any other section is skipped to its
//! `$End…`. Element types: 15 point, 8 Line3, 9 Tri6, 16 Quad8, 11 Tet10, 17 Hex20; any
//! other type is an error naming it (first-order elements: set `Mesh.ElementOrder = 2`,
//! and `Mesh.SecondOrderIncomplete = 1` for Quad8/Hex20).
//!
//! Node order: Gmsh numbers the mid-side nodes of Tet10 and Hex20 differently from VTK
//! (Gmsh Tet10 node 8 is on edge 2–3 and node 9 on edge 1–3; Gmsh Hex20 lists the
//! edges 0–1, 0–3, 0–4, 1–2, 1–5, 2–3, 2–6, 3–7, 4–5, 4–7, 5–6, 6–7); Line3, Tri6 and
//! Quad8 agree. [`GMSH_TO_VTK_TET10`] and [`GMSH_TO_VTK_HEX20`] convert (tested node by
//! node against the reference coordinates Gmsh documents).
//!
//! Sets: the elements of the mesh's dimension are the cells; a physical group of that
//! dimension is a cell set, one of dimension − 1 a face set (its elements must be cell
//! faces), and every group is also a node set (all nodes of its elements, merged over
//! the groups of one name). Groups are named by `$PhysicalNames`, unnamed ones
//! `group_<tag>`.

use super::{build, ImportError, ImportedMesh, Raw, RawElement};
use crate::CellKind;
use std::collections::HashMap;

/// VTK node k of a Tet10 is Gmsh node `GMSH_TO_VTK_TET10[k]`.
pub const GMSH_TO_VTK_TET10: [usize; 10] = [0, 1, 2, 3, 4, 5, 6, 7, 9, 8];
/// VTK node k of a Hex20 is Gmsh node `GMSH_TO_VTK_HEX20[k]`.
pub const GMSH_TO_VTK_HEX20: [usize; 20] = [
    0, 1, 2, 3, 4, 5, 6, 7, 8, 11, 13, 9, 16, 18, 19, 17, 10, 12, 14, 15,
];

/// Parse MSH 4.1 bytes; `file` names the file in errors.
pub fn parse(file: &str, bytes: &[u8]) -> Result<ImportedMesh, ImportError> {
    let mut c = Cursor {
        file,
        b: bytes,
        pos: 0,
        binary: false,
        file_binary: false,
        swap: false,
        size_t: 8,
    };
    let mut names: HashMap<(i32, i32), String> = HashMap::new();
    let mut entities: HashMap<(i32, i32), Vec<i32>> = HashMap::new();
    let mut raw = Raw::default();
    let mut blocks: Vec<Block> = Vec::new();
    let mut seen_format = false;
    loop {
        c.skip_ws();
        if c.pos >= c.b.len() {
            break;
        }
        let header = c.line_str()?;
        let Some(section) = header.strip_prefix('$') else {
            return Err(c.err_at_line(
                c.pos - 1,
                format!(
                    "expected a section header `$Name`, found `{}`",
                    short(&header)
                ),
            ));
        };
        let section = section.trim().to_string();
        if !seen_format && section != "MeshFormat" {
            return Err(c.err("the file must start with $MeshFormat (is it a Gmsh .msh file?)"));
        }
        match section.as_str() {
            "MeshFormat" => {
                c.mesh_format()?;
                seen_format = true;
            }
            "PhysicalNames" => c.physical_names(&mut names)?,
            "Entities" => c.entities(&mut entities)?,
            "Nodes" => c.nodes(&mut raw)?,
            "Elements" => c.elements(&mut blocks)?,
            _ => {
                c.skip_section(&section)?;
                continue;
            }
        }
        c.end(&section)?;
    }
    if !seen_format {
        return Err(c.err("empty file: no $MeshFormat section"));
    }
    classify(file, blocks, &names, &entities, &mut raw, &|pos| {
        c.locate(pos)
    })?;
    // cells in element-tag order (Gmsh lists them by entity)
    raw.cells.sort_by_key(|c| c.id);
    build(file, raw, &|pos| c.locate(pos))
}

/// One `$Elements` block: entity, type, element tags and flat node tags.
struct Block {
    dim: i32,
    entity: i32,
    etype: i32,
    /// Position of the block header.
    at: usize,
    /// Position of each element's tag.
    pos: Vec<usize>,
    tags: Vec<u64>,
    nodes: Vec<u64>,
}

/// Gmsh type → (node count, dimension, brakefe kind name) of the types brakefe reads.
fn element_info(etype: i32) -> Option<(usize, i32)> {
    Some(match etype {
        15 => (1, 0),
        8 => (3, 1),
        9 => (6, 2),
        16 => (8, 2),
        11 => (10, 3),
        17 => (20, 3),
        _ => return None,
    })
}

fn unsupported_type(etype: i32) -> String {
    let name = match etype {
        1 => "2-node line",
        2 => "3-node triangle",
        3 => "4-node quadrangle",
        4 => "4-node tetrahedron",
        5 => "8-node hexahedron",
        6 => "6-node prism",
        7 => "5-node pyramid",
        10 => "9-node quadrangle",
        12 => "27-node hexahedron",
        13 => "18-node prism",
        14 => "14-node pyramid",
        18 => "15-node prism",
        19 => "13-node pyramid",
        _ => "unknown",
    };
    format!(
        "element type {etype} ({name}) is not supported; brakefe reads Line3 (8), Tri6 (9), \
         Quad8 (16), Tet10 (11), Hex20 (17) and points (15): mesh with Mesh.ElementOrder = 2 \
         (and Mesh.SecondOrderIncomplete = 1 for Quad8/Hex20)"
    )
}

fn cell_kind(etype: i32) -> Option<CellKind> {
    match etype {
        9 => Some(CellKind::Tri6),
        16 => Some(CellKind::Quad8),
        11 => Some(CellKind::Tet10),
        17 => Some(CellKind::Hex20),
        _ => None,
    }
}

/// Gmsh node order → brakefe (VTK) node order of one element.
fn to_vtk(etype: i32, g: &[u64]) -> Vec<u64> {
    match etype {
        11 => GMSH_TO_VTK_TET10.iter().map(|&k| g[k]).collect(),
        17 => GMSH_TO_VTK_HEX20.iter().map(|&k| g[k]).collect(),
        _ => g.to_vec(),
    }
}

/// Sort the element blocks into cells, faces and sets.
fn classify(
    file: &str,
    blocks: Vec<Block>,
    names: &HashMap<(i32, i32), String>,
    entities: &HashMap<(i32, i32), Vec<i32>>,
    raw: &mut Raw,
    locate: &dyn Fn(usize) -> String,
) -> Result<(), ImportError> {
    let top = blocks
        .iter()
        .filter(|b| cell_kind(b.etype).is_some())
        .map(|b| b.dim)
        .max()
        .ok_or_else(|| {
            ImportError::new(file, "$Elements", "no Tri6, Quad8, Tet10 or Hex20 elements")
        })?;
    let group_names = |b: &Block| -> Vec<String> {
        entities
            .get(&(b.dim, b.entity))
            .map(|tags| {
                tags.iter()
                    .map(|&t| {
                        names
                            .get(&(b.dim, t.abs()))
                            .cloned()
                            .unwrap_or_else(|| format!("group_{}", t.abs()))
                    })
                    .collect()
            })
            .unwrap_or_default()
    };
    // every physical group exists as a set, even when it has no elements
    for (&(dim, tag), name) in names {
        let _ = tag;
        if dim == top {
            raw.cell_sets.entry(name.clone()).or_default();
        } else if dim == top - 1 {
            raw.faces.entry(name.clone()).or_default();
        }
        raw.node_sets.entry(name.clone()).or_default();
    }
    for b in blocks {
        let (nn, _) = element_info(b.etype).unwrap_or((1, 0));
        let groups = group_names(&b);
        if b.dim == top {
            let kind = cell_kind(b.etype).ok_or_else(|| {
                ImportError::new(
                    file,
                    locate(b.at),
                    format!("{}-D element type {} among the cells", b.dim, b.etype),
                )
            })?;
            match raw.kind {
                Some(k) if k != kind => {
                    return Err(ImportError::new(
                        file,
                        locate(b.at),
                        format!(
                            "mixed meshes are not supported: {k:?} and {kind:?} cells in one file"
                        ),
                    ))
                }
                _ => raw.kind = Some(kind),
            }
            for (e, &tag) in b.tags.iter().enumerate() {
                let nodes = to_vtk(b.etype, &b.nodes[e * nn..(e + 1) * nn]);
                for g in &groups {
                    raw.cell_sets.entry(g.clone()).or_default().push(tag);
                    raw.node_sets.entry(g.clone()).or_default().extend(&nodes);
                }
                raw.cells.push(RawElement {
                    id: tag,
                    at: b.pos[e],
                    nodes,
                });
            }
        } else if !groups.is_empty() {
            if b.dim == top - 1 {
                let want = if top == 2 {
                    8
                } else if raw.kind == Some(CellKind::Hex20) {
                    16
                } else {
                    9
                };
                let ok = matches!((top, b.etype), (2, 8) | (3, 9) | (3, 16));
                if !ok || (top == 3 && raw.kind.is_some() && b.etype != want) {
                    return Err(ImportError::new(
                        file,
                        locate(b.at),
                        format!("element type {} cannot be a face of the {top}-D cells (expected type {want})", b.etype),
                    ));
                }
            }
            for (e, &tag) in b.tags.iter().enumerate() {
                let nodes = to_vtk(b.etype, &b.nodes[e * nn..(e + 1) * nn]);
                for g in &groups {
                    raw.node_sets.entry(g.clone()).or_default().extend(&nodes);
                    if b.dim == top - 1 {
                        raw.faces.entry(g.clone()).or_default().push(RawElement {
                            id: tag,
                            at: b.pos[e],
                            nodes: nodes.clone(),
                        });
                    }
                }
            }
        }
    }
    Ok(())
}

fn short(s: &str) -> String {
    s.chars().take(40).collect()
}

/// A position in the file and the encoding of its numbers.
struct Cursor<'a> {
    file: &'a str,
    b: &'a [u8],
    pos: usize,
    /// The numbers being read are binary.
    binary: bool,
    /// The file is binary (`$MeshFormat` file-type 1).
    file_binary: bool,
    /// Big-endian binary data.
    swap: bool,
    /// Bytes of a `size_t`.
    size_t: usize,
}

impl<'a> Cursor<'a> {
    /// Where the cursor is: `line N` (ASCII) or `byte N` (binary data).
    fn at(&self) -> String {
        if self.binary {
            format!("byte {}", self.pos)
        } else {
            let mut p = self.pos;
            while p < self.b.len() && self.b[p].is_ascii_whitespace() {
                p += 1;
            }
            self.line_at(p)
        }
    }
    /// `byte N` in a binary file, `line N` in an ASCII file, for a recorded position.
    fn locate(&self, pos: usize) -> String {
        if self.file_binary {
            format!("byte {pos}")
        } else {
            self.line_at(pos)
        }
    }
    /// The position of the next number (after whitespace in ASCII).
    fn here(&self) -> usize {
        let mut p = self.pos;
        if !self.binary {
            while p < self.b.len() && self.b[p].is_ascii_whitespace() {
                p += 1;
            }
        }
        p
    }
    fn line_at(&self, pos: usize) -> String {
        let end = pos.min(self.b.len());
        format!(
            "line {}",
            1 + self.b[..end].iter().filter(|&&c| c == b'\n').count()
        )
    }
    fn err(&self, reason: impl Into<String>) -> ImportError {
        ImportError::new(self.file, self.at(), reason)
    }
    fn err_at_line(&self, pos: usize, reason: impl Into<String>) -> ImportError {
        ImportError::new(self.file, self.line_at(pos), reason)
    }
    fn skip_ws(&mut self) {
        while self.pos < self.b.len() && self.b[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
    }
    /// The rest of the current line (without the newline), as UTF-8.
    fn line_str(&mut self) -> Result<String, ImportError> {
        let start = self.pos;
        while self.pos < self.b.len() && self.b[self.pos] != b'\n' {
            self.pos += 1;
        }
        let line = &self.b[start..self.pos];
        if self.pos < self.b.len() {
            self.pos += 1;
        }
        std::str::from_utf8(line)
            .map(|s| s.trim_end_matches('\r').to_string())
            .map_err(|_| self.err_at_line(start, "text is not valid UTF-8"))
    }
    fn token(&mut self) -> Result<&'a [u8], ImportError> {
        let b: &'a [u8] = self.b;
        self.skip_ws();
        let start = self.pos;
        while self.pos < self.b.len() && !self.b[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
        if start == self.pos {
            return Err(self.err("unexpected end of file (truncated?)"));
        }
        Ok(&b[start..self.pos])
    }
    fn parse_token<T: std::str::FromStr>(&mut self, what: &str) -> Result<T, ImportError> {
        let pos = self.pos;
        let t = self.token()?;
        std::str::from_utf8(t)
            .ok()
            .and_then(|s| s.parse().ok())
            .ok_or_else(|| {
                let shown = String::from_utf8_lossy(t)
                    .chars()
                    .take(30)
                    .collect::<String>();
                self.err_at_line(pos + 1, format!("expected {what}, found `{shown}`"))
            })
    }
    fn bytes<const N: usize>(&mut self) -> Result<[u8; N], ImportError> {
        if self.pos + N > self.b.len() {
            return Err(self.err("unexpected end of binary data (truncated?)"));
        }
        let mut a = [0u8; N];
        a.copy_from_slice(&self.b[self.pos..self.pos + N]);
        if self.swap {
            a.reverse();
        }
        self.pos += N;
        Ok(a)
    }
    /// A `size_t` count or tag.
    fn size(&mut self) -> Result<u64, ImportError> {
        if !self.binary {
            return self.parse_token("a non-negative integer");
        }
        Ok(if self.size_t == 4 {
            u32::from_le_bytes(self.bytes::<4>()?) as u64
        } else {
            u64::from_le_bytes(self.bytes::<8>()?)
        })
    }
    fn int(&mut self) -> Result<i32, ImportError> {
        if !self.binary {
            return self.parse_token("an integer");
        }
        Ok(i32::from_le_bytes(self.bytes::<4>()?))
    }
    fn double(&mut self) -> Result<f64, ImportError> {
        if !self.binary {
            return self.parse_token("a number");
        }
        Ok(f64::from_le_bytes(self.bytes::<8>()?))
    }
    /// A count of items that each take at least `min_bytes` bytes: refused if the rest of
    /// the file cannot hold them (a truncated or corrupt count must not allocate).
    fn count(&mut self, what: &str, min_bytes: usize) -> Result<usize, ImportError> {
        let pos = self.pos;
        let n = self.size()?;
        let left = (self.b.len() - self.pos) as u64;
        if n > left / min_bytes.max(1) as u64 + 1 {
            return Err(ImportError::new(
                self.file,
                if self.binary {
                    format!("byte {pos}")
                } else {
                    self.line_at(pos + 1)
                },
                format!("{what} count {n} exceeds what the rest of the file can hold (truncated?)"),
            ));
        }
        Ok(n as usize)
    }
    fn end(&mut self, section: &str) -> Result<(), ImportError> {
        self.binary_done();
        self.skip_ws();
        let want = format!("$End{section}");
        let pos = self.pos;
        let line = self.line_str()?;
        if line.trim() != want {
            return Err(
                self.err_at_line(pos, format!("expected `{want}`, found `{}`", short(&line)))
            );
        }
        Ok(())
    }
    /// Binary sections end in text (`\n$End…`): later reads are ASCII until the next
    /// section switches back.
    fn binary_done(&mut self) {
        self.binary = false;
    }

    /// Data of a numeric section: binary if the file is.
    fn begin_data(&mut self) {
        self.binary = self.file_binary;
    }

    fn mesh_format(&mut self) -> Result<(), ImportError> {
        let pos = self.pos;
        let line = self.line_str()?;
        let f: Vec<&str> = line.split_whitespace().collect();
        if f.len() != 3 {
            return Err(self.err_at_line(
                pos,
                format!(
                    "expected `version file-type data-size`, found `{}`",
                    short(&line)
                ),
            ));
        }
        if f[0] != "4.1" {
            return Err(self.err_at_line(
                pos,
                format!(
                    "MSH version {} is not supported; save as 4.1 (Mesh.MshFileVersion = 4.1)",
                    short(f[0])
                ),
            ));
        }
        self.file_binary = match f[1] {
            "0" => false,
            "1" => true,
            other => {
                return Err(self.err_at_line(
                    pos,
                    format!(
                        "file-type must be 0 (ASCII) or 1 (binary), found `{}`",
                        short(other)
                    ),
                ))
            }
        };
        self.size_t = match f[2] {
            "4" => 4,
            "8" => 8,
            other => {
                return Err(self.err_at_line(
                    pos,
                    format!("data-size must be 4 or 8, found `{}`", short(other)),
                ))
            }
        };
        if self.file_binary {
            let one = self.bytes::<4>()?;
            if u32::from_le_bytes(one) == 1 {
                self.swap = false;
            } else if u32::from_be_bytes(one) == 1 {
                self.swap = true;
            } else {
                return Err(
                    self.err("binary header: the integer 1 that fixes the byte order is missing")
                );
            }
        }
        Ok(())
    }

    fn physical_names(
        &mut self,
        names: &mut HashMap<(i32, i32), String>,
    ) -> Result<(), ImportError> {
        let n: usize = self.parse_token("the number of physical names")?;
        self.line_str()?;
        for _ in 0..n {
            let pos = self.pos;
            if pos >= self.b.len() {
                return Err(self.err("unexpected end of file in $PhysicalNames (truncated?)"));
            }
            let line = self.line_str()?;
            let mut it = line.splitn(3, char::is_whitespace);
            let dim = it.next().and_then(|v| v.parse::<i32>().ok());
            let tag = it.next().and_then(|v| v.parse::<i32>().ok());
            let name = it.next().map(str::trim);
            let (Some(dim), Some(tag), Some(name)) = (dim, tag, name) else {
                return Err(self.err_at_line(
                    pos,
                    format!("expected `dim tag \"name\"`, found `{}`", short(&line)),
                ));
            };
            let name = name
                .strip_prefix('"')
                .and_then(|v| v.strip_suffix('"'))
                .ok_or_else(|| {
                    self.err_at_line(pos, "the physical name must be in double quotes")
                })?;
            if name.is_empty() || !(0..=3).contains(&dim) {
                return Err(self.err_at_line(
                    pos,
                    format!(
                        "physical group ({dim}, {tag}) needs dimension 0–3 and a non-empty name"
                    ),
                ));
            }
            names.insert((dim, tag), name.to_string());
        }
        Ok(())
    }

    fn entities(&mut self, out: &mut HashMap<(i32, i32), Vec<i32>>) -> Result<(), ImportError> {
        self.begin_data();
        let mut counts = [0usize; 4];
        for c in counts.iter_mut() {
            *c = self.count("entity", 8)?;
        }
        for (dim, &n) in counts.iter().enumerate() {
            for _ in 0..n {
                let tag = self.int()?;
                for _ in 0..if dim == 0 { 3 } else { 6 } {
                    self.double()?;
                }
                let np = self.count("physical tag", 1)?;
                let mut phys = Vec::with_capacity(np.min(64));
                for _ in 0..np {
                    phys.push(self.int()?);
                }
                if dim > 0 {
                    let nb = self.count("bounding entity", 1)?;
                    for _ in 0..nb {
                        self.int()?;
                    }
                }
                out.insert((dim as i32, tag), phys);
            }
        }
        Ok(())
    }

    fn nodes(&mut self, raw: &mut Raw) -> Result<(), ImportError> {
        self.begin_data();
        let blocks = self.count("node block", 4)?;
        let total = self.count("node", 1)?;
        self.size()?;
        self.size()?;
        raw.nodes.reserve(total);
        for _ in 0..blocks {
            let dim = self.int()?;
            let _entity = self.int()?;
            let parametric = self.int()?;
            let n = self.count("node", 1)?;
            let start = raw.nodes.len();
            for _ in 0..n {
                let tag = self.size()?;
                raw.nodes.push((tag, [0.0; 3], 0));
            }
            let extra = if parametric == 1 {
                dim.clamp(0, 3) as usize
            } else {
                0
            };
            for k in 0..n {
                let here = self.here();
                let x = [self.double()?, self.double()?, self.double()?];
                for _ in 0..extra {
                    self.double()?;
                }
                let node = &mut raw.nodes[start + k];
                node.1 = x;
                node.2 = here;
            }
        }
        Ok(())
    }

    fn elements(&mut self, out: &mut Vec<Block>) -> Result<(), ImportError> {
        self.begin_data();
        let blocks = self.count("element block", 4)?;
        let _total = self.count("element", 1)?;
        self.size()?;
        self.size()?;
        for _ in 0..blocks {
            let at = self.here();
            let dim = self.int()?;
            let entity = self.int()?;
            let etype = self.int()?;
            let n = self.count("element", 2)?;
            let (nn, edim) = element_info(etype).ok_or_else(|| {
                ImportError::new(self.file, self.locate(at), unsupported_type(etype))
            })?;
            if edim != dim {
                return Err(ImportError::new(
                    self.file,
                    self.locate(at),
                    format!("element type {etype} has dimension {edim}, the block says {dim}"),
                ));
            }
            let mut tags = Vec::with_capacity(n);
            let mut pos = Vec::with_capacity(n);
            let mut nodes = Vec::with_capacity(n * nn);
            for _ in 0..n {
                pos.push(self.here());
                tags.push(self.size()?);
                for _ in 0..nn {
                    nodes.push(self.size()?);
                }
            }
            out.push(Block {
                dim,
                entity,
                etype,
                at,
                pos,
                tags,
                nodes,
            });
        }
        Ok(())
    }

    /// Skip an unknown section to its `$End…` line.
    fn skip_section(&mut self, section: &str) -> Result<(), ImportError> {
        let want = format!("$End{section}");
        let start = self.pos;
        let hay = &self.b[self.pos..];
        match hay.windows(want.len()).position(|w| w == want.as_bytes()) {
            Some(k) => {
                self.pos += k;
                self.line_str()?;
                Ok(())
            }
            None => Err(self.err_at_line(
                start,
                format!("section ${} has no `{want}` (truncated?)", short(section)),
            )),
        }
    }
}
