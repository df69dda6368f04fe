//! Residual and consistent tangent of the nonlinear heat equation, element by element.
//!
//! ```text
//!   R_i(T) = ∫ N_i (a H(T) − b₁ H(Tⁿ) + b₂ H(Tⁿ⁻¹))/Δt dΩ         capacity (enthalpy form)
//!          + ∫ k(T) ∇N_i·∇T dΩ                                   conduction
//!          + ∫_Γc h(t) (T − T∞) N_i dΓ + ∫_Γr εσ (T⁴ − T_sur⁴) N_i dΓ   convection, radiation
//!          − F_i(t)                                              fluxes and sources
//!   J_ij   = ∫ a ρc(T)/Δt N_i N_j + k(T) ∇N_i·∇N_j + k'(T) N_j ∇N_i·∇T dΩ
//!          + ∫_Γc h N_i N_j dΓ + ∫_Γr 4εσT³ N_i N_j dΓ
//! ```
//!
//! with T, ∇T interpolated at the Gauss points, H(T) = ∫ρc dT the enthalpy of the
//! volumetric heat-capacity table and (a, b₁, b₂) = (1, 1, 0) for backward Euler,
//! (3/2, 2, 1/2) for BDF2, a = 0 for steady state. Because Σ_i N_i = 1, the sum of the
//! capacity rows is exactly Σ_q w_q (a H(T_q) − …)/Δt, which is what the energy ledger
//! books as the stored-energy rate: the discrete balance closes to the Newton residual.
//!
//! Assembly follows [`crate::sparse`]: element work in parallel batches, scattered
//! sequentially in element order (bit-identical for any thread count). One pass computes
//! the element residual, a magnitude vector (Σ of the absolute contributions, the scale
//! of the residual test), up to three scalar totals and, on request, the tangent.

use super::{NonlinearMaterial, NonlinearModel, STEFAN_BOLTZMANN};
use crate::mapping::{map_cell, map_face, Mapped, ShapeTable};
use crate::sparse::{ElementDofs, SymMatrix};
use crate::SolverError;
use rayon::prelude::*;

/// Elements per parallel batch (as in [`crate::sparse`]).
const BATCH: usize = 1024;

/// The time-discrete capacity term: coefficients and the previous temperatures.
#[derive(Clone, Copy)]
pub(super) struct Capacity<'h> {
    /// a/Δt multiplies H(T), b₁/Δt H(Tⁿ), b₂/Δt H(Tⁿ⁻¹); a = 0 for steady state.
    pub a: f64,
    pub b1: f64,
    pub b2: f64,
    pub dt: f64,
    pub t_cur: &'h [f64],
    pub t_prev: &'h [f64],
    /// T⁰, for the magnitude of the stored energy.
    pub t_initial: &'h [f64],
}

/// The result of one evaluation.
pub(super) struct Evaluation {
    pub residual: Vec<f64>,
    /// Row-wise Σ of the absolute values of the quantities that cancel in the residual
    /// (its round-off scale).
    pub magnitude: Vec<f64>,
    /// Row-wise Σ of the absolute values of the heat-flow terms (capacity rate,
    /// conduction, boundary terms): the scale of the residual test.
    pub flow: Vec<f64>,
    pub tangent: SymMatrix,
    /// Σ_q w_q (a H(T_q) − b₁ H(Tⁿ_q) + b₂ H(Tⁿ⁻¹_q))/Δt, W.
    pub capacity_rate: f64,
    /// E(T) = Σ_q w_q H(T_q), J.
    pub enthalpy: f64,
    /// Σ_q w_q |H(T_q) − H(T⁰_q)|, J.
    pub enthalpy_magnitude: f64,
    /// ∫_Γc h (T − T∞) dΓ and ∫_Γr εσ(T⁴ − T_sur⁴) dΓ, W.
    pub convection: f64,
    pub radiation: f64,
    /// With constant k and ρc ([`Assembler::linear`]): the volume parts of `residual`,
    /// `flow` and `magnitude` (before the faces are added).
    pub volume: Vec<f64>,
    pub volume_flow: Vec<f64>,
    pub volume_magnitude: Vec<f64>,
    /// When the tangent was formed: dΓ_q σ′(T_q) at every face point, one vector per
    /// face family (convection, then radiation), so that the faces' part of that tangent
    /// can be applied to a vector later ([`Assembler::face_tangent_mul`]).
    pub face_weights: Vec<Vec<f64>>,
    /// With [`Assembler::free`]: Σ over the faces of ∫ σ′(T) (Σ_i N_i 1_f,i)² dΓ.
    pub face_slope: f64,
}

impl Evaluation {
    pub fn new(tangent: SymMatrix) -> Self {
        let n = tangent.n();
        Evaluation {
            residual: vec![0.0; n],
            magnitude: vec![0.0; n],
            flow: vec![0.0; n],
            volume: vec![0.0; n],
            volume_flow: vec![0.0; n],
            volume_magnitude: vec![0.0; n],
            face_weights: Vec::new(),
            face_slope: 0.0,
            tangent,
            capacity_rate: 0.0,
            enthalpy: 0.0,
            enthalpy_magnitude: 0.0,
            convection: 0.0,
            radiation: 0.0,
        }
    }
}

/// Per-thread scratch.
#[derive(Default)]
struct Scratch {
    nodes: Vec<[f64; 3]>,
    mapped: Mapped,
    /// Element temperatures: current iterate, Tⁿ, Tⁿ⁻¹, T⁰.
    te: [Vec<f64>; 4],
}

impl Scratch {
    fn gather(&mut self, model: &NonlinearModel, ids: &[usize], fields: &[&[f64]]) {
        self.nodes.clear();
        self.nodes.extend(ids.iter().map(|&i| model.mesh.coords[i]));
        for (slot, field) in self.te.iter_mut().zip(fields) {
            slot.clear();
            slot.extend(ids.iter().map(|&i| field[i]));
        }
    }
}

/// One element's outputs inside the batch buffer.
struct ElementOut<'b> {
    fe: &'b mut [f64],
    fref: &'b mut [f64],
    fflow: &'b mut [f64],
    totals: &'b mut [f64],
    ae: Option<&'b mut [f64]>,
}

/// Run `kernel` over `elements` and add into `ev` (residual, magnitude, tangent if
/// `tangent`); returns the three totals summed in element order.
fn assemble_family<F>(
    elements: &ElementDofs,
    tangent: bool,
    ev: &mut Evaluation,
    kernel: F,
) -> Result<[f64; 3], SolverError>
where
    F: Fn(&mut Scratch, usize, &mut ElementOut) -> Result<(), SolverError> + Sync,
{
    let nd = elements.per_element;
    let mat = if tangent { nd * nd } else { 0 };
    let chunk = 3 * nd + 3 + mat;
    let mut totals = [0.0; 3];
    let mut buf = vec![0.0; BATCH.min(elements.count()) * chunk];
    let mut start = 0;
    while start < elements.count() {
        let count = BATCH.min(elements.count() - start);
        buf[..count * chunk]
            .par_chunks_mut(chunk)
            .enumerate()
            .try_for_each_init(Scratch::default, |s, (k, c)| {
                c.iter_mut().for_each(|v| *v = 0.0);
                let (fe, rest) = c.split_at_mut(nd);
                let (fref, rest) = rest.split_at_mut(nd);
                let (fflow, rest) = rest.split_at_mut(nd);
                let (tot, ae) = rest.split_at_mut(3);
                let mut out = ElementOut {
                    fe,
                    fref,
                    fflow,
                    totals: tot,
                    ae: tangent.then_some(ae),
                };
                kernel(s, start + k, &mut out)
            })?;
        for k in 0..count {
            let dofs = elements.element(start + k);
            let c = &buf[k * chunk..(k + 1) * chunk];
            for (a, &d) in dofs.iter().enumerate() {
                ev.residual[d] += c[a];
                ev.magnitude[d] += c[nd + a];
                ev.flow[d] += c[2 * nd + a];
            }
            for (t, v) in totals.iter_mut().zip(&c[3 * nd..3 * nd + 3]) {
                *t += v;
            }
            if tangent {
                let ae = &c[3 * nd + 3..];
                for (a, &ca) in dofs.iter().enumerate() {
                    for (b, &rb) in dofs.iter().enumerate() {
                        let pos = ev
                            .tangent
                            .pattern
                            .find(rb, ca)
                            .expect("element entry outside the pattern");
                        ev.tangent.values[pos] += ae[b * nd + a];
                    }
                }
            }
        }
        start += count;
    }
    Ok(totals)
}

/// Interpolate the element field `te` at point q: (T_q, and ∇T_q if `grad`).
fn interpolate(
    table: &ShapeTable,
    m: &Mapped,
    te: &[f64],
    q: usize,
    grad: bool,
) -> (f64, [f64; 3]) {
    let nn = table.nnode();
    let n = table.values(q);
    let t = n.iter().zip(te).map(|(a, b)| a * b).sum();
    let mut g = [0.0; 3];
    if grad {
        for i in 0..nn {
            let gi = m.grad[q * nn + i];
            for d in 0..3 {
                g[d] += gi[d] * te[i];
            }
        }
    }
    (t, g)
}

/// The volume terms of one cell of `material`: capacity (if a ≠ 0) and conduction, residual and
/// tangent; totals = [capacity rate, enthalpy, |enthalpy − enthalpy at T⁰|].
///
/// The magnitude of each row is the sum of the absolute values of the quantities that
/// cancel in it (|aH| + |b₁Hⁿ| + |b₂Hⁿ⁻¹| over Δt for the capacity, k |∇N_i|·Σ_j|∇N_j T_j|
/// for the conduction), so that the residual test is relative to its round-off floor.
fn cell_terms(
    material: &NonlinearMaterial,
    table: &ShapeTable,
    cap: &Capacity,
    s: &Scratch,
    out: &mut ElementOut,
) {
    let nn = table.nnode();
    let m = &s.mapped;
    let (kt, ct) = (&material.conductivity, &material.heat_capacity);
    let dot = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let adot = |a: &[f64; 3], b: &[f64; 3]| {
        (a[0] * b[0]).abs() + (a[1] * b[1]).abs() + (a[2] * b[2]).abs()
    };
    for q in 0..table.npoints() {
        let n = table.values(q);
        let w = m.dmeasure[q];
        let (t, g) = interpolate(table, m, &s.te[0], q, true);
        let grads = &m.grad[q * nn..(q + 1) * nn];
        let mut gabs = [0.0; 3];
        for (gj, tj) in grads.iter().zip(&s.te[0]) {
            for d in 0..3 {
                gabs[d] += (gj[d] * tj).abs();
            }
        }
        let h = ct.integral(t);
        out.totals[1] += w * h;
        let h0 = ct.integral(interpolate(table, m, &s.te[3], q, false).0);
        out.totals[2] += w * (h - h0).abs();
        let (mut rate, mut rate_mag) = (0.0, 0.0);
        if cap.a != 0.0 {
            let hn = ct.integral(interpolate(table, m, &s.te[1], q, false).0);
            let hp = if cap.b2 != 0.0 {
                ct.integral(interpolate(table, m, &s.te[2], q, false).0)
            } else {
                0.0
            };
            // a H − b₁ Hⁿ + b₂ Hⁿ⁻¹ with b₁ = a + b₂, as differences: exactly 0 for an
            // unchanged field, and round-off relative to the changes, not to H
            rate = (cap.a * (h - hn) - cap.b2 * (hn - hp)) / cap.dt;
            rate_mag = ((cap.a * h).abs() + (cap.b1 * hn).abs() + (cap.b2 * hp).abs()) / cap.dt;
            out.totals[0] += w * rate;
        }
        let (k, dk) = kt.eval(t);
        for i in 0..nn {
            let (ci, ki) = (w * rate * n[i], w * k * dot(&grads[i], &g));
            out.fe[i] += ci + ki;
            out.fflow[i] += ci.abs() + ki.abs();
            out.fref[i] += w * (rate_mag * n[i].abs() + k * adot(&grads[i], &gabs));
        }
        if let Some(ae) = out.ae.as_deref_mut() {
            let wc = w * cap.a / cap.dt * ct.value(t);
            for i in 0..nn {
                let gi_g = w * dk * dot(&grads[i], &g);
                for j in 0..nn {
                    ae[i * nn + j] +=
                        wc * n[i] * n[j] + w * k * dot(&grads[i], &grads[j]) + gi_g * n[j];
                }
            }
        }
    }
}

/// A boundary term σ(T) N_i with derivative σ'(T) N_i N_j on one face (weighted measures
/// `dmeasure`, one per point). `sigma(T)` returns the two parts of σ (convection and
/// radiation on the same faces, evaluated in one pass; one of them 0 on a face set
/// with only one of the two), σ′ and the magnitude of the terms that cancel in σ;
/// totals[0] += ∫σ₁, totals[2] += ∫σ₂, and the flow counts the parts apart.
///
/// With `free` (the face nodes' entries of 1_f, one at free dofs), totals[1] +=
/// ∫ σ′(T) (Σ_i N_i 1_f,i)² dΓ: the derivative of Σ_free of this term's residual rows
/// under a uniform shift of the free temperatures.
fn face_terms<S: Fn(f64) -> ([f64; 2], f64, f64)>(
    table: &ShapeTable,
    dmeasure: &[f64],
    (te, free): (&[f64], Option<&[f64]>),
    out: &mut ElementOut,
    sigma: &S,
) {
    let nn = table.nnode();
    for q in 0..table.npoints() {
        let n = table.values(q);
        let w = dmeasure[q];
        let t = n.iter().zip(te).map(|(a, b)| a * b).sum();
        let ([v1, v2], dv, mag) = sigma(t);
        out.totals[0] += w * v1;
        out.totals[2] += w * v2;
        if let Some(f) = free {
            let nf: f64 = n.iter().zip(f).map(|(a, b)| a * b).sum();
            out.totals[1] += w * dv * nf * nf;
        }
        for i in 0..nn {
            out.fe[i] += w * (v1 + v2) * n[i];
            out.fref[i] += w * mag * n[i].abs();
            out.fflow[i] += (w * v1 * n[i]).abs() + (w * v2 * n[i]).abs();
        }
        if let Some(ae) = out.ae.as_deref_mut() {
            for i in 0..nn {
                for j in 0..nn {
                    ae[i * nn + j] += w * dv * n[i] * n[j];
                }
            }
        }
    }
}

/// The mesh-dependent pieces of the assembly, built once.
pub(super) struct Assembler<'m> {
    pub model: &'m NonlinearModel<'m>,
    pub cells: ElementDofs,
    pub cell_table: ShapeTable,
    pub face_table: ShapeTable,
    pub convection_faces: Vec<ElementDofs>,
    pub radiation_faces: Vec<ElementDofs>,
    /// The weighted measures dΓ of every face's points (`face × npoints + q`), one
    /// vector per entry of `convection_faces` and `radiation_faces`: the faces do not
    /// move, so they are mapped once ([`Assembler::map_faces`]), not every iteration.
    pub convection_measures: Vec<Vec<f64>>,
    pub radiation_measures: Vec<Vec<f64>>,
    /// For each convection entry, the radiation entry on the same face set, evaluated
    /// with it in one pass ([`Assembler::pair_families`]).
    pub paired: Vec<Option<usize>>,
    /// Constant k and ρc: the volume terms from C and K assembled once.
    pub linear: Option<std::sync::Arc<super::linear_volume::LinearVolume>>,
    /// 1_f (one at the free dofs, zero at the prescribed ones), when the faces'
    /// [`Evaluation::face_slope`] is wanted.
    pub free: Option<Vec<f64>>,
}

impl Assembler<'_> {
    /// Residual, magnitude, totals and (if `tangent`) the tangent at temperature `x`,
    /// time `time` (for h(t)), into `ev` (zeroed first). The external loads are not
    /// included: the caller subtracts F(t).
    pub fn evaluate(
        &self,
        x: &[f64],
        time: f64,
        cap: &Capacity,
        tangent: bool,
        ev: &mut Evaluation,
    ) -> Result<(), SolverError> {
        ev.residual.iter_mut().for_each(|v| *v = 0.0);
        ev.magnitude.iter_mut().for_each(|v| *v = 0.0);
        ev.flow.iter_mut().for_each(|v| *v = 0.0);
        if tangent {
            ev.tangent.values.iter_mut().for_each(|v| *v = 0.0);
        }
        let model = self.model;
        let fields = [x, cap.t_cur, cap.t_prev, cap.t_initial];
        let ct = &self.cell_table;
        if let Some(lv) = &self.linear {
            lv.evaluate(x, cap, tangent, ev);
        } else {
            let tot = assemble_family(&self.cells, tangent, ev, |s, e, out| {
                s.gather(model, self.cells.element(e), &fields);
                map_cell(ct, &s.nodes, model.geometry, &mut s.mapped)
                    .map_err(|det| SolverError::InvertedElement { element: e, det })?;
                cell_terms(model.material_of(e), ct, cap, s, out);
                Ok(())
            })?;
            ev.capacity_rate = tot[0];
            ev.enthalpy = tot[1];
            ev.enthalpy_magnitude = tot[2];
        }
        self.boundary(x, time, tangent, ev)
    }

    /// [`Assembler::evaluate`] for constant k and ρc at `x` when `ev.residual`, `ev.flow`
    /// and `ev.magnitude` already hold the volume terms there (the caller updated them
    /// from the last evaluation without a pass over the matrices): adds the totals and
    /// the face terms (no tangent).
    pub fn evaluate_faces(
        &self,
        x: &[f64],
        time: f64,
        cap: &Capacity,
        ev: &mut Evaluation,
    ) -> Result<(), SolverError> {
        let lv = self
            .linear
            .as_ref()
            .expect("face-only evaluation needs constant k and ρc");
        lv.totals(x, cap, ev);
        self.boundary(x, time, false, ev)
    }

    /// The convection and radiation terms at `x`, added into `ev`; the face weights of
    /// the tangent too if `tangent`.
    fn boundary(
        &self,
        x: &[f64],
        time: f64,
        tangent: bool,
        ev: &mut Evaluation,
    ) -> Result<(), SolverError> {
        let model = self.model;
        if tangent {
            ev.face_weights.clear();
        }
        ev.face_slope = 0.0;
        ev.convection = 0.0;
        ev.radiation = 0.0;
        // σ, σ′ and the magnitude of each term
        let film = |c: usize| {
            let bc = &model.convection[c];
            let (h, ta) = ((bc.film)(time), bc.ambient);
            move |t: f64| (h * (t - ta), h, h * (t.abs() + ta.abs()))
        };
        let radiative = |r: usize| {
            let bc = &model.radiation[r];
            let (es, ts4) = (bc.emissivity * STEFAN_BOLTZMANN, bc.surroundings.powi(4));
            move |t: f64| {
                let t3 = t.powi(3);
                (es * (t * t3 - ts4), 4.0 * es * t3, es * (t * t3 + ts4))
            }
        };
        for c in 0..model.convection.len() {
            let (faces, measures) = (&self.convection_faces[c], &self.convection_measures[c]);
            let conv = film(c);
            let [qc, qr] = match self.paired[c] {
                Some(r) => {
                    let rad = radiative(r);
                    let sigma = move |t: f64| {
                        let ((a, da, ma), (b, db, mb)) = (conv(t), rad(t));
                        ([a, b], da + db, ma + mb)
                    };
                    self.faces(faces, measures, x, tangent, ev, &sigma)?
                }
                None => {
                    let sigma = move |t: f64| {
                        let (a, da, ma) = conv(t);
                        ([a, 0.0], da, ma)
                    };
                    self.faces(faces, measures, x, tangent, ev, &sigma)?
                }
            };
            ev.convection += qc;
            ev.radiation += qr;
        }
        for r in 0..model.radiation.len() {
            if self.paired.contains(&Some(r)) {
                continue;
            }
            let rad = radiative(r);
            let sigma = move |t: f64| {
                let (b, db, mb) = rad(t);
                ([0.0, b], db, mb)
            };
            let (faces, measures) = (&self.radiation_faces[r], &self.radiation_measures[r]);
            ev.radiation += self.faces(faces, measures, x, tangent, ev, &sigma)?[1];
        }
        Ok(())
    }

    /// Pair each convection entry with the radiation entry on the same face set (the
    /// default sets carry both), so that the two are integrated in one pass.
    pub fn pair_families(&mut self) {
        let model = self.model;
        self.paired = (model.convection.iter())
            .map(|c| model.radiation.iter().position(|r| r.set == c.set))
            .collect();
        // a radiation entry pairs with one convection entry at most
        for c in 0..self.paired.len() {
            if self.paired[..c].contains(&self.paired[c]) {
                self.paired[c] = None;
            }
        }
    }

    /// The face families in the order [`Assembler::boundary`] evaluates them (and
    /// [`Evaluation::face_weights`] lists them): the convection entries (with their
    /// paired radiation), then the unpaired radiation entries.
    fn families(&self) -> impl Iterator<Item = &ElementDofs> {
        let unpaired = (0..self.radiation_faces.len()).filter(|r| !self.paired.contains(&Some(*r)));
        self.convection_faces
            .iter()
            .chain(unpaired.map(|r| &self.radiation_faces[r]))
    }

    /// dΓ_q σ′(T_q) at every point of `faces` (as `measures`).
    fn weights<S: Fn(f64) -> ([f64; 2], f64, f64)>(
        &self,
        faces: &ElementDofs,
        measures: &[f64],
        x: &[f64],
        sigma: &S,
    ) -> Vec<f64> {
        let ft = &self.face_table;
        let np = ft.npoints();
        let mut out = measures.to_vec();
        for (f, w) in out.chunks_mut(np).enumerate() {
            let ids = faces.element(f);
            for (q, wq) in w.iter_mut().enumerate() {
                let t: f64 = ft.values(q).iter().zip(ids).map(|(n, &i)| n * x[i]).sum();
                *wq *= sigma(t).1;
            }
        }
        out
    }

    /// `out += B v` with B the faces' part of a tangent whose face weights are
    /// `weights` (from [`Evaluation::face_weights`]): B = Σ_faces Σ_q w_q N(q) N(q)ᵀ.
    /// Sequential over the faces, in their order (deterministic).
    pub fn face_tangent_mul(&self, weights: &[Vec<f64>], v: &[f64], out: &mut [f64]) {
        let ft = &self.face_table;
        let np = ft.npoints();
        for (faces, w) in self.families().zip(weights) {
            for f in 0..faces.count() {
                let ids = faces.element(f);
                for q in 0..np {
                    let n = ft.values(q);
                    let vq: f64 = n.iter().zip(ids).map(|(a, &i)| a * v[i]).sum();
                    let s = w[f * np + q] * vq;
                    for (a, &i) in n.iter().zip(ids) {
                        out[i] += s * a;
                    }
                }
            }
        }
    }

    /// The weighted measures of every point of `faces` (set `set`), for `faces` below.
    pub fn map_faces(&self, faces: &ElementDofs, set: &str) -> Result<Vec<f64>, SolverError> {
        let model = self.model;
        let ft = &self.face_table;
        let np = ft.npoints();
        let mut out = vec![0.0; faces.count() * np];
        let mut s = Scratch::default();
        for (f, w) in out.chunks_mut(np).enumerate() {
            s.gather(model, faces.element(f), &[]);
            map_face(ft, &s.nodes, model.geometry, &mut s.mapped).map_err(|jac| {
                SolverError::DegenerateFace {
                    set: set.to_string(),
                    face: f,
                    jac,
                }
            })?;
            w.copy_from_slice(&s.mapped.dmeasure[..np]);
        }
        Ok(out)
    }

    /// One boundary term over a face family (weighted measures `measures` from
    /// [`Assembler::map_faces`]) at temperature `x`, and with `tangent` its face weights
    /// ([`Evaluation::face_weights`]); returns the integrals of the two parts of σ.
    fn faces<S: Fn(f64) -> ([f64; 2], f64, f64) + Sync>(
        &self,
        faces: &ElementDofs,
        measures: &[f64],
        x: &[f64],
        tangent: bool,
        ev: &mut Evaluation,
        sigma: &S,
    ) -> Result<[f64; 2], SolverError> {
        let ft = &self.face_table;
        let np = ft.npoints();
        let free = self.free.as_deref();
        let tot = assemble_family(faces, tangent, ev, |s, f, out| {
            let ids = faces.element(f);
            s.te[0].clear();
            s.te[0].extend(ids.iter().map(|&i| x[i]));
            if let Some(ones) = free {
                s.te[1].clear();
                s.te[1].extend(ids.iter().map(|&i| ones[i]));
            }
            let fields = (&s.te[0][..], free.map(|_| &s.te[1][..]));
            face_terms(ft, &measures[f * np..(f + 1) * np], fields, out, sigma);
            Ok(())
        })?;
        ev.face_slope += tot[1];
        if tangent {
            let w = self.weights(faces, measures, x, sigma);
            ev.face_weights.push(w);
        }
        Ok([tot[0], tot[2]])
    }
}
