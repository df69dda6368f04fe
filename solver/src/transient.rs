//! Time integration of C·dT/dt + K·T = f(t) with a fixed step Δt, and steady state.
//!
//! Schemes (Tⁿ ≈ T(tⁿ), fⁿ = f(tⁿ)):
//! - θ-method: (C/Δt + θK) Tⁿ⁺¹ = (C/Δt − (1−θ)K) Tⁿ + θ fⁿ⁺¹ + (1−θ) fⁿ;
//!   θ = 1 backward Euler (first order, L-stable), θ = ½ Crank–Nicolson (second order,
//!   A-stable but it rings after a sudden load).
//! - BDF2: (3C/(2Δt) + K) Tⁿ⁺¹ = C (4Tⁿ − Tⁿ⁻¹)/(2Δt) + fⁿ⁺¹; second order and
//!   L-stable. The first step is one backward-Euler step (its own factorisation). The
//!   cheaper start T⁻¹ = T⁰ was rejected: with a flux switched on at t = 0 it absorbs
//!   only 2/3 of the first step's heat, an O(Δt) energy error that never decays in an
//!   insulated body (measured: 0.5 % of the heat at 200 steps).
//!
//! Energy ledger. With 1ᵀK_cond = 0, summing the discrete equations over all dofs gives
//! the discrete balance of every scheme: the change of the scheme's stored-energy
//! functional equals Δt times (heat of the loads − boundary exchange (K·1)ᵀT + heat
//! supplied at prescribed dofs), with the load and temperature sampled as the scheme
//! samples them. The functional is `c1ᵀ(Tⁿ − T⁰)` for the θ-method and
//! `c1ᵀ(1.5Tⁿ − 0.5Tⁿ⁻¹ − T⁰) − 0.5 c1ᵀ(T¹ − T⁰)` for BDF2 after its backward-Euler
//! start, with `c1 = C·1` (so c1ᵀT = ∫ρcT dΩ). The
//! physical stored energy `∫ρc(T − T⁰)dΩ` is reported beside it; the balance residual
//! measures how well the linear systems were solved and the bookkeeping closes.
//!
//! The stepping loop never writes: each state goes to an observer, which chooses what
//! to keep.

use crate::heat::HeatSystem;
use crate::linsolve::{fingerprint, Dirichlet, LinearSolver};
use crate::nonlinear::PiecewiseLinear;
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
    /// The same accounts integrated by the trapezoidal rule in time (the physical heat
    /// to O(Δt²) whatever the scheme; exact for loads linear in time).
    pub accounts_trapezoid: Vec<(String, f64)>,
    /// Boundary exchange by the trapezoidal rule.
    pub boundary_exchange_trapezoid: f64,
    /// The largest Σ_i |(C·1)_i (T_i − T⁰_i)| seen so far: the scale of the stored energy
    /// even where it sums to ~0 (a closed system redistributing heat), so that the
    /// residuals stay relative to a meaningful magnitude.
    pub stored_magnitude: f64,
}

impl EnergyLedger {
    pub fn account(&self, name: &str) -> f64 {
        self.accounts
            .iter()
            .filter(|(n, _)| n == name)
            .map(|(_, v)| v)
            .sum()
    }
    /// An account integrated by the trapezoidal rule.
    pub fn account_trapezoid(&self, name: &str) -> f64 {
        self.accounts_trapezoid
            .iter()
            .filter(|(n, _)| n == name)
            .map(|(_, v)| v)
            .sum()
    }
    /// |stored − (trapezoidal net heat)| relative to the largest term: the
    /// time-discretisation error of the energy, O(Δt²) for second-order schemes.
    pub fn physical_residual(&self) -> f64 {
        let inflow: Vec<f64> = self.accounts_trapezoid.iter().map(|a| a.1).collect();
        let net = inflow.iter().sum::<f64>() - self.boundary_exchange_trapezoid + self.prescribed;
        let others = [
            self.boundary_exchange_trapezoid,
            self.prescribed,
            self.stored,
        ];
        self.relative(self.stored - net, &inflow, &others)
    }
    /// |diff| over the largest magnitude among the terms and the stored-energy scale.
    fn relative(&self, diff: f64, inflow: &[f64], others: &[f64]) -> f64 {
        let scale = inflow
            .iter()
            .chain(others)
            .map(|v| v.abs())
            .fold(self.stored_magnitude, f64::max);
        if scale == 0.0 {
            0.0
        } else {
            diff.abs() / scale
        }
    }
    /// Net heat into the body according to the loads and exchanges.
    pub fn net_in(&self) -> f64 {
        self.accounts.iter().map(|(_, v)| v).sum::<f64>() - self.boundary_exchange + self.prescribed
    }
    /// |stored_scheme − net_in| relative to the largest energy term.
    pub fn residual(&self) -> f64 {
        let inflow: Vec<f64> = self.accounts.iter().map(|a| a.1).collect();
        let others = [self.boundary_exchange, self.prescribed, self.stored_scheme];
        self.relative(self.stored_scheme - self.net_in(), &inflow, &others)
    }
}

/// What the observer sees after each step (and once for the initial state, step 0).
pub struct StepState<'a> {
    pub step: usize,
    pub time: f64,
    pub temperature: &'a [f64],
    pub energy: &'a EnergyLedger,
}

/// Prescribed temperatures on some dofs: dof `dofs[k]` holds `values[k]`, or, when
/// `follows[k] = Some(i)`, the time table `tables[i]` (linear between its rows, the end
/// values held before the first and after the last row).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Prescribed {
    pub dofs: Vec<usize>,
    /// The constant value of each dof (unused where the dof follows a table).
    pub values: Vec<f64>,
    /// Value-of-time tables T(t), shared by the dofs that follow them.
    pub tables: Vec<PiecewiseLinear>,
    /// Empty (every dof constant) or one entry per dof: the table it follows.
    pub follows: Vec<Option<usize>>,
}

impl Prescribed {
    /// Constant values on `dofs`.
    pub fn constant(dofs: Vec<usize>, values: Vec<f64>) -> Self {
        Prescribed {
            dofs,
            values,
            ..Default::default()
        }
    }

    /// The value of the k-th dof at time `t`.
    pub fn value(&self, k: usize, t: f64) -> f64 {
        match self.follows.get(k).copied().flatten() {
            Some(i) => self.tables[i].value(t),
            None => self.values[k],
        }
    }

    /// The values of all dofs at time `t`, in the order of `dofs`, into `out`.
    pub fn values_at(&self, t: f64, out: &mut Vec<f64>) {
        out.clear();
        out.extend((0..self.dofs.len()).map(|k| self.value(k, t)));
    }

    /// The same constraint sorted by dof, the first entry kept for a repeated dof.
    pub fn sorted(&self) -> Prescribed {
        let mut order: Vec<usize> = (0..self.dofs.len()).collect();
        order.sort_by_key(|&k| self.dofs[k]);
        order.dedup_by_key(|k| self.dofs[*k]);
        Prescribed {
            dofs: order.iter().map(|&k| self.dofs[k]).collect(),
            values: order.iter().map(|&k| self.values[k]).collect(),
            tables: self.tables.clone(),
            follows: if self.follows.is_empty() {
                Vec::new()
            } else {
                order.iter().map(|&k| self.follows[k]).collect()
            },
        }
    }
}

/// Summary of a transient run.
#[derive(Clone, Debug, PartialEq)]
pub struct TransientReport {
    pub energy: EnergyLedger,
    pub max_residual: f64,
    pub factorizations: usize,
    /// Wall time of the factorisation, s.
    pub factor_seconds: f64,
    /// Wall time of all steps (right-hand sides, solves, bookkeeping, observer), s.
    pub step_seconds: f64,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Integrate from `initial` over `grid` with `scheme`.
///
/// The loop reads as the algorithm: check the inputs, set up the step matrices and the
/// ledger, report the initial state, then per step: factorise the step matrix (once per
/// coefficient pair; BDF2's first step is its own backward-Euler start), build the
/// right-hand side, solve, update the energy ledger, and hand the state to the observer.
pub fn solve_transient(
    sys: &HeatSystem,
    initial: &[f64],
    scheme: Scheme,
    grid: TimeGrid,
    prescribed: Option<&Prescribed>,
    solver: &mut dyn LinearSolver,
    observer: &mut dyn FnMut(&StepState) -> Result<(), SolverError>,
) -> Result<TransientReport, SolverError> {
    check_transient_inputs(sys.n(), initial, scheme, grid)?;
    let dt = grid.dt;
    let mut matrices = StepMatrices::new(sys, prescribed);
    let clock = std::time::Instant::now();
    let (mut book, mut ledger) = LedgerBook::new(sys, initial);
    let mut state = StepVectors::new(sys, initial, grid.time(0));
    observer(&StepState {
        step: 0,
        time: grid.time(0),
        temperature: &state.t_cur,
        energy: &ledger,
    })?;
    let mut max_residual: f64 = 0.0;

    for step in 1..=grid.steps {
        let (t_old, t_new) = (grid.time(step - 1), grid.time(step));
        sys.load_at(t_new, &mut state.f_next);
        let this = step_scheme(scheme, step);
        matrices.ensure_factored(step_coefficients(this, dt), solver)?;
        state.assemble_rhs(sys, this, dt);
        matrices
            .prescribed
            .values_at(t_new, &mut matrices.bc_values);
        matrices.bc.apply_to_rhs(&mut state.b, &matrices.bc_values);
        solver.solve_in_place(&mut state.b)?;
        if state.b.iter().any(|v| !v.is_finite()) {
            return Err(SolverError::NonFinite { step, time: t_new });
        }
        book.record_step(&matrices, this, dt, (t_old, t_new), &mut state, &mut ledger);
        if step == 1 {
            book.bdf2_offset = 0.5 * (dot(&book.c1, &state.b) - book.c1t0);
        }
        state.advance();
        book.update_stored(scheme, &state, &mut ledger);
        max_residual = max_residual.max(ledger.residual());
        observer(&StepState {
            step,
            time: t_new,
            temperature: &state.t_cur,
            energy: &ledger,
        })?;
    }
    let factor_seconds = matrices.factor_seconds;
    Ok(TransientReport {
        energy: ledger,
        max_residual,
        factorizations: matrices.factorizations,
        factor_seconds,
        step_seconds: clock.elapsed().as_secs_f64() - factor_seconds,
    })
}

/// Reject an initial field of the wrong length, a time grid without steps or with
/// Δt ≤ 0, and θ outside [½, 1].
fn check_transient_inputs(
    n: usize,
    initial: &[f64],
    scheme: Scheme,
    grid: TimeGrid,
) -> Result<(), SolverError> {
    if initial.len() != n {
        return Err(SolverError::Input(format!(
            "initial field has {} values for {n} dofs",
            initial.len()
        )));
    }
    if !(grid.dt > 0.0 && grid.dt.is_finite()) || grid.steps == 0 {
        return Err(SolverError::Input(format!(
            "time grid needs dt > 0 and steps ≥ 1 (dt = {}, steps = {})",
            grid.dt, grid.steps
        )));
    }
    if let Scheme::Theta { theta } = scheme {
        if !(0.5..=1.0).contains(&theta) {
            return Err(SolverError::Input(format!(
                "theta = {theta} outside [0.5, 1]"
            )));
        }
    }
    Ok(())
}

/// The scheme used at `step`: BDF2 starts with one backward-Euler step.
fn step_scheme(scheme: Scheme, step: usize) -> Scheme {
    match scheme {
        Scheme::Bdf2 if step == 1 => Scheme::Theta { theta: 1.0 },
        s => s,
    }
}

/// Coefficients (a, b) of the step matrix a·C + b·K: (1/Δt, θ) for the θ-method,
/// (3/(2Δt), 1) for BDF2.
fn step_coefficients(s: Scheme, dt: f64) -> (f64, f64) {
    match s {
        Scheme::Theta { theta } => (1.0 / dt, theta),
        Scheme::Bdf2 => (1.5 / dt, 1.0),
    }
}

/// Weights (wₙ₊₁, wₙ) with which a scheme samples the loads and the boundary exchange
/// between tⁿ⁺¹ and tⁿ: (θ, 1−θ) for the θ-method, (1, 0) for BDF2.
fn sample_weights(s: Scheme) -> (f64, f64) {
    match s {
        Scheme::Theta { theta } => (theta, 1.0 - theta),
        Scheme::Bdf2 => (1.0, 0.0),
    }
}

/// The step matrix a·C + b·K with the prescribed dofs eliminated, factorised once per
/// coefficient pair (a, b).
struct StepMatrices<'s> {
    sys: &'s HeatSystem,
    bc: Dirichlet,
    /// The prescribed values sorted by dof (the order of `bc.dofs`).
    prescribed: Prescribed,
    /// Their values at the current step's time.
    bc_values: Vec<f64>,
    factored: Option<(f64, f64)>,
    /// Fingerprint of C, K and the prescribed dofs, for the keys of the factorisations
    /// (formed at the first one).
    fingerprint: Option<u64>,
    factorizations: usize,
    factor_seconds: f64,
}

impl<'s> StepMatrices<'s> {
    fn new(sys: &'s HeatSystem, prescribed: Option<&Prescribed>) -> Self {
        let bc = Dirichlet::new(
            sys.n(),
            prescribed.map(|p| p.dofs.clone()).unwrap_or_default(),
        );
        let prescribed = prescribed.map(Prescribed::sorted).unwrap_or_default();
        StepMatrices {
            sys,
            bc,
            prescribed,
            bc_values: Vec::new(),
            factored: None,
            fingerprint: None,
            factorizations: 0,
            factor_seconds: 0.0,
        }
    }

    /// Factorise a·C + b·K (with the prescribed dofs eliminated) unless the solver
    /// already holds the factorisation for `coef` = (a, b), or still keeps it from an
    /// earlier call with the same C, K and prescribed dofs (a duty cycle's segments
    /// return to the same step sizes; see [`LinearSolver::recall`]).
    fn ensure_factored(
        &mut self,
        coef: (f64, f64),
        solver: &mut dyn LinearSolver,
    ) -> Result<(), SolverError> {
        if self.factored == Some(coef) {
            return Ok(());
        }
        let clock = std::time::Instant::now();
        let base = *self.fingerprint.get_or_insert_with(|| {
            let (c, k) = (&self.sys.capacity, &self.sys.stiffness);
            fn words<T: Copy + Into<u64>>(v: &[T]) -> impl Iterator<Item = u64> + '_ {
                v.iter().map(|&i| i.into())
            }
            let h = fingerprint(c.n() as u64, words(c.pattern.col_ptr()));
            let h = fingerprint(h, words(c.pattern.row_idx()));
            let h = fingerprint(h, c.values.iter().map(|v| v.to_bits()));
            let h = fingerprint(h, k.values.iter().map(|v| v.to_bits()));
            fingerprint(h, self.bc.dofs.iter().map(|&d| d as u64))
        });
        let key = fingerprint(base, [coef.0.to_bits(), coef.1.to_bits()]);
        if solver.recall(key) {
            self.factored = Some(coef);
            self.factor_seconds += clock.elapsed().as_secs_f64();
            return Ok(());
        }
        let mut a = SymMatrix::combine(coef.0, &self.sys.capacity, coef.1, &self.sys.stiffness);
        self.bc.apply_to_matrix(&mut a);
        // handed over: a solver that keeps A (PCG) holds this one, not a copy
        solver.factorize_keyed(key, a)?;
        self.factored = Some(coef);
        self.factorizations += 1;
        self.factor_seconds += clock.elapsed().as_secs_f64();
        Ok(())
    }
}

/// The stepping state: Tⁿ⁻¹, Tⁿ, fⁿ, fⁿ⁺¹, the right-hand side / new solution `b` and
/// two scratch vectors.
struct StepVectors {
    /// Tⁿ⁻¹ (BDF2).
    t_prev: Vec<f64>,
    /// Tⁿ.
    t_cur: Vec<f64>,
    f_cur: Vec<f64>,
    f_next: Vec<f64>,
    b: Vec<f64>,
    tmp: Vec<f64>,
    tmp2: Vec<f64>,
    /// K·(wₙ₊₁Tⁿ⁺¹ + wₙTⁿ) for the reaction heat; empty without prescribed dofs.
    kt: Vec<f64>,
}

impl StepVectors {
    /// T⁻¹ = T⁰ = `initial`, f⁰ = f(t⁰).
    fn new(sys: &HeatSystem, initial: &[f64], t0: f64) -> Self {
        let n = sys.n();
        let mut state = StepVectors {
            t_prev: initial.to_vec(),
            t_cur: initial.to_vec(),
            f_cur: vec![0.0; n],
            f_next: vec![0.0; n],
            b: vec![0.0; n],
            tmp: vec![0.0; n],
            tmp2: vec![0.0; n],
            kt: Vec::new(),
        };
        sys.load_at(t0, &mut state.f_cur);
        state
    }

    /// Right-hand side into `b`: (C/Δt − (1−θ)K) Tⁿ + θ fⁿ⁺¹ + (1−θ) fⁿ for the
    /// θ-method, C (4Tⁿ − Tⁿ⁻¹)/(2Δt) + fⁿ⁺¹ for BDF2.
    fn assemble_rhs(&mut self, sys: &HeatSystem, this: Scheme, dt: f64) {
        let n = self.b.len();
        let (b, tmp, tmp2) = (&mut self.b, &mut self.tmp, &mut self.tmp2);
        match this {
            Scheme::Theta { theta } => {
                sys.capacity.mul_vec(&self.t_cur, tmp);
                sys.stiffness.mul_vec(&self.t_cur, tmp2);
                for i in 0..n {
                    b[i] = tmp[i] / dt - (1.0 - theta) * tmp2[i]
                        + theta * self.f_next[i]
                        + (1.0 - theta) * self.f_cur[i];
                }
            }
            Scheme::Bdf2 => {
                for i in 0..n {
                    tmp2[i] = 2.0 * self.t_cur[i] - 0.5 * self.t_prev[i];
                }
                sys.capacity.mul_vec(tmp2, tmp);
                for i in 0..n {
                    b[i] = tmp[i] / dt + self.f_next[i];
                }
            }
        }
    }

    /// Tⁿ⁻¹ ← Tⁿ, Tⁿ ← Tⁿ⁺¹ (held in `b`), fⁿ ← fⁿ⁺¹.
    fn advance(&mut self) {
        self.t_prev.copy_from_slice(&self.t_cur);
        self.t_cur.copy_from_slice(&self.b);
        std::mem::swap(&mut self.f_cur, &mut self.f_next);
    }
}

/// What the energy ledger needs besides the ledger itself: c1 = C·1, k1 = K·1, the
/// sum 1ᵀf_l of each load vector, the ledger account of each load, T⁰ and c1ᵀT⁰.
struct LedgerBook {
    c1: Vec<f64>,
    k1: Vec<f64>,
    load_sums: Vec<f64>,
    account_of: Vec<usize>,
    t0: Vec<f64>,
    c1t0: f64,
    /// ½ c1ᵀ(T¹ − T⁰), the offset of BDF2's functional after its backward-Euler start.
    bdf2_offset: f64,
}

impl LedgerBook {
    /// The book and an empty ledger with one account per distinct load account name,
    /// in order of first appearance.
    fn new(sys: &HeatSystem, initial: &[f64]) -> (Self, EnergyLedger) {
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
                ledger.accounts_trapezoid.push((l.account.clone(), 0.0));
            }
        }
        let account_of: Vec<usize> = sys
            .loads
            .iter()
            .map(|l| {
                ledger
                    .accounts
                    .iter()
                    .position(|(n, _)| *n == l.account)
                    .unwrap()
            })
            .collect();
        let t0: Vec<f64> = initial.to_vec();
        let c1t0 = dot(&c1, &t0);
        let book = LedgerBook {
            c1,
            k1,
            load_sums,
            account_of,
            t0,
            c1t0,
            bdf2_offset: 0.0,
        };
        (book, ledger)
    }

    /// Add one step's heat, sampled as the scheme samples: each load account
    /// Δt (wₙ₊₁ g(tⁿ⁺¹) + wₙ g(tⁿ)) 1ᵀf_l (and its trapezoidal twin), the boundary
    /// exchange Δt (wₙ₊₁ k1ᵀTⁿ⁺¹ + wₙ k1ᵀTⁿ), and the reaction heat at prescribed dofs.
    /// Tⁿ⁺¹ is in `state.b`.
    fn record_step(
        &self,
        matrices: &StepMatrices,
        this: Scheme,
        dt: f64,
        (t_old, t_new): (f64, f64),
        state: &mut StepVectors,
        ledger: &mut EnergyLedger,
    ) {
        let (sys, bc) = (matrices.sys, &matrices.bc);
        let (wn, wo) = sample_weights(this);
        for (l, load) in sys.loads.iter().enumerate() {
            let g = wn * (load.time)(t_new) + wo * (load.time)(t_old);
            ledger.accounts[self.account_of[l]].1 += dt * g * self.load_sums[l];
            let gt = 0.5 * ((load.time)(t_new) + (load.time)(t_old));
            ledger.accounts_trapezoid[self.account_of[l]].1 += dt * gt * self.load_sums[l];
        }
        let (k1b, k1t) = (dot(&self.k1, &state.b), dot(&self.k1, &state.t_cur));
        ledger.boundary_exchange += dt * (wn * k1b + wo * k1t);
        ledger.boundary_exchange_trapezoid += dt * 0.5 * (k1b + k1t);
        if !bc.is_empty() {
            add_reaction_heat(sys, bc, this, dt, state, &mut ledger.prescribed);
        }
    }

    /// Stored energies after the step: the physical c1ᵀ(Tⁿ − T⁰), its scale
    /// Σ|c1_i (Tⁿ_i − T⁰_i)|, and the scheme's functional.
    fn update_stored(&self, scheme: Scheme, state: &StepVectors, ledger: &mut EnergyLedger) {
        let c1 = &self.c1;
        let c1t = dot(c1, &state.t_cur);
        ledger.stored = c1t - self.c1t0;
        let magnitude: f64 = c1
            .iter()
            .zip(&state.t_cur)
            .zip(&self.t0)
            .map(|((c, t), z)| (c * (t - z)).abs())
            .sum();
        ledger.stored_magnitude = ledger.stored_magnitude.max(magnitude);
        ledger.stored_scheme = match scheme {
            Scheme::Theta { .. } => ledger.stored,
            Scheme::Bdf2 => 1.5 * c1t - 0.5 * dot(c1, &state.t_prev) - self.c1t0 - self.bdf2_offset,
        };
    }
}

/// Add the heat supplied at the prescribed dofs during one step, Δt r_p for each
/// prescribed dof p in turn, to `total`. r is the unconstrained residual of the step
/// equation, C(Tⁿ⁺¹ − Tⁿ)/Δt + K(wₙ₊₁Tⁿ⁺¹ + wₙTⁿ) − (wₙ₊₁fⁿ⁺¹ + wₙfⁿ) for the θ-method,
/// with C(1.5Tⁿ⁺¹ − 2Tⁿ + 0.5Tⁿ⁻¹)/Δt as the capacity term for BDF2. Tⁿ⁺¹ is in
/// `state.b`; the scratch vectors are overwritten.
fn add_reaction_heat(
    sys: &HeatSystem,
    bc: &Dirichlet,
    this: Scheme,
    dt: f64,
    state: &mut StepVectors,
    total: &mut f64,
) {
    let n = state.b.len();
    let (wn, wo) = sample_weights(this);
    let (b, t_cur, t_prev) = (&state.b, &state.t_cur, &state.t_prev);
    let (tmp, tmp2) = (&mut state.tmp, &mut state.tmp2);
    for i in 0..n {
        tmp2[i] = match this {
            Scheme::Bdf2 => 1.5 * b[i] - 2.0 * t_cur[i] + 0.5 * t_prev[i],
            Scheme::Theta { .. } => b[i] - t_cur[i],
        };
    }
    sys.capacity.mul_vec(tmp2, tmp);
    for i in 0..n {
        tmp2[i] = wn * b[i] + wo * t_cur[i];
    }
    // sized once, on the first step that needs it
    let kt = &mut state.kt;
    kt.resize(n, 0.0);
    sys.stiffness.mul_vec(tmp2, kt);
    for &p in &bc.dofs {
        let r = tmp[p] / dt + kt[p] - (wn * state.f_next[p] + wo * state.f_cur[p]);
        *total += dt * r;
    }
}

/// Steady state K·T = f(t_eval), with optional prescribed temperatures (their values
/// at `t_eval`).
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
        let p = p.sorted();
        let mut bc = Dirichlet::new(n, p.dofs.clone());
        bc.apply_to_matrix(&mut a);
        let mut vals = Vec::new();
        p.values_at(t_eval, &mut vals);
        bc.apply_to_rhs(&mut b, &vals);
    }
    solver.factorize(&a)?;
    solver.solve_in_place(&mut b)?;
    if b.iter().any(|v| !v.is_finite()) {
        return Err(SolverError::NonFinite {
            step: 0,
            time: t_eval,
        });
    }
    Ok(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A table is linear between its rows and holds its end values outside; `sorted`
    /// keeps each dof's own history (the first of a repeated dof).
    #[test]
    fn prescribed_values_follow_their_tables() {
        let ramp = PiecewiseLinear::new(&[(1.0, 300.0), (3.0, 340.0)]).unwrap();
        let p = Prescribed {
            dofs: vec![7, 2, 7, 4],
            values: vec![f64::NAN, 250.0, 999.0, f64::NAN],
            tables: vec![ramp],
            follows: vec![Some(0), None, None, Some(0)],
        };
        let mut v = Vec::new();
        p.values_at(2.5, &mut v);
        assert_eq!(v[1], 250.0);
        assert!((v[0] - 330.0).abs() < 1e-12 && (v[3] - 330.0).abs() < 1e-12);
        assert_eq!(p.value(0, -5.0), 300.0);
        assert_eq!(p.value(0, 10.0), 340.0);
        let s = p.sorted();
        assert_eq!(s.dofs, vec![2, 4, 7]);
        assert_eq!(s.follows, vec![None, Some(0), Some(0)]);
        s.values_at(2.0, &mut v);
        assert_eq!(v, vec![250.0, 320.0, 320.0]);
        let c = Prescribed::constant(vec![3, 1], vec![5.0, 6.0]).sorted();
        c.values_at(1e9, &mut v);
        assert_eq!((c.dofs, v), (vec![1, 3], vec![6.0, 5.0]));
    }
}
