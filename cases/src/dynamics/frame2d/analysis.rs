//! The analyses of a `frame2d` case: Newmark transient on the full model and/or the
//! Guyan-reduced one, and modal analysis (undamped modes, damped modes on a small basis).
//!
//! Both transients run through one path, [`run_transient`], on a [`TransientBasis`]: the
//! system matrices it integrates (the free-DOF M, C, K, or their Guyan reductions
//! `Tᵀ M T`, …) and the maps between its coordinates and the free DOFs (identity, or
//! `f_m = Tᵀ f` for loads and `u = T u_m` for states). Outputs are always evaluated on
//! the free DOFs, so the two histories compare column by column.

use super::super::common::*;
use super::lab::{lab_reference, LabComparison};
use super::model::FrameModel;
use super::schema::*;
use crate::{CaseContext, CaseError};
use dynamics::dense::DenseSpd;
use dynamics::loads::GridPoint;
use dynamics::{
    damped_modes, undamped_modes, Guyan, Mat, Newmark, SecondOrderSystem, State, Vector,
};
use std::borrow::Cow;
use std::time::Instant;

/// One transient solution: the output history and the free-DOF displacements per step.
#[derive(Clone, Debug, Default)]
pub struct FrameSolution {
    pub history: History,
    pub displacements: Vec<Vector>,
    pub seconds: f64,
}

/// Results of a frame case.
#[derive(Clone, Debug, Default)]
pub struct FrameResults {
    pub full: Option<FrameSolution>,
    pub reduced: Option<FrameSolution>,
    /// Undamped frequencies (Hz) and mass-normalised shapes on the global DOFs.
    pub frequencies_hz: Vec<f64>,
    pub shapes: Vec<Vector>,
    /// (f_n Hz, ζ, f_d Hz) of the damped modes, and the basis they were computed on.
    pub damped: Vec<(f64, f64, f64)>,
    pub damped_basis: String,
    pub overdamped_roots: Vec<f64>,
    /// Max |u_full − u_reduced| / max |u_full| over all free DOFs and steps.
    pub guyan_rel_diff: Option<f64>,
    pub lab: Option<LabComparison>,
    pub modal_seconds: f64,
}

/// Run the transient (full and/or reduced) and modal analyses of a case.
pub fn analyse_frame(
    ctx: &CaseContext,
    case: &Frame2dCase,
    model: &FrameModel,
) -> Result<FrameResults, CaseError> {
    let mut res = FrameResults::default();
    let masters = match &case.transient {
        Some(t) => masters_of(ctx, model, t)?,
        None => Vec::new(),
    };
    let guyan = if masters.is_empty() {
        None
    } else {
        let g = Guyan::new(&model.k, &masters, &|i| free_label(model, i))
            .map_err(|e| dyn_err(ctx, "transient.masters", e))?;
        check_master_mass(ctx, model, &g)?;
        Some(g)
    };
    if let Some(t) = &case.transient {
        transients(ctx, t, model, guyan.as_ref(), &mut res)?;
    }
    match &case.modal {
        Some(modal) => modal_analysis(ctx, case, modal, model, guyan.as_ref(), &mut res)?,
        None if case.lab_reference.is_some() => {
            return Err(ctx.input_error(
                "lab_reference",
                "needs a [modal] table (the comparison is with mode 1)",
            ))
        }
        None => {}
    }
    Ok(res)
}

/// The label (`UY of node 3`) of free DOF `i`.
fn free_label(model: &FrameModel, i: usize) -> String {
    model.frame.dof_label(model.frame.dofmap().free[i])
}

/// Free-DOF indices of `transient.masters`, each existing, free and listed once.
fn masters_of(
    ctx: &CaseContext,
    model: &FrameModel,
    t: &FrameTransientSpec,
) -> Result<Vec<usize>, CaseError> {
    let mut out = Vec::new();
    for (i, m) in t.masters.iter().enumerate() {
        let key = format!("transient.masters[{i}]");
        let d = parse_dof(ctx, &format!("{key}.dof"), &m.dof)?;
        let f = model
            .frame
            .free_dof(m.node, d)
            .map_err(|e| dyn_err(ctx, &key, e))?;
        if out.contains(&f) {
            return Err(ctx.input_error(
                key,
                format!("{} of node {} is listed twice", d.name(), m.node),
            ));
        }
        out.push(f);
    }
    Ok(out)
}

/// The coordinates a transient integrates in and how they map to the free DOFs.
enum Coordinates<'a> {
    /// The free DOFs themselves.
    Free,
    /// Guyan master DOFs: loads `f_m = Tᵀ f`, states `u = T u_m`.
    Masters(&'a Guyan),
}

/// A system a transient integrates: `M, C, K` in some [`Coordinates`] and the factor of
/// `K` (for the static initial state).
struct TransientBasis<'a> {
    m: Cow<'a, Mat>,
    c: Cow<'a, Mat>,
    k: Cow<'a, Mat>,
    k_factor: Cow<'a, DenseSpd>,
    coordinates: Coordinates<'a>,
}

impl TransientBasis<'_> {
    /// A free-DOF load vector in these coordinates.
    fn restrict(&self, f: Vector) -> Vector {
        match self.coordinates {
            Coordinates::Free => f,
            Coordinates::Masters(g) => g.reduce_vec(&f),
        }
    }

    /// A state in these coordinates on the free DOFs.
    fn expand(&self, s: &State) -> State {
        match self.coordinates {
            Coordinates::Free => s.clone(),
            Coordinates::Masters(g) => State {
                u: g.expand(&s.u),
                v: g.expand(&s.v),
                a: g.expand(&s.a),
            },
        }
    }

    fn system(&self) -> SecondOrderSystem<'_> {
        SecondOrderSystem {
            mass: &self.m,
            damping: &self.c,
            stiffness: &self.k,
        }
    }
}

/// The full and/or reduced transients of `[transient]`, and their difference when both ran.
fn transients(
    ctx: &CaseContext,
    t: &FrameTransientSpec,
    model: &FrameModel,
    guyan: Option<&Guyan>,
    res: &mut FrameResults,
) -> Result<(), CaseError> {
    let nm = newmark_from(ctx, t.integrator, t.amplitude_decay, t.gamma, t.beta)?;
    let reduced = matches!(t.method, Method::Reduced | Method::Both);
    if reduced && guyan.is_none() {
        return Err(ctx.input_error("transient.masters", "method \"reduced\"/\"both\" needs master DOFs, e.g. masters = [{ node = 3, dof = \"UY\" }]"));
    }
    // the quasi-static response K⁻¹ f of the outputs always uses the full stiffness
    let k_full = model
        .frame
        .factor_stiffness(&model.k)
        .map_err(|e| dyn_err(ctx, "constraints", e))?;
    if matches!(t.method, Method::Full | Method::Both) {
        let start = Instant::now();
        let basis = TransientBasis {
            m: Cow::Borrowed(&model.m),
            c: Cow::Borrowed(&model.c),
            k: Cow::Borrowed(&model.k),
            k_factor: Cow::Borrowed(&k_full),
            coordinates: Coordinates::Free,
        };
        res.full = Some(run_transient(ctx, &nm, t, model, &basis, &k_full, start)?);
    }
    if let (true, Some(g)) = (reduced, guyan) {
        let start = Instant::now();
        let basis = reduced_basis(ctx, model, g)?;
        res.reduced = Some(run_transient(ctx, &nm, t, model, &basis, &k_full, start)?);
    }
    if let (Some(f), Some(r)) = (&res.full, &res.reduced) {
        res.guyan_rel_diff = Some(relative_difference(&f.displacements, &r.displacements));
    }
    Ok(())
}

/// Every master must carry mass: `Tᵀ M T` positive definite (a master without it, e.g. a
/// ROTZ master at a point mass of `rotary_inertia = 0` on massless beams, leaves the
/// reduced modal problem singular). An error names `transient.masters` and the DOF.
fn check_master_mass(ctx: &CaseContext, model: &FrameModel, g: &Guyan) -> Result<(), CaseError> {
    DenseSpd::new(&g.reduce(&model.m))
        .map(|_| ())
        .map_err(|row| {
            ctx.input_error(
                "transient.masters",
                format!(
                    "master {} has no mass in the reduced model (Tᵀ M T is not positive definite \
                 there): give that DOF mass (a point mass's `mass` or `rotary_inertia`, a beam \
                 `density`) or drop it from the masters",
                    free_label(model, g.masters()[row])
                ),
            )
        })
}

/// The Guyan-reduced system `Tᵀ M T, Tᵀ C T, Tᵀ K T` on the masters.
fn reduced_basis<'a>(
    ctx: &CaseContext,
    model: &FrameModel,
    g: &'a Guyan,
) -> Result<TransientBasis<'a>, CaseError> {
    let (kr, mr, cr) = (g.reduce(&model.k), g.reduce(&model.m), g.reduce(&model.c));
    let k_factor = DenseSpd::new(&kr).map_err(|row| {
        ctx.input_error(
            "transient.masters",
            format!(
                "the reduced stiffness is singular at master {}",
                free_label(model, g.masters()[row])
            ),
        )
    })?;
    Ok(TransientBasis {
        m: Cow::Owned(mr),
        c: Cow::Owned(cr),
        k: Cow::Owned(kr),
        k_factor: Cow::Owned(k_factor),
        coordinates: Coordinates::Masters(g),
    })
}

/// Integrate one transient on `basis` from the `transient.initial` state and record the
/// outputs (on the free DOFs) at every grid point; `k_full` gives the quasi-static
/// response `K⁻¹ f` for outputs that ask for it; `start` times the run.
fn run_transient(
    ctx: &CaseContext,
    nm: &Newmark,
    t: &FrameTransientSpec,
    model: &FrameModel,
    basis: &TransientBasis<'_>,
    k_full: &DenseSpd,
    start: Instant,
) -> Result<FrameSolution, CaseError> {
    let hist = model
        .history
        .as_ref()
        .expect("checked in build_frame_model");
    let grid = hist.grid();
    let dm = model.frame.dofmap();
    let load = |p: GridPoint| basis.restrict(dm.restrict_vec(&model.load_global(p)));
    let sys = basis.system();
    let f0 = load(grid[0]);
    let u0 = match t.initial {
        InitialKind::Static => basis.k_factor.solve(&f0),
        InitialKind::Rest => Vector::zeros(f0.len()),
    };
    let v0 = Vector::zeros(f0.len());
    let a0 = sys
        .initial_acceleration(&u0, &v0, &f0)
        .map_err(|e| dyn_err(ctx, "transient.initial", e))?;
    let mut names = vec!["time".to_string()];
    names.extend(model.output_names());
    let mut sol = FrameSolution {
        history: History {
            names,
            rows: Vec::new(),
        },
        ..Default::default()
    };
    let qs = model.needs_quasi_static();
    nm.integrate(
        sys,
        &grid,
        State {
            u: u0,
            v: v0,
            a: a0,
        },
        &mut |p, f| f.copy_from(&load(p)),
        &mut |_, p, s| {
            let free = basis.expand(s);
            let fg = model.load_global(p);
            let uqs = qs.then(|| k_full.solve(&dm.restrict_vec(&fg)));
            let mut row = vec![p.time];
            row.extend(model.eval_outputs(&free, &fg, uqs.as_ref()));
            sol.history.rows.push(row);
            sol.displacements.push(free.u);
        },
    )
    .map_err(|e| CaseError::Analysis {
        file: ctx.file.clone(),
        reason: e.to_string(),
    })?;
    sol.seconds = start.elapsed().as_secs_f64();
    Ok(sol)
}

/// `max_k |a_k − b_k|_∞ / max_k |a_k|_∞` (the absolute difference if `a` is all zero).
fn relative_difference(a: &[Vector], b: &[Vector]) -> f64 {
    let scale = a.iter().map(|u| u.amax()).fold(0.0, f64::max);
    let d = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).amax())
        .fold(0.0, f64::max);
    if scale > 0.0 {
        d / scale
    } else {
        d
    }
}

/// `[modal]`: undamped modes of `K φ = ω² M φ`, damped modes on a small basis, and the
/// `[lab_reference]` comparison of mode 1.
fn modal_analysis(
    ctx: &CaseContext,
    case: &Frame2dCase,
    modal: &ModalSpec,
    model: &FrameModel,
    guyan: Option<&Guyan>,
    res: &mut FrameResults,
) -> Result<(), CaseError> {
    crate::parse::check_count(ctx, "modal.modes", modal.modes, 1, 1000, "")?;
    let start = Instant::now();
    let modes = undamped_modes(&model.k, &model.m, modal.modes, &|i| free_label(model, i))
        .map_err(|e| dyn_err(ctx, "elements", e))?;
    res.frequencies_hz = modes.frequencies_hz();
    res.shapes = (0..modes.omega.len())
        .map(|j| {
            model
                .frame
                .dofmap()
                .expand_vec(&modes.shapes.column(j).into_owned())
        })
        .collect();
    if let Some((mr, cr, kr, name)) = damped_basis(ctx, model, guyan)? {
        let d = damped_modes(&mr, &cr, &kr).map_err(|e| CaseError::Analysis {
            file: ctx.file.clone(),
            reason: e.to_string(),
        })?;
        let tau = std::f64::consts::TAU;
        res.damped = d
            .modes
            .iter()
            .map(|m| (m.omega_n / tau, m.zeta, m.omega_d / tau))
            .collect();
        res.overdamped_roots = d.real_roots;
        res.damped_basis = name;
    }
    res.modal_seconds = start.elapsed().as_secs_f64();
    if let Some(lab) = &case.lab_reference {
        let f1 = res.frequencies_hz.first().copied();
        res.lab = Some(lab_reference(ctx, lab, model, f1)?);
    }
    Ok(())
}

/// The small `(M, C, K)` the damped modes are computed on, with its description: the
/// Guyan reduction to the masters if there are any; else the full model if every DOF has
/// mass; else the massless DOFs condensed; `None` if more than 400 DOFs would remain.
fn damped_basis(
    ctx: &CaseContext,
    model: &FrameModel,
    guyan: Option<&Guyan>,
) -> Result<Option<(Mat, Mat, Mat, String)>, CaseError> {
    let reduce = |g: &Guyan, name: &str| {
        (
            g.reduce(&model.m),
            g.reduce(&model.c),
            g.reduce(&model.k),
            name.to_string(),
        )
    };
    if let Some(g) = guyan {
        return Ok(Some(reduce(g, "Guyan-reduced to the master DOFs")));
    }
    let massless = dynamics::modal::massless_dofs(&model.m);
    let keep: Vec<usize> = (0..model.m.nrows())
        .filter(|i| !massless.contains(i))
        .collect();
    if keep.len() > 400 {
        Ok(None)
    } else if massless.is_empty() {
        Ok(Some((
            model.m.clone(),
            model.c.clone(),
            model.k.clone(),
            "full model".to_string(),
        )))
    } else {
        let g = Guyan::new(&model.k, &keep, &|i| free_label(model, i))
            .map_err(|e| dyn_err(ctx, "elements", e))?;
        Ok(Some(reduce(&g, "massless DOFs condensed")))
    }
}
