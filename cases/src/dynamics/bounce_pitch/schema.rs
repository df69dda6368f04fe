//! The `bounce_pitch` case schema: the serde structs of the case file (each table's keys
//! are documented on its struct) and parsing.

use super::super::common::*;
use super::super::table::deserialize_at;
use super::super::vehicle::BrakingSpec;
use crate::parse::{option_table, table, tables};
use crate::{CaseContext, CaseError};
use serde::Deserialize;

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
    #[serde(deserialize_with = "table")]
    pub body: BodySpec,
    #[serde(deserialize_with = "tables")]
    pub supports: Vec<SupportSpec>,
    #[serde(default, deserialize_with = "option_table")]
    pub braking: Option<BrakingSpec>,
    #[serde(default, deserialize_with = "option_table")]
    pub curb: Option<CurbSpec>,
    #[serde(deserialize_with = "tables")]
    pub load_steps: Vec<BpLoadStepSpec>,
    #[serde(default, deserialize_with = "option_table")]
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

/// Deserialize a case document into the typed schema (no analysis).
pub fn parse_bounce_pitch(
    ctx: &CaseContext,
    doc: toml::Table,
) -> Result<BouncePitchCase, CaseError> {
    let case: BouncePitchCase = deserialize_at(ctx, "", toml::Value::Table(doc))?;
    check_model(ctx, &case.model, "bounce_pitch")?;
    crate::parse::check_name(ctx, &case.name)?;
    Ok(case)
}
