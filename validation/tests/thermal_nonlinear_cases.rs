//! Thermal cases on the nonlinear path: `[[radiation]]` and temperature tables in the
//! disc material, through the whole case pipeline (schema → resolve → model → analysis
//! → summary).
//!
//! - **Radiation cooling of a plate** (lumped closed form t(T), see
//!   `validation::analytic::nonlinear::radiation_cooling_time`): a strip2d case, planar,
//!   3 mm half thickness, initial 900 K, radiating from the whole friction face (ε = 0.8,
//!   surroundings 300 K), every other face adiabatic (film coefficient 0, mid-plane
//!   symmetric), and a negligible flux (1 W/m² for 1 ms: 1e-3 J/m² against the 7e6 J/m²
//!   released). An artificial k = 1e4 W/(m K) keeps the plate isothermal (Biot number
//!   4εσT³L/k ≈ 4e-5, internal drop ≈ 4e-3 K). BDF2, 600 steps over 300 s. Asserted:
//!   |T_probe − T_lumped| < 0.05 K at every step (time scale ρcL/(4εσT³) ≈ 68 s), the
//!   ledger closed (balance residual < 1e-9), radiation_out = −stored to the
//!   time-discretisation residual (< 1e-4), and `thermal_solver.path` = "nonlinear".
//! - **Temperature tables**: the library `stainless_steel_304` heated by a linearly
//!   decaying flux (5e5 W/m², 2 s) runs on the nonlinear path with its ledger closed
//!   (< 1e-9) and the trapezoidal heat in equal to the exact integral (1e-9: the flux is
//!   linear in time); the seed's constant `cast_iron` stays on the linear path and its
//!   summary has no radiation or table keys.
//! - **Bad input**: emissivity outside (0, 1], unknown radiation set, θ ≠ 1 with the
//!   nonlinear path, a conductivity table not increasing in T, a zero value in a table:
//!   each an input error naming its dotted key.

use cases::thermal::{run_thermal, setup, ThermalSummary};
use cases::{CaseContext, CaseError};
use std::path::PathBuf;
use validation::analytic::nonlinear::radiation_cooling_time;

fn ctx() -> CaseContext {
    CaseContext {
        file: PathBuf::from("nonlinear.toml"),
        out_dir: PathBuf::from("unused"),
    }
}

const RHO_C: f64 = 7228.0 * 419.0;

fn plate(material: &str, radiation: &str, time: &str) -> String {
    plate_with(
        material,
        radiation,
        time,
        "peak_flux = 1.0\nduration = 0.001",
    )
}

fn plate_with(material: &str, radiation: &str, time: &str, flux: &str) -> String {
    format!(
        r#"
name = "radiating-plate"
model = "strip2d"
geometry = "planar"
initial_temperature = 900.0

[disc]
inner_radius = 0.040
outer_radius = 0.125
half_thickness = 0.003
material = {material}

[pad]
inner_radius = 0.040
outer_radius = 0.125

[load]
model = "flux"
{flux}

[convection]
film_coefficient = 0.0

{radiation}

[time]
{time}

[mesh]
radial_elements = 2
axial_elements = 2

[[probe]]
name = "mid"
r = 0.08
x = 0.003
"#
    )
}

const CONDUCTIVE: &str = "{ density = 7228.0, specific_heat = 419.0, conductivity = 1e4 }";
const RADIATION: &str = r#"
[[radiation]]
emissivity = 0.8
surroundings = 300.0
sets = ["friction_face"]
"#;

fn summary(text: &str) -> (serde_json::Value, Vec<Vec<f64>>) {
    let s = setup(&ctx(), text).unwrap();
    let r = run_thermal(&ctx(), &s).unwrap();
    let j = serde_json::to_value(ThermalSummary::new(&s, &r, None, None, Vec::new())).unwrap();
    (j, r.history)
}

#[test]
fn radiation_cooling_plate_case() {
    let text = plate(
        CONDUCTIVE,
        RADIATION,
        "end = 300.0\nsteps = 600\noutput_every = 600",
    );
    let (j, history) = summary(&text);
    let l = 0.003;
    let mut max_err: f64 = 0.0;
    for row in &history {
        let (mut lo, mut hi) = (300.0 + 1e-9, 900.0);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            let t = radiation_cooling_time(
                RHO_C * l,
                1.0,
                0.8,
                solver::nonlinear::STEFAN_BOLTZMANN,
                300.0,
                900.0,
                mid,
            );
            if t > row[0] {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        max_err = max_err.max((row[1] - 0.5 * (lo + hi)).abs());
    }
    let e = &j["energy"];
    println!(
        "plate: max |T − T_lumped| = {max_err:.4} K, balance {}, time residual {}, radiated {} J, stored {} J, path {}",
        e["balance_residual"], e["time_discretisation_residual"], e["radiation_out"], e["stored"], j["thermal_solver"]
    );
    assert!(max_err < 0.05, "{max_err}");
    assert_eq!(j["thermal_solver"]["path"], "nonlinear");
    assert!(e["balance_residual"].as_f64().unwrap() < 1e-9);
    let (rad, stored) = (
        e["radiation_out"].as_f64().unwrap(),
        e["stored"].as_f64().unwrap(),
    );
    assert!((rad + stored).abs() < 1e-4 * rad, "{rad} {stored}");
    assert!(e["time_discretisation_residual"].as_f64().unwrap() < 1e-4);
}

#[test]
fn temperature_tables_take_the_nonlinear_path() {
    let time = "end = 2.0\nsteps = 40\noutput_every = 40";
    let flux = "peak_flux = 5e5\nduration = 2.0";
    let (j, _) = summary(&plate_with("\"stainless_steel_304\"", "", time, flux));
    println!("stainless 304: {} {}", j["thermal_solver"], j["energy"]);
    assert_eq!(j["thermal_solver"]["path"], "nonlinear");
    let e = &j["energy"];
    assert!(e["balance_residual"].as_f64().unwrap() < 1e-9);
    // the flux falls linearly to 0 at 2 s: the trapezoidal heat is exact
    let (q, q_exact) = (
        e["heat_in"].as_f64().unwrap(),
        e["heat_in_exact"].as_f64().unwrap(),
    );
    assert!((q - q_exact).abs() < 1e-9 * q_exact, "{q} {q_exact}");
    assert!(j["thermal_solver"]["newton_iterations"].as_u64().unwrap() >= 40);
    assert!(j["materials"]["disc"]["tables"]["conductivity"].is_array());
    let (j, _) = summary(&plate("\"cast_iron\"", "", time));
    assert_eq!(j["thermal_solver"]["path"], "linear");
    assert!(j["energy"].get("radiation_out").is_none());
    assert!(j["materials"]["disc"].get("tables").is_none());
}

fn key_of(text: &str) -> (String, String) {
    match setup(&ctx(), text) {
        Err(CaseError::Input { key, reason, .. }) => (key, reason),
        Err(other) => panic!("expected an input error, got {other}"),
        Ok(_) => panic!("expected an input error, got Ok"),
    }
}

#[test]
fn bad_nonlinear_input_names_the_key() {
    let time = "end = 2.0\nsteps = 4";
    for eps in ["0.0", "1.5", "-0.2"] {
        let rad = format!("[[radiation]]\nemissivity = {eps}\n");
        let (k, why) = key_of(&plate(CONDUCTIVE, &rad, time));
        assert_eq!(k, "radiation[0].emissivity", "{why}");
    }
    let rad = "[[radiation]]\nemissivity = 0.5\nsets = [\"rim\"]\n";
    assert_eq!(
        key_of(&plate(CONDUCTIVE, rad, time)).0,
        "radiation[0].sets[0]"
    );
    let rad = "[[radiation]]\nemissivity = 0.5\nsurroundings = 0.0\n";
    assert_eq!(
        key_of(&plate(CONDUCTIVE, rad, time)).0,
        "radiation[0].surroundings"
    );
    let rad = "[[radiation]]\nemissivity = 0.5\ncolour = 3\n";
    assert!(key_of(&plate(CONDUCTIVE, rad, time))
        .0
        .starts_with("radiation"));
    let theta = "end = 2.0\nsteps = 4\nscheme = \"theta\"\ntheta = 0.5";
    assert_eq!(key_of(&plate(CONDUCTIVE, RADIATION, theta)).0, "time.theta");
    let table =
        "{ base = \"cast_iron\", tables = { conductivity = [[300.0, 48.0], [200.0, 40.0]] } }";
    let (k, why) = key_of(&plate(table, "", time));
    assert_eq!(k, "disc.material.tables.conductivity[1]", "{why}");
    let table = "{ base = \"cast_iron\", tables = { specific_heat = [[300.0, 0.0]] } }";
    assert_eq!(
        key_of(&plate(table, "", time)).0,
        "disc.material.tables.specific_heat[0]"
    );
    let table = "{ base = \"cast_iron\", tables = { viscosity = [[300.0, 1.0]] } }";
    assert!(key_of(&plate(table, "", time))
        .0
        .starts_with("disc.material"));
}

/// Speed-dependent convection h(V) = h₀ + c·Vⁿ during a stop, still air after: a lumped
/// plate (k = 1e6 W/(m K), Biot ≈ 1e-6 at the largest h, internal drop ≈ 5e-5 K) with no
/// heat input (partition 0) cooling from 400 K to 300 K through its friction face only.
/// n = 2 (h from 288 to 10 W/(m² K)) keeps h(t) continuously differentiable at the stop,
/// so BDF2 keeps its order (with n < 1, h' is singular at the stop, which lowers the
/// observed order of any fixed-step scheme). Closed form (the
/// cooling exponential with a time-varying h): T − T∞ = (T₀ − T∞) exp(−∫₀ᵗ h dt/(ρcL)),
/// ∫₀ᵗ Vⁿ dt = (V₁ⁿ⁺¹ − V(t)ⁿ⁺¹)/(a(n + 1)) for V = V₁ − a t. BDF2 with Δt = 0.1 and
/// 0.05 s over 20 s (stop at 3.33 s, between grid times). Asserted: max error < 0.01 K
/// at Δt = 0.05 s (0.01 % of the 100 K difference; measured 3.5e-3 K) and an observed
/// order ≥ 1.8 (measured 1.94). Bad input: a speed law without the vehicle load's speed
/// history, an exponent outside [0, 3]: errors naming the key.
#[test]
fn speed_dependent_convection_cooling() {
    let (h0, c, n, v1, a, l) = (10.0, 1.0, 2.0, 60.0 / 3.6, 5.0, 0.003);
    let exact = |t: f64| {
        let ts = v1 / a;
        let v = (v1 - a * t.min(ts)).max(0.0);
        let int_h = h0 * t + c * (v1.powf(n + 1.0) - v.powf(n + 1.0)) / (a * (n + 1.0));
        300.0 + 100.0 * (-int_h / (RHO_C * l)).exp()
    };
    let mut errs = Vec::new();
    for steps in [200, 400] {
        let text = format!(
            r#"
name = "speed-convection"
model = "strip2d"
geometry = "planar"
initial_temperature = 400.0

[disc]
inner_radius = 0.040
outer_radius = 0.125
half_thickness = {l}
material = {{ density = 7228.0, specific_heat = 419.0, conductivity = 1e6 }}

[pad]
inner_radius = 0.040
outer_radius = 0.125

[load]
model = "vehicle"
mass = 261.0
speed_kmph = 60.0
deceleration = {a}
partition = 0.0

[convection]
film_coefficient = {h0}
ambient = 300.0
sets = ["friction_face"]
speed_law = {{ coefficient = {c}, exponent = {n} }}

[time]
end = 20.0
steps = {steps}
output_every = {steps}

[mesh]
radial_elements = 2
axial_elements = 2

[[probe]]
name = "mid"
r = 0.08
x = {l}
"#
        );
        let (j, history) = summary(&text);
        assert_eq!(j["thermal_solver"]["path"], "nonlinear");
        assert_eq!(j["convection"]["speed_law"]["exponent"], n);
        println!(
            "balance {} {}",
            j["energy"]["balance_residual"], j["thermal_solver"]
        );
        // the artificial k = 1e6 makes the attainable residual ε|K||T| about 1e-11 of the
        // flows per step; modified Newton stops there (full Newton overshoots below it),
        // so the ledger closes to 1e-8 (the sanity threshold) here, not to 1e-14
        assert!(j["energy"]["balance_residual"].as_f64().unwrap() < 1e-8);
        let err = history
            .iter()
            .map(|r| (r[1] - exact(r[0])).abs())
            .fold(0.0, f64::max);
        println!(
            "speed law, {steps} steps: max error {err:.3e} K, final {:?} vs {}",
            history.last().unwrap(),
            exact(20.0)
        );
        errs.push(err);
    }
    let order = (errs[0] / errs[1]).log2();
    println!("speed law order {order:.2}");
    assert!(errs[1] < 0.01, "{errs:?}");
    assert!(order >= 1.8, "{order} from {errs:?}");
    // bad input: a speed law without a vehicle speed history
    let flux = plate_with(
        CONDUCTIVE,
        "",
        "end = 2.0\nsteps = 4",
        "peak_flux = 1e5\nduration = 1.0",
    );
    let flux = flux.replace(
        "[convection]\nfilm_coefficient = 0.0",
        "[convection]\nfilm_coefficient = 0.0\nspeed_law = { coefficient = 5.0, exponent = 0.8 }",
    );
    assert_eq!(key_of(&flux).0, "convection.speed_law");
    let bad = flux.replace("exponent = 0.8", "exponent = 7.0");
    assert_eq!(key_of(&bad).0, "convection.speed_law.exponent");
}
