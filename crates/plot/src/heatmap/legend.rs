//! The heat map's side column and labels: the colour bar, the class legend and the number
//! formatting of the contour labels.

use super::*;

pub(super) fn digits(n: usize) -> usize {
    n.to_string().len()
}

/// A continuous colour bar in the side column: one rectangle per pixel row (no seams).
pub(super) fn colour_bar<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    side: &DrawingArea<DB, Shift>,
    label: &str,
    vmin: f64,
    vmax: f64,
    color: &dyn Fn(f64) -> RGBColor,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let mut cb = ChartBuilder::on(side)
        .margin_top(40)
        .margin_bottom(57)
        .margin_right(12)
        .caption(label, ("sans-serif", 17))
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..1.0, vmin..vmax)?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(6)
        .label_style(("sans-serif", 15))
        .draw()?;
    let (px, py) = cb.plotting_area().get_pixel_range();
    let rows = (py.end - py.start).max(1);
    for r in 0..rows {
        // Pixel row r (from the top) shows the value at its centre.
        let t = 1.0 - (f64::from(r) + 0.5) / f64::from(rows);
        let c = color(vmin + t * (vmax - vmin));
        root.draw(&Rectangle::new(
            [(px.start, py.start + r), (px.end, py.start + r + 1)],
            c.filled(),
        ))?;
    }
    Ok(())
}

/// The discrete legend of a class map: a box, the class's label and its count per class.
pub(super) fn class_legend<DB: DrawingBackend>(
    side: &DrawingArea<DB, Shift>,
    entries: &[(&str, RGBColor, usize)],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let style =
        TextStyle::from(("sans-serif", 15).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    let mut y = 70;
    for (label, c, n) in entries {
        side.draw(&Rectangle::new([(6, y - 10), (30, y + 10)], c.filled()))?;
        side.draw(&Rectangle::new([(6, y - 10), (30, y + 10)], BLACK.mix(0.6)))?;
        side.draw(&Text::new(label.to_string(), (36, y - 6), style.clone()))?;
        side.draw(&Text::new(
            if *n == 1 {
                "1 point".to_string()
            } else {
                format!("{n} points")
            },
            (36, y + 9),
            ("sans-serif", 13)
                .into_font()
                .color(&RGBColor(90, 90, 90))
                .pos(Pos::new(HPos::Left, VPos::Center)),
        ))?;
        y += 40;
    }
    Ok(())
}

/// A level's label without trailing zeros (`1.05`, `2`, `-0.5`).
pub(super) fn trim(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}
