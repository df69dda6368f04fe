//! `model = "frame2d"`: planar frame of beams, spring–dampers and point masses (the
//! seed's ANSYS BEAM3 + COMBIN14 + MASS21 model) — transient by Newmark on the full model
//! and/or Guyan-reduced to master DOFs, modal analysis, derived outputs, VTK series.
//!
//! The schema is [`Frame2dCase`]; each table's keys are documented on its struct.

use super::common::*;
use super::vehicle::{BrakingResult, BrakingSpec};
use crate::parse::{check_range, parse_case};
use crate::{CaseContext, CaseError, CaseOutcome};
use serde::Deserialize;
use serde_json::{json, Value};
use solver::dynamics::frame::{DofMap, Matrices, Node};
use solver::dynamics::loads::GridPoint;
use solver::dynamics::{
    damped_modes, undamped_modes, Dof, Element, ElementKind, Frame, Guyan, LoadHistory, LoadStep,
    Mat, SecondOrderSystem, SpringAction, State, Vector,
};
use std::time::Instant;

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

fn spec_id(e: &ElementSpec) -> usize {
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

// ---------------------------------------------------------------------------------------
// Model preparation
// ---------------------------------------------------------------------------------------

#[derive(Clone, Copy, Debug)]
enum Eval {
    Dof { global: usize, quantity: Quantity },
    Element { index: usize, component: usize },
    Reaction { global: usize },
    Load { global: usize },
}

#[derive(Clone, Debug)]
struct OutputDef {
    name: String,
    eval: Eval,
    response: ResponseSpec,
    scale: f64,
}

/// A validated, assembled frame case.
pub struct FrameModel {
    pub frame: Frame,
    /// Global matrices (all DOFs).
    pub global: Matrices,
    /// Free-DOF K, M, C.
    pub k: Mat,
    pub m: Mat,
    pub c: Mat,
    pub gravity: f64,
    /// Global gravity load.
    pub f_gravity: Vector,
    pub history: Option<LoadHistory>,
    /// Global DOF of each load channel.
    pub channels: Vec<usize>,
    outputs: Vec<OutputDef>,
    pub braking: Option<BrakingResult>,
    pub derived: Derived,
}

fn parse_dof(ctx: &CaseContext, key: &str, s: &str) -> Result<Dof, CaseError> {
    Dof::parse(s).ok_or_else(|| {
        ctx.input_error(
            key,
            format!("\"{s}\" is not a DOF; allowed: \"UX\", \"UY\", \"ROTZ\""),
        )
    })
}

fn section(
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

/// Validate and assemble a frame case.
pub fn build_frame_model(ctx: &CaseContext, case: &Frame2dCase) -> Result<FrameModel, CaseError> {
    check_range(ctx, "gravity", case.gravity, 0.0, 100.0, "m/s²")?;
    let mut nodes: Vec<Node> = case
        .nodes
        .iter()
        .map(|n| Node {
            id: n.id,
            x: n.x,
            y: n.y,
        })
        .collect();
    let mut elements = Vec::new();
    for (i, bl) in case.beam_lines.iter().enumerate() {
        let key = format!("beam_lines[{i}]");
        if bl.divisions == 0 || bl.divisions > 10_000 {
            return Err(ctx.input_error(
                format!("{key}.divisions"),
                format!("{} is outside the allowed range [1, 10000]", bl.divisions),
            ));
        }
        let (a, inertia) = section(ctx, &key, bl.area, bl.inertia, bl.diameter)?;
        for k in 0..=bl.divisions {
            let w = k as f64 / bl.divisions as f64;
            nodes.push(Node {
                id: bl.first_node + k,
                x: bl.start[0] + w * (bl.end[0] - bl.start[0]),
                y: bl.start[1] + w * (bl.end[1] - bl.start[1]),
            });
        }
        for k in 0..bl.divisions {
            elements.push(Element {
                id: bl.first_element + k,
                kind: ElementKind::Beam {
                    nodes: [bl.first_node + k, bl.first_node + k + 1],
                    youngs_modulus: bl.youngs_modulus,
                    area: a,
                    inertia,
                    density: bl.density,
                },
            });
        }
    }
    for (i, e) in case.elements.iter().enumerate() {
        let key = format!("elements[{i}]");
        let el = match e {
            ElementSpec::Beam {
                id,
                nodes,
                youngs_modulus,
                area,
                inertia,
                diameter,
                density,
            } => {
                let (a, inertia) = section(ctx, &key, *area, *inertia, *diameter)?;
                Element {
                    id: *id,
                    kind: ElementKind::Beam {
                        nodes: *nodes,
                        youngs_modulus: *youngs_modulus,
                        area: a,
                        inertia,
                        density: *density,
                    },
                }
            }
            ElementSpec::SpringDamper {
                id,
                nodes,
                stiffness,
                damping,
                action,
            } => {
                let action = if action.eq_ignore_ascii_case("axial") {
                    SpringAction::Axial
                } else {
                    SpringAction::OnDof(Dof::parse(action).ok_or_else(|| {
                        ctx.input_error(format!("{key}.action"), format!("\"{action}\" is not allowed; use \"axial\", \"UX\", \"UY\" or \"ROTZ\""))
                    })?)
                };
                Element {
                    id: *id,
                    kind: ElementKind::SpringDamper {
                        nodes: *nodes,
                        stiffness: *stiffness,
                        damping: *damping,
                        action,
                    },
                }
            }
            ElementSpec::Mass {
                id,
                node,
                mass,
                rotary_inertia,
            } => Element {
                id: *id,
                kind: ElementKind::Mass {
                    node: *node,
                    mass: *mass,
                    rotary_inertia: *rotary_inertia,
                },
            },
        };
        elements.push(el);
    }
    let mut constraints = Vec::new();
    for (i, c) in case.constraints.iter().enumerate() {
        for (j, d) in c.dofs.iter().enumerate() {
            if d.eq_ignore_ascii_case("all") {
                constraints.extend(Dof::ALL.iter().map(|&x| (c.node, x)));
            } else {
                constraints.push((
                    c.node,
                    parse_dof(ctx, &format!("constraints[{i}].dofs[{j}]"), d)?,
                ));
            }
        }
    }
    if nodes.is_empty() {
        return Err(ctx.input_error("nodes", "the frame has no nodes"));
    }
    if 3 * nodes.len() > 6000 {
        return Err(ctx.input_error(
            "nodes",
            format!(
                "{} nodes: at most 2000 are supported (dense matrices)",
                nodes.len()
            ),
        ));
    }
    let frame = Frame::new(nodes, elements, &constraints).map_err(|e| {
        use solver::dynamics::DynError as D;
        let elem_key =
            |id: usize, field: &str| match case.elements.iter().position(|x| spec_id(x) == id) {
                Some(i) => format!("elements[{i}].{field}"),
                None => "beam_lines".to_string(),
            };
        let key = match &e {
            D::UnknownNodeRef { .. } => "constraints".to_string(),
            D::DuplicateNode { .. } => "nodes".to_string(),
            D::BadProperty { element, what, .. } => elem_key(*element, what),
            D::UnknownNode { element, .. } | D::ZeroLength { element, .. } => {
                elem_key(*element, "nodes")
            }
            _ => "elements".to_string(),
        };
        dyn_err(ctx, &key, e)
    })?;
    if frame.dofmap().nfree() == 0 {
        return Err(ctx.input_error("constraints", "every DOF is constrained: nothing to solve"));
    }
    let global = frame.assemble();
    let dm: &DofMap = frame.dofmap();
    let (k, m, c) = (
        dm.restrict(&global.k),
        dm.restrict(&global.m),
        dm.restrict(&global.c),
    );
    frame
        .factor_stiffness(&k)
        .map_err(|e| dyn_err(ctx, "constraints", e))?;
    let f_gravity = frame.gravity_load(&global.m, case.gravity);

    // derived inputs
    let mut derived = Derived::default();
    let braking = match &case.braking {
        Some(b) => {
            let r = b.evaluate(ctx)?;
            derived.values.push(("pitch_moment".into(), r.pitch_moment));
            Some(r)
        }
        None => None,
    };
    if let Some(curb) = &case.curb {
        check_range(ctx, "curb.height", curb.height, -1.0, 1.0, "m")?;
        let ids = curb.elements.as_ref().ok_or_else(|| {
            ctx.input_error(
                "curb.elements",
                "list the spring_damper element ids whose stiffnesses add up to the curb force",
            )
        })?;
        let mut ksum = 0.0;
        for (j, id) in ids.iter().enumerate() {
            let e = frame.element_position(*id).map(|p| &frame.elements()[p]);
            match e.map(|e| &e.kind) {
                Some(ElementKind::SpringDamper { stiffness, .. }) => ksum += stiffness,
                _ => {
                    return Err(ctx.input_error(
                        format!("curb.elements[{j}]"),
                        format!("element {id} is not a spring_damper of this frame"),
                    ))
                }
            }
        }
        derived
            .values
            .push(("curb_force".into(), ksum * curb.height));
    }

    // load steps
    let mut channels: Vec<usize> = Vec::new();
    let mut steps = Vec::new();
    for (i, ls) in case.load_steps.iter().enumerate() {
        let mut values = Vec::new();
        for (j, l) in ls.loads.iter().enumerate() {
            let key = format!("load_steps[{i}].loads[{j}]");
            let dof = parse_dof(ctx, &format!("{key}.dof"), &l.dof)?;
            let g = frame.global_dof(l.node, dof).ok_or_else(|| {
                ctx.input_error(
                    format!("{key}.node"),
                    format!("node {} does not exist", l.node),
                )
            })?;
            if frame.dofmap().to_free[g].is_none() {
                return Err(ctx.input_error(
                    key,
                    format!(
                        "{} of node {} is constrained; a load there has no effect",
                        dof.name(),
                        l.node
                    ),
                ));
            }
            let ch = match channels.iter().position(|&x| x == g) {
                Some(p) => p,
                None => {
                    channels.push(g);
                    channels.len() - 1
                }
            };
            values.push((ch, derived.resolve(ctx, &format!("{key}.value"), &l.value)?));
        }
        steps.push(LoadStep {
            end_time: ls.end_time,
            time_step: ls.time_step,
            application: ls.application.into(),
            values,
        });
    }
    let history = if steps.is_empty() {
        if case.transient.is_some() {
            return Err(ctx.input_error(
                "load_steps",
                "a [transient] analysis needs at least one [[load_steps]] (end time and time step)",
            ));
        }
        None
    } else {
        let h = LoadHistory::new(channels.len(), steps).map_err(|e| match e {
            solver::dynamics::DynError::BadLoadStep { step, reason } => {
                ctx.input_error(format!("load_steps[{}]", step.saturating_sub(1)), reason)
            }
            other => dyn_err(ctx, "load_steps", other),
        })?;
        check_grid_len(ctx, h.grid().len())?;
        Some(h)
    };

    // outputs
    let mut outputs = Vec::new();
    for (i, o) in case.outputs.iter().enumerate() {
        let key = format!("outputs[{i}]");
        let node_dof = |node: usize, dof: &str| -> Result<usize, CaseError> {
            let d = parse_dof(ctx, &format!("{key}.dof"), dof)?;
            frame.global_dof(node, d).ok_or_else(|| {
                ctx.input_error(format!("{key}.node"), format!("node {node} does not exist"))
            })
        };
        let (name, eval, response, scale) = match o {
            OutputSpec::Dof {
                name,
                node,
                dof,
                quantity,
                response,
                scale,
            } => {
                let g = node_dof(*node, dof)?;
                if *response == ResponseSpec::QuasiStatic && *quantity != Quantity::Displacement {
                    return Err(ctx.input_error(
                        format!("{key}.quantity"),
                        "a quasi-static response has no velocity or acceleration",
                    ));
                }
                (
                    name,
                    Eval::Dof {
                        global: g,
                        quantity: *quantity,
                    },
                    *response,
                    *scale,
                )
            }
            OutputSpec::Element {
                name,
                element,
                component,
                response,
                scale,
            } => {
                let index = frame.element_position(*element).ok_or_else(|| {
                    ctx.input_error(
                        format!("{key}.element"),
                        format!("element {element} does not exist"),
                    )
                })?;
                let names = frame.force_component_names(index);
                let comp = names.iter().position(|c| c.eq_ignore_ascii_case(component)).ok_or_else(|| {
                    ctx.input_error(
                        format!("{key}.component"),
                        if names.is_empty() {
                            format!("element {element} is a point mass and has no force components")
                        } else {
                            format!("\"{component}\" is not a component of element {element}; allowed: {}", names.join(", "))
                        },
                    )
                })?;
                (
                    name,
                    Eval::Element {
                        index,
                        component: comp,
                    },
                    *response,
                    *scale,
                )
            }
            OutputSpec::Reaction {
                name,
                node,
                dof,
                response,
                scale,
            } => {
                let g = node_dof(*node, dof)?;
                if frame.dofmap().to_free[g].is_some() {
                    return Err(ctx.input_error(
                        format!("{key}.dof"),
                        format!(
                            "{} is not constrained, so it has no reaction",
                            frame.dof_label(g)
                        ),
                    ));
                }
                (name, Eval::Reaction { global: g }, *response, *scale)
            }
            OutputSpec::Load {
                name,
                node,
                dof,
                scale,
            } => (
                name,
                Eval::Load {
                    global: node_dof(*node, dof)?,
                },
                ResponseSpec::Dynamic,
                *scale,
            ),
        };
        if name.is_empty() || name.contains(',') || name.contains('"') || name == "time" {
            return Err(ctx.input_error(format!("{key}.name"), format!("\"{name}\": output names must be non-empty, not \"time\", without commas or quotes")));
        }
        if outputs.iter().any(|x: &OutputDef| &x.name == name) {
            return Err(ctx.input_error(
                format!("{key}.name"),
                format!("output name \"{name}\" is used twice"),
            ));
        }
        if !scale.is_finite() {
            return Err(ctx.input_error(format!("{key}.scale"), "must be a finite number"));
        }
        outputs.push(OutputDef {
            name: name.clone(),
            eval,
            response,
            scale,
        });
    }
    Ok(FrameModel {
        frame,
        global,
        k,
        m,
        c,
        gravity: case.gravity,
        f_gravity,
        history,
        channels,
        outputs,
        braking,
        derived,
    })
}

impl FrameModel {
    /// Global load vector (nodal loads + gravity) at grid point p.
    pub fn load_global(&self, p: GridPoint) -> Vector {
        let mut f = self.f_gravity.clone();
        if let Some(h) = &self.history {
            let mut vals = vec![0.0; h.nchannels()];
            h.values_at(p, &mut vals);
            for (ch, &g) in self.channels.iter().enumerate() {
                f[g] += vals[ch];
            }
        }
        f
    }

    /// Names of the output columns (without time).
    pub fn output_names(&self) -> Vec<String> {
        self.outputs.iter().map(|o| o.name.clone()).collect()
    }

    fn needs_quasi_static(&self) -> bool {
        self.outputs
            .iter()
            .any(|o| o.response == ResponseSpec::QuasiStatic)
    }

    /// Evaluate every output for a free-DOF state and the global load `f`.
    fn eval_outputs(&self, s: &State, f: &Vector, uqs: Option<&Vector>) -> Vec<f64> {
        let dm = self.frame.dofmap();
        let (u, v, a) = (
            dm.expand_vec(&s.u),
            dm.expand_vec(&s.v),
            dm.expand_vec(&s.a),
        );
        let zero = Vector::zeros(u.len());
        let uq = uqs.map(|x| dm.expand_vec(x));
        self.outputs
            .iter()
            .map(|o| {
                let (uu, vv, aa) = match (o.response, &uq) {
                    (ResponseSpec::QuasiStatic, Some(q)) => (q, &zero, &zero),
                    _ => (&u, &v, &a),
                };
                let val = match o.eval {
                    Eval::Dof { global, quantity } => match quantity {
                        Quantity::Displacement => uu[global],
                        Quantity::Velocity => vv[global],
                        Quantity::Acceleration => aa[global],
                    },
                    Eval::Element { index, component } => {
                        self.frame.element_force(index, uu, vv)[component].1
                    }
                    Eval::Reaction { global } => {
                        let row = |m: &Mat, x: &Vector| {
                            (0..x.len()).map(|j| m[(global, j)] * x[j]).sum::<f64>()
                        };
                        row(&self.global.k, uu) + row(&self.global.c, vv) + row(&self.global.m, aa)
                            - f[global]
                    }
                    Eval::Load { global } => f[global] - self.f_gravity[global],
                };
                o.scale * val
            })
            .collect()
    }
}

// ---------------------------------------------------------------------------------------
// Analyses
// ---------------------------------------------------------------------------------------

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

fn lab_reference(
    ctx: &CaseContext,
    lab: &LabReferenceSpec,
    model: &FrameModel,
    f1: Option<f64>,
) -> Result<Value, CaseError> {
    let f1 = f1.ok_or_else(|| ctx.input_error("lab_reference", "the model has no mode"))?;
    let frame = &model.frame;
    let pi = std::f64::consts::PI;
    let (f_lab, f_exact, formula, inputs) = match lab.formula {
        LabFormula::TorsionalSingleRotor => {
            let mut inertia = None;
            let mut kt = None;
            for e in frame.elements() {
                match e.kind {
                    ElementKind::Mass { rotary_inertia, .. } => {
                        inertia = Some(inertia.map_or(rotary_inertia, |x: f64| x + rotary_inertia))
                    }
                    ElementKind::SpringDamper {
                        stiffness,
                        action: SpringAction::OnDof(Dof::Rotz),
                        ..
                    } => kt = Some(kt.map_or(stiffness, |x: f64| x + stiffness)),
                    _ => {}
                }
            }
            let (i, k) = match (inertia, kt) {
                (Some(i), Some(k)) if i > 0.0 => (i, k),
                _ => return Err(ctx.input_error("lab_reference.formula", "\"torsional_single_rotor\" needs a point mass with rotary_inertia > 0 and a ROTZ spring_damper")),
            };
            let t = 2.0 * pi * (i / k).sqrt();
            (
                1.0 / t,
                1.0 / t,
                "T = 2π√(I/K_t)",
                json!({"rotary_inertia": i, "torsional_stiffness": k, "period_s": t}),
            )
        }
        formula => {
            let beams: Vec<(f64, f64, f64, f64, f64)> = frame
                .elements()
                .iter()
                .filter_map(|e| match e.kind {
                    ElementKind::Beam {
                        nodes,
                        youngs_modulus,
                        area,
                        inertia,
                        density,
                    } => {
                        let p =
                            |id: usize| frame.nodes()[frame.node_position(id).expect("validated")];
                        let (a, b) = (p(nodes[0]), p(nodes[1]));
                        Some((
                            (b.x - a.x).hypot(b.y - a.y),
                            youngs_modulus,
                            area,
                            inertia,
                            density,
                        ))
                    }
                    _ => None,
                })
                .collect();
            let first = *beams.first().ok_or_else(|| {
                ctx.input_error(
                    "lab_reference.formula",
                    "the shaft formulas need beam elements",
                )
            })?;
            let same = |x: f64, y: f64| (x - y).abs() <= 1e-12 * x.abs().max(y.abs());
            if beams.iter().any(|b| {
                !(same(b.1, first.1)
                    && same(b.2, first.2)
                    && same(b.3, first.3)
                    && same(b.4, first.4))
            }) || first.4 <= 0.0
            {
                return Err(ctx.input_error(
                    "lab_reference.formula",
                    "the shaft formulas need uniform beams (same E, A, I) with density > 0",
                ));
            }
            let l: f64 = beams.iter().map(|b| b.0).sum();
            let (e, a, i, rho) = (first.1, first.2, first.3, first.4);
            let root = (e * i / (rho * a)).sqrt();
            match formula {
                LabFormula::WhirlingSimplySupported => {
                    let w = rho * a * 9.81;
                    let ds = 5.0 * w * l.powi(4) / (384.0 * e * i);
                    let nc = 0.4985 / (ds / 1.27).sqrt() * 60.0;
                    (
                        nc / 60.0,
                        pi / (2.0 * l * l) * root,
                        "N_c = 0.4985/√(δ_s/1.27)·60 rpm, δ_s = 5wL⁴/(384EI)",
                        json!({"length": l, "E": e, "A": a, "I": i, "density": rho, "static_deflection_m": ds, "critical_speed_rpm": nc}),
                    )
                }
                LabFormula::CriticalFixedFixed | LabFormula::CriticalFixedPinned => {
                    let (kdef, exact) = if formula == LabFormula::CriticalFixedFixed {
                        (3.56, 22.3733)
                    } else {
                        (2.45, 15.4182)
                    };
                    let kc = lab.coefficient.unwrap_or(kdef);
                    check_pos_max(ctx, "lab_reference.coefficient", kc, 100.0, "")?;
                    (
                        kc / (l * l) * root,
                        exact / (2.0 * pi * l * l) * root,
                        "f = K/L²·√(EI/(Aρ))",
                        json!({"length": l, "E": e, "A": a, "I": i, "density": rho, "K": kc}),
                    )
                }
                LabFormula::TorsionalSingleRotor => unreachable!("handled above"),
            }
        }
    };
    Ok(json!({
        "formula": formula,
        "inputs": inputs,
        "lab_hz": f_lab,
        "beam_theory_hz": f_exact,
        "fe_mode1_hz": f1,
        "fe_vs_lab_rel_diff": (f1 - f_lab) / f_lab,
        "fe_vs_beam_theory_rel_diff": (f1 - f_exact) / f_exact,
    }))
}

// ---------------------------------------------------------------------------------------
// Output
// ---------------------------------------------------------------------------------------

fn frame_cells(frame: &Frame) -> (Vec<[f64; 3]>, Vec<usize>, Vec<f64>, Vec<f64>) {
    let points = frame.nodes().iter().map(|n| [n.x, n.y, 0.0]).collect();
    let mut conn = Vec::new();
    let mut ids = Vec::new();
    let mut kinds = Vec::new();
    for e in frame.elements() {
        let (nodes, kind) = match &e.kind {
            ElementKind::Beam { nodes, .. } => (nodes, 0.0),
            ElementKind::SpringDamper { nodes, .. } => (nodes, 1.0),
            ElementKind::Mass { .. } => continue,
        };
        let (a, b) = (
            frame.node_position(nodes[0]).expect("validated"),
            frame.node_position(nodes[1]).expect("validated"),
        );
        if a != b {
            conn.extend([a, b]);
            ids.push(e.id as f64);
            kinds.push(kind);
        }
    }
    (points, conn, ids, kinds)
}

fn write_frame_vtu(
    path: &std::path::Path,
    frame: &Frame,
    u: &Vector,
) -> Result<(), output::OutputError> {
    let (points, conn, ids, kinds) = frame_cells(frame);
    let disp: Vec<[f64; 3]> = (0..frame.nodes().len())
        .map(|i| [u[3 * i], u[3 * i + 1], 0.0])
        .collect();
    let rot: Vec<f64> = (0..frame.nodes().len()).map(|i| u[3 * i + 2]).collect();
    let cells = output::Cells {
        cell_type: output::CellType::Line2,
        connectivity: &conn,
    };
    output::write_vtu(
        path,
        &points,
        &cells,
        &[
            output::Field::Vector {
                name: "displacement",
                values: &disp,
            },
            output::Field::Scalar {
                name: "ROTZ",
                values: &rot,
            },
        ],
        &[
            output::Field::Scalar {
                name: "element_id",
                values: &ids,
            },
            output::Field::Scalar {
                name: "element_type",
                values: &kinds,
            },
        ],
    )
}

/// Run a `frame2d` case: parse, analyse, write `history.csv` (+ `history_reduced.csv`),
/// `summary.json`, `frame.pvd` + `frame_NNNN.vtu`, `mode_N.vtu`.
pub fn run_frame2d(ctx: &CaseContext, text: &str) -> Result<CaseOutcome, CaseError> {
    let start = Instant::now();
    let case = parse_frame2d(ctx, text)?;
    let model = build_frame_model(ctx, &case)?;
    let res = analyse_frame(ctx, &case, &model)?;

    let staged =
        output::StagedDir::new(&ctx.out_dir).map_err(|e| output_err(ctx, &ctx.out_dir, e))?;
    let dir = staged.path().to_path_buf();
    let oe = |e| output_err(ctx, &ctx.out_dir, e);
    let step_ends: Vec<f64> = model
        .history
        .as_ref()
        .map(|h| h.steps().iter().map(|s| s.end_time).collect())
        .unwrap_or_default();
    let primary = res.full.as_ref().or(res.reduced.as_ref());
    if let Some(p) = primary {
        output::write_csv(&dir.join("history.csv"), &p.history.names, &p.history.rows)
            .map_err(oe)?;
        let every = case.transient.as_ref().map_or(0, |t| t.frame_every);
        if every > 0 {
            let mut entries = Vec::new();
            for (k, u) in p.displacements.iter().enumerate().step_by(every) {
                let file = format!("frame_{:04}.vtu", entries.len());
                write_frame_vtu(
                    &dir.join(&file),
                    &model.frame,
                    &model.frame.dofmap().expand_vec(u),
                )
                .map_err(oe)?;
                entries.push((p.history.rows[k][0], file));
            }
            output::write_pvd(&dir.join("frame.pvd"), &entries).map_err(oe)?;
        }
    }
    if let (Some(_), Some(r)) = (&res.full, &res.reduced) {
        output::write_csv(
            &dir.join("history_reduced.csv"),
            &r.history.names,
            &r.history.rows,
        )
        .map_err(oe)?;
    }
    for (j, s) in res.shapes.iter().enumerate() {
        write_frame_vtu(&dir.join(format!("mode_{}.vtu", j + 1)), &model.frame, s).map_err(oe)?;
    }

    let mut summary = serde_json::Map::new();
    summary.insert("case".into(), json!(case.name));
    summary.insert("model".into(), json!("frame2d"));
    if let Some(d) = &case.description {
        summary.insert("description".into(), json!(d));
    }
    summary.insert(
        "dofs".into(),
        json!({"total": model.frame.ndof(), "free": model.frame.dofmap().nfree()}),
    );
    if let Some(b) = &model.braking {
        let mut m = serde_json::Map::new();
        m.insert("pitch_moment".into(), json!(b.pitch_moment));
        for (k, v) in &b.details {
            m.insert(k.clone(), json!(v));
        }
        summary.insert("braking".into(), Value::Object(m));
    }
    if !model.derived.values.is_empty() {
        summary.insert(
            "derived_inputs".into(),
            Value::Object(
                model
                    .derived
                    .values
                    .iter()
                    .map(|(k, v)| (k.clone(), json!(v)))
                    .collect(),
            ),
        );
    }
    if let Some(t) = &case.transient {
        let nm = newmark_from(ctx, t.integrator, t.amplitude_decay, t.gamma, t.beta)?;
        let mut tr = serde_json::Map::new();
        tr.insert(
            "method".into(),
            json!(format!("{:?}", t.method).to_lowercase()),
        );
        tr.insert(
            "newmark".into(),
            json!({"gamma": nm.gamma, "beta": nm.beta}),
        );
        tr.insert(
            "initial".into(),
            json!(format!("{:?}", t.initial).to_lowercase()),
        );
        if let Some(f) = &res.full {
            tr.insert(
                "full".into(),
                json!({"statistics": f.history.statistics(&step_ends), "seconds": f.seconds}),
            );
        }
        if let Some(r) = &res.reduced {
            tr.insert(
                "reduced".into(),
                json!({"statistics": r.history.statistics(&step_ends), "seconds": r.seconds}),
            );
        }
        if let (Some(f), Some(r)) = (&res.full, &res.reduced) {
            let (per, _) = f.history.max_difference(&r.history);
            tr.insert(
                "guyan_vs_full".into(),
                json!({
                    "max_rel_displacement_difference": res.guyan_rel_diff,
                    "max_abs_difference_per_output": Value::Object(per.into_iter().map(|(k, v)| (k, json!(v))).collect()),
                }),
            );
        }
        summary.insert("transient".into(), Value::Object(tr));
    }
    if case.modal.is_some() {
        let shapes: Vec<Value> = res
            .shapes
            .iter()
            .map(|s| {
                Value::Array(
                    model.frame.nodes().iter().enumerate().map(|(i, n)| json!({"node": n.id, "UX": s[3 * i], "UY": s[3 * i + 1], "ROTZ": s[3 * i + 2]})).collect(),
                )
            })
            .collect();
        summary.insert(
            "modal".into(),
            json!({
                "frequencies_hz": res.frequencies_hz,
                "mode_shapes_mass_normalised": shapes,
                "damped_modes": res.damped.iter().map(|(f, z, fd)| json!({"natural_hz": f, "damping_ratio": z, "damped_hz": fd})).collect::<Vec<_>>(),
                "damped_basis": res.damped_basis,
                "overdamped_real_roots": res.overdamped_roots,
                "seconds": res.modal_seconds,
            }),
        );
    }
    if let Some(l) = &res.lab {
        summary.insert("lab_reference".into(), l.clone());
    }
    summary.insert("seconds_total".into(), json!(start.elapsed().as_secs_f64()));
    output::write_json(&dir.join("summary.json"), &Value::Object(summary)).map_err(oe)?;
    let out_dir = staged
        .commit()
        .map_err(|e| output_err(ctx, &ctx.out_dir, e))?;

    let mut metrics = Vec::new();
    for (j, f) in res.frequencies_hz.iter().take(2).enumerate() {
        metrics.push((format!("mode{}_hz", j + 1), *f));
    }
    for (j, d) in res.damped.iter().take(2).enumerate() {
        metrics.push((format!("zeta{}", j + 1), d.1));
    }
    if let Some(p) = primary {
        for (j, name) in p.history.names.iter().enumerate().skip(1).take(2) {
            let peak = p
                .history
                .column(j)
                .fold(0.0_f64, |a, b| if b.abs() > a.abs() { b } else { a });
            metrics.push((format!("{name}_peak"), peak));
        }
    }
    if let Some(d) = res.guyan_rel_diff {
        metrics.push(("guyan_vs_full_rel".into(), d));
    }
    if let Some(l) = &res.lab {
        metrics.push((
            "fe_vs_lab_rel".into(),
            l["fe_vs_lab_rel_diff"].as_f64().unwrap_or(f64::NAN),
        ));
    }
    Ok(CaseOutcome {
        name: case.name,
        model: "frame2d".into(),
        out_dir,
        metrics,
    })
}
