//! Newton per time step, step cutting, the energy ledger, and the steady solve.
//!
//! Per step (time tⁿ⁺¹, capacity coefficients (a, b₁, b₂)): start from Tⁿ (prescribed
//! values imposed), then repeat — evaluate R(T) = internal terms − F(tⁿ⁺¹); stop when
//! ‖R‖₂ ≤ tol_R ‖|R|‖₂ over the free dofs and the last update max|δT| ≤ tol_δ (or at
//! once when the start already satisfies the residual test); otherwise solve
//! J δT = −R (δT = 0 at prescribed dofs) and update T ← T + δT. After
//! `max_iterations` updates, or on a non-finite value, the step fails; with cuts allowed
//! its interval is redone as two backward-Euler halves (recursively).

use super::assemble::{Assembler, Capacity, Evaluation};
use super::linear_volume::LinearVolume;
use super::lu::SparseLu;
use super::{
    NewtonOptions, NewtonStats, NonlinearLedger, NonlinearModel, NonlinearReport, NonlinearSetup,
    NonlinearStepState, TangentUpdate,
};
use crate::heat::{boundary_load_kernel, cell_dofs, TimeFn};
use crate::linsolve::{Dirichlet, LinearSolver};
use crate::mapping::{map_cell, ShapeTable};
use crate::quadrature::Rule;
use crate::sparse::{assemble_vector, ElementDofs, SparsePattern, SymMatrix};
use crate::transient::{Prescribed, Scheme, TimeGrid};
use crate::SolverError;
use mesh::shape::{cell_shape, face_shape};
use std::sync::Arc;

/// Why a Newton solve stopped without converging.
struct Failure {
    iterations: usize,
    residual: f64,
    update: f64,
}

/// The converged step's energy terms.
struct Converged {
    capacity_rate: f64,
    convection: f64,
    radiation: f64,
    enthalpy: f64,
    enthalpy_magnitude: f64,
    /// Σ_p R_p over the prescribed dofs (heat supplied there per unit time).
    reaction: f64,
}

/// Everything the Newton iterations reuse between steps.
struct Newton<'m, 's> {
    asm: Assembler<'m>,
    /// Flux loads: (account index, ∫ q̂ Nᵀ dΓ, g(t)).
    loads: Vec<(usize, Vec<f64>, TimeFn)>,
    /// Account index of each volume source.
    source_accounts: Vec<usize>,
    accounts: Vec<String>,
    bc: Dirichlet,
    /// The prescribed values sorted by dof, and their values at the step's time.
    bc_source: Prescribed,
    bc_values: Vec<f64>,
    symmetric: bool,
    options: NewtonOptions,
    solver: &'s mut dyn LinearSolver,
    lu: SparseLu,
    /// a/Δt of the factorisation the solver holds (for tangent reuse).
    factored: Option<f64>,
    factorizations: usize,
    factor_seconds: f64,
    ev: Evaluation,
    /// F(t) and its total per account.
    ext: Vec<f64>,
    ext_totals: Vec<f64>,
    /// The account totals, convection and radiation rates at the end of the last
    /// converged (sub-)step (or at t⁰), for the trapezoidal ledger.
    prev_rates: (Vec<f64>, f64, f64),
    delta: Vec<f64>,
    /// Volume terms updated from the solve instead of re-evaluated (see
    /// [`Newton::advance_volume`]): constant k and ρc, a direct solver, a held tangent.
    incremental: bool,
    /// The face weights of the tangent the solver holds.
    held_weights: Vec<Vec<f64>>,
    /// `ev.volume` and `ev.volume_flow` at the last full evaluation.
    anchor: (Vec<f64>, Vec<f64>),
    /// B δ, the faces' part of the held tangent times the update.
    face_delta: Vec<f64>,
    /// For the balance shift ([`Newton::balance_shift`]): C 1_f and K 1_f, with 1_f
    /// (1 at the free dofs, 0 at the prescribed ones) in [`Assembler::free`].
    balance: Option<Balance>,
    /// With `incremental`: the fingerprint of what the tangents share (mesh, properties,
    /// prescribed dofs, face families), and the face weights of every tangent factorised
    /// under a key: the solver may keep those factorisations (a duty cycle returns to
    /// the same step sizes), and a recalled one needs its weights.
    tangent_base: u64,
    held: Vec<(u64, Vec<Vec<f64>>)>,
}

struct Balance {
    c1: Vec<f64>,
    k1: Vec<f64>,
}

fn face_dofs(model: &NonlinearModel, set: &str) -> Result<ElementDofs, SolverError> {
    let fs = model
        .mesh
        .face_sets
        .get(set)
        .ok_or_else(|| SolverError::UnknownSet(set.to_string()))?;
    Ok(ElementDofs::new(
        model.mesh.face_kind().nodes(),
        fs.nodes.clone(),
    ))
}

/// What [`NonlinearSetup`] keeps: the pattern and, with constant k and ρc, C and K.
pub(super) struct Prepared {
    /// Fingerprint of everything they were built from (see [`NonlinearSetup::prepare`]).
    key: u64,
    pattern: Arc<SparsePattern>,
    linear: Option<Arc<LinearVolume>>,
}

impl NonlinearSetup {
    /// The pattern (and C, K) for `model`, reused when the mesh (node coordinates and
    /// cells, bit for bit), geometry, cell rule and constant properties are those of the
    /// last call, built otherwise. Keeping the same `Arc` pattern also keeps the linear
    /// solvers' cached symbolic analyses (they match patterns by pointer).
    fn prepare(
        &mut self,
        model: &NonlinearModel,
        cells: &ElementDofs,
    ) -> Result<&Prepared, SolverError> {
        use std::hash::{Hash, Hasher};
        let constant = model
            .materials()
            .all(|m| m.conductivity.is_constant() && m.heat_capacity.is_constant());
        // (k, ρc) of each material, when constant
        let props: Vec<(f64, f64)> = model
            .materials()
            .map(|m| (m.conductivity.value(0.0), m.heat_capacity.value(0.0)))
            .collect();
        // `DefaultHasher::new()` has fixed keys: the same inputs give the same key
        let mut h = std::collections::hash_map::DefaultHasher::new();
        for c in &model.mesh.coords {
            c.map(f64::to_bits).hash(&mut h);
        }
        model.mesh.cells.hash(&mut h);
        format!("{:?} {:?}", model.mesh.kind, model.geometry).hash(&mut h);
        (model.cell_points, constant).hash(&mut h);
        if constant {
            for p in &props {
                (p.0.to_bits(), p.1.to_bits()).hash(&mut h);
            }
            if let Some(c) = &model.cell_materials {
                c.of_cell.hash(&mut h);
            }
        }
        let key = h.finish();
        if self.prepared.as_ref().is_some_and(|p| p.key == key) {
            return Ok(self.prepared.as_ref().expect("checked"));
        }
        self.prepared = None;
        let pattern = SparsePattern::from_elements(model.mesh.num_nodes(), cells)?
            .shared_with(self.pattern.take());
        let linear = if constant {
            let cshape = cell_shape(model.mesh.kind);
            let table = ShapeTable::new(cshape, Rule::gauss(cshape, model.cell_points));
            Some(Arc::new(LinearVolume::new(
                model.mesh,
                model.geometry,
                (cells, &table),
                &pattern,
                &|e| props[model.cell_materials.as_ref().map_or(0, |c| c.of_cell[e])],
            )?))
        } else {
            None
        };
        Ok(self.prepared.insert(Prepared {
            key,
            pattern,
            linear,
        }))
    }
}

/// Positive tables, ε ∈ (0, 1], T_sur > 0, and h(t) checked where it is used.
fn check_model(model: &NonlinearModel) -> Result<(), SolverError> {
    if let Some(c) = &model.cell_materials {
        let cells = model.mesh.num_cells();
        if c.of_cell.len() != cells || c.of_cell.iter().any(|&k| k > c.others.len()) {
            return Err(SolverError::Input(format!(
                "cell materials: {} indices for {cells} cells, each at most {}",
                c.of_cell.len(),
                c.others.len()
            )));
        }
    }
    for m in model.materials() {
        for (name, t) in [
            ("conductivity", &m.conductivity),
            ("heat capacity", &m.heat_capacity),
        ] {
            let lo = t.range().0;
            if lo.is_nan() || lo <= 0.0 {
                return Err(SolverError::Input(format!("{name} table has a value ≤ 0")));
            }
        }
    }
    for r in &model.radiation {
        if !(r.emissivity > 0.0 && r.emissivity <= 1.0) {
            return Err(SolverError::Input(format!(
                "radiation on `{}`: emissivity {} outside (0, 1]",
                r.set, r.emissivity
            )));
        }
        if !(r.surroundings > 0.0 && r.surroundings.is_finite()) {
            return Err(SolverError::Input(format!(
                "radiation on `{}`: surroundings {} K must be > 0",
                r.set, r.surroundings
            )));
        }
    }
    Ok(())
}

impl<'m, 's> Newton<'m, 's> {
    fn new(
        model: &'m NonlinearModel<'m>,
        prescribed: Option<&Prescribed>,
        options: NewtonOptions,
        solver: &'s mut dyn LinearSolver,
        setup: &mut NonlinearSetup,
    ) -> Result<Self, SolverError> {
        check_model(model)?;
        let n = model.mesh.num_nodes();
        let cells = cell_dofs(model.mesh);
        let prepared = setup.prepare(model, &cells)?;
        let pattern = prepared.pattern.clone();
        let prepared_key = prepared.key;
        let cshape = cell_shape(model.mesh.kind);
        let fshape = face_shape(model.mesh.face_kind());
        let asm = Assembler {
            model,
            cells,
            cell_table: ShapeTable::new(cshape, Rule::gauss(cshape, model.cell_points)),
            face_table: ShapeTable::new(fshape, Rule::gauss(fshape, model.face_points)),
            convection_faces: model
                .convection
                .iter()
                .map(|c| face_dofs(model, &c.set))
                .collect::<Result<_, _>>()?,
            radiation_faces: model
                .radiation
                .iter()
                .map(|r| face_dofs(model, &r.set))
                .collect::<Result<_, _>>()?,
            convection_measures: Vec::new(),
            radiation_measures: Vec::new(),
            paired: Vec::new(),
            linear: None,
            free: None,
        };
        let mut asm = asm;
        asm.convection_measures = (model.convection.iter().zip(&asm.convection_faces))
            .map(|(c, f)| asm.map_faces(f, &c.set))
            .collect::<Result<_, _>>()?;
        asm.radiation_measures = (model.radiation.iter().zip(&asm.radiation_faces))
            .map(|(r, f)| asm.map_faces(f, &r.set))
            .collect::<Result<_, _>>()?;
        asm.linear = prepared.linear.clone();
        asm.pair_families();
        let mut accounts: Vec<String> = Vec::new();
        let mut account = |name: &str| match accounts.iter().position(|a| a == name) {
            Some(i) => i,
            None => {
                accounts.push(name.to_string());
                accounts.len() - 1
            }
        };
        let mut loads = Vec::new();
        for bc in &model.fluxes {
            let vector = flux_vector(&asm, bc)?;
            loads.push((account(&bc.account), vector, bc.time.clone()));
        }
        let source_accounts = model.sources.iter().map(|s| account(&s.account)).collect();
        let (bc, bc_source) = dirichlet(n, prescribed);
        let tangent_base = {
            let faces =
                (asm.convection_faces.iter().chain(&asm.radiation_faces)).map(|f| f.count() as u64);
            let h = crate::linsolve::fingerprint(prepared_key, faces);
            crate::linsolve::fingerprint(h, bc.dofs.iter().map(|&d| d as u64))
        };
        let na = accounts.len();
        let symmetric = model.materials().all(|m| m.conductivity.is_constant());
        let incremental = asm.linear.is_some()
            && symmetric
            && solver.is_direct()
            && options.tangent != TangentUpdate::EveryIteration;
        Ok(Newton {
            asm,
            loads,
            source_accounts,
            accounts,
            bc,
            bc_source,
            bc_values: Vec::new(),
            symmetric,
            options,
            solver,
            // its symbolic analysis is cached for the pattern, which `setup` keeps
            lu: std::mem::take(&mut setup.lu),
            factored: None,
            factorizations: 0,
            factor_seconds: 0.0,
            ev: Evaluation::new(SymMatrix::zeros(pattern)),
            ext: vec![0.0; n],
            ext_totals: vec![0.0; na],
            prev_rates: (vec![0.0; na], 0.0, 0.0),
            delta: vec![0.0; n],
            balance: None,
            tangent_base,
            held: std::mem::take(&mut setup.held),
            incremental,
            held_weights: Vec::new(),
            anchor: (Vec::new(), Vec::new()),
            face_delta: vec![0.0; n],
        }
        .with_balance())
    }

    /// Prepare the balance shift when it applies.
    fn with_balance(mut self) -> Self {
        if self.incremental && self.options.balanced_residual_tolerance.is_some() {
            let lv = self.asm.linear.as_ref().expect("incremental");
            let n = self.delta.len();
            let ones: Vec<f64> = (0..n)
                .map(|i| if self.bc.is_constrained(i) { 0.0 } else { 1.0 })
                .collect();
            let (c1, k1) = lv.products(&ones);
            self.asm.free = Some(ones);
            self.balance = Some(Balance { c1, k1 });
        }
        self
    }

    /// The step's imbalance rate as the ledger books it (see [`Run::record`]):
    /// capacity rate + convection + radiation − loads − the reaction at the prescribed
    /// dofs. It equals Σ_free R_i, less Σ_i (K T)_i, which vanishes in exact arithmetic;
    /// formed from the totals it carries no round-off of the conduction terms.
    fn imbalance(&self) -> f64 {
        let ev = &self.ev;
        let reaction: f64 = self.bc.dofs.iter().map(|&p| ev.residual[p]).sum();
        ev.capacity_rate + ev.convection + ev.radiation
            - self.ext_totals.iter().sum::<f64>()
            - reaction
    }

    /// Shift the free temperatures by a uniform c so that the step's global balance
    /// ([`Newton::imbalance`], Σ_free R_i) vanishes: c = −Σ_free R_i / 1_fᵀ J 1_f, J the
    /// tangent at the current field (its faces' part is [`Evaluation::face_slope`]), and
    /// carry the volume terms across the shift exactly (V (c 1_f) = c (aC/Δt 1_f +
    /// K 1_f), from vectors formed once). The faces are then evaluated at the shifted
    /// field; what remains of the sum is second order in c. The shift is tiny (the
    /// imbalance over the total heat capacity per Δt: ~1e-10 K for a converged step).
    fn balance_shift(&mut self, x: &mut [f64], coef: f64) {
        let sum = self.imbalance();
        let (Some(b), Some(ones)) = (&self.balance, &self.asm.free) else {
            return;
        };
        let ev = &mut self.ev;
        let mut denominator = ev.face_slope;
        for i in 0..x.len() {
            if ones[i] != 0.0 {
                denominator += coef * b.c1[i] + b.k1[i];
            }
        }
        if denominator <= 0.0 || !sum.is_finite() {
            return;
        }
        let c = -sum / denominator;
        for i in 0..x.len() {
            x[i] += c * ones[i];
            ev.volume[i] += c * (coef * b.c1[i] + b.k1[i]);
        }
    }

    /// Evaluate at `x` from scratch, and make it the anchor of the incremental updates.
    fn evaluate_full(
        &mut self,
        x: &[f64],
        time: f64,
        cap: &Capacity,
        tangent: bool,
    ) -> Result<(), SolverError> {
        self.asm.evaluate(x, time, cap, tangent, &mut self.ev)?;
        if self.incremental {
            self.anchor.0.clone_from(&self.ev.volume);
            self.anchor.1.clone_from(&self.ev.volume_flow);
        }
        Ok(())
    }

    /// Evaluate at `x` = the last iterate + `delta` (after [`Newton::advance_volume`]):
    /// the volume terms from the update, the faces and totals from `x`.
    ///
    /// The flow of row i (the scale of the residual test) is estimated as the anchor's
    /// |C u|ᵢ + |K T|ᵢ plus the change of the volume term since; the magnitude (the
    /// round-off floor) is the anchor's.
    fn evaluate_from_update(
        &mut self,
        x: &[f64],
        time: f64,
        cap: &Capacity,
    ) -> Result<(), SolverError> {
        let ev = &mut self.ev;
        let (v0, f0) = &self.anchor;
        for i in 0..x.len() {
            ev.residual[i] = ev.volume[i];
            ev.flow[i] = f0[i] + (ev.volume[i] - v0[i]).abs();
            ev.magnitude[i] = ev.volume_magnitude[i];
        }
        self.asm.evaluate_faces(x, time, cap, ev)
    }

    /// Carry the volume terms across the update δ just solved for, without a pass over
    /// C and K. The held factor is of J₀ = V + B (V = aC/Δt + K, B the faces' part at
    /// the factorisation, prescribed rows and columns eliminated), and δ solves
    /// J₀ δ = −R on the free rows with δ = 0 at the prescribed ones, so there
    /// V δ = −R − B δ to the backward error of the factor; on a prescribed row p,
    /// (V δ)_p is formed from the row. The volume term is linear in T, so
    /// volume(T + δ) = volume(T) + V δ. The rounding this adds is of the size of
    /// ε |V| |δ|, below the floor ε |K| |T| of evaluating the volume term directly.
    fn advance_volume(&mut self, coef: f64) {
        let lv = self.asm.linear.as_ref().expect("incremental needs C and K");
        self.face_delta.iter_mut().for_each(|v| *v = 0.0);
        self.asm
            .face_tangent_mul(&self.held_weights, &self.delta, &mut self.face_delta);
        let ev = &mut self.ev;
        for i in 0..self.delta.len() {
            if !self.bc.is_constrained(i) {
                ev.volume[i] += -ev.residual[i] - self.face_delta[i];
            }
        }
        for &p in &self.bc.dofs {
            ev.volume[p] += lv.row_product(coef, p, &self.delta);
        }
    }

    /// F(t) = Σ g_l(t) f_l + ∫ q_v(x, t) Nᵀ dΩ into `ext`, totals per account.
    fn load_at(&mut self, t: f64) -> Result<(), SolverError> {
        self.ext.iter_mut().for_each(|v| *v = 0.0);
        self.ext_totals.iter_mut().for_each(|v| *v = 0.0);
        for (acc, vector, time) in &self.loads {
            let g = time(t);
            if g != 0.0 {
                self.ext
                    .iter_mut()
                    .zip(vector)
                    .for_each(|(o, f)| *o += g * f);
                self.ext_totals[*acc] += g * vector.iter().sum::<f64>();
            }
        }
        let asm = &self.asm;
        for (src, &acc) in asm.model.sources.iter().zip(&self.source_accounts) {
            let q = src.density.clone();
            let v = cell_vector(asm, &|x| q(x, t))?;
            self.ext_totals[acc] += v.iter().sum::<f64>();
            self.ext.iter_mut().zip(&v).for_each(|(o, f)| *o += f);
        }
        Ok(())
    }

    /// The relative residual over the free dofs, R = residual − F (held in
    /// `ev.residual` after the call): ‖R‖₂ / max(‖flow + |F|‖₂, (64ε/tol_R)·‖magnitude +
    /// |F|‖₂), so that r ≤ tol_R means ‖R‖ ≤ tol_R × the heat flows, or ‖R‖ at 64ε of the
    /// quantities that cancel in it (its round-off floor), whichever is larger.
    fn relative_residual(&mut self) -> f64 {
        let (mut r2, mut f2, mut m2) = (0.0, 0.0, 0.0);
        for i in 0..self.ext.len() {
            self.ev.residual[i] -= self.ext[i];
            if !self.bc.is_constrained(i) {
                r2 += self.ev.residual[i] * self.ev.residual[i];
                let e = self.ext[i].abs();
                f2 += (self.ev.flow[i] + e).powi(2);
                m2 += (self.ev.magnitude[i] + e).powi(2);
            }
        }
        let floor = 64.0 * f64::EPSILON / self.options.residual_tolerance;
        let scale = f2.sqrt().max(floor * m2.sqrt());
        if scale == 0.0 {
            r2.sqrt()
        } else {
            r2.sqrt() / scale
        }
    }

    /// The key of a tangent with capacity coefficient `coef` (see `held`).
    fn tangent_key(&self, coef: f64) -> u64 {
        crate::linsolve::fingerprint(self.tangent_base, [coef.to_bits()])
    }

    /// Make a kept factorisation of a tangent for `coef` the solver's current one, with
    /// its face weights; false if there is none.
    fn recall(&mut self, coef: f64) -> bool {
        if !self.incremental {
            return false;
        }
        let key = self.tangent_key(coef);
        let Some(pos) = self.held.iter().position(|h| h.0 == key) else {
            return false;
        };
        if !self.solver.recall(key) {
            return false;
        }
        self.held_weights.clone_from(&self.held[pos].1);
        self.factored = Some(coef);
        true
    }

    /// Factorise the tangent held in `ev` (prescribed dofs eliminated).
    fn factorize(&mut self, coef: f64) -> Result<(), SolverError> {
        let clock = std::time::Instant::now();
        self.bc.apply_to_matrix(&mut self.ev.tangent);
        if self.incremental {
            // under its key, so that the solver may keep it; the tangent is handed over
            // (the next evaluation of a tangent fills a new one)
            let key = self.tangent_key(coef);
            let empty = SymMatrix::zeros(self.ev.tangent.pattern.clone());
            let tangent = std::mem::replace(&mut self.ev.tangent, empty);
            self.solver.factorize_keyed(key, tangent)?;
            self.held.retain(|h| h.0 != key);
            // more than the solver keeps (a cycle of three phases has six step matrices;
            // step cuts add their own)
            if self.held.len() >= 16 {
                self.held.remove(0);
            }
            self.held.push((key, self.ev.face_weights.clone()));
        } else if self.symmetric {
            self.solver.factorize(&self.ev.tangent)?;
        } else {
            self.lu.factorize(&self.ev.tangent)?;
        }
        self.factored = Some(coef);
        self.held_weights.clone_from(&self.ev.face_weights);
        self.factorizations += 1;
        self.factor_seconds += clock.elapsed().as_secs_f64();
        Ok(())
    }

    /// δT = −J⁻¹R (0 at prescribed dofs) into `delta`; returns max |δT|.
    fn solve_update(&mut self) -> Result<f64, SolverError> {
        for i in 0..self.delta.len() {
            self.delta[i] = -self.ev.residual[i];
        }
        for &p in &self.bc.dofs {
            self.delta[p] = 0.0;
        }
        if self.symmetric {
            self.solver.solve_in_place(&mut self.delta)?;
        } else {
            self.lu.solve_in_place(&mut self.delta)?;
        }
        Ok(self.delta.iter().fold(0.0, |m: f64, v| m.max(v.abs())))
    }

    /// Newton's iterations for one step to `time`; `x` holds the start on entry and the
    /// solution on success. `stats` receives the residual and update history.
    fn solve(
        &mut self,
        x: &mut [f64],
        time: f64,
        cap: &Capacity,
        stats: &mut NewtonStats,
    ) -> Result<Result<Converged, Failure>, SolverError> {
        self.load_at(time)?;
        self.bc_source.values_at(time, &mut self.bc_values);
        for (k, &p) in self.bc.dofs.iter().enumerate() {
            x[p] = self.bc_values[k];
        }
        stats.residuals.clear();
        stats.updates.clear();
        let coef = cap.a / cap.dt;
        let opts = self.options;
        let balanced = self.balance.is_some();
        let tolerance = match opts.balanced_residual_tolerance {
            Some(t) if balanced => t,
            _ => opts.residual_tolerance,
        };
        let mut last_update = f64::INFINITY;
        for it in 0..=opts.max_iterations {
            let full = opts.tangent == TangentUpdate::EveryIteration;
            if it > 0 && self.incremental {
                self.evaluate_from_update(x, time, cap)?;
            } else {
                self.evaluate_full(x, time, cap, full)?;
            }
            let r = self.relative_residual();
            if !r.is_finite() {
                return Ok(Err(Failure {
                    iterations: it,
                    residual: r,
                    update: last_update,
                }));
            }
            let prev = stats.residuals.last().copied();
            stats.residuals.push(r);
            // the error left after the last update: about that update times the
            // residual's contraction ρ over 1 − ρ (a linearly converging iteration)
            let remaining = match prev {
                Some(p) if balanced && r < p => last_update * (r / p) / (1.0 - r / p),
                _ => f64::INFINITY,
            };
            let updated = it == 0
                || last_update <= opts.update_tolerance
                || remaining <= opts.update_tolerance;
            if r <= tolerance && updated {
                if !balanced {
                    return Ok(Ok(self.converged()));
                }
                self.balance_shift(x, coef);
                self.evaluate_from_update(x, time, cap)?;
                let rb = self.relative_residual();
                stats.residuals.push(rb);
                if rb <= tolerance {
                    return Ok(Ok(self.converged()));
                }
                // (not reached in practice: the shift is far below the residual) go on
                // with Newton from the shifted field
            }
            if it == opts.max_iterations {
                return Ok(Err(Failure {
                    iterations: it,
                    residual: r,
                    update: last_update,
                }));
            }
            let refactor = match opts.tangent {
                TangentUpdate::EveryIteration => true,
                TangentUpdate::Reuse { max_contraction } => {
                    // the coefficient a/Δt of the held factorisation, equal up to round-off
                    // (exactly, when the volume terms are carried by `advance_volume`)
                    let held = self.factored.is_some_and(|f| {
                        (f - coef).abs() <= 1e-12 * coef.abs() && (!self.incremental || f == coef)
                    });
                    !(held || self.recall(coef)) || prev.is_some_and(|p| r > max_contraction * p)
                }
            };
            if refactor {
                if !full {
                    self.evaluate_full(x, time, cap, true)?;
                    self.relative_residual();
                }
                self.factorize(coef)?;
                stats.factorizations += 1;
            }
            last_update = self.solve_update()?;
            if self.incremental {
                self.advance_volume(coef);
            }
            stats.iterations += 1;
            stats.updates.push(last_update);
            x.iter_mut().zip(&self.delta).for_each(|(t, d)| *t += d);
        }
        unreachable!("the loop returns at it == max_iterations")
    }

    fn converged(&self) -> Converged {
        let ev = &self.ev;
        Converged {
            capacity_rate: ev.capacity_rate,
            convection: ev.convection,
            radiation: ev.radiation,
            enthalpy: ev.enthalpy,
            enthalpy_magnitude: ev.enthalpy_magnitude,
            reaction: self.bc.dofs.iter().map(|&p| ev.residual[p]).sum(),
        }
    }
}

/// ∫_Γ q̂(x) Nᵀ dΓ of a flux.
fn flux_vector(asm: &Assembler, bc: &crate::heat::FluxBc) -> Result<Vec<f64>, SolverError> {
    let model = asm.model;
    let faces = face_dofs(model, &bc.set)?;
    let q = bc.spatial.clone();
    let table = &asm.face_table;
    assemble_vector(model.mesh.num_nodes(), &faces, |s: &mut Pts, f, fe| {
        s.gather(model, faces.element(f));
        crate::mapping::map_face(table, &s.nodes, model.geometry, &mut s.mapped).map_err(
            |jac| SolverError::DegenerateFace {
                set: bc.set.clone(),
                face: f,
                jac,
            },
        )?;
        boundary_load_kernel(table, &s.mapped, &|x| q(x), fe);
        Ok(())
    })
}

/// ∫ q(x) Nᵀ dΩ over the cells.
fn cell_vector(
    asm: &Assembler,
    q: &(dyn Fn(&[f64; 3]) -> f64 + Sync),
) -> Result<Vec<f64>, SolverError> {
    let model = asm.model;
    let table = &asm.cell_table;
    assemble_vector(model.mesh.num_nodes(), &asm.cells, |s: &mut Pts, e, fe| {
        s.gather(model, asm.cells.element(e));
        map_cell(table, &s.nodes, model.geometry, &mut s.mapped)
            .map_err(|det| SolverError::InvertedElement { element: e, det })?;
        boundary_load_kernel(table, &s.mapped, q, fe);
        Ok(())
    })
}

/// Node coordinates and mapping scratch for the load vectors.
#[derive(Default)]
struct Pts {
    nodes: Vec<[f64; 3]>,
    mapped: crate::mapping::Mapped,
}

impl Pts {
    fn gather(&mut self, model: &NonlinearModel, ids: &[usize]) {
        self.nodes.clear();
        self.nodes.extend(ids.iter().map(|&i| model.mesh.coords[i]));
    }
}

/// The constraint and its values sorted by dof (first value kept for a repeated dof, as
/// in the linear path).
fn dirichlet(n: usize, prescribed: Option<&Prescribed>) -> (Dirichlet, Prescribed) {
    let p = prescribed.map(Prescribed::sorted).unwrap_or_default();
    (Dirichlet::new(n, p.dofs.clone()), p)
}

/// (a, b₁, b₂) of backward Euler and BDF2.
const BACKWARD_EULER: (f64, f64, f64) = (1.0, 1.0, 0.0);
const BDF2: (f64, f64, f64) = (1.5, 2.0, 0.5);

/// The state of the run between grid steps.
struct Run<'r> {
    ledger: NonlinearLedger,
    /// E(T⁰).
    e0: f64,
    t_initial: &'r [f64],
    step: usize,
    /// The grid's Δt.
    dt: f64,
}

impl Run<'_> {
    /// Book one converged (sub-)step of length `dt`.
    fn record(&mut self, nt: &mut Newton, c: &Converged, dt: f64) {
        let l = &mut self.ledger;
        let (prev, conv0, rad0) = &mut nt.prev_rates;
        for (k, v) in nt.ext_totals.iter().enumerate() {
            l.accounts[k].1 += dt * v;
            l.accounts_trapezoid[k].1 += 0.5 * dt * (v + prev[k]);
            prev[k] = *v;
        }
        l.convection_out += dt * c.convection;
        l.radiation_out += dt * c.radiation;
        l.convection_trapezoid += 0.5 * dt * (c.convection + *conv0);
        l.radiation_trapezoid += 0.5 * dt * (c.radiation + *rad0);
        (*conv0, *rad0) = (c.convection, c.radiation);
        l.prescribed += dt * c.reaction;
        l.stored_scheme += dt * c.capacity_rate;
        l.stored = c.enthalpy - self.e0;
        l.stored_magnitude = l.stored_magnitude.max(c.enthalpy_magnitude);
    }

    /// Integrate [t0, t1] from (Tⁿ = `t_cur`, Tⁿ⁻¹ = `t_prev`) with coefficients `coef`
    /// into `x_out`, halving on failure while `depth < max_cuts`. The step length is the
    /// grid's Δt / 2^depth (exactly, as on the linear path), not t1 − t0, which differs
    /// from it in the last bits from step to step.
    #[allow(clippy::too_many_arguments)]
    fn advance(
        &mut self,
        nt: &mut Newton,
        x_out: &mut [f64],
        (t_cur, t_prev): (&[f64], &[f64]),
        (t0, t1): (f64, f64),
        coef: (f64, f64, f64),
        depth: usize,
        stats: &mut NewtonStats,
    ) -> Result<(), SolverError> {
        let dt = self.dt / (1u64 << depth.min(60)) as f64;
        let cap = Capacity {
            a: coef.0,
            b1: coef.1,
            b2: coef.2,
            dt,
            t_cur,
            t_prev,
            t_initial: self.t_initial,
        };
        x_out.copy_from_slice(t_cur);
        match nt.solve(x_out, t1, &cap, stats)? {
            Ok(c) => {
                self.record(nt, &c, dt);
                Ok(())
            }
            Err(_) if depth < nt.options.max_cuts => {
                stats.cuts += 1;
                let mid = 0.5 * (t0 + t1);
                let mut xm = t_cur.to_vec();
                let be = BACKWARD_EULER;
                self.advance(nt, &mut xm, (t_cur, t_cur), (t0, mid), be, depth + 1, stats)?;
                self.advance(nt, x_out, (&xm, &xm), (mid, t1), be, depth + 1, stats)
            }
            Err(f) => Err(SolverError::NoConvergence {
                step: self.step,
                time: t1,
                iterations: f.iterations,
                residual: f.residual,
                update: f.update,
                cuts: depth,
            }),
        }
    }
}

/// Integrate the nonlinear model from `initial` over `grid` with backward Euler
/// (`Scheme::Theta { theta: 1.0 }`) or BDF2, Newton per step.
///
/// The tangent is solved with `solver` when it is symmetric (constant conductivity)
/// and with a sparse LU otherwise. The observer sees every grid step.
// The arguments are those of `transient::solve_transient` plus the Newton options; a
// bundling struct would only rename them.
#[allow(clippy::too_many_arguments)]
pub fn solve_nonlinear_transient(
    model: &NonlinearModel,
    initial: &[f64],
    scheme: Scheme,
    grid: TimeGrid,
    prescribed: Option<&Prescribed>,
    options: NewtonOptions,
    solver: &mut dyn LinearSolver,
    observer: &mut dyn FnMut(&NonlinearStepState) -> Result<(), SolverError>,
) -> Result<NonlinearReport, SolverError> {
    let mut setup = NonlinearSetup::default();
    solve_nonlinear_transient_with(
        &mut setup, model, initial, scheme, grid, prescribed, options, solver, observer,
    )
}

/// [`solve_nonlinear_transient`], keeping the mesh-dependent setup in `setup` for the
/// next call (a duty cycle's segments: one setup, no reassembly of the pattern, C and K,
/// no new symbolic factorisation per segment). The results are the same bits as with a
/// fresh setup.
#[allow(clippy::too_many_arguments)]
pub fn solve_nonlinear_transient_with(
    setup: &mut NonlinearSetup,
    model: &NonlinearModel,
    initial: &[f64],
    scheme: Scheme,
    grid: TimeGrid,
    prescribed: Option<&Prescribed>,
    options: NewtonOptions,
    solver: &mut dyn LinearSolver,
    observer: &mut dyn FnMut(&NonlinearStepState) -> Result<(), SolverError>,
) -> Result<NonlinearReport, SolverError> {
    check_inputs(model.mesh.num_nodes(), initial, scheme, grid)?;
    let clock = std::time::Instant::now();
    let mut nt = Newton::new(model, prescribed, options, solver, setup)?;
    let zero = Capacity {
        a: 0.0,
        b1: 0.0,
        b2: 0.0,
        dt: 1.0,
        t_cur: initial,
        t_prev: initial,
        t_initial: initial,
    };
    nt.asm
        .evaluate(initial, grid.time(0), &zero, false, &mut nt.ev)?;
    nt.load_at(grid.time(0))?;
    nt.prev_rates = (nt.ext_totals.clone(), nt.ev.convection, nt.ev.radiation);
    let zeros: Vec<(String, f64)> = nt.accounts.iter().map(|a| (a.clone(), 0.0)).collect();
    let mut run = Run {
        ledger: NonlinearLedger {
            accounts: zeros.clone(),
            accounts_trapezoid: zeros,
            ..Default::default()
        },
        e0: nt.ev.enthalpy,
        t_initial: initial,
        step: 0,
        dt: grid.dt,
    };
    let mut stats = NewtonStats::default();
    let (mut t_prev, mut t_cur, mut x) = (initial.to_vec(), initial.to_vec(), initial.to_vec());
    observer(&NonlinearStepState {
        step: 0,
        time: grid.time(0),
        temperature: &t_cur,
        energy: &run.ledger,
        newton: &stats,
    })?;
    let mut report = NonlinearReport::default();
    for step in 1..=grid.steps {
        run.step = step;
        let coef = match scheme {
            Scheme::Bdf2 if step > 1 => BDF2,
            _ => BACKWARD_EULER,
        };
        stats = NewtonStats::default();
        let span = (grid.time(step - 1), grid.time(step));
        run.advance(
            &mut nt,
            &mut x,
            (&t_cur, &t_prev),
            span,
            coef,
            0,
            &mut stats,
        )?;
        std::mem::swap(&mut t_prev, &mut t_cur);
        t_cur.copy_from_slice(&x);
        report.max_residual = report.max_residual.max(run.ledger.residual());
        report.iterations += stats.iterations;
        report.max_step_iterations = report.max_step_iterations.max(stats.iterations);
        report.cuts += stats.cuts;
        observer(&NonlinearStepState {
            step,
            time: span.1,
            temperature: &t_cur,
            energy: &run.ledger,
            newton: &stats,
        })?;
    }
    report.energy = run.ledger;
    report.factorizations = nt.factorizations;
    report.factor_seconds = nt.factor_seconds;
    report.step_seconds = clock.elapsed().as_secs_f64();
    setup.lu = nt.lu;
    setup.held = nt.held;
    Ok(report)
}

/// Reject a wrong-length initial field, an empty grid, Δt ≤ 0, and schemes other than
/// backward Euler and BDF2.
fn check_inputs(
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
        if theta != 1.0 {
            return Err(SolverError::Input(format!(
                "the nonlinear solver integrates with backward Euler (theta = 1) or BDF2, not theta = {theta}"
            )));
        }
    }
    Ok(())
}

/// Steady state R(T) = 0 (no capacity term) at time `t_eval`, Newton from `guess`.
/// Returns the field and the Newton history.
pub fn solve_nonlinear_steady(
    model: &NonlinearModel,
    guess: &[f64],
    t_eval: f64,
    prescribed: Option<&Prescribed>,
    options: NewtonOptions,
    solver: &mut dyn LinearSolver,
) -> Result<(Vec<f64>, NewtonStats), SolverError> {
    if guess.len() != model.mesh.num_nodes() {
        return Err(SolverError::Input(format!(
            "initial guess has {} values for {} dofs",
            guess.len(),
            model.mesh.num_nodes()
        )));
    }
    let mut nt = Newton::new(
        model,
        prescribed,
        options,
        solver,
        &mut NonlinearSetup::default(),
    )?;
    let cap = Capacity {
        a: 0.0,
        b1: 0.0,
        b2: 0.0,
        dt: 1.0,
        t_cur: guess,
        t_prev: guess,
        t_initial: guess,
    };
    let mut x = guess.to_vec();
    let mut stats = NewtonStats::default();
    match nt.solve(&mut x, t_eval, &cap, &mut stats)? {
        Ok(_) => Ok((x, stats)),
        Err(f) => Err(SolverError::NoConvergence {
            step: 0,
            time: t_eval,
            iterations: f.iterations,
            residual: f.residual,
            update: f.update,
            cuts: 0,
        }),
    }
}
