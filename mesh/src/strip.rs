//! Structured strip mesher (to be written).
