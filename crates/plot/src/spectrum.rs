//! The road's band spectrum over the passes (the `spectrum.svg` of a multipass run): pass
//! number across, band centre wavelength up (logarithmic), colour = log10 of the band PSD,
//! with the dominant and the linear theory's most unstable wavelength drawn over it.

use super::plot_error;
use crate::PlotError;
use plotters::prelude::*;

/// The band PSD per pass and what is drawn over it.
#[derive(Debug, Clone)]
pub struct SpectrumPlot<'a> {
    /// Caption.
    pub title: &'a str,
    /// Band centre wavelengths [m] (ascending spatial frequency, so descending wavelength).
    pub wavelengths: &'a [f64],
    /// `psd[k][b]`: band b's PSD [m³] after pass k (`None`: an empty band).
    pub psd: &'a [Vec<Option<f64>>],
    /// The dominant wavelength [m] per pass.
    pub dominant: &'a [f64],
    /// The linear theory's most unstable wavelength [m], where one exists.
    pub most_unstable: Option<f64>,
}

impl SpectrumPlot<'_> {
    /// Renders the map as SVG text (900 × 520 px). At most 400 pass columns are drawn (every
    /// ⌈passes/400⌉-th pass; the CSV holds every pass).
    pub fn to_svg(&self) -> Result<String, PlotError> {
        let passes = self.psd.len();
        let stride = passes.div_ceil(400).max(1);
        let logs = || {
            self.psd
                .iter()
                .flatten()
                .flatten()
                .filter(|v| **v > 0.0 && v.is_finite())
                .map(|v| v.log10())
        };
        let lo = logs().fold(f64::INFINITY, f64::min);
        let hi = logs().fold(f64::NEG_INFINITY, f64::max);
        let (lo, hi) = if lo.is_finite() {
            (lo, hi.max(lo + 1e-9))
        } else {
            (0.0, 1.0)
        };
        // Band edges in wavelength: the geometric means of neighbouring centres.
        let w = self.wavelengths;
        let edge = |b: usize, upper: bool| -> f64 {
            let ratio = if w.len() > 1 { w[0] / w[1] } else { 2.0 };
            if upper {
                w[b] * ratio.sqrt()
            } else {
                w[b] / ratio.sqrt()
            }
        };
        let (wmin, wmax) = if w.is_empty() {
            (0.1, 1.0)
        } else {
            (edge(w.len() - 1, false), edge(0, true))
        };
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (900, 520)).into_drawing_area();
            root.fill(&WHITE).map_err(plot_error)?;
            let (main, bar) = root.split_horizontally(800);
            let mut chart = ChartBuilder::on(&main)
                .caption(self.title, ("sans-serif", 18))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d(0.0..passes.max(1) as f64, (wmin..wmax).log_scale())
                .map_err(plot_error)?;
            chart
                .configure_mesh()
                .x_desc("pass")
                .y_desc("band centre wavelength [m]")
                .draw()
                .map_err(plot_error)?;
            let colour = |v: f64| ViridisRGB.get_color_normalized(v, lo, hi);
            let mut cells = Vec::new();
            for k in (0..passes).step_by(stride) {
                for (b, psd) in self.psd[k].iter().enumerate().take(w.len()) {
                    if let Some(v) = psd.filter(|v| *v > 0.0 && v.is_finite()) {
                        cells.push(Rectangle::new(
                            [
                                (k as f64, edge(b, false)),
                                ((k + stride) as f64, edge(b, true)),
                            ],
                            colour(v.log10()).filled(),
                        ));
                    }
                }
            }
            chart.draw_series(cells).map_err(plot_error)?;
            let dominant: Vec<(f64, f64)> = self
                .dominant
                .iter()
                .enumerate()
                .step_by(stride)
                .map(|(k, &d)| (k as f64 + 0.5, d))
                .collect();
            chart
                .draw_series(LineSeries::new(dominant, WHITE.stroke_width(2)))
                .map_err(plot_error)?
                .label("dominant wavelength")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], WHITE));
            if let Some(l) = self.most_unstable.filter(|l| *l >= wmin && *l <= wmax) {
                let style = RED.stroke_width(2);
                chart
                    .draw_series(DashedLineSeries::new(
                        vec![(0.0, l), (passes as f64, l)],
                        8,
                        5,
                        style,
                    ))
                    .map_err(plot_error)?
                    .label("most unstable (linear theory)")
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(plot_error)?;
            // Colour bar: log10 PSD.
            let mut scale = ChartBuilder::on(&bar)
                .margin_top(40)
                .margin_bottom(52)
                .y_label_area_size(50)
                .build_cartesian_2d(0.0..1.0, lo..hi)
                .map_err(plot_error)?;
            scale
                .configure_mesh()
                .disable_x_mesh()
                .disable_x_axis()
                .y_desc("log10 PSD [m³]")
                .draw()
                .map_err(plot_error)?;
            let steps = 64;
            scale
                .draw_series((0..steps).map(|i| {
                    let a = lo + (hi - lo) * i as f64 / steps as f64;
                    let b = lo + (hi - lo) * (i + 1) as f64 / steps as f64;
                    Rectangle::new([(0.0, a), (1.0, b)], colour(0.5 * (a + b)).filled())
                }))
                .map_err(plot_error)?;
            root.present().map_err(plot_error)?;
        }
        Ok(svg)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_the_cells_and_the_unstable_line() {
        let wavelengths = [4.0, 2.0, 1.0];
        let psd = vec![vec![Some(1e-6), None, Some(1e-8)]; 5];
        let plot = SpectrumPlot {
            title: "t",
            wavelengths: &wavelengths,
            psd: &psd,
            dominant: &[4.0; 5],
            most_unstable: Some(2.0),
        };
        let svg = plot.to_svg().unwrap();
        assert!(svg.starts_with("<svg"));
        assert!(svg.contains("most unstable"));
        assert!(svg.contains("dominant wavelength"));
    }
}
