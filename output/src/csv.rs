//! CSV tables: numeric time histories and mixed-type summaries.
//!
//! Format: one header record, then one record per row, `,` separators, `\n` line ends.
//! Fields containing `,`, `"`, CR or LF are quoted per RFC 4180 (`"` doubled inside).
//! Numbers use Rust's `{}` formatting of `f64`, the shortest decimal string that parses
//! back to the same bits (no exponent: `1e-7` is written `0.0000001`).

use std::fmt::Write as _;
use std::fs;
use std::path::Path;

use crate::{atomic_write, OutputError};

/// Write a numeric CSV: `header`, then one line per row, numbers formatted with `{}`.
///
/// Every row must have `header.len()` values; NaN and ±∞ are rejected with
/// [`OutputError::NonFinite`] naming the column and the 0-based row.
pub fn write_csv(path: &Path, header: &[String], rows: &[Vec<f64>]) -> Result<(), OutputError> {
    check_shape(path, header, rows.iter().map(Vec::len))?;
    let mut text = String::new();
    push_record(&mut text, header.iter().map(String::as_str));
    for (r, row) in rows.iter().enumerate() {
        for (c, &v) in row.iter().enumerate() {
            if !v.is_finite() {
                return Err(OutputError::NonFinite {
                    path: path.to_path_buf(),
                    what: format!("column {:?}", header[c]),
                    index: r,
                    value: v,
                });
            }
            if c > 0 {
                text.push(',');
            }
            let _ = write!(text, "{v}");
        }
        text.push('\n');
    }
    atomic_write(path, text.as_bytes())
}

/// Write a CSV of string cells (e.g. the batch summary mixing case names, statuses and
/// numbers), quoting fields per RFC 4180 where needed.
///
/// Every row must have `header.len()` cells.
pub fn write_csv_table(
    path: &Path,
    header: &[String],
    rows: &[Vec<String>],
) -> Result<(), OutputError> {
    check_shape(path, header, rows.iter().map(Vec::len))?;
    let mut text = String::new();
    push_record(&mut text, header.iter().map(String::as_str));
    for row in rows {
        push_record(&mut text, row.iter().map(String::as_str));
    }
    atomic_write(path, text.as_bytes())
}

/// Read a numeric CSV written by [`write_csv`]: `(header, rows)`.
///
/// Fails with [`OutputError::Parse`] (1-based line number) on a ragged row or a cell that
/// is not a number.
pub fn read_csv(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), OutputError> {
    let (header, rows, lines) = read_records(path)?;
    let mut numbers = Vec::with_capacity(rows.len());
    for (row, line) in rows.into_iter().zip(lines) {
        let values = row
            .iter()
            .enumerate()
            .map(|(c, cell)| {
                cell.trim().parse::<f64>().map_err(|_| OutputError::Parse {
                    path: path.to_path_buf(),
                    line,
                    reason: format!("column {:?}: {cell:?} is not a number", header[c]),
                })
            })
            .collect::<Result<Vec<f64>, _>>()?;
        numbers.push(values);
    }
    Ok((header, numbers))
}

/// Read a CSV of string cells (e.g. one written by [`write_csv_table`]): `(header, rows)`.
pub fn read_csv_table(path: &Path) -> Result<(Vec<String>, Vec<Vec<String>>), OutputError> {
    let (header, rows, _) = read_records(path)?;
    Ok((header, rows))
}

/// Every record of a CSV file as `(1-based start line, fields)`, the header included, with
/// no check of the record lengths (for user-written tables: the caller checks and names
/// the line). A leading UTF-8 byte-order mark (spreadsheet exports) is dropped.
pub fn read_csv_records(path: &Path) -> Result<Vec<(usize, Vec<String>)>, OutputError> {
    let text = fs::read_to_string(path).map_err(|e| OutputError::io(path, "read", e))?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    parse_records(text).map_err(|line| OutputError::Parse {
        path: path.to_path_buf(),
        line,
        reason: "unterminated quote".into(),
    })
}

/// Reject an empty header or a row whose length differs from the header's.
fn check_shape(
    path: &Path,
    header: &[String],
    lens: impl Iterator<Item = usize>,
) -> Result<(), OutputError> {
    if header.is_empty() {
        return Err(OutputError::invalid(path, "CSV header has no columns"));
    }
    for (r, len) in lens.enumerate() {
        if len != header.len() {
            return Err(OutputError::invalid(
                path,
                format!("row {r} has {len} values, header has {}", header.len()),
            ));
        }
    }
    Ok(())
}

/// Append one CSV record (with trailing `\n`) to `out`.
fn push_record<'a>(out: &mut String, fields: impl ExactSizeIterator<Item = &'a str>) {
    // A record holding one empty field is written `""` so it is not read as a blank line.
    let single = fields.len() == 1;
    for (i, field) in fields.enumerate() {
        if i > 0 {
            out.push(',');
        }
        if field.contains([',', '"', '\r', '\n']) || (single && field.is_empty()) {
            out.push('"');
            out.push_str(&field.replace('"', "\"\""));
            out.push('"');
        } else {
            out.push_str(field);
        }
    }
    out.push('\n');
}

/// Header, data records, and the 1-based line on which each data record starts.
type Records = (Vec<String>, Vec<Vec<String>>, Vec<usize>);

/// Read and split a CSV file into records; every record must match the header's length.
fn read_records(path: &Path) -> Result<Records, OutputError> {
    let text = fs::read_to_string(path).map_err(|e| OutputError::io(path, "read", e))?;
    let parse_err = |line, reason: &str| OutputError::Parse {
        path: path.to_path_buf(),
        line,
        reason: reason.to_string(),
    };
    let mut records = parse_records(&text).map_err(|line| parse_err(line, "unterminated quote"))?;
    if records.is_empty() {
        return Err(parse_err(1, "empty file, expected a header line"));
    }
    let (_, header) = records.remove(0);
    let mut rows = Vec::with_capacity(records.len());
    let mut lines = Vec::with_capacity(records.len());
    for (line, row) in records {
        if row.len() != header.len() {
            let reason = format!("{} fields, header has {}", row.len(), header.len());
            return Err(parse_err(line, &reason));
        }
        rows.push(row);
        lines.push(line);
    }
    Ok((header, rows, lines))
}

/// RFC 4180 record splitter accepting LF or CRLF line ends; blank lines are skipped.
/// Returns `(start line, fields)` per record, or the line of an unterminated quote.
fn parse_records(text: &str) -> Result<Vec<(usize, Vec<String>)>, usize> {
    let mut records = Vec::new();
    let mut fields: Vec<String> = Vec::new();
    let mut field = String::new();
    let mut line = 1;
    let mut start = 1;
    let mut quoted = false;
    let mut quote_line = 0;
    // Whether the current record contained a quote (so `""` alone is not a blank line).
    let mut had_quote = false;
    let mut chars = text.chars().peekable();
    while let Some(ch) = chars.next() {
        if quoted {
            match ch {
                '"' if chars.peek() == Some(&'"') => {
                    chars.next();
                    field.push('"');
                }
                '"' => quoted = false,
                _ => {
                    if ch == '\n' {
                        line += 1;
                    }
                    field.push(ch);
                }
            }
            continue;
        }
        match ch {
            '"' => {
                quoted = true;
                had_quote = true;
                quote_line = line;
            }
            ',' => fields.push(std::mem::take(&mut field)),
            '\r' if chars.peek() == Some(&'\n') => {}
            '\n' => {
                if !fields.is_empty() || !field.is_empty() || had_quote {
                    fields.push(std::mem::take(&mut field));
                    records.push((start, std::mem::take(&mut fields)));
                }
                had_quote = false;
                line += 1;
                start = line;
            }
            _ => field.push(ch),
        }
    }
    if quoted {
        return Err(quote_line);
    }
    if !fields.is_empty() || !field.is_empty() || had_quote {
        fields.push(field);
        records.push((start, fields));
    }
    Ok(records)
}
