//! Isoparametric mapping and the geometric measure (planar, axisymmetric, solid).
//!
//! The element-geometry layer lives next to the reference shapes in the `mesh` crate
//! ([`mesh::mapping`]), so that mesh quality, point location and assembly share one
//! Jacobian; this module re-exports it under the solver's path.

pub use mesh::mapping::*;
