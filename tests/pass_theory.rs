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

/// Runs a scenario and returns its `cascade.csv` by column (read before the folder goes).
fn run_json(tag: &str, scenario: serde_json::Value) -> std::collections::HashMap<String, Vec<f64>> {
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
    let cascade = crate::csv_table::columns(&dir.join("cascade.csv"));
    assert_eq!(
        report.summary["harmonics"]["final"]["amplitudes"][0].as_f64(),
        cascade["A1"].last().copied()
    );
    let _ = std::fs::remove_dir_all(&dir);
    cascade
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
    let amp = |k: usize| summary["A1"][k];
    let phase = |k: usize| summary["phi1"][k];
    let mut worst = 0.0_f64;
    for k in 1..=vehicles {
        let measured = amp(k) / amp(k - 1);
        worst = worst.max((measured / factor.norm() - 1.0).abs());
        let turn = (phase(k) - phase(k - 1) - factor.arg() + PI).rem_euclid(TAU) - PI;
        assert!(turn.abs() <= 2e-6, "vehicle {k}: phase step off by {turn}");
    }
    // What is left is the spline the wheel reads (the theory's seen factor is 1 for point
    // contact): the periodic cubic spline through the samples of cos(kx) has the fundamental
    // sinc⁴(θ/2)·3/(2 + cos θ), θ = kΔx (its B-spline form), 4.0e-5 below 1 at θ = π/8, so the
    // load and the change z = pGT are that much smaller: |Δg|/|g| ≲ 4.0e-5·|z| (aliases of the
    // spline fold back with their own, smaller, gains: a margin of 1.5).
    let theta = 2.0 * x;
    let spline = (x.sin() / x).powi(4) * 3.0 / (2.0 + theta.cos());
    let z = (g * (p * x.sin() / x)).norm();
    let bound = 1.5 * (1.0 - spline) * z / factor.norm();
    let uncorrected = (amp(vehicles) / amp(0)).powf(1.0 / vehicles as f64) / without - 1.0;
    println!(
        "per-pass factor: measured {:.9}, theory {:.9}, without the cell factor {without:.9}; worst relative error {worst:.3e} (bound {bound:.3e}), without the cell factor {uncorrected:.3e}",
        amp(vehicles).powf(1.0 / vehicles as f64),
        factor.norm()
    );
    assert!(
        worst <= bound,
        "per-pass factor off by {worst} > {bound} (relative)"
    );
    assert!(
        uncorrected.abs() > 10.0 * bound,
        "without the cell factor: {uncorrected}"
    );
    // The campaign's linear prediction carries the same factor.
    let predicted = summary["linear_A1"][vehicles];
    let expected = factor.norm().powi(vehicles as i32) * amp(0);
    assert!(
        (predicted - expected).abs() <= 1e-12 * expected,
        "prediction {predicted} vs {expected}"
    );
}
