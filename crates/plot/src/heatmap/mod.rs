//! Heat map with labelled contour lines (the paper's Figs 2–4, the HB validation maps), drawn
//! with plotters' SVG backend.
//!
//! The grid is node-centred: value `values[iy·nx + ix]` belongs to `(x[ix], y[iy])` and is drawn as
//! the rectangle between the midpoints to its neighbours. Cells are drawn in pixel coordinates,
//! runs of equal colour merged, each rectangle one pixel wider and taller than its cell (the next
//! cell covers the overlap), so no viewer shows seams between cells. Contours come from
//! [`crate::contour`]; their labels are placed without collisions by
//! [`crate::labels`]. Masked cells (categories such as "locked") are painted in their
//! category's colour, skipped by the contours and listed, with their counts, in a legend strip
//! under the plot; NaN cells outside every category get a category of their own ([`HeatMap::nan_label`]),
//! so no colour in the picture is unexplained. To keep the SVG small, grids finer than
//! [`MAX_CELLS`] per axis are subsampled for the picture only (the CSV beside it holds every value).

use crate::PlotError;
use crate::SVG_FONT_SCALE;
pub use crate::contour::{Segment, contour_segments, nice_levels};
use crate::labels::{self, LabelBox, Wanted};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

mod draw;
mod grid;
mod legend;
#[cfg(test)]
mod tests;

use grid::{Categories, strip_height, strip_rows};
use legend::{class_legend, colour_bar, digits, trim};

/// Most cells drawn per axis; finer grids are subsampled for the picture.
pub const MAX_CELLS: usize = 150;

/// Picture size [px].
const WIDTH: u32 = 760;
const HEIGHT: u32 = 580;
/// Width of the plot column (the rest holds the colour bar or the class legend).
const MAIN: u32 = 610;
/// Height of one line of the mask legend strip [px].
const STRIP_LINE: u32 = 22;
/// Contour label font size [px].
const LABEL_SIZE: f64 = 14.0;
/// Font size of the mask legend strip [px].
const STRIP_FONT: u32 = 15;

/// Which colour scale a continuous map uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Palette {
    /// Viridis, for a continuous quantity (V, Δε, log errors).
    Sequential,
    /// Blue–white–red, symmetric about zero, for a signed quantity.
    Diverging,
}

/// One class of a discrete map: cells whose value equals `value` exactly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Class<'a> {
    /// The class's value, e.g. `1.0` for sgn(V − 1) = +1.
    pub value: f64,
    /// Legend text.
    pub label: &'a str,
    /// Colour.
    pub color: RGBColor,
}

/// How values become colours.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scale<'a> {
    /// A continuous colour bar titled `label`.
    Continuous {
        /// Bar title (the quantity's symbol).
        label: &'a str,
        /// Colour scale.
        palette: Palette,
    },
    /// Discrete classes with a legend instead of a bar (cells matching no class count as NaN).
    Classes(&'a [Class<'a>]),
}

/// A masked category: the cells where `cells[iy·nx + ix]` is true are painted `color` and
/// listed in the legend as `label` (the first matching category wins).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mask<'a> {
    /// Legend text, e.g. `"locked (η² ≤ r)"`.
    pub label: &'a str,
    /// Colour.
    pub color: RGBColor,
    /// One flag per grid node, row-major like `values`.
    pub cells: &'a [bool],
}

/// What to draw. All slices are borrowed; `values` and `contour_values` are row-major with one row
/// per `y` value (`len = x.len()·y.len()`).
#[derive(Debug, Clone)]
pub struct HeatMap<'a> {
    /// Horizontal node coordinates (increasing).
    pub x: &'a [f64],
    /// Vertical node coordinates (increasing).
    pub y: &'a [f64],
    /// The coloured quantity.
    pub values: &'a [f64],
    /// The field whose contours are drawn (often `values` itself).
    pub contour_values: &'a [f64],
    /// Contour levels (in `contour_values` units).
    pub levels: &'a [f64],
    /// Label every `label_every`-th level (1: all; 0: none).
    pub label_every: usize,
    /// Text before a contour label's value, e.g. `"V = "` (often empty).
    pub label_prefix: &'a str,
    /// Horizontal axis title (the paper's symbol).
    pub x_label: &'a str,
    /// Vertical axis title.
    pub y_label: &'a str,
    /// Plot caption.
    pub title: &'a str,
    /// Colour scale.
    pub scale: Scale<'a>,
    /// Masked categories.
    pub masks: &'a [Mask<'a>],
    /// Legend text for NaN cells outside every mask (e.g. `"V = ∞ (undamped resonance)"`).
    pub nan_label: &'a str,
    /// A marked point `(x, y, text)`, e.g. the symmetric car `(1, 1, "symmetry")` of Fig. 2.
    pub marker: Option<(f64, f64, &'a str)>,
}

/// Colour of NaN cells outside every mask.
pub const NAN_COLOR: RGBColor = RGBColor(225, 225, 225);

/// What a rendered map shows besides its colours: the legend entries of its masked categories
/// and the contour labels put down.
#[derive(Debug, Clone, PartialEq)]
pub struct Rendered {
    /// SVG text.
    pub svg: String,
    /// Legend entries of the masked (and NaN) categories present, with their counts.
    pub mask_legend: Vec<(String, usize)>,
    /// Contour labels: text and box in pixels.
    pub contour_labels: Vec<(String, LabelBox)>,
}

fn plot_err<E: std::fmt::Debug>(e: E) -> PlotError {
    PlotError::Plot {
        what: "drawing the heat map",
        message: format!("{e:?}"),
    }
}

/// What one cell shows.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Cell {
    Value(f64),
    Class(usize),
    /// Mask index; `masks.len()` is the NaN category.
    Masked(usize),
}

impl HeatMap<'_> {
    fn cell(&self, k: usize) -> Cell {
        if let Some(m) = self.masks.iter().position(|m| m.cells[k]) {
            return Cell::Masked(m);
        }
        let v = self.values[k];
        match self.scale {
            Scale::Classes(classes) => classes
                .iter()
                .position(|c| c.value == v)
                .map_or(Cell::Masked(self.masks.len()), Cell::Class),
            Scale::Continuous { .. } if v.is_finite() => Cell::Value(v),
            Scale::Continuous { .. } => Cell::Masked(self.masks.len()),
        }
    }

    fn mask_style(&self, m: usize) -> (&str, RGBColor) {
        self.masks
            .get(m)
            .map_or((self.nan_label, NAN_COLOR), |m| (m.label, m.color))
    }
}

/// Renders the heat map as SVG text (760 × 580 px, taller by one 22 px line per row of mask
/// legend). Errors only for inconsistent lengths or when plotters fails.
pub fn render_svg(map: &HeatMap) -> Result<String, PlotError> {
    render(map).map(|r| r.svg)
}

/// Renders the heat map and reports its legend and labels (see [`Rendered`]).
pub fn render(map: &HeatMap) -> Result<Rendered, PlotError> {
    map.check_shape()?;
    let Categories {
        mask_legend,
        class_counts,
    } = map.categories();
    let sampled = map.sampled();
    let colours = map.colours(&sampled);
    let strip_rows = strip_rows(&mask_legend);
    let strip_h = strip_height(strip_rows.len());

    let (xs, ys) = (&sampled.xs, &sampled.ys);
    let (x0, x1, y0, y1) = (xs[0], xs[xs.len() - 1], ys[0], ys[ys.len() - 1]);
    let mut svg = String::new();
    let contour_labels;
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT + strip_h)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let (top, strip) = root.split_vertically(HEIGHT);
        let (main, side) = top.split_horizontally(MAIN);
        let mut chart = ChartBuilder::on(&main)
            .caption(map.title, ("sans-serif", 17))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(55)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(map.x_label)
            .y_desc(map.y_label)
            .axis_desc_style(("sans-serif", 20))
            .label_style(("sans-serif", 15))
            .draw()
            .map_err(plot_err)?;
        draw::cells(&root, &chart, map, &sampled, &colours)?;
        let area = draw::frame(&root, &chart)?;
        let marker = map
            .marker
            .filter(|&(mx, my, _)| (x0..=x1).contains(&mx) && (y0..=y1).contains(&my));
        let obstacles: Vec<LabelBox> = marker
            .map(|m| draw::marker_obstacle(&chart, m))
            .into_iter()
            .collect();
        contour_labels = draw::contours(&root, &mut chart, map, &sampled, area, &obstacles)?;
        if let Some(m) = marker {
            draw::marker(&root, &mut chart, m)?;
        }
        draw::side_column(&root, &side, map, &colours, &class_counts)?;
        draw::mask_strip(&strip, &strip_rows, &mask_legend)?;
        root.present().map_err(plot_err)?;
    }
    Ok(Rendered {
        svg,
        mask_legend: mask_legend.into_iter().map(|(l, _, n)| (l, n)).collect(),
        contour_labels,
    })
}
