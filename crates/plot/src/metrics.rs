//! Stacked panels of per-pass quantities over the pass number (the `metrics.svg` of a
//! multipass run): one panel per quantity, a shared horizontal axis. A curve is a line (a
//! quantity that changes smoothly from pass to pass, e.g. the road's IRI) or unconnected
//! markers (a quantity of each vehicle's own lap in mixed traffic, one colour per class, so
//! alternating classes do not fill the panel with vertical strokes).

use super::{padded_range, plot_error};
use crate::PlotError;
use plotters::prelude::*;

/// How a curve is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// A line through the passes.
    Line,
    /// A filled dot per pass.
    Dot,
    /// A hollow circle per pass.
    Ring,
}

/// One curve: legend label, values per pass (index = pass number; non-finite values are
/// skipped, so a class's curve holds NaN at the other classes' passes), colour and marker.
#[derive(Debug, Clone)]
pub struct Curve {
    /// Legend label.
    pub label: String,
    /// Values per pass.
    pub values: Vec<f64>,
    /// Colour: an index into the palette ([`colour`]).
    pub colour: usize,
    /// Line or markers.
    pub marker: Marker,
}

impl Curve {
    /// A line of palette colour `colour`.
    pub fn line(label: impl Into<String>, values: Vec<f64>, colour: usize) -> Self {
        Self {
            label: label.into(),
            values,
            colour,
            marker: Marker::Line,
        }
    }
}

/// One panel: its axis title and its curves.
#[derive(Debug, Clone)]
pub struct Panel {
    /// Vertical axis title, with the unit.
    pub label: String,
    /// Curves of the panel.
    pub curves: Vec<Curve>,
}

/// Stacked panels over the pass number.
#[derive(Debug, Clone)]
pub struct MetricsPlot {
    /// Caption.
    pub title: String,
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
}

const COLOURS: [RGBColor; 8] = [
    BLACK,
    RGBColor(200, 40, 40),
    RGBColor(40, 90, 200),
    RGBColor(30, 150, 60),
    RGBColor(230, 130, 0),
    RGBColor(140, 70, 170),
    RGBColor(0, 160, 170),
    RGBColor(150, 100, 60),
];

/// Palette colour `i` (black, red, blue, green, orange, purple, teal, brown, then again).
pub fn colour(i: usize) -> RGBColor {
    COLOURS[i % COLOURS.len()]
}

/// Most markers a curve draws: passes beyond it are drawn every n-th (the CSV holds them all).
const MARKERS_MAX: usize = 500;

/// A vertical tick label: plain decimals between 10⁻³ and 10⁵ (four significant digits, no
/// trailing zeros), scientific notation outside.
fn tick_label(v: f64) -> String {
    let magnitude = v.abs();
    if v == 0.0 {
        "0".into()
    } else if (1e-3..1e5).contains(&magnitude) {
        let decimals = (3 - magnitude.log10().floor() as i32).max(0) as usize;
        let text = format!("{v:.decimals$}");
        if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            text
        }
    } else {
        format!("{v:.2e}")
    }
}

/// Every n-th finite value of a marker curve, so that it draws at most [`MARKERS_MAX`].
fn marker_stride(values: &[f64]) -> usize {
    values
        .iter()
        .filter(|v| v.is_finite())
        .count()
        .div_ceil(MARKERS_MAX)
        .max(1)
}

/// The styles of a curve's legend sample: its line's and its marker's (the unused one
/// transparent).
fn legend_styles(marker: Marker, colour: RGBColor) -> (ShapeStyle, ShapeStyle) {
    let none = ShapeStyle::from(TRANSPARENT);
    match marker {
        Marker::Line => (colour.stroke_width(2), none),
        Marker::Dot => (none, colour.filled()),
        Marker::Ring => (none, colour.stroke_width(1)),
    }
}

impl MetricsPlot {
    /// Renders the panels as SVG text (900 px wide, 220 px a panel). Passes beyond 2000 are
    /// drawn every ⌈passes/2000⌉-th (the file stays small; the CSV holds every pass).
    pub fn to_svg(&self) -> Result<String, PlotError> {
        let passes = self
            .panels
            .iter()
            .flat_map(|p| p.curves.iter().map(|c| c.values.len()))
            .max()
            .unwrap_or(0);
        let stride = passes.div_ceil(2000).max(1);
        let height = 60 + 220 * self.panels.len().max(1) as u32;
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (900, height)).into_drawing_area();
            root.fill(&WHITE).map_err(plot_error)?;
            let root = root
                .titled(&self.title, ("sans-serif", 20))
                .map_err(plot_error)?;
            let areas = root.split_evenly((self.panels.len().max(1), 1));
            // Pass numbers are whole: an integer axis gets integer ticks.
            let x1 = (passes.max(2) - 1) as i64;
            for (panel, area) in self.panels.iter().zip(&areas) {
                let (y0, y1) = padded_range(
                    panel.curves.iter().flat_map(|c| c.values.iter().copied()),
                    1e-12,
                );
                // The right margin leaves room for the last tick's label (centred on the end).
                let mut chart = ChartBuilder::on(area)
                    .margin(8)
                    .margin_right(40)
                    .x_label_area_size(35)
                    .y_label_area_size(80)
                    .build_cartesian_2d(0..x1, y0..y1)
                    .map_err(plot_error)?;
                chart
                    .configure_mesh()
                    .x_desc("pass")
                    .y_desc(&panel.label)
                    .x_labels(8)
                    .x_label_formatter(&|k| k.to_string())
                    .y_label_formatter(&|v| tick_label(*v))
                    .draw()
                    .map_err(plot_error)?;
                for curve in &panel.curves {
                    let colour = colour(curve.colour);
                    let style = ShapeStyle::from(colour).stroke_width(2);
                    let all = curve.values.iter().enumerate();
                    // A line samples the passes (every stride-th); markers sample a class's own.
                    let points: Vec<(i64, f64)> = match curve.marker {
                        Marker::Line => all
                            .step_by(stride)
                            .filter(|(_, v)| v.is_finite())
                            .map(|(k, &v)| (k as i64, v))
                            .collect(),
                        Marker::Dot | Marker::Ring => all
                            .filter(|(_, v)| v.is_finite())
                            .step_by(marker_stride(&curve.values))
                            .map(|(k, &v)| (k as i64, v))
                            .collect(),
                    };
                    let marker = curve.marker;
                    let drawn = match marker {
                        Marker::Line => chart.draw_series(LineSeries::new(points, style)),
                        Marker::Dot => chart.draw_series(
                            points
                                .into_iter()
                                .map(|p| Circle::new(p, 2, colour.filled())),
                        ),
                        Marker::Ring => chart.draw_series(
                            points
                                .into_iter()
                                .map(|p| Circle::new(p, 3, colour.stroke_width(1))),
                        ),
                    }
                    .map_err(plot_error)?;
                    let (line, dot) = legend_styles(marker, colour);
                    drawn.label(&curve.label).legend(move |(x, y)| {
                        EmptyElement::at((x, y))
                            + PathElement::new(vec![(0, 0), (20, 0)], line)
                            + Circle::new((10, 0), 3, dot)
                    });
                }
                chart
                    .configure_series_labels()
                    .background_style(WHITE.mix(0.8))
                    .border_style(BLACK)
                    .draw()
                    .map_err(plot_error)?;
            }
            root.present().map_err(plot_error)?;
        }
        Ok(svg)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_short_decimals_where_they_can_be() {
        assert_eq!(tick_label(0.0), "0");
        assert_eq!(tick_label(3500.0), "3500");
        assert_eq!(tick_label(0.25), "0.25");
        assert_eq!(tick_label(12.5), "12.5");
        assert_eq!(tick_label(-0.004), "-0.004");
        assert_eq!(tick_label(2.5e-6), "2.50e-6");
    }

    #[test]
    fn draws_every_panel_and_legend() {
        let plot = MetricsPlot {
            title: "t".into(),
            panels: vec![
                Panel {
                    label: "IRI [m/km]".into(),
                    curves: vec![Curve::line("iri", (0..30).map(f64::from).collect(), 0)],
                },
                Panel {
                    label: "force [N]".into(),
                    curves: vec![
                        Curve::line("min", vec![1.0; 30], 0),
                        Curve::line("max", vec![f64::NAN; 30], 1),
                    ],
                },
            ],
        };
        let svg = plot.to_svg().unwrap();
        assert!(svg.starts_with("<svg"));
        // 30 passes: whole pass numbers on the axis, never a fraction or an exponent
        let texts: Vec<&str> = svg
            .split("<text")
            .skip(1)
            .map(|t| t[t.find('>').unwrap() + 1..t.find("</text>").unwrap()].trim())
            .collect();
        assert!(texts.contains(&"25"), "{texts:?}");
        assert!(
            !texts.contains(&"2.5") && !texts.iter().any(|t| t.ends_with("e1")),
            "{texts:?}"
        );
        for label in ["IRI [m/km]", "force [N]", "iri", "min", "max"] {
            assert!(svg.contains(label), "{label}");
        }
    }
}
