//! Line charts as SVG text, drawn with `plotters` (SVG backend, no system fonts).
//!
//! A [`Chart`] is a title, two axis labels (with units) and [`Series`] of `(x, y)` points;
//! [`chart_svg`] returns the `<svg>` element as a string, to be written as a file or
//! inlined into an HTML report. An optional secondary y axis shows the same values shifted
//! by a constant (K on the left, °C = K − 273.15 on the right). Every series is named in
//! the legend; the SVG root carries `data-series="N"` (the number of series drawn), which
//! the report checks count.

use plotters::prelude::*;

use crate::OutputError;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SeriesStyle {
    /// Solid line through the points.
    Line,
    /// Dashed line (e.g. a formula or a second model next to the FE result).
    Dashed,
    /// Markers only (reported values, sparse data).
    Markers,
    /// Solid line with a marker at every point.
    LineMarkers,
}

/// One named curve.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// `(x, y)` in axis units; non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
    /// Line/marker style.
    pub style: SeriesStyle,
    /// Index into the palette (default: the series' position), so that related series
    /// (an FE result and its formula) can share a colour.
    pub colour: Option<usize>,
}

impl Series {
    /// A series of the given style.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, style: SeriesStyle) -> Self {
        Series {
            label: label.into(),
            points,
            style,
            colour: None,
        }
    }

    /// The same series drawn in palette colour `k`.
    pub fn with_colour(mut self, k: usize) -> Self {
        self.colour = Some(k);
        self
    }
}

/// Corner of the legend box.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Legend {
    /// Upper left (curves that rise to the right).
    #[default]
    UpperLeft,
    /// Upper right (curves that fall to the right).
    UpperRight,
    /// Lower right.
    LowerRight,
}

/// A chart: title, axis labels with units, series, optional shifted secondary y axis.
#[derive(Clone, Debug, PartialEq)]
pub struct Chart {
    /// Caption above the plot area.
    pub title: String,
    /// x axis label, with unit, e.g. `"time (s)"`.
    pub x_label: String,
    /// y axis label, with unit.
    pub y_label: String,
    /// `(offset, label)`: a right-hand axis showing y + offset (e.g. −273.15, `"°C"`).
    pub secondary: Option<(f64, String)>,
    /// The curves.
    pub series: Vec<Series>,
    /// Where the legend goes; the y range gets headroom for it.
    pub legend: Legend,
}

/// Width and height of every chart in pixels.
pub const CHART_SIZE: (u32, u32) = (720, 420);

/// Tableau-10-like colours, distinguishable in print and for most colour-blind readers.
const COLOURS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// The `[min, max]` of `values`, widened by 5 % (or ±1 around a constant) so that no
/// curve sits on the frame.
fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(1.0) {
        let d = 0.05 * lo.abs().max(1.0);
        return (lo - d, hi + d);
    }
    (lo - 0.05 * span, hi + 0.05 * span)
}

fn draw_err(what: impl std::fmt::Display) -> OutputError {
    OutputError::Invalid {
        path: "<chart>".into(),
        reason: format!("plot drawing failed: {what}"),
    }
}

/// Draw `chart` and return the SVG document (one `<svg>` element).
pub fn chart_svg(chart: &Chart) -> Result<String, OutputError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, CHART_SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let all = || chart.series.iter().flat_map(|s| s.points.iter());
        let (x0, x1) = padded_range(all().map(|p| p.0));
        let (y0, mut y1) = padded_range(all().map(|p| p.1));
        // Headroom above the curves for the legend box (≈ 5 % of the height per entry).
        let entries = chart.series.len() as f64;
        if chart.legend != Legend::LowerRight {
            y1 += (y1 - y0) * (0.055 * entries + 0.03).min(1.2);
        }
        let mut builder = ChartBuilder::on(&root);
        builder
            .caption(&chart.title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(42)
            .y_label_area_size(70)
            .right_y_label_area_size(if chart.secondary.is_some() { 62 } else { 10 });
        let mut ctx = builder
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(draw_err)?
            .set_secondary_coord(x0..x1, y0..y1);
        ctx.configure_mesh()
            .x_desc(chart.x_label.as_str())
            .y_desc(chart.y_label.as_str())
            .label_style(("sans-serif", 13))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(draw_err)?;
        if let Some((offset, label)) = &chart.secondary {
            let offset = *offset;
            ctx.configure_secondary_axes()
                .y_desc(label.as_str())
                .y_label_formatter(&|v| format!("{:.1}", v + offset))
                .label_style(("sans-serif", 13))
                .draw()
                .map_err(draw_err)?;
        }
        for (k, s) in chart.series.iter().enumerate() {
            let colour = COLOURS[s.colour.unwrap_or(k) % COLOURS.len()];
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect();
            let line = colour.stroke_width(2);
            // A line through one point draws nothing: show it as a marker.
            let style = match s.style {
                SeriesStyle::Line | SeriesStyle::Dashed if pts.len() < 2 => {
                    SeriesStyle::LineMarkers
                }
                st => st,
            };
            let anno = match style {
                SeriesStyle::Line => ctx.draw_series(LineSeries::new(pts, line)),
                SeriesStyle::Dashed => ctx.draw_series(DashedLineSeries::new(pts, 8, 5, line)),
                SeriesStyle::Markers => {
                    ctx.draw_series(pts.into_iter().map(|p| Circle::new(p, 4, colour.filled())))
                }
                SeriesStyle::LineMarkers => {
                    ctx.draw_series(LineSeries::new(pts.clone(), line))
                        .map_err(draw_err)?;
                    ctx.draw_series(pts.into_iter().map(|p| Circle::new(p, 3, colour.filled())))
                }
            }
            .map_err(draw_err)?;
            // Legend sample: two segments (a gap between them for a dashed series) and a
            // marker (radius 0 for plain lines).
            let (a, b) = match s.style {
                SeriesStyle::Markers => ((10, 10), (10, 10)),
                SeriesStyle::Dashed => ((0, 7), (13, 20)),
                SeriesStyle::Line | SeriesStyle::LineMarkers => ((0, 10), (10, 20)),
            };
            let radius = match style {
                SeriesStyle::Markers => 4,
                SeriesStyle::LineMarkers => 3,
                _ => 0,
            };
            anno.label(s.label.as_str()).legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(a.0, 0), (a.1, 0)], colour.stroke_width(2))
                    + PathElement::new(vec![(b.0, 0), (b.1, 0)], colour.stroke_width(2))
                    + Circle::new((10, 0), radius, colour.filled())
            });
        }
        if !chart.series.is_empty() {
            ctx.configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(160, 160, 160))
                .label_font(("sans-serif", 13))
                .position(match chart.legend {
                    Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
                    Legend::UpperRight => SeriesLabelPosition::UpperRight,
                    Legend::LowerRight => SeriesLabelPosition::LowerRight,
                })
                .draw()
                .map_err(draw_err)?;
        }
        root.present().map_err(draw_err)?;
    }
    let tag = format!("<svg data-series=\"{}\"", chart.series.len());
    Ok(svg.replacen("<svg", &tag, 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn svg_has_series_and_labels() {
        let chart = Chart {
            title: "T at probes".into(),
            x_label: "time (s)".into(),
            y_label: "temperature (K)".into(),
            secondary: Some((-273.15, "temperature (°C)".into())),
            series: vec![
                Series::new(
                    "surface",
                    vec![(0.0, 300.0), (1.0, 310.0)],
                    SeriesStyle::Line,
                ),
                Series::new(
                    "formula",
                    vec![(0.0, 301.0), (1.0, 305.0)],
                    SeriesStyle::Dashed,
                ),
                Series::new("reported", vec![(0.5, 306.0)], SeriesStyle::Markers),
            ],
            legend: Legend::UpperLeft,
        };
        let svg = chart_svg(&chart).unwrap();
        assert!(svg.starts_with("<svg data-series=\"3\""), "{}", &svg[..80]);
        for label in [
            "surface",
            "formula",
            "reported",
            "time (s)",
            "temperature (°C)",
        ] {
            assert!(svg.contains(label), "{label} missing");
        }
        // A constant series and an empty chart still draw.
        let flat = Chart {
            series: vec![Series::new(
                "c",
                vec![(0.0, 1.0), (1.0, 1.0)],
                SeriesStyle::Line,
            )],
            secondary: None,
            ..chart
        };
        assert!(chart_svg(&flat).unwrap().contains("<polyline"));
    }
}
