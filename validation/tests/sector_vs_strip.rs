//! A hole-free sector equals the axisymmetric strip of the same section (docs/physics.md#sector).
//!
//! Source: with no holes, a uniform flux on the band r₁ ≤ r ≤ r₂ and convection on rims
//! and the free friction face, the 3D problem on the sector is axisymmetric: the cut faces
//! θ = 0, Θ are planes of symmetry (adiabatic), so T(r, θ, z) = T(r, z) solves the same
//! problem as the axisymmetric strip (docs/physics.md#strip, docs/physics.md#sector).
//!
//! What it checks:
//! - the temperature histories at the three default probes at r_e (x = 0, h/2, h) and at
//!   two more radii (r = 47.5 mm, 5 mm inside the band edge, and r = 80 mm, 12.5 mm
//!   outside it) agree within
//!   0.05 K (the issue's tolerance) over the whole history;
//! - the sector's energy balance residual is < 1e-8 and its heat in equals the exact
//!   ∫∫ q dA dt = q₀ (Θ/360°) π (r₂² − r₁²) t_s / 2 to 1e-6 relative (band circles are
//!   mesh curves with mid-side nodes on the arcs, the flux is uniform and linear in time,
//!   so only the arc representation of the Quad8 faces errs, far below 1e-6).
//!
//! Mesh: 60° sector, size 5 mm, 2 layers (2282 Hex20, 13 188 nodes); near the band circles
//! the chord tolerance 2e-5 m makes the sector finer (band segments ≈ 2.6–3.3 mm before the
//! triangle → quad split), so the strip gets 34 radial × 2 axial Quad8 (2.5 mm radially,
//! the same layers). With 17 radial elements (5 mm) the strip itself is off by 0.2 K at
//! 5 mm from the band edge; with 85 (1 mm) it agrees with this sector to 5e-3 K there.
//! Load: the seed VBF unladen case, 191 kg from 40 km/h, r_e = 55 mm, w = 25 mm, h = 12;
//! BDF2, 40 steps to the stop (the same steps and scheme for both).
//! Tolerance: 0.05 K is the issue's. Measured: 5.4e-3 K at r_e (all three depths),
//! 3.2e-2 K at 47.5 mm (mostly the strip's radial error, see above), 2.9e-3 K at 80 mm;
//! residual 1.4e-13; heat in 1.3e-10 relative.

use crate::fixtures::{sector_case, thermal_common};
use cases::thermal::{run_thermal, ThermalResult, ThermalSetup};
use cases::CaseContext;
use std::f64::consts::PI;

/// The five probes at r_e (surface, mid-depth, mid-plane), the inner band edge and
/// outside the band.
const PROBES: &str = r#"
[[probe]]
name = "surface"
r = 0.055
x = 0.0

[[probe]]
name = "mid_depth"
r = 0.055
x = 0.0015

[[probe]]
name = "mid_plane"
r = 0.055
x = 0.003

[[probe]]
name = "band_inner"
r = 0.0475
x = 0.0

[[probe]]
name = "outside_band"
r = 0.080
x = 0.0
"#;

fn sector_text() -> String {
    sector_case(
        "sector-no-holes",
        &thermal_common(40.0, 40),
        Some(""),
        "size = 0.005\nlayers = 2",
        PROBES,
    )
}

fn strip_text() -> String {
    format!(
        "name = \"strip-axisymmetric\"\nmodel = \"strip2d\"\ngeometry = \"axisymmetric\"\n{}\n{PROBES}\n[mesh]\nradial_elements = 34\naxial_elements = 2\n",
        thermal_common(40.0, 40)
    )
}

fn ctx(dir: &tempfile::TempDir, name: &str) -> CaseContext {
    CaseContext {
        file: format!("{name}.toml").into(),
        out_dir: dir.path().join(name),
    }
}

fn run(setup: &ThermalSetup, ctx: &CaseContext) -> ThermalResult {
    run_thermal(ctx, setup).unwrap_or_else(|e| panic!("{}: {e}", setup.inputs.name))
}

#[test]
fn hole_free_sector_equals_axisymmetric_strip() {
    let dir = tempfile::tempdir().unwrap();
    let (c3, c2) = (ctx(&dir, "sector"), ctx(&dir, "strip"));
    let s3 = cases::thermal::setup(&c3, &sector_text()).unwrap_or_else(|e| panic!("{e}"));
    let s2 = cases::thermal::setup(&c2, &strip_text()).unwrap_or_else(|e| panic!("{e}"));
    let (r3, r2) = (run(&s3, &c3), run(&s2, &c2));
    println!(
        "sector: {} nodes, {} bricks; strip: {} nodes, {} quads",
        s3.mesh.num_nodes(),
        s3.mesh.num_cells(),
        s2.mesh.num_nodes(),
        s2.mesh.num_cells()
    );

    let names: Vec<&str> = s3.probes.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(
        names,
        s2.probes
            .iter()
            .map(|p| p.name.as_str())
            .collect::<Vec<_>>()
    );
    assert_eq!(r3.history.len(), r2.history.len());
    let mut worst = vec![0.0f64; names.len()];
    for (a, b) in r3.history.iter().zip(&r2.history) {
        assert!((a[0] - b[0]).abs() < 1e-12, "time grids differ");
        for k in 0..names.len() {
            worst[k] = worst[k].max((a[k + 1] - b[k + 1]).abs());
        }
    }
    let last = r3.history.last().unwrap();
    for (k, n) in names.iter().enumerate() {
        println!(
            "probe {n:>12}: max |T_sector − T_strip| = {:.3e} K (final sector {:.4} K)",
            worst[k],
            last[k + 1]
        );
    }
    println!(
        "peak: sector {:.5} K, strip {:.5} K",
        r3.max_value, r2.max_value
    );
    assert!(
        last[1] - 300.0 > 5.0,
        "the surface must heat up for the comparison to mean something"
    );
    for (k, n) in names.iter().enumerate() {
        assert!(worst[k] < 0.05, "probe {n}: {} K", worst[k]);
    }

    // Energy of the sector.
    let summary3 = serde_json::to_value(cases::thermal::ThermalSummary::new(
        &s3,
        &r3,
        None,
        None,
        Vec::new(),
    ))
    .unwrap();
    let e = &summary3["energy"];
    let load = &summary3["load"];
    let residual = e["balance_residual"].as_f64().unwrap();
    let heat_in = e["heat_in"].as_f64().unwrap();
    let (q0, ts) = (
        load["q0"].as_f64().unwrap(),
        load["stop_time"].as_f64().unwrap(),
    );
    let (r1, rr2) = (s3.inputs.band.r1, s3.inputs.band.r2);
    let exact = q0 * (60.0 / 360.0) * PI * (rr2 * rr2 - r1 * r1) * 0.5 * ts;
    let rel = (heat_in - exact).abs() / exact;
    println!("sector energy: residual {residual:.2e}, heat in {heat_in:.9e} J, exact {exact:.9e} J, rel {rel:.2e}");
    assert!(residual < 1e-8, "balance residual {residual:e}");
    assert!(rel < 1e-6, "heat in {heat_in} vs exact {exact}");
}
