//! The report of one dynamics case: CG displacement and pitch against time, tyre normal
//! reactions with and without the suspension dynamics (the source's Fig. 6.32), any other
//! history outputs, the statistics of every output and the modal table.
//!
//! Columns: `bounce_pitch` writes `y` (m), `theta` (rad), `<support>_force` and
//! `<support>_force_rigid` (N); the `frame2d` motorcycle writes `UY_CG`, `ROTZ_CG`,
//! `<axle>_tyre_reaction` and `<axle>_tyre_reaction_rigid` (N), besides any named outputs.

use output::{Chart, Legend, Series, SeriesStyle};
use serde_json::Value;

use super::{plot_id, Block, Plot};
use crate::case::CaseResult;
use crate::compare::short;

fn chart(title: String, y_label: &str, series: Vec<Series>) -> Chart {
    Chart {
        title,
        x_label: "time (s)".into(),
        y_label: y_label.into(),
        secondary: None,
        series,
        legend: Legend::default(),
    }
}

/// Headings, tables and plots of `case`.
pub(crate) fn case_blocks(case: &CaseResult) -> Vec<Block> {
    let name = &case.name;
    let mut b = vec![Block::Heading(
        3,
        format!("case-{name}"),
        format!("{name} ({})", case.model()),
    )];
    if !case.text("description").is_empty() {
        b.push(Block::Paragraph(case.text("description").to_string()));
    }
    b.extend(super::warnings_block(case));
    if let Some(h) = &case.history {
        let used = std::cell::RefCell::new(vec![false; h.header.len()]);
        let take = |cols: &[&str], scale: f64| -> Vec<Series> {
            cols.iter()
                .filter_map(|c| {
                    let k = h.index(c)?;
                    used.borrow_mut()[k] = true;
                    Some(Series::new(
                        *c,
                        h.rows.iter().map(|r| (r[0], r[k] * scale)).collect(),
                        SeriesStyle::Line,
                    ))
                })
                .collect()
        };
        let disp = take(&["y", "UY_CG"], 1e3);
        if !disp.is_empty() {
            b.push(plot(
                name,
                "cg-displacement",
                "CG vertical displacement (up +, from the unloaded springs)",
                chart(
                    format!("{name}: CG displacement"),
                    "displacement (mm)",
                    disp,
                ),
            ));
        }
        let pitch = take(&["theta", "ROTZ_CG"], 180.0 / std::f64::consts::PI);
        if !pitch.is_empty() {
            b.push(plot(
                name,
                "pitch",
                "pitch angle of the body",
                chart(format!("{name}: pitch"), "pitch (deg)", pitch),
            ));
        }
        let reactions: Vec<String> = h.header[1..]
            .iter()
            .filter(|c| {
                (c.ends_with("_tyre_reaction") || c.ends_with("_force"))
                    && h.index(&format!("{c}_rigid")).is_some()
            })
            .flat_map(|c| [c.clone(), format!("{c}_rigid")])
            .collect();
        if !reactions.is_empty() {
            let cols: Vec<&str> = reactions.iter().map(String::as_str).collect();
            let mut s = take(&cols, 1.0);
            for x in &mut s {
                if x.label.ends_with("_rigid") {
                    x.style = SeriesStyle::Dashed;
                    x.label = format!("{} (without suspension)", x.label);
                }
            }
            b.push(plot(name, "reactions", "tyre normal reactions with the suspension dynamics (solid) and without (rigid, K⁻¹f(t); dashed), as the source's Fig. 6.32", chart(format!("{name}: tyre reactions"), "force (N)", s)));
        }
        let rest: Vec<String> = (1..h.header.len())
            .filter(|&k| !used.borrow()[k])
            .map(|k| h.header[k].clone())
            .collect();
        for c in rest {
            if h.rows.iter().all(|r| r[h.index(&c).unwrap_or(0)] == 0.0) {
                continue;
            }
            let s = take(&[c.as_str()], 1.0);
            b.push(plot(
                name,
                &c,
                &format!("history output {c} (SI unit of its kind)"),
                chart(format!("{name}: {c}"), &format!("{c} (SI)"), s),
            ));
        }
        b.push(stats_table(case));
    }
    if let Some(t) = modal_table(case) {
        b.push(Block::Paragraph("Modal analysis".into()));
        b.push(t);
    }
    b
}

fn plot(case: &str, what: &str, caption: &str, chart: Chart) -> Block {
    Block::Plot(Plot {
        id: plot_id(case, what),
        caption: format!("{case}: {caption}"),
        chart,
    })
}

/// max (time), min (time), final of every output (`transient.statistics` or
/// `transient.full.statistics`).
fn stats_table(case: &CaseResult) -> Block {
    let stats = case
        .value("transient.statistics")
        .or_else(|| case.value("transient.full.statistics"))
        .and_then(Value::as_object);
    let mut rows = Vec::new();
    for (name, s) in stats.into_iter().flatten() {
        let n = |k: &str| {
            s.get(k)
                .and_then(Value::as_f64)
                .map_or("–".to_string(), short)
        };
        rows.push(vec![
            name.clone(),
            n("max"),
            n("time_of_max"),
            n("min"),
            n("time_of_min"),
            n("final"),
        ]);
    }
    Block::Table(
        ["output (SI)", "max", "at (s)", "min", "at (s)", "final"]
            .map(String::from)
            .to_vec(),
        rows,
        None,
    )
}

fn modal_table(case: &CaseResult) -> Option<Block> {
    let modal = case.value("modal")?;
    let freqs = modal.get("frequencies_hz")?.as_array()?;
    let damped = modal.get("damped_modes").and_then(Value::as_array);
    let mut rows = Vec::new();
    for (k, f) in freqs.iter().enumerate() {
        let d = damped.and_then(|d| d.get(k));
        let g = |key: &str| {
            d.and_then(|d| d.get(key))
                .and_then(Value::as_f64)
                .map_or("–".to_string(), short)
        };
        rows.push(vec![
            format!("{}", k + 1),
            f.as_f64().map_or("–".into(), short),
            g("damping_ratio"),
            g("damped_hz"),
        ]);
    }
    if let (Some(lab), Some(fe)) = (
        case.number("lab_reference.lab_hz"),
        case.number("lab_reference.fe_mode1_hz"),
    ) {
        rows.push(vec![
            "lab formula".into(),
            short(lab),
            "–".into(),
            format!("FE mode 1 − lab: {:+.3} %", 100.0 * (fe - lab) / lab),
        ]);
    }
    Some(Block::Table(
        ["mode", "frequency (Hz)", "damping ratio ζ", "damped (Hz)"]
            .map(String::from)
            .to_vec(),
        rows,
        None,
    ))
}
