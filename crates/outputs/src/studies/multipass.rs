//! The `multipass` study's outputs: K vehicles drive one after another over a periodic road
//! ring, each deforming it (the paper's Figs 7–8). The computation is the campaign
//! ([`washboard_campaign`]) on the plan ([`washboard_plan::MultipassPlan`]); this file writes its
//! typed result ([`MultipassResult`]) as the summary fields and files.
//!
//! Files: `cascade.csv` (per vehicle: A_j, A_j in mm, φ_j, each available prediction's A_j,
//! its difference and its φ_j; see [`super::multipass_cascade`]), `cascade.svg`,
//! `road_final.csv` (x, u); the CLI adds the checkpoint
//! (`checkpoint.json`, `checkpoint_rows.jsonl`, see [`crate::checkpoint`]).

use super::StudyOutput;
use super::multipass_cascade as cascade;
use crate::output::OutputFile;
use serde_json::{Value, json};
use washboard_campaign::{MultipassResult, Numerics};
use washboard_error::Error;
use washboard_plan::ShortWave;
use washboard_scenario::Scenario;

pub use crate::checkpoint::CHECKPOINT;
pub use washboard_campaign::PassRecord;

/// The summary fields and files of a multipass result of the scenario `s` (its name titles the
/// plots, its `study.track` picks the harmonics shown).
pub fn outputs(r: &MultipassResult, s: &Scenario) -> Result<StudyOutput, Error> {
    let name = s.name.as_str();
    let track = cascade::track_of(r, s)?;
    let shown = cascade::shown(r, &track);
    let reference = cascade::reference_amplitude(r)?;
    let csv = cascade::csv(r, reference);
    let [svg, png] = cascade::plot(r, name, &shown)?;
    let road_csv = washboard_road::io::format_csv(&washboard_road::io::Profile::from_ring(&r.road));

    let mut summary = serde_json::Map::new();
    // Per-vehicle rows live in cascade.csv and passes.csv; the summary keeps the ends.
    summary.insert(
        "harmonics".into(),
        cascade::summary(r, &track, &shown, reference),
    );
    summary.insert(
        "first_pass".into(),
        json!(
            r.per_pass
                .first()
                .map(|c| json!({ "V": c.v, "delta_eps": c.delta_eps }))
        ),
    );
    if let Some(short_wave) = &r.short_wave {
        summary.insert(
            "short_wave".into(),
            short_wave_json(short_wave, r.numerics.patch),
        );
    }
    if let Some(t) = &r.traffic {
        super::multipass_traffic::insert(&mut summary, t);
    }
    summary.insert("status".into(), json!(status(r)));
    summary.insert("results".into(), super::multipass_results::results(r));
    if let Some(f) = &r.failure {
        summary.insert(
            "failure".into(),
            json!({
                "reason": f.reason,
                "failed_vehicle": f.failed_vehicle,
                "last_good_vehicle": f.last_good_vehicle,
                "resume": "run again with --resume to continue from the checkpoint",
            }),
        );
    }
    summary.insert("lift_off_passes".into(), json!(r.lift_off_vehicles.len()));
    if !r.transient_vehicles.is_empty() {
        summary.insert(
            "transient_passages".into(),
            json!({ "count": r.transient_vehicles.len() }),
        );
    }
    summary.insert("predictions".into(), predictions_json(r));
    summary.insert("numerics".into(), numerics_json(&r.numerics));
    summary.insert("spectrum".into(), spectrum_json(r));
    summary.insert(
        "deposition".into(),
        super::multipass_metrics::deposition_json(&r.deposition),
    );
    if let Some(stopped) = super::multipass_metrics::stopped_json(r) {
        summary.insert("stopped".into(), stopped);
    }
    let mut files = vec![csv, svg, png, OutputFile::text("road_final.csv", road_csv)];
    files.extend(super::multipass_metrics::files(r, name, &r.class)?);
    files.extend(super::road_crg::files(r, name)?);
    Ok(StudyOutput {
        summary,
        files,
        warnings: r
            .warnings
            .iter()
            .cloned()
            .chain(super::multipass_results::unresolved_warning(r))
            .chain(super::multipass_results::stop_met_initially_warning(r))
            .collect(),
    })
}

/// Each prediction's final amplitudes, phases and difference to the numerics (last vehicle),
/// or why there is none.
fn predictions_json(r: &MultipassResult) -> Value {
    let vehicles = r.vehicles;
    let mut predictions = serde_json::Map::new();
    for p in &r.predictions {
        let value = match &p.result {
            Ok((amps, phs)) => {
                let diff: Vec<f64> = amps[vehicles]
                    .iter()
                    .zip(&r.amplitudes[vehicles])
                    .map(|(a, b)| b - a)
                    .collect();
                json!({ "final_amplitudes": amps[vehicles], "final_phases": phs[vehicles],
                    "final_difference": diff })
            }
            Err(reason) => json!({ "error": reason.to_string() }),
        };
        predictions.insert(p.name.into(), value);
    }
    Value::Object(predictions)
}

/// The short-wave report: the largest growth factor per pass over the ring's modes, where it
/// lies, and the law it was computed with (`patch`: a contact patch, else point contact).
fn short_wave_json(s: &ShortWave, patch: bool) -> Value {
    json!({
        "max_growth_factor": s.max_growth_factor,
        "wavenumber": s.wavenumber,
        "wavelength": std::f64::consts::TAU / s.wavenumber,
        "bin": s.bin,
        "at_nyquist": s.at_nyquist,
        "base_growth_factor": s.base_growth_factor,
        "law": if patch {
            "linear part of the vehicle (bilinear, friction, cubic terms dropped), |1 + p G(k) sinc(k a/2)^2|"
        } else {
            "linear part of the vehicle (bilinear, friction, cubic terms dropped), |1 + p G(k) sinc(k dx/2)| (point contact: the cell-mean load window)"
        },
    })
}

/// How the run computed: driver, interpolation, road load, ring and work totals, and where the
/// exact path's event search split each half knot interval (reported only then).
fn numerics_json(n: &Numerics) -> Value {
    let mut numerics = json!({
        "driver": n.driver,
        "interpolation": "periodic C2 cubic spline through the samples (as seen through the contact patch)",
        "road_load": if n.patch {
            "mean wheel force while the contact patch [x_i - a/2, x_i + a/2] covers sample i (exact, from momentum)"
        } else {
            "mean wheel force while the wheel crosses cell [x_i - dx/2, x_i + dx/2] (exact, from momentum)"
        },
        "load_window": n.load_window,
        "samples": n.samples,
        "spacing": n.spacing,
        "total_steps": n.total_steps,
        "total_events": n.total_events,
        "max_residual": n.max_residual,
    });
    if let Some(pieces) = n.exact_subintervals
        && pieces > 1
    {
        numerics["exact_subintervals"] = json!({
            "per_half_interval": pieces,
            "why": "a half knot interval lasts longer than half the shortest damped half period of the car: it is split so that the event search sees at most one sign change of the relative acceleration per piece (the result stays exact)",
        });
    }
    numerics
}

/// The spectrum's bands, the dominant wavelength before and after, the most unstable one.
fn spectrum_json(r: &MultipassResult) -> Value {
    json!({
        "bands": "third octave, base 2, referred to 1 cycle/m (spectrum.csv)",
        "dominant_wavelength": {
            "initial": r.initial_metrics.dominant_wavelength,
            "final": r.metrics.last().map(|m| m.road.dominant_wavelength),
        },
        "most_unstable_wavelength": super::multipass_metrics::most_unstable_wavelength(r),
    })
}

/// The run's status: `failed` (an error after `last_good_vehicle`), `stopped` (a `study.stop`
/// condition ended it) or `completed`.
pub fn status(r: &MultipassResult) -> &'static str {
    if r.failure.is_some() {
        "failed"
    } else if r.stopped.is_some() {
        "stopped"
    } else {
        "completed"
    }
}
