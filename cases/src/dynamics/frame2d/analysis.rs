//! The analyses of a `frame2d` case: Newmark transient on the full model and/or the
//! Guyan-reduced one, and modal analysis (undamped modes, damped modes on a small basis).

use super::super::common::*;
use super::lab::lab_reference;
use super::model::FrameModel;
use super::schema::*;
use crate::{CaseContext, CaseError};
use serde_json::Value;
use solver::dynamics::{damped_modes, undamped_modes, Guyan, SecondOrderSystem, State, Vector};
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
    pub lab: Option<Value>,
    pub modal_seconds: f64,
}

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

/// Run the transient (full and/or reduced) and modal analyses of a case.
pub fn analyse_frame(
    ctx: &CaseContext,
    case: &Frame2dCase,
    model: &FrameModel,
) -> Result<FrameResults, CaseError> {
    let mut res = FrameResults::default();
    let label = |i: usize| model.frame.dof_label(model.frame.dofmap().free[i]);
    let masters = match &case.transient {
        Some(t) => masters_of(ctx, model, t)?,
        None => Vec::new(),
    };
    let guyan = if masters.is_empty() {
        None
    } else {
        Some(
            Guyan::new(&model.k, &masters, &label)
                .map_err(|e| dyn_err(ctx, "transient.masters", e))?,
        )
    };

    if let Some(t) = &case.transient {
        let nm = newmark_from(ctx, t.integrator, t.amplitude_decay, t.gamma, t.beta)?;
        if matches!(t.method, Method::Reduced | Method::Both) && guyan.is_none() {
            return Err(ctx.input_error("transient.masters", "method \"reduced\"/\"both\" needs master DOFs, e.g. masters = [{ node = 3, dof = \"UY\" }]"));
        }
        let hist = model
            .history
            .as_ref()
            .expect("checked in build_frame_model");
        let grid = hist.grid();
        let kfac = model
            .frame
            .factor_stiffness(&model.k)
            .map_err(|e| dyn_err(ctx, "constraints", e))?;
        let dm = model.frame.dofmap();
        let qs = model.needs_quasi_static();
        let mut names = vec!["time".to_string()];
        names.extend(model.output_names());

        // full
        if matches!(t.method, Method::Full | Method::Both) {
            let start = Instant::now();
            let sys = SecondOrderSystem {
                mass: &model.m,
                damping: &model.c,
                stiffness: &model.k,
            };
            let f0 = dm.restrict_vec(&model.load_global(grid[0]));
            let u0 = match t.initial {
                InitialKind::Static => kfac.solve(&f0),
                InitialKind::Rest => Vector::zeros(f0.len()),
            };
            let v0 = Vector::zeros(f0.len());
            let a0 = sys
                .initial_acceleration(&u0, &v0, &f0)
                .map_err(|e| dyn_err(ctx, "transient.initial", e))?;
            let mut sol = FrameSolution {
                history: History {
                    names: names.clone(),
                    rows: Vec::new(),
                },
                ..Default::default()
            };
            nm.integrate(
                sys,
                &grid,
                State {
                    u: u0,
                    v: v0,
                    a: a0,
                },
                &mut |p, f| f.copy_from(&dm.restrict_vec(&model.load_global(p))),
                &mut |_, p, s| {
                    let fg = model.load_global(p);
                    let uqs = qs.then(|| kfac.solve(&dm.restrict_vec(&fg)));
                    let mut row = vec![p.time];
                    row.extend(model.eval_outputs(s, &fg, uqs.as_ref()));
                    sol.history.rows.push(row);
                    sol.displacements.push(s.u.clone());
                },
            )
            .map_err(|e| CaseError::Analysis {
                file: ctx.file.clone(),
                reason: e.to_string(),
            })?;
            sol.seconds = start.elapsed().as_secs_f64();
            res.full = Some(sol);
        }

        // reduced
        if let (true, Some(g)) = (matches!(t.method, Method::Reduced | Method::Both), &guyan) {
            let start = Instant::now();
            let (kr, mr, cr) = (g.reduce(&model.k), g.reduce(&model.m), g.reduce(&model.c));
            let sys = SecondOrderSystem {
                mass: &mr,
                damping: &cr,
                stiffness: &kr,
            };
            let krfac = solver::dynamics::dense::DenseSpd::new(&kr).map_err(|row| {
                ctx.input_error(
                    "transient.masters",
                    format!(
                        "the reduced stiffness is singular at master {}",
                        label(masters[row])
                    ),
                )
            })?;
            let f0 = g.reduce_vec(&dm.restrict_vec(&model.load_global(grid[0])));
            let u0 = match t.initial {
                InitialKind::Static => krfac.solve(&f0),
                InitialKind::Rest => Vector::zeros(f0.len()),
            };
            let v0 = Vector::zeros(f0.len());
            let a0 = sys
                .initial_acceleration(&u0, &v0, &f0)
                .map_err(|e| dyn_err(ctx, "transient.initial", e))?;
            let mut sol = FrameSolution {
                history: History {
                    names: names.clone(),
                    rows: Vec::new(),
                },
                ..Default::default()
            };
            nm.integrate(
                sys,
                &grid,
                State {
                    u: u0,
                    v: v0,
                    a: a0,
                },
                &mut |p, f| f.copy_from(&g.reduce_vec(&dm.restrict_vec(&model.load_global(p)))),
                &mut |_, p, s| {
                    let full = State {
                        u: g.expand(&s.u),
                        v: g.expand(&s.v),
                        a: g.expand(&s.a),
                    };
                    let fg = model.load_global(p);
                    let uqs = qs.then(|| kfac.solve(&dm.restrict_vec(&fg)));
                    let mut row = vec![p.time];
                    row.extend(model.eval_outputs(&full, &fg, uqs.as_ref()));
                    sol.history.rows.push(row);
                    sol.displacements.push(full.u);
                },
            )
            .map_err(|e| CaseError::Analysis {
                file: ctx.file.clone(),
                reason: e.to_string(),
            })?;
            sol.seconds = start.elapsed().as_secs_f64();
            res.reduced = Some(sol);
        }
        if let (Some(f), Some(r)) = (&res.full, &res.reduced) {
            let scale = f.displacements.iter().map(|u| u.amax()).fold(0.0, f64::max);
            let d = f
                .displacements
                .iter()
                .zip(&r.displacements)
                .map(|(a, b)| (a - b).amax())
                .fold(0.0, f64::max);
            res.guyan_rel_diff = Some(if scale > 0.0 { d / scale } else { d });
        }
    }

    if let Some(modal) = &case.modal {
        if modal.modes == 0 || modal.modes > 1000 {
            return Err(ctx.input_error(
                "modal.modes",
                format!("{} is outside the allowed range [1, 1000]", modal.modes),
            ));
        }
        let start = Instant::now();
        let modes = undamped_modes(&model.k, &model.m, modal.modes, &label)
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
        // damped modes on a small basis
        let basis = match &guyan {
            Some(g) => Some((
                g.reduce(&model.m),
                g.reduce(&model.c),
                g.reduce(&model.k),
                "Guyan-reduced to the master DOFs".to_string(),
            )),
            None => {
                let massless = solver::dynamics::modal::massless_dofs(&model.m);
                let keep: Vec<usize> = (0..model.m.nrows())
                    .filter(|i| !massless.contains(i))
                    .collect();
                if keep.len() > 400 {
                    None
                } else if massless.is_empty() {
                    Some((
                        model.m.clone(),
                        model.c.clone(),
                        model.k.clone(),
                        "full model".to_string(),
                    ))
                } else {
                    let g = Guyan::new(&model.k, &keep, &label)
                        .map_err(|e| dyn_err(ctx, "elements", e))?;
                    Some((
                        g.reduce(&model.m),
                        g.reduce(&model.c),
                        g.reduce(&model.k),
                        "massless DOFs condensed".to_string(),
                    ))
                }
            }
        };
        if let Some((mr, cr, kr, name)) = basis {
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
            res.lab = Some(lab_reference(
                ctx,
                lab,
                model,
                res.frequencies_hz.first().copied(),
            )?);
        }
    } else if case.lab_reference.is_some() {
        return Err(ctx.input_error(
            "lab_reference",
            "needs a [modal] table (the comparison is with mode 1)",
        ));
    }
    Ok(res)
}
