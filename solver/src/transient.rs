//! Time integration of C·dT/dt + K·T = f(t) with a fixed step Δt, and steady state.
//!
//! Schemes (Tⁿ ≈ T(tⁿ), fⁿ = f(tⁿ)):
//! - θ-method: (C/Δt + θK) Tⁿ⁺¹ = (C/Δt − (1−θ)K) Tⁿ + θ fⁿ⁺¹ + (1−θ) fⁿ;
//!   θ = 1 backward Euler (first order, L-stable), θ = ½ Crank–Nicolson (second order,
//!   A-stable but it rings after a sudden load).
//! - BDF2: (3C/(2Δt) + K) Tⁿ⁺¹ = C (4Tⁿ − Tⁿ⁻¹)/(2Δt) + fⁿ⁺¹; second order and
//!   L-stable. It starts with the history T⁻¹ = T⁰ (the body at rest before t = 0), so
//!   the first step is a backward-Euler step of 2Δt/3 and a single factorisation serves
//!   the whole run; the start-up error is O(Δt²) locally, keeping second order globally.
//!
//! Energy ledger. With 1ᵀK_cond = 0, summing the discrete equations over all dofs gives
//! the discrete balance of every scheme: the change of the scheme's stored-energy
//! functional equals Δt times (heat of the loads − boundary exchange (K·1)ᵀT + heat
//! supplied at prescribed dofs), with the load and temperature sampled as the scheme
//! samples them. The functional is `c1ᵀ(Tⁿ − T⁰)` for the θ-method and
//! `c1ᵀ(1.5Tⁿ − 0.5Tⁿ⁻¹ − T⁰)` for BDF2, with `c1 = C·1` (so c1ᵀT = ∫ρcT dΩ). The
//! physical stored energy `∫ρc(T − T⁰)dΩ` is reported beside it; the balance residual
//! measures how well the linear systems were solved and the bookkeeping closes.
//!
//! The stepping loop never writes: each state goes to an observer, which chooses what
//! to keep.

use crate::heat::HeatSystem;
use crate::linsolve::{Dirichlet, LinearSolver};
use crate::sparse::SymMatrix;
use crate::SolverError;

/// Time-integration scheme.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Scheme {
    /// θ-method, θ ∈ [½, 1].
    Theta { theta: f64 },
    /// Second-order backward differentiation.
    Bdf2,
}

/// Uniform time grid tⁿ = start + n·dt, n = 0..=steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeGrid {
    pub start: f64,
    pub dt: f64,
    pub steps: usize,
}

impl TimeGrid {
    pub fn time(&self, n: usize) -> f64 {
        self.start + n as f64 * self.dt
    }
}

/// Cumulative heat (J, or J per unit depth in planar 2D) since t⁰.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EnergyLedger {
    /// Heat brought in by each load account (e.g. "heat_in", "convection").
    pub accounts: Vec<(String, f64)>,
    /// Heat leaving through the boundary-matrix terms, Σ Δt (K·1)ᵀT.
    pub boundary_exchange: f64,
    /// Heat supplied at prescribed-temperature dofs (reactions).
    pub prescribed: f64,
    /// Physical stored energy ∫ρc(T − T⁰) dΩ.
    pub stored: f64,
    /// The scheme's stored-energy functional (equal to `stored` for the θ-method).
    pub stored_scheme: f64,
}

impl EnergyLedger {
    pub fn account(&self, name: &str) -> f64 {
        self.accounts.iter().filter(|(n, _)| n == name).map(|(_, v)| v).sum()
    }
    /// Net heat into the body according to the loads and exchanges.
    pub fn net_in(&self) -> f64 {
        self.accounts.iter().map(|(_, v)| v).sum::<f64>() - self.boundary_exchange + self.prescribed
    }
    /// |stored_scheme − net_in| relative to the largest energy term.
    pub fn residual(&self) -> f64 {
        let scale = self
            .accounts
            .iter()
            .map(|(_, v)| v.abs())
            .chain([self.boundary_exchange.abs(), self.prescribed.abs(), self.stored_scheme.abs()])
            .fold(0.0, f64::max);
        if scale == 0.0 {
            0.0
        } else {
            (self.stored_scheme - self.net_in()).abs() / scale
        }
    }
}

/// What the observer sees after each step (and once for the initial state, step 0).
pub struct StepState<'a> {
    pub step: usize,
    pub time: f64,
    pub temperature: &'a [f64],
    pub energy: &'a EnergyLedger,
}

/// Prescribed temperatures (constant in time) on some dofs.
pub struct Prescribed {
    pub dofs: Vec<usize>,
    pub values: Vec<f64>,
}

/// Summary of a transient run.
#[derive(Clone, Debug, PartialEq)]
pub struct TransientReport {
    pub energy: EnergyLedger,
    pub max_residual: f64,
    pub factorizations: usize,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Integrate from `initial` over `grid` with `scheme`.
pub fn solve_transient(
    sys: &HeatSystem,
    initial: &[f64],
    scheme: Scheme,
    grid: TimeGrid,
    prescribed: Option<&Prescribed>,
    solver: &mut dyn LinearSolver,
    observer: &mut dyn FnMut(&StepState) -> Result<(), SolverError>,
) -> Result<TransientReport, SolverError> {
    let n = sys.n();
    if initial.len() != n {
        return Err(SolverError::Input(format!("initial field has {} values for {n} dofs", initial.len())));
    }
    if !(grid.dt > 0.0 && grid.dt.is_finite()) || grid.steps == 0 {
        return Err(SolverError::Input(format!("time grid needs dt > 0 and steps ≥ 1 (dt = {}, steps = {})", grid.dt, grid.steps)));
    }
    let dt = grid.dt;
    let (a_c, a_k) = match scheme {
        Scheme::Theta { theta } => {
            if !(0.5..=1.0).contains(&theta) {
                return Err(SolverError::Input(format!("theta = {theta} outside [0.5, 1]")));
            }
            (1.0 / dt, theta)
        }
        Scheme::Bdf2 => (1.5 / dt, 1.0),
    };
    let mut a = SymMatrix::combine(a_c, &sys.capacity, a_k, &sys.stiffness);
    let mut bc = Dirichlet::new(n, prescribed.map(|p| p.dofs.clone()).unwrap_or_default());
    let bc_values: Vec<f64> = match prescribed {
        Some(p) => {
            let mut pairs: Vec<(usize, f64)> = p.dofs.iter().copied().zip(p.values.iter().copied()).collect();
            pairs.sort_by_key(|x| x.0);
            pairs.dedup_by_key(|x| x.0);
            pairs.into_iter().map(|x| x.1).collect()
        }
        None => Vec::new(),
    };
    bc.apply_to_matrix(&mut a);
    solver.factorize(&a)?;

    let c1 = sys.capacity.row_sums();
    let k1 = sys.stiffness.row_sums();
    let load_sums: Vec<f64> = sys.loads.iter().map(|l| l.vector.iter().sum()).collect();
    let mut ledger = EnergyLedger {
        accounts: Vec::new(),
        ..Default::default()
    };
    for l in &sys.loads {
        if !ledger.accounts.iter().any(|(n, _)| *n == l.account) {
            ledger.accounts.push((l.account.clone(), 0.0));
        }
    }
    let account_of: Vec<usize> = sys
        .loads
        .iter()
        .map(|l| ledger.accounts.iter().position(|(n, _)| *n == l.account).unwrap())
        .collect();

    let t0: Vec<f64> = initial.to_vec();
    let c1t0 = dot(&c1, &t0);
    let mut t_prev = t0.clone(); // Tⁿ⁻¹ (BDF2)
    let mut t_cur = t0.clone(); // Tⁿ
    let mut f_cur = vec![0.0; n];
    let mut f_next = vec![0.0; n];
    let mut b = vec![0.0; n];
    let mut tmp = vec![0.0; n];
    let mut tmp2 = vec![0.0; n];
    sys.load_at(grid.time(0), &mut f_cur);
    observer(&StepState { step: 0, time: grid.time(0), temperature: &t_cur, energy: &ledger })?;
    let mut max_residual: f64 = 0.0;

    for step in 1..=grid.steps {
        let (t_old, t_new) = (grid.time(step - 1), grid.time(step));
        sys.load_at(t_new, &mut f_next);
        // right-hand side
        match scheme {
            Scheme::Theta { theta } => {
                sys.capacity.mul_vec(&t_cur, &mut tmp);
                sys.stiffness.mul_vec(&t_cur, &mut tmp2);
                for i in 0..n {
                    b[i] = tmp[i] / dt - (1.0 - theta) * tmp2[i] + theta * f_next[i] + (1.0 - theta) * f_cur[i];
                }
            }
            Scheme::Bdf2 => {
                for i in 0..n {
                    tmp2[i] = 2.0 * t_cur[i] - 0.5 * t_prev[i];
                }
                sys.capacity.mul_vec(&tmp2, &mut tmp);
                for i in 0..n {
                    b[i] = tmp[i] / dt + f_next[i];
                }
            }
        }
        bc.apply_to_rhs(&mut b, &bc_values);
        solver.solve_in_place(&mut b)?;
        if b.iter().any(|v| !v.is_finite()) {
            return Err(SolverError::NonFinite { step, time: t_new });
        }
        // energy bookkeeping, sampled as the scheme samples
        let (wn, wo) = match scheme {
            Scheme::Theta { theta } => (theta, 1.0 - theta),
            Scheme::Bdf2 => (1.0, 0.0),
        };
        for (l, load) in sys.loads.iter().enumerate() {
            let g = wn * (load.time)(t_new) + wo * (load.time)(t_old);
            ledger.accounts[account_of[l]].1 += dt * g * load_sums[l];
        }
        ledger.boundary_exchange += dt * (wn * dot(&k1, &b) + wo * dot(&k1, &t_cur));
        if !bc.is_empty() {
            // reaction heat: the unconstrained residual at the prescribed dofs
            for i in 0..n {
                tmp2[i] = match scheme {
                    Scheme::Bdf2 => 1.5 * b[i] - 2.0 * t_cur[i] + 0.5 * t_prev[i],
                    Scheme::Theta { .. } => b[i] - t_cur[i],
                };
            }
            sys.capacity.mul_vec(&tmp2, &mut tmp);
            for i in 0..n {
                tmp2[i] = wn * b[i] + wo * t_cur[i];
            }
            let mut kt = vec![0.0; n];
            sys.stiffness.mul_vec(&tmp2, &mut kt);
            for &p in &bc.dofs {
                let r = tmp[p] / dt + kt[p] - (wn * f_next[p] + wo * f_cur[p]);
                ledger.prescribed += dt * r;
            }
        }
        t_prev.copy_from_slice(&t_cur);
        t_cur.copy_from_slice(&b);
        std::mem::swap(&mut f_cur, &mut f_next);
        let c1t = dot(&c1, &t_cur);
        ledger.stored = c1t - c1t0;
        ledger.stored_scheme = match scheme {
            Scheme::Theta { .. } => ledger.stored,
            Scheme::Bdf2 => 1.5 * c1t - 0.5 * dot(&c1, &t_prev) - c1t0,
        };
        max_residual = max_residual.max(ledger.residual());
        observer(&StepState { step, time: t_new, temperature: &t_cur, energy: &ledger })?;
    }
    Ok(TransientReport { energy: ledger, max_residual, factorizations: 1 })
}

/// Steady state K·T = f(t_eval), with optional prescribed temperatures.
pub fn solve_steady(
    sys: &HeatSystem,
    t_eval: f64,
    prescribed: Option<&Prescribed>,
    solver: &mut dyn LinearSolver,
) -> Result<Vec<f64>, SolverError> {
    let n = sys.n();
    let mut a = sys.stiffness.clone();
    let mut b = vec![0.0; n];
    sys.load_at(t_eval, &mut b);
    if let Some(p) = prescribed {
        let mut pairs: Vec<(usize, f64)> = p.dofs.iter().copied().zip(p.values.iter().copied()).collect();
        pairs.sort_by_key(|x| x.0);
        pairs.dedup_by_key(|x| x.0);
        let mut bc = Dirichlet::new(n, pairs.iter().map(|x| x.0).collect());
        bc.apply_to_matrix(&mut a);
        let vals: Vec<f64> = pairs.iter().map(|x| x.1).collect();
        bc.apply_to_rhs(&mut b, &vals);
    }
    solver.factorize(&a)?;
    solver.solve_in_place(&mut b)?;
    if b.iter().any(|v| !v.is_finite()) {
        return Err(SolverError::NonFinite { step: 0, time: t_eval });
    }
    Ok(b)
}
