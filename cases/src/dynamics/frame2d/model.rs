//! Building the solver model of a `frame2d` case: nodes and elements (incl. generated
//! beam lines), constraints, assembled matrices, derived inputs, load steps, and the
//! output (history column) definitions with their evaluation.
//!
//! [`build_frame_model`] runs the steps in order: `frame_of` (nodes, elements,
//! constraints → a validated [`Frame`]), the assembly and its free-DOF restriction,
//! `derived_inputs` (`pitch_moment`, `curb_force`), `load_steps_of` (load steps on
//! channels = loaded global DOFs) and `output_defs` (history columns).

use super::super::common::*;
use super::super::vehicle::BrakingResult;
use super::schema::*;
use crate::parse::check_range;
use crate::{CaseContext, CaseError};
use dynamics::frame::{DofMap, Matrices, Node};
use dynamics::loads::GridPoint;
use dynamics::{
    Dof, DynError, Element, ElementKind, Frame, LoadHistory, LoadStep, Mat, SpringAction, State,
    Vector,
};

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

/// Validate and assemble a frame case.
pub fn build_frame_model(ctx: &CaseContext, case: &Frame2dCase) -> Result<FrameModel, CaseError> {
    check_range(ctx, "gravity", case.gravity, 0.0, 100.0, "m/s²")?;
    let frame = frame_of(ctx, case)?;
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
    let (braking, derived) = derived_inputs(ctx, case, &frame)?;
    let (history, channels) = load_steps_of(ctx, case, &frame, &derived)?;
    check_frame_files(ctx, case, history.as_ref())?;
    let outputs = output_defs(ctx, case, &frame)?;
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

/// Refuse a `frame_every` that would write more than [`MAX_FILES`] files: ⌈(n+1)/k⌉
/// `frame_NNNN.vtu` for n steps, plus `frame.pvd`, the mode shapes and the tables.
fn check_frame_files(
    ctx: &CaseContext,
    case: &Frame2dCase,
    history: Option<&LoadHistory>,
) -> Result<(), CaseError> {
    let (Some(t), Some(h)) = (&case.transient, history) else {
        return Ok(());
    };
    if t.frame_every == 0 {
        return Ok(());
    }
    let (steps, _) = count_steps(h.steps());
    let frames = ((steps + 1.0) / t.frame_every as f64).ceil();
    let modes = case.modal.as_ref().map_or(0, |m| m.modes) as f64;
    let why = format!(
        "{frames:.0} frame_NNNN.vtu for {steps:.0} steps every {} steps, plus {modes:.0} mode shapes; \
         raise frame_every, or 0 for no series",
        t.frame_every
    );
    check_file_budget(ctx, "transient.frame_every", frames + modes + 4.0, &why)
}

/// Nodes, elements and constraints of a case as a validated [`Frame`] with at least one
/// free DOF; solver errors are reported under the key of the offending entry.
fn frame_of(ctx: &CaseContext, case: &Frame2dCase) -> Result<Frame, CaseError> {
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
        beam_line(
            ctx,
            &format!("beam_lines[{i}]"),
            bl,
            &mut nodes,
            &mut elements,
        )?;
    }
    for (i, e) in case.elements.iter().enumerate() {
        elements.push(element_of(ctx, &format!("elements[{i}]"), e)?);
    }
    let constraints = constraints_of(ctx, case)?;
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
    let frame = Frame::new(nodes, elements, &constraints)
        .map_err(|e| dyn_err(ctx, &frame_error_key(case, &e), e))?;
    if frame.dofmap().nfree() == 0 {
        return Err(ctx.input_error("constraints", "every DOF is constrained: nothing to solve"));
    }
    Ok(frame)
}

/// The nodes and beams of one `[[beam_lines]]` entry (at `key`), appended.
fn beam_line(
    ctx: &CaseContext,
    key: &str,
    bl: &BeamLineSpec,
    nodes: &mut Vec<Node>,
    elements: &mut Vec<Element>,
) -> Result<(), CaseError> {
    crate::parse::check_count(
        ctx,
        &format!("{key}.divisions"),
        bl.divisions,
        1,
        10_000,
        "",
    )?;
    let (a, inertia) = section(ctx, key, bl.area, bl.inertia, bl.diameter)?;
    check_beam_material(ctx, key, bl.youngs_modulus, bl.density)?;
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
    Ok(())
}

/// The solver element of one `[[elements]]` entry (at `key`).
fn element_of(ctx: &CaseContext, key: &str, e: &ElementSpec) -> Result<Element, CaseError> {
    let (id, kind) = match e {
        ElementSpec::Beam(b) => {
            let (area, inertia) = section(ctx, key, b.area, b.inertia, b.diameter)?;
            check_beam_material(ctx, key, b.youngs_modulus, b.density)?;
            let kind = ElementKind::Beam {
                nodes: b.nodes,
                youngs_modulus: b.youngs_modulus,
                area,
                inertia,
                density: b.density,
            };
            (b.id, kind)
        }
        ElementSpec::SpringDamper(s) => {
            let action = if s.action.eq_ignore_ascii_case("axial") {
                SpringAction::Axial
            } else {
                SpringAction::OnDof(Dof::parse(&s.action).ok_or_else(|| {
                    ctx.input_error(
                        format!("{key}.action"),
                        format!(
                            "\"{}\" is not allowed; use \"axial\", \"UX\", \"UY\" or \"ROTZ\"",
                            s.action
                        ),
                    )
                })?)
            };
            let kind = ElementKind::SpringDamper {
                nodes: s.nodes,
                stiffness: s.stiffness,
                damping: s.damping,
                action,
            };
            (s.id, kind)
        }
        ElementSpec::Mass(m) => {
            let kind = ElementKind::Mass {
                node: m.node,
                mass: m.mass,
                rotary_inertia: m.rotary_inertia,
            };
            (m.id, kind)
        }
    };
    Ok(Element { id, kind })
}

/// `[[constraints]]` as (node id, DOF) pairs; `"ALL"` expands to the three DOFs.
fn constraints_of(ctx: &CaseContext, case: &Frame2dCase) -> Result<Vec<(usize, Dof)>, CaseError> {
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
    Ok(constraints)
}

/// The case-file key a [`Frame::new`] error belongs to: the element entry and field it
/// names, else the table concerned.
fn frame_error_key(case: &Frame2dCase, e: &DynError) -> String {
    let position = |id: usize| case.elements.iter().position(|x| x.id() == id);
    let elem_key = |id: usize, field: &str| match position(id) {
        Some(i) => format!("elements[{i}].{field}"),
        None => "beam_lines".to_string(),
    };
    match e {
        DynError::UnknownNodeRef { .. } => "constraints".to_string(),
        DynError::DuplicateNode { .. } => "nodes".to_string(),
        DynError::BadProperty { element, what, .. } => elem_key(*element, what),
        DynError::UnknownNode { element, .. } | DynError::ZeroLength { element, .. } => {
            // a point mass names its one node `node`, the two-node elements `nodes`
            let field = match position(*element).map(|i| &case.elements[i]) {
                Some(ElementSpec::Mass(_)) => "node",
                _ => "nodes",
            };
            elem_key(*element, field)
        }
        _ => "elements".to_string(),
    }
}

/// `[braking]` → `"pitch_moment"`; `[curb]` → `"curb_force"` = (Σ k of the listed
/// spring_dampers) · height.
fn derived_inputs(
    ctx: &CaseContext,
    case: &Frame2dCase,
    frame: &Frame,
) -> Result<(Option<BrakingResult>, Derived), CaseError> {
    let mut derived = Derived::default();
    let braking = derive_braking(ctx, case.braking.as_ref(), &mut derived)?;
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
    Ok((braking, derived))
}

/// `[[load_steps]]` as a load history on channels, one per loaded global DOF (in order of
/// first mention); `None` without load steps (allowed only without `[transient]`).
fn load_steps_of(
    ctx: &CaseContext,
    case: &Frame2dCase,
    frame: &Frame,
    derived: &Derived,
) -> Result<(Option<LoadHistory>, Vec<usize>), CaseError> {
    let mut channels: Vec<usize> = Vec::new();
    let mut steps = Vec::new();
    for (i, ls) in case.load_steps.iter().enumerate() {
        let mut values = Vec::new();
        for (j, l) in ls.loads.iter().enumerate() {
            let key = format!("load_steps[{i}].loads[{j}]");
            let g = loaded_dof(ctx, &key, frame, l)?;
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
    if steps.is_empty() {
        if case.transient.is_some() {
            return Err(ctx.input_error(
                "load_steps",
                "a [transient] analysis needs at least one [[load_steps]] (end time and time step)",
            ));
        }
        return Ok((None, channels));
    }
    let history = super::super::common::load_history(ctx, channels.len(), steps)?;
    Ok((Some(history), channels))
}

/// The global DOF of a nodal load (at `key`); it must exist and be free.
fn loaded_dof(
    ctx: &CaseContext,
    key: &str,
    frame: &Frame,
    l: &NodalLoadSpec,
) -> Result<usize, CaseError> {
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
    Ok(g)
}

/// `[[outputs]]` resolved against the frame, with unique, CSV-safe names.
fn output_defs(
    ctx: &CaseContext,
    case: &Frame2dCase,
    frame: &Frame,
) -> Result<Vec<OutputDef>, CaseError> {
    let mut outputs: Vec<OutputDef> = Vec::new();
    for (i, o) in case.outputs.iter().enumerate() {
        let key = format!("outputs[{i}]");
        let def = output_def(ctx, &key, frame, o)?;
        let name = &def.name;
        if name.is_empty() || name.contains(',') || name.contains('"') || name == "time" {
            return Err(ctx.input_error(format!("{key}.name"), format!("\"{name}\": output names must be non-empty, not \"time\", without commas or quotes")));
        }
        if outputs.iter().any(|x| &x.name == name) {
            return Err(ctx.input_error(
                format!("{key}.name"),
                format!("output name \"{name}\" is used twice"),
            ));
        }
        if !def.scale.is_finite() {
            return Err(ctx.input_error(format!("{key}.scale"), "must be a finite number"));
        }
        outputs.push(def);
    }
    Ok(outputs)
}

/// One `[[outputs]]` entry (at `key`) resolved to what it evaluates.
fn output_def(
    ctx: &CaseContext,
    key: &str,
    frame: &Frame,
    o: &OutputSpec,
) -> Result<OutputDef, CaseError> {
    let node_dof = |node: usize, dof: &str| -> Result<usize, CaseError> {
        let d = parse_dof(ctx, &format!("{key}.dof"), dof)?;
        frame.global_dof(node, d).ok_or_else(|| {
            ctx.input_error(format!("{key}.node"), format!("node {node} does not exist"))
        })
    };
    let def = |name: &String, eval, response, scale| OutputDef {
        name: name.clone(),
        eval,
        response,
        scale,
    };
    Ok(match o {
        OutputSpec::Dof(d) => {
            let global = node_dof(d.node, &d.dof)?;
            if d.response == ResponseSpec::QuasiStatic && d.quantity != Quantity::Displacement {
                return Err(ctx.input_error(
                    format!("{key}.quantity"),
                    "a quasi-static response has no velocity or acceleration",
                ));
            }
            let eval = Eval::Dof {
                global,
                quantity: d.quantity,
            };
            def(&d.name, eval, d.response, d.scale)
        }
        OutputSpec::Element(e) => {
            let (index, component) = element_component(ctx, key, frame, e)?;
            let eval = Eval::Element { index, component };
            def(&e.name, eval, e.response, e.scale)
        }
        OutputSpec::Reaction(r) => {
            let global = node_dof(r.node, &r.dof)?;
            if frame.dofmap().to_free[global].is_some() {
                return Err(ctx.input_error(
                    format!("{key}.dof"),
                    format!(
                        "{} is not constrained, so it has no reaction",
                        frame.dof_label(global)
                    ),
                ));
            }
            def(&r.name, Eval::Reaction { global }, r.response, r.scale)
        }
        OutputSpec::Load(l) => {
            let global = node_dof(l.node, &l.dof)?;
            def(
                &l.name,
                Eval::Load { global },
                ResponseSpec::Dynamic,
                l.scale,
            )
        }
    })
}

/// (element index, force component index) of an element output (at `key`).
fn element_component(
    ctx: &CaseContext,
    key: &str,
    frame: &Frame,
    e: &ElementOutputSpec,
) -> Result<(usize, usize), CaseError> {
    let (element, component) = (e.element, &e.component);
    let index = frame.element_position(element).ok_or_else(|| {
        ctx.input_error(
            format!("{key}.element"),
            format!("element {element} does not exist"),
        )
    })?;
    let names = frame.force_component_names(index);
    let comp = names
        .iter()
        .position(|c| c.eq_ignore_ascii_case(component))
        .ok_or_else(|| {
            ctx.input_error(
                format!("{key}.component"),
                if names.is_empty() {
                    format!("element {element} is a point mass and has no force components")
                } else {
                    format!(
                        "\"{component}\" is not a component of element {element}; allowed: {}",
                        names.join(", ")
                    )
                },
            )
        })?;
    Ok((index, comp))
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

    pub(super) fn needs_quasi_static(&self) -> bool {
        self.outputs
            .iter()
            .any(|o| o.response == ResponseSpec::QuasiStatic)
    }

    /// Evaluate every output for a free-DOF state and the global load `f`.
    pub(super) fn eval_outputs(&self, s: &State, f: &Vector, uqs: Option<&Vector>) -> Vec<f64> {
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

#[cfg(test)]
mod tests {
    use super::super::parse_frame2d;
    use super::*;

    fn build_err(elements: &str) -> String {
        let ctx = CaseContext {
            file: "bad.toml".into(),
            out_dir: "unused".into(),
        };
        let text = format!(
            "name = \"f\"\nmodel = \"frame2d\"\n\
             nodes = [{{ id = 1, x = 0.0, y = 0.0 }}, {{ id = 2, x = 0.0, y = 1.0 }}]\n\
             elements = [{elements}]\nconstraints = [{{ node = 1, dofs = [\"ALL\"] }}]\n"
        );
        let case = parse_frame2d(&ctx, text.parse().unwrap()).unwrap();
        match build_frame_model(&ctx, &case) {
            Ok(_) => panic!("accepted: {elements}"),
            Err(e) => e.to_string(),
        }
    }

    /// An unknown node id is reported under the key the element type uses in the file.
    #[test]
    fn unknown_node_key_follows_element_type() {
        let spring = "{ id = 1, type = \"spring_damper\", nodes = [1, 2], stiffness = 1.0 }";
        let msg = build_err(&format!(
            "{spring}, {{ id = 2, type = \"mass\", node = 9, mass = 1.0 }}"
        ));
        assert!(
            msg.contains("elements[1].node") && !msg.contains("elements[1].nodes"),
            "{msg}"
        );
        assert!(msg.contains("node 9"), "{msg}");
        let msg =
            build_err("{ id = 1, type = \"spring_damper\", nodes = [1, 9], stiffness = 1.0 }");
        assert!(msg.contains("elements[0].nodes"), "{msg}");
    }
}
