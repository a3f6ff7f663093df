//! The cascade of the paper's Figs 7–8: the road's harmonic amplitudes A_j over vehicle number
//! k, one line per harmonic on a logarithmic amplitude axis, with each available prediction
//! (linear theory, first-order HB, multi-harmonic HB) in a panel of its own beside the exact
//! cascade: the exact A_j as a wide pale band, the prediction as a dashed line of the same
//! colour, so agreement reads as a dashed line inside its band.
//!
//! The amplitude axis spans whole decades fixed by the data alone ([`DecadeAxis`]), so the same
//! data give the same axis on every run and machine.

use crate::PlotError;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

/// Most decades shown below the top one: amplitudes are normalised by the initial base
/// amplitude, and 10⁻¹⁶ of the largest is round-off in f64 (ε ≈ 2.2·10⁻¹⁶), so nothing below
/// it is information.
pub const RELATIVE_FLOOR_DECADES: i32 = 16;

/// A logarithmic axis from `10^lo` to `10^hi` (whole decades); values below `10^floor` are
/// round-off and not drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DecadeAxis {
    /// Exponent of the lowest decade.
    pub lo: i32,
    /// Exponent of the highest decade (> `lo`).
    pub hi: i32,
    /// Exponent of the round-off cut, `hi − RELATIVE_FLOOR_DECADES` (≤ `lo`).
    pub floor: i32,
}

impl DecadeAxis {
    /// The decades around the positive finite values: `hi = ⌈log10 max⌉`, the round-off cut
    /// `floor = hi − RELATIVE_FLOOR_DECADES`, and `lo = ⌊log10 min⌋` of the values at or above
    /// the cut, at least one decade below `hi`. So values below the cut (round-off, e.g. the
    /// harmonics of a pure cosine road or those a prediction does not have) change nothing, and
    /// zeros and non-finite values do not count; without any positive value the axis is 10⁻¹…10⁰.
    pub fn from_values(values: impl IntoIterator<Item = f64> + Clone) -> Self {
        let positive = |v: &f64| v.is_finite() && *v > 0.0;
        let max = values
            .clone()
            .into_iter()
            .filter(positive)
            .fold(0.0_f64, f64::max);
        if max == 0.0 {
            return Self {
                lo: -1,
                hi: 0,
                floor: -RELATIVE_FLOOR_DECADES,
            };
        }
        let hi = max.log10().ceil() as i32;
        let floor = hi - RELATIVE_FLOOR_DECADES;
        let cut = 10f64.powi(floor);
        let min = values
            .into_iter()
            .filter(|v| positive(v) && *v >= cut)
            .fold(max, f64::min);
        let lo = (min.log10().floor() as i32).clamp(floor, hi - 1);
        Self { lo, hi, floor }
    }

    /// Where an amplitude is drawn: log10 of it; `None` (not drawn) below the axis (only
    /// round-off is), for zero, negative or non-finite amplitudes.
    pub fn position(&self, a: f64) -> Option<f64> {
        let e = a.log10();
        (a.is_finite() && a > 0.0 && e >= f64::from(self.lo)).then_some(e)
    }
}

/// `10` with the exponent in superscript digits, e.g. `10⁻¹⁶`.
pub fn power_of_ten(e: i32) -> String {
    const SUP: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut s = String::from("10");
    if e < 0 {
        s.push('⁻');
    }
    for d in e.unsigned_abs().to_string().bytes() {
        s.push(SUP[usize::from(d - b'0')]);
    }
    s
}

/// A prediction: its legend name and its table (rows vehicles, columns harmonics).
pub type Prediction<'a> = (String, &'a [Vec<f64>]);

/// What to draw: `amplitudes[k][j − 1]` is harmonic j after k vehicles, normalised by the
/// initial base amplitude; each prediction has the same layout. Only the harmonics of `shown`
/// are drawn, each labelled with its wavelength.
#[derive(Debug, Clone)]
pub struct Cascade<'a> {
    /// Exact cascade, rows 0..=K, columns harmonics 1..=H.
    pub amplitudes: &'a [Vec<f64>],
    /// The harmonics drawn: (j, 1-based, at most H; its wavelength [m]), in legend order.
    pub shown: &'a [(usize, f64)],
    /// Predictions: (legend name, table like `amplitudes`); one panel each.
    pub predictions: Vec<Prediction<'a>>,
    /// Caption.
    pub title: &'a str,
}

/// A wavelength [m] for a legend or a column name: four significant digits, trailing zeros
/// dropped (`6.283`, `100`, `0.8`, `5.263`).
pub fn wavelength_label(w: f64) -> String {
    if !w.is_finite() || w <= 0.0 {
        return format!("{w}");
    }
    let decimals = (3 - w.log10().floor() as i32).max(0) as usize;
    let text = format!("{w:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// The legend name of a prediction from its summary key (`linear`, `hb1`, `mhb`).
pub fn prediction_name(key: &str, harmonics: usize) -> String {
    match key {
        "linear" => "linear theory".into(),
        "hb1" => "first-order HB".into(),
        "mhb" => format!("multi-harmonic HB (H = {harmonics})"),
        other => other.into(),
    }
}

/// Colour of the j-th line (1-based; harmonic j where harmonics 1..=H are drawn): the ten-colour qualitative "tab10" palette, darker for
/// j = 11..20 and so on.
pub fn harmonic_color(j: usize) -> RGBColor {
    const TAB10: [(u8, u8, u8); 10] = [
        (31, 119, 180),
        (255, 127, 14),
        (44, 160, 44),
        (214, 39, 40),
        (148, 103, 189),
        (140, 86, 75),
        (227, 119, 194),
        (127, 127, 127),
        (188, 189, 34),
        (23, 190, 207),
    ];
    let (r, g, b) = TAB10[(j.max(1) - 1) % 10];
    let dim = 1.0 / (1.0 + ((j.max(1) - 1) / 10) as f64 * 0.6);
    let f = |c: u8| (f64::from(c) * dim) as u8;
    RGBColor(f(r), f(g), f(b))
}

fn plot_error(e: impl std::fmt::Display) -> PlotError {
    PlotError::Plot {
        what: "plotting the cascade",
        message: e.to_string(),
    }
}

/// Panel height [px].
const PANEL: u32 = 330;
/// Picture width [px] and the legend column's width.
const WIDTH: u32 = 1000;
const LEGEND: u32 = 170;

impl Cascade<'_> {
    /// The amplitude axis shared by every panel: the decades of the exact and predicted values.
    pub fn axis(&self) -> DecadeAxis {
        let columns = |t: &'_ [Vec<f64>]| {
            let shown = self.shown;
            t.iter()
                .flat_map(move |row| shown.iter().filter_map(|(j, _)| row.get(j - 1).copied()))
                .collect::<Vec<f64>>()
        };
        let mut values = columns(self.amplitudes);
        for (_, t) in &self.predictions {
            values.extend(columns(t));
        }
        DecadeAxis::from_values(values)
    }

    /// Renders as SVG text (1000 px wide, 330 px per panel plus the title).
    pub fn to_svg(&self) -> Result<String, PlotError> {
        let rows = self.amplitudes.len();
        let harmonics = self.amplitudes.first().map_or(0, Vec::len);
        if rows == 0 || harmonics == 0 || self.amplitudes.iter().any(|r| r.len() != harmonics) {
            return Err(plot_error("the amplitude table is empty or ragged"));
        }
        if self.shown.is_empty() || self.shown.iter().any(|(j, _)| *j == 0 || *j > harmonics) {
            return Err(plot_error(format!(
                "the harmonics shown must lie in 1..={harmonics}"
            )));
        }
        if let Some((name, _)) = self
            .predictions
            .iter()
            .find(|(_, t)| t.len() != rows || t.iter().any(|r| r.len() != harmonics))
        {
            return Err(plot_error(format!(
                "the {name} table is not {rows} × {harmonics}"
            )));
        }
        let axis = self.axis();
        // One panel per prediction, or one without any.
        let panels: Vec<Option<&Prediction>> = if self.predictions.is_empty() {
            vec![None]
        } else {
            self.predictions.iter().map(Some).collect()
        };
        let height = 40 + PANEL * panels.len() as u32;
        let vehicles = (rows - 1).max(1) as f64;
        let decades = (axis.hi - axis.lo) as usize;
        // Label every decade while they are at least 20 px apart, else every 2nd, 3rd, ...
        let label_step = (decades * 20).div_ceil(PANEL as usize - 80).max(1) as i32;
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (WIDTH, height)).into_drawing_area();
            root.fill(&WHITE).map_err(plot_error)?;
            let root = root
                .titled(self.title, ("sans-serif", 20))
                .map_err(plot_error)?;
            let (plots, legend) = root.split_horizontally(WIDTH - LEGEND);
            for (area, panel) in plots.split_evenly((panels.len(), 1)).iter().zip(&panels) {
                let caption = match panel {
                    Some((name, _)) => format!("exact (bands) and {name} (dashed)"),
                    None => "exact (no prediction for this vehicle)".to_string(),
                };
                let mut chart = ChartBuilder::on(area)
                    .caption(caption, ("sans-serif", 17))
                    .margin(10)
                    .x_label_area_size(40)
                    .y_label_area_size(62)
                    .build_cartesian_2d(0.0..vehicles, f64::from(axis.lo)..f64::from(axis.hi))
                    .map_err(plot_error)?;
                chart
                    .configure_mesh()
                    .y_labels(decades + 1)
                    .y_label_formatter(&|v| {
                        let e = v.round() as i32;
                        if (v - f64::from(e)).abs() < 1e-9 && (e - axis.lo) % label_step == 0 {
                            power_of_ten(e)
                        } else {
                            String::new()
                        }
                    })
                    .x_label_formatter(&|v| format!("{v:.0}"))
                    .x_desc("vehicle k")
                    .y_desc("amplitude A_j / A_1(0)")
                    .axis_desc_style(("sans-serif", 16))
                    .label_style(("sans-serif", 14))
                    .light_line_style(WHITE)
                    .bold_line_style(RGBColor(225, 225, 225))
                    .draw()
                    .map_err(plot_error)?;
                let line = |table: &[Vec<f64>], j: usize| -> Vec<Vec<(f64, f64)>> {
                    // Pieces between undrawn (zero) values.
                    let mut pieces = vec![Vec::new()];
                    for (k, row) in table.iter().enumerate() {
                        match axis.position(row[j - 1]) {
                            Some(y) => pieces.last_mut().unwrap().push((k as f64, y)),
                            None => pieces.push(Vec::new()),
                        }
                    }
                    pieces.retain(|p| !p.is_empty());
                    pieces
                };
                // colours by place in the legend (harmonic j itself when 1..=H are shown)
                for (i, &(j, _)) in self.shown.iter().enumerate() {
                    let band = harmonic_color(i + 1).mix(0.35).stroke_width(6);
                    for piece in line(self.amplitudes, j) {
                        chart
                            .draw_series(LineSeries::new(piece, band))
                            .map_err(plot_error)?;
                    }
                }
                if let Some((_, table)) = panel {
                    for (i, &(j, _)) in self.shown.iter().enumerate() {
                        let dashed = harmonic_color(i + 1).stroke_width(2);
                        for piece in line(table, j) {
                            chart
                                .draw_series(DashedLineSeries::new(piece, 7, 4, dashed))
                                .map_err(plot_error)?;
                        }
                    }
                }
            }
            draw_legend(&legend, self.shown, axis).map_err(plot_error)?;
            root.present().map_err(plot_error)?;
        }
        Ok(svg)
    }
}

/// The legend column: line styles, then one colour per harmonic with its wavelength.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    shown: &[(usize, f64)],
    axis: DecadeAxis,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let font = ("sans-serif", 15).into_font();
    let grey = RGBColor(60, 60, 60);
    let mut y = 50;
    area.draw(&PathElement::new(
        vec![(10, y), (40, y)],
        grey.mix(0.35).stroke_width(6),
    ))?;
    area.draw(&Text::new("exact", (48, y - 7), font.clone()))?;
    y += 22;
    area.draw(&DashedPathElement::new(
        vec![(10, y), (40, y)],
        7,
        4,
        grey.stroke_width(2),
    ))?;
    area.draw(&Text::new("prediction", (48, y - 7), font.clone()))?;
    y += 34;
    area.draw(&Text::new("harmonic j: λ", (10, y - 7), font.clone()))?;
    y += 20;
    // Up to 30 entries fit a one-panel picture; beyond that every n-th is listed.
    let step = shown.len().div_ceil(30).max(1);
    for (i, &(j, w)) in shown.iter().enumerate().step_by(step) {
        let c = harmonic_color(i + 1);
        area.draw(&PathElement::new(vec![(10, y), (40, y)], c.stroke_width(3)))?;
        let text = format!("{j}: {} m", wavelength_label(w));
        area.draw(&Text::new(text, (48, y - 7), font.clone()))?;
        y += 18;
    }
    y += 16;
    let floor = format!("values below {} (round-", power_of_ten(axis.floor));
    area.draw(&Text::new(floor, (10, y), ("sans-serif", 13).into_font()))?;
    area.draw(&Text::new(
        "off) and zeros not drawn",
        (10, y + 14),
        ("sans-serif", 13).into_font(),
    ))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The axis depends on the data's decades only: two different data sets spanning the same
    /// decades get the same axis, and one more decade at the top moves `hi` by exactly one.
    #[test]
    fn decades_depend_on_the_range_only() {
        let a = DecadeAxis::from_values([1.0, 3e-3, 2e-7, 0.0]);
        let b = DecadeAxis::from_values([0.5, 7e-7, 4e-2, f64::NAN]);
        assert_eq!(
            a,
            DecadeAxis {
                lo: -7,
                hi: 0,
                floor: -16
            }
        );
        assert_eq!(a, b);
        assert_eq!(DecadeAxis::from_values([5.0, 2e-7]).hi, 1);
        // Round-off more than 16 decades below the top changes nothing, however small it is.
        let c = DecadeAxis::from_values([4.7, 3e-3, 3e-17, 1e-30]);
        let d = DecadeAxis::from_values([4.7, 3e-3, 8e-25]);
        assert_eq!(c, DecadeAxis::from_values([4.7, 3e-3]));
        assert_eq!(c, d);
        assert_eq!((c.lo, c.hi, c.floor), (-3, 1, -15));
        // Values down to the cut count: 2e-15 is 10^0.3 above the cut 10^-15.
        assert_eq!(DecadeAxis::from_values([4.7, 2e-15]).lo, -15);
        assert_eq!(DecadeAxis::from_values([0.0]).lo, -1);
        assert_eq!(
            DecadeAxis::from_values([1.0]),
            DecadeAxis::from_values([0.5])
        );
        assert_eq!(
            (
                DecadeAxis::from_values([1.0]).lo,
                DecadeAxis::from_values([1.0]).hi
            ),
            (-1, 0)
        );
    }

    #[test]
    fn superscript_exponents() {
        assert_eq!(power_of_ten(-16), "10⁻¹⁶");
        assert_eq!(power_of_ten(0), "10⁰");
        assert_eq!(power_of_ten(2), "10²");
    }

    #[test]
    fn renders_every_panel_and_harmonic() {
        let rows: Vec<Vec<f64>> = (0..=100)
            .map(|k| (1..=10).map(|j| 1.01f64.powi(k) * 10f64.powi(-j)).collect())
            .collect();
        let shown: Vec<(usize, f64)> = (1..=10).map(|j| (j, 8.0 / j as f64)).collect();
        let svg = Cascade {
            amplitudes: &rows,
            shown: &shown,
            predictions: vec![("first-order HB".into(), &rows), ("MHB".into(), &rows)],
            title: "cascade",
        }
        .to_svg()
        .unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("cascade"));
        assert!(svg.contains("first-order HB (dashed)") && svg.contains("MHB (dashed)"));
        assert!(svg.contains("10⁻¹⁰") && svg.contains("10⁰"));
        // every harmonic's legend entry carries its wavelength
        assert!(svg.contains("1: 8 m") && svg.contains("3: 2.667 m") && svg.contains("10: 0.8 m"));
        // A ragged prediction is an error, not a panic.
        let short = &rows[..3];
        assert!(
            Cascade {
                amplitudes: &rows,
                shown: &shown,
                predictions: vec![("x".into(), short)],
                title: "t"
            }
            .to_svg()
            .is_err()
        );
        // a harmonic the table does not hold is an error too
        assert!(
            Cascade {
                amplitudes: &rows,
                shown: &[(11, 1.0)],
                predictions: vec![],
                title: "t"
            }
            .to_svg()
            .is_err()
        );
    }

    /// Only the harmonics shown set the axis: a column far below them changes nothing.
    #[test]
    fn only_shown_harmonics_are_drawn() {
        let rows = vec![vec![1.0, 1e-12, 0.5]; 3];
        let cascade = |shown: &[(usize, f64)]| {
            Cascade {
                amplitudes: &rows,
                shown,
                predictions: vec![],
                title: "t",
            }
            .axis()
        };
        assert_eq!(cascade(&[(1, 1.0), (3, 0.3)]).lo, -1);
        assert_eq!(cascade(&[(1, 1.0), (2, 0.5)]).lo, -12);
    }

    #[test]
    fn wavelength_labels_have_four_digits() {
        assert_eq!(wavelength_label(std::f64::consts::TAU), "6.283");
        assert_eq!(wavelength_label(100.0), "100");
        assert_eq!(wavelength_label(100.0 / 19.0), "5.263");
        assert_eq!(wavelength_label(0.8), "0.8");
        assert_eq!(wavelength_label(12345.0), "12345");
    }
}
