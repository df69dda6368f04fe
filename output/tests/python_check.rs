//! Independent read-back of written `.vtu`/`.pvd` files with meshio through
//! `validation/py/read_vtk.py`.
//!
//! Runs in every `cargo test`: a missing `python3`, meshio or numpy is a failure whose
//! message is the install command (`python3 -m pip install meshio numpy`).
//!
//! Besides counts and ranges it checks node order: for every cell, the coordinates meshio
//! returns for its connectivity entries equal the coordinates of brakefe's nodes, which
//! catches a reader or writer permuting Quad8 (VTK 23 → meshio `quad8`) or Hex20
//! (VTK 25 → `hexahedron20`) nodes.
use crate::common;

use std::path::{Path, PathBuf};
use std::process::Command;

use output::{
    write_pvd, write_vtu, write_vtu_with, CellType, Cells, Compression, DataFormat, Field,
    FieldData, VtuData, VtuOptions,
};
use serde_json::Value;

const INSTALL: &str = "python3 -m pip install meshio numpy";

fn script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../validation/py/read_vtk.py")
}

/// Run the checker; `Ok(json)` on exit 0, `Err((code, stderr))` otherwise.
fn run_checker(file: &Path) -> Result<Value, (Option<i32>, String)> {
    let out = Command::new("python3")
        .arg(script())
        .arg(file)
        .arg("--full")
        .output()
        .unwrap_or_else(|e| panic!("cannot run python3 ({e}); install python3, then: {INSTALL}"));
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_ne!(
        out.status.code(),
        Some(3),
        "meshio/numpy missing: run `{INSTALL}`\n{stderr}"
    );
    if !out.status.success() {
        return Err((out.status.code(), stderr));
    }
    Ok(serde_json::from_slice(&out.stdout).expect("checker prints JSON"))
}

/// Write `points`/`conn` with T, u, sigma on points and a cell scalar; return the path.
fn write_mesh(
    dir: &Path,
    name: &str,
    ct: CellType,
    points: &[[f64; 3]],
    conn: &[usize],
) -> PathBuf {
    let path = dir.join(name);
    let t = common::temperature(points);
    let u = common::displacement(points);
    let s = common::stress(points);
    let ncell = conn.len() / ct.nodes_per_cell();
    let id: Vec<f64> = (0..ncell).map(|e| e as f64).collect();
    write_vtu(
        &path,
        points,
        &Cells {
            cell_type: ct,
            connectivity: conn,
        },
        &[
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
        ],
        &[Field::Scalar {
            name: "cell_id",
            values: &id,
        }],
    )
    .unwrap();
    path
}

fn as_f64(v: &Value) -> f64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("expected a number, got {v}"))
}

/// Compare meshio's summary of a written file with what was written.
fn check_summary(
    info: &Value,
    meshio_type: &str,
    vtk_id: u64,
    points: &[[f64; 3]],
    conn: &[usize],
) {
    let nnode = conn.len()
        / info["cells"][meshio_type]
            .as_u64()
            .expect("cell block present") as usize;
    assert_eq!(info["points"].as_u64(), Some(points.len() as u64));
    assert_eq!(
        info["cells"].as_object().unwrap().len(),
        1,
        "{}",
        info["cells"]
    );
    assert_eq!(info["cell_vtk_ids"][meshio_type].as_u64(), Some(vtk_id));
    let t = common::temperature(points);
    let tmin = t.iter().copied().fold(f64::INFINITY, f64::min);
    let tmax = t.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(info["point_data"]["T"]["components"].as_u64(), Some(1));
    assert_eq!(as_f64(&info["point_data"]["T"]["min"]), tmin);
    assert_eq!(as_f64(&info["point_data"]["T"]["max"]), tmax);
    assert_eq!(info["point_data"]["u"]["components"].as_u64(), Some(3));
    assert_eq!(info["point_data"]["sigma"]["components"].as_u64(), Some(6));
    assert_eq!(info["cell_data"]["cell_id"]["components"].as_u64(), Some(1));

    // Node order: coordinates of each connectivity entry, as meshio sees them.
    let coords = info["coordinates"].as_array().unwrap();
    let cells = info["connectivity"][meshio_type].as_array().unwrap();
    assert_eq!(cells.len() * nnode, conn.len());
    assert_eq!(
        info["connectivity_dtypes"][meshio_type], "int64",
        "meshio sees integer indices"
    );
    for (e, cell) in cells.iter().enumerate() {
        let cell = cell.as_array().unwrap();
        assert_eq!(cell.len(), nnode);
        for (k, idx) in cell.iter().enumerate() {
            let xyz = &coords[idx.as_u64().unwrap() as usize];
            let got: Vec<f64> = xyz.as_array().unwrap().iter().map(as_f64).collect();
            let want = points[conn[e * nnode + k]];
            assert_eq!(got, want.to_vec(), "cell {e} node {k}");
        }
    }
}

#[test]
fn meshio_reads_tri6_and_tet10_in_brakefe_node_order() {
    let dir = tempfile::tempdir().unwrap();
    let (tp, tc) = common::tri6_mesh();
    let tri = write_mesh(dir.path(), "tri6.vtu", CellType::Tri6, &tp, &tc);
    let info = run_checker(&tri).unwrap_or_else(|e| panic!("checker failed: {e:?}"));
    check_summary(&info, "triangle6", 22, &tp, &tc);
    let (kp, kc) = common::tet10_mesh();
    let tet = write_mesh(dir.path(), "tet10.vtu", CellType::Tet10, &kp, &kc);
    let info = run_checker(&tet).unwrap_or_else(|e| panic!("checker failed: {e:?}"));
    check_summary(&info, "tetra10", 24, &kp, &kc);
    assert_eq!(info["bounds"]["max"], serde_json::json!([2.0, 3.0, 0.5]));
}

#[test]
fn meshio_reads_quad8_and_hex20_in_brakefe_node_order() {
    let dir = tempfile::tempdir().unwrap();
    let (qp, qc) = common::quad8_mesh();
    let quad = write_mesh(dir.path(), "quad8.vtu", CellType::Quad8, &qp, &qc);
    let (hp, hc) = common::hex20_mesh();
    let hex = write_mesh(dir.path(), "fields/hex20.vtu", CellType::Hex20, &hp, &hc);

    let info = run_checker(&quad).unwrap_or_else(|e| panic!("checker failed: {e:?}"));
    check_summary(&info, "quad8", 23, &qp, &qc);
    let info = run_checker(&hex).unwrap_or_else(|e| panic!("checker failed: {e:?}"));
    check_summary(&info, "hexahedron20", 25, &hp, &hc);
    assert_eq!(info["bounds"]["max"], serde_json::json!([2.0, 3.0, 0.5]));

    // BLOCK_SIZE/8 points: every Float64 scalar array is exactly one zlib block.
    let n = output::BLOCK_SIZE / 8;
    let lp: Vec<[f64; 3]> = (0..n).map(|i| [i as f64, 0.0, 0.0]).collect();
    let lc: Vec<usize> = (0..n - 1).flat_map(|i| [i, i + 1]).collect();
    let lines = write_mesh(dir.path(), "lines.vtu", CellType::Line2, &lp, &lc);
    let info = run_checker(&lines).unwrap_or_else(|e| panic!("checker failed: {e:?}"));
    check_summary(&info, "line", 3, &lp, &lc);

    // The collection resolves files relative to the .pvd's directory.
    let pvd = dir.path().join("run.pvd");
    write_pvd(
        &pvd,
        &[(0.0, "quad8.vtu".into()), (0.25, "fields/hex20.vtu".into())],
    )
    .unwrap();
    let info = run_checker(&pvd).unwrap_or_else(|e| panic!("checker failed: {e:?}"));
    let entries = info["entries"].as_array().unwrap();
    assert_eq!(entries.len(), 2);
    assert_eq!(as_f64(&entries[1]["timestep"]), 0.25);
    assert_eq!(entries[1]["file"], "fields/hex20.vtu");
    check_summary(&entries[1]["vtu"], "hexahedron20", 25, &hp, &hc);
}

#[test]
fn checker_fails_loudly_on_unreadable_files() {
    let dir = tempfile::tempdir().unwrap();
    let garbage = dir.path().join("broken.vtu");
    std::fs::write(&garbage, b"<VTKFile type=\"UnstructuredGrid\"><oops").unwrap();
    let (code, msg) = run_checker(&garbage).expect_err("garbage must not pass");
    assert_eq!(code, Some(2), "{msg}");
    assert!(msg.contains("broken.vtu"), "{msg}");

    let pvd = dir.path().join("run.pvd");
    write_pvd(&pvd, &[(0.0, "missing.vtu".into())]).unwrap();
    let (code, msg) = run_checker(&pvd).expect_err("missing vtu must not pass");
    assert_eq!(code, Some(2), "{msg}");
    assert!(msg.contains("missing.vtu"), "{msg}");
}

/// Every encoding, mixed line + vertex blocks, Int32 cell data and field data, as meshio
/// reads them.
#[test]
fn meshio_reads_every_encoding_mixed_cells_and_field_data() {
    let dir = tempfile::tempdir().unwrap();
    let points = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]];
    let beams = [0, 1, 1, 2];
    let masses = [2];
    let blocks = [
        Cells {
            cell_type: CellType::Line2,
            connectivity: &beams,
        },
        Cells {
            cell_type: CellType::Vertex,
            connectivity: &masses,
        },
    ];
    let kind = [0, 0, 2];
    let s = common::stress(&points);
    let point_data = [Field::Tensor {
        name: "stress",
        values: &s,
    }];
    let cell_data = [Field::Int {
        name: "element_type",
        values: &kind,
    }];
    let field_data = [FieldData {
        name: "frequency_hz",
        values: &[12.5],
    }];
    let units = [("stress", "Pa"), ("frequency_hz", "Hz")];
    let data = VtuData {
        point_data: &point_data,
        cell_data: &cell_data,
        field_data: &field_data,
        time: Some(0.1 + 0.2),
        units: &units,
    };
    for compression in [Compression::None, Compression::Zlib { level: 6 }] {
        for format in [DataFormat::AppendedRaw, DataFormat::InlineBase64] {
            let path = dir.path().join("frame.vtu");
            let options = VtuOptions {
                compression,
                format,
            };
            write_vtu_with(&path, &points, &blocks, &data, &options).unwrap();
            let info = run_checker(&path).unwrap_or_else(|e| panic!("{options:?}: {e:?}"));
            assert_eq!(info["cells"]["line"].as_u64(), Some(2), "{info}");
            assert_eq!(info["cells"]["vertex"].as_u64(), Some(1), "{info}");
            assert_eq!(info["cell_data_dtypes"]["element_type"], "int32");
            assert_eq!(as_f64(&info["cell_data"]["element_type"]["max"]), 2.0);
            assert_eq!(as_f64(&info["field_data"]["TimeValue"][0]), 0.1 + 0.2);
            assert_eq!(as_f64(&info["field_data"]["frequency_hz"][0]), 12.5);
            assert_eq!(info["point_data"]["stress"]["components"].as_u64(), Some(6));
            let smax = s.iter().flatten().copied().fold(f64::MIN, f64::max);
            assert_eq!(as_f64(&info["point_data"]["stress"]["max"]), smax);
        }
    }
}
