//! A flux table with steps (two rows at one time): three 1 s heat pulses, the pattern of
//! repeated stops, without ramps.
//!
//! Reference: conservation of energy. An adiabatic slab (film coefficient 0, planar
//! strip, L = 3 mm, cast iron ρc = 7228 · 419) heated on its friction face by q = 1e5
//! W/m² during [0, 1), [2, 3) and [4, 5) s and left to equalise until 10 s ends uniform at
//! T₀ + 3 q₀ · 1 s / (ρc L) ≈ 300 + 33.0 K (its slowest mode decays as e^{−π²αt/L²},
//! e^{−87} after 5 s). With Δt = 0.05 s the steps fall on grid times; the table is
//! left-continuous there, so backward Euler and BDF2 (which sample at the end of each
//! step) admit exactly 20 steps of q₀ per pulse: the scheme's heat equals the exact
//! integral to round-off.
//!
//! Asserted, for backward Euler and BDF2: scheme heat in = 3 q₀ w (w = 0.085 m of
//! face per metre of depth) to 1e-12 relative; the exact integral of the table
//! (`heat_in_exact`) the same; the balance residual < 1e-10; every probe's final
//! temperature within 1e-6 K of the uniform value — for BDF2 the uniform value of its
//! stored-energy functional: at rest (Tⁿ = Tⁿ⁻¹) the functional is E_N − E₀ − ½(E₁ − E₀),
//! so the physical heat content exceeds the heat in by half the first (backward-Euler)
//! step's heat, ½ q₀ Δt w (0.28 K here; the O(Δt) start error of BDF2 with a flux on at
//! t = 0, docs/physics.md#time-integration). Bad input: three rows at one time and a
//! decreasing time are errors naming the row.

use cases::thermal::{run_thermal, setup, ThermalSummary};
use cases::{CaseContext, CaseError};
use std::path::PathBuf;

fn ctx() -> CaseContext {
    CaseContext {
        file: PathBuf::from("pulses.toml"),
        out_dir: PathBuf::from("unused"),
    }
}

const PULSES: &str = "[[0.0, 1e5], [1.0, 1e5], [1.0, 0.0], [2.0, 0.0], [2.0, 1e5], [3.0, 1e5], [3.0, 0.0], [4.0, 0.0], [4.0, 1e5], [5.0, 1e5], [5.0, 0.0], [10.0, 0.0]]";

fn case(table: &str, scheme: &str) -> String {
    format!(
        r#"
name = "pulses"
model = "strip2d"
geometry = "planar"
initial_temperature = 300.0

[disc]
inner_radius = 0.040
outer_radius = 0.125
half_thickness = 0.003
material = "cast_iron"

[pad]
inner_radius = 0.040
outer_radius = 0.125

[load]
model = "flux"
table = {table}

[convection]
film_coefficient = 0.0

[time]
end = 10.0
steps = 200
output_every = 200
{scheme}

[mesh]
radial_elements = 2
axial_elements = 4

[[probe]]
name = "surface"
r = 0.08
x = 0.0

[[probe]]
name = "mid_plane"
r = 0.1
x = 0.003
"#
    )
}

#[test]
fn three_pulses_by_steps_conserve_energy() {
    let q_total = 3.0 * 1e5 * 0.085;
    let uniform = 300.0 + 3.0 * 1e5 / (7228.0 * 419.0 * 0.003);
    let start = 0.5 * 1e5 * 0.05 / (7228.0 * 419.0 * 0.003);
    for (scheme, offset) in [
        ("scheme = \"theta\"\ntheta = 1.0", 0.0),
        ("scheme = \"bdf2\"", start),
    ] {
        let uniform = uniform + offset;
        let s = setup(&ctx(), &case(PULSES, scheme)).unwrap();
        let r = run_thermal(&ctx(), &s).unwrap();
        let j = serde_json::to_value(ThermalSummary::new(&s, &r, None, None, Vec::new())).unwrap();
        let e = &j["energy"];
        let scheme_in = e["scheme_ledger"]["heat_in"].as_f64().unwrap();
        let exact = e["heat_in_exact"].as_f64().unwrap();
        let last = r.history.last().unwrap();
        println!(
            "{scheme:?}: scheme heat {scheme_in}, exact {exact}, expected {q_total}, final {:?} vs {uniform}, balance {}",
            &last[1..],
            e["balance_residual"]
        );
        assert!((scheme_in - q_total).abs() < 1e-12 * q_total, "{scheme_in}");
        assert!((exact - q_total).abs() < 1e-12 * q_total, "{exact}");
        for v in &last[1..] {
            assert!((v - uniform).abs() < 1e-6, "{v} vs {uniform}");
        }
        assert!(e["balance_residual"].as_f64().unwrap() < 1e-10);
    }
}

#[test]
fn bad_step_tables_name_the_row() {
    let key = |table: &str| match setup(&ctx(), &case(table, "")) {
        Err(CaseError::Input { key, reason, .. }) => (key, reason),
        Err(other) => panic!("expected an input error, got {other}"),
        Ok(_) => panic!("expected an input error"),
    };
    let (k, why) = key("[[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [1.0, 2.0], [2.0, 0.0]]");
    assert_eq!(k, "load.table[3]", "{why}");
    assert!(why.contains("at most two rows"), "{why}");
    let (k, why) = key("[[0.0, 1.0], [1.0, 1.0], [0.5, 0.0]]");
    assert_eq!(k, "load.table[2]", "{why}");
}
