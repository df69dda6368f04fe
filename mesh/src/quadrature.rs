//! Gauss–Legendre quadrature on the reference line [−1, 1], square [−1, 1]² and cube
//! [−1, 1]³ (tensor products).
//!
//! An n-point rule integrates polynomials of degree 2n − 1 exactly in each direction:
//! 3 points (default for the quadratic serendipity elements) reach degree 5, the 2-point
//! rule ("reduced") degree 3.
//!
//! This is the one Gauss table of brakefe: the solver's assembly, the mesh quality
//! metrics and the mesh measures all integrate with [`Rule::gauss`]. Tensor points are
//! ordered with the first reference coordinate running fastest.

use crate::shape::Shape;

/// Points and weights of a rule on a reference cell.
#[derive(Clone, Debug, PartialEq)]
pub struct Rule {
    pub points: Vec<[f64; 3]>,
    pub weights: Vec<f64>,
}

impl Rule {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }
    /// True for a rule without points.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The n-point-per-direction Gauss–Legendre rule for a reference shape.
    pub fn gauss(shape: Shape, n: usize) -> Rule {
        let (x, w) = gauss_legendre(n);
        let mut points = Vec::new();
        let mut weights = Vec::new();
        match shape.dim() {
            1 => {
                for i in 0..n {
                    points.push([x[i], 0.0, 0.0]);
                    weights.push(w[i]);
                }
            }
            2 => {
                for j in 0..n {
                    for i in 0..n {
                        points.push([x[i], x[j], 0.0]);
                        weights.push(w[i] * w[j]);
                    }
                }
            }
            _ => {
                for k in 0..n {
                    for j in 0..n {
                        for i in 0..n {
                            points.push([x[i], x[j], x[k]]);
                            weights.push(w[i] * w[j] * w[k]);
                        }
                    }
                }
            }
        }
        Rule { points, weights }
    }
}

/// Abscissae and weights of the n-point Gauss–Legendre rule on [−1, 1], n in 1..=5
/// (closed forms, e.g. Abramowitz & Stegun Table 25.4).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    match n {
        1 => (vec![0.0], vec![2.0]),
        2 => {
            let a = 1.0 / 3f64.sqrt();
            (vec![-a, a], vec![1.0, 1.0])
        }
        3 => {
            let a = (3.0f64 / 5.0).sqrt();
            (vec![-a, 0.0, a], vec![5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0])
        }
        4 => {
            let s = (6.0f64 / 5.0).sqrt();
            let a = ((3.0 - 2.0 * s) / 7.0).sqrt();
            let b = ((3.0 + 2.0 * s) / 7.0).sqrt();
            let wa = (18.0 + 30f64.sqrt()) / 36.0;
            let wb = (18.0 - 30f64.sqrt()) / 36.0;
            (vec![-b, -a, a, b], vec![wb, wa, wa, wb])
        }
        _ => {
            assert!(
                n == 5,
                "Gauss–Legendre rules are tabulated for 1..=5 points"
            );
            let r = (10.0f64 / 7.0).sqrt();
            let a = (5.0 - 2.0 * r).sqrt() / 3.0;
            let b = (5.0 + 2.0 * r).sqrt() / 3.0;
            let s = 70f64.sqrt();
            let wa = (322.0 + 13.0 * s) / 900.0;
            let wb = (322.0 - 13.0 * s) / 900.0;
            (vec![-b, -a, 0.0, a, b], vec![wb, wa, 128.0 / 225.0, wa, wb])
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫_{−1}^{1} x^p dx = 2/(p+1) for even p, 0 for odd p.
    fn exact(p: u32) -> f64 {
        if p % 2 == 1 {
            0.0
        } else {
            2.0 / (p as f64 + 1.0)
        }
    }

    #[test]
    fn rules_integrate_degree_2n_minus_1_exactly() {
        for n in 1..=5 {
            let (x, w) = gauss_legendre(n);
            for p in 0..(2 * n as u32) {
                let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(p as i32)).sum();
                assert!((q - exact(p)).abs() < 1e-14, "n={n} p={p}");
            }
            // and fails at degree 2n (so the table is not a higher rule by accident)
            let p = 2 * n as i32;
            let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(p)).sum();
            assert!((q - exact(p as u32)).abs() > 1e-6, "n={n}");
        }
    }

    #[test]
    fn tensor_rules_integrate_monomials() {
        let r = Rule::gauss(Shape::Hex20, 3);
        assert_eq!(r.len(), 27);
        let q: f64 = r
            .points
            .iter()
            .zip(&r.weights)
            .map(|(p, w)| w * p[0].powi(4) * p[1].powi(2) * p[2].powi(4))
            .sum();
        assert!((q - exact(4) * exact(2) * exact(4)).abs() < 1e-14);
        let r = Rule::gauss(Shape::Quad8, 2);
        let area: f64 = r.weights.iter().sum();
        assert!((area - 4.0).abs() < 1e-15);
    }
}
