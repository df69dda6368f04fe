//! Integration tests of the results crate (one binary).
