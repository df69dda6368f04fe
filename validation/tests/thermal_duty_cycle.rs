//! Duty cycles (`[load.cycle]`) through the whole case pipeline.
//!
//! - **Repeated stops vs the lumped-capacity recursion** (closed form): a planar strip
//!   (ρ 7228, c 419 as cast iron, k = 1e4 W/(m K) so that the body is lumped: with cast
//!   iron's k = 54 the internal gradient qL/3k ≈ 4 K during a stop adds ~0.014 K of
//!   convective loss per stop, a modelling difference, not an error), half thickness L = 3 mm, the pad band over the
//!   whole friction face, convection h = 12 W/(m² K) from the friction face only (Biot
//!   ≪ 1), 261 kg, K1 = 1, σ = 0.5, two faces. Each repetition: brake
//!   100 → 0 km/h at 5 m/s², accelerate back at 2.5 m/s², hold at 100 km/h until 60 s;
//!   five repetitions. Per unit face area the lumped body obeys
//!   ρcL dθ/dt = q(t) − hθ (θ = T − T∞) with q linear in each phase, whose exact solution
//!   per phase (τ = ρcL/h, q = A + B s) is
//!   θ(s) = τ(A + B s − τB)/(ρcL) + (θ₀ − τ(A − τB)/(ρcL)) e^(−s/τ).
//!   Asserted: the FE volume-mean temperature at the end of every phase converges to the
//!   recursion at second order (600 → 1200 steps a repetition: measured 0.129 → 0.033 K,
//!   order 1.97, asserted > 1.8 and < 0.05 K at 1200; each stop raises it ~63 K and the
//!   cycle ends 250 K up; the error is BDF2's backward-Euler restart at each phase
//!   start), the exact heat of each stop equal to σ K1 m V²/(2 n_f A_p) × (face width)
//!   per metre of depth (1e-12) and the trapezoidal heat equal to it (1e-9: the flux is
//!   linear in each phase), every phase's ledger and the cycle's closed (balance residual
//!   < 1e-8: the artificial k puts the solve's round-off at ~1e-9 of the flows), and the
//!   peak of repetition n+1 above that of repetition n by > 10 K (the ratchet).
//! - **Cooling after a stop with speed-dependent convection**: one stop 100 → 0 km/h with
//!   h(V) = 12 + 5 V^0.8 (nonlinear path), then 600 s at standstill: during the cooling
//!   phase the still-air h = 12 applies, so the mean temperature decays as
//!   θ = θ_end e^(−t/τ) from its FE value at the end of the stop. Asserted within 0.01 K
//!   (the decay is ~50 % of θ); the stop (h up to 12 + 5·27.8^0.8 ≈ 84) cools faster
//!   than still air would (the stop's convection_out exceeds h₀-only bounds), ledgers
//!   closed per phase (< 1e-9).
//! - **Braking by line pressure** (`kind = "pressure"`, closed forms): a constant
//!   pressure p is a brake phase at a = 2 n μ_p p A_pist r_e/(K1 m R) (same flux history
//!   to 1e-12, same temperatures to 1e-9 K; two discs: 2a at half the flux a disc); a
//!   ramp p = k t stops at √(2V₀/c) with V = V₀ − c t²/2 (1e-12), its exact heat is
//!   σ K1 m V₀²/(2 n n_f A_p) × face width (1e-12) and the trapezoidal heat is below it
//!   by the Euler–Maclaurin term 1/N² of a cubic flux (1e-9); a stop to 50 km/h, a
//!   duration shorter than the stop and a ramp held at its last row likewise; bad
//!   pressure tables, coefficients, areas, disc counts and end conditions refused,
//!   naming the key.
//! - **Bad input**: phases that do not connect in speed, a repeated cycle not ending at
//!   its start speed, a cycle with no braking, a brake phase speeding up, a key of
//!   another phase kind, a cool phase while moving, `until` before the phase start,
//!   `time.end` with a cycle, more output files over the whole cycle than a case may
//!   write: input errors naming the key.
//! - **Stress with a cycle**: a cycle of one stop (100 → 0 km/h at 5 m/s², 100 steps)
//!   and a cooling phase on a coarser grid gives the same temperatures and stresses over
//!   the stop as the single stop without a cycle (round-off), at "peak", "stop" and a
//!   time in the stop; a time in the cooling phase is solved at the cooling grid's step
//!   nearest to it (a closed-form time on that grid), whose field is the one stored.

use cases::thermal::{run_thermal, setup, ThermalResult, ThermalSetup};
use cases::{CaseContext, CaseError};
use std::f64::consts::PI;
use std::path::PathBuf;

fn ctx() -> CaseContext {
    CaseContext {
        file: PathBuf::from("cycle.toml"),
        out_dir: PathBuf::from("unused"),
    }
}

const RHO_C: f64 = 7228.0 * 419.0;
const L: f64 = 0.003;
const K: f64 = 1e4;
const H0: f64 = 12.0;
const MASS: f64 = 261.0;
const SIGMA: f64 = 0.5;
const R1: f64 = 0.040;
const R2: f64 = 0.125;

const FADE: &str = r#"
[load.cycle]
repeat = 5

[[load.cycle.phases]]
kind = "brake"
to_kmph = 0.0

[[load.cycle.phases]]
kind = "accelerate"
to_kmph = 100.0
acceleration = 2.5

[[load.cycle.phases]]
kind = "hold"
until = 60.0
"#;

fn case(convection: &str, cycle: &str, steps: usize) -> String {
    format!(
        r#"
name = "duty"
model = "strip2d"
geometry = "planar"
initial_temperature = 300.0

[disc]
inner_radius = {R1}
outer_radius = {R2}
half_thickness = {L}
material = {{ density = 7228.0, specific_heat = 419.0, conductivity = {K} }}

[pad]
inner_radius = {R1}
outer_radius = {R2}

[load]
model = "vehicle"
mass = {MASS}
speed_kmph = 100.0
deceleration = 5.0
k1 = 1.0
partition = {SIGMA}
{cycle}

[convection]
film_coefficient = {H0}
ambient = 300.0
sets = ["friction_face"]
{convection}

[time]
steps = {steps}
output_every = 100000

[mesh]
radial_elements = 2
axial_elements = 4

[[probe]]
name = "mid"
r = 0.08
x = 0.0
"#
    )
}

fn run(text: &str) -> (ThermalSetup, ThermalResult) {
    let s = setup(&ctx(), text).unwrap_or_else(|e| panic!("{e}"));
    let r = run_thermal(&ctx(), &s).unwrap_or_else(|e| panic!("{e}"));
    (s, r)
}

/// θ at the end of a phase of length d with flux q = A + B s and film h, from θ₀.
fn lumped_phase(theta0: f64, a: f64, b: f64, d: f64, h: f64) -> f64 {
    let tau = RHO_C * L / h;
    let p = |s: f64| tau * (a + b * s - tau * b) / (RHO_C * L);
    p(d) + (theta0 - p(0.0)) * (-d / tau).exp()
}

/// The max over the phase ends of |T̄_FE − T̄_lumped|, K, with the other assertions.
fn fade_cycle_error(steps: usize) -> f64 {
    let (_, r) = run(&case("", FADE, steps));
    let duty = r.duty.as_ref().expect("a duty cycle");
    assert_eq!(duty.phases.len(), 15);
    assert_eq!(duty.repetitions.len(), 5);
    let v1 = 100.0 / 3.6;
    let area = PI * (R2 * R2 - R1 * R1);
    let q0 = SIGMA * MASS * 5.0 * v1 / (2.0 * area);
    let stop_heat = SIGMA * 0.5 * MASS * v1 * v1 / (2.0 * area) * (R2 - R1);
    let mut theta = 0.0;
    let mut max_err: f64 = 0.0;
    for p in &duty.phases {
        let d = p.end - p.start;
        let (a, b) = match p.kind {
            cases::thermal::cycle::PhaseKind::Brake => (q0, -q0 / d),
            _ => (0.0, 0.0),
        };
        theta = lumped_phase(theta, a, b, d, H0);
        let fe = p.end_mean_temperature - 300.0;
        max_err = max_err.max((fe - theta).abs());
        // k = 1e4 makes the conduction terms ~1e5 × the capacity terms per step, so the
        // round-off of the solve is ~1e-9 of the phase's flows here (1e-14 with k = 54)
        assert!(p.energy.balance_residual < 1e-8, "{:?}", p.energy);
        if p.phase == 0 {
            let exact = p.energy.heat_in_exact.unwrap();
            assert!(
                (exact - stop_heat).abs() < 1e-12 * stop_heat,
                "{exact} vs {stop_heat}"
            );
            assert!((p.energy.heat_in - exact).abs() < 1e-9 * exact);
        }
    }
    println!(
        "lumped recursion, {steps} steps a repetition: max |T̄_FE − T̄_lumped| = {max_err:.3e} K, \
         final θ {theta:.3} K"
    );
    assert!(r.energy.balance_residual < 1e-8, "{:?}", r.energy);
    for w in duty.repetitions.windows(2) {
        assert!(
            w[1].peak_temperature > w[0].peak_temperature + 10.0,
            "{w:?}"
        );
    }
    // the cycle's heat is the sum of its phases'
    let total: f64 = duty.phases.iter().map(|p| p.energy.heat_in).sum();
    assert!((r.energy.heat_in - total).abs() < 1e-9 * total);
    max_err
}

#[test]
fn repeated_stops_follow_the_lumped_recursion() {
    let coarse = fade_cycle_error(600);
    let fine = fade_cycle_error(1200);
    let order = (coarse / fine).log2();
    println!("lumped recursion: observed order {order:.2}");
    assert!(fine < 0.05, "{fine}");
    assert!(order > 1.8, "{order}: {coarse} → {fine}");
}

#[test]
fn cooling_at_standstill_uses_the_still_air_coefficient() {
    let cycle = r#"
[load.cycle]
[[load.cycle.phases]]
kind = "brake"
to_kmph = 0.0
steps = 40

[[load.cycle.phases]]
kind = "cool"
duration = 3000.0
steps = 300
"#;
    let (_, r) = run(&case(
        "speed_law = { coefficient = 5.0, exponent = 0.8 }",
        cycle,
        100,
    ));
    let duty = r.duty.as_ref().unwrap();
    let (stop, cool) = (&duty.phases[0], &duty.phases[1]);
    let theta_end = stop.end_mean_temperature - 300.0;
    let tau = RHO_C * L / H0;
    let expect = theta_end * (-(cool.end - cool.start) / tau).exp();
    let fe = cool.end_mean_temperature - 300.0;
    println!("cooling: θ_end {theta_end:.4} K → FE {fe:.5} K, lumped {expect:.5} K");
    assert!((fe - expect).abs() < 0.01, "{fe} vs {expect}");
    assert!(expect < 0.5 * theta_end);
    // during the stop h ≥ 12 + 5 V^0.8 > h₀: more heat out than still air would take
    // from a body no warmer than the stop's peak over the stop
    let still_air_bound =
        H0 * (stop.peak_temperature - 300.0) * (stop.end - stop.start) * (R2 - R1);
    assert!(
        stop.energy.convection_out > still_air_bound,
        "{:?}",
        stop.energy
    );
    for p in &duty.phases {
        assert!(p.energy.balance_residual < 1e-9, "{:?}", p.energy);
    }
}

fn key_of(text: &str) -> (String, String) {
    match setup(&ctx(), text) {
        Err(CaseError::Input { key, reason, .. }) => (key, reason),
        Err(other) => panic!("expected an input error, got {other}"),
        Ok(_) => panic!("expected an input error, got Ok"),
    }
}

#[test]
fn bad_cycles_name_the_key() {
    let good = case("", FADE, 60);
    setup(&ctx(), &good).unwrap();
    let cases: [(&str, &str, &str); 8] = [
        (
            "acceleration = 2.5",
            "acceleration = 2.5\nfrom_kmph = 10.0",
            "load.cycle.phases[1].from_kmph",
        ),
        ("to_kmph = 100.0", "to_kmph = 90.0", "load.cycle.phases"),
        ("to_kmph = 0.0", "to_kmph = 120.0", "load.cycle.phases[0].to_kmph"),
        (
            "until = 60.0",
            "until = 60.0\npower = 3.0",
            "load.cycle.phases[2].power",
        ),
        ("until = 60.0", "until = 10.0", "load.cycle.phases[2].until"),
        ("kind = \"hold\"", "kind = \"cool\"", "load.cycle.phases[2].kind"),
        ("repeat = 5", "repeat = 0", "load.cycle.repeat"),
        (
            "[[load.cycle.phases]]\nkind = \"brake\"",
            "[[load.cycle.phases]]\nkind = \"hold\"\nduration = 1.0\n[[load.cycle.phases]]\nkind = \"brake\"\ndeceleration = 500.0",
            "load.cycle.phases[1].deceleration",
        ),
    ];
    for (from, to, key) in cases {
        let text = good.replacen(from, to, 1);
        assert_ne!(text, good, "{from}");
        let (k, why) = key_of(&text);
        assert_eq!(k, key, "{to}: {why}");
    }
    let no_brake = good
        .replacen(
            "kind = \"brake\"\nto_kmph = 0.0",
            "kind = \"hold\"\nduration = 5.0",
            1,
        )
        .replace(
            "kind = \"accelerate\"\nto_kmph = 100.0\nacceleration = 2.5",
            "kind = \"hold\"\nduration = 5.0",
        );
    let (k, why) = key_of(&no_brake);
    assert_eq!(k, "load.cycle.phases", "{why}");
    assert!(why.contains("no braking"), "{why}");
    let (k, _) = key_of(&good.replace("[time]\n", "[time]\nend = 30.0\n"));
    assert_eq!(k, "time.end");
    // 60 steps a repetition is within the file budget, 1000 repetitions of it are not
    let many = good
        .replace("repeat = 5", "repeat = 1000")
        .replace("output_every = 100000", "output_every = 1");
    let (k, why) = key_of(&many);
    assert_eq!(k, "time.output_every", "{why}");
    let (k, _) = key_of(&good.replace("acceleration = 2.5", "acceleration = 2.5\ncolour = 1"));
    assert!(k.starts_with("load.cycle.phases"), "{k}");
}

/// The strip duty-cycle seeds (cast iron on the linear path, AISI 304 on the nonlinear
/// path): no sanity warning; every phase's ledger closed (< 1e-10 on the linear path,
/// round-off with the real conductivities; < 1e-9 on the Newton path, whose steps stop at
/// a residual of 1e-12 of the flows; measured: linear 1.1e-11 over the cooling seed,
/// relative to its largest flow, nonlinear 9e-10); the fade cycle ratchets (each repetition's peak above the one
/// before) and its heat is ten times one stop's; the cooling seed ends within 40 K of
/// ambient after 30 min and its cooling phase takes no heat in.
#[test]
fn strip_duty_seeds_run_clean() {
    let dir = cases::batch::seed_dir().join("duty");
    let seeds = cases::batch::collect_all(&[dir]).expect("duty seeds");
    let strips: Vec<_> = seeds
        .iter()
        .filter(|c| c.label().contains("strip2d"))
        .collect();
    assert_eq!(strips.len(), 5);
    for c in strips {
        let label = c.label();
        // branch on the case name: the label is a path, which may contain anything
        let name = c.name().unwrap();
        let text = c.text().unwrap();
        let cx = CaseContext {
            file: PathBuf::from(&label),
            out_dir: PathBuf::from("unused"),
        };
        let s = setup(&cx, &text).unwrap_or_else(|e| panic!("{label}: {e}"));
        let r = run_thermal(&cx, &s).unwrap_or_else(|e| panic!("{label}: {e}"));
        let w = cases::thermal::sanity::check(&cx, &s, &r).unwrap_or_else(|e| panic!("{e}"));
        assert!(w.is_empty(), "{label}: {w:?}");
        let duty = r.duty.as_ref().unwrap();
        let limit = if s.inputs.nonlinear() { 1e-9 } else { 1e-10 };
        for p in &duty.phases {
            assert!(p.energy.balance_residual < limit, "{label}: {:?}", p.energy);
        }
        assert!(r.energy.balance_residual < limit, "{label}: {:?}", r.energy);
        println!(
            "{label}: peaks {:?}",
            duty.repetitions
                .iter()
                .map(|x| (x.peak_temperature * 10.0).round() / 10.0)
                .collect::<Vec<_>>()
        );
        if name.contains("fade") {
            assert_eq!(duty.repetitions.len(), 10);
            for w in duty.repetitions.windows(2) {
                assert!(w[1].peak_temperature > w[0].peak_temperature, "{label}");
            }
            let one = duty.phases[0].energy.heat_in_exact.unwrap();
            let all = r.energy.heat_in_exact.unwrap();
            assert!((all - 10.0 * one).abs() < 1e-9 * all, "{label}");
        } else if name.contains("pressure") {
            // 0 → 6.2 MPa in 0.5 s, then held: a_max = 2 μ_p p A r_e/(K1 m R), the stop at
            // 0.5 + (V₀ − a_max·0.25)/a_max; the heat of the band σ K1 m V₀²/(2 n_f)
            let k1 = 1.0 + 12.0 / 261.0;
            let a_max = 2.0 * 0.35 * 6.2e6 * 804.28e-6 * 0.084 / (k1 * 261.0 * 0.3);
            let v0 = 60.0 / 3.6;
            let stop = 0.5 + (v0 - 0.25 * a_max) / a_max;
            let kinds: Vec<_> = duty.phases.iter().map(|p| p.kind).collect();
            use cases::thermal::cycle::PhaseKind::{Cool, Pressure};
            assert_eq!(kinds, [Pressure, Pressure, Cool], "{label}");
            assert!((duty.phases[1].end - stop).abs() < 1e-12 * stop, "{label}");
            let sigma = s.inputs.load.summary.partition;
            let exact = sigma * k1 * 261.0 * v0 * v0 / 4.0;
            let heat: f64 = duty.phases[..2]
                .iter()
                .map(|p| p.energy.heat_in_exact.unwrap())
                .sum();
            assert!(
                (heat - exact).abs() < 1e-9 * exact,
                "{label}: {heat} vs {exact}"
            );
            println!("{label}: stop {stop:.4} s at a_max {a_max:.4} m/s², heat {heat:.1} J");
        } else {
            let cool = &duty.phases[1];
            assert_eq!(cool.energy.heat_in, 0.0);
            assert!(cool.end_max_temperature < 340.0, "{label}: {cool:?}");
        }
    }
}

/// Drag braking at 100 km/h: 60 s down a 6 % gradient (P = m g V G/√(1 + G²)), then 30 s
/// at a given 2 kW: constant flux q = σP/(n_f A_p) in each phase, so the lumped mean
/// temperature follows θ = qτ/(ρcL)(1 − e^(−s/τ)) + θ₀ e^(−s/τ) phase by phase. Asserted:
/// the exact heat of each phase equal to σ P d/(n_f A_p) × face width (1e-12) and the end
/// mean temperatures within 0.01 K of the recursion (the phases raise it ~20 K).
#[test]
fn drag_braking_follows_the_lumped_recursion() {
    let cycle = r#"
[load.cycle]
[[load.cycle.phases]]
kind = "drag"
gradient = 0.06
duration = 60.0
steps = 60

[[load.cycle.phases]]
kind = "drag"
power = 2000.0
duration = 30.0
steps = 30
"#;
    let (_, r) = run(&case("", cycle, 100));
    let duty = r.duty.as_ref().unwrap();
    let v = 100.0 / 3.6;
    let area = PI * (R2 * R2 - R1 * R1);
    let g = 0.06_f64;
    let powers = [MASS * 9.81 * v * g / (1.0 + g * g).sqrt(), 2000.0];
    let mut theta = 0.0;
    for (p, power) in duty.phases.iter().zip(powers) {
        let q = SIGMA * power / (2.0 * area);
        let d = p.end - p.start;
        let exact = q * d * (R2 - R1);
        let fe_exact = p.energy.heat_in_exact.unwrap();
        assert!(
            (fe_exact - exact).abs() < 1e-12 * exact,
            "{fe_exact} vs {exact}"
        );
        theta = lumped_phase(theta, q, 0.0, d, H0);
        let fe = p.end_mean_temperature - 300.0;
        println!("drag phase {}: FE {fe:.5} K, lumped {theta:.5} K", p.phase);
        assert!((fe - theta).abs() < 0.01, "{fe} vs {theta}");
        assert!(p.energy.balance_residual < 1e-8, "{:?}", p.energy);
    }
    assert!(theta > 15.0, "{theta}");
}

const MU_P: f64 = 0.35;
const A_PIST: f64 = 804.28e-6;
const R_TYRE: f64 = 0.3;

/// a per Pa of line pressure with n discs, derived here: K1 m a = n (2 μ_p p A_pist r_e)/R
/// (K1 = 1 in `case`).
fn gain(n: f64) -> f64 {
    n * 2.0 * MU_P * A_PIST * 0.5 * (R1 + R2) / (MASS * R_TYRE)
}

fn pressure_phase(table: &str, end: &str, discs: usize, steps: usize) -> String {
    format!(
        r#"
[load.cycle]
[[load.cycle.phases]]
kind = "pressure"
pressure = {table}
piston_area = {A_PIST}
pad_friction = {MU_P}
discs = {discs}
{end}
steps = {steps}
"#
    )
}

/// A constant line pressure p is a brake phase at a = G p, G = 2 n μ_p A_pist r_e/(K1 m R):
/// with n = 1 the same phase times, speeds and flux history (1e-12) and the same
/// temperatures (1e-9 K) as `kind = "brake"` at that a; with n = 2 twice the deceleration
/// and, per disc, half the flux of a brake phase at 2a (which puts all of K1 m a V into
/// the modelled disc).
#[test]
fn constant_pressure_is_a_brake_phase_at_the_equivalent_deceleration() {
    let p = 5.0e6;
    let a = gain(1.0) * p;
    println!("equivalent deceleration {a:.6} m/s²");
    let brake = |a: f64| {
        format!(
            "[load.cycle]\n[[load.cycle.phases]]\nkind = \"brake\"\nto_kmph = 0.0\n\
             deceleration = {a}\nsteps = 80\n"
        )
    };
    let by_p = |n: usize| pressure_phase(&format!("[[0.0, {p}]]"), "to_kmph = 0.0", n, 80);
    let (sb, rb) = run(&case("", &brake(a), 80));
    let (sp, rp) = run(&case("", &by_p(1), 80));
    let (cb, cp) = (sb.inputs.cycle.unwrap(), sp.inputs.cycle.unwrap());
    assert_eq!(cp.phases.len(), 1);
    let (b, q) = (&cb.phases[0], &cp.phases[0]);
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-12 * x.abs().max(y.abs()).max(1e-300);
    assert!(close(b.end, q.end), "{} vs {}", b.end, q.end);
    assert!(close(b.end, 100.0 / 3.6 / a));
    for k in 0..=200 {
        let t = b.end * k as f64 / 200.0;
        assert!(
            close(b.flux_at(t), q.flux_at(t)),
            "{t}: {} vs {}",
            b.flux_at(t),
            q.flux_at(t)
        );
        assert!((b.speed_at(t) - q.speed_at(t)).abs() < 1e-12 * 30.0, "{t}");
    }
    assert!(close(b.flux_integral(), q.flux_integral()));
    let (db, dp) = (rb.duty.unwrap(), rp.duty.unwrap());
    let (eb, ep) = (&db.phases[0], &dp.phases[0]);
    for (x, y) in [
        (eb.end_mean_temperature, ep.end_mean_temperature),
        (eb.end_max_temperature, ep.end_max_temperature),
        (eb.peak_temperature, ep.peak_temperature),
        (eb.end_surface_temperature, ep.end_surface_temperature),
    ] {
        assert!((x - y).abs() < 1e-9, "{x} vs {y}");
    }
    assert!((rb.energy.heat_in - rp.energy.heat_in).abs() < 1e-9 * rb.energy.heat_in);
    assert!(
        eb.end_mean_temperature > 350.0,
        "{}",
        eb.end_mean_temperature
    );
    // two discs at the same pressure: 2a, and this disc takes half the power
    let s2 = setup(&ctx(), &case("", &by_p(2), 80)).unwrap();
    let sb2 = setup(&ctx(), &case("", &brake(2.0 * a), 80)).unwrap();
    let (c2, cb2) = (s2.inputs.cycle.unwrap(), sb2.inputs.cycle.unwrap());
    let (q2, b2) = (&c2.phases[0], &cb2.phases[0]);
    assert!(close(q2.end, b2.end));
    for k in 0..=50 {
        let t = b2.end * k as f64 / 50.0;
        assert!(close(q2.flux_at(t), 0.5 * b2.flux_at(t)), "{t}");
    }
}

/// A line-pressure ramp p = k t (G k = c): V = V₀ − c t²/2, stopping time √(2V₀/c), and
/// the heat of one face σ K1 m (V₀² − V₁²)/(2 n n_f A_p) whatever the history (the
/// friction power is the kinetic-energy rate). Asserted: phase end and V(t) against the
/// closed forms (1e-12), the exact heat against the ledger's closed form (1e-12, × face
/// width: per metre of depth), the solver's trapezoidal heat below it by exactly the
/// Euler–Maclaurin term of a cubic flux, 1/N² of it with N steps (1e-9; measured
/// −6.250000e-6 at N = 400), and the ledger closed (1e-8, the artificial k). Also: a stop to 50 km/h (t = √(2ΔV/c)), a duration
/// shorter than the stop (V(d)), and a ramp held at its last row (two intervals:
/// V = V₀ − c t₁²/2 − c t₁ (t − t₁) after t₁).
#[test]
fn pressure_ramp_follows_the_closed_forms() {
    let k = 2.0e6; // Pa/s
    let c = gain(1.0) * k;
    let v0 = 100.0 / 3.6;
    let stop = (2.0 * v0 / c).sqrt();
    let tmax = 2.0 * stop;
    let area = PI * (R2 * R2 - R1 * R1);
    let table = format!("[[0.0, 0.0], [{tmax}, {}]]", k * tmax);
    let (s, r) = run(&case(
        "",
        &pressure_phase(&table, "to_kmph = 0.0", 1, 400),
        400,
    ));
    let cyc = s.inputs.cycle.unwrap();
    assert_eq!(cyc.phases.len(), 1);
    let ph = &cyc.phases[0];
    println!("ramp stop: {} s (closed form {stop} s)", ph.end);
    assert!((ph.end - stop).abs() < 1e-12 * stop);
    assert_eq!(ph.speed_end, 0.0);
    for i in 0..=100 {
        let t = stop * i as f64 / 100.0;
        let v = v0 - 0.5 * c * t * t;
        assert!((ph.speed_at(t) - v.max(0.0)).abs() < 1e-12 * v0, "{t}");
        assert!(ph.flux_at(t) >= 0.0);
    }
    let exact = SIGMA * 0.5 * MASS * v0 * v0 / (2.0 * area) * (R2 - R1);
    let duty = r.duty.unwrap();
    let e = &duty.phases[0].energy;
    let fe_exact = e.heat_in_exact.unwrap();
    assert!(
        (fe_exact - exact).abs() < 1e-12 * exact,
        "{fe_exact} vs {exact}"
    );
    // Euler–Maclaurin, exact for a cubic q: trapezoid − ∫ = Δt²/12 (q'(t_s) − q'(0)), and
    // q' = C c (V₀ − 3c t²/2) gives −Δt² c/(2V₀) of the heat, = −1/N² with N steps (t_s² = 2V₀/c)
    let trap = (e.heat_in - exact) / exact;
    let expect = -1.0 / (400.0 * 400.0);
    println!("ramp stop, 400 steps: trapezoidal heat in − exact = {trap:.6e} of it ({expect:.6e})");
    assert!((trap - expect).abs() < 1e-9, "{trap} vs {expect}");
    assert!(e.balance_residual < 1e-8, "{e:?}");

    // to 50 km/h
    let v1 = 50.0 / 3.6;
    let s = setup(
        &ctx(),
        &case("", &pressure_phase(&table, "to_kmph = 50.0", 1, 50), 50),
    );
    let cyc = s.unwrap().inputs.cycle.unwrap();
    let ph = &cyc.phases[0];
    let t1 = (2.0 * (v0 - v1) / c).sqrt();
    assert!((ph.end - t1).abs() < 1e-12 * t1);
    assert_eq!(ph.speed_end, v1);
    let q = SIGMA * 0.5 * MASS * (v0 * v0 - v1 * v1) / (2.0 * area);
    assert!((cyc.flux_integral() - q).abs() < 1e-12 * q);

    // a duration shorter than the stop
    let d = 0.5 * stop;
    let s = setup(
        &ctx(),
        &case(
            "",
            &pressure_phase(&table, &format!("duration = {d}"), 1, 50),
            50,
        ),
    );
    let cyc = s.unwrap().inputs.cycle.unwrap();
    let ph = &cyc.phases[0];
    assert!((ph.end - d).abs() < 1e-12 * d);
    let vd = v0 - 0.5 * c * d * d;
    assert!((ph.speed_end - vd).abs() < 1e-12 * v0);
    let q = SIGMA * 0.5 * MASS * (v0 * v0 - vd * vd) / (2.0 * area);
    assert!((cyc.flux_integral() - q).abs() < 1e-12 * q);

    // ramp to t₁ then held: two intervals
    let th = 0.4 * stop;
    let held = format!("[[0.0, 0.0], [{th}, {}]]", k * th);
    let s = setup(
        &ctx(),
        &case("", &pressure_phase(&held, "to_kmph = 0.0", 1, 50), 50),
    );
    let cyc = s.unwrap().inputs.cycle.unwrap();
    assert_eq!(cyc.phases.len(), 2);
    let vh = v0 - 0.5 * c * th * th;
    let t_stop = th + vh / (c * th);
    assert!((cyc.phases[0].end - th).abs() < 1e-12 * th);
    assert!((cyc.phases[0].speed_end - vh).abs() < 1e-12 * v0);
    assert!(
        (cyc.end() - t_stop).abs() < 1e-12 * t_stop,
        "{} vs {t_stop}",
        cyc.end()
    );
    let t = 0.5 * (th + t_stop);
    assert!((cyc.phases[1].speed_at(t) - (vh - c * th * (t - th))).abs() < 1e-12 * v0);
    let q = SIGMA * 0.5 * MASS * v0 * v0 / (2.0 * area);
    assert!((cyc.flux_integral() - q).abs() < 1e-12 * q);
}

#[test]
fn bad_pressure_phases_name_the_key() {
    let good = case(
        "",
        &pressure_phase("[[0.0, 0.0], [1.0, 5e6]]", "to_kmph = 0.0", 1, 40),
        40,
    );
    setup(&ctx(), &good).unwrap();
    let k = "load.cycle.phases[0]";
    let cases: Vec<(&str, &str, String)> = vec![
        ("[1.0, 5e6]", "[1.0, -5e6]", format!("{k}.pressure[1]")),
        ("[1.0, 5e6]", "[1.0, nan]", format!("{k}.pressure[1]")),
        ("[1.0, 5e6]", "[1.0, inf]", format!("{k}.pressure[1]")),
        ("[1.0, 5e6]", "[0.0, 5e6]", format!("{k}.pressure[1]")),
        ("[[0.0, 0.0]", "[[0.5, 0.0]", format!("{k}.pressure[0]")),
        ("[[0.0, 0.0], [1.0, 5e6]]", "[]", format!("{k}.pressure")),
        (
            "pad_friction = 0.35",
            "pad_friction = 1.5",
            format!("{k}.pad_friction"),
        ),
        (
            "pad_friction = 0.35",
            "pad_friction = 0.0",
            format!("{k}.pad_friction"),
        ),
        ("pad_friction = 0.35\n", "", format!("{k}.pad_friction")),
        (
            "piston_area = 0.00080428",
            "piston_area = 0.0",
            format!("{k}.piston_area"),
        ),
        ("piston_area = 0.00080428\n", "", format!("{k}.piston_area")),
        ("discs = 1", "discs = 0", format!("{k}.discs")),
        ("discs = 1\n", "", format!("{k}.discs")),
        (
            "to_kmph = 0.0",
            "to_kmph = 0.0\nduration = 2.0",
            format!("{k}.duration"),
        ),
        ("to_kmph = 0.0", "", format!("{k}.duration")),
        ("to_kmph = 0.0", "to_kmph = 120.0", format!("{k}.to_kmph")),
        (
            "to_kmph = 0.0",
            "to_kmph = 0.0\ndeceleration = 2.0",
            format!("{k}.deceleration"),
        ),
        ("[1.0, 5e6]", "[1.0, 0.0]", format!("{k}.pressure")),
        (
            "speed_kmph = 100.0",
            "speed_kmph = 0.0",
            format!("{k}.kind"),
        ),
        (
            "k1 = 1.0",
            "k1 = 1.0\nrolling_radius = -0.3",
            "load.rolling_radius".into(),
        ),
    ];
    for (from, to, key) in cases {
        let text = good.replacen(from, to, 1);
        assert_ne!(text, good, "{from}");
        let (got, why) = key_of(&text);
        println!("{key}: {why}");
        // the parser names a non-finite number by its place in the row
        assert!(got.starts_with(&key), "{to}: {got}: {why}");
    }
    // a brake phase takes no pressure keys
    let brake =
        case("", FADE, 60).replacen("to_kmph = 0.0", "to_kmph = 0.0\npiston_area = 1e-3", 1);
    let (got, _) = key_of(&brake);
    assert_eq!(got, "load.cycle.phases[0].piston_area");
}

/// A stop, as a single-stop case or as a duty cycle (the stop, then `cool` s of cooling
/// in 20 steps), with the stress pass at `times`.
fn stress_case(cycle: Option<f64>, times: &str) -> String {
    let load = match cycle {
        None => String::new(),
        Some(cool) => format!(
            "[load.cycle]\n[[load.cycle.phases]]\nkind = \"brake\"\nto_kmph = 0.0\nsteps = 100\n\
             [[load.cycle.phases]]\nkind = \"cool\"\nduration = {cool}\nsteps = 20\n"
        ),
    };
    let steps = if cycle.is_some() { "" } else { "steps = 100" };
    format!(
        r#"
name = "duty-stress"
model = "strip2d"
geometry = "planar"
initial_temperature = 300.0

[disc]
inner_radius = {R1}
outer_radius = {R2}
half_thickness = {L}
material = "cast_iron"

[pad]
inner_radius = {R1}
outer_radius = {R2}

[load]
model = "vehicle"
mass = {MASS}
speed_kmph = 100.0
deceleration = 5.0
k1 = 1.0
partition = {SIGMA}
{load}

[convection]
film_coefficient = {H0}
ambient = 300.0

[time]
{steps}
output_every = 100000

[mesh]
radial_elements = 4
axial_elements = 2

[stress]
enabled = true
times = {times}
"#
    )
}

fn run_with_stress(
    text: &str,
) -> (
    ThermalSetup,
    ThermalResult,
    cases::thermal::stress::StressOutputs,
) {
    let s = setup(&ctx(), text).unwrap_or_else(|e| panic!("{e}"));
    let mut plan = cases::thermal::stress::prepare(&ctx(), &s)
        .unwrap_or_else(|e| panic!("{e}"))
        .expect("stress enabled");
    let mut r = run_thermal(&ctx(), &s).unwrap_or_else(|e| panic!("{e}"));
    let out = cases::thermal::stress::stress_pass(&ctx(), &s, &mut r, &mut plan, None)
        .unwrap_or_else(|e| panic!("{e}"));
    (s, r, out)
}

#[test]
fn stress_with_a_cycle_matches_the_single_stop() {
    let stop = 100.0 / 3.6 / 5.0;
    let (_, single, s_out) = run_with_stress(&stress_case(None, r#"["peak", "stop", 2.0]"#));
    let (_, cyc, c_out) =
        run_with_stress(&stress_case(Some(10.0), r#"["peak", "stop", 2.0, 12.0]"#));
    assert!(cyc.duty.is_some());
    let (st, ct) = (&s_out.summary.times, &c_out.summary.times);
    assert_eq!(
        st.len(),
        3,
        "{:?}",
        st.iter().map(|x| x.time).collect::<Vec<_>>()
    );
    assert_eq!(
        ct.len(),
        4,
        "{:?}",
        ct.iter().map(|x| x.time).collect::<Vec<_>>()
    );
    // over the stop the two runs are the same computation
    for (a, b) in st.iter().zip(ct) {
        let (va, vb) = (a.max_von_mises.value, b.max_von_mises.value);
        println!(
            "t = {:.6} s / {:.6} s: von Mises {va:.6e} / {vb:.6e} Pa",
            a.time, b.time
        );
        assert!(
            (a.time - b.time).abs() < 1e-12 * stop,
            "{} vs {}",
            a.time,
            b.time
        );
        assert!((va - vb).abs() <= 1e-9 * va.abs().max(1.0), "{va} vs {vb}");
        assert!(va > 1e4, "a stop heats the strip unevenly: {va} Pa");
    }
    assert!(
        (st[2].time - stop).abs() < 1e-12 * stop,
        "stop at {}",
        st[2].time
    );
    // 12 s lies in the cooling phase, on its grid stop + k · 0.5 s: k = 13
    let want = stop + 13.0 * 0.5;
    let last = &ct[3];
    assert!((last.time - want).abs() < 1e-9, "{} vs {want}", last.time);
    let stored = cyc.fields.iter().find(|f| (f.1 - want).abs() < 1e-9);
    assert!(
        stored.is_some_and(|f| f.0 == 113),
        "the field of step 113 is kept"
    );
    // cooling relaxes the gradient: less stress than at the peak
    assert!(last.max_von_mises.value < ct[0].max_von_mises.value.max(ct[1].max_von_mises.value));
    assert!((single.max_value - cyc.max_value).abs() < 1e-9 * single.max_value);
}
