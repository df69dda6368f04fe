//! Integration tests of the results crate (one binary): comparison on hand-made result
//! fixtures whose expected differences are computed here independently, bad reported
//! input, and the report's HTML structure.

mod common;
mod compare_fixtures;
mod field_interpolation;
mod report_html;
mod reported_errors;
