//! The multipass cascade in physical coordinates: `cascade.csv`, `cascade.svg`/`.png` and the
//! summary's `harmonics` block.
//!
//! Harmonic j is the mode of wavelength λ/j [m] of the base wavelength λ (the ring length L on a
//! random or measured road unless `road.profile.wavelength` is given). `cascade.csv` holds every
//! harmonic the campaign tracked (1..=span of `study.track`, [`washboard_plan::track`]): per
//! vehicle `A{j}` (normalised by the initial base amplitude, the reference amplitude û₁ [m]),
//! `A{j}_mm_at_{λ/j}m` = A_j · û₁ · 1000 (absolute [mm]; the header names the wavelength to four
//! digits), `phi{j}` [rad], then each prediction's `A{j}`, difference and `phi{j}`. The plot
//! draws the harmonics the track shows (with `"unstable"` also the final road's dominant
//! harmonic where it lies within the span), each labelled with its wavelength.

use crate::output::{Csv, OutputFile};
use serde_json::{Value, json};
use washboard_campaign::{MultipassResult, Prediction};
use washboard_error::Error;
use washboard_plan::track::Track;
use washboard_plot::cascade::{self, Cascade, wavelength_label};
use washboard_scenario::Scenario;

/// The track of the run of `s` that produced `r` (the plan's, resolved again from the same
/// inputs); harmonics 1..=H of the result where that span does not match (never expected).
pub fn track_of(r: &MultipassResult, s: &Scenario) -> Result<Track, Error> {
    let track = Track::resolve(s, r.short_wave.as_ref(), &r.initial_road)?;
    Ok(if track.span == r.harmonics {
        track
    } else {
        Track::all(r.harmonics, None)
    })
}

/// The harmonics drawn: the track's, with `"unstable"` plus the final road's dominant harmonic
/// (nearest in wavenumber to the final dominant wavelength) where it lies within the span.
pub fn shown(r: &MultipassResult, track: &Track) -> Vec<usize> {
    let dominant = (track.kind == "unstable")
        .then(|| r.metrics.last().map(|m| m.road.dominant_wavelength))
        .flatten()
        .filter(|w| w.is_finite() && *w > 0.0)
        .map(|w| (r.road.wavelength() / w).round() as usize);
    track.with(dominant)
}

/// The reference amplitude û₁ [m]: the initial road's base harmonic, which normalises `A{j}`.
pub fn reference_amplitude(r: &MultipassResult) -> Result<f64, Error> {
    let ring = &r.initial_road;
    let analysis = washboard_spectrum::Analyser::new(ring.len(), ring.ring_wavelengths())
        .and_then(|mut a| a.analyse(ring.samples(), 1))?;
    Ok(analysis.harmonics[0].amplitude)
}

/// Wavelength [m] of harmonic j of the result's base wavelength.
fn wavelength(r: &MultipassResult, j: usize) -> f64 {
    r.road.wavelength() / j as f64
}

/// `cascade.csv` (see the module docs); `reference` is û₁ [m].
pub fn csv(r: &MultipassResult, reference: f64) -> OutputFile {
    let (vehicles, harmonics) = (r.vehicles, r.harmonics);
    let mm = reference * 1000.0;
    let mut header = vec!["vehicle".to_string()];
    header.extend((1..=harmonics).map(|j| format!("A{j}")));
    header.extend(
        (1..=harmonics).map(|j| format!("A{j}_mm_at_{}m", wavelength_label(wavelength(r, j)))),
    );
    header.extend((1..=harmonics).map(|j| format!("phi{j}")));
    let available = available(r);
    for p in &available {
        header.extend((1..=harmonics).map(|j| format!("{}_A{j}", p.name)));
        header.extend((1..=harmonics).map(|j| format!("{}_diff_A{j}", p.name)));
        header.extend((1..=harmonics).map(|j| format!("{}_phi{j}", p.name)));
    }
    let mut csv = Csv::new(header);
    for k in 0..=vehicles {
        let amplitudes = &r.amplitudes[k];
        let mut row = vec![k as f64];
        row.extend(amplitudes);
        row.extend(amplitudes.iter().map(|a| a * mm));
        row.extend(&r.phases[k]);
        for p in &available {
            if let Ok((amps, phs)) = &p.result {
                row.extend(&amps[k]);
                row.extend(amps[k].iter().zip(amplitudes).map(|(a, b)| b - a));
                row.extend(&phs[k]);
            }
        }
        csv.push(row);
    }
    csv.into_file("cascade.csv")
}

fn available(r: &MultipassResult) -> Vec<&Prediction> {
    r.predictions.iter().filter(|p| p.result.is_ok()).collect()
}

/// `cascade.svg` and `cascade.png`: the harmonics `shown`, titled with `name`.
pub fn plot(r: &MultipassResult, name: &str, shown: &[usize]) -> Result<[OutputFile; 2], Error> {
    let shown: Vec<(usize, f64)> = shown.iter().map(|&j| (j, wavelength(r, j))).collect();
    let available = available(r);
    crate::output::svg_and_png(
        "cascade",
        Cascade {
            amplitudes: &r.amplitudes,
            shown: &shown,
            predictions: available
                .iter()
                .filter_map(|p| p.result.as_ref().ok().map(|(a, _)| (p.name, a.as_slice())))
                .map(|(key, a)| (cascade::prediction_name(key, r.harmonics), a))
                .collect(),
            title: &format!("{name}: road harmonics over {} vehicles", r.vehicles),
        }
        .to_svg()?,
    )
}

/// The summary's `harmonics` block: `count` (the span), `track`, `base_wavelength_m`,
/// `reference_amplitude_m`, `shown` (each `harmonic` and `wavelength_m`), with `"unstable"` the
/// `most_unstable_harmonic` and the initial `dominant_harmonic`, for a list each `snapped`
/// wavelength, and the `initial` and `final` rows (normalised amplitudes, phases).
pub fn summary(r: &MultipassResult, track: &Track, shown: &[usize], reference: f64) -> Value {
    let k = r.vehicles;
    let mut out = json!({
        "count": r.harmonics,
        "track": track.kind,
        "base_wavelength_m": r.road.wavelength(),
        "reference_amplitude_m": reference,
        "shown": shown
            .iter()
            .map(|&j| json!({ "harmonic": j, "wavelength_m": wavelength(r, j) }))
            .collect::<Vec<_>>(),
        "initial": { "amplitudes": r.amplitudes[0], "phases": r.phases[0] },
        "final": { "amplitudes": r.amplitudes[k], "phases": r.phases[k] },
    });
    if let Some(j) = track.unstable {
        out["most_unstable_harmonic"] = json!(j);
    }
    if let Some(j) = track.dominant {
        out["dominant_harmonic"] = json!(j);
    }
    if !track.snaps.is_empty() {
        out["snapped"] = track
            .snaps
            .iter()
            .map(|s| {
                json!({ "requested_m": s.requested, "harmonic": s.harmonic,
                        "wavelength_m": s.wavelength })
            })
            .collect();
    }
    out
}
