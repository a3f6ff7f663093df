//! Unit tests of the scenario contract's types and overrides.

use super::*;
use serde_json::{Value, json};

#[test]
fn axis_values_are_the_decimals_a_user_writes() {
    // 0.0 … 0.9 in 10 steps and 0.3 … 2.5 in 12: every value is the nearest double of
    // its decimal i/10 and 0.3 + 0.2·i, parsed from the text (the accumulation
    // `from + step·i` gives 0.9000000000000001 and 0.7000000000000001).
    let a = Axis {
        group: (),
        from: 0.0,
        to: 0.9,
        n: 10,
    };
    for (i, v) in a.values().into_iter().enumerate() {
        assert_eq!(v, format!("0.{i}").parse::<f64>().unwrap(), "value {i}");
    }
    let b = Axis {
        group: (),
        from: 0.3,
        to: 2.5,
        n: 12,
    };
    for (i, v) in b.values().into_iter().enumerate() {
        let expected: f64 = format!("{}.{}", (3 + 2 * i) / 10, (3 + 2 * i) % 10)
            .parse()
            .unwrap();
        assert_eq!(v, expected, "value {i}");
    }
}

fn base() -> Value {
    json!({
        "vehicle": { "type": "quarter_car", "mass": 1.0,
            "suspension": { "stiffness": 1.0, "damping": 0.2, "bilinear": 0.5 } },
        "road": { "profile": { "type": "harmonic", "wavelength": std::f64::consts::TAU, "amplitude": 1.0 },
                  "ring_wavelengths": 8, "samples_per_wavelength": 256 },
        "speed": 1.5,
        "deformation": { "law": "linear", "p": 0.01 },
        "study": { "type": "multipass", "vehicles": 100, "harmonics": 10 }
    })
}

fn err(v: Value) -> ScenarioError {
    from_value(v, "x").unwrap_err()
}

#[test]
fn contract_example_parses_with_defaults() {
    let s = from_value(base(), "fig7").unwrap();
    assert_eq!(s.name, "fig7");
    assert_eq!(s.solver, SolverSpec::default());
    assert_eq!(s.gravity, 9.81);
    assert_eq!(
        s.study,
        StudySpec::Multipass {
            vehicles: 100,
            harmonics: 10,
            stop: stop::StopSpec::default(),
            snapshot_every: None,
            passes_per_vehicle: 1,
            track: track::TrackSpec::Harmonics,
        }
    );
    assert_eq!(s.road.samples(), 2048);
}

#[test]
fn errors_name_the_field_path() {
    let mut v = base();
    v["vehicle"]["suspension"]["stiffness"] = json!(-4.0);
    let e = err(v);
    assert_eq!(e.path, "vehicle.suspension.stiffness");
    assert_eq!(
        e.to_string(),
        "vehicle.suspension.stiffness: must be > 0, got -4"
    );

    let mut v = base();
    v["vehicle"]["suspension"]["stifness"] = json!(1.0);
    assert_eq!(err(v).path, "vehicle.suspension.stifness");

    let mut v = base();
    v["road"]["samples_per_wavelength"] = json!("many");
    assert_eq!(err(v).path, "road.samples_per_wavelength");

    let mut v = base();
    v["bogus"] = json!(1);
    assert_eq!(err(v).path, "bogus");

    let mut v = base();
    v["study"]["type"] = json!("amplification");
    v["study"].as_object_mut().unwrap().remove("vehicles");
    v["study"].as_object_mut().unwrap().remove("harmonics");
    assert_eq!(
        err(v).path,
        "study.type",
        "nonlinear vehicle in amplification"
    );
}

#[test]
fn multipass_combinations_are_checked_before_running() {
    let mut v = base();
    v["study"]["harmonics"] = json!(129);
    assert_eq!(
        err(v).path,
        "study.harmonics",
        "256 samples per wavelength resolve 128"
    );
    let mut v = base();
    v["vehicle"]["suspension"]["cubic_stiffness"] = json!(0.1);
    v["solver"] = json!({ "method": "exact" });
    assert_eq!(err(v).path, "solver.method");
}

#[test]
fn overrides_are_validated_like_the_file() {
    let mut v = base();
    apply_override(&mut v, "speed=20").unwrap();
    assert_eq!(from_value(v.clone(), "x").unwrap().speed, 20.0);
    apply_override(&mut v, "vehicle.suspension.damping=-1").unwrap();
    assert_eq!(err(v.clone()).path, "vehicle.suspension.damping");
    assert!(apply_override(&mut v, "speed").is_err());
    assert!(apply_override(&mut v, "speed.x=1").is_err());
}

fn fleet() -> Value {
    let mut v = base();
    let car = v["vehicle"].clone();
    let map = v.as_object_mut().unwrap();
    map.remove("vehicle");
    map.remove("speed");
    v["traffic"] = json!({ "classes": [
        { "name": "car", "share": 0.9, "vehicle": car, "speed": 0.8 },
        { "name": "truck", "share": 0.1, "vehicle": car, "speed": 1.2 } ] });
    v
}

/// `--set` reaches into list elements by index; the value set is the one the scenario holds.
#[test]
fn overrides_reach_list_elements_by_index() {
    let mut v = fleet();
    apply_override(&mut v, "traffic.classes[0].share=0.7").unwrap();
    apply_override(&mut v, "traffic.classes[1].share=0.3").unwrap();
    apply_override(&mut v, "traffic.classes[1].speed=1.5").unwrap();
    apply_override(&mut v, r#"traffic.classes[1].vehicle.contact="bilateral""#).unwrap();
    let s = from_value(v, "x").unwrap();
    let t = s.traffic.unwrap();
    assert_eq!((t.classes[0].share, t.classes[1].share), (0.7, 0.3));
    assert_eq!(t.classes[1].speed, traffic::SpeedSpec::Fixed(1.5));
    assert_eq!(t.classes[1].vehicle.contact(), ContactLaw::Bilateral);
    assert_eq!(t.classes[0].vehicle.contact(), ContactLaw::Unilateral);
    // A whole element replaced.
    let mut v = fleet();
    let car = v["traffic"]["classes"][0].clone();
    let mut bus = car.clone();
    bus["name"] = json!("bus");
    apply_override(&mut v, &format!("traffic.classes[1]={bus}")).unwrap();
    assert_eq!(v["traffic"]["classes"][1]["name"], "bus");

    let mut v = base();
    v["road"]["profile"] =
        json!({ "type": "iso8608", "class": "C", "seed": 1, "wavelengths": [0.5, 20.0] });
    apply_override(&mut v, "road.profile.wavelengths[0]=0.25").unwrap();
    assert_eq!(v["road"]["profile"]["wavelengths"], json!([0.25, 20.0]));
}

#[test]
fn a_bad_index_names_the_path() {
    let mut v = fleet();
    let e = apply_override(&mut v, "traffic.classes[9].share=0.3").unwrap_err();
    assert_eq!(
        e.to_string(),
        "traffic.classes[9]: index 9 out of range (2 classes)"
    );
    let e = apply_override(&mut v, "speed[0]=1").unwrap_err();
    assert_eq!(e.path, "speed[0]", "speed is not given in a fleet: {e}");
    let mut v = base();
    let e = apply_override(&mut v, "speed[0]=1").unwrap_err();
    assert_eq!(e.path, "speed");
    assert!(e.message.contains("not a list (a number)"), "{e}");
    let e = apply_override(&mut v, "road.profile.wavelengths[0]=1").unwrap_err();
    assert_eq!(
        e.to_string(),
        "road.profile.wavelengths[0]: index 0 out of range (road.profile.wavelengths is not given)"
    );
    let e = apply_override(&mut v, "vehicle[0].mass=1").unwrap_err();
    assert_eq!(e.path, "vehicle");
    assert!(e.message.contains("not a list (an object)"), "{e}");
    for bad in [
        "traffic.classes[01].share=1",
        "a[-1]=1",
        "a[x]=1",
        "a..b=1",
        "[0]=1",
    ] {
        let e = apply_override(&mut v, bad).unwrap_err();
        assert_eq!(e.path, "--set", "{bad}: {e}");
        assert!(e.message.contains("bad field path"), "{e}");
    }
    let mut v = fleet();
    v["traffic"]["classes"] = json!([v["traffic"]["classes"][0].clone()]);
    let e = apply_override(&mut v, "traffic.classes[1].share=1").unwrap_err();
    assert_eq!(e.message, "index 1 out of range (1 class)");
    // An element's value is validated like the file's, the error at the element's path.
    let mut v = fleet();
    apply_override(&mut v, "traffic.classes[1].speed=-1").unwrap();
    assert_eq!(err(v).path, "traffic.classes[1].speed");
}

/// An array where an object (or a value) is meant is an error at its path, never read
/// positionally; a duplicate key inside a `--set` value is an error too.
#[test]
fn arrays_and_duplicate_keys_are_errors_with_the_field_path() {
    let mut v = base();
    apply_override(&mut v, "solver=[1,2]").unwrap();
    let e = err(v);
    assert_eq!(e.path, "solver");
    assert!(e.message.contains("[1,2]"), "{e}");
    let mut v = base();
    v["road"]["profile"]["amplitude"] = json!([1.0]);
    assert_eq!(err(v).path, "road.profile.amplitude");
    let mut v = base();
    let e = apply_override(&mut v, r#"solver={"rtol": 1e-6, "rtol": 1e-3}"#).unwrap_err();
    assert_eq!(e.path, "solver.rtol");
    assert!(e.message.contains("duplicate key"), "{e}");
}
