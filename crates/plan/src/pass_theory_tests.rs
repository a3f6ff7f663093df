//! The pass theory against values derived here from the linear gain alone: the short-wave report
//! with point contact's cell factor, and the fleet's pass-scaling estimate.

use crate::MultipassPlan;
use num_complex::Complex64;
use serde_json::{Value, json};
use std::f64::consts::{PI, TAU};
use washboard_harmonic::linear::LinearVehicle;
use washboard_scenario::from_value;
use washboard_vehicle::{QuarterCar, Suspension};

/// `sin x / x`, written here (not the road crate's) so the test is independent of it.
fn sinc(x: f64) -> f64 {
    if x == 0.0 { 1.0 } else { x.sin() / x }
}

fn gain(mass: f64, damping: f64, speed: f64, k: f64) -> Complex64 {
    let car = QuarterCar {
        mass,
        suspension: Suspension::linear(1.0, damping),
    };
    LinearVehicle::quarter(&car)
        .unwrap()
        .passage_gain(speed, k)
        .unwrap()
}

fn car(mass: f64, damping: f64, contact_length: f64) -> Value {
    json!({ "type": "quarter_car", "mass": mass,
            "suspension": { "stiffness": 1.0, "damping": damping },
            "contact_length": contact_length })
}

/// A linear multipass scenario on a harmonic ring of wavelength 2π m, 4 wavelengths.
fn scenario(samples: usize, p: f64, vehicles: usize, passes: usize) -> Value {
    json!({
        "road": { "profile": { "type": "harmonic", "wavelength": TAU, "amplitude": 1.0 },
                  "ring_wavelengths": 4, "samples_per_wavelength": samples },
        "deformation": { "law": "linear", "p": p },
        "study": { "type": "multipass", "vehicles": vehicles, "harmonics": 2,
                   "passes_per_vehicle": passes }
    })
}

fn plan(v: Value) -> MultipassPlan {
    MultipassPlan::new(&from_value(v, "t").unwrap()).unwrap()
}

#[test]
fn point_contact_short_wave_carries_the_cell_factor() {
    // 16 samples per wavelength: the cell factor at the base is sinc(π/16) = 0.99359, so the
    // report without it (|1 + pG|) is off by ~1e-4 in the growth factor; with it the plan's
    // report and this formula differ only by rounding (1e-14 relative: a few ulps of |z|).
    let (speed, p, samples) = (0.8, 0.05, 16);
    let mut v = scenario(samples, p, 3, 1);
    v["vehicle"] = car(1.0, 0.2, 0.0);
    v["speed"] = json!(speed);
    let sw = plan(v).short_wave.unwrap();
    let base =
        (Complex64::new(1.0, 0.0) + gain(1.0, 0.2, speed, 1.0) * (p * sinc(PI / 16.0))).norm();
    let uncorrected = (Complex64::new(1.0, 0.0) + gain(1.0, 0.2, speed, 1.0) * p).norm();
    assert!(
        (sw.base_growth_factor - base).abs() <= 1e-14 * base,
        "{} vs {base}",
        sw.base_growth_factor
    );
    assert!(
        (uncorrected - base).abs() > 1e-5,
        "the cell factor must matter here"
    );
    // Every resolved bin m = 1..=N/2 (N = 64, Δx = π/8, k = m/4): the largest of
    // |1 + pG(k) sinc(kΔx/2)|.
    let (n, dx) = (4 * samples, TAU / samples as f64);
    let mut best = (0.0, 0);
    for m in 1..=n / 2 {
        let k = TAU * m as f64 / (n as f64 * dx);
        let g =
            (Complex64::new(1.0, 0.0) + gain(1.0, 0.2, speed, k) * (p * sinc(0.5 * k * dx))).norm();
        if g > best.0 {
            best = (g, m);
        }
    }
    assert_eq!(sw.bin, best.1);
    assert!((sw.max_growth_factor - best.0).abs() <= 1e-14 * best.0);
    assert_eq!(sw.at_nyquist, best.1 == n / 2);
}

#[test]
fn the_fleet_scaling_estimate_weighs_every_class_by_its_share() {
    // Two classes, one on a patch (T = sinc²(ka/2)), one on point contact (T = sinc(kΔx/2)), at
    // M = 4 over K = 10 steps: E = K·M(M−1)/2·max_k Σ_c s_c|p G_c(k) T_c(k)|². Same formula,
    // other rounding order: 1e-12 relative.
    let (p, vehicles, m, samples) = (0.01, 10, 4, 32);
    let mut v = scenario(samples, p, vehicles, m);
    v["traffic"] = json!({ "seed": 1, "classes": [
        { "name": "light", "share": 0.7, "vehicle": car(1.0, 0.2, 0.5), "speed": 0.8 },
        { "name": "heavy", "share": 0.3, "vehicle": car(3.0, 3.0, 0.0), "speed": 0.6 } ] });
    let e = plan(v).scaling.unwrap().unwrap();
    let (n, dx) = (4 * samples, TAU / samples as f64);
    let z2 = |k: f64| {
        let light = gain(1.0, 0.2, 0.8, k) * (p * sinc(0.25 * k).powi(2));
        let heavy = gain(3.0, 3.0, 0.6, k) * (p * sinc(0.5 * k * dx));
        0.7 * light.norm_sqr() + 0.3 * heavy.norm_sqr()
    };
    let light_only = |k: f64| (gain(1.0, 0.2, 0.8, k) * (p * sinc(0.25 * k).powi(2))).norm_sqr();
    let mut best = (0.0_f64, 0.0_f64);
    let mut first = 0.0_f64;
    for bin in 1..=n / 2 {
        let k = TAU * bin as f64 / (n as f64 * dx);
        if z2(k) > best.0 {
            best = (z2(k), k);
        }
        first = first.max(light_only(k));
    }
    let factor = (vehicles * m * (m - 1)) as f64 / 2.0;
    let expected = factor * best.0;
    assert!(
        (e.total - expected).abs() <= 1e-12 * expected,
        "{} vs {expected}",
        e.total
    );
    assert!((e.wavelength - TAU / best.1).abs() <= 1e-12 * e.wavelength);
    assert!((e.base_total - factor * z2(1.0)).abs() <= 1e-12 * e.base_total);
    // The first class alone (the old estimate) is well below the fleet's here: the heavy,
    // strongly damped class on point contact dominates the short waves.
    assert!(
        factor * first < 0.5 * expected,
        "{} vs {expected}",
        factor * first
    );
}

#[test]
fn hardened_factors_follow_the_uniform_settlement() {
    // β = 1, s₀ = 0.01 m, p N = 0.005 m per pass: p_1 = p, S̄_2 = 0.005, p_2 = p/1.5,
    // S̄_3 = 0.005 + 0.005/1.5, p_3 = p/(1 + S̄_3/s₀). Exact arithmetic up to rounding (1e-15).
    let h = washboard_road::Hardening {
        settlement_scale: 0.01,
        exponent: 1.0,
    };
    let (p, load) = (1e-3, 5.0);
    let f = crate::pass_theory::hardened_factors(p, &h, load, 3);
    let s3 = 0.005 + 0.005 / 1.5;
    let expected = [p, p / 1.5, p / (1.0 + s3 / 0.01)];
    for (got, want) in f.iter().zip(expected) {
        assert!((got - want).abs() <= 1e-15 * want, "{got} vs {want}");
    }
    let none = washboard_road::Hardening {
        settlement_scale: 0.01,
        exponent: 0.0,
    };
    assert!(
        crate::pass_theory::hardened_factors(p, &none, load, 4)
            .iter()
            .all(|&x| x == p)
    );
}

#[test]
fn the_run_identity_holds_the_road_laws_only_where_set() {
    // Absent laws leave the canonical form (so every earlier id and checkpoint) as it was; each
    // set law enters it, and changing any of its fields changes the digest.
    use crate::identity::{canonical, digest};
    let mut v = scenario(32, 0.01, 2, 1);
    v["vehicle"] = car(1.0, 0.2, 0.0);
    v["speed"] = json!(0.8);
    let id = |v: &Value| digest(&canonical(&from_value(v.clone(), "t").unwrap(), None));
    let plain = canonical(&from_value(v.clone(), "t").unwrap(), None);
    assert!(plain["deformation"].get("relaxation").is_none());
    assert!(plain["deformation"].get("transport").is_none());
    assert!(plain["deformation"].get("hardening").is_none());
    let base = id(&v);
    let mut ids = vec![base.clone()];
    for (name, law) in [
        ("relaxation", json!({ "diffusivity": 1e-4 })),
        ("relaxation", json!({ "diffusivity": 2e-4 })),
        (
            "relaxation",
            json!({ "diffusivity": 1e-4, "repose_angle": 30.0 }),
        ),
        ("transport", json!({ "coefficient": 1e-6 })),
        ("transport", json!({ "coefficient": 1e-6, "traction": 0.1 })),
    ] {
        let mut w = v.clone();
        w["deformation"][name] = law;
        ids.push(id(&w));
    }
    let mut w = v.clone();
    w["deformation"]["load"] = json!("total");
    let total = id(&w);
    w["deformation"]["hardening"] = json!({ "settlement_scale": 0.01, "exponent": 1.0 });
    ids.push(total);
    ids.push(id(&w));
    let mut unique = ids.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(
        unique.len(),
        ids.len(),
        "every law and field changes the id: {ids:?}"
    );
}
