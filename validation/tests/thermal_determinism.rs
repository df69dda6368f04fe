//! Determinism of the thermal path across thread counts.
//!
//! Source: the assembly design of `solver::sparse` (element matrices computed in parallel,
//! scattered sequentially in element order) and `solver::linsolve` (faer with `Par::Seq`),
//! which promise bit-identical results for any rayon pool size.
//!
//! What it checks: two shipped seed cases (cast iron 191 kg r_e 55 mm 60 km/h, planar; and
//! stainless 261 kg r_e 84 mm 40 km/h, axisymmetric; 2 × 57 Quad8, 200 BDF2 steps) run by
//! `cases::run_case` inside rayon pools of 1 and 4 threads. Asserted: `summary.json`
//! identical once the `timing` objects (wall-clock seconds) are removed — compared both as
//! parsed JSON and as the re-serialised bytes — and every other file byte-identical:
//! `history.csv`, `result.pvd`, every `result_NNNN.vtu` and, for the axisymmetric case
//! (stress on), `stress_history.csv`, `stress.pvd` and every `stress_NNNN.vtu`. A third, temporary variant of the planar case on a
//! 400 × 8 mesh (3200 cells, more than one 2048-element assembly batch) with 20 steps
//! covers the batched scatter. Two short sector cases (60° coarse sector, 8 mm bricks, one
//! layer, r_e 110 mm, 261 kg from 60 km/h) cover the sector mesher and the 3D paths: a duty
//! cycle on the nonlinear path (AISI 304 k(T), c(T) tables and radiation, Newton with the
//! LU tangent; 4 brake + 2 cooling steps) and a constant-property run on the linear path
//! with the stress pass (6 steps, stress at the stop), the latter also with multigrid CG for
//! both the thermal steps and the stress solve; the planar strip case also runs with each
//! `solver.linear` (40 steps). Tolerance: none (bit-for-bit).

use std::path::Path;

fn run_in_pool(threads: usize, case: &Path, out: &Path) {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| cases::run_case(case, out))
        .unwrap_or_else(|e| panic!("{}: {e}", case.display()));
}

fn summary_without_timing(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let obj = v.as_object_mut().expect("summary is an object");
    assert!(obj.contains_key("timing"), "summary has a timing object");
    strip_timing(&mut v);
    v
}

/// Remove every `timing` object (wall-clock seconds: top level and e.g. `stress.timing`)
/// and the sector mesher's `mesh.report.mesh_seconds`.
fn strip_timing(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Object(m) => {
            m.remove("timing");
            m.remove("mesh_seconds");
            m.values_mut().for_each(strip_timing);
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(strip_timing),
        _ => {}
    }
}

fn check_case(name: &str, stress: bool) {
    let tmp = tempfile::tempdir().unwrap();
    let case = tmp.path().join(format!("{name}.toml"));
    std::fs::write(&case, cases::batch::seed_text(name)).unwrap();
    check_file(name, &case, stress);
}

/// Returns the summary (without timing) of the 1-thread run.
fn check_file(name: &str, case: &Path, stress: bool) -> serde_json::Value {
    let tmp = tempfile::tempdir().unwrap();
    let (one, four) = (tmp.path().join("one"), tmp.path().join("four"));
    run_in_pool(1, case, &one);
    run_in_pool(4, case, &four);

    let (s1, s4) = (summary_without_timing(&one), summary_without_timing(&four));
    assert_eq!(
        s1, s4,
        "{name}: summary.json differs between 1 and 4 threads"
    );
    assert_eq!(
        serde_json::to_string(&s1).unwrap(),
        serde_json::to_string(&s4).unwrap()
    );
    let mut files: Vec<String> = std::fs::read_dir(&one)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|f| f != "summary.json")
        .collect();
    files.sort();
    assert!(files.iter().any(|f| f == "history.csv"));
    assert!(files.iter().any(|f| f == "result.pvd"));
    for f in ["stress.pvd", "stress_history.csv"] {
        assert_eq!(files.iter().any(|x| x == f), stress, "{name}: {f}");
    }
    let vtus = files.iter().filter(|f| f.ends_with(".vtu")).count();
    for f in &files {
        let (a, b) = (
            std::fs::read(one.join(f)).unwrap(),
            std::fs::read(four.join(f)).unwrap(),
        );
        assert!(a == b, "{name}: {f} differs between 1 and 4 threads");
    }
    println!(
        "{name}: max T {} K, residual {:.2e}; summary (minus timing), history.csv, the .pvd files and {vtus} vtu files identical for 1 and 4 threads",
        s1["max_temperature"]["value"], s1["energy"]["balance_residual"].as_f64().unwrap()
    );
    s1
}

#[test]
fn one_and_four_threads_give_identical_outputs_planar() {
    check_case("strip2d-ci-191kg-r55-60kmph-planar", false);
}

#[test]
fn one_and_four_threads_give_identical_outputs_axisymmetric() {
    check_case("strip2d-ss-261kg-r84-40kmph-axi", true);
}

#[test]
fn one_and_four_threads_give_identical_outputs_over_several_assembly_batches() {
    let text = cases::batch::seed_text("strip2d-ci-191kg-r55-60kmph-planar");
    let fine = text
        .replace("radial_elements = 57", "radial_elements = 400")
        .replace("axial_elements = 2", "axial_elements = 8")
        .replace("steps = 200", "steps = 20");
    assert!(fine.contains("radial_elements = 400") && fine.contains("steps = 20"));
    let tmp = tempfile::tempdir().unwrap();
    let case = tmp.path().join("fine.toml");
    std::fs::write(&case, fine).unwrap();
    check_file("fine 400 x 8", &case, false);
}

/// Every linear-solver path gives the same bits with 1 and 4 threads: the f64 Cholesky
/// ("auto" on this size), the f32-factor CG and Jacobi-PCG, on the planar strip seed.
#[test]
fn one_and_four_threads_give_identical_outputs_for_every_solver() {
    let text = cases::batch::seed_text("strip2d-ci-191kg-r55-60kmph-planar");
    assert!(!text.contains("[solver]"), "{text}");
    let tmp = tempfile::tempdir().unwrap();
    for linear in ["cholesky", "cholesky_f32", "multigrid", "pcg"] {
        let case = tmp.path().join(format!("{linear}.toml"));
        std::fs::write(
            &case,
            format!("{text}\n[solver]\nlinear = \"{linear}\"\n")
                .replace("steps = 200", "steps = 40"),
        )
        .unwrap();
        check_file(linear, &case, false);
    }
}

/// The duty cycle on the nonlinear path: tables, radiation, a brake and a cooling phase.
const SECTOR_DUTY_NONLINEAR: &str = r#"
name = "sector-duty-nonlinear"
model = "sector3d"
initial_temperature = 300.0

[disc]
inner_radius = 0.040
outer_radius = 0.125
half_thickness = 0.003
material = "stainless_steel"

[pad]
effective_radius = 0.110
width = 0.025
material = "pad"

[load]
model = "vehicle"
mass = 261.0
speed_kmph = 60.0
deceleration = "rear_wheel"
rear_load_fraction = 0.7145
k1 = "wheel"
wheel_mass = 12.0
rolling_radius = 0.3
partition = "auto"

[load.cycle]
[[load.cycle.phases]]
kind = "brake"
to_kmph = 0.0
steps = 4

[[load.cycle.phases]]
kind = "cool"
duration = 60.0
steps = 2

[convection]
film_coefficient = 12.0
ambient = 300.0

[[radiation]]
emissivity = 0.6

[time]
output_every = 2

[sector]
angle_deg = 60.0

[mesh]
size = 0.008
hole_size_ratio = 0.5
layers = 1

[compare]
strip = false
"#;

/// The linear path with the stress pass on the same sector.
const SECTOR_LINEAR_STRESS: &str = r#"
name = "sector-linear-stress"
model = "sector3d"
initial_temperature = 300.0

[disc]
inner_radius = 0.040
outer_radius = 0.125
half_thickness = 0.003
material = "cast_iron"

[pad]
effective_radius = 0.110
width = 0.025
material = "pad"

[load]
model = "vehicle"
mass = 261.0
speed_kmph = 60.0
deceleration = "rear_wheel"
rear_load_fraction = 0.7145
k1 = "wheel"
wheel_mass = 12.0
rolling_radius = 0.3
partition = "auto"

[convection]
film_coefficient = 12.0
ambient = 300.0


[time]
steps = 6
output_every = 3

[sector]
angle_deg = 60.0

[mesh]
size = 0.008
hole_size_ratio = 0.5
layers = 1

[compare]
strip = false

[stress]
enabled = true
times = ["stop"]
"#;

fn check_text(name: &str, text: &str, stress: bool) -> serde_json::Value {
    let tmp = tempfile::tempdir().unwrap();
    let case = tmp.path().join(format!("{name}.toml"));
    std::fs::write(&case, text).unwrap();
    check_file(name, &case, stress)
}

/// A sector duty cycle with k(T), c(T) tables and radiation (the Newton path) gives
/// the same bits with 1 and 4 threads, the sector mesh included.
#[test]
fn one_and_four_threads_give_identical_outputs_sector_nonlinear_duty_cycle() {
    let s = check_text("sector-duty-nonlinear", SECTOR_DUTY_NONLINEAR, false);
    assert_eq!(s["thermal_solver"]["path"], "nonlinear", "{s}");
    assert!(
        s["thermal_solver"]["factorizations"].as_u64().unwrap() >= 2,
        "{s}"
    );
}

/// The linear path and the stress pass on a sector: the same bits with 1 and 4 threads.
#[test]
fn one_and_four_threads_give_identical_outputs_sector_linear_with_stress() {
    let s = check_text("sector-linear-stress", SECTOR_LINEAR_STRESS, true);
    assert_eq!(s["thermal_solver"]["path"], "linear", "{s}");
}

/// The same sector with multigrid CG for both the thermal steps and the stress solve
/// (no factor of the fine matrices): the same bits with 1 and 4 threads.
#[test]
fn one_and_four_threads_give_identical_outputs_sector_multigrid_with_stress() {
    // [stress] is the last table of the case
    let text = format!(
        "{SECTOR_LINEAR_STRESS}linear = \"multigrid\"\n\n[solver]\nlinear = \"multigrid\"\n"
    );
    let s = check_text("sector-multigrid-stress", &text, true);
    assert_eq!(s["stress"]["linear_solver"], "pcg-two-level", "{s}");
    assert!(
        s["stress"]["iterations_per_solve"].as_f64().unwrap() > 1.0,
        "{s}"
    );
    assert_eq!(s["linear_choice"]["method"], "pcg-two-level", "{s}");
}
