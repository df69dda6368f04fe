//! The seed's average-rise check as reported in `summary.json` (`seed_check.delta_t_avg_seed`)
//! against the validation crate's own implementation of the formula
//! ΔT_avg = KE_avg/(m_d c_d), KE_avg = ½(½ K1 m V₁²), m_d = ρ_d A_p L
//! (`validation::analytic::seed_average_rise`, written independently of `cases`).
//!
//! Case: cast iron, 191 kg at 60 km/h, pad band r_e = 55 mm, w = 25 mm (A_p = 2π r_e w),
//! the default check constants K1 = 1.1 and L = 6 mm; a coarse strip (the check does not
//! depend on the mesh). Tolerance 1e-12 relative: the two are the same closed form.

use cases::thermal::{run_thermal, setup, ThermalSummary};
use cases::CaseContext;
use validation::analytic::{seed_average_rise, SEED_DISC_THICKNESS};

#[test]
fn summary_seed_check_matches_the_independent_formula() {
    let text = format!(
        "name = \"seed-check\"\nmodel = \"strip2d\"\n{}\n[mesh]\nradial_elements = 8\naxial_elements = 1\n",
        crate::fixtures::thermal_common(60.0, 4)
    );
    let ctx = CaseContext {
        file: "seed-check.toml".into(),
        out_dir: "unused".into(),
    };
    let s = setup(&ctx, &text).unwrap_or_else(|e| panic!("{e}"));
    let r = run_thermal(&ctx, &s).unwrap_or_else(|e| panic!("{e}"));
    let reported = ThermalSummary::new(&s, &r, None, None, Vec::new())
        .seed_check
        .delta_t_avg_seed
        .expect("vehicle load has a seed check");
    let area = 2.0 * std::f64::consts::PI * 0.055 * 0.025;
    let expected = seed_average_rise(
        1.1,
        191.0,
        60.0 / 3.6,
        7228.0,
        419.0,
        area,
        SEED_DISC_THICKNESS,
    );
    let rel = (reported - expected).abs() / expected;
    println!("seed ΔT_avg: summary {reported:.12} K, independent {expected:.12} K, rel {rel:.1e}");
    assert!(rel < 1e-12, "{reported} vs {expected}");
}
