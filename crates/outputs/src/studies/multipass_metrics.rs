//! The multipass study's per-pass engineering outputs, beside the harmonic cascade:
//! `passes.csv` (one row per road state: the initial road, then after each vehicle),
//! `metrics.svg`, `spectrum.csv` (pass × third-octave band PSD, with the dominant and the
//! linear theory's most unstable wavelength) and `spectrum.svg`. Definitions: see
//! [`washboard_campaign::metrics`].

use crate::output::{OutputFile, write_number};
use std::fmt::Write as _;
use washboard_campaign::MultipassResult;
use washboard_error::Error;
use washboard_plot::spectrum::SpectrumPlot;

/// A CSV row: the vehicle, its speed, a text column `class`, then numbers (numbers as
/// [`write_number`] writes them; a missing value is empty).
fn row(out: &mut String, class: &str, vehicle: usize, speed: Option<f64>, after: &[Option<f64>]) {
    write_number(out, vehicle as f64);
    out.push(',');
    if let Some(v) = speed {
        write_number(out, v);
    }
    let _ = write!(out, ",{class}");
    for v in after {
        out.push(',');
        if let Some(v) = v {
            write_number(out, *v);
        }
    }
    out.push('\n');
}

/// The linear theory's most unstable wavelength [m] (from the short-wave report), if any.
pub fn most_unstable_wavelength(r: &MultipassResult) -> Option<f64> {
    r.short_wave
        .as_ref()
        .map(|s| std::f64::consts::TAU / s.wavenumber)
}

/// `passes.csv`: row 0 the initial road (its load columns empty), row k the road after
/// vehicle k and that vehicle's lap: the road's metrics, then the lap's measured growth `V` and
/// phase change Δε [rad] of the base, its run-in laps, integration steps, events, residual,
/// untracked energy fraction, the smallest wheel contact force [N] and the clamped loads. `speed`
/// and `class` are the vehicle's: with traffic the
/// pass's class name and drawn speed (the initial row's speed is then empty and its class
/// `initial`); without, the one vehicle's speed and type on every row. With flights (see
/// `MultipassResult::flight_columns`) three flight columns follow; with pass scaling (M > 1) a column
/// `represented_passes` gives k·M (left out for M = 1, so those files stay as they were), and a
/// last column `transient` (1/0) where any passage was transient.
fn passes_csv(r: &MultipassResult, class: &str) -> String {
    let scaled = r.deposition.passes_per_vehicle > 1;
    let mut out = String::from(
        "vehicle,speed,class,iri_m_per_km,rms_m,settlement_m,dynamic_load_coefficient,min_contact_force_n,max_contact_force_n,lift_off_fraction,dominant_wavelength_m,base_growth_v,base_phase_change_rad,laps,steps,events,residual,untracked_fraction,wheel_min_contact_force_n,clamped_loads",
    );
    // the flight columns (unilateral contact with wheels or flights; see
    // `MultipassResult::flight_columns`): flights summed over the wheels, the smallest contact
    // fraction and the longest flight [s] of the lap
    let flights = r.flight_columns;
    if flights {
        out.push_str(",flights,contact_fraction,longest_flight_s");
    }
    if scaled {
        out.push_str(",represented_passes");
    }
    // a `transient` column (1 for a transient passage, 0 for a periodic one) where any passage
    // was transient (`solver.passage`), so the files of runs without them stay as they were
    let transient = !r.transient_vehicles.is_empty();
    out.push_str(if transient { ",transient\n" } else { "\n" });
    let represented =
        |vehicle: usize| scaled.then_some(Some((vehicle * r.deposition.passes_per_vehicle) as f64));
    let no_flights: &[Option<f64>] = if flights { &[None, None, None] } else { &[] };
    let m0 = &r.initial_metrics;
    row(
        &mut out,
        "initial",
        0,
        r.traffic.is_none().then_some(r.speed),
        &[
            Some(m0.iri),
            Some(m0.rms),
            Some(m0.settlement),
            None,
            None,
            None,
            None,
            Some(m0.dominant_wavelength),
        ]
        .into_iter()
        .chain([None; 9])
        .chain(no_flights.iter().copied())
        .chain(represented(0))
        .chain(transient.then_some(None))
        .collect::<Vec<_>>(),
    );
    for ((p, m), v) in r.passes.iter().zip(&r.metrics).zip(&r.per_pass) {
        let (class, speed) = match &r.traffic {
            Some(t) => (t.class_name(p.vehicle), t.sequence[p.vehicle - 1].speed),
            None => (class, r.speed),
        };
        row(
            &mut out,
            class,
            p.vehicle,
            Some(speed),
            &[
                Some(m.road.iri),
                Some(m.road.rms),
                Some(m.road.settlement),
                Some(p.dynamic_load_coefficient),
                Some(m.contact.min),
                Some(m.contact.max),
                Some(m.contact.lift_off_fraction),
                Some(m.road.dominant_wavelength),
                Some(v.v),
                Some(v.delta_eps),
                Some(p.laps as f64),
                Some(p.steps as f64),
                Some(p.events as f64),
                Some(p.residual),
                Some(p.untracked_fraction),
                Some(p.min_contact_force),
                Some(p.clamped_loads as f64),
            ]
            .into_iter()
            .chain(
                flights
                    .then_some([
                        Some(p.flights as f64),
                        Some(p.contact_fraction),
                        Some(p.longest_flight),
                    ])
                    .into_iter()
                    .flatten(),
            )
            .chain(represented(p.vehicle))
            .chain(transient.then_some(Some(f64::from(u8::from(p.transient)))))
            .collect::<Vec<_>>(),
        );
    }
    out
}

/// The summary's `deposition` block: the load basis, decay, pass scaling (with its error
/// estimate), clamped total loads and the mean settlement beside its momentum prediction.
pub fn deposition_json(d: &washboard_campaign::deposition::DepositionReport) -> serde_json::Value {
    use serde_json::json;
    let per_pass = |s: f64| {
        if d.represented_passes > 0 {
            s / d.represented_passes as f64
        } else {
            0.0
        }
    };
    let mut out = json!({
        "load": d.load.name(),
        "decay_exponent": d.decay,
        "passes_per_vehicle": d.passes_per_vehicle,
        "represented_passes": d.represented_passes,
        "static_load": d.static_load,
        "mean_settlement": {
            "final": d.settlement,
            "per_represented_pass": per_pass(d.settlement),
            "momentum_prediction": d.predicted_settlement,
            "prediction": "linear law: p·(sum of the static wheel loads)·(sum of the passes' decay weights) on the total load, 0 on the dynamic load (the lap's mean force is the weight); exact for point contact while nothing is clamped",
        },
        "clamped_total_loads": { "samples": d.clamped_samples, "passes": d.clamped_passes },
    });
    match &d.scaling {
        Some(Ok(e)) => {
            out["scaling_error"] = json!({
                "max_change": e.max_change,
                "wavelength": e.wavelength,
                "per_step": e.per_step,
                "total": e.total,
                "base_change": e.base_change,
                "base_total": e.base_total,
                "estimate": "K·M(M-1)|g-1|²/2 relative, |g-1| = |p G f²| the largest per-pass change of a resolved wavenumber (linear part of the vehicle)",
            });
        }
        Some(Err(why)) => out["scaling_error"] = json!({ "error": why.to_string() }),
        None => {}
    }
    out
}

/// `spectrum.csv`: per road state, the dominant and the most unstable wavelength, then the
/// PSD [m³] of each third-octave band (column `psd_<centre cycles/m>`; empty: no FFT bin).
fn spectrum_csv(r: &MultipassResult) -> String {
    let mut out = String::from("vehicle,dominant_wavelength_m,most_unstable_wavelength_m");
    for c in &r.band_centres {
        let _ = write!(out, ",psd_{c:.6}");
    }
    out.push('\n');
    let unstable = most_unstable_wavelength(r).unwrap_or(f64::NAN);
    let rows = std::iter::once(&r.initial_metrics).chain(r.metrics.iter().map(|m| &m.road));
    for (k, m) in rows.enumerate() {
        write_number(&mut out, k as f64);
        for v in [m.dominant_wavelength, unstable] {
            out.push(',');
            write_number(&mut out, v);
        }
        for v in &m.bands {
            out.push(',');
            if let Some(v) = v {
                write_number(&mut out, *v);
            }
        }
        out.push('\n');
    }
    out
}

/// `roads.csv`: x [m], then the road [m] initially (`u_0`) and after every snapshot vehicle k
/// (`u_k`); `None` without `study.snapshot_every`.
fn roads_csv(r: &MultipassResult) -> Option<String> {
    r.snapshot_every?;
    let mut out = String::from("x,u_0");
    for (k, _) in &r.snapshots {
        let _ = write!(out, ",u_{k}");
    }
    out.push('\n');
    for (i, u0) in r.initial_road.samples().iter().enumerate() {
        write_number(&mut out, r.initial_road.position(i));
        out.push(',');
        write_number(&mut out, *u0);
        for (_, u) in &r.snapshots {
            out.push(',');
            write_number(&mut out, u[i]);
        }
        out.push('\n');
    }
    Some(out)
}

/// The summary's `stopped` field: which `study.stop` condition ended the run, after which
/// vehicle, its threshold and the value that crossed it.
pub fn stopped_json(r: &MultipassResult) -> Option<serde_json::Value> {
    r.stopped.map(|s| {
        serde_json::json!({
            "condition": s.condition,
            "vehicle": s.vehicle,
            "threshold": s.threshold,
            "value": s.value,
            "planned_vehicles": r.planned_vehicles,
        })
    })
}

/// The files of the per-pass metrics (and `roads.csv` with snapshots); `name` titles the plots, `class` names the vehicle.
pub fn files(r: &MultipassResult, name: &str, class: &str) -> Result<Vec<OutputFile>, Error> {
    let roads: Vec<_> = std::iter::once(&r.initial_metrics)
        .chain(r.metrics.iter().map(|m| &m.road))
        .collect();
    let series = |f: &dyn Fn(&washboard_campaign::metrics::RoadMetrics) -> f64| -> Vec<f64> {
        roads.iter().map(|m| f(m)).collect()
    };
    let metrics = super::multipass_panels::svg(r, name)?;
    let wavelengths: Vec<f64> = r.band_centres.iter().map(|c| 1.0 / c).collect();
    let psd: Vec<Vec<Option<f64>>> = roads.iter().map(|m| m.bands.clone()).collect();
    let dominant = series(&|m| m.dominant_wavelength);
    let spectrum = SpectrumPlot {
        title: &format!("{name}: third-octave road PSD per pass"),
        wavelengths: &wavelengths,
        psd: &psd,
        dominant: &dominant,
        most_unstable: most_unstable_wavelength(r),
    }
    .to_svg()?;
    let mut files = vec![OutputFile::text("passes.csv", passes_csv(r, class))];
    files.extend(crate::output::svg_and_png("metrics", metrics)?);
    files.push(OutputFile::text("spectrum.csv", spectrum_csv(r)));
    files.extend(crate::output::svg_and_png("spectrum", spectrum)?);
    files.extend(roads_csv(r).map(|text| OutputFile::text("roads.csv", text)));
    Ok(files)
}
