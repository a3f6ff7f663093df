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

/// Decades of PSD the colour scale spans below its largest value.
pub const DECADES: f64 = 8.0;

/// The colour of a band without an FFT bin (nothing to measure there).
const EMPTY: RGBColor = RGBColor(215, 215, 215);

impl SpectrumPlot<'_> {
    /// Renders the map as SVG text (960 × 520 px). At most 400 pass columns are drawn (every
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
        // The colour range spans the data's meaningful decades: at most DECADES below the
        // largest band PSD (round-off of an empty harmonic would otherwise stretch it to 1e-35);
        // anything below is drawn in the lowest colour.
        let (lo, hi) = if lo.is_finite() {
            (lo.max(hi - DECADES), hi.max(lo + 1e-9))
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
            let root = SVGBackend::with_string(&mut svg, (960, 520)).into_drawing_area();
            root.fill(&WHITE).map_err(plot_error)?;
            let (main, bar) = root.split_horizontally(820);
            // Pass numbers are whole: an integer axis gets integer ticks; the right margin
            // leaves room for the last tick's label.
            let mut chart = ChartBuilder::on(&main)
                .caption(self.title, ("sans-serif", 18))
                .margin(12)
                .margin_right(30)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d(0..passes.max(1) as i64, (wmin..wmax).log_scale())
                .map_err(plot_error)?;
            chart
                .configure_mesh()
                .x_desc("pass")
                .y_desc("band centre wavelength [m]")
                .x_labels(8)
                .x_label_formatter(&|k| k.to_string())
                .draw()
                .map_err(plot_error)?;
            let colour = |v: f64| ViridisRGB.get_color_normalized(v.clamp(lo, hi), lo, hi);
            let mut cells = Vec::new();
            let mut empty = false;
            for k in (0..passes).step_by(stride) {
                for (b, psd) in self.psd[k].iter().enumerate().take(w.len()) {
                    let fill = match psd.filter(|v| v.is_finite()) {
                        Some(v) if v > 0.0 => colour(v.log10()),
                        Some(_) => colour(lo),
                        None => {
                            empty = true;
                            EMPTY
                        }
                    };
                    cells.push(Rectangle::new(
                        [
                            (k as i64, edge(b, false)),
                            ((k + stride) as i64, edge(b, true)),
                        ],
                        fill.filled(),
                    ));
                }
            }
            chart.draw_series(cells).map_err(plot_error)?;
            if empty {
                // An empty band (no FFT bin: the ring is too short or too coarse for it) is
                // grey, and the legend says so: it is not missing data.
                chart
                    .draw_series(std::iter::empty::<Rectangle<(i64, f64)>>())
                    .map_err(plot_error)?
                    .label("empty band (no ring mode in it)")
                    .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], EMPTY.filled()));
            }
            let dominant: Vec<(i64, f64)> = self
                .dominant
                .iter()
                .enumerate()
                .step_by(stride)
                .map(|(k, &d)| (k as i64, d))
                .collect();
            // White on a black outline: visible on every colour of the scale.
            chart
                .draw_series(LineSeries::new(dominant.clone(), BLACK.stroke_width(5)))
                .map_err(plot_error)?;
            chart
                .draw_series(LineSeries::new(dominant, WHITE.stroke_width(2)))
                .map_err(plot_error)?
                .label("dominant wavelength")
                .legend(|(x, y)| Rectangle::new([(x, y - 2), (x + 20, y + 2)], BLACK.filled()));
            if let Some(l) = self.most_unstable.filter(|l| *l >= wmin && *l <= wmax) {
                let style = RED.stroke_width(2);
                chart
                    .draw_series(DashedLineSeries::new(
                        vec![(0, l), (passes as i64, l)],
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
                .margin_right(50)
                .y_label_area_size(60)
                .build_cartesian_2d(0.0..1.0, lo..hi)
                .map_err(plot_error)?;
            scale
                .configure_mesh()
                .disable_x_mesh()
                .disable_x_axis()
                .y_desc("log10 PSD [m³]")
                .y_label_style(("sans-serif", 14))
                .axis_desc_style(("sans-serif", 14))
                .y_label_formatter(&|v| format!("{v:.1}"))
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
        // the empty middle band is drawn grey and named in the legend
        assert!(svg.contains("empty band"));
        assert!(svg.contains("#D7D7D7"), "the empty band's grey");
    }

    #[test]
    fn the_colour_scale_spans_at_most_eight_decades_below_the_largest_psd() {
        // a band at 1e-35 (round-off) beside one at 1e-4: the bar runs from -12 to -4, so its
        // lowest label is -12.0 or above, never near -35
        let wavelengths = [4.0, 2.0];
        let psd = vec![vec![Some(1e-4), Some(1e-35)]; 3];
        let svg = SpectrumPlot {
            title: "t",
            wavelengths: &wavelengths,
            psd: &psd,
            dominant: &[4.0; 3],
            most_unstable: None,
        }
        .to_svg()
        .unwrap();
        let labels: Vec<f64> = svg
            .split("<text")
            .skip(1)
            .filter_map(|t| {
                t[t.find('>').unwrap() + 1..t.find("</text>").unwrap()]
                    .trim()
                    .parse()
                    .ok()
            })
            .filter(|v: &f64| *v < 0.0)
            .collect();
        assert!(!labels.is_empty());
        assert!(labels.iter().all(|v| *v >= -12.0 - 1e-9), "{labels:?}");
    }
}
