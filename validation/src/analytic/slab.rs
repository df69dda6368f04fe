//! 1D slab heated at one face by a linearly decaying flux, adiabatic at the other.
//!
//! This is the through-thickness problem of a braking disc (docs/physics.md#braking-load, docs/physics.md#strip): x from the
//! friction face (x = 0) to the mid-plane (x = L), flux q(t) = q₀(1 − t/t_s) during the stop.
//!
//! ```text
//! ∂θ/∂t = α ∂²θ/∂x²,  0 < x < L,   θ = T − T₀,  θ(x, 0) = 0,
//! −k ∂θ/∂x (0, t) = q(t),   ∂θ/∂x (L, t) = 0,
//! q(t) = q₀ (1 − t/t_s) for 0 ≤ t ≤ t_s,  0 afterwards.
//! ```
//!
//! # Derivation
//!
//! By linearity q(t) = q₀(1 − t/t_s) + H(t − t_s)·(q₀/t_s)(t − t_s), so
//! θ = Φ(x, t; q₀, −q₀/t_s) + H(t − t_s) Φ(x, t − t_s; 0, q₀/t_s), where Φ(x, s; A, B) is the
//! response to the flux A + B s switched on at s = 0. Φ has two exact representations:
//!
//! **Eigenfunction series** (Carslaw & Jaeger, *Conduction of Heat in Solids*, 2nd ed.,
//! ch. III, slab with prescribed surface flux). Project on cos λₙx, λₙ = nπ/L. Two
//! integrations by parts with the boundary conditions give, for bₙ = ∫₀ᴸ θ cos λₙx dx,
//! bₙ' + αλₙ² bₙ = α q(s)/k. For n = 0 this is the energy balance: the mean rises as
//! (As + Bs²/2)/(ρcL). For n ≥ 1, with θ's coefficient aₙ = 2bₙ/L and a linear right-hand
//! side, aₙ = (2/(kL))[(A + Bs)/λₙ² − B/(αλₙ⁴)] − (2/(kL))(A/λₙ² − B/(αλₙ⁴)) e^{−αλₙ²s}.
//! The non-decaying part is summed in closed form with the Bernoulli-polynomial series
//! (0 ≤ z = πx/L ≤ π):
//!
//! ```text
//! Σ cos nz / n² = π²/6 − πz/2 + z²/4,
//! Σ cos nz / n⁴ = π⁴/90 − π²z²/12 + πz³/12 − z⁴/48,
//! ```
//!
//! so only the e^{−αλₙ²s} terms are summed numerically; they converge like a Gaussian and
//! need ≤ 10 terms for αs/L² ≥ 0.05. For t > t_s the two non-decaying parts cancel exactly
//! (the current flux and its rate are zero), which avoids any cancellation at late times.
//!
//! **Images** (short times). The semi-infinite solid with surface flux A + B s has
//! (Carslaw & Jaeger ch. II, flux ∝ t^{n/2}, by Laplace transform:
//! θ̄ = q̄ √α /(k√p) e^{−x√(p/α)} and p^{−1−n/2}e^{−a√p} ↔ (4s)^{n/2} iⁿerfc(a/(2√s)))
//!
//! ```text
//! φ(x, s) = (√α/k) [ A (4s)^{1/2} ierfc ξ + B (4s)^{3/2} i³erfc ξ ],   ξ = x/(2√(αs)).
//! ```
//!
//! Mirroring in both faces makes the slab a 2L-periodic even extension, so
//! Φ = Σ_{m∈ℤ} φ(|x − 2mL|, s); it converges like e^{−m²L²/(αs)} and is used for
//! αs/L² < 0.05. The two forms agree to round-off in their overlap (tested).

use super::special::{i3erfc, ierfc};
use std::f64::consts::PI;

/// Below this Fourier number αs/L² the image sum is used, above it the eigen-series.
const FOURIER_SWITCH: f64 = 0.05;
/// Series terms are dropped once e^{−αλₙ²s} < e^{−40} ≈ 4e-18.
const SERIES_CUTOFF_EXPONENT: f64 = 40.0;
/// Image terms are dropped once their ξ exceeds this (ierfc 7 ≈ 4e-24).
const IMAGE_CUTOFF_XI: f64 = 7.0;

/// Exact temperature of a slab 0 ≤ x ≤ L, initially at T₀, with flux
/// q(t) = q₀(1 − t/t_s) into x = 0 for 0 ≤ t ≤ t_s (zero afterwards), adiabatic at x = L.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlabDecayingFlux {
    /// k (W/m K).
    pub conductivity: f64,
    /// α = k/(ρc) (m²/s).
    pub diffusivity: f64,
    /// L (m).
    pub thickness: f64,
    /// q₀, flux into the slab at t = 0 (W/m²).
    pub q0: f64,
    /// t_s, time at which the flux has decayed to zero (s).
    pub stop_time: f64,
    /// T₀, initial uniform temperature (K).
    pub t0: f64,
}

impl SlabDecayingFlux {
    /// ρc = k/α (J/m³ K).
    pub fn volumetric_heat_capacity(&self) -> f64 {
        self.conductivity / self.diffusivity
    }

    /// q(t) = q₀(1 − t/t_s) on [0, t_s], zero outside (W/m²).
    pub fn flux(&self, t: f64) -> f64 {
        if (0.0..self.stop_time).contains(&t) {
            self.q0 * (1.0 - t / self.stop_time)
        } else {
            0.0
        }
    }

    /// Heat that has entered per unit area, ∫₀ᵗ q dt = q₀(s − s²/(2t_s)), s = min(t, t_s) (J/m²).
    pub fn heat_in(&self, t: f64) -> f64 {
        let s = t.clamp(0.0, self.stop_time);
        self.q0 * (s - s * s / (2.0 * self.stop_time))
    }

    /// Exact mean temperature T₀ + ∫₀ᵗ q dt /(ρcL) (energy balance, adiabatic back face).
    pub fn mean_temperature(&self, t: f64) -> f64 {
        self.t0 + self.heat_in(t) / (self.volumetric_heat_capacity() * self.thickness)
    }

    /// T(x, t); x is clamped to [0, L], T = T₀ for t ≤ 0.
    pub fn temperature(&self, x: f64, t: f64) -> f64 {
        if t <= 0.0 {
            return self.t0;
        }
        let x = x.clamp(0.0, self.thickness);
        let (q0, ts) = (self.q0, self.stop_time);
        if t <= ts {
            return self.t0 + self.response(x, t, q0, -q0 / ts);
        }
        let s = t - ts;
        let rise = if self.fourier(s) < FOURIER_SWITCH || self.fourier(t) < FOURIER_SWITCH {
            self.response(x, t, q0, -q0 / ts) + self.response(x, s, 0.0, q0 / ts)
        } else {
            // Both series: the non-decaying parts cancel (zero flux, zero flux rate).
            self.mean_temperature(t) - self.t0
                + self.decaying_sum(x, t, q0, -q0 / ts)
                + self.decaying_sum(x, s, 0.0, q0 / ts)
        };
        self.t0 + rise
    }

    /// Fourier number αs/L².
    fn fourier(&self, s: f64) -> f64 {
        self.diffusivity * s / (self.thickness * self.thickness)
    }

    /// Φ(x, s; A, B): rise due to the flux A + B s switched on at s = 0.
    fn response(&self, x: f64, s: f64, a: f64, b: f64) -> f64 {
        if self.fourier(s) < FOURIER_SWITCH {
            self.images(x, s, a, b)
        } else {
            self.series(x, s, a, b)
        }
    }

    /// Eigen-series form of Φ: mean + closed-form quasi-steady part + decaying sum.
    fn series(&self, x: f64, s: f64, a: f64, b: f64) -> f64 {
        let (k, l, alpha) = (self.conductivity, self.thickness, self.diffusivity);
        let mean = (a * s + 0.5 * b * s * s) / (self.volumetric_heat_capacity() * l);
        let z = PI * x / l;
        let (sum2, sum4) = bernoulli_cosine_sums(z);
        let l_pi = l / PI;
        let s1 = l_pi * l_pi * sum2; // Σ cos λx / λ²
        let s2 = l_pi.powi(4) * sum4; // Σ cos λx / λ⁴
        let quasi_steady = 2.0 / (k * l) * ((a + b * s) * s1 - b / alpha * s2);
        mean + quasi_steady + self.decaying_sum(x, s, a, b)
    }

    /// −(2/(kL)) Σₙ (A/λₙ² − B/(αλₙ⁴)) e^{−αλₙ²s} cos λₙx.
    fn decaying_sum(&self, x: f64, s: f64, a: f64, b: f64) -> f64 {
        let (k, l, alpha) = (self.conductivity, self.thickness, self.diffusivity);
        let mut sum = 0.0;
        for n in 1.. {
            let lambda = n as f64 * PI / l;
            let lambda2 = lambda * lambda;
            let exponent = alpha * lambda2 * s;
            if exponent > SERIES_CUTOFF_EXPONENT {
                break;
            }
            let coeff = a / lambda2 - b / (alpha * lambda2 * lambda2);
            sum += coeff * (-exponent).exp() * (lambda * x).cos();
        }
        -2.0 / (k * l) * sum
    }

    /// Image form of Φ: Σ_m φ(|x − 2mL|, s).
    fn images(&self, x: f64, s: f64, a: f64, b: f64) -> f64 {
        let l = self.thickness;
        let spread = 2.0 * (self.diffusivity * s).sqrt();
        let mut sum = self.half_space(x / spread, s, a, b);
        for m in 1.. {
            let near = (2.0 * m as f64 * l - x) / spread;
            if near > IMAGE_CUTOFF_XI {
                break;
            }
            let far = (2.0 * m as f64 * l + x) / spread;
            sum += self.half_space(near, s, a, b) + self.half_space(far, s, a, b);
        }
        sum
    }

    /// φ at ξ = x/(2√(αs)): (√α/k)[A (4s)^{1/2} ierfc ξ + B (4s)^{3/2} i³erfc ξ].
    fn half_space(&self, xi: f64, s: f64, a: f64, b: f64) -> f64 {
        let root = (4.0 * s).sqrt();
        self.diffusivity.sqrt() / self.conductivity
            * (a * root * ierfc(xi) + b * root * root * root * i3erfc(xi))
    }
}

/// (Σ_{n≥1} cos nz/n², Σ_{n≥1} cos nz/n⁴) for 0 ≤ z ≤ 2π (Bernoulli polynomials B₂, B₄).
fn bernoulli_cosine_sums(z: f64) -> (f64, f64) {
    let z2 = z * z;
    let sum2 = PI * PI / 6.0 - PI * z / 2.0 + z2 / 4.0;
    let sum4 = PI.powi(4) / 90.0 - PI * PI * z2 / 12.0 + PI * z2 * z / 12.0 - z2 * z2 / 48.0;
    (sum2, sum4)
}

#[cfg(test)]
mod tests {
    use super::super::special::integrate_gauss;
    use super::*;

    /// Cast-iron disc, 191 kg, r_e 55 mm, 60 km/h (docs/physics.md#braking-load): half thickness 3 mm.
    fn brake() -> SlabDecayingFlux {
        SlabDecayingFlux {
            conductivity: 48.0,
            diffusivity: 48.0 / (7228.0 * 419.0),
            thickness: 0.003,
            q0: 528_117.0,
            stop_time: 5.128,
            t0: 300.0,
        }
    }

    #[test]
    fn bernoulli_sums_match_direct_summation() {
        for z in [0.0, 0.4, 1.3, 2.9, PI] {
            let (s2, s4) = bernoulli_cosine_sums(z);
            let n_max = 2_000_000;
            let mut d2 = 0.0;
            let mut d4 = 0.0;
            for n in (1..=n_max).rev() {
                let n = n as f64;
                d2 += (n * z).cos() / (n * n);
                d4 += (n * z).cos() / (n * n * n * n);
            }
            // Tail of Σ cos/n² is O(1/n_max) (at z = 0 exactly 1/n_max).
            assert!((s2 - d2).abs() < 1.0 / n_max as f64, "z={z}: {s2} vs {d2}");
            assert!((s4 - d4).abs() < 1e-15, "z={z}: {s4} vs {d4}");
        }
    }

    #[test]
    fn images_and_series_agree_in_their_overlap() {
        let slab = brake();
        let l2_alpha = slab.thickness.powi(2) / slab.diffusivity;
        let (a, b) = (slab.q0, -slab.q0 / slab.stop_time);
        let mut worst: f64 = 0.0;
        // Fo = 1.76e-4 is t = 1e-4 s for the brake values (series: ~150 terms).
        for fo in [1.76e-4, 1e-3, 0.01, 0.03, 0.05, 0.1, 0.3, 1.0] {
            let s = fo * l2_alpha;
            for i in 0..=10 {
                let x = slab.thickness * i as f64 / 10.0;
                let (im, se) = (slab.images(x, s, a, b), slab.series(x, s, a, b));
                // Relative to the surface value (the field's scale at this time).
                let scale = slab.series(0.0, s, a, b).abs();
                worst = worst.max((im - se).abs() / scale);
            }
        }
        assert!(worst < 1e-12, "worst relative difference {worst:e}");
    }

    #[test]
    fn mean_over_thickness_equals_energy_balance() {
        let slab = brake();
        let ts = slab.stop_time;
        for t in [1e-3, 0.02, 0.1, 1.0, ts, 1.001 * ts, 1.5 * ts, 3.0 * ts] {
            let mean = integrate_gauss(|x| slab.temperature(x, t), 0.0, slab.thickness, 200)
                / slab.thickness;
            let err = (mean - slab.mean_temperature(t)).abs();
            assert!(
                err < 1e-9,
                "t={t}: quadrature {mean}, energy {}",
                slab.mean_temperature(t)
            );
        }
        // Mean rise at t_s = q₀ t_s/(2ρcL) ≈ 149 K.
        let rise = slab.mean_temperature(ts) - slab.t0;
        let expected = 0.5 * slab.q0 * ts / (slab.volumetric_heat_capacity() * slab.thickness);
        assert!((rise - expected).abs() < 1e-9 * expected);
    }

    #[test]
    fn surface_flux_and_adiabatic_back_face() {
        let slab = brake();
        let (k, l, ts) = (slab.conductivity, slab.thickness, slab.stop_time);
        for t in [1e-4, 1e-2, 0.03, 0.5, 2.0, 5.0, 1.01 * ts, 2.0 * ts] {
            let h = 1e-3 * (slab.diffusivity * t).sqrt().min(l);
            let f = |x: f64| slab.temperature(x, t);
            // One-sided second-order differences, truncation error O(h²).
            let d0 = (-3.0 * f(0.0) + 4.0 * f(h) - f(2.0 * h)) / (2.0 * h);
            let dl = (3.0 * f(l) - 4.0 * f(l - h) + f(l - 2.0 * h)) / (2.0 * h);
            let flux_err = (-k * d0 - slab.flux(t)).abs() / slab.q0;
            assert!(
                flux_err < 1e-5,
                "t={t}: −k T'(0) = {}, q = {}",
                -k * d0,
                slab.flux(t)
            );
            assert!(
                (k * dl).abs() / slab.q0 < 1e-5,
                "t={t}: k T'(L) = {}",
                k * dl
            );
        }
    }

    #[test]
    fn initial_state_and_continuity_at_stop_time() {
        let slab = brake();
        assert_eq!(slab.temperature(0.0, 0.0), slab.t0);
        // Back face has not felt the flux after 1 ms (ξ = L/(2√(αt)) ≈ 12).
        assert!((slab.temperature(slab.thickness, 1e-3) - slab.t0).abs() < 1e-12);
        let ts = slab.stop_time;
        for x in [0.0, 0.0015, 0.003] {
            let (before, after) = (slab.temperature(x, ts), slab.temperature(x, ts + 1e-9));
            assert!((before - after).abs() < 1e-6, "x={x}: {before} vs {after}");
        }
    }

    /// Independent reference: cell-centred finite volumes, 400 cells, Crank–Nicolson with
    /// 20 000 steps up to 2t_s (the first step replaced by two backward-Euler half steps,
    /// Rannacher start-up, to damp the stiff modes excited by the sudden flux).
    #[test]
    fn agrees_with_fine_crank_nicolson() {
        let slab = brake();
        let (n, steps) = (400, 20_000);
        let h = slab.thickness / n as f64;
        let dt = 2.0 * slab.stop_time / steps as f64;
        let r = slab.diffusivity / (h * h);
        let source = 1.0 / (slab.volumetric_heat_capacity() * h);
        let mut temp = vec![slab.t0; n];
        let mut rhs = vec![0.0; n];
        let (mut cp, mut dp) = (vec![0.0; n], vec![0.0; n]);
        // Solve (I − θ dt A) Tⁿ⁺¹ = (I + (1−θ) dt A) Tⁿ + dt·s, A = r·tridiag(1, −2, 1)
        // with one-sided ends (flux into cell 0, nothing out of cell n−1).
        let mut step = |temp: &mut Vec<f64>, theta: f64, dt: f64, q_eff: f64| {
            let diag_a = |i: usize| if i == 0 || i == n - 1 { -r } else { -2.0 * r };
            for i in 0..n {
                let mut at = diag_a(i) * temp[i];
                if i > 0 {
                    at += r * temp[i - 1];
                }
                if i < n - 1 {
                    at += r * temp[i + 1];
                }
                rhs[i] = temp[i] + (1.0 - theta) * dt * at;
            }
            rhs[0] += dt * q_eff * source;
            // Thomas algorithm, off-diagonals −θ dt r.
            let off = -theta * dt * r;
            for i in 0..n {
                let diag = 1.0 - theta * dt * diag_a(i);
                let denom = if i == 0 { diag } else { diag - off * cp[i - 1] };
                cp[i] = off / denom;
                dp[i] = (rhs[i] - if i == 0 { 0.0 } else { off * dp[i - 1] }) / denom;
            }
            for i in (0..n).rev() {
                temp[i] = dp[i] - if i == n - 1 { 0.0 } else { cp[i] * temp[i + 1] };
            }
        };
        step(&mut temp, 1.0, 0.5 * dt, slab.flux(0.5 * dt));
        step(&mut temp, 1.0, 0.5 * dt, slab.flux(dt));
        let checks = [200, 2_000, 10_000, 12_000, 20_000];
        let mut worst: f64 = 0.0;
        for k in 1..steps {
            let t_new = (k + 1) as f64 * dt;
            let q_mid = 0.5 * (slab.flux(k as f64 * dt) + slab.flux(t_new));
            step(&mut temp, 0.5, dt, q_mid);
            if checks.contains(&(k + 1)) {
                for (i, tv) in temp.iter().enumerate() {
                    let x = (i as f64 + 0.5) * h;
                    worst = worst.max((tv - slab.temperature(x, t_new)).abs());
                }
            }
        }
        assert!(worst < 1e-3, "max |T_FD − T_exact| = {worst:e} K");
    }
}
