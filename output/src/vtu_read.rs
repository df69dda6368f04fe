//! Reading the points and scalar point arrays of a `.vtu` written by
//! [`crate::write_vtu_with`], for plots of the stored fields (temperature through the
//! thickness, radial profiles).
//!
//! Hand-written because it is the inverse of this crate's own writer and must be fast:
//! vtkio (the maintained Rust VTK crate, kept as a test dependency) parses every array of
//! the file, including the connectivity, into its own model, and does not give the
//! `UNITS_LABEL` keys; reading two arrays of a 37 000-node sector file this way is a
//! single pass over the bytes.
//!
//! Supported: exactly what the writer produces — `header_type="UInt64"`, little-endian,
//! `Float64` arrays, `format="appended"` with `<AppendedData encoding="raw">`, either
//! uncompressed (`[nbytes]` header) or `vtkZLibDataCompressor`
//! (`[nblocks, block_size, last_size, csize_1 … csize_n]` then the zlib blocks). Anything
//! else is an [`OutputError::Parse`] naming the file and what is not supported.

use std::fs;
use std::io::Read as _;
use std::path::Path;

use crate::series::{attr, data_arrays, find_bytes, parse_err, section};
use crate::OutputError;

/// Points and the requested scalar point arrays of one `.vtu`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VtuFields {
    /// Point coordinates (strip: r, x, 0; sector: x, y, z).
    pub points: Vec<[f64; 3]>,
    /// `(name, one value per point)` in the order requested.
    pub arrays: Vec<(String, Vec<f64>)>,
}

impl VtuFields {
    /// The values of array `name`, when it was read.
    pub fn array(&self, name: &str) -> Option<&[f64]> {
        self.arrays
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
    }
}

/// The cells of one `.vtu`: VTK type id per cell and the flat connectivity, cell `e`
/// being `connectivity[offsets[e − 1]..offsets[e]]` (`offsets[−1]` = 0).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VtuCells {
    pub types: Vec<u8>,
    pub offsets: Vec<usize>,
    pub connectivity: Vec<usize>,
}

/// Read the points and the scalar `Float64` point arrays `names` of the `.vtu` at `path`.
///
/// An array that is absent, not a scalar or not `Float64` is an error naming it.
pub fn read_vtu_fields(path: &Path, names: &[&str]) -> Result<VtuFields, OutputError> {
    read_vtu(path, names, false).map(|(f, _)| f)
}

/// [`read_vtu_fields`] and the cells (`Int64` `connectivity` and `offsets`, `UInt8`
/// `types`), for interpolation with the element shape functions.
pub fn read_vtu_fields_and_cells(
    path: &Path,
    names: &[&str],
) -> Result<(VtuFields, VtuCells), OutputError> {
    read_vtu(path, names, true)
}

fn read_vtu(
    path: &Path,
    names: &[&str],
    with_cells: bool,
) -> Result<(VtuFields, VtuCells), OutputError> {
    let bytes = fs::read(path).map_err(|e| OutputError::io(path, "read", e))?;
    let head_len = find_bytes(&bytes, b"<AppendedData")
        .ok_or_else(|| parse_err(path, "no <AppendedData> (only appended raw files are read)"))?;
    let xml = std::str::from_utf8(&bytes[..head_len])
        .map_err(|e| parse_err(path, format!("header is not UTF-8: {e}")))?;
    if !xml.contains("header_type=\"UInt64\"") || !xml.contains("byte_order=\"LittleEndian\"") {
        return Err(parse_err(
            path,
            "only little-endian UInt64-header files are read",
        ));
    }
    let zlib = xml.contains("compressor=\"vtkZLibDataCompressor\"");
    let after = &bytes[head_len..];
    let underscore = after
        .iter()
        .position(|&b| b == b'_')
        .ok_or_else(|| parse_err(path, "<AppendedData> without '_'"))?;
    let data = &after[underscore + 1..];
    let npoint: usize = xml
        .find("<Piece")
        .and_then(|at| attr(&xml[at..at + xml[at..].find('>')?], "NumberOfPoints"))
        .and_then(|v| v.parse().ok())
        .ok_or_else(|| parse_err(path, "<Piece> without a valid NumberOfPoints"))?;

    let read = |tag: &str, what: &str, ncomp: usize| -> Result<Vec<f64>, OutputError> {
        if attr(tag, "type").as_deref() != Some("Float64") {
            return Err(parse_err(path, format!("{what} is not Float64")));
        }
        let offset: usize = attr(tag, "offset")
            .and_then(|o| o.parse().ok())
            .ok_or_else(|| parse_err(path, format!("{what}: not appended (no offset)")))?;
        let raw = decode(path, data, offset, zlib, what)?;
        if raw.len() != npoint * ncomp * 8 {
            return Err(parse_err(
                path,
                format!(
                    "{what}: {} bytes, expected {}",
                    raw.len(),
                    npoint * ncomp * 8
                ),
            ));
        }
        Ok(raw
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
            .collect())
    };

    let points_tag = data_arrays(section(xml, "Points"))
        .first()
        .map(|(t, _)| *t)
        .ok_or_else(|| parse_err(path, "no <Points> array"))?;
    let flat = read(points_tag, "Points", 3)?;
    let points = flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();

    let point_data = data_arrays(section(xml, "PointData"));
    let mut arrays = Vec::with_capacity(names.len());
    for &name in names {
        let (tag, _) = point_data
            .iter()
            .find(|(t, _)| attr(t, "Name").as_deref() == Some(name))
            .ok_or_else(|| parse_err(path, format!("no point array {name:?}")))?;
        let comps = attr(tag, "NumberOfComponents").unwrap_or_else(|| "1".into());
        if comps != "1" {
            return Err(parse_err(
                path,
                format!("point array {name:?} is not a scalar"),
            ));
        }
        arrays.push((
            name.to_string(),
            read(tag, &format!("point array {name:?}"), 1)?,
        ));
    }
    let mut cells = VtuCells::default();
    if with_cells {
        let tags = data_arrays(section(xml, "Cells"));
        let find = |name: &str, ty: &str| -> Result<Vec<u8>, OutputError> {
            let (tag, _) = tags
                .iter()
                .find(|(t, _)| attr(t, "Name").as_deref() == Some(name))
                .ok_or_else(|| parse_err(path, format!("no cell array {name:?}")))?;
            if attr(tag, "type").as_deref() != Some(ty) {
                return Err(parse_err(path, format!("cell array {name:?} is not {ty}")));
            }
            let offset: usize = attr(tag, "offset")
                .and_then(|o| o.parse().ok())
                .ok_or_else(|| parse_err(path, format!("{name}: not appended (no offset)")))?;
            decode(path, data, offset, zlib, name)
        };
        let ints = |raw: Vec<u8>, name: &str| -> Result<Vec<usize>, OutputError> {
            raw.chunks_exact(8)
                .map(|c| {
                    let v = i64::from_le_bytes(c.try_into().unwrap_or([0; 8]));
                    usize::try_from(v)
                        .map_err(|_| parse_err(path, format!("{name}: negative entry {v}")))
                })
                .collect()
        };
        cells.connectivity = ints(find("connectivity", "Int64")?, "connectivity")?;
        cells.offsets = ints(find("offsets", "Int64")?, "offsets")?;
        cells.types = find("types", "UInt8")?;
        let bad_end = cells
            .offsets
            .last()
            .is_some_and(|&e| e != cells.connectivity.len());
        if cells.types.len() != cells.offsets.len()
            || bad_end
            || cells.offsets.windows(2).any(|w| w[1] < w[0])
            || cells.connectivity.iter().any(|&i| i >= npoint)
        {
            return Err(parse_err(
                path,
                "inconsistent cells (types, offsets and connectivity do not agree)",
            ));
        }
    }
    Ok((VtuFields { points, arrays }, cells))
}

/// The little-endian u64 at `data[at..at + 8]`.
fn u64_at(path: &Path, data: &[u8], at: usize, what: &str) -> Result<usize, OutputError> {
    data.get(at..at + 8)
        .and_then(|b| b.try_into().ok())
        .map(|b| u64::from_le_bytes(b) as usize)
        .ok_or_else(|| parse_err(path, format!("{what}: appended data ends inside a header")))
}

/// The raw bytes of the array stored at `offset` of the appended block.
fn decode(
    path: &Path,
    data: &[u8],
    offset: usize,
    zlib: bool,
    what: &str,
) -> Result<Vec<u8>, OutputError> {
    let truncated = || parse_err(path, format!("{what}: appended data ends inside the array"));
    if !zlib {
        let n = u64_at(path, data, offset, what)?;
        let body = data.get(offset + 8..offset + 8 + n).ok_or_else(truncated)?;
        return Ok(body.to_vec());
    }
    let nblocks = u64_at(path, data, offset, what)?;
    let block = u64_at(path, data, offset + 8, what)?;
    let last = u64_at(path, data, offset + 16, what)?;
    let mut at = offset + 24 + 8 * nblocks;
    if at > data.len() {
        return Err(truncated());
    }
    let mut out = Vec::with_capacity(nblocks.saturating_sub(1) * block + last);
    for k in 0..nblocks {
        let csize = u64_at(path, data, offset + 24 + 8 * k, what)?;
        let body = data.get(at..at + csize).ok_or_else(truncated)?;
        let before = out.len();
        flate2::read::ZlibDecoder::new(body)
            .read_to_end(&mut out)
            .map_err(|e| parse_err(path, format!("{what}: zlib block {k}: {e}")))?;
        let want = if k + 1 == nblocks { last } else { block };
        if out.len() - before != want {
            return Err(parse_err(
                path,
                format!(
                    "{what}: zlib block {k} holds {} bytes, header says {want}",
                    out.len() - before
                ),
            ));
        }
        at += csize;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{
        write_vtu_with, CellType, Cells, Compression, DataFormat, Field, VtuData, VtuOptions,
    };

    fn round_trip(compression: Compression) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.vtu");
        let points: Vec<[f64; 3]> = (0..8).map(|k| [k as f64 * 0.1, 0.5, -1.0 / 3.0]).collect();
        let conn: Vec<usize> = (0..8).collect();
        let t: Vec<f64> = (0..8).map(|k| 300.0 + (k as f64).sqrt()).collect();
        let rise: Vec<f64> = t.iter().map(|v| v - 300.0).collect();
        let fields = [
            Field::Scalar {
                name: "temperature",
                values: &t,
            },
            Field::Scalar {
                name: "temperature_rise",
                values: &rise,
            },
        ];
        let data = VtuData {
            point_data: &fields,
            ..Default::default()
        };
        let opts = VtuOptions {
            compression,
            format: DataFormat::AppendedRaw,
        };
        let cells = [Cells {
            cell_type: CellType::Quad8,
            connectivity: &conn,
        }];
        write_vtu_with(&path, &points, &cells, &data, &opts).unwrap();
        let got = read_vtu_fields(&path, &["temperature_rise", "temperature"]).unwrap();
        assert_eq!(got.points, points);
        assert_eq!(got.array("temperature").unwrap(), t.as_slice());
        assert_eq!(got.array("temperature_rise").unwrap(), rise.as_slice());
        let (_, cells) = read_vtu_fields_and_cells(&path, &[]).unwrap();
        assert_eq!(cells.types, vec![23]);
        assert_eq!(cells.offsets, vec![8]);
        assert_eq!(cells.connectivity, conn);
        let err = read_vtu_fields(&path, &["von_mises"])
            .unwrap_err()
            .to_string();
        assert!(err.contains("a.vtu") && err.contains("von_mises"), "{err}");
    }

    #[test]
    fn reads_back_zlib_and_raw() {
        round_trip(Compression::Zlib { level: 1 });
        round_trip(Compression::None);
    }
}
