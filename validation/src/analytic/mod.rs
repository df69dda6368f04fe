//! Analytic reference solutions the FE solver is validated against.
//!
//! Glossary (SI units throughout):
//!
//! | symbol | meaning |
//! |---|---|
//! | T, T₀, ΔT | temperature, initial/reference temperature, rise T − T₀ (K) |
//! | k, α = k/(ρc), ρc | conductivity (W/m K), diffusivity (m²/s), volumetric heat capacity (J/m³ K) |
//! | q | heat flux *into* the body (W/m²) |
//! | E, ν, α_th | Young's modulus (Pa), Poisson's ratio, thermal expansion (1/K) |
//! | a, b | inner and outer radius of an annulus / disc (m) |
//! | σ_r, σ_θ, u | radial and hoop stress (Pa), radial displacement (m) |
//!
//! Governing equations: the heat equation ρc ∂T/∂t = ∇·(k∇T) and linear thermo-elasticity
//! ∇·σ = 0, σ = D(ε − α_th ΔT I). Every formula is derived in the doc comment of its item,
//! with the textbook where it can be looked up; every item has unit tests that check the
//! formula against its governing equation (finite differences, quadrature or an independent
//! numerical solution), not against itself.
//!
//! | module | reference |
//! |---|---|
//! | [`slab`] | 1D slab, decaying surface flux, adiabatic back face (transient) |
//! | [`annulus`] | steady radial conduction in an annulus |
//! | [`thin_disc`] | thermal stress in a thin free annular disc (plane stress) |
//! | [`restrained`] | restrained thermal stress and free thermal expansion fields |
//! | [`manufactured`] | smooth exact 2D fields for convergence tests |
//! | [`nonlinear`] | radiation and k(T), ρc(T): NAFEMS T2 bar, Kirchhoff slab, lumped radiation cooling, manufactured field |
//! | [`seed`] | the seed thesis' average-temperature energy check |
//! | [`special`] | erfc and its repeated integrals, Gauss–Legendre quadrature |

pub mod annulus;
pub mod manufactured;
pub mod nonlinear;
pub mod restrained;
pub mod seed;
pub mod slab;
pub mod special;
pub mod thin_disc;

pub use annulus::{annulus_steady, AnnulusSteady};
pub use manufactured::{CosineDecay2d, HarmonicSinSinh};
pub use seed::{seed_average_rise, SEED_DISC_THICKNESS};
pub use slab::SlabDecayingFlux;
pub use thin_disc::{DiscState, ThinDiscField, ThinDiscThermalStress};
