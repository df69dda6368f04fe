//! VTK XML `UnstructuredGrid` (`.vtu`) files.
//!
//! Glossary: `npoint` points; the cells come in one or more [`Cells`] blocks, each of one
//! [`CellType`] with `nnode` nodes per cell; cell data runs over the blocks in order.
//! `connectivity` is the flat node list, `offsets[e]` the *end* of cell `e` in it (VTK XML
//! has no leading 0).
//!
//! What a file holds (see [`write_vtu_with`]):
//! - points `Float64`, topology `Int64` (`connectivity`, `offsets`), `UInt8` `types`;
//! - point and cell arrays ([`Field`]): `Float64` scalars, 3-vectors and symmetric
//!   tensors (6 components stored with `ComponentName0..5` = `XX YY ZZ XY YZ XZ`, the
//!   order ParaView uses for 6-component tensors), and `Int32` scalars;
//! - field data: `TimeValue` (seconds; VTK's readers take the time of a file group from
//!   it when no `.pvd` is opened) and any other `Float64` tuples ([`FieldData`]), written
//!   as ASCII so they are exact and readable in the file;
//! - units: each array named in [`VtuData::units`] carries VTK's own per-array string
//!   key, `<InformationKey name="UNITS_LABEL" location="vtkDataArray">Pa</InformationKey>`,
//!   which VTK 9 (ParaView 5.11) reads into `vtkDataArray::UNITS_LABEL()`; meshio ignores
//!   it. A `String` field-data array would be the alternative, but meshio cannot read
//!   `String` arrays at all, so units are not stored that way.
//!
//! Encoding ([`VtuOptions`]): binary, little-endian, `UInt64` headers, appended raw
//! (default) or inline base64, uncompressed or zlib (`vtkZLibDataCompressor`, blocks of
//! [`BLOCK_SIZE`] bytes compressed in parallel).
//!
//! Why a hand-written writer and not vtkio (0.7.0-rc2, the only maintained Rust VTK
//! crate): it cannot store component names, field data, units or mixed cell types, and
//! its zlib path builds a fresh deflate state per 32 KiB block (6 s for 21 default-sector
//! files, longer than the solve). The XML format is small and documented in VTK's
//! "VTK File Formats"; vtkio's parser is kept as an independent reader in the tests.

use std::path::Path;

use crate::{atomic_write, vtu_xml, OutputError};

/// Zlib block size in bytes (uncompressed). VTK's own default is 32 KiB; larger blocks
/// compress slightly better and cost less per-block setup, readers accept any size.
pub const BLOCK_SIZE: usize = 1 << 18;

/// Element kinds brakefe writes; brakefe's node order equals VTK's for all of them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CellType {
    /// 1-node point cell (a lumped mass), `VTK_VERTEX` = 1.
    Vertex,
    /// 2-node line, `VTK_LINE` = 3.
    Line2,
    /// 3-node line (ends, then midpoint), `VTK_QUADRATIC_EDGE` = 21.
    Line3,
    /// 8-node serendipity quadrilateral, `VTK_QUADRATIC_QUAD` = 23.
    Quad8,
    /// 20-node serendipity hexahedron, `VTK_QUADRATIC_HEXAHEDRON` = 25.
    Hex20,
    /// 6-node triangle (corners, then mid-sides 0–1, 1–2, 2–0), `VTK_QUADRATIC_TRIANGLE`
    /// = 22.
    Tri6,
    /// 10-node tetrahedron (corners, then mid-sides 0–1, 1–2, 2–0, 0–3, 1–3, 2–3),
    /// `VTK_QUADRATIC_TETRA` = 24.
    Tet10,
}

impl CellType {
    /// The VTK cell type id (1, 3, 21, 23, 25, 22, 24).
    pub const fn vtk_id(self) -> u8 {
        match self {
            CellType::Vertex => 1,
            CellType::Line2 => 3,
            CellType::Line3 => 21,
            CellType::Quad8 => 23,
            CellType::Hex20 => 25,
            CellType::Tri6 => 22,
            CellType::Tet10 => 24,
        }
    }

    /// Number of nodes per cell (1, 2, 3, 8, 20, 6, 10).
    pub const fn nodes_per_cell(self) -> usize {
        match self {
            CellType::Vertex => 1,
            CellType::Line2 => 2,
            CellType::Line3 => 3,
            CellType::Quad8 => 8,
            CellType::Hex20 => 20,
            CellType::Tri6 => 6,
            CellType::Tet10 => 10,
        }
    }
}

/// A block of cells of one type and its flat connectivity (`nnode` point indices per
/// cell, brakefe node order = VTK node order).
#[derive(Clone, Copy, Debug)]
pub struct Cells<'a> {
    /// The type shared by every cell of the block.
    pub cell_type: CellType,
    /// Point indices, `nodes_per_cell()` consecutive entries per cell.
    pub connectivity: &'a [usize],
}

impl Cells<'_> {
    /// Number of cells (`connectivity.len() / nodes_per_cell`, rounded down).
    pub fn num_cells(&self) -> usize {
        self.connectivity.len() / self.cell_type.nodes_per_cell()
    }
}

/// Component names of a symmetric tensor, in the order of [`Field::Tensor`] values.
pub const TENSOR_COMPONENTS: [&str; 6] = ["XX", "YY", "ZZ", "XY", "YZ", "XZ"];

/// A named array with one value per point or per cell.
#[derive(Clone, Copy, Debug)]
pub enum Field<'a> {
    /// One number per point/cell (temperature, von Mises stress, `stress_hoop`, …).
    Scalar {
        /// Array name shown in ParaView.
        name: &'a str,
        /// One value per point/cell.
        values: &'a [f64],
    },
    /// A 3-vector per point/cell (displacement, heat flux, …).
    Vector {
        /// Array name shown in ParaView.
        name: &'a str,
        /// One `[x, y, z]` per point/cell.
        values: &'a [[f64; 3]],
    },
    /// Symmetric tensor per point/cell, written as 6 components named
    /// [`TENSOR_COMPONENTS`] (`XX, YY, ZZ, XY, YZ, XZ`).
    Tensor {
        /// Array name shown in ParaView.
        name: &'a str,
        /// One `[xx, yy, zz, xy, yz, xz]` per point/cell.
        values: &'a [[f64; 6]],
    },
    /// One `Int32` per point/cell (element kind, material id, …).
    Int {
        /// Array name shown in ParaView.
        name: &'a str,
        /// One value per point/cell.
        values: &'a [i32],
    },
}

impl Field<'_> {
    /// The array name.
    pub fn name(&self) -> &str {
        match self {
            Field::Scalar { name, .. }
            | Field::Vector { name, .. }
            | Field::Tensor { name, .. }
            | Field::Int { name, .. } => name,
        }
    }

    /// Number of points/cells the field has values for.
    pub fn len(&self) -> usize {
        match self {
            Field::Scalar { values, .. } => values.len(),
            Field::Vector { values, .. } => values.len(),
            Field::Tensor { values, .. } => values.len(),
            Field::Int { values, .. } => values.len(),
        }
    }

    /// Whether the field has no values.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Number of VTK components written: 1, 3 or 6.
    pub fn num_components(&self) -> usize {
        match self {
            Field::Scalar { .. } | Field::Int { .. } => 1,
            Field::Vector { .. } => 3,
            Field::Tensor { .. } => 6,
        }
    }

    /// The stored component names (tensors only).
    pub fn component_names(&self) -> &'static [&'static str] {
        match self {
            Field::Tensor { .. } => &TENSOR_COMPONENTS,
            _ => &[],
        }
    }

    /// The values as little-endian bytes and the VTK type name (`Float64`/`Int32`).
    pub(crate) fn le_bytes(&self) -> (&'static str, Vec<u8>) {
        fn f64s<'b>(it: impl Iterator<Item = &'b f64>) -> Vec<u8> {
            it.flat_map(|v| v.to_le_bytes()).collect()
        }
        match self {
            Field::Scalar { values, .. } => ("Float64", f64s(values.iter())),
            Field::Vector { values, .. } => ("Float64", f64s(values.iter().flatten())),
            Field::Tensor { values, .. } => ("Float64", f64s(values.iter().flatten())),
            Field::Int { values, .. } => (
                "Int32",
                values.iter().flat_map(|v| v.to_le_bytes()).collect(),
            ),
        }
    }
}

/// A `Float64` field-data array: global values of the whole file (one tuple of
/// `values.len()` components), e.g. `frequency_hz` of a mode shape.
#[derive(Clone, Copy, Debug)]
pub struct FieldData<'a> {
    /// Array name (not `TimeValue`, which [`VtuData::time`] writes).
    pub name: &'a str,
    /// The components of the single tuple.
    pub values: &'a [f64],
}

/// Units of the arrays brakefe writes (SI), for [`VtuData::units`].
pub const STANDARD_UNITS: &[(&str, &str)] = &[
    ("TimeValue", "s"),
    ("temperature", "K"),
    ("temperature_rise", "K"),
    ("displacement", "m"),
    ("stress", "Pa"),
    ("von_mises", "Pa"),
    ("principal_1", "Pa"),
    ("principal_2", "Pa"),
    ("principal_3", "Pa"),
    ("stress_rr", "Pa"),
    ("stress_axial", "Pa"),
    ("stress_hoop", "Pa"),
    ("stress_rx", "Pa"),
    ("frequency_hz", "Hz"),
    ("mode_shape", "1"),
];

/// Everything besides the grid that goes into one `.vtu`.
#[derive(Clone, Copy, Debug, Default)]
pub struct VtuData<'a> {
    /// One value per point for each array.
    pub point_data: &'a [Field<'a>],
    /// One value per cell (over all blocks, in order) for each array.
    pub cell_data: &'a [Field<'a>],
    /// Extra field data besides `TimeValue`.
    pub field_data: &'a [FieldData<'a>],
    /// Time of this file in seconds, written as field data `TimeValue`.
    pub time: Option<f64>,
    /// `(array name, unit)`: the unit label stored with the point, cell or field array of
    /// that name (e.g. `("temperature", "K")`, `("stress", "Pa")`); the first entry of a
    /// name wins, entries naming no array of the file are ignored, so one table such as
    /// [`STANDARD_UNITS`] serves every file.
    pub units: &'a [(&'a str, &'a str)],
}

/// Compression of the binary arrays.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Compression {
    /// Raw bytes.
    None,
    /// zlib (`vtkZLibDataCompressor`) at `level` 1 (fastest) … 9 (smallest).
    Zlib {
        /// zlib level, 1..=9.
        level: u32,
    },
}

/// Where the binary array bytes are stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DataFormat {
    /// After the XML in one `<AppendedData encoding="raw">` block (smallest, fastest; the
    /// file is then not well-formed XML, which VTK, ParaView and meshio accept).
    AppendedRaw,
    /// base64 text inside each `<DataArray>` (well-formed XML, 4/3 larger).
    InlineBase64,
}

/// How [`write_vtu_with`] encodes arrays.
///
/// The default is appended raw with zlib level 1. Measured with
/// `cargo run -p output --example vtu_size -- 66 50 2` (37 233 nodes, 6 600 Hex20,
/// temperature + 6-component stress, dev profile, 2 busy cores; median of 5):
///
/// | encoding                 | bytes     | ms/file |
/// |--------------------------|-----------|---------|
/// | uncompressed, appended   | 4 095 436 | 13      |
/// | uncompressed, base64     | 5 460 164 | 15      |
/// | zlib 1, appended (default)| 1 766 710 | 37     |
/// | zlib 2, appended         | 1 506 245 | 61      |
/// | zlib 3, appended         | 1 442 299 | 76      |
/// | zlib 6, appended         | 1 422 045 | 132     |
/// | zlib 9, appended         | 1 417 107 | 224     |
/// | zlib 1, base64           | 2 355 199 | 64      |
///
/// Level 1 gives 43 % of the raw size at a few times the raw write time (still far below
/// the solve time of a step); higher levels gain ≤ 20 % for 2–6× the time. vtkio's zlib
/// took ~290 ms per file of this size.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VtuOptions {
    /// Array compression.
    pub compression: Compression,
    /// Appended or inline storage.
    pub format: DataFormat,
}

impl Default for VtuOptions {
    fn default() -> Self {
        VtuOptions {
            compression: Compression::Zlib { level: 1 },
            format: DataFormat::AppendedRaw,
        }
    }
}

/// Write an XML `UnstructuredGrid` with one cell type and point/cell arrays, using the
/// default [`VtuOptions`] (kept for callers of the first API; see [`write_vtu_with`]).
pub fn write_vtu(
    path: &Path,
    points: &[[f64; 3]],
    cells: &Cells,
    point_data: &[Field],
    cell_data: &[Field],
) -> Result<(), OutputError> {
    let data = VtuData {
        point_data,
        cell_data,
        ..VtuData::default()
    };
    write_vtu_with(
        path,
        points,
        std::slice::from_ref(cells),
        &data,
        &VtuOptions::default(),
    )
}

/// Write an XML `UnstructuredGrid`: `points`, the cell `blocks` in order (mixed types
/// allowed), arrays, field data and units of `data`, encoded as `options` says.
///
/// Checks before anything is written: each block's connectivity length a multiple of its
/// `nnode`, every index `< points.len()`, each point array has `points.len()` and each
/// cell array `ncell` values, names non-empty and unique within point, cell and field
/// data, unit entries non-empty, zlib level in 1..=9, and all coordinates,
/// values and the time finite ([`OutputError::NonFinite`] names the array and the index).
/// The file is written with [`atomic_write`].
pub fn write_vtu_with(
    path: &Path,
    points: &[[f64; 3]],
    blocks: &[Cells],
    data: &VtuData,
    options: &VtuOptions,
) -> Result<(), OutputError> {
    validate(path, points, blocks, data, options)?;
    let bytes = vtu_xml::encode(points, blocks, data, options);
    atomic_write(path, &bytes)
}

/// The checks listed on [`write_vtu_with`].
fn validate(
    path: &Path,
    points: &[[f64; 3]],
    blocks: &[Cells],
    data: &VtuData,
    options: &VtuOptions,
) -> Result<(), OutputError> {
    if let Compression::Zlib { level } = options.compression {
        if !(1..=9).contains(&level) {
            return Err(OutputError::invalid(
                path,
                format!("zlib level {level} outside 1..=9"),
            ));
        }
    }
    let ncell = validate_cells(path, points, blocks)?;
    check_finite(
        path,
        "point coordinates",
        points.iter().map(|p| p.as_slice()),
    )?;
    for (kind, fields, n) in [
        ("point", data.point_data, points.len()),
        ("cell", data.cell_data, ncell),
    ] {
        for (k, f) in fields.iter().enumerate() {
            check_name(
                path,
                kind,
                k,
                f.name(),
                fields[..k].iter().map(|g| g.name()),
            )?;
            if f.len() != n {
                let name = f.name();
                return Err(OutputError::invalid(
                    path,
                    format!("{kind} field {name:?} has {} values, expected {n}", f.len()),
                ));
            }
            check_field_finite(path, kind, f)?;
        }
    }
    validate_field_data(path, data)?;
    for (name, unit) in data.units {
        if name.is_empty() || unit.is_empty() {
            return Err(OutputError::invalid(
                path,
                format!("unit entry ({name:?}, {unit:?}) has an empty name or unit"),
            ));
        }
    }
    Ok(())
}

/// Block checks; returns the total number of cells.
fn validate_cells(
    path: &Path,
    points: &[[f64; 3]],
    blocks: &[Cells],
) -> Result<usize, OutputError> {
    let mut ncell = 0usize;
    for (b, cells) in blocks.iter().enumerate() {
        let nnode = cells.cell_type.nodes_per_cell();
        if !cells.connectivity.len().is_multiple_of(nnode) {
            return Err(OutputError::invalid(
                path,
                format!(
                    "connectivity has {} entries, not a multiple of {nnode} ({:?}, block {b})",
                    cells.connectivity.len(),
                    cells.cell_type
                ),
            ));
        }
        if let Some((k, &i)) = cells
            .connectivity
            .iter()
            .enumerate()
            .find(|(_, &i)| i >= points.len())
        {
            return Err(OutputError::invalid(
                path,
                format!(
                    "cell {} refers to point {i}, but there are {} points",
                    ncell + k / nnode,
                    points.len()
                ),
            ));
        }
        ncell += cells.num_cells();
    }
    if points.len() > u32::MAX as usize || ncell > u32::MAX as usize {
        return Err(OutputError::invalid(path, "more than 2^32 points or cells"));
    }
    Ok(ncell)
}

/// Field data: names, the reserved `TimeValue`, finite values and time.
fn validate_field_data(path: &Path, data: &VtuData) -> Result<(), OutputError> {
    if let Some(t) = data.time {
        if !t.is_finite() {
            return Err(OutputError::NonFinite {
                path: path.to_path_buf(),
                what: "TimeValue".to_string(),
                index: 0,
                value: t,
            });
        }
    }
    let fd = data.field_data;
    for (k, f) in fd.iter().enumerate() {
        check_name(
            path,
            "field-data",
            k,
            f.name,
            fd[..k].iter().map(|g| g.name),
        )?;
        if f.name == "TimeValue" {
            return Err(OutputError::invalid(
                path,
                "field data \"TimeValue\" is written from VtuData::time; do not pass it",
            ));
        }
        if f.values.is_empty() {
            return Err(OutputError::invalid(
                path,
                format!("field data {:?} has no values", f.name),
            ));
        }
        let what = format!("field data {:?}", f.name);
        check_finite(path, &what, f.values.iter().map(std::slice::from_ref))?;
    }
    Ok(())
}

/// Non-empty name, not among `earlier`.
fn check_name<'n>(
    path: &Path,
    kind: &str,
    k: usize,
    name: &str,
    mut earlier: impl Iterator<Item = &'n str>,
) -> Result<(), OutputError> {
    if name.is_empty() {
        return Err(OutputError::invalid(
            path,
            format!("{kind} field #{k} has an empty name"),
        ));
    }
    if earlier.any(|g| g == name) {
        return Err(OutputError::invalid(
            path,
            format!("duplicate {kind} field {name:?}"),
        ));
    }
    Ok(())
}

fn check_field_finite(path: &Path, kind: &str, f: &Field) -> Result<(), OutputError> {
    let what = format!("{kind} field {:?}", f.name());
    match f {
        Field::Scalar { values, .. } => {
            check_finite(path, &what, values.iter().map(std::slice::from_ref))
        }
        Field::Vector { values, .. } => {
            check_finite(path, &what, values.iter().map(|v| v.as_slice()))
        }
        Field::Tensor { values, .. } => {
            check_finite(path, &what, values.iter().map(|v| v.as_slice()))
        }
        Field::Int { .. } => Ok(()),
    }
}

/// Fail with [`OutputError::NonFinite`] at the first item containing NaN or ±∞.
fn check_finite<'a>(
    path: &Path,
    what: &str,
    items: impl Iterator<Item = &'a [f64]>,
) -> Result<(), OutputError> {
    for (index, item) in items.enumerate() {
        if let Some(&value) = item.iter().find(|v| !v.is_finite()) {
            return Err(OutputError::NonFinite {
                path: path.to_path_buf(),
                what: what.to_string(),
                index,
                value,
            });
        }
    }
    Ok(())
}
