//! The `frame2d` case schema: the serde structs of the case file (each table's keys are
//! documented on its struct), parsing, and the small key-level checks shared by the model
//! builder and the analyses (DOF names, beam sections).

use super::super::common::*;
use super::super::table::{deserialize_at, take_tagged};
use super::super::vehicle::BrakingSpec;
use crate::parse::{check_pos_max, option_table, tables};
use crate::{CaseContext, CaseError};
use dynamics::Dof;
use serde::{Deserialize, Serialize};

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
    #[serde(default, deserialize_with = "tables")]
    pub nodes: Vec<NodeSpec>,
    #[serde(default, deserialize_with = "tables")]
    pub beam_lines: Vec<BeamLineSpec>,
    /// Read by hand before the rest of the document (see [`parse_frame2d`]).
    #[serde(skip)]
    pub elements: Vec<ElementSpec>,
    #[serde(default, deserialize_with = "tables")]
    pub constraints: Vec<ConstraintSpec>,
    #[serde(default, deserialize_with = "option_table")]
    pub braking: Option<BrakingSpec>,
    #[serde(default, deserialize_with = "option_table")]
    pub curb: Option<CurbSpec>,
    #[serde(default, deserialize_with = "tables")]
    pub load_steps: Vec<FrameLoadStepSpec>,
    #[serde(default, deserialize_with = "option_table")]
    pub transient: Option<FrameTransientSpec>,
    #[serde(default, deserialize_with = "option_table")]
    pub modal: Option<ModalSpec>,
    /// Read by hand before the rest of the document (see [`parse_frame2d`]).
    #[serde(skip)]
    pub outputs: Vec<OutputSpec>,
    #[serde(default, deserialize_with = "option_table")]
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

/// `[[elements]]`, chosen by `type` (read by hand, see [`parse_frame2d`]):
///
/// | type | keys |
/// |---|---|
/// | `"beam"` | see [`BeamSpec`] |
/// | `"spring_damper"` | see [`SpringDamperSpec`] |
/// | `"mass"` | see [`MassSpec`] |
#[derive(Clone, Debug)]
pub enum ElementSpec {
    Beam(BeamSpec),
    SpringDamper(SpringDamperSpec),
    Mass(MassSpec),
}

/// `type = "beam"`: `id`, `nodes = [i, j]`, `youngs_modulus` (Pa, > 0), `diameter` (m) or
/// `area` (m²) + `inertia` (m⁴), `density` (kg/m³, ≥ 0, default 0: massless; > 0:
/// consistent mass).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeamSpec {
    pub id: usize,
    pub nodes: [usize; 2],
    pub youngs_modulus: f64,
    pub area: Option<f64>,
    pub inertia: Option<f64>,
    pub diameter: Option<f64>,
    #[serde(default)]
    pub density: f64,
}

/// `type = "spring_damper"`: `id`, `nodes = [i, j]`, `stiffness` (N/m or N m/rad, > 0),
/// `damping` (N s/m or N m s/rad, ≥ 0, default 0), `action` = `"axial"` (default, along
/// i→j, nodes distinct) / `"UX"` / `"UY"` / `"ROTZ"` (torsional).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpringDamperSpec {
    pub id: usize,
    pub nodes: [usize; 2],
    pub stiffness: f64,
    #[serde(default)]
    pub damping: f64,
    #[serde(default = "axial")]
    pub action: String,
}

/// `type = "mass"`: `id`, `node`, `mass` (kg, > 0), `rotary_inertia` (kg m², ≥ 0,
/// default 0).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassSpec {
    pub id: usize,
    pub node: usize,
    pub mass: f64,
    #[serde(default)]
    pub rotary_inertia: f64,
}

impl ElementSpec {
    /// The `type` values, in the order of the variants.
    pub const TYPES: [&'static str; 3] = ["beam", "spring_damper", "mass"];

    /// The element `id`.
    pub fn id(&self) -> usize {
        match self {
            ElementSpec::Beam(b) => b.id,
            ElementSpec::SpringDamper(s) => s.id,
            ElementSpec::Mass(m) => m.id,
        }
    }

    /// The element of `type = tag` from the rest of its table (at key `at`).
    fn from_tagged(
        ctx: &CaseContext,
        at: &str,
        tag: &str,
        rest: toml::Value,
    ) -> Result<Self, CaseError> {
        Ok(match tag {
            "beam" => ElementSpec::Beam(deserialize_at(ctx, at, rest)?),
            "spring_damper" => ElementSpec::SpringDamper(deserialize_at(ctx, at, rest)?),
            _ => ElementSpec::Mass(deserialize_at(ctx, at, rest)?),
        })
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
    #[serde(default, deserialize_with = "tables")]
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

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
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
    #[serde(default, deserialize_with = "tables")]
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
/// Mode shapes are written as `modes.pvd` over `mode_N.vtu` and listed in `summary.json`.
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

/// `[[outputs]]`: one column of `history.csv` each, chosen by `kind` (read by hand, see
/// [`parse_frame2d`]). Every kind takes `name` (column header, unique, no commas) and
/// `scale` (default 1; e.g. −1 to report compression positive).
///
/// | kind | keys | value |
/// |---|---|---|
/// | `"dof"` | `node`, `dof`, `quantity` = `"displacement"`/`"velocity"`/`"acceleration"`, `response` | node DOF (m or rad, …/s, …/s²) |
/// | `"element"` | `element` (id), `component`, `response` | element force: spring_damper `force` (= k δ + c δ̇, tension +), `spring`, `damper`, `elongation`; beam `axial`, `N1`, `V1`, `M1`, `N2`, `V2`, `M2` (local end forces) |
/// | `"reaction"` | `node`, `dof` (a constrained DOF), `response` | support reaction (N or N m) on the structure, `K u + C u̇ + M ü − f` |
/// | `"load"` | `node`, `dof` | the applied nodal load (N or N m) |
///
/// `response` = `"dynamic"` (default) or `"quasi_static"` (see [`ResponseSpec`]).
#[derive(Clone, Debug)]
pub enum OutputSpec {
    Dof(DofOutputSpec),
    Element(ElementOutputSpec),
    Reaction(ReactionOutputSpec),
    Load(LoadOutputSpec),
}

/// `kind = "dof"`: a node DOF's displacement, velocity or acceleration.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DofOutputSpec {
    pub name: String,
    pub node: usize,
    pub dof: String,
    #[serde(default)]
    pub quantity: Quantity,
    #[serde(default)]
    pub response: ResponseSpec,
    #[serde(default = "one")]
    pub scale: f64,
}

/// `kind = "element"`: an element force component.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElementOutputSpec {
    pub name: String,
    pub element: usize,
    pub component: String,
    #[serde(default)]
    pub response: ResponseSpec,
    #[serde(default = "one")]
    pub scale: f64,
}

/// `kind = "reaction"`: the reaction at a constrained DOF.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReactionOutputSpec {
    pub name: String,
    pub node: usize,
    pub dof: String,
    #[serde(default)]
    pub response: ResponseSpec,
    #[serde(default = "one")]
    pub scale: f64,
}

/// `kind = "load"`: the applied nodal load.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadOutputSpec {
    pub name: String,
    pub node: usize,
    pub dof: String,
    #[serde(default = "one")]
    pub scale: f64,
}

impl OutputSpec {
    /// The `kind` values, in the order of the variants.
    pub const KINDS: [&'static str; 4] = ["dof", "element", "reaction", "load"];

    /// The output of `kind = tag` from the rest of its table (at key `at`).
    fn from_tagged(
        ctx: &CaseContext,
        at: &str,
        tag: &str,
        rest: toml::Value,
    ) -> Result<Self, CaseError> {
        Ok(match tag {
            "dof" => OutputSpec::Dof(deserialize_at(ctx, at, rest)?),
            "element" => OutputSpec::Element(deserialize_at(ctx, at, rest)?),
            "reaction" => OutputSpec::Reaction(deserialize_at(ctx, at, rest)?),
            _ => OutputSpec::Load(deserialize_at(ctx, at, rest)?),
        })
    }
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

/// Beam material ranges: E in (0, 1e13] Pa (diamond is ~1.2e12 Pa) and density in
/// [0, 1e5] kg/m³ (the densest element is ~2.3e4 kg/m³); wider values are typos that would
/// give meaningless modes (a density of 1e308 put mode 1 at 9e-152 Hz).
pub(super) fn check_beam_material(
    ctx: &CaseContext,
    key: &str,
    youngs_modulus: f64,
    density: f64,
) -> Result<(), CaseError> {
    check_pos_max(
        ctx,
        &format!("{key}.youngs_modulus"),
        youngs_modulus,
        1e13,
        "Pa",
    )?;
    crate::parse::check_range(ctx, &format!("{key}.density"), density, 0.0, 1e5, "kg/m³")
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

/// Deserialize a case document into the typed schema (no analysis). The tagged arrays
/// `[[elements]]` and `[[outputs]]` are taken out and read first, entry by entry, so that
/// an error inside one names its full key (`elements[1].mass`); see
/// [`take_tagged`](super::super::table::take_tagged).
pub fn parse_frame2d(ctx: &CaseContext, mut doc: toml::Table) -> Result<Frame2dCase, CaseError> {
    let elements = take_tagged(
        ctx,
        &mut doc,
        "elements",
        "type",
        &ElementSpec::TYPES,
        ElementSpec::from_tagged,
    )?;
    let outputs = take_tagged(
        ctx,
        &mut doc,
        "outputs",
        "kind",
        &OutputSpec::KINDS,
        OutputSpec::from_tagged,
    )?;
    let mut case: Frame2dCase = deserialize_at(ctx, "", toml::Value::Table(doc))?;
    check_model(ctx, &case.model, "frame2d")?;
    crate::parse::check_name(ctx, &case.name)?;
    case.elements = elements;
    case.outputs = outputs;
    Ok(case)
}
