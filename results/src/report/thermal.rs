//! The report of one thermal case: its numbers with units and its plots — probe
//! temperatures against time (surface, mid-depth, mid-plane at r_e, with reported curves
//! overlaid), temperature through the thickness at several stored times, the radial
//! surface profile at the peak, and the stresses at the probes against time.

use output::{Chart, Legend, Series, SeriesStyle};

use super::{kelvin, plot_id, Block, Plot, KELVIN_OFFSET};
use crate::case::CaseResult;
use crate::compare::Comparison;
use crate::field::{field_near, radial_profile, thickness_profile};
use crate::reported::Reported;
use crate::ResultsError;

/// A chart in K with the °C axis on the right.
fn kelvin_chart(title: String, x_label: &str, series: Vec<Series>) -> Chart {
    Chart {
        title,
        x_label: x_label.into(),
        y_label: "temperature (K)".into(),
        secondary: Some((-KELVIN_OFFSET, "temperature (°C)".into())),
        series,
        legend: Legend::default(),
    }
}

/// Headings, the numbers table and the plots of `case`.
pub(crate) fn case_blocks(
    case: &CaseResult,
    comparison: Option<&Comparison>,
) -> Result<Vec<Block>, ResultsError> {
    let name = &case.name;
    let mut b = vec![Block::Heading(
        3,
        format!("case-{name}"),
        format!("{name} ({}, {})", case.model(), case.text("geometry")),
    )];
    b.push(numbers_table(case));
    b.extend(super::warnings_block(case));
    if let Some(p) = probe_plot(case, comparison) {
        b.push(Block::Plot(p));
    }
    b.extend(field_plots(case).into_iter().map(Block::Plot));
    if let Some(p) = stress_plot(case) {
        b.push(Block::Plot(p));
    }
    Ok(b)
}

fn numbers_table(case: &CaseResult) -> Block {
    let n = |k: &str| case.number(k);
    let mut rows: Vec<Vec<String>> = Vec::new();
    let mut row = |what: &str, value: String| rows.push(vec![what.to_string(), value]);
    row(
        "disc material",
        case.text("materials.disc.name").to_string(),
    );
    if let (Some(m), Some(v), Some(re)) = (
        n("load.mass"),
        case.speed_kmph(),
        n("pad_band.effective_radius"),
    ) {
        row(
            "load",
            format!("{m} kg at {v:.1} km/h, r_e = {:.1} mm", re * 1e3),
        );
    }
    if let Some(ts) = n("load.stop_time") {
        row("stopping time t_s", format!("{ts:.4} s"));
    }
    if let Some(q0) = n("load.q0") {
        row("flux at t = 0, q0", format!("{:.1} kW/m²", q0 / 1e3));
    }
    if let Some(t) = n("max_temperature.value") {
        let loc = match (
            n("max_temperature.location.r"),
            n("max_temperature.location.x").or(n("max_temperature.location.z")),
        ) {
            (Some(r), Some(x)) => format!(", r = {:.1} mm, depth {:.2} mm", r * 1e3, x * 1e3),
            _ => String::new(),
        };
        row(
            "peak temperature",
            format!(
                "{} at {:.3} s{loc}",
                kelvin(t),
                n("max_temperature.time").unwrap_or(f64::NAN)
            ),
        );
    }
    if let Some(probes) = case.value("probes").and_then(|p| p.as_array()) {
        for p in probes {
            let (Some(name), Some(max), Some(fin)) = (
                p.get("name").and_then(|v| v.as_str()),
                p.get("max").and_then(|v| v.as_f64()),
                p.get("final").and_then(|v| v.as_f64()),
            ) else {
                continue;
            };
            row(
                &format!("probe {name}: max / final"),
                format!("{} / {}", kelvin(max), kelvin(fin)),
            );
        }
    }
    if let (Some(seed), Some(fe)) = (
        n("seed_check.delta_t_avg_seed"),
        n("seed_check.fe_surface_avg_rise"),
    ) {
        row(
            "average surface rise: seed formula / FE",
            format!(
                "{seed:.2} K / {fe:.2} K ({:+.1} %)",
                100.0 * (fe - seed) / seed
            ),
        );
    }
    if let Some(h) = n("energy.heat_in") {
        row(
            "heat in (one face; planar strip per m of depth)",
            format!("{h:.1} J"),
        );
    }
    if let Some(s) = n("stress.max_von_mises.value") {
        row(
            "peak von Mises (nodal)",
            format!(
                "{:.2} MPa at {:.3} s",
                s / 1e6,
                n("stress.max_von_mises.time").unwrap_or(f64::NAN)
            ),
        );
    }
    let warnings = case
        .value("warnings")
        .and_then(|w| w.as_array())
        .map_or(0, Vec::len);
    row("warnings", warnings.to_string());
    Block::Table(vec!["quantity".into(), "value".into()], rows, None)
}

fn probe_plot(case: &CaseResult, comparison: Option<&Comparison>) -> Option<Plot> {
    let h = case.history.as_ref()?;
    let mut series: Vec<Series> = h.header[1..]
        .iter()
        .filter_map(|c| Some(Series::new(c.clone(), h.curve(c)?, SeriesStyle::Line)))
        .collect();
    for o in comparison.into_iter().flat_map(|c| &c.outcomes) {
        if o.row.case != case.name {
            continue;
        }
        if let Reported::Curve(curve) = &o.row.reported {
            let pts = curve
                .points
                .iter()
                .map(|&(t, v)| (t, o.row.unit.to_si(v, true)))
                .collect();
            series.push(Series::new(
                format!("reported {} ({})", o.row.location_text, o.row.source),
                pts,
                SeriesStyle::Markers,
            ));
        }
    }
    let re = case.number("pad_band.effective_radius").unwrap_or(f64::NAN) * 1e3;
    Some(Plot {
        id: plot_id(&case.name, "probes"),
        caption: format!("{}: temperature against time at the probes (default: surface, mid-depth and mid-plane at r_e = {re:.1} mm); history.csv, every step", case.name),
        chart: kelvin_chart(format!("{}: probe temperatures", case.name), "time (s)", series),
    })
}

/// Through-thickness profiles at several stored times and the radial surface profile at
/// the stored time nearest the peak (the stress series holds the exact peak time when
/// stress was solved at "peak").
fn field_plots(case: &CaseResult) -> Vec<Plot> {
    let mut out = Vec::new();
    let Ok(entries) = case.series("result") else {
        return out;
    };
    let Some(end) = entries.last().map(|e| e.time) else {
        return out;
    };
    let re = case.number("pad_band.effective_radius").unwrap_or(0.0);
    let peak = case.number("max_temperature.time").unwrap_or(end);
    let mut times: Vec<f64> = [0.25, 0.5, 0.75, 1.0].iter().map(|f| f * end).collect();
    times.push(peak);
    let mut series = Vec::new();
    let mut used = Vec::new();
    for t in times {
        let Ok(Some((tf, f))) = field_near(case, t, "result") else {
            continue;
        };
        if used.contains(&tf) {
            continue;
        }
        used.push(tf);
        let prof: Vec<(f64, f64)> = thickness_profile(case, &f, re)
            .into_iter()
            .map(|(x, v)| (x * 1e3, v))
            .collect();
        series.push((
            tf,
            Series::new(format!("t = {tf:.3} s"), prof, SeriesStyle::LineMarkers),
        ));
    }
    series.sort_by(|a, b| a.0.total_cmp(&b.0));
    if !series.is_empty() {
        out.push(Plot {
            id: plot_id(&case.name, "thickness"),
            caption: format!("{}: temperature through the thickness at r_e = {:.1} mm (depth 0 = friction face, h = mid-plane) at the stored field times nearest ¼, ½, ¾, 1 × end and the peak; node values of result_NNNN.vtu", case.name, re * 1e3),
            chart: kelvin_chart(format!("{}: through the thickness", case.name), "depth below the friction face (mm)", series.into_iter().map(|s| s.1).collect()),
        });
    }
    let stress = case.series("stress").unwrap_or_default();
    let exact = stress.iter().any(|e| e.time == peak);
    let near = if exact {
        field_near(case, peak, "stress")
    } else {
        field_near(case, peak, "result")
    };
    if let Ok(Some((tf, f))) = near {
        let band = 0.5 * case.number("mesh.spec.size").unwrap_or(0.004);
        let prof: Vec<(f64, f64)> = radial_profile(case, &f, band)
            .into_iter()
            .map(|(r, v)| (r * 1e3, v))
            .collect();
        let (ri, ro) = (
            case.number("pad_band.inner_radius").unwrap_or(0.0) * 1e3,
            case.number("pad_band.outer_radius").unwrap_or(0.0) * 1e3,
        );
        out.push(Plot {
            id: plot_id(&case.name, "radial"),
            caption: format!(
                "{}: friction-face temperature along the radius at t = {tf:.3} s ({} the peak at {peak:.3} s); pad band {ri:.1}–{ro:.1} mm{}",
                case.name,
                if exact { "exactly" } else { "the stored field nearest" },
                if case.model() == "sector3d" { "; sector: face nodes within ½ mesh size of the mid-angle ray" } else { "" }
            ),
            chart: kelvin_chart(format!("{}: radial surface profile", case.name), "radius (mm)", vec![Series::new(format!("t = {tf:.3} s"), prof, SeriesStyle::Line)]),
        });
    }
    out
}

fn stress_plot(case: &CaseResult) -> Option<Plot> {
    let h = case.stress_history.as_ref()?;
    let style = if h.rows.len() < 4 {
        SeriesStyle::LineMarkers
    } else {
        SeriesStyle::Line
    };
    let probes: Vec<&str> = h.header[1..]
        .iter()
        .filter_map(|c| c.strip_suffix("_von_mises"))
        .collect();
    let mut series = Vec::new();
    for (k, p) in probes.iter().enumerate() {
        for (suffix, st) in [("_von_mises", style), ("_stress_hoop", SeriesStyle::Dashed)] {
            let c = format!("{p}{suffix}");
            if let Some(curve) = h.curve(&c) {
                let pts = curve.into_iter().map(|(t, v)| (t, v / 1e6)).collect();
                series.push(Series::new(c, pts, st).with_colour(k));
            }
        }
    }
    Some(Plot {
        id: plot_id(&case.name, "stress"),
        caption: format!("{}: von Mises (solid) and, where the model has one, hoop stress (dashed) at the probes against time (stress_history.csv, one point per stress solve)", case.name),
        chart: Chart {
            title: format!("{}: stress at the probes", case.name),
            x_label: "time (s)".into(),
            y_label: "stress (MPa)".into(),
            secondary: None,
            series,
            legend: Legend::default(),
        },
    })
}
