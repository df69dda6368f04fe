//! Mesh convergence of the vented default sector: the peak temperature
//! converges; the test reports the observed order and the extrapolated value.
//!
//! Source: Richardson extrapolation (Roache, *Verification and Validation in Computational
//! Science and Engineering*, §5.4) of a quantity computed on three meshes refined by a
//! constant ratio ρ: with differences e₁₂ = T₁ − T₂, e₂₃ = T₂ − T₃,
//!
//!     p = ln(e₁₂ / e₂₃) / ln ρ,    T_∞ ≈ T₃ + (T₃ − T₂) / (ρᵖ − 1).
//!
//! Refinement: every length of the mesh scales with 1/ρ, ρ = 2: `size`, the hole-wall size
//! (`hole_size_ratio` kept, so `size · ratio` halves too), the brick layers through the
//! half thickness (doubled), and the chord tolerance τ (÷ ρ², so that the arc segment
//! length, ∝ √(Rτ), halves like the elements: with τ fixed the holes are not refined,
//! the segments there being set by τ, not by the size field).
//!
//! Time: the same 20 BDF2 steps to the stop on every level (fixed Δt), so the differences
//! are spatial only.
//! Case: the default sector of docs/physics.md#sector (60°, four Ø 6 mm holes), cast iron, VBF unladen 191 kg
//! from 60 km/h, r_e = 55 mm (the hole at 60 mm lies in the band).
//!
//! What it measures: the peak nodal temperature over the run (at the friction face,
//! ≈ 4.5 mm on the axis side of the hole at 60 mm, t ≈ 4.4 s) and the surface probe at r_e.
//! Both are nearly converged on every level: through-thickness the field is smooth (the
//! diffusion length √(α t_s) ≈ 9 mm exceeds the 3 mm half thickness) and in the plane the
//! band interior is almost 1D, so the differences are mK on a 130 K rise and, with
//! unstructured meshes that change topology between levels, they need not have one sign.
//! Measured (dev = release numbers):
//!
//! | size, layers | bricks | nodes   | peak (K)   | surface at r_e, t_end (K) |
//! |--------------|--------|---------|------------|---------------------------|
//! | 16 mm, 1     | 740    | 5 491   | 429.271162 | 422.24169                 |
//! | 8 mm, 1      | 1 154  | 8 569   | 429.268271 | 422.23411                 |
//! | 8 mm, 2      | 2 308  | 13 479  | 429.268379 | 422.23413                 |
//! | 4 mm, 2      | 6 434  | 36 916  | 429.275050 | 422.23800                 |
//! | 4 mm, 4      | 12 868 | 63 798  | 429.275065 | 422.23801                 |
//! | 2 mm, 4      | 33 164 | 162 640 | 429.273612 | 422.23940                 |
//!
//! - cheap (always on; 16/1, 8/2, 4/4: ρ = 2 in every direction; ≈ 6 s dev profile): the
//!   differences do NOT shrink at this coarse end (+2.8e-3, −6.7e-3 K), so it asserts
//!   convergence in the weaker sense that every level is within 0.01 K of the finest and
//!   prints the (undefined) order;
//! - full (`#[ignore]`, 8/1, 4/2, 2/4; ≈ 22 s in release, run it with `cargo test --release
//!   -p validation --test main sector_convergence -- --ignored`): the differences shrink,
//!   |T₂ − T₃| < |T₁ − T₂| (−6.8e-3, +1.4e-3 K: oscillatory, observed order from the
//!   magnitudes p ≈ 2.2, T∞ ≈ 429.2732 K); the surface probe converges monotonically
//!   (−3.9e-3, −1.4e-3 K, p ≈ 1.5, T∞ ≈ 422.2402 K).

use crate::fixtures::{sector_case, thermal_common, SURFACE_PROBE};
use cases::thermal::run_thermal;
use cases::CaseContext;

/// (size m, chord tolerance m, layers)
type Level = (f64, f64, usize);

fn case_text(name: &str, (size, chord, layers): Level) -> String {
    let mesh = format!(
        "size = {size:?}\nhole_size_ratio = 0.25\nchord_tolerance = {chord:?}\nlayers = {layers}"
    );
    sector_case(name, &thermal_common(60.0, 20), None, &mesh, SURFACE_PROBE)
}

struct Run {
    peak: f64,
    /// surface probe at r_e at the end
    surface: f64,
    nodes: usize,
    bricks: usize,
    seconds: f64,
}

fn run(level: Level) -> Run {
    let clock = std::time::Instant::now();
    let dir = tempfile::tempdir().unwrap();
    let name = format!("sector-conv-{}mm", level.0 * 1e3);
    let ctx = CaseContext {
        file: format!("{name}.toml").into(),
        out_dir: dir.path().join(&name),
    };
    let s = cases::thermal::setup(&ctx, &case_text(&name, level)).unwrap_or_else(|e| panic!("{e}"));
    let r = run_thermal(&ctx, &s).unwrap_or_else(|e| panic!("{e}"));
    let summary = serde_json::to_value(cases::thermal::ThermalSummary::new(
        &s,
        &r,
        None,
        None,
        Vec::new(),
    ))
    .unwrap();
    println!("{name}: peak at {}", summary["max_temperature"]["location"]);
    let residual = summary["energy"]["balance_residual"].as_f64().unwrap();
    assert!(residual < 1e-8, "{name}: residual {residual:e}");
    Run {
        peak: r.max_value,
        surface: r.history.last().unwrap()[1],
        nodes: s.mesh.num_nodes(),
        bricks: s.mesh.num_cells(),
        seconds: clock.elapsed().as_secs_f64(),
    }
}

/// Observed order (from the magnitudes of the differences) and the Richardson value.
fn richardson(rho: f64, t: [f64; 3]) -> (f64, f64, f64, f64) {
    let (e12, e23) = (t[0] - t[1], t[1] - t[2]);
    let p = (e12 / e23).abs().ln() / rho.ln();
    (e12, e23, p, t[2] + (t[2] - t[1]) / (rho.powf(p) - 1.0))
}

fn study(label: &str, levels: [Level; 3]) -> [Run; 3] {
    let rho = levels[0].0 / levels[1].0;
    let runs = levels.map(run);
    for (l, r) in levels.iter().zip(&runs) {
        println!(
            "{label}: size {:.1} mm, τ {:.1e} m, {} layers: {} bricks, {} nodes, peak {:.6} K, \
             surface at r_e {:.5} K ({:.1} s)",
            l.0 * 1e3,
            l.1,
            l.2,
            r.bricks,
            r.nodes,
            r.peak,
            r.surface,
            r.seconds
        );
    }
    for (what, t) in [
        ("peak", runs.each_ref().map(|r| r.peak)),
        ("surface at r_e", runs.each_ref().map(|r| r.surface)),
    ] {
        let (e12, e23, p, tinf) = richardson(rho, t);
        println!(
            "{label}, {what}: T1 − T2 = {e12:.4e} K, T2 − T3 = {e23:.4e} K ({}), observed \
             order p = {p:.3}, Richardson T∞ = {tinf:.5} K",
            if e12 * e23 > 0.0 {
                "monotone"
            } else {
                "oscillatory"
            }
        );
    }
    runs
}

#[test]
fn peak_temperature_converges_cheap() {
    let runs = study(
        "cheap",
        [(0.016, 3.2e-4, 1), (0.008, 8e-5, 2), (0.004, 2e-5, 4)],
    );
    for r in &runs {
        assert!(
            (r.peak - runs[2].peak).abs() < 0.01,
            "{} vs {}",
            r.peak,
            runs[2].peak
        );
        assert!((r.surface - runs[2].surface).abs() < 0.01);
    }
}

#[test]
#[ignore = "≈ 22 s in release, minutes in the dev profile"]
fn peak_temperature_converges_full() {
    let runs = study(
        "full",
        [(0.008, 8e-5, 1), (0.004, 2e-5, 2), (0.002, 5e-6, 4)],
    );
    let peak = runs.each_ref().map(|r| r.peak);
    let (e12, e23, p, _) = richardson(2.0, peak);
    assert!(
        e23.abs() < e12.abs(),
        "peak differences grow: {e12:e}, {e23:e}"
    );
    assert!(p > 1.0, "observed order {p}");
    let surface = runs.each_ref().map(|r| r.surface);
    let (e12, e23, p, _) = richardson(2.0, surface);
    assert!(
        e12 * e23 > 0.0 && e23.abs() < e12.abs(),
        "surface: {e12:e}, {e23:e}"
    );
    assert!(p > 1.0, "surface observed order {p}");
}
