//! Restrained thermal stress (Timoshenko & Goodier ch. 13), reference
//! `validation::analytic::restrained`: uniform ΔT with k normal directions held gives
//! σ = −EαΔT/(1 − (k−1)ν) in the held directions.
//!
//! Cases: bar (plane stress strip, both rims held radially, axial free: −EαΔT), plane
//! stress held on all four edges (−EαΔT/(1−ν)), plane strain held on all edges
//! (−EαΔT/(1−2ν), σ_zz too), Hex20 block held on all six faces (−EαΔT/(1−2ν)).
//! Tolerance 1e-9 relative: the exact fields are constant, in the FE space. The reactions
//! of opposite supports cancel: the sum is checked against 1e-9 of one face's force.

use crate::stress_common::*;
use solver::elastic::{Constraint, ElasticSolver, Idealisation, StressField};
use validation::analytic::restrained::{
    restrained_stress_biaxial, restrained_stress_triaxial, restrained_stress_uniaxial,
};

const DT: f64 = 100.0;

fn solve(mesh: &mesh::Mesh, ideal: Idealisation, cons: &[Constraint]) -> StressField {
    let mut s = ElasticSolver::new(mesh, ideal, CAST_IRON, cons, 3).unwrap();
    s.solve(&vec![300.0 + DT; mesh.num_nodes()], 300.0).unwrap()
}

fn assert_uniform(f: &StressField, want: [f64; 3], what: &str) {
    let ea = CAST_IRON.young * CAST_IRON.expansion * DT;
    let mut worst: f64 = 0.0;
    for s in &f.nodal_stress {
        for k in 0..3 {
            worst = worst.max((s[k] - want[k]).abs());
        }
        worst = s[3..].iter().fold(worst, |w, v| w.max(v.abs()));
    }
    println!(
        "{what}: σ_xx = {:.6e} Pa (want {:.6e}), max error / EαΔT = {:.2e}, reactions {:?}",
        f.nodal_stress[0][0],
        want[0],
        worst / ea,
        f.reaction_sum
    );
    assert!(worst < 1e-9 * ea, "{what}: {worst:e}");
}

fn strip() -> mesh::Mesh {
    strip_mesh(0.04, 0.125, 0.006, 6, 2)
}

#[test]
fn bar_held_at_both_ends() {
    let m = CAST_IRON;
    let mut mesh = strip();
    node_set_at(&mut mesh, "one", [0.08, 0.006, 0.0]);
    let cons = [
        Constraint::component("inner_rim", 0, 0.0),
        Constraint::component("outer_rim", 0, 0.0),
        Constraint::component("one", 1, 0.0),
    ];
    let f = solve(&mesh, Idealisation::PlaneStress { thickness: 0.01 }, &cons);
    assert_uniform(
        &f,
        [
            restrained_stress_uniaxial(m.young, m.expansion, DT),
            0.0,
            0.0,
        ],
        "bar",
    );
    // force of one rim: |σ| · height · thickness
    let face = m.young * m.expansion * DT * 0.006 * 0.01;
    assert!(
        f.reaction_sum.iter().all(|r| r.abs() < 1e-9 * face),
        "{:?}",
        f.reaction_sum
    );
}

#[test]
fn plane_stress_held_biaxially() {
    let m = CAST_IRON;
    let cons = [
        Constraint::component("inner_rim", 0, 0.0),
        Constraint::component("outer_rim", 0, 0.0),
        Constraint::component("friction_face", 1, 0.0),
        Constraint::component("mid_plane", 1, 0.0),
    ];
    let f = solve(
        &strip(),
        Idealisation::PlaneStress { thickness: 0.01 },
        &cons,
    );
    let s = restrained_stress_biaxial(m.young, m.poisson, m.expansion, DT);
    assert_uniform(&f, [s, s, 0.0], "plane stress biaxial");
}

#[test]
fn plane_strain_held_on_all_edges() {
    let m = CAST_IRON;
    let cons = [
        Constraint::component("inner_rim", 0, 0.0),
        Constraint::component("outer_rim", 0, 0.0),
        Constraint::component("friction_face", 1, 0.0),
        Constraint::component("mid_plane", 1, 0.0),
    ];
    let f = solve(
        &strip(),
        Idealisation::PlaneStrain { thickness: 0.01 },
        &cons,
    );
    let s = restrained_stress_triaxial(m.young, m.poisson, m.expansion, DT);
    assert_uniform(&f, [s, s, s], "plane strain held");
}

#[test]
fn hex20_held_on_all_faces() {
    let m = CAST_IRON;
    let mesh = hex20_block([0.03, 0.02, 0.01], [3, 2, 2]);
    let cons: Vec<Constraint> = (0..3)
        .flat_map(|k| {
            let axis = ["x", "y", "z"][k];
            [
                Constraint::component(&format!("{axis}0"), k, 0.0),
                Constraint::component(&format!("{axis}1"), k, 0.0),
            ]
        })
        .collect();
    let f = solve(&mesh, Idealisation::Solid, &cons);
    let s = restrained_stress_triaxial(m.young, m.poisson, m.expansion, DT);
    assert_uniform(&f, [s, s, s], "Hex20 triaxial");
    assert!((f.max_element_von_mises.value).abs() < 1e-9 * s.abs());
    let face = s.abs() * 0.02 * 0.01;
    assert!(
        f.reaction_sum.iter().all(|r| r.abs() < 1e-9 * face),
        "{:?}",
        f.reaction_sum
    );
}
