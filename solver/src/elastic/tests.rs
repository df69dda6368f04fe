//! Unit checks of the elastic kernels and constraints on single cells; the validation
//! against closed forms is in `validation/tests/stress_*.rs`.
#![allow(clippy::needless_range_loop)]

use super::*;
use mesh::shape::Shape;
use mesh::CellKind;
use std::collections::BTreeMap;

const MAT: ElasticMaterial = ElasticMaterial {
    young: 1.0e11,
    poisson: 0.3,
    expansion: 9e-6,
};

/// One cell on [1, 2]^dim (reference nodes shifted by 1.5, halved), one node set per node.
fn single(kind: CellKind) -> Mesh {
    let shape = cell_shape(kind);
    let coords: Vec<[f64; 3]> = (0..shape.nnode())
        .map(|i| {
            let p = shape.node(i);
            let z = if kind.dim() == 3 {
                1.5 + 0.5 * p[2]
            } else {
                0.0
            };
            [1.5 + 0.5 * p[0], 1.5 + 0.5 * p[1], z]
        })
        .collect();
    let node_sets: BTreeMap<String, Vec<usize>> = (0..shape.nnode())
        .map(|i| (format!("n{i}"), vec![i]))
        .collect();
    Mesh {
        kind,
        coords,
        cells: (0..shape.nnode()).collect(),
        node_sets,
        face_sets: BTreeMap::new(),
    }
}

/// Rigid-body displacements have zero strain energy: K φ = 0 for every mode, and K is
/// symmetric.
#[test]
fn stiffness_is_symmetric_with_rigid_body_null_space() {
    for (kind, ideal) in [
        (
            CellKind::Quad8,
            Idealisation::PlaneStress { thickness: 0.1 },
        ),
        (CellKind::Quad8, Idealisation::Axisymmetric),
        (CellKind::Hex20, Idealisation::Solid),
        (CellKind::Tri6, Idealisation::PlaneStrain { thickness: 0.2 }),
        (CellKind::Tri6, Idealisation::Axisymmetric),
        (CellKind::Tet10, Idealisation::Solid),
    ] {
        let mesh = single(kind);
        let law = Law::new(ideal, MAT);
        let shape = cell_shape(kind);
        let table = ShapeTable::new(shape, Rule::gauss(shape, 3));
        let mut m = Mapped::default();
        map_cell(&table, &mesh.coords, ideal.geometry(), &mut m).unwrap();
        let nd = shape.nnode() * law.dim;
        let mut ke = vec![0.0; nd * nd];
        kernel::stiffness_kernel(&law, &table, &m, &mut ke);
        let scale = ke.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        for i in 0..nd {
            for j in 0..nd {
                assert!((ke[i * nd + j] - ke[j * nd + i]).abs() < 1e-12 * scale);
            }
        }
        type Mode = Box<dyn Fn(&[f64; 3]) -> [f64; 3]>;
        let modes: Vec<Mode> = match ideal {
            Idealisation::Axisymmetric => vec![Box::new(|_| [0.0, 1.0, 0.0])],
            Idealisation::Solid => vec![
                Box::new(|_| [1.0, 0.0, 0.0]),
                Box::new(|_| [0.0, 0.0, 1.0]),
                Box::new(|x| [-x[1], x[0], 0.0]),
                Box::new(|x| [x[2], 0.0, -x[0]]),
            ],
            _ => vec![
                Box::new(|_| [0.0, 1.0, 0.0]),
                Box::new(|x| [-x[1], x[0], 0.0]),
            ],
        };
        for phi in modes {
            let u: Vec<f64> = mesh
                .coords
                .iter()
                .flat_map(|x| phi(x)[..law.dim].to_vec())
                .collect();
            for i in 0..nd {
                let f: f64 = (0..nd).map(|j| ke[i * nd + j] * u[j]).sum();
                assert!(f.abs() < 1e-10 * scale, "{ideal:?}: K φ = {f:e}");
            }
        }
    }
}

/// A free rigid-body mode is reported by name before factorisation, not as a panic.
#[test]
fn free_rigid_body_mode_is_a_clear_error() {
    let mesh = single(CellKind::Quad8);
    let ideal = Idealisation::PlaneStress { thickness: 1.0 };
    // fixes both translations at node 0 but leaves the rotation free
    let c = [
        Constraint::component("n0", 0, 0.0),
        Constraint::component("n0", 1, 0.0),
    ];
    let err = ElasticSolver::new(&mesh, ideal, MAT, &c, 3)
        .err()
        .expect("must fail");
    let msg = err.to_string();
    assert!(
        matches!(err, SolverError::NotPositiveDefinite(_)) && msg.contains("in-plane rotation"),
        "{msg}"
    );
    let err = ElasticSolver::new(
        &mesh,
        ideal,
        MAT,
        &[Constraint::component("nope", 0, 0.0)],
        3,
    )
    .err()
    .unwrap();
    assert!(
        matches!(err, SolverError::UnknownSet(ref s) if s == "nope"),
        "{err}"
    );
    let c3 = single(CellKind::Hex20);
    let c = [
        Constraint::component("n0", 0, 0.0),
        Constraint::component("n0", 1, 0.0),
        Constraint::component("n0", 2, 0.0),
    ];
    let msg = ElasticSolver::new(&c3, Idealisation::Solid, MAT, &c, 3)
        .err()
        .unwrap()
        .to_string();
    assert!(
        msg.contains("rotation about x") && msg.contains("rotation about z"),
        "{msg}"
    );
}

/// A skew roller (u·n = 0 with n at 30° in the plane) through the rotated frame gives
/// the same free expansion as the equivalent problem: stress-free, u·n = 0 at the node.
#[test]
fn skew_roller_free_expansion() {
    let mesh = single(CellKind::Quad8);
    let th = 30f64.to_radians();
    let n = [-th.sin(), th.cos(), 0.0];
    let t = [th.cos(), th.sin(), 0.0];
    let c = [
        Constraint::component("n0", 0, 0.0),
        Constraint::component("n0", 1, 0.0),
        Constraint::normal("n1", n, 0.0),
    ];
    // n1 is at (2, 1) from n0 at (1, 1): direction (1, 0) is not along t, so u·n = 0 at n1
    // is a real constraint against rotation.
    let ideal = Idealisation::PlaneStress { thickness: 1.0 };
    let mut s = ElasticSolver::new(&mesh, ideal, MAT, &c, 3).unwrap();
    let dt = 100.0;
    let f = s.solve(&[300.0 + dt; 8], 300.0).unwrap();
    let ea = MAT.young * MAT.expansion * dt;
    for st in &f.nodal_stress {
        assert!(st.iter().all(|v| v.abs() < 1e-6 * ea), "{st:?}");
    }
    // free expansion about n0 plus the rotation ω that makes u(n1)·n = 0
    let x0 = mesh.coords[0];
    let a = MAT.expansion * dt;
    let d1 = [mesh.coords[1][0] - x0[0], mesh.coords[1][1] - x0[1]];
    // u = a d + ω (−d_y, d_x); (u·n) = 0 → ω
    let un = a * (d1[0] * n[0] + d1[1] * n[1]);
    let rn = -d1[1] * n[0] + d1[0] * n[1];
    let w = -un / rn;
    for (p, u) in f.displacement.iter().enumerate() {
        let d = [mesh.coords[p][0] - x0[0], mesh.coords[p][1] - x0[1]];
        let want = [a * d[0] - w * d[1], a * d[1] + w * d[0]];
        assert!(
            (u[0] - want[0]).abs() < 1e-12 && (u[1] - want[1]).abs() < 1e-12,
            "node {p}: {u:?} vs {want:?}"
        );
    }
    let _ = t;
    assert!(
        f.reaction_sum.iter().all(|r| r.abs() < 1e-6 * ea),
        "{:?}",
        f.reaction_sum
    );
}

#[test]
fn shapes_and_rules_are_consistent() {
    assert_eq!(Shape::Hex20.nnode(), 20);
    let mesh = single(CellKind::Hex20);
    let c = [
        Constraint::component("n0", 0, 0.0),
        Constraint::component("n0", 1, 0.0),
        Constraint::component("n0", 2, 0.0),
        Constraint::component("n1", 1, 0.0),
        Constraint::component("n1", 2, 0.0),
        Constraint::component("n3", 2, 0.0),
    ];
    let mut s = ElasticSolver::new(&mesh, Idealisation::Solid, MAT, &c, 3).unwrap();
    let f = s.solve(&[400.0; 20], 300.0).unwrap();
    let a = MAT.expansion * 100.0;
    for (p, u) in f.displacement.iter().enumerate() {
        for k in 0..3 {
            assert!(
                (u[k] - a * (mesh.coords[p][k] - 1.0)).abs() < 1e-13,
                "{p} {k}"
            );
        }
    }
    assert!(f.max_element_von_mises.value < 1e-6 * MAT.young * a);
}

/// The multiplied-out isotropic Hex20 stiffness equals the generic ∫ BᵀDB on a
/// distorted cell.
#[test]
fn isotropic_solid_kernel_equals_generic_product() {
    let mut mesh = single(CellKind::Hex20);
    for (i, x) in mesh.coords.iter_mut().enumerate() {
        let k = i as f64;
        x[0] += 0.05 * (1.7 * k).sin();
        x[1] += 0.04 * (0.9 * k).cos();
        x[2] += 0.03 * (2.3 * k).sin();
    }
    let law = Law::new(Idealisation::Solid, MAT);
    let table = ShapeTable::new(Shape::Hex20, Rule::gauss(Shape::Hex20, 3));
    let mut m = Mapped::default();
    map_cell(&table, &mesh.coords, Idealisation::Solid.geometry(), &mut m).unwrap();
    let (mut fast, mut slow) = (vec![0.0; 3600], vec![0.0; 3600]);
    kernel::stiffness_kernel_isotropic_solid(&law, &table, &m, &mut fast);
    kernel::stiffness_kernel_generic(&law, &table, &m, &mut slow);
    let scale = slow.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    for (f, s) in fast.iter().zip(&slow) {
        assert!((f - s).abs() < 1e-12 * scale);
    }
}

/// Two Quad8 cells in a row on [1, 3] × [1, 2], shared nodes merged; node sets "left"
/// (x = 1), "right" (x = 3) and "all".
fn two_cells() -> Mesh {
    let one = single(CellKind::Quad8);
    let mut coords = one.coords.clone();
    let mut cells: Vec<usize> = (0..8).collect();
    for p in &one.coords {
        let q = [p[0] + 1.0, p[1], 0.0];
        let id = coords.iter().position(|c| *c == q).unwrap_or_else(|| {
            coords.push(q);
            coords.len() - 1
        });
        cells.push(id);
    }
    let on = |x: f64| -> Vec<usize> { (0..coords.len()).filter(|&p| coords[p][0] == x).collect() };
    let node_sets = BTreeMap::from([
        ("left".to_string(), on(1.0)),
        ("right".to_string(), on(3.0)),
        ("all".to_string(), (0..coords.len()).collect()),
    ]);
    Mesh {
        kind: CellKind::Quad8,
        coords,
        cells,
        node_sets,
        face_sets: BTreeMap::new(),
    }
}

/// The bar of [`two_cells`] held at both ends in x and everywhere in y.
fn restrained_bar() -> [Constraint; 3] {
    [
        Constraint::component("left", 0, 0.0),
        Constraint::component("right", 0, 0.0),
        Constraint::component("all", 1, 0.0),
    ]
}

/// A temperature jump between cells: a plane-stress bar of a hot half (ΔT, x < 2) and a
/// cold half, ends held in x, u_y = 0 everywhere. The exact solution is piecewise linear
/// in x (in the element space): σ_xx = −EαΔT / (2(1 − ν)) in both halves, the interface
/// moves by u = αΔT(1 + ν)/2, and σ_yy = c ν ε − EαΔT/(1 − ν) (hot), c ν ε (cold), with
/// c = E/(1 − ν²) and ε each half's strain. A nodal field could not carry the jump;
/// given per cell, the solve reproduces it to round-off. The same field given per cell
/// and per node, where it is continuous, gives one answer.
#[test]
fn cellwise_temperature_jump_in_a_restrained_bar() {
    let mesh = two_cells();
    let ideal = Idealisation::PlaneStress { thickness: 1.0 };
    let c = restrained_bar();
    let mut s = ElasticSolver::new(&mesh, ideal, MAT, &c, 3).unwrap();
    let dt = 100.0;
    let cell_t: Vec<f64> = (0..16)
        .map(|i| if i < 8 { 300.0 + dt } else { 300.0 })
        .collect();
    let f = s.solve_cellwise(&cell_t, 300.0).unwrap();
    let (e, nu, a) = (MAT.young, MAT.poisson, MAT.expansion);
    let cst = e / (1.0 - nu * nu);
    let eps_hot = a * dt * (1.0 + nu) / 2.0;
    let sxx = -e * a * dt / (2.0 * (1.0 - nu));
    for (p, x) in mesh.coords.iter().enumerate() {
        let want = if x[0] <= 2.0 {
            eps_hot * (x[0] - 1.0)
        } else {
            eps_hot * (3.0 - x[0])
        };
        let u = f.displacement[p];
        assert!(
            (u[0] - want).abs() < 1e-12 * eps_hot && u[1] == 0.0,
            "node {p}: {u:?} vs {want}"
        );
        if x[0] != 2.0 {
            // nodes of one cell only: that cell's stress
            let st = f.nodal_stress[p];
            let syy = if x[0] < 2.0 {
                cst * nu * eps_hot - e * a * dt / (1.0 - nu)
            } else {
                -cst * nu * eps_hot
            };
            assert!(
                (st[0] - sxx).abs() < 1e-9 * sxx.abs(),
                "node {p}: {st:?} vs σ_xx {sxx}"
            );
            assert!(
                (st[1] - syy).abs() < 1e-9 * sxx.abs(),
                "node {p}: {st:?} vs σ_yy {syy}"
            );
        }
    }
    // a continuous field: per cell and per node agree
    let nodal: Vec<f64> = mesh
        .coords
        .iter()
        .map(|x| 300.0 + 40.0 * x[0] - 15.0 * x[1])
        .collect();
    let per_cell: Vec<f64> = mesh.cells.iter().map(|&p| nodal[p]).collect();
    let fa = s.solve(&nodal, 300.0).unwrap();
    let fb = s.solve_cellwise(&per_cell, 300.0).unwrap();
    assert_eq!(fa.displacement, fb.displacement);
    assert_eq!(fa.nodal_stress, fb.nodal_stress);
    let err = s.solve_cellwise(&nodal, 300.0).err().unwrap().to_string();
    assert!(err.contains("values for 16 cell nodes"), "{err}");
}

/// `ElasticLinear::Auto` keeps Cholesky while its factor fits the limit and takes
/// multigrid CG when it does not; both give the exact piecewise-linear displacement of
/// the restrained bar with a hot half (as `cellwise_temperature_jump_in_a_restrained_bar`).
#[test]
fn auto_takes_multigrid_when_the_factor_does_not_fit() {
    let mesh = two_cells();
    let ideal = Idealisation::PlaneStress { thickness: 1.0 };
    let c = restrained_bar();
    let dt = 100.0;
    let cell_t: Vec<f64> = (0..16)
        .map(|i| if i < 8 { 300.0 + dt } else { 300.0 })
        .collect();
    let eps_hot = MAT.expansion * dt * (1.0 + MAT.poisson) / 2.0;
    for (limit, name) in [(u64::MAX, "cholesky"), (0, "pcg-two-level")] {
        let linear = ElasticLinear::Auto {
            tolerance: 1e-13,
            factor_limit: limit,
        };
        let mats = [(MAT, ElasticTables::default())];
        let mut s =
            ElasticSolver::with_cell_tables(&mesh, ideal, &mats, &[], &c, 3, linear).unwrap();
        assert_eq!(s.linear_solver().0, name);
        let f = s.solve_cellwise(&cell_t, 300.0).unwrap();
        for (p, x) in mesh.coords.iter().enumerate() {
            let want = if x[0] <= 2.0 {
                eps_hot * (x[0] - 1.0)
            } else {
                eps_hot * (3.0 - x[0])
            };
            let u = f.displacement[p][0];
            assert!(
                (u - want).abs() < 1e-10 * eps_hot,
                "{name} node {p}: {u} vs {want}"
            );
        }
    }
}
