//! Free thermal expansion (Timoshenko & Goodier ch. 13; Boley & Weiner ch. 1), reference
//! `validation::analytic::restrained`.
//!
//! Checks: a uniform rise ΔT on a minimally supported body is stress-free and expands by
//! u = αΔT (x − x₀) (plane strain: in-plane (1+ν)αΔT, σ_zz = −EαΔT), and the reactions
//! sum to zero — for plane stress, plane strain and axisymmetric Quad8 strips and a
//! Hex20 block; a linear rise is stress-free in 3D too (u quadratic, in the Hex20 space).
//! Mesh: strip 40–125 mm × 6 mm half thickness, 8 × 3 Quad8; block 30 × 20 × 10 mm,
//! 3 × 2 × 2 Hex20. Supports: symmetry plane plus the minimum removing rigid motion.
//! Tolerance: the exact solution lies in the FE space, so only round-off remains:
//! stress below 1e-6·EαΔT, displacement within 1e-9·αΔT·L, reactions below 1e-6·EαΔT·L².

use crate::stress_common::*;
use solver::elastic::{Constraint, ElasticSolver, Idealisation};
use validation::analytic::restrained::{
    free_expansion_displacement, free_expansion_linear_rise, free_expansion_plane_strain,
};

const DT: f64 = 100.0;
const T0: f64 = 300.0;

fn check_2d(ideal: Idealisation) {
    let m = CAST_IRON;
    let (a, b, h) = (0.04, 0.125, 0.006);
    let mut mesh = strip_mesh(a, b, h, 8, 3);
    let mut cons = vec![Constraint::component("mid_plane", 1, 0.0)];
    let origin = if ideal == Idealisation::Axisymmetric {
        [0.0, h, 0.0] // radial expansion is measured from the axis
    } else {
        node_set_at(&mut mesh, "corner", [a, h, 0.0]);
        cons.push(Constraint::component("corner", 0, 0.0));
        [a, h, 0.0]
    };
    let mut s = ElasticSolver::new(&mesh, ideal, m, &cons, 3).unwrap();
    let f = s.solve(&vec![T0 + DT; mesh.num_nodes()], T0).unwrap();
    let ea = m.young * m.expansion * DT;
    let (want_zz, factor) = match ideal {
        Idealisation::PlaneStrain { .. } => {
            let (u, szz) =
                free_expansion_plane_strain(m.young, m.poisson, m.expansion, DT, [1.0, 0.0]);
            (szz, u[0] / (m.expansion * DT))
        }
        _ => (0.0, 1.0),
    };
    let mut worst_s: f64 = 0.0;
    let mut worst_u: f64 = 0.0;
    for (p, st) in f.nodal_stress.iter().enumerate() {
        worst_s = worst_s
            .max(st[0].abs())
            .max(st[1].abs())
            .max(st[3].abs())
            .max((st[2] - want_zz).abs());
        let want = free_expansion_displacement(m.expansion, factor * DT, mesh.coords[p], origin);
        worst_u = worst_u
            .max((f.displacement[p][0] - want[0]).abs())
            .max((f.displacement[p][1] - want[1]).abs());
    }
    println!("{ideal:?}: max |σ − σ_exact| / EαΔT = {:.2e}, max |u − u_exact| / (αΔT b) = {:.2e}, reactions {:?}",
        worst_s / ea, worst_u / (m.expansion * DT * b), f.reaction_sum);
    assert!(worst_s < 1e-6 * ea, "{ideal:?}: stress {worst_s:e}");
    assert!(
        worst_u < 1e-9 * m.expansion * DT * b,
        "{ideal:?}: displacement {worst_u:e}"
    );
    if want_zz == 0.0 {
        assert!(f.max_element_von_mises.value < 1e-6 * ea);
    }
    let scale = ea * b * b;
    assert!(
        f.reaction_sum.iter().all(|r| r.abs() < 1e-6 * scale),
        "{:?}",
        f.reaction_sum
    );
}

#[test]
fn plane_stress_strip_expands_freely() {
    check_2d(Idealisation::PlaneStress { thickness: 0.01 });
}

#[test]
fn plane_strain_strip_expands_by_one_plus_nu() {
    check_2d(Idealisation::PlaneStrain { thickness: 0.01 });
}

#[test]
fn axisymmetric_strip_expands_radially() {
    check_2d(Idealisation::Axisymmetric);
}

/// Hex20 block, supports: z0 plane u_z = 0, origin u_x = u_y = 0, the node at (L, 0, 0)
/// u_y = 0 (statically determinate besides the symmetry plane).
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
fn hex20_block_expands_freely() {
    let m = CAST_IRON;
    let (mesh, cons) = block_with_supports();
    let mut s = ElasticSolver::new(&mesh, Idealisation::Solid, m, &cons, 3).unwrap();
    let f = s.solve(&vec![T0 + DT; mesh.num_nodes()], T0).unwrap();
    let ea = m.young * m.expansion * DT;
    let mut worst_u: f64 = 0.0;
    for (p, u) in f.displacement.iter().enumerate() {
        let want = free_expansion_displacement(m.expansion, DT, mesh.coords[p], [0.0; 3]);
        worst_u = (0..3).fold(worst_u, |w, k| w.max((u[k] - want[k]).abs()));
    }
    println!("Hex20 uniform: max stress / EαΔT = {:.2e}, max |u − u_exact| / (αΔT L) = {:.2e}, reactions {:?}",
        max_stress(&f) / ea, worst_u / (m.expansion * DT * 0.03), f.reaction_sum);
    assert!(max_stress(&f) < 1e-6 * ea);
    assert!(worst_u < 1e-9 * m.expansion * DT * 0.03);
    assert!(
        f.reaction_sum.iter().all(|r| r.abs() < 1e-6 * ea * 1e-4),
        "{:?}",
        f.reaction_sum
    );
}

/// ΔT = ΔT₀ + g·x: ε_th linear and compatible, u = α[ΔT x − ½|x|² g] is quadratic, so the
/// Hex20 solution is exact: stress-free and u equal. With g ∥ x the reference field
/// satisfies the supports (u_z = αΔT z vanishes on z = 0, u_y = αΔT y on y = 0), so no
/// rigid motion has to be subtracted.
#[test]
fn hex20_linear_rise_is_stress_free() {
    let m = CAST_IRON;
    let (mesh, cons) = block_with_supports();
    let (dt0, g) = (40.0, [3000.0, 0.0, 0.0]);
    let temps: Vec<f64> = mesh.coords.iter().map(|x| T0 + dt0 + g[0] * x[0]).collect();
    let mut s = ElasticSolver::new(&mesh, Idealisation::Solid, m, &cons, 3).unwrap();
    let f = s.solve(&temps, T0).unwrap();
    let ea = m.young * m.expansion * (dt0 + g[0] * 0.03);
    let mut worst_u: f64 = 0.0;
    for (p, u) in f.displacement.iter().enumerate() {
        let want = free_expansion_linear_rise(m.expansion, dt0, g, mesh.coords[p]);
        worst_u = (0..3).fold(worst_u, |w, k| w.max((u[k] - want[k]).abs()));
    }
    println!(
        "Hex20 linear rise: max stress / EαΔT = {:.2e}, max |u − u_exact| = {worst_u:.2e} m",
        max_stress(&f) / ea
    );
    assert!(max_stress(&f) < 1e-6 * ea);
    assert!(worst_u < 1e-9 * m.expansion * 70.0 * 0.03);
}
