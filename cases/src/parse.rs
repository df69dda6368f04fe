//! Typed parsing of case files: TOML → schema struct, with errors that carry the file,
//! the dotted key path of the offending value and serde's reason.

use crate::{CaseContext, CaseError};
use serde::de::DeserializeOwned;

/// Deserialize a whole case document into `T` (which should use
/// `#[serde(deny_unknown_fields)]`), reporting the dotted path of the failing key.
pub fn parse_case<T: DeserializeOwned>(ctx: &CaseContext, text: &str) -> Result<T, CaseError> {
    let de = toml::Deserializer::parse(text).map_err(|e| CaseError::File {
        file: ctx.file.clone(),
        reason: format!("not valid TOML: {}", e.message()),
    })?;
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let key = if path == "." {
            "(top level)".to_string()
        } else {
            path
        };
        CaseError::input(&ctx.file, key, e.into_inner().message().to_string())
    })
}

/// " unit", or nothing for a dimensionless value.
fn with_unit(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}

/// Check `lo <= value <= hi` (both inclusive), naming the key and the range otherwise.
pub fn check_range(
    ctx: &CaseContext,
    key: &str,
    value: f64,
    lo: f64,
    hi: f64,
    unit: &str,
) -> Result<(), CaseError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        let u = with_unit(unit);
        Err(ctx.input_error(
            key,
            format!("{value}{u} is outside the allowed range [{lo}, {hi}]{u}"),
        ))
    }
}

/// Check `value > 0` and finite.
pub fn check_positive(
    ctx: &CaseContext,
    key: &str,
    value: f64,
    unit: &str,
) -> Result<(), CaseError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        let u = with_unit(unit);
        Err(ctx.input_error(key, format!("{value}{u} must be a finite number > 0{u}")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Doc {
        name: String,
        disc: Disc,
    }
    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Disc {
        inner_radius: f64,
    }

    fn ctx() -> CaseContext {
        CaseContext {
            file: "c.toml".into(),
            out_dir: "out".into(),
        }
    }

    #[test]
    fn errors_name_the_key() {
        let e = parse_case::<Doc>(&ctx(), "name = 'a'\n[disc]\ninner_radius = 'x'\n").unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("c.toml") && msg.contains("disc.inner_radius"),
            "{msg}"
        );
        let e = parse_case::<Doc>(
            &ctx(),
            "name = 'a'\n[disc]\ninner_radius = 1.0\nouter = 2\n",
        )
        .unwrap_err();
        assert!(e.to_string().contains("outer"), "{e}");
        let e = parse_case::<Doc>(&ctx(), "name = 'a'\n").unwrap_err();
        assert!(e.to_string().contains("disc"), "{e}");
    }
}
