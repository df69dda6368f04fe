//! Linear thermo-elastic statics, one-way coupled to a temperature field:
//!
//! ```text
//!     K u = f_th,   K = Σ_e ∫ Bᵀ D B dΩ,   f_th = Σ_e ∫ Bᵀ D ε_th dΩ,   ε_th = α (T − T_ref) m
//! ```
//!
//! With temperature tables ([`ElasticTables`]) D = D(T) = (E(T)/E₀) D₀ and
//! ε_th = ∫_{T_ref}^{T} α(τ) dτ m, both at the temperature of each Gauss point; K then
//! depends on the temperature field and is assembled and refactorised at every solve
//! (the symbolic analysis is kept).
//!
//! from ∇·σ = 0, σ = D (ε(u) − ε_th), traction-free boundaries by default and
//! displacement constraints as data on named node sets ([`Constraint`]). T is
//! interpolated at the Gauss points from the nodal temperatures, or from temperatures
//! given per cell node ([`ElasticSolver::solve_cellwise`]: a field that jumps between
//! cells, e.g. at the edge of a heated region).
//!
//! Glossary: dim displacement components per node, dof = node · dim + component (in the
//! node's local frame where a skew constraint rotated it, see [`constraints`]); ncomp
//! Voigt components ([`law`]); dΩ includes the thickness (planar) or 2πr (axisymmetric).
//!
//! [`ElasticSolver`] assembles and factorises K once; each temperature field is one
//! load assembly, one solve and the stress recovery ([`crate::recovery`]). The solve is
//! sparse Cholesky, or ([`ElasticLinear::Multigrid`]) CG preconditioned by the two-level
//! p-multigrid cycle of [`crate::pmg`] with one coarse map per displacement component,
//! which needs no factor of K.

pub mod constraints;
pub mod kernel;
pub mod law;
pub mod tables;

pub use constraints::{Constraint, Direction};
pub use law::{ElasticMaterial, Idealisation, Law};
pub use tables::ElasticTables;

use crate::linsolve::{Cholesky, Dirichlet, LinearSolver};
use crate::mapping::{map_cell, Mapped, ShapeTable};
use crate::pcg::Pcg;
use crate::pmg::{CoarseMap, TwoLevel};
use crate::quadrature::Rule;
use crate::recovery::{average_to_nodes, principal, von_mises, Extrapolation};
use crate::sparse::{assemble_matrix, assemble_vector, ElementDofs, SparsePattern, SymMatrix};
use crate::SolverError;
use constraints::ConstrainedDofs;
use mesh::shape::cell_shape;
use mesh::Mesh;
use rayon::prelude::*;
use std::sync::Arc;

/// How [`ElasticSolver`] solves K u = f.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ElasticLinear {
    /// Sparse Cholesky of K, factorised once (per E(T) field with tables).
    Cholesky,
    /// CG preconditioned by the two-level p-multigrid V-cycle (each displacement
    /// component on the corners of the cells as the coarse level), converged to the
    /// relative residual `tolerance`, warm-started from the previous solve.
    Multigrid { tolerance: f64 },
    /// Cholesky when its numeric factorisation (values and workspace, from the
    /// symbolic analysis of K) fits `factor_limit` bytes, else `Multigrid`.
    Auto { tolerance: f64, factor_limit: u64 },
}

/// The solver of [`ElasticLinear::Auto`] once decided: a Cholesky that has analysed K's
/// pattern, or another choice.
enum Chosen {
    Analysed(Box<Cholesky>),
    Linear(ElasticLinear),
}

/// The largest unaveraged Gauss-point von Mises stress.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointMaximum {
    pub value: f64,
    pub element: usize,
    /// Physical position of the Gauss point.
    pub point: [f64; 3],
}

/// The result of one static solve.
///
/// Tensors are (xx, yy, zz, xy, yz, xz) in the mesh axes. Axisymmetric: xx = σ_rr,
/// yy = σ_axial, zz = σ_θθ (hoop), xy = τ_rx. Plane stress: zz = 0; plane strain:
/// zz = ν(σ_xx + σ_yy) − EαΔT.
#[derive(Clone, Debug)]
pub struct StressField {
    /// Nodal displacement in global axes (z = 0 in 2D; axisymmetric: [u_r, u_axial, 0]).
    pub displacement: Vec<[f64; 3]>,
    /// Gauss-point stresses extrapolated to the nodes and averaged between elements.
    pub nodal_stress: Vec<[f64; 6]>,
    pub von_mises: Vec<f64>,
    /// σ₁ ≥ σ₂ ≥ σ₃ at each node.
    pub principal: Vec<[f64; 3]>,
    pub max_element_von_mises: PointMaximum,
    /// Sum of the nodal reaction forces at the constrained dofs, global axes (N; for
    /// axisymmetric, forces of whole rings: the radial sum is not a resultant).
    pub reaction_sum: [f64; 3],
}

/// Wall-clock time of the one-off setup in [`ElasticSolver::new`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SetupTimings {
    /// Constraint resolution, rigid-body check and stiffness assembly.
    pub assembly: std::time::Duration,
    /// Dirichlet elimination and Cholesky factorisation.
    pub factorisation: std::time::Duration,
}

/// The temperatures a solve reads: one per node, or one per node of each cell
/// (`ncell × nnode`, cell-major, in the cell's node order).
#[derive(Clone, Copy)]
enum Field<'a> {
    Nodal(&'a [f64]),
    PerCell(&'a [f64]),
}

/// Per-thread scratch of the kernels.
#[derive(Default)]
struct Scratch {
    nodes: Vec<[f64; 3]>,
    temps: Vec<f64>,
    rise: Vec<f64>,
    /// ε_th and E(T)/E₀ at each Gauss point.
    strain: Vec<f64>,
    scale: Vec<f64>,
    u: Vec<[f64; 3]>,
    gauss: Vec<[f64; 6]>,
    mapped: Mapped,
}

/// The static thermo-elastic problem on one mesh, factorised once.
pub struct ElasticSolver {
    mesh: Mesh,
    /// The law of each material; cell e uses `laws[law_of[e]]` (`laws[0]` when
    /// `law_of` is empty).
    laws: Vec<Law>,
    law_of: Vec<usize>,
    /// The E(T), α(T) tables of each material (parallel to `laws`).
    tables: Vec<ElasticTables>,
    table: ShapeTable,
    extrapolation: Extrapolation,
    cells: ElementDofs,
    pattern: Arc<SparsePattern>,
    constrained: ConstrainedDofs,
    dirichlet: Dirichlet,
    values: Vec<f64>,
    /// Original column of K (all rows) at each constrained dof, for the reactions.
    reaction_columns: Vec<Vec<(usize, f64)>>,
    solver: Box<dyn LinearSolver + Sync>,
    timings: SetupTimings,
}

impl ElasticSolver {
    /// Assemble K with the constraints, check that no rigid-body mode is left free and
    /// factorise. `cell_points`: Gauss points per direction (3 = full, 2 = reduced).
    pub fn new(
        mesh: &Mesh,
        idealisation: Idealisation,
        material: ElasticMaterial,
        constraints: &[Constraint],
        cell_points: usize,
    ) -> Result<Self, SolverError> {
        let none = ElasticTables::default();
        Self::with_tables(mesh, idealisation, material, none, constraints, cell_points)
    }

    /// [`ElasticSolver::new`] with temperature tables of E and α (`material` holds E₀
    /// and α₀ for a property without a table, ν always). The setup factorises K at
    /// E₀ (the checks); with an E table each [`ElasticSolver::solve`] refactorises.
    pub fn with_tables(
        mesh: &Mesh,
        idealisation: Idealisation,
        material: ElasticMaterial,
        tables: ElasticTables,
        constraints: &[Constraint],
        cell_points: usize,
    ) -> Result<Self, SolverError> {
        Self::with_cell_tables(
            mesh,
            idealisation,
            &[(material, tables)],
            &[],
            constraints,
            cell_points,
            ElasticLinear::Cholesky,
        )
    }

    /// [`ElasticSolver::new`] with a material per cell: cell e has
    /// `materials[cell_material[e]]` (an empty `cell_material`: every cell `materials[0]`).
    pub fn with_cell_materials(
        mesh: &Mesh,
        idealisation: Idealisation,
        materials: &[ElasticMaterial],
        cell_material: &[usize],
        constraints: &[Constraint],
        cell_points: usize,
    ) -> Result<Self, SolverError> {
        let materials: Vec<_> = materials
            .iter()
            .map(|&m| (m, ElasticTables::default()))
            .collect();
        Self::with_cell_tables(
            mesh,
            idealisation,
            &materials,
            cell_material,
            constraints,
            cell_points,
            ElasticLinear::Cholesky,
        )
    }

    /// [`ElasticSolver::with_cell_materials`] with each material's own E(T), α(T)
    /// tables, solving with `linear`: cell e has `materials[cell_material[e]]` (an empty
    /// `cell_material`: every cell `materials[0]`). With any E table each solve
    /// refactorises K.
    pub fn with_cell_tables(
        mesh: &Mesh,
        idealisation: Idealisation,
        materials: &[(ElasticMaterial, ElasticTables)],
        cell_material: &[usize],
        constraints: &[Constraint],
        cell_points: usize,
        linear: ElasticLinear,
    ) -> Result<Self, SolverError> {
        let (materials, tables): (Vec<ElasticMaterial>, Vec<ElasticTables>) =
            materials.iter().cloned().unzip();
        Self::build(
            mesh,
            idealisation,
            (&materials, cell_material, tables),
            constraints,
            cell_points,
            linear,
        )
    }

    /// The constructors' common part: per-cell materials, each with its tables.
    fn build(
        mesh: &Mesh,
        idealisation: Idealisation,
        (materials, cell_material, tables): (&[ElasticMaterial], &[usize], Vec<ElasticTables>),
        constraints: &[Constraint],
        cell_points: usize,
        linear: ElasticLinear,
    ) -> Result<Self, SolverError> {
        if materials.is_empty() {
            return Err(SolverError::Input("no elastic material".into()));
        }
        for m in materials {
            check_setup(m, cell_points)?;
        }
        if !cell_material.is_empty()
            && (cell_material.len() != mesh.num_cells()
                || cell_material.iter().any(|&k| k >= materials.len()))
        {
            return Err(SolverError::Input(format!(
                "cell materials: {} entries for {} cells and {} materials",
                cell_material.len(),
                mesh.num_cells(),
                materials.len()
            )));
        }
        for t in &tables {
            t.check()?;
        }
        let start = std::time::Instant::now();
        let laws: Vec<Law> = materials
            .iter()
            .map(|&m| Law::new(idealisation, m))
            .collect();
        let law_of = cell_material.to_vec();
        let constrained = constraints::resolve(mesh, idealisation, constraints)?;
        constraints::check_rigid_body(mesh, idealisation, &constrained)?;
        let dim = laws[0].dim;
        let shape = cell_shape(mesh.kind);
        let table = ShapeTable::new(shape, Rule::gauss(shape, cell_points));
        let extrapolation = Extrapolation::new(&table);
        let cells = element_dofs(mesh, dim);
        let n = mesh.num_nodes() * dim;
        let pattern = Arc::new(SparsePattern::upper_from_elements(n, &cells)?);
        let law_at = |e: usize| &laws[law_of.get(e).copied().unwrap_or(0)];
        let mut k =
            assemble_stiffness(mesh, &law_at, &table, &constrained, &pattern, &cells, None)?;
        let assembled = std::time::Instant::now();
        let (dof_list, values): (Vec<usize>, Vec<f64>) = constrained.dofs.iter().copied().unzip();
        let reaction_columns = reaction_columns(&pattern, &k, &dof_list);
        let mut dirichlet = Dirichlet::new(n, dof_list);
        dirichlet.apply_to_matrix(&mut k);
        let linear = match linear {
            ElasticLinear::Auto {
                tolerance,
                factor_limit,
            } => {
                // the analysis is kept by the Cholesky that factorises on this pattern
                let mut chol = Cholesky::new();
                if chol.analyse(&pattern)?.bytes() <= factor_limit {
                    Chosen::Analysed(Box::new(chol))
                } else {
                    Chosen::Linear(ElasticLinear::Multigrid { tolerance })
                }
            }
            other => Chosen::Linear(other),
        };
        let mut solver: Box<dyn LinearSolver + Sync> = match linear {
            Chosen::Analysed(chol) => chol,
            Chosen::Linear(ElasticLinear::Cholesky | ElasticLinear::Auto { .. }) => {
                Box::new(Cholesky::new())
            }
            Chosen::Linear(ElasticLinear::Multigrid { tolerance }) => {
                let map = CoarseMap::from_mesh(mesh)?.for_components(dim)?;
                let mut pcg = Pcg::with_two_level(TwoLevel::new(map));
                pcg.tolerance = tolerance;
                Box::new(pcg)
            }
        };
        factorise_stiffness(solver.as_mut(), k)?;
        let timings = SetupTimings {
            assembly: assembled - start,
            factorisation: assembled.elapsed(),
        };
        Ok(ElasticSolver {
            mesh: mesh.clone(),
            laws,
            law_of,
            tables,
            table,
            extrapolation,
            cells,
            pattern,
            constrained,
            dirichlet,
            values,
            reaction_columns,
            solver,
            timings,
        })
    }

    /// The checks of [`ElasticSolver::new`] that need no assembly: the material and
    /// quadrature, the constraints (sets, components) and that no rigid-body mode is
    /// left free. Lets a caller refuse bad input before other work and factorise later.
    pub fn check(
        mesh: &Mesh,
        idealisation: Idealisation,
        material: ElasticMaterial,
        constraints: &[Constraint],
        cell_points: usize,
    ) -> Result<(), SolverError> {
        check_setup(&material, cell_points)?;
        let constrained = constraints::resolve(mesh, idealisation, constraints)?;
        constraints::check_rigid_body(mesh, idealisation, &constrained)
    }

    pub fn timings(&self) -> SetupTimings {
        self.timings
    }

    /// The law of the first material (of every cell without per-cell materials).
    pub fn law(&self) -> &Law {
        &self.laws[0]
    }
    /// The law of cell `e`.
    fn cell_law(&self, e: usize) -> &Law {
        &self.laws[self.law_of.get(e).copied().unwrap_or(0)]
    }
    /// The E(T), α(T) tables of cell `e`.
    fn cell_tables(&self, e: usize) -> &ElasticTables {
        &self.tables[self.law_of.get(e).copied().unwrap_or(0)]
    }
    pub fn num_dofs(&self) -> usize {
        self.mesh.num_nodes() * self.laws[0].dim
    }

    /// Solve for the nodal temperatures `temperature` (K) with ε_th = α (T − t_ref), or
    /// ∫_{t_ref}^{T} α dτ with an α table: one load assembly, one forward/back
    /// substitution, stress recovery (with an E table first K at E(T_q) and its factor).
    pub fn solve(&mut self, temperature: &[f64], t_ref: f64) -> Result<StressField, SolverError> {
        check_temperature(self.mesh.num_nodes(), "node", temperature, t_ref)?;
        self.solve_field(Field::Nodal(temperature), t_ref)
    }

    /// As [`ElasticSolver::solve`], with the temperatures given per cell node:
    /// `cell_temperature[e · nnode + a]` is the temperature of node a of cell e, so the
    /// field may jump between cells (a heated region with a sharp edge). The nodal
    /// stresses average the cells meeting at a node, so at such a jump they mix both
    /// sides; the displacements are exact to the discretisation.
    pub fn solve_cellwise(
        &mut self,
        cell_temperature: &[f64],
        t_ref: f64,
    ) -> Result<StressField, SolverError> {
        let n = self.mesh.cells.len();
        check_temperature(n, "cell node", cell_temperature, t_ref)?;
        self.solve_field(Field::PerCell(cell_temperature), t_ref)
    }

    fn solve_field(&mut self, temperature: Field, t_ref: f64) -> Result<StressField, SolverError> {
        if self.tables.iter().any(|t| t.young.is_some()) {
            self.refactorise(temperature)?;
        }
        let f = self.thermal_load(temperature, t_ref)?;
        let dim = self.laws[0].dim;
        let mut u = f.clone();
        self.dirichlet.apply_to_rhs(&mut u, &self.values);
        self.solver.solve_in_place(&mut u)?;
        if let Some(i) = u.iter().position(|v| !v.is_finite()) {
            return Err(SolverError::Input(format!(
                "non-finite displacement at dof {i} (node {})",
                i / dim
            )));
        }
        let reaction_sum = self.reaction_sum(&u, &f);
        let displacement = self.global_displacement(&u);
        let (element_nodal, max) = self.element_stresses(temperature, t_ref, &displacement)?;
        let nn = self.table.nnode();
        let nodal_stress =
            average_to_nodes(self.mesh.num_nodes(), &self.mesh.cells, nn, &element_nodal);
        let von_mises = nodal_stress.iter().map(von_mises).collect();
        let principal = nodal_stress.iter().map(principal).collect();
        Ok(StressField {
            displacement,
            nodal_stress,
            von_mises,
            principal,
            max_element_von_mises: max,
            reaction_sum,
        })
    }

    /// K at E(T_q) of the temperature field, the reaction columns and the numeric
    /// factor (the symbolic analysis of the setup is reused).
    fn refactorise(&mut self, temperature: Field) -> Result<(), SolverError> {
        let (laws, law_of, tables) = (&self.laws, &self.law_of, &self.tables);
        let law_at = |e: usize| &laws[law_of.get(e).copied().unwrap_or(0)];
        let tables_at = |e: usize| &tables[law_of.get(e).copied().unwrap_or(0)];
        let mut k = assemble_stiffness(
            &self.mesh,
            &law_at,
            &self.table,
            &self.constrained,
            &self.pattern,
            &self.cells,
            Some((&tables_at, temperature)),
        )?;
        self.reaction_columns = reaction_columns(&self.pattern, &k, &self.dirichlet.dofs);
        self.dirichlet.apply_to_matrix(&mut k);
        factorise_stiffness(self.solver.as_mut(), k)
    }

    /// The name of the linear solver ("cholesky", "pcg-two-level") and, for CG, the
    /// (solves, iterations) so far.
    pub fn linear_solver(&self) -> (&'static str, Option<(usize, usize)>) {
        (self.solver.name(), self.solver.iteration_count())
    }

    /// Cell `e` into the scratch: node coordinates, the mapping at the Gauss points,
    /// the temperature rise T − t_ref interpolated there, and the thermal strain ε_th and
    /// modulus factor E(T)/E₀ of each point.
    fn prepare_cell(
        &self,
        s: &mut Scratch,
        e: usize,
        temperature: Field,
        t_ref: f64,
    ) -> Result<(), SolverError> {
        let mesh = &self.mesh;
        let ids = mesh.cell(e);
        s.nodes.clear();
        s.nodes.extend(ids.iter().map(|&i| mesh.coords[i]));
        s.temps.clear();
        match temperature {
            Field::Nodal(t) => s.temps.extend(ids.iter().map(|&i| t[i])),
            Field::PerCell(t) => s
                .temps
                .extend_from_slice(&t[e * ids.len()..(e + 1) * ids.len()]),
        }
        map_cell(
            &self.table,
            &s.nodes,
            self.laws[0].idealisation.geometry(),
            &mut s.mapped,
        )
        .map_err(|det| SolverError::InvertedElement { element: e, det })?;
        kernel::point_rise(&self.table, &s.temps, t_ref, &mut s.rise);
        let (mat, tables) = (&self.cell_law(e).material, self.cell_tables(e));
        s.strain.clear();
        s.scale.clear();
        for &r in &s.rise {
            let t = r + t_ref;
            s.strain
                .push(tables.thermal_strain(mat.expansion, t, t_ref));
            s.scale.push(tables.stiffness_scale(mat.young, t));
        }
        Ok(())
    }

    /// The thermal load f_th = Σ_e ∫ Bᵀ D ε_th dΩ, in the constrained nodes' local frames.
    fn thermal_load(&self, temperature: Field, t_ref: f64) -> Result<Vec<f64>, SolverError> {
        let (table, constrained) = (&self.table, &self.constrained);
        assemble_vector(self.num_dofs(), &self.cells, |s: &mut Scratch, e, fe| {
            self.prepare_cell(s, e, temperature, t_ref)?;
            let law = self.cell_law(e);
            kernel::thermal_load_kernel(law, table, &s.mapped, &s.strain, &s.scale, fe);
            rotate_vector(constrained, self.mesh.cell(e), law.dim, fe);
            Ok(())
        })
    }

    /// Sum of the reactions r_p = Σ_i K_ip u_i − f_p at the constrained (local) dofs,
    /// rotated to the global axes.
    fn reaction_sum(&self, u: &[f64], f: &[f64]) -> [f64; 3] {
        let dim = self.laws[0].dim;
        let mut reaction_sum = [0.0; 3];
        for (col, &p) in self.reaction_columns.iter().zip(&self.dirichlet.dofs) {
            let r: f64 = col.iter().map(|&(i, k)| k * u[i]).sum::<f64>() - f[p];
            let (node, l) = (p / dim, p % dim);
            match self.constrained.rotation(node) {
                Some(rot) => (0..3).for_each(|g| reaction_sum[g] += rot[g][l] * r),
                None => reaction_sum[l] += r,
            }
        }
        reaction_sum
    }

    /// Nodal displacement in global axes: u_global = R u_local at rotated nodes.
    fn global_displacement(&self, u: &[f64]) -> Vec<[f64; 3]> {
        let dim = self.laws[0].dim;
        let mut displacement = vec![[0.0; 3]; self.mesh.num_nodes()];
        for (p, d) in displacement.iter_mut().enumerate() {
            let loc = &u[p * dim..(p + 1) * dim];
            match self.constrained.rotation(p) {
                Some(rot) => (0..3).for_each(|g| d[g] = (0..dim).map(|l| rot[g][l] * loc[l]).sum()),
                None => d[..dim].copy_from_slice(loc),
            }
        }
        displacement
    }

    /// Gauss-point stresses σ = D (B u − ε_th) per element (parallel), extrapolated to
    /// the element's nodes (`nnode` rows per element), and the largest Gauss-point von
    /// Mises stress (first element wins a tie).
    fn element_stresses(
        &self,
        temperature: Field,
        t_ref: f64,
        displacement: &[[f64; 3]],
    ) -> Result<(Vec<[f64; 6]>, PointMaximum), SolverError> {
        let (table, mesh) = (&self.table, &self.mesh);
        let nn = table.nnode();
        let ncell = mesh.num_cells();
        let mut element_nodal = vec![[0.0; 6]; ncell * nn];
        let mut maxima = vec![(f64::NEG_INFINITY, [0.0; 3]); ncell];
        let ext = &self.extrapolation;
        element_nodal
            .par_chunks_mut(nn)
            .zip(maxima.par_iter_mut())
            .enumerate()
            .try_for_each_init(
                Scratch::default,
                |s, (e, (out, mx))| -> Result<(), SolverError> {
                    self.prepare_cell(s, e, temperature, t_ref)?;
                    s.u.clear();
                    s.u.extend(mesh.cell(e).iter().map(|&i| displacement[i]));
                    kernel::point_stress(
                        self.cell_law(e),
                        table,
                        &s.mapped,
                        &s.u,
                        &s.strain,
                        &s.scale,
                        &mut s.gauss,
                    );
                    for (q, g) in s.gauss.iter().enumerate() {
                        let vm = von_mises(g);
                        if vm > mx.0 {
                            *mx = (vm, s.mapped.x[q]);
                        }
                    }
                    ext.apply(&s.gauss, out);
                    Ok(())
                },
            )?;
        let mut max = PointMaximum {
            value: f64::NEG_INFINITY,
            element: 0,
            point: [0.0; 3],
        };
        for (e, &(v, x)) in maxima.iter().enumerate() {
            if v > max.value {
                max = PointMaximum {
                    value: v,
                    element: e,
                    point: x,
                };
            }
        }
        Ok((element_nodal, max))
    }
}

/// Reject E ≤ 0, ν outside (−1, ½), non-finite α and `cell_points` outside 1..=5.
fn check_setup(m: &ElasticMaterial, cell_points: usize) -> Result<(), SolverError> {
    let valid = m.young.is_finite()
        && m.young > 0.0
        && m.poisson > -1.0
        && m.poisson < 0.5
        && m.expansion.is_finite();
    if !valid {
        return Err(SolverError::Input(format!(
            "elastic constants E = {} Pa, ν = {}, α = {} 1/K: need E > 0, −1 < ν < 0.5, finite α",
            m.young, m.poisson, m.expansion
        )));
    }
    if !(1..=5).contains(&cell_points) {
        return Err(SolverError::Input(format!(
            "cell_points = {cell_points}, allowed 1..=5"
        )));
    }
    Ok(())
}

/// Reject a temperature field of the wrong length (`expected` values, one per `what`),
/// non-finite temperatures and a non-finite reference temperature.
fn check_temperature(
    expected: usize,
    what: &str,
    temperature: &[f64],
    t_ref: f64,
) -> Result<(), SolverError> {
    if temperature.len() != expected {
        return Err(SolverError::Input(format!(
            "temperature field has {} values for {expected} {what}s",
            temperature.len(),
        )));
    }
    if let Some(p) = temperature.iter().position(|t| !t.is_finite()) {
        return Err(SolverError::Input(format!(
            "temperature at {what} {p} is not finite"
        )));
    }
    if !t_ref.is_finite() {
        return Err(SolverError::Input(format!(
            "reference temperature {t_ref} is not finite"
        )));
    }
    Ok(())
}

/// Dofs of each cell, node-major: dof = node · dim + component.
fn element_dofs(mesh: &Mesh, dim: usize) -> ElementDofs {
    let dofs: Vec<usize> = mesh
        .cells
        .iter()
        .flat_map(|&p| (0..dim).map(move |c| p * dim + c))
        .collect();
    ElementDofs::new(mesh.kind.nodes() * dim, dofs)
}

/// K = Σ_e Tᵀ (∫ Bᵀ D B dΩ) T, with T the rotation of skew-constrained nodes; rejects
/// inverted elements and axisymmetric Gauss points at r ≤ 0. `modulus`: the tables of
/// each cell and the temperatures giving D(T_q) = (E(T_q)/E₀) D₀, carried by the point weights (ν
/// is constant, so the factor is a scalar); `None` is D₀.
fn assemble_stiffness<'l>(
    mesh: &Mesh,
    law_at: &(dyn Fn(usize) -> &'l Law + Sync),
    table: &ShapeTable,
    constrained: &ConstrainedDofs,
    pattern: &Arc<SparsePattern>,
    cells: &ElementDofs,
    modulus: Option<(&(dyn Fn(usize) -> &'l ElasticTables + Sync), Field)>,
) -> Result<SymMatrix, SolverError> {
    let idealisation = law_at(0).idealisation;
    let geometry = idealisation.geometry();
    let dim = law_at(0).dim;
    assemble_matrix(pattern, cells, |s: &mut Scratch, e, ke| {
        let law = law_at(e);
        let ids = mesh.cell(e);
        s.nodes.clear();
        s.nodes.extend(ids.iter().map(|&i| mesh.coords[i]));
        map_cell(table, &s.nodes, geometry, &mut s.mapped)
            .map_err(|det| SolverError::InvertedElement { element: e, det })?;
        if idealisation == Idealisation::Axisymmetric {
            if let Some(q) = s.mapped.x.iter().position(|x| x[0] <= 0.0) {
                return Err(SolverError::Input(format!(
                    "axisymmetric element {e} reaches r = {} ≤ 0 at Gauss point {q}",
                    s.mapped.x[q][0]
                )));
            }
        }
        if let Some((tables_at, temperature)) = modulus {
            let tables = tables_at(e);
            s.temps.clear();
            match temperature {
                Field::Nodal(t) => s.temps.extend(ids.iter().map(|&i| t[i])),
                Field::PerCell(t) => s
                    .temps
                    .extend_from_slice(&t[e * ids.len()..(e + 1) * ids.len()]),
            }
            kernel::point_rise(table, &s.temps, 0.0, &mut s.rise);
            for (w, &t) in s.mapped.dmeasure.iter_mut().zip(&s.rise) {
                *w *= tables.stiffness_scale(law.material.young, t);
            }
        }
        kernel::stiffness_kernel(law, table, &s.mapped, ke);
        rotate_matrix(constrained, ids, dim, ke);
        Ok(())
    })
}

/// The column of K (all rows, before elimination) at each constrained dof, for the
/// reactions.
fn reaction_columns(
    pattern: &SparsePattern,
    k: &SymMatrix,
    dofs: &[usize],
) -> Vec<Vec<(usize, f64)>> {
    debug_assert!(std::ptr::eq(pattern, &*k.pattern));
    k.columns(dofs)
}

/// Factorisation (or CG setup) of the constrained K, handed over; a failure names the
/// likely cause.
fn factorise_stiffness(solver: &mut dyn LinearSolver, k: SymMatrix) -> Result<(), SolverError> {
    solver.factorize_owned(k).map_err(|e| match e {
        SolverError::NotPositiveDefinite(msg) => SolverError::NotPositiveDefinite(format!(
            "elastic stiffness: {msg}; likely a mechanism (zero-energy mode of reduced integration) or a \
             rigid-body mode left free"
        )),
        other => other,
    })?;
    Ok(())
}

/// `Kᵉ ← Tᵀ Kᵉ T` for the rotated nodes of a cell (T = diag(R_a)).
fn rotate_matrix(c: &ConstrainedDofs, ids: &[usize], dim: usize, ke: &mut [f64]) {
    if c.rotations.is_empty() || ids.iter().all(|&p| c.rotation(p).is_none()) {
        return;
    }
    let nd = ids.len() * dim;
    for (a, &p) in ids.iter().enumerate() {
        if let Some(r) = c.rotation(p) {
            // columns of node a: K[:, a] ← K[:, a] R
            for row in 0..nd {
                let old: [f64; 3] = std::array::from_fn(|k| {
                    if k < dim {
                        ke[row * nd + a * dim + k]
                    } else {
                        0.0
                    }
                });
                for l in 0..dim {
                    ke[row * nd + a * dim + l] = (0..dim).map(|k| old[k] * r[k][l]).sum();
                }
            }
            // rows of node a: K[a, :] ← Rᵀ K[a, :]
            for col in 0..nd {
                let old: [f64; 3] = std::array::from_fn(|k| {
                    if k < dim {
                        ke[(a * dim + k) * nd + col]
                    } else {
                        0.0
                    }
                });
                for l in 0..dim {
                    ke[(a * dim + l) * nd + col] = (0..dim).map(|k| r[k][l] * old[k]).sum();
                }
            }
        }
    }
}

/// `fᵉ ← Tᵀ fᵉ` for the rotated nodes of a cell.
fn rotate_vector(c: &ConstrainedDofs, ids: &[usize], dim: usize, fe: &mut [f64]) {
    if c.rotations.is_empty() {
        return;
    }
    for (a, &p) in ids.iter().enumerate() {
        if let Some(r) = c.rotation(p) {
            let old: [f64; 3] =
                std::array::from_fn(|k| if k < dim { fe[a * dim + k] } else { 0.0 });
            for l in 0..dim {
                fe[a * dim + l] = (0..dim).map(|k| r[k][l] * old[k]).sum();
            }
        }
    }
}

#[cfg(test)]
mod tests;
