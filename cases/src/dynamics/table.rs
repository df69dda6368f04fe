//! Typed reading of an already-parsed case document (`toml::Table`): serde deserialization
//! whose errors name the dotted key (`load_steps[0].loads[1].value`), and a by-hand
//! dispatch for arrays of tables tagged by a key (`[[elements]]` by `type`, `[[outputs]]`
//! by `kind`).
//!
//! Why by hand: serde's internally tagged enums (`#[serde(tag = "type")]`) buffer the table
//! before choosing the variant, and `serde_path_to_error` loses the path inside that
//! buffer, so a bad `mass` in the second element would be reported as `elements[1]`
//! instead of `elements[1].mass`. Here the tag is read first and the rest of the table is
//! deserialized into the variant's own struct with the full prefix.

use crate::{CaseContext, CaseError};

/// Deserialize `value` into `T`, reporting a failure under `prefix` + the path inside
/// `value` (the shared case-file rule of [`crate::parse::from_value`]).
pub use crate::parse::from_value as deserialize_at;

/// Remove the array of tables `key` from `doc` (absent: empty) and turn each entry into a
/// `T` by `variant(ctx, "key[i]", tag value, rest of the table)`, where the tag is the
/// string under `tag` (required; must be one of `allowed`).
pub fn take_tagged<T>(
    ctx: &CaseContext,
    doc: &mut toml::Table,
    key: &str,
    tag: &str,
    allowed: &[&str],
    variant: impl Fn(&CaseContext, &str, &str, toml::Value) -> Result<T, CaseError>,
) -> Result<Vec<T>, CaseError> {
    let entries = match doc.remove(key) {
        None => return Ok(Vec::new()),
        Some(toml::Value::Array(a)) => a,
        Some(other) => {
            return Err(ctx.input_error(
                key,
                format!(
                    "invalid type: {}, expected an array of tables",
                    other.type_str()
                ),
            ))
        }
    };
    let mut out = Vec::with_capacity(entries.len());
    for (i, entry) in entries.into_iter().enumerate() {
        let at = format!("{key}[{i}]");
        let mut table = match entry {
            toml::Value::Table(t) => t,
            other => {
                return Err(ctx.input_error(
                    at,
                    format!("invalid type: {}, expected a table", other.type_str()),
                ))
            }
        };
        let expected = allowed
            .iter()
            .map(|a| format!("\"{a}\""))
            .collect::<Vec<_>>()
            .join(", ");
        let name = match table.remove(tag) {
            Some(toml::Value::String(s)) if allowed.contains(&s.as_str()) => s,
            Some(toml::Value::String(s)) => {
                return Err(ctx.input_error(
                    format!("{at}.{tag}"),
                    format!("unknown {tag} \"{s}\", expected one of {expected}"),
                ))
            }
            Some(other) => {
                return Err(ctx.input_error(
                    format!("{at}.{tag}"),
                    format!(
                        "invalid type: {}, expected one of {expected}",
                        other.type_str()
                    ),
                ))
            }
            None => {
                return Err(
                    ctx.input_error(at, format!("missing field `{tag}` (one of {expected})"))
                )
            }
        };
        out.push(variant(ctx, &at, &name, toml::Value::Table(table))?);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Mass {
        mass: f64,
    }

    fn ctx() -> CaseContext {
        CaseContext {
            file: "t.toml".into(),
            out_dir: "out".into(),
        }
    }

    fn masses(text: &str) -> Result<Vec<Mass>, CaseError> {
        let mut doc: toml::Table = text.parse().unwrap();
        take_tagged(&ctx(), &mut doc, "e", "type", &["mass"], |ctx, at, _, v| {
            deserialize_at(ctx, at, v)
        })
    }

    /// Errors inside a tagged entry keep the full dotted key; tag errors name the tag.
    #[test]
    fn tagged_errors_keep_the_key() {
        assert_eq!(
            masses("[[e]]\ntype = 'mass'\nmass = 2\n").unwrap()[0].mass,
            2.0
        );
        let msg = masses("[[e]]\ntype = 'mass'\nmass = 1.0\n[[e]]\ntype = 'mass'\nmass = 'x'\n")
            .unwrap_err()
            .to_string();
        assert!(msg.contains("`e[1].mass`"), "{msg}");
        let msg = masses("[[e]]\ntype = 'beam'\n").unwrap_err().to_string();
        assert!(
            msg.contains("`e[0].type`") && msg.contains("\"mass\""),
            "{msg}"
        );
        let msg = masses("[[e]]\nmass = 1.0\n").unwrap_err().to_string();
        assert!(msg.contains("`e[0]`") && msg.contains("type"), "{msg}");
        let msg = masses("[[e]]\ntype = 'mass'\nmass = 1.0\nmas = 2.0\n")
            .unwrap_err()
            .to_string();
        assert!(msg.contains("`e[0].mas`"), "{msg}");
        let msg = deserialize_at::<Mass>(&ctx(), "", toml::Value::Table(toml::Table::new()))
            .unwrap_err()
            .to_string();
        // a missing field of the document itself is named as its key
        assert!(msg.contains("`mass`") && msg.contains("missing"), "{msg}");
    }
}
