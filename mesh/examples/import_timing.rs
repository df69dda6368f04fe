//! Phase timings of reading a Tet10 block written as MSH 4.1 (development aid):
//! `cargo run --release -p mesh --example import_timing -- N`.
use mesh::import::{gmsh, write::to_msh};
use std::collections::BTreeMap;
use std::time::Instant;

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|v| v.parse().ok())
        .unwrap_or(20);
    let t = Instant::now();
    let m = mesh::simplex::block(mesh::CellKind::Tet10, [n, n, n], [0.0; 3], [1.0; 3]).unwrap();
    println!("block: {} nodes in {:.2?}", m.num_nodes(), t.elapsed());
    for binary in [false, true] {
        let t = Instant::now();
        let bytes = to_msh(&m, &BTreeMap::new(), binary);
        println!(
            "write binary={binary}: {} MB in {:.2?}",
            bytes.len() / 1_000_000,
            t.elapsed()
        );
        let t = Instant::now();
        let im = gmsh::parse("x.msh", &bytes).unwrap();
        println!(
            "parse binary={binary}: {} nodes in {:.2?}",
            im.mesh.num_nodes(),
            t.elapsed()
        );
        let t = Instant::now();
        mesh::quality::check_not_inverted(&im.mesh).unwrap();
        println!("  of which inverted check ~{:.2?}", t.elapsed());
    }
}
