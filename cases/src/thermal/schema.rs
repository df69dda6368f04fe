//! The thermal case-file schema (`model = "strip2d"` and `"sector3d"`): one struct per
//! model, shared sub-tables, the `[load]` table as an enum of its three models, and typed
//! enums wherever the file takes a keyword. All quantities are SI: m, s, K, W, kg, Pa —
//! except `speed_kmph` (km/h) and angles in degrees (`*_deg`). README.md documents every
//! key; keep the two in step.
//!
//! Parsing: the document is a `toml::Table` read once from the text. The `model` keys (of
//! the document and of `[load]`) are read by hand and the matching struct deserialized with
//! `serde_path_to_error`, so every error keeps its dotted key (serde's own tagged enums
//! would buffer the table and lose the path). A `[load]` key of another load model is an
//! error naming the model it belongs to.

use crate::parse::{from_table, option_tables, table, tables};
use crate::{CaseContext, CaseError};
use serde::de::{self, Deserializer, Unexpected, Visitor};
use serde::Deserialize;
use std::fmt;

/// A number, or one keyword: `$name::$kw` for `$word`, `$name::$num(f64)` for a number.
macro_rules! number_or_keyword {
    ($(#[$m:meta])* $name:ident { $kw:ident = $word:literal, $num:ident($what:literal) }) => {
        $(#[$m])*
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub enum $name {
            $kw,
            $num(f64),
        }
        impl<'de> Deserialize<'de> for $name {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                struct V;
                impl Visitor<'_> for V {
                    type Value = $name;
                    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                        f.write_str(concat!("\"", $word, "\" or ", $what))
                    }
                    fn visit_f64<E: de::Error>(self, v: f64) -> Result<$name, E> {
                        Ok($name::$num(v))
                    }
                    fn visit_i64<E: de::Error>(self, v: i64) -> Result<$name, E> {
                        Ok($name::$num(v as f64))
                    }
                    fn visit_u64<E: de::Error>(self, v: u64) -> Result<$name, E> {
                        Ok($name::$num(v as f64))
                    }
                    fn visit_str<E: de::Error>(self, v: &str) -> Result<$name, E> {
                        if v == $word {
                            Ok($name::$kw)
                        } else {
                            Err(E::invalid_value(Unexpected::Str(v), &self))
                        }
                    }
                }
                d.deserialize_any(V)
            }
        }
    };
}

number_or_keyword!(
    /// `load.deceleration`: a in m/s², or the rear-wheel-limited a = g c μ/(1 + μ h/l).
    Deceleration { RearWheel = "rear_wheel", Value("a number in m/s²") }
);
number_or_keyword!(
    /// `load.k1`: the rotating-mass factor, or K1 = 1 + I_w/(m R²) of the wheel.
    K1 { Wheel = "wheel", Value("a number in [1, 3]") }
);
number_or_keyword!(
    /// `load.partition`: σ, or the contact-material formula σ = 1/(1 + √(ρ_p c_p k_p / ρ_d c_d k_d)).
    Partition { Auto = "auto", Value("a number in [0, 1]") }
);
number_or_keyword!(
    /// `time.end`: the load's stopping time, or seconds.
    EndTime { Stop = "stop", Seconds("a time in seconds") }
);

/// A material: a library name, or a table (`base` + overrides, or every value). The
/// dispatch is by hand (a string or a table) so that an error inside the table keeps its
/// key and serde's reason.
#[derive(Clone, Debug, PartialEq)]
pub enum MaterialSpec {
    Name(String),
    Table(MaterialTable),
}

impl<'de> Deserialize<'de> for MaterialSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = MaterialSpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a library material name or a material table")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<MaterialSpec, E> {
                Ok(MaterialSpec::Name(v.to_string()))
            }
            fn visit_map<A: de::MapAccess<'de>>(self, map: A) -> Result<MaterialSpec, A::Error> {
                MaterialTable::deserialize(de::value::MapAccessDeserializer::new(map))
                    .map(MaterialSpec::Table)
            }
        }
        d.deserialize_any(V)
    }
}

/// An inline material table: every value, or a `base` library material and overrides.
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
    /// K; an engineering limit (not the melting point), see [`materials::library`]
    pub max_service_temperature: Option<f64>,
    /// Pa; the peak von Mises stress is flagged above it
    pub yield_strength: Option<f64>,
    /// Pa; flagged above it when there is no yield strength
    pub tensile_strength: Option<f64>,
    /// Temperature tables `[[T, value], …]` of density, specific_heat, conductivity
    /// (replacing the base material's table of the same property; a constant given
    /// here removes the base's table for that property); young_modulus and
    /// thermal_expansion (instantaneous α) tables likewise, for the stress pass.
    pub tables: Option<Box<materials::TemperatureTables>>,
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
    /// m, default 0.040 (assumed)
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

/// `[load] model = "vehicle"`: the braking motorcycle.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleLoad {
    /// m, kg
    pub mass: f64,
    /// V₁, km/h
    pub speed_kmph: f64,
    #[serde(default = "d_decel")]
    pub deceleration: Deceleration,
    /// c (required with `deceleration = "rear_wheel"`)
    pub rear_load_fraction: Option<f64>,
    /// h, m, default 0.62218
    pub cg_height: Option<f64>,
    /// l, m, default 1.33
    pub wheelbase: Option<f64>,
    /// μ, default 0.7
    pub tyre_friction: Option<f64>,
    /// g, m/s², default 9.81
    pub gravity: Option<f64>,
    #[serde(default = "d_k1")]
    pub k1: K1,
    /// m_w, kg (I_w = m_w R²), default 12
    pub wheel_mass: Option<f64>,
    /// I_w, kg m²
    pub wheel_inertia: Option<f64>,
    /// R, m, default 0.3
    pub rolling_radius: Option<f64>,
    #[serde(default = "d_partition")]
    pub partition: Partition,
    /// A_p of one face, m² (default 2π r_e w)
    pub swept_area: Option<f64>,
    /// friction faces sharing the heat, default 2
    pub faces: Option<f64>,
    /// a duty cycle of phases (speed_kmph is then the start speed, deceleration the
    /// default of its brake phases)
    #[serde(default, deserialize_with = "crate::parse::option_table")]
    pub cycle: Option<super::cycle::CycleSpec>,
}
fn d_decel() -> Deceleration {
    Deceleration::RearWheel
}
fn d_k1() -> K1 {
    K1::Wheel
}
fn d_partition() -> Partition {
    Partition::Auto
}

/// `[load] model = "flux"`: q(t) = q₀ (1 − t/t_d), or a piecewise-linear table.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FluxLoadSpec {
    /// q₀, W/m²
    pub peak_flux: Option<f64>,
    /// t_d, s
    pub duration: Option<f64>,
    /// `[[t, q], …]`
    pub table: Option<Vec<[f64; 2]>>,
    /// A_p of one face, m² (default 2π r_e w), for `total_heat_face`
    pub swept_area: Option<f64>,
}

/// `[load] model = "pressure"`: q(r, t) = σ f p ω₀ (1 − t/t_s) r (θ_p/360°).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PressureLoad {
    pub friction_coefficient: f64,
    /// Pa
    pub pressure: f64,
    /// rad/s
    pub omega0: f64,
    /// s
    pub stop_time: f64,
    /// degrees
    pub pad_angle_deg: f64,
    #[serde(default = "d_partition")]
    pub partition: Partition,
    /// A_p of one face, m² (default 2π r_e w), for the summary
    pub swept_area: Option<f64>,
}

/// `[load]`, by its `model` key.
#[derive(Clone, Debug)]
pub enum LoadSpec {
    Vehicle(VehicleLoad),
    Flux(FluxLoadSpec),
    Pressure(PressureLoad),
}

/// The load models and the keys of each (besides `model`).
pub fn load_models() -> [(&'static str, &'static [&'static str]); 3] {
    [
        ("vehicle", crate::parse::struct_fields::<VehicleLoad>()),
        ("flux", crate::parse::struct_fields::<FluxLoadSpec>()),
        ("pressure", crate::parse::struct_fields::<PressureLoad>()),
    ]
}

impl LoadSpec {
    /// Parse the `[load]` table: read `model`, refuse keys of the other models (naming
    /// the model they belong to), then deserialize the model's struct.
    pub fn parse(ctx: &CaseContext, mut table: toml::Table) -> Result<Self, CaseError> {
        let models = load_models();
        let names: Vec<String> = models.iter().map(|(m, _)| format!("\"{m}\"")).collect();
        let model = match table.remove("model") {
            Some(toml::Value::String(m)) => m,
            Some(other) => {
                return Err(ctx.input_error(
                    "load.model",
                    format!("{other} must be one of {}", names.join(", ")),
                ))
            }
            None => {
                return Err(ctx.input_error(
                    "load.model",
                    format!("missing; expected one of {}", names.join(", ")),
                ))
            }
        };
        let Some((_, own)) = models.iter().find(|(m, _)| *m == model) else {
            return Err(ctx.input_error(
                "load.model",
                format!("`{model}`: expected one of {}", names.join(", ")),
            ));
        };
        for key in table.keys() {
            if own.contains(&key.as_str()) {
                continue;
            }
            let owners: Vec<String> = models
                .iter()
                .filter(|(_, f)| f.contains(&key.as_str()))
                .map(|(m, _)| format!("`{m}`"))
                .collect();
            if !owners.is_empty() {
                let noun = if owners.len() == 1 { "model" } else { "models" };
                return Err(ctx.input_error(
                    format!("load.{key}"),
                    format!(
                        "`load.{key}` belongs to load {noun} {}, not `{model}`",
                        owners.join(", ")
                    ),
                ));
            }
        }
        Ok(match model.as_str() {
            "vehicle" => LoadSpec::Vehicle(from_table(ctx, "load", table)?),
            "flux" => LoadSpec::Flux(from_table(ctx, "load", table)?),
            _ => LoadSpec::Pressure(from_table(ctx, "load", table)?),
        })
    }
}

/// `[convection]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConvectionSpec {
    /// h, W/(m² K), default 12 (as read; assumed). 0 = adiabatic.
    #[serde(default = "d_h")]
    pub film_coefficient: f64,
    /// K, default 300
    #[serde(default = "d_ambient")]
    pub ambient: f64,
    /// face sets that convect (default: every face but the pad band, mid-plane and cuts)
    pub sets: Option<Vec<String>>,
    /// h(V) = film_coefficient + coefficient · V^exponent with the vehicle speed V (m/s)
    /// of the braking load; film_coefficient is then the still-air value
    pub speed_law: Option<SpeedLaw>,
}

/// `convection.speed_law`: h(V) = h₀ + c·Vⁿ.
#[derive(Clone, Debug, Deserialize, serde::Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SpeedLaw {
    /// c, W/(m² K) per (m/s)ⁿ
    pub coefficient: f64,
    /// n
    pub exponent: f64,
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
            speed_law: None,
        }
    }
}

/// One `[[radiation]]` table: εσ(T⁴ − T_sur⁴) from face sets.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RadiationSpec {
    /// ε ∈ (0, 1]
    pub emissivity: f64,
    /// T_sur, K (default: `convection.ambient`)
    pub surroundings: Option<f64>,
    /// face sets that radiate (default: the convection default sets)
    pub sets: Option<Vec<String>>,
}

/// `time.scheme`
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
pub enum SchemeName {
    /// 2nd-order backward differences (L-stable), the default
    #[default]
    Bdf2,
    /// the θ-method with `time.theta`
    Theta,
}

/// `[time]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec {
    /// "stop" (default) or seconds
    #[serde(default = "d_end")]
    pub end: EndTime,
    /// default 200
    #[serde(default = "d_steps")]
    pub steps: usize,
    #[serde(default)]
    pub scheme: SchemeName,
    /// θ ∈ [0.5, 1], default 1 (with scheme = "theta")
    pub theta: Option<f64>,
    /// write fields every n steps (and the last), default 10
    #[serde(default = "d_every")]
    pub output_every: usize,
}
fn d_end() -> EndTime {
    EndTime::Stop
}
fn d_steps() -> usize {
    200
}
fn d_every() -> usize {
    10
}
impl Default for TimeSpec {
    fn default() -> Self {
        TimeSpec {
            end: d_end(),
            steps: d_steps(),
            scheme: SchemeName::Bdf2,
            theta: None,
            output_every: d_every(),
        }
    }
}

/// Largest estimated size of one case's output files, bytes.
pub const MAX_OUTPUT_BYTES: f64 = 1e10;

impl TimeSpec {
    /// Refuse a run that would write more than [`crate::parse::MAX_FILES`] files
    /// (⌈steps / output_every⌉ + 1 field files, the stress times, `result.pvd`,
    /// `history.csv`, `summary.json`) or, when the node count is known before meshing (the
    /// strip), more than [`MAX_OUTPUT_BYTES`]: files × nodes × (3 coordinates + `arrays`
    /// values) × 8 B × 2 (base64 and connectivity), before anything is solved.
    pub fn check_output_budget(
        &self,
        ctx: &CaseContext,
        stress_times: usize,
        nodes: Option<f64>,
        arrays: usize,
    ) -> Result<(), CaseError> {
        if self.output_every == 0 || self.steps == 0 {
            return Ok(()); // out of range: resolve names it
        }
        let fields = self.steps.div_ceil(self.output_every) as f64 + 1.0;
        let files = fields + stress_times as f64 + 3.0;
        let limit = crate::parse::MAX_FILES;
        if files > limit as f64 {
            return Err(ctx.input_error(
                "time.output_every",
                format!(
                    "{} steps written every {} steps make {files:.0} files; at most {limit} per \
                     case: raise time.output_every or lower time.steps",
                    self.steps, self.output_every
                ),
            ));
        }
        let Some(nodes) = nodes else { return Ok(()) };
        let bytes = fields * nodes * (3 + arrays) as f64 * 16.0;
        if bytes > MAX_OUTPUT_BYTES {
            return Err(ctx.input_error(
                "time.output_every",
                format!(
                    "{fields:.0} field files of ~{nodes:.0} nodes make ~{:.1} GB; at most {:.0} GB \
                     per case: raise time.output_every or coarsen the mesh",
                    bytes / 1e9,
                    MAX_OUTPUT_BYTES / 1e9
                ),
            ));
        }
        Ok(())
    }
}

/// `[[probe]]`: a point where the temperature history is recorded (interpolated).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProbeSpec {
    pub name: String,
    /// radius, m
    pub r: f64,
    /// axial depth from the friction face, m
    pub x: f64,
    /// sector only: angle, degrees (default: half the sector angle)
    pub theta_deg: Option<f64>,
}

/// `[seed_check]`: the seed's average-rise check.
#[derive(Clone, Debug, Deserialize, PartialEq)]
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

/// `solver.linear`
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
pub enum LinearName {
    /// the f64 or the f32 Cholesky factor, whichever fits and reads fewer bytes per
    /// step, else multigrid-preconditioned CG (default); see
    /// docs/physics.md#linear-solver-choice
    #[default]
    Auto,
    Cholesky,
    /// f64 conjugate gradients preconditioned by a single-precision Cholesky factor
    CholeskyF32,
    /// f64 conjugate gradients preconditioned by the two-level p-multigrid cycle (the
    /// linear field on the cells' corners as the coarse level)
    Multigrid,
    /// Jacobi-preconditioned conjugate gradients
    Pcg,
}

/// `[solver]`: the linear solver of the time steps.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SolverSpec {
    #[serde(default)]
    pub linear: LinearName,
    /// relative residual of the CG solvers, default 1e-12 ([`SolverSpec::tolerance`]);
    /// refused with `linear = "cholesky"`, which has no CG
    #[serde(default)]
    pub pcg_tolerance: Option<f64>,
    /// CG solvers: the initial guess of each solve is the A-orthogonal projection of the
    /// solution on up to this many earlier solutions (0: the quadratic extrapolation
    /// alone); default 16 ([`SolverSpec::projection`]), at most [`MAX_PROJECTION`];
    /// refused with `linear = "cholesky"`
    #[serde(default)]
    pub projection: Option<usize>,
    /// "auto": multigrid-preconditioned CG above this many dofs even when a factor
    /// fits (an explicit cap; default none).
    #[serde(default)]
    pub auto_cholesky_limit: Option<usize>,
    /// "auto": the estimated peak memory of the run may not exceed this many GB (the
    /// f64 factor, else the f32 factor, else multigrid CG; default none, only the
    /// factor limit).
    #[serde(default)]
    pub memory_limit_gb: Option<f64>,
}
/// The default `solver.pcg_tolerance`.
pub const PCG_TOLERANCE: f64 = 1e-12;
/// The default `solver.projection` and its largest value.
pub const PROJECTION: usize = 16;
pub const MAX_PROJECTION: usize = 64;

impl SolverSpec {
    /// `pcg_tolerance`, or its default.
    pub fn tolerance(&self) -> f64 {
        self.pcg_tolerance.unwrap_or(PCG_TOLERANCE)
    }
    /// `projection`, or its default.
    pub fn projection(&self) -> usize {
        self.projection.unwrap_or(PROJECTION)
    }
}
impl Default for SolverSpec {
    fn default() -> Self {
        SolverSpec {
            linear: LinearName::Auto,
            pcg_tolerance: None,
            projection: None,
            auto_cholesky_limit: None,
            memory_limit_gb: None,
        }
    }
}

/// `stress.idealisation`
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
pub enum IdealisationName {
    PlaneStress,
    PlaneStrain,
    Axisymmetric,
    Solid,
}

/// `stress.constraints[i].component`: strip r|radial, x|axial; sector x|y|z|axial|r|radial.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
pub enum Component {
    R,
    Radial,
    X,
    Axial,
    Y,
    Z,
}

/// A time of the thermal run for the stress pass: seconds, or a named time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StressTime {
    /// the time of the peak temperature
    Peak,
    /// the stop time
    Stop,
    /// every output time
    All,
    Seconds(f64),
}

impl<'de> Deserialize<'de> for StressTime {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = StressTime;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("seconds or one of \"peak\", \"stop\", \"all\"")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<StressTime, E> {
                Ok(StressTime::Seconds(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<StressTime, E> {
                Ok(StressTime::Seconds(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<StressTime, E> {
                Ok(StressTime::Seconds(v as f64))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<StressTime, E> {
                match v {
                    "peak" => Ok(StressTime::Peak),
                    "stop" => Ok(StressTime::Stop),
                    "all" => Ok(StressTime::All),
                    _ => Err(E::invalid_value(Unexpected::Str(v), &self)),
                }
            }
        }
        d.deserialize_any(V)
    }
}

/// `u_component = value` on a named node set.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ConstraintSpec {
    pub set: String,
    pub component: Component,
    /// Prescribed displacement, m (default 0).
    #[serde(default)]
    pub value: f64,
}

/// The `[stress]` table of a strip or sector case.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct StressSection {
    /// Run the stress analysis (default false).
    #[serde(default)]
    pub enabled: bool,
    /// default: planar strip → plane_stress (as in ANSYS), axisymmetric strip →
    /// axisymmetric, sector → solid.
    #[serde(default)]
    pub idealisation: Option<IdealisationName>,
    /// Times to solve at (default ["all"]).
    #[serde(default)]
    pub times: Option<Vec<StressTime>>,
    /// Displacement constraints; absent → the documented defaults.
    #[serde(default, deserialize_with = "option_tables")]
    pub constraints: Option<Vec<ConstraintSpec>>,
    /// T_ref in K (default: the initial temperature).
    #[serde(default)]
    pub reference_temperature: Option<f64>,
    /// Fix `inner_rim` radially (a rigid hub), default false.
    #[serde(default)]
    pub hub_constraint: bool,
    /// The solver of K u = f: "auto" (default: Cholesky when its factor fits the factor
    /// memory limit, else multigrid), "cholesky" or "multigrid" (CG with the two-level
    /// p-multigrid cycle, no factor of K).
    #[serde(default)]
    pub linear: StressLinear,
    /// Relative residual of the multigrid CG solve ("multigrid", or "auto" when it takes
    /// multigrid), [1e-14, 1e-3], default 1e-10.
    #[serde(default)]
    pub pcg_tolerance: Option<f64>,
}

/// `stress.linear`.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum StressLinear {
    #[default]
    Auto,
    Cholesky,
    Multigrid,
}

/// The default `stress.pcg_tolerance`.
pub const STRESS_PCG_TOLERANCE: f64 = 1e-10;

/// `geometry` of a strip.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
pub enum StripGeometry {
    /// unit depth, as the seed's ANSYS study (default)
    #[default]
    Planar,
    /// 2πr
    Axisymmetric,
}

impl StripGeometry {
    pub fn name(self) -> &'static str {
        match self {
            StripGeometry::Planar => "planar",
            StripGeometry::Axisymmetric => "axisymmetric",
        }
    }
}

/// `[mesh]` of a strip: counts or sizes per direction.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StripMesh {
    /// radial element count (default: from `radial_size`, else 57)
    pub radial_elements: Option<usize>,
    /// target radial element size, m
    pub radial_size: Option<f64>,
    /// axial element count through the half thickness (default 2, as the seed)
    pub axial_elements: Option<usize>,
    pub axial_size: Option<f64>,
    /// last/first axial element size (>1: finer at the friction face), default 1
    #[serde(default = "d_grading")]
    pub axial_grading: f64,
    /// Gauss points per direction in cells (2..5, default 3) and on edges (default 3)
    #[serde(default = "d_points")]
    pub cell_points: usize,
    #[serde(default = "d_points")]
    pub face_points: usize,
}
fn d_grading() -> f64 {
    1.0
}
fn d_points() -> usize {
    3
}
impl Default for StripMesh {
    fn default() -> Self {
        StripMesh {
            radial_elements: None,
            radial_size: None,
            axial_elements: None,
            axial_size: None,
            axial_grading: 1.0,
            cell_points: 3,
            face_points: 3,
        }
    }
}

/// Largest strip mesh, in elements. A Quad8 strip has ~3 nodes per element; at the
/// limit one output file holds ~3e6 nodes × 2 arrays × 8 B ≈ 50 MB and the Cholesky factor
/// of a 2D mesh (fill ~ n log n) about 1 GB.
pub const MAX_STRIP_ELEMENTS: usize = 1_000_000;

impl StripMesh {
    /// The element count of one direction as the mesher will make it: the count given,
    /// or ⌈length / size⌉ (+ 2 for the pad-band edges radially), or the default; `None`
    /// for a size that is not a positive number (the mesher names that error).
    fn direction(
        count: Option<usize>,
        size: Option<f64>,
        length: f64,
        extra: f64,
        default: usize,
    ) -> Option<f64> {
        match (count, size) {
            (Some(n), _) => Some(n as f64),
            (None, Some(h)) if h.is_finite() && h > 0.0 => Some((length / h).ceil() + extra),
            (None, Some(_)) => None,
            (None, None) => Some(default as f64),
        }
    }

    /// Refuse a strip mesh of more than [`MAX_STRIP_ELEMENTS`] elements before anything is
    /// allocated, naming the key (`mesh.radial_elements`/`_size` or the axial one) of the
    /// larger count.
    /// Returns the estimated node count, (2n_r + 1)(2n_a + 1) − n_r n_a, when known.
    pub fn check_budget(&self, ctx: &CaseContext, disc: &Disc) -> Result<Option<f64>, CaseError> {
        let length = (disc.outer_radius - disc.inner_radius).abs();
        let radial = Self::direction(self.radial_elements, self.radial_size, length, 2.0, 57);
        let axial = Self::direction(
            self.axial_elements,
            self.axial_size,
            disc.half_thickness.abs(),
            0.0,
            2,
        );
        let (Some(nr), Some(na)) = (radial, axial) else {
            return Ok(None);
        };
        let total = nr * na;
        if !total.is_finite() || total <= MAX_STRIP_ELEMENTS as f64 {
            return Ok(Some((2.0 * nr + 1.0) * (2.0 * na + 1.0) - total));
        }
        let (dir, given_size) = if nr >= na {
            ("radial", self.radial_size.is_some())
        } else {
            ("axial", self.axial_size.is_some())
        };
        let key = format!(
            "mesh.{dir}_{}",
            if given_size { "size" } else { "elements" }
        );
        Err(ctx.input_error(
            key,
            format!(
                "the strip mesh would have {nr:.0} × {na:.0} = {total:.3e} elements; \
                 at most {MAX_STRIP_ELEMENTS} are allowed"
            ),
        ))
    }
}

/// `[sector]`: the angle and the holes.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SectorGeometry {
    /// degrees, [1, 360], default 60
    #[serde(default = "d_angle")]
    pub angle_deg: f64,
    /// default: four Ø 6 mm holes at (60 mm, 12°), (75, 24°), (90, 36°), (105, 48°) (assumed)
    #[serde(default = "d_holes", deserialize_with = "tables")]
    pub holes: Vec<HoleSpec>,
}
fn d_angle() -> f64 {
    60.0
}
fn d_holes() -> Vec<HoleSpec> {
    [(0.060, 12.0), (0.075, 24.0), (0.090, 36.0), (0.105, 48.0)]
        .into_iter()
        .map(|(r, theta_deg)| HoleSpec {
            r,
            theta_deg,
            diameter: 0.006,
        })
        .collect()
}
impl Default for SectorGeometry {
    fn default() -> Self {
        SectorGeometry {
            angle_deg: d_angle(),
            holes: d_holes(),
        }
    }
}

/// A hole: centre radius (m), angle (degrees), diameter (m).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HoleSpec {
    pub r: f64,
    pub theta_deg: f64,
    pub diameter: f64,
}

/// `[mesh]` of a sector.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SectorMesh {
    /// target element size away from holes, m (default 0.004)
    #[serde(default = "d_size")]
    pub size: f64,
    /// size at hole walls / size, (0, 1] (default 0.25)
    #[serde(default = "d_ratio")]
    pub hole_size_ratio: f64,
    /// largest chord sagitta on arcs, m (default 2e-5)
    #[serde(default = "d_chord")]
    pub chord_tolerance: f64,
    /// brick layers through the half thickness (default 2; the seed used 1)
    #[serde(default = "d_layers")]
    pub layers: usize,
    /// element budget (default 200 000)
    #[serde(default = "d_budget")]
    pub max_elements: usize,
    #[serde(default = "d_points")]
    pub cell_points: usize,
    #[serde(default = "d_points")]
    pub face_points: usize,
}
fn d_size() -> f64 {
    0.004
}
fn d_ratio() -> f64 {
    0.25
}
fn d_chord() -> f64 {
    2e-5
}
fn d_layers() -> usize {
    2
}
fn d_budget() -> usize {
    200_000
}
impl Default for SectorMesh {
    fn default() -> Self {
        SectorMesh {
            size: d_size(),
            hole_size_ratio: d_ratio(),
            chord_tolerance: d_chord(),
            layers: d_layers(),
            max_elements: d_budget(),
            cell_points: 3,
            face_points: 3,
        }
    }
}

/// `[compare]`: the 2D strips solved beside the sector for the 2D-vs-3D table.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Compare {
    /// default true
    #[serde(default = "d_true")]
    pub strip: bool,
    /// radial elements of the comparison strips (default 57)
    #[serde(default = "d_radial")]
    pub radial_elements: usize,
}
fn d_true() -> bool {
    true
}
fn d_radial() -> usize {
    57
}
impl Default for Compare {
    fn default() -> Self {
        Compare {
            strip: true,
            radial_elements: d_radial(),
        }
    }
}

fn d_t0() -> f64 {
    300.0
}

/// A `strip2d` case file (without `model` and `[load]`, which are read by hand).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StripDoc {
    pub name: String,
    #[serde(default)]
    pub geometry: StripGeometry,
    /// K, default 300
    #[serde(default = "d_t0")]
    pub initial_temperature: f64,
    #[serde(deserialize_with = "table")]
    pub disc: Disc,
    #[serde(deserialize_with = "table")]
    pub pad: Pad,
    #[serde(default, deserialize_with = "table")]
    pub convection: ConvectionSpec,
    #[serde(default, deserialize_with = "tables")]
    pub radiation: Vec<RadiationSpec>,
    #[serde(default, deserialize_with = "table")]
    pub time: TimeSpec,
    #[serde(default, deserialize_with = "table")]
    pub mesh: StripMesh,
    #[serde(default, deserialize_with = "tables")]
    pub probe: Vec<ProbeSpec>,
    #[serde(default, deserialize_with = "table")]
    pub seed_check: SeedCheck,
    #[serde(default, deserialize_with = "table")]
    pub stress: StressSection,
    #[serde(default, deserialize_with = "table")]
    pub solver: SolverSpec,
}

/// A `sector3d` case file (without `model` and `[load]`, which are read by hand).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SectorDoc {
    pub name: String,
    /// K, default 300
    #[serde(default = "d_t0")]
    pub initial_temperature: f64,
    #[serde(deserialize_with = "table")]
    pub disc: Disc,
    #[serde(deserialize_with = "table")]
    pub pad: Pad,
    #[serde(default, deserialize_with = "table")]
    pub convection: ConvectionSpec,
    #[serde(default, deserialize_with = "tables")]
    pub radiation: Vec<RadiationSpec>,
    #[serde(default, deserialize_with = "table")]
    pub time: TimeSpec,
    #[serde(default, deserialize_with = "table")]
    pub sector: SectorGeometry,
    #[serde(default, deserialize_with = "table")]
    pub mesh: SectorMesh,
    #[serde(default, deserialize_with = "tables")]
    pub probe: Vec<ProbeSpec>,
    #[serde(default, deserialize_with = "table")]
    pub seed_check: SeedCheck,
    #[serde(default, deserialize_with = "table")]
    pub compare: Compare,
    #[serde(default, deserialize_with = "table")]
    pub stress: StressSection,
    #[serde(default, deserialize_with = "table")]
    pub solver: SolverSpec,
}

/// The tables shared by both thermal models.
#[derive(Clone, Debug)]
pub struct Common {
    pub name: String,
    pub initial_temperature: f64,
    pub disc: Disc,
    pub pad: Pad,
    pub load: LoadSpec,
    pub convection: ConvectionSpec,
    pub radiation: Vec<RadiationSpec>,
    pub time: TimeSpec,
    pub probe: Vec<ProbeSpec>,
    pub seed_check: SeedCheck,
    pub stress: StressSection,
    pub solver: SolverSpec,
}

/// The model-specific tables.
#[derive(Clone, Debug)]
pub enum ModelSpec {
    Strip {
        geometry: StripGeometry,
        mesh: StripMesh,
    },
    Sector {
        sector: SectorGeometry,
        mesh: SectorMesh,
        compare: Compare,
    },
    /// `model = "mesh"`: an imported mesh.
    Mesh(Box<super::mesh_schema::MeshSpec>),
}

/// Extra field files of the stress pass: one per named stress time at most.
fn stress_files(s: &StressSection) -> usize {
    match (&s.enabled, &s.times) {
        (true, Some(t)) => t.len(),
        _ => 0,
    }
}

/// Values per node in a field file: temperature and its rise; with stress also the
/// displacement (3), stress (6), von Mises (1) and principal stresses (3).
fn arrays(s: &StressSection) -> usize {
    if s.enabled {
        15
    } else {
        2
    }
}

/// A parsed thermal case.
#[derive(Clone, Debug)]
pub struct ThermalCase {
    pub common: Common,
    pub model: ModelSpec,
}

/// Which thermal model a document is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ThermalKind {
    Strip,
    Sector,
    Mesh,
}

/// The [`Common`] part of a strip or sector document (the two share these tables).
macro_rules! common_of {
    ($d:ident, $load:ident) => {
        Common {
            name: $d.name,
            initial_temperature: $d.initial_temperature,
            disc: $d.disc,
            pad: $d.pad,
            load: $load,
            convection: $d.convection,
            radiation: $d.radiation,
            time: $d.time,
            probe: $d.probe,
            seed_check: $d.seed_check,
            stress: $d.stress,
            solver: $d.solver,
        }
    };
}

impl ThermalCase {
    /// Parse a thermal case document (the `model` key already read as `kind`).
    pub fn parse(
        ctx: &CaseContext,
        kind: ThermalKind,
        mut doc: toml::Table,
    ) -> Result<Self, CaseError> {
        doc.remove("model");
        let load = match doc.remove("load") {
            Some(toml::Value::Table(t)) => LoadSpec::parse(ctx, t)?,
            Some(_) => return Err(ctx.input_error("load", "must be a table")),
            None => return Err(ctx.input_error("load", "missing")),
        };
        Ok(match kind {
            ThermalKind::Strip => {
                let d: StripDoc = from_table(ctx, "", doc)?;
                crate::parse::check_name(ctx, &d.name)?;
                let nodes = d.mesh.check_budget(ctx, &d.disc)?;
                d.time.check_output_budget(
                    ctx,
                    stress_files(&d.stress),
                    nodes,
                    arrays(&d.stress),
                )?;
                ThermalCase {
                    common: common_of!(d, load),
                    model: ModelSpec::Strip {
                        geometry: d.geometry,
                        mesh: d.mesh,
                    },
                }
            }
            ThermalKind::Sector => {
                let d: SectorDoc = from_table(ctx, "", doc)?;
                crate::parse::check_name(ctx, &d.name)?;
                // below ~1° the sector is a sliver the mesher cannot resolve
                let angle = d.sector.angle_deg;
                crate::parse::check_range(ctx, "sector.angle_deg", angle, 1.0, 360.0, "°")?;
                d.time.check_output_budget(
                    ctx,
                    stress_files(&d.stress),
                    None,
                    arrays(&d.stress),
                )?;
                ThermalCase {
                    common: common_of!(d, load),
                    model: ModelSpec::Sector {
                        sector: d.sector,
                        mesh: d.mesh,
                        compare: d.compare,
                    },
                }
            }
            ThermalKind::Mesh => {
                let d: super::mesh_schema::MeshDoc = from_table(ctx, "", doc)?;
                d.time.check_output_budget(
                    ctx,
                    stress_files(&d.stress),
                    None,
                    arrays(&d.stress),
                )?;
                let (common, spec) = d.split(ctx, load)?;
                ThermalCase {
                    common,
                    model: ModelSpec::Mesh(Box::new(spec)),
                }
            }
        })
    }
}
