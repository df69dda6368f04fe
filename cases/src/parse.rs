//! Typed parsing of case files: TOML → schema struct, with errors that carry the file,
//! the dotted key path of the offending value and serde's reason.

use crate::{CaseContext, CaseError};
use serde::de::DeserializeOwned;

/// The TOML text of a case as a table, parsed once.
pub fn parse_toml(ctx: &CaseContext, text: &str) -> Result<toml::Table, CaseError> {
    text.parse().map_err(|e: toml::de::Error| CaseError::File {
        file: ctx.file.clone(),
        reason: format!("not valid TOML: {}", e.message()),
    })
}

/// Deserialize a whole case document into `T` (which should use
/// `#[serde(deny_unknown_fields)]`), reporting the dotted path of the failing key.
pub fn parse_case<T: DeserializeOwned>(ctx: &CaseContext, text: &str) -> Result<T, CaseError> {
    from_table(ctx, "", parse_toml(ctx, text)?)
}

/// Deserialize a table found at the dotted key `prefix` ("" for the document) into `T`;
/// errors carry `prefix.<path>`, with the key of a missing field appended.
pub fn from_table<T: DeserializeOwned>(
    ctx: &CaseContext,
    prefix: &str,
    table: toml::Table,
) -> Result<T, CaseError> {
    from_value(ctx, prefix, toml::Value::Table(table))
}

/// [`from_table`] for any TOML value (an array entry, a table already taken out of its
/// document).
pub fn from_value<T: DeserializeOwned>(
    ctx: &CaseContext,
    prefix: &str,
    value: toml::Value,
) -> Result<T, CaseError> {
    serde_path_to_error::deserialize(value).map_err(|e| {
        let path = e.path().to_string();
        let reason = e.into_inner().message().to_string();
        let mut key = match (prefix, path.as_str()) {
            (p, ".") => p.to_string(),
            ("", q) => q.to_string(),
            (p, q) if q.starts_with('[') => format!("{p}{q}"),
            (p, q) => format!("{p}.{q}"),
        };
        // serde names a missing field only in its message: put it in the key
        if let Some(field) = reason
            .strip_prefix("missing field `")
            .and_then(|rest| rest.split('`').next())
        {
            if !key.is_empty() {
                key.push('.');
            }
            key.push_str(field);
        }
        if key.is_empty() {
            key = "(top level)".to_string();
        }
        CaseError::input(&ctx.file, key, reason)
    })
}

/// The field names serde's derive gives a struct (its `deserialize_struct` FIELDS), read
/// by a deserializer that records them and then refuses.
pub fn struct_fields<T: DeserializeOwned>() -> &'static [&'static str] {
    struct Fields<'a>(&'a mut &'static [&'static str]);
    impl<'de> serde::Deserializer<'de> for Fields<'_> {
        type Error = serde::de::value::Error;
        fn deserialize_any<V: serde::de::Visitor<'de>>(
            self,
            _: V,
        ) -> Result<V::Value, Self::Error> {
            Err(serde::de::Error::custom("not a struct"))
        }
        fn deserialize_struct<V: serde::de::Visitor<'de>>(
            self,
            _: &'static str,
            fields: &'static [&'static str],
            _: V,
        ) -> Result<V::Value, Self::Error> {
            *self.0 = fields;
            Err(serde::de::Error::custom("fields recorded"))
        }
        serde::forward_to_deserialize_any! {
            bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes
            byte_buf option unit unit_struct newtype_struct seq tuple tuple_struct map enum
            identifier ignored_any
        }
    }
    let mut fields: &'static [&'static str] = &[];
    let _ = T::deserialize(Fields(&mut fields));
    fields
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
