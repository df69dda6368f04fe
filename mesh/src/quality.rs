//! Mesh quality metrics (to be written).
