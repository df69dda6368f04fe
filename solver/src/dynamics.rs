//! Structural dynamics: frame elements, Newmark, Guyan reduction, modal analysis.
