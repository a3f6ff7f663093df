//! Plots: SVG drawn with plotters (heat maps with contours and legends, line plots, cascades),
//! each also rendered to PNG ([`png`]) beside it.

pub mod cascade;
pub mod contour;
pub mod heatmap;
pub mod labels;
pub mod lines;
pub mod png;

/// Rendered text height per nominal font size: plotters' SVG backend writes
/// `font-size = size / 1.24` (its fonts are sized in points at 96 dpi, roughly).
pub const SVG_FONT_SCALE: f64 = 1.0 / 1.24;

/// An RGB colour (plotters'), as the plot inputs take it.
pub use plotters::style::RGBColor;

/// What can go wrong while drawing a plot.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// A plot could not be drawn (plotters' backend error, as text: its type is generic).
    #[error("{what} failed: {message}")]
    Plot {
        /// What was being drawn.
        what: &'static str,
        /// The backend's error.
        message: String,
    },
    /// A heat map's data do not fit its grid (a library misuse).
    #[error(
        "heat map: {nx} × {ny} grid but {values} values, {contours} contour values, mask lengths {masks:?}"
    )]
    HeatMapShape {
        /// Grid columns.
        nx: usize,
        /// Grid rows.
        ny: usize,
        /// Values given.
        values: usize,
        /// Contour values given.
        contours: usize,
        /// Cells of each mask.
        masks: Vec<usize>,
    },
    /// An SVG could not be rendered to PNG.
    #[error("rendering the plot to PNG failed ({stage}): {message}")]
    Png {
        /// The step: parsing, allocating or encoding.
        stage: &'static str,
        /// The renderer's error.
        message: String,
    },
}

pub mod metrics;
pub mod spectrum;

/// A plotting backend failure (plotters' error, as text: its type is generic).
pub(crate) fn plot_error(e: impl std::fmt::Display) -> PlotError {
    PlotError::Plot {
        what: "plotting",
        message: e.to_string(),
    }
}

/// The range of the finite values, padded by 5 % of its width; a flat range (or a single value)
/// is widened by half its magnitude, at least `flat_min`; no finite value gives `(0, 1)`.
pub(crate) fn padded_range(values: impl Iterator<Item = f64>, flat_min: f64) -> (f64, f64) {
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
        0.5 * lo.abs().max(flat_min)
    };
    (lo - pad, hi + pad)
}
