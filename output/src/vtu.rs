//! VTK XML `UnstructuredGrid` (`.vtu`) files through vtkio.
//!
//! Glossary: `npoint` points, `ncell` cells of one [`CellType`] with `nnode` nodes each;
//! `connectivity` is the flat `ncell·nnode` node list, `offsets[e] = (e+1)·nnode` the
//! *end* of cell `e` in it (VTK XML has no leading 0).
//!
//! Encoding: binary inline (base64), little-endian, `UInt64` headers, `Float64` values,
//! uncompressed. Read back by vtkio, meshio 5.3 and VTK 9.7.
//!
//! Why not zlib: vtkio 0.7.0-rc2 builds a new deflate state for every 32 KiB block and
//! spends most of its time zeroing it; on the default 37k-node sector, zlib output took
//! 6 s for 21 files (longer than the 200-step solve) against 1 s uncompressed, for a 2×
//! smaller file. Files are read by ParaView either way.

use std::path::Path;

use vtkio::model::{
    self, Attribute, Attributes, ByteOrder, DataArray, DataSet, ElementType, UnstructuredGridPiece,
    Version, VertexNumbers, Vtk,
};
use vtkio::xml::{Compressor, VTKFile};

use crate::{atomic_write, OutputError};

/// Element kinds brakefe writes; brakefe's node order equals VTK's for all of them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CellType {
    /// 2-node line, `VTK_LINE` = 3.
    Line2,
    /// 3-node line (ends, then midpoint), `VTK_QUADRATIC_EDGE` = 21.
    Line3,
    /// 8-node serendipity quadrilateral, `VTK_QUADRATIC_QUAD` = 23.
    Quad8,
    /// 20-node serendipity hexahedron, `VTK_QUADRATIC_HEXAHEDRON` = 25.
    Hex20,
}

impl CellType {
    /// The VTK cell type id (3, 21, 23, 25).
    pub const fn vtk_id(self) -> u8 {
        match self {
            CellType::Line2 => 3,
            CellType::Line3 => 21,
            CellType::Quad8 => 23,
            CellType::Hex20 => 25,
        }
    }

    /// Number of nodes per cell (2, 3, 8, 20).
    pub const fn nodes_per_cell(self) -> usize {
        match self {
            CellType::Line2 => 2,
            CellType::Line3 => 3,
            CellType::Quad8 => 8,
            CellType::Hex20 => 20,
        }
    }

    fn to_vtkio(self) -> model::CellType {
        match self {
            CellType::Line2 => model::CellType::Line,
            CellType::Line3 => model::CellType::QuadraticEdge,
            CellType::Quad8 => model::CellType::QuadraticQuad,
            CellType::Hex20 => model::CellType::QuadraticHexahedron,
        }
    }
}

/// All cells of a mesh: one cell type and the flat connectivity (`nnode` point indices
/// per cell, brakefe node order = VTK node order).
#[derive(Clone, Copy, Debug)]
pub struct Cells<'a> {
    /// The type shared by every cell.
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

/// A named array with one value per point or per cell.
#[derive(Clone, Copy, Debug)]
pub enum Field<'a> {
    /// One number per point/cell (temperature, von Mises stress, …).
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
    /// symmetric tensor per point/cell, components xx, yy, zz, xy, yz, xz; written as a 9-component VTK tensor
    Tensor {
        /// Array name shown in ParaView.
        name: &'a str,
        /// One `[xx, yy, zz, xy, yz, xz]` per point/cell.
        values: &'a [[f64; 6]],
    },
}

impl Field<'_> {
    /// The array name.
    pub fn name(&self) -> &str {
        match self {
            Field::Scalar { name, .. }
            | Field::Vector { name, .. }
            | Field::Tensor { name, .. } => name,
        }
    }

    /// Number of points/cells the field has values for.
    pub fn len(&self) -> usize {
        match self {
            Field::Scalar { values, .. } => values.len(),
            Field::Vector { values, .. } => values.len(),
            Field::Tensor { values, .. } => values.len(),
        }
    }

    /// Whether the field has no values.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Number of VTK components written: 1, 3 or 9.
    pub fn num_components(&self) -> usize {
        match self {
            Field::Scalar { .. } => 1,
            Field::Vector { .. } => 3,
            Field::Tensor { .. } => 9,
        }
    }

    /// The values as written, flattened; tensors expanded to full row-major 3×3
    /// `[xx xy xz; xy yy yz; xz yz zz]`.
    fn flat(&self) -> Vec<f64> {
        match self {
            Field::Scalar { values, .. } => values.to_vec(),
            Field::Vector { values, .. } => values.iter().flatten().copied().collect(),
            Field::Tensor { values, .. } => values
                .iter()
                .flat_map(|&[xx, yy, zz, xy, yz, xz]| [xx, xy, xz, xy, yy, yz, xz, yz, zz])
                .collect(),
        }
    }

    fn element_type(&self) -> ElementType {
        match self {
            Field::Scalar { .. } => ElementType::Scalars {
                num_comp: 1,
                lookup_table: None,
            },
            Field::Vector { .. } => ElementType::Vectors,
            Field::Tensor { .. } => ElementType::Tensors,
        }
    }
}

/// Write an XML `UnstructuredGrid` with `Float64` points and fields, binary inline
/// (base64, uncompressed).
///
/// Checks before anything is written: connectivity length a multiple of `nnode`, every
/// index `< points.len()`, each point field has `points.len()` and each cell field
/// `ncell` values, names non-empty and unique within point and within cell data, and all
/// coordinates and values finite ([`OutputError::NonFinite`] names the field and the
/// point/cell index). The file is written with [`atomic_write`].
pub fn write_vtu(
    path: &Path,
    points: &[[f64; 3]],
    cells: &Cells,
    point_data: &[Field],
    cell_data: &[Field],
) -> Result<(), OutputError> {
    let ncell = validate(path, points, cells, point_data, cell_data)?;
    let nnode = cells.cell_type.nodes_per_cell();

    let connectivity: Vec<u64> = cells.connectivity.iter().map(|&i| i as u64).collect();
    let offsets: Vec<u64> = (1..=ncell).map(|e| (e * nnode) as u64).collect();
    let attribute = |f: &Field| {
        Attribute::DataArray(DataArray {
            name: f.name().to_string(),
            elem: f.element_type(),
            data: f.flat().into(),
        })
    };
    let piece = UnstructuredGridPiece {
        points: points
            .iter()
            .flatten()
            .copied()
            .collect::<Vec<f64>>()
            .into(),
        cells: model::Cells {
            cell_verts: VertexNumbers::XML {
                connectivity,
                offsets,
            },
            types: vec![cells.cell_type.to_vtkio(); ncell],
        },
        data: Attributes {
            point: point_data.iter().map(attribute).collect(),
            cell: cell_data.iter().map(attribute).collect(),
        },
    };
    let vtk = Vtk {
        version: Version::new_xml(1, 0),
        title: String::new(),
        byte_order: ByteOrder::LittleEndian,
        data: DataSet::inline(piece),
        file_path: None,
    };

    let vtk_err = |reason: String| OutputError::Vtk {
        path: path.to_path_buf(),
        reason,
    };
    let file: VTKFile = vtk
        .try_into_xml_format(Compressor::None, 0)
        .map_err(|e| vtk_err(e.to_string()))?;
    let mut bytes = Vec::new();
    file.write(&mut bytes).map_err(|e| vtk_err(e.to_string()))?;
    let mut xml = String::from_utf8(bytes).map_err(|e| vtk_err(e.to_string()))?;
    relabel_topology_as_int64(&mut xml).map_err(vtk_err)?;
    xml.push('\n');
    atomic_write(path, xml.as_bytes())
}

/// Declare `connectivity` and `offsets` as `Int64` instead of vtkio's `UInt64`.
///
/// All values are below 2^63, so the little-endian bytes are identical. `Int64` is VTK's
/// own `vtkIdType`; with `UInt64`, meshio adds an `int64` point offset and numpy promotes
/// the connectivity to `float64`, which breaks indexing in post-processing scripts.
fn relabel_topology_as_int64(xml: &mut String) -> Result<(), String> {
    let cells_at = xml
        .find("<Cells>")
        .ok_or("vtkio output has no <Cells> element")?;
    for name in ["connectivity", "offsets"] {
        let from = format!("<DataArray type=\"UInt64\" Name=\"{name}\"");
        let to = format!("<DataArray type=\"Int64\" Name=\"{name}\"");
        let at = xml[cells_at..]
            .find(&from)
            .ok_or_else(|| format!("vtkio output has no UInt64 {name} array"))?;
        xml.replace_range(cells_at + at..cells_at + at + from.len(), &to);
    }
    Ok(())
}

/// The checks listed on [`write_vtu`]; returns the number of cells.
fn validate(
    path: &Path,
    points: &[[f64; 3]],
    cells: &Cells,
    point_data: &[Field],
    cell_data: &[Field],
) -> Result<usize, OutputError> {
    let nnode = cells.cell_type.nodes_per_cell();
    let ncell = cells.num_cells();
    if !cells.connectivity.len().is_multiple_of(nnode) {
        return Err(OutputError::invalid(
            path,
            format!(
                "connectivity has {} entries, not a multiple of {nnode} ({:?})",
                cells.connectivity.len(),
                cells.cell_type
            ),
        ));
    }
    if points.len() > u32::MAX as usize || ncell > u32::MAX as usize {
        return Err(OutputError::invalid(path, "more than 2^32 points or cells"));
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
                k / nnode,
                points.len()
            ),
        ));
    }
    check_finite(
        path,
        "point coordinates",
        points.iter().map(|p| p.as_slice()),
    )?;
    for (kind, fields, n) in [
        ("point", point_data, points.len()),
        ("cell", cell_data, ncell),
    ] {
        for (k, f) in fields.iter().enumerate() {
            let name = f.name();
            if name.is_empty() {
                return Err(OutputError::invalid(
                    path,
                    format!("{kind} field #{k} has an empty name"),
                ));
            }
            if fields[..k].iter().any(|g| g.name() == name) {
                return Err(OutputError::invalid(
                    path,
                    format!("duplicate {kind} field {name:?}"),
                ));
            }
            if f.len() != n {
                return Err(OutputError::invalid(
                    path,
                    format!("{kind} field {name:?} has {} values, expected {n}", f.len()),
                ));
            }
            let what = format!("{kind} field {name:?}");
            match f {
                Field::Scalar { values, .. } => {
                    check_finite(path, &what, values.iter().map(std::slice::from_ref))?
                }
                Field::Vector { values, .. } => {
                    check_finite(path, &what, values.iter().map(|v| v.as_slice()))?
                }
                Field::Tensor { values, .. } => {
                    check_finite(path, &what, values.iter().map(|v| v.as_slice()))?
                }
            }
        }
    }
    Ok(ncell)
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
