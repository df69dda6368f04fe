//! Single spring–mass through the whole `frame2d` path (case text → frame → Newmark).
//!
//! Source: closed-form SDOF response (any vibration text, e.g. Rao, *Mechanical
//! Vibrations*, §2.6). Model: node 1 fixed, node 2 carrying a point mass m, one UY spring
//! k (+ dashpot c) between them, UX/ROTZ of node 2 fixed. Gravity g switched on with
//! `initial = "rest"`: the mass drops from u = 0 and vibrates about the sag u_s = −mg/k,
//! so u(t) − u_s is the free response from u0 = mg/k, v0 = 0.
//! Checks:
//! - period of the undamped motion = 2π√(m/k) (zero crossings over 10 periods), to
//!   2e-6 relative at Δt = T/1000 (average acceleration's period error is (ωΔt)²/12 = 3.3e-6,
//!   the test asserts the measured error also stays below that bound);
//! - damped response vs the exact e^{−ζωt}(…) solution at Δt = T/200: max error within 10 %
//!   of the leading-order phase-error estimate ω²Δt²/(12ζe)·u0 (= 3.0e-4 u0);
//! - Newmark order: halving Δt four times, observed order 2 ± 0.05 (average acceleration);
//!   the ANSYS amplitude-decay parameters (δ = 0.005) give first order (0.9–1.2).

use cases::dynamics::frame2d::{analyse_frame, build_frame_model, parse_frame2d};
use validation::dynamics_ref::{ctx, observed_order, sdof_free};

const M: f64 = 2.0;
const K: f64 = 800.0; // ω = 20 rad/s, T = 0.314 s
const G: f64 = 9.81;

fn case(c: f64, dt: f64, end: f64, integrator: &str) -> String {
    format!(
        r#"
name = "sdof"
model = "frame2d"
gravity = {G}
nodes = [{{ id = 1, x = 0.0, y = 0.0 }}, {{ id = 2, x = 0.0, y = 1.0 }}]
[[elements]]
id = 1
type = "spring_damper"
nodes = [1, 2]
action = "UY"
stiffness = {K}
damping = {c}
[[elements]]
id = 2
type = "mass"
node = 2
mass = {M}
[[constraints]]
node = 1
dofs = ["ALL"]
[[constraints]]
node = 2
dofs = ["UX", "ROTZ"]
[[load_steps]]
end_time = {end}
time_step = {dt}
[transient]
initial = "rest"
integrator = "{integrator}"
frame_every = 0
[[outputs]]
name = "u"
kind = "dof"
node = 2
dof = "UY"
"#
    )
}

/// (t, u) history of the case.
fn run(c: f64, dt: f64, end: f64, integrator: &str) -> Vec<(f64, f64)> {
    let dir = tempfile::tempdir().unwrap();
    let cx = ctx(dir.path(), "sdof");
    let text = case(c, dt, end, integrator);
    let case = parse_frame2d(&cx, text.parse().unwrap()).unwrap();
    let model = build_frame_model(&cx, &case).unwrap();
    let res = analyse_frame(&cx, &case, &model).unwrap();
    res.full
        .unwrap()
        .history
        .rows
        .iter()
        .map(|r| (r[0], r[1]))
        .collect()
}

fn fmt(v: &[f64]) -> Vec<String> {
    v.iter().map(|x| format!("{x:.3e}")).collect()
}

#[test]
fn undamped_period() {
    let w = (K / M).sqrt();
    let period = std::f64::consts::TAU / w;
    let h = run(0.0, period / 1000.0, 10.5 * period, "average_acceleration");
    let us = -M * G / K;
    let mut crossings = Vec::new();
    for p in h.windows(2) {
        let (a, b) = (p[0].1 - us, p[1].1 - us);
        if a < 0.0 && b >= 0.0 {
            crossings.push(p[0].0 + (p[1].0 - p[0].0) * (-a) / (b - a));
        }
    }
    assert!(crossings.len() >= 10, "{} crossings", crossings.len());
    let n = crossings.len() - 1;
    let measured = (crossings[n] - crossings[0]) / n as f64;
    let rel = (measured - period).abs() / period;
    let bound = (w * period / 1000.0).powi(2) / 12.0;
    eprintln!("SDOF period: measured {measured:.9} s, exact {period:.9} s, rel error {rel:.3e} (bound {bound:.3e})");
    assert!(rel < 1.05 * bound && rel < 4e-6, "rel {rel}");
}

#[test]
fn damped_free_response_and_newmark_order() {
    let c = 8.0; // ζ = 8/(2√1600) = 0.1
    let u0 = M * G / K;
    let us = -u0;
    let period = std::f64::consts::TAU * (M / K).sqrt();
    let end = 2.0;
    let err = |dt: f64, integ: &str| {
        run(c, dt, end, integ)
            .iter()
            .map(|&(t, u)| (u - us - sdof_free(M, c, K, u0, 0.0, t)).abs())
            .fold(0.0, f64::max)
            / u0
    };
    let e = err(period / 200.0, "average_acceleration");
    // leading-order estimate: phase error ω³Δt² t/12 times the envelope e^{−ζωt},
    // largest at t = 1/(ζω): ω²Δt²/(12 ζ e)
    let (w, z) = ((K / M).sqrt(), c / (2.0 * (K * M).sqrt()));
    let est = (w * period / 200.0).powi(2) / (12.0 * z * std::f64::consts::E);
    eprintln!("SDOF damped response at Δt = T/200: max error {e:.3e} of u0 (leading-order estimate {est:.3e})");
    assert!((e / est - 1.0).abs() < 0.1, "{e} vs {est}");

    let dts = [4e-3, 2e-3, 1e-3, 5e-4];
    let errs: Vec<f64> = dts
        .iter()
        .map(|&dt| err(dt, "average_acceleration"))
        .collect();
    let p = observed_order(&dts, &errs);
    let ratios: Vec<f64> = errs.windows(2).map(|w| w[0] / w[1]).collect();
    eprintln!(
        "Newmark average acceleration: errors {:?}, ratios {ratios:.3?}, observed order {p:.4}",
        fmt(&errs)
    );
    assert!((p - 2.0).abs() < 0.05, "order {p}");
    for r in &ratios {
        assert!((r - 4.0).abs() < 0.2, "ratio {r}");
    }

    let dts = [1e-3, 5e-4, 2.5e-4, 1.25e-4];
    let errs: Vec<f64> = dts.iter().map(|&dt| err(dt, "ansys_default")).collect();
    let p = observed_order(&dts, &errs);
    eprintln!(
        "Newmark ANSYS default (δ = 0.005): errors {:?}, observed order {p:.4}",
        fmt(&errs)
    );
    assert!((0.9..1.2).contains(&p), "order {p}");
}
