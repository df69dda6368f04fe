//! Validation of brakefe against independent references: closed-form and series solutions
//! in [`analytic`], checked against the FE solver by the integration tests in `tests/`.

pub mod analytic;
pub mod dynamics_ref;
