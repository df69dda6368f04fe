//! Parameter studies: a base case and axes of values, expanded into validated case
//! documents (README "Study files" documents the format).
//!
//! ```toml
//! study = "sweep"                      # a study file has a top-level `study` key
//! base = "base.toml"                   # or an inline [base] table
//! name = "sweep-{material}-{load.mass}kg"
//! [axes]                               # one factor of the product per key
//! "disc.material" = ["cast_iron", "stainless_steel"]
//! [[zip]]                              # keys whose values go together: one factor
//! "load.mass" = [191.0, 261.0]
//! "load.rear_load_fraction" = [0.6283, 0.7145]
//! [labels]                             # how a value appears in the name
//! "disc.material" = ["ci", "ss"]
//! ```
//!
//! The cases are the full product of the factors: the `[axes]` keys in dotted-key order
//! (a TOML table has no order), then the `[[zip]]` groups in file order; the last factor varies
//! fastest. Each case is the base document with every axis key set to its value (a
//! missing intermediate table is created), named by the template, and checked like a
//! case file ([`crate::validate`]) before any case runs.

use crate::trace::StudyInfo;
use crate::{CaseContext, CaseError};
use std::path::{Path, PathBuf};

/// Most cases one study may generate (a typo in a long axis would otherwise queue
/// millions of runs).
pub const MAX_STUDY_CASES: usize = 10_000;

/// One factor of the product: one axis key, or a zipped group of keys whose values go
/// together (`rows[i][k]` is the value of `keys[k]` in row `i`).
#[derive(Clone, Debug, PartialEq)]
pub struct Factor {
    pub keys: Vec<String>,
    pub rows: Vec<Vec<toml::Value>>,
    /// per key: the names of its values in case names (`[labels]`), if given
    pub labels: Vec<Option<Vec<String>>>,
}

/// A parsed study file.
#[derive(Clone, Debug)]
pub struct Study {
    pub name: String,
    pub file: PathBuf,
    pub base: toml::Table,
    pub factors: Vec<Factor>,
    /// the `name` template (`{key}` placeholders), if given
    pub template: Option<String>,
}

/// One generated case: its name, the axis values that made it and the document.
#[derive(Clone, Debug)]
pub struct StudyCase {
    pub name: String,
    /// (axis key, value), in factor order
    pub values: Vec<(String, toml::Value)>,
    pub doc: toml::Table,
}

impl StudyCase {
    /// The `study` block of this case's `summary.json`.
    pub fn info(&self, study: &Study) -> StudyInfo {
        let values = self
            .values
            .iter()
            .map(|(k, v)| (k.clone(), serde_json::to_value(v).unwrap_or_default()))
            .collect();
        StudyInfo {
            name: study.name.clone(),
            file: study.file.display().to_string(),
            values,
        }
    }

    /// `key = value, …` of the axis values, for messages and `--list`.
    pub fn values_text(&self) -> String {
        let parts: Vec<String> = self
            .values
            .iter()
            .map(|(k, v)| format!("{k} = {}", inline(v)))
            .collect();
        parts.join(", ")
    }
}

/// A TOML value on one line (`"cast_iron"`, `191.0`, `{ enabled = true }`).
pub fn inline(v: &toml::Value) -> String {
    let mut t = toml::Table::new();
    t.insert("v".into(), v.clone());
    let text = toml::to_string(&t).unwrap_or_default();
    match text.trim().strip_prefix("v = ") {
        Some(s) if !s.contains('\n') => s.to_string(),
        _ => format!("{v}"),
    }
}

/// Does this document describe a study (a top-level `study` key)?
pub fn is_study(doc: &toml::Table) -> bool {
    doc.contains_key("study")
}

/// Set the dotted `key` of `doc` to `value`, creating missing intermediate tables. An
/// intermediate that is not a table is an error (its dotted prefix and type).
pub fn set_dotted(doc: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), String> {
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.trim().is_empty()) {
        return Err(format!("`{key}` is not a dotted key (empty part)"));
    }
    let (last, path) = parts.split_last().ok_or("empty key")?;
    let mut table = doc;
    for (i, p) in path.iter().enumerate() {
        let entry = table
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        table = match entry {
            toml::Value::Table(t) => t,
            other => {
                return Err(format!(
                    "`{}` is a {}, not a table",
                    parts[..=i].join("."),
                    other.type_str()
                ))
            }
        };
    }
    table.insert(last.to_string(), value);
    Ok(())
}

/// The dotted keys and list values of an `[axes]`, `[[zip]]` or `[labels]` table:
/// nested tables (`[axes.load] mass = […]`) and quoted dotted keys (`"load.mass"`)
/// both give `load.mass`; every leaf must be a non-empty array.
fn flatten_lists(
    ctx: &CaseContext,
    at: &str,
    prefix: &str,
    table: &toml::Table,
    out: &mut Vec<(String, Vec<toml::Value>)>,
) -> Result<(), CaseError> {
    for (k, v) in table {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(t) => flatten_lists(ctx, at, &key, t, out)?,
            toml::Value::Array(a) if !a.is_empty() => out.push((key, a.clone())),
            toml::Value::Array(_) => {
                return Err(ctx.input_error(format!("{at}.{key}"), "an axis needs values"))
            }
            other => {
                return Err(ctx.input_error(
                    format!("{at}.{key}"),
                    format!(
                        "{} is not a list of values (write `{key} = [{}]`)",
                        other.type_str(),
                        inline(other)
                    ),
                ))
            }
        }
    }
    Ok(())
}

/// Keys the base case sets itself and no axis may set.
const NOT_AXES: [&str; 2] = ["name", "study"];

impl Study {
    /// Parse a study document read from `file` (`ctx.file`). The base is the inline
    /// `[base]` table or the case file `base` names, relative to the study file.
    pub fn parse(ctx: &CaseContext, mut doc: toml::Table) -> Result<Self, CaseError> {
        let name = match doc.remove("study") {
            Some(toml::Value::String(s)) => s,
            Some(v) => {
                return Err(ctx.input_error(
                    "study",
                    format!("{} must be a string (the study name)", v.type_str()),
                ))
            }
            None => return Err(ctx.input_error("study", "missing (the study name)")),
        };
        crate::parse::check_name(ctx, &name).map_err(|e| rekey(e, "study"))?;
        let base = match doc.remove("base") {
            Some(toml::Value::Table(t)) => t,
            Some(toml::Value::String(p)) => read_base(ctx, &p)?,
            Some(v) => {
                return Err(ctx.input_error(
                    "base",
                    format!("{} must be a table or a case file path", v.type_str()),
                ))
            }
            None => return Err(ctx.input_error("base", "missing (the base case)")),
        };
        if !base.contains_key("model") {
            return Err(ctx.input_error("base.model", "missing: the base case names its model"));
        }
        let template = match doc.remove("name") {
            Some(toml::Value::String(s)) => Some(s),
            Some(v) => {
                return Err(ctx.input_error("name", format!("{} must be a string", v.type_str())))
            }
            None => None,
        };
        let factors = parse_factors(ctx, &mut doc)?;
        doc.remove("description");
        if let Some(k) = doc.keys().next() {
            return Err(ctx.input_error(
                k.clone(),
                "unknown study key; expected study, description, base, name, axes, zip, labels",
            ));
        }
        let study = Study {
            name,
            file: ctx.file.clone(),
            base,
            factors,
            template,
        };
        if let Some(t) = &study.template {
            study.check_template(ctx, t)?;
        }
        Ok(study)
    }

    /// Every axis key, in factor order.
    pub fn keys(&self) -> Vec<&str> {
        self.factors
            .iter()
            .flat_map(|f| f.keys.iter().map(String::as_str))
            .collect()
    }

    /// The number of cases: the product of the factors' row counts.
    pub fn len(&self) -> usize {
        self.factors
            .iter()
            .fold(1usize, |n, f| n.saturating_mul(f.rows.len()))
    }

    /// A study always has at least its base case.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The axis key a placeholder names: the key itself, or the one key whose last part
    /// it is (`{material}` for `disc.material`).
    fn placeholder_key(&self, p: &str) -> Result<Option<String>, String> {
        let keys = self.keys();
        if p == "study" {
            return Ok(None);
        }
        if keys.contains(&p) {
            return Ok(Some(p.to_string()));
        }
        let tail: Vec<&&str> = keys
            .iter()
            .filter(|k| k.rsplit('.').next() == Some(p))
            .collect();
        match tail.as_slice() {
            [one] => Ok(Some(one.to_string())),
            [] => Err(format!(
                "`{{{p}}}` names no axis; the axes are {} (or `{{study}}`)",
                keys.join(", ")
            )),
            many => Err(format!(
                "`{{{p}}}` could be {}; write the whole key",
                many.iter()
                    .map(|k| format!("`{{{k}}}`"))
                    .collect::<Vec<_>>()
                    .join(" or ")
            )),
        }
    }

    fn check_template(&self, ctx: &CaseContext, t: &str) -> Result<(), CaseError> {
        for p in placeholders(t).map_err(|e| ctx.input_error("name", e))? {
            self.placeholder_key(&p)
                .map_err(|e| ctx.input_error("name", e))?;
        }
        Ok(())
    }

    /// The name of a case from the template, or `study-<label>-<label>…` without one
    /// (the study name alone for a single case).
    fn case_name(&self, ctx: &CaseContext, picks: &[(usize, usize)]) -> Result<String, CaseError> {
        let label = |key: &str| -> Result<String, CaseError> {
            let (fi, row) = picks
                .iter()
                .copied()
                .find(|(fi, _)| self.factors[*fi].keys.iter().any(|k| k == key))
                .ok_or_else(|| ctx.input_error("name", format!("no axis `{key}`")))?;
            let f = &self.factors[fi];
            let k = f.keys.iter().position(|k| k == key).unwrap_or(0);
            if let Some(l) = &f.labels[k] {
                return Ok(l[row].clone());
            }
            plain(&f.rows[row][k]).ok_or_else(|| {
                ctx.input_error(
                    format!("labels.{key}"),
                    format!(
                        "the values of axis `{key}` are {}s: give them labels to name the cases",
                        f.rows[row][k].type_str()
                    ),
                )
            })
        };
        let Some(t) = &self.template else {
            if self.len() == 1 {
                return Ok(self.name.clone());
            }
            let mut parts = vec![self.name.clone()];
            for (fi, _) in picks {
                for key in &self.factors[*fi].keys {
                    parts.push(label(key)?);
                }
            }
            return Ok(parts.join("-"));
        };
        let mut out = String::new();
        let mut rest = t.as_str();
        while let Some(open) = rest.find('{') {
            out.push_str(&rest[..open]);
            let close = rest[open..].find('}').map_or(rest.len(), |c| open + c);
            let p = &rest[open + 1..close];
            match self
                .placeholder_key(p)
                .map_err(|e| ctx.input_error("name", e))?
            {
                None => out.push_str(&self.name),
                Some(key) => out.push_str(&label(&key)?),
            }
            rest = rest.get(close + 1..).unwrap_or("");
        }
        out.push_str(rest);
        Ok(out)
    }

    /// Every case of the study, named and checked ([`crate::validate`]) — none is run.
    /// An invalid case is an error naming the study file, the case and its axis values,
    /// and the axis when the refused key is one.
    pub fn expand(&self, ctx: &CaseContext) -> Result<Vec<StudyCase>, CaseError> {
        let n = self.len();
        if n > MAX_STUDY_CASES {
            return Err(ctx.input_error(
                "axes",
                format!("the axes make {n} cases; at most {MAX_STUDY_CASES} per study"),
            ));
        }
        let mut cases: Vec<StudyCase> = Vec::with_capacity(n);
        for i in 0..n {
            // odometer: the last factor varies fastest
            let mut rem = i;
            let mut picks = vec![(0, 0); self.factors.len()];
            for (fi, f) in self.factors.iter().enumerate().rev() {
                picks[fi] = (fi, rem % f.rows.len());
                rem /= f.rows.len();
            }
            let case = self.make_case(ctx, &picks)?;
            if let Some(other) = cases.iter().find(|c| c.name == case.name) {
                return Err(ctx.input_error(
                    "name",
                    format!(
                        "the template gives `{}` to two cases ({} and {}); add a placeholder \
                         for the axis that differs",
                        case.name,
                        other.values_text(),
                        case.values_text()
                    ),
                ));
            }
            cases.push(case);
        }
        Ok(cases)
    }

    /// One case: the base with the picked rows set, named, then validated.
    fn make_case(
        &self,
        ctx: &CaseContext,
        picks: &[(usize, usize)],
    ) -> Result<StudyCase, CaseError> {
        let mut doc = self.base.clone();
        let mut values = Vec::new();
        for &(fi, row) in picks {
            let f = &self.factors[fi];
            for (k, key) in f.keys.iter().enumerate() {
                let v = f.rows[row][k].clone();
                set_dotted(&mut doc, key, v.clone())
                    .map_err(|e| ctx.input_error(format!("axes.{key}"), e))?;
                values.push((key.clone(), v));
            }
        }
        let name = self.case_name(ctx, picks)?;
        let mut case = StudyCase {
            name: name.clone(),
            values,
            doc,
        };
        let origin = format!("study case `{name}` ({})", case.values_text());
        crate::parse::check_name(ctx, &name).map_err(|e| CaseError::Derived {
            origin: origin.clone(),
            inner: Box::new(rekey(e, "name (the study's name template)")),
        })?;
        case.doc.insert("name".into(), toml::Value::String(name));
        let keys: Vec<String> = case.values.iter().map(|(k, _)| k.clone()).collect();
        crate::validate(ctx, case.doc.clone()).map_err(|e| blame(e, &keys, "axis", &origin))?;
        Ok(case)
    }
}

/// The `{…}` placeholders of a template; an unclosed `{` is an error.
fn placeholders(t: &str) -> Result<Vec<String>, String> {
    let mut out = Vec::new();
    let mut rest = t;
    while let Some(open) = rest.find('{') {
        let Some(close) = rest[open..].find('}') else {
            return Err(format!("`{t}`: `{{` without `}}`"));
        };
        out.push(rest[open + 1..open + close].trim().to_string());
        rest = &rest[open + close + 1..];
    }
    Ok(out)
}

/// A value as it appears in a name without a label: a string as is, an integral number
/// without `.0`, other numbers and booleans as TOML writes them; tables and arrays have
/// no plain form.
pub fn plain(v: &toml::Value) -> Option<String> {
    match v {
        toml::Value::String(s) => Some(s.clone()),
        toml::Value::Integer(i) => Some(i.to_string()),
        toml::Value::Float(x) if x.fract() == 0.0 && x.abs() < 1e15 => Some(format!("{x:.0}")),
        toml::Value::Float(x) => Some(format!("{x}")),
        toml::Value::Boolean(b) => Some(b.to_string()),
        _ => None,
    }
}

/// The same error under another key (an `Input` error's key replaced).
fn rekey(e: CaseError, key: &str) -> CaseError {
    match e {
        CaseError::Input { file, reason, .. } => CaseError::input(file, key, reason),
        other => other,
    }
}

/// Is the refused dotted key `err` the override key `key`, inside it, or a table on its
/// path?
fn related(err: &str, key: &str) -> bool {
    err == key
        || err.starts_with(&format!("{key}."))
        || err.starts_with(&format!("{key}["))
        || key.starts_with(&format!("{err}."))
}

/// Wrap an error of a derived case (a study case, a `--set` run) with where the case came
/// from; when the refused key is one of the overridden `keys`, say so (`what` = "axis"
/// or "--set").
pub fn blame(e: CaseError, keys: &[String], what: &str, origin: &str) -> CaseError {
    let hit = match &e {
        CaseError::Input { key: k, .. } => keys.iter().find(|o| related(k, o)).cloned(),
        _ => None,
    };
    let origin = match hit {
        Some(k) => format!("{origin}: {what} `{k}`"),
        None => origin.to_string(),
    };
    CaseError::Derived {
        origin,
        inner: Box::new(e),
    }
}

/// Read the base case file named by `base` (relative to the study file).
fn read_base(ctx: &CaseContext, rel: &str) -> Result<toml::Table, CaseError> {
    let dir = ctx.file.parent().unwrap_or(Path::new("."));
    let path = dir.join(rel);
    let text = std::fs::read_to_string(&path).map_err(|e| {
        ctx.input_error(
            "base",
            format!("cannot read the base case {}: {e}", path.display()),
        )
    })?;
    let bctx = CaseContext {
        file: path,
        out_dir: ctx.out_dir.clone(),
    };
    let doc = crate::parse::parse_toml(&bctx, &text)?;
    if is_study(&doc) {
        return Err(ctx.input_error(
            "base",
            format!("{} is a study, not a case", bctx.file.display()),
        ));
    }
    Ok(doc)
}

/// The factors of `[axes]` (one per key) and `[[zip]]` (one per group), with `[labels]`.
fn parse_factors(ctx: &CaseContext, doc: &mut toml::Table) -> Result<Vec<Factor>, CaseError> {
    let table_at = |doc: &mut toml::Table, key: &str| -> Result<toml::Table, CaseError> {
        match doc.remove(key) {
            None => Ok(toml::Table::new()),
            Some(toml::Value::Table(t)) => Ok(t),
            Some(v) => Err(ctx.input_error(key, format!("{} must be a table", v.type_str()))),
        }
    };
    let axes = table_at(doc, "axes")?;
    let labels_t = table_at(doc, "labels")?;
    let zips: Vec<toml::Table> = match doc.remove("zip") {
        None => Vec::new(),
        Some(toml::Value::Array(a)) => a
            .into_iter()
            .enumerate()
            .map(|(i, v)| match v {
                toml::Value::Table(t) => Ok(t),
                v => Err(ctx.input_error(
                    format!("zip[{i}]"),
                    format!("{} must be a table", v.type_str()),
                )),
            })
            .collect::<Result<_, _>>()?,
        Some(v) => {
            return Err(ctx.input_error(
                "zip",
                format!("{} must be an array of tables ([[zip]])", v.type_str()),
            ))
        }
    };
    let mut factors = Vec::new();
    let mut list = Vec::new();
    flatten_lists(ctx, "axes", "", &axes, &mut list)?;
    list.sort_by(|a, b| a.0.cmp(&b.0));
    for (key, values) in list {
        factors.push((
            format!("axes.{key}"),
            vec![key],
            values.into_iter().map(|v| vec![v]).collect(),
        ));
    }
    for (i, z) in zips.iter().enumerate() {
        let at = format!("zip[{i}]");
        let mut list = Vec::new();
        flatten_lists(ctx, &at, "", z, &mut list)?;
        list.sort_by(|a, b| a.0.cmp(&b.0));
        let Some(n) = list.first().map(|(_, v)| v.len()) else {
            return Err(ctx.input_error(at, "a zipped group needs keys"));
        };
        if let Some((k, v)) = list.iter().find(|(_, v)| v.len() != n) {
            return Err(ctx.input_error(
                format!("{at}.{k}"),
                format!("{} values; the group's first key has {n}: zipped keys need as many values each", v.len()),
            ));
        }
        let keys: Vec<String> = list.iter().map(|(k, _)| k.clone()).collect();
        let rows = (0..n)
            .map(|r| list.iter().map(|(_, v)| v[r].clone()).collect())
            .collect();
        factors.push((at, keys, rows));
    }
    let mut labels = Vec::new();
    flatten_lists(ctx, "labels", "", &labels_t, &mut labels)?;
    build_factors(ctx, factors, labels)
}

/// Check the keys (unique, not `name`/`study`) and attach the labels.
fn build_factors(
    ctx: &CaseContext,
    factors: Vec<(String, Vec<String>, Vec<Vec<toml::Value>>)>,
    labels: Vec<(String, Vec<toml::Value>)>,
) -> Result<Vec<Factor>, CaseError> {
    let mut seen: Vec<&str> = Vec::new();
    for (at, keys, _) in &factors {
        for k in keys {
            if NOT_AXES.contains(&k.as_str()) {
                return Err(ctx.input_error(
                    at.clone(),
                    format!(
                        "`{k}` cannot be an axis (the name comes from the study's `name` template)"
                    ),
                ));
            }
            if seen.contains(&k.as_str()) {
                return Err(ctx.input_error(at.clone(), format!("axis `{k}` is given twice")));
            }
            seen.push(k);
        }
    }
    for (k, _) in &labels {
        if !seen.contains(&k.as_str()) {
            return Err(ctx.input_error(format!("labels.{k}"), format!("`{k}` is not an axis")));
        }
    }
    let mut out = Vec::new();
    for (_, keys, rows) in factors {
        let mut ls = Vec::new();
        for k in &keys {
            let l = match labels.iter().find(|(lk, _)| lk == k) {
                None => None,
                Some((_, l)) if l.len() != rows.len() => {
                    return Err(ctx.input_error(
                        format!("labels.{k}"),
                        format!("{} labels for {} values", l.len(), rows.len()),
                    ))
                }
                Some((_, l)) => Some(
                    l.iter()
                        .map(|v| {
                            plain(v)
                                .filter(|_| !matches!(v, toml::Value::Float(_)))
                                .ok_or_else(|| {
                                    ctx.input_error(
                                        format!("labels.{k}"),
                                        "labels are strings or integers",
                                    )
                                })
                        })
                        .collect::<Result<Vec<_>, _>>()?,
                ),
            };
            ls.push(l);
        }
        out.push(Factor {
            keys,
            rows,
            labels: ls,
        });
    }
    Ok(out)
}

/// Read, parse and expand the study file `file` (for `brakefe study` and `check`).
pub fn load(file: &Path) -> Result<(Study, Vec<StudyCase>), CaseError> {
    let text = std::fs::read_to_string(file).map_err(|e| CaseError::File {
        file: file.to_path_buf(),
        reason: format!("cannot read: {e}"),
    })?;
    let ctx = CaseContext {
        file: file.to_path_buf(),
        out_dir: PathBuf::new(),
    };
    let doc = crate::parse::parse_toml(&ctx, &text)?;
    from_doc(&ctx, doc)
}

/// Parse and expand a study document already read from `ctx.file`.
pub fn from_doc(ctx: &CaseContext, doc: toml::Table) -> Result<(Study, Vec<StudyCase>), CaseError> {
    let study = Study::parse(ctx, doc)?;
    let cases = study.expand(ctx)?;
    Ok((study, cases))
}

/// One `--set KEY=VALUE` argument: the dotted key and the TOML value. A value that is
/// not TOML is taken as a string when it is a bare word (letters, digits, `_`, `-`, `.`,
/// starting with a letter), so `--set disc.material=stainless_steel` works; anything else
/// (`--set x=[1,`) is an error naming the argument.
pub fn parse_set(arg: &str) -> Result<(String, toml::Value), String> {
    let Some((key, raw)) = arg.split_once('=') else {
        return Err(format!(
            "`--set {arg}`: expected KEY=VALUE (e.g. load.mass=261)"
        ));
    };
    let (key, raw) = (key.trim(), raw.trim());
    if key.is_empty() || key.split('.').any(|p| p.trim().is_empty()) {
        return Err(format!("`--set {arg}`: `{key}` is not a dotted key"));
    }
    let parsed: Result<toml::Table, _> = format!("v = {raw}").parse();
    if let Ok(mut t) = parsed {
        if let Some(v) = t.remove("v") {
            if t.is_empty() {
                return Ok((key.to_string(), v));
            }
        }
    }
    let bare = raw.starts_with(|c: char| c.is_ascii_alphabetic())
        && raw
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c));
    if bare {
        return Ok((key.to_string(), toml::Value::String(raw.to_string())));
    }
    Err(format!(
        "`--set {arg}`: `{raw}` is not a TOML value (quote strings: {key}='\"text\"')"
    ))
}

#[cfg(test)]
mod tests;
