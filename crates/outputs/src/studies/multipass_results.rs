//! The headline `results` block of a multipass summary: what the run is for, in the units an
//! engineer reads (IRI in m/km, RMS and settlement in mm, wavelengths in m, drift in m per pass),
//! each computed here once from the result's per-pass rows (the same rows `passes.csv` holds), so
//! the summary stays small however many vehicles ran and every field is a sweep column
//! (`results.iri_m_per_km.final`, …).
//!
//! Definitions:
//! - `iri_m_per_km`: `initial` (the initial road), `final` (after the last vehicle), `max` and the
//!   vehicle `max_at` where it was largest (0 = the initial road);
//! - `iri_first_reached`: per reference level L [m/km] the first vehicle after which the IRI is
//!   ≥ L (0 where the initial road already is; `null` where never), keyed by the level (`"4"`).
//!   The levels are [`IRI_LEVELS`], and under the key `stop` the `study.stop.iri` threshold
//!   where one is given (a key without a dot, so that `results.iri_first_reached.stop` is a
//!   sweep column whatever the threshold);
//! - `rms_mm` (`initial`, `final`), `mean_settlement_mm` (final; positive down);
//! - `dominant_wavelength_m` (`initial`, `final`): the FFT bin carrying the most variance;
//! - `most_unstable`: the linear theory's fastest-growing ring mode (`wavelength_m`,
//!   `growth_per_pass`) and `resolved`: false where it lies at the ring's longest mode (the ring
//!   is too short to tell where the growth peaks) or at the Nyquist wavenumber (the sample
//!   scale);
//! - `drift_m_per_pass`: the base harmonic's crests move by `−Δε/Ω_w` per pass (the crest of
//!   `u = A cos(Ω_w x + φ)` lies at `x = −φ/Ω_w`), averaged over the passes where its phase is
//!   defined; positive in the driving direction;
//! - `first_lift_off_vehicle`, `min_contact_fraction` (the smallest fraction of a lap a wheel
//!   was on the road), `transient_passages` (count).

use serde_json::{Value, json};
use washboard_campaign::MultipassResult;

/// Reference IRI levels [m/km] whose first crossing is reported: the bounds of the World Bank
/// roughness scale's classes (Sayers, Gillespie & Paterson, World Bank Technical Paper 46, 1986:
/// new pavements below 2, older pavements 2–6, maintained unpaved roads 3–12, rough unpaved
/// roads above 12 to 20 m/km).
pub const IRI_LEVELS: &[f64] = &[2.0, 4.0, 6.0, 8.0, 12.0, 16.0, 20.0];

/// The `results` block of `r` (see the module docs).
pub fn results(r: &MultipassResult) -> Value {
    let iri: Vec<f64> = std::iter::once(r.initial_metrics.iri)
        .chain(r.metrics.iter().map(|m| m.road.iri))
        .collect();
    let (max_at, max) =
        iri.iter()
            .copied()
            .enumerate()
            .fold((0, f64::NEG_INFINITY), |best, (k, v)| {
                if v > best.1 { (k, v) } else { best }
            });
    let first = |level: f64| json!(iri.iter().position(|&v| v >= level));
    let mut first_reached: serde_json::Map<String, Value> = IRI_LEVELS
        .iter()
        .map(|&level| (level_key(level), first(level)))
        .collect();
    if let Some(stop) = r.stop_iri {
        first_reached.insert("stop".into(), first(stop));
    }
    let last = r.metrics.last().map(|m| &m.road);
    let road = &r.road;
    let most_unstable = r.short_wave.as_ref().map(|s| {
        json!({
            "wavelength_m": std::f64::consts::TAU / s.wavenumber,
            "growth_per_pass": s.max_growth_factor,
            "resolved": s.bin > 1 && !s.at_nyquist,
        })
    });
    let phase_changes: Vec<f64> = r
        .per_pass
        .iter()
        .map(|c| c.delta_eps)
        .filter(|d| d.is_finite())
        .collect();
    let drift = (!phase_changes.is_empty()).then(|| {
        -phase_changes.iter().sum::<f64>() / phase_changes.len() as f64 / road.wavenumber()
    });
    json!({
        "vehicles": r.vehicles,
        "iri_m_per_km": {
            "initial": iri[0],
            "final": iri[iri.len() - 1],
            "max": max,
            "max_at": max_at,
        },
        "iri_first_reached": first_reached,
        "rms_mm": {
            "initial": 1e3 * r.initial_metrics.rms,
            "final": last.map(|m| 1e3 * m.rms),
        },
        "mean_settlement_mm": last.map(|m| 1e3 * m.settlement),
        "dominant_wavelength_m": {
            "initial": r.initial_metrics.dominant_wavelength,
            "final": last.map(|m| m.dominant_wavelength),
        },
        "most_unstable": most_unstable,
        "drift_m_per_pass": drift,
        "first_lift_off_vehicle": r.lift_off_vehicles.first(),
        "min_contact_fraction": r.passes.iter().map(|p| p.contact_fraction).fold(1.0, f64::min),
        "transient_passages": r.transient_vehicles.len(),
    })
}

/// The key of an IRI level of [`IRI_LEVELS`]: its value in m/km, shortest form (`"4"`).
fn level_key(level: f64) -> String {
    format!("{level}")
}

/// The warning for a most unstable wavelength the ring cannot resolve, with the fix.
pub fn unresolved_warning(r: &MultipassResult) -> Option<String> {
    let s = r.short_wave.as_ref()?;
    let wavelength = std::f64::consts::TAU / s.wavenumber;
    (s.bin == 1).then(|| {
        format!(
            "the linear theory's most unstable wavelength is the ring's longest mode ({wavelength} m = the ring length): the ring is too short to show where the growth peaks, so this is not a physical wavelength; lengthen the ring (road.length, or road.ring_wavelengths) until the peak lies inside it"
        )
    })
}

/// The warning for a `study.stop.iri` threshold the initial road already meets: the run then
/// stops after its first vehicle, which is never what was meant.
pub fn stop_met_initially_warning(r: &MultipassResult) -> Option<String> {
    let threshold = r.stop_iri?;
    let initial = r.initial_metrics.iri;
    (initial >= threshold).then(|| {
        format!(
            "study.stop.iri = {threshold} m/km is already met by the initial road (IRI {initial} m/km): the run stopped after vehicle 1; raise the threshold above the initial IRI"
        )
    })
}

/// A few lines for the end of a run (stderr): the headline numbers before → after, why the
/// run stopped, and the count of warnings; `None` where the summary has no `results` block.
pub fn console_lines(summary: &Value) -> Option<Vec<String>> {
    let r = summary.get("results")?;
    let number = |v: &Value| v.as_f64().map_or("—".to_string(), |x| format!("{x:.4}"));
    let iri = &r["iri_m_per_km"];
    let mut lines = vec![
        format!(
            "{} vehicles: IRI {} → {} m/km (max {} after vehicle {}), RMS {} → {} mm, mean settlement {} mm",
            r["vehicles"],
            number(&iri["initial"]),
            number(&iri["final"]),
            number(&iri["max"]),
            iri["max_at"],
            number(&r["rms_mm"]["initial"]),
            number(&r["rms_mm"]["final"]),
            number(&r["mean_settlement_mm"]),
        ),
        format!(
            "dominant wavelength {} → {} m; most unstable {} m ({} per pass{})",
            number(&r["dominant_wavelength_m"]["initial"]),
            number(&r["dominant_wavelength_m"]["final"]),
            number(&r["most_unstable"]["wavelength_m"]),
            number(&r["most_unstable"]["growth_per_pass"]),
            if r["most_unstable"]["resolved"] == json!(false) {
                ", not resolved by the ring"
            } else {
                ""
            },
        ),
    ];
    lines.push(match summary["status"].as_str() {
        Some("stopped") => format!(
            "stopped by study.stop.{} at vehicle {} ({} ≥ {})",
            summary["stopped"]["condition"].as_str().unwrap_or("?"),
            summary["stopped"]["vehicle"],
            number(&summary["stopped"]["value"]),
            number(&summary["stopped"]["threshold"]),
        ),
        Some("failed") => format!(
            "failed at vehicle {} (the {} vehicles before it are written)",
            summary["failure"]["failed_vehicle"], summary["failure"]["last_good_vehicle"]
        ),
        _ => "completed".to_string(),
    });
    let warnings = summary["warnings"].as_array().map_or(0, Vec::len);
    if warnings > 0 {
        lines.push(format!("{warnings} warning(s): see summary.json"));
    }
    Some(lines)
}
