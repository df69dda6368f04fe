//! Schema → resolved inputs: materials from the library, the pad band, the flux load of
//! the `[load]` model (derived physics in [`super::load`]), the end time and scheme, each
//! value checked against its documented range with its dotted key.

use super::cycle::{resolve_cycle, Cycle, CycleVehicle};
use super::load::{FluxLoad, LoadSummary, SpaceShape, TimeShape, Vehicle};
use super::schema::{
    Common, ConvectionSpec, Deceleration, Disc, EndTime, FluxLoadSpec, LinearName, LoadSpec,
    MaterialSpec, Pad, Partition, PressureLoad, ProbeSpec, RadiationSpec, SchemeName, SeedCheck,
    SolverSpec, StressSection, TimeSpec, VehicleLoad, K1, MAX_PROJECTION,
};
use crate::parse::{check_count, check_pos_max, check_positive, check_range};
use crate::{CaseContext, CaseError};
use materials::Material;
use solver::transient::Scheme;
use std::f64::consts::PI;

/// The resolved pad band [r1, r2] on the friction face.
#[derive(Clone, Debug, PartialEq)]
pub struct Band {
    pub r1: f64,
    pub r2: f64,
    pub effective_radius: f64,
    pub width: f64,
}

/// The model-independent inputs of a thermal case, resolved and checked.
#[derive(Clone, Debug)]
pub struct Resolved {
    pub name: String,
    pub disc_dims: Disc,
    pub disc: Material,
    pub pad: Material,
    pub band: Band,
    pub load: FluxLoad,
    pub end_time: f64,
    pub steps: usize,
    pub scheme: Scheme,
    pub output_every: usize,
    pub initial_temperature: f64,
    pub convection: ConvectionSpec,
    pub radiation: Vec<Radiation>,
    pub probes: Vec<ProbeSpec>,
    pub seed_check: SeedCheck,
    pub stress: StressSection,
    pub solver: SolverSpec,
    /// The duty cycle of a vehicle load with `[load.cycle]`.
    pub cycle: Option<Cycle>,
}

/// One uniform time segment of the run: the whole run, or one phase of a duty cycle.
#[derive(Clone)]
pub struct Segment {
    pub grid: solver::transient::TimeGrid,
    /// g(t) of the flux on the segment (continuous on its closed interval)
    pub flux: solver::heat::TimeFn,
    /// h(t) on the segment
    pub film: solver::heat::TimeFn,
    /// ∫ g dt over the segment, exact
    pub flux_integral: f64,
}

/// A resolved `[[radiation]]` table.
#[derive(Clone, Debug, PartialEq)]
pub struct Radiation {
    pub emissivity: f64,
    /// T_sur, K
    pub surroundings: f64,
    /// None: the model's default convection sets.
    pub sets: Option<Vec<String>>,
}

impl Resolved {
    /// True when the thermal solve needs the nonlinear (Newton) path: a disc material
    /// with temperature tables, radiation, or a speed-dependent film coefficient.
    pub fn nonlinear(&self) -> bool {
        self.disc.is_temperature_dependent()
            || !self.radiation.is_empty()
            || self.convection.speed_law.is_some()
    }

    /// The film coefficient h(t): constant, or h₀ + c·V(t)ⁿ with the vehicle's speed
    /// V(t) = max(V₁ − a t, 0) during the stop and V = 0 after it (still air).
    pub fn film(&self) -> solver::heat::TimeFn {
        let h0 = self.convection.film_coefficient;
        match (
            &self.convection.speed_law,
            self.load.summary.speed,
            self.load.summary.deceleration,
        ) {
            (Some(law), Some(v1), Some(a)) => {
                let (c, n) = (law.coefficient, law.exponent);
                std::sync::Arc::new(move |t: f64| {
                    let v = (v1 - a * t.max(0.0)).max(0.0);
                    if v > 0.0 {
                        h0 + c * v.powf(n)
                    } else {
                        h0
                    }
                })
            }
            _ => std::sync::Arc::new(move |_| h0),
        }
    }

    /// The step of the run nearest to time `t` (clamped to the run), counting steps as
    /// the recorder does: through the phases of a duty cycle, each with its own Δt, the
    /// last step of one phase being the start of the next.
    pub fn nearest_step(&self, t: f64) -> usize {
        let mut first = 0;
        let segments = self.segments();
        for (k, g) in segments.iter().enumerate() {
            let (start, dt, n) = (g.grid.start, g.grid.dt, g.grid.steps);
            let end = start + n as f64 * dt;
            if t <= end || k + 1 == segments.len() {
                return first + (((t - start) / dt).round().max(0.0) as usize).min(n);
            }
            // nearer to this phase's last step than to the next phase's first
            let next = &segments[k + 1].grid;
            if t - end < 0.5 * next.dt && t - end <= 0.5 * dt {
                return first + n;
            }
            first += n;
        }
        first
    }

    /// The time of step `step` of the run (the inverse of [`Resolved::nearest_step`]).
    pub fn step_time(&self, step: usize) -> f64 {
        let mut first = 0;
        let segments = self.segments();
        for g in &segments {
            if step <= first + g.grid.steps {
                return g.grid.time(step - first);
            }
            first += g.grid.steps;
        }
        segments.last().map_or(0.0, |g| g.grid.time(g.grid.steps))
    }

    /// The time segments of the run: one uniform grid over [0, end], or one per phase of
    /// the duty cycle, each with the phase's own flux and film functions.
    pub fn segments(&self) -> Vec<Segment> {
        let Some(cycle) = &self.cycle else {
            return vec![Segment {
                grid: solver::transient::TimeGrid {
                    start: 0.0,
                    dt: self.end_time / self.steps as f64,
                    steps: self.steps,
                },
                flux: self.load.time.to_fn(),
                film: self.film(),
                flux_integral: self.load.time.integral_to(self.end_time),
            }];
        };
        let h0 = self.convection.film_coefficient;
        let law = self.convection.speed_law.clone();
        cycle
            .phases
            .iter()
            .map(|p| {
                let (pf, ph) = (p.clone(), p.clone());
                let law = law.clone();
                Segment {
                    grid: solver::transient::TimeGrid {
                        start: p.start,
                        // the same Δt in every repetition (a kept factorisation fits)
                        dt: p.duration / p.steps as f64,
                        steps: p.steps,
                    },
                    flux: std::sync::Arc::new(move |t| pf.flux_at(t)),
                    film: std::sync::Arc::new(move |t| match &law {
                        Some(l) => {
                            let v = ph.speed_at(t);
                            if v > 0.0 {
                                h0 + l.coefficient * v.powf(l.exponent)
                            } else {
                                h0
                            }
                        }
                        None => h0,
                    }),
                    flux_integral: p.flux_integral(),
                }
            })
            .collect()
    }
}

/// A speed law needs the vehicle load (the speed history) and c ∈ [0, 1e4], n ∈ [0, 3].
fn check_speed_law(
    ctx: &CaseContext,
    c: &ConvectionSpec,
    load: &FluxLoad,
) -> Result<(), CaseError> {
    let Some(law) = &c.speed_law else {
        return Ok(());
    };
    check_range(
        ctx,
        "convection.speed_law.coefficient",
        law.coefficient,
        0.0,
        1e4,
        "W/(m² K) per (m/s)^n",
    )?;
    check_range(
        ctx,
        "convection.speed_law.exponent",
        law.exponent,
        0.0,
        3.0,
        "",
    )?;
    if load.summary.speed.is_none() || load.summary.deceleration.is_none() {
        return Err(ctx.input_error(
            "convection.speed_law",
            "needs the speed history of load.model = \"vehicle\"",
        ));
    }
    Ok(())
}

/// ε ∈ (0, 1] and T_sur ∈ [1, 5000] K of each `[[radiation]]` table, keyed
/// `radiation[i].…`.
fn resolve_radiation(
    ctx: &CaseContext,
    specs: &[RadiationSpec],
    ambient: f64,
) -> Result<Vec<Radiation>, CaseError> {
    let mut out = Vec::new();
    for (i, r) in specs.iter().enumerate() {
        let e = r.emissivity;
        if !(e > 0.0 && e <= 1.0) {
            return Err(ctx.input_error(
                format!("radiation[{i}].emissivity"),
                format!("{e} is outside the allowed range (0, 1]"),
            ));
        }
        let surroundings = r.surroundings.unwrap_or(ambient);
        check_range(
            ctx,
            &format!("radiation[{i}].surroundings"),
            surroundings,
            1.0,
            5000.0,
            "K",
        )?;
        out.push(Radiation {
            emissivity: e,
            surroundings,
            sets: r.sets.clone(),
        });
    }
    Ok(out)
}

/// Resolve the tables common to strip and sector cases.
pub fn resolve(ctx: &CaseContext, c: &Common) -> Result<Resolved, CaseError> {
    check_range(
        ctx,
        "initial_temperature",
        c.initial_temperature,
        1.0,
        5000.0,
        "K",
    )?;
    check_disc(ctx, &c.disc)?;
    let disc = resolve_material(ctx, &c.disc.material, "disc.material")?;
    let pad = resolve_material(ctx, &c.pad.material, "pad.material")?;
    let band = resolve_band(ctx, &c.pad, &c.disc)?;
    let mut load = resolve_load(ctx, &c.load, &band, &disc, &pad)?;
    let mut steps = c.time.steps;
    let cycle = match &c.load {
        LoadSpec::Vehicle(v) => match &v.cycle {
            Some(spec) => {
                crate::parse::check_count(ctx, "time.steps", steps, 1, 10_000_000, "")?;
                let cycle = duty_cycle(ctx, v, spec, &load.summary, &band, steps)?;
                if matches!(c.time.end, EndTime::Seconds(_)) {
                    return Err(ctx.input_error(
                        "time.end",
                        "a duty cycle ends with its last phase: remove `time.end` (or give \
                         \"stop\") and add a `hold` or `cool` phase to run longer",
                    ));
                }
                steps = cycle.phases.iter().map(|p| p.steps).sum();
                crate::parse::check_count(
                    ctx,
                    "time.steps",
                    steps,
                    1,
                    10_000_000,
                    " (summed over the cycle's phases)",
                )?;
                // the file budget of the whole run (the parser checked one repetition)
                let whole = TimeSpec {
                    steps,
                    ..c.time.clone()
                };
                whole.check_output_budget(ctx, 0, None, 2)?;
                load = cycle_load(&cycle, load.summary);
                Some(cycle)
            }
            None => None,
        },
        _ => None,
    };
    let (end_time, scheme) = resolve_time(ctx, &c.time, load.summary.stop_time)?;
    let end_time = cycle.as_ref().map_or(end_time, |c| c.end());
    check_convection(ctx, &c.convection)?;
    check_speed_law(ctx, &c.convection, &load)?;
    let radiation = resolve_radiation(ctx, &c.radiation, c.convection.ambient)?;
    if (disc.is_temperature_dependent()
        || !radiation.is_empty()
        || c.convection.speed_law.is_some())
        && matches!(scheme, Scheme::Theta { theta } if theta != 1.0)
    {
        return Err(ctx.input_error(
            "time.theta",
            "the nonlinear path (temperature tables, radiation or convection.speed_law) integrates with backward \
             Euler (theta = 1) or scheme = \"bdf2\"",
        ));
    }
    check_range(ctx, "seed_check.k1", c.seed_check.k1, 1.0, 3.0, "")?;
    check_pos_max(
        ctx,
        "seed_check.thickness",
        c.seed_check.thickness,
        1.0,
        "m",
    )?;
    check_range(
        ctx,
        "solver.pcg_tolerance",
        c.solver.tolerance(),
        1e-15,
        1e-6,
        "",
    )?;
    check_count(
        ctx,
        "solver.projection",
        c.solver.projection(),
        0,
        MAX_PROJECTION,
        " earlier solutions (0: off; each holds one vector of the dofs)",
    )?;
    if let Some(gb) = c.solver.memory_limit_gb {
        check_range(ctx, "solver.memory_limit_gb", gb, 0.01, 1e4, "GB")?;
    }
    // keys for a solver other than the one named do not belong
    if c.solver.linear != LinearName::Auto {
        for (key, given) in [
            ("solver.pcg_tolerance", c.solver.pcg_tolerance.is_some()),
            ("solver.projection", c.solver.projection.is_some()),
        ] {
            if c.solver.linear == LinearName::Cholesky && given {
                return Err(ctx.input_error(
                    key,
                    "applies to the CG solvers (solver.linear = \"auto\", \"cholesky_f32\", \
                     \"multigrid\", \"pcg\") only; \"cholesky\" solves directly",
                ));
            }
        }
        for (key, given) in [
            ("solver.memory_limit_gb", c.solver.memory_limit_gb.is_some()),
            (
                "solver.auto_cholesky_limit",
                c.solver.auto_cholesky_limit.is_some(),
            ),
        ] {
            if given {
                return Err(ctx.input_error(
                    key,
                    "applies to solver.linear = \"auto\" only: drop it, or let \"auto\" choose",
                ));
            }
        }
    }
    Ok(Resolved {
        name: c.name.clone(),
        disc_dims: c.disc.clone(),
        disc,
        pad,
        band,
        load,
        end_time,
        steps,
        scheme,
        output_every: c.time.output_every,
        initial_temperature: c.initial_temperature,
        convection: c.convection.clone(),
        radiation,
        probes: c.probe.clone(),
        seed_check: c.seed_check.clone(),
        stress: c.stress.clone(),
        solver: c.solver.clone(),
        cycle,
    })
}

/// The duty cycle of a vehicle load, from the resolved vehicle numbers in `summary`.
fn duty_cycle(
    ctx: &CaseContext,
    v: &VehicleLoad,
    spec: &super::cycle::CycleSpec,
    summary: &LoadSummary,
    band: &Band,
    steps: usize,
) -> Result<Cycle, CaseError> {
    let gravity = v.gravity.unwrap_or(9.81);
    check_range(ctx, "load.gravity", gravity, 0.1, 100.0, "m/s²")?;
    let rolling_radius = v.rolling_radius.unwrap_or(0.3);
    check_range(ctx, "load.rolling_radius", rolling_radius, 0.05, 2.0, "m")?;
    let vehicle = CycleVehicle {
        mass: v.mass,
        k1: summary.k1.unwrap_or(1.0),
        partition: summary.partition,
        swept_area: summary.swept_area,
        faces: summary.faces.unwrap_or(2.0),
        gravity,
        speed: summary.speed.unwrap_or(0.0),
        deceleration: summary.deceleration.unwrap_or(1.0),
        effective_radius: band.effective_radius,
        rolling_radius,
    };
    resolve_cycle(ctx, spec, &vehicle, steps)
}

/// The flux load of a duty cycle: q̂ = 1 on the band and the cycle's flux table, with
/// the single-stop summary fields replaced by the cycle's.
fn cycle_load(cycle: &Cycle, mut summary: LoadSummary) -> FluxLoad {
    let time = cycle.flux_table();
    summary.stop_time = cycle.last_heat_end();
    summary.q0 = cycle.phases.first().map_or(0.0, |p| p.flux_start);
    summary.power0 = cycle.phases.first().map(|p| p.power_start);
    summary.total_heat_face = summary.swept_area * cycle.flux_integral();
    summary.stopping_distance = None;
    FluxLoad {
        space: SpaceShape::Uniform { q0: 1.0 },
        time,
        summary,
    }
}

/// The one rule for the disc dimensions: 0 < inner_radius < outer_radius ≤ 2 m and
/// 0 < half_thickness ≤ 0.5 m.
pub fn check_disc(ctx: &CaseContext, d: &Disc) -> Result<(), CaseError> {
    check_positive(ctx, "disc.inner_radius", d.inner_radius, "m")?;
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
    )
}

fn check_convection(ctx: &CaseContext, c: &ConvectionSpec) -> Result<(), CaseError> {
    check_range(
        ctx,
        "convection.film_coefficient",
        c.film_coefficient,
        0.0,
        1e6,
        "W/(m² K)",
    )?;
    check_range(ctx, "convection.ambient", c.ambient, 1.0, 5000.0, "K")
}

/// Resolve a material against the library; `key` is the dotted key for errors.
pub fn resolve_material(
    ctx: &CaseContext,
    spec: &MaterialSpec,
    key: &str,
) -> Result<Material, CaseError> {
    let unknown = |n: &str| {
        ctx.input_error(
            key,
            format!(
                "unknown material `{n}`; the library has {}",
                materials::LIBRARY.join(", ")
            ),
        )
    };
    let m = match spec {
        MaterialSpec::Name(n) => materials::library(n).ok_or_else(|| unknown(n))?,
        MaterialSpec::Table(t) => {
            let base = match &t.base {
                Some(b) => Some(materials::library(b).ok_or_else(|| unknown(b))?),
                None => None,
            };
            let b = base.as_ref();
            let need = |v: Option<f64>, from_base: Option<f64>, k: &str| {
                v.or(from_base).ok_or_else(|| {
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
                density: need(t.density, b.map(|b| b.density), "density")?,
                specific_heat: need(t.specific_heat, b.map(|b| b.specific_heat), "specific_heat")?,
                conductivity: need(t.conductivity, b.map(|b| b.conductivity), "conductivity")?,
                young_modulus: t.young_modulus.or(b.and_then(|b| b.young_modulus)),
                poisson_ratio: t.poisson_ratio.or(b.and_then(|b| b.poisson_ratio)),
                thermal_expansion: t.thermal_expansion.or(b.and_then(|b| b.thermal_expansion)),
                max_service_temperature: t
                    .max_service_temperature
                    .or(b.and_then(|b| b.max_service_temperature)),
                yield_strength: t.yield_strength.or(b.and_then(|b| b.yield_strength)),
                tensile_strength: t.tensile_strength.or(b.and_then(|b| b.tensile_strength)),
                tables: merged_tables(t, b),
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

/// The tables of an inline material: each property's table from the inline `tables`,
/// else none if the inline table gives that property's constant, else the base's.
fn merged_tables(
    t: &super::schema::MaterialTable,
    base: Option<&Material>,
) -> materials::TemperatureTables {
    let own = t.tables.clone().map(|b| *b).unwrap_or_default();
    let inherit = |mine: Option<materials::Table>,
                   constant: Option<f64>,
                   theirs: Option<&materials::Table>| {
        mine.or_else(|| {
            if constant.is_some() {
                None
            } else {
                theirs.cloned()
            }
        })
    };
    let bt = base.map(|b| &b.tables);
    materials::TemperatureTables {
        density: inherit(own.density, t.density, bt.and_then(|b| b.density.as_ref())),
        specific_heat: inherit(
            own.specific_heat,
            t.specific_heat,
            bt.and_then(|b| b.specific_heat.as_ref()),
        ),
        conductivity: inherit(
            own.conductivity,
            t.conductivity,
            bt.and_then(|b| b.conductivity.as_ref()),
        ),
        young_modulus: inherit(
            own.young_modulus,
            t.young_modulus,
            bt.and_then(|b| b.young_modulus.as_ref()),
        ),
        thermal_expansion: inherit(
            own.thermal_expansion,
            t.thermal_expansion,
            bt.and_then(|b| b.thermal_expansion.as_ref()),
        ),
    }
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
    load: &LoadSpec,
    band: &Band,
    disc: &Material,
    pad: &Material,
) -> Result<FluxLoad, CaseError> {
    match load {
        LoadSpec::Vehicle(v) => {
            let partition = resolve_partition(ctx, v.partition, disc, pad)?;
            let swept_area = resolve_swept_area(ctx, v.swept_area, band)?;
            resolve_vehicle(ctx, v, partition, swept_area)
        }
        LoadSpec::Flux(f) => {
            let swept_area = resolve_swept_area(ctx, f.swept_area, band)?;
            resolve_flux(ctx, f, swept_area)
        }
        LoadSpec::Pressure(p) => {
            let partition = resolve_partition(ctx, p.partition, disc, pad)?;
            let swept_area = resolve_swept_area(ctx, p.swept_area, band)?;
            resolve_pressure(ctx, p, band, partition, swept_area)
        }
    }
}

/// σ as given, or from the contact materials.
fn resolve_partition(
    ctx: &CaseContext,
    p: Partition,
    disc: &Material,
    pad: &Material,
) -> Result<f64, CaseError> {
    match p {
        Partition::Auto => Ok(materials::partition_factor(disc, pad)),
        Partition::Value(s) => {
            check_range(ctx, "load.partition", s, 0.0, 1.0, "")?;
            Ok(s)
        }
    }
}

/// A_p as given, or 2π r_e w.
fn resolve_swept_area(ctx: &CaseContext, a: Option<f64>, band: &Band) -> Result<f64, CaseError> {
    match a {
        Some(a) => {
            check_positive(ctx, "load.swept_area", a, "m²")?;
            Ok(a)
        }
        None => Ok(2.0 * PI * band.effective_radius * band.width),
    }
}

/// The vehicle model: m, V₁, a, K1, σ, A_p, n_f → q(t).
fn resolve_vehicle(
    ctx: &CaseContext,
    l: &VehicleLoad,
    partition: f64,
    swept_area: f64,
) -> Result<FluxLoad, CaseError> {
    check_range(ctx, "load.mass", l.mass, 1.0, 1.0e5, "kg")?;
    // a duty cycle may start at standstill
    let lowest = if l.cycle.is_some() { 0.0 } else { 0.1 };
    check_range(ctx, "load.speed_kmph", l.speed_kmph, lowest, 500.0, "km/h")?;
    let deceleration = match l.deceleration {
        Deceleration::Value(a) => {
            check_range(ctx, "load.deceleration", a, 1e-3, 100.0, "m/s²")?;
            a
        }
        Deceleration::RearWheel => rear_wheel(ctx, l)?,
    };
    let k1 = match l.k1 {
        K1::Value(k) => {
            check_range(ctx, "load.k1", k, 1.0, 3.0, "")?;
            k
        }
        K1::Wheel => wheel_k1(ctx, l)?,
    };
    let faces = l.faces.unwrap_or(2.0);
    check_range(ctx, "load.faces", faces, 1.0, 2.0, "")?;
    Ok(Vehicle {
        mass: l.mass,
        speed: l.speed_kmph / 3.6,
        deceleration,
        k1,
        partition,
        swept_area,
        faces,
    }
    .flux())
}

/// a = g c μ/(1 + μ h/l), each input checked.
fn rear_wheel(ctx: &CaseContext, l: &VehicleLoad) -> Result<f64, CaseError> {
    let g = l.gravity.unwrap_or(9.81);
    check_range(ctx, "load.gravity", g, 0.1, 100.0, "m/s²")?;
    let c = l
        .rear_load_fraction
        .ok_or_else(|| ctx.input_error("load.rear_load_fraction", "missing"))?;
    check_range(ctx, "load.rear_load_fraction", c, 0.0, 1.0, "")?;
    let h = l.cg_height.unwrap_or(0.62218);
    check_range(ctx, "load.cg_height", h, 0.0, 10.0, "m")?;
    let wb = l.wheelbase.unwrap_or(1.33);
    check_range(ctx, "load.wheelbase", wb, 0.1, 20.0, "m")?;
    let mu = l.tyre_friction.unwrap_or(0.7);
    check_range(ctx, "load.tyre_friction", mu, 0.01, 2.0, "")?;
    let a = super::load::rear_wheel_deceleration(g, c, h, wb, mu);
    // the range of a given `load.deceleration`; c is the factor that can reach 0
    if !(1e-3..=100.0).contains(&a) {
        return Err(ctx.input_error(
            "load.rear_load_fraction",
            format!(
                "the rear-wheel deceleration a = g c μ/(1 + μ h/l) = {a:.3e} m/s² with c = {c:.3e} is \
                 outside the range of load.deceleration [0.001, 100] m/s² (a stop that long \
                 admits no meaningful heat input)"
            ),
        ));
    }
    Ok(a)
}

/// K1 = 1 + I_w/(m R²), I_w given or m_w R².
fn wheel_k1(ctx: &CaseContext, l: &VehicleLoad) -> Result<f64, CaseError> {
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
    Ok(super::load::rotating_mass_factor(inertia, l.mass, radius))
}

/// The flux model: q₀ (1 − t/t_d), or a table; uniform on the band.
fn resolve_flux(
    ctx: &CaseContext,
    l: &FluxLoadSpec,
    swept_area: f64,
) -> Result<FluxLoad, CaseError> {
    let (space, time) = match (l.peak_flux, l.duration, &l.table) {
        (Some(q0), Some(td), None) => {
            check_range(ctx, "load.peak_flux", q0, 0.0, 1e9, "W/m²")?;
            check_positive(ctx, "load.duration", td, "s")?;
            (
                SpaceShape::Uniform { q0 },
                TimeShape::LinearDecay { stop: td },
            )
        }
        (None, None, Some(t)) => (SpaceShape::Uniform { q0: 1.0 }, flux_table(ctx, t)?),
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

/// A `[[t, q], …]` table: at least two rows, finite, t ≥ 0, times non-decreasing with
/// at most two rows at one time (a step).
fn flux_table(ctx: &CaseContext, t: &[[f64; 2]]) -> Result<TimeShape, CaseError> {
    if t.len() < 2 {
        return Err(ctx.input_error("load.table", "needs at least two [time, flux] rows"));
    }
    for (i, w) in t.windows(2).enumerate() {
        if w[1][0] < w[0][0] || w[1][0].is_nan() {
            return Err(ctx.input_error(
                format!("load.table[{}]", i + 1),
                "times must not decrease (two equal times make a step)",
            ));
        }
        if i > 0 && w[1][0] == w[0][0] && t[i - 1][0] == w[0][0] {
            return Err(ctx.input_error(
                format!("load.table[{}]", i + 1),
                "at most two rows at one time (a step from the first value to the second)",
            ));
        }
    }
    if t.iter()
        .any(|r| !r[0].is_finite() || !r[1].is_finite() || r[0] < 0.0)
    {
        return Err(ctx.input_error("load.table", "rows must be finite with time ≥ 0"));
    }
    Ok(TimeShape::Table(t.iter().map(|r| (r[0], r[1])).collect()))
}

/// The pressure model: q(r, t) = σ f p ω₀ (1 − t/t_s) r (θ_p/360°).
fn resolve_pressure(
    ctx: &CaseContext,
    l: &PressureLoad,
    band: &Band,
    partition: f64,
    swept_area: f64,
) -> Result<FluxLoad, CaseError> {
    let f = l.friction_coefficient;
    check_range(ctx, "load.friction_coefficient", f, 0.0, 2.0, "")?;
    check_range(ctx, "load.pressure", l.pressure, 0.0, 1e9, "Pa")?;
    check_range(ctx, "load.omega0", l.omega0, 0.0, 1e5, "rad/s")?;
    let ts = l.stop_time;
    check_positive(ctx, "load.stop_time", ts, "s")?;
    let ang = l.pad_angle_deg;
    check_range(ctx, "load.pad_angle_deg", ang, 0.0, 360.0, "°")?;
    let slope = partition * f * l.pressure * l.omega0 * ang / 360.0;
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

/// The end time and the scheme.
pub fn resolve_time(
    ctx: &CaseContext,
    t: &TimeSpec,
    stop: f64,
) -> Result<(f64, Scheme), CaseError> {
    let end = match t.end {
        EndTime::Seconds(s) => {
            check_range(ctx, "time.end", s, 1e-9, 1e7, "s")?;
            s
        }
        EndTime::Stop => stop,
    };
    if !(end > 0.0 && end.is_finite()) {
        return Err(ctx.input_error("time.end", format!("end time {end} s must be > 0")));
    }
    crate::parse::check_count(ctx, "time.steps", t.steps, 1, 10_000_000, "")?;
    if t.output_every == 0 {
        return Err(ctx.input_error(
            "time.output_every",
            "0 is outside the allowed range [1, steps]",
        ));
    }
    let scheme = match t.scheme {
        SchemeName::Bdf2 => {
            if t.theta.is_some() {
                return Err(ctx.input_error("time.theta", "only used with scheme = \"theta\""));
            }
            Scheme::Bdf2
        }
        SchemeName::Theta => {
            let theta = t.theta.unwrap_or(1.0);
            check_range(ctx, "time.theta", theta, 0.5, 1.0, "")?;
            Scheme::Theta { theta }
        }
    };
    Ok((end, scheme))
}

/// The settings of the CG solvers: `solver.pcg_tolerance` and `solver.projection`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CgSettings {
    pub tolerance: f64,
    /// Earlier solutions the initial guess is projected on (0: extrapolation only).
    pub projection: usize,
}

impl CgSettings {
    /// The bytes of the projection basis on `dofs` dofs ([`projection_bytes`]).
    pub fn projection_bytes(&self, dofs: usize) -> u64 {
        projection_bytes(self.projection, dofs)
    }

    /// Set the tolerance and the projection of `pcg`.
    pub fn configure(&self, pcg: &mut solver::pcg::Pcg) {
        pcg.tolerance = self.tolerance;
        pcg.set_projection(self.projection);
    }
}

/// The bytes of a projection basis of `projection` solutions on `dofs` dofs: one
/// n-vector each.
pub fn projection_bytes(projection: usize, dofs: usize) -> u64 {
    8 * projection as u64 * dofs as u64
}

/// The resolved linear-solver choice.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LinearChoice {
    Cholesky,
    /// CG preconditioned by the f32 Cholesky factor.
    CholeskyF32 {
        cg: CgSettings,
    },
    /// CG preconditioned by the two-level p-multigrid cycle.
    Multigrid {
        cg: CgSettings,
    },
    /// Jacobi-preconditioned CG.
    Pcg {
        cg: CgSettings,
    },
    /// Decided after assembly, from the size of the Cholesky factor
    /// (docs/physics.md#linear-solver-choice): of the f64 and the f32 factor, those that
    /// fit the memory limits qualify and the one reading fewer bytes per step is taken,
    /// unless `dof_cap` is exceeded; else multigrid CG, with `cg`.
    Auto {
        cg: CgSettings,
        dof_cap: Option<usize>,
        /// `solver.memory_limit_gb` in bytes: the largest estimated peak memory.
        memory_limit: Option<u64>,
    },
}

impl LinearChoice {
    /// The CG settings, for the choices that may run CG.
    pub fn cg(&self) -> Option<CgSettings> {
        match *self {
            LinearChoice::Cholesky => None,
            LinearChoice::CholeskyF32 { cg }
            | LinearChoice::Multigrid { cg }
            | LinearChoice::Pcg { cg }
            | LinearChoice::Auto { cg, .. } => Some(cg),
        }
    }
    /// The solver of `spec` (the tolerance and the projection are checked in
    /// [`resolve`]).
    pub fn pick(spec: &SolverSpec) -> Self {
        let cg = CgSettings {
            tolerance: spec.tolerance(),
            projection: spec.projection(),
        };
        match spec.linear {
            LinearName::Cholesky => LinearChoice::Cholesky,
            LinearName::CholeskyF32 => LinearChoice::CholeskyF32 { cg },
            LinearName::Multigrid => LinearChoice::Multigrid { cg },
            LinearName::Pcg => LinearChoice::Pcg { cg },
            LinearName::Auto => LinearChoice::Auto {
                cg,
                dof_cap: spec.auto_cholesky_limit,
                memory_limit: spec.memory_limit_gb.map(|gb| (gb * 1e9) as u64),
            },
        }
    }
}
