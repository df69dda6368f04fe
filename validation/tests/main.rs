//! All integration tests of this crate in one binary (one link instead of one per file).

mod dynamics_bad_input;
mod dynamics_bad_input_budget;
mod dynamics_frame_vs_ode;
mod dynamics_halfcar;
mod dynamics_modal;
mod dynamics_sdof;
mod fixtures;
mod paraview_results;
mod sector_convergence;
mod sector_energy;
mod sector_vs_strip;
mod stress_cases;
mod stress_common;
mod stress_free_expansion;
mod stress_patch;
mod stress_restrained;
mod stress_thin_disc;
mod thermal_axisymmetric;
mod thermal_cases;
mod thermal_convergence;
mod thermal_determinism;
mod thermal_elements;
mod thermal_energy;
mod thermal_seed_check;
mod thermal_slab_exact;
mod thermal_vtk_readback;
