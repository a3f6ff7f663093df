//! A sweep's guards: one sweep per folder, and strict JSON for the sweep file and its base.

use crate::sweep::{fig7_sweep, fresh, ok, run, scenario, write_sweep};
use serde_json::json;

/// A sweep folder belongs to one sweep: a second sweep over another base scenario into it is
/// refused (exit 2, naming `--out`) and leaves the first sweep's files as they were; the same
/// sweep again (as its shards do) is welcome.
#[test]
fn another_sweep_into_the_same_folder_is_refused() {
    let dir = fresh("two-sweeps");
    let mut first = fig7_sweep();
    first["axes"] = json!([{ "path": "study.vehicles", "values": [1] }]);
    let file = write_sweep(&dir, &first);
    let out = dir.join("out");
    ok(&run(&[
        "sweep",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]));
    let table_before = std::fs::read(out.join("sweep.csv")).unwrap();
    let mut second = first.clone();
    second["base"] = json!(scenario("fig8-coulomb.json"));
    let other = dir.join("other.json");
    std::fs::write(&other, serde_json::to_string(&second).unwrap()).unwrap();
    let refused = run(&[
        "sweep",
        other.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(refused.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&refused.stderr);
    assert!(
        stderr.contains("--out") && stderr.contains("another sweep"),
        "{stderr}"
    );
    assert_eq!(std::fs::read(out.join("sweep.csv")).unwrap(), table_before);
    ok(&run(&[
        "sweep",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Sweep files are read strictly, as scenarios are: a key given twice in the sweep or in its
/// base scenario is exit 2 naming the key's path, and nothing is written.
#[test]
fn duplicate_keys_in_a_sweep_or_its_base_are_refused() {
    let dir = fresh("duplicates");
    let out = dir.join("out");
    let sweep = dir.join("dup.json");
    std::fs::write(
        &sweep,
        format!(
            r#"{{"base": {:?}, "axes": [{{"path": "speed", "values": [0.8]}}], "axes": []}}"#,
            scenario("fig7-bilinear.json")
        ),
    )
    .unwrap();
    let refused = run(&[
        "sweep",
        sweep.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(refused.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&refused.stderr);
    assert!(
        stderr.contains("axes") && stderr.contains("duplicate"),
        "{stderr}"
    );
    let base = dir.join("base.json");
    let text = std::fs::read_to_string(scenario("fig7-bilinear.json")).unwrap();
    std::fs::write(
        &base,
        text.replacen("\"speed\": 0.8", "\"speed\": 0.8, \"speed\": 1.5", 1),
    )
    .unwrap();
    let sweep = write_sweep(
        &dir,
        &json!({ "base": "base.json", "axes": [{ "path": "study.vehicles", "values": [1] }] }),
    );
    let refused = run(&[
        "sweep",
        sweep.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(refused.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&refused.stderr);
    assert!(
        stderr.contains("speed") && stderr.contains("duplicate"),
        "{stderr}"
    );
    assert!(!out.exists(), "nothing written");
    std::fs::remove_dir_all(&dir).unwrap();
}
