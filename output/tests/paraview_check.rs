//! `paraview/check_results.py` under real ParaView (`xvfb-run -a pvpython`) on result
//! directories written by this crate: a consistent one passes, the old layout (stress
//! arrays at some times only, no `TimeValue`) fails with the named checks.
//!
//! Needs ParaView (`apt-get install -y --no-install-recommends python3-paraview paraview
//! xvfb xauth`); without `pvpython` on the PATH the tests print a note and pass, unless
//! `BRAKEFE_PARAVIEW_CHECK=1`, which makes a missing ParaView a failure.
use std::path::{Path, PathBuf};
use std::process::Command;

use output::{
    write_csv, write_json, write_pvd, write_vtu_with, CellType, Cells, Compression, DataFormat,
    Field, FieldData, VtuData, VtuOptions,
};

fn pvpython_available() -> bool {
    let found = Command::new("pvpython")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !found {
        let required = std::env::var("BRAKEFE_PARAVIEW_CHECK").is_ok_and(|v| v == "1");
        assert!(
            !required,
            "pvpython not found; install: apt-get install -y --no-install-recommends \
             python3-paraview paraview xvfb xauth"
        );
        eprintln!("note: ParaView check skipped (no pvpython on the PATH)");
    }
    found
}

/// Run the checker on `dir`: (exit code, stdout).
fn check(dir: &Path) -> (Option<i32>, String) {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../paraview/check_results.py");
    let out = Command::new("xvfb-run")
        .args(["-a", "pvpython"])
        .arg(script)
        .arg(dir)
        .output()
        .expect("xvfb-run runs (install xvfb xauth)");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&out.stderr);
    (out.status.code(), format!("{stdout}\n{stderr}"))
}

/// Quad8 grid of nx×ny cells on [0.04, 0.125]×[0, 0.003] (r, axial): (points, conn).
fn strip(nx: usize, ny: usize) -> (Vec<[f64; 3]>, Vec<usize>) {
    let (lx, ly) = (2 * nx + 1, 2 * ny + 1);
    let mut id = vec![usize::MAX; lx * ly];
    let mut points = Vec::new();
    for j in 0..ly {
        for i in 0..lx {
            if i % 2 == 0 || j % 2 == 0 {
                id[j * lx + i] = points.len();
                let r = 0.04 + 0.085 * i as f64 / (lx - 1) as f64;
                points.push([r, 0.003 * j as f64 / (ly - 1) as f64, 0.0]);
            }
        }
    }
    let quad = [
        (0, 0),
        (2, 0),
        (2, 2),
        (0, 2),
        (1, 0),
        (2, 1),
        (1, 2),
        (0, 1),
    ];
    let mut conn = Vec::new();
    for b in 0..ny {
        for a in 0..nx {
            for (di, dj) in quad {
                conn.push(id[(2 * b + dj) * lx + 2 * a + di]);
            }
        }
    }
    (points, conn)
}

/// Temperature, linear in r, x (exact under Quad8 interpolation) and growing with t.
fn temperature(p: [f64; 3], t: f64) -> f64 {
    300.0 + t * (1000.0 * (0.125 - p[0]) - 5000.0 * p[1])
}

const PROBES: [(&str, [f64; 2]); 3] = [
    ("surface", [0.055, 0.0]),
    ("mid_depth", [0.055, 0.0015]),
    ("mid_plane", [0.055, 0.003]),
];

/// A strip-like result directory; `old_layout` adds `von_mises` at the middle time only
/// and leaves out `TimeValue`, like results before the output rework.
fn write_result(dir: &Path, old_layout: bool, options: &VtuOptions) -> PathBuf {
    let (points, conn) = strip(12, 2);
    let cells = [Cells {
        cell_type: CellType::Quad8,
        connectivity: &conn,
    }];
    let times = [0.0, 0.5, 1.25];
    let mut entries = Vec::new();
    for (k, &t) in times.iter().enumerate() {
        let temp: Vec<f64> = points.iter().map(|&p| temperature(p, t)).collect();
        let rise: Vec<f64> = temp.iter().map(|v| v - 300.0).collect();
        let vm: Vec<f64> = temp.iter().map(|v| 1e5 * v).collect();
        let mut fields = vec![
            Field::Scalar {
                name: "temperature",
                values: &temp,
            },
            Field::Scalar {
                name: "temperature_rise",
                values: &rise,
            },
        ];
        if old_layout && k == 1 {
            fields.push(Field::Scalar {
                name: "von_mises",
                values: &vm,
            });
        }
        let units = [
            ("temperature", "K"),
            ("temperature_rise", "K"),
            ("von_mises", "Pa"),
        ];
        let data = VtuData {
            point_data: &fields,
            time: (!old_layout).then_some(t),
            units: &units[..fields.len()],
            ..VtuData::default()
        };
        let name = format!("result_{k:04}.vtu");
        write_vtu_with(&dir.join(&name), &points, &cells, &data, options).unwrap();
        entries.push((t, name));
    }
    write_pvd(&dir.join("result.pvd"), &entries).unwrap();
    // history at every step (0.25 s), output times among them
    let header: Vec<String> = std::iter::once("time")
        .chain(PROBES.iter().map(|p| p.0))
        .map(String::from)
        .collect();
    let rows: Vec<Vec<f64>> = (0..=5)
        .map(|s| {
            let t = 0.25 * s as f64;
            std::iter::once(t)
                .chain(
                    PROBES
                        .iter()
                        .map(|(_, [r, x])| temperature([*r, *x, 0.0], t)),
                )
                .collect()
        })
        .collect();
    write_csv(&dir.join("history.csv"), &header, &rows).unwrap();
    let probes: Vec<serde_json::Value> = PROBES
        .iter()
        .map(|(n, [r, x])| serde_json::json!({"name": n, "location": {"r": r, "x": x}}))
        .collect();
    let summary = serde_json::json!({"model": "strip2d", "geometry": "planar", "probes": probes});
    write_json(&dir.join("summary.json"), &summary).unwrap();
    dir.to_path_buf()
}

/// `modes.pvd`: two mode shapes of a beam + spring + lumped-mass frame (Line2 and Vertex
/// cells in one file, Int32 `element_type`), each with `frequency_hz`.
fn write_modes(dir: &Path) {
    let points = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]];
    let lines = [0, 1, 1, 2];
    let mass = [2];
    let blocks = [
        Cells {
            cell_type: CellType::Line2,
            connectivity: &lines,
        },
        Cells {
            cell_type: CellType::Vertex,
            connectivity: &mass,
        },
    ];
    let kind = [0, 1, 2];
    let mut entries = Vec::new();
    for (k, f) in [12.5, 40.25].into_iter().enumerate() {
        let shape = [[0.0; 3], [0.0, 0.5, 0.0], [(k + 1) as f64, 0.0, 0.0]];
        let point_data = [Field::Vector {
            name: "mode_shape",
            values: &shape,
        }];
        let cell_data = [Field::Int {
            name: "element_type",
            values: &kind,
        }];
        let field_data = [FieldData {
            name: "frequency_hz",
            values: &[f],
        }];
        let data = VtuData {
            point_data: &point_data,
            cell_data: &cell_data,
            field_data: &field_data,
            time: Some((k + 1) as f64),
            units: &[
                ("mode_shape", "1"),
                ("element_type", "0 beam, 1 spring, 2 mass"),
                ("frequency_hz", "Hz"),
            ],
        };
        let name = format!("mode_{}.vtu", k + 1);
        write_vtu_with(
            &dir.join(&name),
            &points,
            &blocks,
            &data,
            &VtuOptions::default(),
        )
        .unwrap();
        entries.push(((k + 1) as f64, name));
    }
    write_pvd(&dir.join("modes.pvd"), &entries).unwrap();
}

#[test]
fn paraview_accepts_a_consistent_result() {
    if !pvpython_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    // The other encodings, read by ParaView too.
    for compression in [Compression::None, Compression::Zlib { level: 9 }] {
        for format in [DataFormat::InlineBase64, DataFormat::AppendedRaw] {
            let options = VtuOptions {
                compression,
                format,
            };
            let sub = tempfile::tempdir().unwrap();
            let (code, out) = check(&write_result(sub.path(), false, &options));
            assert_eq!(code, Some(0), "{options:?}\n{out}");
        }
    }
    write_modes(dir.path());
    let (code, out) = check(&write_result(dir.path(), false, &VtuOptions::default()));
    assert_eq!(code, Some(0), "{out}");
    assert!(
        out.contains("PASS modes          modes.pvd: frequencies 12.5 Hz, 40.25 Hz"),
        "{out}"
    );
    for line in [
        "PASS arrays",
        "PASS time",
        "PASS units",
        "PASS probes",
        "PASS paraview_probe",
    ] {
        assert!(out.contains(line), "{line:?} missing:\n{out}");
    }
}

#[test]
fn paraview_check_names_the_old_layout_defects() {
    if !pvpython_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let (code, out) = check(&write_result(dir.path(), true, &VtuOptions::default()));
    assert_eq!(code, Some(1), "{out}");
    assert!(out.contains("FAIL arrays"), "{out}");
    assert!(out.contains("extra ['von_mises']"), "{out}");
    assert!(out.contains("FAIL time"), "{out}");
    assert!(out.contains("no TimeValue"), "{out}");
}
