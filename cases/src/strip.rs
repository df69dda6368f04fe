//! `model = "strip2d"`: the radial–axial strip of the disc (SPEC §3), planar as in the
//! seed's ANSYS study (unit depth) or axisymmetric (2πr), 8-node quads.

use crate::load::SpaceShape;
use crate::parse::{check_range, parse_case};

use crate::schema::{self, ConvectionSpec, Disc, LoadSpec, Pad, ProbeSpec, SeedCheck, TimeSpec};
use crate::thermal::{CaseInputs, Meshed, ThermalSetup};
use crate::{CaseContext, CaseError};
use mesh::strip::{Divisions, StripSpec};
use serde::Deserialize;
use serde_json::json;
use solver::mapping::Geometry;
use std::time::Instant;

/// A strip case file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StripCase {
    pub name: String,
    pub model: String,
    /// "planar" (default, as the seed) or "axisymmetric"
    #[serde(default = "d_geometry")]
    pub geometry: String,
    /// K, default 300
    #[serde(default = "d_t0")]
    pub initial_temperature: f64,
    pub disc: Disc,
    pub pad: Pad,
    pub load: LoadSpec,
    #[serde(default)]
    pub convection: ConvectionSpec,
    #[serde(default)]
    pub time: TimeSpec,
    #[serde(default)]
    pub mesh: StripMesh,
    #[serde(default)]
    pub probe: Vec<ProbeSpec>,
    #[serde(default)]
    pub seed_check: SeedCheck,
    pub stress: Option<toml::Value>,
    #[serde(default)]
    pub solver: schema::SolverSpec,
}
fn d_geometry() -> String {
    "planar".into()
}
fn d_t0() -> f64 {
    300.0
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
    /// Gauss points per direction in cells (2 or 3, default 3) and on edges (default 3)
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

fn divisions(
    ctx: &CaseContext,
    key: &str,
    count: Option<usize>,
    size: Option<f64>,
    default: usize,
) -> Result<Divisions, CaseError> {
    match (count, size) {
        (Some(_), Some(_)) => Err(ctx.input_error(
            format!("mesh.{key}_elements"),
            format!("give `{key}_elements` or `{key}_size`, not both"),
        )),
        (Some(n), None) => {
            if n == 0 || n > 100_000 {
                return Err(ctx.input_error(
                    format!("mesh.{key}_elements"),
                    format!("{n} is outside the allowed range [1, 100000]"),
                ));
            }
            Ok(Divisions::Count(n))
        }
        (None, Some(h)) => {
            crate::parse::check_positive(ctx, &format!("mesh.{key}_size"), h, "m")?;
            Ok(Divisions::Size(h))
        }
        (None, None) => Ok(Divisions::Count(default)),
    }
}

pub(crate) fn check_points(ctx: &CaseContext, key: &str, n: usize) -> Result<(), CaseError> {
    if (2..=5).contains(&n) {
        Ok(())
    } else {
        Err(ctx.input_error(
            key,
            format!("{n} is outside the allowed range [2, 5] Gauss points per direction"),
        ))
    }
}

/// Parse and validate a strip case and mesh it.
pub fn setup(ctx: &CaseContext, text: &str) -> Result<(ThermalSetup, StripCase), CaseError> {
    let c: StripCase = parse_case(ctx, text)?;
    let geometry = match c.geometry.as_str() {
        "planar" => Geometry::Planar { thickness: 1.0 },
        "axisymmetric" => Geometry::Axisymmetric,
        g => {
            return Err(ctx.input_error(
                "geometry",
                format!("`{g}`: expected \"planar\" or \"axisymmetric\""),
            ))
        }
    };
    let r = schema::resolve_common(
        ctx,
        &c.disc,
        &c.pad,
        &c.load,
        &c.time,
        &c.convection,
        c.initial_temperature,
    )?;
    for (i, p) in c.probe.iter().enumerate() {
        if p.theta_deg.is_some() {
            return Err(ctx.input_error(format!("probe[{i}].theta_deg"), "only for sector3d cases"));
        }
    }
    let setup = build(ctx, &c.inputs(), r, geometry, &c.geometry, &c.mesh)?;
    Ok((setup, c))
}

/// The strip setup of resolved inputs (also used for the sector's 2D comparison).
pub fn build(
    ctx: &CaseContext,
    c: &CaseInputs,
    r: schema::Resolved,
    geometry: Geometry,
    geometry_name: &str,
    m: &StripMesh,
) -> Result<ThermalSetup, CaseError> {
    check_range(ctx, "mesh.axial_grading", m.axial_grading, 1e-3, 1e3, "")?;
    check_points(ctx, "mesh.cell_points", m.cell_points)?;
    check_points(ctx, "mesh.face_points", m.face_points)?;
    let disc = c.disc;
    let clock = Instant::now();
    let spec = StripSpec {
        r_inner: disc.inner_radius,
        r_outer: disc.outer_radius,
        half_thickness: disc.half_thickness,
        radial: divisions(ctx, "radial", m.radial_elements, m.radial_size, 57)?,
        axial: divisions(ctx, "axial", m.axial_elements, m.axial_size, 2)?,
        pad_band: Some((r.band.r1, r.band.r2)),
        axial_grading: m.axial_grading,
    };
    let mesh = mesh::strip::strip(&spec).map_err(|e| crate::mesh_error(ctx, e))?;
    let quality = mesh::quality::quality(&mesh);
    let mesh_seconds = clock.elapsed().as_secs_f64();
    let sets = schema::convection_sets(
        ctx,
        c.convection,
        &mesh,
        &["friction_face_free", "inner_rim", "outer_rim"],
    )?;
    let h = disc.half_thickness;
    let re = r.band.effective_radius;
    let (probes, surface_probe) =
        crate::thermal::place_probes(ctx, &mesh, c.probes, re, h, |r, x, _| [r, x, 0.0])?;
    let flux_exact = match geometry {
        // planar: ∫ q̂ dr over the band times the depth
        Geometry::Planar { thickness } => match r.load.space {
            SpaceShape::Uniform { q0 } => q0 * (r.band.r2 - r.band.r1) * thickness,
            SpaceShape::Radial { slope } => {
                slope * 0.5 * (r.band.r2.powi(2) - r.band.r1.powi(2)) * thickness
            }
        },
        _ => r
            .load
            .space
            .band_integral(r.band.r1, r.band.r2, 2.0 * std::f64::consts::PI),
    };
    let meshed = Meshed {
        model: "strip2d",
        geometry,
        geometry_name: geometry_name.to_string(),
        convection_sets: sets,
        probes,
        surface_probe,
        cell_points: m.cell_points,
        face_points: m.face_points,
        mesh_info: json!({ "radial_elements": spec_count(&mesh, true), "axial_elements": spec_count(&mesh, false), "quality": quality }),
        mesh_seconds,
        location: |x| json!({ "r": x[0], "x": x[1] }),
        radius_of: |x| x[0],
        flux_integral_exact: Some(flux_exact),
        mesh,
    };
    ThermalSetup::new(ctx, c, r, meshed)
}

impl StripCase {
    fn inputs(&self) -> CaseInputs<'_> {
        CaseInputs {
            name: &self.name,
            disc: &self.disc,
            convection: &self.convection,
            time: &self.time,
            probes: &self.probe,
            seed_check: &self.seed_check,
            initial_temperature: self.initial_temperature,
            stress: self.stress.as_ref(),
            solver: &self.solver,
        }
    }
}

fn spec_count(mesh: &mesh::Mesh, radial: bool) -> usize {
    let n = mesh
        .face_sets
        .get(if radial { "friction_face" } else { "inner_rim" })
        .map(|s| s.len(mesh.face_kind()));
    n.unwrap_or(0)
}

/// Run a strip case end to end and write its outputs.
pub fn run(ctx: &CaseContext, text: &str) -> Result<crate::CaseOutcome, CaseError> {
    let (setup, _case) = setup(ctx, text)?;
    crate::thermal::run_and_write(ctx, &setup)
}

/// Mesh only (for `brakefe mesh`).
pub fn mesh_only(ctx: &CaseContext, text: &str) -> Result<std::path::PathBuf, CaseError> {
    let (setup, _case) = setup(ctx, text)?;
    crate::write::write_mesh_only(ctx, &setup.mesh, &setup.name)
}
