//! The summary's `results` block: every headline number equals its own computation from the
//! CSV files of the same run (`passes.csv`, `cascade.csv`), written here independently.

use serde_json::{Value, json};
use std::path::PathBuf;
use washboard::runner::{RunOptions, run};
use washboard::scenario::from_value;

fn out_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("washboard-head-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

use crate::csv_table::columns;

fn close(a: f64, b: f64, what: &str) {
    // the CSVs hold the shortest round-trip form of the same f64s: equal to the last bit, and
    // the unit conversions (×1e3) add at most one rounding
    assert!(
        (a - b).abs() <= 4.0 * f64::EPSILON * a.abs().max(b.abs()),
        "{what}: {a} vs {b}"
    );
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("a number: {v}"))
}

#[test]
fn every_headline_number_equals_its_computation_from_the_csvs() {
    let path = format!(
        "{}/scenarios/fig7-bilinear.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    v["study"]["vehicles"] = json!(40);
    let wavelength = v["road"]["profile"]["wavelength"].as_f64().unwrap();
    let s = from_value(v, "fig7").unwrap();
    let dir = out_dir("fig7");
    let report = run(
        &s,
        &RunOptions {
            out: Some(dir.clone()),
            ..Default::default()
        },
    )
    .unwrap();
    let r = &report.summary["results"];
    assert_eq!(report.summary["status"], "completed");
    let passes = columns(&dir.join("passes.csv"));
    let iri = &passes["iri_m_per_km"];
    assert_eq!(r["vehicles"], json!(iri.len() - 1));
    close(f(&r["iri_m_per_km"]["initial"]), iri[0], "initial IRI");
    close(
        f(&r["iri_m_per_km"]["final"]),
        iri[iri.len() - 1],
        "final IRI",
    );
    let (max_at, max) = iri
        .iter()
        .enumerate()
        .fold((0, f64::MIN), |b, (k, &x)| if x > b.1 { (k, x) } else { b });
    close(f(&r["iri_m_per_km"]["max"]), max, "max IRI");
    assert_eq!(r["iri_m_per_km"]["max_at"], json!(max_at));
    for (level, first) in r["iri_first_reached"].as_object().unwrap() {
        // the levels' keys are their values in m/km (this run has no `stop`)
        let level: f64 = level.parse().unwrap();
        assert_eq!(
            *first,
            json!(iri.iter().position(|&x| x >= level)),
            "level {level}"
        );
    }
    let rms = &passes["rms_m"];
    close(f(&r["rms_mm"]["initial"]), 1e3 * rms[0], "initial RMS");
    close(
        f(&r["rms_mm"]["final"]),
        1e3 * rms[rms.len() - 1],
        "final RMS",
    );
    let settlement = &passes["settlement_m"];
    close(
        f(&r["mean_settlement_mm"]),
        1e3 * settlement[settlement.len() - 1],
        "settlement",
    );
    let dominant = &passes["dominant_wavelength_m"];
    close(
        f(&r["dominant_wavelength_m"]["initial"]),
        dominant[0],
        "dominant",
    );
    close(
        f(&r["dominant_wavelength_m"]["final"]),
        dominant[dominant.len() - 1],
        "dominant final",
    );
    // the base harmonic's phase per row of cascade.csv, its wrapped change per pass, and the
    // crest's move −Δφ/Ω_w with Ω_w = 2π/λ of the scenario's base wavelength
    let phi = &columns(&dir.join("cascade.csv"))["phi1"];
    let wrap = |d: f64| {
        let w = d.rem_euclid(std::f64::consts::TAU);
        if w > std::f64::consts::PI {
            w - std::f64::consts::TAU
        } else {
            w
        }
    };
    let changes: Vec<f64> = phi.windows(2).map(|w| wrap(w[1] - w[0])).collect();
    let omega = std::f64::consts::TAU / wavelength;
    let drift = -changes.iter().sum::<f64>() / changes.len() as f64 / omega;
    let got = f(&r["drift_m_per_pass"]);
    assert!(
        (got - drift).abs() <= 1e-9 * drift.abs().max(1e-12),
        "drift {got} vs {drift}"
    );
    if let Some(fraction) = passes.get("contact_fraction") {
        let min = fraction[1..].iter().copied().fold(1.0, f64::min);
        close(f(&r["min_contact_fraction"]), min, "contact fraction");
    }
    let first_lift_off = passes["lift_off_fraction"][1..]
        .iter()
        .position(|&x| x > 0.0)
        .map(|k| k + 1);
    // the summary's list is authoritative for lift-off (a glued wheel's negative total force
    // counts too); where passes.csv shows a lifted fraction the first vehicles agree
    if let Some(k) = first_lift_off {
        assert_eq!(r["first_lift_off_vehicle"], json!(k));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A stop threshold the initial road already meets is a warning, never a silent one-vehicle
/// run.
#[test]
fn a_stop_threshold_met_by_the_initial_road_is_warned_about() {
    let path = format!(
        "{}/scenarios/fig7-bilinear.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    v["study"]["vehicles"] = json!(5);
    v["study"]["stop"] = json!({ "iri": 1e-6 });
    let s = from_value(v, "stop").unwrap();
    let dir = out_dir("stop");
    let report = run(
        &s,
        &RunOptions {
            out: Some(dir.clone()),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(report.summary["status"], "stopped");
    // the threshold's first crossing: the initial road (its IRI is far above 1e-6 m/km)
    assert_eq!(
        report.summary["results"]["iri_first_reached"]["stop"],
        json!(0)
    );
    assert!(
        report
            .warnings
            .iter()
            .any(|w| w.contains("already met by the initial road")),
        "{:?}",
        report.warnings
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `summary.json` opens with `study`, `name`, `description`, `status`, `results` (in this order,
/// before every detail) and holds no per-vehicle array: its size does not grow with K.
#[test]
fn the_summary_opens_with_its_headline_and_stays_small_whatever_k() {
    let path = format!(
        "{}/scenarios/fig7-bilinear.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut sizes = Vec::new();
    for vehicles in [4, 40] {
        let mut v: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        v["study"]["vehicles"] = json!(vehicles);
        v["study"]["harmonics"] = json!(3);
        v["road"]["ring_wavelengths"] = json!(2);
        let s = from_value(v, "small").unwrap();
        let dir = out_dir(&format!("small-{vehicles}"));
        run(
            &s,
            &RunOptions {
                out: Some(dir.clone()),
                ..Default::default()
            },
        )
        .unwrap();
        let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
        // the top-level keys are the lines indented by exactly two spaces
        let top: Vec<&str> = text
            .lines()
            .filter(|l| l.starts_with("  \"") && !l.starts_with("   "))
            .map(|l| l[3..].split('"').next().unwrap())
            .collect();
        assert_eq!(
            top[..5],
            ["study", "name", "description", "status", "results"],
            "{top:?}"
        );
        // no array as long as the vehicles (the per-vehicle rows are in the CSVs)
        fn longest(v: &Value) -> usize {
            match v {
                Value::Array(a) => a.iter().map(longest).max().unwrap_or(0).max(a.len()),
                Value::Object(m) => m.values().map(longest).max().unwrap_or(0),
                _ => 0,
            }
        }
        let summary: Value = serde_json::from_str(&text).unwrap();
        assert!(
            longest(&summary) < vehicles.max(5),
            "an array of {}",
            longest(&summary)
        );
        sizes.push(text.len());
        let _ = std::fs::remove_dir_all(&dir);
    }
    // 10× the vehicles: the same fields, a few digits more at most
    assert!(sizes[1] < sizes[0] + 200, "{sizes:?}");
}
