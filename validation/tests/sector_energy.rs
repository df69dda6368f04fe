//! Energy balance of the vented sector: the balance residual stays below 1e-8 (docs/physics.md#time-integration).
//!
//! Source: the discrete energy balance of the time schemes (`solver::transient` module
//! docs) closes to round-off, and the heat through `pad_band` is the exact integral of
//! the load over the band minus the hole openings:
//!
//!     Q = q₀ · t_s / 2 · A,   A = Θ/2 (r₂² − r₁²) − Σ_j |D_j ∩ {r₁ ≤ r ≤ r₂}|
//!
//! (vehicle model: uniform q̂ = q₀ and g(t) = 1 − t/t_s, whose trapezoidal time integral
//! on a grid ending at t_s is exact). The part of hole j (radius a, centre at distance d
//! from the axis) inside the band is L(r₂) − L(r₁), L(R) the area of the lens between
//! the hole and the disc of radius R about the axis, computed analytically below.
//!
//! What it checks, for the default four-hole layout (one hole wholly inside the r_e =
//! 55 mm band) and for a layout with holes straddling both band circles (so the lens
//! areas are partial):
//! - `energy.balance_residual` < 1e-8;
//! - `energy.heat_in` equals Q to within the chord-tolerance bound of the meshed area,
//!   (2/3) τ × (curved boundary length inside the band) / A, relative;
//! - stored + convection out = heat in to the time-discretisation level (< 1e-2; it is
//!   O(Δt²), 3.8e-3 at 20 steps).
//!
//! Mesh: size 6 mm, hole ratio 0.25, τ = 2e-5 m, 2 layers; 20 BDF2 steps to the stop.
//! Tolerances: 1e-8 is the issue's; the area bound is the polygon bound (1.3e-3 and
//! 1.7e-3 here); the Quad8 edges with mid-side nodes on the arcs are far better, so heat
//! in is also held to 1e-6. Measured: residual 4.8e-15 / 1.1e-13, heat in 6.5e-9 /
//! 1.5e-8 relative (default / straddling layout).

use crate::fixtures::{sector_case, thermal_common};
use cases::thermal::run_thermal;
use cases::CaseContext;
use std::f64::consts::PI;

/// Area of the intersection of the disc of radius `big` about the origin with the disc
/// of radius `a` whose centre is at distance `d`.
fn lens(big: f64, a: f64, d: f64) -> f64 {
    if d >= big + a {
        return 0.0;
    }
    if d <= (big - a).abs() {
        return PI * big.min(a).powi(2);
    }
    let alpha = ((d * d + big * big - a * a) / (2.0 * d * big)).acos();
    let beta = ((d * d + a * a - big * big) / (2.0 * d * a)).acos();
    let k = (-d + big + a) * (d + big - a) * (d - big + a) * (d + big + a);
    big * big * alpha + a * a * beta - 0.5 * k.sqrt()
}

/// (r, θ°, diameter) of each hole.
type Holes = [(f64, f64, f64)];

fn case_text(name: &str, holes: &Holes) -> String {
    let holes: Vec<String> = holes
        .iter()
        .map(|(r, t, d)| format!("{{ r = {r}, theta_deg = {t}, diameter = {d} }}"))
        .collect();
    sector_case(
        name,
        &thermal_common(60.0, 20),
        Some(&holes.join(", ")),
        "size = 0.006\nhole_size_ratio = 0.25\nchord_tolerance = 2e-5\nlayers = 2",
        "",
    )
}

fn check(name: &str, holes: &Holes) {
    let dir = tempfile::tempdir().unwrap();
    let ctx = CaseContext {
        file: format!("{name}.toml").into(),
        out_dir: dir.path().join(name),
    };
    let s = cases::thermal::setup(&ctx, &case_text(name, holes)).unwrap_or_else(|e| panic!("{e}"));
    let r = run_thermal(&ctx, &s).unwrap_or_else(|e| panic!("{e}"));
    let summary = serde_json::to_value(cases::thermal::ThermalSummary::new(
        &s,
        &r,
        None,
        None,
        Vec::new(),
    ))
    .unwrap();
    let e = &summary["energy"];
    let f = |k: &str| e[k].as_f64().unwrap_or_else(|| panic!("energy.{k}"));
    let (q0, ts) = (
        summary["load"]["q0"].as_f64().unwrap(),
        summary["load"]["stop_time"].as_f64().unwrap(),
    );
    let (r1, r2, theta) = (s.inputs.band.r1, s.inputs.band.r2, 60f64.to_radians());
    let band = 0.5 * theta * (r2 * r2 - r1 * r1);
    let mut in_band = 0.0;
    let mut curved = theta * (r1 + r2);
    for &(d, _, dia) in holes {
        let a = 0.5 * dia;
        let part = lens(r2, a, d) - lens(r1, a, d);
        in_band += part;
        // hole wall length inside the band, bounded by the whole circle
        if part > 0.0 {
            curved += 2.0 * PI * a;
        }
    }
    let area = band - in_band;
    let exact = q0 * 0.5 * ts * area;
    let (heat_in, residual) = (f("heat_in"), f("balance_residual"));
    let rel = (heat_in - exact).abs() / exact;
    let bound = 2.0 / 3.0 * 2e-5 * curved / area;
    let closure = (f("stored") + f("convection_out") - heat_in).abs() / heat_in;
    println!(
        "{name}: {} bricks, {} nodes; residual {residual:.2e}; band area {band:.6e} − holes \
         {in_band:.6e} m²; heat in {heat_in:.9e} J vs exact {exact:.9e} J: rel {rel:.2e} \
         (bound {bound:.1e}); stored + convection − in: {closure:.1e}",
        s.mesh.num_cells(),
        s.mesh.num_nodes()
    );
    assert!(residual < 1e-8, "{name}: balance residual {residual:e}");
    assert!(rel < bound, "{name}: heat in {heat_in} vs exact {exact}");
    assert!(rel < 1e-6, "{name}: heat in {heat_in} vs exact {exact}");
    assert!(closure < 1e-2, "{name}: physical closure {closure:e}");
}

#[test]
fn lens_area_limits() {
    let a = 0.003;
    assert_eq!(lens(0.05, a, 0.06), 0.0);
    assert!((lens(0.05, a, 0.04) - PI * a * a).abs() < 1e-18);
    // a hole centred on a large circle is cut nearly in half
    let half = lens(1.0, a, 1.0) / (PI * a * a);
    assert!((half - 0.5).abs() < 1e-3, "{half}");
    // near tangency the formula cancels to round-off, not to a wrong value
    assert!(lens(0.05, a, 0.05 + a - 1e-12).abs() < 1e-12);
    assert!((lens(0.05, a, 0.05 - a + 1e-12) - PI * a * a).abs() < 1e-12);
    // a partial lens against an independent midpoint quadrature of the indicator in
    // polar coordinates about the hole centre (ρ, φ), 2000 × 2000 cells
    for (big, d) in [(0.0425, 0.044), (0.0675, 0.067), (0.0675, 0.0655)] {
        let n = 2000;
        let (dr, dp) = (a / n as f64, 2.0 * PI / n as f64);
        let mut q = 0.0;
        for i in 0..n {
            let rho = (i as f64 + 0.5) * dr;
            for j in 0..n {
                let phi = (j as f64 + 0.5) * dp;
                let (x, y) = (d + rho * phi.cos(), rho * phi.sin());
                if x * x + y * y < big * big {
                    q += rho * dr * dp;
                }
            }
        }
        let l = lens(big, a, d);
        assert!(
            (q - l).abs() < 1e-5 * PI * a * a,
            "R {big}, d {d}: {q} vs {l}"
        );
    }
}

#[test]
fn default_vented_sector_energy() {
    check(
        "sector-default-holes",
        &[
            (0.060, 12.0, 0.006),
            (0.075, 24.0, 0.006),
            (0.090, 36.0, 0.006),
            (0.105, 48.0, 0.006),
        ],
    );
}

#[test]
fn holes_straddling_the_band_energy() {
    check(
        "sector-straddling-holes",
        &[
            (0.044, 15.0, 0.006),
            (0.055, 20.0, 0.006),
            (0.067, 45.0, 0.006),
            (0.090, 30.0, 0.006),
        ],
    );
}
