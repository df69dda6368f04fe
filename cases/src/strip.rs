//! `model = "strip2d"`: the radial–axial strip of the disc (SPEC §3), planar as in the
//! seed's ANSYS study (unit depth) or axisymmetric (2πr), 8-node quads.

use crate::parse::{check_range, parse_case};
use crate::schema::{self, ConvectionSpec, Disc, LoadSpec, Pad, ProbeSpec, SeedCheck, TimeSpec};
use crate::thermal::{Probe, ThermalSetup};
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

fn divisions(ctx: &CaseContext, key: &str, count: Option<usize>, size: Option<f64>, default: usize) -> Result<Divisions, CaseError> {
    match (count, size) {
        (Some(_), Some(_)) => Err(ctx.input_error(format!("mesh.{key}_elements"), format!("give `{key}_elements` or `{key}_size`, not both"))),
        (Some(n), None) => {
            if n == 0 || n > 100_000 {
                return Err(ctx.input_error(format!("mesh.{key}_elements"), format!("{n} is outside the allowed range [1, 100000]")));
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
        Err(ctx.input_error(key, format!("{n} is outside the allowed range [2, 5] Gauss points per direction")))
    }
}

/// Parse and validate a strip case and mesh it.
pub fn setup(ctx: &CaseContext, text: &str) -> Result<(ThermalSetup, StripCase), CaseError> {
    let c: StripCase = parse_case(ctx, text)?;
    let geometry = match c.geometry.as_str() {
        "planar" => Geometry::Planar { thickness: 1.0 },
        "axisymmetric" => Geometry::Axisymmetric,
        g => return Err(ctx.input_error("geometry", format!("`{g}`: expected \"planar\" or \"axisymmetric\""))),
    };
    check_range(ctx, "initial_temperature", c.initial_temperature, 1.0, 5000.0, "K")?;
    schema::check_disc(ctx, &c.disc)?;
    let disc = c.disc.material.resolve(ctx, "disc.material")?;
    let pad = c.pad.material.resolve(ctx, "pad.material")?;
    let band = schema::resolve_band(ctx, &c.pad, &c.disc)?;
    let load = schema::resolve_load(ctx, &c.load, &band, &disc, &pad)?;
    let (end_time, scheme) = schema::resolve_time(ctx, &c.time, load.summary.stop_time)?;
    check_range(ctx, "convection.film_coefficient", c.convection.film_coefficient, 0.0, 1e6, "W/(m² K)")?;
    check_range(ctx, "convection.ambient", c.convection.ambient, 1.0, 5000.0, "K")?;
    check_range(ctx, "mesh.axial_grading", c.mesh.axial_grading, 1e-3, 1e3, "")?;
    check_points(ctx, "mesh.cell_points", c.mesh.cell_points)?;
    check_points(ctx, "mesh.face_points", c.mesh.face_points)?;

    let clock = Instant::now();
    let spec = StripSpec {
        r_inner: c.disc.inner_radius,
        r_outer: c.disc.outer_radius,
        half_thickness: c.disc.half_thickness,
        radial: divisions(ctx, "radial", c.mesh.radial_elements, c.mesh.radial_size, 57)?,
        axial: divisions(ctx, "axial", c.mesh.axial_elements, c.mesh.axial_size, 2)?,
        pad_band: Some((band.r1, band.r2)),
        axial_grading: c.mesh.axial_grading,
    };
    let mesh = mesh::strip::strip(&spec).map_err(|e| match e {
        mesh::MeshError::Input { key, reason } => ctx.input_error(key, reason),
        other => CaseError::Analysis { file: ctx.file.clone(), reason: other.to_string() },
    })?;
    let quality = mesh::quality::quality(&mesh);
    let mesh_seconds = clock.elapsed().as_secs_f64();

    let sets = match &c.convection.sets {
        Some(s) => {
            for (i, name) in s.iter().enumerate() {
                if !mesh.face_sets.contains_key(name) {
                    let known: Vec<&str> = mesh.face_sets.keys().map(String::as_str).collect();
                    return Err(ctx.input_error(format!("convection.sets[{i}]"), format!("unknown set `{name}`; known: {}", known.join(", "))));
                }
            }
            s.clone()
        }
        None => vec!["friction_face_free".into(), "inner_rim".into(), "outer_rim".into()],
    };
    let h = c.disc.half_thickness;
    let re = band.effective_radius;
    let defaults = [("surface", 0.0), ("mid_depth", 0.5 * h), ("mid_plane", h)];
    let mut probes = Vec::new();
    if c.probe.is_empty() {
        for (n, x) in defaults {
            probes.push(Probe::locate(ctx, &mesh, n, [re, x, 0.0], "probe")?);
        }
    }
    for (i, p) in c.probe.iter().enumerate() {
        if p.theta_deg.is_some() {
            return Err(ctx.input_error(format!("probe[{i}].theta_deg"), "only for sector3d cases"));
        }
        if p.name.is_empty() || p.name.contains(',') || probes.iter().any(|q: &Probe| q.name == p.name) {
            return Err(ctx.input_error(format!("probe[{i}].name"), format!("`{}` must be non-empty, unique and without commas", p.name)));
        }
        probes.push(Probe::locate(ctx, &mesh, &p.name, [p.r, p.x, 0.0], &format!("probe[{i}]"))?);
    }
    let surface_probe = Probe::locate(ctx, &mesh, "surface_re", [re, 0.0, 0.0], "pad")?;
    let setup = ThermalSetup {
        name: c.name.clone(),
        model: "strip2d".into(),
        geometry,
        geometry_name: c.geometry.clone(),
        disc,
        pad,
        band,
        load,
        convection_sets: sets,
        film_coefficient: c.convection.film_coefficient,
        ambient: c.convection.ambient,
        initial_temperature: c.initial_temperature,
        end_time,
        steps: c.time.steps,
        scheme,
        output_every: c.time.output_every,
        probes,
        surface_probe,
        seed_check: c.seed_check.clone(),
        cell_points: c.mesh.cell_points,
        face_points: c.mesh.face_points,
        mesh_info: json!({ "radial_elements": spec_count(&mesh, true), "axial_elements": spec_count(&mesh, false), "quality": quality }),
        mesh,
        mesh_seconds,
        location: |x| json!({ "r": x[0], "x": x[1] }),
        radius_of: |x| x[0],
    };
    Ok((setup, c))
}

fn spec_count(mesh: &mesh::Mesh, radial: bool) -> usize {
    let n = mesh.face_sets.get(if radial { "friction_face" } else { "inner_rim" }).map(|s| s.len(mesh.face_kind()));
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
