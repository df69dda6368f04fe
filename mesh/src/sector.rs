//! Vented sector mesher (to be written).
