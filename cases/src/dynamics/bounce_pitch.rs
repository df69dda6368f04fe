//! `model = "bounce_pitch"`: the 2-DOF bounce–pitch ODEs of the seed (eqs. 6.1–6.11) and
//! of the Simulink half-car demo — a rigid body on front/rear spring–damper supports,
//! driven by a pitch moment M_z(t), a vertical force F_y(t) and a road height z(t) —
//! integrated by Newmark on the load-step time grid, with modal analysis (undamped
//! frequencies and shapes; ζ from the quadratic eigenproblem) and the support forces.
//!
//! Model and sign conventions: [`solver::dynamics::rigid`]. The schema is
//! [`BouncePitchCase`].

use super::common::*;
use super::vehicle::{BrakingResult, BrakingSpec};
use crate::parse::{check_range, parse_case};
use crate::{CaseContext, CaseError, CaseOutcome};
use serde::Deserialize;
use serde_json::{json, Value};
use solver::dynamics::dense::DenseSpd;
use solver::dynamics::{
    damped_modes, undamped_modes, LoadHistory, LoadStep, Mat, RigidBody, SecondOrderSystem, State,
    Support, Vector,
};
use std::time::Instant;

/// A `bounce_pitch` case file.
///
/// | key | unit | default | range | meaning |
/// |---|---|---|---|---|
/// | `name`, `model`, `description` | – | required, `"bounce_pitch"`, none | | |
/// | `gravity` | m/s² | 0 (off) | [0, 100] | weight −m g on the body; with `initial = "static"` the run starts from the static sag m g/Σk |
/// | `body` | table | required | see [`BodySpec`] | |
/// | `supports` | array of tables | required (≥ 2 at different x) | see [`SupportSpec`] | |
/// | `braking` | table | none | see [`BrakingSpec`] | derives `"pitch_moment"` |
/// | `curb` | table | none | `height` (m, [−1, 1]) | derives `"curb_force"` = Σ count·k·height |
/// | `load_steps` | array of tables | required | see [`BpLoadStepSpec`] | |
/// | `transient` | table | defaults | see [`BpTransientSpec`] | |
///
/// `history.csv` columns: `time`, `y` (m, CG vertical, up +), `theta` (rad, + = support at
/// x > 0 rises), for each support `<name>_force` (N, upward force of the suspension on the
/// body = tyre normal reaction with suspension, when gravity is on) and
/// `<name>_force_rigid` (the same for the quasi-static response K⁻¹f: the reaction
/// without suspension dynamics), then the inputs `pitch_moment`, `vertical_force`,
/// `road_height`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BouncePitchCase {
    pub name: String,
    pub model: String,
    pub description: Option<String>,
    #[serde(default)]
    pub gravity: f64,
    pub body: BodySpec,
    pub supports: Vec<SupportSpec>,
    pub braking: Option<BrakingSpec>,
    pub curb: Option<CurbSpec>,
    pub load_steps: Vec<BpLoadStepSpec>,
    pub transient: Option<BpTransientSpec>,
}

/// `[body]`: `mass` (kg, (0, 1e6]) and pitch `inertia` about the CG (kg m², (0, 1e7]).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    pub mass: f64,
    pub inertia: f64,
}

/// `[[supports]]`
///
/// | key | unit | default | range |
/// |---|---|---|---|
/// | `name` | – | required | unique, used in column names (e.g. `"front"`) |
/// | `x` | m | required | signed distance from the CG: front −L_f, rear +L_r |
/// | `stiffness` | N/m | required | (0, 1e9] per unit |
/// | `damping` | N s/m | 0 | [0, 1e8] per unit |
/// | `count` | – | 1 | 1–16: identical units side by side (wheels per axle: the half-car's 2·k, 2·c) |
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SupportSpec {
    pub name: String,
    pub x: f64,
    pub stiffness: f64,
    #[serde(default)]
    pub damping: f64,
    #[serde(default = "one_count")]
    pub count: u32,
}

fn one_count() -> u32 {
    1
}

/// `[[load_steps]]`: `end_time` (s, increasing), `time_step` (s, (0, step length]),
/// `application` (`"stepped"` default / `"ramped"`), and the inputs it sets — each a number
/// or a derived name; inputs not given keep their previous value (0 before step 1):
/// `pitch_moment` (N m, or `"pitch_moment"`), `vertical_force` (N, or `"curb_force"`),
/// `road_height` (m, under every support, acting through the springs).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BpLoadStepSpec {
    pub end_time: f64,
    pub time_step: f64,
    #[serde(default)]
    pub application: ApplicationSpec,
    pub pitch_moment: Option<LoadValue>,
    pub vertical_force: Option<LoadValue>,
    pub road_height: Option<LoadValue>,
}

/// `[transient]`: `integrator` (`"average_acceleration"` default, `"ansys_default"`,
/// `"custom"`), `amplitude_decay` (δ, default 0.005), `gamma`, `beta` (custom),
/// `initial` (`"static"` default / `"rest"`) — as in `frame2d`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BpTransientSpec {
    #[serde(default)]
    pub integrator: IntegratorKind,
    pub amplitude_decay: Option<f64>,
    pub gamma: Option<f64>,
    pub beta: Option<f64>,
    #[serde(default)]
    pub initial: InitialKind,
}

const CH_MZ: usize = 0;
const CH_FY: usize = 1;
const CH_ROAD: usize = 2;

/// A validated bounce–pitch case.
pub struct BpModel {
    pub body: RigidBody,
    pub names: Vec<String>,
    pub gravity: f64,
    pub history: LoadHistory,
    pub braking: Option<BrakingResult>,
    pub derived: Derived,
}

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

pub fn parse_bounce_pitch(ctx: &CaseContext, text: &str) -> Result<BouncePitchCase, CaseError> {
    let case: BouncePitchCase = parse_case(ctx, text)?;
    check_model(ctx, &case.model, "bounce_pitch")?;
    Ok(case)
}

pub fn build_bp_model(ctx: &CaseContext, case: &BouncePitchCase) -> Result<BpModel, CaseError> {
    check_range(ctx, "gravity", case.gravity, 0.0, 100.0, "m/s²")?;
    check_pos_max(ctx, "body.mass", case.body.mass, 1e6, "kg")?;
    check_pos_max(ctx, "body.inertia", case.body.inertia, 1e7, "kg m²")?;
    if case.supports.len() < 2 {
        return Err(ctx.input_error(
            "supports",
            "at least two supports (front and rear) are needed",
        ));
    }
    let mut supports = Vec::new();
    let mut names: Vec<String> = Vec::new();
    for (i, s) in case.supports.iter().enumerate() {
        let key = format!("supports[{i}]");
        if s.name.is_empty() || s.name.contains(',') || s.name.contains('"') {
            return Err(ctx.input_error(
                format!("{key}.name"),
                "must be non-empty, without commas or quotes",
            ));
        }
        if names.contains(&s.name) {
            return Err(ctx.input_error(
                format!("{key}.name"),
                format!("\"{}\" is used twice", s.name),
            ));
        }
        names.push(s.name.clone());
        check_range(ctx, &format!("{key}.x"), s.x, -100.0, 100.0, "m")?;
        check_pos_max(ctx, &format!("{key}.stiffness"), s.stiffness, 1e9, "N/m")?;
        check_range(ctx, &format!("{key}.damping"), s.damping, 0.0, 1e8, "N s/m")?;
        if !(1..=16).contains(&s.count) {
            return Err(ctx.input_error(
                format!("{key}.count"),
                format!("{} is outside the allowed range [1, 16]", s.count),
            ));
        }
        supports.push(Support {
            x: s.x,
            stiffness: s.stiffness,
            damping: s.damping,
            count: s.count as f64,
        });
    }
    let body = RigidBody::new(case.body.mass, case.body.inertia, supports)
        .map_err(|e| dyn_err(ctx, "supports", e))?;
    let mut derived = Derived::default();
    let braking = match &case.braking {
        Some(b) => {
            let r = b.evaluate(ctx)?;
            derived.values.push(("pitch_moment".into(), r.pitch_moment));
            Some(r)
        }
        None => None,
    };
    if let Some(c) = &case.curb {
        check_range(ctx, "curb.height", c.height, -1.0, 1.0, "m")?;
        if c.elements.is_some() {
            return Err(ctx.input_error(
                "curb.elements",
                "not used by bounce_pitch (the curb force uses every support)",
            ));
        }
        let ksum: f64 = body.supports.iter().map(|s| s.count * s.stiffness).sum();
        derived.values.push(("curb_force".into(), ksum * c.height));
    }
    if case.load_steps.is_empty() {
        return Err(ctx.input_error(
            "load_steps",
            "at least one [[load_steps]] (end time and time step) is needed",
        ));
    }
    let mut steps = Vec::new();
    for (i, ls) in case.load_steps.iter().enumerate() {
        let mut values = Vec::new();
        for (ch, key, v) in [
            (CH_MZ, "pitch_moment", &ls.pitch_moment),
            (CH_FY, "vertical_force", &ls.vertical_force),
            (CH_ROAD, "road_height", &ls.road_height),
        ] {
            if let Some(v) = v {
                values.push((
                    ch,
                    derived.resolve(ctx, &format!("load_steps[{i}].{key}"), v)?,
                ));
            }
        }
        steps.push(LoadStep {
            end_time: ls.end_time,
            time_step: ls.time_step,
            application: ls.application.into(),
            values,
        });
    }
    let history = LoadHistory::new(3, steps).map_err(|e| match e {
        solver::dynamics::DynError::BadLoadStep { step, reason } => {
            ctx.input_error(format!("load_steps[{}]", step.saturating_sub(1)), reason)
        }
        other => dyn_err(ctx, "load_steps", other),
    })?;
    check_grid_len(ctx, history.grid().len())?;
    Ok(BpModel {
        body,
        names,
        gravity: case.gravity,
        history,
        braking,
        derived,
    })
}

impl BpModel {
    fn inputs(&self, p: solver::dynamics::loads::GridPoint) -> [f64; 3] {
        let mut v = [0.0; 3];
        self.history.values_at(p, &mut v);
        v
    }
    fn load(&self, inp: &[f64; 3]) -> Vector {
        let road = vec![inp[CH_ROAD]; self.body.supports.len()];
        self.body.load(inp[CH_FY], inp[CH_MZ], &road, self.gravity)
    }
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
    let grid = model.history.grid();
    let f0 = model.load(&model.inputs(grid[0]));
    let u0 = match t.initial {
        InitialKind::Static => kf.solve(&f0),
        InitialKind::Rest => Vector::zeros(2),
    };
    let sys = SecondOrderSystem {
        mass: &m,
        damping: &c,
        stiffness: &k,
    };
    let a0 = sys
        .initial_acceleration(&u0, &Vector::zeros(2), &f0)
        .map_err(|e| dyn_err(ctx, "transient.initial", e))?;
    let mut names = vec!["time".to_string(), "y".to_string(), "theta".to_string()];
    for n in &model.names {
        names.push(format!("{n}_force"));
        names.push(format!("{n}_force_rigid"));
    }
    names.extend(["pitch_moment", "vertical_force", "road_height"].map(String::from));
    let mut history = History {
        names,
        rows: Vec::new(),
    };
    let zero = Vector::zeros(2);
    nm.integrate(
        sys,
        &grid,
        State {
            u: u0,
            v: Vector::zeros(2),
            a: a0,
        },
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
    let modes = undamped_modes(&k, &m, 2, &|i| ["y", "theta"][i].to_string())
        .map_err(|e| dyn_err(ctx, "body", e))?;
    let d = damped_modes(&m, &c, &k).map_err(|e| CaseError::Analysis {
        file: ctx.file.clone(),
        reason: e.to_string(),
    })?;
    let tau = std::f64::consts::TAU;
    let mut ends = Vec::new();
    for s in model.history.steps() {
        let mut v = [0.0; 3];
        model.history.values(s.end_time, &mut v);
        let q = kf.solve(&model.load(&v));
        ends.push((s.end_time, q[0], q[1]));
    }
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
        static_at_step_ends: ends,
        seconds: start.elapsed().as_secs_f64(),
    })
}

/// The 2 × 2 `(M, C, K)` of a case (for cross-checks).
pub fn bp_matrices(model: &BpModel) -> (Mat, Mat, Mat) {
    model.body.matrices()
}

/// Run a `bounce_pitch` case: writes `history.csv` and `summary.json`.
pub fn run_bounce_pitch(ctx: &CaseContext, text: &str) -> Result<CaseOutcome, CaseError> {
    let case = parse_bounce_pitch(ctx, text)?;
    let model = build_bp_model(ctx, &case)?;
    let res = analyse_bp(ctx, &case, &model)?;
    let staged =
        output::StagedDir::new(&ctx.out_dir).map_err(|e| output_err(ctx, &ctx.out_dir, e))?;
    let dir = staged.path().to_path_buf();
    let oe = |e| output_err(ctx, &ctx.out_dir, e);
    output::write_csv(
        &dir.join("history.csv"),
        &res.history.names,
        &res.history.rows,
    )
    .map_err(oe)?;
    let t = case.transient.clone().unwrap_or_default();
    let nm = newmark_from(ctx, t.integrator, t.amplitude_decay, t.gamma, t.beta)?;
    let step_ends: Vec<f64> = model.history.steps().iter().map(|s| s.end_time).collect();
    let mut summary = serde_json::Map::new();
    summary.insert("case".into(), json!(case.name));
    summary.insert("model".into(), json!("bounce_pitch"));
    if let Some(d) = &case.description {
        summary.insert("description".into(), json!(d));
    }
    crate::dynamics::common::insert_derived_inputs(
        &mut summary,
        model.braking.as_ref(),
        &model.derived,
    );
    summary.insert(
        "transient".into(),
        json!({
            "newmark": {"gamma": nm.gamma, "beta": nm.beta},
            "initial": format!("{:?}", t.initial).to_lowercase(),
            "statistics": res.history.statistics(&step_ends),
            "static_response_at_load_step_ends": res.static_at_step_ends.iter().map(|(t, y, th)| json!({"time": t, "y": y, "theta": th})).collect::<Vec<_>>(),
            "seconds": res.seconds,
        }),
    );
    summary.insert(
        "modal".into(),
        json!({
            "frequencies_hz": res.frequencies_hz,
            "mode_shapes_mass_normalised_y_theta": res.shapes,
            "damped_modes": res.damped.iter().map(|(f, z, fd)| json!({"natural_hz": f, "damping_ratio": z, "damped_hz": fd})).collect::<Vec<_>>(),
            "overdamped_real_roots": res.overdamped_roots,
        }),
    );
    output::write_json(&dir.join("summary.json"), &Value::Object(summary)).map_err(oe)?;
    let out_dir = staged
        .commit()
        .map_err(|e| output_err(ctx, &ctx.out_dir, e))?;
    let mut metrics = Vec::new();
    for (j, f) in res.frequencies_hz.iter().enumerate() {
        metrics.push((format!("mode{}_hz", j + 1), *f));
    }
    for (j, d) in res.damped.iter().enumerate() {
        metrics.push((format!("zeta{}", j + 1), d.1));
    }
    for (j, name) in [(1, "y"), (2, "theta")] {
        let peak = res
            .history
            .column(j)
            .fold(0.0_f64, |a, b| if b.abs() > a.abs() { b } else { a });
        metrics.push((format!("{name}_peak"), peak));
    }
    Ok(CaseOutcome {
        name: case.name,
        model: "bounce_pitch".into(),
        out_dir,
        metrics,
    })
}
