//! Closed forms for nonlinear heat conduction: radiation and temperature-dependent
//! conductivity and heat capacity.
//!
//! - [`radiating_bar_end`]: 1D steady bar, fixed temperature at one end, radiation at the
//!   other (NAFEMS benchmark T2): the end temperature is the root of the flux balance
//!   k (T_fix − T)/L = εσ(T⁴ − T_sur⁴) (the conduction profile is linear).
//! - [`KirchhoffSlab`]: 1D steady slab with k(T) = k₀(1 + βT) between two fixed
//!   temperatures; the Kirchhoff transform U(T) = ∫₀ᵀ k = k₀(T + βT²/2) turns
//!   d/dx(k dT/dx) = 0 into U'' = 0, so U is linear in x and T(x) = (√(1 + 2βU/k₀) − 1)/β
//!   (Carslaw & Jaeger, *Conduction of Heat in Solids*, 2nd ed., §1.7 and ch. XV, the
//!   transform for a conductivity depending on temperature).
//! - [`radiation_cooling_time`]: a lumped body ρcV dT/dt = −εσA(T⁴ − a⁴) cools from T₀
//!   to T in t = (ρcV/(εσA)) (F(T₀) − F(T)), with the antiderivative of 1/(T⁴ − a⁴) by
//!   partial fractions 1/(T⁴ − a⁴) = (1/(2a²)) (1/(T² − a²) − 1/(T² + a²)):
//!   F(T) = ln((T − a)/(T + a))/(4a³) − atan(T/a)/(2a³), and F(T) = −1/(3T³) for a = 0.
//! - [`ManufacturedNonlinear`]: T = T₀ + A(1 − e^{−t/τ}) sin(πx/(2L)) on 0 ≤ x ≤ L with
//!   linear k(T), ρc(T); the source q_v = ρc(T) T_t − k'(T) T_x² − k(T) T_xx makes it
//!   exact, with T(0) = T₀ fixed and T_x(L) = 0.

use std::f64::consts::PI;

/// Root of k(T_fix − T)/L = εσ(T⁴ − T_sur⁴) for T ∈ [T_sur, T_fix], by bisection to
/// machine precision (the left side decreases and the right increases in T).
pub fn radiating_bar_end(
    k: f64,
    length: f64,
    t_fix: f64,
    emissivity: f64,
    sigma: f64,
    t_sur: f64,
) -> f64 {
    let g = |t: f64| k * (t_fix - t) / length - emissivity * sigma * (t.powi(4) - t_sur.powi(4));
    let (mut lo, mut hi) = (t_sur, t_fix);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The slab 0 ≤ x ≤ L with T(0) = `t_a`, T(L) = `t_b` and k(T) = k₀(1 + βT).
#[derive(Clone, Copy, Debug)]
pub struct KirchhoffSlab {
    pub k0: f64,
    pub beta: f64,
    pub length: f64,
    pub t_a: f64,
    pub t_b: f64,
}

impl KirchhoffSlab {
    /// U(T) = k₀(T + βT²/2).
    pub fn kirchhoff(&self, t: f64) -> f64 {
        self.k0 * (t + 0.5 * self.beta * t * t)
    }
    /// T(x) from U(x) = U_a + (U_b − U_a) x/L.
    pub fn temperature(&self, x: f64) -> f64 {
        let (ua, ub) = (self.kirchhoff(self.t_a), self.kirchhoff(self.t_b));
        let u = ua + (ub - ua) * x / self.length;
        ((1.0 + 2.0 * self.beta * u / self.k0).sqrt() - 1.0) / self.beta
    }
    /// The heat flux in +x, −k dT/dx = (U_a − U_b)/L (uniform).
    pub fn flux(&self) -> f64 {
        (self.kirchhoff(self.t_a) - self.kirchhoff(self.t_b)) / self.length
    }
}

/// Time for a lumped body of capacity `rho_c_v` = ρcV (J/K) and radiating area `area`
/// to cool from `t0` to `t` by radiation alone to surroundings at `a` (K).
pub fn radiation_cooling_time(
    rho_c_v: f64,
    area: f64,
    emissivity: f64,
    sigma: f64,
    a: f64,
    t0: f64,
    t: f64,
) -> f64 {
    let f = |t: f64| {
        if a == 0.0 {
            -1.0 / (3.0 * t.powi(3))
        } else {
            ((t - a) / (t + a)).ln() / (4.0 * a.powi(3)) - (t / a).atan() / (2.0 * a.powi(3))
        }
    };
    rho_c_v / (emissivity * sigma * area) * (f(t0) - f(t))
}

/// T = T₀ + A(1 − e^{−t/τ}) sin(πx/(2L)) with k = k₀(1 + β_k T), ρc = c₀(1 + β_c T).
#[derive(Clone, Copy, Debug)]
pub struct ManufacturedNonlinear {
    pub t0: f64,
    pub amplitude: f64,
    pub tau: f64,
    pub length: f64,
    pub k0: f64,
    pub beta_k: f64,
    pub c0: f64,
    pub beta_c: f64,
}

impl ManufacturedNonlinear {
    fn shape(&self, x: f64) -> (f64, f64, f64) {
        let w = PI / (2.0 * self.length);
        ((w * x).sin(), w * (w * x).cos(), -w * w * (w * x).sin())
    }
    pub fn temperature(&self, x: f64, t: f64) -> f64 {
        self.t0 + self.amplitude * (1.0 - (-t / self.tau).exp()) * self.shape(x).0
    }
    /// q_v = ρc(T) T_t − k'(T) T_x² − k(T) T_xx, W/m³.
    pub fn source(&self, x: f64, t: f64) -> f64 {
        let (s, sx, sxx) = self.shape(x);
        let g = self.amplitude * (1.0 - (-t / self.tau).exp());
        let gt = self.amplitude * (-t / self.tau).exp() / self.tau;
        let temp = self.t0 + g * s;
        let k = self.k0 * (1.0 + self.beta_k * temp);
        let rc = self.c0 * (1.0 + self.beta_c * temp);
        rc * gt * s - self.k0 * self.beta_k * (g * sx).powi(2) - k * g * sxx
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bar_end_balances_the_fluxes() {
        let t = radiating_bar_end(55.6, 0.1, 1000.0, 0.98, 5.67e-8, 300.0);
        let lhs = 55.6 * (1000.0 - t) / 0.1;
        let rhs = 0.98 * 5.67e-8 * (t.powi(4) - 300f64.powi(4));
        assert!((lhs - rhs).abs() < 1e-8 * lhs, "{lhs} {rhs}");
        assert!((t - 927.0).abs() < 0.5, "{t}");
    }

    #[test]
    fn kirchhoff_slab_solves_its_equation() {
        let s = KirchhoffSlab {
            k0: 50.0,
            beta: 1e-3,
            length: 0.05,
            t_a: 1000.0,
            t_b: 300.0,
        };
        assert!((s.temperature(0.0) - 1000.0).abs() < 1e-9);
        assert!((s.temperature(0.05) - 300.0).abs() < 1e-9);
        // −k(T) T' is uniform and equals the flux (central differences)
        for x in [0.005, 0.02, 0.041] {
            let h = 1e-6;
            let dt = (s.temperature(x + h) - s.temperature(x - h)) / (2.0 * h);
            let q = -50.0 * (1.0 + 1e-3 * s.temperature(x)) * dt;
            assert!((q - s.flux()).abs() < 1e-5 * s.flux(), "{q} {}", s.flux());
        }
    }

    #[test]
    fn cooling_time_solves_the_lumped_ode() {
        // dt/dT = −ρcV/(εσA (T⁴ − a⁴)), checked by central differences of t(T)
        let (c, a_r, e, s, a) = (7200.0, 0.01, 0.8, 5.67e-8, 300.0);
        for t in [400.0, 650.0, 880.0] {
            let h = 1e-3;
            let d = (radiation_cooling_time(c, a_r, e, s, a, 900.0, t + h)
                - radiation_cooling_time(c, a_r, e, s, a, 900.0, t - h))
                / (2.0 * h);
            let exact = -c / (e * s * a_r * (t.powi(4) - a.powi(4)));
            assert!((d - exact).abs() < 1e-6 * exact.abs(), "{d} {exact}");
        }
        assert_eq!(radiation_cooling_time(c, a_r, e, s, a, 900.0, 900.0), 0.0);
        let d0 = (radiation_cooling_time(c, a_r, e, s, 0.0, 900.0, 600.0 + 1e-3)
            - radiation_cooling_time(c, a_r, e, s, 0.0, 900.0, 600.0 - 1e-3))
            / 2e-3;
        assert!((d0 + c / (e * s * a_r * 600f64.powi(4))).abs() < 1e-6 * d0.abs());
    }

    #[test]
    fn manufactured_source_balances_the_equation() {
        let m = ManufacturedNonlinear {
            t0: 300.0,
            amplitude: 400.0,
            tau: 2.0,
            length: 0.01,
            k0: 40.0,
            beta_k: 5e-4,
            c0: 3.5e6,
            beta_c: 4e-4,
        };
        // ρc T_t − (k T_x)_x by central differences
        let (x, t, h, ht) = (0.0063, 1.3, 1e-5, 1e-5);
        let k = |x: f64| m.k0 * (1.0 + m.beta_k * m.temperature(x, t));
        let flux = |x: f64| k(x) * (m.temperature(x + h, t) - m.temperature(x - h, t)) / (2.0 * h);
        let div = (flux(x + h) - flux(x - h)) / (2.0 * h);
        let tt = (m.temperature(x, t + ht) - m.temperature(x, t - ht)) / (2.0 * ht);
        let rc = m.c0 * (1.0 + m.beta_c * m.temperature(x, t));
        let lhs = rc * tt - div;
        assert!(
            (lhs - m.source(x, t)).abs() < 1e-4 * m.source(x, t).abs(),
            "{lhs} {}",
            m.source(x, t)
        );
    }
}
