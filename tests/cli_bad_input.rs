//! Bad input through the `washboard` binary: every class (unknown fields, wrong types, missing
//! fields, non-physical and non-finite values, bad files and `--set` overrides, unsupported
//! combinations, unknown types, duplicate keys, ignored or overridden fields, profiles that are
//! not regular files) exits with 2, one line on stderr naming the file and the field path, and
//! leaves no output folder.

use super::cli::{TempDir, quarter_car, sets, steady_car, text, washboard};
use serde_json::{Value, json};
use std::path::Path;

/// A valid linear half car, `amplification` study.
fn half_car() -> Value {
    json!({
        "name": "hc",
        "vehicle": { "type": "half_car", "mass": 700.0, "inertia": 1000.0,
            "front": { "distance": 1.2, "suspension": { "stiffness": 25000.0, "damping": 800.0 } },
            "rear": { "distance": 1.4, "suspension": { "stiffness": 22000.0, "damping": 704.0 } } },
        "road": { "profile": { "type": "harmonic", "wavelength": 4.0, "amplitude": 0.01 },
                  "ring_wavelengths": 1, "samples_per_wavelength": 64 },
        "speed": 10.0,
        "deformation": { "law": "linear", "p": 2e-5 },
        "study": { "type": "amplification" }
    })
}

/// Asserts that `check` and `run` both reject `file` (with `overrides`) with exit 2, exactly one
/// line on stderr that names `file_shown` and contains `needle` (the field path), and that `run`
/// leaves neither its `--out` folder nor a default `out/` behind.
pub(crate) fn assert_rejected(file: &Path, overrides: &[&str], needle: &str) {
    let tmp = TempDir::new("bad");
    let out_dir = tmp.path().join("result");
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let file_arg = file.display().to_string();
    for mut args in [
        vec!["check".to_string(), file_arg.clone()],
        vec![
            "run".to_string(),
            file_arg.clone(),
            "--out".into(),
            out_dir.display().to_string(),
        ],
        vec!["run".to_string(), file_arg.clone()],
    ] {
        args.extend(sets(&overrides));
        let out = washboard(tmp.path(), &args);
        let stderr = text(&out.stderr);
        let what = format!("washboard {}: stderr {stderr:?}", args.join(" "));
        assert_eq!(out.status.code(), Some(2), "{what}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {what}");
        assert!(stderr.contains(&file_arg), "names the file: {what}");
        assert!(stderr.contains(needle), "names `{needle}`: {what}");
        assert!(out.stdout.is_empty(), "nothing on stdout: {what}");
        assert!(!out_dir.exists(), "left {}: {what}", out_dir.display());
        assert!(!tmp.path().join("out").exists(), "left out/: {what}");
    }
}

/// `base` with the JSON pointer `pointer` set to `value` (or removed when `None`).
fn with(base: Value, pointer: &str, value: Option<Value>) -> Value {
    let mut v = base;
    let (parent, key) = pointer.rsplit_once('/').unwrap();
    let obj = v
        .pointer_mut(parent)
        .and_then(Value::as_object_mut)
        .unwrap_or_else(|| panic!("no object at {parent}"));
    match value {
        Some(x) => {
            obj.insert(key.to_string(), x);
        }
        None => {
            obj.remove(key);
        }
    }
    v
}

/// Writes `value` to a temp scenario and asserts that it is rejected naming `path`.
fn assert_bad_value(value: Value, path: &str) {
    let tmp = TempDir::new("scenario");
    let file = tmp.scenario("bad.json", &value);
    assert_rejected(&file, &[], path);
}

#[test]
fn unknown_fields_are_rejected_with_their_path() {
    assert_bad_value(
        with(
            quarter_car(),
            "/vehicle/suspension/stifness",
            Some(json!(1.0)),
        ),
        "vehicle.suspension.stifness",
    );
    assert_bad_value(
        with(
            half_car(),
            "/vehicle/front/suspension/stifness",
            Some(json!(1.0)),
        ),
        "vehicle.front.suspension.stifness",
    );
    assert_bad_value(
        with(quarter_car(), "/road/profile/wavelenght", Some(json!(1.0))),
        "road.profile.wavelenght",
    );
    assert_bad_value(with(quarter_car(), "/bogus", Some(json!(1))), "bogus");
}

#[test]
fn wrong_types_are_rejected_with_their_path() {
    assert_bad_value(
        with(quarter_car(), "/vehicle/mass", Some(json!("heavy"))),
        "vehicle.mass",
    );
    assert_bad_value(
        with(
            half_car(),
            "/vehicle/rear/suspension/damping",
            Some(json!([1.0])),
        ),
        "vehicle.rear.suspension.damping",
    );
    assert_bad_value(
        with(
            quarter_car(),
            "/road/samples_per_wavelength",
            Some(json!(64.5)),
        ),
        "road.samples_per_wavelength",
    );
    assert_bad_value(with(quarter_car(), "/speed", Some(json!(null))), "speed");
    assert_bad_value(
        with(quarter_car(), "/vehicle", Some(json!("car"))),
        "vehicle",
    );
}

#[test]
fn missing_required_fields_are_rejected_with_their_path() {
    assert_bad_value(with(quarter_car(), "/speed", None), "speed");
    assert_bad_value(
        with(quarter_car(), "/vehicle/suspension/stiffness", None),
        "stiffness",
    );
    // The path names the missing field itself, at the top level too (found by the fuzzer).
    assert_bad_value(
        with(quarter_car(), "/speed", None),
        ": speed: missing field",
    );
    assert_bad_value(
        with(quarter_car(), "/vehicle", None),
        ": vehicle: missing field",
    );
    assert_bad_value(
        with(quarter_car(), "/vehicle/suspension/stiffness", None),
        "vehicle.suspension.stiffness: missing field",
    );
}

#[test]
fn non_physical_values_are_rejected_with_their_path() {
    let cases: Vec<(Value, &str)> = vec![
        (
            with(quarter_car(), "/vehicle/mass", Some(json!(0.0))),
            "vehicle.mass",
        ),
        (
            with(quarter_car(), "/vehicle/mass", Some(json!(-2.0))),
            "vehicle.mass",
        ),
        (
            with(half_car(), "/vehicle/mass", Some(json!(0.0))),
            "vehicle.mass",
        ),
        (
            with(half_car(), "/vehicle/inertia", Some(json!(-1000.0))),
            "vehicle.inertia",
        ),
        (
            with(
                quarter_car(),
                "/vehicle/suspension/stiffness",
                Some(json!(0.0)),
            ),
            "vehicle.suspension.stiffness",
        ),
        (
            with(
                half_car(),
                "/vehicle/front/suspension/stiffness",
                Some(json!(-25000.0)),
            ),
            "vehicle.front.suspension.stiffness",
        ),
        (
            with(
                half_car(),
                "/vehicle/rear/suspension/damping",
                Some(json!(-1.0)),
            ),
            "vehicle.rear.suspension.damping",
        ),
        (
            with(half_car(), "/vehicle/front/distance", Some(json!(0.0))),
            "vehicle.front.distance",
        ),
        (
            with(half_car(), "/vehicle/rear/distance", Some(json!(-1.4))),
            "vehicle.rear.distance",
        ),
        (
            with(quarter_car(), "/road/profile/wavelength", Some(json!(0.0))),
            "road.profile.wavelength",
        ),
        (
            with(quarter_car(), "/road/profile/wavelength", Some(json!(-4.0))),
            "road.profile.wavelength",
        ),
        (with(quarter_car(), "/speed", Some(json!(0.0))), "speed"),
        (with(quarter_car(), "/speed", Some(json!(-1.7))), "speed"),
        (
            with(
                quarter_car(),
                "/road/samples_per_wavelength",
                Some(json!(0)),
            ),
            "road.samples_per_wavelength",
        ),
        (
            with(
                quarter_car(),
                "/road/samples_per_wavelength",
                Some(json!(-64)),
            ),
            "road.samples_per_wavelength",
        ),
        (
            with(quarter_car(), "/road/ring_wavelengths", Some(json!(0))),
            "road.ring_wavelengths",
        ),
    ];
    for (value, path) in cases {
        assert_bad_value(value, path);
    }
}

/// JSON cannot hold NaN or ∞: an overflowing literal in the file, and `NaN`/`inf` through
/// `--set`, must still be rejected naming the field.
#[test]
fn non_finite_numbers_are_rejected_with_their_path() {
    let tmp = TempDir::new("nonfinite");
    let good = serde_json::to_string_pretty(&quarter_car()).unwrap();
    let huge = good.replace("\"speed\": 1.7", "\"speed\": 1e999");
    assert_ne!(huge, good, "the replacement must hit");
    let file = tmp.write("huge.json", huge.as_bytes());
    assert_rejected(&file, &[], "speed");

    let huge = good.replace("\"stiffness\": 50.0", "\"stiffness\": -1e999");
    assert_ne!(huge, good, "the replacement must hit");
    let file = tmp.write("huge-stiffness.json", huge.as_bytes());
    assert_rejected(&file, &[], "vehicle.suspension.stiffness");

    let file = tmp.scenario("good.json", &quarter_car());
    assert_rejected(&file, &["speed=NaN"], "speed");
    assert_rejected(&file, &["speed=inf"], "speed");
    assert_rejected(&file, &["speed=1e999"], "speed");
    assert_rejected(&file, &["deformation.p=NaN"], "deformation.p");
    assert_rejected(
        &file,
        &["vehicle.suspension.damping=-inf"],
        "vehicle.suspension.damping",
    );
}

#[test]
fn missing_unreadable_and_invalid_files_are_rejected() {
    let tmp = TempDir::new("files");
    // Missing.
    assert_rejected(
        &tmp.path().join("no-such-file.json"),
        &[],
        "no-such-file.json",
    );
    // Unreadable as text: a folder, and bytes that are not UTF-8 (the tests may run as root,
    // for whom a mode-000 file is still readable).
    let folder = tmp.path().join("folder.json");
    std::fs::create_dir(&folder).unwrap();
    assert_rejected(&folder, &[], "folder.json");
    let binary = tmp.write("binary.json", &[0xff, 0xfe, 0x00, 0x7b]);
    assert_rejected(&binary, &[], "binary.json");
    // Not JSON, and JSON that is not an object.
    let broken = tmp.write("broken.json", b"{ \"name\": \"x\", ");
    assert_rejected(&broken, &[], "JSON");
    let trailing = serde_json::to_string(&quarter_car()).unwrap() + " }";
    let trailing = tmp.write("trailing.json", trailing.as_bytes());
    assert_rejected(&trailing, &[], "JSON");
    let array = tmp.write("array.json", b"[1, 2]");
    assert_rejected(&array, &[], "object");
    let empty = tmp.write("empty.json", b"");
    assert_rejected(&empty, &[], "JSON");
}

#[test]
fn invalid_set_overrides_are_rejected() {
    let tmp = TempDir::new("set");
    let file = tmp.scenario("good.json", &quarter_car());
    // No '='.
    assert_rejected(&file, &["speed"], "--set");
    // Empty path segments.
    assert_rejected(&file, &["a..b=1"], "a..b");
    assert_rejected(&file, &[".speed=1"], ".speed");
    assert_rejected(&file, &["=1"], "--set");
    // A field inside a number.
    assert_rejected(&file, &["speed.x=1"], "speed");
    assert_rejected(&file, &["vehicle.mass.value=1"], "vehicle.mass");
    // A new field that the contract does not know is an unknown field.
    assert_rejected(
        &file,
        &["vehicle.suspension.stifness=1"],
        "vehicle.suspension.stifness",
    );
    // A value of the wrong type through --set.
    assert_rejected(&file, &["vehicle.mass=heavy"], "vehicle.mass");
}

#[test]
fn unsupported_combinations_are_rejected() {
    // A nonlinear vehicle in `amplification`.
    assert_bad_value(
        with(
            quarter_car(),
            "/vehicle/suspension/bilinear",
            Some(json!(0.5)),
        ),
        "study.type",
    );
    assert_bad_value(
        with(
            half_car(),
            "/vehicle/rear/suspension/friction",
            Some(json!(10.0)),
        ),
        "study.type",
    );
    // A half car in `steady_state`.
    assert_bad_value(
        with(
            half_car(),
            "/study",
            Some(json!({ "type": "steady_state" })),
        ),
        "vehicle.type",
    );
}

#[test]
fn unknown_study_and_vehicle_types_are_rejected() {
    assert_bad_value(
        with(quarter_car(), "/study/type", Some(json!("amplify"))),
        "study.type",
    );
    assert_bad_value(
        with(quarter_car(), "/vehicle/type", Some(json!("bicycle"))),
        "vehicle.type",
    );
    assert_bad_value(with(quarter_car(), "/vehicle/type", None), "vehicle.type");
    assert_bad_value(
        with(quarter_car(), "/road/profile/type", Some(json!("square"))),
        "road.profile.type",
    );
}

// ---------------------------------------------------------------------------------------------
// --set changes the physics

#[test]
fn duplicate_keys_and_arrays_are_rejected_with_their_path() {
    let tmp = TempDir::new("strict");
    let good = serde_json::to_string_pretty(&quarter_car()).unwrap();
    // `"speed": 1.7` written twice with different values: serde_json alone keeps the last.
    let twice = good.replacen("\"speed\": 1.7", "\"speed\": 0.8,\n  \"speed\": 1.5", 1);
    assert_ne!(twice, good);
    let file = tmp.write("twice.json", twice.as_bytes());
    assert_rejected(&file, &[], "speed: not valid JSON: duplicate key `speed`");
    let file = tmp.scenario("good.json", &quarter_car());
    assert_rejected(&file, &["solver=[1,2]"], "solver: got the array [1,2]");
    assert_rejected(
        &file,
        &[r#"deformation={"law": "linear", "p": 1, "p": 2}"#],
        "deformation.p",
    );
}

#[test]
fn a_set_that_the_study_ignores_or_overrides_is_rejected() {
    let tmp = TempDir::new("ignored");
    let mut map = quarter_car();
    map["study"] = json!({ "type": "map", "quantity": "V",
        "x": { "group": "eta", "from": 0.1, "to": 2.0, "n": 3 },
        "y": { "group": "beta_hat", "from": 0.1, "to": 1.0, "n": 3 } });
    let file = tmp.scenario("map.json", &map);
    assert_rejected(&file, &["speed=20"], "speed: --set has no effect");
    assert_rejected(&file, &["vehicle.suspension.damping=9"], "study.y");
    let file = tmp.scenario("ss.json", &steady_car());
    assert_rejected(
        &file,
        &[r#"deformation={"law": "linear", "p": 0.01}"#],
        "deformation: --set",
    );
    assert_rejected(
        &file,
        &["vehicle.contact_length=0.5"],
        "vehicle.contact_length",
    );
}

/// In the file, an optional field the study ignores warns (stderr and summary); the run goes on.
#[test]
fn an_ignored_field_in_the_file_warns_on_stderr_and_in_the_summary() {
    let tmp = TempDir::new("warn");
    let mut v = steady_car();
    v["vehicle"]["contact_length"] = json!(0.5);
    let file = tmp.scenario("ss.json", &v);
    let out_dir = tmp.path().join("o");
    let out = washboard(
        tmp.path(),
        &[
            "run",
            &file.display().to_string(),
            "--out",
            &out_dir.display().to_string(),
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(
        text(&out.stderr)
            .contains("warning: vehicle.contact_length: ignored by the `steady_state` study"),
        "{}",
        text(&out.stderr)
    );
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap())
            .unwrap();
    let warnings = summary["warnings"].as_array().unwrap();
    assert!(
        warnings
            .iter()
            .any(|w| w.as_str().unwrap().starts_with("vehicle.contact_length:")),
        "{warnings:?}"
    );
}

/// A profile that is not a regular file (a device, a folder) is bad input at `check` time,
/// naming `road.profile.path`, and returns at once.
#[test]
fn a_profile_that_is_not_a_regular_file_is_rejected_naming_the_field() {
    let tmp = TempDir::new("profile");
    let mut v = quarter_car();
    v["study"] = json!({ "type": "multipass", "vehicles": 1, "harmonics": 2 });
    for (path, kind) in [("/dev/zero", "a device"), ("/", "a folder")] {
        v["road"]["profile"] = json!({ "type": "file", "path": path, "wavelength": 4.0 });
        let file = tmp.scenario("file-road.json", &v);
        assert_rejected(&file, &[], "road.profile.path");
        // Outside the scenario's folder: refused as such; allowed, refused for what it is.
        let file = file.display().to_string();
        let out = washboard(tmp.path(), &["check", &file, "--allow-outside-paths"]);
        assert_eq!(out.status.code(), Some(2));
        assert!(text(&out.stderr).contains(kind), "{}", text(&out.stderr));
    }
}

#[test]
fn bad_road_laws_are_rejected_naming_the_field() {
    // Each road law's bad values (issue 16): negative rates and coefficients, a non-positive
    // settlement scale, a repose angle outside (0°, 90°), per_second without its interval,
    // hardening on the dynamic load.
    let mut base = quarter_car();
    base["study"] = json!({ "type": "multipass", "vehicles": 1, "harmonics": 2 });
    let law =
        |name: &str, value: Value| with(base.clone(), &format!("/deformation/{name}"), Some(value));
    let cases = [
        (
            law("relaxation", json!({ "diffusivity": -1.0 })),
            "deformation.relaxation.diffusivity",
        ),
        (
            law("relaxation", json!({ "per_second": -1.0, "interval": 1.0 })),
            "deformation.relaxation.per_second",
        ),
        (
            law("relaxation", json!({ "per_second": 1e-6 })),
            "deformation.relaxation.interval",
        ),
        (
            law("relaxation", json!({ "repose_angle": 90.0 })),
            "deformation.relaxation.repose_angle",
        ),
        (
            law("relaxation", json!({ "repose_angle": 0.0 })),
            "deformation.relaxation.repose_angle",
        ),
        (
            law("transport", json!({ "coefficient": -1.0 })),
            "deformation.transport.coefficient",
        ),
        (
            law(
                "transport",
                json!({ "coefficient": 1e-6, "rolling_resistance": -0.1 }),
            ),
            "deformation.transport.rolling_resistance",
        ),
        (
            law(
                "hardening",
                json!({ "settlement_scale": 0.01, "exponent": 1.0 }),
            ),
            "deformation.hardening",
        ),
    ];
    for (value, path) in cases {
        assert_bad_value(value, path);
    }
    let mut total = base.clone();
    total["deformation"]["load"] = json!("total");
    for (value, path) in [
        (
            json!({ "settlement_scale": -0.01, "exponent": 1.0 }),
            "deformation.hardening.settlement_scale",
        ),
        (
            json!({ "settlement_scale": 0.01, "exponent": -1.0 }),
            "deformation.hardening.exponent",
        ),
    ] {
        assert_bad_value(
            with(total.clone(), "/deformation/hardening", Some(value)),
            path,
        );
    }
    // A non-finite traction (JSON has no infinity: a number beyond the f64 range).
    let tmp = TempDir::new("traction");
    let good = serde_json::to_string_pretty(&law(
        "transport",
        json!({ "coefficient": 1e-6, "traction": 12345.0 }),
    ))
    .unwrap();
    let huge = good.replace("12345.0", "1e999");
    assert_ne!(huge, good, "the replacement must hit");
    let file = tmp.write("traction.json", huge.as_bytes());
    assert_rejected(&file, &[], "deformation.transport.traction");
}
