//! Line plots (the force traces of the paper's Figs 5–6, sweep curves), optionally with residual
//! panels under the main one: `reference − compared` for chosen pairs of series, each panel on
//! its own scale, so that a method within 10⁻⁶ of the reference is seen as clearly as one within
//! 10⁻². Dashed series are dashed in the legend too.

use super::{padded_range, plot_error};
use crate::PlotError;
use plotters::chart::SeriesAnno;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

/// A pixel position (plotters' backend coordinate).
type BackendCoord = (i32, i32);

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

/// Residual panels: for each index in `compared`, a panel of `series[reference] −
/// series[compared]`, point by point (both series must have the same x values).
#[derive(Debug, Clone, Default)]
pub struct Residuals {
    /// Index of the reference series (e.g. the exact solution).
    pub reference: usize,
    /// Indices of the series compared with it, one panel each.
    pub compared: Vec<usize>,
    /// Short name of the reference for the panel titles, e.g. `"exact"`.
    pub reference_name: String,
}

/// A line plot: title, axis titles, series, optional logarithmic y axis, optional residual
/// panels.
#[derive(Debug, Clone, Default)]
pub struct LinePlot {
    /// Caption.
    pub title: String,
    /// Horizontal axis title.
    pub x_label: String,
    /// Vertical axis title.
    pub y_label: String,
    /// Curves, drawn in order (the last on top).
    pub series: Vec<Series>,
    /// Logarithmic y axis (non-positive values are skipped; not with residuals).
    pub log_y: bool,
    /// Residual panels under the main plot.
    pub residuals: Option<Residuals>,
}

/// Picture width and main panel height [px]; each residual panel adds [`RESIDUAL_PANEL`].
const WIDTH: u32 = 900;
const MAIN_PANEL: u32 = 470;
const RESIDUAL_PANEL: u32 = 190;

/// The legend sample of a stroke: a 24 px line, dashed when the series is (a solid line is one
/// dash as long as the sample).
fn legend_sample(
    stroke: Stroke,
) -> impl Fn(BackendCoord) -> DashedPathElement<std::vec::IntoIter<BackendCoord>, i32> {
    let style = ShapeStyle::from(stroke.color).stroke_width(stroke.width);
    let (dash, gap) = if stroke.dashed { (6, 3) } else { (24, 0) };
    move |(x, y)| DashedPathElement::new(vec![(x, y), (x + 24, y)], dash, gap, style)
}

/// `a − b` where both have a finite value at the same x (x must agree to 1e-12 relative: the
/// series are sampled at the same points, so only round-off may differ).
pub fn residual(a: &[(f64, f64)], b: &[(f64, f64)]) -> Result<Vec<(f64, f64)>, PlotError> {
    if a.len() != b.len() {
        return Err(plot_error(format!(
            "residual of series with {} and {} points",
            a.len(),
            b.len()
        )));
    }
    let mut out = Vec::with_capacity(a.len());
    for (&(xa, ya), &(xb, yb)) in a.iter().zip(b) {
        if (xa - xb).abs() > 1e-12 * xa.abs().max(xb.abs()).max(1.0) {
            return Err(plot_error(format!(
                "residual of series sampled at different x ({xa} and {xb})"
            )));
        }
        if ya.is_finite() && yb.is_finite() {
            out.push((xa, ya - yb));
        }
    }
    Ok(out)
}

impl LinePlot {
    /// Renders the plot as SVG text (900 px wide; 500 px high, plus 190 px per residual panel).
    pub fn to_svg(&self) -> Result<String, PlotError> {
        // (panel title, points, stroke of the compared series)
        type Panel = (String, Vec<(f64, f64)>, Stroke);
        let residuals: Vec<Panel> = match &self.residuals {
            None => Vec::new(),
            Some(r) => {
                let get = |i: usize| {
                    self.series
                        .get(i)
                        .ok_or_else(|| plot_error(format!("no series {i} for a residual")))
                };
                let reference = get(r.reference)?;
                r.compared
                    .iter()
                    .map(|&i| {
                        let s = get(i)?;
                        let points = residual(&reference.points, &s.points)?;
                        Ok((
                            format!("{} − {}", r.reference_name, s.label),
                            points,
                            s.stroke,
                        ))
                    })
                    .collect::<Result<_, PlotError>>()?
            }
        };
        let height = 30 + MAIN_PANEL + RESIDUAL_PANEL * residuals.len() as u32;
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (WIDTH, height)).into_drawing_area();
            root.fill(&WHITE).map_err(plot_error)?;
            let root = root
                .titled(&self.title, ("sans-serif", 17))
                .map_err(plot_error)?;
            let (main, mut rest) = root.split_vertically(MAIN_PANEL);
            self.main_panel(&main)?;
            for (label, points, stroke) in &residuals {
                let (panel, below) = rest.split_vertically(RESIDUAL_PANEL);
                residual_panel(&panel, &self.x_label, label, points, *stroke)?;
                rest = below;
            }
            root.present().map_err(plot_error)?;
        }
        Ok(svg)
    }

    fn main_panel<'a, DB: DrawingBackend + 'a>(
        &self,
        area: &'a DrawingArea<DB, Shift>,
    ) -> Result<(), PlotError> {
        let keep =
            |&(x, y): &(f64, f64)| x.is_finite() && y.is_finite() && (!self.log_y || y > 0.0);
        let points = || {
            self.series
                .iter()
                .flat_map(|s| s.points.iter().copied().filter(keep))
        };
        let (x0, x1) = padded_range(points().map(|p| p.0), 1.0);
        let mut builder = ChartBuilder::on(area);
        builder
            .margin(12)
            .x_label_area_size(40)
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
                .label_style(("sans-serif", 14))
                .axis_desc_style(("sans-serif", 15))
                .y_label_formatter(&|v| format!("{v:.0e}"))
                .draw()
                .map_err(plot_error)?;
            for s in &self.series {
                let pts: Vec<_> = s.points.iter().copied().filter(keep).collect();
                draw_line(&mut chart, pts, s.stroke)?
                    .label(&s.label)
                    .legend(legend_sample(s.stroke));
            }
            legend(&mut chart)
        } else {
            let (y0, y1) = padded_range(points().map(|p| p.1), 1.0);
            // Headroom for the legend in the upper right corner (one line per series).
            let y1 = y1 + (y1 - y0) * 0.07 * self.series.len() as f64;
            let mut chart = builder
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(plot_error)?;
            chart
                .configure_mesh()
                .x_desc(&self.x_label)
                .y_desc(&self.y_label)
                .label_style(("sans-serif", 14))
                .axis_desc_style(("sans-serif", 15))
                .draw()
                .map_err(plot_error)?;
            for s in &self.series {
                let pts: Vec<_> = s.points.iter().copied().filter(keep).collect();
                draw_line(&mut chart, pts, s.stroke)?
                    .label(&s.label)
                    .legend(legend_sample(s.stroke));
            }
            legend(&mut chart)
        }
    }
}

type Chart<'a, DB, Y> =
    ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, Y>>;

fn draw_line<'a, 'b, DB: DrawingBackend + 'a, Y>(
    chart: &'b mut Chart<'a, DB, Y>,
    points: Vec<(f64, f64)>,
    stroke: Stroke,
) -> Result<&'b mut SeriesAnno<'a, DB>, PlotError>
where
    Y: Ranged<ValueType = f64>,
{
    let style = ShapeStyle::from(stroke.color).stroke_width(stroke.width);
    if stroke.dashed {
        chart
            .draw_series(DashedLineSeries::new(points, 8, 5, style))
            .map_err(plot_error)
    } else {
        chart
            .draw_series(LineSeries::new(points, style))
            .map_err(plot_error)
    }
}

fn legend<'a, DB: DrawingBackend + 'a, Y: Ranged<ValueType = f64>>(
    chart: &mut Chart<'a, DB, Y>,
) -> Result<(), PlotError> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .draw()
        .map_err(plot_error)
}

/// One residual panel: the curve, a zero line, and its largest magnitude in the title.
fn residual_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    x_label: &str,
    label: &str,
    points: &[(f64, f64)],
    stroke: Stroke,
) -> Result<(), PlotError> {
    let (x0, x1) = padded_range(points.iter().map(|p| p.0), 1.0);
    let largest = points.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
    // Symmetric about zero, so the sign of the residual reads at a glance.
    let m = if largest > 0.0 { 1.1 * largest } else { 1.0 };
    let mut chart = ChartBuilder::on(area)
        .caption(
            format!("{label}   (largest |·| = {largest:.2e})"),
            ("sans-serif", 14),
        )
        .margin(10)
        .margin_top(4)
        .x_label_area_size(35)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, -m..m)
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 15))
        .y_labels(5)
        .y_label_formatter(&|v| {
            if v.abs() < 1e-6 * m {
                "0".to_string()
            } else {
                format!("{v:.1e}")
            }
        })
        .draw()
        .map_err(plot_error)?;
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(x0, 0.0), (x1, 0.0)],
            BLACK.mix(0.5),
        )))
        .map_err(plot_error)?;
    let solid = Stroke {
        dashed: false,
        width: stroke.width.max(2),
        ..stroke
    };
    draw_line(&mut chart, points.to_vec(), solid)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wave(f: fn(f64) -> f64, dashed: bool) -> Series {
        Series {
            label: if dashed { "linear" } else { "numeric" }.into(),
            points: (0..50).map(|i| (i as f64, f(i as f64 * 0.1))).collect(),
            stroke: Stroke {
                color: RGBColor(150, 150, 150),
                width: 1,
                dashed,
            },
        }
    }

    #[test]
    fn renders_every_series_label_and_residual_panel() {
        let plot = LinePlot {
            title: "t".into(),
            x_label: "x [m]".into(),
            y_label: "n [1]".into(),
            series: vec![wave(f64::sin, true), wave(f64::cos, false)],
            log_y: false,
            residuals: Some(Residuals {
                reference: 1,
                compared: vec![0],
                reference_name: "exact".into(),
            }),
        };
        let svg = plot.to_svg().unwrap();
        assert!(svg.starts_with("<svg"));
        assert!(svg.contains("linear") && svg.contains("numeric"));
        assert!(svg.contains("exact − linear"));
    }

    /// The residual is the point-wise difference; cos − sin at x has the value cos x − sin x.
    #[test]
    fn residual_is_pointwise() {
        let a = wave(f64::cos, false).points;
        let b = wave(f64::sin, false).points;
        let r = residual(&a, &b).unwrap();
        for (x, d) in r {
            let t = x * 0.1;
            assert!((d - (t.cos() - t.sin())).abs() < 1e-15);
        }
        assert!(residual(&a, &b[..3]).is_err());
    }
}

#[cfg(test)]
mod legend_tests {
    use super::*;

    /// The legend sample of a dashed series is drawn as several dashes, a solid one as one line.
    #[test]
    fn dashed_series_are_dashed_in_the_legend() {
        let count = |dashed: bool| {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, (40, 10)).into_drawing_area();
                let sample = legend_sample(Stroke {
                    color: BLACK,
                    width: 1,
                    dashed,
                });
                root.draw(&sample((2, 5))).unwrap();
                root.present().unwrap();
            }
            svg.matches("<polyline").count() + svg.matches("<line").count()
        };
        assert_eq!(count(false), 1);
        assert!(count(true) >= 3, "{} pieces", count(true));
    }
}
