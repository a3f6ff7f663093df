//! `merge` (and `sweep`) refuse a table with a cell they cannot fill: a requested column that a
//! finished case's summary lacks is exit 2 naming that case's `summary.json` and `columns[i]`
//! (the table is still written), where it used to be a blank cell and exit 0.

use serde_json::{Value, json};
use std::process::Command;

fn washboard(args: &[&str]) -> (Option<i32>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_washboard"))
        .args(args)
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("SLURM_ARRAY_TASK_COUNT")
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn a_column_a_finished_case_lacks_is_an_error_naming_file_and_column() {
    let dir = std::env::temp_dir().join(format!("washboard-merge-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let base = format!(
        "{}/scenarios/amplification-half-car.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let sweep = json!({ "base": base, "axes": [{ "path": "speed", "values": [10.0, 20.0] }],
                        "columns": ["name", "V"] });
    let file = dir.join("sweep.json");
    std::fs::write(&file, sweep.to_string()).unwrap();
    let out = dir.join("out");
    let (f, o) = (file.to_str().unwrap(), out.to_str().unwrap());
    let (code, stderr) = washboard(&["sweep", f, "--out", o]);
    assert_eq!(code, Some(0), "{stderr}");
    let (code, stderr) = washboard(&["merge", o]);
    assert_eq!(code, Some(0), "an intact sweep merges: {stderr}");
    // Remove `V` from the second case's summary.
    let mut cases: Vec<_> = std::fs::read_dir(out.join("cases"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    cases.sort();
    let summary = cases[1].join("summary.json");
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    assert!(
        v.as_object_mut().unwrap().remove("V").is_some(),
        "the summary had V"
    );
    std::fs::write(&summary, v.to_string()).unwrap();
    let (code, stderr) = washboard(&["merge", o]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains(&format!("{}: columns[1]: `V`", summary.display())),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
