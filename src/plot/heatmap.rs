//! Heat map with labelled contour lines and a colour bar (the paper's Figs 2–4), drawn with
//! plotters' SVG backend.
//!
//! The grid is node-centred: value `values[iy·nx + ix]` belongs to `(x[ix], y[iy])` and is drawn as
//! the rectangle between the midpoints to its neighbours. Contours come from marching squares on
//! the same nodes (linear interpolation along cell edges; the two saddle cases are resolved by
//! the cell's mean). To keep the SVG small, grids finer than [`MAX_CELLS`] per axis are
//! subsampled for the picture only (the CSV beside it holds every value).
//!
//! ## References
//! - W. E. Lorensen, H. E. Cline, "Marching cubes", SIGGRAPH 1987 (the 2-D case: marching squares).

use crate::error::Error;
use plotters::prelude::*;

/// Most cells drawn per axis; finer grids are subsampled for the picture (about 20 k rectangles,
/// ~1.5 MB of SVG at most).
pub const MAX_CELLS: usize = 150;

/// Which colour scale the cells use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Palette {
    /// Viridis, for a continuous quantity (V, Δε).
    Sequential,
    /// Blue–white–red, for a signed quantity (sgn(V − 1)).
    Diverging,
}

/// What to draw. All slices are borrowed; `values` and `contour_values` are row-major with one row
/// per `y` value (`len = x.len()·y.len()`); NaN cells are drawn grey and skipped by contours.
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
    /// Colour-bar title (the quantity's symbol).
    pub bar_label: &'a str,
    /// Colour scale.
    pub palette: Palette,
    /// A marked point `(x, y, text)`, e.g. the symmetric car `(1, 1, "symmetry")` of Fig. 2.
    pub marker: Option<(f64, f64, &'a str)>,
}

/// A contour segment: two points in data coordinates.
pub type Segment = ((f64, f64), (f64, f64));

/// Marching squares: the segments of the `level` contour of `values` (row-major, one row per
/// `y`) on the node grid `x` × `y`. Cells with a NaN corner are skipped.
pub fn contour_segments(x: &[f64], y: &[f64], values: &[f64], level: f64) -> Vec<Segment> {
    let nx = x.len();
    let mut out = Vec::new();
    if nx < 2 || y.len() < 2 || values.len() != nx * y.len() {
        return out;
    }
    let at = |ix: usize, iy: usize| values[iy * nx + ix];
    // Point where the level crosses the edge between (xa, ya, va) and (xb, yb, vb).
    let cross = |a: (f64, f64, f64), b: (f64, f64, f64)| {
        let t = (level - a.2) / (b.2 - a.2);
        (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
    };
    for iy in 0..y.len() - 1 {
        for ix in 0..nx - 1 {
            // Corners counter-clockwise from bottom-left.
            let c = [
                (x[ix], y[iy], at(ix, iy)),
                (x[ix + 1], y[iy], at(ix + 1, iy)),
                (x[ix + 1], y[iy + 1], at(ix + 1, iy + 1)),
                (x[ix], y[iy + 1], at(ix, iy + 1)),
            ];
            if c.iter().any(|p| p.2.is_nan()) {
                continue;
            }
            let above: [bool; 4] = [
                c[0].2 > level,
                c[1].2 > level,
                c[2].2 > level,
                c[3].2 > level,
            ];
            // Edge e joins corner e and e+1 (bottom, right, top, left).
            let crossing: Vec<usize> = (0..4).filter(|&e| above[e] != above[(e + 1) % 4]).collect();
            let point = |e: usize| cross(c[e], c[(e + 1) % 4]);
            match crossing.len() {
                2 => out.push((point(crossing[0]), point(crossing[1]))),
                4 => {
                    // Saddle: the centre's mean decides which corners connect.
                    let centre = 0.25 * (c[0].2 + c[1].2 + c[2].2 + c[3].2);
                    if (centre > level) == above[0] {
                        out.push((point(0), point(1)));
                        out.push((point(2), point(3)));
                    } else {
                        out.push((point(3), point(0)));
                        out.push((point(1), point(2)));
                    }
                }
                _ => {}
            }
        }
    }
    out
}

/// About `target` "nice" levels (steps 1, 2, 2.5 or 5 × 10ᵏ) strictly inside `(lo, hi)`.
pub fn nice_levels(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite() && hi > lo) || target == 0 {
        return Vec::new();
    }
    let raw = (hi - lo) / target as f64;
    let e = raw.log10().floor() as i32;
    // level i = i·m·10^e, formed as (i·m)/10^(−e) for e < 0 so that 1.2 is 12/10 (the
    // correctly rounded decimal) rather than 6 × 0.2.
    let scale = 10f64.powi(e.abs());
    let to_value = |n: f64| if e < 0 { n / scale } else { n * scale };
    let m = [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .find(|m| to_value(*m) >= raw)
        .unwrap_or(10.0);
    let step = to_value(m);
    let first = (lo / step).floor() as i64 + 1;
    (first..)
        .map(|i| to_value(i as f64 * m))
        .take_while(|v| *v < hi)
        .collect()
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

fn plot_err<E: std::fmt::Debug>(e: E) -> Error {
    Error::Failed(format!("drawing the heat map failed: {e:?}"))
}

/// Renders the heat map as SVG text (720 × 560 px). Errors only for inconsistent lengths or when
/// plotters fails.
pub fn render_svg(map: &HeatMap) -> Result<String, Error> {
    let (nx, ny) = (map.x.len(), map.y.len());
    if nx < 2 || ny < 2 || map.values.len() != nx * ny || map.contour_values.len() != nx * ny {
        return Err(Error::Failed(format!(
            "heat map: {nx} × {ny} grid but {} values, {} contour values",
            map.values.len(),
            map.contour_values.len()
        )));
    }
    let (ix, iy) = (subsample(nx), subsample(ny));
    let xs: Vec<f64> = ix.iter().map(|&i| map.x[i]).collect();
    let ys: Vec<f64> = iy.iter().map(|&j| map.y[j]).collect();
    let pick = |field: &[f64]| -> Vec<f64> {
        iy.iter()
            .flat_map(|&j| ix.iter().map(move |&i| field[j * nx + i]))
            .collect()
    };
    let vals = pick(map.values);
    let cvals = pick(map.contour_values);
    let finite = vals.iter().copied().filter(|v| v.is_finite());
    let (mut vmin, mut vmax) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !(vmin.is_finite() && vmax.is_finite()) {
        (vmin, vmax) = (0.0, 1.0);
    }
    if map.palette == Palette::Diverging {
        let m = vmin.abs().max(vmax.abs()).max(f64::MIN_POSITIVE);
        (vmin, vmax) = (-m, m);
    }
    if vmax <= vmin {
        (vmin, vmax) = (vmin - 0.5, vmin + 0.5);
    }
    let color = |v: f64| -> RGBColor {
        if !v.is_finite() {
            return RGBColor(160, 160, 160);
        }
        match map.palette {
            Palette::Sequential => ViridisRGB.get_color_normalized(v, vmin, vmax),
            Palette::Diverging => {
                DerivedColorMap::new(&[BLUE, WHITE, RED]).get_color_normalized(v, vmin, vmax)
            }
        }
    };
    let (x0, x1, y0, y1) = (xs[0], xs[xs.len() - 1], ys[0], ys[ys.len() - 1]);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (720, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let (main, bar) = root.split_horizontally(590);
        let mut chart = ChartBuilder::on(&main)
            .caption(map.title, ("sans-serif", 18))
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
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(plot_err)?;
        let cells = (0..ys.len()).flat_map(|j| (0..xs.len()).map(move |i| (i, j)));
        chart
            .draw_series(cells.map(|(i, j)| {
                let (xa, xb) = bounds(&xs, i);
                let (ya, yb) = bounds(&ys, j);
                Rectangle::new([(xa, ya), (xb, yb)], color(vals[j * xs.len() + i]).filled())
            }))
            .map_err(plot_err)?;
        for (n, &level) in map.levels.iter().enumerate() {
            let segs = contour_segments(&xs, &ys, &cvals, level);
            chart
                .draw_series(
                    segs.iter()
                        .map(|(a, b)| PathElement::new(vec![*a, *b], BLACK)),
                )
                .map_err(plot_err)?;
            if map.label_every > 0 && n % map.label_every == 0 && !segs.is_empty() {
                // Two labels per level, a third and two thirds along the (raster-ordered) list.
                let text = format!("{}{}", map.label_prefix, trim(level));
                let mut at: Vec<usize> = vec![segs.len() / 3, (2 * segs.len()) / 3];
                at.dedup();
                chart
                    .draw_series(at.into_iter().map(|k| {
                        let ((ax, ay), (bx, by)) = segs[k];
                        Text::new(
                            text.clone(),
                            (0.5 * (ax + bx), 0.5 * (ay + by)),
                            ("sans-serif", 12),
                        )
                    }))
                    .map_err(plot_err)?;
            }
        }
        if let Some((mx, my, text)) = map.marker {
            if (x0..=x1).contains(&mx) && (y0..=y1).contains(&my) {
                chart
                    .draw_series(std::iter::once(Circle::new((mx, my), 4, WHITE.filled())))
                    .map_err(plot_err)?;
                chart
                    .draw_series(std::iter::once(Circle::new((mx, my), 4, BLACK)))
                    .map_err(plot_err)?;
                chart
                    .draw_series(std::iter::once(Text::new(
                        text.to_string(),
                        (mx, my),
                        ("sans-serif", 14).into_font().color(&WHITE),
                    )))
                    .map_err(plot_err)?;
            }
        }
        // Colour bar.
        let mut cb = ChartBuilder::on(&bar)
            .margin_top(40)
            .margin_bottom(57)
            .margin_right(12)
            .caption(map.bar_label, ("sans-serif", 18))
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..1.0, vmin..vmax)
            .map_err(plot_err)?;
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_labels(6)
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(plot_err)?;
        let steps = 100;
        cb.draw_series((0..steps).map(|s| {
            let a = vmin + (vmax - vmin) * s as f64 / steps as f64;
            let b = vmin + (vmax - vmin) * (s + 1) as f64 / steps as f64;
            Rectangle::new([(0.0, a), (1.0, b)], color(0.5 * (a + b)).filled())
        }))
        .map_err(plot_err)?;
        root.present().map_err(plot_err)?;
    }
    Ok(svg)
}

/// A level's label without trailing zeros (`1.05`, `2`, `-0.5`).
fn trim(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A plane `v = x` has its level-0.5 contour on the vertical line x = 0.5 (exact under linear
    /// interpolation, so 1e-12 allows round-off only).
    #[test]
    fn plane_contour_is_straight() {
        let x = [0.0, 0.25, 0.5, 0.75, 1.0];
        let y = [0.0, 0.5, 1.0];
        let values: Vec<f64> = y.iter().flat_map(|_| x.iter().copied()).collect();
        let segs = contour_segments(&x, &y, &values, 0.4);
        assert_eq!(segs.len(), 2);
        for ((ax, _), (bx, _)) in segs {
            assert!((ax - 0.4).abs() < 1e-12 && (bx - 0.4).abs() < 1e-12);
        }
    }

    #[test]
    fn nice_levels_inside_range() {
        assert_eq!(nice_levels(1.0, 2.0, 5), vec![1.2, 1.4, 1.6, 1.8]);
        assert!(nice_levels(1.0, 1.0, 5).is_empty());
    }
}
