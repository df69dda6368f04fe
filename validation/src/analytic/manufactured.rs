//! Smooth exact 2D fields for spatial and temporal convergence tests on a rectangle
//! [0, Lx] × [0, Ly].
//!
//! **Transient, adiabatic.** Separation of variables (Carslaw & Jaeger, *Conduction of Heat
//! in Solids*, 2nd ed., ch. V, rectangular regions) for ∂T/∂t = α ∇²T with ∂T/∂n = 0 on all
//! four edges: the product of the first Neumann eigenfunctions,
//!
//! ```text
//! T = T₀ + A e^{−λt} cos(πx/Lx) cos(πy/Ly),   λ = α π² (1/Lx² + 1/Ly²),
//! ```
//!
//! since ∇² of the product is −π²(1/Lx² + 1/Ly²) times it and sin vanishes at 0 and L.
//! No source term is needed; the mean stays T₀ (zero net flux).
//!
//! **Steady, Dirichlet.** sin(πx/Lx) sinh(πy/Lx) is harmonic (−(π/Lx)² + (π/Lx)² = 0), so
//!
//! ```text
//! T = sin(πx/Lx) sinh(πy/Lx) / sinh(πLy/Lx)
//! ```
//!
//! solves ∇²T = 0 with T = 0 on x = 0, x = Lx, y = 0 and T = sin(πx/Lx) on y = Ly.
//! On the square Lx = Ly = L it is sin(πx/L) sinh(πy/L)/sinh π.

use std::f64::consts::PI;

/// T = T₀ + A e^{−λt} cos(πx/Lx) cos(πy/Ly): exact, adiabatic, source-free.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CosineDecay2d {
    /// Lx (m).
    pub lx: f64,
    /// Ly (m).
    pub ly: f64,
    /// α (m²/s).
    pub diffusivity: f64,
    /// T₀ (K).
    pub t0: f64,
    /// A (K).
    pub amplitude: f64,
}

impl CosineDecay2d {
    /// λ = α π² (1/Lx² + 1/Ly²) (1/s).
    pub fn decay_rate(&self) -> f64 {
        self.diffusivity * PI * PI * (self.lx.powi(-2) + self.ly.powi(-2))
    }

    /// T(x, y, t).
    pub fn temperature(&self, x: f64, y: f64, t: f64) -> f64 {
        let (kx, ky) = (PI / self.lx, PI / self.ly);
        self.t0 + self.amplitude * (-self.decay_rate() * t).exp() * (kx * x).cos() * (ky * y).cos()
    }

    /// ∇T(x, y, t).
    pub fn gradient(&self, x: f64, y: f64, t: f64) -> [f64; 2] {
        let (kx, ky) = (PI / self.lx, PI / self.ly);
        let a = self.amplitude * (-self.decay_rate() * t).exp();
        [
            -a * kx * (kx * x).sin() * (ky * y).cos(),
            -a * ky * (kx * x).cos() * (ky * y).sin(),
        ]
    }
}

/// T = sin(πx/Lx) sinh(πy/Lx)/sinh(πLy/Lx): harmonic, Dirichlet data on all edges.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HarmonicSinSinh {
    /// Lx (m).
    pub lx: f64,
    /// Ly (m).
    pub ly: f64,
}

impl HarmonicSinSinh {
    /// T(x, y).
    pub fn temperature(&self, x: f64, y: f64) -> f64 {
        let k = PI / self.lx;
        (k * x).sin() * (k * y).sinh() / (k * self.ly).sinh()
    }

    /// ∇T(x, y).
    pub fn gradient(&self, x: f64, y: f64) -> [f64; 2] {
        let k = PI / self.lx;
        let s = k / (k * self.ly).sinh();
        [
            s * (k * x).cos() * (k * y).sinh(),
            s * (k * x).sin() * (k * y).cosh(),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decay() -> CosineDecay2d {
        CosineDecay2d {
            lx: 0.085,
            ly: 0.003,
            diffusivity: 1.585e-5,
            t0: 300.0,
            amplitude: 10.0,
        }
    }

    #[test]
    fn cosine_decay_solves_the_heat_equation() {
        let f = decay();
        let t = 0.3 / f.decay_rate();
        let (hx, hy, ht) = (1e-4 * f.lx, 1e-4 * f.ly, 1e-5 / f.decay_rate());
        for (x, y) in [(0.01, 0.001), (0.05, 0.0025), (0.07, 0.0004)] {
            let u = |x, y, t| f.temperature(x, y, t);
            let c = u(x, y, t);
            let lap = (u(x + hx, y, t) - 2.0 * c + u(x - hx, y, t)) / (hx * hx)
                + (u(x, y + hy, t) - 2.0 * c + u(x, y - hy, t)) / (hy * hy);
            let dtdt = (u(x, y, t + ht) - u(x, y, t - ht)) / (2.0 * ht);
            let scale = f.amplitude * f.decay_rate();
            assert!(
                (dtdt - f.diffusivity * lap).abs() < 1e-5 * scale,
                "({x}, {y})"
            );
            // Analytic gradient against finite differences.
            let g = f.gradient(x, y, t);
            let gx = (u(x + hx, y, t) - u(x - hx, y, t)) / (2.0 * hx);
            assert!((g[0] - gx).abs() < 1e-6 * f.amplitude / f.lx);
        }
        for s in [0.0, 0.3, 0.9] {
            let g0 = f.gradient(0.0, s * f.ly, t);
            let g1 = f.gradient(f.lx, s * f.ly, t);
            let g2 = f.gradient(s * f.lx, f.ly, t);
            assert!(g0[0].abs() + g1[0].abs() + g2[1].abs() < 1e-9 * f.amplitude / f.ly);
        }
    }

    #[test]
    fn sin_sinh_is_harmonic_with_the_stated_boundary_values() {
        let f = HarmonicSinSinh { lx: 0.04, ly: 0.03 };
        let h = 1e-4 * f.lx;
        for (x, y) in [(0.01, 0.01), (0.02, 0.025), (0.035, 0.005)] {
            let u = |x, y| f.temperature(x, y);
            let lap =
                (u(x + h, y) + u(x - h, y) + u(x, y + h) + u(x, y - h) - 4.0 * u(x, y)) / (h * h);
            assert!(lap.abs() * f.lx * f.lx < 1e-6, "({x}, {y}): {lap:e}");
            let gy = (u(x, y + h) - u(x, y - h)) / (2.0 * h);
            assert!((f.gradient(x, y)[1] - gy).abs() < 1e-6 / f.lx);
        }
        for s in [0.1, 0.5, 0.8] {
            assert!(f.temperature(0.0, s * f.ly).abs() < 1e-15);
            assert!(f.temperature(f.lx, s * f.ly).abs() < 1e-15);
            assert!(f.temperature(s * f.lx, 0.0).abs() < 1e-15);
            let top = (PI * s).sin();
            assert!((f.temperature(s * f.lx, f.ly) - top).abs() < 1e-15);
        }
        // Square: sin(πx/L) sinh(πy/L)/sinh π.
        let sq = HarmonicSinSinh { lx: 1.0, ly: 1.0 };
        let want = (PI * 0.3).sin() * (PI * 0.6).sinh() / PI.sinh();
        assert!((sq.temperature(0.3, 0.6) - want).abs() < 1e-15);
    }
}
