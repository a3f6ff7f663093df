//! The one linear theory of a pass (`washboard::plan::pass_theory`) against the time-domain
//! multipass campaign: point contact at a coarse spacing, where the cell-mean load window
//! `sinc(kΔx/2)` matters.

use num_complex::Complex64;
use serde_json::json;
use std::f64::consts::{PI, TAU};
use washboard::harmonic::linear::LinearVehicle;
use washboard::runner::{RunOptions, run};
use washboard::scenario::from_value;
use washboard::vehicle::{QuarterCar, Suspension};

fn run_json(tag: &str, scenario: serde_json::Value) -> serde_json::Value {
    let s = from_value(scenario, tag).expect("valid scenario");
    let dir = std::env::temp_dir().join(format!("washboard-pt-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let report = run(
        &s,
        &RunOptions {
            out: Some(dir.clone()),
            ..Default::default()
        },
    )
    .expect("run");
    let _ = std::fs::remove_dir_all(&dir);
    report.summary
}

#[test]
fn a_coarse_point_contact_cascade_grows_by_the_predicted_factor_with_the_cell_factor() {
    // 16 samples per wavelength: the cell factor sinc(π/16) = 0.99359 changes the per-pass
    // factor |1 + pG| by ~1e-4, a hundred times the tolerance.
    let (speed, p, samples, vehicles) = (0.8, 0.05, 16, 20);
    let scenario = json!({
        "vehicle": { "type": "quarter_car", "mass": 1.0,
                     "suspension": { "stiffness": 1.0, "damping": 0.2 } },
        "road": { "profile": { "type": "harmonic", "wavelength": TAU, "amplitude": 1.0 },
                  "ring_wavelengths": 4, "samples_per_wavelength": samples },
        "speed": speed,
        "deformation": { "law": "linear", "p": p },
        "solver": { "method": "exact" },
        "study": { "type": "multipass", "vehicles": vehicles, "harmonics": 2 }
    });
    let summary = run_json("coarse-point", scenario);
    let car = QuarterCar {
        mass: 1.0,
        suspension: Suspension::linear(1.0, 0.2),
    };
    let g = LinearVehicle::quarter(&car)
        .unwrap()
        .passage_gain(speed, 1.0)
        .unwrap();
    let x = PI / samples as f64;
    let factor = Complex64::new(1.0, 0.0) + g * (p * x.sin() / x);
    let without = (Complex64::new(1.0, 0.0) + g * p).norm();
    assert!(
        (without - factor.norm()).abs() > 5e-5,
        "the cell factor must matter here"
    );
    let amp = |k: usize| summary["amplitudes"][k][0].as_f64().unwrap();
    let phase = |k: usize| summary["phases"][k][0].as_f64().unwrap();
    let mut worst = 0.0_f64;
    for k in 1..=vehicles {
        let measured = amp(k) / amp(k - 1);
        worst = worst.max((measured / factor.norm() - 1.0).abs());
        let turn = (phase(k) - phase(k - 1) - factor.arg() + PI).rem_euclid(TAU) - PI;
        assert!(turn.abs() <= 2e-6, "vehicle {k}: phase step off by {turn}");
    }
    // The spline the wheel reads is the only approximation left: its fundamental differs from
    // the sampled cosine's by O((kΔx)⁴) ≈ 1e-4·(some small constant), times |z| = 0.016.
    assert!(worst <= 2e-6, "per-pass factor off by {worst} (relative)");
    // The campaign's linear prediction carries the same factor.
    let predicted = summary["predictions"]["linear"]["amplitudes"][vehicles][0]
        .as_f64()
        .unwrap();
    let expected = factor.norm().powi(vehicles as i32) * amp(0);
    assert!(
        (predicted - expected).abs() <= 1e-12 * expected,
        "prediction {predicted} vs {expected}"
    );
    println!("per-pass factor: worst relative error {worst:e}");
}
