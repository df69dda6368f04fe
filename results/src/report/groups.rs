//! Tables and plots over groups of thermal cases.
//!
//! A group is the cases of one study (`study.name` in `summary.json`), or without studies
//! the cases of one model, disc material, mass and effective radius (the speeds and, for
//! strips, the planar/axisymmetric geometries of one row block of the source's Tables
//! 6.7/6.8). Per group: the average-rise table (mass, r_e, speed, seed formula ΔT_avg, FE
//! surface average, difference), average rise and peak temperature against speed (one
//! series per geometry; in a study, per combination of its varying axes, split into
//! several plots when more than `MAX_SERIES` FE series would share one), the overlays
//! of the surface-probe histories (one curve per value of the series axis, usually the
//! speed), and for sectors the 2D-vs-3D table (the layout of Table 6.10).
//! Across groups: the average rise against speed per model, geometry and material, one
//! FE and one formula series per load (the source's Fig. 6.16).

use std::collections::BTreeMap;

use output::{Chart, Legend, Series, SeriesStyle};

use super::axes::Axes;
use super::{plot_id, Block, Plot, KELVIN_OFFSET};
use crate::case::CaseResult;
use crate::compare::{short, Comparison};

fn group_key(c: &CaseResult) -> String {
    match c.study() {
        Some(s) => format!("study {s}"),
        None => format!(
            "{} · {} · {} kg · r_e {:.0} mm",
            c.model(),
            c.text("materials.disc.name"),
            c.number("load.mass").unwrap_or(f64::NAN),
            c.number("pad_band.effective_radius").unwrap_or(f64::NAN) * 1e3
        ),
    }
}

/// (mass, r_e mm, speed km/h) of a case, for sorting rows.
fn load_of(c: &CaseResult) -> (f64, f64, f64) {
    (
        c.number("load.mass").unwrap_or(f64::NAN),
        c.number("pad_band.effective_radius").unwrap_or(f64::NAN) * 1e3,
        c.speed_kmph().unwrap_or(f64::NAN),
    )
}

/// `series[label] = (speed, value)` points, sorted by speed.
fn by_label(
    cases: &[&CaseResult],
    label: impl Fn(&CaseResult) -> String,
    value: impl Fn(&CaseResult) -> Option<f64>,
) -> Vec<(String, Vec<(f64, f64)>)> {
    let mut m: BTreeMap<String, Vec<(f64, f64)>> = BTreeMap::new();
    for c in cases {
        if let (Some(v), Some(y)) = (c.speed_kmph(), value(c)) {
            m.entry(label(c)).or_default().push((v, y));
        }
    }
    m.into_iter()
        .map(|(k, mut p)| {
            p.sort_by(|a, b| a.0.total_cmp(&b.0));
            (k, p)
        })
        .collect()
}

/// The group sections and the Fig. 6.16 plots.
pub(crate) fn group_blocks(
    b: &mut Vec<Block>,
    thermal: &[&CaseResult],
    comparison: Option<&Comparison>,
) {
    if thermal.is_empty() {
        return;
    }
    let mut groups: BTreeMap<String, Vec<&CaseResult>> = BTreeMap::new();
    for c in thermal {
        groups.entry(group_key(c)).or_default().push(c);
    }
    b.push(Block::Heading(
        2,
        "groups".into(),
        "Average surface rise and peak temperature by group".into(),
    ));
    b.push(Block::Paragraph(
        "Seed formula: ΔT_avg = K1 m V₁² / (4 ρ c A_p L) (half the kinetic energy spread through the swept ring, K1 = 1.1, L = 6 mm). FE: the time average of the surface rise at r_e over the stop. The source reports these side by side (its Tables 6.7 and 6.8); only one of its values survives (see the reported/ data).".into(),
    ));
    fig_616(b, thermal);
    for (key, mut cases) in groups {
        cases.sort_by(|a, b| {
            load_of(a)
                .partial_cmp(&load_of(b))
                .unwrap_or(std::cmp::Ordering::Equal)
                .then(a.name.cmp(&b.name))
        });
        group_section(b, &key, &cases);
        if let Some(c) = comparison {
            group_comparison(b, &cases, c);
        }
    }
}

fn group_section(b: &mut Vec<Block>, key: &str, cases: &[&CaseResult]) {
    b.push(Block::Heading(3, format!("group-{key}"), key.to_string()));
    let header = [
        "case",
        "geometry",
        "mass (kg)",
        "r_e (mm)",
        "speed (km/h)",
        "ΔT_avg seed formula (K)",
        "FE surface average rise (K)",
        "FE − formula (%)",
        "peak temperature",
    ]
    .map(String::from)
    .to_vec();
    let rows: Vec<Vec<String>> = cases
        .iter()
        .map(|c| {
            let (m, re, v) = load_of(c);
            let seed = c.number("seed_check.delta_t_avg_seed").unwrap_or(f64::NAN);
            let fe = c
                .number("seed_check.fe_surface_avg_rise")
                .unwrap_or(f64::NAN);
            vec![
                c.name.clone(),
                c.text("geometry").to_string(),
                format!("{m}"),
                format!("{re:.0}"),
                format!("{v:.0}"),
                format!("{seed:.2}"),
                format!("{fe:.2}"),
                format!("{:+.1}", 100.0 * (fe - seed) / seed),
                super::kelvin(c.number("max_temperature.value").unwrap_or(f64::NAN)),
            ]
        })
        .collect();
    b.push(Block::Table(header, rows, None));
    let axes = Axes::of(cases);
    for (part, members, skip) in parts(key, cases, &axes) {
        speed_plots(b, key, &part, &members, &axes, &skip);
    }
    overlays(b, key, cases, &axes);
    table_2d_3d(b, cases);
}

/// At most this many FE series on one plot against speed: a larger study is split by its
/// leading varying axes (e.g. one plot per material and geometry).
const MAX_SERIES: usize = 6;

/// The parts of a group for the plots against speed: `(", material = cast_iron", cases,
/// axes fixed in the part)`; the whole group when it is small or not a study with values.
fn parts<'c>(
    key: &str,
    cases: &[&'c CaseResult],
    axes: &Axes,
) -> Vec<(String, Vec<&'c CaseResult>, Vec<String>)> {
    let others: Vec<String> = axes
        .varying
        .iter()
        .filter(|k| !k.contains("speed"))
        .cloned()
        .collect();
    let studied =
        key.starts_with("study ") && cases.iter().all(|c| c.value("study.values").is_some());
    let mut split = 0;
    while studied && split < others.len() {
        let mut count: BTreeMap<(String, String), ()> = BTreeMap::new();
        for c in cases {
            count.insert(
                (
                    axes.values_only(c, &others[..split]),
                    axes.values_only(c, &others[split..]),
                ),
                (),
            );
        }
        let mut per_part: BTreeMap<&String, usize> = BTreeMap::new();
        for (p, _) in count.keys() {
            *per_part.entry(p).or_default() += 1;
        }
        if per_part.values().all(|&n| n <= MAX_SERIES) {
            break;
        }
        split += 1;
    }
    let fixed = others[..split].to_vec();
    let mut out: BTreeMap<String, Vec<&CaseResult>> = BTreeMap::new();
    for c in cases {
        let part = if fixed.is_empty() {
            String::new()
        } else {
            format!(", {}", axes.labels_only(c, &fixed))
        };
        out.entry(part).or_default().push(c);
    }
    out.into_iter()
        .map(|(p, m)| (p, m, fixed.clone()))
        .collect()
}

/// Average rise and peak temperature against speed of `cases` (a group or one part).
fn speed_plots(
    b: &mut Vec<Block>,
    key: &str,
    part: &str,
    cases: &[&CaseResult],
    axes: &Axes,
    skip: &[String],
) {
    let speed_axis = axes.varying.iter().find(|k| k.contains("speed")).cloned();
    let geometry = |c: &CaseResult| {
        let mut l = format!("{} {}", c.model(), c.text("geometry"));
        let by_axes = axes.values_except(c, speed_axis.as_deref(), skip);
        if key.starts_with("study ") && c.value("study.values").is_some() && !by_axes.is_empty() {
            l = by_axes;
        } else if key.starts_with("study ") {
            let (m, re, _) = load_of(c);
            l = format!(
                "{l} {} {m} kg r_e {re:.0} mm",
                c.text("materials.disc.name")
            );
        }
        l
    };
    let mut rise: Vec<Series> = by_label(
        cases,
        |c| format!("FE {}", geometry(c)),
        |c| c.number("seed_check.fe_surface_avg_rise"),
    )
    .into_iter()
    .enumerate()
    .map(|(k, (l, p))| Series::new(l, p, SeriesStyle::LineMarkers).with_colour(k))
    .collect();
    // The formula does not depend on the geometry: one series per load, in the colour of
    // the FE series of the same label.
    let formula = by_label(
        cases,
        |c| {
            if key.starts_with("study ") {
                format!("seed formula {}", geometry(c))
            } else {
                "seed formula".into()
            }
        },
        |c| c.number("seed_check.delta_t_avg_seed"),
    );
    let mut seen = Vec::new();
    for (l, mut p) in formula {
        p.dedup_by(|a, b| a.0 == b.0);
        if !seen.contains(&p) {
            seen.push(p.clone());
            let same = l.strip_prefix("seed formula").unwrap_or(&l).to_string();
            let colour = rise
                .iter()
                .position(|s| s.label.strip_prefix("FE") == Some(same.as_str()))
                .unwrap_or(rise.len());
            rise.push(Series::new(l, p, SeriesStyle::Dashed).with_colour(colour));
        }
    }
    b.push(Block::Plot(Plot {
        id: plot_id(&format!("{key}{part}"), "avg-rise"),
        caption: format!("{key}{part}: average surface temperature rise against the initial speed, FE (solid) and the seed formula (dashed)"),
        chart: Chart {
            title: format!("{}: average surface rise", if part.is_empty() { key } else { part.trim_start_matches(", ") }),
            x_label: "initial speed V₁ (km/h)".into(),
            y_label: "average surface rise (K = °C)".into(),
            secondary: None,
            series: rise,
            legend: Legend::default(),
        },
    }));
    let peak: Vec<Series> = by_label(
        cases,
        |c| geometry(c),
        |c| c.number("max_temperature.value"),
    )
    .into_iter()
    .map(|(l, p)| Series::new(l, p, SeriesStyle::LineMarkers))
    .collect();
    b.push(Block::Plot(Plot {
        id: plot_id(&format!("{key}{part}"), "peak"),
        caption: format!(
            "{key}{part}: peak temperature (over all nodes and steps) against the initial speed"
        ),
        chart: Chart {
            title: format!(
                "{}: peak temperature",
                if part.is_empty() {
                    key
                } else {
                    part.trim_start_matches(", ")
                }
            ),
            x_label: "initial speed V₁ (km/h)".into(),
            y_label: "peak temperature (K)".into(),
            secondary: Some((-KELVIN_OFFSET, "peak temperature (°C)".into())),
            series: peak,
            legend: Legend::default(),
        },
    }));
}

/// The probe column overlaid across a group: `surface` when present, else the first.
fn overlay_column(c: &CaseResult) -> Option<String> {
    let h = c.history.as_ref()?;
    let names: Vec<&String> = h.header.iter().skip(1).collect();
    names
        .iter()
        .find(|n| n.as_str() == "surface")
        .or(names.first())
        .map(|n| n.to_string())
}

/// The surface temperature histories of the group's cases on one plot per combination
/// of the varying axes other than the series axis (one series per value of that axis,
/// e.g. one curve per speed for each material, geometry and load).
fn overlays(b: &mut Vec<Block>, key: &str, cases: &[&CaseResult], axes: &Axes) {
    let Some(series_axis) = axes.series.as_deref() else {
        return;
    };
    let mut plots: BTreeMap<String, Vec<&CaseResult>> = BTreeMap::new();
    for c in cases {
        if overlay_column(c).is_some() {
            plots
                .entry(axes.label_of(c, Some(series_axis)))
                .or_default()
                .push(c);
        }
    }
    for (combo, mut members) in plots {
        if members.len() < 2 {
            continue;
        }
        members.sort_by(|a, b| {
            let (na, ta) = axes.series_value(a);
            let (nb, tb) = axes.series_value(b);
            match (na, nb) {
                (Some(x), Some(y)) => x.total_cmp(&y),
                _ => ta.cmp(&tb),
            }
            .then(a.name.cmp(&b.name))
        });
        let labels: Vec<String> = members
            .iter()
            .map(|c| super::axes::label(series_axis, &axes.series_value(c).1))
            .collect();
        let series: Vec<Series> = members
            .iter()
            .zip(&labels)
            .enumerate()
            .filter_map(|(k, (c, l))| {
                let col = overlay_column(c)?;
                let pts = c.history.as_ref()?.curve(&col)?;
                // Same axis value twice (cases differing in something else): name them.
                let l = if labels.iter().filter(|m| *m == l).count() > 1 {
                    format!("{l} ({})", c.name)
                } else {
                    l.clone()
                };
                Some(Series::new(l, pts, SeriesStyle::Line).with_colour(k))
            })
            .collect();
        let col = overlay_column(members[0]).unwrap_or_default();
        let what = if combo.is_empty() {
            key.to_string()
        } else {
            format!("{key}, {combo}")
        };
        let short = axes.values_of(members[0], Some(series_axis));
        let title = if short.is_empty() {
            format!("{col} temperature: {key}")
        } else {
            format!("{col} temperature: {short}")
        };
        b.push(Block::Plot(Plot {
            id: plot_id(&format!("{key} {combo}"), "overlay"),
            caption: format!("{what}: temperature at the {col} probe against time, one curve per {} (history.csv, every step)", series_axis.rsplit('.').next().unwrap_or(series_axis)),
            chart: Chart {
                title,
                x_label: "time (s)".into(),
                y_label: "temperature (K)".into(),
                secondary: Some((-KELVIN_OFFSET, "temperature (°C)".into())),
                series,
                legend: Legend::default(),
            },
        }));
    }
}

/// Table 6.10 layout: per sector case, the sector and both strips' peak temperature, its
/// time, surface temperature at the stop and average rise, and sector − strip in %.
fn table_2d_3d(b: &mut Vec<Block>, cases: &[&CaseResult]) {
    let sectors: Vec<&&CaseResult> = cases
        .iter()
        .filter(|c| c.value("comparison_2d_3d").is_some_and(|v| !v.is_null()))
        .collect();
    if sectors.is_empty() {
        return;
    }
    let header = [
        "case",
        "model",
        "peak temperature (K)",
        "peak time (s)",
        "surface T at stop (K)",
        "average rise (K)",
        "sector − strip: peak (%)",
        "at stop (%)",
        "average rise (%)",
    ]
    .map(String::from)
    .to_vec();
    let mut rows = Vec::new();
    for c in sectors {
        for (model, label) in [
            ("sector3d", "3D sector"),
            ("strip2d_planar", "2D planar strip"),
            ("strip2d_axisymmetric", "2D axisymmetric strip"),
        ] {
            let n = |k: &str| c.number(&format!("comparison_2d_3d.{model}.{k}"));
            let f = |v: Option<f64>, d: usize| {
                v.map_or_else(|| "–".to_string(), |v| format!("{v:.d$}"))
            };
            rows.push(vec![
                c.name.clone(),
                label.into(),
                f(n("peak_temperature"), 2),
                f(n("peak_time"), 3),
                f(n("surface_temperature_at_stop"), 2),
                f(n("avg_surface_rise"), 2),
                f(n("sector_minus_strip.peak_temperature_pct"), 2),
                f(n("sector_minus_strip.surface_temperature_at_stop_pct"), 2),
                f(n("sector_minus_strip.avg_surface_rise_pct"), 2),
            ]);
        }
    }
    b.push(Block::Paragraph("2D against 3D (the layout of the source's Table 6.10): the sector and the planar and axisymmetric strips of the same section and load.".into()));
    b.push(Block::Table(header, rows, None));
}

/// Fig. 6.16: average rise against speed per model/geometry and material, one FE (solid)
/// and one formula (dashed) series per load.
fn fig_616(b: &mut Vec<Block>, thermal: &[&CaseResult]) {
    let mut by: BTreeMap<String, Vec<&CaseResult>> = BTreeMap::new();
    for c in thermal {
        by.entry(format!(
            "{} {} · {}",
            c.model(),
            c.text("geometry"),
            c.text("materials.disc.name")
        ))
        .or_default()
        .push(c);
    }
    for (key, cases) in by {
        let load = |c: &CaseResult| {
            let (m, re, _) = load_of(c);
            format!("{m} kg, r_e {re:.0} mm")
        };
        let mut series: Vec<Series> = by_label(
            &cases,
            |c| format!("FE {}", load(c)),
            |c| c.number("seed_check.fe_surface_avg_rise"),
        )
        .into_iter()
        .enumerate()
        .map(|(k, (l, p))| Series::new(l, p, SeriesStyle::LineMarkers).with_colour(k))
        .collect();
        series.extend(
            by_label(
                &cases,
                |c| format!("formula {}", load(c)),
                |c| c.number("seed_check.delta_t_avg_seed"),
            )
            .into_iter()
            .enumerate()
            .map(|(k, (l, p))| Series::new(l, p, SeriesStyle::Dashed).with_colour(k)),
        );
        b.push(Block::Plot(Plot {
            id: plot_id(&key, "fig-6-16"),
            caption: format!("{key}: average surface rise against speed per load (the source's Fig. 6.16): FE solid, seed formula dashed"),
            chart: Chart {
                title: format!("average surface rise: {key}"),
                x_label: "initial speed V₁ (km/h)".into(),
                y_label: "average surface rise (K = °C)".into(),
                secondary: None,
                series,
                legend: Legend::default(),
            },
        }));
    }
}

/// The comparison rows of the group's cases (reported, brakefe, difference, within).
fn group_comparison(b: &mut Vec<Block>, cases: &[&CaseResult], c: &Comparison) {
    let rows: Vec<Vec<String>> = c
        .outcomes
        .iter()
        .filter(|o| cases.iter().any(|k| k.name == o.row.case))
        .map(|o| {
            let u = o.row.unit.name;
            vec![
                o.row.case.clone(),
                o.row.quantity.name(),
                o.row.location_text.clone(),
                format!("{} {u}", short(o.reported)),
                format!("{} {u}", short(o.brakefe)),
                format!("{} {u}", short(o.difference)),
                match o.within {
                    Some(true) => "yes".into(),
                    Some(false) => "no".into(),
                    None => "-".into(),
                },
                o.row.source.clone(),
            ]
        })
        .collect();
    if rows.is_empty() {
        return;
    }
    b.push(Block::Paragraph(
        "Reported values of this group's cases:".into(),
    ));
    let header = [
        "case",
        "quantity",
        "location",
        "reported",
        "brakefe",
        "difference",
        "within",
        "source",
    ]
    .map(String::from)
    .to_vec();
    b.push(Block::Table(header, rows, None));
}
