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
