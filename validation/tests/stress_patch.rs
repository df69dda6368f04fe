//! Patch tests (Irons; Zienkiewicz & Taylor, *The Finite Element Method* vol. 1, ch. 9)
//! for the elastic Quad8 (plane stress, plane strain, axisymmetric) and Hex20.
//!
//! Checks: with a linear displacement u = G x prescribed on every boundary node of a
//! patch with distorted interior nodes, the free interior nodes take u = G x exactly and
//! the recovered stress is the constant D(ε(G) − αΔT m) at every node and Gauss point,
//! with a uniform rise ΔT = 50 K on top so the thermal load is exercised too.
//! Meshes: 2 × 2 Quad8 on [1, 3] × [0, 2] with the interior corner and the four interior
//! mid-side nodes moved (curved edges); 2 × 2 × 2 Hex20 on [0, 2]³ with the centre node
//! moved and its six edges kept straight (3×3×3 Gauss is exact for ∇N det J only with
//! straight edges in 3D). Axisymmetric uses u_r = c r, u_x = d x (a constant-strain
//! field that satisfies equilibrium there). Tolerance 1e-9 relative (round-off only).

use crate::stress_common::*;
use solver::elastic::{Constraint, ElasticSolver, Idealisation, Law};

const DT: f64 = 50.0;

/// Constrain every node of `boundary` to u = g(x) through one node set per node.
fn prescribe(
    mesh: &mut mesh::Mesh,
    boundary: &[usize],
    dim: usize,
    g: &dyn Fn(&[f64; 3]) -> [f64; 3],
) -> Vec<Constraint> {
    let mut cons = Vec::new();
    for &p in boundary {
        let name = format!("b{p}");
        mesh.node_sets.insert(name.clone(), vec![p]);
        let u = g(&mesh.coords[p]);
        for (k, uk) in u.iter().enumerate().take(dim) {
            cons.push(Constraint::component(&name, k, *uk));
        }
    }
    cons
}

pub(crate) fn run_patch(
    mut mesh: mesh::Mesh,
    boundary: Vec<usize>,
    ideal: Idealisation,
    g: [[f64; 3]; 3],
) {
    let m = CAST_IRON;
    let dim = ideal.dim();
    let lin = move |x: &[f64; 3]| [0, 1, 2].map(|i| (0..3).map(|j| g[i][j] * x[j]).sum::<f64>());
    let cons = prescribe(&mut mesh, &boundary, dim, &lin);
    let mut s = ElasticSolver::new(&mesh, ideal, m, &cons, 3).unwrap();
    let f = s.solve(&vec![300.0 + DT; mesh.num_nodes()], 300.0).unwrap();
    // exact stress from the Voigt strain of G
    let law = Law::new(ideal, m);
    let eps: [f64; 6] = match ideal {
        Idealisation::Solid => [
            g[0][0],
            g[1][1],
            g[2][2],
            g[0][1] + g[1][0],
            g[1][2] + g[2][1],
            g[0][2] + g[2][0],
        ],
        Idealisation::Axisymmetric => [g[0][0], g[1][1], g[0][0], g[0][1] + g[1][0], 0.0, 0.0],
        _ => [g[0][0], g[1][1], g[0][1] + g[1][0], 0.0, 0.0, 0.0],
    };
    let want = law.tensor(&law.stress(&eps, DT), DT);
    let scale = want.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let u_scale = mesh
        .coords
        .iter()
        .map(|x| lin(x).iter().fold(0.0f64, |a, v| a.max(v.abs())))
        .fold(0.0, f64::max);
    let (mut es, mut eu) = (0.0f64, 0.0f64);
    for (p, x) in mesh.coords.iter().enumerate() {
        let u = lin(x);
        eu = (0..dim).fold(eu, |a, k| a.max((f.displacement[p][k] - u[k]).abs()));
        es = (0..6).fold(es, |a, k| a.max((f.nodal_stress[p][k] - want[k]).abs()));
    }
    let vm = solver::recovery::von_mises(&want);
    let evm = (f.max_element_von_mises.value - vm).abs();
    println!("{ideal:?}: max nodal stress error {:.2e}, Gauss von Mises error {:.2e}, interior u error {:.2e} (relative)",
        es / scale, evm / vm, eu / u_scale);
    assert!(es < 1e-9 * scale, "{ideal:?}: stress error {es:e}");
    assert!(evm < 1e-9 * vm);
    assert!(eu < 1e-9 * u_scale, "{ideal:?}: displacement error {eu:e}");
}

/// 2 × 2 Quad8 patch, interior nodes moved; returns the mesh and its boundary nodes.
fn quad8_patch() -> (mesh::Mesh, Vec<usize>) {
    let mut mesh = strip_mesh(1.0, 3.0, 2.0, 2, 2);
    let mut boundary: Vec<usize> = ["inner_rim", "outer_rim", "friction_face", "mid_plane"]
        .iter()
        .flat_map(|s| mesh.node_sets[*s].clone())
        .collect();
    boundary.sort_unstable();
    boundary.dedup();
    let mut moved = 0;
    for p in 0..mesh.num_nodes() {
        if boundary.binary_search(&p).is_err() {
            let k = p as f64;
            mesh.coords[p][0] += 0.17 * (1.3 * k).sin();
            mesh.coords[p][1] += 0.13 * (0.7 * k).cos();
            moved += 1;
        }
    }
    assert_eq!(moved, 5, "interior corner + four interior mid-sides");
    (mesh, boundary)
}

const G2: [[f64; 3]; 3] = [
    [1.0e-3, 2.0e-4, 0.0],
    [-5.0e-4, 3.0e-4, 0.0],
    [0.0, 0.0, 0.0],
];

#[test]
fn quad8_plane_stress_patch() {
    let (mesh, b) = quad8_patch();
    run_patch(mesh, b, Idealisation::PlaneStress { thickness: 0.01 }, G2);
}

#[test]
fn quad8_plane_strain_patch() {
    let (mesh, b) = quad8_patch();
    run_patch(mesh, b, Idealisation::PlaneStrain { thickness: 0.01 }, G2);
}

#[test]
fn quad8_axisymmetric_patch() {
    let (mesh, b) = quad8_patch();
    run_patch(
        mesh,
        b,
        Idealisation::Axisymmetric,
        [[1.0e-3, 0.0, 0.0], [0.0, -4.0e-4, 0.0], [0.0; 3]],
    );
}

#[test]
fn hex20_patch() {
    let mut mesh = hex20_block([2.0, 2.0, 2.0], [2, 2, 2]);
    let near = |mesh: &mesh::Mesh, x: [f64; 3]| {
        (0..mesh.num_nodes())
            .find(|&p| (0..3).all(|k| (mesh.coords[p][k] - x[k]).abs() < 1e-12))
            .unwrap()
    };
    let centre = near(&mesh, [1.0; 3]);
    let mids: Vec<(usize, [f64; 3])> = (0..3)
        .flat_map(|k| [-1.0, 1.0].map(|s| (k, s)))
        .map(|(k, s)| {
            let mut x = [1.0; 3];
            x[k] += 0.5 * s;
            let mut end = [1.0; 3];
            end[k] += s;
            (near(&mesh, x), end)
        })
        .collect();
    let c = [1.2, 0.85, 1.1];
    mesh.coords[centre] = c;
    for (p, end) in &mids {
        mesh.coords[*p] = [0, 1, 2].map(|k| 0.5 * (c[k] + end[k]));
    }
    let mut boundary: Vec<usize> = ["x0", "x1", "y0", "y1", "z0", "z1"]
        .iter()
        .flat_map(|s| mesh.node_sets[*s].clone())
        .collect();
    boundary.sort_unstable();
    boundary.dedup();
    assert_eq!(
        mesh.num_nodes() - boundary.len(),
        7,
        "centre + six interior mid-sides"
    );
    let g = [
        [1.0e-3, 2.0e-4, -3.0e-4],
        [-5.0e-4, 3.0e-4, 1.0e-4],
        [2.5e-4, 0.0, -6.0e-4],
    ];
    run_patch(mesh, boundary, Idealisation::Solid, g);
}
