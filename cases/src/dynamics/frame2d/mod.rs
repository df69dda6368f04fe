//! `model = "frame2d"`: planar frame of beams, spring–dampers and point masses (the
//! seed's ANSYS BEAM3 + COMBIN14 + MASS21 model) — transient by Newmark on the full model
//! and/or Guyan-reduced to master DOFs, modal analysis, derived outputs, VTK series.
//! The physics: `docs/physics.md#dynamics`.
//!
//! The schema is [`Frame2dCase`]; each table's keys are documented on its struct.
//!
//! - `schema`: the case-file structs, parsing, key-level checks.
//! - `model`: validation and assembly into a [`FrameModel`], load steps, output
//!   definitions.
//! - `analysis`: transient (full / Guyan-reduced, one code path) and modal analyses →
//!   [`FrameResults`].
//! - `lab`: the `[lab_reference]` comparison of mode 1 ([`LabComparison`]).
//! - `summary`: the typed `summary.json` ([`FrameSummary`]) and the batch metrics.
//! - `vtk`: frame geometry and displacement fields as `.vtu`.
//! - `run`: [`run_frame2d`], writing history, summary and VTK files.

mod analysis;
mod lab;
mod model;
mod run;
mod schema;
mod summary;
mod vtk;

pub use analysis::{analyse_frame, FrameResults, FrameSolution};
pub use lab::{LabComparison, LabInputs};
pub use model::{build_frame_model, FrameModel};
pub use run::{run_frame2d, run_frame2d_traced};
pub use schema::{
    parse_frame2d, BeamLineSpec, BeamSpec, ConstraintSpec, DofOutputSpec, DofRef,
    ElementOutputSpec, ElementSpec, Frame2dCase, FrameLoadStepSpec, FrameTransientSpec, LabFormula,
    LabReferenceSpec, LoadOutputSpec, MassSpec, Method, ModalSpec, NodalLoadSpec, NodeSpec,
    OutputSpec, Quantity, ReactionOutputSpec, ResponseSpec, SpringDamperSpec,
};
pub use summary::{frame_metrics, frame_summary, FrameSummary};
