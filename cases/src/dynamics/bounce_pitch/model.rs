//! Building a bounce–pitch model: the rigid body on its supports, the derived inputs
//! (`pitch_moment`, `curb_force`) and the load history on three channels — pitch moment
//! M_z, vertical force F_y and road height z.

use super::super::common::*;
use super::super::vehicle::BrakingResult;
use super::schema::*;
use crate::parse::{check_pos_max, check_range};
use crate::{CaseContext, CaseError};
use dynamics::loads::GridPoint;
use dynamics::{LoadHistory, LoadStep, Mat, RigidBody, Support, Vector};

/// Load channel of the pitch moment M_z (N m).
pub(super) const CH_MZ: usize = 0;
/// Load channel of the vertical force F_y (N).
pub(super) const CH_FY: usize = 1;
/// Load channel of the road height z under every support (m).
pub(super) const CH_ROAD: usize = 2;

/// A validated bounce–pitch case.
pub struct BpModel {
    pub body: RigidBody,
    /// Support names, in the order of `body.supports`.
    pub names: Vec<String>,
    pub gravity: f64,
    pub history: LoadHistory,
    pub braking: Option<BrakingResult>,
    pub derived: Derived,
}

/// Validate a case and build its model.
pub fn build_bp_model(ctx: &CaseContext, case: &BouncePitchCase) -> Result<BpModel, CaseError> {
    check_range(ctx, "gravity", case.gravity, 0.0, 100.0, "m/s²")?;
    // lower bounds keep the mass matrix factorisable (a body of 1e-308 kg was refused
    // only by the ODE solver's Cholesky, naming no key)
    check_range(ctx, "body.mass", case.body.mass, 1e-3, 1e6, "kg")?;
    check_range(ctx, "body.inertia", case.body.inertia, 1e-6, 1e7, "kg m²")?;
    let (supports, names) = supports_of(ctx, case)?;
    let body = RigidBody::new(case.body.mass, case.body.inertia, supports)
        .map_err(|e| dyn_err(ctx, "supports", e))?;
    let (braking, derived) = derived_inputs(ctx, case, &body)?;
    let history = history_of(ctx, case, &derived)?;
    Ok(BpModel {
        body,
        names,
        gravity: case.gravity,
        history,
        braking,
        derived,
    })
}

/// `[[supports]]` (at least two) and their names, each checked.
fn supports_of(
    ctx: &CaseContext,
    case: &BouncePitchCase,
) -> Result<(Vec<Support>, Vec<String>), CaseError> {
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
        crate::parse::check_count(ctx, &format!("{key}.count"), s.count as usize, 1, 16, "")?;
        supports.push(Support {
            x: s.x,
            stiffness: s.stiffness,
            damping: s.damping,
            count: s.count as f64,
        });
    }
    Ok((supports, names))
}

/// `[braking]` → `"pitch_moment"`; `[curb]` → `"curb_force"` = Σ count·k · height over
/// every support.
fn derived_inputs(
    ctx: &CaseContext,
    case: &BouncePitchCase,
    body: &RigidBody,
) -> Result<(Option<BrakingResult>, Derived), CaseError> {
    let mut derived = Derived::default();
    let braking = derive_braking(ctx, case.braking.as_ref(), &mut derived)?;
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
    Ok((braking, derived))
}

/// `[[load_steps]]` (at least one) on the channels M_z, F_y, z.
fn history_of(
    ctx: &CaseContext,
    case: &BouncePitchCase,
    derived: &Derived,
) -> Result<LoadHistory, CaseError> {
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
                let at = format!("load_steps[{i}].{key}");
                let value = derived.resolve(ctx, &at, v)?;
                if ch == CH_ROAD {
                    // a road profile is a kerb or a bump, not a cliff (as `curb.height`)
                    crate::parse::check_range(ctx, &at, value, -1.0, 1.0, "m")?;
                }
                values.push((ch, value));
            }
        }
        steps.push(LoadStep {
            end_time: ls.end_time,
            time_step: ls.time_step,
            application: ls.application.into(),
            values,
        });
    }
    load_history(ctx, 3, steps)
}

impl BpModel {
    /// The inputs (M_z, F_y, z) at grid point `p`.
    pub(super) fn inputs(&self, p: GridPoint) -> [f64; 3] {
        let mut v = [0.0; 3];
        self.history.values_at(p, &mut v);
        v
    }

    /// The generalised load (F, M) on (y, θ) for inputs `inp`, with gravity.
    pub(super) fn load(&self, inp: &[f64; 3]) -> Vector {
        let road = vec![inp[CH_ROAD]; self.body.supports.len()];
        self.body.load(inp[CH_FY], inp[CH_MZ], &road, self.gravity)
    }
}

/// The 2 × 2 `(M, C, K)` of a case (for cross-checks).
pub fn bp_matrices(model: &BpModel) -> (Mat, Mat, Mat) {
    model.body.matrices()
}
