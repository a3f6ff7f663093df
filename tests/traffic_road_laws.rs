//! The road laws of traffic: a class's own traction (`traffic.classes[i].traction`) — a driven
//! class beside a towed one moves material the other way, and the fleet's road follows the
//! product of each class's factor of the linear theory, written here — and a traffic flow in
//! vehicles per hour as the time between vehicles of the relaxation.

use serde_json::{Value, json};
use std::f64::consts::TAU;
use washboard::scenario::from_value;

const P: f64 = 0.05;
const D: f64 = 0.002;
const KAPPA: f64 = 0.02;
const C_RR: f64 = 0.3;
const A: f64 = 0.5;

fn class(name: &str, traction: Option<f64>) -> Value {
    let mut c = json!({
        "name": name, "share": 0.5, "speed": 0.8,
        "vehicle": { "type": "quarter_car", "mass": 1.0, "contact_length": A,
                     "suspension": { "stiffness": 1.0, "damping": 0.2 } }
    });
    if let Some(t) = traction {
        c["traction"] = json!(t);
    }
    c
}

/// Two classes of the same linear car at 0.8 m/s, alternating (cyclic), on a harmonic ring of
/// wavelength 2π m (k = 1 rad/m), with relaxation and transport (towed: τ = 0).
fn scenario(second_traction: Option<f64>, vehicles: usize) -> Value {
    json!({
        "traffic": { "seed": 1, "order": "cyclic",
                     "classes": [class("towed", None), class("driven", second_traction)] },
        "road": { "profile": { "type": "harmonic", "wavelength": TAU, "amplitude": 1.0 },
                  "ring_wavelengths": 4, "samples_per_wavelength": 256 },
        "deformation": { "law": "linear", "p": P, "relaxation": { "diffusivity": D },
                         "transport": { "coefficient": KAPPA, "rolling_resistance": C_RR } },
        "solver": { "method": "exact" },
        "study": { "type": "multipass", "vehicles": vehicles, "harmonics": 2 }
    })
}

fn final_base_amplitude(v: Value, tag: &str) -> f64 {
    let (cascade, _) = crate::csv_table::run_cascade(v, tag);
    let a = &cascade["A1"];
    a[a.len() - 1] / a[0]
}

/// `|g(τ)|` = |e^(−D k²)(1 + p G T + i k κ (C_rr − τ) G T)| at k = 1 (tests/road_laws.rs).
fn factor(traction: f64) -> f64 {
    crate::road_laws::lumped_factor(P, D, KAPPA * (C_RR - traction), A).norm()
}

#[test]
fn a_driven_class_moves_the_road_by_its_own_traction() {
    // 20 alternating passes: 10 of each class; a linear car's factors multiply whatever their
    // order, so the base grows by |g(0)|^10 |g(0.8)|^10. 1e-6 relative: the spline's reading of
    // the mode at 256 samples a wavelength, as the one-class check.
    let expected = factor(0.0).powi(10) * factor(0.8).powi(10);
    let same = factor(0.0).powi(20);
    assert!(
        (expected - same).abs() > 1e-3 * same,
        "the traction must change the factor visibly"
    );
    let got = final_base_amplitude(scenario(Some(0.8), 20), "driven");
    assert!(
        (got - expected).abs() <= 1e-6 * expected,
        "{got} vs {expected}"
    );
}

#[test]
fn a_class_traction_needs_the_transport_and_a_finite_value() {
    let mut no_transport = scenario(Some(0.8), 2);
    no_transport["deformation"]
        .as_object_mut()
        .unwrap()
        .remove("transport");
    let s = from_value(no_transport, "bad").unwrap();
    match washboard::run(&s) {
        Err(washboard::Error::Invalid(e)) => assert_eq!(e.path, "traffic.classes[1].traction"),
        other => panic!("expected a refusal, got {other:?}"),
    }
    let mut text = scenario(None, 2);
    text["traffic"]["classes"][1]["traction"] = json!("fast");
    let e = from_value(text, "bad").unwrap_err();
    assert_eq!(e.path, "traffic.classes[1].traction");
}

#[test]
fn a_traffic_flow_is_the_interval_between_vehicles() {
    // 240 vehicles per hour are one every 15 s: the same relaxation, the same run identity.
    let with = |relaxation: Value| {
        let mut v = scenario(None, 2);
        v["deformation"]["relaxation"] = relaxation;
        from_value(v, "flow").map(|s| washboard::Plan::new(&s).unwrap().identity)
    };
    let by_flow = with(json!({ "per_second": 1e-4, "flow": 240.0 })).unwrap();
    let by_interval = with(json!({ "per_second": 1e-4, "interval": 15.0 })).unwrap();
    assert_eq!(by_flow, by_interval);
    let both = with(json!({ "per_second": 1e-4, "flow": 240.0, "interval": 15.0 }));
    assert_eq!(both.unwrap_err().path, "deformation.relaxation.flow");
    let zero = with(json!({ "per_second": 1e-4, "flow": 0.0 }));
    assert_eq!(zero.unwrap_err().path, "deformation.relaxation.flow");
    let none = with(json!({ "per_second": 1e-4 }));
    assert_eq!(none.unwrap_err().path, "deformation.relaxation.interval");
}
