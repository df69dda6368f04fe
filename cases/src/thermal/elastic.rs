//! The `[stress]` table: one-way coupled thermal stress after the thermal transient
//! (docs/physics.md#stress), the glue between a case file and [`solver::elastic`].
//!
//! For each selected time the static problem K u = f_th(T(t)) is solved with the
//! temperature field of that time and ε_th = α (T − T_ref); K is assembled and factorised
//! once in [`prepare`], so every time is one load assembly and one solve.
//!
//! Defaults (used when `constraints` is absent; `hub_constraint = true` adds
//! `inner_rim` fixed radially on top of either):
//! - **strip, plane stress / plane strain**: `mid_plane` u_axial = 0 (symmetry), and the
//!   radial displacement of the one node on both `inner_rim` and `mid_plane` (the inner
//!   corner of the mid-plane) = 0, which removes the remaining radial translation (the
//!   in-plane rotation is already removed by the symmetry plane). With the hub constraint
//!   that node constraint is not needed and is left out.
//! - **strip, axisymmetric**: `mid_plane` u_axial = 0 only; uniform radial motion is not
//!   rigid (it strains the hoop), so nothing else is needed.
//! - **sector (Hex20)**: `mid_plane` u_z = 0; `cut_face_0` (θ = 0) u_y = 0; `cut_face_1`
//!   (θ = Θ) u·n = 0 with n = (−sin Θ, cos Θ, 0), a skew constraint imposed by rotating the
//!   dofs of those nodes (Θ is read from the mesh). Together these remove all six
//!   rigid-body modes for 0 < Θ < 180°. A full annulus (no cut faces) needs explicit
//!   constraints.
//!
//! Explicit `constraints` replace the defaults. Whatever the set, a left-free rigid-body
//! mode is an input error naming the mode, raised before anything is solved or written.

use super::schema::{
    Component, IdealisationName, StressLinear, StressSection, StressTime, STRESS_PCG_TOLERANCE,
};
use crate::parse::check_range;
use crate::{CaseContext, CaseError};
use materials::Material;
use mesh::Mesh;
use solver::elastic::{
    Constraint, Direction, ElasticLinear, ElasticMaterial, ElasticSolver, ElasticTables,
    Idealisation, StressField,
};
use solver::mapping::Geometry;
use solver::SolverError;
use std::path::PathBuf;

/// The elastic solver of a plan: checked but not yet assembled (so its stiffness and
/// factor are not held during the thermal run), or assembled and factorised.
enum Elastic {
    Pending {
        mesh: Mesh,
        idealisation: Idealisation,
        geometry: Geometry,
        material: ElasticMaterial,
        tables: Box<ElasticTables>,
        /// Per-cell materials with their tables: cell e has
        /// `cell_materials.0[cell_materials.1[e]]`.
        cell_materials: Option<Box<CellElastic>>,
        constraints: Vec<Constraint>,
    },
    Ready(Box<ElasticSolver>),
}

/// The constants and tables of each material, and the material of each cell.
type CellElastic = (Vec<(ElasticMaterial, ElasticTables)>, Vec<usize>);

/// A prepared stress analysis: the checked constraints and the resolved settings; the
/// stiffness is assembled and factorised at the first solve (or [`StressPlan::factorise`]).
pub struct StressPlan {
    solver: Elastic,
    /// `stress.linear` with its tolerance.
    linear: ElasticLinear,
    file: PathBuf,
    pub idealisation: Idealisation,
    pub reference_temperature: f64,
    /// The constraints in force, one readable line each (for logs and summary.json).
    pub constraint_summary: Vec<String>,
    times: Vec<StressTime>,
}

/// E₀, ν, α₀ and the E(T), α(T) tables of the disc material. A property with a table
/// needs no constant: E₀ (the factor of the setup's checks) is then E(T_ref) and α₀ is
/// unused.
fn elastic_constants(
    ctx: &CaseContext,
    material: &Material,
    t_ref: f64,
) -> Result<(ElasticMaterial, ElasticTables), CaseError> {
    let tables = ElasticTables {
        young: material.tables.young_modulus.clone(),
        expansion: material.tables.thermal_expansion.clone(),
    };
    tables.check().map_err(|e| {
        let reason = e.to_string();
        ctx.input_error(format!("material `{}`.tables", material.name), reason)
    })?;
    let young_t = tables
        .young
        .as_ref()
        .map(|t| solver::elastic::tables::interpolate(t, t_ref));
    let alpha_t = tables
        .expansion
        .as_ref()
        .map(|t| solver::elastic::tables::interpolate(t, t_ref));
    let need = |v: Option<f64>, key: &str| {
        v.ok_or_else(|| {
            ctx.input_error(
                "stress.enabled",
                format!(
                    "the stress analysis needs `{key}` of material `{}`, which is not given (set young_modulus, \
                     poisson_ratio and thermal_expansion in the material, or tables.{key})",
                    material.name
                ),
            )
        })
    };
    let young = need(material.young_modulus.or(young_t), "young_modulus")?;
    let poisson = material.poisson_ratio.ok_or_else(|| {
        ctx.input_error(
            "stress.enabled",
            format!(
                "the stress analysis needs `poisson_ratio` of material `{}`, which is not given (set young_modulus, \
                 poisson_ratio and thermal_expansion in the material)",
                material.name
            ),
        )
    })?;
    let expansion = need(material.thermal_expansion.or(alpha_t), "thermal_expansion")?;
    let key = |k: &str| format!("material `{}`.{k}", material.name);
    if !(young.is_finite() && young > 0.0) {
        return Err(ctx.input_error(
            key("young_modulus"),
            format!("{young} Pa must be finite and > 0"),
        ));
    }
    if !(poisson.is_finite() && poisson > -1.0 && poisson < 0.5) {
        return Err(ctx.input_error(
            key("poisson_ratio"),
            format!("{poisson} must lie in (-1, 0.5); ν = 0.5 (incompressible) is not supported"),
        ));
    }
    if !(expansion.is_finite() && expansion >= 0.0) {
        return Err(ctx.input_error(
            key("thermal_expansion"),
            format!("{expansion} 1/K must be finite and >= 0"),
        ));
    }
    Ok((
        ElasticMaterial {
            young,
            poisson,
            expansion,
        },
        tables,
    ))
}

fn idealisation(
    ctx: &CaseContext,
    section: &StressSection,
    mesh: &Mesh,
    geometry: Geometry,
) -> Result<Idealisation, CaseError> {
    let key = "stress.idealisation";
    if mesh.dim() == 3 {
        return match section.idealisation {
            None | Some(IdealisationName::Solid) => Ok(Idealisation::Solid),
            Some(other) => Err(ctx.input_error(
                key,
                format!(
                    "\"{}\" is not available for a 3D sector mesh (allowed: \"solid\")",
                    idealisation_name(other)
                ),
            )),
        };
    }
    let thickness = match geometry {
        Geometry::Planar { thickness } => Some(thickness),
        _ => None,
    };
    let planar = |ok: fn(f64) -> Idealisation, name: &str| {
        thickness.map(ok).ok_or_else(|| {
            ctx.input_error(key, format!("\"{name}\" needs a planar thermal geometry (the strip is axisymmetric); use \"axisymmetric\""))
        })
    };
    match section.idealisation {
        None => Ok(match thickness {
            Some(t) => Idealisation::PlaneStress { thickness: t },
            None => Idealisation::Axisymmetric,
        }),
        Some(IdealisationName::PlaneStress) => {
            planar(|t| Idealisation::PlaneStress { thickness: t }, "plane_stress")
        }
        Some(IdealisationName::PlaneStrain) => {
            planar(|t| Idealisation::PlaneStrain { thickness: t }, "plane_strain")
        }
        Some(IdealisationName::Axisymmetric) => Ok(Idealisation::Axisymmetric),
        Some(IdealisationName::Solid) => Err(ctx.input_error(
            key,
            "\"solid\" is for the 3D sector (allowed here: \"plane_stress\", \"plane_strain\", \"axisymmetric\")",
        )),
    }
}

fn idealisation_name(i: IdealisationName) -> &'static str {
    match i {
        IdealisationName::PlaneStress => "plane_stress",
        IdealisationName::PlaneStrain => "plane_strain",
        IdealisationName::Axisymmetric => "axisymmetric",
        IdealisationName::Solid => "solid",
    }
}

fn component(
    ctx: &CaseContext,
    key: &str,
    c: Component,
    dim: usize,
) -> Result<Direction, CaseError> {
    use Component as C;
    let d = match (dim, c) {
        (2, C::R | C::Radial) => Direction::Component(0),
        (2, C::X | C::Axial) => Direction::Component(1),
        (3, C::X) => Direction::Component(0),
        (3, C::Y) => Direction::Component(1),
        (3, C::Z | C::Axial) => Direction::Component(2),
        (3, C::R | C::Radial) => Direction::Radial,
        _ => {
            let allowed = if dim == 2 {
                "\"r\", \"radial\", \"x\", \"axial\" (strip: coordinate 0 is the radius, 1 the axial x)"
            } else {
                "\"x\", \"y\", \"z\", \"axial\", \"r\", \"radial\""
            };
            let name = format!("{c:?}").to_lowercase();
            return Err(ctx.input_error(
                key,
                format!("\"{name}\" is not a displacement component here (allowed: {allowed})"),
            ));
        }
    };
    Ok(d)
}

fn need_set(ctx: &CaseContext, mesh: &Mesh, key: &str, set: &str) -> Result<(), CaseError> {
    if mesh.node_sets.contains_key(set) {
        return Ok(());
    }
    let known: Vec<&str> = mesh.node_sets.keys().map(String::as_str).collect();
    Err(ctx.input_error(
        key,
        format!(
            "no node set `{set}` in the mesh (available: {})",
            known.join(", ")
        ),
    ))
}

/// Angle Θ of the plane through the nodes of a set containing the z axis, checked.
fn cut_plane_angle(ctx: &CaseContext, mesh: &Mesh, set: &str) -> Result<Option<f64>, CaseError> {
    let nodes = match mesh.node_sets.get(set) {
        Some(n) if !n.is_empty() => n,
        _ => return Ok(None),
    };
    let (mut s, mut c, mut rmax) = (0.0, 0.0, 0.0f64);
    for &p in nodes {
        let x = mesh.coords[p];
        let r = x[0].hypot(x[1]);
        rmax = rmax.max(r);
        if r > 0.0 {
            s += x[1] / r;
            c += x[0] / r;
        }
    }
    let theta = s.atan2(c);
    let n = [-theta.sin(), theta.cos()];
    let off = nodes
        .iter()
        .map(|&p| (mesh.coords[p][0] * n[0] + mesh.coords[p][1] * n[1]).abs())
        .fold(0.0, f64::max);
    if off > 1e-9 * rmax.max(1e-12) {
        return Err(ctx.input_error(
            "stress.constraints",
            format!("the nodes of `{set}` do not lie on one plane through the axis (off by {off:.3e} m); give explicit constraints"),
        ));
    }
    Ok(Some(theta))
}

fn describe(c: &Constraint) -> String {
    match c.direction {
        Direction::Component(k) => format!("{}: u_{k} = {}", c.set, c.value),
        Direction::Normal(n) => format!(
            "{}: u·({:.6}, {:.6}, {:.6}) = {}",
            c.set, n[0], n[1], n[2], c.value
        ),
        Direction::Radial => format!("{}: u_r = {}", c.set, c.value),
    }
}

/// The constraints in force: the explicit `constraints`, or the documented defaults for
/// the idealisation, plus the hub. The returned mesh copy may carry a helper node set
/// (`inner_rim∩mid_plane`).
fn constraints(
    ctx: &CaseContext,
    section: &StressSection,
    mesh: &Mesh,
    ideal: Idealisation,
) -> Result<(Mesh, Vec<Constraint>), CaseError> {
    let dim = mesh.dim();
    let axial = if dim == 2 { 1 } else { 2 };
    let mut mesh = mesh.clone();
    let mut list = Vec::new();
    match &section.constraints {
        Some(specs) => {
            for (i, c) in specs.iter().enumerate() {
                need_set(ctx, &mesh, &format!("stress.constraints[{i}].set"), &c.set)?;
                let direction = component(
                    ctx,
                    &format!("stress.constraints[{i}].component"),
                    c.component,
                    dim,
                )?;
                if !c.value.is_finite() {
                    return Err(ctx.input_error(
                        format!("stress.constraints[{i}].value"),
                        format!("{} is not a finite number", c.value),
                    ));
                }
                list.push(Constraint {
                    set: c.set.clone(),
                    direction,
                    value: c.value,
                });
            }
        }
        None => {
            need_set(ctx, &mesh, "stress.constraints", "mid_plane")?;
            list.push(Constraint::component("mid_plane", axial, 0.0));
            match ideal {
                Idealisation::PlaneStress { .. } | Idealisation::PlaneStrain { .. }
                    if !section.hub_constraint =>
                {
                    need_set(ctx, &mesh, "stress.constraints", "inner_rim")?;
                    let both: Vec<usize> = mesh.node_sets["inner_rim"]
                        .iter()
                        .copied()
                        .filter(|p| mesh.node_sets["mid_plane"].binary_search(p).is_ok())
                        .collect();
                    let name = "inner_rim∩mid_plane".to_string();
                    mesh.node_sets.insert(name.clone(), both);
                    list.push(Constraint::component(&name, 0, 0.0));
                }
                Idealisation::Solid => {
                    // θ of each cut plane from its nodes (0 and Θ for the sector mesher; the
                    // normal at θ = 0 is e_y, imposed without rotation)
                    for set in ["cut_face_0", "cut_face_1"] {
                        if let Some(theta) = cut_plane_angle(ctx, &mesh, set)? {
                            list.push(Constraint::normal(
                                set,
                                [-theta.sin(), theta.cos(), 0.0],
                                0.0,
                            ));
                        }
                    }
                }
                _ => {}
            }
        }
    }
    if section.hub_constraint {
        need_set(ctx, &mesh, "stress.hub_constraint", "inner_rim")?;
        list.push(Constraint::radial("inner_rim", 0.0));
    }
    Ok((mesh, list))
}

/// Validate the `[stress]` table against the mesh and material, build the constraints
/// and factorise the stiffness. Nothing is solved or written here.
pub fn prepare(
    ctx: &CaseContext,
    section: &StressSection,
    mesh: &Mesh,
    geometry: Geometry,
    material: &Material,
    initial_temperature: f64,
) -> Result<StressPlan, CaseError> {
    prepare_cells(
        ctx,
        section,
        mesh,
        geometry,
        material,
        None,
        initial_temperature,
    )
}

/// [`prepare`] with a material per cell (`cells`; None: `material` everywhere).
pub fn prepare_cells(
    ctx: &CaseContext,
    section: &StressSection,
    mesh: &Mesh,
    geometry: Geometry,
    material: &Material,
    cells: Option<&super::mesh_material::CellMaterials>,
    initial_temperature: f64,
) -> Result<StressPlan, CaseError> {
    let t_ref = section.reference_temperature.unwrap_or(initial_temperature);
    check_range(ctx, "stress.reference_temperature", t_ref, 0.0, 5000.0, "K")?;
    let (mat, tables) = elastic_constants(ctx, material, t_ref)?;
    let cell_materials = match cells {
        Some(c) => {
            // each material with its own E(T), α(T) tables (`materials[0]` is the disc's)
            let mats = c
                .materials
                .iter()
                .map(|m| elastic_constants(ctx, m, t_ref))
                .collect::<Result<Vec<_>, _>>()?;
            Some(Box::new((mats, c.of_cell.clone())))
        }
        None => None,
    };
    let ideal = idealisation(ctx, section, mesh, geometry)?;
    let times = section
        .times
        .clone()
        .unwrap_or_else(|| vec![StressTime::All]);
    if times.is_empty() {
        return Err(ctx.input_error(
            "stress.times",
            "is empty: list at least one time (seconds, \"peak\", \"stop\" or \"all\")",
        ));
    }
    for (i, t) in times.iter().enumerate() {
        if let StressTime::Seconds(s) = t {
            if !s.is_finite() || *s < 0.0 {
                let key = format!("stress.times[{i}]");
                return Err(ctx.input_error(key, format!("{s} s must be a finite time >= 0 s")));
            }
        }
    }

    let linear = match section.linear {
        StressLinear::Cholesky => {
            if section.pcg_tolerance.is_some() {
                return Err(ctx.input_error(
                    "stress.pcg_tolerance",
                    "applies to stress.linear = \"multigrid\" or \"auto\" only",
                ));
            }
            ElasticLinear::Cholesky
        }
        StressLinear::Multigrid | StressLinear::Auto => {
            let tolerance = section.pcg_tolerance.unwrap_or(STRESS_PCG_TOLERANCE);
            check_range(ctx, "stress.pcg_tolerance", tolerance, 1e-14, 1e-3, "")?;
            if section.linear == StressLinear::Multigrid {
                ElasticLinear::Multigrid { tolerance }
            } else {
                ElasticLinear::Auto {
                    tolerance,
                    factor_limit: solver::linsolve::FACTOR_MEMORY_LIMIT,
                }
            }
        }
    };
    let (mesh, list) = constraints(ctx, section, mesh, ideal)?;
    ElasticSolver::check(&mesh, ideal, mat, &list, 3)
        .map_err(|e| elastic_error(ctx, geometry, e))?;
    Ok(StressPlan {
        solver: Elastic::Pending {
            mesh,
            idealisation: ideal,
            geometry,
            material: mat,
            tables: Box::new(tables),
            cell_materials,
            constraints: list.clone(),
        },
        linear,
        file: ctx.file.clone(),
        idealisation: ideal,
        reference_temperature: t_ref,
        constraint_summary: list.iter().map(describe).collect(),
        times,
    })
}

/// An error of setting up the elastic solve as a case error: a singular system or a bad
/// set names `stress.constraints`; a factor over the memory limit names the mesh keys that
/// drive it ([`super::model::memory_key`]), like the conduction factor's.
fn elastic_error(ctx: &CaseContext, geometry: Geometry, e: SolverError) -> CaseError {
    match e {
        SolverError::NotPositiveDefinite(reason) => ctx.input_error("stress.constraints", reason),
        SolverError::UnknownSet(set) => ctx.input_error(
            "stress.constraints",
            format!("no node set `{set}` in the mesh"),
        ),
        SolverError::Input(reason) => ctx.input_error("stress.constraints", reason),
        e @ SolverError::MemoryLimit { .. } => {
            let (key, hint) = super::model::memory_key(matches!(geometry, Geometry::Solid));
            ctx.input_error(key, format!("stress analysis: {e}; {hint}"))
        }
        other => CaseError::Analysis {
            file: ctx.file.clone(),
            reason: format!("stress analysis: {other}"),
        },
    }
}

/// Whether the elastic Cholesky factor, estimated as d² × the `conduction_values` of
/// the conduction factor at 8 B each, exceeds `limit` bytes: the first test of
/// `stress.linear = "auto"`, which the estimate applies before the run
/// ([`StressPlan::decide_linear`]).
pub fn elastic_factor_exceeds(dim: usize, conduction_values: usize, limit: u64) -> bool {
    let d = dim as f64;
    8.0 * d * d * conduction_values as f64 > limit as f64
}

impl StressPlan {
    /// With `stress.linear = "auto"`: take the solver the estimate before the run chose
    /// (multigrid CG when the elastic factor, d² × the conduction factor, would not fit
    /// the factor limit, or the stress pass with it not `solver.memory_limit_gb`), so
    /// that the symbolic analysis of a K too large to factorise is not made only to be
    /// dropped. `None` (no estimate) leaves the choice to the elastic solver, on its own
    /// analysis of K.
    pub fn decide_linear(&mut self, estimated: Option<&str>) {
        if let ElasticLinear::Auto { tolerance, .. } = self.linear {
            match estimated {
                Some("multigrid") => self.linear = ElasticLinear::Multigrid { tolerance },
                Some(_) => self.linear = ElasticLinear::Cholesky,
                None => {}
            }
        }
    }

    /// Assemble and factorise the stiffness unless already done (the first
    /// [`StressPlan::solve`] does it too).
    pub fn factorise(&mut self) -> Result<&mut ElasticSolver, CaseError> {
        if let Elastic::Pending {
            mesh,
            idealisation,
            geometry,
            material,
            tables,
            cell_materials,
            constraints,
        } = &self.solver
        {
            let ctx = CaseContext {
                file: self.file.clone(),
                out_dir: PathBuf::new(),
            };
            let one;
            let (mats, of): (&[(ElasticMaterial, ElasticTables)], &[usize]) =
                match cell_materials.as_deref() {
                    Some((mats, of)) => (mats, of),
                    None => {
                        one = [(*material, (**tables).clone())];
                        (&one, &[])
                    }
                };
            let solver = ElasticSolver::with_cell_tables(
                mesh,
                *idealisation,
                mats,
                of,
                constraints,
                3,
                self.linear,
            )
            .map_err(|e| elastic_error(&ctx, *geometry, e))?;
            self.solver = Elastic::Ready(Box::new(solver));
        }
        match &mut self.solver {
            Elastic::Ready(solver) => Ok(solver),
            Elastic::Pending { .. } => Err(CaseError::Analysis {
                file: self.file.clone(),
                reason: "internal: stiffness not factorised".into(),
            }),
        }
    }

    /// One static solve for the nodal temperatures (K) of one time.
    pub fn solve(&mut self, temperature: &[f64]) -> Result<StressField, CaseError> {
        let t_ref = self.reference_temperature;
        let file = self.file.clone();
        self.factorise()?
            .solve(temperature, t_ref)
            .map_err(|e| match e {
                e @ SolverError::NotConverged { .. } => CaseError::Input {
                    file,
                    key: "stress.pcg_tolerance".into(),
                    reason: format!(
                        "stress solve: {e}; raise stress.pcg_tolerance (default 1e-10) or use \
                         stress.linear = \"cholesky\""
                    ),
                },
                e => CaseError::Analysis {
                    file,
                    reason: format!("stress solve: {e}"),
                },
            })
    }

    /// The times to solve at, sorted and distinct: numbers as given, "peak" →
    /// `peak_time`, "stop" → `stop_time`, "all" → every output time. A time outside the
    /// thermal run [min(0, first output), end] is an error. The runner must record the
    /// temperature field at each returned time.
    pub fn resolve_times(
        &self,
        ctx: &CaseContext,
        output_times: &[f64],
        peak_time: f64,
        stop_time: f64,
        end_time: f64,
    ) -> Result<Vec<f64>, CaseError> {
        let lo = output_times.first().copied().unwrap_or(0.0).min(0.0);
        let tol = 1e-9 * end_time.abs().max(1.0);
        let mut out = Vec::new();
        for (i, t) in self.times.iter().enumerate() {
            match t {
                StressTime::Seconds(s) => {
                    if *s < lo - tol || *s > end_time + tol {
                        return Err(ctx.input_error(
                            format!("stress.times[{i}]"),
                            format!("{s} s is outside the thermal run [{lo}, {end_time}] s"),
                        ));
                    }
                    out.push(s.clamp(lo, end_time));
                }
                StressTime::Peak => out.push(peak_time),
                StressTime::Stop => out.push(stop_time),
                StressTime::All => out.extend_from_slice(output_times),
            }
        }
        out.sort_by(f64::total_cmp);
        out.dedup_by(|a, b| (*a - *b).abs() <= tol);
        Ok(out)
    }

    /// History columns for a probe with interpolation weights (node, N_i): the stress
    /// components named for the idealisation, then von Mises (nodal, interpolated).
    pub fn probe_columns(
        &self,
        field: &StressField,
        weights: &[(usize, f64)],
    ) -> Vec<(String, f64)> {
        let names: &[&str] = match self.idealisation {
            Idealisation::Axisymmetric => {
                &["stress_rr", "stress_axial", "stress_hoop", "stress_rx"]
            }
            Idealisation::PlaneStress { .. } | Idealisation::PlaneStrain { .. } => {
                &["stress_rr", "stress_axial", "stress_zz", "stress_rx"]
            }
            Idealisation::Solid => &[
                "stress_xx",
                "stress_yy",
                "stress_zz",
                "stress_xy",
                "stress_yz",
                "stress_xz",
            ],
        };
        let mut s = [0.0; 6];
        let mut vm = 0.0;
        for &(p, w) in weights {
            for (c, v) in s.iter_mut().enumerate() {
                *v += w * field.nodal_stress[p][c];
            }
            vm += w * field.von_mises[p];
        }
        let mut out: Vec<(String, f64)> = names
            .iter()
            .enumerate()
            .map(|(c, n)| (n.to_string(), s[c]))
            .collect();
        out.push(("von_mises".into(), vm));
        out
    }
}

/// Point data of one stress solve for a `.vtu`: `displacement` (vector), `stress`
/// (tensor xx, yy, zz, xy, yz, xz; axisymmetric rr, axial, hoop, rx), `von_mises`,
/// `principal_1..3` (σ₁ ≥ σ₂ ≥ σ₃).
pub struct StressArrays<'a> {
    field: &'a StressField,
    principal: [Vec<f64>; 3],
}

impl<'a> StressArrays<'a> {
    pub fn new(field: &'a StressField) -> Self {
        let principal = [0, 1, 2].map(|k| field.principal.iter().map(|p| p[k]).collect());
        StressArrays { field, principal }
    }
    pub fn fields(&self) -> Vec<output::Field<'_>> {
        vec![
            output::Field::Vector {
                name: "displacement",
                values: &self.field.displacement,
            },
            output::Field::Tensor {
                name: "stress",
                values: &self.field.nodal_stress,
            },
            output::Field::Scalar {
                name: "von_mises",
                values: &self.field.von_mises,
            },
            output::Field::Scalar {
                name: "principal_1",
                values: &self.principal[0],
            },
            output::Field::Scalar {
                name: "principal_2",
                values: &self.principal[1],
            },
            output::Field::Scalar {
                name: "principal_3",
                values: &self.principal[2],
            },
        ]
    }
}

/// Extra point data for one output time (the stress fields), owned.
#[derive(Clone, Debug, Default)]
pub struct ExtraFields {
    pub scalars: Vec<(String, Vec<f64>)>,
    pub vectors: Vec<(String, Vec<[f64; 3]>)>,
    pub tensors: Vec<(String, Vec<[f64; 6]>)>,
}

/// The owned point data of one stress solve for the writer: the same arrays and names as
/// [`StressArrays`].
pub fn extra_fields(field: &StressField) -> ExtraFields {
    let principal = |k: usize| field.principal.iter().map(|p| p[k]).collect();
    ExtraFields {
        scalars: vec![
            ("von_mises".into(), field.von_mises.clone()),
            ("principal_1".into(), principal(0)),
            ("principal_2".into(), principal(1)),
            ("principal_3".into(), principal(2)),
        ],
        vectors: vec![("displacement".into(), field.displacement.clone())],
        tensors: vec![("stress".into(), field.nodal_stress.clone())],
    }
}

/// `summary.json` entry of the largest unaveraged (Gauss-point) von Mises stress.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ElementMaximum {
    pub value_pa: f64,
    pub element: usize,
    pub point_m: [f64; 3],
    pub time_s: f64,
}

impl ElementMaximum {
    pub fn of(field: &StressField, time: f64) -> Self {
        let m = field.max_element_von_mises;
        ElementMaximum {
            value_pa: m.value,
            element: m.element,
            point_m: m.point,
            time_s: time,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse::from_table;

    fn ctx() -> CaseContext {
        CaseContext {
            file: "c.toml".into(),
            out_dir: "o".into(),
        }
    }

    /// The elastic factor over the memory limit names the mesh key that drives it (sector
    /// `mesh.size` with `mesh.layers`, strip `mesh`), with the estimate and the limit.
    #[test]
    fn elastic_memory_limit_names_the_mesh_keys() {
        let over = || SolverError::MemoryLimit {
            dofs: 3_000_000,
            factor_values: 2_000_000_000,
            bytes: 16_000_000_000,
            limit: solver::linsolve::FACTOR_MEMORY_LIMIT,
        };
        for (geometry, key, hint) in [
            (Geometry::Solid, "mesh.size", "mesh.layers"),
            (Geometry::Axisymmetric, "mesh", "radial or axial"),
            (
                Geometry::Planar { thickness: 1.0 },
                "mesh",
                "radial or axial",
            ),
        ] {
            match elastic_error(&ctx(), geometry, over()) {
                CaseError::Input { key: k, reason, .. } => {
                    assert_eq!(k, key);
                    assert!(
                        reason.contains("16.00 GB") && reason.contains("8 GB"),
                        "{reason}"
                    );
                    assert!(reason.contains(hint), "{reason}");
                }
                e => panic!("{e}"),
            }
        }
    }

    #[test]
    fn section_parses_numbers_and_names() {
        let t: toml::Table = "enabled = true\ntimes = [\"peak\", 2, 3.5]\n[[constraints]]\nset = \"mid_plane\"\ncomponent = \"axial\"\n".parse().unwrap();
        let s: StressSection = from_table(&ctx(), "stress", t).unwrap();
        assert!(s.enabled && !s.hub_constraint);
        assert_eq!(
            s.times.unwrap(),
            vec![
                StressTime::Peak,
                StressTime::Seconds(2.0),
                StressTime::Seconds(3.5)
            ]
        );
        assert_eq!(s.constraints.unwrap()[0].value, 0.0);
        let t: toml::Table = "enable = true".parse().unwrap();
        assert!(from_table::<StressSection>(&ctx(), "stress", t).is_err());
    }

    #[test]
    fn section_errors_carry_the_stress_prefix() {
        let t: toml::Table = "enabled = true\n[[constraints]]\nset = 'a'\ncomponent = 1\n"
            .parse()
            .unwrap();
        let e = from_table::<StressSection>(&ctx(), "stress", t).unwrap_err();
        assert!(
            e.to_string().contains("stress.constraints[0].component"),
            "{e}"
        );
    }
}
