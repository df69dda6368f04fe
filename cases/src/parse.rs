//! Typed parsing of case files: TOML → schema struct, with errors that carry the file,
//! the dotted key path of the offending value and serde's reason.

use crate::{CaseContext, CaseError};
use serde::de::{self, DeserializeOwned, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::Deserialize;
use std::fmt;
use std::marker::PhantomData;

/// The TOML text of a case as a table, parsed once. A syntax error names the file, the
/// line and column of the offending text and the TOML parser's message; a number that is
/// not finite (`nan`, `inf`) anywhere in the document is an error naming its dotted key.
pub fn parse_toml(ctx: &CaseContext, text: &str) -> Result<toml::Table, CaseError> {
    let doc: toml::Table = text.parse().map_err(|e: toml::de::Error| {
        let (line, column) = e
            .span()
            .map_or((1, 1), |span| line_column(text, span.start));
        CaseError::Syntax {
            file: ctx.file.clone(),
            line,
            column,
            reason: e.message().trim_end().to_string(),
        }
    })?;
    for (k, v) in &doc {
        check_finite(ctx, k, v)?;
    }
    Ok(doc)
}

/// 1-based (line, column) of byte `offset` in `text`, the column counted in characters.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[start..].chars().count() + 1)
}

/// Refuse NaN and ±∞ in `value` (at dotted key `key`) and everything inside it.
fn check_finite(ctx: &CaseContext, key: &str, value: &toml::Value) -> Result<(), CaseError> {
    match value {
        toml::Value::Float(x) if !x.is_finite() => Err(ctx.input_error(
            key,
            format!("{x} is not a finite number (NaN and infinities are not allowed)"),
        )),
        toml::Value::Array(a) => a
            .iter()
            .enumerate()
            .try_for_each(|(i, v)| check_finite(ctx, &format!("{key}[{i}]"), v)),
        toml::Value::Table(t) => t
            .iter()
            .try_for_each(|(k, v)| check_finite(ctx, &format!("{key}.{k}"), v)),
        _ => Ok(()),
    }
}

/// Largest number of files one case may write (a time-step or output-interval typo
/// would otherwise fill the disc).
pub const MAX_FILES: usize = 10_000;

/// Longest case name.
pub const MAX_NAME_LEN: usize = 100;

/// Names a batch writes into its output directory itself, refused as case names.
pub const RESERVED_NAMES: [&str; 1] = ["summary.csv"];

/// Check a case `name` (also its output directory name): 1–[`MAX_NAME_LEN`] characters
/// of `[A-Za-z0-9._-]`, not starting with `.` (hidden; `.` and `..` are directories
/// already), and not a name the batch writes itself ([`RESERVED_NAMES`]).
pub fn check_name(ctx: &CaseContext, name: &str) -> Result<(), CaseError> {
    const RULE: &str = "a case name is 1-100 characters of A-Z a-z 0-9 . _ -, \
                        not starting with `.`, and not `summary.csv`";
    let shown: String = name.chars().take(40).collect();
    let bad = |why: String| Err(ctx.input_error("name", format!("{why}; {RULE}")));
    if name.is_empty() {
        return bad("is empty".into());
    }
    let len = name.chars().count();
    if len > MAX_NAME_LEN {
        return bad(format!("`{shown}…` has {len} characters"));
    }
    if let Some(c) = name
        .chars()
        .find(|c| !(c.is_ascii_alphanumeric() || "._-".contains(*c)))
    {
        return bad(format!("`{name}` contains {c:?}"));
    }
    if name.starts_with('.') {
        return bad(format!("`{name}` starts with `.`"));
    }
    if RESERVED_NAMES.contains(&name) {
        return bad(format!("`{name}` is a file the batch writes itself"));
    }
    Ok(())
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

/// A struct read only from a table. serde's derive also accepts a sequence and fills the
/// fields by position, so `disc = [0.04, 0.125, 0.004]` would be taken as a disc and
/// `disc = []` as the defaults; in a case file an array where a table belongs is a
/// mistake. Use on sub-table fields: `#[serde(deserialize_with = "crate::parse::table")]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Table<T>(pub T);

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Table<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<T>(PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for V<T> {
            type Value = Table<T>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a table")
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Table<T>, A::Error> {
                T::deserialize(de::value::MapAccessDeserializer::new(map)).map(Table)
            }
        }
        d.deserialize_map(V(PhantomData))
    }
}

/// `deserialize_with` for a sub-table field: see [`Table`].
pub fn table<'de, D: Deserializer<'de>, T: Deserialize<'de>>(d: D) -> Result<T, D::Error> {
    Table::deserialize(d).map(|t| t.0)
}

/// `deserialize_with` for an array of tables (`[[probe]]`): each entry must be a table.
pub fn tables<'de, D: Deserializer<'de>, T: Deserialize<'de>>(d: D) -> Result<Vec<T>, D::Error> {
    struct V<T>(PhantomData<T>);
    impl<'de, T: Deserialize<'de>> Visitor<'de> for V<T> {
        type Value = Vec<T>;
        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            f.write_str("an array of tables")
        }
        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<T>, A::Error> {
            let mut out = Vec::new();
            while let Some(Table(t)) = seq.next_element::<Table<T>>()? {
                out.push(t);
            }
            Ok(out)
        }
    }
    d.deserialize_seq(V(PhantomData))
}

/// `deserialize_with` for an optional array of tables (use with `#[serde(default)]`).
pub fn option_tables<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Option<Vec<T>>, D::Error> {
    tables(d).map(Some)
}

/// `deserialize_with` for an optional sub-table (use with `#[serde(default)]`).
pub fn option_table<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Option<T>, D::Error> {
    table(d).map(Some)
}

/// A value as given for a message: Rust's shortest form, but in exponent form when that
/// would print hundreds of digits (1e-308 as `1e-308`, not 0.000…0001).
pub fn readable(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e16).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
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
            format!(
                "{}{u} is outside the allowed range [{lo}, {hi}]{u}",
                readable(value)
            ),
        ))
    }
}

/// Check `0 < value <= max`, naming the key and the range otherwise.
pub fn check_pos_max(
    ctx: &CaseContext,
    key: &str,
    value: f64,
    max: f64,
    unit: &str,
) -> Result<(), CaseError> {
    if value.is_finite() && value > 0.0 && value <= max {
        Ok(())
    } else {
        let u = with_unit(unit);
        Err(ctx.input_error(
            key,
            format!(
                "{}{u} is outside the allowed range (0, {max}]{u}",
                readable(value)
            ),
        ))
    }
}

/// Check a count `lo <= n <= hi` (both inclusive), naming the key and the range
/// otherwise; `what` follows the range in the message (e.g. " Gauss points per
/// direction", or "").
pub fn check_count(
    ctx: &CaseContext,
    key: &str,
    n: usize,
    lo: usize,
    hi: usize,
    what: &str,
) -> Result<(), CaseError> {
    if (lo..=hi).contains(&n) {
        Ok(())
    } else {
        Err(ctx.input_error(
            key,
            format!("{n} is outside the allowed range [{lo}, {hi}]{what}"),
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

    /// Extreme values print in exponent form, ordinary ones as written.
    #[test]
    fn readable_values() {
        assert_eq!(readable(1e-308), "1e-308");
        assert_eq!(readable(-2.5e300), "-2.5e300");
        assert_eq!(readable(0.0), "0");
        assert_eq!(readable(191.0), "191");
        assert_eq!(readable(0.0853), "0.0853");
        assert_eq!(readable(1e13), "10000000000000");
        assert_eq!(readable(f64::NAN), "NaN");
    }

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
    fn syntax_errors_give_line_column_and_message() {
        let e = parse_toml(&ctx(), "name = 'a'\n[disc]\nr = 1\nr = 2\n").unwrap_err();
        let msg = e.to_string();
        assert!(msg.starts_with("c.toml:4:1: "), "{msg}");
        assert!(msg.contains("duplicate key"), "{msg}");
        let e = parse_toml(&ctx(), "name = 'é'\nx = = 1\n").unwrap_err();
        assert!(e.to_string().starts_with("c.toml:2:5: "), "{e}");
        assert_eq!(line_column("ab\ncdé\nf", 8), (3, 1));
        assert_eq!(line_column("ab\ncdé", 6), (2, 3));
    }

    #[test]
    fn non_finite_numbers_are_refused_with_their_key() {
        for (text, key) in [
            ("[[probe]]\nname = 'p'\nr = nan\n", "`probe[0].r`"),
            ("[disc]\nouter_radius = inf\n", "`disc.outer_radius`"),
            ("t = [[0.0, 1.0], [1.0, -inf]]\n", "`t[1][1]`"),
        ] {
            let msg = parse_toml(&ctx(), text).unwrap_err().to_string();
            assert!(msg.contains(key) && msg.contains("finite"), "{msg}");
        }
        assert!(parse_toml(&ctx(), "x = 1e300\n").is_ok());
    }

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Strict {
        #[serde(default, deserialize_with = "table")]
        disc: Option2,
        #[serde(default, deserialize_with = "tables")]
        probe: Vec<Disc>,
    }
    #[derive(Debug, Default, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Option2 {
        #[serde(default)]
        inner_radius: f64,
        #[serde(default)]
        outer_radius: f64,
    }

    /// Arrays where a table belongs are refused with the key (serde's derive would take
    /// them positionally); tables still work, errors inside keep their full key.
    #[test]
    fn arrays_are_not_tables() {
        for (text, key) in [
            ("disc = []\n", "`disc`"),
            ("disc = [0.04, 0.125]\n", "`disc`"),
            ("probe = [[0.1]]\n", "`probe[0]`"),
            ("probe = [{ inner_radius = 1.0 }, [2.0]]\n", "`probe[1]`"),
        ] {
            let msg = parse_case::<Strict>(&ctx(), text).unwrap_err().to_string();
            assert!(msg.contains(key) && msg.contains("table"), "{text}: {msg}");
        }
        let ok: Strict = parse_case(
            &ctx(),
            "[disc]\nouter_radius = 2.0\n[[probe]]\ninner_radius = 1.0\n",
        )
        .unwrap();
        assert_eq!((ok.disc.outer_radius, ok.probe.len()), (2.0, 1));
        let msg = parse_case::<Strict>(&ctx(), "[disc]\nouter_radius = 'x'\n")
            .unwrap_err()
            .to_string();
        assert!(msg.contains("`disc.outer_radius`"), "{msg}");
        let msg = parse_case::<Strict>(&ctx(), "[[probe]]\ninner = 1.0\n")
            .unwrap_err()
            .to_string();
        assert!(msg.contains("`probe[0].inner`"), "{msg}");
    }

    #[test]
    fn names_are_checked() {
        let (long, too_long) = ("x".repeat(100), "x".repeat(101));
        for ok in ["a", "strip2d-ci-191kg_r55.v2", long.as_str()] {
            check_name(&ctx(), ok).unwrap();
        }
        for bad in [
            "",
            ".",
            "..",
            ".hidden",
            "a/b",
            "a b",
            "é",
            "summary.csv",
            &too_long,
        ] {
            let msg = check_name(&ctx(), bad).unwrap_err().to_string();
            assert!(
                msg.contains("`name`") && msg.contains("1-100"),
                "{bad}: {msg}"
            );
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
