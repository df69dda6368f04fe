//! File output for brakefe: VTK grids, ParaView time series, CSV tables and JSON.
//!
//! | writer              | file                         | for                            |
//! |---------------------|------------------------------|--------------------------------|
//! | [`write_vtu_with`]  | XML `UnstructuredGrid` `.vtu` | fields on the mesh, one step  |
//! | [`write_pvd`]       | ParaView collection `.pvd`   | the time series of `.vtu`s     |
//! | [`write_series`]    | `.pvd` + its `.vtu`s         | a series with one array set    |
//! | [`write_csv`]       | numeric CSV                  | histories (t, T_max, σ_max, …) |
//! | [`write_csv_table`] | string CSV                   | batch summaries                |
//! | [`write_json`]      | pretty JSON                  | run metadata and summaries     |
//! | [`chart_svg`]       | SVG line chart (plotters)    | plots of histories and studies |
//! | [`html::Page`]      | self-contained HTML          | the report of a results folder |
//!
//! [`read_vtu_fields`] reads the points and scalar point arrays of a written `.vtu` back.
//!
//! Every writer builds the whole file in memory and publishes it with [`atomic_write`]
//! (temp file, `fsync`, rename), so a crash never leaves a truncated file. A whole run's
//! output set is published at once with [`StagedDir`]. Nothing here writes NaN or ±∞:
//! non-finite numbers are an [`OutputError::NonFinite`] naming the column or field.
//!
//! [`check_series_consistent`] reads a written `.pvd` back and asserts that every file has
//! the same arrays and a `TimeValue` equal to its timestep.

mod atomic;
mod csv;
mod error;
pub mod html;
mod json;
mod plot;
mod pvd;
mod series;
mod series_write;
mod vtu;
mod vtu_read;
mod vtu_xml;

pub use atomic::{atomic_write, check_writable, remove_stale, StagedDir};
pub use csv::{read_csv, read_csv_records, read_csv_table, write_csv, write_csv_table};
pub use error::OutputError;
pub use json::write_json;
pub use plot::{chart_svg, Chart, Legend, Series, SeriesStyle, CHART_SIZE};
pub use pvd::write_pvd;
pub use series::{
    check_series_consistent, read_pvd, read_vtu_info, ArrayInfo, PvdEntry, SeriesReport, VtuInfo,
};
pub use series_write::{write_series, SeriesStep};
pub use vtu::{
    write_vtu, write_vtu_with, CellType, Cells, Compression, DataFormat, Field, FieldData, VtuData,
    VtuOptions, BLOCK_SIZE, STANDARD_UNITS, TENSOR_COMPONENTS,
};
pub use vtu_read::{read_vtu_fields, read_vtu_fields_and_cells, VtuCells, VtuFields};
