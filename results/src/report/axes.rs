//! The axes of a group of cases: which inputs vary, for plot labels and curve overlays.
//!
//! A case's axis values are its `study.values` in `summary.json` (dotted key → value) when
//! it came from a study, else its geometry and initial speed. An axis *varies* in a group
//! when its cases hold more than one value; an axis whose value follows from the axes
//! kept before it (in key order) is not kept: zipped values (the mass and its rear load
//! fraction) and settings that go with one load (stress on for one mass and radius). The *series axis* of an overlay is the speed when it
//! varies, else the last varying axis; the other varying axes select the plot.

use std::collections::BTreeMap;

use serde_json::Value;

use crate::case::CaseResult;

/// `(dotted key, value text)` of every axis of `c`, in key order.
pub(crate) fn axis_values(c: &CaseResult) -> Vec<(String, String)> {
    if let Some(Value::Object(m)) = c.value("study.values") {
        return m.iter().map(|(k, v)| (k.clone(), value_text(v))).collect();
    }
    let mut out = Vec::new();
    if !c.text("geometry").is_empty() {
        out.push(("geometry".to_string(), c.text("geometry").to_string()));
    }
    if let Some(v) = c.speed_kmph() {
        out.push(("load.speed_kmph".to_string(), short_number(v)));
    }
    out
}

fn short_number(v: f64) -> String {
    let r = (v * 1e9).round() / 1e9;
    format!("{r}")
}

fn value_text(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Number(n) => n.as_f64().map_or_else(|| n.to_string(), short_number),
        other => other.to_string(),
    }
}

/// `speed_kmph = 40`: the last part of the key and the value.
pub(crate) fn label(key: &str, value: &str) -> String {
    let short = key.rsplit('.').next().unwrap_or(key);
    format!("{short} = {value}")
}

/// The varying axes of a group and its series axis.
#[derive(Debug, Default)]
pub(crate) struct Axes {
    /// Varying axes, companions of zipped axes removed, in key order.
    pub varying: Vec<String>,
    /// The overlay's series axis (one of `varying`), if any axis varies.
    pub series: Option<String>,
}

impl Axes {
    pub(crate) fn of(cases: &[&CaseResult]) -> Axes {
        let values: Vec<BTreeMap<String, String>> = cases
            .iter()
            .map(|c| axis_values(c).into_iter().collect())
            .collect();
        let mut keys: Vec<String> = values.iter().flat_map(|m| m.keys().cloned()).collect();
        keys.sort();
        keys.dedup();
        let get = |m: &BTreeMap<String, String>, k: &str| m.get(k).cloned().unwrap_or_default();
        let mut varying: Vec<String> = Vec::new();
        for k in keys {
            let distinct: std::collections::BTreeSet<String> =
                values.iter().map(|m| get(m, &k)).collect();
            if distinct.len() < 2 {
                continue;
            }
            // Whether the values of the axes `a` together give the value of `b` (a
            // function over the group's cases).
            let determines = |a: &[String], b: &str| {
                let mut f: BTreeMap<Vec<String>, String> = BTreeMap::new();
                values.iter().all(|m| {
                    let at: Vec<String> = a.iter().map(|k| get(m, k)).collect();
                    f.entry(at).or_insert_with(|| get(m, b)) == &get(m, b)
                })
            };
            if !determines(&varying, &k) {
                varying.push(k);
            }
        }
        let series = varying
            .iter()
            .find(|k| k.contains("speed"))
            .or(varying.last())
            .cloned();
        Axes { varying, series }
    }

    /// The label of `c` from the varying axes other than `except`
    /// (`material = cast_iron, mass = 191`); empty when none.
    pub(crate) fn label_of(&self, c: &CaseResult, except: Option<&str>) -> String {
        let values: BTreeMap<String, String> = axis_values(c).into_iter().collect();
        self.varying
            .iter()
            .filter(|k| Some(k.as_str()) != except)
            .map(|k| label(k, values.get(k).map_or("–", String::as_str)))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The values alone of [`Axes::label_of`] (`cast_iron · 191`), for short titles.
    pub(crate) fn values_of(&self, c: &CaseResult, except: Option<&str>) -> String {
        let values: BTreeMap<String, String> = axis_values(c).into_iter().collect();
        self.varying
            .iter()
            .filter(|k| Some(k.as_str()) != except)
            .map(|k| values.get(k).map_or("–", String::as_str))
            .collect::<Vec<_>>()
            .join(" · ")
    }

    /// [`Axes::values_of`] without the axes `skip` as well.
    pub(crate) fn values_except(
        &self,
        c: &CaseResult,
        except: Option<&str>,
        skip: &[String],
    ) -> String {
        let values: BTreeMap<String, String> = axis_values(c).into_iter().collect();
        self.varying
            .iter()
            .filter(|k| Some(k.as_str()) != except && !skip.contains(k))
            .map(|k| label(k, values.get(k).map_or("–", String::as_str)))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The values of exactly the axes `keys` (`cast_iron · planar`).
    pub(crate) fn values_only(&self, c: &CaseResult, keys: &[String]) -> String {
        let values: BTreeMap<String, String> = axis_values(c).into_iter().collect();
        keys.iter()
            .map(|k| values.get(k).map_or("–", String::as_str))
            .collect::<Vec<_>>()
            .join(" · ")
    }

    /// `key = value` of exactly the axes `keys`.
    pub(crate) fn labels_only(&self, c: &CaseResult, keys: &[String]) -> String {
        let values: BTreeMap<String, String> = axis_values(c).into_iter().collect();
        keys.iter()
            .map(|k| label(k, values.get(k).map_or("–", String::as_str)))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The value of the series axis of `c`, and its number when it is one (for sorting).
    pub(crate) fn series_value(&self, c: &CaseResult) -> (Option<f64>, String) {
        let Some(k) = &self.series else {
            return (None, String::new());
        };
        let v = axis_values(c)
            .into_iter()
            .find(|(key, _)| key == k)
            .map(|(_, v)| v)
            .unwrap_or_default();
        (v.parse().ok(), v)
    }
}
