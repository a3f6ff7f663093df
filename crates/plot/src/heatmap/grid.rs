//! What the heat map shows, before anything is drawn: the shape check, the categories present
//! and their counts, the subsampled picture grid, the colour scale and the layout of the mask
//! legend strip.

use super::*;

/// Node indices drawn along an axis of `n` nodes: all of them up to [`MAX_CELLS`] + 1, else
/// every `⌈n / MAX_CELLS⌉`-th plus the last.
pub(super) fn subsample(n: usize) -> Vec<usize> {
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

/// The extent of node `i`'s cell along an axis: from the midpoint to its left neighbour to the
/// midpoint to its right one (the axis ends at the outer nodes).
pub(super) fn bounds(v: &[f64], i: usize) -> (f64, f64) {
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

/// The categories present on the full grid: the mask legend (label, colour, count; masks in
/// order, then NaN) and the count of cells per class of a class map.
pub(super) struct Categories {
    /// Legend entries of the masked (and NaN) categories present.
    pub mask_legend: Vec<(String, RGBColor, usize)>,
    /// Cells per class (empty for a continuous map).
    pub class_counts: Vec<usize>,
}

/// The picture's grid after subsampling: node coordinates, each node's cell and the contoured
/// field (NaN on masked cells, so contours skip them).
pub(super) struct Sampled {
    /// Horizontal node coordinates drawn.
    pub xs: Vec<f64>,
    /// Vertical node coordinates drawn.
    pub ys: Vec<f64>,
    /// What each drawn node shows, row-major.
    pub cells: Vec<Cell>,
    /// The contoured field at the drawn nodes, row-major.
    pub contour: Vec<f64>,
}

/// The continuous colour scale: its palette and value range (symmetric about zero for the
/// diverging palette; widened by ±0.5 when the data are constant).
pub(super) struct Colours {
    palette: Palette,
    /// Lowest value of the scale.
    pub vmin: f64,
    /// Highest value of the scale.
    pub vmax: f64,
}

impl Colours {
    /// The colour of value `v` on this scale.
    pub fn value(&self, v: f64) -> RGBColor {
        match self.palette {
            Palette::Sequential => ViridisRGB.get_color_normalized(v, self.vmin, self.vmax),
            Palette::Diverging => DerivedColorMap::new(&[BLUE, WHITE, RED])
                .get_color_normalized(v, self.vmin, self.vmax),
        }
    }

    /// The colour of a cell of `map`.
    pub fn cell(&self, map: &HeatMap, c: Cell) -> RGBColor {
        match c {
            Cell::Value(v) => self.value(v),
            Cell::Class(i) => match map.scale {
                Scale::Classes(classes) => classes[i].color,
                Scale::Continuous { .. } => NAN_COLOR,
            },
            Cell::Masked(m) => map.mask_style(m).1,
        }
    }
}

impl HeatMap<'_> {
    /// Checks that every grid has `x.len()·y.len()` entries and both axes at least two nodes.
    pub(super) fn check_shape(&self) -> Result<(), PlotError> {
        let (nx, ny) = (self.x.len(), self.y.len());
        if nx < 2
            || ny < 2
            || self.values.len() != nx * ny
            || self.contour_values.len() != nx * ny
            || self.masks.iter().any(|m| m.cells.len() != nx * ny)
        {
            return Err(PlotError::HeatMapShape {
                nx,
                ny,
                values: self.values.len(),
                contours: self.contour_values.len(),
                masks: self.masks.iter().map(|m| m.cells.len()).collect(),
            });
        }
        Ok(())
    }

    /// The categories present on the full grid, with counts (legend order: masks, then NaN).
    pub(super) fn categories(&self) -> Categories {
        let n = self.x.len() * self.y.len();
        let mut counts = vec![0usize; self.masks.len() + 1];
        let mut class_counts = vec![
            0usize;
            if let Scale::Classes(c) = self.scale {
                c.len()
            } else {
                0
            }
        ];
        for k in 0..n {
            match self.cell(k) {
                Cell::Masked(m) => counts[m] += 1,
                Cell::Class(c) => class_counts[c] += 1,
                Cell::Value(_) => {}
            }
        }
        let mask_legend = counts
            .iter()
            .enumerate()
            .filter(|&(_, &n)| n > 0)
            .map(|(m, &n)| {
                let (label, color) = self.mask_style(m);
                (label.to_string(), color, n)
            })
            .collect();
        Categories {
            mask_legend,
            class_counts,
        }
    }

    /// The subsampled grid the picture draws.
    pub(super) fn sampled(&self) -> Sampled {
        let nx = self.x.len();
        let (ix, iy) = (subsample(nx), subsample(self.y.len()));
        let xs: Vec<f64> = ix.iter().map(|&i| self.x[i]).collect();
        let ys: Vec<f64> = iy.iter().map(|&j| self.y[j]).collect();
        let picked: Vec<usize> = iy
            .iter()
            .flat_map(|&j| ix.iter().map(move |&i| j * nx + i))
            .collect();
        let cells: Vec<Cell> = picked.iter().map(|&k| self.cell(k)).collect();
        // Contours skip masked cells.
        let contour = picked
            .iter()
            .zip(&cells)
            .map(|(&k, c)| {
                if matches!(c, Cell::Masked(m) if *m < self.masks.len()) {
                    f64::NAN
                } else {
                    self.contour_values[k]
                }
            })
            .collect();
        Sampled {
            xs,
            ys,
            cells,
            contour,
        }
    }

    /// The colour scale over the values of the drawn cells.
    pub(super) fn colours(&self, sampled: &Sampled) -> Colours {
        let (mut vmin, mut vmax) = sampled
            .cells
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
        let palette = match self.scale {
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
        Colours {
            palette,
            vmin,
            vmax,
        }
    }
}

/// The width [px] of a mask legend entry: its swatch and `label (n)` in the strip's font.
pub(super) fn entry_width(label: &str, n: usize) -> f64 {
    30.0 + labels::CHAR_EM
        * f64::from(STRIP_FONT)
        * SVG_FONT_SCALE
        * (label.chars().count() + 4 + digits(n)) as f64
}

/// The mask legend's entries laid out in rows: left to right, wrapping at the picture's width.
pub(super) fn strip_rows(mask_legend: &[(String, RGBColor, usize)]) -> Vec<Vec<usize>> {
    let mut rows: Vec<Vec<usize>> = Vec::new();
    let mut used = f64::INFINITY;
    for (e, (label, _, n)) in mask_legend.iter().enumerate() {
        let w = entry_width(label, *n);
        if used + w > f64::from(WIDTH) - 60.0 {
            rows.push(Vec::new());
            used = 0.0;
        }
        rows.last_mut().expect("a row was pushed").push(e);
        used += w;
    }
    rows
}

/// The strip's height [px] for `rows` rows of entries (none without entries).
pub(super) fn strip_height(rows: usize) -> u32 {
    if rows == 0 {
        0
    } else {
        STRIP_LINE * rows as u32 + 8
    }
}
