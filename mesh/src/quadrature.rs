//! Gauss–Legendre quadrature on the reference line [−1, 1], square [−1, 1]² and cube
//! [−1, 1]³ (tensor products), and symmetric rules on the unit triangle and tetrahedron.
//!
//! An n-point rule integrates polynomials of degree 2n − 1 exactly in each direction:
//! 3 points (default for the quadratic serendipity elements) reach degree 5, the 2-point
//! rule ("reduced") degree 3.
//!
//! Simplices have no tensor structure; [`Rule::gauss`] maps the same "points per
//! direction" request n to a symmetric rule with positive weights and interior points
//! ([`simplex_rule`]): n = 1 the centroid (degree 1), n = 2 ("reduced") the 3-point
//! triangle / 4-point tetrahedron rules (degree 2, exact for ∫ ∇Nᵀ∇N on straight-sided
//! cells), n ≥ 3 ("full") the 7-point triangle / 14-point tetrahedron rules (degree 5,
//! exact for the capacity ∫ NᵀN and its axisymmetric r-weighted form).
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

    /// The n-point-per-direction Gauss–Legendre rule for a reference shape; for a
    /// simplex the rule of degree 1 (n = 1), 2 (n = 2) or 5 (n ≥ 3) of [`simplex_rule`].
    pub fn gauss(shape: Shape, n: usize) -> Rule {
        if shape.is_simplex() {
            return simplex_rule(shape.dim(), if n >= 3 { 5 } else { n.max(1) });
        }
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

/// Symmetric quadrature on the unit triangle (`dim` 2, area 1/2) or tetrahedron (`dim`
/// 3, volume 1/6), exact for polynomials of total degree ≤ `degree` ∈ {1, 2, 5} (any
/// other degree gets the next higher of these). Points are given by orbits of
/// barycentric coordinates; weights sum to the reference measure.
///
/// Sources: degree 2 and the degree-5 triangle rule (7 points, Radon's rule) in
/// closed form, e.g. Strang & Fix, *An Analysis of the Finite Element Method*, Table 4.1;
/// the degree-5 tetrahedron rule with 14 points and positive weights (Walkington,
/// *Quadrature on simplices of arbitrary dimension*, 2000; also Keast 1986), tabulated to
/// 16 digits. `tests::simplex_rules_integrate_their_degree_exactly` checks every monomial.
pub fn simplex_rule(dim: usize, degree: usize) -> Rule {
    let mut r = Rule {
        points: Vec::new(),
        weights: Vec::new(),
    };
    if dim == 2 {
        let area = 0.5;
        match degree {
            0 | 1 => r.orbit2(&[1.0 / 3.0], area),
            2 => r.orbit2(&[1.0 / 6.0], area / 3.0),
            _ => {
                let s = 15f64.sqrt();
                r.orbit2(&[1.0 / 3.0], area * 9.0 / 40.0);
                r.orbit2(&[(6.0 - s) / 21.0], area * (155.0 - s) / 1200.0);
                r.orbit2(&[(6.0 + s) / 21.0], area * (155.0 + s) / 1200.0);
            }
        }
    } else {
        let vol = 1.0 / 6.0;
        match degree {
            0 | 1 => r.orbit3_aaab(0.25, vol),
            2 => r.orbit3_aaab((5.0 - 5f64.sqrt()) / 20.0, vol / 4.0),
            _ => {
                r.orbit3_aaab(0.092_735_250_310_891_2, vol * 0.073_493_043_116_361_9);
                r.orbit3_aaab(0.310_885_919_263_300_6, vol * 0.112_687_925_718_015_9);
                r.orbit3_aabb(0.045_503_704_125_649_6, vol * 0.042_546_020_777_081_5);
            }
        }
    }
    r
}

impl Rule {
    /// Triangle orbit of L = (a, a, 1 − 2a) (its 3 permutations; 1 point for a = 1/3),
    /// each point weighted `w`.
    fn orbit2(&mut self, a: &[f64], w: f64) {
        for &a in a {
            let b = 1.0 - 2.0 * a;
            if (a - b).abs() < 1e-15 {
                self.points.push([a, a, 0.0]);
                self.weights.push(w);
            } else {
                for p in [[a, a], [b, a], [a, b]] {
                    self.points.push([p[0], p[1], 0.0]);
                    self.weights.push(w);
                }
            }
        }
    }
    /// Tetrahedron orbit of L = (a, a, a, 1 − 3a) (4 points; 1 for a = 1/4), weight `w`.
    fn orbit3_aaab(&mut self, a: f64, w: f64) {
        let b = 1.0 - 3.0 * a;
        if (a - b).abs() < 1e-15 {
            self.points.push([a, a, a]);
            self.weights.push(w);
            return;
        }
        for p in [[a, a, a], [b, a, a], [a, b, a], [a, a, b]] {
            self.points.push(p);
            self.weights.push(w);
        }
    }
    /// Tetrahedron orbit of L = (a, a, b, b), b = 1/2 − a (6 points), weight `w`.
    fn orbit3_aabb(&mut self, a: f64, w: f64) {
        let b = 0.5 - a;
        for p in [
            [a, a, b],
            [a, b, a],
            [b, a, a],
            [a, b, b],
            [b, a, b],
            [b, b, a],
        ] {
            self.points.push(p);
            self.weights.push(w);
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

    fn factorial(n: u32) -> f64 {
        (1..=n).map(|k| k as f64).product()
    }

    /// ∫ over the unit simplex of ξ^a η^b ζ^c = a! b! c! / (a + b + c + dim)!.
    fn simplex_exact(dim: usize, e: [u32; 3]) -> f64 {
        let s: u32 = e.iter().sum();
        factorial(e[0]) * factorial(e[1]) * factorial(e[2]) / factorial(s + dim as u32)
    }

    fn simplex_quad(r: &Rule, e: [u32; 3]) -> f64 {
        r.points
            .iter()
            .zip(&r.weights)
            .map(|(p, w)| w * (0..3).map(|k| p[k].powi(e[k] as i32)).product::<f64>())
            .sum()
    }

    #[test]
    fn simplex_rules_integrate_their_degree_exactly() {
        for (shape, n, degree, npts) in [
            (Shape::Tri6, 1, 1, 1),
            (Shape::Tri6, 2, 2, 3),
            (Shape::Tri6, 3, 5, 7),
            (Shape::Tet10, 1, 1, 1),
            (Shape::Tet10, 2, 2, 4),
            (Shape::Tet10, 3, 5, 14),
        ] {
            let dim = shape.dim();
            let r = Rule::gauss(shape, n);
            assert_eq!(r.len(), npts, "{shape:?} n={n}");
            assert!(r.weights.iter().all(|&w| w > 0.0));
            for p in &r.points {
                assert_eq!(
                    shape.distance_outside(p),
                    0.0,
                    "{shape:?} point {p:?} outside"
                );
            }
            let cz = if dim == 3 { degree + 1 } else { 0 };
            let mut worst_next: f64 = 0.0;
            for a in 0..=degree + 1 {
                for b in 0..=degree + 1 - a {
                    for c in 0..=cz.min(degree + 1 - a - b) {
                        let e = [a as u32, b as u32, c as u32];
                        let err = (simplex_quad(&r, e) - simplex_exact(dim, e)).abs();
                        if a + b + c <= degree {
                            assert!(err < 1e-15, "{shape:?} n={n} monomial {e:?}: {err:e}");
                        } else {
                            worst_next = worst_next.max(err);
                        }
                    }
                }
            }
            // and not exact one degree higher (so the table is the rule it claims)
            assert!(worst_next > 1e-6, "{shape:?} n={n} exact beyond {degree}");
        }
    }
}
