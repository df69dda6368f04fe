//! Thermal benchmarks of the vented sector: mesh generation,
//! assembly of C, K and the loads, the Cholesky factorisation of the BDF2 step matrix
//! A = 1.5 C/Δt + K, and one step's solve A Tⁿ⁺¹ = C (2Tⁿ − ½Tⁿ⁻¹)/Δt + fⁿ⁺¹ with Cholesky
//! and with warm-started PCG (SGS and Jacobi, initial guess Tⁿ).
//!
//! Sizes: the default sector (`SectorSpec::seed_default()`, 4 mm, 2 layers); with
//! `BRAKEFE_BENCH_FULL=1` also a 4× refined one (size/2, chord tolerance/4 so the arc
//! segments halve too, the hole-wall size halving with the size; same layers), and with
//! `BRAKEFE_BENCH_FULL=2` a 16× one, timed once with `Instant` (no criterion sampling:
//! a PCG solve there takes seconds), for the size trend. Δt = t_s/200 with t_s = 5.13 s (the seed 191 kg
//! from 60 km/h), cast iron, h = 12 on the free faces.
//!
//! Each size prints the dofs, the pattern and factor sizes, a memory estimate and the PCG
//! iteration counts. Run: `cargo bench -p solver --bench thermal`
//! (`cargo test --benches` runs every bench once, default size only).

use criterion::{criterion_group, criterion_main, Criterion};
use faer::sparse::linalg::cholesky::factorize_symbolic_cholesky;
use faer::Side;
use mesh::sector::{sector, SectorSpec};
use mesh::Mesh;
use solver::heat::{assemble_heat, ConvectionBc, FluxBc, HeatModel, HeatSystem, ThermalMaterial};
use solver::linsolve::{Cholesky, LinearSolver};
use solver::mapping::Geometry;
use solver::pcg::{Pcg, Preconditioner};
use solver::sparse::SymMatrix;
use std::hint::black_box;
use std::sync::Arc;
use std::time::Instant;

const STOP: f64 = 5.13;
const DT: f64 = STOP / 200.0;

fn model(mesh: &Mesh) -> HeatModel<'_> {
    HeatModel {
        mesh,
        geometry: Geometry::Solid,
        material: ThermalMaterial {
            conductivity: 48.0,
            density: 7228.0,
            specific_heat: 419.0,
        },
        convection: ["friction_face_free", "inner_rim", "outer_rim", "hole_walls"]
            .iter()
            .map(|s| ConvectionBc {
                set: s.to_string(),
                film_coefficient: 12.0,
                ambient: 300.0,
            })
            .collect(),
        fluxes: vec![FluxBc {
            set: "pad_band".into(),
            account: "heat_in".into(),
            spatial: Arc::new(|_| 5.5e5),
            time: Arc::new(|t| (1.0 - t / STOP).max(0.0)),
        }],
        cell_points: 3,
        face_points: 3,
    }
}

/// BDF2 right-hand side for step n + 1 from Tⁿ, Tⁿ⁻¹.
fn rhs(sys: &HeatSystem, t_next: f64, cur: &[f64], prev: &[f64]) -> Vec<f64> {
    let n = sys.n();
    let w: Vec<f64> = (0..n).map(|i| 2.0 * cur[i] - 0.5 * prev[i]).collect();
    let (mut cw, mut f) = (vec![0.0; n], vec![0.0; n]);
    sys.capacity.mul_vec(&w, &mut cw);
    sys.load_at(t_next, &mut f);
    (0..n).map(|i| cw[i] / DT + f[i]).collect()
}

/// (label, spec, sampled by criterion)
fn specs() -> Vec<(String, SectorSpec, bool)> {
    let level: u32 = std::env::var("BRAKEFE_BENCH_FULL")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0);
    (0..=level.min(2))
        .map(|k| {
            let mut s = SectorSpec::seed_default();
            let f = 2f64.powi(k as i32);
            s.size /= f;
            s.chord_tolerance /= f * f;
            s.max_elements = 2_000_000;
            (format!("sector_x{}", 4u32.pow(k)), s, k < 2)
        })
        .collect()
}

fn bench_sector(c: &mut Criterion, label: &str, spec: &SectorSpec, sampled: bool) {
    let (mesh, report) = sector(spec).expect("mesh");
    let m = model(&mesh);
    let sys = assemble_heat(&m).expect("assemble");
    let n = sys.n();
    let a = SymMatrix::combine(1.5 / DT, &sys.capacity, 1.0, &sys.stiffness);
    let nnz = a.pattern.nnz();
    let l_nnz = factorize_symbolic_cholesky(
        a.pattern.symbolic().as_ref(),
        Side::Lower,
        Default::default(),
        Default::default(),
    )
    .expect("symbolic")
    .len_val();

    // Ten steps with Cholesky (backward-Euler start omitted: only a realistic state is
    // needed) give Tⁿ⁻¹, Tⁿ and the exact Tⁿ⁺¹.
    let mut chol = Cholesky::new();
    let clock = Instant::now();
    chol.factorize(&a).expect("factorize");
    let first_factor = clock.elapsed().as_secs_f64();
    let (mut prev, mut cur) = (vec![300.0; n], vec![300.0; n]);
    for k in 1..=10 {
        let mut b = rhs(&sys, k as f64 * DT, &cur, &prev);
        chol.solve_in_place(&mut b).unwrap();
        prev = std::mem::replace(&mut cur, b);
    }
    let b_next = rhs(&sys, 11.0 * DT, &cur, &prev);
    let mut exact = b_next.clone();
    chol.solve_in_place(&mut exact).unwrap();

    let mut pcgs = [
        Pcg::with_preconditioner(Preconditioner::SymmetricGaussSeidel),
        Pcg::with_preconditioner(Preconditioner::Jacobi),
    ];
    for p in &mut pcgs {
        p.factorize(&a).unwrap();
        p.set_guess(&cur);
        let mut x = b_next.clone();
        p.solve_in_place(&mut x).unwrap();
        let err = x
            .iter()
            .zip(&exact)
            .map(|(u, v)| (u - v).abs())
            .fold(0.0, f64::max);
        println!(
            "{label}: {} warm-started from Tⁿ: {} iterations, residual {:.1e}, max |x − x_chol| {err:.1e} K",
            p.name(),
            p.last_iterations(),
            p.last_residual()
        );
    }
    let mb = |bytes: f64| bytes / 1e6;
    let pattern_bytes = 8.0 * (nnz + n + 1) as f64;
    let values_bytes = 3.0 * 8.0 * nnz as f64;
    let factor_bytes = 8.0 * l_nnz as f64;
    println!(
        "{label}: {} bricks, {n} dofs (mesh {:.3} s); pattern nnz {nnz} ({:.1}/row), \
         Cholesky L nnz {l_nnz} ({:.1}/row, fill {:.2}× the lower triangle); memory: pattern \
         {:.1} MB + 3 value arrays {:.1} MB + L {:.1} MB; first factorisation (symbolic + \
         numeric) {first_factor:.3} s",
        report.bricks,
        report.mesh_seconds,
        nnz as f64 / n as f64,
        l_nnz as f64 / n as f64,
        l_nnz as f64 / (0.5 * (nnz + n) as f64),
        mb(pattern_bytes),
        mb(values_bytes),
        mb(factor_bytes),
    );

    if !sampled {
        let once = |f: &mut dyn FnMut()| {
            let clock = Instant::now();
            f();
            clock.elapsed().as_secs_f64()
        };
        let t_mesh = report.mesh_seconds;
        let t_asm = once(&mut || {
            black_box(assemble_heat(&m).unwrap());
        });
        let t_num = once(&mut || chol.factorize(&a).unwrap());
        let mut x = b_next.clone();
        let t_chol = once(&mut || chol.solve_in_place(&mut x).unwrap());
        let mut t_pcg = Vec::new();
        for p in &mut pcgs {
            p.set_guess(&cur);
            let mut x = b_next.clone();
            t_pcg.push(once(&mut || p.solve_in_place(&mut x).unwrap()));
        }
        println!(
            "{label} (timed once): mesh {t_mesh:.3} s, assemble {t_asm:.3} s, numeric \
             factorisation {t_num:.3} s, Cholesky step solve {t_chol:.4} s, PCG-SGS {:.3} s, \
             PCG-Jacobi {:.3} s",
            t_pcg[0], t_pcg[1]
        );
        return;
    }
    let mut g = c.benchmark_group(label);
    g.sample_size(10);
    g.bench_function("mesh", |bch| bch.iter(|| black_box(sector(spec).unwrap())));
    g.bench_function("assemble", |bch| {
        bch.iter(|| black_box(assemble_heat(&m).unwrap()))
    });
    g.bench_function("factorize_cholesky_numeric", |bch| {
        bch.iter(|| chol.factorize(black_box(&a)).unwrap())
    });
    g.bench_function("factorize_cholesky_symbolic_and_numeric", |bch| {
        bch.iter(|| Cholesky::new().factorize(black_box(&a)).unwrap())
    });
    let mut x = b_next.clone();
    g.bench_function("step_solve_cholesky", |bch| {
        bch.iter(|| {
            x.copy_from_slice(&b_next);
            chol.solve_in_place(black_box(&mut x)).unwrap()
        })
    });
    for p in &mut pcgs {
        let name = format!("step_solve_{}_warm", p.name());
        g.bench_function(name, |bch| {
            bch.iter(|| {
                p.set_guess(&cur);
                x.copy_from_slice(&b_next);
                p.solve_in_place(black_box(&mut x)).unwrap()
            })
        });
    }
    g.finish();
}

fn thermal(c: &mut Criterion) {
    for (label, spec, sampled) in specs() {
        bench_sector(c, &label, &spec, sampled);
    }
}

criterion_group!(benches, thermal);
criterion_main!(benches);
