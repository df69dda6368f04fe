//! ParaView data collections (`.pvd`): a time series of `.vtu` files.
//!
//! ```xml
//! <?xml version="1.0"?>
//! <VTKFile type="Collection" version="0.1">
//!   <Collection>
//!     <DataSet timestep="0.5" group="" part="0" file="fields/step_0001.vtu"/>
//!   </Collection>
//! </VTKFile>
//! ```
//! vtkio has no `.pvd` support, so the few lines are written here.

use std::fmt::Write as _;
use std::path::Path;

use crate::{atomic_write, OutputError};

/// Write a ParaView collection listing `(timestep, file)` entries in the given order.
///
/// `file` is relative to the `.pvd`'s own directory (absolute paths are rejected so a
/// result directory can be moved). Timesteps are printed with `{}`, which round-trips
/// exactly; NaN/∞ timesteps are an [`OutputError::NonFinite`] with the entry index.
pub fn write_pvd(path: &Path, entries: &[(f64, String)]) -> Result<(), OutputError> {
    let mut xml = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n",
    );
    for (index, (t, file)) in entries.iter().enumerate() {
        if !t.is_finite() {
            return Err(OutputError::NonFinite {
                path: path.to_path_buf(),
                what: "pvd timestep".to_string(),
                index,
                value: *t,
            });
        }
        if file.is_empty() || Path::new(file).is_absolute() {
            return Err(OutputError::invalid(
                path,
                format!("entry {index}: file {file:?} must be a non-empty relative path"),
            ));
        }
        let _ = writeln!(
            xml,
            "    <DataSet timestep=\"{t}\" group=\"\" part=\"0\" file=\"{}\"/>",
            escape_attr(file)
        );
    }
    xml.push_str("  </Collection>\n</VTKFile>\n");
    atomic_write(path, xml.as_bytes())
}

/// Escape a string for use inside a double-quoted XML attribute.
pub(crate) fn escape_attr(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            _ => out.push(ch),
        }
    }
    out
}
