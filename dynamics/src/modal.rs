//! Modal analysis.
//!
//! Undamped: `K φ = ω² M φ`, K symmetric positive (semi)definite, M symmetric positive
//! semidefinite. DOFs without mass are first condensed out statically (exact for the
//! undamped problem: a massless DOF is always in static equilibrium with its neighbours),
//! leaving `K_r φ_r = ω² M_r φ_r` with M_r SPD. With `M_r = L Lᵀ` and `φ_r = L⁻ᵀ y`:
//!
//! ```text
//! (L⁻¹ K_r L⁻ᵀ) y = ω² y          symmetric standard problem, ascending ω²
//! φ = T L⁻ᵀ y                       mass-normalised: φᵀ M φ = 1
//! ```
//!
//! Damped: the quadratic eigenproblem `(λ² M + λ C + K) φ = 0` of a small system, solved
//! through its companion form
//!
//! ```text
//! A = [0  I; −M⁻¹K  −M⁻¹C],   A x = λ x,   x = (φ, λφ)
//! λ = −ζ ω_n ± i ω_n √(1 − ζ²)   ⇒   ω_n = |λ|,  ζ = −Re λ / |λ|,  ω_d = |Im λ|
//! ```
//!
//! Real eigenvalues (overdamped motions) are reported separately. With C = 0 the symmetric
//! solver is used instead (λ = ±iω exactly, ζ = 0).

use super::dense::DenseSpd;
use super::guyan::Guyan;
use super::{DynError, Mat};

/// Undamped modes, ascending.
#[derive(Clone, Debug)]
pub struct Modes {
    /// ω (rad/s).
    pub omega: Vec<f64>,
    /// Mass-normalised shapes, one column per mode, on the DOFs of the input matrices.
    pub shapes: Mat,
}

impl Modes {
    /// Natural frequencies f = ω/2π (Hz).
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.omega
            .iter()
            .map(|w| w / std::f64::consts::TAU)
            .collect()
    }
}

/// A complex-conjugate pair of the quadratic eigenproblem.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DampedMode {
    /// Undamped natural circular frequency ω_n = |λ| (rad/s).
    pub omega_n: f64,
    /// Damping ratio ζ = −Re λ / |λ|.
    pub zeta: f64,
    /// Damped circular frequency ω_d = |Im λ| (rad/s).
    pub omega_d: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct DampedModes {
    /// Oscillatory modes, ascending ω_n.
    pub modes: Vec<DampedMode>,
    /// Real eigenvalues λ (1/s) of overdamped motions, ascending.
    pub real_roots: Vec<f64>,
}

/// Indices of DOFs whose mass row is identically zero (relative to the largest entry).
pub fn massless_dofs(m: &Mat) -> Vec<usize> {
    let scale = m.amax();
    (0..m.nrows())
        .filter(|&i| m.row(i).amax() <= 1e-14 * scale)
        .collect()
}

/// The lowest `count` undamped modes of `K φ = ω² M φ` (all if `count` exceeds the number
/// of DOFs with mass). `label(i)` names DOF i for errors.
pub fn undamped_modes(
    k: &Mat,
    m: &Mat,
    count: usize,
    label: &dyn Fn(usize) -> String,
) -> Result<Modes, DynError> {
    let n = k.nrows();
    let massless = massless_dofs(m);
    let masters: Vec<usize> = (0..n).filter(|i| !massless.contains(i)).collect();
    if masters.is_empty() {
        return Err(DynError::MassNotPositive {
            dof: "every DOF (the model has no mass)".into(),
        });
    }
    let (kr, mr, t) = if massless.is_empty() {
        (k.clone(), m.clone(), None)
    } else {
        let g = Guyan::new(k, &masters, label)?;
        (g.reduce(k), g.reduce(m), Some(g))
    };
    let chol = DenseSpd::new(&mr).map_err(|row| DynError::MassNotPositive {
        dof: label(masters[row]),
    })?;
    let nr = kr.nrows();
    // A = L⁻¹ K L⁻ᵀ = L⁻¹ (L⁻¹ K)ᵀ
    let mut x = kr.clone();
    for mut col in x.column_iter_mut() {
        chol.forward(col.as_mut_slice());
    }
    let mut a = x.transpose();
    for mut col in a.column_iter_mut() {
        chol.forward(col.as_mut_slice());
    }
    let a = (&a + a.transpose()) * 0.5;
    let eig = nalgebra::SymmetricEigen::try_new(a, 1e-15, 10_000).ok_or(DynError::Eigen {
        what: "symmetric eigenproblem",
    })?;
    let mut order: Vec<usize> = (0..nr).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let count = count.min(nr);
    let scale = eig.eigenvalues.amax();
    let mut omega = Vec::with_capacity(count);
    let mut shapes_r = Mat::zeros(nr, count);
    for (c, &i) in order.iter().take(count).enumerate() {
        let lam = eig.eigenvalues[i];
        if lam < -1e-9 * scale {
            return Err(DynError::BadValue {
                what: "eigenvalue ω² of K φ = ω² M φ".into(),
                value: lam,
                rule: ">= 0 (K must be positive semidefinite)",
            });
        }
        omega.push(lam.max(0.0).sqrt());
        let mut y: Vec<f64> = eig.eigenvectors.column(i).iter().copied().collect();
        chol.backward(&mut y);
        // sign convention: largest component positive
        let big = y
            .iter()
            .copied()
            .fold(0.0_f64, |a, b| if b.abs() > a.abs() { b } else { a });
        let sgn = if big < 0.0 { -1.0 } else { 1.0 };
        for (r, v) in y.iter().enumerate() {
            shapes_r[(r, c)] = sgn * v;
        }
    }
    let shapes = match t {
        Some(g) => g.transformation() * shapes_r,
        None => shapes_r,
    };
    Ok(Modes { omega, shapes })
}

/// Damped modes of `(λ² M + λ C + K) φ = 0` for a small system with SPD `M`.
pub fn damped_modes(m: &Mat, c: &Mat, k: &Mat) -> Result<DampedModes, DynError> {
    let n = m.nrows();
    let chol = DenseSpd::new(m).map_err(|row| DynError::MassNotPositive {
        dof: format!("DOF {row}"),
    })?;
    if c.amax() == 0.0 {
        // undamped: λ = ± iω exactly; the symmetric solver is more accurate than Schur
        let u = undamped_modes(k, m, n, &|i| format!("DOF {i}"))?;
        let modes = u
            .omega
            .iter()
            .map(|&w| DampedMode {
                omega_n: w,
                zeta: 0.0,
                omega_d: w,
            })
            .collect();
        return Ok(DampedModes {
            modes,
            real_roots: Vec::new(),
        });
    }
    let mk = chol.solve_mat(k);
    let mc = chol.solve_mat(c);
    let mut a = Mat::zeros(2 * n, 2 * n);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
        for j in 0..n {
            a[(n + i, j)] = -mk[(i, j)];
            a[(n + i, n + j)] = -mc[(i, j)];
        }
    }
    let schur = nalgebra::Schur::try_new(a, 1e-15, 100_000).ok_or(DynError::Eigen {
        what: "companion Schur form",
    })?;
    let lams = schur.complex_eigenvalues();
    let scale = lams
        .iter()
        .map(|l| l.norm())
        .fold(0.0_f64, f64::max)
        .max(1e-300);
    let mut modes = Vec::new();
    let mut real_roots = Vec::new();
    for l in lams.iter() {
        if l.im.abs() <= 1e-10 * scale {
            real_roots.push(l.re);
        } else if l.im > 0.0 {
            let w = l.norm();
            modes.push(DampedMode {
                omega_n: w,
                zeta: -l.re / w,
                omega_d: l.im,
            });
        }
    }
    modes.sort_by(|a, b| a.omega_n.total_cmp(&b.omega_n));
    real_roots.sort_by(f64::total_cmp);
    Ok(DampedModes { modes, real_roots })
}

/// `det(λ² M + λ C + K)` of a 2 × 2 system at complex λ = re + i·im, as (re, im):
/// the characteristic polynomial, for checking eigenvalues independently.
pub fn det2_quadratic(m: &Mat, c: &Mat, k: &Mat, re: f64, im: f64) -> (f64, f64) {
    let l = nalgebra::Complex::new(re, im);
    let e = |i: usize, j: usize| {
        l * l * m[(i, j)] + l * c[(i, j)] + nalgebra::Complex::new(k[(i, j)], 0.0)
    };
    let d = e(0, 0) * e(1, 1) - e(0, 1) * e(1, 0);
    (d.re, d.im)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sdof_damped_and_massless_condensation() {
        let (m, c, k) = (2.0, 3.0, 800.0);
        let d = damped_modes(
            &Mat::from_element(1, 1, m),
            &Mat::from_element(1, 1, c),
            &Mat::from_element(1, 1, k),
        )
        .unwrap();
        let wn = (k / m).sqrt();
        let z = c / (2.0 * (k * m).sqrt());
        assert!((d.modes[0].omega_n - wn).abs() < 1e-12 * wn);
        assert!((d.modes[0].zeta - z).abs() < 1e-12);
        // spring k1 – massless node – spring k2 – mass: ω² = k_series / m
        let (k1, k2) = (100.0, 300.0);
        let kk = Mat::from_row_slice(2, 2, &[k1 + k2, -k2, -k2, k2]);
        let mm = Mat::from_row_slice(2, 2, &[0.0, 0.0, 0.0, m]);
        let md = undamped_modes(&kk, &mm, 5, &|i| i.to_string()).unwrap();
        assert_eq!(md.omega.len(), 1);
        let w = (k1 * k2 / (k1 + k2) / m).sqrt();
        assert!((md.omega[0] - w).abs() < 1e-12 * w);
        assert!((md.shapes[(1, 0)] * md.shapes[(1, 0)] * m - 1.0).abs() < 1e-12);
    }
}
