//! The `frame2d` case schema: the serde structs of the case file (each table's keys are
//! documented on its struct), parsing, and the small key-level checks shared by the model
//! builder and the analyses (DOF names, beam sections).

use super::super::common::*;
use super::super::vehicle::BrakingSpec;
use crate::parse::parse_case;
use crate::{CaseContext, CaseError};
use serde::Deserialize;
use solver::dynamics::Dof;

/// A `frame2d` case file.
///
/// | key | unit | default | range | meaning |
/// |---|---|---|---|---|
/// | `name` | – | required | text | case name (output directory, summary) |
/// | `model` | – | required | `"frame2d"` | |
/// | `description` | – | none | text | free text |
/// | `gravity` | m/s² | 0 (off) | [0, 100] | acceleration along −y on every mass (point masses and beam density) |
/// | `nodes` | array of tables | [] | see [`NodeSpec`] | |
/// | `beam_lines` | array of tables | [] | see [`BeamLineSpec`] | generated nodes + beams |
/// | `elements` | array of tables | [] | see [`ElementSpec`] | |
/// | `constraints` | array of tables | [] | see [`ConstraintSpec`] | fixed DOFs (= 0) |
/// | `braking` | table | none | see [`BrakingSpec`] | derives `"pitch_moment"` |
/// | `curb` | table | none | see [`CurbSpec`] | derives `"curb_force"` |
/// | `load_steps` | array of tables | required with `[transient]` | see [`FrameLoadStepSpec`] | |
/// | `transient` | table | none (no transient) | see [`FrameTransientSpec`] | |
/// | `modal` | table | none (no modal analysis) | see [`ModalSpec`] | |
/// | `outputs` | array of tables | [] | see [`OutputSpec`] | columns of `history.csv` |
/// | `lab_reference` | table | none | see [`LabReferenceSpec`] | lab-manual formula to compare mode 1 with |
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Frame2dCase {
    pub name: String,
    pub model: String,
    pub description: Option<String>,
    #[serde(default)]
    pub gravity: f64,
    #[serde(default)]
    pub nodes: Vec<NodeSpec>,
    #[serde(default)]
    pub beam_lines: Vec<BeamLineSpec>,
    #[serde(default)]
    pub elements: Vec<ElementSpec>,
    #[serde(default)]
    pub constraints: Vec<ConstraintSpec>,
    pub braking: Option<BrakingSpec>,
    pub curb: Option<CurbSpec>,
    #[serde(default)]
    pub load_steps: Vec<FrameLoadStepSpec>,
    pub transient: Option<FrameTransientSpec>,
    pub modal: Option<ModalSpec>,
    #[serde(default)]
    pub outputs: Vec<OutputSpec>,
    pub lab_reference: Option<LabReferenceSpec>,
}

/// `[[nodes]]`: `id` (integer, unique), `x`, `y` (m).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NodeSpec {
    pub id: usize,
    pub x: f64,
    pub y: f64,
}

/// `[[beam_lines]]`: a straight line from `start` to `end` ([x, y], m) cut into
/// `divisions` (1–10 000) beam elements; creates nodes `first_node … first_node +
/// divisions` and elements `first_element …` (ids must not clash with `nodes`/`elements`).
/// Section and material as for a beam element: `youngs_modulus` (Pa), either `diameter`
/// (m, solid circle: A = πd²/4, I = πd⁴/64) or `area` (m²) + `inertia` (m⁴), `density`
/// (kg/m³, default 0 = massless).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeamLineSpec {
    pub start: [f64; 2],
    pub end: [f64; 2],
    pub divisions: usize,
    pub first_node: usize,
    pub first_element: usize,
    pub youngs_modulus: f64,
    pub area: Option<f64>,
    pub inertia: Option<f64>,
    pub diameter: Option<f64>,
    #[serde(default)]
    pub density: f64,
}

/// `[[elements]]`, chosen by `type`:
///
/// | type | keys |
/// |---|---|
/// | `"beam"` | `id`, `nodes = [i, j]`, `youngs_modulus` (Pa, > 0), `diameter` (m) or `area` (m²) + `inertia` (m⁴), `density` (kg/m³, ≥ 0, default 0: massless; > 0: consistent mass) |
/// | `"spring_damper"` | `id`, `nodes = [i, j]`, `stiffness` (N/m or N m/rad, > 0), `damping` (N s/m or N m s/rad, ≥ 0, default 0), `action` = `"axial"` (default, along i→j, nodes distinct) / `"UX"` / `"UY"` / `"ROTZ"` (torsional) |
/// | `"mass"` | `id`, `node`, `mass` (kg, > 0), `rotary_inertia` (kg m², ≥ 0, default 0) |
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum ElementSpec {
    Beam {
        id: usize,
        nodes: [usize; 2],
        youngs_modulus: f64,
        area: Option<f64>,
        inertia: Option<f64>,
        diameter: Option<f64>,
        #[serde(default)]
        density: f64,
    },
    SpringDamper {
        id: usize,
        nodes: [usize; 2],
        stiffness: f64,
        #[serde(default)]
        damping: f64,
        #[serde(default = "axial")]
        action: String,
    },
    Mass {
        id: usize,
        node: usize,
        mass: f64,
        #[serde(default)]
        rotary_inertia: f64,
    },
}

pub(super) fn spec_id(e: &ElementSpec) -> usize {
    match e {
        ElementSpec::Beam { id, .. }
        | ElementSpec::SpringDamper { id, .. }
        | ElementSpec::Mass { id, .. } => *id,
    }
}

fn axial() -> String {
    "axial".into()
}

/// `[[constraints]]`: `node` (id) and `dofs`, a list of `"UX"`, `"UY"`, `"ROTZ"` or
/// `"ALL"`; each listed DOF is fixed at 0.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstraintSpec {
    pub node: usize,
    pub dofs: Vec<String>,
}

/// `[[load_steps]]` (the ANSYS load-step structure). Step i covers `(t_{i−1}, t_i]`.
///
/// | key | unit | default | range |
/// |---|---|---|---|
/// | `end_time` | s | required | > previous end time |
/// | `time_step` | s | required | (0, step length]; shortened to land on `end_time` |
/// | `application` | – | `"stepped"` | `"stepped"` (new values at once) / `"ramped"` (linear over the step from the previous values) |
/// | `loads` | array | [] | `{ node, dof = "UX"/"UY"/"ROTZ", value }`: nodal force (N) or moment (N m); `value` a number or `"pitch_moment"` / `"curb_force"`. Loads not mentioned keep their previous value (0 before the first step). |
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameLoadStepSpec {
    pub end_time: f64,
    pub time_step: f64,
    #[serde(default)]
    pub application: ApplicationSpec,
    #[serde(default)]
    pub loads: Vec<NodalLoadSpec>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NodalLoadSpec {
    pub node: usize,
    pub dof: String,
    pub value: LoadValue,
}

/// A node DOF reference `{ node, dof }`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DofRef {
    pub node: usize,
    pub dof: String,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Newmark on all free DOFs (default).
    #[default]
    Full,
    /// Guyan-reduced to `masters`, then expanded (ANSYS reduced transient).
    Reduced,
    /// Both; `history.csv` from the full model, `history_reduced.csv` from the reduced one,
    /// and their difference in `summary.json`.
    Both,
}

/// `[transient]`
///
/// | key | unit | default | range | meaning |
/// |---|---|---|---|---|
/// | `method` | – | `"full"` | `"full"`, `"reduced"`, `"both"` | |
/// | `masters` | array | [] (required for reduced/both) | `{ node, dof }` free DOFs | Guyan master DOFs |
/// | `integrator` | – | `"average_acceleration"` | `"average_acceleration"` (γ = ½, β = ¼), `"ansys_default"` (γ = ½ + δ, β = ¼(1 + δ)²), `"custom"` | Newmark parameters |
/// | `amplitude_decay` | – | 0.005 | [0, 1] | δ of `"ansys_default"` (ANSYS TINTP GAMMA) |
/// | `gamma`, `beta` | – | required for `"custom"` | γ ∈ [0.5, 1], β ∈ (0, 1] | |
/// | `initial` | – | `"static"` | `"static"` (equilibrium under gravity, at rest), `"rest"` (u = 0) | |
/// | `frame_every` | steps | 10 | ≥ 0 (0 = no VTK series) | write `frame_NNNN.vtu` every k-th step |
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameTransientSpec {
    #[serde(default)]
    pub method: Method,
    #[serde(default)]
    pub masters: Vec<DofRef>,
    #[serde(default)]
    pub integrator: IntegratorKind,
    pub amplitude_decay: Option<f64>,
    pub gamma: Option<f64>,
    pub beta: Option<f64>,
    #[serde(default)]
    pub initial: InitialKind,
    #[serde(default = "ten")]
    pub frame_every: usize,
}

fn ten() -> usize {
    10
}
fn six() -> usize {
    6
}
fn one() -> f64 {
    1.0
}

/// `[modal]`: `modes` (1–1000, default 6): number of undamped modes reported. Damping
/// ratios come from the quadratic eigenproblem of the Guyan-reduced system when
/// `transient.masters` are given, else of the system with its massless DOFs condensed.
/// Mode shapes are written as `mode_N.vtu` and listed in `summary.json`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModalSpec {
    #[serde(default = "six")]
    pub modes: usize,
}

/// Response an output is evaluated on.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ResponseSpec {
    /// The transient solution (default).
    #[default]
    Dynamic,
    /// The static response to the current loads, u = K⁻¹ f(t) (no inertia, no damping):
    /// for a statically determinate support this is the reaction of a rigid suspension —
    /// the seed's "normal reaction without suspension".
    QuasiStatic,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    #[default]
    Displacement,
    Velocity,
    Acceleration,
}

/// `[[outputs]]`: one column of `history.csv` each, chosen by `kind`. Every kind takes
/// `name` (column header, unique, no commas) and `scale` (default 1; e.g. −1 to report
/// compression positive).
///
/// | kind | keys | value |
/// |---|---|---|
/// | `"dof"` | `node`, `dof`, `quantity` = `"displacement"`/`"velocity"`/`"acceleration"`, `response` | node DOF (m or rad, …/s, …/s²) |
/// | `"element"` | `element` (id), `component`, `response` | element force: spring_damper `force` (= k δ + c δ̇, tension +), `spring`, `damper`, `elongation`; beam `axial`, `N1`, `V1`, `M1`, `N2`, `V2`, `M2` (local end forces) |
/// | `"reaction"` | `node`, `dof` (a constrained DOF), `response` | support reaction (N or N m) on the structure, `K u + C u̇ + M ü − f` |
/// | `"load"` | `node`, `dof` | the applied nodal load (N or N m) |
///
/// `response` = `"dynamic"` (default) or `"quasi_static"` (see [`ResponseSpec`]).
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum OutputSpec {
    Dof {
        name: String,
        node: usize,
        dof: String,
        #[serde(default)]
        quantity: Quantity,
        #[serde(default)]
        response: ResponseSpec,
        #[serde(default = "one")]
        scale: f64,
    },
    Element {
        name: String,
        element: usize,
        component: String,
        #[serde(default)]
        response: ResponseSpec,
        #[serde(default = "one")]
        scale: f64,
    },
    Reaction {
        name: String,
        node: usize,
        dof: String,
        #[serde(default)]
        response: ResponseSpec,
        #[serde(default = "one")]
        scale: f64,
    },
    Load {
        name: String,
        node: usize,
        dof: String,
        #[serde(default = "one")]
        scale: f64,
    },
}

/// `[lab_reference]`: compare the first mode with a lab-manual formula, evaluated from the
/// model itself (all beams must share E, A, I and ρ > 0; L = total beam length; the
/// torsional case uses the one point mass's rotary inertia and the one ROTZ spring).
///
/// | key | default | values |
/// |---|---|---|
/// | `formula` | required | `"whirling_simply_supported"`: N_c = 0.4985/√(δ_s/1.27)·60 rpm, δ_s = 5wL⁴/(384EI), w = ρAg (g = 9.81); `"critical_fixed_fixed"` / `"critical_fixed_pinned"`: f = K/L²·√(EI/(Aρ)); `"torsional_single_rotor"`: T = 2π√(I/K_t) |
/// | `coefficient` | 3.56 (fixed–fixed), 2.45 (fixed–pinned) | K of the critical-speed formula |
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LabReferenceSpec {
    pub formula: LabFormula,
    pub coefficient: Option<f64>,
}

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum LabFormula {
    WhirlingSimplySupported,
    CriticalFixedFixed,
    CriticalFixedPinned,
    TorsionalSingleRotor,
}

pub(super) fn parse_dof(ctx: &CaseContext, key: &str, s: &str) -> Result<Dof, CaseError> {
    Dof::parse(s).ok_or_else(|| {
        ctx.input_error(
            key,
            format!("\"{s}\" is not a DOF; allowed: \"UX\", \"UY\", \"ROTZ\""),
        )
    })
}

pub(super) fn section(
    ctx: &CaseContext,
    key: &str,
    area: Option<f64>,
    inertia: Option<f64>,
    diameter: Option<f64>,
) -> Result<(f64, f64), CaseError> {
    match (diameter, area, inertia) {
        (Some(d), None, None) => {
            check_pos_max(ctx, &format!("{key}.diameter"), d, 100.0, "m")?;
            let pi = std::f64::consts::PI;
            Ok((pi * d * d / 4.0, pi * d.powi(4) / 64.0))
        }
        (None, Some(a), Some(i)) => {
            check_pos_max(ctx, &format!("{key}.area"), a, 1e6, "m²")?;
            check_pos_max(ctx, &format!("{key}.inertia"), i, 1e6, "m⁴")?;
            Ok((a, i))
        }
        _ => Err(ctx.input_error(
            key,
            "give either `diameter` (solid circular section) or both `area` and `inertia`",
        )),
    }
}

/// Parse a case document into the typed schema (no analysis).
pub fn parse_frame2d(ctx: &CaseContext, text: &str) -> Result<Frame2dCase, CaseError> {
    let case: Frame2dCase = parse_case(ctx, text)?;
    check_model(ctx, &case.model, "frame2d")?;
    Ok(case)
}
