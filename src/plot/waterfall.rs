//! The cascade waterfall of the paper's Figs 7–8: the road's harmonic amplitudes (horizontal:
//! harmonic number j, i.e. wavenumber j·Ω_w) stacked over vehicle number k (upward), each
//! spectrum drawn as stems of height ∝ log10(amplitude) above its vehicle's baseline.

use crate::error::Error;
use plotters::prelude::*;

/// Most decades of amplitude shown below the largest one.
pub const DECADES: f64 = 10.0;

/// What to draw: `amplitudes[k][j − 1]` is harmonic j after k vehicles, normalised by the
/// initial base amplitude.
#[derive(Debug, Clone)]
pub struct Waterfall<'a> {
    /// Rows 0..=K (row 0: the initial road), columns harmonics 1..=H.
    pub amplitudes: &'a [Vec<f64>],
    /// Caption.
    pub title: &'a str,
}

fn plot_error(e: impl std::fmt::Display) -> Error {
    Error::Failed(format!("plotting failed: {e}"))
}

impl Waterfall<'_> {
    /// Renders as SVG text (800 × 700 px). About 11 spectra are drawn, evenly spread over the
    /// vehicles, with the last one always included.
    pub fn to_svg(&self) -> Result<String, Error> {
        let rows = self.amplitudes.len();
        let harmonics = self.amplitudes.first().map_or(0, Vec::len);
        let top = self
            .amplitudes
            .iter()
            .flatten()
            .copied()
            .filter(|a| a.is_finite() && *a > 0.0)
            .fold(f64::MIN_POSITIVE, f64::max)
            .log10()
            .ceil();
        // The lowest decade shown: the smallest amplitude after the first vehicle, at most
        // DECADES below the top (the initial road's zero harmonics would flatten the picture).
        let smallest = self
            .amplitudes
            .iter()
            .skip(1)
            .flatten()
            .copied()
            .filter(|a| a.is_finite() && *a > 0.0)
            .fold(f64::INFINITY, f64::min);
        let floor = if smallest.is_finite() {
            smallest.log10().floor().max(top - DECADES)
        } else {
            top - DECADES
        };
        let decades = (top - floor).max(1.0);
        let vehicles = rows.saturating_sub(1).max(1) as f64;
        let stride = (rows / 10).max(1);
        let mut shown: Vec<usize> = (0..rows).step_by(stride).collect();
        if shown.last() != Some(&(rows - 1)) && rows > 0 {
            shown.push(rows - 1);
        }
        // Height of one decade, in vehicle units: the full range spans 0.9 row spacings.
        let decade = 0.9 * stride as f64 / decades;
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (800, 700)).into_drawing_area();
            root.fill(&WHITE).map_err(plot_error)?;
            let mut chart = ChartBuilder::on(&root)
                .caption(self.title, ("sans-serif", 20))
                .margin(12)
                .x_label_area_size(45)
                .y_label_area_size(60)
                .build_cartesian_2d(
                    0.5..harmonics as f64 + 0.5,
                    -1.0..vehicles + decade * DECADES + 1.0,
                )
                .map_err(plot_error)?;
            chart
                .configure_mesh()
                .disable_x_mesh()
                .x_labels(harmonics.min(20))
                .x_label_formatter(&|v| format!("{}", v.round()))
                .x_desc("harmonic j  (wavenumber j·Ω_w)")
                .y_desc(format!(
                    "vehicle k   (stem height: log10 amplitude from 1e{floor:.0} to 1e{top:.0})"
                ))
                .draw()
                .map_err(plot_error)?;
            // Draw from the back (last vehicle) to the front so nearer spectra cover farther ones.
            for &k in shown.iter().rev() {
                let base = k as f64;
                let height = |a: f64| {
                    if a.is_finite() && a > 0.0 {
                        ((a.log10() - floor).max(0.0)) * decade
                    } else {
                        0.0
                    }
                };
                let outline: Vec<(f64, f64)> = (1..=harmonics)
                    .map(|j| (j as f64, base + height(self.amplitudes[k][j - 1])))
                    .collect();
                let mut polygon = vec![(0.5, base)];
                polygon.extend(outline.iter().copied());
                polygon.push((harmonics as f64 + 0.5, base));
                chart
                    .draw_series(std::iter::once(Polygon::new(polygon, WHITE.mix(0.9))))
                    .map_err(plot_error)?;
                let shade = 200 - (150.0 * base / vehicles) as u8;
                let color = RGBColor(shade / 3, shade / 2, shade);
                chart
                    .draw_series(outline.iter().map(|&(x, y)| {
                        PathElement::new(vec![(x, base), (x, y)], color.stroke_width(4))
                    }))
                    .map_err(plot_error)?;
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(0.5, base), (harmonics as f64 + 0.5, base)],
                        color.mix(0.5).stroke_width(1),
                    )))
                    .map_err(plot_error)?;
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        outline,
                        color.stroke_width(1),
                    )))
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
    fn renders_a_cascade() {
        let rows: Vec<Vec<f64>> = (0..=100)
            .map(|k| (1..=10).map(|j| 1.01f64.powi(k) * 10f64.powi(-j)).collect())
            .collect();
        let svg = Waterfall {
            amplitudes: &rows,
            title: "cascade",
        }
        .to_svg()
        .unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("cascade"));
    }
}
