//! The paper's §3–4 claims about road evolution, through the `multipass` study (issue 4).
//!
//! References, all independent of the time-domain simulation:
//! - the linear frequency response (`washboard::harmonic::linear`): after k vehicles the base
//!   amplitude is `V^k` times the initial one and its phase has moved by `k·Δε`, with the tyre
//!   patch factor `sinc(k a/2)` on both what the wheel sees and where its force goes;
//! - half-wave symmetry `x(t + T/2) = −x(t)` of Coulomb friction (no even harmonics) and its
//!   breaking by the bilinear damper (paper Figs 7–8);
//! - first-order harmonic balance's selection rules (base + even for bilinear damping);
//! - exactness: the exact per-interval propagation and the adaptive event-aware integrator are
//!   two independent solvers and must agree; a rigid road (p = 0) must not change; the result
//!   must not depend on the resolution once the contact patch makes the problem well posed.

use crate::csv_table::{columns, harmonics_row};
use num_complex::Complex64;
use serde_json::{Value, json};
use std::collections::HashMap;
use std::f64::consts::TAU;
use std::path::PathBuf;
use washboard::harmonic::linear::{LinearVehicle, contact_patch_factor};
use washboard::runner::{RunOptions, run};
use washboard::scenario::from_value;
use washboard::vehicle::{Axle, HalfCar, QuarterCar, Suspension};

/// A fresh folder per call: tests run in parallel and may run the same scenario.
fn out_dir(tag: &str) -> PathBuf {
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir =
        std::env::temp_dir().join(format!("washboard-mp-{}-{call}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// A finished run: its summary and its per-vehicle tables `cascade.csv` and `passes.csv` (read
/// before the folder is removed); indexing it reads the summary.
struct Run {
    summary: Value,
    cascade: HashMap<String, Vec<f64>>,
    passes: HashMap<String, Vec<f64>>,
}

impl std::ops::Index<&str> for Run {
    type Output = Value;
    fn index(&self, key: &str) -> &Value {
        &self.summary[key]
    }
}

/// Runs a scenario JSON into a fresh folder and returns its summary and tables.
fn run_json(tag: &str, scenario: Value) -> Run {
    let s = from_value(scenario, tag).expect("valid scenario");
    let dir = out_dir(tag);
    let report = run(
        &s,
        &RunOptions {
            out: Some(dir.clone()),
            ..Default::default()
        },
    )
    .expect("run");
    let out = Run {
        summary: report.summary,
        cascade: columns(&dir.join("cascade.csv")),
        passes: columns(&dir.join("passes.csv")),
    };
    let _ = std::fs::remove_dir_all(&dir);
    out
}

/// The scenario file with overrides applied to its JSON tree.
fn scenario_file(name: &str, overrides: &[(&str, Value)]) -> Value {
    let path = format!("{}/scenarios/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    for (path, value) in overrides {
        let mut node = &mut v;
        let keys: Vec<&str> = path.split('.').collect();
        for k in &keys[..keys.len() - 1] {
            node = &mut node[*k];
        }
        node[keys[keys.len() - 1]] = value.clone();
    }
    v
}

/// Row `k` (0 = the initial road) of `cascade.csv`'s columns `prefix1 … prefixH`: `A` the
/// amplitudes, `phi` the phases, `hb1_A` a prediction's amplitudes.
fn row(run: &Run, prefix: &str, k: usize) -> Vec<f64> {
    harmonics_row(&run.cascade, prefix, k)
}

fn wrap(phase: f64) -> f64 {
    (phase + std::f64::consts::PI).rem_euclid(TAU) - std::f64::consts::PI
}

const WAVELENGTH: f64 = TAU;

fn quarter_car_json(suspension: Value, contact_length: f64) -> Value {
    json!({ "type": "quarter_car", "mass": 1.0, "suspension": suspension, "contact_length": contact_length })
}

fn multipass_json(
    vehicle: Value,
    speed: f64,
    p: f64,
    vehicles: usize,
    samples: usize,
    method: &str,
) -> Value {
    json!({
        "vehicle": vehicle,
        "road": { "profile": { "type": "harmonic", "wavelength": WAVELENGTH, "amplitude": 1.0 },
                  "ring_wavelengths": 4, "samples_per_wavelength": samples },
        "speed": speed,
        "deformation": { "law": "linear", "p": p },
        "solver": { "method": method },
        "study": { "type": "multipass", "vehicles": vehicles, "harmonics": 4 }
    })
}

/// Checks the base harmonic against `(1 + p G f²)^k` from the frequency response.
fn assert_follows_linear_theory(
    summary: &Run,
    vehicle: &LinearVehicle,
    speed: f64,
    p: f64,
    a: f64,
    what: &str,
) {
    let k_w = TAU / WAVELENGTH;
    let g = vehicle.passage_gain(speed, k_w).unwrap();
    let f = contact_patch_factor(k_w, a);
    let factor = Complex64::new(1.0, 0.0) + g * (p * f * f);
    let (v, de) = (factor.norm(), factor.arg());
    assert!(
        (v - 1.0).abs() > 1e-3,
        "{what}: the test needs a visible change per pass, V = {v}"
    );
    let phase0 = row(summary, "phi", 0)[0];
    let vehicles = summary.cascade["vehicle"].len() - 1;
    for k in 1..=vehicles {
        let amp = row(summary, "A", k)[0];
        let expected = v.powi(k as i32);
        // 1e-6 relative: the bound. The remaining error is the spline's interpolation of
        // what the wheel sees, (Ω_w Δx)⁴/384 ≈ 1e-9 at 256 samples per wavelength, times p|G|.
        assert!(
            (amp - expected).abs() <= 1e-6 * expected,
            "{what}: vehicle {k}: A = {amp}, V^k = {expected}"
        );
        let moved = wrap(row(summary, "phi", k)[0] - phase0 - k as f64 * de);
        assert!(
            moved.abs() <= 1e-6,
            "{what}: vehicle {k}: phase off k·Δε by {moved}"
        );
    }
}

#[test]
fn linear_quarter_car_follows_v_to_the_k_on_both_solvers() {
    let (speed, p, a) = (0.8, 0.05, 0.5);
    let car = QuarterCar {
        mass: 1.0,
        suspension: Suspension::linear(1.0, 0.2),
    };
    let lin = LinearVehicle::quarter(&car).unwrap();
    for method in ["exact", "dopri5"] {
        let v = quarter_car_json(json!({ "stiffness": 1.0, "damping": 0.2 }), a);
        let summary = run_json(
            &format!("lin-qc-{method}"),
            multipass_json(v, speed, p, 20, 256, method),
        );
        assert_follows_linear_theory(&summary, &lin, speed, p, a, method);
    }
}

#[test]
fn linear_quarter_car_point_contact_carries_the_cell_mean_factor() {
    // Point contact: each sample receives the mean force over its cell [x_i − Δx/2, x_i + Δx/2],
    // which multiplies a harmonic force by sinc(k Δx/2) — exactly a "patch" of one cell for the
    // load, with nothing filtering what the wheel sees.
    let (speed, p, samples) = (0.8, 0.05, 256);
    let car = QuarterCar {
        mass: 1.0,
        suspension: Suspension::linear(1.0, 0.2),
    };
    let lin = LinearVehicle::quarter(&car).unwrap();
    let v = quarter_car_json(json!({ "stiffness": 1.0, "damping": 0.2 }), 0.0);
    let summary = run_json(
        "lin-qc-point",
        multipass_json(v, speed, p, 20, samples, "exact"),
    );
    let k_w = TAU / WAVELENGTH;
    let cell = contact_patch_factor(k_w, WAVELENGTH / samples as f64);
    let factor = Complex64::new(1.0, 0.0) + lin.passage_gain(speed, k_w).unwrap() * (p * cell);
    for k in 1..=20 {
        let amp = row(&summary, "A", k)[0];
        let expected = factor.norm().powi(k as i32);
        assert!(
            (amp - expected).abs() <= 1e-6 * expected,
            "vehicle {k}: {amp} vs {expected}"
        );
    }
}

#[test]
fn linear_half_car_follows_v_to_the_k() {
    // A pitch-plane car on a road whose wavelength is not commensurate with the wheelbase, so the
    // wheelbase phase matters; the rear follows the front over the same ring.
    let car = HalfCar {
        mass: 1.0,
        inertia: 1.2,
        front: Axle {
            distance: 1.1,
            suspension: Suspension::linear(1.0, 0.2),
        },
        rear: Axle {
            distance: 1.4,
            suspension: Suspension::linear(1.2, 0.24),
        },
    };
    let (speed, p, a) = (0.7, 0.03, 0.4);
    let lin = LinearVehicle::half(&car).unwrap();
    let axle = |s: &Axle| json!({ "distance": s.distance, "suspension": { "stiffness": s.suspension.stiffness, "damping": s.suspension.damping } });
    let v = json!({ "type": "half_car", "mass": car.mass, "inertia": car.inertia,
                    "front": axle(&car.front), "rear": axle(&car.rear), "contact_length": a });
    let summary = run_json("lin-hc", multipass_json(v, speed, p, 20, 256, "dopri5"));
    assert_follows_linear_theory(&summary, &lin, speed, p, a, "half car");
}

#[test]
fn rigid_road_does_not_change() {
    let v = quarter_car_json(
        json!({ "stiffness": 1.0, "damping": 0.2, "bilinear": 0.5, "friction": 0.1 }),
        0.5,
    );
    let summary = run_json("rigid", multipass_json(v, 0.8, 0.0, 5, 64, "auto"));
    let first = row(&summary, "A", 0);
    for k in 1..=5 {
        assert_eq!(
            row(&summary, "A", k),
            first,
            "p = 0 must leave the road exactly as it was"
        );
    }
}

#[test]
fn where_the_wheel_presses_harder_the_road_goes_down() {
    // Slow linear car (η = 0.3): the body follows the road, ÿ ≈ ü, so F = −mÿ is largest in
    // compression (F < 0) in the troughs (ü > 0 there) and the troughs deepen, the crests rise:
    // a positive p amplifies without moving the pattern (V > 1, |Δε| small).
    let v = quarter_car_json(json!({ "stiffness": 1.0, "damping": 0.05 }), 0.0);
    let summary = run_json("sign", multipass_json(v, 0.3, 0.1, 1, 64, "exact"));
    let per_pass = &summary["first_pass"];
    assert_eq!(
        per_pass["V"].as_f64(),
        Some(summary.passes["base_growth_v"][1])
    );
    assert!(
        per_pass["V"].as_f64().unwrap() > 1.0,
        "troughs deepen: {per_pass}"
    );
    assert!(
        per_pass["delta_eps"].as_f64().unwrap().abs() < 0.05,
        "{per_pass}"
    );
}

/// Final amplitudes of a paper scenario at a resolution (patch on, as in the scenario files).
fn final_amplitudes(
    name: &str,
    samples: usize,
    method: &str,
    extra: &[(&str, Value)],
) -> (Vec<f64>, Run) {
    let mut overrides = vec![
        ("road.samples_per_wavelength", json!(samples)),
        (
            "solver",
            json!({ "method": method, "rtol": 1e-11, "atol": 1e-13 }),
        ),
    ];
    overrides.extend(extra.iter().cloned());
    let summary = run_json(
        &format!("{name}-{samples}-{method}"),
        scenario_file(name, &overrides),
    );
    (row(&summary, "A", 100), summary)
}

#[test]
fn coulomb_keeps_half_wave_symmetry_over_100_vehicles() {
    let (a, summary) = final_amplitudes("fig8-coulomb", 256, "exact", &[]);
    let base = a[0];
    for (j, amp) in a.iter().enumerate().map(|(i, x)| (i + 1, *x)) {
        if j % 2 == 1 {
            assert!(
                amp > 1e-3 * base,
                "odd harmonic {j} must be carved in: {amp}"
            );
        } else {
            // Round-off: 100 passes of ~1e-16 each, relative to the base.
            assert!(
                amp < 1e-12 * base,
                "even harmonic {j} must vanish (half-wave symmetry): {amp}"
            );
        }
    }
    // HB1 predicts the same selection (and MHB too).
    let hb1 = row(&summary, "hb1_A", 100);
    for j in (2..=10).step_by(2) {
        assert!(hb1[j - 1] < 1e-12 * base);
    }
}

#[test]
fn bilinear_carves_every_harmonic_where_first_order_hb_predicts_even_ones_only() {
    let (a, summary) = final_amplitudes("fig7-bilinear", 256, "exact", &[]);
    let base = a[0];
    for (j, amp) in a.iter().enumerate().map(|(i, x)| (i + 1, *x)) {
        assert!(
            amp > 1e-5 * base,
            "harmonic {j} must be present (paper Fig. 7): {amp}"
        );
    }
    let hb1 = row(&summary, "hb1_A", 100);
    for j in (3..=9).step_by(2) {
        assert!(
            hb1[j - 1] < 1e-12 * base,
            "first-order HB has no odd harmonic {j} above the base"
        );
        assert!(
            a[j - 1] > 1e7 * hb1[j - 1].max(1e-300),
            "numerics carve odd harmonic {j}"
        );
    }
    // The multi-harmonic balance, applied pass by pass, does see them: within 5 % for j ≤ 5
    // (measured ~1 %: MHB with H = 10 truncates the force's kinks, docs/numerics.md).
    let mhb = row(&summary, "mhb_A", 100);
    for j in 1..=5 {
        assert!(
            (mhb[j - 1] - a[j - 1]).abs() <= 0.05 * a[j - 1],
            "harmonic {j}: mhb {} vs numeric {}",
            mhb[j - 1],
            a[j - 1]
        );
    }
}

/// Relative differences of the harmonics above 1e-3 of the base.
fn max_relative_difference(a: &[f64], b: &[f64]) -> f64 {
    let base = a[0];
    a.iter()
        .zip(b)
        .filter(|(x, _)| **x > 1e-3 * base)
        .map(|(x, y)| (x - y).abs() / x.abs())
        .fold(0.0, f64::max)
}

#[test]
fn with_the_contact_patch_the_cascade_is_resolution_independent() {
    // Issue 4: 256 vs 512 samples per wavelength after 100 vehicles, harmonics 1–10 above 1e-3
    // of the base: < 1e-5 relative for the bilinear damper, < 1e-3 for Coulomb friction (whose
    // force jumps, so the spline of what the wheel sees converges more slowly near the jumps).
    for (name, bound) in [("fig7-bilinear", 1e-5), ("fig8-coulomb", 1e-3)] {
        let (coarse, _) = final_amplitudes(name, 256, "exact", &[]);
        let (fine, _) = final_amplitudes(name, 512, "exact", &[]);
        let d = max_relative_difference(&fine, &coarse);
        println!("{name}: 256 vs 512 samples per wavelength differ by {d:.2e}");
        assert!(d < bound, "{name}: {d}");
    }
}

#[test]
fn exact_propagation_and_adaptive_integrator_agree_over_100_vehicles() {
    // Two independent solvers of the same passages (issue 4: 1e-8 relative). The adaptive one runs
    // at rtol 1e-11 and stops at every spline knot, so its error is far below the bound.
    for name in ["fig7-bilinear", "fig8-coulomb"] {
        let (exact, _) = final_amplitudes(name, 256, "exact", &[]);
        let (general, _) = final_amplitudes(name, 256, "dopri5", &[]);
        let d = max_relative_difference(&exact, &general);
        println!("{name}: exact vs dopri5 after 100 vehicles differ by {d:.2e}");
        assert!(d < 1e-8, "{name}: {d}");
    }
}

/// A resumed run's summary (harmonics, first pass, results), its per-vehicle tables and final
/// road equal an uninterrupted run's, bit for bit.
fn assert_resumed_identically(
    full: &washboard::runner::RunReport,
    resumed: &washboard::runner::RunReport,
    dir_full: &std::path::Path,
    dir: &std::path::Path,
) {
    crate::csv_table::assert_same_run(&full.summary, &resumed.summary, dir_full, dir);
}

/// The two-mass exact path's warm start carries its recorded drift and drift change through
/// the checkpoint, so a resumed run starts every vehicle from the same extrapolated state as an
/// uninterrupted one: the same result bit for bit.
#[test]
fn a_two_mass_run_resumes_to_the_identical_result() {
    let scenario = |vehicles: usize| {
        from_value(
            scenario_file(
                "washboard-saturation",
                &[("study.vehicles", json!(vehicles))],
            ),
            "resume-two-mass",
        )
        .unwrap()
    };
    let options = |dir: &std::path::Path, resume: bool| RunOptions {
        out: Some(dir.to_path_buf()),
        resume,
        ..Default::default()
    };
    let dir_full = out_dir("resume-two-mass-full");
    let full = run(&scenario(16), &options(&dir_full, false)).unwrap();
    let dir = out_dir("resume-two-mass-part");
    run(&scenario(7), &options(&dir, false)).unwrap();
    let checkpoint = std::fs::read_to_string(dir.join("checkpoint.json")).unwrap();
    assert!(
        checkpoint.contains("drift_change"),
        "the checkpoint holds the recorded drift"
    );
    let resumed = run(&scenario(16), &options(&dir, true)).unwrap();
    assert_resumed_identically(&full, &resumed, &dir_full, &dir);
}

#[test]
fn resume_continues_to_the_identical_result() {
    let scenario = |vehicles: usize| {
        from_value(
            scenario_file("fig8-coulomb", &[("study.vehicles", json!(vehicles))]),
            "resume",
        )
        .unwrap()
    };
    let dir_full = out_dir("resume-full");
    let full = run(
        &scenario(30),
        &RunOptions {
            out: Some(dir_full.clone()),
            ..Default::default()
        },
    )
    .unwrap();
    // An "interrupted" run: 12 vehicles finished and checkpointed, then resumed to 30.
    let dir = out_dir("resume-part");
    run(
        &scenario(12),
        &RunOptions {
            out: Some(dir.clone()),
            ..Default::default()
        },
    )
    .unwrap();
    let resumed = run(
        &scenario(30),
        &RunOptions {
            out: Some(dir.clone()),
            resume: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert_resumed_identically(&full, &resumed, &dir_full, &dir);
    // A checkpoint of another scenario is refused.
    let other = from_value(
        scenario_file("fig8-coulomb", &[("speed", json!(0.7))]),
        "resume",
    )
    .unwrap();
    assert!(
        run(
            &other,
            &RunOptions {
                out: Some(dir.clone()),
                resume: true,
                ..Default::default()
            }
        )
        .is_err()
    );
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&dir_full);
}

#[test]
fn lift_off_is_flagged_never_silent() {
    // Weak gravity: the static load m g = 0.1 N is smaller than the dynamic tension. Glued
    // (the paper's bilateral contact) the road pulls the car: a negative total force, flagged.
    let summary = run_json(
        "lift-off",
        scenario_file(
            "fig7-bilinear",
            &[
                ("gravity", json!(0.1)),
                ("study.vehicles", json!(3)),
                ("vehicle.contact", json!("bilateral")),
            ],
        ),
    );
    assert_eq!(summary["lift_off_passes"], json!(3));
    assert_eq!(summary["results"]["first_lift_off_vehicle"], json!(1));
    assert!(summary.passes["wheel_min_contact_force_n"][1] < 0.0);
    assert!(
        summary["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w.as_str().unwrap().contains("lift"))
    );
    // Unilateral (the default): the wheel flies instead; the total force never falls below
    // zero, and the flights are flagged. At g = 1.4 (a glued pull of −0.13 N on a static load
    // of 1.4 N) the flights are regular, once per ripple (at g = 0.1 the mass bounces on the
    // road like a ball on a shaker: no periodic lap, refused as such).
    let summary = run_json(
        "lift-off-unilateral",
        scenario_file(
            "fig7-bilinear",
            &[("gravity", json!(1.4)), ("study.vehicles", json!(3))],
        ),
    );
    assert_eq!(summary["lift_off_passes"], json!(3));
    let first = |column: &str| summary.passes[column][1];
    assert!(first("wheel_min_contact_force_n") >= 0.0);
    // one flight per ripple: the ring holds 8 wavelengths
    assert_eq!(first("flights"), 8.0);
    let fraction = first("contact_fraction");
    assert!(fraction > 0.0 && fraction < 1.0, "{fraction}");
    assert!(
        summary["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w.as_str().unwrap().contains("flies"))
    );
}

#[test]
fn point_contact_warns_of_short_wave_growth() {
    // Without the patch, the damper makes the per-pass factor |1 + p̂ Ĝ(k)| grow with k: for
    // η ≫ 1, Ĝ → −1 − iβη, so |1 + p̂Ĝ|² → (1 − p̂)² + (p̂βη)², above 1 for η > √(2p̂)/(p̂β) ≈ 32
    // here; the Nyquist wavenumber of 256 samples per wavelength is η = 102 (docs/numerics.md, the short-wave instability).
    let v = quarter_car_json(json!({ "stiffness": 1.0, "damping": 0.2 }), 0.0);
    let summary = run_json("nyquist", multipass_json(v, 0.8, 0.05, 1, 256, "exact"));
    let short = &summary["short_wave"];
    assert_eq!(short["at_nyquist"], json!(true), "{short}");
    assert!(short["max_growth_factor"].as_f64().unwrap() > 1.0);
    assert!(
        summary["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w.as_str().unwrap().contains("Nyquist"))
    );
}

#[test]
fn measured_profile_file_runs_like_the_same_road_given_analytically() {
    // The harmonic road written as an `x,u` CSV and read back as `road.profile.type = "file"`:
    // f64 text round-trips exactly, so the cascade must be the same to round-off.
    let vehicle = quarter_car_json(
        json!({ "stiffness": 1.0, "damping": 0.2, "bilinear": 0.5 }),
        0.5,
    );
    let analytic = multipass_json(vehicle, 0.8, 0.05, 5, 64, "exact");
    let scenario = from_value(analytic.clone(), "file-a").unwrap();
    let ring = washboard::plan::ring::initial_ring(&scenario).unwrap();
    let dir = out_dir("profile-file");
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("road.csv");
    washboard::road::io::write_csv(&csv, &washboard::road::io::Profile::from_ring(&ring)).unwrap();
    let mut from_file = analytic.clone();
    from_file["road"]["profile"] = json!({ "type": "file", "path": csv, "wavelength": WAVELENGTH });
    let a = run_json("file-a", analytic);
    let b = run_json("file-b", from_file);
    let (ra, rb) = (row(&a, "A", 5), row(&b, "A", 5));
    for (x, y) in ra.iter().zip(&rb) {
        assert!((x - y).abs() <= 1e-14 * ra[0], "{ra:?} vs {rb:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
