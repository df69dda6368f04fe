//! The analyses of a bounce–pitch case: the Newmark transient with the support forces
//! (dynamic and quasi-static), the undamped and damped modes, and the static response at
//! the end of each load step.

use super::super::common::*;
use super::model::{BpModel, CH_ROAD};
use super::schema::*;
use crate::{CaseContext, CaseError};
use dynamics::dense::DenseSpd;
use dynamics::{damped_modes, undamped_modes, Newmark, SecondOrderSystem, State, Vector};
use std::time::Instant;

/// Results of a bounce–pitch case.
#[derive(Clone, Debug)]
pub struct BpResults {
    pub history: History,
    /// Undamped (Hz) and shapes (y, θ) per mode.
    pub frequencies_hz: Vec<f64>,
    pub shapes: Vec<[f64; 2]>,
    /// (f_n Hz, ζ, f_d Hz).
    pub damped: Vec<(f64, f64, f64)>,
    pub overdamped_roots: Vec<f64>,
    /// Static (y, θ) for the inputs at the end of each load step: K⁻¹ f.
    pub static_at_step_ends: Vec<(f64, f64, f64)>,
    pub seconds: f64,
}

/// Integrate and analyse a bounce–pitch case.
pub fn analyse_bp(
    ctx: &CaseContext,
    case: &BouncePitchCase,
    model: &BpModel,
) -> Result<BpResults, CaseError> {
    let start = Instant::now();
    let t = case.transient.clone().unwrap_or_default();
    let nm = newmark_from(ctx, t.integrator, t.amplitude_decay, t.gamma, t.beta)?;
    let (m, c, k) = model.body.matrices();
    let kf = DenseSpd::new(&k)
        .map_err(|_| ctx.input_error("supports", "the support stiffness matrix is singular"))?;
    let sys = SecondOrderSystem {
        mass: &m,
        damping: &c,
        stiffness: &k,
    };
    let history = transient(ctx, &nm, t.initial, model, sys, &kf)?;
    let modes = undamped_modes(&k, &m, 2, &|i| ["y", "theta"][i].to_string())
        .map_err(|e| dyn_err(ctx, "body", e))?;
    let d = damped_modes(&m, &c, &k).map_err(|e| CaseError::Analysis {
        file: ctx.file.clone(),
        reason: e.to_string(),
    })?;
    let tau = std::f64::consts::TAU;
    Ok(BpResults {
        history,
        frequencies_hz: modes.frequencies_hz(),
        shapes: (0..modes.omega.len())
            .map(|j| [modes.shapes[(0, j)], modes.shapes[(1, j)]])
            .collect(),
        damped: d
            .modes
            .iter()
            .map(|x| (x.omega_n / tau, x.zeta, x.omega_d / tau))
            .collect(),
        overdamped_roots: d.real_roots,
        static_at_step_ends: static_at_step_ends(model, &kf),
        seconds: start.elapsed().as_secs_f64(),
    })
}

/// The history columns: time, y, θ, per support its force with and without suspension
/// dynamics, then the three inputs.
fn column_names(model: &BpModel) -> Vec<String> {
    let mut names = vec!["time".to_string(), "y".to_string(), "theta".to_string()];
    for n in &model.names {
        names.push(format!("{n}_force"));
        names.push(format!("{n}_force_rigid"));
    }
    names.extend(["pitch_moment", "vertical_force", "road_height"].map(String::from));
    names
}

/// Newmark from the `initial` state over the load-step grid, recording a history row per
/// grid point; `kf` factors K for the static start and the quasi-static ("rigid")
/// support forces `K⁻¹ f`.
fn transient(
    ctx: &CaseContext,
    nm: &Newmark,
    initial: InitialKind,
    model: &BpModel,
    sys: SecondOrderSystem<'_>,
    kf: &DenseSpd,
) -> Result<History, CaseError> {
    let grid = model.history.grid();
    let f0 = model.load(&model.inputs(grid[0]));
    let u0 = match initial {
        InitialKind::Static => kf.solve(&f0),
        InitialKind::Rest => Vector::zeros(2),
    };
    let a0 = sys
        .initial_acceleration(&u0, &Vector::zeros(2), &f0)
        .map_err(|e| dyn_err(ctx, "transient.initial", e))?;
    let mut history = History {
        names: column_names(model),
        rows: Vec::new(),
    };
    let zero = Vector::zeros(2);
    let start = State {
        u: u0,
        v: Vector::zeros(2),
        a: a0,
    };
    nm.integrate(
        sys,
        &grid,
        start,
        &mut |p, f| f.copy_from(&model.load(&model.inputs(p))),
        &mut |_, p, s| {
            let inp = model.inputs(p);
            let qs = kf.solve(&model.load(&inp));
            let mut row = vec![p.time, s.u[0], s.u[1]];
            for i in 0..model.body.supports.len() {
                row.push(model.body.support_force(i, &s.u, &s.v, inp[CH_ROAD]));
                row.push(model.body.support_force(i, &qs, &zero, inp[CH_ROAD]));
            }
            row.extend(inp);
            history.rows.push(row);
        },
    )
    .map_err(|e| CaseError::Analysis {
        file: ctx.file.clone(),
        reason: e.to_string(),
    })?;
    Ok(history)
}

/// (t_end, y, θ) of the static response `K⁻¹ f` to the inputs at each load step's end.
fn static_at_step_ends(model: &BpModel, kf: &DenseSpd) -> Vec<(f64, f64, f64)> {
    model
        .history
        .steps()
        .iter()
        .map(|s| {
            let mut v = [0.0; 3];
            model.history.values(s.end_time, &mut v);
            let q = kf.solve(&model.load(&v));
            (s.end_time, q[0], q[1])
        })
        .collect()
}
