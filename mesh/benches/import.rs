//! Reading a Gmsh MSH 4.1 file of about one million nodes: a Tet10 block of 50³ cubes
//! (`mesh::simplex::block`, 101³ = 1 030 301 nodes, 750 000 Tet10) written by
//! `mesh::import::write::to_msh` as ASCII and binary, parsed from memory by
//! `mesh::import::gmsh::parse` (tokenising, id maps, Gmsh → VTK order, the inverted-cell
//! check at every node and Gauss point, face sets of the six sides).
//!
//! Run: `cargo bench -p mesh --bench import` (10 samples each; criterion prints the
//! median). Under `cargo test --benches` a 10³ block is read once instead;
//! `BRAKEFE_BENCH_N=n` sets the block to n³ cubes.

use criterion::{criterion_group, criterion_main, Criterion};
use mesh::import::{gmsh, write::to_msh};
use mesh::simplex::block;
use mesh::CellKind;
use std::collections::BTreeMap;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let full = std::env::args().any(|a| a == "--bench");
    let n = match std::env::var("BRAKEFE_BENCH_N")
        .ok()
        .and_then(|v| v.parse().ok())
    {
        Some(n) => n,
        None if full => 50,
        None => 10,
    };
    let m = block(CellKind::Tet10, [n, n, n], [0.0; 3], [1.0; 3]).unwrap();
    let mut g = c.benchmark_group("gmsh_import");
    g.sample_size(10);
    for binary in [false, true] {
        let bytes = to_msh(&m, &BTreeMap::new(), binary);
        let name = format!(
            "{} nodes, {} ({:.0} MB)",
            m.num_nodes(),
            if binary { "binary" } else { "ascii" },
            bytes.len() as f64 / 1e6
        );
        g.bench_function(&name, |b| {
            b.iter(|| {
                let im = gmsh::parse("bench.msh", black_box(&bytes)).unwrap();
                assert_eq!(im.mesh.num_nodes(), m.num_nodes());
                im
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
