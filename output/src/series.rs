//! Reading back the XML headers of written `.vtu`/`.pvd` files, and the consistency check
//! of a time series.
//!
//! ParaView assumes that every file of a `.pvd` has the same arrays: an array missing at
//! some times reads as zeros in Plot Data Over Time, colours grey, and is dropped by
//! filters. [`check_series_consistent`] asserts the opposite on a written collection:
//! every file has the same point, cell and field arrays (names, types, components and
//! component names) and a `TimeValue` equal to its `.pvd` timestep.
//!
//! Only the XML before `<AppendedData>` is parsed (array descriptions and the ASCII field
//! data that [`crate::write_vtu_with`] writes); binary arrays are not decoded.

use std::fs;
use std::path::{Path, PathBuf};

use crate::OutputError;

/// The description of one `<DataArray>` as written in the file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ArrayInfo {
    /// `Name`.
    pub name: String,
    /// `type` (`Float64`, `Int32`, …).
    pub vtk_type: String,
    /// `NumberOfComponents` (1 when absent).
    pub components: usize,
    /// `ComponentName0…` in order (empty when none).
    pub component_names: Vec<String>,
    /// The `UNITS_LABEL` information key, when present.
    pub unit: Option<String>,
}

/// What a `.vtu` header says: arrays of each kind and the ASCII field data values.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VtuInfo {
    /// `NumberOfPoints`.
    pub num_points: usize,
    /// `NumberOfCells`.
    pub num_cells: usize,
    /// Arrays of `<PointData>`.
    pub point_arrays: Vec<ArrayInfo>,
    /// Arrays of `<CellData>`.
    pub cell_arrays: Vec<ArrayInfo>,
    /// Arrays of `<FieldData>` with their values (ASCII arrays only; empty otherwise).
    pub field_arrays: Vec<(ArrayInfo, Vec<f64>)>,
}

impl VtuInfo {
    /// The `TimeValue` field data, when present.
    pub fn time_value(&self) -> Option<f64> {
        self.field_arrays
            .iter()
            .find(|(a, _)| a.name == "TimeValue")
            .and_then(|(_, v)| v.first().copied())
    }
}

/// One `<DataSet>` of a `.pvd`: its timestep and the file resolved against the `.pvd`'s
/// directory.
#[derive(Clone, Debug, PartialEq)]
pub struct PvdEntry {
    /// `timestep`.
    pub time: f64,
    /// `file`, joined to the `.pvd`'s directory.
    pub file: PathBuf,
}

/// Summary of a consistent series: the common header and the times.
#[derive(Clone, Debug, PartialEq)]
pub struct SeriesReport {
    /// The header of the first file (all files have the same arrays).
    pub first: VtuInfo,
    /// The entries in `.pvd` order.
    pub entries: Vec<PvdEntry>,
}

pub(crate) fn parse_err(path: &Path, reason: impl Into<String>) -> OutputError {
    OutputError::Parse {
        path: path.to_path_buf(),
        line: 0,
        reason: reason.into(),
    }
}

/// The value of attribute `name` in the start tag `tag` (the text between `<` and `>`).
pub(crate) fn attr(tag: &str, name: &str) -> Option<String> {
    let key = format!(" {name}=\"");
    let at = tag.find(&key)? + key.len();
    let end = tag[at..].find('"')? + at;
    Some(unescape(&tag[at..end]))
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&amp;", "&")
}

/// The text of `xml` between the first `<{name}` start tag and its `</{name}>`, or "".
pub(crate) fn section<'x>(xml: &'x str, name: &str) -> &'x str {
    let open = format!("<{name}>");
    let Some(start) = xml.find(&open) else {
        return "";
    };
    let body = &xml[start + open.len()..];
    let close = format!("</{name}>");
    body.find(&close).map_or("", |end| &body[..end])
}

/// All `<DataArray …>` elements of `section`: (start tag, element content).
pub(crate) fn data_arrays(section: &str) -> Vec<(&str, &str)> {
    let mut out = Vec::new();
    let mut rest = section;
    while let Some(at) = rest.find("<DataArray") {
        let after = &rest[at..];
        let Some(end) = after.find('>') else { break };
        let tag = &after[..end];
        if tag.ends_with('/') {
            out.push((tag, ""));
            rest = &after[end + 1..];
            continue;
        }
        let content = &after[end + 1..];
        let close = content.find("</DataArray>").unwrap_or(content.len());
        out.push((tag, &content[..close]));
        rest = &content[close..];
    }
    out
}

fn array_info(path: &Path, tag: &str, content: &str) -> Result<ArrayInfo, OutputError> {
    let name = attr(tag, "Name").ok_or_else(|| parse_err(path, "DataArray without Name"))?;
    let components = match attr(tag, "NumberOfComponents") {
        Some(c) => c.parse().map_err(|_| {
            parse_err(
                path,
                format!("array {name:?}: bad NumberOfComponents {c:?}"),
            )
        })?,
        None => 1,
    };
    let component_names = (0..)
        .map_while(|k| attr(tag, &format!("ComponentName{k}")))
        .collect();
    let unit = content.find("name=\"UNITS_LABEL\"").and_then(|at| {
        let s = &content[at..];
        let open = s.find('>')? + 1;
        let close = s.find("</InformationKey>")?;
        Some(unescape(s[open..close].trim()))
    });
    Ok(ArrayInfo {
        vtk_type: attr(tag, "type").unwrap_or_default(),
        name,
        components,
        component_names,
        unit,
    })
}

/// Parse the header of a `.vtu` (the XML before any `<AppendedData>`).
pub fn read_vtu_info(path: &Path) -> Result<VtuInfo, OutputError> {
    let bytes = fs::read(path).map_err(|e| OutputError::io(path, "read", e))?;
    let head_len = find_bytes(&bytes, b"<AppendedData").unwrap_or(bytes.len());
    let xml = std::str::from_utf8(&bytes[..head_len])
        .map_err(|e| parse_err(path, format!("header is not UTF-8: {e}")))?;
    if !xml.contains("type=\"UnstructuredGrid\"") {
        return Err(parse_err(path, "not a VTK UnstructuredGrid file"));
    }
    let piece_at = xml
        .find("<Piece")
        .ok_or_else(|| parse_err(path, "no <Piece>"))?;
    let piece_tag = &xml[piece_at..piece_at + xml[piece_at..].find('>').unwrap_or(0)];
    let count = |name| -> Result<usize, OutputError> {
        attr(piece_tag, name)
            .and_then(|v| v.parse().ok())
            .ok_or_else(|| parse_err(path, format!("<Piece> without a valid {name}")))
    };
    let arrays = |name| -> Result<Vec<ArrayInfo>, OutputError> {
        data_arrays(section(xml, name))
            .into_iter()
            .map(|(t, c)| array_info(path, t, c))
            .collect()
    };
    let mut field_arrays = Vec::new();
    for (tag, content) in data_arrays(section(&xml[..piece_at], "FieldData")) {
        let info = array_info(path, tag, content)?;
        let text = content.split('<').next().unwrap_or("");
        let values = if attr(tag, "format").as_deref() == Some("ascii") {
            text.split_whitespace()
                .map(|v| v.parse::<f64>())
                .collect::<Result<Vec<f64>, _>>()
                .map_err(|e| parse_err(path, format!("field data {:?}: {e}", info.name)))?
        } else {
            Vec::new()
        };
        field_arrays.push((info, values));
    }
    Ok(VtuInfo {
        num_points: count("NumberOfPoints")?,
        num_cells: count("NumberOfCells")?,
        point_arrays: arrays("PointData")?,
        cell_arrays: arrays("CellData")?,
        field_arrays,
    })
}

pub(crate) fn find_bytes(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

/// The `(timestep, file)` entries of a `.pvd`, files resolved against its directory.
pub fn read_pvd(path: &Path) -> Result<Vec<PvdEntry>, OutputError> {
    let xml = fs::read_to_string(path).map_err(|e| OutputError::io(path, "read", e))?;
    if !xml.contains("type=\"Collection\"") {
        return Err(parse_err(path, "not a VTK Collection file"));
    }
    let base = path.parent().unwrap_or(Path::new("."));
    let mut entries = Vec::new();
    for (k, chunk) in xml.split("<DataSet").skip(1).enumerate() {
        let tag = format!(" {}", chunk.split('>').next().unwrap_or(""));
        let file = attr(&tag, "file")
            .ok_or_else(|| parse_err(path, format!("DataSet {k} without file")))?;
        let time = attr(&tag, "timestep")
            .and_then(|t| t.parse::<f64>().ok())
            .ok_or_else(|| parse_err(path, format!("DataSet {k} ({file}): bad timestep")))?;
        entries.push(PvdEntry {
            time,
            file: base.join(file),
        });
    }
    Ok(entries)
}

/// Check that every file of the `.pvd` at `pvd` has the same point, cell and field arrays
/// (name, type, components, component names, unit) as the first, and a `TimeValue` equal
/// to its timestep (exactly: both are written with round-trip formatting).
///
/// Errors are [`OutputError::Invalid`] naming the file and the first difference.
pub fn check_series_consistent(pvd: &Path) -> Result<SeriesReport, OutputError> {
    let entries = read_pvd(pvd)?;
    let Some(first_entry) = entries.first() else {
        return Err(OutputError::invalid(pvd, "collection has no DataSet"));
    };
    let first = read_vtu_info(&first_entry.file)?;
    let shape = |info: &VtuInfo| {
        let fields: Vec<ArrayInfo> = info.field_arrays.iter().map(|(a, _)| a.clone()).collect();
        (info.point_arrays.clone(), info.cell_arrays.clone(), fields)
    };
    let want = shape(&first);
    for entry in &entries {
        let info = read_vtu_info(&entry.file)?;
        let got = shape(&info);
        for (kind, w, g) in [
            ("point", &want.0, &got.0),
            ("cell", &want.1, &got.1),
            ("field", &want.2, &got.2),
        ] {
            if w != g {
                let names =
                    |v: &Vec<ArrayInfo>| v.iter().map(|a| a.name.clone()).collect::<Vec<_>>();
                return Err(OutputError::invalid(
                    &entry.file,
                    format!(
                        "{kind} arrays differ from {}: {:?} here, {:?} there{}",
                        first_entry.file.display(),
                        names(g),
                        names(w),
                        if names(g) == names(w) {
                            " (same names, different type/components/unit)"
                        } else {
                            ""
                        }
                    ),
                ));
            }
        }
        match info.time_value() {
            Some(t) if t == entry.time => {}
            Some(t) => {
                return Err(OutputError::invalid(
                    &entry.file,
                    format!(
                        "TimeValue {t} differs from the .pvd timestep {}",
                        entry.time
                    ),
                ))
            }
            None => {
                return Err(OutputError::invalid(
                    &entry.file,
                    "no ASCII TimeValue field data",
                ))
            }
        }
    }
    Ok(SeriesReport { first, entries })
}
