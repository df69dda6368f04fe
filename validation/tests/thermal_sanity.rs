//! Doubtful thermal results are reported (`cases::thermal::sanity`): the three defects
//! found by fuzzing the strip seed `strip2d-ci-191kg-r110-40kmph-axi` — a disc 1e-9 m
//! thin (negative absolute temperatures, once a silent exit 0), one time step or an end
//! time of 1e7 s (no heat enters, T stays 300 K), 500 km/h (a peak far above any disc
//! material's service range) — and that the shipped seeds give no warning at all.

use cases::thermal::sanity::{check, Warning};
use cases::thermal::{run_thermal, setup};
use cases::{CaseContext, CaseError};
use std::path::{Path, PathBuf};

const SEED: &str = "strip2d/strip2d-ci-191kg-r110-40kmph-axi.toml";

fn ctx(file: &Path) -> CaseContext {
    CaseContext {
        file: file.to_path_buf(),
        out_dir: "unused".into(),
    }
}

/// The seed text with the line starting `prefix` replaced by `line`.
fn seed_with(prefix: &str, line: &str) -> String {
    let text = cases::batch::seed_text(SEED);
    let mut found = false;
    let out: Vec<String> = text
        .lines()
        .map(|l| match l.starts_with(prefix) {
            true => {
                found = true;
                line.to_string()
            }
            false => l.to_string(),
        })
        .collect();
    assert!(found, "seed has no line `{prefix}…`");
    out.join("\n")
}

/// Run a case text: the raw result's (min, max) temperature and the checks' verdict.
fn run(file: &Path, text: &str) -> ((f64, f64), Result<Vec<Warning>, CaseError>) {
    let c = ctx(file);
    let s = setup(&c, text).unwrap_or_else(|e| panic!("{e}"));
    let r = run_thermal(&c, &s).unwrap_or_else(|e| panic!("{e}"));
    ((r.min_value, r.max_value), check(&c, &s, &r))
}

fn kinds(w: &[Warning]) -> Vec<&'static str> {
    w.iter().map(|w| w.kind).collect()
}

#[test]
fn thermal_sanity_thin_disc_is_an_error() {
    let text = seed_with("half_thickness =", "half_thickness = 1e-9");
    let ((min, _), verdict) = run(Path::new("thin.toml"), &text);
    // the run itself completes with a negative absolute temperature (the old silent exit 0)
    assert!(min < 0.0, "min {min}");
    match verdict {
        Err(CaseError::Analysis { reason, .. }) => {
            assert!(reason.contains("below 0 K"), "{reason}");
            assert!(reason.contains("time.steps"), "{reason}");
            assert!(reason.contains("disc.half_thickness"), "{reason}");
        }
        other => panic!("expected an analysis error, got {other:?}"),
    }
}

#[test]
fn thermal_sanity_one_step_warns_no_heat() {
    let text = seed_with("steps =", "steps = 1");
    let ((_, max), verdict) = run(Path::new("one.toml"), &text);
    assert!((max - 300.0).abs() < 1e-6, "no heat entered: max {max}");
    let w = verdict.expect("warnings, not an error");
    assert!(kinds(&w).contains(&"no_heat_in"), "{w:?}");
    let m = &w.iter().find(|w| w.kind == "no_heat_in").unwrap().message;
    assert!(m.contains("time.steps") && m.contains("time.end"), "{m}");
}

#[test]
fn thermal_sanity_long_end_warns_no_heat_and_time_step() {
    let text = seed_with("end =", "end = 1e7");
    let ((_, max), verdict) = run(Path::new("long.toml"), &text);
    assert!((max - 300.0).abs() < 1e-6, "no heat entered: max {max}");
    let w = verdict.expect("warnings, not an error");
    assert!(kinds(&w).contains(&"no_heat_in"), "{w:?}");
    assert!(kinds(&w).contains(&"time_step"), "{w:?}");
    let m = &w.iter().find(|w| w.kind == "time_step").unwrap().message;
    assert!(m.contains("time.steps"), "{m}");
}

#[test]
fn thermal_sanity_500_kmph_exceeds_the_service_temperature() {
    let text = seed_with("speed_kmph =", "speed_kmph = 500.0");
    let ((_, max), verdict) = run(Path::new("fast.toml"), &text);
    assert!(max > 973.0, "max {max}");
    let w = verdict.expect("warnings, not an error");
    assert_eq!(kinds(&w), ["max_service_temperature"], "{w:?}");
    assert!(w[0].message.contains("973 K"), "{}", w[0].message);
    assert!(
        w[0].message.contains(&format!("{max:.1} K")),
        "{}",
        w[0].message
    );
}

#[test]
fn thermal_sanity_inline_material_limit() {
    let text = seed_with(
        "material = \"cast_iron\"",
        "material = { base = \"cast_iron\", max_service_temperature = 301.0 }",
    );
    let (_, verdict) = run(Path::new("inline.toml"), &text);
    let w = verdict.expect("warnings, not an error");
    assert_eq!(kinds(&w), ["max_service_temperature"], "{w:?}");
    assert!(w[0].message.contains("301 K"), "{}", w[0].message);
}

/// The seed cases under `cases/seeds/<dir>` (study cases expanded): a label and the text.
fn seeds(dir: &str) -> Vec<(PathBuf, String)> {
    cases::batch::collect_all(&[cases::batch::seed_dir().join(dir)])
        .expect("seed directory")
        .into_iter()
        .map(|c| (PathBuf::from(c.label()), c.text().expect("seed case")))
        .collect()
}

/// Every strip seed, and the first sector seed (the batch of all 72 is checked by
/// `brakefe batch`; the sectors are slow in a test build).
#[test]
fn thermal_sanity_seeds_give_no_warnings() {
    let mut files = seeds("strip2d");
    assert_eq!(files.len(), 48);
    files.extend(seeds("sector3d").into_iter().take(1));
    for (f, text) in files {
        let (_, verdict) = run(&f, &text);
        let w = verdict.unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        assert!(w.is_empty(), "{}: {w:?}", f.display());
    }
}

/// The first axial element L_e of a graded strip: 3 elements, grading 4 (q = 2, sizes
/// 1 : 2 : 4), so L_e = L/7.
#[test]
fn thermal_sanity_first_axial_element_of_a_graded_strip() {
    let text = seed_with(
        "axial_elements =",
        "axial_elements = 3\naxial_grading = 4.0",
    );
    let s = setup(&ctx(Path::new("graded.toml")), &text).unwrap_or_else(|e| panic!("{e}"));
    let l_e = cases::thermal::sanity::first_axial_element(&s);
    assert!((l_e - 0.003 / 7.0).abs() < 1e-15, "{l_e}");
}
