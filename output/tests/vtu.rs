//! `write_vtu` read back with vtkio's own XML parser: cell types, counts, connectivity,
//! offsets (cell ends), and every array value, for Quad8 and Hex20.
use crate::common;

use std::path::Path;

use output::{
    write_vtu, write_vtu_with, CellType, Cells, Compression, DataFormat, Field, OutputError,
    VtuData, VtuOptions,
};
use vtkio::model::{self, Attribute, DataSet, ElementType, IOBuffer, Piece, VertexNumbers};

/// Parse `path` with vtkio and return its single inline piece.
fn read_piece(path: &Path) -> model::UnstructuredGridPiece {
    let vtk = vtkio::Vtk::import(path).expect("vtkio parses the file");
    match vtk.data {
        DataSet::UnstructuredGrid { mut pieces, .. } => {
            assert_eq!(pieces.len(), 1);
            match pieces.remove(0) {
                Piece::Inline(p) => *p,
                _ => panic!("expected an inline piece"),
            }
        }
        _ => panic!("expected an UnstructuredGrid"),
    }
}

fn f64s(buf: &IOBuffer) -> Vec<f64> {
    match buf {
        IOBuffer::F64(v) => v.clone(),
        other => panic!("expected Float64 data, got {:?}", other.scalar_type()),
    }
}

/// The array called `name` among `attrs`: (element type, values).
fn array<'a>(attrs: &'a [Attribute], name: &str) -> (&'a ElementType, Vec<f64>) {
    for a in attrs {
        if let Attribute::DataArray(d) = a {
            if d.name == name {
                return (&d.elem, f64s(&d.data));
            }
        }
    }
    panic!("no array {name:?}")
}

fn flat<const N: usize>(v: &[[f64; N]]) -> Vec<f64> {
    v.iter().flatten().copied().collect()
}

/// All encodings the writer offers.
const ALL_OPTIONS: [VtuOptions; 4] = [
    VtuOptions {
        compression: Compression::None,
        format: DataFormat::InlineBase64,
    },
    VtuOptions {
        compression: Compression::Zlib { level: 1 },
        format: DataFormat::InlineBase64,
    },
    VtuOptions {
        compression: Compression::None,
        format: DataFormat::AppendedRaw,
    },
    VtuOptions {
        compression: Compression::Zlib { level: 6 },
        format: DataFormat::AppendedRaw,
    },
];

/// Write a mesh with all three field kinds on points and on cells in every encoding, read
/// it back, check.
fn round_trip(cell_type: CellType, points: &[[f64; 3]], conn: &[usize], vtk_id: u8) {
    for options in ALL_OPTIONS {
        round_trip_with(cell_type, points, conn, vtk_id, &options);
    }
}

fn round_trip_with(
    cell_type: CellType,
    points: &[[f64; 3]],
    conn: &[usize],
    vtk_id: u8,
    options: &VtuOptions,
) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("mesh.vtu");
    let nnode = cell_type.nodes_per_cell();
    let ncell = conn.len() / nnode;
    let t = common::temperature(points);
    let u = common::displacement(points);
    let s = common::stress(points);
    let cell_id: Vec<f64> = (0..ncell).map(|e| e as f64 + 0.25).collect();
    let cell_flux: Vec<[f64; 3]> = (0..ncell).map(|e| [e as f64, -1.0, 1e-300]).collect();
    let cell_s: Vec<[f64; 6]> = (0..ncell)
        .map(|e| [1e8, -2e8, 3.5, 0.1, e as f64, -7.0])
        .collect();
    let point_data = [
        Field::Scalar {
            name: "T",
            values: &t,
        },
        Field::Vector {
            name: "u",
            values: &u,
        },
        Field::Tensor {
            name: "sigma",
            values: &s,
        },
    ];
    let cell_data = [
        Field::Scalar {
            name: "cell_id",
            values: &cell_id,
        },
        Field::Vector {
            name: "q",
            values: &cell_flux,
        },
        Field::Tensor {
            name: "sigma_cell",
            values: &cell_s,
        },
    ];
    let data = VtuData {
        point_data: &point_data,
        cell_data: &cell_data,
        ..VtuData::default()
    };
    let cells = Cells {
        cell_type,
        connectivity: conn,
    };
    write_vtu_with(&path, points, &[cells], &data, options).unwrap();

    let bytes = std::fs::read(&path).unwrap();
    let text = String::from_utf8_lossy(&bytes);
    assert!(text.contains("type=\"UnstructuredGrid\""));
    assert_eq!(
        text.contains("compressor=\"vtkZLibDataCompressor\""),
        options.compression != Compression::None,
        "{options:?}"
    );
    assert!(text.contains(
        "NumberOfComponents=\"6\" ComponentName0=\"XX\" ComponentName1=\"YY\" \
         ComponentName2=\"ZZ\" ComponentName3=\"XY\" ComponentName4=\"YZ\" ComponentName5=\"XZ\""
    ));
    assert!(!text.contains("Float32"));
    if options.format == DataFormat::AppendedRaw {
        // vtkio cannot parse raw appended data; the python checks read those files.
        return;
    }
    assert!(text.contains("<DataArray type=\"Int64\" Name=\"connectivity\""));
    assert!(text.contains("<DataArray type=\"Int64\" Name=\"offsets\""));

    let piece = read_piece(&path);
    assert_eq!(f64s(&piece.points), flat(points));
    assert_eq!(piece.cells.types, vec![cell_type_model(vtk_id); ncell]);
    assert!(piece.cells.types.iter().all(|&c| c as u8 == vtk_id));
    match &piece.cells.cell_verts {
        VertexNumbers::XML {
            connectivity,
            offsets,
        } => {
            let expected: Vec<u64> = conn.iter().map(|&i| i as u64).collect();
            assert_eq!(connectivity, &expected);
            let ends: Vec<u64> = (1..=ncell).map(|e| (e * nnode) as u64).collect();
            assert_eq!(offsets, &ends, "offsets are cell ends without a leading 0");
        }
        other => panic!("expected XML vertex numbers, got {other:?}"),
    }

    let (elem, vals) = array(&piece.data.point, "T");
    assert_eq!(elem.num_comp(), 1);
    assert_eq!(vals, t);
    let (elem, vals) = array(&piece.data.point, "u");
    assert_eq!(elem.num_comp(), 3);
    assert_eq!(vals, flat(&u));
    let (elem, vals) = array(&piece.data.point, "sigma");
    assert_eq!(elem.num_comp(), 6);
    assert_eq!(vals, flat(&s));

    assert_eq!(array(&piece.data.cell, "cell_id").1, cell_id);
    assert_eq!(array(&piece.data.cell, "q").1, flat(&cell_flux));
    assert_eq!(array(&piece.data.cell, "sigma_cell").1, flat(&cell_s));
}

fn cell_type_model(id: u8) -> model::CellType {
    match id {
        23 => model::CellType::QuadraticQuad,
        25 => model::CellType::QuadraticHexahedron,
        22 => model::CellType::QuadraticTriangle,
        24 => model::CellType::QuadraticTetra,
        _ => unreachable!(),
    }
}

#[test]
fn quad8_two_cells_round_trip() {
    let (points, conn) = common::quad8_mesh();
    assert_eq!(CellType::Quad8.vtk_id(), 23);
    round_trip(CellType::Quad8, &points, &conn, 23);
}

#[test]
fn hex20_one_cell_round_trip() {
    let (points, conn) = common::hex20_mesh();
    assert_eq!(CellType::Hex20.vtk_id(), 25);
    round_trip(CellType::Hex20, &points, &conn, 25);
}

#[test]
fn tri6_and_tet10_round_trip() {
    let (points, conn) = common::tri6_mesh();
    round_trip(CellType::Tri6, &points, &conn, 22);
    let (points, conn) = common::tet10_mesh();
    round_trip(CellType::Tet10, &points, &conn, 24);
}

#[test]
fn vtk_ids_and_node_counts() {
    let table = [
        (CellType::Line2, 3, 2),
        (CellType::Line3, 21, 3),
        (CellType::Quad8, 23, 8),
        (CellType::Hex20, 25, 20),
        (CellType::Tri6, 22, 6),
        (CellType::Tet10, 24, 10),
    ];
    for (ct, id, n) in table {
        assert_eq!((ct.vtk_id(), ct.nodes_per_cell()), (id, n), "{ct:?}");
    }
}

/// `BLOCK_SIZE / 8` Float64 values are exactly one zlib block, the edge case of the block
/// header (last block size = full size); values must still round-trip.
#[test]
fn exact_compression_block_multiple_round_trips() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("lines.vtu");
    let n = output::BLOCK_SIZE / 8;
    let points: Vec<[f64; 3]> = (0..n).map(|i| [i as f64, 0.0, 0.0]).collect();
    let conn: Vec<usize> = (0..n - 1).flat_map(|i| [i, i + 1]).collect();
    let t: Vec<f64> = (0..n).map(|i| i as f64 * 0.5).collect();
    let cells = Cells {
        cell_type: CellType::Line2,
        connectivity: &conn,
    };
    let point_data = [Field::Scalar {
        name: "T",
        values: &t,
    }];
    let data = VtuData {
        point_data: &point_data,
        ..VtuData::default()
    };
    let options = VtuOptions {
        compression: Compression::Zlib { level: 1 },
        format: DataFormat::InlineBase64,
    };
    write_vtu_with(&path, &points, &[cells], &data, &options).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("compressor=\"vtkZLibDataCompressor\""));
    let piece = read_piece(&path);
    assert_eq!(array(&piece.data.point, "T").1, t);
    assert!(piece.cells.types.iter().all(|&c| c as u8 == 3));
}

fn expect_invalid(result: Result<(), OutputError>, needle: &str) {
    match result {
        Err(OutputError::Invalid { reason, .. }) => assert!(reason.contains(needle), "{reason}"),
        other => panic!("expected Invalid containing {needle:?}, got {other:?}"),
    }
}

#[test]
fn inconsistent_input_is_rejected_and_nothing_written() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.vtu");
    let (points, conn) = common::quad8_mesh();
    let cells = Cells {
        cell_type: CellType::Quad8,
        connectivity: &conn,
    };
    let short = vec![1.0; 3];
    expect_invalid(
        write_vtu(
            &path,
            &points,
            &cells,
            &[Field::Scalar {
                name: "T",
                values: &short,
            }],
            &[],
        ),
        "has 3 values, expected 13",
    );
    let t = common::temperature(&points);
    let f = Field::Scalar {
        name: "T",
        values: &t,
    };
    expect_invalid(
        write_vtu(&path, &points, &cells, &[f, f], &[]),
        "duplicate point field",
    );
    let ragged = Cells {
        cell_type: CellType::Quad8,
        connectivity: &conn[..15],
    };
    expect_invalid(
        write_vtu(&path, &points, &ragged, &[], &[]),
        "not a multiple of 8",
    );
    let mut bad = conn.clone();
    bad[9] = 13;
    let bad_cells = Cells {
        cell_type: CellType::Quad8,
        connectivity: &bad,
    };
    expect_invalid(
        write_vtu(&path, &points, &bad_cells, &[], &[]),
        "cell 1 refers to point 13",
    );

    let mut t_nan = t.clone();
    t_nan[5] = f64::NAN;
    match write_vtu(
        &path,
        &points,
        &cells,
        &[Field::Scalar {
            name: "T",
            values: &t_nan,
        }],
        &[],
    ) {
        Err(OutputError::NonFinite { what, index, .. }) => {
            assert_eq!((what.as_str(), index), ("point field \"T\"", 5));
        }
        other => panic!("expected NonFinite, got {other:?}"),
    }
    assert!(!path.exists());
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "no temp files left"
    );
}

#[test]
fn field_names_with_xml_metacharacters_survive() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("names.vtu");
    let (points, conn) = common::quad8_mesh();
    let t = common::temperature(&points);
    let name = "T <K> & \"σ\" 'x'";
    let cells = Cells {
        cell_type: CellType::Quad8,
        connectivity: &conn,
    };
    let point_data = [Field::Scalar { name, values: &t }];
    let units = [(name, "K & <°C>")];
    let data = VtuData {
        point_data: &point_data,
        units: &units,
        ..VtuData::default()
    };
    let inline = VtuOptions {
        format: DataFormat::InlineBase64,
        ..VtuOptions::default()
    };
    write_vtu_with(&path, &points, &[cells], &data, &inline).unwrap();
    let piece = read_piece(&path);
    assert_eq!(array(&piece.data.point, name).1, t);

    // The default (appended) file, read by the crate's own header reader.
    write_vtu(&path, &points, &cells, &point_data, &[]).unwrap();
    let info = output::read_vtu_info(&path).unwrap();
    assert_eq!(info.point_arrays[0].name, name);
    write_vtu_with(&path, &points, &[cells], &data, &VtuOptions::default()).unwrap();
    let info = output::read_vtu_info(&path).unwrap();
    assert_eq!(info.point_arrays[0].unit.as_deref(), Some("K & <°C>"));
}
