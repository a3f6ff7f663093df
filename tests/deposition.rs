//! How a lap's loads become the road's deformation, through the `multipass` study:
//! `deformation.load` (dynamic or total), `deformation.decay` and `study.passes_per_vehicle`.
//!
//! References, all independent of the campaign's own numbers:
//! - momentum: over a periodic lap the mean contact force is the weight, and with point contact
//!   the cell windows tile the lap, so under the total load on the linear law the road's mean
//!   settles by exactly `p·Σ S_w` per represented pass (`p·m·g`, both axles for the half car),
//!   times the decay weights `Σ n^(b−1)`;
//! - the linear frequency response: a mode multiplies by `g = 1 + p G f²` per pass, a scaled
//!   step (loads held fixed over M passes) by `1 + M p G f²`, and the error of the latter against
//!   `g^M` is bounded by `K·M(M−1)|g − 1|²/2` (docs/numerics.md);
//! - identities: the defaults, M = 1 and b = 1 written out change nothing, bit for bit; the power
//!   law with k = 1 is the linear law.

use num_complex::Complex64;
use serde_json::{Value, json};
use std::f64::consts::TAU;
use washboard::campaign::MultipassResult;
use washboard::harmonic::linear::{LinearVehicle, contact_patch_factor};
use washboard::scenario::from_value;
use washboard::studies::StudyResult;
use washboard::vehicle::{QuarterCar, Suspension};

/// Runs a multipass scenario in memory.
fn multipass(scenario: Value) -> MultipassResult {
    let s = from_value(scenario, "deposition").expect("valid scenario");
    match washboard::run(&s).expect("run") {
        StudyResult::Multipass(r) => *r,
        _ => panic!("not a multipass result"),
    }
}

/// A linear quarter car (m = 1 kg, c = 1 N/m, d = 0.2 N s/m) on a 2π m harmonic road.
pub(crate) fn quarter_car(contact_length: f64, p: f64, vehicles: usize, samples: usize) -> Value {
    json!({
        "vehicle": { "type": "quarter_car", "mass": 1.0,
                     "suspension": { "stiffness": 1.0, "damping": 0.2 },
                     "contact_length": contact_length },
        "road": { "profile": { "type": "harmonic", "wavelength": TAU, "amplitude": 1.0 },
                  "ring_wavelengths": 4, "samples_per_wavelength": samples },
        "speed": 0.8,
        "deformation": { "law": "linear", "p": p },
        "study": { "type": "multipass", "vehicles": vehicles, "harmonics": 4 }
    })
}

pub(crate) fn set(mut v: Value, path: &str, value: Value) -> Value {
    let keys: Vec<&str> = path.split('.').collect();
    let mut node = &mut v;
    for k in &keys[..keys.len() - 1] {
        node = &mut node[*k];
    }
    node[keys[keys.len() - 1]] = value;
    v
}

fn bits(r: &MultipassResult) -> Vec<u64> {
    r.road.samples().iter().map(|u| u.to_bits()).collect()
}

/// `Σ_{n=1}^{count} n^(b−1)`, summed directly here (independently of the library's sum).
fn decay_sum(count: usize, b: f64) -> f64 {
    (1..=count).map(|n| (n as f64).powf(b - 1.0)).sum()
}

#[test]
fn m_1_and_no_decay_written_out_equal_the_defaults_bit_for_bit() {
    let fig7: Value = serde_json::from_str(
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/scenarios/fig7-bilinear.json"
        ))
        .unwrap(),
    )
    .unwrap();
    let fig7 = set(fig7, "study.vehicles", json!(6));
    let plain = multipass(fig7.clone());
    let written = multipass(set(
        set(
            set(fig7, "study.passes_per_vehicle", json!(1)),
            "deformation.load",
            json!("dynamic"),
        ),
        "deformation.decay",
        json!({ "exponent": 1.0 }),
    ));
    assert_eq!(bits(&plain), bits(&written));
    assert_eq!(plain.amplitudes, written.amplitudes);
    assert_eq!(plain.phases, written.phases);
    assert_eq!(plain.metrics, written.metrics);
    assert_eq!(written.deposition.represented_passes, 6);
}

#[test]
fn the_total_load_settles_the_mean_by_the_weight_per_pass_from_momentum() {
    // quarter car, point contact: Σ_i load_i = 0 exactly from momentum (the cells tile the lap),
    // so the mean moves by p m g per pass. The tolerance 1e-9 covers the lap's periodicity
    // residual (steady_tol = 1e-10 relative, on ẏ, divided by the cell time) and round-off.
    let (p, g) = (0.01, 9.81);
    let total = multipass(set(
        quarter_car(0.0, p, 6, 64),
        "deformation.load",
        json!("total"),
    ));
    for (k, m) in total.metrics.iter().enumerate() {
        let expected = (k + 1) as f64 * p * 1.0 * g;
        assert!(
            (m.road.settlement - expected).abs() <= 1e-9 * expected,
            "pass {}: settlement {} vs p·m·g·k = {expected}",
            k + 1,
            m.road.settlement
        );
    }
    let d = &total.deposition;
    assert_eq!(d.predicted_settlement, Some(6.0 * p * g));
    assert_eq!((d.clamped_samples, d.clamped_passes), (0, 0));
    // on the dynamic load the mean does not move (the same momentum argument), and the linear
    // law's harmonics do not see the uniform settlement: the cascade agrees to the steady
    // tolerance (the only difference is the warm start's offset, converged away)
    let dynamic = multipass(quarter_car(0.0, p, 6, 64));
    for m in &dynamic.metrics {
        assert!(m.road.settlement.abs() <= 1e-9 * p * g);
    }
    for (a, b) in total.amplitudes.iter().zip(&dynamic.amplitudes) {
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() <= 1e-7 * y.abs().max(1e-3), "{x} vs {y}");
        }
    }
}

#[test]
fn the_half_car_settles_under_both_axles() {
    // both wheels cross every sample: the settlement per pass is p (S_f + S_r) = p m g
    let (p, m, g) = (2e-6, 700.0, 9.81);
    let scenario = json!({
        "vehicle": { "type": "half_car", "mass": m, "inertia": 1000.0,
                     "front": { "distance": 1.2, "suspension": { "stiffness": 25000.0, "damping": 2000.0 } },
                     "rear": { "distance": 1.4, "suspension": { "stiffness": 22000.0, "damping": 1800.0 } } },
        "road": { "profile": { "type": "harmonic", "wavelength": 4.0, "amplitude": 0.01 },
                  "ring_wavelengths": 2, "samples_per_wavelength": 64 },
        "speed": 10.0,
        "deformation": { "law": "linear", "p": p, "load": "total" },
        "study": { "type": "multipass", "vehicles": 3, "harmonics": 2 }
    });
    let r = multipass(scenario);
    for (k, metrics) in r.metrics.iter().enumerate() {
        let expected = (k + 1) as f64 * p * m * g;
        assert!(
            (metrics.road.settlement - expected).abs() <= 1e-9 * expected,
            "pass {}: {} vs {expected}",
            k + 1,
            metrics.road.settlement
        );
    }
    assert!((r.deposition.static_load - m * g).abs() <= 1e-12 * m * g);
}

#[test]
fn decay_and_pass_scaling_settle_by_the_sum_of_the_decay_weights() {
    // K = 4 steps of M = 3: represented passes 1..=12, settlement p m g Σ_{n≤12} n^(b−1) after
    // step 4 and Σ_{n≤3k} after step k
    let (p, g, b, m) = (0.01, 9.81, 0.6, 3);
    let scenario = set(
        set(
            quarter_car(0.0, p, 4, 64),
            "deformation",
            json!({ "law": "linear", "p": p, "load": "total", "decay": { "exponent": b } }),
        ),
        "study.passes_per_vehicle",
        json!(m),
    );
    let r = multipass(scenario);
    for (k, metrics) in r.metrics.iter().enumerate() {
        let expected = p * g * decay_sum((k + 1) * m, b);
        assert!(
            (metrics.road.settlement - expected).abs() <= 1e-9 * expected,
            "step {}: {} vs {expected}",
            k + 1,
            metrics.road.settlement
        );
    }
    assert_eq!(r.deposition.represented_passes, 12);
    assert!(
        r.predictions.iter().all(|p| p.result.is_err()),
        "decay: no constant-p prediction"
    );
}

#[test]
fn the_power_law_reads_the_total_load_by_default_and_is_linear_at_k_1() {
    let (p, g) = (0.01, 9.81);
    let power = multipass(set(
        quarter_car(0.0, p, 4, 64),
        "deformation",
        json!({ "law": "power", "p": p, "exponent": 1.0 }),
    ));
    assert_eq!(power.deposition.load, washboard::scenario::LoadBasis::Total);
    let linear = multipass(set(
        quarter_car(0.0, p, 4, 64),
        "deformation.load",
        json!("total"),
    ));
    // N^1 is N: the roads agree to the round-off of powf (a few ulps per pass)
    for (u, w) in power.road.samples().iter().zip(linear.road.samples()) {
        assert!((u - w).abs() <= 1e-12 * (1.0 + w.abs()), "{u} vs {w}");
    }
    let s = power.metrics.last().unwrap().road.settlement;
    assert!((s - 4.0 * p * g).abs() <= 1e-9 * 4.0 * p * g);
    // written out as the dynamic load, the old law: Δu = p·sgn(N)|N|, the mean stays
    let dynamic = multipass(set(
        quarter_car(0.0, p, 4, 64),
        "deformation",
        json!({ "law": "power", "p": p, "exponent": 1.0, "load": "dynamic" }),
    ));
    assert!(dynamic.metrics.last().unwrap().road.settlement.abs() <= 1e-9 * p * g);
}

#[test]
fn a_glued_wheel_pulling_the_road_is_clamped_counted_and_warned() {
    // fast and stiff on a deep road: the window-mean tension exceeds the weight (lift-off under
    // the bilateral contact), so the total load is negative at some samples
    let scenario = set(
        set(quarter_car(0.0, 1e-4, 2, 64), "speed", json!(1.0)),
        "deformation.load",
        json!("total"),
    );
    let scenario = set(scenario, "road.profile.amplitude", json!(30.0));
    // glued: under unilateral contact the wheel would fly instead of pulling
    let scenario = set(scenario, "vehicle.contact", json!("bilateral"));
    let r = multipass(scenario);
    let lifted: usize = r
        .metrics
        .iter()
        .map(|m| (m.contact.lift_off_fraction * r.road.len() as f64).round() as usize)
        .sum();
    assert!(lifted > 0, "the case must lift off");
    // a sample is clamped exactly where its total contact force Σ S − load is below zero
    assert_eq!(r.deposition.clamped_samples, lifted);
    assert!(
        r.warnings
            .iter()
            .any(|w| w.starts_with("deformation.load = \"total\"")),
        "{:?}",
        r.warnings
    );
}

/// The base harmonic's per-pass factor `g = 1 + p G f²` of the linear quarter car.
fn base_factor(p: f64, a: f64) -> Complex64 {
    let car = QuarterCar {
        mass: 1.0,
        suspension: Suspension::linear(1.0, 0.2),
    };
    let lin = LinearVehicle::quarter(&car).unwrap();
    let f = contact_patch_factor(1.0, a);
    Complex64::new(1.0, 0.0) + lin.passage_gain(0.8, 1.0).unwrap() * (p * f * f)
}

#[test]
fn a_scaled_linear_cascade_is_the_m_fold_step_and_stays_within_the_derived_bound() {
    let (p, a, m, k) = (0.002, 0.5, 10usize, 10usize);
    let g = base_factor(p, a);
    let z = g - 1.0;
    let scaled = multipass(set(
        quarter_car(a, p, k, 256),
        "study.passes_per_vehicle",
        json!(m),
    ));
    let single = multipass(quarter_car(a, p, k * m, 256));
    // 1. the scaled step is the linear law with M·p: the base follows |1 + M z|^k to the linear
    //    theory's 1e-6 (tests/multipass.rs: spline interpolation, far below)
    for step in 1..=k {
        let amp = scaled.amplitudes[step][0];
        let expected = (1.0 + z * m as f64).norm().powi(step as i32);
        assert!(
            (amp - expected).abs() <= 1e-6 * expected,
            "step {step}: {amp} vs {expected}"
        );
    }
    // 2. against V^(kM), the truth the scaling stands for, and against the M = 1 run at the same
    //    represented passes: within the derived bound E = K M (M−1)|z|²/2 (plus the 1e-6 of
    //    the numerics), and close to its leading term K M (M−1) Re(z²)/2
    let estimate = scaled
        .deposition
        .scaling
        .clone()
        .expect("M > 1 has an estimate")
        .expect("linear law");
    let bound = k as f64 * (m * (m - 1)) as f64 * z.norm_sqr() / 2.0;
    assert!(
        estimate.total >= bound * (1.0 - 1e-12),
        "the estimate covers the base"
    );
    let truth = g.norm().powi((k * m) as i32);
    let amp = scaled.amplitudes[k][0];
    let error = (amp / truth - 1.0).abs();
    let leading = k as f64 * (m * (m - 1)) as f64 * (z * z).re / 2.0;
    assert!(error <= bound + 1e-6, "error {error} > bound {bound}");
    assert!(
        (error - leading.abs()).abs() <= 0.2 * leading.abs() + 1e-6,
        "error {error} vs the leading term {leading}"
    );
    let against_single = (amp / single.amplitudes[k * m][0] - 1.0).abs();
    assert!(against_single <= bound + 2e-6, "{against_single} > {bound}");
    println!(
        "M = {m}, K = {k}: |z| = {:.4e}, error vs V^KM {error:.4e}, vs the M = 1 run {against_single:.4e}, bound {bound:.4e}, leading term {leading:.4e}",
        z.norm()
    );
    // the bound is above the warning threshold here: warned
    assert!(bound > washboard::plan::scaling::SCALING_ERROR_WARNING);
    assert!(
        scaled
            .warnings
            .iter()
            .any(|w| w.starts_with("study.passes_per_vehicle = 10")),
        "{:?}",
        scaled.warnings
    );
    assert!(
        !single
            .warnings
            .iter()
            .any(|w| w.contains("passes_per_vehicle")),
        "M = 1 is never warned"
    );
}

#[test]
fn a_small_scaled_change_is_not_warned() {
    // p 100x smaller: E = K M(M−1)|z|²/2 drops 10⁴-fold, below 1e-3
    let r = multipass(set(
        quarter_car(0.5, 2e-5, 10, 64),
        "study.passes_per_vehicle",
        json!(10),
    ));
    let e = r.deposition.scaling.clone().unwrap().unwrap();
    assert!(e.total < washboard::plan::scaling::SCALING_ERROR_WARNING);
    assert!(!r.warnings.iter().any(|w| w.contains("passes_per_vehicle")));
}

#[test]
fn fig7_scaled_by_10_stays_within_the_base_estimate_of_the_m_1_run() {
    // the shipped nonlinear case (bilinear damper, patch): 100 represented passes as 100 × 1 and
    // 10 × 10. The estimate comes from the vehicle's linear part; measured: 8.8e-2 against the
    // base's estimate 0.117 (docs/numerics.md), so the bound holds with room, not loosely
    let fig7: Value = serde_json::from_str(
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/scenarios/fig7-bilinear.json"
        ))
        .unwrap(),
    )
    .unwrap();
    let single = multipass(fig7.clone());
    let scaled = multipass(set(
        set(fig7, "study.vehicles", json!(10)),
        "study.passes_per_vehicle",
        json!(10),
    ));
    let e = scaled.deposition.scaling.clone().unwrap().unwrap();
    let error = (scaled.amplitudes[10][0] / single.amplitudes[100][0] - 1.0).abs();
    assert!(
        error <= e.base_total && error >= 0.5 * e.base_total,
        "error {error} vs the base estimate {}",
        e.base_total
    );
    assert!(
        e.total >= e.base_total,
        "the warning's maximum covers the base"
    );
    println!(
        "fig7 M = 10: base error {error:.4e}, base estimate {:.4e}, max estimate {:.4e}",
        e.base_total, e.total
    );
}

#[test]
fn the_power_law_on_the_total_load_settles_by_the_moments_of_the_load() {
    // linear car on a harmonic road: the window-mean dynamic load is a sampled sinusoid of mean
    // 0 (momentum) and relative spread δ = DLC, so with N = S(1 + δ sin θ)
    // mean N^k = S^k (1 + k(k−1)/2·DLC² + k(k−1)(k−2)(k−3)/24·(3/2)·DLC⁴ + O(DLC⁶))
    // (odd moments vanish; E sin⁴ = 3/8 = (3/2)(E sin²)²). k > 1 settles more than the
    // static load alone would (Jensen), k < 1 less.
    let (p, g): (f64, f64) = (1e-3, 9.81);
    for k in [1.5_f64, 0.5] {
        let r = multipass(set(
            quarter_car(0.0, p, 1, 64),
            "deformation",
            json!({ "law": "power", "p": p, "exponent": k }),
        ));
        let dlc: f64 = r.passes[0].dynamic_load_coefficient;
        let series = 1.0
            + k * (k - 1.0) / 2.0 * dlc.powi(2)
            + k * (k - 1.0) * (k - 2.0) * (k - 3.0) / 24.0 * 1.5 * dlc.powi(4);
        let expected = p * g.powf(k) * series;
        let settled = r.metrics[0].road.settlement;
        // the next term is O(DLC⁶) ≈ 1e-6 of the result at DLC ≈ 0.1; the spline road's
        // departure from a sinusoid is far below
        assert!(dlc > 0.05 && dlc < 0.3, "a visible but small spread: {dlc}");
        assert!(
            (settled - expected).abs() <= 1e-5 * expected,
            "k = {k}: {settled} vs {expected} (DLC {dlc})"
        );
        assert_eq!(k > 1.0, settled > p * g.powf(k), "Jensen");
        println!(
            "k = {k}: DLC {dlc:.4}, relative difference {:.3e}",
            settled / expected - 1.0
        );
    }
}
