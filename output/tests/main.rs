//! All integration tests of this crate in one binary (one link instead of one per file).

mod atomic;
mod common;
mod failure;
mod features;
mod paraview_check;
mod python_check;
mod tables;
mod vtu;
