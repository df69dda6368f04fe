//! Displacement constraints as data on named node sets, and the rigid-body check.
//!
//! A constraint prescribes `u · d = value` at every node of a set, for a unit direction d:
//! a Cartesian component, a fixed (possibly skew) normal, or the local radial direction.
//! Skew directions are imposed by a **local rotation of the node's dofs**: the node gets
//! an orthonormal frame R (columns = local axes in global coordinates) whose first axes
//! are its constrained directions, u_global = R u_local; element matrices and loads are
//! transformed, K'_ab = R_aᵀ K_ab R_b, f'_a = R_aᵀ f_a, and the constrained local dofs are
//! eliminated as usual. Directions meeting at one node must be parallel (same value) or
//! orthogonal.
//!
//! Rigid-body check: with the rigid-body modes φ_k of the idealisation (planar: t_x, t_y,
//! r_z; axisymmetric: axial translation; solid: 3 translations, 3 rotations), the
//! constraints remove every mode iff the Gram matrix G = CᵀC, C_{ck} = d_c · φ_k(x_c),
//! is nonsingular. Checked before factorisation, so a missing support is reported by name
//! instead of surfacing as a tiny pivot or a huge displacement.

// Index loops mirror the component formulas (B_a[k][i], D[i][k]) one to one.
#![allow(clippy::needless_range_loop)]

use super::law::Idealisation;
use crate::SolverError;
use mesh::Mesh;
use std::collections::BTreeMap;

/// The direction a constraint acts in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Direction {
    /// A Cartesian component of the mesh axes (2D strip: 0 = r, 1 = axial x).
    Component(usize),
    /// A fixed direction (normalised; need not be a coordinate axis).
    Normal([f64; 3]),
    /// The local radial direction: component 0 in 2D, (x, y, 0)/r in 3D.
    Radial,
}

/// `u · d = value` on every node of a named node set.
#[derive(Clone, Debug, PartialEq)]
pub struct Constraint {
    pub set: String,
    pub direction: Direction,
    pub value: f64,
}

impl Constraint {
    pub fn component(set: &str, component: usize, value: f64) -> Self {
        Constraint {
            set: set.into(),
            direction: Direction::Component(component),
            value,
        }
    }
    pub fn normal(set: &str, normal: [f64; 3], value: f64) -> Self {
        Constraint {
            set: set.into(),
            direction: Direction::Normal(normal),
            value,
        }
    }
    pub fn radial(set: &str, value: f64) -> Self {
        Constraint {
            set: set.into(),
            direction: Direction::Radial,
            value,
        }
    }
}

/// The constrained dofs (in the rotated frames) and the node frames.
#[derive(Clone, Debug, Default)]
pub struct ConstrainedDofs {
    /// (dof, prescribed value), sorted by dof.
    pub dofs: Vec<(usize, f64)>,
    /// Per node: index into `rotations`, or `usize::MAX` for the global axes.
    pub frame: Vec<usize>,
    /// `r[g][l]`: global component g of local axis l.
    pub rotations: Vec<[[f64; 3]; 3]>,
    /// (node, global unit direction) of every constrained dof, for the rigid-body check.
    rows: Vec<(usize, [f64; 3])>,
}

impl ConstrainedDofs {
    /// Rotation of a node, if it has one.
    #[inline]
    pub fn rotation(&self, node: usize) -> Option<&[[f64; 3]; 3]> {
        self.rotations.get(self.frame[node])
    }
}

const PAR: f64 = 1e-9;

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn unit(v: [f64; 3]) -> Option<[f64; 3]> {
    let n = dot(&v, &v).sqrt();
    (n.is_finite() && n > 0.0).then(|| v.map(|c| c / n))
}

fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Resolve the constraints on a mesh into dofs `node · dim + local component`.
pub fn resolve(
    mesh: &Mesh,
    idealisation: Idealisation,
    constraints: &[Constraint],
) -> Result<ConstrainedDofs, SolverError> {
    let dim = idealisation.dim();
    if mesh.dim() != dim {
        return Err(SolverError::Input(format!(
            "idealisation {idealisation:?} needs a {dim}D mesh, got a {}D mesh",
            mesh.dim()
        )));
    }
    let per_node = directions_per_node(mesh, dim, constraints)?;
    let mut out = ConstrainedDofs {
        frame: vec![usize::MAX; mesh.num_nodes()],
        ..Default::default()
    };
    for (&p, list) in &per_node {
        add_node_dofs(&mut out, p, list, dim);
    }
    out.dofs.sort_by_key(|a| a.0);
    Ok(out)
}

/// The distinct (unit direction, value) pairs constrained at one node.
type NodeDirections = Vec<([f64; 3], f64)>;

/// Per constrained node, the distinct (unit direction, value) pairs of all constraints
/// on it; parallel duplicates must agree, and directions must be pairwise parallel or
/// orthogonal.
fn directions_per_node(
    mesh: &Mesh,
    dim: usize,
    constraints: &[Constraint],
) -> Result<BTreeMap<usize, NodeDirections>, SolverError> {
    let mut per_node: BTreeMap<usize, NodeDirections> = BTreeMap::new();
    for (ci, c) in constraints.iter().enumerate() {
        let nodes = mesh
            .node_sets
            .get(&c.set)
            .ok_or_else(|| SolverError::UnknownSet(c.set.clone()))?;
        if !c.value.is_finite() {
            return Err(SolverError::Input(format!(
                "constraint {ci} on `{}`: value {} is not finite",
                c.set, c.value
            )));
        }
        for &p in nodes {
            let d = constraint_direction(c, ci, p, mesh.coords[p], dim)?;
            merge_direction(per_node.entry(p).or_default(), d, c, ci, p)?;
        }
    }
    Ok(per_node)
}

/// The unit direction of constraint `c` (number `ci`) at node `p` at `x`: a mesh axis,
/// a given normal (in the plane in 2D) or the radial direction (x in 2D, (x, y)/r in 3D).
fn constraint_direction(
    c: &Constraint,
    ci: usize,
    p: usize,
    x: [f64; 3],
    dim: usize,
) -> Result<[f64; 3], SolverError> {
    Ok(match c.direction {
        Direction::Component(k) if k < dim => {
            let mut e = [0.0; 3];
            e[k] = 1.0;
            e
        }
        Direction::Component(k) => {
            return Err(SolverError::Input(format!(
                "constraint {ci} on `{}`: component {k} does not exist in {dim}D",
                c.set
            )))
        }
        Direction::Normal(n) => match unit(n) {
            Some(u) if dim == 3 || u[2] == 0.0 => u,
            _ => {
                return Err(SolverError::Input(format!(
                    "constraint {ci} on `{}`: direction {n:?} is zero or out of the {dim}D plane",
                    c.set
                )))
            }
        },
        Direction::Radial if dim == 2 => [1.0, 0.0, 0.0],
        Direction::Radial => unit([x[0], x[1], 0.0]).ok_or_else(|| {
            SolverError::Input(format!(
                "constraint {ci} on `{}`: node {p} is on the axis, no radial direction",
                c.set
            ))
        })?,
    })
}

/// Add direction `d` with the value of constraint `c` to a node's `list` unless a
/// parallel one is there (whose value, sign-adjusted, must then agree to 1e-12
/// relative); a direction neither parallel nor orthogonal to an existing one is an error.
fn merge_direction(
    list: &mut Vec<([f64; 3], f64)>,
    d: [f64; 3],
    c: &Constraint,
    ci: usize,
    p: usize,
) -> Result<(), SolverError> {
    let mut fresh = true;
    for (e, v) in list.iter() {
        let cos = dot(&d, e);
        if cos.abs() > 1.0 - PAR {
            let want = c.value * cos.signum();
            if (want - v).abs() > 1e-12 * v.abs().max(want.abs()).max(1e-30) {
                return Err(SolverError::Input(format!(
                    "node {p}: constraint {ci} on `{}` prescribes {want} along {d:?}, another constraint {v}",
                    c.set
                )));
            }
            fresh = false;
        } else if cos.abs() > PAR {
            return Err(SolverError::Input(format!(
                "node {p}: constraint {ci} on `{}` along {d:?} is neither parallel nor orthogonal to {e:?}",
                c.set
            )));
        }
    }
    if fresh {
        list.push((d, c.value));
    }
    Ok(())
}

/// The constrained dofs of node `p`: on the mesh axes if every direction is one,
/// otherwise in a local frame R = [d₁ d₂ (d₃)] completed from the directions, with the
/// node's rotation recorded.
fn add_node_dofs(out: &mut ConstrainedDofs, p: usize, list: &[([f64; 3], f64)], dim: usize) {
    let cartesian = list
        .iter()
        .all(|(d, _)| d.iter().any(|c| (c.abs() - 1.0).abs() < 1e-14));
    if cartesian {
        for (d, v) in list {
            let k = (0..3)
                .find(|&k| (d[k].abs() - 1.0).abs() < 1e-14)
                .unwrap_or(0);
            out.dofs.push((p * dim + k, v * d[k].signum()));
            out.rows.push((p, *d));
        }
        return;
    }
    let mut axes: Vec<[f64; 3]> = list.iter().map(|(d, _)| *d).collect();
    complete_frame(&mut axes, dim);
    let mut r = [[0.0; 3]; 3];
    for (l, a) in axes.iter().enumerate() {
        for g in 0..3 {
            r[g][l] = a[g];
        }
    }
    if dim == 2 {
        r[2][2] = 1.0;
    }
    out.frame[p] = out.rotations.len();
    out.rotations.push(r);
    for (l, (d, v)) in list.iter().enumerate() {
        out.dofs.push((p * dim + l, *v));
        out.rows.push((p, *d));
    }
}

/// Complete orthonormal axes (1..dim of them) to a full frame of `dim` axes.
fn complete_frame(axes: &mut Vec<[f64; 3]>, dim: usize) {
    if dim == 2 {
        if axes.len() == 1 {
            let a = axes[0];
            axes.push([-a[1], a[0], 0.0]);
        }
        return;
    }
    if axes.len() == 1 {
        let a = axes[0];
        let k = (0..3)
            .min_by(|&i, &j| a[i].abs().total_cmp(&a[j].abs()))
            .unwrap_or(0);
        let mut e = [0.0; 3];
        e[k] = 1.0;
        let c = dot(&e, &a);
        let t =
            unit([e[0] - c * a[0], e[1] - c * a[1], e[2] - c * a[2]]).unwrap_or([0.0, 0.0, 1.0]);
        axes.push(t);
    }
    if axes.len() == 2 {
        let n = cross(&axes[0], &axes[1]);
        axes.push(n);
    }
}

/// Rigid-body modes of an idealisation at point x, named; rotations about the centroid
/// c, scaled by 1/L so that every entry is at most 1.
fn rigid_modes(
    idealisation: Idealisation,
    x: &[f64; 3],
    c: &[f64; 3],
    l: f64,
) -> Vec<(&'static str, [f64; 3])> {
    let y = [(x[0] - c[0]) / l, (x[1] - c[1]) / l, (x[2] - c[2]) / l];
    match idealisation {
        Idealisation::PlaneStress { .. } | Idealisation::PlaneStrain { .. } => vec![
            ("translation along coordinate 0 (r/x)", [1.0, 0.0, 0.0]),
            ("translation along coordinate 1 (axial/y)", [0.0, 1.0, 0.0]),
            ("in-plane rotation", [-y[1], y[0], 0.0]),
        ],
        Idealisation::Axisymmetric => vec![("axial translation", [0.0, 1.0, 0.0])],
        Idealisation::Solid => vec![
            ("translation x", [1.0, 0.0, 0.0]),
            ("translation y", [0.0, 1.0, 0.0]),
            ("translation z", [0.0, 0.0, 1.0]),
            ("rotation about x", [0.0, -y[2], y[1]]),
            ("rotation about y", [y[2], 0.0, -y[0]]),
            ("rotation about z", [-y[1], y[0], 0.0]),
        ],
    }
}

/// Err(NotPositiveDefinite) naming the rigid-body modes the constraints leave free.
/// Rotations are taken about the centroid of the constrained nodes, so that e.g. one
/// fixed node reports the three rotations about it; free combinations that are not a
/// single named mode are counted.
pub fn check_rigid_body(
    mesh: &Mesh,
    idealisation: Idealisation,
    c: &ConstrainedDofs,
) -> Result<(), SolverError> {
    let mut centre = [0.0; 3];
    if !c.rows.is_empty() {
        let n = c.rows.len() as f64;
        for (p, _) in &c.rows {
            for a in 0..3 {
                centre[a] += mesh.coords[*p][a] / n;
            }
        }
    }
    let l = mesh
        .coords
        .iter()
        .map(|p| {
            ((p[0] - centre[0]).powi(2) + (p[1] - centre[1]).powi(2) + (p[2] - centre[2]).powi(2))
                .sqrt()
        })
        .fold(0.0, f64::max)
        .max(1e-300);
    let names: Vec<&str> = rigid_modes(idealisation, &centre, &centre, l)
        .iter()
        .map(|m| m.0)
        .collect();
    let k = names.len();
    let mut g = nalgebra::DMatrix::<f64>::zeros(k, k);
    for (p, d) in &c.rows {
        let modes = rigid_modes(idealisation, &mesh.coords[*p], &centre, l);
        let row: Vec<f64> = modes.iter().map(|m| dot(d, &m.1)).collect();
        for i in 0..k {
            for j in 0..k {
                g[(i, j)] += row[i] * row[j];
            }
        }
    }
    let diag: Vec<f64> = (0..k).map(|i| g[(i, i)]).collect();
    let eig = nalgebra::SymmetricEigen::new(g);
    let lmax = eig.eigenvalues.iter().cloned().fold(1.0, f64::max);
    let tol = 1e-10 * lmax;
    let nullity = eig.eigenvalues.iter().filter(|&&lam| lam <= tol).count();
    if nullity == 0 {
        return Ok(());
    }
    let free: Vec<&str> = (0..k)
        .filter(|&i| diag[i] <= tol)
        .map(|i| names[i])
        .collect();
    let mut what = free.join(", ");
    if nullity > free.len() {
        if !what.is_empty() {
            what.push_str(" and ");
        }
        what.push_str(&format!(
            "{} combination(s) of translations and rotations",
            nullity - free.len()
        ));
    }
    Err(SolverError::NotPositiveDefinite(format!(
        "{nullity} rigid-body mode(s) left free by the displacement constraints: {what}; add a constraint \
         that removes each (e.g. a symmetry plane or one node's displacement)"
    )))
}
