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

mod legend;
#[cfg(test)]
mod tests;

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

fn subsample(n: usize) -> Vec<usize> {
    if n <= MAX_CELLS + 1 {
        return (0..n).collect();
    }
    let stride = n.div_ceil(MAX_CELLS);
    let mut idx: Vec<usize> = (0..n).step_by(stride).collect();
    if idx.last() != Some(&(n - 1)) {
        idx.push(n - 1);
    }
    idx
}

fn bounds(v: &[f64], i: usize) -> (f64, f64) {
    let lo = if i == 0 {
        v[0]
    } else {
        0.5 * (v[i - 1] + v[i])
    };
    let hi = if i + 1 == v.len() {
        v[i]
    } else {
        0.5 * (v[i] + v[i + 1])
    };
    (lo, hi)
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
    let (nx, ny) = (map.x.len(), map.y.len());
    if nx < 2
        || ny < 2
        || map.values.len() != nx * ny
        || map.contour_values.len() != nx * ny
        || map.masks.iter().any(|m| m.cells.len() != nx * ny)
    {
        return Err(PlotError::HeatMapShape {
            nx,
            ny,
            values: map.values.len(),
            contours: map.contour_values.len(),
            masks: map.masks.iter().map(|m| m.cells.len()).collect(),
        });
    }
    // Categories present on the full grid, with counts (legend order: masks, then NaN).
    let mut counts = vec![0usize; map.masks.len() + 1];
    let mut class_counts = vec![
        0usize;
        if let Scale::Classes(c) = map.scale {
            c.len()
        } else {
            0
        }
    ];
    for k in 0..nx * ny {
        match map.cell(k) {
            Cell::Masked(m) => counts[m] += 1,
            Cell::Class(c) => class_counts[c] += 1,
            Cell::Value(_) => {}
        }
    }
    let mask_legend: Vec<(String, RGBColor, usize)> = counts
        .iter()
        .enumerate()
        .filter(|&(_, &n)| n > 0)
        .map(|(m, &n)| {
            let (label, color) = map.mask_style(m);
            (label.to_string(), color, n)
        })
        .collect();

    let (ix, iy) = (subsample(nx), subsample(ny));
    let xs: Vec<f64> = ix.iter().map(|&i| map.x[i]).collect();
    let ys: Vec<f64> = iy.iter().map(|&j| map.y[j]).collect();
    let picked: Vec<usize> = iy
        .iter()
        .flat_map(|&j| ix.iter().map(move |&i| j * nx + i))
        .collect();
    let cells: Vec<Cell> = picked.iter().map(|&k| map.cell(k)).collect();
    // Contours skip masked cells.
    let cvals: Vec<f64> = picked
        .iter()
        .zip(&cells)
        .map(|(&k, c)| {
            if matches!(c, Cell::Masked(m) if *m < map.masks.len()) {
                f64::NAN
            } else {
                map.contour_values[k]
            }
        })
        .collect();
    let (mut vmin, mut vmax) = cells
        .iter()
        .filter_map(|c| {
            if let Cell::Value(v) = c {
                Some(*v)
            } else {
                None
            }
        })
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !(vmin.is_finite() && vmax.is_finite()) {
        (vmin, vmax) = (0.0, 1.0);
    }
    let palette = match map.scale {
        Scale::Continuous { palette, .. } => palette,
        Scale::Classes(_) => Palette::Sequential,
    };
    if palette == Palette::Diverging {
        let m = vmin.abs().max(vmax.abs()).max(f64::MIN_POSITIVE);
        (vmin, vmax) = (-m, m);
    }
    if vmax <= vmin {
        (vmin, vmax) = (vmin - 0.5, vmin + 0.5);
    }
    let value_color = |v: f64| -> RGBColor {
        match palette {
            Palette::Sequential => ViridisRGB.get_color_normalized(v, vmin, vmax),
            Palette::Diverging => {
                DerivedColorMap::new(&[BLUE, WHITE, RED]).get_color_normalized(v, vmin, vmax)
            }
        }
    };
    let color = |c: Cell| -> RGBColor {
        match c {
            Cell::Value(v) => value_color(v),
            Cell::Class(i) => match map.scale {
                Scale::Classes(classes) => classes[i].color,
                Scale::Continuous { .. } => NAN_COLOR,
            },
            Cell::Masked(m) => map.mask_style(m).1,
        }
    };

    // The mask legend strip: entries flow left to right, wrapping at the picture's width.
    let font = ("sans-serif", 15);
    let entry_width = |label: &str, n: usize| {
        30.0 + labels::CHAR_EM
            * 15.0
            * SVG_FONT_SCALE
            * (label.chars().count() + 4 + digits(n)) as f64
    };
    let mut strip_rows: Vec<Vec<usize>> = Vec::new();
    let mut used = f64::INFINITY;
    for (e, (label, _, n)) in mask_legend.iter().enumerate() {
        let w = entry_width(label, *n);
        if used + w > f64::from(WIDTH) - 60.0 {
            strip_rows.push(Vec::new());
            used = 0.0;
        }
        strip_rows.last_mut().expect("a row was pushed").push(e);
        used += w;
    }
    let strip_h = if strip_rows.is_empty() {
        0
    } else {
        STRIP_LINE * strip_rows.len() as u32 + 8
    };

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
        let (px_range, py_range) = chart.plotting_area().get_pixel_range();
        // Cells in pixels, one row of the picture at a time, equal neighbours merged.
        for j in 0..ys.len() {
            let (ya, yb) = bounds(&ys, j);
            let top_px = chart.backend_coord(&(x0, yb)).1;
            let bottom_px = (chart.backend_coord(&(x0, ya)).1 + 1).min(py_range.end);
            let mut i = 0;
            while i < xs.len() {
                let c = color(cells[j * xs.len() + i]);
                let mut end = i + 1;
                while end < xs.len() && color(cells[j * xs.len() + end]) == c {
                    end += 1;
                }
                let left = chart.backend_coord(&(bounds(&xs, i).0, ya)).0;
                let right =
                    (chart.backend_coord(&(bounds(&xs, end - 1).1, ya)).0 + 1).min(px_range.end);
                root.draw(&Rectangle::new(
                    [(left, top_px), (right, bottom_px)],
                    c.filled(),
                ))
                .map_err(plot_err)?;
                i = end;
            }
        }
        // The plot frame again, over the cells.
        root.draw(&Rectangle::new(
            [
                (px_range.start, py_range.start),
                (px_range.end - 1, py_range.end - 1),
            ],
            BLACK.mix(0.6),
        ))
        .map_err(plot_err)?;
        let area = LabelBox {
            x0: f64::from(px_range.start),
            y0: f64::from(py_range.start),
            x1: f64::from(px_range.end),
            y1: f64::from(py_range.end),
        };
        let mut obstacles = Vec::new();
        let marker = map
            .marker
            .filter(|&(mx, my, _)| (x0..=x1).contains(&mx) && (y0..=y1).contains(&my));
        if let Some((mx, my, text)) = marker {
            let (px, py) = chart.backend_coord(&(mx, my));
            let b = LabelBox::centred(f64::from(px), f64::from(py), text, 14.0 * SVG_FONT_SCALE);
            let w = b.x1 - b.x0;
            obstacles.push(LabelBox {
                x0: f64::from(px) - 6.0,
                x1: f64::from(px) + w + 2.0,
                ..b
            });
        }
        let mut wanted = Vec::new();
        for (n, &level) in map.levels.iter().enumerate() {
            let segs = contour_segments(&xs, &ys, &cvals, level);
            chart
                .draw_series(
                    segs.iter()
                        .map(|(a, b)| PathElement::new(vec![*a, *b], BLACK)),
                )
                .map_err(plot_err)?;
            if map.label_every > 0 && n % map.label_every == 0 && !segs.is_empty() {
                let candidates = labels::preference_order(segs.len(), &[1.0 / 3.0, 2.0 / 3.0])
                    .into_iter()
                    .take(600)
                    .map(|k| {
                        let ((ax, ay), (bx, by)) = segs[k];
                        let (px, py) = chart.backend_coord(&(0.5 * (ax + bx), 0.5 * (ay + by)));
                        (f64::from(px), f64::from(py))
                    })
                    .collect();
                wanted.push(Wanted {
                    text: format!("{}{}", map.label_prefix, trim(level)),
                    candidates,
                    count: 2,
                    spacing: 150.0,
                });
            }
        }
        let placed = labels::place(&wanted, LABEL_SIZE * SVG_FONT_SCALE, area, &obstacles);
        let label_style = TextStyle::from(("sans-serif", LABEL_SIZE as u32).into_font())
            .pos(Pos::new(HPos::Center, VPos::Center));
        for (n, b) in &placed {
            let (cx, cy) = b.centre();
            root.draw(&Rectangle::new(
                [
                    (b.x0 as i32, b.y0 as i32),
                    (b.x1.ceil() as i32, b.y1.ceil() as i32),
                ],
                WHITE.mix(0.75).filled(),
            ))
            .map_err(plot_err)?;
            root.draw(&Text::new(
                wanted[*n].text.clone(),
                (cx.round() as i32, cy.round() as i32),
                label_style.clone(),
            ))
            .map_err(plot_err)?;
        }
        contour_labels = placed
            .iter()
            .map(|(n, b)| (wanted[*n].text.clone(), *b))
            .collect();
        if let Some((mx, my, text)) = marker {
            chart
                .draw_series(std::iter::once(Circle::new((mx, my), 4, WHITE.filled())))
                .map_err(plot_err)?;
            chart
                .draw_series(std::iter::once(Circle::new((mx, my), 4, BLACK)))
                .map_err(plot_err)?;
            // Black on a light box, like the contour labels: legible on any colour.
            let (px, py) = chart.backend_coord(&(mx, my));
            let b = LabelBox::centred(f64::from(px), f64::from(py), text, 14.0 * SVG_FONT_SCALE);
            let w = (b.x1 - b.x0).ceil() as i32;
            root.draw(&Rectangle::new(
                [(px + 6, b.y0 as i32), (px + 8 + w, b.y1.ceil() as i32)],
                WHITE.mix(0.75).filled(),
            ))
            .map_err(plot_err)?;
            root.draw(&Text::new(
                text.to_string(),
                (px + 7, py),
                ("sans-serif", 14)
                    .into_font()
                    .color(&BLACK)
                    .pos(Pos::new(HPos::Left, VPos::Center)),
            ))
            .map_err(plot_err)?;
        }
        match map.scale {
            Scale::Continuous { label, .. } => {
                colour_bar(&root, &side, label, vmin, vmax, &value_color).map_err(plot_err)?;
            }
            Scale::Classes(classes) => {
                let entries: Vec<(&str, RGBColor, usize)> = classes
                    .iter()
                    .zip(&class_counts)
                    .filter(|&(_, &n)| n > 0)
                    .map(|(c, &n)| (c.label, c.color, n))
                    .collect();
                class_legend(&side, &entries).map_err(plot_err)?;
            }
        }
        for (r, row) in strip_rows.iter().enumerate() {
            let mut x = 60.0;
            let y = 4 + STRIP_LINE as i32 * r as i32 + STRIP_LINE as i32 / 2;
            for &e in row {
                let (label, c, n) = &mask_legend[e];
                let xi = x as i32;
                strip
                    .draw(&Rectangle::new([(xi, y - 7), (xi + 20, y + 7)], c.filled()))
                    .map_err(plot_err)?;
                strip
                    .draw(&Rectangle::new(
                        [(xi, y - 7), (xi + 20, y + 7)],
                        BLACK.mix(0.6),
                    ))
                    .map_err(plot_err)?;
                strip
                    .draw(&Text::new(
                        format!("{label} ({n})"),
                        (xi + 26, y),
                        TextStyle::from(font.into_font()).pos(Pos::new(HPos::Left, VPos::Center)),
                    ))
                    .map_err(plot_err)?;
                x += entry_width(label, *n);
            }
        }
        root.present().map_err(plot_err)?;
    }
    Ok(Rendered {
        svg,
        mask_legend: mask_legend.into_iter().map(|(l, _, n)| (l, n)).collect(),
        contour_labels,
    })
}
