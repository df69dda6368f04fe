//! The seed's two paths for the motorcycle bounce–pitch response must agree (docs/physics.md#dynamics):
//! the ANSYS-style frame (COMBIN14 + BEAM3 + MASS21, `frame2d`) and the MATLAB/Simulink
//! 2-DOF ODEs (`bounce_pitch`), on the seed's load steps (Mz from 3 s, curb force from
//! 7 s, end 10 s, Δt 0.01 s), with gravity and a static start.
//!
//! Checks:
//! 1. stiff beams (EI = 2.1e11 N m²: beam flexibility ≈ 1e-8 of the suspension's): frame
//!    UY/ROTZ of the CG == ODE y/θ, max difference < 1e-6 of the peak, also for the
//!    suspension forces and the rigid (quasi-static) tyre reactions;
//! 2. Guyan-reduced (masters UY, ROTZ at node 3) == full: without dampers (all mass on the
//!    masters) to round-off (< 1e-9); with the seed's dampers on the slave nodes 2 and 4 the difference is
//!    the condensation error, which must fall ∝ 1/EI (10× stiffer beam → ≈ 10× smaller);
//! 3. static limits (balanced K_f L_f = K_r L_r, long load steps): θ → Mz/(K_f L_f² + K_r L_r²)
//!    after the moment step, y → F_y/(K_f + K_r) after the force step, to 1e-9 (ODE) and
//!    2e-6 (frame with I = 1e-2 m⁴: beam flexibility ≈ 6e-7 of the suspension).

use cases::dynamics::bounce_pitch::{analyse_bp, build_bp_model, parse_bounce_pitch};
use cases::dynamics::frame2d::{analyse_frame, build_frame_model, parse_frame2d, FrameResults};
use validation::dynamics_ref::ctx;

const LF: f64 = 0.8356;
const LR: f64 = 0.49439;
const KF: f64 = 6686.0;
const KR: f64 = 11300.0;

struct P {
    cf: f64,
    cr: f64,
    kr: f64,
    lr: f64,
    t2: f64,
    t3: f64,
    dt: f64,
    gravity: f64,
}

const SEED: P = P {
    cf: 319.0,
    cr: 398.0,
    kr: KR,
    lr: LR,
    t2: 7.0,
    t3: 10.0,
    dt: 0.01,
    gravity: 9.81,
};

fn frame_text(p: &P, beam_i: f64, method: &str) -> String {
    let (cf, cr, kr, lr) = (p.cf, p.cr, p.kr, p.lr);
    let x4 = LF + lr;
    format!(
        r#"
name = "moto_frame"
model = "frame2d"
gravity = {g}
nodes = [
  {{ id = 1, x = 0.0, y = 0.0 }}, {{ id = 2, x = 0.0, y = 0.622 }}, {{ id = 3, x = {LF}, y = 0.622 }},
  {{ id = 4, x = {x4}, y = 0.622 }}, {{ id = 5, x = {x4}, y = 0.0 }},
]
elements = [
  {{ id = 1, type = "spring_damper", nodes = [1, 2], stiffness = {KF}, damping = {cf} }},
  {{ id = 2, type = "spring_damper", nodes = [5, 4], stiffness = {kr}, damping = {cr} }},
  {{ id = 3, type = "beam", nodes = [2, 3], youngs_modulus = 2.1e11, area = 1.0, inertia = {beam_i} }},
  {{ id = 4, type = "beam", nodes = [3, 4], youngs_modulus = 2.1e11, area = 1.0, inertia = {beam_i} }},
  {{ id = 5, type = "mass", node = 3, mass = 191.0, rotary_inertia = 335.0 }},
]
constraints = [{{ node = 1, dofs = ["ALL"] }}, {{ node = 5, dofs = ["ALL"] }}, {{ node = 3, dofs = ["UX"] }}]
[[load_steps]]
end_time = 3.0
time_step = {dt}
[[load_steps]]
end_time = {t2}
time_step = {dt}
loads = [{{ node = 3, dof = "ROTZ", value = 386.2 }}]
[[load_steps]]
end_time = {t3}
time_step = {dt}
loads = [{{ node = 3, dof = "UY", value = 1534.2 }}]
[transient]
method = "{method}"
masters = [{{ node = 3, dof = "UY" }}, {{ node = 3, dof = "ROTZ" }}]
frame_every = 0
"#,
        g = p.gravity,
        dt = p.dt,
        t2 = p.t2,
        t3 = p.t3,
    )
}

/// The frame case with its output list (a top-level array, so it goes before the tables).
fn frame_case(p: &P, beam_i: f64, method: &str) -> String {
    let t = frame_text(p, beam_i, method);
    let outputs = r#"outputs = [
  { name = "UY", kind = "dof", node = 3, dof = "UY" },
  { name = "ROTZ", kind = "dof", node = 3, dof = "ROTZ" },
  { name = "front", kind = "element", element = 1, component = "force", scale = -1.0 },
  { name = "rear", kind = "element", element = 2, component = "force", scale = -1.0 },
  { name = "front_rigid", kind = "reaction", node = 1, dof = "UY", response = "quasi_static" },
  { name = "rear_rigid", kind = "reaction", node = 5, dof = "UY", response = "quasi_static" },
]
"#;
    let i = t.find("[[load_steps]]").unwrap();
    format!("{}{}{}", &t[..i], outputs, &t[i..])
}

fn ode_case(p: &P) -> String {
    format!(
        r#"
name = "moto_ode"
model = "bounce_pitch"
gravity = {g}
[body]
mass = 191.0
inertia = 335.0
[[supports]]
name = "front"
x = -{LF}
stiffness = {KF}
damping = {cf}
[[supports]]
name = "rear"
x = {lr}
stiffness = {kr}
damping = {cr}
[[load_steps]]
end_time = 3.0
time_step = {dt}
[[load_steps]]
end_time = {t2}
time_step = {dt}
pitch_moment = 386.2
[[load_steps]]
end_time = {t3}
time_step = {dt}
vertical_force = 1534.2
"#,
        g = p.gravity,
        cf = p.cf,
        cr = p.cr,
        kr = p.kr,
        lr = p.lr,
        dt = p.dt,
        t2 = p.t2,
        t3 = p.t3,
    )
}

fn frame(p: &P, beam_i: f64, method: &str) -> FrameResults {
    let dir = tempfile::tempdir().unwrap();
    let cx = ctx(dir.path(), "moto_frame");
    let c = parse_frame2d(&cx, frame_case(p, beam_i, method).parse().unwrap())
        .unwrap_or_else(|e| panic!("{e}"));
    let m = build_frame_model(&cx, &c).unwrap_or_else(|e| panic!("{e}"));
    analyse_frame(&cx, &c, &m).unwrap_or_else(|e| panic!("{e}"))
}

fn ode(p: &P) -> cases::dynamics::bounce_pitch::BpResults {
    let dir = tempfile::tempdir().unwrap();
    let cx = ctx(dir.path(), "moto_ode");
    let c = parse_bounce_pitch(&cx, ode_case(p).parse().unwrap()).unwrap_or_else(|e| panic!("{e}"));
    let m = build_bp_model(&cx, &c).unwrap_or_else(|e| panic!("{e}"));
    analyse_bp(&cx, &c, &m).unwrap_or_else(|e| panic!("{e}"))
}

/// max |a − b| / max |a| of two columns.
fn rel(a: &[Vec<f64>], ja: usize, b: &[Vec<f64>], jb: usize) -> f64 {
    assert_eq!(a.len(), b.len());
    let d = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x[ja] - y[jb]).abs())
        .fold(0.0, f64::max);
    let s = a.iter().map(|x| x[ja].abs()).fold(0.0, f64::max);
    d / s
}

#[test]
fn frame_equals_ode_with_stiff_beams() {
    let f = frame(&SEED, 1.0, "full");
    let o = ode(&SEED);
    let fr = &f.full.as_ref().unwrap().history.rows;
    let or = &o.history.rows;
    // frame columns: time UY ROTZ front rear front_rigid rear_rigid
    // ode columns: time y theta front_force front_force_rigid rear_force rear_force_rigid …
    let pairs = [
        ("UY/y", 1, 1),
        ("ROTZ/theta", 2, 2),
        ("front force", 3, 3),
        ("rear force", 4, 5),
        ("front rigid", 5, 4),
        ("rear rigid", 6, 6),
    ];
    for (what, ja, jb) in pairs {
        let r = rel(fr, ja, or, jb);
        eprintln!("frame vs ODE, {what}: max rel difference {r:.3e}");
        assert!(r < 1e-6, "{what}: {r}");
    }
    // the histories are not trivially equal: the moment step moves θ by ~0.05 rad
    let th_max = or.iter().map(|r| r[2].abs()).fold(0.0, f64::max);
    assert!(th_max > 0.04, "{th_max}");
}

#[test]
fn guyan_equals_full() {
    // no dampers: M and K condensation exact (all mass on the masters)
    let undamped = P {
        cf: 0.0,
        cr: 0.0,
        ..SEED
    };
    let r = frame(&undamped, 1e-4, "both");
    let d0 = r.guyan_rel_diff.unwrap();
    eprintln!("Guyan vs full, no dampers, seed beam I = 1e-4 m⁴: {d0:.3e}");
    assert!(d0 < 1e-9, "{d0}");
    // seed dampers sit on slave nodes 2 and 4: condensation error ∝ beam flexibility
    let d1 = frame(&SEED, 1e-4, "both").guyan_rel_diff.unwrap();
    let d2 = frame(&SEED, 1e-3, "both").guyan_rel_diff.unwrap();
    let d3 = frame(&SEED, 1.0, "both").guyan_rel_diff.unwrap();
    eprintln!("Guyan vs full with dampers: I = 1e-4: {d1:.3e}, I = 1e-3: {d2:.3e} (ratio {:.2}), I = 1: {d3:.3e}", d1 / d2);
    assert!(d1 < 1e-4 && d1 > 1e-7, "{d1}");
    assert!((d1 / d2 - 10.0).abs() < 1.0, "ratio {}", d1 / d2);
    assert!(d3 < 1e-6, "{d3}");
}

#[test]
fn static_limits() {
    let kr_bal = KF * LF / LR; // K_f L_f = K_r L_r
    let p = P {
        kr: kr_bal,
        t2: 63.0,
        t3: 123.0,
        gravity: 0.0,
        ..SEED
    };
    let theta_s = 386.2 / (KF * LF * LF + kr_bal * LR * LR);
    let y_s = 1534.2 / (KF + kr_bal);
    let at = |rows: &[Vec<f64>], t: f64, j: usize| {
        rows.iter().find(|r| (r[0] - t).abs() < 1e-9).unwrap()[j]
    };
    let o = ode(&p);
    let (th, y0, y) = (
        at(&o.history.rows, 63.0, 2),
        at(&o.history.rows, 63.0, 1),
        at(&o.history.rows, 123.0, 1),
    );
    let e = [
        ((th - theta_s) / theta_s).abs(),
        (y0 / y_s).abs(),
        ((y - y_s) / y_s).abs(),
    ];
    eprintln!("static limits (ODE): θ {th:.10} vs {theta_s:.10}, y after Mz {y0:.2e}, y {y:.10} vs {y_s:.10}; rel {:?}", e.map(|x| format!("{x:.2e}")));
    assert!(e.iter().all(|&x| x < 1e-9), "{e:?}");
    let f = frame(&p, 1e-2, "full");
    let fr = &f.full.unwrap().history.rows;
    let (th, y) = (at(fr, 63.0, 2), at(fr, 123.0, 1));
    let e = [((th - theta_s) / theta_s).abs(), ((y - y_s) / y_s).abs()];
    eprintln!(
        "static limits (frame, I = 1e-2): rel {:?}",
        e.map(|x| format!("{x:.2e}"))
    );
    assert!(e.iter().all(|&x| x < 2e-6), "{e:?}");
}
