//! Piecewise-linear functions of temperature f(T) with their exact antiderivative.
//!
//! A table of points (T₀, f₀) < (T₁, f₁) < … is interpolated linearly between the points
//! and **clamped** outside: f(T) = f₀ for T < T₀ and f(T) = f_last for T > T_last (the
//! slope is 0 there). Clamping rather than refusing keeps a Newton iterate that
//! overshoots the table for one iteration alive; the caller decides whether a
//! temperature outside the table is acceptable in the converged result.
//!
//! The antiderivative `F(T) = ∫_{T₀}^{T} f(s) ds` (with the clamped extension, so F is
//! linear outside the table and negative below T₀) is exact: on each segment it is the
//! trapezoid of the segment's part, accumulated from T₀. It is the enthalpy
//! H(T) = ∫ρc dT of a volumetric heat capacity table and the Kirchhoff transform
//! U(T) = ∫k dT of a conductivity table.

use crate::SolverError;

/// f(T) by linear interpolation on strictly increasing temperatures, clamped outside.
#[derive(Clone, Debug, PartialEq)]
pub struct PiecewiseLinear {
    temps: Vec<f64>,
    values: Vec<f64>,
    /// F(Tᵢ) = ∫_{T₀}^{Tᵢ} f, one per point.
    cumulative: Vec<f64>,
}

impl PiecewiseLinear {
    /// A table from (T, f) points: at least one point, all finite, T strictly
    /// increasing. The error names the offending row (0-based).
    pub fn new(points: &[(f64, f64)]) -> Result<Self, SolverError> {
        if points.is_empty() {
            return Err(SolverError::Input(
                "a temperature table needs at least one row".into(),
            ));
        }
        for (i, &(t, v)) in points.iter().enumerate() {
            if !t.is_finite() || !v.is_finite() {
                return Err(SolverError::Input(format!(
                    "temperature table row {i}: ({t}, {v}) is not finite"
                )));
            }
            if i > 0 && t <= points[i - 1].0 {
                return Err(SolverError::Input(format!(
                    "temperature table row {i}: T = {t} K does not increase (previous row {} K)",
                    points[i - 1].0
                )));
            }
        }
        let temps: Vec<f64> = points.iter().map(|p| p.0).collect();
        let values: Vec<f64> = points.iter().map(|p| p.1).collect();
        let mut cumulative = vec![0.0; points.len()];
        for i in 1..points.len() {
            cumulative[i] =
                cumulative[i - 1] + 0.5 * (values[i] + values[i - 1]) * (temps[i] - temps[i - 1]);
        }
        Ok(PiecewiseLinear {
            temps,
            values,
            cumulative,
        })
    }

    /// The constant function f(T) = v (a one-row table at T = 0 K).
    pub fn constant(v: f64) -> Self {
        PiecewiseLinear {
            temps: vec![0.0],
            values: vec![v],
            cumulative: vec![0.0],
        }
    }

    /// True for a table with one value (so f' = 0 everywhere).
    pub fn is_constant(&self) -> bool {
        self.values.iter().all(|&v| v == self.values[0])
    }

    /// The (T, f) rows.
    pub fn points(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.temps.iter().copied().zip(self.values.iter().copied())
    }

    /// Smallest and largest value of f over the table.
    pub fn range(&self) -> (f64, f64) {
        let lo = self.values.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = self
            .values
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    }

    /// The segment holding T: i with Tᵢ ≤ T < Tᵢ₊₁, or None outside [T₀, T_last).
    fn segment(&self, t: f64) -> Option<usize> {
        let n = self.temps.len();
        if n < 2 || t < self.temps[0] || t >= self.temps[n - 1] {
            return None;
        }
        // partition_point: the first index with Tᵢ > t, minus one.
        Some(self.temps.partition_point(|&x| x <= t) - 1)
    }

    /// (f(T), f'(T)); f' is the right-hand slope at a table point and 0 outside.
    pub fn eval(&self, t: f64) -> (f64, f64) {
        match self.segment(t) {
            Some(i) => {
                let s = (self.values[i + 1] - self.values[i]) / (self.temps[i + 1] - self.temps[i]);
                (self.values[i] + s * (t - self.temps[i]), s)
            }
            None if t < self.temps[0] => (self.values[0], 0.0),
            None => (self.values[self.values.len() - 1], 0.0),
        }
    }

    /// f(T).
    pub fn value(&self, t: f64) -> f64 {
        self.eval(t).0
    }

    /// F(T) = ∫_{T₀}^{T} f(s) ds, exact for the clamped piecewise-linear f.
    pub fn integral(&self, t: f64) -> f64 {
        let n = self.temps.len();
        match self.segment(t) {
            Some(i) => {
                let fi = self.values[i];
                let ft = self.value(t);
                self.cumulative[i] + 0.5 * (fi + ft) * (t - self.temps[i])
            }
            None if t < self.temps[0] => self.values[0] * (t - self.temps[0]),
            None => self.cumulative[n - 1] + self.values[n - 1] * (t - self.temps[n - 1]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_clamps_and_integrates() {
        let f = PiecewiseLinear::new(&[(300.0, 10.0), (500.0, 20.0), (700.0, 20.0)]).unwrap();
        assert_eq!(f.eval(400.0), (15.0, 0.05));
        assert_eq!(f.eval(200.0), (10.0, 0.0));
        assert_eq!(f.eval(900.0), (20.0, 0.0));
        // ∫_300^400 (10 + 0.05 (T−300)) dT = 1000 + 250
        assert!((f.integral(400.0) - 1250.0).abs() < 1e-12);
        // below the table: clamped value times the distance, negative
        assert!((f.integral(250.0) + 500.0).abs() < 1e-12);
        // beyond: 3000 (first segment) + 4000 (second) + 20·100
        assert!((f.integral(800.0) - 9000.0).abs() < 1e-12);
        // derivative of the integral is the value (central difference)
        for t in [250.0, 333.0, 499.0, 650.0, 800.0] {
            let d = (f.integral(t + 1e-4) - f.integral(t - 1e-4)) / 2e-4;
            assert!((d - f.value(t)).abs() < 1e-6, "{t}: {d}");
        }
        assert!(!f.is_constant());
        assert!(PiecewiseLinear::constant(3.0).is_constant());
        assert_eq!(f.range(), (10.0, 20.0));
    }

    #[test]
    fn refuses_non_increasing_or_non_finite_rows() {
        let e = PiecewiseLinear::new(&[(300.0, 1.0), (300.0, 2.0)]).unwrap_err();
        assert!(e.to_string().contains("row 1"), "{e}");
        let e = PiecewiseLinear::new(&[(300.0, f64::NAN)]).unwrap_err();
        assert!(e.to_string().contains("row 0"), "{e}");
        assert!(PiecewiseLinear::new(&[]).is_err());
    }
}
