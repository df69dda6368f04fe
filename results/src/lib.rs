//! Reading brakefe result directories: comparison with reported values (`brakefe
//! compare`) and the HTML report (`brakefe report`).
//!
//! | module       | what                                                              |
//! |--------------|-------------------------------------------------------------------|
//! | [`case`]     | one case's `summary.json` and histories; a results directory      |
//! | [`units`]    | units (K, °C, Pa, MPa, m, mm, s, …) and tolerances                |
//! | [`reported`] | the reported-values table `case,quantity,value,unit,time,location,tolerance,source` |
//! | [`mod@compare`]  | each reported row against the results; `comparison.csv`           |
//! | [`field`]    | values from stored field files (FE interpolation, profiles)       |
//! | [`report`]   | the self-contained HTML report and its SVG plots                  |
//!
//! Depends on `output` (CSV/VTU reading, plots, HTML, atomic writes) and nothing of the
//! solver: it reads what `brakefe run`/`batch` wrote.

pub mod case;
pub mod compare;
mod error;
pub mod field;
pub mod report;
pub mod reported;
pub mod units;

pub use case::{load_dir, CaseResult, Table};
pub use compare::{compare, Comparison, Outcome};
pub use error::ResultsError;
pub use reported::{read_reported, ReportedTable};
