//! The thermal case-file schema (`model = "strip2d"` and `"sector3d"`), its defaults and
//! its validation. All quantities are SI: m, s, K, W, kg, Pa — except `speed_kmph` (km/h)
//! and angles in degrees (`*_deg`). README.md documents every key; keep the two in step.

use crate::load::{FluxLoad, LoadSummary, SpaceShape, TimeShape, Vehicle};
use crate::parse::{check_positive, check_range};
use crate::{CaseContext, CaseError};
use materials::Material;
use serde::Deserialize;
use std::f64::consts::PI;

/// A number, or one of a few keywords.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum NumOr {
    Num(f64),
    Word(String),
}

/// A material: a library name, or a table (`base` + overrides, or every value).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum MaterialSpec {
    Name(String),
    Table(MaterialTable),
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MaterialTable {
    pub base: Option<String>,
    pub name: Option<String>,
    pub density: Option<f64>,
    pub specific_heat: Option<f64>,
    pub conductivity: Option<f64>,
    pub young_modulus: Option<f64>,
    pub poisson_ratio: Option<f64>,
    pub thermal_expansion: Option<f64>,
}

impl MaterialSpec {
    /// Resolve against the library; `key` is the dotted key for errors.
    pub fn resolve(&self, ctx: &CaseContext, key: &str) -> Result<Material, CaseError> {
        let unknown = |n: &str| {
            ctx.input_error(
                key,
                format!(
                    "unknown material `{n}`; the library has {}",
                    materials::LIBRARY.join(", ")
                ),
            )
        };
        let m = match self {
            MaterialSpec::Name(n) => materials::library(n).ok_or_else(|| unknown(n))?,
            MaterialSpec::Table(t) => {
                let base = match &t.base {
                    Some(b) => Some(materials::library(b).ok_or_else(|| unknown(b))?),
                    None => None,
                };
                let need = |v: Option<f64>, b: Option<f64>, k: &str| {
                    v.or(b).ok_or_else(|| {
                        ctx.input_error(
                            format!("{key}.{k}"),
                            "missing (give it, or a `base` library material)",
                        )
                    })
                };
                Material {
                    name: t
                        .name
                        .clone()
                        .or(t.base.clone())
                        .unwrap_or_else(|| "custom".into()),
                    density: need(t.density, base.as_ref().map(|b| b.density), "density")?,
                    specific_heat: need(
                        t.specific_heat,
                        base.as_ref().map(|b| b.specific_heat),
                        "specific_heat",
                    )?,
                    conductivity: need(
                        t.conductivity,
                        base.as_ref().map(|b| b.conductivity),
                        "conductivity",
                    )?,
                    young_modulus: t
                        .young_modulus
                        .or(base.as_ref().and_then(|b| b.young_modulus)),
                    poisson_ratio: t
                        .poisson_ratio
                        .or(base.as_ref().and_then(|b| b.poisson_ratio)),
                    thermal_expansion: t
                        .thermal_expansion
                        .or(base.as_ref().and_then(|b| b.thermal_expansion)),
                }
            }
        };
        m.validate().map_err(|e| {
            ctx.input_error(
                format!("{key}.{}", e.key),
                format!("{} {}", e.value, e.reason),
            )
        })?;
        Ok(m)
    }
}

fn default_cast_iron() -> MaterialSpec {
    MaterialSpec::Name("cast_iron".into())
}
fn default_pad() -> MaterialSpec {
    MaterialSpec::Name("pad".into())
}

/// `[disc]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Disc {
    /// m, default 0.040 (assumed, SPEC §3)
    #[serde(default = "d_inner")]
    pub inner_radius: f64,
    /// m, default 0.125 (assumed)
    #[serde(default = "d_outer")]
    pub outer_radius: f64,
    /// m, default 0.003
    #[serde(default = "d_half")]
    pub half_thickness: f64,
    #[serde(default = "default_cast_iron")]
    pub material: MaterialSpec,
}
fn d_inner() -> f64 {
    0.040
}
fn d_outer() -> f64 {
    0.125
}
fn d_half() -> f64 {
    0.003
}

/// `[pad]`: the band [r_e − w/2, r_e + w/2], or [inner_radius, outer_radius].
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pad {
    pub effective_radius: Option<f64>,
    /// m, default 0.025
    pub width: Option<f64>,
    pub inner_radius: Option<f64>,
    pub outer_radius: Option<f64>,
    #[serde(default = "default_pad")]
    pub material: MaterialSpec,
}

/// `[load]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadSpec {
    /// "vehicle" | "flux" | "pressure"
    pub model: String,
    // vehicle
    pub mass: Option<f64>,
    pub speed_kmph: Option<f64>,
    /// m/s², or "rear_wheel" (default)
    pub deceleration: Option<NumOr>,
    pub rear_load_fraction: Option<f64>,
    pub cg_height: Option<f64>,
    pub wheelbase: Option<f64>,
    pub tyre_friction: Option<f64>,
    pub gravity: Option<f64>,
    /// number, or "wheel" (default: 1 + I_w/(m R²))
    pub k1: Option<NumOr>,
    pub wheel_mass: Option<f64>,
    pub wheel_inertia: Option<f64>,
    pub rolling_radius: Option<f64>,
    /// number in (0, 1], or "auto" (default, seed eq. 6.22)
    pub partition: Option<NumOr>,
    pub swept_area: Option<f64>,
    pub faces: Option<f64>,
    // flux
    pub peak_flux: Option<f64>,
    pub duration: Option<f64>,
    pub table: Option<Vec<[f64; 2]>>,
    // pressure
    pub friction_coefficient: Option<f64>,
    pub pressure: Option<f64>,
    pub omega0: Option<f64>,
    pub stop_time: Option<f64>,
    pub pad_angle_deg: Option<f64>,
}

/// `[convection]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConvectionSpec {
    /// h, W/(m² K), default 12 (as read; assumed, SPEC §3). 0 = adiabatic.
    #[serde(default = "d_h")]
    pub film_coefficient: f64,
    /// K, default 300
    #[serde(default = "d_ambient")]
    pub ambient: f64,
    /// face sets that convect (default: every face but the pad band, mid-plane and cuts)
    pub sets: Option<Vec<String>>,
}
fn d_h() -> f64 {
    12.0
}
fn d_ambient() -> f64 {
    300.0
}
impl Default for ConvectionSpec {
    fn default() -> Self {
        ConvectionSpec {
            film_coefficient: d_h(),
            ambient: d_ambient(),
            sets: None,
        }
    }
}

/// `[time]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec {
    /// "stop" (default) or seconds
    #[serde(default = "d_end")]
    pub end: NumOr,
    /// default 200
    #[serde(default = "d_steps")]
    pub steps: usize,
    /// "bdf2" (default) or "theta"
    #[serde(default = "d_scheme")]
    pub scheme: String,
    /// θ ∈ [0.5, 1], default 1 (with scheme = "theta")
    pub theta: Option<f64>,
    /// write fields every n steps (and the last), default 10
    #[serde(default = "d_every")]
    pub output_every: usize,
}
fn d_end() -> NumOr {
    NumOr::Word("stop".into())
}
fn d_steps() -> usize {
    200
}
fn d_scheme() -> String {
    "bdf2".into()
}
fn d_every() -> usize {
    10
}
impl Default for TimeSpec {
    fn default() -> Self {
        TimeSpec {
            end: d_end(),
            steps: d_steps(),
            scheme: d_scheme(),
            theta: None,
            output_every: d_every(),
        }
    }
}

/// `[[probe]]`: a point where the temperature history is recorded (interpolated).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProbeSpec {
    pub name: String,
    /// radius, m
    pub r: f64,
    /// axial depth from the friction face, m (strip: `x`; sector: also `x`)
    pub x: f64,
    /// sector only: angle, degrees (default: half the sector angle)
    pub theta_deg: Option<f64>,
}

/// `[seed_check]`: the seed's average-rise check (SPEC §2).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeedCheck {
    /// K1 used by the seed's check, default 1.1
    #[serde(default = "d_seed_k1")]
    pub k1: f64,
    /// heated thickness (whole disc), m, default 0.006
    #[serde(default = "d_seed_th")]
    pub thickness: f64,
}
fn d_seed_k1() -> f64 {
    1.1
}
fn d_seed_th() -> f64 {
    0.006
}
impl Default for SeedCheck {
    fn default() -> Self {
        SeedCheck {
            k1: d_seed_k1(),
            thickness: d_seed_th(),
        }
    }
}

/// The resolved pad band and pad material.
#[derive(Clone, Debug, PartialEq)]
pub struct Band {
    pub r1: f64,
    pub r2: f64,
    pub effective_radius: f64,
    pub width: f64,
}

fn num(
    ctx: &CaseContext,
    key: &str,
    v: Option<f64>,
    default: Option<f64>,
) -> Result<f64, CaseError> {
    v.or(default).ok_or_else(|| ctx.input_error(key, "missing"))
}

/// Check the disc dimensions.
pub fn check_disc(ctx: &CaseContext, d: &Disc) -> Result<(), CaseError> {
    check_range(ctx, "disc.inner_radius", d.inner_radius, 0.0, 2.0, "m")?;
    check_range(ctx, "disc.outer_radius", d.outer_radius, 0.0, 2.0, "m")?;
    if d.outer_radius <= d.inner_radius {
        return Err(ctx.input_error(
            "disc.outer_radius",
            format!(
                "{} m must exceed disc.inner_radius = {} m",
                d.outer_radius, d.inner_radius
            ),
        ));
    }
    check_positive(ctx, "disc.half_thickness", d.half_thickness, "m")?;
    check_range(
        ctx,
        "disc.half_thickness",
        d.half_thickness,
        0.0,
        0.5,
        "m (metres: did you give mm?)",
    )?;
    Ok(())
}

/// Resolve and check the pad band against the disc.
pub fn resolve_band(ctx: &CaseContext, pad: &Pad, disc: &Disc) -> Result<Band, CaseError> {
    let (r1, r2) = match (pad.effective_radius, pad.inner_radius, pad.outer_radius) {
        (Some(re), None, None) => {
            let w = pad.width.unwrap_or(0.025);
            check_positive(ctx, "pad.width", w, "m")?;
            (re - 0.5 * w, re + 0.5 * w)
        }
        (None, Some(a), Some(b)) if pad.width.is_none() => (a, b),
        _ => {
            return Err(ctx.input_error(
                "pad",
                "give `effective_radius` (+ optional `width`, default 0.025 m) or both `inner_radius` and `outer_radius`",
            ))
        }
    };
    if !(r1.is_finite() && r2.is_finite() && r2 > r1) {
        return Err(ctx.input_error("pad", format!("band [{r1}, {r2}] m is empty")));
    }
    if r1 < disc.inner_radius - 1e-12 || r2 > disc.outer_radius + 1e-12 {
        return Err(ctx.input_error(
            "pad",
            format!(
                "pad band [{r1:.6}, {r2:.6}] m lies outside the disc [{}, {}] m",
                disc.inner_radius, disc.outer_radius
            ),
        ));
    }
    Ok(Band {
        r1,
        r2,
        effective_radius: 0.5 * (r1 + r2),
        width: r2 - r1,
    })
}

/// Resolve the `[load]` table to a flux load on the pad band.
pub fn resolve_load(
    ctx: &CaseContext,
    l: &LoadSpec,
    band: &Band,
    disc: &Material,
    pad: &Material,
) -> Result<FluxLoad, CaseError> {
    let partition = match &l.partition {
        None => materials::partition_factor(disc, pad),
        Some(NumOr::Word(w)) if w == "auto" => materials::partition_factor(disc, pad),
        Some(NumOr::Num(s)) => {
            check_range(ctx, "load.partition", *s, 0.0, 1.0, "")?;
            *s
        }
        Some(NumOr::Word(w)) => {
            return Err(ctx.input_error(
                "load.partition",
                format!("`{w}`: expected \"auto\" or a number in [0, 1]"),
            ))
        }
    };
    let swept_area = match l.swept_area {
        Some(a) => {
            check_positive(ctx, "load.swept_area", a, "m²")?;
            a
        }
        None => 2.0 * PI * band.effective_radius * band.width,
    };
    let forbid = |keys: &[(&str, bool)]| -> Result<(), CaseError> {
        for (k, present) in keys {
            if *present {
                return Err(ctx.input_error(
                    format!("load.{k}"),
                    format!("not used by load model `{}`", l.model),
                ));
            }
        }
        Ok(())
    };
    match l.model.as_str() {
        "vehicle" => {
            forbid(&[
                ("peak_flux", l.peak_flux.is_some()),
                ("duration", l.duration.is_some()),
                ("table", l.table.is_some()),
                ("pressure", l.pressure.is_some()),
                ("omega0", l.omega0.is_some()),
            ])?;
            let mass = num(ctx, "load.mass", l.mass, None)?;
            check_range(ctx, "load.mass", mass, 1.0, 1.0e5, "kg")?;
            let kmph = num(ctx, "load.speed_kmph", l.speed_kmph, None)?;
            check_range(ctx, "load.speed_kmph", kmph, 0.1, 500.0, "km/h")?;
            let deceleration = match &l.deceleration {
                Some(NumOr::Num(a)) => {
                    check_range(ctx, "load.deceleration", *a, 1e-3, 100.0, "m/s²")?;
                    *a
                }
                None => rear_wheel(ctx, l)?,
                Some(NumOr::Word(w)) if w == "rear_wheel" => rear_wheel(ctx, l)?,
                Some(NumOr::Word(w)) => {
                    return Err(ctx.input_error(
                        "load.deceleration",
                        format!("`{w}`: expected a number (m/s²) or \"rear_wheel\""),
                    ))
                }
            };
            let k1 = match &l.k1 {
                Some(NumOr::Num(k)) => {
                    check_range(ctx, "load.k1", *k, 1.0, 3.0, "")?;
                    *k
                }
                None => wheel_k1(ctx, l, mass)?,
                Some(NumOr::Word(w)) if w == "wheel" => wheel_k1(ctx, l, mass)?,
                Some(NumOr::Word(w)) => {
                    return Err(ctx.input_error(
                        "load.k1",
                        format!("`{w}`: expected a number in [1, 3] or \"wheel\""),
                    ))
                }
            };
            let faces = l.faces.unwrap_or(2.0);
            check_range(ctx, "load.faces", faces, 1.0, 2.0, "")?;
            Ok(Vehicle {
                mass,
                speed: kmph / 3.6,
                deceleration,
                k1,
                partition,
                swept_area,
                faces,
            }
            .flux())
        }
        "flux" => {
            let (space, time) = match (l.peak_flux, l.duration, &l.table) {
                (Some(q0), Some(td), None) => {
                    check_range(ctx, "load.peak_flux", q0, 0.0, 1e9, "W/m²")?;
                    check_positive(ctx, "load.duration", td, "s")?;
                    (
                        SpaceShape::Uniform { q0 },
                        TimeShape::LinearDecay { stop: td },
                    )
                }
                (None, None, Some(t)) => {
                    if t.len() < 2 {
                        return Err(
                            ctx.input_error("load.table", "needs at least two [time, flux] rows")
                        );
                    }
                    for (i, w) in t.windows(2).enumerate() {
                        if w[1][0] <= w[0][0] || w[1][0].is_nan() {
                            return Err(ctx.input_error(
                                format!("load.table[{}]", i + 1),
                                "times must increase strictly",
                            ));
                        }
                    }
                    if t.iter()
                        .any(|r| !r[0].is_finite() || !r[1].is_finite() || r[0] < 0.0)
                    {
                        return Err(
                            ctx.input_error("load.table", "rows must be finite with time ≥ 0")
                        );
                    }
                    (
                        SpaceShape::Uniform { q0: 1.0 },
                        TimeShape::Table(t.iter().map(|r| (r[0], r[1])).collect()),
                    )
                }
                _ => {
                    return Err(ctx.input_error(
                        "load",
                        "model \"flux\" needs `peak_flux` + `duration`, or `table`",
                    ))
                }
            };
            let q0 = match &time {
                TimeShape::Table(p) => p[0].1,
                _ => space.eval(0.0),
            };
            let total = swept_area * space.eval(0.0) * time.integral();
            Ok(FluxLoad {
                summary: LoadSummary {
                    model: "flux".into(),
                    stop_time: time.end(),
                    partition: 1.0,
                    swept_area,
                    q0,
                    total_heat_face: total,
                    ..Default::default()
                },
                space,
                time,
            })
        }
        "pressure" => {
            let f = num(
                ctx,
                "load.friction_coefficient",
                l.friction_coefficient,
                None,
            )?;
            check_range(ctx, "load.friction_coefficient", f, 0.0, 2.0, "")?;
            let p = num(ctx, "load.pressure", l.pressure, None)?;
            check_range(ctx, "load.pressure", p, 0.0, 1e9, "Pa")?;
            let w0 = num(ctx, "load.omega0", l.omega0, None)?;
            check_range(ctx, "load.omega0", w0, 0.0, 1e5, "rad/s")?;
            let ts = num(ctx, "load.stop_time", l.stop_time, None)?;
            check_positive(ctx, "load.stop_time", ts, "s")?;
            let ang = num(ctx, "load.pad_angle_deg", l.pad_angle_deg, None)?;
            check_range(ctx, "load.pad_angle_deg", ang, 0.0, 360.0, "°")?;
            let slope = partition * f * p * w0 * ang / 360.0;
            // ∫ q̂ dA over the annular band = slope · 2π (r2³ − r1³)/3
            let band_int = slope * 2.0 * PI * (band.r2.powi(3) - band.r1.powi(3)) / 3.0;
            Ok(FluxLoad {
                space: SpaceShape::Radial { slope },
                time: TimeShape::LinearDecay { stop: ts },
                summary: LoadSummary {
                    model: "pressure".into(),
                    stop_time: ts,
                    partition,
                    swept_area,
                    q0: slope * band.effective_radius,
                    total_heat_face: band_int * 0.5 * ts,
                    ..Default::default()
                },
            })
        }
        other => Err(ctx.input_error(
            "load.model",
            format!("`{other}`: expected \"vehicle\", \"flux\" or \"pressure\""),
        )),
    }
}

fn rear_wheel(ctx: &CaseContext, l: &LoadSpec) -> Result<f64, CaseError> {
    let g = l.gravity.unwrap_or(9.81);
    check_range(ctx, "load.gravity", g, 0.1, 100.0, "m/s²")?;
    let c = num(ctx, "load.rear_load_fraction", l.rear_load_fraction, None)?;
    check_range(ctx, "load.rear_load_fraction", c, 0.0, 1.0, "")?;
    let h = l.cg_height.unwrap_or(0.62218);
    check_range(ctx, "load.cg_height", h, 0.0, 10.0, "m")?;
    let wb = l.wheelbase.unwrap_or(1.33);
    check_range(ctx, "load.wheelbase", wb, 0.1, 20.0, "m")?;
    let mu = l.tyre_friction.unwrap_or(0.7);
    check_range(ctx, "load.tyre_friction", mu, 0.01, 2.0, "")?;
    Ok(crate::load::rear_wheel_deceleration(g, c, h, wb, mu))
}

fn wheel_k1(ctx: &CaseContext, l: &LoadSpec, mass: f64) -> Result<f64, CaseError> {
    let radius = l.rolling_radius.unwrap_or(0.3);
    check_range(ctx, "load.rolling_radius", radius, 0.05, 2.0, "m")?;
    let inertia = match (l.wheel_inertia, l.wheel_mass) {
        (Some(i), None) => i,
        (None, m) => m.unwrap_or(12.0) * radius * radius,
        (Some(_), Some(_)) => {
            return Err(ctx.input_error(
                "load.wheel_inertia",
                "give wheel_inertia or wheel_mass, not both",
            ))
        }
    };
    check_range(ctx, "load.wheel_inertia", inertia, 0.0, 1e4, "kg m²")?;
    Ok(crate::load::rotating_mass_factor(inertia, mass, radius))
}

/// Resolve the end time and the scheme.
pub fn resolve_time(
    ctx: &CaseContext,
    t: &TimeSpec,
    stop: f64,
) -> Result<(f64, solver::transient::Scheme), CaseError> {
    let end = match &t.end {
        NumOr::Num(s) => {
            check_range(ctx, "time.end", *s, 1e-9, 1e7, "s")?;
            *s
        }
        NumOr::Word(w) if w == "stop" => stop,
        NumOr::Word(w) => {
            return Err(ctx.input_error("time.end", format!("`{w}`: expected \"stop\" or seconds")))
        }
    };
    if !(end > 0.0 && end.is_finite()) {
        return Err(ctx.input_error("time.end", format!("end time {end} s must be > 0")));
    }
    if t.steps == 0 || t.steps > 10_000_000 {
        return Err(ctx.input_error(
            "time.steps",
            format!("{} is outside the allowed range [1, 10000000]", t.steps),
        ));
    }
    if t.output_every == 0 {
        return Err(ctx.input_error(
            "time.output_every",
            "0 is outside the allowed range [1, steps]",
        ));
    }
    let scheme = match t.scheme.as_str() {
        "bdf2" => {
            if t.theta.is_some() {
                return Err(ctx.input_error("time.theta", "only used with scheme = \"theta\""));
            }
            solver::transient::Scheme::Bdf2
        }
        "theta" => {
            let theta = t.theta.unwrap_or(1.0);
            check_range(ctx, "time.theta", theta, 0.5, 1.0, "")?;
            solver::transient::Scheme::Theta { theta }
        }
        other => {
            return Err(ctx.input_error(
                "time.scheme",
                format!("`{other}`: expected \"bdf2\" or \"theta\""),
            ))
        }
    };
    Ok((end, scheme))
}

/// The model-independent inputs of a thermal case, resolved and checked.
#[derive(Clone, Debug)]
pub struct Resolved {
    pub disc: Material,
    pub pad: Material,
    pub band: Band,
    pub load: FluxLoad,
    pub end_time: f64,
    pub scheme: solver::transient::Scheme,
}

/// Resolve the `[disc]`, `[pad]`, `[load]`, `[time]`, `[convection]` tables and
/// `initial_temperature` common to strip and sector cases.
pub fn resolve_common(
    ctx: &CaseContext,
    disc: &Disc,
    pad: &Pad,
    load: &LoadSpec,
    time: &TimeSpec,
    convection: &ConvectionSpec,
    initial_temperature: f64,
) -> Result<Resolved, CaseError> {
    check_range(
        ctx,
        "initial_temperature",
        initial_temperature,
        1.0,
        5000.0,
        "K",
    )?;
    check_disc(ctx, disc)?;
    let disc_m = disc.material.resolve(ctx, "disc.material")?;
    let pad_m = pad.material.resolve(ctx, "pad.material")?;
    let band = resolve_band(ctx, pad, disc)?;
    let load = resolve_load(ctx, load, &band, &disc_m, &pad_m)?;
    let (end_time, scheme) = resolve_time(ctx, time, load.summary.stop_time)?;
    check_range(
        ctx,
        "convection.film_coefficient",
        convection.film_coefficient,
        0.0,
        1e6,
        "W/(m² K)",
    )?;
    check_range(
        ctx,
        "convection.ambient",
        convection.ambient,
        1.0,
        5000.0,
        "K",
    )?;
    Ok(Resolved {
        disc: disc_m,
        pad: pad_m,
        band,
        load,
        end_time,
        scheme,
    })
}

/// The convection face sets: the case's list (checked against the mesh) or `default`.
pub fn convection_sets(
    ctx: &CaseContext,
    spec: &ConvectionSpec,
    mesh: &mesh::Mesh,
    default: &[&str],
) -> Result<Vec<String>, CaseError> {
    match &spec.sets {
        Some(s) => {
            for (i, name) in s.iter().enumerate() {
                if !mesh.face_sets.contains_key(name) {
                    let known: Vec<&str> = mesh.face_sets.keys().map(String::as_str).collect();
                    return Err(ctx.input_error(
                        format!("convection.sets[{i}]"),
                        format!("unknown set `{name}`; known: {}", known.join(", ")),
                    ));
                }
            }
            Ok(s.clone())
        }
        None => Ok(default.iter().map(|s| s.to_string()).collect()),
    }
}

/// `[solver]`: the linear solver of the time steps.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SolverSpec {
    /// "auto" (default) | "cholesky" | "pcg"
    #[serde(default = "d_linear")]
    pub linear: String,
    /// relative residual of PCG, default 1e-12
    #[serde(default = "d_pcg_tol")]
    pub pcg_tolerance: f64,
    /// "auto": Cholesky up to this many dofs (its factor needs ~4 kB per dof on thin
    /// 3D discs: 2 GB at ~5e5 dofs), PCG above. Default 500 000.
    #[serde(default = "d_auto_limit")]
    pub auto_cholesky_limit: usize,
}
fn d_linear() -> String {
    "auto".into()
}
fn d_pcg_tol() -> f64 {
    1e-12
}
fn d_auto_limit() -> usize {
    500_000
}
impl Default for SolverSpec {
    fn default() -> Self {
        SolverSpec {
            linear: d_linear(),
            pcg_tolerance: d_pcg_tol(),
            auto_cholesky_limit: d_auto_limit(),
        }
    }
}

/// The resolved linear-solver choice.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LinearChoice {
    Cholesky,
    Pcg { tolerance: f64 },
}

impl SolverSpec {
    /// Check the table and pick the solver for `dofs` unknowns.
    pub fn resolve(&self, ctx: &CaseContext, dofs: usize) -> Result<LinearChoice, CaseError> {
        check_range(
            ctx,
            "solver.pcg_tolerance",
            self.pcg_tolerance,
            1e-15,
            1e-6,
            "",
        )?;
        match self.linear.as_str() {
            "cholesky" => Ok(LinearChoice::Cholesky),
            "pcg" => Ok(LinearChoice::Pcg {
                tolerance: self.pcg_tolerance,
            }),
            "auto" if dofs <= self.auto_cholesky_limit => Ok(LinearChoice::Cholesky),
            "auto" => Ok(LinearChoice::Pcg {
                tolerance: self.pcg_tolerance,
            }),
            other => Err(ctx.input_error(
                "solver.linear",
                format!("`{other}`: expected \"auto\", \"cholesky\" or \"pcg\""),
            )),
        }
    }
}
