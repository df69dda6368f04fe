//! The lab manual's half-car demo (Exp. 6; docs/physics.md#dynamics), shipped as
//! `cases/seeds/dynamics/halfcar_matlab_demo.toml`, against an independent integration.
//!
//! Reference: the demo's equations written out here directly (not through the solver):
//!
//! ```text
//! F_f = 2k_f (L_f θ − z + h) + 2c_f (L_f θ̇ − ż)      F_r = −2k_r (L_r θ + z − h) − 2c_r (L_r θ̇ + ż)
//! m z̈ = F_f + F_r − m g                               I θ̈ = −L_f F_f + L_r F_r + M_y
//! ```
//!
//! (h road height under both axles through the springs; θ > 0 lowers the front), classical
//! RK4 at Δt = 1e-5 s (100× smaller than the case's 1e-3 s; RK4's error there is ~1e-14).
//! Checks: the case's Newmark history of z and θ matches RK4 to 1e-5 of the peak motion at
//! Δt = 1e-3 (measured 4.5e-6 / 3.5e-6), and the observed order over Δt = 1e-3, 5e-4,
//! 2.5e-4 is 2 ± 0.05 (stepped inputs included: see the restart in
//! `dynamics::newmark`); the mode frequencies equal
//! the analytic 2×2 roots to 1e-12.

use cases::dynamics::bounce_pitch::{analyse_bp, build_bp_model, parse_bounce_pitch, BpResults};
use validation::dynamics_ref::{ctx, observed_order, rk4, two_dof_omega2};

const M: f64 = 1200.0;
const I: f64 = 2100.0;
const LF: f64 = 0.9;
const LR: f64 = 1.2;
const KF: f64 = 28000.0;
const KR: f64 = 21000.0;
const CF: f64 = 2500.0;
const CR: f64 = 2000.0;
const G: f64 = 9.81;

fn seed_text() -> String {
    let p = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../cases/seeds/dynamics/halfcar_matlab_demo.toml");
    std::fs::read_to_string(p).unwrap()
}

fn run(text: &str) -> BpResults {
    let dir = tempfile::tempdir().unwrap();
    let cx = ctx(dir.path(), "halfcar");
    let c = parse_bounce_pitch(&cx, text.parse().unwrap()).unwrap_or_else(|e| panic!("{e}"));
    let m = build_bp_model(&cx, &c).unwrap_or_else(|e| panic!("{e}"));
    analyse_bp(&cx, &c, &m).unwrap_or_else(|e| panic!("{e}"))
}

/// Inputs of the seed case: road 0.01 m on (1, 3], then moment 1000 N m on (3, 6].
fn inputs(t: f64) -> (f64, f64) {
    let h = if t > 1.0 { 0.01 } else { 0.0 };
    let my = if t > 3.0 { 1000.0 } else { 0.0 };
    (h, my)
}

fn rhs(t: f64, y: &[f64]) -> Vec<f64> {
    let (z, zd, th, thd) = (y[0], y[1], y[2], y[3]);
    let (h, my) = inputs(t);
    let ff = 2.0 * KF * (LF * th - z + h) + 2.0 * CF * (LF * thd - zd);
    let fr = -2.0 * KR * (LR * th + z - h) - 2.0 * CR * (LR * thd + zd);
    vec![
        zd,
        (ff + fr - M * G) / M,
        thd,
        (-LF * ff + LR * fr + my) / I,
    ]
}

#[test]
fn halfcar_matches_rk4_and_analytic_modes() {
    // static start: K q = (−m g, 0)
    let a = 2.0 * (KF + KR);
    let b = 2.0 * (-KF * LF + KR * LR);
    let d = 2.0 * (KF * LF * LF + KR * LR * LR);
    let det = a * d - b * b;
    let (z0, th0) = (d * (-M * G) / det, -b * (-M * G) / det);
    // RK4 at 1e-5 s; sample every 100 steps = the case's 1e-3 s grid. The input steps at
    // t = 1 and 3 s fall on step boundaries (inputs use the step's midpoint).
    let h = 1e-5;
    let reference = {
        let mut out = vec![(0.0, vec![z0, 0.0, th0, 0.0])];
        let mut y = vec![z0, 0.0, th0, 0.0];
        let n = 600_000;
        for k in 0..n {
            let t = k as f64 * h;
            let tm = t + 0.5 * h;
            let frozen = |_: f64, yy: &[f64]| rhs(tm, yy);
            y = rk4(&frozen, &y, t, h, 1, 1).pop().unwrap().1;
            if (k + 1) % 100 == 0 {
                out.push(((k + 1) as f64 * h, y.clone()));
            }
        }
        out
    };
    let err = |text: &str, every: usize| {
        let r = run(text);
        let rows = &r.history.rows;
        let (mut ez, mut et, mut sz, mut st) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
        for (t, y) in &reference {
            let row = &rows[(*t / 1e-3).round() as usize * every];
            assert!((row[0] - t).abs() < 1e-9);
            ez = ez.max((row[1] - y[0]).abs());
            et = et.max((row[2] - y[2]).abs());
            sz = sz.max((y[0] - z0).abs());
            st = st.max((y[2] - th0).abs());
        }
        (ez / sz, et / st, r)
    };
    let text = seed_text();
    let (ez1, et1, r) = err(&text, 1);
    let (ez2, et2, _) = err(&text.replace("time_step = 0.001", "time_step = 0.0005"), 2);
    let (ez3, et3, _) = err(&text.replace("time_step = 0.001", "time_step = 0.00025"), 4);
    let hs = [1e-3, 5e-4, 2.5e-4];
    let (pz, pt) = (
        observed_order(&hs, &[ez1, ez2, ez3]),
        observed_order(&hs, &[et1, et2, et3]),
    );
    eprintln!(
        "half-car vs RK4 (max error / peak motion): Δt 1e-3: z {ez1:.3e}, θ {et1:.3e}; 5e-4: z {ez2:.3e}, θ {et2:.3e}; \
         2.5e-4: z {ez3:.3e}, θ {et3:.3e}; observed orders z {pz:.3}, θ {pt:.3}"
    );
    assert!(ez1 < 1e-5 && et1 < 1e-5, "{ez1} {et1}");
    assert!(
        (pz - 2.0).abs() < 0.05 && (pt - 2.0).abs() < 0.05,
        "{pz} {pt}"
    );

    let w2 = two_dof_omega2(a, b, d, M, I);
    for (j, fh) in r.frequencies_hz.iter().enumerate() {
        let ex = w2[j].sqrt() / std::f64::consts::TAU;
        eprintln!(
            "half-car mode {}: {fh:.10} Hz vs analytic {ex:.10} Hz; ζ = {:.4}",
            j + 1,
            r.damped[j].1
        );
        assert!((fh - ex).abs() < 1e-12 * ex);
    }
}
