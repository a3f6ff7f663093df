//! The rigid wheel (`vehicle.contact_model: "rigid_wheel"`) through the multipass campaign:
//! about a flat road its shifted deposit is a diffusion of `E = p·ΣS·R_Δ` per pass under the
//! total load (the linear theory, written here), bridging keeps the mean settlement's momentum
//! balance, and bad input names its field.

use num_complex::Complex64;
use serde_json::{Value, json};
use std::f64::consts::{PI, TAU};
use washboard::scenario::from_value;

const BODY: f64 = 400.0;
const WHEEL: f64 = 40.0;
const RADIUS: f64 = 0.3;
const G: f64 = 9.81;

/// A two-mass quarter car with a rigid wheel of radius 0.3 m at 10 m/s on a harmonic ring
/// (4 wavelengths of 2 m, `per` samples each) of amplitude `amplitude` [m], under the linear law
/// p [m/N] on the total load, glued (`bilateral`).
fn scenario(amplitude: f64, per: usize, p: f64, vehicles: usize) -> Value {
    json!({
        "vehicle": { "type": "quarter_car", "mass": BODY,
                     "suspension": { "stiffness": 20000.0, "damping": 1500.0 },
                     "wheel": { "mass": WHEEL, "radius": RADIUS,
                                "tyre": { "stiffness": 200000.0, "damping": 100.0 } },
                     "contact_model": "rigid_wheel", "contact": "bilateral" },
        "road": { "profile": { "type": "harmonic", "wavelength": 2.0, "amplitude": amplitude },
                  "ring_wavelengths": 4, "samples_per_wavelength": per },
        "speed": 10.0,
        "deformation": { "law": "linear", "p": p, "load": "total" },
        "gravity": G,
        "study": { "type": "multipass", "vehicles": vehicles, "harmonics": 2 }
    })
}

/// The run's `cascade.csv` columns A1 and phi1 per vehicle, and its summary.
fn base_cascade(v: Value, tag: &str) -> (Vec<(f64, f64)>, Value) {
    let (cascade, summary) = crate::csv_table::run_cascade(v, tag);
    let rows = cascade["A1"].iter().zip(&cascade["phi1"]);
    (rows.map(|(a, phi)| (*a, *phi)).collect(), summary)
}

#[test]
fn about_a_flat_road_the_rigid_wheel_adds_the_diffusion_of_its_shifted_static_load() {
    // g = 1 + p G sinc(kΔx/2) − E k sin(kΔx)/Δx, E = p (m_b + m_w) g R_Δ,
    // R_Δ = Δx²/(2 sag₁), sag₁ = R − √(R² − Δx²): the point deposit of the seen road (the
    // envelope equals the road while slopes stay below Δx/(2R): amplitude 1e-7 m) plus the
    // static load landing R_Δ·u' ahead (its spectral divergence). G is the linear two-mass
    // car's passage gain. Tolerance: 1e-4 of the per-pass change |g| − 1 per pass, compounded
    // (the same car in point contact follows its theory to 1e-8 of the change: the spline of
    // 128 samples a wavelength reads a mode to (kΔx)⁴/384 ≈ 1.5e-8).
    let (per, p, vehicles) = (128usize, 2e-8, 20usize);
    let dx = 2.0 / per as f64;
    let k = PI;
    let (cascade, _) = base_cascade(scenario(1e-7, per, p, vehicles), "theory");
    let vehicle = washboard::scenario::from_value(scenario(1e-7, per, p, vehicles), "rigid")
        .unwrap()
        .vehicle;
    let gain = washboard::plan::linear::linear_vehicle(&vehicle)
        .unwrap()
        .passage_gain(10.0, k)
        .unwrap();
    let sag = RADIUS - (RADIUS * RADIUS - dx * dx).sqrt();
    let r_eff = dx * dx / (2.0 * sag);
    let e = p * (BODY + WHEEL) * G * r_eff;
    let x = 0.5 * k * dx;
    let envelope = -e * k * (k * dx).sin() / dx;
    let factor = Complex64::new(1.0 + envelope, 0.0) + gain * (p * x.sin() / x);
    let patch_only = Complex64::new(1.0, 0.0) + gain * (p * x.sin() / x);
    let change = (factor.norm() - 1.0).abs();
    assert!(
        (factor.norm() - patch_only.norm()).abs() > 0.5 * change,
        "the shifted deposit must change the factor visibly"
    );
    let (a0, phi0) = cascade[0];
    for (n, &(a, phi)) in cascade.iter().enumerate().skip(1) {
        let expected = factor.norm().powi(n as i32);
        let tolerance = 1e-4 * n as f64 * change;
        assert!(
            (a / a0 - expected).abs() <= tolerance * expected,
            "pass {n}: {} vs {expected}",
            a / a0
        );
        let turn = phi - phi0 - n as f64 * factor.arg();
        let turn = (turn + PI).rem_euclid(TAU) - PI;
        assert!(turn.abs() <= tolerance, "pass {n}: phase off by {turn}");
    }
}

#[test]
fn bridged_troughs_keep_the_mean_settlement_of_the_whole_weight() {
    // A 0.25 m wave (k = 8π) of 10 mm under a 0.3 m wheel: A k² R = 1.9 > 1, so the wheel
    // bridges every trough and those samples receive nothing. Whatever the contact, every
    // position's load lands on one sample and the remainder's flux moves no mean, so the mean
    // settles by p·(m_b + m_w)·g per pass (the momentum balance,
    // `deposition.predicted_settlement`; 1e-9 relative: the sums' rounding over 256 samples).
    // At 0.5 m/s (2 Hz) the dynamic load, ~m ω² A ≈ 0.7 kN, stays below the 4.3 kN static load:
    // no total load is clamped.
    let mut v = scenario(0.01, 32, 1e-8, 5);
    v["road"]["profile"]["wavelength"] = json!(0.25);
    v["road"]["ring_wavelengths"] = json!(8);
    v["speed"] = json!(0.5);
    let (_, summary) = base_cascade(v, "bridged");
    let d = &summary["deposition"]["mean_settlement"];
    let (got, predicted) = (
        d["final"].as_f64().unwrap(),
        d["momentum_prediction"].as_f64().unwrap(),
    );
    assert!((predicted - 5.0 * 1e-8 * (BODY + WHEEL) * G).abs() <= 1e-12 * predicted.abs());
    assert!(
        (got - predicted).abs() <= 1e-9 * predicted.abs(),
        "{got} vs {predicted}"
    );
}

fn refused(v: Value) -> String {
    let s = match from_value(v, "bad") {
        Err(e) => return e.path,
        Ok(s) => s,
    };
    match washboard::run(&s) {
        Err(washboard::Error::Invalid(e)) => e.path,
        other => panic!("expected a refusal, got {other:?}"),
    }
}

#[test]
fn bad_rigid_wheels_name_their_field() {
    let base = || scenario(1e-3, 64, 1e-8, 2);
    let mut no_radius = base();
    no_radius["vehicle"]["wheel"]
        .as_object_mut()
        .unwrap()
        .remove("radius");
    assert_eq!(refused(no_radius), "vehicle.wheel.radius");
    let mut negative = base();
    negative["vehicle"]["wheel"]["radius"] = json!(-0.3);
    assert_eq!(refused(negative), "vehicle.wheel.radius");
    let mut patch = base();
    patch["vehicle"]["contact_length"] = json!(0.2);
    assert_eq!(refused(patch), "vehicle.contact_length");
    let mut radius_without_model = base();
    radius_without_model["vehicle"]
        .as_object_mut()
        .unwrap()
        .remove("contact_model");
    assert_eq!(refused(radius_without_model), "vehicle.wheel.radius");
    let mut unknown = base();
    unknown["vehicle"]["contact_model"] = json!("disc");
    assert_eq!(refused(unknown), "vehicle.contact_model");
    let mut longer_than_the_ring = base();
    longer_than_the_ring["vehicle"]["wheel"]["radius"] = json!(5.0);
    assert_eq!(refused(longer_than_the_ring), "vehicle.wheel.radius");
    let mut overshooting = base();
    overshooting["deformation"]["p"] = json!(1e-6);
    assert_eq!(refused(overshooting), "deformation.p");
    let mut power = base();
    power["deformation"] = json!({ "law": "power", "p": 1e-8, "exponent": 1.5 });
    assert_eq!(refused(power), "vehicle.contact_model");
}

#[test]
fn a_one_class_fleet_with_a_rigid_wheel_is_the_single_vehicle_bit_for_bit() {
    // The class's wheel, envelope and shifted deposit are planned per class: a fleet of one
    // class at one speed must drive exactly the single vehicle's passes.
    let single = scenario(0.003, 64, 2e-8, 6);
    let mut fleet = single.clone();
    let vehicle = fleet.as_object_mut().unwrap().remove("vehicle").unwrap();
    fleet.as_object_mut().unwrap().remove("speed");
    fleet["traffic"] = json!({ "classes": [
        { "name": "car", "share": 1.0, "speed": 10.0, "vehicle": vehicle } ] });
    let (a, _) = base_cascade(single, "single");
    let (b, _) = base_cascade(fleet, "fleet");
    assert_eq!(a.len(), b.len());
    for ((a, pa), (b, pb)) in a.iter().zip(&b) {
        assert_eq!(a.to_bits(), b.to_bits());
        assert_eq!(pa.to_bits(), pb.to_bits());
    }
}
