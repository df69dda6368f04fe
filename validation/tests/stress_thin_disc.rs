//! Thin free annular disc with a radial temperature rise ΔT = 100 K·(r/b)²
//! (Timoshenko & Goodier, *Theory of Elasticity*, ch. 13, "thin circular disk"), reference
//! `validation::analytic::ThinDiscThermalStress::quadratic_state`:
//!
//!   σ_r = αEΔT₀ (r² − a²)(b² − r²)/(4b²r²),  σ_θ = αEΔT₀ (r²b² + r²a² + a²b² − 3r⁴)/(4b²r²),
//!   σ_θ(a) = −σ_θ(b) = αEΔT₀ (1 − a²/b²)/2 = 0.4488 αEΔT₀ for a/b = 0.32.
//!
//! Model: the plane-stress disc is the thin limit of the axisymmetric body, so the mesh
//! is an axisymmetric strip r ∈ [40, 125] mm through a thin half thickness h = 0.5 mm
//! (disc thickness 1 mm, h/(b − a) = 0.006: the through-thickness correction to plane
//! stress is O((h/(b−a))²) ≈ 4e-5), one Quad8 through h, free faces and rims,
//! `mid_plane` u_x = 0 (symmetry; removes the axial rigid motion). Cast iron.
//! Checked: nodal σ_rr and σ_θθ (recovered and averaged) and u_r at every node, error
//! relative to max|σ_θ|; below 0.5 % on the moderate mesh (32 radial elements of 2.7 mm,
//! coarser than the default strip's 57), and decreasing under refinement 4 → 8 → 16 → 32
//! with a fitted rate near the quadratic element's O(h²) for recovered stresses
//! (asserted > 1.5). The largest error is σ_r at the free inner rim (the traction-free
//! condition holds only weakly; 0.53 % at 16 elements). Rim hoop stresses within 0.5 %
//! of ±0.4488 αEΔT₀ from 16 elements. u_r within 1e-4: it levels off at 2.5e-5, the
//! O(h²) difference between the 1 mm axisymmetric disc and plane stress (6.3e-6 at h/2).

use crate::stress_common::*;
use solver::elastic::{Constraint, ElasticSolver, Idealisation};
use validation::analytic::ThinDiscThermalStress;

const A: f64 = 0.040;
const B: f64 = 0.125;
const H: f64 = 0.0005;
const DT0: f64 = 100.0;

struct Errors {
    stress: f64,
    displacement: f64,
    rim_inner: f64,
    rim_outer: f64,
}

fn run(nr: usize) -> Errors {
    let m = CAST_IRON;
    let disc = ThinDiscThermalStress {
        inner_radius: A,
        outer_radius: B,
        young: m.young,
        poisson: m.poisson,
        alpha: m.expansion,
    };
    let mesh = strip_mesh(A, B, H, nr, 1);
    let cons = [Constraint::component("mid_plane", 1, 0.0)];
    let mut s = ElasticSolver::new(&mesh, Idealisation::Axisymmetric, m, &cons, 3).unwrap();
    let t0 = 293.15;
    let temps: Vec<f64> = mesh
        .coords
        .iter()
        .map(|x| t0 + DT0 * (x[0] / B).powi(2))
        .collect();
    let f = s.solve(&temps, t0).unwrap();
    let (fa, _) = disc.rim_hoop_factors_quadratic();
    let scale = fa * m.young * m.expansion * DT0;
    let u_scale = disc.quadratic_state(DT0, B).radial_displacement;
    let (mut es, mut eu, mut ra, mut rb) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (p, x) in mesh.coords.iter().enumerate() {
        let ex = disc.quadratic_state(DT0, x[0]);
        let st = f.nodal_stress[p];
        let e_here = (st[0] - ex.radial_stress)
            .abs()
            .max((st[2] - ex.hoop_stress).abs());
        es = es.max(e_here);
        eu = eu.max((f.displacement[p][0] - ex.radial_displacement).abs());
        if (x[0] - A).abs() < 1e-12 {
            ra = ra.max((st[2] - scale).abs());
        }
        if (x[0] - B).abs() < 1e-12 {
            rb = rb.max((st[2] + scale).abs());
        }
    }
    Errors {
        stress: es / scale,
        displacement: eu / u_scale,
        rim_inner: ra / scale,
        rim_outer: rb / scale,
    }
}

#[test]
fn thin_disc_matches_timoshenko_goodier_and_converges() {
    let ns = [4, 8, 16, 32];
    let errs: Vec<Errors> = ns.iter().map(|&n| run(n)).collect();
    for (n, e) in ns.iter().zip(&errs) {
        println!(
            "n_r = {n:2}: max stress error {:.3e}, u_r error {:.3e}, rim hoop errors {:.3e} / {:.3e} (relative)",
            e.stress, e.displacement, e.rim_inner, e.rim_outer
        );
    }
    let moderate = &errs[3];
    assert!(
        moderate.stress < 5e-3,
        "moderate mesh: {:.3e}",
        moderate.stress
    );
    assert!(errs[2].rim_inner < 5e-3 && errs[2].rim_outer < 5e-3);
    for w in errs.windows(2) {
        assert!(
            w[1].stress < w[0].stress,
            "stress error must decrease: {:.3e} → {:.3e}",
            w[0].stress,
            w[1].stress
        );
    }
    // u_r reaches the O(h²) thickness plateau (2.5e-5; 6.3e-6 with h/2) from n = 8 on
    assert!(errs[1..].iter().all(|e| e.displacement < 1e-4));
    let rate = (errs[1].stress / errs[3].stress).log2() / 2.0;
    println!("fitted stress convergence rate (n 8 → 32): {rate:.2}");
    assert!(rate > 1.5, "rate {rate}");
}
