//! Independent references for the dynamics validation tests (`tests/dynamics_*.rs`):
//! closed-form single-DOF responses, a classical RK4 integrator, the analytic 2 × 2
//! eigenvalues, and a least-squares observed convergence order. Nothing here calls the
//! `dynamics` crate.

use cases::CaseContext;

/// A case context whose outputs go to `dir/name`.
pub fn ctx(dir: &std::path::Path, name: &str) -> CaseContext {
    CaseContext {
        file: format!("{name}.toml").into(),
        out_dir: dir.join(name),
    }
}

/// Free response of `m ü + c u̇ + k u = 0` (underdamped, ζ < 1) from u(0) = u0, u̇(0) = v0:
///
/// ```text
/// u(t) = e^{−ζωt} [u0 cos ω_d t + (v0 + ζω u0)/ω_d sin ω_d t],  ω = √(k/m),
/// ζ = c/(2√(km)),  ω_d = ω√(1 − ζ²)
/// ```
pub fn sdof_free(m: f64, c: f64, k: f64, u0: f64, v0: f64, t: f64) -> f64 {
    let w = (k / m).sqrt();
    let z = c / (2.0 * (k * m).sqrt());
    assert!(z < 1.0, "sdof_free is for underdamped systems");
    let wd = w * (1.0 - z * z).sqrt();
    (-z * w * t).exp() * (u0 * (wd * t).cos() + (v0 + z * w * u0) / wd * (wd * t).sin())
}

/// One classical Runge–Kutta step of `ẏ = f(t, y)`.
pub fn rk4_step(f: &dyn Fn(f64, &[f64]) -> Vec<f64>, t: f64, y: &[f64], h: f64) -> Vec<f64> {
    let add =
        |a: &[f64], b: &[f64], s: f64| a.iter().zip(b).map(|(x, y)| x + s * y).collect::<Vec<_>>();
    let k1 = f(t, y);
    let k2 = f(t + 0.5 * h, &add(y, &k1, 0.5 * h));
    let k3 = f(t + 0.5 * h, &add(y, &k2, 0.5 * h));
    let k4 = f(t + h, &add(y, &k3, h));
    (0..y.len())
        .map(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
        .collect()
}

/// Integrate from `t0` with `n` RK4 steps of size `h`, returning the state after every
/// `every`-th step (and at t0).
pub fn rk4(
    f: &dyn Fn(f64, &[f64]) -> Vec<f64>,
    y0: &[f64],
    t0: f64,
    h: f64,
    n: usize,
    every: usize,
) -> Vec<(f64, Vec<f64>)> {
    let mut out = vec![(t0, y0.to_vec())];
    let mut y = y0.to_vec();
    for k in 0..n {
        let t = t0 + k as f64 * h;
        y = rk4_step(f, t, &y, h);
        if (k + 1) % every == 0 {
            out.push((t0 + (k + 1) as f64 * h, y.clone()));
        }
    }
    out
}

/// ω² of `K φ = ω² M φ` for 2 × 2 `K = [a b; b d]`, `M = diag(m, i)`: roots of
/// `m i ω⁴ − (a i + d m) ω² + (a d − b²) = 0`, ascending.
pub fn two_dof_omega2(a: f64, b: f64, d: f64, m: f64, i: f64) -> [f64; 2] {
    let p = a * i + d * m;
    let q = a * d - b * b;
    let disc = (p * p - 4.0 * m * i * q).sqrt();
    // stable form for the small root
    let big = (p + disc) / (2.0 * m * i);
    let small = q / (m * i * big);
    [small, big]
}

/// Least-squares slope of log(err) against log(h): the observed order of convergence.
pub fn observed_order(h: &[f64], err: &[f64]) -> f64 {
    let x: Vec<f64> = h.iter().map(|v| v.ln()).collect();
    let y: Vec<f64> = err.iter().map(|v| v.ln()).collect();
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rk4_matches_sdof_and_orders() {
        let (m, c, k) = (1.0, 0.3, 40.0);
        let f = |_: f64, y: &[f64]| vec![y[1], -(c * y[1] + k * y[0]) / m];
        let r = rk4(&f, &[1.0, 0.0], 0.0, 1e-3, 2000, 2000);
        let (t, y) = &r[1];
        assert!((y[0] - sdof_free(m, c, k, 1.0, 0.0, *t)).abs() < 1e-9);
        let w2 = two_dof_omega2(3.0, 1.0, 2.0, 1.0, 1.0);
        for w in w2 {
            assert!(((3.0 - w) * (2.0 - w) - 1.0_f64).abs() < 1e-12);
        }
        assert!((observed_order(&[1.0, 0.5, 0.25], &[3.0, 0.75, 0.1875]) - 2.0).abs() < 1e-12);
    }
}
