//! Heat conduction: element kernels and the semi-discrete system
//!
//! ```text
//!     C · dT/dt + K · T = f(t),   K = K_cond + H,   f(t) = Σ_l g_l(t) f_l
//! ```
//!
//! from the weak form of ρc ∂T/∂t = ∇·(k∇T) with boundary conditions given as data on
//! named face sets: convection −k∂T/∂n = h (T − T∞) (boundary mass H plus load h T∞) and
//! prescribed inward flux q(x, t) = q̂(x)·g(t) (load). Adiabatic is the natural default.
//!
//! Glossary: N_i shape functions, ∇N_i their physical gradients, dΩ and dΓ the weighted
//! measures of [`crate::mapping`] (which carry the planar thickness or the axisymmetric
//! 2πr, so the kernels below never know the geometry).

use crate::mapping::{map_cell, map_face, Geometry, Mapped, ShapeTable};
use crate::quadrature::Rule;
use crate::sparse::{
    add_matrix, assemble_matrix, assemble_vector, ElementDofs, SparsePattern, SymMatrix,
};
use crate::SolverError;
use mesh::shape::{cell_shape, face_shape};
use mesh::Mesh;
use std::sync::Arc;

/// A time function g(t).
pub type TimeFn = Arc<dyn Fn(f64) -> f64 + Send + Sync>;
/// A spatial function q̂(x).
pub type SpaceFn = Arc<dyn Fn(&[f64; 3]) -> f64 + Send + Sync>;

/// Isotropic thermal properties (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThermalMaterial {
    /// k, W/(m K)
    pub conductivity: f64,
    /// ρ, kg/m³
    pub density: f64,
    /// c, J/(kg K)
    pub specific_heat: f64,
}

/// Convection h (T − T∞) on a face set.
#[derive(Clone, Debug, PartialEq)]
pub struct ConvectionBc {
    pub set: String,
    /// h, W/(m² K); 0 is adiabatic.
    pub film_coefficient: f64,
    /// T∞, K
    pub ambient: f64,
}

/// Inward heat flux q(x, t) = q̂(x) g(t) on a face set, booked in an energy account.
#[derive(Clone)]
pub struct FluxBc {
    pub set: String,
    pub account: String,
    pub spatial: SpaceFn,
    pub time: TimeFn,
}

/// What to assemble.
#[derive(Clone)]
pub struct HeatModel<'a> {
    pub mesh: &'a Mesh,
    pub geometry: Geometry,
    pub material: ThermalMaterial,
    pub convection: Vec<ConvectionBc>,
    pub fluxes: Vec<FluxBc>,
    /// Gauss points per direction in cells (3 = full, 2 = reduced).
    pub cell_points: usize,
    /// Gauss points per direction on faces.
    pub face_points: usize,
}

/// One time-dependent load vector f_l with its time function g_l and energy account.
#[derive(Clone)]
pub struct TimeLoad {
    pub account: String,
    pub vector: Vec<f64>,
    pub time: TimeFn,
}

/// The assembled semi-discrete system.
#[derive(Clone)]
pub struct HeatSystem {
    pub capacity: SymMatrix,
    pub stiffness: SymMatrix,
    pub loads: Vec<TimeLoad>,
}

impl HeatSystem {
    pub fn n(&self) -> usize {
        self.capacity.n()
    }
    /// f(t) into `out`.
    pub fn load_at(&self, t: f64, out: &mut [f64]) {
        out.iter_mut().for_each(|v| *v = 0.0);
        for l in &self.loads {
            let g = (l.time)(t);
            if g != 0.0 {
                out.iter_mut().zip(&l.vector).for_each(|(o, f)| *o += g * f);
            }
        }
    }
}

/// Capacity `Cᵉ_ij = ∫ ρc N_i N_j dΩ`, added into the row-major `ae`.
pub fn capacity_kernel(table: &ShapeTable, m: &Mapped, rho_c: f64, ae: &mut [f64]) {
    let nn = table.nnode();
    for q in 0..table.npoints() {
        let n = table.values(q);
        let w = rho_c * m.dmeasure[q];
        for i in 0..nn {
            let wi = w * n[i];
            for j in 0..nn {
                ae[i * nn + j] += wi * n[j];
            }
        }
    }
}

/// Conduction `Kᵉ_ij = ∫ k ∇N_i · ∇N_j dΩ`, added into `ae`.
pub fn conduction_kernel(table: &ShapeTable, m: &Mapped, k: f64, ae: &mut [f64]) {
    let nn = table.nnode();
    for q in 0..table.npoints() {
        let g = &m.grad[q * nn..(q + 1) * nn];
        let w = k * m.dmeasure[q];
        for i in 0..nn {
            for j in 0..nn {
                ae[i * nn + j] += w * (g[i][0] * g[j][0] + g[i][1] * g[j][1] + g[i][2] * g[j][2]);
            }
        }
    }
}

/// Boundary mass `Hᵉ_ij = ∫_Γ h N_i N_j dΓ` (the same integral as the capacity, on a face).
pub fn boundary_mass_kernel(table: &ShapeTable, m: &Mapped, h: f64, ae: &mut [f64]) {
    capacity_kernel(table, m, h, ae)
}

/// Boundary load `fᵉ_i = ∫_Γ q(x) N_i dΓ`, added into `fe`.
pub fn boundary_load_kernel(
    table: &ShapeTable,
    m: &Mapped,
    q: &dyn Fn(&[f64; 3]) -> f64,
    fe: &mut [f64],
) {
    for p in 0..table.npoints() {
        let n = table.values(p);
        let w = q(&m.x[p]) * m.dmeasure[p];
        for (f, ni) in fe.iter_mut().zip(n) {
            *f += w * ni;
        }
    }
}

/// Per-thread scratch of the kernels.
#[derive(Default)]
struct Scratch {
    nodes: Vec<[f64; 3]>,
    mapped: Mapped,
}

impl Scratch {
    fn gather(&mut self, mesh: &Mesh, ids: &[usize]) {
        self.nodes.clear();
        self.nodes.extend(ids.iter().map(|&i| mesh.coords[i]));
    }
}

/// The dof lists of the cells (one temperature dof per node).
pub fn cell_dofs(mesh: &Mesh) -> ElementDofs {
    ElementDofs::new(mesh.kind.nodes(), mesh.cells.clone())
}

fn face_dofs(mesh: &Mesh, set: &str) -> Result<ElementDofs, SolverError> {
    let fs = mesh
        .face_sets
        .get(set)
        .ok_or_else(|| SolverError::UnknownSet(set.to_string()))?;
    Ok(ElementDofs::new(mesh.face_kind().nodes(), fs.nodes.clone()))
}

/// Assemble C, K and the loads of a heat model.
pub fn assemble_heat(model: &HeatModel) -> Result<HeatSystem, SolverError> {
    assemble_heat_cells(model, None)
}

/// [`assemble_heat`] with the properties of each cell from `cell_materials` (one per
/// cell, in cell order) instead of `model.material`.
pub fn assemble_heat_cells(
    model: &HeatModel,
    cell_materials: Option<&[ThermalMaterial]>,
) -> Result<HeatSystem, SolverError> {
    assemble_heat_on(model, cell_materials, None)
}

/// [`assemble_heat_cells`] on `pattern` when it equals the pattern of the mesh's cells
/// (checked entry by entry; otherwise on the mesh's own): C and K then share the `Arc`
/// a solver may already have analysed, and its cached symbolic factorisation serves them.
pub fn assemble_heat_on(
    model: &HeatModel,
    cell_materials: Option<&[ThermalMaterial]>,
    pattern: Option<Arc<SparsePattern>>,
) -> Result<HeatSystem, SolverError> {
    if let Some(m) = cell_materials {
        if m.len() != model.mesh.num_cells() {
            return Err(SolverError::Input(format!(
                "{} cell materials for {} cells",
                m.len(),
                model.mesh.num_cells()
            )));
        }
    }
    let (capacity, mut stiffness) = assemble_volume(model, cell_materials, pattern)?;
    let fshape = face_shape(model.mesh.face_kind());
    let faces = FaceMap {
        mesh: model.mesh,
        table: ShapeTable::new(fshape, Rule::gauss(fshape, model.face_points)),
        geometry: model.geometry,
    };
    let mut loads = Vec::new();
    for bc in &model.convection {
        if let Some(load) = faces.convection(bc, &mut stiffness)? {
            loads.push(load);
        }
    }
    for bc in &model.fluxes {
        loads.push(faces.flux(bc)?);
    }
    Ok(HeatSystem {
        capacity,
        stiffness,
        loads,
    })
}

/// The volume matrices C = Σ_e ∫ ρc NᵀN dΩ and K_cond = Σ_e ∫ Bᵀ k B dΩ on one
/// sparsity pattern, with cell e's ρ, c, k from `cell_materials[e]` when given.
fn assemble_volume(
    model: &HeatModel,
    cell_materials: Option<&[ThermalMaterial]>,
    hint: Option<Arc<SparsePattern>>,
) -> Result<(SymMatrix, SymMatrix), SolverError> {
    let mesh = model.mesh;
    let mat = |e: usize| cell_materials.map_or(model.material, |m| m[e]);
    let cshape = cell_shape(mesh.kind);
    let ctable = ShapeTable::new(cshape, Rule::gauss(cshape, model.cell_points));
    let cells = cell_dofs(mesh);
    let pattern = SparsePattern::upper_from_elements(mesh.num_nodes(), &cells)?.shared_with(hint);
    let geometry = model.geometry;
    let map = |s: &mut Scratch, e: usize| -> Result<(), SolverError> {
        s.gather(mesh, cells.element(e));
        map_cell(&ctable, &s.nodes, geometry, &mut s.mapped)
            .map_err(|det| SolverError::InvertedElement { element: e, det })
    };
    let capacity = assemble_matrix(&pattern, &cells, |s: &mut Scratch, e, ae| {
        map(s, e)?;
        let m = mat(e);
        capacity_kernel(&ctable, &s.mapped, m.density * m.specific_heat, ae);
        Ok(())
    })?;
    let stiffness = assemble_matrix(&pattern, &cells, |s: &mut Scratch, e, ae| {
        map(s, e)?;
        conduction_kernel(&ctable, &s.mapped, mat(e).conductivity, ae);
        Ok(())
    })?;
    Ok((capacity, stiffness))
}

/// Boundary-face integration on the mesh's face sets.
struct FaceMap<'a> {
    mesh: &'a Mesh,
    table: ShapeTable,
    geometry: Geometry,
}

impl FaceMap<'_> {
    /// Face `f` of `faces` (of set `set`) into the scratch, mapped at the Gauss points.
    fn map(
        &self,
        s: &mut Scratch,
        faces: &ElementDofs,
        set: &str,
        f: usize,
    ) -> Result<(), SolverError> {
        s.gather(self.mesh, faces.element(f));
        map_face(&self.table, &s.nodes, self.geometry, &mut s.mapped).map_err(|jac| {
            SolverError::DegenerateFace {
                set: set.to_string(),
                face: f,
                jac,
            }
        })
    }

    /// Convection on a set: K += ∫_Γ h NᵀN dΓ and the constant load ∫_Γ h T∞ Nᵀ dΓ
    /// (account "convection"); nothing for h = 0 or an empty set.
    fn convection(
        &self,
        bc: &ConvectionBc,
        stiffness: &mut SymMatrix,
    ) -> Result<Option<TimeLoad>, SolverError> {
        let faces = face_dofs(self.mesh, &bc.set)?;
        if bc.film_coefficient == 0.0 || faces.count() == 0 {
            return Ok(None);
        }
        add_matrix(stiffness, &faces, |s: &mut Scratch, f, ae| {
            self.map(s, &faces, &bc.set, f)?;
            boundary_mass_kernel(&self.table, &s.mapped, bc.film_coefficient, ae);
            Ok(())
        })?;
        let hta = bc.film_coefficient * bc.ambient;
        let vector = assemble_vector(self.mesh.num_nodes(), &faces, |s: &mut Scratch, f, fe| {
            self.map(s, &faces, &bc.set, f)?;
            boundary_load_kernel(&self.table, &s.mapped, &|_| hta, fe);
            Ok(())
        })?;
        Ok(Some(TimeLoad {
            account: "convection".into(),
            vector,
            time: Arc::new(|_| 1.0),
        }))
    }

    /// A flux on a set: the load ∫_Γ q(x) Nᵀ dΓ with the flux's time function and account.
    fn flux(&self, bc: &FluxBc) -> Result<TimeLoad, SolverError> {
        let faces = face_dofs(self.mesh, &bc.set)?;
        let q = bc.spatial.clone();
        let vector = assemble_vector(self.mesh.num_nodes(), &faces, |s: &mut Scratch, f, fe| {
            self.map(s, &faces, &bc.set, f)?;
            boundary_load_kernel(&self.table, &s.mapped, &|x| q(x), fe);
            Ok(())
        })?;
        Ok(TimeLoad {
            account: bc.account.clone(),
            vector,
            time: bc.time.clone(),
        })
    }
}

/// Measure (area, length, volume) of a face set or of the whole mesh under a geometry:
/// `∫ dΓ` / `∫ dΩ`. Used to check loads and to report swept areas.
pub fn face_set_measure(mesh: &Mesh, set: &str, geometry: Geometry) -> Result<f64, SolverError> {
    let fshape = face_shape(mesh.face_kind());
    let table = ShapeTable::new(fshape, Rule::gauss(fshape, 3));
    let faces = face_dofs(mesh, set)?;
    let mut s = Scratch::default();
    let mut total = 0.0;
    for f in 0..faces.count() {
        s.gather(mesh, faces.element(f));
        map_face(&table, &s.nodes, geometry, &mut s.mapped).map_err(|jac| {
            SolverError::DegenerateFace {
                set: set.to_string(),
                face: f,
                jac,
            }
        })?;
        total += s.mapped.dmeasure.iter().sum::<f64>();
    }
    Ok(total)
}

/// Point location (physical → reference, Newton inversion of the isoparametric map) and
/// the interpolation weights of a located point, from the mesh's geometry layer.
pub use mesh::locate::{interpolation_weights, locate, PointLocator};
