//! `model = "bounce_pitch"`: the 2-DOF bounce–pitch ODEs of the seed (eqs. 6.1–6.11) and
//! of the Simulink half-car demo — a rigid body on front/rear spring–damper supports,
//! driven by a pitch moment M_z(t), a vertical force F_y(t) and a road height z(t) —
//! integrated by Newmark on the load-step time grid, with modal analysis (undamped
//! frequencies and shapes; ζ from the quadratic eigenproblem) and the support forces.
//! The physics: `docs/physics.md#dynamics`.
//!
//! Model and sign conventions: [`dynamics::rigid`]. The schema is [`BouncePitchCase`].
//!
//! - `schema`: the case-file structs and parsing.
//! - `model`: validation into a [`BpModel`] (body, supports, derived inputs, load history).
//! - `analysis`: transient, modes and static responses → [`BpResults`].
//! - `run`: [`run_bounce_pitch`], the typed [`BpSummary`] and the batch metrics.

mod analysis;
mod model;
mod run;
mod schema;

pub use analysis::{analyse_bp, BpResults};
pub use model::{bp_matrices, build_bp_model, BpModel};
pub use run::{
    bp_metrics, bp_summary, run_bounce_pitch, run_bounce_pitch_traced, BpModalSummary, BpSummary,
    BpTransientSummary, StaticResponse,
};
pub use schema::{
    parse_bounce_pitch, BodySpec, BouncePitchCase, BpLoadStepSpec, BpTransientSpec, SupportSpec,
};
