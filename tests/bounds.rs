//! Validation is bounded: inputs that used to block or spin `check` and `sweep` (a FIFO or
//! `/dev/zero` as the scenario file or a sweep's base, a sweep product of 10¹⁰ cases, a traffic
//! of thousands of classes, a wheel mass of 5·10⁻³²⁴ kg, a tyre stiffness of 10³⁰⁸ N/m) are
//! refused before any work, exit 2 naming the field, within seconds.

use super::cli::TempDir;
use serde_json::{Value, json};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Runs the binary in `cwd` with `args`; fails the test if it takes over 60 s (a blocked or
/// spinning validation) and returns the exit code and stderr.
fn bounded(cwd: &Path, args: &[&str]) -> (Option<i32>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_washboard"))
        .args(args)
        .current_dir(cwd)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(60) {
            child.kill().unwrap();
            child.wait().unwrap();
            panic!("washboard {args:?} did not finish in 60 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let out = child.wait_with_output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A shipped scenario as JSON.
fn shipped(name: &str) -> Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(name);
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// `check` of `v` (written into `tmp`) is exit 2 naming `field`.
fn refused(tmp: &TempDir, v: &Value, field: &str) -> String {
    let file = tmp.scenario("s.json", v);
    let (code, stderr) = bounded(tmp.path(), &["check", file.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains(&format!(": {field}: ")),
        "names {field}: {stderr}"
    );
    stderr
}

#[cfg(unix)]
#[test]
fn a_fifo_or_a_device_as_scenario_or_base_is_refused_without_blocking() {
    let tmp = TempDir::new("bounds-fifo");
    let fifo = tmp.path().join("fifo.json");
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    for file in [fifo.to_str().unwrap(), "/dev/zero"] {
        let (code, stderr) = bounded(tmp.path(), &["check", file]);
        assert_eq!(code, Some(2), "{stderr}");
        assert!(stderr.contains("not a regular file"), "{stderr}");
    }
    let sweep = json!({ "base": "fifo.json", "axes": [{ "path": "speed", "values": [1] }] });
    let file = tmp.scenario("sweep.json", &sweep);
    let out = tmp.path().join("out");
    let (code, stderr) = bounded(
        tmp.path(),
        &[
            "sweep",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("base") && stderr.contains("not a regular file"),
        "{stderr}"
    );
    let (code, stderr) = bounded(tmp.path(), &["sweep", "/dev/zero"]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(!out.exists(), "nothing written");
}

#[test]
fn a_sweep_product_above_the_limit_is_refused_from_the_axes_lengths() {
    let tmp = TempDir::new("bounds-product");
    let n = washboard::sweep::spec::MAX_CASES;
    // Two long axes, each within the limit: 10¹⁰ cases together.
    let sweep = json!({ "base": shipped("fig7-bilinear.json"), "axes": [
        { "path": "speed", "from": 0.1, "to": 1.0, "n": n },
        { "path": "gravity", "from": 1.0, "to": 2.0, "n": n } ] });
    let file = tmp.scenario("sweep.json", &sweep);
    let out = tmp.path().join("out");
    let (code, stderr) = bounded(
        tmp.path(),
        &[
            "sweep",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("axes: the product has more than"),
        "{stderr}"
    );
    assert!(!out.exists(), "nothing written");
}

#[test]
fn more_traffic_classes_than_the_limit_are_refused() {
    let tmp = TempDir::new("bounds-classes");
    let mut v = shipped("fig7-bilinear.json");
    let map = v.as_object_mut().unwrap();
    let (vehicle, speed) = (map.remove("vehicle").unwrap(), map.remove("speed").unwrap());
    let n = washboard::scenario::traffic::MAX_CLASSES + 1;
    let classes: Vec<Value> = (0..n)
        .map(|i| json!({ "name": format!("c{i}"), "share": 1.0 / n as f64, "vehicle": vehicle, "speed": speed }))
        .collect();
    v["traffic"] = json!({ "seed": 1, "classes": classes });
    let stderr = refused(&tmp, &v, "traffic.classes");
    assert!(stderr.contains(&format!("at most {}", n - 1)), "{stderr}");
}

#[test]
fn extreme_time_scales_are_refused_naming_the_field() {
    let tmp = TempDir::new("bounds-scales");
    let base = shipped("washboard-saturation.json");
    let mut v = base.clone();
    v["vehicle"]["wheel"]["mass"] = json!(5e-324);
    refused(&tmp, &v, "vehicle.wheel.mass");
    let mut v = base.clone();
    v["vehicle"]["wheel"]["tyre"]["stiffness"] = json!(1e308);
    refused(&tmp, &v, "vehicle.wheel.tyre.stiffness");
    // On the truck's axles too (it used to pass `check` and fail in `run`).
    let mut v = shipped("truck-on-gravel.json");
    v["vehicle"]["front"]["wheel"]["tyre"]["stiffness"] = json!(1e308);
    refused(&tmp, &v, "vehicle.front.wheel.tyre.stiffness");
    // A lumped car's mass far below its stiffness's scale.
    let mut v = shipped("fig7-bilinear.json");
    v["vehicle"]["mass"] = json!(1e-200);
    refused(&tmp, &v, "vehicle.mass");
}

/// The general integrator's periodic search refuses, before its first lap, a car whose fastest
/// mode alone needs more than 10⁵ steps per lap at the explicit method's stability limit
/// (`T·|λ|/3.25` for DOPRI5). That used to happen in `run` at vehicle 1 (exit 1) after `check`
/// said ok; `check` now refuses it, exit 2 naming `vehicle`. Fig7's lap is T = 8·2π/0.8 s =
/// 62.8 s: c = 1e8 N/m on 1 kg (|λ| = 1e4 1/s) needs 1.93e5 steps and is refused; c = 1e7 N/m
/// (|λ| = 3.16e3 1/s) needs 6.1e4 and is accepted; transient passages make no periodic search
/// and are accepted too.
#[test]
fn a_car_too_stiff_for_the_general_integrator_is_refused_by_check() {
    let tmp = TempDir::new("bounds-stiff");
    let mut v = shipped("fig7-bilinear.json");
    v["solver"] = json!({ "method": "dopri5" });
    v["vehicle"]["suspension"]["stiffness"] = json!(1e8);
    let lap = 8.0 * std::f64::consts::TAU / 0.8;
    let stderr = refused(&tmp, &v, "vehicle");
    let needed = format!("{:.3e}", lap * 1e4 / 3.25);
    assert!(stderr.contains(&needed), "{needed} steps: {stderr}");
    let check = |v: &Value| {
        let file = tmp.scenario("ok.json", v);
        bounded(tmp.path(), &["check", file.to_str().unwrap()])
    };
    let mut transient = v.clone();
    transient["solver"]["passage"] = json!("transient");
    assert_eq!(check(&transient).0, Some(0));
    let mut softer = v.clone();
    softer["vehicle"]["suspension"]["stiffness"] = json!(1e7);
    assert!(lap * 1e7f64.sqrt() / 3.25 < 1e5);
    assert_eq!(check(&softer).0, Some(0));
}
