//! Line plots (the force traces of the paper's Figs 5–6, convergence curves).

use crate::error::Error;
use plotters::prelude::*;

/// How one series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stroke {
    /// Line colour.
    pub color: RGBColor,
    /// Line width [px].
    pub width: u32,
    /// Dashed instead of solid.
    pub dashed: bool,
}

/// One curve: its legend label, its points (x, y) and its stroke.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Points in data coordinates; non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
    /// How it is drawn.
    pub stroke: Stroke,
}

/// A line plot: title, axis titles, series, optional logarithmic y axis.
#[derive(Debug, Clone)]
pub struct LinePlot {
    /// Caption.
    pub title: String,
    /// Horizontal axis title.
    pub x_label: String,
    /// Vertical axis title.
    pub y_label: String,
    /// Curves, drawn in order (the last on top).
    pub series: Vec<Series>,
    /// Logarithmic y axis (non-positive values are skipped).
    pub log_y: bool,
}

fn plot_error(e: impl std::fmt::Display) -> Error {
    Error::Failed(format!("plotting failed: {e}"))
}

/// The data range of the finite values, padded by 5 % (and widened when flat).
fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1.0)
    };
    (lo - pad, hi + pad)
}

impl LinePlot {
    /// Renders the plot as SVG text (900 × 500 px).
    pub fn to_svg(&self) -> Result<String, Error> {
        let keep =
            |&(x, y): &(f64, f64)| x.is_finite() && y.is_finite() && (!self.log_y || y > 0.0);
        let points = || {
            self.series
                .iter()
                .flat_map(|s| s.points.iter().copied().filter(keep))
        };
        let (x0, x1) = padded_range(points().map(|p| p.0));
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (900, 500)).into_drawing_area();
            root.fill(&WHITE).map_err(plot_error)?;
            let mut builder = ChartBuilder::on(&root);
            builder
                .caption(&self.title, ("sans-serif", 20))
                .margin(12)
                .x_label_area_size(45)
                .y_label_area_size(70);
            if self.log_y {
                let (lo, hi) = points()
                    .map(|p| p.1)
                    .fold((f64::INFINITY, 0.0_f64), |(lo, hi), y| {
                        (lo.min(y), hi.max(y))
                    });
                let (lo, hi) = if lo.is_finite() {
                    (lo / 2.0, hi * 2.0)
                } else {
                    (1e-3, 1.0)
                };
                let mut chart = builder
                    .build_cartesian_2d(x0..x1, (lo..hi).log_scale())
                    .map_err(plot_error)?;
                chart
                    .configure_mesh()
                    .x_desc(&self.x_label)
                    .y_desc(&self.y_label)
                    .y_label_formatter(&|v| format!("{v:.0e}"))
                    .draw()
                    .map_err(plot_error)?;
                for s in &self.series {
                    let style = ShapeStyle::from(s.stroke.color).stroke_width(s.stroke.width);
                    let pts: Vec<_> = s.points.iter().copied().filter(keep).collect();
                    chart
                        .draw_series(LineSeries::new(pts, style))
                        .map_err(plot_error)?
                        .label(&s.label)
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
                }
                chart
                    .configure_series_labels()
                    .background_style(WHITE.mix(0.8))
                    .border_style(BLACK)
                    .draw()
                    .map_err(plot_error)?;
            } else {
                let (y0, y1) = padded_range(points().map(|p| p.1));
                let mut chart = builder
                    .build_cartesian_2d(x0..x1, y0..y1)
                    .map_err(plot_error)?;
                chart
                    .configure_mesh()
                    .x_desc(&self.x_label)
                    .y_desc(&self.y_label)
                    .draw()
                    .map_err(plot_error)?;
                for s in &self.series {
                    let style = ShapeStyle::from(s.stroke.color).stroke_width(s.stroke.width);
                    let pts: Vec<_> = s.points.iter().copied().filter(keep).collect();
                    let anno = if s.stroke.dashed {
                        chart
                            .draw_series(DashedLineSeries::new(pts, 8, 5, style))
                            .map_err(plot_error)?
                    } else {
                        chart
                            .draw_series(LineSeries::new(pts, style))
                            .map_err(plot_error)?
                    };
                    anno.label(&s.label)
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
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
    fn renders_every_series_label() {
        let plot = LinePlot {
            title: "t".into(),
            x_label: "x [m]".into(),
            y_label: "n [1]".into(),
            series: vec![
                Series {
                    label: "linear".into(),
                    points: (0..50)
                        .map(|i| (i as f64, (i as f64 * 0.1).sin()))
                        .collect(),
                    stroke: Stroke {
                        color: RGBColor(150, 150, 150),
                        width: 1,
                        dashed: true,
                    },
                },
                Series {
                    label: "numeric".into(),
                    points: (0..50)
                        .map(|i| (i as f64, (i as f64 * 0.1).cos()))
                        .collect(),
                    stroke: Stroke {
                        color: BLACK,
                        width: 2,
                        dashed: false,
                    },
                },
            ],
            log_y: false,
        };
        let svg = plot.to_svg().unwrap();
        assert!(svg.starts_with("<svg"));
        assert!(svg.contains("linear") && svg.contains("numeric"));
    }
}
