//! The `[stress]` case glue (`cases::stress`): bad input gives errors naming the file, the
//! key and the allowed values before anything is solved; the documented default
//! constraints make the strip (plane stress, axisymmetric) and the 60° Hex20 sector
//! statically admissible, checked by free expansion (stress below 1e-6·EαΔT,
//! u = αΔT (x − x₀)); the sector's skew cut-face constraint (dof rotation) is validated
//! against the Timoshenko–Goodier thin disc (sector of a 2 mm disc, no holes, tolerance
//! 1 % of max|σ_θ| on a coarse unstructured mesh of 6 mm cells; measured 0.59 %).

use crate::stress_common::*;
use cases::thermal::elastic::{prepare, StressArrays, StressPlan};
use cases::thermal::schema::{StressSection, StressTime as TimeSpec};
use cases::{CaseContext, CaseError};
use mesh::sector::{sector, SectorSpec};
use solver::mapping::Geometry;
use validation::analytic::ThinDiscThermalStress;

fn ctx() -> CaseContext {
    CaseContext {
        file: "laden_disc.toml".into(),
        out_dir: "out".into(),
    }
}

fn cast_iron() -> materials::Material {
    materials::library("cast_iron").unwrap()
}

/// Parse the body of a `[stress]` table through the case parser (errors keyed `stress.…`).
fn parsed(text: &str) -> Result<StressSection, CaseError> {
    let table = cases::parse::parse_toml(&ctx(), text)?;
    cases::parse::from_table(&ctx(), "stress", table)
}

/// A valid `[stress]` table body.
fn section(text: &str) -> StressSection {
    parsed(text).expect("valid [stress] table")
}

fn input_error(r: Result<impl Sized, CaseError>) -> (String, String) {
    match r {
        Err(CaseError::Input { file, key, reason }) => {
            assert_eq!(file.to_str(), Some("laden_disc.toml"));
            (key, reason)
        }
        Err(other) => panic!("expected an input error, got {other}"),
        Ok(_) => panic!("expected an input error, got Ok"),
    }
}

const PLANAR: Geometry = Geometry::Planar { thickness: 0.01 };

#[test]
fn bad_input_names_the_key_and_the_allowed_values() {
    let mesh = strip_mesh(0.04, 0.125, 0.006, 6, 2);
    let on = section("enabled = true");
    // missing elastic constants
    let pad = materials::library("pad").unwrap();
    let (key, reason) = input_error(prepare(&ctx(), &on, &mesh, PLANAR, &pad, 300.0));
    assert!(
        key == "stress.enabled" && reason.contains("young_modulus") && reason.contains("pad"),
        "{key}: {reason}"
    );
    // ν ≥ 0.5
    let mut rubber = cast_iron();
    rubber.poisson_ratio = Some(0.5);
    let (key, reason) = input_error(prepare(&ctx(), &on, &mesh, PLANAR, &rubber, 300.0));
    assert!(
        key.contains("poisson_ratio") && reason.contains("(-1, 0.5)"),
        "{key}: {reason}"
    );
    // unknown set, bad component
    let s = section(
        "enabled = true\n[[constraints]]\nset = 'mid_plane'\ncomponent = 'axial'\n[[constraints]]\nset = 'hub'\ncomponent = 'r'\n",
    );
    let (key, reason) = input_error(prepare(&ctx(), &s, &mesh, PLANAR, &cast_iron(), 300.0));
    assert!(
        key == "stress.constraints[1].set"
            && reason.contains("hub")
            && reason.contains("inner_rim"),
        "{key}: {reason}"
    );
    let s = section("enabled = true\n[[constraints]]\nset = 'mid_plane'\ncomponent = 'z'\n");
    let (key, reason) = input_error(prepare(&ctx(), &s, &mesh, PLANAR, &cast_iron(), 300.0));
    assert!(
        key == "stress.constraints[0].component" && reason.contains("\"axial\""),
        "{key}: {reason}"
    );
    // idealisation and time names
    // (keywords are typed: a wrong one is refused by the parser, with the same key)
    let (key, reason) = input_error(
        parsed("enabled = true\nidealisation = 'shell'")
            .and_then(|s| prepare(&ctx(), &s, &mesh, PLANAR, &cast_iron(), 300.0)),
    );
    assert!(
        key == "stress.idealisation" && reason.contains("plane_strain"),
        "{key}: {reason}"
    );
    let (key, reason) = input_error(
        parsed("enabled = true\ntimes = ['peak', 'end']")
            .and_then(|s| prepare(&ctx(), &s, &mesh, PLANAR, &cast_iron(), 300.0)),
    );
    assert!(
        key == "stress.times[1]" && reason.contains("\"stop\""),
        "{key}: {reason}"
    );
    // a rigid-body mode left free by explicit constraints: named, before any solve
    let s = section("enabled = true\n[[constraints]]\nset = 'mid_plane'\ncomponent = 'axial'\n");
    let (key, reason) = input_error(prepare(&ctx(), &s, &mesh, PLANAR, &cast_iron(), 300.0));
    assert!(
        key == "stress.constraints" && reason.contains("translation along coordinate 0"),
        "{key}: {reason}"
    );
    // unknown keys are rejected by the schema
    let e =
        cases::parse::parse_case::<StressSection>(&ctx(), "enabled = true\nreference_temp = 3.0")
            .unwrap_err();
    assert!(e.to_string().contains("reference_temp"), "{e}");
    // times outside the thermal run
    let s = section("enabled = true\ntimes = [2.0, 'peak', 99.0]");
    let plan = prepare(&ctx(), &s, &mesh, PLANAR, &cast_iron(), 300.0).unwrap();
    let (key, reason) = input_error(plan.resolve_times(&ctx(), &[0.0, 5.0, 10.0], 4.0, 10.0, 10.0));
    assert!(
        key == "stress.times[2]" && reason.contains("outside the thermal run"),
        "{key}: {reason}"
    );
}

#[test]
fn times_resolve_sorted_and_distinct() {
    let mesh = strip_mesh(0.04, 0.125, 0.006, 4, 1);
    let s = section("enabled = true\ntimes = ['stop', 2, 'peak', 4.0]");
    assert_eq!(s.times.as_ref().unwrap()[1], TimeSpec::Seconds(2.0));
    let plan = prepare(&ctx(), &s, &mesh, PLANAR, &cast_iron(), 300.0).unwrap();
    assert_eq!(
        plan.resolve_times(&ctx(), &[0.0, 5.0, 10.0], 4.0, 10.0, 10.0)
            .unwrap(),
        vec![2.0, 4.0, 10.0]
    );
    let all = prepare(
        &ctx(),
        &section("enabled = true"),
        &mesh,
        PLANAR,
        &cast_iron(),
        300.0,
    )
    .unwrap();
    assert_eq!(
        all.resolve_times(&ctx(), &[0.0, 5.0, 10.0], 4.0, 10.0, 10.0)
            .unwrap(),
        vec![0.0, 5.0, 10.0]
    );
}

/// Default constraints of the strip: free expansion about the documented fixed point.
#[test]
fn strip_defaults_give_free_expansion() {
    let (a, h) = (0.04, 0.006);
    let mesh = strip_mesh(a, 0.125, h, 6, 2);
    let mat = cast_iron();
    let (e, al) = (mat.young_modulus.unwrap(), mat.thermal_expansion.unwrap());
    for (idealisation, geometry, r0) in [
        ("plane_stress", PLANAR, a),
        ("axisymmetric", Geometry::Axisymmetric, 0.0),
        ("axisymmetric", PLANAR, 0.0),
    ] {
        let s = section(&format!(
            "enabled = true\nidealisation = '{idealisation}'\nreference_temperature = 293.15"
        ));
        let mut plan = prepare(&ctx(), &s, &mesh, geometry, &mat, 400.0).unwrap();
        let f = plan.solve(&vec![393.15; mesh.num_nodes()]).unwrap();
        assert!(
            max_stress(&f) < 1e-6 * e * al * 100.0,
            "{idealisation}: {}",
            max_stress(&f)
        );
        for (p, x) in mesh.coords.iter().enumerate() {
            let want = [al * 100.0 * (x[0] - r0), al * 100.0 * (x[1] - h)];
            assert!(
                (0..2).all(|k| (f.displacement[p][k] - want[k]).abs() < 1e-12),
                "{idealisation} node {p}"
            );
        }
        let arrays = StressArrays::new(&f);
        let fields = arrays.fields();
        assert_eq!(fields.len(), 6);
        println!(
            "strip {idealisation}: constraints {:?}",
            plan.constraint_summary
        );
    }
    // hub constraint in the plane-stress strip replaces the single radial node support
    let s = section("enabled = true\nhub_constraint = true");
    let plan = prepare(&ctx(), &s, &mesh, PLANAR, &mat, 300.0).unwrap();
    assert!(
        plan.constraint_summary
            .iter()
            .any(|c| c.starts_with("inner_rim: u_r")),
        "{:?}",
        plan.constraint_summary
    );
}

fn sector_mesh(half_thickness: f64) -> mesh::Mesh {
    let spec = SectorSpec {
        holes: vec![],
        half_thickness,
        layers: 1,
        size: 0.006,
        ..SectorSpec::seed_default()
    };
    sector(&spec).expect("sector mesh").0
}

/// Polar components (σ_rr, σ_θθ) of a nodal tensor at x.
/// The solid stress plan of a sector `mesh` for the `[stress]` table `text`, 300 K
/// initial temperature.
fn solid_plan(
    mesh: &mesh::Mesh,
    mat: &materials::Material,
    text: &str,
) -> Result<StressPlan, CaseError> {
    prepare(&ctx(), &section(text), mesh, Geometry::Solid, mat, 300.0)
}

fn polar(s: &[f64; 6], x: &[f64; 3]) -> (f64, f64) {
    let t = x[1].atan2(x[0]);
    let (c, sn) = (t.cos(), t.sin());
    (
        c * c * s[0] + sn * sn * s[1] + 2.0 * c * sn * s[3],
        sn * sn * s[0] + c * c * s[1] - 2.0 * c * sn * s[3],
    )
}

#[test]
fn sector_defaults_give_free_expansion_with_skew_cut_face() {
    let h = 0.003;
    let mesh = sector_mesh(h);
    let mat = cast_iron();
    let (e, al) = (mat.young_modulus.unwrap(), mat.thermal_expansion.unwrap());
    let mut plan = solid_plan(&mesh, &mat, "enabled = true").unwrap();
    println!(
        "sector: {} nodes, constraints {:?}",
        mesh.num_nodes(),
        plan.constraint_summary
    );
    let f = plan.solve(&vec![400.0; mesh.num_nodes()]).unwrap();
    let mut eu: f64 = 0.0;
    for (p, x) in mesh.coords.iter().enumerate() {
        let want = [
            al * 100.0 * x[0],
            al * 100.0 * x[1],
            al * 100.0 * (x[2] - h),
        ];
        eu = (0..3).fold(eu, |m, k| m.max((f.displacement[p][k] - want[k]).abs()));
    }
    println!(
        "sector free expansion: max stress / EαΔT {:.2e}, max |u − u_exact| {eu:.2e} m",
        max_stress(&f) / (e * al * 100.0)
    );
    assert!(max_stress(&f) < 1e-6 * e * al * 100.0);
    assert!(eu < 1e-9 * al * 100.0 * 0.125);
    let n1 = &mesh.node_sets["cut_face_1"];
    let th = 60f64.to_radians();
    assert!(n1
        .iter()
        .all(
            |&p| (f.displacement[p][1] * th.cos() - f.displacement[p][0] * th.sin()).abs() < 1e-15
        ));

    // a rigid hub (inner_rim radial, a per-node skew direction meeting the cut-face
    // normal at right angles on the θ = Θ edge): u_r = 0 there, the hub is loaded
    let s = section("enabled = true\nhub_constraint = true");
    let mut plan = prepare(&ctx(), &s, &mesh, Geometry::Solid, &mat, 300.0).unwrap();
    let f = plan.solve(&vec![400.0; mesh.num_nodes()]).unwrap();
    for &p in &mesh.node_sets["inner_rim"] {
        let x = mesh.coords[p];
        let ur = (f.displacement[p][0] * x[0] + f.displacement[p][1] * x[1]) / x[0].hypot(x[1]);
        assert!(ur.abs() < 1e-15, "u_r = {ur:e} at node {p}");
    }
    let vm = f.max_element_von_mises.value / (e * al * 100.0);
    println!("sector with rigid hub: max Gauss von Mises / EαΔT = {vm:.3}");
    assert!(vm > 0.05 && vm < 2.0);
}

/// The skew constraint carries load: a 60° sector of a thin disc (2 mm) with
/// ΔT = 100 K (r/b)² must reproduce the Timoshenko–Goodier σ_r, σ_θ.
#[test]
fn sector_thin_disc_matches_timoshenko_goodier() {
    let mesh = sector_mesh(0.001);
    let mat = cast_iron();
    let (e, nu, al) = (
        mat.young_modulus.unwrap(),
        mat.poisson_ratio.unwrap(),
        mat.thermal_expansion.unwrap(),
    );
    let disc = ThinDiscThermalStress {
        inner_radius: 0.04,
        outer_radius: 0.125,
        young: e,
        poisson: nu,
        alpha: al,
    };
    let mut plan = solid_plan(&mesh, &mat, "enabled = true").unwrap();
    let temps: Vec<f64> = mesh
        .coords
        .iter()
        .map(|x| 300.0 + 100.0 * (x[0].hypot(x[1]) / 0.125).powi(2))
        .collect();
    let f = plan.solve(&temps).unwrap();
    let scale = disc.rim_hoop_factors_quadratic().0 * e * al * 100.0;
    let mut err: f64 = 0.0;
    for (p, x) in mesh.coords.iter().enumerate() {
        let r = x[0].hypot(x[1]);
        let ex = disc.quadratic_state(100.0, r);
        let (sr, st) = polar(&f.nodal_stress[p], x);
        err = err
            .max((sr - ex.radial_stress).abs())
            .max((st - ex.hoop_stress).abs());
    }
    println!(
        "sector thin disc ({} nodes): max |σ − σ_TG| / max|σ_θ| = {:.3e}",
        mesh.num_nodes(),
        err / scale
    );
    assert!(err < 0.01 * scale, "{:.3e}", err / scale);
}

/// `stress.linear = "multigrid"` (CG with one coarse map per displacement component)
/// reproduces the Cholesky solve of the vented sector (holes, skew cut face, a hub) under
/// a radial temperature rise: displacements to 1e-8 of their largest value and the peak
/// von Mises stress to 1e-7, with the iterations reported.
#[test]
fn sector_multigrid_stress_matches_cholesky() {
    let spec = SectorSpec {
        size: 0.006,
        layers: 2,
        ..SectorSpec::seed_default()
    };
    let mesh = sector(&spec).expect("sector mesh").0;
    let mat = cast_iron();
    let temps: Vec<f64> = mesh
        .coords
        .iter()
        .map(|x| 300.0 + 100.0 * (x[0].hypot(x[1]) / 0.125).powi(2) + 2e4 * x[2])
        .collect();
    let run = |extra: &str| {
        let text = format!("enabled = true\nhub_constraint = true\n{extra}");
        let mut plan = solid_plan(&mesh, &mat, &text).unwrap();
        let f = plan.solve(&temps).unwrap();
        let (name, count) = plan.factorise().unwrap().linear_solver();
        (f, name, count)
    };
    // "auto" (the default) keeps Cholesky: its factor fits
    let (direct, name, _) = run("");
    assert_eq!(name, "cholesky");
    let (mg, name, count) = run("linear = \"multigrid\"\npcg_tolerance = 1e-12");
    assert_eq!(name, "pcg-two-level");
    let (solves, iterations) = count.unwrap();
    let umax = direct
        .displacement
        .iter()
        .flat_map(|u| u.iter())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let du = direct
        .displacement
        .iter()
        .zip(&mg.displacement)
        .flat_map(|(a, b)| (0..3).map(move |k| (a[k] - b[k]).abs()))
        .fold(0.0f64, f64::max);
    let (v1, v2) = (
        direct.max_element_von_mises.value,
        mg.max_element_von_mises.value,
    );
    println!(
        "sector multigrid stress ({} nodes): {iterations} iterations in {solves} solve(s), \
         max |Δu| / max |u| = {:.2e}, von Mises {v1:.6e} vs {v2:.6e}",
        mesh.num_nodes(),
        du / umax
    );
    assert!(du <= 1e-8 * umax, "{du:e} vs {umax:e}");
    assert!((v1 - v2).abs() <= 1e-7 * v1, "{v1} {v2}");
    // "auto" takes the estimate's choice, and decides on its own analysis without one
    for (estimated, name) in [
        (Some("multigrid"), "pcg-two-level"),
        (Some("cholesky"), "cholesky"),
        (None, "cholesky"),
    ] {
        let mut plan = solid_plan(&mesh, &mat, "enabled = true").unwrap();
        plan.decide_linear(estimated);
        assert_eq!(plan.factorise().unwrap().linear_solver().0, name);
    }
    // an unknown or misplaced key is refused
    let e = solid_plan(
        &mesh,
        &mat,
        "enabled = true\nlinear = \"cholesky\"\npcg_tolerance = 1e-9",
    )
    .err()
    .expect("pcg_tolerance without multigrid");
    assert!(e.to_string().contains("stress.pcg_tolerance"), "{e}");
}
