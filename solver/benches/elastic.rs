//! Thermal-stress solve benchmarks: the default strip (57 × 2 Quad8,
//! axisymmetric) and a thin Hex20 block of ~49k nodes (50 × 50 × 4 bricks, 147k dofs).
//! Each case measures the one-off setup (assembly + Cholesky factorisation, reported
//! separately from [`ElasticSolver::timings`]) and one solve per temperature field
//! (thermal load assembly, substitution, stress recovery).
//!
//! Run: `cargo bench -p solver --bench elastic`.

use criterion::{criterion_group, criterion_main, Criterion};
use mesh::strip::{strip, Divisions, StripSpec};
use mesh::{CellKind, Mesh};
use solver::elastic::{Constraint, ElasticMaterial, ElasticSolver, Idealisation};
use std::collections::BTreeMap;
use std::hint::black_box;
use std::time::Duration;

const MAT: ElasticMaterial = ElasticMaterial {
    young: 1.0e11,
    poisson: 0.3,
    expansion: 9e-6,
};

/// Structured Hex20 block [0, l]³-box with n bricks per direction, VTK order; node
/// sets `x0`, `y0`, `z0` (faces) and `origin`.
fn hex20_block(l: [f64; 3], n: [usize; 3]) -> Mesh {
    let dims = [2 * n[0] + 1, 2 * n[1] + 1, 2 * n[2] + 1];
    let at = |i: usize, j: usize, k: usize| (k * dims[1] + j) * dims[0] + i;
    let mut id = vec![usize::MAX; dims[0] * dims[1] * dims[2]];
    let mut coords = Vec::new();
    let mut sets: BTreeMap<String, Vec<usize>> = BTreeMap::new();
    for k in 0..dims[2] {
        for j in 0..dims[1] {
            for i in 0..dims[0] {
                if (i % 2) + (j % 2) + (k % 2) > 1 {
                    continue;
                }
                let idx = [i, j, k];
                id[at(i, j, k)] = coords.len();
                for a in 0..3 {
                    if idx[a] == 0 {
                        sets.entry(["x0", "y0", "z0"][a].into())
                            .or_default()
                            .push(coords.len());
                    }
                }
                coords.push([0, 1, 2].map(|a| l[a] * idx[a] as f64 / (dims[a] - 1) as f64));
            }
        }
    }
    sets.insert("origin".into(), vec![0]);
    let corner = [
        (0, 0, 0),
        (2, 0, 0),
        (2, 2, 0),
        (0, 2, 0),
        (0, 0, 2),
        (2, 0, 2),
        (2, 2, 2),
        (0, 2, 2),
    ];
    let mids = [
        (1, 0, 0),
        (2, 1, 0),
        (1, 2, 0),
        (0, 1, 0),
        (1, 0, 2),
        (2, 1, 2),
        (1, 2, 2),
        (0, 1, 2),
        (0, 0, 1),
        (2, 0, 1),
        (2, 2, 1),
        (0, 2, 1),
    ];
    let mut cells = Vec::new();
    for ez in 0..n[2] {
        for ey in 0..n[1] {
            for ex in 0..n[0] {
                for &(a, b, c) in corner.iter().chain(&mids) {
                    cells.push(id[at(2 * ex + a, 2 * ey + b, 2 * ez + c)]);
                }
            }
        }
    }
    Mesh {
        kind: CellKind::Hex20,
        coords,
        cells,
        node_sets: sets,
        face_sets: BTreeMap::new(),
    }
}

fn bench_case(
    c: &mut Criterion,
    name: &str,
    mesh: &Mesh,
    ideal: Idealisation,
    cons: &[Constraint],
    temps: &[f64],
) {
    let mut group = c.benchmark_group(name);
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(20))
        .warm_up_time(Duration::from_secs(1));
    let s = ElasticSolver::new(mesh, ideal, MAT, cons, 3).expect("setup");
    let t = s.timings();
    println!(
        "{name}: {} nodes, {} dofs; assembly {:.3} s, factorisation {:.3} s",
        mesh.num_nodes(),
        s.num_dofs(),
        t.assembly.as_secs_f64(),
        t.factorisation.as_secs_f64()
    );
    group.bench_function("setup (assembly + factorisation)", |b| {
        b.iter(|| black_box(ElasticSolver::new(mesh, ideal, MAT, cons, 3).expect("setup")))
    });
    let mut s = s;
    group.bench_function("one solve (load, substitution, recovery)", |b| {
        b.iter(|| black_box(s.solve(temps, 300.0).expect("solve")))
    });
    group.finish();
}

fn strip_default(c: &mut Criterion) {
    let mesh = strip(&StripSpec {
        r_inner: 0.040,
        r_outer: 0.125,
        half_thickness: 0.006,
        radial: Divisions::Count(57),
        axial: Divisions::Count(2),
        pad_band: None,
        axial_grading: 1.0,
    })
    .expect("strip");
    let temps: Vec<f64> = mesh
        .coords
        .iter()
        .map(|x| 300.0 + 100.0 * (x[0] / 0.125).powi(2) + 2000.0 * x[1])
        .collect();
    let cons = [Constraint::component("mid_plane", 1, 0.0)];
    bench_case(
        c,
        "elastic_strip_57x2_axisymmetric",
        &mesh,
        Idealisation::Axisymmetric,
        &cons,
        &temps,
    );
}

fn hex20_50k(c: &mut Criterion) {
    let mesh = hex20_block([0.1, 0.1, 0.006], [50, 50, 4]);
    let temps: Vec<f64> = mesh
        .coords
        .iter()
        .map(|x| 300.0 + 1000.0 * x[0] + 5000.0 * x[2] * x[2])
        .collect();
    let mut mesh = mesh;
    let xaxis = (0..mesh.num_nodes())
        .find(|&p| mesh.coords[p][1] == 0.0 && mesh.coords[p][2] == 0.0 && mesh.coords[p][0] > 0.09)
        .unwrap();
    mesh.node_sets.insert("xaxis".into(), vec![xaxis]);
    let cons = [
        Constraint::component("z0", 2, 0.0),
        Constraint::component("origin", 0, 0.0),
        Constraint::component("origin", 1, 0.0),
        Constraint::component("xaxis", 1, 0.0),
    ];
    bench_case(
        c,
        "elastic_hex20_block_49k_nodes",
        &mesh,
        Idealisation::Solid,
        &cons,
        &temps,
    );
}

criterion_group!(benches, strip_default, hex20_50k);
criterion_main!(benches);
