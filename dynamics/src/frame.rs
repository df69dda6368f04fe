//! The planar frame model: nodes, elements, constraints; validation, assembly of the
//! global K, M, C, the gravity load, DOF bookkeeping and element force recovery.
//!
//! Assembly: `K = Σ_e Aᵉ K_e Aᵉᵀ` over all 3·nnode DOFs (constrained ones included, so
//! reactions can be recovered), then restricted to the free DOFs with [`DofMap`].
//! Gravity (acceleration g along −y): `f_g = M g_vec`, `g_vec = (0, −g, 0)` at every node;
//! for the consistent beam mass this is exactly the consistent load of the beam's weight.

use super::dense::DenseSpd;
use super::elements as el;
use super::{DynError, Mat, Vector};
use std::collections::HashMap;

/// A node degree of freedom.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Dof {
    Ux,
    Uy,
    Rotz,
}

impl Dof {
    pub const ALL: [Dof; 3] = [Dof::Ux, Dof::Uy, Dof::Rotz];
    /// Position of this DOF within its node (0, 1, 2).
    pub const fn offset(self) -> usize {
        match self {
            Dof::Ux => 0,
            Dof::Uy => 1,
            Dof::Rotz => 2,
        }
    }
    pub const fn name(self) -> &'static str {
        match self {
            Dof::Ux => "UX",
            Dof::Uy => "UY",
            Dof::Rotz => "ROTZ",
        }
    }
    /// Parse `UX`, `UY`, `ROTZ` (case-insensitive).
    pub fn parse(s: &str) -> Option<Dof> {
        match s.to_ascii_uppercase().as_str() {
            "UX" => Some(Dof::Ux),
            "UY" => Some(Dof::Uy),
            "ROTZ" => Some(Dof::Rotz),
            _ => None,
        }
    }
}

/// A node: user id and position (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Node {
    pub id: usize,
    pub x: f64,
    pub y: f64,
}

/// How a spring–damper acts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SpringAction {
    /// Along the line from its first to its second node (the nodes must be distinct).
    Axial,
    /// On one DOF of both nodes (`Rotz`: torsional spring); the nodes may coincide.
    OnDof(Dof),
}

/// An element and the node ids it connects.
#[derive(Clone, Debug, PartialEq)]
pub enum ElementKind {
    /// Euler–Bernoulli beam: E (Pa), A (m²), I (m⁴), ρ (kg/m³, 0 = massless).
    Beam {
        nodes: [usize; 2],
        youngs_modulus: f64,
        area: f64,
        inertia: f64,
        density: f64,
    },
    /// Spring k (N/m or N m/rad) in parallel with a dashpot c (N s/m or N m s/rad).
    SpringDamper {
        nodes: [usize; 2],
        stiffness: f64,
        damping: f64,
        action: SpringAction,
    },
    /// Point mass m (kg) with rotary inertia I_z (kg m²).
    Mass {
        node: usize,
        mass: f64,
        rotary_inertia: f64,
    },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Element {
    pub id: usize,
    pub kind: ElementKind,
}

/// Free-DOF bookkeeping: `free[i]` is the global DOF of free DOF `i`.
#[derive(Clone, Debug)]
pub struct DofMap {
    pub free: Vec<usize>,
    pub to_free: Vec<Option<usize>>,
}

impl DofMap {
    pub fn nfree(&self) -> usize {
        self.free.len()
    }
    /// Rows/columns of the free DOFs of a global matrix.
    pub fn restrict(&self, a: &Mat) -> Mat {
        let n = self.free.len();
        Mat::from_fn(n, n, |i, j| a[(self.free[i], self.free[j])])
    }
    pub fn restrict_vec(&self, v: &Vector) -> Vector {
        Vector::from_iterator(self.free.len(), self.free.iter().map(|&g| v[g]))
    }
    /// Global vector with the free values and zeros on constrained DOFs.
    pub fn expand_vec(&self, v: &Vector) -> Vector {
        let mut out = Vector::zeros(self.to_free.len());
        for (i, &g) in self.free.iter().enumerate() {
            out[g] = v[i];
        }
        out
    }
}

/// Global K, M, C over all DOFs.
#[derive(Clone, Debug)]
pub struct Matrices {
    pub k: Mat,
    pub m: Mat,
    pub c: Mat,
}

/// Element force components by name (see [`Frame::element_force`]).
pub type ForceComponents = Vec<(&'static str, f64)>;

/// A validated planar frame.
#[derive(Clone, Debug)]
pub struct Frame {
    nodes: Vec<Node>,
    elements: Vec<Element>,
    node_index: HashMap<usize, usize>,
    element_index: HashMap<usize, usize>,
    dofmap: DofMap,
}

impl Frame {
    /// Validate ids, properties and geometry; `constraints` are `(node id, dof)` fixed to 0.
    pub fn new(
        nodes: Vec<Node>,
        elements: Vec<Element>,
        constraints: &[(usize, Dof)],
    ) -> Result<Self, DynError> {
        let mut node_index = HashMap::new();
        for (i, n) in nodes.iter().enumerate() {
            for (what, v) in [("x", n.x), ("y", n.y)] {
                if !v.is_finite() {
                    return Err(DynError::BadValue {
                        what: format!("node {} {what}", n.id),
                        value: v,
                        rule: "finite",
                    });
                }
            }
            if node_index.insert(n.id, i).is_some() {
                return Err(DynError::DuplicateNode { node: n.id });
            }
        }
        let mut element_index = HashMap::new();
        for (i, e) in elements.iter().enumerate() {
            if element_index.insert(e.id, i).is_some() {
                return Err(DynError::DuplicateElement { element: e.id });
            }
            check_element(e, &nodes, &node_index)?;
        }
        let ndof = 3 * nodes.len();
        let mut fixed = vec![false; ndof];
        for &(id, d) in constraints {
            let i = *node_index
                .get(&id)
                .ok_or_else(|| DynError::UnknownNodeRef {
                    what: format!("constraint on {}", d.name()),
                    node: id,
                })?;
            fixed[3 * i + d.offset()] = true;
        }
        let free: Vec<usize> = (0..ndof).filter(|&g| !fixed[g]).collect();
        let mut to_free = vec![None; ndof];
        for (i, &g) in free.iter().enumerate() {
            to_free[g] = Some(i);
        }
        Ok(Self {
            nodes,
            elements,
            node_index,
            element_index,
            dofmap: DofMap { free, to_free },
        })
    }

    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }
    pub fn elements(&self) -> &[Element] {
        &self.elements
    }
    pub fn dofmap(&self) -> &DofMap {
        &self.dofmap
    }
    pub fn ndof(&self) -> usize {
        3 * self.nodes.len()
    }
    pub fn node_position(&self, id: usize) -> Option<usize> {
        self.node_index.get(&id).copied()
    }
    pub fn element_position(&self, id: usize) -> Option<usize> {
        self.element_index.get(&id).copied()
    }

    /// Global DOF index of `(node id, dof)`.
    pub fn global_dof(&self, node: usize, dof: Dof) -> Option<usize> {
        self.node_position(node).map(|i| 3 * i + dof.offset())
    }

    /// Free DOF index of `(node id, dof)`, or an error if the node does not exist or the
    /// DOF is constrained.
    pub fn free_dof(&self, node: usize, dof: Dof) -> Result<usize, DynError> {
        self.global_dof(node, dof)
            .and_then(|g| self.dofmap.to_free[g])
            .ok_or_else(|| DynError::BadMaster {
                dof: format!("{} of node {node}", dof.name()),
            })
    }

    /// Human-readable name of a global DOF, e.g. "UY of node 3".
    pub fn dof_label(&self, global: usize) -> String {
        let n = &self.nodes[global / 3];
        format!("{} of node {}", Dof::ALL[global % 3].name(), n.id)
    }

    fn point(&self, id: usize) -> [f64; 2] {
        let n = &self.nodes[self.node_index[&id]];
        [n.x, n.y]
    }

    fn element_dofs(&self, nodes: &[usize]) -> Vec<usize> {
        nodes
            .iter()
            .flat_map(|id| {
                let i = self.node_index[id];
                [3 * i, 3 * i + 1, 3 * i + 2]
            })
            .collect()
    }

    /// Assemble the global K, M, C (all DOFs).
    pub fn assemble(&self) -> Matrices {
        let n = self.ndof();
        let mut k = Mat::zeros(n, n);
        let mut m = Mat::zeros(n, n);
        let mut c = Mat::zeros(n, n);
        let add = |a: &mut Mat, dofs: &[usize], ke: &el::Mat6| {
            for (r, &gr) in dofs.iter().enumerate() {
                for (s, &gs) in dofs.iter().enumerate() {
                    a[(gr, gs)] += ke[r][s];
                }
            }
        };
        for e in &self.elements {
            match &e.kind {
                ElementKind::Beam {
                    nodes,
                    youngs_modulus,
                    area,
                    inertia,
                    density,
                } => {
                    let (p1, p2) = (self.point(nodes[0]), self.point(nodes[1]));
                    let dofs = self.element_dofs(nodes);
                    add(
                        &mut k,
                        &dofs,
                        &el::beam_stiffness(p1, p2, *youngs_modulus, *area, *inertia),
                    );
                    if *density > 0.0 {
                        add(&mut m, &dofs, &el::beam_mass(p1, p2, *density, *area));
                    }
                }
                ElementKind::SpringDamper {
                    nodes,
                    stiffness,
                    damping,
                    action,
                } => {
                    let b = self.spring_b(nodes, *action);
                    let dofs = self.element_dofs(nodes);
                    add(&mut k, &dofs, &el::outer(&b, *stiffness));
                    add(&mut c, &dofs, &el::outer(&b, *damping));
                }
                ElementKind::Mass {
                    node,
                    mass,
                    rotary_inertia,
                } => {
                    let i = self.node_index[node];
                    m[(3 * i, 3 * i)] += mass;
                    m[(3 * i + 1, 3 * i + 1)] += mass;
                    m[(3 * i + 2, 3 * i + 2)] += rotary_inertia;
                }
            }
        }
        Matrices { k, m, c }
    }

    fn spring_b(&self, nodes: &[usize; 2], action: SpringAction) -> [f64; 6] {
        match action {
            SpringAction::Axial => {
                let (_, c, s) = el::axis(self.point(nodes[0]), self.point(nodes[1]));
                el::spring_operator(Some((c, s)), Dof::Ux)
            }
            SpringAction::OnDof(d) => el::spring_operator(None, d),
        }
    }

    /// Gravity load `f_g = M g_vec` (all DOFs), g (m/s²) acting along −y.
    pub fn gravity_load(&self, m: &Mat, g: f64) -> Vector {
        let mut gv = Vector::zeros(self.ndof());
        for i in 0..self.nodes.len() {
            gv[3 * i + 1] = -g;
        }
        m * gv
    }

    /// Factorise the free-DOF stiffness, naming the DOF where it turns out singular.
    pub fn factor_stiffness(&self, k_free: &Mat) -> Result<DenseSpd, DynError> {
        DenseSpd::new(k_free).map_err(|row| DynError::Singular {
            dof: self.dof_label(self.dofmap.free[row]),
        })
    }

    /// Force components of element `index` (position in [`Frame::elements`]) for global
    /// displacements `u` and velocities `v`:
    /// - beam: `N1 V1 M1 N2 V2 M2` (local end forces on the element, [`el::beam_end_forces`]),
    ///   plus `axial` = N2 (tension positive);
    /// - spring–damper: `force` = k δ + c δ̇ (tension positive), `spring` = k δ,
    ///   `damper` = c δ̇, `elongation` = δ;
    /// - mass: no components.
    pub fn element_force(&self, index: usize, u: &Vector, v: &Vector) -> ForceComponents {
        let e = &self.elements[index];
        let gather = |nodes: &[usize], x: &Vector| {
            let dofs = self.element_dofs(nodes);
            let mut out = [0.0; 6];
            for (o, g) in out.iter_mut().zip(dofs) {
                *o = x[g];
            }
            out
        };
        match &e.kind {
            ElementKind::Beam {
                nodes,
                youngs_modulus,
                area,
                inertia,
                ..
            } => {
                let ue = gather(nodes, u);
                let f = el::beam_end_forces(
                    self.point(nodes[0]),
                    self.point(nodes[1]),
                    *youngs_modulus,
                    *area,
                    *inertia,
                    &ue,
                );
                vec![
                    ("axial", f[3]),
                    ("N1", f[0]),
                    ("V1", f[1]),
                    ("M1", f[2]),
                    ("N2", f[3]),
                    ("V2", f[4]),
                    ("M2", f[5]),
                ]
            }
            ElementKind::SpringDamper {
                nodes,
                stiffness,
                damping,
                action,
            } => {
                let b = self.spring_b(nodes, *action);
                let (ue, ve) = (gather(nodes, u), gather(nodes, v));
                let d: f64 = (0..6).map(|i| b[i] * ue[i]).sum();
                let dd: f64 = (0..6).map(|i| b[i] * ve[i]).sum();
                vec![
                    ("force", stiffness * d + damping * dd),
                    ("spring", stiffness * d),
                    ("damper", damping * dd),
                    ("elongation", d),
                ]
            }
            ElementKind::Mass { .. } => Vec::new(),
        }
    }

    /// The component names [`Frame::element_force`] gives for element `index`.
    pub fn force_component_names(&self, index: usize) -> &'static [&'static str] {
        match self.elements[index].kind {
            ElementKind::Beam { .. } => &["axial", "N1", "V1", "M1", "N2", "V2", "M2"],
            ElementKind::SpringDamper { .. } => &["force", "spring", "damper", "elongation"],
            ElementKind::Mass { .. } => &[],
        }
    }
}

/// Property checks of one element: failures are [`DynError::BadProperty`] naming it.
struct Properties {
    element: usize,
}

impl Properties {
    fn positive(&self, value: f64, what: &'static str) -> Result<(), DynError> {
        self.check(
            value.is_finite() && value > 0.0,
            value,
            what,
            "finite and > 0",
        )
    }

    fn non_negative(&self, value: f64, what: &'static str) -> Result<(), DynError> {
        self.check(
            value.is_finite() && value >= 0.0,
            value,
            what,
            "finite and >= 0",
        )
    }

    fn check(
        &self,
        ok: bool,
        value: f64,
        what: &'static str,
        rule: &'static str,
    ) -> Result<(), DynError> {
        if ok {
            Ok(())
        } else {
            Err(DynError::BadProperty {
                element: self.element,
                what,
                value,
                rule,
            })
        }
    }
}

/// The node `id` of element `element`, or [`DynError::UnknownNode`].
fn element_node(
    element: usize,
    id: usize,
    nodes: &[Node],
    node_index: &HashMap<usize, usize>,
) -> Result<Node, DynError> {
    node_index
        .get(&id)
        .map(|&i| nodes[i])
        .ok_or(DynError::UnknownNode { element, node: id })
}

/// Distance between the two nodes `ids` of element `element`.
fn element_length(
    element: usize,
    ids: &[usize; 2],
    nodes: &[Node],
    node_index: &HashMap<usize, usize>,
) -> Result<f64, DynError> {
    let a = element_node(element, ids[0], nodes, node_index)?;
    let b = element_node(element, ids[1], nodes, node_index)?;
    Ok((b.x - a.x).hypot(b.y - a.y))
}

/// Check an element's node references, length (> 1e-9 of the model size where the
/// element needs a direction) and properties.
fn check_element(
    e: &Element,
    nodes: &[Node],
    node_index: &HashMap<usize, usize>,
) -> Result<(), DynError> {
    let props = Properties { element: e.id };
    let zero_length = |length: f64| DynError::ZeroLength {
        element: e.id,
        length,
    };
    let scale = nodes
        .iter()
        .map(|n| n.x.abs().max(n.y.abs()))
        .fold(1e-3_f64, f64::max);
    match &e.kind {
        ElementKind::Beam {
            nodes: ids,
            youngs_modulus,
            area,
            inertia,
            density,
        } => {
            let l = element_length(e.id, ids, nodes, node_index)?;
            if l <= 1e-9 * scale {
                return Err(zero_length(l));
            }
            props.positive(*youngs_modulus, "youngs_modulus")?;
            props.positive(*area, "area")?;
            props.positive(*inertia, "inertia")?;
            props.non_negative(*density, "density")?;
        }
        ElementKind::SpringDamper {
            nodes: ids,
            stiffness,
            damping,
            action,
        } => {
            let l = element_length(e.id, ids, nodes, node_index)?;
            if *action == SpringAction::Axial && l <= 1e-9 * scale {
                return Err(zero_length(l));
            }
            if ids[0] == ids[1] {
                return Err(zero_length(0.0));
            }
            props.positive(*stiffness, "stiffness")?;
            props.non_negative(*damping, "damping")?;
        }
        ElementKind::Mass {
            node,
            mass,
            rotary_inertia,
        } => {
            element_node(e.id, *node, nodes, node_index)?;
            props.positive(*mass, "mass")?;
            props.non_negative(*rotary_inertia, "rotary_inertia")?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn n(id: usize, x: f64, y: f64) -> Node {
        Node { id, x, y }
    }

    #[test]
    fn bad_models_are_rejected_with_ids() {
        let nodes = vec![n(1, 0.0, 0.0), n(2, 0.0, 1.0)];
        let spring = |k: f64, j: usize| Element {
            id: 7,
            kind: ElementKind::SpringDamper {
                nodes: [1, j],
                stiffness: k,
                damping: 0.0,
                action: SpringAction::Axial,
            },
        };
        let e = Frame::new(nodes.clone(), vec![spring(1.0, 9)], &[]).unwrap_err();
        assert_eq!(
            e,
            DynError::UnknownNode {
                element: 7,
                node: 9
            }
        );
        let e = Frame::new(nodes.clone(), vec![spring(0.0, 2)], &[]).unwrap_err();
        assert!(matches!(
            e,
            DynError::BadProperty {
                element: 7,
                what: "stiffness",
                ..
            }
        ));
        let e = Frame::new(nodes.clone(), vec![spring(1.0, 2)], &[(3, Dof::Ux)]).unwrap_err();
        assert!(matches!(e, DynError::UnknownNodeRef { node: 3, .. }));
        // spring along y only: UX and ROTZ of node 2 have no stiffness
        let f = Frame::new(
            nodes,
            vec![spring(1.0, 2)],
            &[(1, Dof::Ux), (1, Dof::Uy), (1, Dof::Rotz)],
        )
        .unwrap();
        let k = f.dofmap().restrict(&f.assemble().k);
        let e = f.factor_stiffness(&k).unwrap_err();
        assert_eq!(
            e,
            DynError::Singular {
                dof: "UX of node 2".into()
            }
        );
    }
}
