//! Steady radial conduction in an annulus r_i ≤ r ≤ r_o (constant k, no source).
//!
//! ```text
//! (1/r) d/dr (r dT/dr) = 0   ⇒   r T' = B,   T(r) = A + B ln r.
//! ```
//!
//! The heat flowing outward through every circle is the same, Q' = −2πk B per unit axial
//! length (Carslaw & Jaeger, *Conduction of Heat in Solids*, 2nd ed., ch. VII, steady flow
//! in the hollow cylinder; any heat-transfer text, e.g. Incropera, the cylindrical wall).
//! The two constants follow from one condition at each radius:
//!
//! - temperatures T_i, T_o: B = (T_o − T_i)/ln(r_o/r_i), T = T_i + B ln(r/r_i);
//! - flux q_i into the solid at r_i (−k T'(r_i) = q_i, i.e. flowing in +r) and T_o at r_o:
//!   B = −q_i r_i/k, T = T_o + (q_i r_i/k) ln(r_o/r);
//! - flux q_i at r_i and convection −k T'(r_o) = h (T(r_o) − T_∞) at r_o: the same B, and
//!   T(r_o) = T_∞ + q_i r_i/(h r_o) from the outer balance.

/// T(r) = `offset` + `log_coefficient` · ln r (r in m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnnulusSteady {
    /// A (K).
    pub offset: f64,
    /// B = r dT/dr (K).
    pub log_coefficient: f64,
}

/// Steady annulus with prescribed temperatures T(r_i) = t_i, T(r_o) = t_o.
pub fn annulus_steady(r_i: f64, r_o: f64, t_i: f64, t_o: f64) -> AnnulusSteady {
    AnnulusSteady::dirichlet(r_i, r_o, t_i, t_o)
}

impl AnnulusSteady {
    /// Prescribed temperatures T(r_i) = t_i, T(r_o) = t_o.
    pub fn dirichlet(r_i: f64, r_o: f64, t_i: f64, t_o: f64) -> Self {
        let b = (t_o - t_i) / (r_o / r_i).ln();
        Self::through(r_i, t_i, b)
    }

    /// Flux `q_i` (W/m²) entering the solid at r_i, temperature `t_o` at r_o.
    pub fn inner_flux_outer_temperature(
        r_i: f64,
        r_o: f64,
        conductivity: f64,
        q_i: f64,
        t_o: f64,
    ) -> Self {
        Self::through(r_o, t_o, -q_i * r_i / conductivity)
    }

    /// Flux `q_i` entering at r_i, convection to `t_inf` with coefficient `h` at r_o.
    pub fn inner_flux_outer_convection(
        r_i: f64,
        r_o: f64,
        conductivity: f64,
        q_i: f64,
        h: f64,
        t_inf: f64,
    ) -> Self {
        let t_o = t_inf + q_i * r_i / (h * r_o);
        Self::inner_flux_outer_temperature(r_i, r_o, conductivity, q_i, t_o)
    }

    /// The field with r T' = `b` passing through T(r0) = t.
    fn through(r0: f64, t: f64, b: f64) -> Self {
        Self {
            offset: t - b * r0.ln(),
            log_coefficient: b,
        }
    }

    /// T(r).
    pub fn temperature(&self, r: f64) -> f64 {
        self.offset + self.log_coefficient * r.ln()
    }

    /// dT/dr = B/r.
    pub fn gradient(&self, r: f64) -> f64 {
        self.log_coefficient / r
    }

    /// Outward radial flux −k dT/dr (W/m²).
    pub fn radial_flux(&self, conductivity: f64, r: f64) -> f64 {
        -conductivity * self.gradient(r)
    }

    /// Outward heat rate per unit axial length 2πr·(−k T') = −2πkB (W/m), independent of r.
    pub fn heat_rate_per_length(&self, conductivity: f64) -> f64 {
        -2.0 * std::f64::consts::PI * conductivity * self.log_coefficient
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const R_I: f64 = 0.040;
    const R_O: f64 = 0.125;
    const K: f64 = 48.0;

    /// Residual of T'' + T'/r = 0 by central differences, relative to |T'|/r.
    fn ode_residual(field: &AnnulusSteady, r: f64) -> f64 {
        let h = 1e-4 * r;
        let (tm, t, tp) = (
            field.temperature(r - h),
            field.temperature(r),
            field.temperature(r + h),
        );
        let d2 = (tp - 2.0 * t + tm) / (h * h);
        let d1 = (tp - tm) / (2.0 * h);
        (d2 + d1 / r).abs() / (d1.abs() / r)
    }

    fn fd_gradient(field: &AnnulusSteady, r: f64) -> f64 {
        let h = 1e-6 * r;
        (field.temperature(r + h) - field.temperature(r - h)) / (2.0 * h)
    }

    #[test]
    fn dirichlet_satisfies_ode_and_both_temperatures() {
        let field = annulus_steady(R_I, R_O, 400.0, 300.0);
        assert!((field.temperature(R_I) - 400.0).abs() < 1e-12);
        assert!((field.temperature(R_O) - 300.0).abs() < 1e-12);
        for i in 1..10 {
            let r = R_I + (R_O - R_I) * i as f64 / 10.0;
            assert!(ode_residual(&field, r) < 1e-5, "r={r}");
        }
        // Heat rate equals 2πk(T_i − T_o)/ln(r_o/r_i).
        let q = 2.0 * std::f64::consts::PI * K * 100.0 / (R_O / R_I).ln();
        assert!((field.heat_rate_per_length(K) - q).abs() < 1e-9 * q);
    }

    #[test]
    fn inner_flux_outer_temperature_by_finite_differences() {
        let q_i = 2.0e4;
        let field = AnnulusSteady::inner_flux_outer_temperature(R_I, R_O, K, q_i, 300.0);
        assert!((field.temperature(R_O) - 300.0).abs() < 1e-12);
        let flux = -K * fd_gradient(&field, R_I);
        assert!((flux - q_i).abs() < 1e-6 * q_i, "−k T'(r_i) = {flux}");
        assert!(ode_residual(&field, 0.08) < 1e-5);
        // Flux decays as 1/r: energy conservation.
        let outer = field.radial_flux(K, R_O);
        assert!((outer * R_O - q_i * R_I).abs() < 1e-9 * q_i * R_I);
    }

    #[test]
    fn inner_flux_outer_convection_balances_at_the_rim() {
        let (q_i, h, t_inf) = (2.0e4, 120.0, 300.0);
        let field = AnnulusSteady::inner_flux_outer_convection(R_I, R_O, K, q_i, h, t_inf);
        let conducted = -K * fd_gradient(&field, R_O);
        let convected = h * (field.temperature(R_O) - t_inf);
        assert!(
            (conducted - convected).abs() < 1e-6 * convected,
            "{conducted} vs {convected}"
        );
        assert!((-K * fd_gradient(&field, R_I) - q_i).abs() < 1e-6 * q_i);
    }
}
