//! Nodal results of a CalculiX ASCII result file (`.frd`), e.g. the temperatures `NT`
//! that `*NODE FILE` writes (block name `NDTEMP`).
//!
//! Hand-written: no Rust crate reads `.frd`, and the part needed is small. The format is
//! fixed-column (CalculiX GraphiX manual, "Result Format"):
//!
//! ```text
//!   "  100C" result-block header: setname 6A1, time E12.5 (cols 12–23), node count
//!            I12, text 20A1, ictype I2, step I5, analysis 10A1, format I2 (cols 73–74:
//!            0 short, 1 long, 2 binary)
//!   " -4  NDTEMP      1    1"   block name (cols 5–12) and component count
//!   " -5 …"                     one line per component
//!   " -1" node I5 (short) or I10 (long), then values E12.5 each
//!   " -3"                       end of block
//! ```
//!
//! Values carry 6 significant digits (E12.5): temperatures near 300–1000 K are read to
//! ±0.0005 K.

use std::collections::BTreeMap;

/// One result block of a `.frd` file.
#[derive(Clone, Debug, PartialEq)]
pub struct NodalBlock {
    /// The block name (`NDTEMP`, `DISP`, …).
    pub name: String,
    /// The time of the block's increment (total time), s.
    pub time: f64,
    /// Values per node id (one per component).
    pub values: BTreeMap<u64, Vec<f64>>,
}

/// A reading error: the line (1-based) and what is wrong.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}: line {line}: {reason}")]
pub struct FrdError {
    pub file: String,
    pub line: usize,
    pub reason: String,
}

/// Columns [a, b) of a line, trimmed (None past a character boundary).
fn field(l: &str, a: usize, b: usize) -> Option<&str> {
    l.get(a..b.min(l.len())).map(str::trim)
}

/// Every nodal result block named `name` (e.g. `NDTEMP`) of the `.frd` text, in file order.
pub fn read_nodal(file: &str, text: &str, name: &str) -> Result<Vec<NodalBlock>, FrdError> {
    let err = |line: usize, reason: String| FrdError {
        file: file.to_string(),
        line,
        reason,
    };
    let mut out = Vec::new();
    // the last result header: its time and whether node numbers are long (I10)
    let mut time: Option<f64> = None;
    let mut long = true;
    let mut current: Option<NodalBlock> = None;
    for (k, l) in text.lines().enumerate() {
        let n = k + 1;
        if l.starts_with("  100C") {
            let t = field(l, 12, 24)
                .and_then(|t| t.parse::<f64>().ok())
                .ok_or_else(|| err(n, "result header without a time in columns 13–24".into()))?;
            long = match field(l, 73, 75).unwrap_or("") {
                "0" => false,
                "1" | "" => true,
                other => {
                    return Err(err(
                        n,
                        format!("result format `{other}` (binary?) is not read: ASCII only"),
                    ))
                }
            };
            time = Some(t);
        } else if let Some(rest) = l.strip_prefix(" -4") {
            let block = rest.get(2..10).unwrap_or(rest).trim();
            current = match time.take() {
                Some(time) if block == name => Some(NodalBlock {
                    name: block.to_string(),
                    time,
                    values: BTreeMap::new(),
                }),
                _ => None,
            };
        } else if l.starts_with(" -1") {
            let Some(block) = current.as_mut() else {
                continue;
            };
            let w = if long { 10 } else { 5 };
            let id = field(l, 3, 3 + w)
                .and_then(|t| t.parse::<u64>().ok())
                .ok_or_else(|| err(n, "data line without a node number".into()))?;
            let mut values = Vec::new();
            let mut a = 3 + w;
            while a < l.trim_end().len() {
                let v = field(l, a, a + 12)
                    .and_then(|t| t.parse::<f64>().ok())
                    .ok_or_else(|| {
                        err(n, format!("not a number in columns {}–{}", a + 1, a + 12))
                    })?;
                if !v.is_finite() {
                    return Err(err(n, format!("node {id}: value {v} is not finite")));
                }
                values.push(v);
                a += 12;
            }
            if values.is_empty() {
                return Err(err(n, format!("node {id} has no values")));
            }
            if block.values.insert(id, values).is_some() {
                return Err(err(n, format!("node {id} twice in one block")));
            }
        } else if l.starts_with(" -3") {
            if let Some(b) = current.take() {
                out.push(b);
            }
        }
    }
    if let Some(b) = current {
        return Err(err(
            text.lines().count(),
            format!("block {} at t = {} is not closed by -3", b.name, b.time),
        ));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A two-increment temperature file as ccx 2.20 writes it (long format), with a
    /// displacement block that is skipped.
    const SAMPLE: &str = "    1C
    2C                             2                                     1
 -1         1 0.00000E+00 0.00000E+00 0.00000E+00
 -1         2 1.00000E-02 0.00000E+00 0.00000E+00
 -3
    1PSTEP                         1           5           1
  100CL  101 5.00000E-01           2                     1    1           1
 -4  NDTEMP      1    1
 -5  T           1    1    0    0
 -1         1 3.04963E+02
 -1        12-3.03266E+02
 -3
  100CL  102 5.00000E-01           2                     1    1           1
 -4  DISP        4    1
 -5  D1          1    2    1    0
 -1         1 1.00000E+00 2.00000E+00 3.00000E+00
 -3
    1PSTEP                         2          10           1
  100CL  103 1.00000E+00           2                     1    2           1
 -4  NDTEMP      1    1
 -5  T           1    1    0    0
 -1         1 3.05024E+02
 -1        12 3.04879E+02
 -3
 9999
";

    #[test]
    fn reads_temperature_blocks() {
        let b = read_nodal("t.frd", SAMPLE, "NDTEMP").unwrap();
        assert_eq!(b.len(), 2);
        assert_eq!(b[0].time, 0.5);
        assert_eq!(b[0].values[&1], vec![304.963]);
        assert_eq!(b[0].values[&12], vec![-303.266]);
        assert_eq!(b[1].time, 1.0);
        assert_eq!(b[1].values[&12], vec![304.879]);
        let d = read_nodal("t.frd", SAMPLE, "DISP").unwrap();
        assert_eq!(d[0].values[&1], vec![1.0, 2.0, 3.0]);
    }

    #[test]
    fn bad_files_name_the_line() {
        let bad = SAMPLE.replace("3.05024E+02", "3.05x24E+02");
        let e = read_nodal("t.frd", &bad, "NDTEMP").unwrap_err();
        assert_eq!(e.line, 22, "{e}");
        let open = SAMPLE.replace(" -3\n 9999\n", "");
        let e = read_nodal("t.frd", &open, "NDTEMP").unwrap_err();
        assert!(e.reason.contains("not closed"), "{e}");
        let twice = SAMPLE.replace("-1        12 3.04879E+02", "-1         1 3.04879E+02");
        assert!(read_nodal("t.frd", &twice, "NDTEMP").is_err());
        // garbage never panics
        for s in [
            "",
            "  100C",
            " -4",
            " -1",
            "  100CL  101 x",
            " -1 \u{e9}\u{e9}\u{e9}\u{e9}",
        ] {
            let _ = read_nodal("t.frd", s, "NDTEMP");
        }
    }
}
