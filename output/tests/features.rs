//! The second-generation `.vtu` features read back: mixed cell blocks (lines + vertices),
//! `Int32` cell arrays, field data (`TimeValue`, `frequency_hz`), units, and the series
//! consistency check on good and bad collections.
use std::path::Path;

use output::{
    check_series_consistent, read_vtu_info, write_pvd, write_vtu_with, CellType, Cells,
    Compression, DataFormat, Field, FieldData, OutputError, VtuData, VtuOptions,
};
use vtkio::model::{Attribute, DataSet, IOBuffer, Piece, VertexNumbers};

/// A 2-beam frame with a spring and a lumped mass: 3 points, 2 Line2, 1 Line2, 1 Vertex.
struct Frame {
    points: Vec<[f64; 3]>,
    beams: Vec<usize>,
    masses: Vec<usize>,
    kind: Vec<i32>,
    u: Vec<[f64; 3]>,
}

fn frame() -> Frame {
    Frame {
        points: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]],
        beams: vec![0, 1, 1, 2, 0, 2],
        masses: vec![2],
        kind: vec![0, 0, 1, 2],
        u: vec![[0.0; 3], [0.0, 0.1, 0.0], [0.2, 0.0, 0.0]],
    }
}

fn write_frame(path: &Path, f: &Frame, time: f64, freq: f64, options: &VtuOptions) {
    let blocks = [
        Cells {
            cell_type: CellType::Line2,
            connectivity: &f.beams,
        },
        Cells {
            cell_type: CellType::Vertex,
            connectivity: &f.masses,
        },
    ];
    let point_data = [Field::Vector {
        name: "mode_shape",
        values: &f.u,
    }];
    let cell_data = [Field::Int {
        name: "element_type",
        values: &f.kind,
    }];
    let field_data = [FieldData {
        name: "frequency_hz",
        values: &[freq],
    }];
    let units = [
        ("mode_shape", "m"),
        ("frequency_hz", "Hz"),
        ("TimeValue", "s"),
    ];
    let data = VtuData {
        point_data: &point_data,
        cell_data: &cell_data,
        field_data: &field_data,
        time: Some(time),
        units: &units,
    };
    write_vtu_with(path, &f.points, &blocks, &data, options).unwrap();
}

#[test]
fn mixed_cells_int32_and_field_data_round_trip_through_vtkio() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("mode_1.vtu");
    let f = frame();
    let inline = VtuOptions {
        compression: Compression::Zlib { level: 1 },
        format: DataFormat::InlineBase64,
    };
    write_frame(&path, &f, 0.125, 12.5, &inline);

    let vtk = vtkio::Vtk::import(&path).expect("vtkio parses the file");
    let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
        panic!("expected an UnstructuredGrid")
    };
    let Piece::Inline(piece) = &pieces[0] else {
        panic!("expected an inline piece")
    };
    let ids: Vec<u8> = piece.cells.types.iter().map(|&c| c as u8).collect();
    assert_eq!(ids, vec![3, 3, 3, 1]);
    match &piece.cells.cell_verts {
        VertexNumbers::XML {
            connectivity,
            offsets,
        } => {
            assert_eq!(connectivity, &vec![0, 1, 1, 2, 0, 2, 2]);
            assert_eq!(offsets, &vec![2, 4, 6, 7]);
        }
        other => panic!("expected XML vertex numbers, got {other:?}"),
    }
    let Attribute::DataArray(kind) = &piece.data.cell[0] else {
        panic!("expected a data array")
    };
    assert_eq!(kind.name, "element_type");
    match &kind.data {
        IOBuffer::I32(v) => assert_eq!(v, &f.kind),
        other => panic!("expected Int32, got {:?}", other.scalar_type()),
    }

    let info = read_vtu_info(&path).unwrap();
    assert_eq!((info.num_points, info.num_cells), (3, 4));
    assert_eq!(info.time_value(), Some(0.125));
    let (freq, values) = &info.field_arrays[1];
    assert_eq!(
        (freq.name.as_str(), freq.unit.as_deref(), values.as_slice()),
        ("frequency_hz", Some("Hz"), [12.5].as_slice())
    );
    assert_eq!(info.field_arrays[0].0.unit.as_deref(), Some("s"));
    assert_eq!(info.point_arrays[0].unit.as_deref(), Some("m"));
    assert_eq!(info.cell_arrays[0].vtk_type, "Int32");
}

#[test]
fn field_data_is_exact_for_awkward_times() {
    let dir = tempfile::tempdir().unwrap();
    let f = frame();
    for (k, t) in [0.1 + 0.2, 1e-300, 123456789.12345679, 2.5e20, 0.0]
        .into_iter()
        .enumerate()
    {
        let path = dir.path().join(format!("t{k}.vtu"));
        write_frame(&path, &f, t, 1.0, &VtuOptions::default());
        assert_eq!(read_vtu_info(&path).unwrap().time_value(), Some(t));
    }
}

fn invalid_reason(r: Result<output::SeriesReport, OutputError>) -> String {
    match r {
        Err(OutputError::Invalid { reason, .. }) => reason,
        other => panic!("expected Invalid, got {other:?}"),
    }
}

#[test]
fn series_check_accepts_consistent_and_names_the_first_difference() {
    let dir = tempfile::tempdir().unwrap();
    let f = frame();
    let opts = VtuOptions::default();
    for (k, t) in [0.0, 0.5, 1.0].iter().enumerate() {
        write_frame(&dir.path().join(format!("s_{k}.vtu")), &f, *t, 1.0, &opts);
    }
    let entries: Vec<(f64, String)> = [0.0, 0.5, 1.0]
        .iter()
        .enumerate()
        .map(|(k, &t)| (t, format!("s_{k}.vtu")))
        .collect();
    let pvd = dir.path().join("s.pvd");
    write_pvd(&pvd, &entries).unwrap();
    let report = check_series_consistent(&pvd).unwrap();
    assert_eq!(report.entries.len(), 3);
    assert_eq!(report.first.point_arrays[0].name, "mode_shape");

    // A time that disagrees with the .pvd.
    let bad = dir.path().join("bad_time.pvd");
    write_pvd(&bad, &[(0.0, "s_0.vtu".into()), (0.75, "s_1.vtu".into())]).unwrap();
    let reason = invalid_reason(check_series_consistent(&bad));
    assert!(reason.contains("TimeValue 0.5 differs"), "{reason}");

    // A file with an extra point array (the old layout's stress-only arrays).
    let extra = dir.path().join("extra.vtu");
    let t = [300.0, 301.0, 302.0];
    let point_data = [
        Field::Vector {
            name: "mode_shape",
            values: &f.u,
        },
        Field::Scalar {
            name: "von_mises",
            values: &t,
        },
    ];
    let blocks = [Cells {
        cell_type: CellType::Line2,
        connectivity: &f.beams,
    }];
    let data = VtuData {
        point_data: &point_data,
        time: Some(0.5),
        ..VtuData::default()
    };
    write_vtu_with(&extra, &f.points, &blocks, &data, &opts).unwrap();
    let mixed = dir.path().join("mixed.pvd");
    write_pvd(
        &mixed,
        &[(0.0, "s_0.vtu".into()), (0.5, "extra.vtu".into())],
    )
    .unwrap();
    let reason = invalid_reason(check_series_consistent(&mixed));
    assert!(reason.contains("point arrays differ"), "{reason}");
    assert!(reason.contains("von_mises"), "{reason}");
}

#[test]
fn bad_field_data_and_units_are_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("x.vtu");
    let f = frame();
    let blocks = [Cells {
        cell_type: CellType::Line2,
        connectivity: &f.beams,
    }];
    let cases: [(VtuData, &str); 4] = [
        (
            VtuData {
                units: &[("T", "")],
                ..VtuData::default()
            },
            "empty name or unit",
        ),
        (
            VtuData {
                field_data: &[FieldData {
                    name: "TimeValue",
                    values: &[1.0],
                }],
                ..VtuData::default()
            },
            "written from VtuData::time",
        ),
        (
            VtuData {
                field_data: &[FieldData {
                    name: "f",
                    values: &[],
                }],
                ..VtuData::default()
            },
            "has no values",
        ),
        (
            VtuData {
                cell_data: &[Field::Int {
                    name: "k",
                    values: &[1, 2],
                }],
                ..VtuData::default()
            },
            "has 2 values, expected 3",
        ),
    ];
    for (data, needle) in cases {
        match write_vtu_with(&path, &f.points, &blocks, &data, &VtuOptions::default()) {
            Err(OutputError::Invalid { reason, .. }) => {
                assert!(reason.contains(needle), "{reason}")
            }
            other => panic!("expected Invalid containing {needle:?}, got {other:?}"),
        }
    }
    let data = VtuData {
        time: Some(f64::NAN),
        ..VtuData::default()
    };
    assert!(matches!(
        write_vtu_with(&path, &f.points, &blocks, &data, &VtuOptions::default()),
        Err(OutputError::NonFinite { .. })
    ));
    let zero = VtuOptions {
        compression: Compression::Zlib { level: 0 },
        ..VtuOptions::default()
    };
    let r = write_vtu_with(&path, &f.points, &blocks, &VtuData::default(), &zero);
    assert!(matches!(r, Err(OutputError::Invalid { .. })), "{r:?}");
    assert!(!path.exists());
}

#[test]
fn standard_units_table_serves_any_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("t.vtu");
    let f = frame();
    let t = [300.0, 310.0, 320.0];
    let point_data = [Field::Scalar {
        name: "temperature",
        values: &t,
    }];
    let data = VtuData {
        point_data: &point_data,
        time: Some(2.0),
        units: output::STANDARD_UNITS,
        ..VtuData::default()
    };
    let blocks = [Cells {
        cell_type: CellType::Line2,
        connectivity: &f.beams,
    }];
    write_vtu_with(&path, &f.points, &blocks, &data, &VtuOptions::default()).unwrap();
    let info = read_vtu_info(&path).unwrap();
    assert_eq!(info.point_arrays[0].unit.as_deref(), Some("K"));
    assert_eq!(info.field_arrays[0].0.unit.as_deref(), Some("s"));
}

/// `write_series`: a consistent series passes `check_series_consistent`; a step whose
/// arrays differ, or a time going backwards, is refused before any file is written.
#[test]
fn write_series_enforces_one_array_set() {
    let dir = tempfile::tempdir().unwrap();
    let f = frame();
    let blocks = [Cells {
        cell_type: CellType::Line2,
        connectivity: &f.beams,
    }];
    let temps: Vec<Vec<f64>> = (0..3).map(|k| vec![300.0 + k as f64; 3]).collect();
    let fields: Vec<[Field; 1]> = temps
        .iter()
        .map(|t| {
            [Field::Scalar {
                name: "temperature",
                values: t,
            }]
        })
        .collect();
    let files = ["a_0.vtu", "a_1.vtu", "a_2.vtu"];
    let steps: Vec<output::SeriesStep> = (0..3)
        .map(|k| output::SeriesStep {
            time: 0.5 * k as f64,
            file: files[k],
            point_data: &fields[k],
            cell_data: &[],
            field_data: &[],
        })
        .collect();
    let pvd = dir.path().join("a.pvd");
    let opts = VtuOptions::default();
    output::write_series(
        &pvd,
        &f.points,
        &blocks,
        &steps,
        output::STANDARD_UNITS,
        &opts,
    )
    .unwrap();
    let report = check_series_consistent(&pvd).unwrap();
    assert_eq!(report.entries.len(), 3);
    assert_eq!(report.first.point_arrays[0].unit.as_deref(), Some("K"));

    let vm = [1.0; 3];
    let more = [
        Field::Scalar {
            name: "temperature",
            values: &temps[0],
        },
        Field::Scalar {
            name: "von_mises",
            values: &vm,
        },
    ];
    let mut bad = steps.clone();
    bad[1].point_data = &more;
    let pvd_bad = dir.path().join("b.pvd");
    let reason = match output::write_series(&pvd_bad, &f.points, &blocks, &bad, &[], &opts) {
        Err(OutputError::Invalid { reason, .. }) => reason,
        other => panic!("expected Invalid, got {other:?}"),
    };
    assert!(
        reason.contains("step 1 (a_1.vtu, t = 0.5): point arrays differ"),
        "{reason}"
    );
    let mut backwards = steps.clone();
    backwards[2].time = 0.25;
    let reason = match output::write_series(&pvd_bad, &f.points, &blocks, &backwards, &[], &opts) {
        Err(OutputError::Invalid { reason, .. }) => reason,
        other => panic!("expected Invalid, got {other:?}"),
    };
    assert!(reason.contains("not after"), "{reason}");
    assert!(!pvd_bad.exists());
}
