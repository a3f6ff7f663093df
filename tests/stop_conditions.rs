//! `study.stop`, the growth warning and `study.snapshot_every` of the multipass study (issue
//! 10, item 6), against the linear theory: a linear quarter car on a harmonic road multiplies
//! the base amplitude by V = |1 + p G(k) f(k)²| per pass, so the stop at amplitude_ratio r is
//! the first k with V^k ≥ r, and the growth warning the first k with V^k ≥ 10⁶.

use num_complex::Complex64;
use serde_json::{Value, json};
use std::f64::consts::TAU;
use std::path::{Path, PathBuf};
use washboard::harmonic::linear::{LinearVehicle, contact_patch_factor};
use washboard::runner::{RunOptions, run};
use washboard::scenario::from_value;
use washboard::vehicle::{QuarterCar, Suspension};

const WAVELENGTH: f64 = TAU;
const SPEED: f64 = 0.8;
const P: f64 = 0.05;
const PATCH: f64 = 0.5;

fn out_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("washboard-stop-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn scenario(vehicles: usize, samples: usize, extra: &[(&str, Value)]) -> Value {
    let mut v = json!({
        "vehicle": { "type": "quarter_car", "mass": 1.0,
                     "suspension": { "stiffness": 1.0, "damping": 0.2 }, "contact_length": PATCH,
                     "contact": "bilateral" },
        "road": { "profile": { "type": "harmonic", "wavelength": WAVELENGTH, "amplitude": 0.01 },
                  "ring_wavelengths": 4, "samples_per_wavelength": samples },
        "speed": SPEED,
        "deformation": { "law": "linear", "p": P },
        "study": { "type": "multipass", "vehicles": vehicles, "harmonics": 2 }
    });
    for (k, value) in extra {
        v["study"][*k] = value.clone();
    }
    v
}

/// The linear theory's growth factor per pass.
fn growth() -> f64 {
    let lin = LinearVehicle::quarter(&QuarterCar {
        mass: 1.0,
        suspension: Suspension::linear(1.0, 0.2),
    })
    .unwrap();
    let k = TAU / WAVELENGTH;
    let f = contact_patch_factor(k, PATCH);
    (Complex64::new(1.0, 0.0) + lin.passage_gain(SPEED, k).unwrap() * (P * f * f)).norm()
}

fn run_in(dir: &Path, tree: Value, resume: bool) -> Result<Value, washboard::Error> {
    let s = from_value(tree, "stop").map_err(washboard::Error::Invalid)?;
    run(
        &s,
        &RunOptions {
            out: Some(dir.to_path_buf()),
            resume,
            ..Default::default()
        },
    )
    .map(|r| r.summary)
}

#[test]
fn the_run_stops_at_the_first_pass_with_v_to_the_k_above_the_ratio() {
    let v = growth();
    assert!(v > 1.05, "the test needs growth, V = {v}");
    // Halfway between V³ and V⁴ on a log scale: the stop is at k = 4, with a margin of V^0.5
    // against the campaign's 1e-6 agreement with V^k.
    let r = v.powf(3.5);
    let dir = out_dir("ratio");
    let summary = run_in(
        &dir,
        scenario(20, 64, &[("stop", json!({ "amplitude_ratio": r }))]),
        false,
    )
    .unwrap();
    let stopped = &summary["stopped"];
    assert_eq!(stopped["condition"], "amplitude_ratio");
    assert_eq!(stopped["vehicle"], 4);
    assert_eq!(stopped["threshold"].as_f64(), Some(r));
    assert_eq!(stopped["planned_vehicles"], 20);
    let value = stopped["value"].as_f64().unwrap();
    assert!((value - v.powi(4)).abs() <= 1e-6 * value, "{value} vs V^4");
    assert_eq!(summary["results"]["vehicles"], json!(4));
    let passes = std::fs::read_to_string(dir.join("passes.csv")).unwrap();
    assert_eq!(
        passes.lines().count(),
        1 + 5,
        "header, initial road, 4 vehicles"
    );
    // A decay threshold (r < 1) is never crossed by a growing road: all vehicles run.
    let summary = run_in(
        &dir,
        scenario(6, 64, &[("stop", json!({ "amplitude_ratio": 0.5 }))]),
        false,
    )
    .unwrap();
    assert!(summary.get("stopped").is_none());
    assert_eq!(summary["results"]["vehicles"], json!(6));
    let cascade = std::fs::read_to_string(dir.join("cascade.csv")).unwrap();
    assert_eq!(
        cascade.lines().count(),
        1 + 7,
        "header, initial road, 6 vehicles"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_run_stops_when_the_iri_reaches_its_threshold() {
    // The road stays a harmonic, so IRI_k = V^k IRI_0 (to the quadrature error of the IRI's
    // mean|sin|, < 1e-3 at 64 samples a wavelength, far inside the V^0.5 margin).
    let v = growth();
    let dir = out_dir("iri");
    let first = run_in(&dir, scenario(1, 64, &[]), false).unwrap();
    let _ = first;
    let passes = std::fs::read_to_string(dir.join("passes.csv")).unwrap();
    let iri0: f64 = passes
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .nth(3)
        .unwrap()
        .parse()
        .unwrap();
    let x = iri0 * v.powf(2.5);
    let summary = run_in(
        &dir,
        scenario(20, 64, &[("stop", json!({ "iri": x }))]),
        false,
    )
    .unwrap();
    assert_eq!(summary["stopped"]["condition"], "iri");
    assert_eq!(summary["stopped"]["vehicle"], 3);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_run_without_stop_warns_once_when_the_road_grew_a_millionfold() {
    let v = growth();
    let k = (1e6f64.ln() / v.ln()).ceil() as usize;
    // The crossing is clear of the 1e-6-per-pass agreement: V^k and V^(k−1) are both more than
    // 1e-4 away from 10⁶ relative.
    assert!(v.powi(k as i32) > 1e6 * (1.0 + 1e-4) && v.powi(k as i32 - 1) < 1e6 * (1.0 - 1e-4));
    let dir = out_dir("growth");
    let summary = run_in(&dir, scenario(k + 5, 32, &[]), false).unwrap();
    let warnings: Vec<&str> = summary["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(Value::as_str)
        .filter(|w| w.contains("≥ 1e6"))
        .collect();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(
        warnings[0].starts_with(&format!("vehicle {k}:")),
        "{}",
        warnings[0]
    );
    // With a stop set (never crossed here) the warning is not given.
    let summary = run_in(
        &dir,
        scenario(k + 5, 32, &[("stop", json!({ "lift_off_fraction": 1.0 }))]),
        false,
    )
    .unwrap();
    let text = summary["warnings"].to_string();
    assert!(!text.contains("≥ 1e6"), "{text}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn snapshots_are_the_road_and_survive_a_resume() {
    let dir = out_dir("snap");
    run_in(
        &dir,
        scenario(4, 32, &[("snapshot_every", json!(2))]),
        false,
    )
    .unwrap();
    let roads = std::fs::read_to_string(dir.join("roads.csv")).unwrap();
    let header = roads.lines().next().unwrap();
    assert_eq!(header, "x,u_0,u_2,u_4");
    // The last snapshot is the final road, bit for bit (road_final.csv is written apart).
    let fin = std::fs::read_to_string(dir.join("road_final.csv")).unwrap();
    let last: Vec<f64> = roads
        .lines()
        .skip(1)
        .map(|l| l.rsplit(',').next().unwrap().parse().unwrap())
        .collect();
    let u: Vec<f64> = fin
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().trim().parse().unwrap())
        .collect();
    assert_eq!(last, u);
    // Resumed from 4 to 7 vehicles: the same roads.csv as an uninterrupted run of 7.
    run_in(&dir, scenario(7, 32, &[("snapshot_every", json!(2))]), true).unwrap();
    let resumed = std::fs::read_to_string(dir.join("roads.csv")).unwrap();
    let whole = out_dir("snap-whole");
    run_in(
        &whole,
        scenario(7, 32, &[("snapshot_every", json!(2))]),
        false,
    )
    .unwrap();
    let uninterrupted = std::fs::read_to_string(whole.join("roads.csv")).unwrap();
    assert_eq!(resumed, uninterrupted);
    assert!(resumed.starts_with("x,u_0,u_2,u_4,u_6\n"));
    for d in [dir, whole] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn bad_stop_and_snapshot_fields_are_named() {
    let cases = [
        ("stop", json!({}), "study.stop"),
        (
            "stop",
            json!({ "amplitude_ratio": 1.0 }),
            "study.stop.amplitude_ratio",
        ),
        (
            "stop",
            json!({ "amplitude_ratio": -2.0 }),
            "study.stop.amplitude_ratio",
        ),
        ("stop", json!({ "iri": 0.0 }), "study.stop.iri"),
        (
            "stop",
            json!({ "lift_off_fraction": 1.5 }),
            "study.stop.lift_off_fraction",
        ),
        ("stop", json!({ "ratio": 2.0 }), "study.stop"),
        ("snapshot_every", json!(0), "study.snapshot_every"),
    ];
    for (key, value, path) in cases {
        let dir = out_dir("bad");
        let e = run_in(&dir, scenario(3, 32, &[(key, value.clone())]), false).unwrap_err();
        assert_eq!(e.exit_code(), 2, "{value}: {e}");
        assert!(e.to_string().starts_with(path), "{value}: {e}");
        assert!(!dir.exists(), "nothing written");
    }
}
