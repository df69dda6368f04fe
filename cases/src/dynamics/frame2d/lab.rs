//! `[lab_reference]`: the first mode of a `frame2d` model compared with a lab-manual
//! formula evaluated from the model itself.

use super::super::common::*;
use super::model::FrameModel;
use super::schema::*;
use crate::{CaseContext, CaseError};
use serde_json::{json, Value};
use solver::dynamics::{Dof, ElementKind, SpringAction};

pub(super) fn lab_reference(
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
