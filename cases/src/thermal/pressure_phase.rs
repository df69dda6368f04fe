//! The pressure phase of a duty cycle (`kind = "pressure"`, docs/physics.md#pressure-phases):
//! braking by a line-pressure history p(t) instead of a given deceleration.
//!
//! ```text
//!   F = p A_pist                   clamp force of one pad (A_pist: its pistons' area)
//!   T = 2 μ_p F r_e                friction torque of one disc (two pads at r_e)
//!   K1 m a = n T / R               n identical braked discs, tyre rolling radius R
//!   a(t) = G p(t),  G = 2 n μ_p A_pist r_e / (K1 m R)
//!   P = T ω = T V / R = K1 m a V / n      friction power of the modelled disc
//!   q = σ P / (n_f A_p)            as a brake phase, which is this phase with n = 1
//! ```
//!
//! p is linear between the rows of its table and held at the last row, so a is too:
//! each interval is one [`Phase`] with a [`Ramp`], V(τ) = V₀ − a₀τ − (a₁ − a₀)τ²/(2d).
//! The phase ends at `to_kmph` or after `duration`, and in either case when the vehicle
//! stops (V = 0: the flux ends there, the speed never goes negative).

use super::cycle::{CycleVehicle, Phase, PhaseKind, PhaseSpec, Ramp};
use crate::parse::{check_count, check_range};
use crate::{CaseContext, CaseError};

const KMPH: f64 = 3.6;

/// The intervals of pressure phase `i`, starting at `t0` (s into the repetition) at
/// speed `v0` (m/s). Steps are set when the phase gives `steps`, else left 0.
pub fn resolve(
    ctx: &CaseContext,
    i: usize,
    p: &PhaseSpec,
    v: &CycleVehicle,
    t0: f64,
    v0: f64,
) -> Result<Vec<Phase>, CaseError> {
    let key = |k: &str| format!("load.cycle.phases[{i}].{k}");
    if v0 <= 0.0 {
        return Err(ctx.input_error(
            key("kind"),
            "a pressure phase needs the vehicle moving (it is at standstill)",
        ));
    }
    let table = p
        .pressure
        .as_ref()
        .ok_or_else(|| ctx.input_error(key("pressure"), "missing (`[[t, p], …]`, s and Pa)"))?;
    if table.is_empty() {
        return Err(ctx.input_error(key("pressure"), "needs at least one row [t, p]"));
    }
    for (k, &[t, pr]) in table.iter().enumerate() {
        let row = key(&format!("pressure[{k}]"));
        check_range(ctx, &row, t, 0.0, 1e7, "s")?;
        check_range(ctx, &row, pr, 0.0, 1e8, "Pa")?;
        if k == 0 && t != 0.0 {
            return Err(ctx.input_error(
                row,
                format!("the first row is at {t} s: it must be at 0 s (the phase start)"),
            ));
        }
        if k > 0 && t <= table[k - 1][0] {
            return Err(ctx.input_error(
                row,
                format!(
                    "{t} s: the times must increase strictly (the row before is at {} s)",
                    table[k - 1][0]
                ),
            ));
        }
    }
    let required = |k: &str, x: Option<f64>, what: &str| {
        x.ok_or_else(|| ctx.input_error(key(k), format!("missing ({what})")))
    };
    let area = required("piston_area", p.piston_area, "m², the pistons of one pad")?;
    check_range(ctx, &key("piston_area"), area, 1e-6, 0.1, "m²")?;
    let mu = required(
        "pad_friction",
        p.pad_friction,
        "the pad friction coefficient",
    )?;
    check_range(ctx, &key("pad_friction"), mu, 0.05, 1.0, "")?;
    let n = p
        .discs
        .ok_or_else(|| ctx.input_error(key("discs"), "missing (the discs braked at p)"))?;
    check_count(ctx, &key("discs"), n, 1, 64, " discs")?;
    let (target, limit) = match (p.to_kmph, p.duration) {
        (Some(v2), None) => {
            check_range(ctx, &key("to_kmph"), v2, 0.0, 500.0, "km/h")?;
            if v2 / KMPH >= v0 {
                return Err(ctx.input_error(
                    key("to_kmph"),
                    format!(
                        "{v2} km/h: a pressure phase must end below its start speed {:.6} km/h",
                        v0 * KMPH
                    ),
                ));
            }
            (v2 / KMPH, f64::INFINITY)
        }
        (None, Some(d)) => {
            check_range(ctx, &key("duration"), d, 1e-6, 1e7, "s")?;
            (0.0, d)
        }
        _ => {
            return Err(ctx.input_error(
                key("duration"),
                "a pressure phase needs `to_kmph` or `duration` (one of them)",
            ))
        }
    };
    let n = n as f64;
    let gain = 2.0 * n * mu * area * v.effective_radius / (v.k1 * v.mass * v.rolling_radius);
    let flux_per_av = v.partition * v.k1 * v.mass / (n * v.faces * v.swept_area);
    let mut out: Vec<Phase> = Vec::new();
    let mut speed = v0;
    for (k, &[tk, pk]) in table.iter().enumerate() {
        if tk >= limit {
            break;
        }
        let a0 = gain * pk;
        let (t_next, a_next) = match table.get(k + 1) {
            Some(&[t1, p1]) => (t1, gain * p1),
            None => (f64::INFINITY, a0),
        };
        let slope = if t_next.is_finite() {
            (a_next - a0) / (t_next - tk)
        } else {
            0.0
        };
        let span = t_next.min(limit) - tk;
        let left = speed - target;
        let crossing = if span.is_infinite() {
            if a0 <= 0.0 {
                return Err(ctx.input_error(
                    key("pressure"),
                    format!(
                        "the speed never reaches {:.6} km/h: the pressure after the last row \
                         ({pk} Pa) does not brake; give `duration` or a higher pressure",
                        target * KMPH
                    ),
                ));
            }
            Some(left / a0)
        } else if speed - a0 * span - 0.5 * slope * span * span <= target {
            // the smaller root of slope τ²/2 + a₀τ − (V − V₂) = 0, without cancellation
            let disc = (a0 * a0 + 2.0 * slope * left).max(0.0);
            Some((2.0 * left / (a0 + disc.sqrt())).min(span))
        } else {
            None
        };
        let tau = crossing.unwrap_or(span);
        let a1 = a0 + slope * tau;
        let v1 = match crossing {
            Some(_) => target,
            None => speed - a0 * tau - 0.5 * slope * tau * tau,
        };
        let power = |a: f64, vv: f64| v.k1 * v.mass * a * vv / n;
        out.push(Phase {
            repetition: 1,
            phase: i,
            kind: PhaseKind::Pressure,
            start: t0 + tk,
            end: t0 + tk + tau,
            duration: tau,
            speed_start: speed,
            speed_end: v1,
            power_start: power(a0, speed),
            power_end: power(a1, v1),
            flux_start: flux_per_av * a0 * speed,
            flux_end: flux_per_av * a1 * v1,
            steps: 0,
            ramp: Some(Ramp {
                a_start: a0,
                a_end: a1,
                flux_per_av,
            }),
        });
        speed = v1;
        if crossing.is_some() {
            break;
        }
    }
    if let Some(steps) = p.steps {
        let total = out.last().map_or(0.0, |q| q.end) - t0;
        for q in &mut out {
            q.steps = ((steps as f64 * (q.end - q.start) / total).round() as usize).max(1);
        }
    }
    Ok(out)
}
