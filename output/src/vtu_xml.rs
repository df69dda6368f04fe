//! Byte-level encoding of a `.vtu` (the XML text and the binary array blocks).
//!
//! Binary array layout (VTK XML, `header_type="UInt64"`, little-endian):
//! - uncompressed: `[nbytes]` then the bytes;
//! - zlib: `[nblocks, block_size, last_block_size, csize_1 … csize_n]` then
//!   the zlib streams of the blocks, each block `block_size` bytes before compression.
//!
//! Appended raw: every array's header + body back to back after `_` in
//! `<AppendedData encoding="raw">`, `offset` counted from the byte after `_`.
//! Inline base64: uncompressed header and body encoded together; compressed header and
//! body encoded separately and concatenated (what VTK and meshio expect).

use std::fmt::Write as _;
use std::io::Write as _;

use base64::Engine as _;
use rayon::prelude::*;

use crate::pvd::escape_attr;
use crate::vtu::{Cells, Compression, DataFormat, Field, VtuData, VtuOptions, BLOCK_SIZE};

/// One binary array, encoded: the UInt64 header and the (possibly compressed) body.
struct Encoded {
    header: Vec<u8>,
    body: Vec<u8>,
}

/// Header + body of `raw` as the compression asks. Zlib blocks are compressed in parallel.
fn encode_array(raw: &[u8], compression: Compression) -> Encoded {
    let u64s = |v: &[u64]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
    match compression {
        Compression::None => Encoded {
            header: u64s(&[raw.len() as u64]),
            body: raw.to_vec(),
        },
        Compression::Zlib { level } => {
            let blocks: Vec<Vec<u8>> = raw
                .par_chunks(BLOCK_SIZE)
                .map(|chunk| {
                    let level = flate2::Compression::new(level);
                    let mut z = flate2::write::ZlibEncoder::new(Vec::new(), level);
                    // Writing into a Vec cannot fail.
                    z.write_all(chunk).expect("in-memory zlib write");
                    z.finish().expect("in-memory zlib finish")
                })
                .collect();
            // Size of the last block; a full last block is written as BLOCK_SIZE, which VTK
            // reads the same as its own 0 and vtkio's parser requires.
            let last = match raw.len() % BLOCK_SIZE {
                0 if !raw.is_empty() => BLOCK_SIZE,
                r => r,
            } as u64;
            let mut header = vec![blocks.len() as u64, BLOCK_SIZE as u64, last];
            header.extend(blocks.iter().map(|b| b.len() as u64));
            Encoded {
                header: u64s(&header),
                body: blocks.concat(),
            }
        }
    }
}

/// Description of one `<DataArray>` besides its bytes.
struct ArrayTag {
    vtk_type: &'static str,
    name: String,
    components: usize,
    component_names: &'static [&'static str],
    unit: Option<String>,
}

impl ArrayTag {
    fn for_field(f: &Field, vtk_type: &'static str, data: &VtuData) -> Self {
        ArrayTag {
            vtk_type,
            name: f.name().to_string(),
            components: f.num_components(),
            component_names: f.component_names(),
            unit: unit_of(data, f.name()),
        }
    }

    /// Opening tag attributes up to (not including) `format=…`.
    fn open(&self, xml: &mut String, indent: &str) {
        let _ = write!(
            xml,
            "{indent}<DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\"",
            self.vtk_type,
            escape_attr(&self.name),
            self.components
        );
        for (k, c) in self.component_names.iter().enumerate() {
            let _ = write!(xml, " ComponentName{k}=\"{c}\"");
        }
    }
}

fn unit_of(data: &VtuData, name: &str) -> Option<String> {
    data.units
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, u)| u.to_string())
}

/// `<InformationKey>` element carrying the unit label, one line.
fn unit_key(unit: &str) -> String {
    format!(
        "<InformationKey name=\"UNITS_LABEL\" location=\"vtkDataArray\">{}</InformationKey>",
        escape_attr(unit)
    )
}

/// The whole file: XML text, then the appended block when the format is appended raw.
pub(crate) fn encode(
    points: &[[f64; 3]],
    blocks: &[Cells],
    data: &VtuData,
    options: &VtuOptions,
) -> Vec<u8> {
    let (tags, raws) = arrays(points, blocks, data);
    let encoded: Vec<Encoded> = raws
        .par_iter()
        .map(|raw| encode_array(raw, options.compression))
        .collect();
    drop(raws);

    let npoint = points.len();
    let ncell: usize = blocks.iter().map(|b| b.num_cells()).sum();
    let mut xml = String::from("<?xml version=\"1.0\"?>\n");
    xml.push_str("<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\"");
    if let Compression::Zlib { .. } = options.compression {
        xml.push_str(" compressor=\"vtkZLibDataCompressor\"");
    }
    xml.push_str(">\n  <UnstructuredGrid>\n");
    field_data_xml(&mut xml, data);
    let _ = writeln!(
        xml,
        "    <Piece NumberOfPoints=\"{npoint}\" NumberOfCells=\"{ncell}\">"
    );

    // Arrays in `tags` order: point data, cell data, Points, connectivity, offsets, types.
    let npd = data.point_data.len();
    let ncd = data.cell_data.len();
    let mut offset = 0usize;
    let mut array = |xml: &mut String, k: usize, indent: &str| {
        let tag = &tags[k];
        let enc = &encoded[k];
        tag.open(xml, indent);
        let unit = tag.unit.as_deref().map(unit_key);
        match options.format {
            DataFormat::AppendedRaw => {
                let _ = write!(xml, " format=\"appended\" offset=\"{offset}\"");
                offset += enc.header.len() + enc.body.len();
                match unit {
                    Some(u) => {
                        let _ = writeln!(xml, ">\n{indent}  {u}\n{indent}</DataArray>");
                    }
                    None => xml.push_str("/>\n"),
                }
            }
            DataFormat::InlineBase64 => {
                xml.push_str(" format=\"binary\">\n");
                xml.push_str(indent);
                xml.push_str("  ");
                base64_into(xml, enc, options.compression);
                xml.push('\n');
                if let Some(u) = unit {
                    let _ = writeln!(xml, "{indent}  {u}");
                }
                let _ = writeln!(xml, "{indent}</DataArray>");
            }
        }
    };
    let ind = "        ";
    xml.push_str("      <PointData>\n");
    (0..npd).for_each(|k| array(&mut xml, k, ind));
    xml.push_str("      </PointData>\n      <CellData>\n");
    (npd..npd + ncd).for_each(|k| array(&mut xml, k, ind));
    xml.push_str("      </CellData>\n      <Points>\n");
    array(&mut xml, npd + ncd, ind);
    xml.push_str("      </Points>\n      <Cells>\n");
    (npd + ncd + 1..npd + ncd + 4).for_each(|k| array(&mut xml, k, ind));
    xml.push_str("      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n");

    let mut bytes = xml.into_bytes();
    if options.format == DataFormat::AppendedRaw {
        bytes.extend_from_slice(b"  <AppendedData encoding=\"raw\">\n   _");
        for enc in &encoded {
            bytes.extend_from_slice(&enc.header);
            bytes.extend_from_slice(&enc.body);
        }
        bytes.extend_from_slice(b"\n  </AppendedData>\n");
    }
    bytes.extend_from_slice(b"</VTKFile>\n");
    bytes
}

/// Tags and raw little-endian bytes of every binary array, in file order.
fn arrays(points: &[[f64; 3]], blocks: &[Cells], data: &VtuData) -> (Vec<ArrayTag>, Vec<Vec<u8>>) {
    let mut tags = Vec::new();
    let mut raws = Vec::new();
    for f in data.point_data.iter().chain(data.cell_data) {
        let (vtk_type, raw) = f.le_bytes();
        tags.push(ArrayTag::for_field(f, vtk_type, data));
        raws.push(raw);
    }
    let plain = |vtk_type, name: &str, components| ArrayTag {
        vtk_type,
        name: name.to_string(),
        components,
        component_names: &[],
        unit: None,
    };
    tags.push(plain("Float64", "Points", 3));
    raws.push(
        points
            .iter()
            .flatten()
            .flat_map(|v| v.to_le_bytes())
            .collect(),
    );

    let mut connectivity = Vec::new();
    let mut offsets = Vec::new();
    let mut types = Vec::new();
    let mut end = 0i64;
    for b in blocks {
        connectivity.extend(
            b.connectivity
                .iter()
                .flat_map(|&i| (i as i64).to_le_bytes()),
        );
        let nnode = b.cell_type.nodes_per_cell() as i64;
        for _ in 0..b.num_cells() {
            end += nnode;
            offsets.extend(end.to_le_bytes());
            types.push(b.cell_type.vtk_id());
        }
    }
    // Int64 is VTK's own vtkIdType; meshio keeps it as integer indices.
    tags.push(plain("Int64", "connectivity", 1));
    raws.push(connectivity);
    tags.push(plain("Int64", "offsets", 1));
    raws.push(offsets);
    tags.push(plain("UInt8", "types", 1));
    raws.push(types);
    (tags, raws)
}

/// base64 of one array as VTK expects it for the given compression.
fn base64_into(xml: &mut String, enc: &Encoded, compression: Compression) {
    let b64 = base64::engine::general_purpose::STANDARD;
    match compression {
        Compression::None => {
            let mut all = enc.header.clone();
            all.extend_from_slice(&enc.body);
            b64.encode_string(&all, xml);
        }
        Compression::Zlib { .. } => {
            b64.encode_string(&enc.header, xml);
            b64.encode_string(&enc.body, xml);
        }
    }
}

/// Shortest round-trip text of `v`, in exponent form outside 1e-6 ≤ |v| < 1e15.
pub(crate) fn number(v: f64) -> String {
    if v == 0.0 || (1e-6..1e15).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// `<FieldData>` with `TimeValue` and the extra arrays, ASCII (`{}` prints the shortest
/// string that parses back to the same `f64`).
fn field_data_xml(xml: &mut String, data: &VtuData) {
    if data.time.is_none() && data.field_data.is_empty() {
        return;
    }
    xml.push_str("    <FieldData>\n");
    let time = data
        .time
        .map(|t| ("TimeValue", std::slice::from_ref(&t).to_vec()));
    let rest = data.field_data.iter().map(|f| (f.name, f.values.to_vec()));
    for (name, values) in time.into_iter().chain(rest) {
        let _ = write!(
            xml,
            "      <DataArray type=\"Float64\" Name=\"{}\" NumberOfTuples=\"1\" NumberOfComponents=\"{}\" format=\"ascii\">",
            escape_attr(name),
            values.len()
        );
        let text: Vec<String> = values.iter().map(|&v| number(v)).collect();
        xml.push_str(&text.join(" "));
        if let Some(u) = unit_of(data, name) {
            let _ = write!(xml, "\n        {}\n      ", unit_key(&u));
        }
        xml.push_str("</DataArray>\n");
    }
    xml.push_str("    </FieldData>\n");
}
