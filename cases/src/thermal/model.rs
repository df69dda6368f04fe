//! Resolved inputs → the finite-element model: mesh, face sets with their boundary
//! conditions, probes located in the mesh, the exact flux integral of the pad band.
//!
//! Strip and sector differ here only in how they mesh, where a probe (r, x, θ) lies in
//! mesh coordinates, and how a mesh point is reported; [`Model`] holds those operations.
//! The strip is the radial–axial section (coordinates (r, x, 0)), planar (unit depth, as
//! the seed's ANSYS study) or axisymmetric (2πr), 8-node quads; the sector is the 1/6
//! sector of the vented (drilled) disc, coordinates (x, y, z) with z the depth, Hex20.

use super::load::SpaceShape;
use super::mesh_model::{MeshModel, MeshSummary, PAD_BAND};
use super::resolve::{Band, LinearChoice, Resolved};
use super::schema::{ProbeSpec, SectorGeometry, SectorMesh, StripGeometry, StripMesh};
use crate::parse::{check_positive, check_range};
use crate::{CaseContext, CaseError};
use mesh::sector::{Hole, SectorReport, SectorSpec};
use mesh::strip::{Divisions, StripSpec};
use mesh::Mesh;
use serde::Serialize;
use solver::heat::{interpolation_weights, locate};
use solver::mapping::Geometry;
use std::f64::consts::PI;
use std::sync::Arc;
use std::time::Instant;

/// The strip model: its geometry and `[mesh]` table.
#[derive(Clone, Debug)]
pub struct StripModel {
    pub geometry: StripGeometry,
    pub mesh: StripMesh,
}

/// The sector model: its `[sector]` and `[mesh]` tables.
#[derive(Clone, Debug)]
pub struct SectorModel {
    pub sector: SectorGeometry,
    pub mesh: SectorMesh,
}

/// The thermal models.
#[derive(Clone, Debug)]
pub enum Model {
    Strip(StripModel),
    Sector(SectorModel),
    Mesh(Box<MeshModel>),
}

/// A mesh point as reported in `summary.json`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Location {
    Strip {
        r: f64,
        x: f64,
    },
    Sector {
        x: f64,
        y: f64,
        z: f64,
        r: f64,
        theta_deg: f64,
    },
    /// A point of an imported 3D mesh and its distance from the disc axis.
    Mesh {
        x: f64,
        y: f64,
        z: f64,
        r: f64,
    },
}

/// The mesh part of `summary.json`.
#[derive(Clone, Debug, Serialize)]
#[serde(untagged)]
pub enum MeshInfo {
    Strip {
        radial_elements: usize,
        axial_elements: usize,
        quality: mesh::quality::QualityReport,
    },
    Sector {
        spec: Box<SectorSpec>,
        report: Box<SectorReport>,
    },
    Mesh(Box<MeshSummary>),
}

/// Convection on one face set (summary.json `convection.by_set`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SetFilm {
    pub set: String,
    /// h, W/(m² K)
    pub film_coefficient: f64,
    /// T∞, K
    pub ambient: f64,
    /// mesh cases: h(V) = film_coefficient + coefficient · Vⁿ while the vehicle moves
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speed_law: Option<super::schema::SpeedLaw>,
}

/// A probe located in the mesh: interpolation weights of the FE field at its point.
#[derive(Clone, Debug)]
pub struct Probe {
    pub name: String,
    pub point: [f64; 3],
    pub weights: Vec<(usize, f64)>,
}

impl Probe {
    /// Locate `point` in `mesh`; `key` names the probe in errors.
    pub fn locate(
        ctx: &CaseContext,
        mesh: &Mesh,
        name: &str,
        point: [f64; 3],
        key: &str,
    ) -> Result<Probe, CaseError> {
        let (cell, xi) = locate(mesh, point).ok_or_else(|| {
            ctx.input_error(
                key,
                format!("probe `{name}` at {point:?} m lies outside the meshed domain"),
            )
        })?;
        Ok(Probe {
            name: name.to_string(),
            point,
            weights: interpolation_weights(mesh, cell, xi),
        })
    }
    /// Σ N_i T_i at the probe point.
    pub fn value(&self, field: &[f64]) -> f64 {
        self.weights.iter().map(|(i, w)| w * field[*i]).sum()
    }
}

/// Everything the transient analysis needs: the resolved inputs and the meshed model.
pub struct ThermalSetup {
    pub inputs: Resolved,
    pub model: Model,
    pub mesh: Mesh,
    pub geometry: Geometry,
    /// Convection on these face sets.
    pub convection_sets: Vec<String>,
    /// Convection per face set (mesh cases; strip and sector: one h and T∞ on all of
    /// `convection_sets`).
    pub convection: Vec<SetFilm>,
    /// Prescribed nodal temperatures (mesh cases).
    pub prescribed: Option<solver::transient::Prescribed>,
    /// A material per cell (mesh cases with `[[material_set]]`); None: `inputs.disc`
    /// everywhere.
    pub cell_materials: Option<super::mesh_material::CellMaterials>,
    /// Steady analysis K T = f̄ instead of the transient (mesh cases).
    pub steady: bool,
    /// Radiation: (emissivity, surroundings K, face sets) per `[[radiation]]` table.
    pub radiation: Vec<(f64, f64, Vec<String>)>,
    pub probes: Vec<Probe>,
    /// The friction-surface point at the effective radius (the seed's surface curve).
    pub surface_probe: Probe,
    pub cell_points: usize,
    pub face_points: usize,
    pub mesh_info: MeshInfo,
    pub mesh_seconds: f64,
    /// The linear solver of the time steps.
    pub linear: LinearChoice,
    /// ∫ q̂ dΓ over the pad band, exact from the geometry (W at g = 1), for the summary's
    /// `heat_in_exact`; None where no closed form is used.
    pub flux_integral_exact: Option<f64>,
}

impl ThermalSetup {
    /// The Newton path: temperature tables of ρ, c or k in the disc's material or in a
    /// set's, radiation, or a convection speed law.
    pub fn nonlinear(&self) -> bool {
        self.inputs.nonlinear() || self.thermal_tables()
    }
    /// A temperature table of ρ, c or k in any material of the cells.
    pub fn thermal_tables(&self) -> bool {
        self.inputs.disc.is_temperature_dependent()
            || self
                .cell_materials
                .as_ref()
                .is_some_and(|c| c.materials.iter().any(|m| m.is_temperature_dependent()))
    }
    /// `strip2d` or `sector3d`.
    pub fn model_name(&self) -> &'static str {
        self.model.name()
    }
    /// A mesh point as reported.
    pub fn location(&self, x: &[f64; 3]) -> Location {
        self.model.location(x)
    }
}

/// What meshing a model produces.
struct Meshed {
    mesh: Mesh,
    geometry: Geometry,
    info: MeshInfo,
    seconds: f64,
    default_sets: &'static [&'static str],
    cell_points: usize,
    face_points: usize,
    flux_integral_exact: Option<f64>,
}

impl Model {
    pub fn name(&self) -> &'static str {
        match self {
            Model::Strip(_) => "strip2d",
            Model::Sector(_) => "sector3d",
            Model::Mesh(_) => "mesh",
        }
    }

    /// `planar`, `axisymmetric` or `solid`.
    pub fn geometry_name(&self) -> &'static str {
        match self {
            Model::Strip(s) => s.geometry.name(),
            Model::Sector(_) => "solid",
            Model::Mesh(m) => match m.geometry {
                Geometry::Planar { .. } => "planar",
                Geometry::Axisymmetric => "axisymmetric",
                Geometry::Solid => "solid",
            },
        }
    }

    /// The mesh coordinates of radius r, depth x and (sector) angle θ in degrees.
    pub fn probe_point(&self, r: f64, x: f64, theta_deg: Option<f64>) -> [f64; 3] {
        match self {
            Model::Strip(_) | Model::Mesh(_) => [r, x, 0.0],
            Model::Sector(s) => {
                let t = theta_deg.unwrap_or(0.5 * s.sector.angle_deg).to_radians();
                [r * t.cos(), r * t.sin(), x]
            }
        }
    }

    /// A mesh point as reported in `summary.json`.
    pub fn location(&self, x: &[f64; 3]) -> Location {
        match self {
            Model::Strip(_) => Location::Strip { r: x[0], x: x[1] },
            Model::Mesh(m) if m.frame.dim == 2 => Location::Strip { r: x[0], x: x[1] },
            Model::Mesh(m) => Location::Mesh {
                x: x[0],
                y: x[1],
                z: x[2],
                r: m.frame.radius(x),
            },
            Model::Sector(_) => Location::Sector {
                x: x[0],
                y: x[1],
                z: x[2],
                r: x[0].hypot(x[1]),
                theta_deg: x[1].atan2(x[0]).to_degrees(),
            },
        }
    }

    /// The disc radius of a mesh point (strip: x₀; sector: √(x² + y²); mesh: the
    /// distance from its disc axis).
    pub fn radius_of(&self) -> solver::heat::SpaceFn {
        match self {
            Model::Strip(_) => Arc::new(|x| x[0]),
            Model::Sector(_) => Arc::new(|x| x[0].hypot(x[1])),
            Model::Mesh(m) => {
                let f = m.frame;
                Arc::new(move |x| f.radius(x))
            }
        }
    }

    fn mesh(&self, ctx: &CaseContext, r: &Resolved) -> Result<Meshed, CaseError> {
        match self {
            Model::Strip(s) => mesh_strip(ctx, s, r),
            Model::Sector(s) => mesh_sector(ctx, s, r),
            Model::Mesh(m) => mesh_file(ctx, m, r),
        }
    }

    /// Mesh the model and place its sets, probes and solver choice.
    pub fn build(self, ctx: &CaseContext, inputs: Resolved) -> Result<ThermalSetup, CaseError> {
        let mut m = self.mesh(ctx, &inputs)?;
        check_aspect(ctx, &m.info, &inputs)?;
        let cell_materials = match &self {
            Model::Mesh(mm) => match super::mesh_material::resolve(ctx, mm, &inputs)? {
                Some((cells, sets)) => {
                    if let MeshInfo::Mesh(summary) = &mut m.info {
                        summary.material_sets = sets;
                    }
                    Some(cells)
                }
                None => None,
            },
            _ => None,
        };
        let (convection_sets, convection, prescribed, steady) = match &self {
            Model::Mesh(mm) => {
                let (sets, films) = mesh_convection(ctx, mm, &m.mesh)?;
                let p = mesh_prescribed(ctx, mm, &m.mesh)?;
                let steady = mm.spec.analysis == super::mesh_schema::AnalysisName::Steady;
                let tables = cell_materials
                    .as_ref()
                    .is_some_and(|c| c.materials.iter().any(|m| m.is_temperature_dependent()));
                if tables
                    && matches!(inputs.scheme, solver::transient::Scheme::Theta { theta } if theta != 1.0)
                {
                    return Err(ctx.input_error(
                        "time.theta",
                        "the nonlinear path (temperature tables of a [[material_set]] material) \
                         integrates with backward Euler (theta = 1) or scheme = \"bdf2\"",
                    ));
                }
                if steady && (inputs.nonlinear() || tables) {
                    return Err(ctx.input_error(
                        "analysis",
                        "\"steady\" solves the linear model only: no temperature tables and no \
                         [[radiation]]",
                    ));
                }
                if steady && inputs.cycle.is_some() {
                    return Err(ctx.input_error(
                        "analysis",
                        "\"steady\" takes one mean load; a duty cycle ([load.cycle]) needs \
                         analysis = \"transient\"",
                    ));
                }
                (sets, films, p, steady)
            }
            _ => {
                let sets = face_sets(
                    ctx,
                    "convection.sets",
                    inputs.convection.sets.as_ref(),
                    &m.mesh,
                    m.default_sets,
                )?;
                let films = sets
                    .iter()
                    .map(|set| SetFilm {
                        set: set.clone(),
                        film_coefficient: inputs.convection.film_coefficient,
                        ambient: inputs.convection.ambient,
                        speed_law: None,
                    })
                    .collect();
                (sets, films, None, false)
            }
        };
        let mut radiation = Vec::new();
        for (i, r) in inputs.radiation.iter().enumerate() {
            let key = format!("radiation[{i}].sets");
            let sets = face_sets(ctx, &key, r.sets.as_ref(), &m.mesh, m.default_sets)?;
            radiation.push((r.emissivity, r.surroundings, sets));
        }
        let (probes, surface_probe) = place_probes(ctx, &self, &m.mesh, &inputs)?;
        let linear = LinearChoice::pick(&inputs.solver);
        Ok(ThermalSetup {
            inputs,
            model: self,
            mesh: m.mesh,
            geometry: m.geometry,
            convection_sets,
            convection,
            prescribed,
            cell_materials,
            steady,
            radiation,
            probes,
            surface_probe,
            cell_points: m.cell_points,
            face_points: m.face_points,
            mesh_info: m.info,
            mesh_seconds: m.seconds,
            linear,
            flux_integral_exact: m.flux_integral_exact,
        })
    }
}

/// Largest element aspect ratio accepted: above it an element is a sliver of a disc far
/// too thin for its mesh (or a mesh far too fine for its disc). The mapping resolves
/// elements up to ~1e13 (it refuses det J ≤ 1e-14 · size^dim), but the conduction matrix
/// (condition ~ aspect²) stops factorising first: the default strip factors at an aspect
/// of 3e7 and not at 1e8.
pub const MAX_ASPECT_RATIO: f64 = 1e7;

/// Refuse a mesh whose worst element is more elongated than [`MAX_ASPECT_RATIO`], naming
/// `disc.half_thickness` when the axial element size h/n is the short side, else the
/// in-plane mesh key (strip `mesh.radial_elements`, sector `mesh.size`).
fn check_aspect(ctx: &CaseContext, info: &MeshInfo, r: &Resolved) -> Result<(), CaseError> {
    let h = r.disc_dims.half_thickness;
    let span = r.disc_dims.outer_radius - r.disc_dims.inner_radius;
    let (quality, axial, in_plane, key) = match info {
        MeshInfo::Strip {
            radial_elements,
            axial_elements,
            quality,
        } => (
            quality,
            h / (*axial_elements).max(1) as f64,
            span / (*radial_elements).max(1) as f64,
            "mesh.radial_elements",
        ),
        MeshInfo::Sector { spec, report } => (
            &report.quality,
            h / spec.layers.max(1) as f64,
            spec.size * spec.hole_size_ratio,
            "mesh.size",
        ),
        // checked when the mesh was read, naming the file
        MeshInfo::Mesh(_) => return Ok(()),
    };
    let aspect = quality.max_aspect_ratio;
    if aspect <= MAX_ASPECT_RATIO {
        return Ok(());
    }
    let (key, what) = if axial < in_plane {
        (
            "disc.half_thickness",
            "thicken the disc or use fewer axial elements",
        )
    } else {
        (key, "coarsen the in-plane mesh")
    };
    Err(ctx.input_error(
        key,
        format!(
            "elements of aspect ratio {aspect:.3e} (axial size ~{axial:.3e} m, in-plane ~{in_plane:.3e} m) \
             exceed {MAX_ASPECT_RATIO:e}: {what}"
        ),
    ))
}

/// A mesher error as a case error (input errors keep their key).
fn mesh_error(ctx: &CaseContext, e: mesh::MeshError) -> CaseError {
    match e {
        mesh::MeshError::Input { key, reason } => ctx.input_error(key, reason),
        other => CaseError::Analysis {
            file: ctx.file.clone(),
            reason: other.to_string(),
        },
    }
}

/// A solver error of the thermal analysis as a case error: a factor over the memory limit
/// is an input error naming the mesh key that drives its size (the estimate and the limit
/// in the reason); anything else (including a real allocation failure, "out of memory")
/// is an analysis error.
pub fn solver_error(ctx: &CaseContext, model: &Model, e: solver::SolverError) -> CaseError {
    match e {
        e @ solver::SolverError::MemoryLimit { .. } => {
            let (key, hint) = match model {
                Model::Mesh(_) => ("mesh.file", "use a coarser mesh"),
                _ => memory_key(matches!(model, Model::Sector(_))),
            };
            ctx.input_error(key, format!("{e}; {hint}"))
        }
        e @ solver::SolverError::SinglePrecision(_) => ctx.input_error(
            "solver.linear",
            format!("{e}; use solver.linear = \"cholesky\" or \"multigrid\""),
        ),
        e @ solver::SolverError::NotConverged { .. } => ctx.input_error(
            "solver.pcg_tolerance",
            format!(
                "{e}; a tolerance near the round-off of the system may not be reachable: \
                 raise solver.pcg_tolerance (default 1e-12) or use solver.linear = \"cholesky\""
            ),
        ),
        other => CaseError::Analysis {
            file: ctx.file.clone(),
            reason: other.to_string(),
        },
    }
}

/// The key and the advice of a factor over the memory limit: the mesh keys that drive
/// its size (sector: `mesh.size`, with `mesh.layers`; strip: the `[mesh]` divisions).
pub fn memory_key(sector: bool) -> (&'static str, &'static str) {
    if sector {
        ("mesh.size", "coarsen mesh.size or reduce mesh.layers")
    } else {
        ("mesh", "use fewer radial or axial elements")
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
            crate::parse::check_count(ctx, &format!("mesh.{key}_elements"), n, 1, 100_000, "")?;
            Ok(Divisions::Count(n))
        }
        (None, Some(h)) => {
            check_positive(ctx, &format!("mesh.{key}_size"), h, "m")?;
            Ok(Divisions::Size(h))
        }
        (None, None) => Ok(Divisions::Count(default)),
    }
}

fn check_points(ctx: &CaseContext, key: &str, n: usize) -> Result<(), CaseError> {
    crate::parse::check_count(ctx, key, n, 2, 5, " Gauss points per direction")
}

fn mesh_strip(ctx: &CaseContext, s: &StripModel, r: &Resolved) -> Result<Meshed, CaseError> {
    let m = &s.mesh;
    check_range(ctx, "mesh.axial_grading", m.axial_grading, 1e-3, 1e3, "")?;
    check_points(ctx, "mesh.cell_points", m.cell_points)?;
    check_points(ctx, "mesh.face_points", m.face_points)?;
    for (i, p) in r.probes.iter().enumerate() {
        if p.theta_deg.is_some() {
            return Err(ctx.input_error(format!("probe[{i}].theta_deg"), "only for sector3d cases"));
        }
    }
    let disc = &r.disc_dims;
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
    let mesh = mesh::strip::strip(&spec).map_err(|e| mesh_error(ctx, e))?;
    let quality = mesh::quality::quality(&mesh);
    let seconds = clock.elapsed().as_secs_f64();
    let geometry = match s.geometry {
        StripGeometry::Planar => Geometry::Planar { thickness: 1.0 },
        StripGeometry::Axisymmetric => Geometry::Axisymmetric,
    };
    Ok(Meshed {
        info: MeshInfo::Strip {
            radial_elements: set_count(&mesh, "friction_face"),
            axial_elements: set_count(&mesh, "inner_rim"),
            quality,
        },
        mesh,
        geometry,
        seconds,
        default_sets: &["friction_face_free", "inner_rim", "outer_rim"],
        cell_points: m.cell_points,
        face_points: m.face_points,
        flux_integral_exact: Some(strip_flux_integral(&r.load.space, &r.band, geometry)),
    })
}

/// ∫ q̂ over the strip's pad band: planar ∫ q̂ dr times the depth; axisymmetric the annulus.
fn strip_flux_integral(space: &SpaceShape, band: &Band, geometry: Geometry) -> f64 {
    match geometry {
        Geometry::Planar { thickness } => match *space {
            SpaceShape::Uniform { q0 } => q0 * (band.r2 - band.r1) * thickness,
            SpaceShape::Radial { slope } => {
                slope * 0.5 * (band.r2.powi(2) - band.r1.powi(2)) * thickness
            }
        },
        _ => space.band_integral(band.r1, band.r2, 2.0 * PI),
    }
}

/// The number of faces in a face set.
fn set_count(mesh: &Mesh, set: &str) -> usize {
    mesh.face_sets
        .get(set)
        .map(|s| s.len(mesh.face_kind()))
        .unwrap_or(0)
}

fn mesh_sector(ctx: &CaseContext, s: &SectorModel, r: &Resolved) -> Result<Meshed, CaseError> {
    let (sector, m) = (&s.sector, &s.mesh);
    check_range(ctx, "sector.angle_deg", sector.angle_deg, 1e-6, 360.0, "°")?;
    check_points(ctx, "mesh.cell_points", m.cell_points)?;
    check_points(ctx, "mesh.face_points", m.face_points)?;
    let disc = &r.disc_dims;
    let spec = SectorSpec {
        r_inner: disc.inner_radius,
        r_outer: disc.outer_radius,
        half_thickness: disc.half_thickness,
        angle_deg: sector.angle_deg,
        holes: sector
            .holes
            .iter()
            .map(|h| Hole {
                r: h.r,
                theta_deg: h.theta_deg,
                diameter: h.diameter,
            })
            .collect(),
        pad_band: (r.band.r1, r.band.r2),
        size: m.size,
        hole_size_ratio: m.hole_size_ratio,
        chord_tolerance: m.chord_tolerance,
        layers: m.layers,
        max_elements: m.max_elements,
    };
    let (mesh, report) = mesh::sector::sector(&spec).map_err(|e| mesh_error(ctx, e))?;
    let flux = band_flux_integral(
        &r.load.space,
        r.band.r1,
        r.band.r2,
        sector.angle_deg,
        &spec.holes,
    );
    Ok(Meshed {
        mesh,
        geometry: Geometry::Solid,
        seconds: report.mesh_seconds,
        info: MeshInfo::Sector {
            spec: Box::new(spec),
            report: Box::new(report),
        },
        default_sets: &["friction_face_free", "inner_rim", "outer_rim", "hole_walls"],
        cell_points: m.cell_points,
        face_points: m.face_points,
        flux_integral_exact: flux,
    })
}

/// ∫ q̂ dA over the pad band of the sector minus the hole openings, exact: the band
/// sector's integral less, for each hole, the area of the hole disc inside the annulus
/// [r1, r2] (two circle–circle lens areas). Holes lie inside the sector (the mesher keeps
/// them clear of the cuts). For the radial (pressure) flux the holes have no short closed
/// form: None when a hole meets the band.
fn band_flux_integral(
    space: &SpaceShape,
    r1: f64,
    r2: f64,
    angle_deg: f64,
    holes: &[Hole],
) -> Option<f64> {
    let band = space.band_integral(r1, r2, angle_deg.to_radians());
    let cut: f64 = holes
        .iter()
        .map(|h| lens(r2, h.r, 0.5 * h.diameter) - lens(r1, h.r, 0.5 * h.diameter))
        .sum();
    match space {
        SpaceShape::Uniform { q0 } => Some(band - q0 * cut),
        SpaceShape::Radial { .. } if cut == 0.0 => Some(band),
        SpaceShape::Radial { .. } => None,
    }
}

/// Area of the intersection of the disc of radius `big` about the origin with the disc of
/// radius `a` about a point at distance `d` (the classic two-circle lens).
fn lens(big: f64, d: f64, a: f64) -> f64 {
    if d >= big + a {
        return 0.0;
    }
    if d <= (big - a).abs() {
        return PI * big.min(a).powi(2);
    }
    let alpha = ((d * d + big * big - a * a) / (2.0 * d * big))
        .clamp(-1.0, 1.0)
        .acos();
    let beta = ((d * d + a * a - big * big) / (2.0 * d * a))
        .clamp(-1.0, 1.0)
        .acos();
    let k = (-d + big + a) * (d + big - a) * (d - big + a) * (d + big + a);
    big * big * alpha + a * a * beta - 0.5 * k.max(0.0).sqrt()
}

/// Face sets of a boundary condition: the case's list at `key` (checked against the
/// mesh) or `default`.
fn face_sets(
    ctx: &CaseContext,
    key: &str,
    given: Option<&Vec<String>>,
    mesh: &Mesh,
    default: &[&str],
) -> Result<Vec<String>, CaseError> {
    match given {
        Some(s) => {
            for (i, name) in s.iter().enumerate() {
                if !mesh.face_sets.contains_key(name) {
                    let known: Vec<&str> = mesh.face_sets.keys().map(String::as_str).collect();
                    return Err(ctx.input_error(
                        format!("{key}[{i}]"),
                        format!("unknown set `{name}`; known: {}", known.join(", ")),
                    ));
                }
            }
            Ok(s.clone())
        }
        None => Ok(default.iter().map(|s| s.to_string()).collect()),
    }
}

/// Locate the case's probes (or, without any, `surface`, `mid_depth` and `mid_plane`
/// at the effective radius r_e and depths 0, h/2, h) and the surface point at r_e used by
/// the seed check.
fn place_probes(
    ctx: &CaseContext,
    model: &Model,
    mesh: &Mesh,
    r: &Resolved,
) -> Result<(Vec<Probe>, Probe), CaseError> {
    let re = r.band.effective_radius;
    if let Model::Mesh(m) = model {
        return place_mesh_probes(ctx, m, mesh, re);
    }
    let h = r.disc_dims.half_thickness;
    let mut probes = Vec::new();
    if r.probes.is_empty() {
        for (n, x) in [("surface", 0.0), ("mid_depth", 0.5 * h), ("mid_plane", h)] {
            let point = model.probe_point(re, x, None);
            probes.push(Probe::locate(ctx, mesh, n, point, "probe")?);
        }
    }
    for (i, p) in r.probes.iter().enumerate() {
        check_probe_name(ctx, i, p, &probes)?;
        let point = model.probe_point(p.r, p.x, p.theta_deg);
        let key = format!("probe[{i}]");
        probes.push(Probe::locate(ctx, mesh, &p.name, point, &key)?);
    }
    let at = model.probe_point(re, 0.0, None);
    let surface = Probe::locate(ctx, mesh, "surface_re", at, "pad")?;
    Ok((probes, surface))
}

/// A mesh case: the pad band from its sets, the imported mesh's geometry.
fn mesh_file(ctx: &CaseContext, m: &MeshModel, r: &Resolved) -> Result<Meshed, CaseError> {
    let clock = Instant::now();
    let mesh = m.mesh_with_band(ctx, &r.band)?;
    let info = MeshInfo::Mesh(Box::new(m.summary(&mesh)));
    Ok(Meshed {
        mesh,
        geometry: m.geometry,
        info,
        seconds: m.read_seconds + clock.elapsed().as_secs_f64(),
        default_sets: &[],
        cell_points: m.spec.mesh.cell_points,
        face_points: m.spec.mesh.face_points,
        flux_integral_exact: None,
    })
}

/// The `[[convection]]` tables of a mesh case, checked against the mesh: the sets in
/// order and one film per set (a set in two tables is an error).
fn mesh_convection(
    ctx: &CaseContext,
    m: &MeshModel,
    mesh: &Mesh,
) -> Result<(Vec<String>, Vec<SetFilm>), CaseError> {
    let mut sets = Vec::new();
    let mut films = Vec::new();
    for (i, c) in m.spec.convection.iter().enumerate() {
        check_range(
            ctx,
            &format!("convection[{i}].film_coefficient"),
            c.film_coefficient,
            0.0,
            1e6,
            "W/(m² K)",
        )?;
        check_range(
            ctx,
            &format!("convection[{i}].ambient"),
            c.ambient,
            1.0,
            5000.0,
            "K",
        )?;
        for (j, name) in c.sets.iter().enumerate() {
            let key = format!("convection[{i}].sets[{j}]");
            if !mesh.face_sets.contains_key(name)
                || name == PAD_BAND && !m.imported.mesh.face_sets.contains_key(name)
            {
                return Err(super::mesh_model::unknown_set(
                    ctx,
                    &key,
                    name,
                    m.imported.mesh.face_sets.keys(),
                ));
            }
            if sets.contains(name) {
                return Err(ctx.input_error(key, format!("set `{name}` already convects")));
            }
            sets.push(name.clone());
            films.push(SetFilm {
                set: name.clone(),
                film_coefficient: c.film_coefficient,
                ambient: c.ambient,
                speed_law: c.speed_law.clone(),
            });
        }
    }
    Ok((sets, films))
}

/// The `[[temperature]]` tables of a mesh case: node sets (or face sets' nodes) with a
/// constant temperature or a time table each; a node given two different temperatures
/// is an error.
fn mesh_prescribed(
    ctx: &CaseContext,
    m: &MeshModel,
    mesh: &Mesh,
) -> Result<Option<solver::transient::Prescribed>, CaseError> {
    use solver::nonlinear::PiecewiseLinear;
    if m.spec.temperature.is_empty() {
        return Ok(None);
    }
    // per node: the index of the first `[[temperature]]` entry that sets it
    let mut source = std::collections::BTreeMap::new();
    let mut histories = Vec::new();
    for (i, t) in m.spec.temperature.iter().enumerate() {
        let history = set_temperature_history(ctx, i, t)?;
        let nodes = match mesh.node_sets.get(&t.set) {
            Some(n) => n.clone(),
            None => mesh.face_set_nodes(&t.set).ok_or_else(|| {
                let mut known: Vec<&String> = m.imported.mesh.node_sets.keys().collect();
                known.extend(m.imported.mesh.face_sets.keys());
                known.sort();
                known.dedup();
                super::mesh_model::unknown_set(
                    ctx,
                    &format!("temperature[{i}].set"),
                    &t.set,
                    known.into_iter(),
                )
            })?,
        };
        for n in nodes {
            if let Some(&old) = source.get(&n) {
                if histories[old] != history {
                    return Err(ctx.input_error(
                        format!("temperature[{i}].set"),
                        format!(
                            "node {} of `{}` already has the temperature of temperature[{old}] ({})",
                            m.imported.node_ids[n],
                            t.set,
                            describe(&histories[old])
                        ),
                    ));
                }
            } else {
                source.insert(n, i);
            }
        }
        histories.push(history);
    }
    // one table per `[[temperature]]` entry with a table
    let mut tables = Vec::new();
    let mut table_of = vec![None; histories.len()];
    for (i, h) in histories.iter().enumerate() {
        if let History::Table(rows) = h {
            let f = PiecewiseLinear::new(rows)
                .map_err(|e| ctx.input_error(format!("temperature[{i}].table"), e.to_string()))?;
            table_of[i] = Some(tables.len());
            tables.push(f);
        }
    }
    let constant = |i: usize| match histories[i] {
        History::Constant(v) => v,
        History::Table(_) => f64::NAN,
    };
    Ok(Some(solver::transient::Prescribed {
        dofs: source.keys().copied().collect(),
        values: source.values().map(|&i| constant(i)).collect(),
        follows: source.values().map(|&i| table_of[i]).collect(),
        tables,
    }))
}

/// A prescribed temperature: constant, K, or (t, T) rows.
#[derive(Clone, Debug, PartialEq)]
enum History {
    Constant(f64),
    Table(Vec<(f64, f64)>),
}

/// A `[[temperature]]` entry as a [`History`], checked: exactly
/// one of `temperature` and `table`; temperatures finite in [1, 5000] K; a table with at
/// least one row, finite times strictly increasing.
fn set_temperature_history(
    ctx: &CaseContext,
    i: usize,
    t: &super::mesh_schema::SetTemperature,
) -> Result<History, CaseError> {
    let rows = match (t.temperature, &t.table) {
        (Some(_), Some(_)) => {
            return Err(ctx.input_error(
                format!("temperature[{i}]"),
                "give `temperature` (constant, K) or `table` ([[t, T], …]), not both",
            ))
        }
        (None, None) => {
            return Err(ctx.input_error(
                format!("temperature[{i}].temperature"),
                "required: a constant temperature, K, or a `table` of [t, T] rows",
            ))
        }
        (Some(v), None) => {
            let key = format!("temperature[{i}].temperature");
            check_range(ctx, &key, v, 1.0, 5000.0, "K")?;
            return Ok(History::Constant(v));
        }
        (None, Some(rows)) => rows,
    };
    let key = format!("temperature[{i}].table");
    if rows.is_empty() {
        return Err(ctx.input_error(key, "needs at least one [t, T] row (s, K)"));
    }
    for (j, r) in rows.iter().enumerate() {
        let row = format!("{key}[{j}]");
        if !r[0].is_finite() {
            return Err(ctx.input_error(row, format!("time {} s is not finite", r[0])));
        }
        if !(r[1].is_finite() && (1.0..=5000.0).contains(&r[1])) {
            return Err(ctx.input_error(row, format!("temperature {} K outside [1, 5000] K", r[1])));
        }
        if j > 0 && r[0] <= rows[j - 1][0] {
            return Err(ctx.input_error(
                row,
                format!(
                    "times must increase strictly: t = {} s after t = {} s",
                    r[0],
                    rows[j - 1][0]
                ),
            ));
        }
    }
    Ok(History::Table(rows.iter().map(|r| (r[0], r[1])).collect()))
}

/// A temperature history for messages: `400 K` or `a table of 3 rows from t = 0 s`.
fn describe(h: &History) -> String {
    match h {
        History::Constant(v) => format!("{v} K"),
        History::Table(rows) => format!("a table of {} rows from t = {} s", rows.len(), rows[0].0),
    }
}

/// The probes of a mesh case (points in mesh coordinates; without any, `surface` at the
/// pad-band node nearest the effective radius) and the surface point of the seed check.
fn place_mesh_probes(
    ctx: &CaseContext,
    m: &MeshModel,
    mesh: &Mesh,
    re: f64,
) -> Result<(Vec<Probe>, Probe), CaseError> {
    let node = m.surface_node(mesh, re);
    let at = mesh.coords[node];
    let surface = |name: &str| Probe {
        name: name.into(),
        point: at,
        weights: vec![(node, 1.0)],
    };
    let mut probes = Vec::new();
    if m.spec.probe.is_empty() {
        probes.push(surface("surface"));
    }
    for (i, p) in m.spec.probe.iter().enumerate() {
        let spec = ProbeSpec {
            name: p.name.clone(),
            r: 0.0,
            x: 0.0,
            theta_deg: None,
        };
        check_probe_name(ctx, i, &spec, &probes)?;
        let key = format!("probe[{i}].point");
        let dim = mesh.dim();
        let ok = p.point.len() == 3 || (dim == 2 && p.point.len() == 2);
        if !ok || p.point.iter().any(|v| !v.is_finite()) {
            return Err(ctx.input_error(
                key,
                format!("{:?} must be {dim} finite coordinates, m", p.point),
            ));
        }
        let point = [
            p.point[0],
            p.point[1],
            p.point.get(2).copied().unwrap_or(0.0),
        ];
        probes.push(Probe::locate(ctx, mesh, &p.name, point, &key)?);
    }
    Ok((probes, surface("surface_re")))
}

/// Probe names must be non-empty, unique and usable as CSV column names.
fn check_probe_name(
    ctx: &CaseContext,
    i: usize,
    p: &ProbeSpec,
    existing: &[Probe],
) -> Result<(), CaseError> {
    let name = &p.name;
    if name.is_empty()
        || name.contains([',', '"', '\n'])
        || name == "time"
        || existing.iter().any(|q| &q.name == name)
    {
        return Err(ctx.input_error(
            format!("probe[{i}].name"),
            format!("`{name}` must be non-empty, unique, not `time` and without commas or quotes"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lens areas: disjoint, contained, and the symmetric half-overlap of two unit circles
    /// at distance 1 (2π/3 − √3/2).
    #[test]
    fn lens_area() {
        assert_eq!(lens(1.0, 3.0, 1.0), 0.0);
        assert!((lens(5.0, 1.0, 1.0) - PI).abs() < 1e-15);
        assert!((lens(1.0, 1.0, 1.0) - (2.0 * PI / 3.0 - 3f64.sqrt() / 2.0)).abs() < 1e-14);
        // a hole straddling a band edge, against a midpoint-grid quadrature of the
        // indicator of (inside the hole) ∧ (inside r = 60 mm)
        let (big, d, a) = (0.060, 0.0605, 0.003);
        let n = 2000;
        let h = 2.0 * a / n as f64;
        let mut area = 0.0;
        for i in 0..n {
            for j in 0..n {
                let (x, y) = (d - a + (i as f64 + 0.5) * h, -a + (j as f64 + 0.5) * h);
                if (x - d).powi(2) + y * y <= a * a && x * x + y * y <= big * big {
                    area += h * h;
                }
            }
        }
        let exact = lens(big, d, a);
        assert!((exact - area).abs() / exact < 1e-3, "{exact} vs {area}");
    }

    /// A factor over the memory limit is an input error naming `mesh.size` with the
    /// estimate and the limit; a real allocation failure is an analysis error saying "out
    /// of memory", never "singular".
    #[test]
    fn solver_memory_errors_name_the_mesh_key() {
        let ctx = CaseContext {
            file: "case.toml".into(),
            out_dir: "out".into(),
        };
        let sector = Model::Sector(SectorModel {
            sector: SectorGeometry {
                angle_deg: 60.0,
                holes: Vec::new(),
            },
            mesh: SectorMesh::default(),
        });
        let over = solver::SolverError::MemoryLimit {
            dofs: 1_000_000,
            factor_values: 2_000_000_000,
            bytes: 16_000_000_000,
            limit: solver::linsolve::FACTOR_MEMORY_LIMIT,
        };
        match solver_error(&ctx, &sector, over) {
            CaseError::Input { key, reason, .. } => {
                assert_eq!(key, "mesh.size");
                assert!(reason.starts_with("out of memory"), "{reason}");
                assert!(
                    reason.contains("16.00 GB") && reason.contains("8 GB"),
                    "{reason}"
                );
                assert!(reason.contains("mesh.layers"), "{reason}");
            }
            e => panic!("{e}"),
        }
        let oom = solver::SolverError::OutOfMemory(
            "allocation failed in the symbolic Cholesky analysis of 5 dofs".into(),
        );
        let msg = solver_error(&ctx, &sector, oom).to_string();
        assert!(msg.contains("analysis failed: out of memory"), "{msg}");
        assert!(!msg.contains("singular"), "{msg}");
    }
}
