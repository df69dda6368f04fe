//! Temperature at a point that is not a probe: the FE field interpolated with the shape
//! functions of the containing cell, linear in time between stored files.
//!
//! Independent answer: a quadratic field q(p) is reproduced exactly by Quad8 and Hex20 on
//! straight-sided rectangular cells (the serendipity spaces contain every complete
//! quadratic), so the interpolated value at any point equals q there to round-off. The
//! stored fields are `T(p, t) = 300 + t·q(p)`, linear in time, so linear interpolation
//! between the two stored times is exact too. The nearest node would miss by several K.

use std::collections::HashMap;
use std::fs;
use std::path::Path;

use crate::common::reported;
use mesh::shape::{HEX20_NODES, QUAD8_NODES};
use output::{write_pvd, write_vtu_with, CellType, Cells, Field, VtuData, VtuOptions};
use results::{compare, read_reported};

/// Nodes and connectivity of a grid of quadratic cells on the tensor product of the
/// `edges` per axis (non-uniform), nodes shared between cells.
fn grid(refs: &[[f64; 3]], edges: &[Vec<f64>]) -> (Vec<[f64; 3]>, Vec<usize>) {
    let dim = edges.len();
    let mut ids: HashMap<[i64; 3], usize> = HashMap::new();
    let (mut points, mut conn) = (Vec::new(), Vec::new());
    let n: Vec<usize> = edges.iter().map(|e| e.len() - 1).collect();
    let nz = if dim == 3 { n[2] } else { 1 };
    for k in 0..nz {
        for j in 0..n[1] {
            for i in 0..n[0] {
                let c = [i, j, k];
                for r in refs {
                    let mut p = [0.0; 3];
                    for a in 0..dim {
                        let (lo, hi) = (edges[a][c[a]], edges[a][c[a] + 1]);
                        p[a] = lo + 0.5 * (r[a] + 1.0) * (hi - lo);
                    }
                    let key = p.map(|v| (v * 1e12).round() as i64);
                    let id = *ids.entry(key).or_insert_with(|| {
                        points.push(p);
                        points.len() - 1
                    });
                    conn.push(id);
                }
            }
        }
    }
    (points, conn)
}

/// Write `result.pvd` over the fields at t = 0 and t = 2 s, `T = 300 + t·q`.
fn write_fields(
    dir: &Path,
    cell_type: CellType,
    points: &[[f64; 3]],
    conn: &[usize],
    q: fn([f64; 3]) -> f64,
) {
    let mut entries = Vec::new();
    for (k, t) in [0.0, 2.0].into_iter().enumerate() {
        let temp: Vec<f64> = points.iter().map(|&p| 300.0 + t * q(p)).collect();
        let fields = [Field::Scalar {
            name: "temperature",
            values: &temp,
        }];
        let data = VtuData {
            point_data: &fields,
            ..Default::default()
        };
        let file = format!("result_{k:04}.vtu");
        let cells = [Cells {
            cell_type,
            connectivity: conn,
        }];
        write_vtu_with(
            &dir.join(&file),
            points,
            &cells,
            &data,
            &VtuOptions::default(),
        )
        .unwrap();
        entries.push((t, file));
    }
    write_pvd(&dir.join("result.pvd"), &entries).unwrap();
}

fn write_summary(dir: &Path, summary: serde_json::Value) {
    fs::create_dir_all(dir).unwrap();
    fs::write(dir.join("summary.json"), summary.to_string()).unwrap();
    fs::write(dir.join("history.csv"), "time,surface\n0,300\n2,340\n").unwrap();
}

fn q_strip(p: [f64; 3]) -> f64 {
    let (r, x) = (p[0], p[1]);
    1.0 + 2e3 * r + 5e3 * x + 4e5 * r * r - 3e5 * r * x + 8e5 * x * x
}

fn q_sector(p: [f64; 3]) -> f64 {
    let (x, y, z) = (p[0], p[1], p[2]);
    2.0 + 1e3 * x - 2e3 * y + 4e3 * z + 3e5 * x * x + 2e5 * y * y + 9e5 * z * z + 1e5 * x * y
        - 2e5 * y * z
        + 4e5 * x * z
}

#[test]
fn point_values_interpolate_the_fe_field() {
    let root = tempfile::tempdir().unwrap();
    let strip = root.path().join("interp-strip");
    write_summary(
        &strip,
        serde_json::json!({
            "case": "interp-strip", "model": "strip2d", "geometry": "axisymmetric",
            "initial_temperature": 300.0, "end_time": 2.0,
            "pad_band": {"outer_radius": 0.06, "effective_radius": 0.05},
            "probes": [{"name": "surface", "location": {"r": 0.05, "x": 0.0}}]
        }),
    );
    let quad: Vec<[f64; 3]> = QUAD8_NODES.iter().map(|p| [p[0], p[1], 0.0]).collect();
    let (points, conn) = grid(&quad, &[vec![0.04, 0.047, 0.06], vec![0.0, 0.002, 0.006]]);
    write_fields(&strip, CellType::Quad8, &points, &conn, q_strip);

    let sector = root.path().join("interp-sector");
    write_summary(
        &sector,
        serde_json::json!({
            "case": "interp-sector", "model": "sector3d", "geometry": "solid",
            "initial_temperature": 300.0, "end_time": 2.0,
            "pad_band": {"outer_radius": 0.06, "effective_radius": 0.05},
            "probes": [{"name": "surface", "location": {"r": 0.05, "z": 0.0, "theta_deg": 30.0}}]
        }),
    );
    let (points, conn) = grid(
        &HEX20_NODES,
        &[
            vec![0.03, 0.041, 0.05],
            vec![0.0, 0.013, 0.03],
            vec![0.0, 0.0025, 0.006],
        ],
    );
    write_fields(&sector, CellType::Hex20, &points, &conn, q_sector);

    let (r, x) = (0.0531, 0.00137);
    let (rs, th, z) = (0.0449, 20.0f64, 0.0031);
    let ps = [rs * th.to_radians().cos(), rs * th.to_radians().sin(), z];
    let rows = [
        format!("interp-strip,temperature,300,K,2,r={r} x={x},,"),
        format!(
            "interp-strip,temperature,300,K,1.3,r={}mm x={}mm,,",
            r * 1e3,
            x * 1e3
        ),
        format!("interp-sector,temperature,300,K,0.7,r={rs} x={z} theta={th},,"),
        // Outside the stored range: the last stored field.
        format!("interp-strip,temperature,300,K,5,r={r} x={x},,"),
    ];
    let rows: Vec<&str> = rows.iter().map(String::as_str).collect();
    let file = reported(root.path(), "rep.csv", &rows);
    let c = compare(root.path(), &read_reported(&file).unwrap()).unwrap();
    let want = [
        300.0 + 2.0 * q_strip([r, x, 0.0]),
        300.0 + 1.3 * q_strip([r, x, 0.0]),
        300.0 + 0.7 * q_sector(ps),
        300.0 + 2.0 * q_strip([r, x, 0.0]),
    ];
    for (o, w) in c.outcomes.iter().zip(want) {
        assert!(
            (o.brakefe - w).abs() <= 1e-9 * w,
            "{} vs exact {w} ({})",
            o.brakefe,
            o.note
        );
    }
    // The nearest node would be off by more than 1 K here: the test can tell them apart.
    let nearest = [0.053, 0.0015];
    assert!((2.0 * (q_strip([r, x, 0.0]) - q_strip([nearest[0], nearest[1], 0.0]))).abs() > 1.0);
    assert!(
        c.outcomes[1].note.contains("linear in time"),
        "{}",
        c.outcomes[1].note
    );

    let out = reported(
        root.path(),
        "out.csv",
        &[&format!("interp-strip,temperature,300,K,1,r=0.07 x={x},,")],
    );
    let err = compare(root.path(), &read_reported(&out).unwrap())
        .unwrap_err()
        .to_string();
    assert!(err.contains("outside the mesh"), "{err}");
}
