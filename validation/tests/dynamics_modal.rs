//! Modal analysis checks.
//!
//! 1. 2-DOF bounce–pitch (unbalanced K_f L_f ≠ K_r L_r, so bounce and pitch couple):
//!    frequencies == roots of the analytic 2×2 characteristic polynomial to 1e-12; the
//!    damped eigenvalues λ = −ζω_n ± iω_d satisfy det(λ²M + λC + K) = 0 to 1e-10 of its
//!    scale; with K and C both balanced the bounce damping ratio equals
//!    (c_f + c_r)/(2√((k_f + k_r) m)) to 1e-12.
//! 2. Simply supported Euler–Bernoulli beam (consistent mass): ω₁ → (π²/L²)√(EI/(ρA))
//!    under refinement 2, 4, 8, 16 elements; observed order 4 ± 0.2 (Hermite cubics:
//!    eigenvalue error O(h⁴)), error < 1.5e-6 at 16 elements (measured 1.03e-6).
//! 3. The shipped lab-manual cases (simply supported, fixed–fixed, fixed–pinned shafts,
//!    20 elements; single-rotor torsion): FE mode 1 vs beam theory < 1e-5 and vs the lab
//!    formulas within their stated rounding (0.2 %); torsion exact to 1e-12.

use cases::dynamics::bounce_pitch::{analyse_bp, build_bp_model, parse_bounce_pitch};
use cases::dynamics::frame2d::{analyse_frame, build_frame_model, parse_frame2d};
use validation::dynamics_ref::{ctx, observed_order, two_dof_omega2};

fn bp(
    kf: f64,
    kr: f64,
    cf: f64,
    cr: f64,
) -> (
    cases::dynamics::bounce_pitch::BpResults,
    cases::dynamics::bounce_pitch::BpModel,
) {
    let text = format!(
        r#"
name = "bp"
model = "bounce_pitch"
[body]
mass = 191.0
inertia = 335.0
[[supports]]
name = "front"
x = -0.8356
stiffness = {kf}
damping = {cf}
[[supports]]
name = "rear"
x = 0.49439
stiffness = {kr}
damping = {cr}
[[load_steps]]
end_time = 0.1
time_step = 0.01
"#
    );
    let dir = tempfile::tempdir().unwrap();
    let cx = ctx(dir.path(), "bp");
    let c = parse_bounce_pitch(&cx, text.parse().unwrap()).unwrap();
    let m = build_bp_model(&cx, &c).unwrap();
    (analyse_bp(&cx, &c, &m).unwrap(), m)
}

#[test]
fn two_dof_modes_match_analytic() {
    let (kf, kr, cf, cr) = (8000.0, 11300.0, 319.0, 398.0);
    let (lf, lr, m, i) = (0.8356, 0.49439, 191.0, 335.0);
    let (res, model) = bp(kf, kr, cf, cr);
    let a = kf + kr;
    let b = -kf * lf + kr * lr;
    let d = kf * lf * lf + kr * lr * lr;
    let w2 = two_dof_omega2(a, b, d, m, i);
    for (j, f) in res.frequencies_hz.iter().enumerate() {
        let exact = w2[j].sqrt() / std::f64::consts::TAU;
        let e = (f - exact).abs() / exact;
        eprintln!(
            "2-DOF mode {}: {f:.12} Hz vs analytic {exact:.12} Hz, rel {e:.2e}",
            j + 1
        );
        assert!(e < 1e-12, "{e}");
    }
    let (mm, cc, kk) = cases::dynamics::bounce_pitch::bp_matrices(&model);
    assert_eq!(res.damped.len(), 2);
    for &(fnat, z, _) in &res.damped {
        let w = fnat * std::f64::consts::TAU;
        let (re, im) = (-z * w, w * (1.0 - z * z).sqrt());
        let (dr, di) = dynamics::modal::det2_quadratic(&mm, &cc, &kk, re, im);
        let scale = m * i * w.powi(4);
        let r = dr.hypot(di) / scale;
        eprintln!("damped mode f_n = {fnat:.6} Hz, ζ = {z:.6}: |det(λ²M+λC+K)|/scale = {r:.2e}");
        assert!(r < 1e-10, "{r}");
    }
    // balanced K and C: decoupled bounce with ζ = (cf + cr)/(2√((kf + kr) m))
    let (kf, cf) = (6686.0, 319.0);
    let (kr, cr) = (kf * lf / lr, cf * lf / lr);
    let (res, _) = bp(kf, kr, cf, cr);
    let zb = (cf + cr) / (2.0 * ((kf + kr) * m).sqrt());
    let wb = ((kf + kr) / m).sqrt() / std::f64::consts::TAU;
    let bounce = res
        .damped
        .iter()
        .find(|d| (d.0 - wb).abs() < 1e-9 * wb)
        .expect("bounce mode");
    eprintln!("decoupled bounce: ζ = {:.14} vs {zb:.14}", bounce.1);
    assert!((bounce.1 - zb).abs() < 1e-12);
}

fn ss_beam(n: usize) -> f64 {
    let text = format!(
        r#"
name = "ssb"
model = "frame2d"
[[beam_lines]]
start = [0.0, 0.0]
end = [2.0, 0.0]
divisions = {n}
first_node = 1
first_element = 1
youngs_modulus = 2.0e11
area = 1.0e-3
inertia = 1.0e-7
density = 7800.0
[[constraints]]
node = 1
dofs = ["UX", "UY"]
[[constraints]]
node = {last}
dofs = ["UY"]
[modal]
modes = 1
"#,
        last = n + 1
    );
    let dir = tempfile::tempdir().unwrap();
    let cx = ctx(dir.path(), "ssb");
    let c = parse_frame2d(&cx, text.parse().unwrap()).unwrap();
    let m = build_frame_model(&cx, &c).unwrap();
    analyse_frame(&cx, &c, &m).unwrap().frequencies_hz[0] * std::f64::consts::TAU
}

#[test]
fn simply_supported_beam_converges_at_order_4() {
    let (l, e, i, rho, a): (f64, f64, f64, f64, f64) = (2.0, 2.0e11, 1.0e-7, 7800.0, 1.0e-3);
    let exact = std::f64::consts::PI.powi(2) / (l * l) * (e * i / (rho * a)).sqrt();
    let ns = [2usize, 4, 8, 16];
    let errs: Vec<f64> = ns.iter().map(|&n| (ss_beam(n) - exact) / exact).collect();
    let hs: Vec<f64> = ns.iter().map(|&n| l / n as f64).collect();
    let p = observed_order(&hs, &errs);
    eprintln!(
        "simply supported beam ω₁ rel errors {:?} (n = 2, 4, 8, 16), observed order {p:.3}",
        errs.iter().map(|x| format!("{x:.3e}")).collect::<Vec<_>>()
    );
    assert!(
        errs.iter().all(|&x| x > 0.0),
        "consistent mass gives upper bounds"
    );
    assert!((p - 4.0).abs() < 0.2, "{p}");
    assert!(errs[3] < 1.5e-6, "{}", errs[3]);
}

#[test]
fn lab_manual_cases() {
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../cases/seeds/dynamics");
    for (name, lab_tol) in [
        ("shaft_whirling_simply_supported", 2e-3),
        ("shaft_critical_fixed_fixed", 2e-3),
        ("shaft_critical_fixed_pinned", 2e-3),
        ("torsion_single_rotor", 1e-12),
    ] {
        let text = std::fs::read_to_string(dir.join(format!("{name}.toml"))).unwrap();
        let tmp = tempfile::tempdir().unwrap();
        let cx = ctx(tmp.path(), name);
        let c = parse_frame2d(&cx, text.parse().unwrap()).unwrap();
        let m = build_frame_model(&cx, &c).unwrap();
        let r = analyse_frame(&cx, &c, &m).unwrap();
        let lab = r.lab.unwrap();
        let (dl, dt) = (lab.fe_vs_lab_rel_diff, lab.fe_vs_beam_theory_rel_diff);
        eprintln!(
            "{name}: FE {:.6} Hz, lab {:.6} Hz ({dl:+.3e}), beam theory {:.6} Hz ({dt:+.3e})",
            lab.fe_mode1_hz, lab.lab_hz, lab.beam_theory_hz
        );
        assert!(dl.abs() < lab_tol, "{dl}");
        assert!(dt.abs() < 1e-5, "{dt}");
    }
}
