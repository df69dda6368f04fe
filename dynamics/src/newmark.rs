//! Newmark time integration of `M ü + C u̇ + K u = f(t)`.
//!
//! ```text
//! u_{n+1} = u_n + Δt v_n + Δt² [(½ − β) a_n + β a_{n+1}]
//! v_{n+1} = v_n + Δt [(1 − γ) a_n + γ a_{n+1}]
//! M a_{n+1} + C v_{n+1} + K u_{n+1} = f_{n+1}
//! ```
//!
//! solved for `u_{n+1}` with the effective stiffness `K̂ = K + γ/(βΔt) C + 1/(βΔt²) M`
//! (SPD whenever K is; factorised once per distinct Δt).
//!
//! Parameter sets:
//! - average acceleration (trapezoidal rule), γ = ½, β = ¼: unconditionally stable,
//!   second order, no numerical damping — the default;
//! - amplitude decay δ (ANSYS `TINTP,GAMMA`, default 0.005): γ = ½ + δ, β = ¼ (1 + δ)²,
//!   i.e. ANSYS's DELTA = 0.505 and ALPHA = 0.2525 (ANSYS names Newmark's γ "DELTA" and
//!   β "ALPHA"). Unconditionally stable with a little high-frequency damping, but only
//!   first-order accurate (the error term is ∝ (γ − ½) Δt).
//!
//! Load steps: when a new load step starts at t_n, the acceleration is re-equilibrated with
//! the load just after t_n, `M a_n⁺ = f(t_n⁺) − C v_n − K u_n` (a restart), so a stepped
//! load acts from t_n⁺ exactly and the scheme stays second order across the jump. (ANSYS
//! applies a stepped load at the end of the first substep instead; the two differ by
//! O(Δt) in timing.) If the jump lands on a DOF without mass, no restart is possible and
//! the jump is spread over the first substep.
//!
//! The integrator never writes files: each accepted step is handed to an observer.

use super::dense::DenseSpd;
use super::loads::GridPoint;
use super::{DynError, Mat, Vector};

/// Newmark parameters γ and β.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Newmark {
    pub gamma: f64,
    pub beta: f64,
}

impl Newmark {
    /// Trapezoidal rule, γ = ½, β = ¼.
    pub const fn average_acceleration() -> Self {
        Self {
            gamma: 0.5,
            beta: 0.25,
        }
    }
    /// Amplitude-decay variant: γ = ½ + δ, β = ¼ (1 + δ)².
    pub fn amplitude_decay(delta: f64) -> Self {
        Self {
            gamma: 0.5 + delta,
            beta: 0.25 * (1.0 + delta).powi(2),
        }
    }
    /// ANSYS Mechanical APDL default (`TINTP` GAMMA = 0.005).
    pub fn ansys_default() -> Self {
        Self::amplitude_decay(0.005)
    }
    /// γ ≥ ½ and β ≥ ¼ (½ + γ)²: unconditionally stable.
    pub fn is_unconditionally_stable(&self) -> bool {
        self.gamma >= 0.5 && self.beta >= 0.25 * (0.5 + self.gamma).powi(2) - 1e-15
    }
    /// Reject β ≤ 0 (explicit schemes need a diagonal mass and are not offered) and
    /// γ < ½ (negative numerical damping).
    pub fn validate(&self) -> Result<(), DynError> {
        if !(self.beta.is_finite() && self.beta > 0.0) {
            return Err(DynError::BadValue {
                what: "Newmark beta".into(),
                value: self.beta,
                rule: "> 0",
            });
        }
        if !(self.gamma.is_finite() && self.gamma >= 0.5) {
            return Err(DynError::BadValue {
                what: "Newmark gamma".into(),
                value: self.gamma,
                rule: ">= 0.5",
            });
        }
        Ok(())
    }
}

/// The semi-discrete system on the free DOFs.
#[derive(Clone, Copy, Debug)]
pub struct SecondOrderSystem<'a> {
    pub mass: &'a Mat,
    pub damping: &'a Mat,
    pub stiffness: &'a Mat,
}

/// Displacement, velocity and acceleration.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    pub u: Vector,
    pub v: Vector,
    pub a: Vector,
}

impl State {
    pub fn zeros(n: usize) -> Self {
        Self {
            u: Vector::zeros(n),
            v: Vector::zeros(n),
            a: Vector::zeros(n),
        }
    }
}

impl<'a> SecondOrderSystem<'a> {
    pub fn dim(&self) -> usize {
        self.stiffness.nrows()
    }

    /// Initial acceleration from `M a₀ = f₀ − C v₀ − K u₀`. DOFs without mass (an all-zero
    /// row of M) get a₀ = 0, which is exact only if the residual vanishes there; otherwise
    /// the start is inconsistent and an error says so.
    pub fn initial_acceleration(
        &self,
        u0: &Vector,
        v0: &Vector,
        f0: &Vector,
    ) -> Result<Vector, DynError> {
        let n = self.dim();
        let r = f0 - self.damping * v0 - self.stiffness * u0;
        let mscale = self.mass.amax();
        let massive: Vec<usize> = (0..n)
            .filter(|&i| self.mass.row(i).amax() > 1e-14 * mscale)
            .collect();
        // round-off scale of the residual: the largest |K_ij u_j| + |C_ij v_j| term
        let rscale = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        (self.stiffness[(i, j)] * u0[j]).abs()
                            + (self.damping[(i, j)] * v0[j]).abs()
                    })
                    .sum::<f64>()
            })
            .fold(f0.amax(), f64::max)
            .max(1e-300);
        for i in 0..n {
            if !massive.contains(&i) && r[i].abs() > 1e-9 * rscale {
                return Err(DynError::InitialState {
                    reason: format!(
                        "free DOF {i} has no mass but an out-of-balance force {:.3e} at t = 0; \
                         start from the static equilibrium instead",
                        r[i]
                    ),
                });
            }
        }
        let mm = Mat::from_fn(massive.len(), massive.len(), |i, j| {
            self.mass[(massive[i], massive[j])]
        });
        let rm = Vector::from_iterator(massive.len(), massive.iter().map(|&i| r[i]));
        let f = DenseSpd::new(&mm).map_err(|row| DynError::MassNotPositive {
            dof: format!("free DOF {}", massive[row]),
        })?;
        let am = f.solve(&rm);
        let mut a = Vector::zeros(n);
        for (k, &i) in massive.iter().enumerate() {
            a[i] = am[k];
        }
        Ok(a)
    }
}

impl Newmark {
    /// Integrate over `grid` (its first point is the initial time, where `initial` holds).
    /// `load(p, f)` fills f(t) at grid point p (it is also called at the first time of a load
    /// step with that step's index, for the restart). `observe(k, p, state)` is called for k = 0
    /// (the initial state) and after every step.
    pub fn integrate(
        &self,
        sys: SecondOrderSystem<'_>,
        grid: &[GridPoint],
        initial: State,
        load: &mut dyn FnMut(GridPoint, &mut Vector),
        observe: &mut dyn FnMut(usize, GridPoint, &State),
    ) -> Result<State, DynError> {
        self.validate()?;
        let n = sys.dim();
        let g = self.gamma;
        let mut s = initial;
        if grid.is_empty() {
            return Ok(s);
        }
        observe(0, grid[0], &s);
        let mut f = Vector::zeros(n);
        load(grid[0], &mut f);
        let mut cache: Option<(f64, DenseSpd)> = None;
        let mut rhs = Vector::zeros(n);
        for k in 1..grid.len() {
            // Grid times carry round-off (t₀ + kΔt); a Δt that differs from the factorised one
            // only by that must use exactly the factorised value, or K̂ and the update
            // coefficients disagree by ~1e-12 relative, which 1/(βΔt²) turns into
            // acceleration noise.
            let raw = grid[k].time - grid[k - 1].time;
            let dt = match &cache {
                Some((d, _)) if (d - raw).abs() <= 1e-9 * raw => *d,
                _ => raw,
            };
            let [a0, a1, a2, a3, a4, a5] = self.coefficients(dt);
            let refactor = match &cache {
                Some((d, _)) => (d - dt).abs() > 1e-12 * dt,
                None => true,
            };
            if refactor {
                let kh = sys.stiffness + sys.mass * a0 + sys.damping * a3;
                let fac = DenseSpd::new(&kh).map_err(|row| DynError::Singular {
                    dof: format!("free DOF {row} of the effective stiffness K̂"),
                })?;
                cache = Some((dt, fac));
            }
            let fac = &cache.as_ref().expect("factor cached above").1;
            if grid[k].step != grid[k - 1].step {
                let t_n = GridPoint {
                    time: grid[k - 1].time,
                    step: grid[k].step,
                };
                restart(&sys, &mut s, &f, t_n, load);
            }
            load(grid[k], &mut f);
            let pm = &s.u * a0 + &s.v * a1 + &s.a * a2;
            let pc = &s.u * a3 + &s.v * a4 + &s.a * a5;
            rhs.copy_from(&f);
            rhs.gemv(1.0, sys.mass, &pm, 1.0);
            rhs.gemv(1.0, sys.damping, &pc, 1.0);
            fac.solve_in_place(&mut rhs);
            let a_new = (&rhs - &s.u) * a0 - &s.v * a1 - &s.a * a2;
            let v_new = &s.v + (&s.a * (1.0 - g) + &a_new * g) * dt;
            s = State {
                u: rhs.clone(),
                v: v_new,
                a: a_new,
            };
            observe(k, grid[k], &s);
        }
        Ok(s)
    }
}

impl Newmark {
    /// The Newmark coefficients for step Δt:
    ///
    /// ```text
    /// a0 = 1/(βΔt²)   a1 = 1/(βΔt)   a2 = 1/(2β) − 1
    /// a3 = γ/(βΔt)    a4 = γ/β − 1   a5 = Δt (γ/(2β) − 1)
    /// ```
    fn coefficients(&self, dt: f64) -> [f64; 6] {
        let (g, b) = (self.gamma, self.beta);
        [
            1.0 / (b * dt * dt),
            1.0 / (b * dt),
            1.0 / (2.0 * b) - 1.0,
            g / (b * dt),
            g / b - 1.0,
            dt * (g / (2.0 * b) - 1.0),
        ]
    }
}

/// A new load step starts at t_n: re-equilibrate the acceleration with the load just
/// after t_n, `M a_n⁺ = f(t_n⁺) − C v_n − K u_n`, so that a stepped load acts from t_n⁺
/// exactly (the trapezoidal rule would otherwise spread the jump over the first substep,
/// an O(Δt) error). `f` is the load at t_n⁻; nothing changes if the load does not jump or
/// the jump lands on a massless DOF.
fn restart(
    sys: &SecondOrderSystem<'_>,
    s: &mut State,
    f: &Vector,
    t_n: GridPoint,
    load: &mut dyn FnMut(GridPoint, &mut Vector),
) {
    let mut fp = Vector::zeros(sys.dim());
    load(t_n, &mut fp);
    if (&fp - f).amax() > 0.0 {
        if let Ok(a) = sys.initial_acceleration(&s.u, &s.v, &fp) {
            s.a = a;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(dt: f64, n: usize) -> Vec<GridPoint> {
        (0..=n)
            .map(|k| GridPoint {
                time: k as f64 * dt,
                step: if k == 0 { None } else { Some(0) },
            })
            .collect()
    }

    /// Undamped SDOF from u0 = 1: average acceleration conserves energy exactly and its
    /// error at t = 1 s drops 4× when Δt halves.
    #[test]
    fn sdof_energy_and_order() {
        let (m, k) = (2.0_f64, 50.0_f64);
        let w = (k / m).sqrt();
        let (mm, cc, kk) = (
            Mat::from_element(1, 1, m),
            Mat::zeros(1, 1),
            Mat::from_element(1, 1, k),
        );
        let sys = SecondOrderSystem {
            mass: &mm,
            damping: &cc,
            stiffness: &kk,
        };
        let run = |dt: f64| {
            let g = grid(dt, (1.0 / dt).round() as usize);
            let init = State {
                u: Vector::from_element(1, 1.0),
                v: Vector::zeros(1),
                a: Vector::from_element(1, -k / m),
            };
            let mut emax: f64 = 0.0;
            let end = Newmark::average_acceleration()
                .integrate(sys, &g, init, &mut |_, f| f.fill(0.0), &mut |_, _, s| {
                    let e = 0.5 * k * s.u[0].powi(2) + 0.5 * m * s.v[0].powi(2);
                    emax = emax.max((e - 0.5 * k).abs());
                })
                .unwrap();
            assert!(emax < 1e-10 * 0.5 * k, "energy drift {emax}");
            (end.u[0] - w.cos()).abs()
        };
        let (e1, e2) = (run(0.01), run(0.005));
        let order = (e1 / e2).log2();
        assert!((order - 2.0).abs() < 0.02, "order {order}");
    }
}
