//! Temperature-dependent elastic constants E(T) and instantaneous α(T) in the stress
//! pass (Boley & Weiner, *Theory of Thermal Stresses*, ch. 1: ε_th = ∫_{T_ref}^{T} α dτ;
//! Timoshenko & Goodier ch. 13 for the restrained cases).
//!
//! Tables (made up for the test, piecewise linear, not a material's data):
//! α = [[300 K, 9e-6], [500 K, 11e-6], [800 K, 13.4e-6]] 1/K,
//! E = [[300 K, 1.1e11], [800 K, 0.6e11]] Pa, ν = 0.3, T_ref = 320 K (between rows).
//! Hand integrals (α linear on each segment, so the trapezoid is exact; clamped beyond):
//! - T = 450 K: ∫_{320}^{450} (9e-6 + 1e-8 (τ − 300)) dτ = 1.17e-3 + 0.5e-8 (150² − 20²)
//!   = 1.2805e-3; E(450) = 1.1e11 − 0.5e11 · 150/500 = 0.95e11 Pa;
//! - T = 900 K (above the table: α = 13.4e-6, E = 0.6e11 held):
//!   ∫_{320}^{500} = 1.818e-3, ∫_{500}^{800} (11e-6 + 0.8e-8 (τ − 500)) dτ = 3.66e-3,
//!   ∫_{800}^{900} = 1.34e-3: ε_th = 6.818e-3.
//!
//! Checks: (1) a minimally supported Hex20 block and an axisymmetric strip at uniform T
//! are stress-free and expand by u = ε_th(T) x (E(T) must not matter); (2) a plane stress bar held at both ends
//! carries σ_xx = −E(T) ε_th(T), a Hex20 block held on all faces and a plane strain strip
//! held on all edges −E(T) ε_th/(1 − 2ν) (σ_zz of plane strain too);
//! (3) patch: a linear temperature field with a strongly varying E(T) and constant α is
//! stress-free, u = α[ΔT x − ½|x|² g] (the refactorised K at E(T_q) is still exact);
//! (4) bad tables are refused naming the key and row.
//! Tolerance: every exact field lies in the FE space (constant or quadratic), so only
//! round-off remains: 1e-9 relative on stresses and displacements (1e-6 of E ε_th for
//! the stresses that vanish).

use crate::stress_common::*;
use solver::elastic::{Constraint, ElasticMaterial, ElasticSolver, ElasticTables, Idealisation};
use validation::analytic::restrained::free_expansion_linear_rise;

const T_REF: f64 = 320.0;
/// (T, ε_th from T_REF, E(T)) from the hand integrals of the header.
const POINTS: [(f64, f64, f64); 2] = [(450.0, 1.2805e-3, 0.95e11), (900.0, 6.818e-3, 0.6e11)];

/// E₀ and α₀ are deliberately different from the tables: with a table they are unused
/// (E₀ only scales the setup's factorisation).
const BASE: ElasticMaterial = ElasticMaterial {
    young: 2.0e11,
    poisson: 0.3,
    expansion: 1.0e-6,
};

fn tables() -> ElasticTables {
    ElasticTables {
        young: Some(vec![[300.0, 1.1e11], [800.0, 0.6e11]]),
        expansion: Some(vec![[300.0, 9e-6], [500.0, 11e-6], [800.0, 13.4e-6]]),
    }
}

fn block_with_supports() -> (mesh::Mesh, Vec<Constraint>) {
    let l = [0.03, 0.02, 0.01];
    let mut mesh = hex20_block(l, [3, 2, 2]);
    node_set_at(&mut mesh, "xaxis", [l[0], 0.0, 0.0]);
    let cons = vec![
        Constraint::component("z0", 2, 0.0),
        Constraint::component("origin", 0, 0.0),
        Constraint::component("origin", 1, 0.0),
        Constraint::component("xaxis", 1, 0.0),
    ];
    (mesh, cons)
}

#[test]
fn hex20_block_expands_by_the_integral_of_alpha() {
    let (mesh, cons) = block_with_supports();
    let mut s =
        ElasticSolver::with_tables(&mesh, Idealisation::Solid, BASE, tables(), &cons, 3).unwrap();
    for (t, eps, e) in POINTS {
        let f = s.solve(&vec![t; mesh.num_nodes()], T_REF).unwrap();
        let mut worst_u: f64 = 0.0;
        for (p, u) in f.displacement.iter().enumerate() {
            let x = mesh.coords[p];
            worst_u = (0..3).fold(worst_u, |w, k| w.max((u[k] - eps * x[k]).abs()));
        }
        let stress = max_stress(&f);
        println!(
            "T = {t} K: u_x(L) = {:.6e} m (want {:.6e}), max |u − u_exact| / (ε L) = {:.2e}, \
             max stress / (E ε) = {:.2e}",
            f.displacement[mesh.node_sets["xaxis"][0]][0],
            eps * 0.03,
            worst_u / (eps * 0.03),
            stress / (e * eps)
        );
        assert!(worst_u < 1e-9 * eps * 0.03, "T = {t}: {worst_u:e}");
        assert!(stress < 1e-6 * e * eps, "T = {t}: {stress:e}");
    }
}

/// Axisymmetric strip, the mid-plane (x = h) held axially: u_r = ε_th r,
/// u_x = ε_th (x − h), stress free (the hoop strain u_r/r = ε_th too).
#[test]
fn axisymmetric_strip_expands_by_the_integral_of_alpha() {
    let h = 0.006;
    let mesh = strip_mesh(0.04, 0.125, h, 6, 2);
    let cons = [Constraint::component("mid_plane", 1, 0.0)];
    let ideal = Idealisation::Axisymmetric;
    let mut s = ElasticSolver::with_tables(&mesh, ideal, BASE, tables(), &cons, 3).unwrap();
    for (t, eps, e) in POINTS {
        let f = s.solve(&vec![t; mesh.num_nodes()], T_REF).unwrap();
        let mut worst_u: f64 = 0.0;
        for (p, u) in f.displacement.iter().enumerate() {
            let x = mesh.coords[p];
            worst_u = worst_u
                .max((u[0] - eps * x[0]).abs())
                .max((u[1] - eps * (x[1] - h)).abs());
        }
        let stress = max_stress(&f);
        println!(
            "axisymmetric T = {t} K: max |u − u_exact| / (ε b) = {:.2e}, max stress / (E ε) = {:.2e}",
            worst_u / (eps * 0.125),
            stress / (e * eps)
        );
        assert!(worst_u < 1e-9 * eps * 0.125, "T = {t}: {worst_u:e}");
        assert!(stress < 1e-6 * e * eps, "T = {t}: {stress:e}");
    }
}

#[test]
fn restrained_bar_and_block_carry_e_of_t() {
    // plane stress bar r ∈ [40, 125] mm, both rims held radially, one node axially
    let mut bar = strip_mesh(0.04, 0.125, 0.006, 6, 2);
    node_set_at(&mut bar, "one", [0.08, 0.006, 0.0]);
    let bar_cons = [
        Constraint::component("inner_rim", 0, 0.0),
        Constraint::component("outer_rim", 0, 0.0),
        Constraint::component("one", 1, 0.0),
    ];
    let ideal = Idealisation::PlaneStress { thickness: 0.01 };
    let mut sb = ElasticSolver::with_tables(&bar, ideal, BASE, tables(), &bar_cons, 3).unwrap();
    // Hex20 block held normal to all six faces
    let block = hex20_block([0.03, 0.02, 0.01], [3, 2, 2]);
    let faces = ["x0", "x1", "y0", "y1", "z0", "z1"];
    let block_cons: Vec<Constraint> = faces
        .iter()
        .enumerate()
        .map(|(i, f)| Constraint::component(f, i / 2, 0.0))
        .collect();
    let mut sk =
        ElasticSolver::with_tables(&block, Idealisation::Solid, BASE, tables(), &block_cons, 3)
            .unwrap();
    for (t, eps, e) in POINTS {
        let f = sb.solve(&vec![t; bar.num_nodes()], T_REF).unwrap();
        let want = -e * eps;
        let mut worst: f64 = 0.0;
        for st in &f.nodal_stress {
            worst = worst.max((st[0] - want).abs());
            worst = st[1..].iter().fold(worst, |w, v| w.max(v.abs()));
        }
        println!(
            "bar T = {t} K: σ_xx = {:.6e} Pa (want −E(T) ε_th = {want:.6e}), max error / |σ| = {:.2e}",
            f.nodal_stress[0][0],
            worst / want.abs()
        );
        assert!(worst < 1e-9 * want.abs(), "bar T = {t}: {worst:e}");
        let f = sk.solve(&vec![t; block.num_nodes()], T_REF).unwrap();
        let want = -e * eps / (1.0 - 2.0 * BASE.poisson);
        let mut worst: f64 = 0.0;
        for st in &f.nodal_stress {
            worst = st[..3].iter().fold(worst, |w, v| w.max((v - want).abs()));
            worst = st[3..].iter().fold(worst, |w, v| w.max(v.abs()));
        }
        println!(
            "block T = {t} K: σ_xx = {:.6e} Pa (want −E ε/(1−2ν) = {want:.6e}), max error / |σ| = {:.2e}",
            f.nodal_stress[0][0],
            worst / want.abs()
        );
        assert!(worst < 1e-9 * want.abs(), "block T = {t}: {worst:e}");
    }
}

/// Plane strain strip held normal to all four edges: σ_rr = σ_axial = σ_zz =
/// −E(T) ε_th/(1 − 2ν) (σ_zz = ν(σ_rr + σ_axial) − E(T) ε_th, with E(T) not E₀).
#[test]
fn plane_strain_held_on_all_edges_uses_e_of_t_out_of_plane() {
    let mesh = strip_mesh(0.04, 0.125, 0.006, 6, 2);
    let cons = [
        Constraint::component("inner_rim", 0, 0.0),
        Constraint::component("outer_rim", 0, 0.0),
        Constraint::component("friction_face", 1, 0.0),
        Constraint::component("mid_plane", 1, 0.0),
    ];
    let ideal = Idealisation::PlaneStrain { thickness: 0.01 };
    let mut s = ElasticSolver::with_tables(&mesh, ideal, BASE, tables(), &cons, 3).unwrap();
    for (t, eps, e) in POINTS {
        let f = s.solve(&vec![t; mesh.num_nodes()], T_REF).unwrap();
        let want = -e * eps / (1.0 - 2.0 * BASE.poisson);
        let mut worst: f64 = 0.0;
        for st in &f.nodal_stress {
            worst = st[..3].iter().fold(worst, |w, v| w.max((v - want).abs()));
            worst = st[3..].iter().fold(worst, |w, v| w.max(v.abs()));
        }
        println!(
            "plane strain T = {t} K: σ_zz = {:.6e} Pa (want {want:.6e}), max error / |σ| = {:.2e}",
            f.nodal_stress[0][2],
            worst / want.abs()
        );
        assert!(worst < 1e-9 * want.abs(), "T = {t}: {worst:e}");
    }
}

/// ΔT = ΔT₀ + g x over the 30 mm block spans 360–450 K, E(T) falls by 9 % across it.
#[test]
fn linear_temperature_patch_with_e_table_is_stress_free() {
    let (mesh, cons) = block_with_supports();
    let alpha = 9e-6;
    let m = ElasticMaterial {
        expansion: alpha,
        ..BASE
    };
    let only_e = ElasticTables {
        young: tables().young,
        expansion: None,
    };
    let (dt0, g) = (40.0, [3000.0, 0.0, 0.0]);
    let temps: Vec<f64> = mesh
        .coords
        .iter()
        .map(|x| T_REF + dt0 + g[0] * x[0])
        .collect();
    let mut s =
        ElasticSolver::with_tables(&mesh, Idealisation::Solid, m, only_e, &cons, 3).unwrap();
    let f = s.solve(&temps, T_REF).unwrap();
    let scale = 1.0e11 * alpha * (dt0 + g[0] * 0.03);
    let mut worst_u: f64 = 0.0;
    for (p, u) in f.displacement.iter().enumerate() {
        let want = free_expansion_linear_rise(alpha, dt0, g, mesh.coords[p]);
        worst_u = (0..3).fold(worst_u, |w, k| w.max((u[k] - want[k]).abs()));
    }
    let u_scale = alpha * (dt0 + g[0] * 0.03) * 0.03;
    println!(
        "linear T with E(T): max stress / (E α ΔT) = {:.2e}, max |u − u_exact| / u = {:.2e}",
        max_stress(&f) / scale,
        worst_u / u_scale
    );
    assert!(max_stress(&f) < 1e-6 * scale);
    assert!(worst_u < 1e-9 * u_scale);
}

#[test]
fn bad_tables_are_refused_naming_the_key() {
    let (mesh, cons) = block_with_supports();
    let cases = [
        (
            ElasticTables {
                young: Some(vec![[500.0, 1e11], [400.0, 9e10]]),
                expansion: None,
            },
            "tables.young_modulus[1]",
        ),
        (
            ElasticTables {
                young: Some(vec![[300.0, 0.0]]),
                expansion: None,
            },
            "tables.young_modulus[0]",
        ),
        (
            ElasticTables {
                young: None,
                expansion: Some(vec![[300.0, 9e-6], [400.0, f64::NAN]]),
            },
            "tables.thermal_expansion[1]",
        ),
    ];
    for (t, key) in cases {
        let msg = ElasticSolver::with_tables(&mesh, Idealisation::Solid, BASE, t, &cons, 3)
            .err()
            .expect("refused")
            .to_string();
        println!("{msg}");
        assert!(msg.contains(key), "{msg}");
    }
}

/// The tables through the case pipeline (schema → resolve → stress plan → solve): an
/// isothermal planar strip2d plate (k = 1e4 W/(m K), initial 450 K, a negligible flux of
/// 1 W/m² for 1 ms: the rise is below 1e-9 K), its disc material `cast_iron` with the
/// header's E and α tables inline, `stress.reference_temperature` = 320 K and both rims
/// held radially: a bar at σ_rr = −E(450) ε_th(450) = −1.216475e8 Pa everywhere (the
/// library's constants E = 1e11, α = 9e-6 would give −1.17e8). The thermal solve stays
/// on the linear path (E and α tables do not enter it). A table not increasing in T is
/// an input error naming the file and the dotted key.
#[test]
fn case_with_elastic_tables_runs_through_the_pipeline() {
    use cases::thermal::{run_thermal, setup, stress};
    use cases::{CaseContext, CaseError};
    let ctx = CaseContext {
        file: "tables.toml".into(),
        out_dir: "unused".into(),
    };
    let case = |young: &str| {
        format!(
            r#"
name = "elastic-tables"
model = "strip2d"
geometry = "planar"
initial_temperature = 450.0

[disc]
inner_radius = 0.040
outer_radius = 0.125
half_thickness = 0.003
material = {{ base = "cast_iron", conductivity = 1e4, tables = {{ young_modulus = {young}, thermal_expansion = [[300.0, 9e-6], [500.0, 11e-6], [800.0, 13.4e-6]] }} }}

[pad]
inner_radius = 0.040
outer_radius = 0.125

[load]
model = "flux"
peak_flux = 1.0
duration = 0.001

[convection]
film_coefficient = 0.0

[time]
end = 0.002
steps = 2

[mesh]
radial_elements = 4
axial_elements = 1

[stress]
enabled = true
reference_temperature = 320.0
times = ["stop"]

[[stress.constraints]]
set = "inner_rim"
component = "r"

[[stress.constraints]]
set = "outer_rim"
component = "r"

[[stress.constraints]]
set = "mid_plane"
component = "axial"
"#
        )
    };
    let s = setup(&ctx, &case("[[300.0, 1.1e11], [800.0, 0.6e11]]")).unwrap();
    assert!(!s.inputs.disc.is_temperature_dependent());
    let mut plan = stress::prepare(&ctx, &s).unwrap().expect("stress enabled");
    let mut result = run_thermal(&ctx, &s).unwrap();
    let out = stress::stress_pass(&ctx, &s, &mut result, &mut plan, None).unwrap();
    let want = 1.216475e8; // von Mises of the uniaxial −E(T) ε_th
    let got = out.summary.max_von_mises.value;
    println!("case: max von Mises {got:.7e} Pa (want {want:.7e})");
    assert!((got - want).abs() < 1e-6 * want, "{got}");
    let bad = setup(&ctx, &case("[[500.0, 1.1e11], [400.0, 0.6e11]]"));
    match bad {
        Err(CaseError::Input { file, key, reason }) => {
            println!("{key}: {reason}");
            assert_eq!(file.to_str(), Some("tables.toml"));
            assert!(key.contains("tables.young_modulus[1]"), "{key}: {reason}");
        }
        Err(other) => panic!("expected an input error, got {other}"),
        Ok(_) => panic!("expected an input error"),
    }
}
