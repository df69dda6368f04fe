//! Gauss–Legendre quadrature on the reference cells.
//!
//! The one Gauss table of brakefe is [`mesh::quadrature`] (shared with the mesh quality
//! metrics); this module re-exports it under the solver's path.

pub use mesh::quadrature::*;
