//! `brakefe report`: one self-contained HTML file of a results directory (plots as inline
//! SVG, no script, no network) and the same plots as SVG files.
//!
//! Layout: the comparison table (with `--reported`); per group of thermal cases (the
//! `study.name` of `summary.json` when present, else model · material · mass · r_e) the
//! average-rise table (seed formula ΔT_avg against the FE surface average, the layout of
//! the source's Tables 6.7/6.8), average rise and peak temperature against speed, and for
//! sectors the 2D-vs-3D table (Table 6.10 layout), and the overlays of the surface
//! histories across the study's series axis (`axes.rs` finds the varying axes and labels
//! the series by them); the average rise against speed per model and material (the
//! source's Fig. 6.16); per thermal case its numbers, warnings and plots (`thermal.rs`);
//! per dynamics case (`dynamics.rs`).
//!
//! Plots are collected as [`output::Chart`]s first and drawn in parallel.

mod axes;
mod dynamics;
mod groups;
mod thermal;

use std::path::{Path, PathBuf};

use output::html::{escape, slug, Page};
use output::{chart_svg, Chart};
use rayon::prelude::*;

use crate::case::{CaseResult, Family};
use crate::compare::{short, Comparison};
use crate::ResultsError;

/// Absolute zero in °C: T(°C) = T(K) − 273.15.
pub(crate) const KELVIN_OFFSET: f64 = 273.15;

/// A plot waiting to be drawn: id (file name and element id), caption, chart.
pub(crate) struct Plot {
    pub id: String,
    pub caption: String,
    pub chart: Chart,
}

/// Page content in order: markup or a plot.
pub(crate) enum Block {
    Heading(u8, String, String),
    Paragraph(String),
    Table(Vec<String>, Vec<Vec<String>>, Option<Vec<String>>),
    Plot(Plot),
    /// Links `(element id, text)` to sections of the page.
    Nav(Vec<(String, String)>),
}

/// What was written.
#[derive(Clone, Debug, PartialEq)]
pub struct ReportSummary {
    /// The HTML file.
    pub html: PathBuf,
    /// The directory of the SVG files.
    pub plots_dir: PathBuf,
    /// Number of plots (figures in the HTML, files in `plots_dir`).
    pub plots: usize,
    /// Thermal and dynamics cases reported.
    pub cases: (usize, usize),
}

/// The warnings of a case's `summary.json` (stress above the material's strength, tyre
/// lift-off, doubtful results) as a table, rows marked `bad`; `None` when there are none.
pub(crate) fn warnings_block(case: &CaseResult) -> Option<Block> {
    let list = case.value("warnings")?.as_array()?;
    if list.is_empty() {
        return None;
    }
    let rows: Vec<Vec<String>> = list
        .iter()
        .map(|w| {
            let t = |k: &str| {
                w.get(k)
                    .and_then(|v| v.as_str())
                    .unwrap_or_default()
                    .to_string()
            };
            vec![t("kind"), t("message")]
        })
        .collect();
    let classes = vec!["bad".to_string(); rows.len()];
    Some(Block::Table(
        vec!["warning".into(), "message".into()],
        rows,
        Some(classes),
    ))
}

/// `T K (T − 273.15 °C)` with 2 decimals.
pub(crate) fn kelvin(t: f64) -> String {
    format!("{:.2} K ({:.2} °C)", t, t - KELVIN_OFFSET)
}

/// The plots directory next to `html`: `<stem>_plots`.
pub fn plots_dir_for(html: &Path) -> PathBuf {
    let stem = html
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "report".into());
    html.with_file_name(format!("{stem}_plots"))
}

/// Write the report of `cases` (from `results_dir`) to `html` and its plots to
/// [`plots_dir_for`]`(html)`; `comparison` adds the comparison table and overlays the
/// reported curves. The plots directory is staged and swapped in whole, the HTML written
/// atomically, so neither is ever half-written.
pub fn write_report(
    results_dir: &Path,
    cases: &[CaseResult],
    comparison: Option<&Comparison>,
    html: &Path,
) -> Result<ReportSummary, ResultsError> {
    let plots_dir = plots_dir_for(html);
    let plots_name = plots_dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let blocks = build_blocks(results_dir, cases, comparison, &plots_name)?;
    let plots: Vec<&Plot> = blocks
        .iter()
        .filter_map(|b| {
            if let Block::Plot(p) = b {
                Some(p)
            } else {
                None
            }
        })
        .collect();
    let svgs: Vec<String> = plots
        .par_iter()
        .map(|p| chart_svg(&p.chart))
        .collect::<Result<_, _>>()?;

    let staged = output::StagedDir::new(&plots_dir)?;
    plots.par_iter().zip(&svgs).try_for_each(|(p, svg)| {
        output::atomic_write(&staged.path().join(format!("{}.svg", p.id)), svg.as_bytes())
    })?;

    let mut page = Page::new(&format!("brakefe report: {}", results_dir.display()));
    let mut k = 0;
    for b in &blocks {
        match b {
            Block::Heading(l, id, text) => page.heading(*l, id, text),
            Block::Paragraph(t) => page.paragraph(t),
            Block::Table(h, rows, classes) => page.table(h, rows, classes.as_deref()),
            Block::Plot(p) => {
                page.figure(&p.id, &p.caption, &svgs[k], p.chart.series.len());
                k += 1;
            }
            Block::Nav(links) => {
                let items: Vec<String> = links
                    .iter()
                    .map(|(id, t)| format!("<a href=\"#{}\">{}</a>", escape(&slug(id)), escape(t)))
                    .collect();
                page.raw(&format!("<nav>{}</nav>", items.join(" ")));
            }
        }
    }
    staged.commit()?;
    output::atomic_write(html, page.finish().as_bytes())?;
    let thermal = cases
        .iter()
        .filter(|c| c.family() == Family::Thermal)
        .count();
    Ok(ReportSummary {
        html: html.to_path_buf(),
        plots_dir,
        plots: svgs.len(),
        cases: (thermal, cases.len() - thermal),
    })
}

fn build_blocks(
    results_dir: &Path,
    cases: &[CaseResult],
    comparison: Option<&Comparison>,
    plots_name: &str,
) -> Result<Vec<Block>, ResultsError> {
    let mut b = vec![Block::Heading(
        1,
        "top".into(),
        format!("brakefe report: {}", results_dir.display()),
    )];
    let thermal: Vec<&CaseResult> = cases
        .iter()
        .filter(|c| c.family() == Family::Thermal)
        .collect();
    let dynamic: Vec<&CaseResult> = cases
        .iter()
        .filter(|c| c.family() == Family::Dynamics)
        .collect();
    b.push(Block::Paragraph(format!(
        "{} thermal and {} dynamics cases. Temperatures in K with °C alongside (°C = K − 273.15; a rise is the same number in K and °C). Plots are also in the {} folder as SVG files.",
        thermal.len(),
        dynamic.len(),
        plots_name
    )));
    let mut links = Vec::new();
    if comparison.is_some() {
        links.push(("comparison".to_string(), "comparison".to_string()));
    }
    if !thermal.is_empty() {
        links.push(("groups".into(), "groups".into()));
    }
    links.extend(
        cases
            .iter()
            .map(|c| (format!("case-{}", c.name), c.name.clone())),
    );
    b.push(Block::Nav(links));
    if let Some(c) = comparison {
        comparison_blocks(&mut b, c);
    }
    let per_case: Vec<Vec<Block>> = thermal
        .par_iter()
        .map(|c| thermal::case_blocks(c, comparison))
        .collect::<Result<_, _>>()?;
    groups::group_blocks(&mut b, &thermal, comparison);
    if !thermal.is_empty() {
        b.push(Block::Heading(
            2,
            "thermal-cases".into(),
            "Thermal cases".into(),
        ));
    }
    b.extend(per_case.into_iter().flatten());
    if !dynamic.is_empty() {
        b.push(Block::Heading(
            2,
            "dynamics-cases".into(),
            "Dynamics cases".into(),
        ));
    }
    for c in dynamic {
        b.extend(dynamics::case_blocks(c));
    }
    Ok(b)
}

fn comparison_blocks(b: &mut Vec<Block>, c: &Comparison) {
    b.push(Block::Heading(
        2,
        "comparison".into(),
        "Comparison with reported values".into(),
    ));
    b.push(Block::Paragraph(format!(
        "Reported values from {}; difference = brakefe − reported, in the row's unit; {}.",
        c.file.display(),
        if c.all_within() {
            "every row with a tolerance is within it"
        } else {
            "SOME ROWS ARE OUTSIDE THEIR TOLERANCE"
        }
    )));
    let header = [
        "case",
        "quantity",
        "location",
        "time",
        "reported",
        "brakefe",
        "difference",
        "max |d| / rms (curves)",
        "tolerance",
        "within",
        "source",
        "note",
    ]
    .map(String::from)
    .to_vec();
    let mut rows = Vec::new();
    let mut classes = Vec::new();
    for o in &c.outcomes {
        let u = o.row.unit.name;
        rows.push(vec![
            o.row.case.clone(),
            o.row.quantity.name(),
            o.row.location_text.clone(),
            o.row.time_text.clone(),
            format!("{} {u}", short(o.reported)),
            format!("{} {u}", short(o.brakefe)),
            format!("{} {u}", short(o.difference)),
            match (o.max_abs_difference, o.rms_difference) {
                (Some(m), Some(r)) => format!("{} / {} {u}", short(m), short(r)),
                _ => String::new(),
            },
            o.row.tolerance_text.clone(),
            match o.within {
                Some(true) => "yes".into(),
                Some(false) => "no".into(),
                None => "-".into(),
            },
            o.row.source.clone(),
            o.note.clone(),
        ]);
        classes.push(match o.within {
            Some(true) => "ok".into(),
            Some(false) => "bad".into(),
            None => String::new(),
        });
    }
    b.push(Block::Table(header, rows, Some(classes)));
}

/// An id safe for a file name and an HTML id.
pub(crate) fn plot_id(case: &str, what: &str) -> String {
    slug(&format!("{case}--{what}"))
}
