//! Thermal stress in a thin annular disc a ≤ r ≤ b with free edges, plane stress,
//! axisymmetric temperature rise ΔT(r).
//!
//! Timoshenko & Goodier, *Theory of Elasticity*, 3rd ed., ch. 13, "thin circular disk:
//! temperature symmetrical about center". Derivation (I(r) = ∫_a^r ΔT ρ dρ, I_b = I(b)):
//!
//! ```text
//! equilibrium   dσ_r/dr + (σ_r − σ_θ)/r = 0
//! kinematics    ε_r = du/dr,  ε_θ = u/r
//! Hooke         σ_r = E/(1−ν²) [ε_r + ν ε_θ − (1+ν) α ΔT],  σ_θ likewise with r ↔ θ
//! ⇒ d/dr [ (1/r) d(ru)/dr ] = (1+ν) α dΔT/dr
//! ⇒ u = (1+ν) α I(r)/r + C₁ r + C₂/r,
//!   σ_r = −αE I/r² + E C₁/(1−ν) − E C₂/((1+ν) r²).
//! σ_r(a) = σ_r(b) = 0 ⇒ C₁ = (1−ν) α I_b/(b²−a²),  C₂ = (1+ν) α a² I_b/(b²−a²):
//!
//! σ_r = αE/r² [ (r²−a²)/(b²−a²) I_b − I ]
//! σ_θ = αE/r² [ (r²+a²)/(b²−a²) I_b + I − ΔT r² ]
//! u   = (1+ν) α I/r + (1−ν) α r I_b/(b²−a²) + (1+ν) α a² I_b/(r (b²−a²)).
//! ```
//!
//! Closed form for ΔT = ΔT₀ (r/b)²: I = ΔT₀ (r⁴ − a⁴)/(4b²), I_b/(b² − a²) = ΔT₀ (a² + b²)/(4b²),
//!
//! ```text
//! σ_r = αEΔT₀ (r² − a²)(b² − r²) / (4b²r²)
//! σ_θ = αEΔT₀ (r²b² + r²a² + a²b² − 3r⁴) / (4b²r²)
//! u   = αΔT₀ [ (1+ν)(r⁴ + a²b²) + (1−ν) r²(a² + b²) ] / (4b²r)
//! ```
//!
//! so σ_θ(a) = +αEΔT₀ (1 − a²/b²)/2 and σ_θ(b) = −αEΔT₀ (1 − a²/b²)/2.

use super::special::integrate_adaptive;

/// Relative tolerance of the adaptive quadrature of I(r).
const QUAD_REL_TOL: f64 = 1e-14;

/// Thin free annular disc, plane stress (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThinDiscThermalStress {
    /// a (m).
    pub inner_radius: f64,
    /// b (m).
    pub outer_radius: f64,
    /// E (Pa).
    pub young: f64,
    /// ν.
    pub poisson: f64,
    /// Thermal expansion coefficient α (1/K).
    pub alpha: f64,
}

/// Radial stress, hoop stress and radial displacement at one radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscState {
    /// σ_r (Pa).
    pub radial_stress: f64,
    /// σ_θ (Pa).
    pub hoop_stress: f64,
    /// u (m).
    pub radial_displacement: f64,
}

/// The disc under a general rise ΔT(r); I_b is integrated once at construction.
#[derive(Debug, Clone, Copy)]
pub struct ThinDiscField<'d, F> {
    disc: &'d ThinDiscThermalStress,
    delta_t: F,
    total_moment: f64,
}

impl ThinDiscThermalStress {
    /// The field for a general temperature rise ΔT(r) (K), integrated adaptively.
    pub fn with_temperature<F: Fn(f64) -> f64>(&self, delta_t: F) -> ThinDiscField<'_, F> {
        let (a, b) = (self.inner_radius, self.outer_radius);
        let total_moment = integrate_adaptive(|r| delta_t(r) * r, a, b, QUAD_REL_TOL);
        ThinDiscField {
            disc: self,
            delta_t,
            total_moment,
        }
    }

    /// Closed form for ΔT = ΔT₀ (r/b)².
    pub fn quadratic_state(&self, delta_t0: f64, r: f64) -> DiscState {
        let (a2, b2, r2) = (self.inner_radius.powi(2), self.outer_radius.powi(2), r * r);
        let scale = self.alpha * delta_t0 / (4.0 * b2 * r2);
        let nu = self.poisson;
        DiscState {
            radial_stress: self.young * scale * (r2 - a2) * (b2 - r2),
            hoop_stress: self.young * scale * (r2 * b2 + r2 * a2 + a2 * b2 - 3.0 * r2 * r2),
            radial_displacement: scale
                * r
                * ((1.0 + nu) * (r2 * r2 + a2 * b2) + (1.0 - nu) * r2 * (a2 + b2)),
        }
    }

    /// Rim hoop factors σ_θ(a)/(EαΔT₀), σ_θ(b)/(EαΔT₀) for ΔT = ΔT₀ (r/b)²:
    /// ((1 − a²/b²)/2, −(1 − a²/b²)/2).
    pub fn rim_hoop_factors_quadratic(&self) -> (f64, f64) {
        let half = 0.5 * (1.0 - (self.inner_radius / self.outer_radius).powi(2));
        (half, -half)
    }
}

impl<F: Fn(f64) -> f64> ThinDiscField<'_, F> {
    /// I(r) = ∫_a^r ΔT(ρ) ρ dρ (K m²).
    pub fn first_moment(&self, r: f64) -> f64 {
        let a = self.disc.inner_radius;
        integrate_adaptive(|s| (self.delta_t)(s) * s, a, r, QUAD_REL_TOL)
    }

    /// σ_r, σ_θ and u at radius r.
    pub fn state(&self, r: f64) -> DiscState {
        let d = self.disc;
        let (a2, b2, r2) = (d.inner_radius.powi(2), d.outer_radius.powi(2), r * r);
        let (i_r, ratio) = (self.first_moment(r), self.total_moment / (b2 - a2));
        let ae = d.alpha * d.young;
        let nu = d.poisson;
        DiscState {
            radial_stress: ae / r2 * ((r2 - a2) * ratio - i_r),
            hoop_stress: ae / r2 * ((r2 + a2) * ratio + i_r - (self.delta_t)(r) * r2),
            radial_displacement: d.alpha
                * ((1.0 + nu) * i_r / r + (1.0 - nu) * r * ratio + (1.0 + nu) * a2 * ratio / r),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Cast-iron disc, assumed radii 40/125 mm (docs/physics.md#assumed-values), ν = 0.3 assumed.
    fn disc() -> ThinDiscThermalStress {
        ThinDiscThermalStress {
            inner_radius: 0.040,
            outer_radius: 0.125,
            young: 1.0e11,
            poisson: 0.3,
            alpha: 9e-6,
        }
    }

    /// A pad-band-like rise: 150 K Gaussian bump at r_e = 82.5 mm plus a mild gradient.
    fn band(r: f64) -> f64 {
        20.0 + 40.0 * r / 0.125 + 150.0 * (-((r - 0.0825) / 0.012).powi(2)).exp()
    }

    /// Residuals of equilibrium and of Hooke's law with ε from u, by central differences,
    /// relative to E α ΔT_max and α ΔT_max.
    fn check_field(
        state: &dyn Fn(f64) -> DiscState,
        delta_t: &dyn Fn(f64) -> f64,
        d: &ThinDiscThermalStress,
        dt_max: f64,
    ) {
        let (a, b) = (d.inner_radius, d.outer_radius);
        let (e, nu, al) = (d.young, d.poisson, d.alpha);
        let s_scale = e * al * dt_max;
        assert!(state(a).radial_stress.abs() < 1e-12 * s_scale, "σ_r(a)");
        assert!(state(b).radial_stress.abs() < 1e-12 * s_scale, "σ_r(b)");
        for i in 1..20 {
            let r = a + (b - a) * i as f64 / 20.0;
            let h = 1e-5 * r;
            let (m, c, p) = (state(r - h), state(r), state(r + h));
            let dsr = (p.radial_stress - m.radial_stress) / (2.0 * h);
            let eq = dsr + (c.radial_stress - c.hoop_stress) / r;
            assert!(
                eq.abs() * (b - a) < 1e-6 * s_scale,
                "equilibrium at r={r}: {eq:e}"
            );
            let eps_r = (p.radial_displacement - m.radial_displacement) / (2.0 * h);
            let eps_t = c.radial_displacement / r;
            let th = al * delta_t(r);
            let hooke_r = (c.radial_stress - nu * c.hoop_stress) / e + th;
            let hooke_t = (c.hoop_stress - nu * c.radial_stress) / e + th;
            assert!((eps_r - hooke_r).abs() < 1e-7 * al * dt_max, "ε_r at r={r}");
            assert!(
                (eps_t - hooke_t).abs() < 1e-12 * al * dt_max,
                "ε_θ at r={r}"
            );
        }
    }

    #[test]
    fn general_field_satisfies_bc_equilibrium_and_compatibility() {
        let d = disc();
        let field = d.with_temperature(band);
        check_field(&|r| field.state(r), &band, &d, 190.0);
    }

    #[test]
    fn quadratic_closed_form_satisfies_bc_equilibrium_and_compatibility() {
        let d = disc();
        let rise = |r: f64| 100.0 * (r / d.outer_radius).powi(2);
        check_field(&|r| d.quadratic_state(100.0, r), &rise, &d, 100.0);
    }

    #[test]
    fn closed_form_equals_general_version() {
        let d = disc();
        let field = d.with_temperature(|r| 100.0 * (r / d.outer_radius).powi(2));
        let s_scale = d.young * d.alpha * 100.0;
        for i in 0..=10 {
            let r = d.inner_radius + (d.outer_radius - d.inner_radius) * i as f64 / 10.0;
            let (g, c) = (field.state(r), d.quadratic_state(100.0, r));
            assert!((g.radial_stress - c.radial_stress).abs() < 1e-12 * s_scale);
            assert!((g.hoop_stress - c.hoop_stress).abs() < 1e-12 * s_scale);
            let u_scale = d.alpha * 100.0 * d.outer_radius;
            assert!((g.radial_displacement - c.radial_displacement).abs() < 1e-12 * u_scale);
        }
    }

    #[test]
    fn uniform_rise_is_stress_free_expansion() {
        let d = disc();
        let field = d.with_temperature(|_| 50.0);
        for r in [0.04, 0.07, 0.125] {
            let s = field.state(r);
            assert!(
                s.radial_stress.abs() < 1e-3 && s.hoop_stress.abs() < 1e-3,
                "r={r}"
            );
            assert!((s.radial_displacement - d.alpha * 50.0 * r).abs() < 1e-15);
        }
    }

    #[test]
    fn rim_hoop_factors_for_40_over_125() {
        let d = disc();
        let (fa, fb) = d.rim_hoop_factors_quadratic();
        // a/b = 0.32: (1 − 0.1024)/2 = 0.4488.
        assert!(
            (fa - 0.4488).abs() < 1e-12 && (fb + 0.4488).abs() < 1e-12,
            "{fa}, {fb}"
        );
        let field = d.with_temperature(|r| (r / d.outer_radius).powi(2));
        let ea = d.young * d.alpha;
        assert!((field.state(d.inner_radius).hoop_stress / ea - fa).abs() < 1e-12);
        assert!((field.state(d.outer_radius).hoop_stress / ea - fb).abs() < 1e-12);
    }
}
