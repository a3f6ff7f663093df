//! `sweep.svg`: the first requested column over the first axis, one line per combination of the
//! other axes' values (axes with a single value are left out of the legend).

use super::spec::Sweep;
use super::table::Row;
use serde_json::Value;
use washboard_error::Error;
use washboard_plot::RGBColor;
use washboard_plot::lines::{LinePlot, Series, Stroke};

/// Colours of the lines, cycled (a colour-blind-safe palette, Okabe–Ito).
const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 0, 0),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 158, 115),
    RGBColor(213, 94, 0),
    RGBColor(0, 114, 178),
    RGBColor(204, 121, 167),
    RGBColor(240, 228, 66),
];

/// The most lines drawn; further combinations of the other axes are left out (the table has
/// them all).
const MAX_LINES: usize = 12;

/// The plot, or `None` when the sweep has no columns. A non-numeric first axis is drawn over the
/// value's position in the axis; failed, missing and non-numeric cells are left out.
pub fn svg(sweep: &Sweep, rows: &[Row]) -> Result<Option<String>, Error> {
    let Some(column) = sweep.columns.first() else {
        return Ok(None);
    };
    let axis = &sweep.axes[0];
    let numeric_axis = axis.values.iter().all(Value::is_number);
    let mut series: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for row in rows {
        // Axes with one value are the same on every line: left out of the labels.
        let others: Vec<String> = row.case.overrides[1..]
            .iter()
            .zip(&sweep.axes[1..])
            .filter(|(_, a)| a.values.len() > 1)
            .map(|((p, v), _)| format!("{p} = {}", super::cases::canonical_json(v)))
            .collect();
        let label = if others.is_empty() {
            column.clone()
        } else {
            others.join(", ")
        };
        let value = &row.case.overrides[0].1;
        let x = if numeric_axis {
            value.as_f64()
        } else {
            axis.values
                .iter()
                .position(|v| v == value)
                .map(|i| i as f64)
        };
        let y = row.columns[0].as_ref().and_then(Value::as_f64);
        let index = match series.iter().position(|(l, _)| *l == label) {
            Some(i) => i,
            None => {
                series.push((label, Vec::new()));
                series.len() - 1
            }
        };
        if let (Some(x), Some(y)) = (x, y) {
            series[index].1.push((x, y));
        }
    }
    let plot = LinePlot {
        title: format!("{column} over {}", axis.path),
        x_label: if numeric_axis {
            axis.path.clone()
        } else {
            format!("{} (position in the axis)", axis.path)
        },
        y_label: column.clone(),
        series: series
            .into_iter()
            .take(MAX_LINES)
            .enumerate()
            .map(|(i, (label, mut points))| {
                points.sort_by(|a, b| a.0.total_cmp(&b.0));
                Series {
                    label,
                    points,
                    stroke: Stroke {
                        color: PALETTE[i % PALETTE.len()],
                        width: 2,
                        dashed: i >= PALETTE.len(),
                    },
                }
            })
            .collect(),
        log_y: false,
        ..Default::default()
    };
    Ok(Some(plot.to_svg()?))
}
