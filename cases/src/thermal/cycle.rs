//! Duty cycles of the vehicle load (`[load.cycle]`, docs/physics.md#duty-cycles): a
//! sequence of phases, repeated, each with its speed history V(t) and braking power P(t).
//!
//! ```text
//!   brake       V(t) = V₀ − a (t − t₀)     P = K1 m a V(t)        until V = V₂
//!   accelerate  V(t) = V₀ + a (t − t₀)     P = 0                  until V = V₂
//!   hold        V = V₀                     P = 0                  a duration
//!   cool        V = 0                      P = 0                  a duration
//!   drag        V = V₀ > 0                 P given, or m g V G/√(1 + G²) for a gradient G
//!   pressure    a(t) = G p(t), V̇ = −a      P = K1 m a V / n       until V = V₂, 0, or a duration
//!   q(t) = σ P(t) / (n_f A_p)              flux into one friction face
//! ```
//!
//! P is linear in t within a phase, so the whole cycle's flux is a piecewise-linear table
//! with a step at each phase boundary, and each phase is integrated as its own uniform
//! time segment (the solver restarts at phase boundaries, so a step in the flux never
//! falls inside a time step). A pressure phase ([`super::pressure_phase`]) is the
//! exception: between two rows of its line-pressure table a(t) is linear, V(t) quadratic
//! and P(t) cubic; each table interval is its own [`Phase`] carrying a [`Ramp`], whose
//! flux and speed are evaluated exactly.

use super::load::TimeShape;
use crate::parse::{check_count, check_positive, check_range};
use crate::{CaseContext, CaseError};
use serde::{Deserialize, Serialize};

/// `[load.cycle]`: phases, repeated `repeat` times.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CycleSpec {
    /// repetitions of the phase list, default 1
    #[serde(default = "d_repeat")]
    pub repeat: usize,
    #[serde(deserialize_with = "crate::parse::tables")]
    pub phases: Vec<PhaseSpec>,
}
fn d_repeat() -> usize {
    1
}

/// `load.cycle.phases[i].kind`
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum PhaseKind {
    Brake,
    Accelerate,
    Hold,
    Cool,
    Drag,
    Pressure,
}

impl PhaseKind {
    /// The keys each kind takes besides `kind`, `from_kmph` and `steps`.
    fn keys(self) -> &'static [&'static str] {
        match self {
            PhaseKind::Brake => &["to_kmph", "deceleration"],
            PhaseKind::Accelerate => &["to_kmph", "acceleration"],
            PhaseKind::Hold | PhaseKind::Cool => &["duration", "until"],
            PhaseKind::Drag => &["duration", "until", "power", "gradient"],
            PhaseKind::Pressure => &[
                "to_kmph",
                "duration",
                "pressure",
                "piston_area",
                "pad_friction",
                "discs",
            ],
        }
    }
}

/// One `[[load.cycle.phases]]` table (the keys allowed depend on `kind`).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseSpec {
    pub kind: PhaseKind,
    /// km/h; if given, must equal the speed the previous phase ends at
    pub from_kmph: Option<f64>,
    /// km/h, the end speed of a brake or accelerate phase
    pub to_kmph: Option<f64>,
    /// m/s², default `load.deceleration`
    pub deceleration: Option<f64>,
    /// m/s²
    pub acceleration: Option<f64>,
    /// s
    pub duration: Option<f64>,
    /// s since the start of the repetition: the phase lasts until then
    pub until: Option<f64>,
    /// W, braking power of a drag phase (at the brake, before the partition)
    pub power: Option<f64>,
    /// road gradient of a drag phase, rise over horizontal run (0.08 = 8 %)
    pub gradient: Option<f64>,
    /// line pressure of a pressure phase, `[[t, p], …]`, s since the phase start and Pa
    pub pressure: Option<Vec<[f64; 2]>>,
    /// A_pist, m²: the total piston area pressing one pad
    pub piston_area: Option<f64>,
    /// μ_p, the pad–disc friction coefficient
    pub pad_friction: Option<f64>,
    /// n, the identical discs braked at this line pressure (the modelled one among them)
    pub discs: Option<usize>,
    /// time steps of this phase (default: `time.steps` per repetition, by duration)
    pub steps: Option<usize>,
}

impl PhaseSpec {
    /// The optional keys given, by name.
    fn given(&self) -> Vec<&'static str> {
        let mut out = Vec::new();
        let mut add = |k: &'static str, set: bool| {
            if set {
                out.push(k);
            }
        };
        add("to_kmph", self.to_kmph.is_some());
        add("deceleration", self.deceleration.is_some());
        add("acceleration", self.acceleration.is_some());
        add("duration", self.duration.is_some());
        add("until", self.until.is_some());
        add("power", self.power.is_some());
        add("gradient", self.gradient.is_some());
        add("pressure", self.pressure.is_some());
        add("piston_area", self.piston_area.is_some());
        add("pad_friction", self.pad_friction.is_some());
        add("discs", self.discs.is_some());
        out
    }
}

/// One resolved phase of the whole run (repetitions unrolled).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Phase {
    /// 1-based repetition
    pub repetition: usize,
    /// 0-based index in the phase list
    pub phase: usize,
    pub kind: PhaseKind,
    /// s
    pub start: f64,
    pub end: f64,
    /// end − start as resolved from the phase's definition, the same bits in every
    /// repetition (end − start rounds differently at every shift of the repetition)
    #[serde(skip)]
    pub duration: f64,
    /// m/s at the start and the end (linear in between)
    pub speed_start: f64,
    pub speed_end: f64,
    /// braking power at the brake, W, at the start and the end (linear in between)
    pub power_start: f64,
    pub power_end: f64,
    /// flux into one friction face, W/m², at the start and the end
    pub flux_start: f64,
    pub flux_end: f64,
    pub steps: usize,
    /// a deceleration linear in t (a pressure phase): V and q are then not linear
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ramp: Option<Ramp>,
}

/// The deceleration of one interval of a pressure phase, linear from `a_start` to
/// `a_end` (m/s²) over the phase; q = `flux_per_av` · a V (W/m² per m²/s³).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Ramp {
    pub a_start: f64,
    pub a_end: f64,
    pub flux_per_av: f64,
}

impl Phase {
    /// (a, V) at τ = t − start: V = V₀ − a₀τ − (a₁ − a₀)τ²/(2d), never below 0.
    fn ramp_at(&self, r: &Ramp, t: f64) -> (f64, f64) {
        let d = self.end - self.start;
        let tau = (t - self.start).clamp(0.0, d);
        let slope = (r.a_end - r.a_start) / d;
        let a = r.a_start + slope * tau;
        let v = self.speed_start - r.a_start * tau - 0.5 * slope * tau * tau;
        (a, v.max(0.0))
    }
    /// V(t), m/s, linear over the phase (quadratic with a ramp; clamped to it).
    pub fn speed_at(&self, t: f64) -> f64 {
        if let Some(r) = &self.ramp {
            return self.ramp_at(r, t).1;
        }
        let d = self.end - self.start;
        let s = ((t - self.start) / d).clamp(0.0, 1.0);
        self.speed_start + (self.speed_end - self.speed_start) * s
    }
    /// q(t) into one face, W/m², linear over the phase (cubic with a ramp; clamped to it).
    pub fn flux_at(&self, t: f64) -> f64 {
        if let Some(r) = &self.ramp {
            let (a, v) = self.ramp_at(r, t);
            return r.flux_per_av * a * v;
        }
        let d = self.end - self.start;
        let s = ((t - self.start) / d).clamp(0.0, 1.0);
        self.flux_start + (self.flux_end - self.flux_start) * s
    }
    /// ∫ q dt over the phase, J/m², exact (with a ramp a V = −d(V²/2)/dt, so
    /// ∫ q dt = c (V₀² − V₁²)/2).
    pub fn flux_integral(&self) -> f64 {
        if let Some(r) = &self.ramp {
            return 0.5
                * r.flux_per_av
                * (self.speed_start * self.speed_start - self.speed_end * self.speed_end);
        }
        0.5 * (self.flux_start + self.flux_end) * (self.end - self.start)
    }
}

/// The vehicle numbers the phases need.
#[derive(Clone, Copy, Debug)]
pub struct CycleVehicle {
    pub mass: f64,
    pub k1: f64,
    pub partition: f64,
    pub swept_area: f64,
    pub faces: f64,
    pub gravity: f64,
    /// V at the start of the cycle, m/s
    pub speed: f64,
    /// the default deceleration of brake phases, m/s²
    pub deceleration: f64,
    /// r_e of the pad band and R of the tyre, m (pressure phases)
    pub effective_radius: f64,
    pub rolling_radius: f64,
}

/// A resolved duty cycle.
#[derive(Clone, Debug, PartialEq)]
pub struct Cycle {
    pub repeat: usize,
    /// Phases of one repetition.
    pub per_repetition: usize,
    /// All phases of the run, in time order.
    pub phases: Vec<Phase>,
}

impl Cycle {
    pub fn end(&self) -> f64 {
        self.phases.last().map_or(0.0, |p| p.end)
    }
    /// The flux of one face over the whole run as a table with steps, W/m² (a ramp
    /// phase sampled at its time steps).
    pub fn flux_table(&self) -> TimeShape {
        let mut rows = Vec::with_capacity(2 * self.phases.len());
        for p in &self.phases {
            rows.push((p.start, p.flux_start));
            if p.ramp.is_some() {
                let dt = p.duration / p.steps as f64;
                rows.extend((1..p.steps).map(|k| {
                    let t = p.start + k as f64 * dt;
                    (t, p.flux_at(t))
                }));
            }
            rows.push((p.end, p.flux_end));
        }
        TimeShape::Table(rows)
    }
    /// ∫ q dt of one face over the whole run, J/m², exact.
    pub fn flux_integral(&self) -> f64 {
        self.phases.iter().map(Phase::flux_integral).sum()
    }
    /// The end of the last phase with heat input, s.
    pub fn last_heat_end(&self) -> f64 {
        self.phases
            .iter()
            .filter(|p| p.flux_integral() > 0.0)
            .map(|p| p.end)
            .fold(0.0, f64::max)
    }
}

const KMPH: f64 = 3.6;

/// Resolve the phases: speeds connected, durations positive, keys of the kind only.
/// `steps` is `time.steps`, the steps of one repetition spread over its phases by
/// duration (at least 2 a phase) unless a phase gives its own.
pub fn resolve_cycle(
    ctx: &CaseContext,
    spec: &CycleSpec,
    v: &CycleVehicle,
    steps: usize,
) -> Result<Cycle, CaseError> {
    check_count(ctx, "load.cycle.repeat", spec.repeat, 1, 10_000, "")?;
    if spec.phases.is_empty() {
        return Err(ctx.input_error("load.cycle.phases", "needs at least one phase"));
    }
    if !spec.phases.iter().any(|p| {
        matches!(
            p.kind,
            PhaseKind::Brake | PhaseKind::Drag | PhaseKind::Pressure
        )
    }) {
        return Err(ctx.input_error(
            "load.cycle.phases",
            "the cycle has no braking: give at least one `brake`, `pressure` or `drag` phase",
        ));
    }
    let one = one_repetition(ctx, spec, v, steps)?;
    let end_speed = one.last().map_or(v.speed, |p| p.speed_end);
    if spec.repeat > 1 && (end_speed - v.speed).abs() > 1e-9 * v.speed.max(1.0) {
        return Err(ctx.input_error(
            "load.cycle.phases",
            format!(
                "a repeated cycle must end at its start speed: it starts at {:.6} km/h \
                 (load.speed_kmph) and ends at {:.6} km/h",
                v.speed * KMPH,
                end_speed * KMPH
            ),
        ));
    }
    let period = one.last().map_or(0.0, |p| p.end);
    let mut phases = Vec::with_capacity(one.len() * spec.repeat);
    for r in 0..spec.repeat {
        let shift = r as f64 * period;
        phases.extend(one.iter().map(|p| Phase {
            repetition: r + 1,
            start: p.start + shift,
            end: p.end + shift,
            ..p.clone()
        }));
    }
    Ok(Cycle {
        repeat: spec.repeat,
        per_repetition: one.len(),
        phases,
    })
}

/// The phases of one repetition from t = 0 (steps still to be set).
fn one_repetition(
    ctx: &CaseContext,
    spec: &CycleSpec,
    v: &CycleVehicle,
    steps: usize,
) -> Result<Vec<Phase>, CaseError> {
    let flux_of = |p: f64| v.partition * p / (v.faces * v.swept_area);
    let (mut t, mut speed) = (0.0_f64, v.speed);
    let mut out: Vec<Phase> = Vec::new();
    for (i, p) in spec.phases.iter().enumerate() {
        let key = |k: &str| format!("load.cycle.phases[{i}].{k}");
        let kind_name = serde_json::to_string(&p.kind).unwrap_or_default();
        for k in p.given() {
            if !p.kind.keys().contains(&k) {
                return Err(ctx.input_error(
                    key(k),
                    format!(
                        "not a key of a {kind_name} phase (it takes {})",
                        p.kind.keys().join(", ")
                    ),
                ));
            }
        }
        if let Some(f) = p.from_kmph {
            check_range(ctx, &key("from_kmph"), f, 0.0, 500.0, "km/h")?;
            if (f / KMPH - speed).abs() > 1e-9 * speed.max(1.0) {
                return Err(ctx.input_error(
                    key("from_kmph"),
                    format!(
                        "{f} km/h does not connect: the previous phase ends at {:.6} km/h",
                        speed * KMPH
                    ),
                ));
            }
        }
        if let Some(n) = p.steps {
            check_count(ctx, &key("steps"), n, 1, 10_000_000, "")?;
        }
        if p.kind == PhaseKind::Pressure {
            let parts = super::pressure_phase::resolve(ctx, i, p, v, t, speed)?;
            if let Some(last) = parts.last() {
                (t, speed) = (last.end, last.speed_end);
            }
            out.extend(parts);
            continue;
        }
        let duration = |t: f64| -> Result<f64, CaseError> {
            match (p.duration, p.until) {
                (Some(d), None) => {
                    check_range(ctx, &key("duration"), d, 1e-6, 1e7, "s")?;
                    Ok(d)
                }
                (None, Some(u)) => {
                    check_range(ctx, &key("until"), u, 0.0, 1e7, "s")?;
                    if u <= t + 1e-9 {
                        return Err(ctx.input_error(
                            key("until"),
                            format!(
                                "{u} s is not after the phase's start, {t:.6} s into the repetition"
                            ),
                        ));
                    }
                    Ok(u - t)
                }
                _ => Err(ctx.input_error(
                    key("duration"),
                    format!("a {kind_name} phase needs `duration` or `until` (one of them)"),
                )),
            }
        };
        let to = |what: &str| -> Result<f64, CaseError> {
            let v2 = p
                .to_kmph
                .ok_or_else(|| ctx.input_error(key("to_kmph"), format!("missing ({what})")))?;
            check_range(ctx, &key("to_kmph"), v2, 0.0, 500.0, "km/h")?;
            Ok(v2 / KMPH)
        };
        let (d, v_end, p0, p1) = match p.kind {
            PhaseKind::Brake => {
                let v2 = to("the end speed")?;
                if v2 >= speed {
                    return Err(ctx.input_error(
                        key("to_kmph"),
                        format!(
                            "{} km/h: a brake phase must end below its start speed {:.6} km/h",
                            v2 * KMPH,
                            speed * KMPH
                        ),
                    ));
                }
                let a = p.deceleration.unwrap_or(v.deceleration);
                check_range(ctx, &key("deceleration"), a, 1e-3, 100.0, "m/s²")?;
                let power = |vv: f64| v.k1 * v.mass * a * vv;
                ((speed - v2) / a, v2, power(speed), power(v2))
            }
            PhaseKind::Accelerate => {
                let v2 = to("the end speed")?;
                if v2 <= speed {
                    return Err(ctx.input_error(
                        key("to_kmph"),
                        format!(
                            "{} km/h: an accelerate phase must end above its start speed {:.6} km/h",
                            v2 * KMPH,
                            speed * KMPH
                        ),
                    ));
                }
                let a = p
                    .acceleration
                    .ok_or_else(|| ctx.input_error(key("acceleration"), "missing (m/s²)"))?;
                check_range(ctx, &key("acceleration"), a, 1e-3, 100.0, "m/s²")?;
                ((v2 - speed) / a, v2, 0.0, 0.0)
            }
            PhaseKind::Hold => (duration(t)?, speed, 0.0, 0.0),
            PhaseKind::Cool => {
                if speed != 0.0 {
                    return Err(ctx.input_error(
                        format!("load.cycle.phases[{i}].kind"),
                        format!(
                            "a cool phase is at standstill but the vehicle is at {:.6} km/h \
                             (brake to 0 first, or use `hold`)",
                            speed * KMPH
                        ),
                    ));
                }
                (duration(t)?, 0.0, 0.0, 0.0)
            }
            PhaseKind::Pressure => unreachable!("resolved above"),
            PhaseKind::Drag => {
                if speed <= 0.0 {
                    return Err(ctx.input_error(
                        format!("load.cycle.phases[{i}].kind"),
                        "a drag phase needs the vehicle moving (it is at standstill)",
                    ));
                }
                let power = match (p.power, p.gradient) {
                    (Some(w), None) => {
                        check_range(ctx, &key("power"), w, 0.0, 1e7, "W")?;
                        w
                    }
                    (None, Some(g)) => {
                        check_range(ctx, &key("gradient"), g, 0.0, 1.0, "")?;
                        v.mass * v.gravity * speed * g / (1.0 + g * g).sqrt()
                    }
                    _ => {
                        return Err(ctx.input_error(
                            key("power"),
                            "a drag phase needs `power` (W) or `gradient` (one of them)",
                        ))
                    }
                };
                (duration(t)?, speed, power, power)
            }
        };
        check_positive(ctx, &key("duration"), d, "s")?;
        out.push(Phase {
            repetition: 1,
            phase: i,
            kind: p.kind,
            start: t,
            end: t + d,
            duration: d,
            speed_start: speed,
            speed_end: v_end,
            power_start: p0,
            power_end: p1,
            flux_start: flux_of(p0),
            flux_end: flux_of(p1),
            steps: p.steps.unwrap_or(0),
            ramp: None,
        });
        t += d;
        speed = v_end;
    }
    let period = t;
    // steps = 0: not given (a given count is at least 1)
    for p in out.iter_mut().filter(|p| p.steps == 0) {
        p.steps = ((steps as f64 * (p.end - p.start) / period).round() as usize).max(2);
    }
    Ok(out)
}
