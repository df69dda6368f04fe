//! Structural dynamics of small planar frames and rigid bodies on springs.
//!
//! Governing equation (semi-discrete, after assembly and constraints):
//!
//! ```text
//!     M ü + C u̇ + K u = f(t)
//! ```
//!
//! Glossary
//! - node DOFs: `UX`, `UY` (m) and `ROTZ` (rad, counter-clockwise positive), numbered
//!   `3·i + {0, 1, 2}` for the node at index `i` ([`Dof`]).
//! - free DOFs: the DOFs left after the constraints; every matrix handed to the
//!   integrators lives on them ([`frame::DofMap`]).
//! - K, M, C: stiffness, mass and viscous damping matrices (dense: these models have tens
//!   to a few hundred DOFs).
//! - masters: the DOFs kept by Guyan condensation, `u = T u_m`,
//!   `T = [I; −K_ss⁻¹ K_sm]` ([`guyan`]).
//! - ω (rad/s), f = ω/2π (Hz), ζ: natural frequencies and damping ratios ([`modal`]).
//! - γ, β: Newmark parameters ([`newmark`]).
//!
//! Pieces: [`elements`] (beam, spring–damper, point mass kernels), [`frame`] (model,
//! validation, assembly, element forces), [`loads`] (load steps → time grid and load
//! values), [`newmark`], [`guyan`], [`modal`], [`rigid`] (the bounce–pitch model of a
//! rigid body on point supports), [`dense`] (the SPD factorisation everything uses).
//! Nothing here knows about vehicles or brake discs (and nothing depends on the disc
//! finite-element crates); the `cases` crate supplies the numbers. The physics and the
//! seed models are described in `docs/physics.md#dynamics`.

// Index loops mirror the index notation of the matrices (K_ij u_j, T_ik …); iterator
// chains would hide it.
#![allow(clippy::needless_range_loop)]

pub mod dense;
pub mod elements;
pub mod frame;
pub mod guyan;
pub mod loads;
pub mod modal;
pub mod newmark;
pub mod rigid;

pub use frame::{Dof, Element, ElementKind, Frame, SpringAction};
pub use guyan::Guyan;
pub use loads::{Application, LoadHistory, LoadStep};
pub use modal::{damped_modes, undamped_modes, DampedModes, Modes};
pub use newmark::{Newmark, SecondOrderSystem, State};
pub use rigid::{RigidBody, Support};

/// Dense matrix and vector types used throughout.
pub type Mat = nalgebra::DMatrix<f64>;
pub type Vector = nalgebra::DVector<f64>;

/// Everything that can go wrong building or solving a dynamics model. Each variant names
/// the offending node, element, DOF or load step by the id the user gave it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DynError {
    #[error("node {node} is defined twice")]
    DuplicateNode { node: usize },
    #[error("element {element} is defined twice")]
    DuplicateElement { element: usize },
    #[error("element {element} refers to node {node}, which does not exist")]
    UnknownNode { element: usize, node: usize },
    #[error("{what} refers to node {node}, which does not exist")]
    UnknownNodeRef { what: String, node: usize },
    #[error("element {element} does not exist")]
    UnknownElement { element: usize },
    #[error("element {element}: {what} = {value} must be {rule}")]
    BadProperty {
        element: usize,
        what: &'static str,
        value: f64,
        rule: &'static str,
    },
    #[error("element {element}: its two nodes coincide (length {length} m)")]
    ZeroLength { element: usize, length: f64 },
    #[error("{what}: {value} must be {rule}")]
    BadValue {
        what: String,
        value: f64,
        rule: &'static str,
    },
    #[error(
        "the model is singular (unconstrained or a mechanism): no stiffness left at {dof}; \
         constrain it or connect it with an element"
    )]
    Singular { dof: String },
    #[error("the mass matrix is not positive definite at {dof}")]
    MassNotPositive { dof: String },
    #[error("master DOF {dof} does not exist or is constrained")]
    BadMaster { dof: String },
    #[error("master DOF {dof} is listed twice")]
    DuplicateMaster { dof: String },
    #[error("load step {step}: {reason}")]
    BadLoadStep { step: usize, reason: String },
    #[error("initial state: {reason}")]
    InitialState { reason: String },
    #[error("eigen solver did not converge ({what})")]
    Eigen { what: &'static str },
}
