//! Size and write time of one `.vtu` per encoding, for a Hex20 grid of the default
//! sector's size (~37k nodes) with temperature and a 6-component stress.
//!
//! Run: `cargo run -p output --example vtu_size [-- NX NY NZ]`. The fields are smooth
//! functions at full `f64` precision, like solver output.

use std::time::Instant;

use output::{
    write_vtu_with, CellType, Cells, Compression, DataFormat, Field, VtuData, VtuOptions,
};

/// Serendipity Hex20 grid of nx×ny×nz cells on a 2×-refined lattice: (points, connectivity).
fn hex20_grid(nx: usize, ny: usize, nz: usize) -> (Vec<[f64; 3]>, Vec<usize>) {
    let (lx, ly, lz) = (2 * nx + 1, 2 * ny + 1, 2 * nz + 1);
    let mut id = vec![usize::MAX; lx * ly * lz];
    let mut points = Vec::new();
    for k in 0..lz {
        for j in 0..ly {
            for i in 0..lx {
                if (i % 2) + (j % 2) + (k % 2) <= 1 {
                    id[(k * ly + j) * lx + i] = points.len();
                    let r = 0.04 + 0.085 * i as f64 / (lx - 1) as f64;
                    let th = 1.047 * j as f64 / (ly - 1) as f64;
                    points.push([
                        r * th.cos(),
                        r * th.sin(),
                        0.003 * k as f64 / (lz - 1) as f64,
                    ]);
                }
            }
        }
    }
    const REF: [[usize; 3]; 20] = [
        [0, 0, 0],
        [2, 0, 0],
        [2, 2, 0],
        [0, 2, 0],
        [0, 0, 2],
        [2, 0, 2],
        [2, 2, 2],
        [0, 2, 2],
        [1, 0, 0],
        [2, 1, 0],
        [1, 2, 0],
        [0, 1, 0],
        [1, 0, 2],
        [2, 1, 2],
        [1, 2, 2],
        [0, 1, 2],
        [0, 0, 1],
        [2, 0, 1],
        [2, 2, 1],
        [0, 2, 1],
    ];
    let mut conn = Vec::new();
    for c in 0..nz {
        for b in 0..ny {
            for a in 0..nx {
                for r in REF {
                    let (i, j, k) = (2 * a + r[0], 2 * b + r[1], 2 * c + r[2]);
                    conn.push(id[(k * ly + j) * lx + i]);
                }
            }
        }
    }
    (points, conn)
}

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let (nx, ny, nz) = match args.as_slice() {
        [a, b, c] => (*a, *b, *c),
        _ => (80, 60, 2),
    };
    let (points, conn) = hex20_grid(nx, ny, nz);
    let t: Vec<f64> = points
        .iter()
        .map(|p| {
            let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
            300.0 + 120.0 * (-((r - 0.055) / 0.012).powi(2)).exp() * (1.0 - 30.0 * p[2])
        })
        .collect();
    let s: Vec<[f64; 6]> = points
        .iter()
        .zip(&t)
        .map(|(p, t)| {
            let d = 2.5e6 * (t - 300.0);
            [
                -d,
                -0.7 * d,
                1e3 * p[2],
                0.1 * d * p[1],
                3e4 * p[0] * p[2],
                -0.05 * d,
            ]
        })
        .collect();
    let point_data = [
        Field::Scalar {
            name: "temperature",
            values: &t,
        },
        Field::Tensor {
            name: "stress",
            values: &s,
        },
    ];
    let data = VtuData {
        point_data: &point_data,
        time: Some(1.5),
        ..VtuData::default()
    };
    let blocks = [Cells {
        cell_type: CellType::Hex20,
        connectivity: &conn,
    }];
    println!(
        "{} nodes, {} Hex20 cells, temperature + 6-component stress",
        points.len(),
        conn.len() / 20
    );
    println!("{:<28} {:>10} {:>9}", "encoding", "bytes", "ms/file");
    let dir = std::env::temp_dir().join(format!("vtu_size_{}", std::process::id()));
    let path = dir.join("f.vtu");
    let mut cases = vec![
        (Compression::None, DataFormat::AppendedRaw),
        (Compression::None, DataFormat::InlineBase64),
    ];
    for level in [1, 2, 3, 6, 9] {
        cases.push((Compression::Zlib { level }, DataFormat::AppendedRaw));
    }
    cases.push((Compression::Zlib { level: 1 }, DataFormat::InlineBase64));
    for (compression, format) in cases {
        let options = VtuOptions {
            compression,
            format,
        };
        let mut times = Vec::new();
        for _ in 0..5 {
            let start = Instant::now();
            write_vtu_with(&path, &points, &blocks, &data, &options).expect("write");
            times.push(start.elapsed().as_secs_f64() * 1e3);
        }
        times.sort_by(f64::total_cmp);
        let bytes = std::fs::metadata(&path).expect("stat").len();
        println!(
            "{:<28} {:>10} {:>9.1}",
            format!("{compression:?} {format:?}"),
            bytes,
            times[2]
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
