//! The nonlinear heat path (`solver::nonlinear`) against closed forms and a benchmark.
//!
//! Sources and references (closed forms in `validation::analytic::nonlinear`):
//! - **NAFEMS T2** (NAFEMS, *The Standard NAFEMS Benchmarks*, rev. 3, 1990, test T2:
//!   one-dimensional heat transfer with radiation): a bar of length 0.1 m, k = 55.6
//!   W/(m K), one end held at 1000 K, the other end radiating with ε = 0.98 into
//!   surroundings at 300 K, sides insulated, steady state; target 927 K at the radiating
//!   end. Here: 1 × 4 Quad8 strip of 0.1 m × 0.01 m (planar, unit depth), T = 1000 K on
//!   the `friction_face` (x = 0), radiation on `mid_plane` (x = L). The conduction
//!   profile is linear and the radiating face isothermal, so the FE solution is exact:
//!   tolerance 1e-6 K against the root of the flux balance, and 0.5 K against the
//!   published 927 K (three figures).
//! - **Newton** (Dennis & Schnabel, *Numerical Methods for Unconstrained Optimization and
//!   Nonlinear Equations*, 1983, thm. 5.2.1): with the consistent tangent the residual
//!   falls quadratically near the root. Asserted on the residual sequences of T2
//!   (symmetric tangent) and of the Kirchhoff slab (unsymmetric tangent, k'(T) term):
//!   observed order log(r_{k+1}/r_k)/log(r_k/r_{k−1}) ≥ 1.8 for the last two iterations
//!   above the round-off floor (1e-13).
//! - **Kirchhoff slab** (Carslaw & Jaeger, 2nd ed., §1.7): k = k₀(1 + βT), k₀ = 50, β =
//!   1e-3 /K, L = 0.05 m, T = 1000 K and 300 K at the ends; exact T(x) from the linear
//!   Kirchhoff variable. Meshes 1 × n, n = 2, 4, 8, 16. Asserted: max nodal error < 0.05
//!   K at n = 4 (2e-4 of the 700 K drop), and observed order ≥ 2.7 (quadratic elements:
//!   O(h³) in L∞ for a smooth solution).
//! - **Lumped radiation cooling**: a 2 mm thick plate radiating from one face (ε = 0.8,
//!   T_sur = 300 K) from 900 K, ρc = 3.6e6 J/(m³ K) and an artificial k = 1e6 W/(m K)
//!   so that the Biot number of radiation 4εσT³L/k ≈ 3e-7 (the plate's internal drop
//!   qL/(2k) ≈ 3e-5 K, far below the time error). Closed form t(T); BDF2 over 300 s with
//!   Δt = 2, 1, 0.5 s. Asserted: max |T − T_exact| < 0.05 K at Δt = 0.5 s (time scale
//!   ρcL/(4εσT³) ≈ 54 s at 900 K), observed order in [1.8, 2.3], and the scheme's energy
//!   ledger closed (stored − (−radiated) to 1e-9 of the largest term).
//! - **Constant properties** reduce to the linear path: the same BDF2 run through
//!   `solve_transient` and `solve_nonlinear_transient` agree to 1e-8 K.
//! - **Manufactured transient** with k(T), ρc(T) both linear in T and the exact source:
//!   spatial study (BDF2, Δt small) L∞ nodal order ≥ 2.7; temporal study on a fixed fine
//!   mesh: backward Euler order in [0.9, 1.2], BDF2 in [1.8, 2.3].

use mesh::strip::{strip, Divisions, StripSpec};
use mesh::Mesh;
use solver::heat::{assemble_heat, ConvectionBc, FluxBc, HeatModel, ThermalMaterial};
use solver::linsolve::Cholesky;
use solver::mapping::Geometry;
use solver::nonlinear::{
    solve_nonlinear_steady, solve_nonlinear_transient, FilmBc, NewtonOptions, NonlinearMaterial,
    NonlinearModel, NonlinearReport, PiecewiseLinear, RadiationBc, TangentUpdate, VolumeSource,
    STEFAN_BOLTZMANN,
};
use solver::transient::{solve_transient, Prescribed, Scheme, TimeGrid};
use solver::SolverError;
use std::sync::Arc;
use validation::analytic::nonlinear::{
    radiating_bar_end, radiation_cooling_time, KirchhoffSlab, ManufacturedNonlinear,
};

/// A bar 0 ≤ x ≤ `length` (strip axial direction) of width `width`, `n` Quad8 along x.
fn bar(length: f64, width: f64, n: usize) -> Mesh {
    strip(&StripSpec {
        r_inner: 1.0,
        r_outer: 1.0 + width,
        half_thickness: length,
        radial: Divisions::Count(1),
        axial: Divisions::Count(n),
        pad_band: None,
        axial_grading: 1.0,
    })
    .unwrap()
}

fn constant(k: f64, rho_c: f64) -> NonlinearMaterial {
    NonlinearMaterial {
        conductivity: PiecewiseLinear::constant(k),
        heat_capacity: PiecewiseLinear::constant(rho_c),
    }
}

fn model(mesh: &Mesh, material: NonlinearMaterial) -> NonlinearModel<'_> {
    NonlinearModel {
        mesh,
        geometry: Geometry::Planar { thickness: 1.0 },
        material,
        cell_materials: None,
        convection: vec![],
        radiation: vec![],
        fluxes: vec![],
        sources: vec![],
        cell_points: 3,
        face_points: 3,
    }
}

/// `mesh` heated on its friction face by 2e5 (1 − t)⁺ W/m², radiating there (ε = 0.7
/// into 300 K) and convecting on `film_set` with h(t) = 20 + 10 t into 320 K.
fn heated_plate<'a>(
    mesh: &'a Mesh,
    material: NonlinearMaterial,
    film_set: &str,
) -> NonlinearModel<'a> {
    let mut m = model(mesh, material);
    m.radiation.push(RadiationBc {
        set: "friction_face".into(),
        emissivity: 0.7,
        surroundings: 300.0,
    });
    m.convection.push(FilmBc {
        set: film_set.into(),
        film: Arc::new(|t| 20.0 + 10.0 * t),
        ambient: 320.0,
    });
    m.fluxes.push(FluxBc {
        set: "friction_face".into(),
        account: "heat_in".into(),
        spatial: Arc::new(|_| 2e5),
        time: Arc::new(|t| (1.0 - t).max(0.0)),
    });
    m
}

/// 40 BDF2 steps of 0.05 s of `m` from 600 K with Cholesky: every step's temperatures,
/// one after the other, and the report.
fn plate_history(
    m: &NonlinearModel,
    held: Option<&Prescribed>,
    options: NewtonOptions,
) -> (Vec<f64>, NonlinearReport) {
    let grid = TimeGrid {
        start: 0.0,
        dt: 0.05,
        steps: 40,
    };
    let mut out = Vec::new();
    let init = vec![600.0; m.mesh.num_nodes()];
    let rep = solve_nonlinear_transient(
        m,
        &init,
        Scheme::Bdf2,
        grid,
        held,
        options,
        &mut Cholesky::new(),
        &mut |s| {
            out.extend_from_slice(s.temperature);
            Ok(())
        },
    )
    .unwrap();
    (out, rep)
}

fn fixed(mesh: &Mesh, set: &str, value: f64) -> Prescribed {
    let dofs = mesh.node_sets[set].clone();
    let values = vec![value; dofs.len()];
    Prescribed::constant(dofs, values)
}

/// The observed order of the last two iterations above the round-off floor.
fn newton_order(r: &[f64]) -> f64 {
    let r: Vec<f64> = r.iter().copied().filter(|&v| v > 1e-13).collect();
    assert!(r.len() >= 3, "too few iterations to judge the order: {r:?}");
    let n = r.len();
    (r[n - 1] / r[n - 2]).ln() / (r[n - 2] / r[n - 3]).ln()
}

#[test]
fn nafems_t2_radiating_bar() {
    let (k, l, eps, t_sur) = (55.6, 0.1, 0.98, 300.0);
    let mesh = bar(l, 0.01, 4);
    let mut m = model(&mesh, constant(k, 1.0));
    m.radiation.push(RadiationBc {
        set: "mid_plane".into(),
        emissivity: eps,
        surroundings: t_sur,
    });
    let guess = vec![300.0; mesh.num_nodes()];
    let p = fixed(&mesh, "friction_face", 1000.0);
    let (t, stats) = solve_nonlinear_steady(
        &m,
        &guess,
        0.0,
        Some(&p),
        NewtonOptions::default(),
        &mut Cholesky::new(),
    )
    .unwrap();
    let exact = radiating_bar_end(k, l, 1000.0, eps, STEFAN_BOLTZMANN, t_sur);
    for &i in &mesh.node_sets["mid_plane"] {
        assert!((t[i] - exact).abs() < 1e-6, "T_end = {} vs {exact}", t[i]);
        assert!(
            (t[i] - 927.0).abs() < 0.5,
            "T_end = {} vs NAFEMS 927 K",
            t[i]
        );
    }
    // interior nodes on the straight line between the ends
    for (i, x) in mesh.coords.iter().enumerate() {
        let lin = 1000.0 + (exact - 1000.0) * x[1] / l;
        assert!((t[i] - lin).abs() < 1e-6, "node {i}: {} vs {lin}", t[i]);
    }
    let order = newton_order(&stats.residuals);
    println!(
        "T2: T_end = {exact:.4} K, residuals {:?}, order {order:.2}",
        stats.residuals
    );
    assert!(order >= 1.8, "Newton order {order}: {:?}", stats.residuals);
}

fn kirchhoff_run(n: usize) -> (f64, Vec<f64>) {
    let s = KirchhoffSlab {
        k0: 50.0,
        beta: 1e-3,
        length: 0.05,
        t_a: 1000.0,
        t_b: 300.0,
    };
    let mesh = bar(s.length, 0.01, n);
    let k = PiecewiseLinear::new(&[(0.0, s.k0), (2000.0, s.k0 * (1.0 + 2000.0 * s.beta))]).unwrap();
    let m = model(
        &mesh,
        NonlinearMaterial {
            conductivity: k,
            heat_capacity: PiecewiseLinear::constant(1.0),
        },
    );
    let mut p = fixed(&mesh, "friction_face", s.t_a);
    let back = fixed(&mesh, "mid_plane", s.t_b);
    p.dofs.extend(back.dofs);
    p.values.extend(back.values);
    let guess = vec![650.0; mesh.num_nodes()];
    let (t, stats) = solve_nonlinear_steady(
        &m,
        &guess,
        0.0,
        Some(&p),
        NewtonOptions::default(),
        &mut Cholesky::new(),
    )
    .unwrap();
    let err = mesh
        .coords
        .iter()
        .zip(&t)
        .map(|(x, v)| (v - s.temperature(x[1])).abs())
        .fold(0.0, f64::max);
    (err, stats.residuals)
}

#[test]
fn kirchhoff_slab_k_of_t() {
    let ns = [2usize, 4, 8, 16];
    let mut errs = Vec::new();
    for &n in &ns {
        let (e, r) = kirchhoff_run(n);
        println!("Kirchhoff n = {n}: max nodal error {e:.3e} K, residuals {r:?}");
        if n == 4 {
            let order = newton_order(&r);
            assert!(
                order >= 1.8,
                "Newton order with the unsymmetric tangent {order}: {r:?}"
            );
        }
        errs.push(e);
    }
    assert!(errs[1] < 0.05, "n = 4: {} K", errs[1]);
    let h: Vec<f64> = ns.iter().map(|&n| 1.0 / n as f64).collect();
    let order = validation::dynamics_ref::observed_order(&h[..3], &errs[..3]);
    println!("Kirchhoff observed order {order:.2} from {errs:?}");
    assert!(order >= 2.7, "order {order} from {errs:?}");
}

/// Max |T − T_exact| over the steps of the lumped radiation-cooling plate, and the
/// ledger residual and radiated-vs-stored mismatch at the end.
fn cooling_run(dt: f64, options: NewtonOptions) -> (f64, f64, f64, NonlinearReport) {
    let (l, w, rho_c, eps, t_sur, t0) = (0.002, 0.01, 3.6e6, 0.8, 300.0, 900.0);
    let mesh = bar(l, w, 1);
    let mut m = model(&mesh, constant(1e6, rho_c));
    m.radiation.push(RadiationBc {
        set: "friction_face".into(),
        emissivity: eps,
        surroundings: t_sur,
    });
    let steps = (300.0 / dt).round() as usize;
    let grid = TimeGrid {
        start: 0.0,
        dt,
        steps,
    };
    let mut max_err: f64 = 0.0;
    let node = mesh.node_sets["mid_plane"][0];
    let mut obs = |s: &solver::nonlinear::NonlinearStepState| {
        // exact T at time t by bisection on the monotone t(T)
        let (mut lo, mut hi) = (t_sur + 1e-9, t0);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            let tm =
                radiation_cooling_time(rho_c * l * w, w, eps, STEFAN_BOLTZMANN, t_sur, t0, mid);
            if tm > s.time {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        max_err = max_err.max((s.temperature[node] - 0.5 * (lo + hi)).abs());
        Ok(())
    };
    let init = vec![t0; mesh.num_nodes()];
    let rep = solve_nonlinear_transient(
        &m,
        &init,
        Scheme::Bdf2,
        grid,
        None,
        options,
        &mut Cholesky::new(),
        &mut obs,
    )
    .unwrap();
    let e = &rep.energy;
    let mismatch = (e.stored + e.radiation_out).abs() / e.radiation_out;
    (max_err, rep.max_residual, mismatch, rep)
}

#[test]
fn lumped_radiation_cooling() {
    let dts = [2.0, 1.0, 0.5];
    let mut errs = Vec::new();
    for &dt in &dts {
        let (e, res, mismatch, _) = cooling_run(dt, NewtonOptions::default());
        println!("cooling dt = {dt}: max error {e:.3e} K, ledger residual {res:.2e}, stored+radiated {mismatch:.2e}");
        assert!(res < 1e-9, "ledger residual {res}");
        errs.push(e);
    }
    let order = validation::dynamics_ref::observed_order(&dts, &errs);
    println!("cooling order {order:.2}");
    assert!(errs[2] < 0.05, "{errs:?}");
    assert!((1.8..=2.3).contains(&order), "order {order} from {errs:?}");
}

/// Modified Newton (tangent kept while the residual contracts by 0.1 per iteration)
/// reaches the same solution: the lumped-cooling error agrees with full Newton's to 1e-6
/// K, with fewer factorisations than steps. Its ledger closes to the accumulated Newton
/// tolerance (300 steps × 1e-10), as modified Newton stops just below the tolerance
/// instead of overshooting it quadratically.
#[test]
fn tangent_reuse_agrees_with_full_newton() {
    let reuse = NewtonOptions {
        tangent: TangentUpdate::Reuse {
            max_contraction: 0.1,
        },
        ..Default::default()
    };
    let (e_full, _, _, full) = cooling_run(1.0, NewtonOptions::default());
    let (e_reuse, res, _, rep) = cooling_run(1.0, reuse);
    println!(
        "full Newton: {} iterations, {} factorisations; reuse: {} iterations, {} factorisations",
        full.iterations, full.factorizations, rep.iterations, rep.factorizations
    );
    assert!((e_full - e_reuse).abs() < 1e-6, "{e_full} vs {e_reuse}");
    assert!(res < 300.0 * 1e-10, "{res}");
    assert!(rep.factorizations < 300 && rep.factorizations < full.factorizations);
}

/// Modified Newton with the volume terms carried by the solve (constant k and ρc, a
/// direct solver: after the first evaluation of a step only the faces are integrated)
/// and the balance shift reaches full Newton's solution, which evaluates everything at
/// every iterate: a plate heated, radiating and convecting with h(t), its mid-plane
/// held 50 K above the start (so the prescribed rows' reaction is exercised), BDF2.
/// Temperatures agree to 1e-8 K and every ledger term to 1e-9, and the shifted run's
/// ledger closes to round-off.
#[test]
fn volume_terms_from_the_update_match_full_newton() {
    let mesh = bar(0.004, 0.01, 6);
    let m = heated_plate(&mesh, constant(40.0, 3.6e6), "outer_rim");
    let held = fixed(&mesh, "mid_plane", 650.0);
    let run = |options: NewtonOptions| plate_history(&m, Some(&held), options);
    let (full, rf) = run(NewtonOptions {
        residual_tolerance: 1e-12,
        update_tolerance: 1e-10,
        ..Default::default()
    });
    let (carried, rc) = run(NewtonOptions {
        update_tolerance: 1e-10,
        tangent: TangentUpdate::Reuse {
            max_contraction: 0.1,
        },
        balanced_residual_tolerance: Some(1e-10),
        ..Default::default()
    });
    let diff = full
        .iter()
        .zip(&carried)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let (ef, ec) = (&rf.energy, &rc.energy);
    println!(
        "full Newton: {} iterations, {} factorisations, ledger {:.1e}; carried + shifted: {} iterations, {} factorisations, ledger {:.1e}; max |ΔT| {diff:.1e} K",
        rf.iterations, rf.factorizations, rf.max_residual, rc.iterations, rc.factorizations, rc.max_residual
    );
    assert!(diff < 1e-8, "{diff}");
    for (name, a, b) in [
        ("prescribed", ef.prescribed, ec.prescribed),
        ("convection", ef.convection_out, ec.convection_out),
        ("radiation", ef.radiation_out, ec.radiation_out),
        ("stored", ef.stored, ec.stored),
    ] {
        assert!((a - b).abs() <= 1e-9 * a.abs(), "{name}: {a} vs {b}");
    }
    assert!(ef.prescribed.abs() > 0.1 * ef.radiation_out.abs());
    assert!(rc.max_residual < 1e-13, "{}", rc.max_residual);
    assert!(rc.factorizations < rf.factorizations);
}

/// A duty cycle's segments return to the same step sizes: with the solver keeping its
/// factorisations (`Cholesky::keep_factors`) the tangents are recalled across segments
/// (none refactorised after the first visit of each step size) and the temperatures are
/// those of a solver that refactorises every segment, to 1e-8 K.
#[test]
fn kept_tangents_are_recalled_across_segments() {
    use solver::nonlinear::{solve_nonlinear_transient_with, NonlinearSetup};
    let mesh = bar(0.004, 0.01, 6);
    let mut m = model(&mesh, constant(40.0, 3.6e6));
    m.radiation.push(RadiationBc {
        set: "friction_face".into(),
        emissivity: 0.7,
        surroundings: 300.0,
    });
    m.fluxes.push(FluxBc {
        set: "friction_face".into(),
        account: "heat_in".into(),
        spatial: Arc::new(|_| 2e5),
        time: Arc::new(|_| 1.0),
    });
    let options = NewtonOptions {
        update_tolerance: 1e-10,
        tangent: TangentUpdate::Reuse {
            max_contraction: 0.1,
        },
        balanced_residual_tolerance: Some(1e-10),
        ..Default::default()
    };
    let run = |keep: u64| {
        let mut chol = Cholesky::new();
        chol.keep_factors(keep);
        let mut setup = NonlinearSetup::default();
        let mut field = vec![600.0; mesh.num_nodes()];
        let mut start = 0.0;
        let mut counts = Vec::new();
        for (dt, steps) in [(0.05, 10), (0.1, 5), (0.05, 10), (0.1, 5)] {
            let grid = TimeGrid { start, dt, steps };
            let rep = solve_nonlinear_transient_with(
                &mut setup,
                &m,
                &field.clone(),
                Scheme::Bdf2,
                grid,
                None,
                options,
                &mut chol,
                &mut |s| {
                    field.copy_from_slice(s.temperature);
                    Ok(())
                },
            )
            .unwrap();
            counts.push(rep.factorizations);
            start += dt * steps as f64;
        }
        (field, counts)
    };
    let (kept, kept_counts) = run(u64::MAX);
    let (fresh, fresh_counts) = run(0);
    let diff = kept
        .iter()
        .zip(&fresh)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!("factorisations per segment: kept {kept_counts:?}, not kept {fresh_counts:?}; max |ΔT| {diff:.1e} K");
    assert!(diff < 1e-8, "{diff}");
    assert!(kept_counts[..2].iter().all(|&c| c >= 2), "{kept_counts:?}");
    assert_eq!(&kept_counts[2..], &[0, 0], "{kept_counts:?}");
    assert!(fresh_counts.iter().all(|&c| c >= 2), "{fresh_counts:?}");
}

/// The balance shift makes the ledger independent of the residual tolerance: on the
/// radiating plate (k = 1e6, where ε|K||T| dwarfs the heat flows), a tolerance of 1e-7
/// leaves the ledger at round-off with the shift, and 1e-7-sized without it; both runs
/// still follow the closed-form cooling curve.
#[test]
fn balance_shift_closes_the_ledger_at_a_loose_tolerance() {
    let reuse = TangentUpdate::Reuse {
        max_contraction: 0.1,
    };
    let (e_shift, res_shift, _, r1) = cooling_run(
        1.0,
        NewtonOptions {
            tangent: reuse,
            balanced_residual_tolerance: Some(1e-7),
            ..Default::default()
        },
    );
    let (e_plain, res_plain, _, r2) = cooling_run(
        1.0,
        NewtonOptions {
            tangent: reuse,
            residual_tolerance: 1e-7,
            ..Default::default()
        },
    );
    println!(
        "tolerance 1e-7: shifted ledger {res_shift:.1e} ({} iterations), unshifted {res_plain:.1e} ({} iterations); errors {e_shift:.2e}, {e_plain:.2e} K",
        r1.iterations, r2.iterations
    );
    assert!(res_shift < 1e-13, "{res_shift}");
    assert!(res_plain > 100.0 * res_shift.max(1e-16), "{res_plain}");
    let (e_full, ..) = cooling_run(1.0, NewtonOptions::default());
    assert!(
        (e_shift - e_full).abs() < 1e-4 && (e_plain - e_full).abs() < 1e-4,
        "{e_shift} {e_plain} vs full Newton {e_full}"
    );
}

/// With constant k and ρc the volume terms come from C and K assembled once
/// (`linear_volume`); the Gauss-point loop of the general path (forced here by tables
/// with a 1e-12 relative slope, which also switches to the LU tangent) gives the same
/// radiating, convecting, heated plate to 1e-7 K over 40 BDF2 steps.
#[test]
fn linear_volume_path_matches_the_gauss_point_path() {
    let mesh = bar(0.004, 0.01, 3);
    let run = |material: NonlinearMaterial| {
        let m = heated_plate(&mesh, material, "mid_plane");
        let (out, rep) = plate_history(&m, None, NewtonOptions::default());
        assert!(rep.max_residual < 1e-9, "{}", rep.max_residual);
        (out, rep)
    };
    let (k, rc) = (40.0, 3.6e6);
    let (fast, rf) = run(constant(k, rc));
    let sloped = |v: f64| PiecewiseLinear::new(&[(0.0, v), (1000.0, v * (1.0 + 1e-12))]).unwrap();
    let (slow, rs) = run(NonlinearMaterial {
        conductivity: sloped(k),
        heat_capacity: sloped(rc),
    });
    let diff = fast
        .iter()
        .zip(&slow)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!(
        "linear-volume vs Gauss-point path: {diff:.2e} K; radiated {} vs {}",
        rf.energy.radiation_out, rs.energy.radiation_out
    );
    assert!(diff < 1e-7, "{diff}");
    assert!(
        (rf.energy.radiation_out - rs.energy.radiation_out).abs() < 1e-9 * rf.energy.radiation_out
    );
}

#[test]
fn constant_properties_match_the_linear_path() {
    let mesh = bar(0.003, 0.02, 4);
    let (k, rho, c, h, q) = (48.0, 7228.0, 419.0, 30.0, 4e5);
    let mat = ThermalMaterial {
        conductivity: k,
        density: rho,
        specific_heat: c,
    };
    let flux = FluxBc {
        set: "friction_face".into(),
        account: "heat_in".into(),
        spatial: Arc::new(move |_| q),
        time: Arc::new(|t| (1.0 - t / 2.0).max(0.0)),
    };
    let lin = HeatModel {
        mesh: &mesh,
        geometry: Geometry::Planar { thickness: 1.0 },
        material: mat,
        convection: vec![ConvectionBc {
            set: "mid_plane".into(),
            film_coefficient: h,
            ambient: 300.0,
        }],
        fluxes: vec![flux.clone()],
        cell_points: 3,
        face_points: 3,
    };
    let sys = assemble_heat(&lin).unwrap();
    let mut m = model(&mesh, constant(k, rho * c));
    m.convection.push(FilmBc {
        set: "mid_plane".into(),
        film: Arc::new(move |_| h),
        ambient: 300.0,
    });
    m.fluxes.push(flux);
    let grid = TimeGrid {
        start: 0.0,
        dt: 0.05,
        steps: 60,
    };
    let init = vec![300.0; mesh.num_nodes()];
    let mut a = Vec::new();
    solve_transient(
        &sys,
        &init,
        Scheme::Bdf2,
        grid,
        None,
        &mut Cholesky::new(),
        &mut |s| {
            a.push(s.temperature.to_vec());
            Ok(())
        },
    )
    .unwrap();
    let mut b = Vec::new();
    let rep = solve_nonlinear_transient(
        &m,
        &init,
        Scheme::Bdf2,
        grid,
        None,
        NewtonOptions::default(),
        &mut Cholesky::new(),
        &mut |s| {
            b.push(s.temperature.to_vec());
            Ok(())
        },
    )
    .unwrap();
    let diff = a
        .iter()
        .flatten()
        .zip(b.iter().flatten())
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    println!(
        "linear vs nonlinear path: max diff {diff:.2e} K, iterations {}",
        rep.iterations
    );
    assert!(diff < 1e-8, "{diff}");
    assert!(rep.max_residual < 1e-9, "{}", rep.max_residual);
    // heat in by the scheme's sampling: Σ Δt q w g(tⁿ⁺¹)
    let expect: f64 = (1..=60)
        .map(|n| 0.05 * q * 0.02 * (1.0 - n as f64 * 0.05 / 2.0).max(0.0))
        .sum();
    assert!((rep.energy.account("heat_in") - expect).abs() < 1e-9 * expect);
}

const MMS: ManufacturedNonlinear = ManufacturedNonlinear {
    t0: 300.0,
    amplitude: 400.0,
    tau: 0.5,
    length: 0.01,
    k0: 40.0,
    beta_k: 1e-3,
    c0: 3.5e6,
    beta_c: 5e-4,
};

/// Max nodal error at t = 1 s of the manufactured run on n elements with `steps` steps.
fn mms_run(n: usize, steps: usize, scheme: Scheme) -> f64 {
    let s = MMS;
    let mesh = bar(s.length, 0.002, n);
    let table = |a: f64, b: f64| {
        PiecewiseLinear::new(&[(0.0, a), (2000.0, a * (1.0 + 2000.0 * b))]).unwrap()
    };
    let mut m = model(
        &mesh,
        NonlinearMaterial {
            conductivity: table(s.k0, s.beta_k),
            heat_capacity: table(s.c0, s.beta_c),
        },
    );
    m.sources.push(VolumeSource {
        account: "source".into(),
        density: Arc::new(move |x, t| s.source(x[1], t)),
    });
    let p = fixed(&mesh, "friction_face", s.t0);
    let init = vec![s.t0; mesh.num_nodes()];
    let grid = TimeGrid {
        start: 0.0,
        dt: 1.0 / steps as f64,
        steps,
    };
    let mut last = Vec::new();
    let rep = solve_nonlinear_transient(
        &m,
        &init,
        scheme,
        grid,
        Some(&p),
        NewtonOptions::default(),
        &mut Cholesky::new(),
        &mut |st| {
            last = st.temperature.to_vec();
            Ok(())
        },
    )
    .unwrap();
    assert!(
        rep.max_residual < 1e-9,
        "ledger residual {}",
        rep.max_residual
    );
    mesh.coords
        .iter()
        .zip(&last)
        .map(|(x, v)| (v - s.temperature(x[1], 1.0)).abs())
        .fold(0.0, f64::max)
}

#[test]
fn manufactured_k_and_c_of_t_space_rate() {
    let ns = [2usize, 4, 8];
    let errs: Vec<f64> = ns.iter().map(|&n| mms_run(n, 1600, Scheme::Bdf2)).collect();
    let h: Vec<f64> = ns.iter().map(|&n| 1.0 / n as f64).collect();
    let order = validation::dynamics_ref::observed_order(&h, &errs);
    println!("manufactured space: {errs:?}, order {order:.2}");
    assert!(order >= 2.7, "order {order} from {errs:?}");
}

#[test]
fn manufactured_k_and_c_of_t_time_rates() {
    let steps = [20usize, 40, 80];
    let h: Vec<f64> = steps.iter().map(|&s| 1.0 / s as f64).collect();
    for (scheme, lo, hi) in [
        (Scheme::Theta { theta: 1.0 }, 0.9, 1.2),
        (Scheme::Bdf2, 1.8, 2.3),
    ] {
        let errs: Vec<f64> = steps.iter().map(|&s| mms_run(16, s, scheme)).collect();
        let order = validation::dynamics_ref::observed_order(&h, &errs);
        println!("manufactured time {scheme:?}: {errs:?}, order {order:.2}");
        assert!(
            (lo..=hi).contains(&order),
            "{scheme:?}: order {order} from {errs:?}"
        );
    }
}

#[test]
fn bad_input_and_non_convergence_are_reported() {
    let mesh = bar(0.01, 0.01, 2);
    for eps in [0.0, 1.5, f64::NAN] {
        let mut m = model(&mesh, constant(50.0, 3.6e6));
        m.radiation.push(RadiationBc {
            set: "mid_plane".into(),
            emissivity: eps,
            surroundings: 300.0,
        });
        let e = solve_nonlinear_steady(
            &m,
            &vec![300.0; mesh.num_nodes()],
            0.0,
            None,
            NewtonOptions::default(),
            &mut Cholesky::new(),
        )
        .unwrap_err();
        assert!(e.to_string().contains("emissivity"), "{e}");
    }
    let e = PiecewiseLinear::new(&[(300.0, 50.0), (200.0, 40.0)]).unwrap_err();
    assert!(e.to_string().contains("row 1"), "{e}");
    let m = model(&mesh, constant(-1.0, 3.6e6));
    let e = solve_nonlinear_steady(
        &m,
        &vec![300.0; mesh.num_nodes()],
        0.0,
        None,
        NewtonOptions::default(),
        &mut Cholesky::new(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("conductivity"), "{e}");

    // A strongly radiating plate with four Newton iterations allowed per step: the error
    // names the step and its time; with step cutting the run completes.
    let mut m = model(&mesh, constant(50.0, 3.6e6));
    m.radiation.push(RadiationBc {
        set: "friction_face".into(),
        emissivity: 1.0,
        surroundings: 300.0,
    });
    let init = vec![1500.0; mesh.num_nodes()];
    let grid = TimeGrid {
        start: 0.0,
        dt: 100.0,
        steps: 3,
    };
    let tight = NewtonOptions {
        max_iterations: 4,
        ..Default::default()
    };
    let e = solve_nonlinear_transient(
        &m,
        &init,
        Scheme::Bdf2,
        grid,
        None,
        tight,
        &mut Cholesky::new(),
        &mut |_| Ok(()),
    )
    .unwrap_err();
    assert!(
        matches!(e, SolverError::NoConvergence { step: 1, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("step 1 (t = 100 s)"), "{e}");
    let cut = NewtonOptions {
        max_cuts: 8,
        ..tight
    };
    let rep = solve_nonlinear_transient(
        &m,
        &init,
        Scheme::Bdf2,
        grid,
        None,
        cut,
        &mut Cholesky::new(),
        &mut |_| Ok(()),
    )
    .unwrap();
    println!(
        "cuts used: {}, ledger residual {:.2e}",
        rep.cuts, rep.max_residual
    );
    assert!(rep.cuts > 0);
    assert!(rep.max_residual < 1e-9, "{}", rep.max_residual);
}
