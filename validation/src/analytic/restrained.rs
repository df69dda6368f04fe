//! Homogeneous thermal-stress states: fully restrained directions, and stress-free
//! thermal expansion. Patch-test references for the thermal load ∫ Bᵀ D ε_th dΩ.
//!
//! Isotropic Hooke's law with thermal strain (Timoshenko & Goodier, *Theory of
//! Elasticity*, ch. 13; Boley & Weiner, *Theory of Thermal Stresses*, ch. 1):
//!
//! ```text
//! ε_i = (σ_i − ν (σ_j + σ_k))/E + α ΔT,   i, j, k a permutation of x, y, z.
//! ```
//!
//! **Restrained directions.** Let k of the three normal directions be held (ε = 0) and the
//! others free (σ = 0), uniform ΔT. By symmetry the held ones carry the same σ, so
//! 0 = σ/E − (k − 1)νσ/E + αΔT, i.e.
//!
//! ```text
//! σ = −E α ΔT / (1 − (k − 1) ν):   k = 1: −EαΔT,  k = 2: −EαΔT/(1−ν),  k = 3: −EαΔT/(1−2ν).
//! ```
//!
//! | model and supports | held directions k | in-plane σ |
//! |---|---|---|
//! | bar / plane stress, x held, y free | 1 | −EαΔT |
//! | plane stress, x and y held (σ_z = 0) | 2 | −EαΔT/(1−ν) |
//! | plane strain (ε_z = 0), x held, y free | 2 | −EαΔT/(1−ν) (σ_z the same) |
//! | plane strain, x and y held; 3D, all held | 3 | −EαΔT/(1−2ν) (σ_z the same) |
//!
//! **Free expansion.** An unsupported body with uniform ΔT is stress-free with
//! u = αΔT (x − x₀) + rigid motion (3D, plane stress, axisymmetric u_r = αΔT r). In plane
//! strain ε_z = 0 forces σ_z = −EαΔT and the in-plane expansion becomes (1+ν)αΔT.
//! A *linear* rise ΔT = ΔT₀ + g·x is also stress-free in 3D (ε_th = αΔT I is compatible when
//! ΔT is linear): u = α [ΔT(x) x − ½ |x|² g], since ½(∂ⱼuᵢ + ∂ᵢuⱼ) = αΔT δᵢⱼ.

/// σ = −EαΔT: one direction held, the others free (bar; plane stress held in x only).
pub fn restrained_stress_uniaxial(young: f64, alpha: f64, delta_t: f64) -> f64 {
    -young * alpha * delta_t
}

/// σ = −EαΔT/(1−ν): two directions held, one free (plane stress held in x and y).
pub fn restrained_stress_biaxial(young: f64, poisson: f64, alpha: f64, delta_t: f64) -> f64 {
    -young * alpha * delta_t / (1.0 - poisson)
}

/// σ = −EαΔT/(1−2ν): all three directions held (3D; plane strain held in x and y).
pub fn restrained_stress_triaxial(young: f64, poisson: f64, alpha: f64, delta_t: f64) -> f64 {
    -young * alpha * delta_t / (1.0 - 2.0 * poisson)
}

/// Normal stresses [σ_x, σ_y, σ_z] for uniform ΔT with `held[i]` ⇒ ε_i = 0, else σ_i = 0.
pub fn restrained_stress(
    young: f64,
    poisson: f64,
    alpha: f64,
    delta_t: f64,
    held: [bool; 3],
) -> [f64; 3] {
    let k = held.iter().filter(|&&h| h).count() as f64;
    let sigma = if k == 0.0 {
        0.0
    } else {
        -young * alpha * delta_t / (1.0 - (k - 1.0) * poisson)
    };
    held.map(|h| if h { sigma } else { 0.0 })
}

/// Stress-free displacement αΔT (x − x₀) for uniform ΔT (3D, plane stress, axisymmetric).
pub fn free_expansion_displacement(
    alpha: f64,
    delta_t: f64,
    x: [f64; 3],
    origin: [f64; 3],
) -> [f64; 3] {
    [0, 1, 2].map(|i| alpha * delta_t * (x[i] - origin[i]))
}

/// Plane strain (ε_z = 0), in-plane free, uniform ΔT: u = (1+ν)αΔT x, and σ_z = −EαΔT.
/// Returns ([u_x, u_y], σ_z).
pub fn free_expansion_plane_strain(
    young: f64,
    poisson: f64,
    alpha: f64,
    delta_t: f64,
    x: [f64; 2],
) -> ([f64; 2], f64) {
    let s = (1.0 + poisson) * alpha * delta_t;
    ([s * x[0], s * x[1]], -young * alpha * delta_t)
}

/// Stress-free 3D displacement for the linear rise ΔT = ΔT₀ + g·x:
/// u = α [ΔT(x) x − ½ |x|² g] (plus any rigid motion).
pub fn free_expansion_linear_rise(
    alpha: f64,
    delta_t0: f64,
    gradient: [f64; 3],
    x: [f64; 3],
) -> [f64; 3] {
    let rise = delta_t0 + (0..3).map(|i| gradient[i] * x[i]).sum::<f64>();
    let norm2: f64 = x.iter().map(|v| v * v).sum();
    [0, 1, 2].map(|i| alpha * (rise * x[i] - 0.5 * norm2 * gradient[i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    const E: f64 = 1.0e11;
    const NU: f64 = 0.3;
    const AL: f64 = 9e-6;
    const DT: f64 = 100.0;

    /// Strains from Hooke's law with thermal strain.
    fn strains(s: [f64; 3]) -> [f64; 3] {
        [0, 1, 2].map(|i| {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            (s[i] - NU * (s[j] + s[k])) / E + AL * DT
        })
    }

    #[test]
    fn restrained_states_have_zero_strain_where_held() {
        for held in [
            [true, false, false],
            [true, true, false],
            [true, true, true],
            [false, true, true],
            [false, false, false],
        ] {
            let s = restrained_stress(E, NU, AL, DT, held);
            let eps = strains(s);
            for i in 0..3 {
                if held[i] {
                    assert!(eps[i].abs() < 1e-18, "{held:?}: ε_{i} = {:e}", eps[i]);
                } else {
                    assert_eq!(s[i], 0.0);
                }
            }
        }
        // Named forms: −900 MPa·(1, 1/0.7, 1/0.4) for E = 100 GPa, α = 9e-6, ΔT = 100 K.
        assert!((restrained_stress_uniaxial(E, AL, DT) + 9.0e7).abs() < 1e-6);
        assert!((restrained_stress_biaxial(E, NU, AL, DT) + 9.0e7 / 0.7).abs() < 1e-6);
        assert!((restrained_stress_triaxial(E, NU, AL, DT) + 9.0e7 / 0.4).abs() < 1e-6);
        let tri = restrained_stress(E, NU, AL, DT, [true; 3]);
        assert!((tri[0] - restrained_stress_triaxial(E, NU, AL, DT)).abs() < 1e-6);
    }

    #[test]
    fn free_expansion_fields_are_stress_free() {
        let u = free_expansion_displacement(AL, DT, [0.1, 0.2, -0.3], [0.0, 0.1, 0.0]);
        assert!((u[1] - AL * DT * 0.1).abs() < 1e-18);
        // Plane strain: σ_x = σ_y = 0 and ε_z = 0 with ε_x = (1+ν)αΔT.
        let (u2, sz) = free_expansion_plane_strain(E, NU, AL, DT, [1.0, 1.0]);
        let eps = strains([0.0, 0.0, sz]);
        assert!(eps[2].abs() < 1e-18 && (eps[0] - u2[0]).abs() < 1e-18);
    }

    #[test]
    fn linear_rise_displacement_has_pure_thermal_strain() {
        let (dt0, g) = (30.0, [400.0, -250.0, 1000.0]);
        let p = [0.05, 0.08, 0.003];
        let h = 1e-6;
        let rise = dt0 + (0..3).map(|i| g[i] * p[i]).sum::<f64>();
        // Displacement gradient by central differences (exact for a quadratic field):
        // du[j][i] = ∂u_i/∂x_j.
        let du: [[f64; 3]; 3] = [0, 1, 2].map(|j| {
            let (mut pp, mut pm) = (p, p);
            pp[j] += h;
            pm[j] -= h;
            let (up, um) = (
                free_expansion_linear_rise(AL, dt0, g, pp),
                free_expansion_linear_rise(AL, dt0, g, pm),
            );
            [0, 1, 2].map(|i| (up[i] - um[i]) / (2.0 * h))
        });
        for (i, j) in (0..3).flat_map(|i| (0..3).map(move |j| (i, j))) {
            let eps = 0.5 * (du[j][i] + du[i][j]);
            let want = if i == j { AL * rise } else { 0.0 };
            assert!(
                (eps - want).abs() < 1e-12,
                "ε_{i}{j} = {eps:e}, want {want:e}"
            );
        }
    }
}
