//! Special functions and quadrature used by the analytic references.
//!
//! Rust's `std` has no error function, so it is implemented here from two classical
//! representations (Abramowitz & Stegun, *Handbook of Mathematical Functions*, ch. 7):
//!
//! - power series without cancellation, for 0 ≤ z < 2:
//!   erf z = (2/√π) e^{−z²} Σ_{n≥0} 2ⁿ z^{2n+1} / (1·3·5···(2n+1));
//! - continued fraction, for z ≥ 2:
//!   erfc z = (e^{−z²}/√π) · 1/(z + (1/2)/(z + (2/2)/(z + (3/2)/(z + …)))).
//!
//! The repeated integrals iⁿerfc z = ∫_z^∞ i^{n−1}erfc s ds (Carslaw & Jaeger, *Conduction
//! of Heat in Solids*, 2nd ed., Appendix II) follow from the recurrence
//! 2n iⁿerfc z = i^{n−2}erfc z − 2z i^{n−1}erfc z, with i⁻¹erfc z = (2/√π) e^{−z²}.
//! The recurrence loses relative accuracy for large z, but the values there are below
//! e^{−z²}, so the *absolute* accuracy (what a temperature needs) stays at round-off.

use std::f64::consts::PI;
use std::sync::OnceLock;

/// 1/√π.
const FRAC_1_SQRT_PI: f64 = 0.564_189_583_547_756_3;
/// Below this argument erfc = 1 − erf (series), above it the continued fraction.
const ERFC_SWITCH: f64 = 2.0;
/// Depth of the backward-evaluated continued fraction (converged to round-off at z = 2).
const ERFC_CF_DEPTH: usize = 160;

/// Complementary error function erfc z = (2/√π) ∫_z^∞ e^{−s²} ds, for any real z.
/// Absolute error ≲ 3e-16; relative error ≲ 1e-13 for z ≤ 26 (largest just below z = 2).
pub fn erfc(z: f64) -> f64 {
    if z < 0.0 {
        return 2.0 - erfc(-z);
    }
    if z < ERFC_SWITCH {
        return 1.0 - erf_series(z);
    }
    if z > 27.0 {
        return 0.0; // below the smallest subnormal
    }
    let mut f = z;
    for n in (1..=ERFC_CF_DEPTH).rev() {
        f = z + 0.5 * n as f64 / f;
    }
    (-z * z).exp() * FRAC_1_SQRT_PI / f
}

/// Error function erf z = 1 − erfc z.
pub fn erf(z: f64) -> f64 {
    if z.abs() < ERFC_SWITCH {
        if z < 0.0 {
            -erf_series(-z)
        } else {
            erf_series(z)
        }
    } else {
        1.0 - erfc(z)
    }
}

/// Positive-term series for erf, 0 ≤ z < 2.
fn erf_series(z: f64) -> f64 {
    let two_z2 = 2.0 * z * z;
    let mut term = z;
    let mut sum = z;
    let mut n = 0.0;
    while term > 1e-17 * sum {
        n += 1.0;
        term *= two_z2 / (2.0 * n + 1.0);
        sum += term;
    }
    2.0 * FRAC_1_SQRT_PI * (-z * z).exp() * sum
}

/// First repeated integral: ierfc z = e^{−z²}/√π − z erfc z.
pub fn ierfc(z: f64) -> f64 {
    (-z * z).exp() * FRAC_1_SQRT_PI - z * erfc(z)
}

/// Second repeated integral: i²erfc z = (erfc z − 2z ierfc z)/4.
pub fn i2erfc(z: f64) -> f64 {
    0.25 * (erfc(z) - 2.0 * z * ierfc(z))
}

/// Third repeated integral: i³erfc z = (ierfc z − 2z i²erfc z)/6.
pub fn i3erfc(z: f64) -> f64 {
    (ierfc(z) - 2.0 * z * i2erfc(z)) / 6.0
}

/// N-point Gauss–Legendre rule on [−1, 1]: (abscissae, weights).
///
/// Nodes are the roots of P_N, found by Newton's method from the asymptotic guess
/// cos(π(i + 3/4)/(N + 1/2)); P_N and P_N' by the three-term recurrence
/// (k+1)P_{k+1} = (2k+1)x P_k − k P_{k−1}, P_N' = N(x P_N − P_{N−1})/(x² − 1);
/// weights w_i = 2/((1 − x_i²) P_N'(x_i)²). Exact for polynomials of degree ≤ 2N − 1.
pub fn gauss_legendre<const N: usize>() -> ([f64; N], [f64; N]) {
    let mut x = [0.0; N];
    let mut w = [0.0; N];
    for i in 0..N {
        let mut xi = (PI * (i as f64 + 0.75) / (N as f64 + 0.5)).cos();
        for _ in 0..100 {
            let dx = legendre_ratio(N, xi).0;
            xi -= dx;
            if dx.abs() <= 2.0 * f64::EPSILON {
                break;
            }
        }
        let dp = legendre_ratio(N, xi).1;
        x[i] = xi;
        w[i] = 2.0 / ((1.0 - xi * xi) * dp * dp);
    }
    (x, w)
}

/// Newton step P_n(x)/P_n'(x) and P_n'(x), by the three-term recurrence.
fn legendre_ratio(n: usize, x: f64) -> (f64, f64) {
    let (mut p_prev, mut p) = (1.0, x);
    for k in 1..n {
        let k = k as f64;
        let next = ((2.0 * k + 1.0) * x * p - k * p_prev) / (k + 1.0);
        p_prev = p;
        p = next;
    }
    let dp = n as f64 * (x * p - p_prev) / (x * x - 1.0);
    (p / dp, dp)
}

/// The 10-point rule, computed once.
fn gl10() -> &'static ([f64; 10], [f64; 10]) {
    static RULE: OnceLock<([f64; 10], [f64; 10])> = OnceLock::new();
    RULE.get_or_init(gauss_legendre::<10>)
}

/// ∫_lo^hi f by the 10-point rule, together with ∫_lo^hi |f| (for a tolerance scale).
fn gl10_pair<F: Fn(f64) -> f64>(f: &F, lo: f64, hi: f64) -> (f64, f64) {
    let (x, w) = gl10();
    let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
    let (mut s, mut s_abs) = (0.0, 0.0);
    for (xi, wi) in x.iter().zip(w) {
        let v = f(mid + half * xi);
        s += wi * v;
        s_abs += wi * v.abs();
    }
    (s * half, s_abs * half.abs())
}

/// Composite 10-point Gauss–Legendre: ∫_lo^hi f dx over `panels` equal panels.
pub fn integrate_gauss<F: Fn(f64) -> f64>(f: F, lo: f64, hi: f64, panels: usize) -> f64 {
    let h = (hi - lo) / panels as f64;
    (0..panels)
        .map(|i| gl10_pair(&f, lo + i as f64 * h, lo + (i + 1) as f64 * h).0)
        .sum()
}

/// Maximum bisection depth of [`integrate_adaptive`].
const MAX_DEPTH: u32 = 40;

/// Adaptive Gauss–Legendre: ∫_lo^hi f dx to a relative tolerance `rel_tol` of ∫|f|.
///
/// Each interval is compared with the sum over its two halves (both 10-point rules, exact
/// to degree 19); intervals are bisected, with the tolerance halved, until they agree.
/// No allocation (recursion depth ≤ 40).
pub fn integrate_adaptive<F: Fn(f64) -> f64>(f: F, lo: f64, hi: f64, rel_tol: f64) -> f64 {
    if hi == lo {
        return 0.0;
    }
    let (whole, whole_abs) = gl10_pair(&f, lo, hi);
    let tol = (rel_tol * whole_abs).max(f64::MIN_POSITIVE);
    bisect(&f, lo, hi, whole, tol, 0)
}

fn bisect<F: Fn(f64) -> f64>(f: &F, lo: f64, hi: f64, whole: f64, tol: f64, depth: u32) -> f64 {
    let mid = 0.5 * (lo + hi);
    let (left, left_abs) = gl10_pair(f, lo, mid);
    let (right, right_abs) = gl10_pair(f, mid, hi);
    let refined = left + right;
    let floor = 8.0 * f64::EPSILON * (left_abs + right_abs);
    if (refined - whole).abs() <= tol.max(floor) || depth >= MAX_DEPTH {
        return refined;
    }
    bisect(f, lo, mid, left, 0.5 * tol, depth + 1) + bisect(f, mid, hi, right, 0.5 * tol, depth + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference values of erfc (17 significant digits, from an independent libm).
    const ERFC_TABLE: [(f64, f64); 6] = [
        (0.5, 0.479_500_122_186_953_5),
        (1.0, 0.157_299_207_050_285_13),
        (2.0, 0.004_677_734_981_047_265),
        (3.0, 2.209_049_699_858_543_8e-5),
        (5.0, 1.537_459_794_428_035_1e-12),
        (10.0, 2.088_487_583_762_545e-45),
    ];

    #[test]
    fn erfc_matches_reference_table() {
        for (z, v) in ERFC_TABLE {
            let rel = (erfc(z) - v).abs() / v;
            assert!(rel < 2e-14, "erfc({z}): rel err {rel:e}");
        }
        assert!((erfc(-1.0) - (2.0 - ERFC_TABLE[1].1)).abs() < 1e-15);
        assert!((erf(0.5) - (1.0 - ERFC_TABLE[0].1)).abs() < 3e-16);
    }

    #[test]
    fn erfc_is_continuous_at_the_switch() {
        let (series, fraction) = (1.0 - erf_series(ERFC_SWITCH), erfc(ERFC_SWITCH));
        assert!(
            (series - fraction).abs() < 5e-16,
            "{series:e} vs {fraction:e}"
        );
    }

    #[test]
    fn repeated_integrals_at_zero_and_their_derivatives() {
        // iⁿerfc 0 = 1/(2ⁿ Γ(n/2 + 1)).
        let sqrt_pi = PI.sqrt();
        assert!((ierfc(0.0) - 1.0 / sqrt_pi).abs() < 1e-16);
        assert!((i2erfc(0.0) - 0.25).abs() < 1e-16);
        assert!((i3erfc(0.0) - 1.0 / (6.0 * sqrt_pi)).abs() < 1e-16);
        // d/dz iⁿerfc = −i^{n−1}erfc, central differences (error ~h²).
        let h = 1e-5;
        for z in [0.1, 0.7, 1.9, 2.1, 3.5] {
            let d = |f: fn(f64) -> f64| (f(z + h) - f(z - h)) / (2.0 * h);
            assert!((d(ierfc) + erfc(z)).abs() < 1e-10, "z={z}");
            assert!((d(i2erfc) + ierfc(z)).abs() < 1e-10, "z={z}");
            assert!((d(i3erfc) + i2erfc(z)).abs() < 1e-10, "z={z}");
        }
    }

    #[test]
    fn gauss_legendre_is_exact_to_degree_2n_minus_1() {
        let (x, w) = gauss_legendre::<10>();
        for p in 0..20 {
            let q: f64 = x.iter().zip(&w).map(|(xi, wi)| wi * xi.powi(p)).sum();
            let exact = if p % 2 == 0 {
                2.0 / (p as f64 + 1.0)
            } else {
                0.0
            };
            assert!((q - exact).abs() < 1e-15, "degree {p}: {q} vs {exact}");
        }
    }

    #[test]
    fn adaptive_quadrature_resolves_a_sharp_peak() {
        // ∫_0^1 exp(−((x − 0.3)/0.01)²) dx = 0.005 √π (erf(70) + erf(30)).
        let f = |x: f64| (-((x - 0.3) / 0.01).powi(2)).exp();
        let exact = 0.005 * PI.sqrt() * (erf(70.0) + erf(30.0));
        let v = integrate_adaptive(f, 0.0, 1.0, 1e-14);
        assert!((v - exact).abs() < 1e-15, "{v} vs {exact}");
    }
}
