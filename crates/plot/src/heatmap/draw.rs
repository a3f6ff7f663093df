//! Drawing the heat map's parts on plotters' SVG backend, in the order they stack: the cells,
//! the frame, the contours and their labels, the marker, the side column and the mask strip.

use super::grid::{Colours, Sampled, bounds, entry_width};
use super::*;
use plotters::coord::types::RangedCoordf64;

/// The picture's drawing area.
pub(super) type Root<'a> = DrawingArea<SVGBackend<'a>, Shift>;
/// The plot's chart (data coordinates on both axes).
pub(super) type Chart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The cells in pixels, one row of the picture at a time, runs of equal colour merged, each
/// rectangle one pixel wider and taller than its cell.
pub(super) fn cells(
    root: &Root,
    chart: &Chart,
    map: &HeatMap,
    sampled: &Sampled,
    colours: &Colours,
) -> Result<(), PlotError> {
    let (xs, ys) = (&sampled.xs, &sampled.ys);
    let x0 = xs[0];
    let (px_range, py_range) = chart.plotting_area().get_pixel_range();
    let color = |k: usize| colours.cell(map, sampled.cells[k]);
    for j in 0..ys.len() {
        let (ya, yb) = bounds(ys, j);
        let top_px = chart.backend_coord(&(x0, yb)).1;
        let bottom_px = (chart.backend_coord(&(x0, ya)).1 + 1).min(py_range.end);
        let mut i = 0;
        while i < xs.len() {
            let c = color(j * xs.len() + i);
            let mut end = i + 1;
            while end < xs.len() && color(j * xs.len() + end) == c {
                end += 1;
            }
            let left = chart.backend_coord(&(bounds(xs, i).0, ya)).0;
            let right = (chart.backend_coord(&(bounds(xs, end - 1).1, ya)).0 + 1).min(px_range.end);
            root.draw(&Rectangle::new(
                [(left, top_px), (right, bottom_px)],
                c.filled(),
            ))
            .map_err(plot_err)?;
            i = end;
        }
    }
    Ok(())
}

/// The plot frame again, over the cells; returns the plotting area in pixels.
pub(super) fn frame(root: &Root, chart: &Chart) -> Result<LabelBox, PlotError> {
    let (px_range, py_range) = chart.plotting_area().get_pixel_range();
    root.draw(&Rectangle::new(
        [
            (px_range.start, py_range.start),
            (px_range.end - 1, py_range.end - 1),
        ],
        BLACK.mix(0.6),
    ))
    .map_err(plot_err)?;
    Ok(LabelBox {
        x0: f64::from(px_range.start),
        y0: f64::from(py_range.start),
        x1: f64::from(px_range.end),
        y1: f64::from(py_range.end),
    })
}

/// The box the marker's text occupies, for the contour labels to avoid.
pub(super) fn marker_obstacle(chart: &Chart, (mx, my, text): (f64, f64, &str)) -> LabelBox {
    let (px, py) = chart.backend_coord(&(mx, my));
    let b = LabelBox::centred(f64::from(px), f64::from(py), text, 14.0 * SVG_FONT_SCALE);
    let w = b.x1 - b.x0;
    LabelBox {
        x0: f64::from(px) - 6.0,
        x1: f64::from(px) + w + 2.0,
        ..b
    }
}

/// The contour lines of every level, then the labels of every `label_every`-th level placed
/// inside `area` clear of `obstacles`; returns the labels put down.
pub(super) fn contours(
    root: &Root,
    chart: &mut Chart,
    map: &HeatMap,
    sampled: &Sampled,
    area: LabelBox,
    obstacles: &[LabelBox],
) -> Result<Vec<(String, LabelBox)>, PlotError> {
    let mut wanted = Vec::new();
    for (n, &level) in map.levels.iter().enumerate() {
        let segs = contour_segments(&sampled.xs, &sampled.ys, &sampled.contour, level);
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
    let placed = labels::place(&wanted, LABEL_SIZE * SVG_FONT_SCALE, area, obstacles);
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
    Ok(placed
        .iter()
        .map(|(n, b)| (wanted[*n].text.clone(), *b))
        .collect())
}

/// The marked point: a ringed dot and its text, black on a light box like the contour labels,
/// so it is legible on any colour.
pub(super) fn marker(
    root: &Root,
    chart: &mut Chart,
    (mx, my, text): (f64, f64, &str),
) -> Result<(), PlotError> {
    chart
        .draw_series(std::iter::once(Circle::new((mx, my), 4, WHITE.filled())))
        .map_err(plot_err)?;
    chart
        .draw_series(std::iter::once(Circle::new((mx, my), 4, BLACK)))
        .map_err(plot_err)?;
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
    Ok(())
}

/// The side column: the colour bar of a continuous map, the legend of a class map (classes
/// present only, with their counts).
pub(super) fn side_column<'a>(
    root: &Root<'a>,
    side: &Root<'a>,
    map: &HeatMap,
    colours: &Colours,
    class_counts: &[usize],
) -> Result<(), PlotError> {
    match map.scale {
        Scale::Continuous { label, .. } => {
            colour_bar(root, side, label, colours.vmin, colours.vmax, &|v| {
                colours.value(v)
            })
            .map_err(plot_err)
        }
        Scale::Classes(classes) => {
            let entries: Vec<(&str, RGBColor, usize)> = classes
                .iter()
                .zip(class_counts)
                .filter(|&(_, &n)| n > 0)
                .map(|(c, &n)| (c.label, c.color, n))
                .collect();
            class_legend(side, &entries).map_err(plot_err)
        }
    }
}

/// The mask legend strip under the plot: per entry a framed swatch and `label (count)`.
pub(super) fn mask_strip(
    strip: &Root,
    rows: &[Vec<usize>],
    mask_legend: &[(String, RGBColor, usize)],
) -> Result<(), PlotError> {
    let font = ("sans-serif", STRIP_FONT);
    for (r, row) in rows.iter().enumerate() {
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
    Ok(())
}
