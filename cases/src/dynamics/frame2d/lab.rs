//! `[lab_reference]`: the first mode of a `frame2d` model compared with a lab-manual
//! formula evaluated from the model itself.

use super::model::FrameModel;
use super::schema::*;
use crate::parse::check_pos_max;
use crate::{CaseContext, CaseError};
use dynamics::{Dof, ElementKind, Frame, SpringAction};
use serde::Serialize;

/// Mode 1 of the model against a lab-manual formula and the exact beam-theory value
/// (`summary.json` → `lab_reference`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LabComparison {
    pub formula: &'static str,
    pub inputs: LabInputs,
    pub lab_hz: f64,
    pub beam_theory_hz: f64,
    pub fe_mode1_hz: f64,
    /// (f_FE − f_lab) / f_lab.
    pub fe_vs_lab_rel_diff: f64,
    /// (f_FE − f_beam) / f_beam.
    pub fe_vs_beam_theory_rel_diff: f64,
}

/// The model values a lab formula was evaluated with (SI units).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum LabInputs {
    /// `T = 2π√(I/K_t)`.
    Torsional {
        rotary_inertia: f64,
        torsional_stiffness: f64,
        period_s: f64,
    },
    /// Whirling of a simply supported shaft under its own weight.
    Whirling {
        length: f64,
        #[serde(rename = "E")]
        e: f64,
        #[serde(rename = "A")]
        a: f64,
        #[serde(rename = "I")]
        i: f64,
        density: f64,
        static_deflection_m: f64,
        critical_speed_rpm: f64,
    },
    /// `f = K/L²·√(EI/(Aρ))`.
    Critical {
        length: f64,
        #[serde(rename = "E")]
        e: f64,
        #[serde(rename = "A")]
        a: f64,
        #[serde(rename = "I")]
        i: f64,
        density: f64,
        #[serde(rename = "K")]
        k: f64,
    },
}

/// A lab formula's result: (f_lab, f_beam-theory) in Hz, the formula and its inputs.
type LabValue = (f64, f64, &'static str, LabInputs);

/// Evaluate the `[lab_reference]` formula from the model and compare mode 1 (`f1`) with it.
pub(super) fn lab_reference(
    ctx: &CaseContext,
    lab: &LabReferenceSpec,
    model: &FrameModel,
    f1: Option<f64>,
) -> Result<LabComparison, CaseError> {
    let f1 = f1.ok_or_else(|| ctx.input_error("lab_reference", "the model has no mode"))?;
    let (f_lab, f_exact, formula, inputs) = match lab.formula {
        LabFormula::TorsionalSingleRotor => torsional_rotor(ctx, &model.frame)?,
        formula => shaft(ctx, lab, formula, uniform_shaft(ctx, &model.frame)?)?,
    };
    Ok(LabComparison {
        formula,
        inputs,
        lab_hz: f_lab,
        beam_theory_hz: f_exact,
        fe_mode1_hz: f1,
        fe_vs_lab_rel_diff: (f1 - f_lab) / f_lab,
        fe_vs_beam_theory_rel_diff: (f1 - f_exact) / f_exact,
    })
}

/// Single rotor on a torsional spring: `T = 2π√(I/K_t)` with I the summed rotary inertia
/// of the point masses and K_t the summed ROTZ spring stiffness (lab and exact agree).
fn torsional_rotor(ctx: &CaseContext, frame: &Frame) -> Result<LabValue, CaseError> {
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
    let t = 2.0 * std::f64::consts::PI * (i / k).sqrt();
    let inputs = LabInputs::Torsional {
        rotary_inertia: i,
        torsional_stiffness: k,
        period_s: t,
    };
    Ok((1.0 / t, 1.0 / t, "T = 2π√(I/K_t)", inputs))
}

/// A uniform shaft: total beam length L and the common E, A, I, ρ of its beams.
struct Shaft {
    l: f64,
    e: f64,
    a: f64,
    i: f64,
    rho: f64,
}

/// The shaft the beams of `frame` form; all must share E, A, I and ρ, with ρ > 0.
fn uniform_shaft(ctx: &CaseContext, frame: &Frame) -> Result<Shaft, CaseError> {
    // (length, E, A, I, ρ) per beam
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
                let p = |id: usize| frame.nodes()[frame.node_position(id).expect("validated")];
                let (a, b) = (p(nodes[0]), p(nodes[1]));
                let length = (b.x - a.x).hypot(b.y - a.y);
                Some((length, youngs_modulus, area, inertia, density))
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
        !(same(b.1, first.1) && same(b.2, first.2) && same(b.3, first.3) && same(b.4, first.4))
    }) || first.4 <= 0.0
    {
        return Err(ctx.input_error(
            "lab_reference.formula",
            "the shaft formulas need uniform beams (same E, A, I) with density > 0",
        ));
    }
    Ok(Shaft {
        l: beams.iter().map(|b| b.0).sum(),
        e: first.1,
        a: first.2,
        i: first.3,
        rho: first.4,
    })
}

/// The shaft formulas (whirling, critical speed fixed–fixed / fixed–pinned) and the exact
/// Euler–Bernoulli first frequency `f = (βL)²/(2π L²)·√(EI/(ρA))` they approximate.
fn shaft(
    ctx: &CaseContext,
    lab: &LabReferenceSpec,
    formula: LabFormula,
    s: Shaft,
) -> Result<LabValue, CaseError> {
    let pi = std::f64::consts::PI;
    let Shaft { l, e, a, i, rho } = s;
    let root = (e * i / (rho * a)).sqrt();
    if formula == LabFormula::WhirlingSimplySupported {
        let w = rho * a * 9.81;
        let ds = 5.0 * w * l.powi(4) / (384.0 * e * i);
        let nc = 0.4985 / (ds / 1.27).sqrt() * 60.0;
        let inputs = LabInputs::Whirling {
            length: l,
            e,
            a,
            i,
            density: rho,
            static_deflection_m: ds,
            critical_speed_rpm: nc,
        };
        return Ok((
            nc / 60.0,
            pi / (2.0 * l * l) * root,
            "N_c = 0.4985/√(δ_s/1.27)·60 rpm, δ_s = 5wL⁴/(384EI)",
            inputs,
        ));
    }
    // (βL)² of the first mode: 22.3733 fixed–fixed, 15.4182 fixed–pinned
    let (kdef, exact) = if formula == LabFormula::CriticalFixedFixed {
        (3.56, 22.3733)
    } else {
        (2.45, 15.4182)
    };
    let kc = lab.coefficient.unwrap_or(kdef);
    check_pos_max(ctx, "lab_reference.coefficient", kc, 100.0, "")?;
    let inputs = LabInputs::Critical {
        length: l,
        e,
        a,
        i,
        density: rho,
        k: kc,
    };
    Ok((
        kc / (l * l) * root,
        exact / (2.0 * pi * l * l) * root,
        "f = K/L²·√(EI/(Aρ))",
        inputs,
    ))
}
