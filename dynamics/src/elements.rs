//! Element kernels of the planar frame, each returning global matrices in the DOF order
//! of its nodes (`[UX_i, UY_i, ROTZ_i, UX_j, UY_j, ROTZ_j]`, or 3 DOFs for a point mass).
//!
//! Glossary: L element length, c = cos φ, s = sin φ of the element axis, E Young's modulus,
//! A area, I second moment of area, ρ density (mass per volume), k stiffness, c_d damping.
//!
//! Beam (Euler–Bernoulli, BEAM3 equivalent), local DOFs `[u1, v1, θ1, u2, v2, θ2]`:
//!
//! ```text
//! K_l = ∫ (EA N_u'ᵀ N_u' + EI N_v''ᵀ N_v'') dx
//!     = EA/L [1 −1; −1 1] ⊕ EI/L³ [12 6L −12 6L; 6L 4L² −6L 2L²; −12 −6L 12 −6L; 6L 2L² −6L 4L²]
//! M_l = ∫ ρA (N_uᵀ N_u + N_vᵀ N_v) dx                        (consistent, no rotary inertia)
//!     = ρAL/6 [2 1; 1 2] ⊕ ρAL/420 [156 22L 54 −13L; 22L 4L² 13L −3L²; 54 13L 156 −22L; −13L −3L² −22L 4L²]
//! K = Tᵀ K_l T,  M = Tᵀ M_l T,  T = diag(R, R),  R = [c s 0; −s c 0; 0 0 1]
//! ```
//!
//! Spring–damper (COMBIN14 equivalent): axial along the node line with unit vector e,
//! elongation `δ = e·(u_j − u_i)`, force `N = k δ + c_d δ̇` (tension positive); or acting on
//! one DOF (`UX`, `UY` or `ROTZ` — the torsional spring) with `δ = u_j[d] − u_i[d]`.
//!
//! Point mass (MASS21 2D with rotary inertia): `M = diag(m, m, I_z)`.

use super::Dof;

pub type Mat6 = [[f64; 6]; 6];

/// Direction cosines and length of the segment from `a` to `b`.
pub fn axis(a: [f64; 2], b: [f64; 2]) -> (f64, f64, f64) {
    let dx = b[0] - a[0];
    let dy = b[1] - a[1];
    let l = dx.hypot(dy);
    (l, dx / l, dy / l)
}

/// Local beam stiffness `K_l` (see the module formula).
pub fn beam_stiffness_local(e: f64, a: f64, i: f64, l: f64) -> Mat6 {
    let mut k = [[0.0; 6]; 6];
    let ea = e * a / l;
    k[0][0] = ea;
    k[0][3] = -ea;
    k[3][0] = -ea;
    k[3][3] = ea;
    let b = e * i / (l * l * l);
    let kb = [
        [12.0, 6.0 * l, -12.0, 6.0 * l],
        [6.0 * l, 4.0 * l * l, -6.0 * l, 2.0 * l * l],
        [-12.0, -6.0 * l, 12.0, -6.0 * l],
        [6.0 * l, 2.0 * l * l, -6.0 * l, 4.0 * l * l],
    ];
    let idx = [1, 2, 4, 5];
    for (r, &ir) in idx.iter().enumerate() {
        for (c, &ic) in idx.iter().enumerate() {
            k[ir][ic] = b * kb[r][c];
        }
    }
    k
}

/// Local consistent beam mass `M_l` (see the module formula).
pub fn beam_mass_local(rho: f64, a: f64, l: f64) -> Mat6 {
    let mut m = [[0.0; 6]; 6];
    let ma = rho * a * l / 6.0;
    m[0][0] = 2.0 * ma;
    m[0][3] = ma;
    m[3][0] = ma;
    m[3][3] = 2.0 * ma;
    let b = rho * a * l / 420.0;
    let mb = [
        [156.0, 22.0 * l, 54.0, -13.0 * l],
        [22.0 * l, 4.0 * l * l, 13.0 * l, -3.0 * l * l],
        [54.0, 13.0 * l, 156.0, -22.0 * l],
        [-13.0 * l, -3.0 * l * l, -22.0 * l, 4.0 * l * l],
    ];
    let idx = [1, 2, 4, 5];
    for (r, &ir) in idx.iter().enumerate() {
        for (c, &ic) in idx.iter().enumerate() {
            m[ir][ic] = b * mb[r][c];
        }
    }
    m
}

/// The 6×6 rotation `T` taking global end DOFs to local ones.
pub fn beam_rotation(c: f64, s: f64) -> Mat6 {
    let mut t = [[0.0; 6]; 6];
    for o in [0, 3] {
        t[o][o] = c;
        t[o][o + 1] = s;
        t[o + 1][o] = -s;
        t[o + 1][o + 1] = c;
        t[o + 2][o + 2] = 1.0;
    }
    t
}

/// `Tᵀ A T`.
pub fn rotate_to_global(a: &Mat6, t: &Mat6) -> Mat6 {
    let mut at = [[0.0; 6]; 6];
    for i in 0..6 {
        for j in 0..6 {
            at[i][j] = (0..6).map(|k| a[i][k] * t[k][j]).sum();
        }
    }
    let mut g = [[0.0; 6]; 6];
    for i in 0..6 {
        for j in 0..6 {
            g[i][j] = (0..6).map(|k| t[k][i] * at[k][j]).sum();
        }
    }
    g
}

pub fn mat6_vec(a: &Mat6, x: &[f64; 6]) -> [f64; 6] {
    let mut y = [0.0; 6];
    for i in 0..6 {
        y[i] = (0..6).map(|k| a[i][k] * x[k]).sum();
    }
    y
}

/// Global beam stiffness `Tᵀ K_l T`.
pub fn beam_stiffness(p1: [f64; 2], p2: [f64; 2], e: f64, a: f64, i: f64) -> Mat6 {
    let (l, c, s) = axis(p1, p2);
    rotate_to_global(&beam_stiffness_local(e, a, i, l), &beam_rotation(c, s))
}

/// Global consistent beam mass `Tᵀ M_l T`.
pub fn beam_mass(p1: [f64; 2], p2: [f64; 2], rho: f64, a: f64) -> Mat6 {
    let (l, c, s) = axis(p1, p2);
    rotate_to_global(&beam_mass_local(rho, a, l), &beam_rotation(c, s))
}

/// Local end forces of a beam `[N1, V1, M1, N2, V2, M2] = K_l T u_e` (forces the nodes
/// exert on the element, local axes; N2 > 0 is tension).
pub fn beam_end_forces(
    p1: [f64; 2],
    p2: [f64; 2],
    e: f64,
    a: f64,
    i: f64,
    ue: &[f64; 6],
) -> [f64; 6] {
    let (l, c, s) = axis(p1, p2);
    let ul = mat6_vec(&beam_rotation(c, s), ue);
    mat6_vec(&beam_stiffness_local(e, a, i, l), &ul)
}

/// The 6-vector `b` with `δ = b · u_e` for a spring–damper: `[−e, 0, e, 0]` for the axial
/// kind, `−1`/`+1` on the chosen DOF otherwise. Its matrices are `k b bᵀ` and `c_d b bᵀ`.
pub fn spring_operator(axial_dir: Option<(f64, f64)>, dof: Dof) -> [f64; 6] {
    let mut b = [0.0; 6];
    match axial_dir {
        Some((c, s)) => {
            b[0] = -c;
            b[1] = -s;
            b[3] = c;
            b[4] = s;
        }
        None => {
            let d = dof.offset();
            b[d] = -1.0;
            b[3 + d] = 1.0;
        }
    }
    b
}

/// `α b bᵀ`.
pub fn outer(b: &[f64; 6], alpha: f64) -> Mat6 {
    let mut m = [[0.0; 6]; 6];
    for i in 0..6 {
        for j in 0..6 {
            m[i][j] = alpha * b[i] * b[j];
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rigid-body translation and rotation produce no force in an inclined beam, and the
    /// mass of a rigid translation sums to ρAL in each direction.
    #[test]
    fn beam_rigid_modes_and_mass() {
        let (p1, p2) = ([0.1, 0.2], [0.7, 1.0]);
        let k = beam_stiffness(p1, p2, 2e11, 1e-3, 1e-6);
        let m = beam_mass(p1, p2, 7800.0, 1e-3);
        let l = 1.0;
        let th = 1e-3;
        // rotation about p1: u = −θ (y − y1), v = θ (x − x1)
        let rot = [
            0.0,
            0.0,
            th,
            -th * (p2[1] - p1[1]),
            th * (p2[0] - p1[0]),
            th,
        ];
        let f = mat6_vec(&k, &rot);
        assert!(
            f.iter().all(|v| v.abs() < 1e-12 * 2e11 * 1e-3 * th),
            "{f:?}"
        );
        for d in 0..2 {
            let mut t = [0.0; 6];
            t[d] = 1.0;
            t[3 + d] = 1.0;
            let f = mat6_vec(&k, &t);
            assert!(f.iter().all(|v| v.abs() < 1e-6), "{f:?}");
            let mt = mat6_vec(&m, &t);
            let total: f64 = mt[d] + mt[3 + d];
            assert!((total - 7800.0 * 1e-3 * l).abs() < 1e-9, "{total}");
        }
    }

    #[test]
    fn cantilever_tip_deflection() {
        // one element, fixed at node 1: tip load P gives v = PL³/(3EI), θ = PL²/(2EI)
        let (e, i, l, p) = (2e11, 1e-6, 2.0, 100.0);
        let k = beam_stiffness_local(e, 1e-3, i, l);
        let (a, b, c, d) = (k[4][4], k[4][5], k[5][4], k[5][5]);
        let det = a * d - b * c;
        let v = d * p / det;
        let t = -c * p / det;
        assert!((v - p * l.powi(3) / (3.0 * e * i)).abs() < 1e-12 * v.abs().max(1.0));
        assert!((t - p * l * l / (2.0 * e * i)).abs() < 1e-12);
    }
}
