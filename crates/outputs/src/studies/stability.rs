//! The `stability` study's outputs (see [`washboard_compute::stability`] for what is computed).
//!
//! Summary fields: `results` (`critical_speed`: `{speed [m/s], wavelength [m], frequency
//! [Hz]}` or null, `onset`: `"in_scan"`, `"below_scan"` or `"no_growth"`, and the largest
//! growth of the scan with its speed and wavelength), then `speeds` [m/s], `max_growth` [-]
//! and `wavelength_at_max` [m] (one per speed), `wavelengths` (`ring_modes` or `band`, with
//! their count and range), `singular` (points without a gain).
//!
//! Files: `stability.csv` (long format, speed-major: `speed_m_per_s,wavelength_m,growth`, one
//! row per point) and `stability.svg` + `.png`: the chart, wavelength (log scale) against speed,
//! coloured by the growth rate per pass ln|g| (red grows, blue decays; the colours saturate at
//! the largest |ln|g|| that growth reaches, so the growing region is fully resolved), with the
//! |g| = 1 contour and the critical speed marked.

use super::StudyOutput;
use crate::output::Csv;
use serde_json::{Map, Value, json};
use washboard_compute::stability::{Critical, StabilityResult};
use washboard_error::Error;
use washboard_plot::heatmap::{self, HeatMap, Palette, Scale};

/// The summary fields, files and warnings of a computed stability study.
pub fn outputs(r: &StabilityResult, title: &str) -> Result<StudyOutput, Error> {
    let mut warnings = r.plan_warnings.clone();
    warnings.extend(result_warnings(r));
    let mut summary = Map::new();
    summary.insert("results".into(), results(r));
    summary.insert("speeds".into(), r.speeds.clone().into());
    summary.insert("max_growth".into(), finite_or_null(&r.max_growth));
    summary.insert(
        "wavelength_at_max".into(),
        finite_or_null(&r.wavelength_at_max),
    );
    let (lo, hi) = (r.wavelengths[0], r.wavelengths[r.wavelengths.len() - 1]);
    summary.insert(
        "wavelengths".into(),
        json!({ "kind": if r.ring_modes { "ring_modes" } else { "band" },
                "n": r.wavelengths.len(), "from": lo, "to": hi }),
    );
    summary.insert("singular".into(), r.singular.into());
    let mut csv = Csv::new(["speed_m_per_s", "wavelength_m", "growth"]);
    let nv = r.speeds.len();
    for (iv, &v) in r.speeds.iter().enumerate() {
        for (iw, &w) in r.wavelengths.iter().enumerate() {
            csv.push(vec![v, w, r.growth[iw * nv + iv]]);
        }
    }
    let [svg, png] = crate::output::svg_and_png("stability", chart(r, title)?)?;
    Ok(StudyOutput {
        summary,
        files: vec![csv.into_file("stability.csv"), svg, png],
        warnings,
    })
}

fn finite_or_null(values: &[f64]) -> Value {
    Value::Array(
        values
            .iter()
            .map(|&v| if v.is_finite() { v.into() } else { Value::Null })
            .collect(),
    )
}

/// The headline block: the critical speed and the scan's largest growth.
fn results(r: &StabilityResult) -> Value {
    let (critical, onset) = match r.critical {
        Critical::At {
            speed,
            wavelength,
            frequency,
        } => (
            json!({ "speed": speed, "wavelength": wavelength, "frequency": frequency }),
            "in_scan",
        ),
        Critical::BelowScan => (Value::Null, "below_scan"),
        Critical::NoGrowth => (Value::Null, "no_growth"),
    };
    let best = r
        .max_growth
        .iter()
        .enumerate()
        .filter(|(_, g)| g.is_finite())
        .fold(None, |acc: Option<(usize, f64)>, (i, &g)| match acc {
            Some((_, b)) if b >= g => acc,
            _ => Some((i, g)),
        });
    let largest = best.map_or(
        Value::Null,
        |(i, g)| json!({ "growth": g, "speed": r.speeds[i], "wavelength": r.wavelength_at_max[i] }),
    );
    json!({ "critical_speed": critical, "onset": onset, "largest_growth": largest })
}

/// What the scan cannot tell: an onset outside it, a first mode at the ring's longest.
fn result_warnings(r: &StabilityResult) -> Vec<String> {
    let mut out = Vec::new();
    match r.critical {
        Critical::BelowScan => out.push(format!(
            "some mode grows at every scanned speed: the critical speed lies below study.speed.from = {} m/s (lower it; without relaxation or transport every speed grows)",
            r.speeds[0]
        )),
        Critical::NoGrowth => out.push(format!(
            "no mode grows at any scanned speed up to study.speed.to = {} m/s",
            r.speeds[r.speeds.len() - 1]
        )),
        Critical::At { wavelength, .. } => {
            let longest = r.wavelengths[r.wavelengths.len() - 1];
            if wavelength == longest {
                out.push(format!(
                    "the first mode to grow is the longest scanned ({longest} m){}: the onset may lie at longer waves (lengthen the ring or the band)",
                    if r.ring_modes { ", the ring's length" } else { "" }
                ));
            }
        }
    }
    if r.singular > 0 {
        out.push(format!(
            "{} points lie exactly on an undamped resonance (no gain): null in stability.csv",
            r.singular
        ));
    }
    out
}

/// The end-of-run lines (stderr): the critical speed or why there is none, and the count of
/// warnings; `None` without a `results` block.
pub fn console_lines(summary: &Value) -> Option<Vec<String>> {
    let r = summary.get("results")?;
    let c = &r["critical_speed"];
    let speeds = summary["speeds"].as_array()?;
    let (first, last) = (speeds.first()?, speeds.last()?);
    let mut lines = vec![match r["onset"].as_str() {
        Some("in_scan") => format!(
            "critical speed {:.6} m/s ({:.3} km/h): below it every mode decays; the first mode to grow has wavelength {:.4} m (f* = {:.4} Hz)",
            c["speed"].as_f64()?,
            3.6 * c["speed"].as_f64()?,
            c["wavelength"].as_f64()?,
            c["frequency"].as_f64()?,
        ),
        Some("below_scan") => format!(
            "some mode grows at every scanned speed: the critical speed lies below {first} m/s"
        ),
        _ => format!("no mode grows at any scanned speed ({first} to {last} m/s)"),
    }];
    let warnings = summary["warnings"].as_array().map_or(0, Vec::len);
    if warnings > 0 {
        lines.push(format!("{warnings} warning(s): see summary.json"));
    }
    Some(lines)
}

/// The stability chart (see the module docs).
fn chart(r: &StabilityResult, title: &str) -> Result<String, Error> {
    let log_wavelengths: Vec<f64> = r.wavelengths.iter().map(|w| w.log10()).collect();
    let rates: Vec<f64> = r.growth.iter().map(|g| g.ln()).collect();
    let top = rates
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0_f64, f64::max);
    let limit = if top > 0.0 {
        top
    } else {
        rates
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(0.0_f64, |m, v| m.max(v.abs()))
    };
    let coloured: Vec<f64> = rates
        .iter()
        .map(|&v| {
            if v.is_finite() {
                v.clamp(-limit, limit)
            } else {
                v
            }
        })
        .collect();
    let marker_text;
    let marker = match r.critical {
        Critical::At {
            speed, wavelength, ..
        } => {
            marker_text = format!("v_c = {speed:.4} m/s, λ_c = {wavelength:.3} m");
            Some((speed, wavelength.log10(), marker_text.as_str()))
        }
        _ => None,
    };
    Ok(heatmap::render_svg(&HeatMap {
        x: &r.speeds,
        y: &log_wavelengths,
        values: &coloured,
        contour_values: &rates,
        levels: &[0.0],
        label_every: 1,
        label_prefix: "ln|g| = ",
        x_label: "speed v [m/s]",
        y_label: "log₁₀ wavelength λ [m]",
        title,
        scale: Scale::Continuous {
            label: "ln|g| per pass",
            palette: Palette::Diverging,
        },
        masks: &[],
        nan_label: "no gain (undamped resonance)",
        marker,
    })?)
}
