//! The deposition fields at the command line and on disk: the represented passes in
//! `passes.csv` and `summary.json`, bad `deformation.load` / `decay` / `passes_per_vehicle`
//! input (exit 2 naming the field, nothing written), ignored fields on one-passage studies, and
//! a scaled, decaying run resumed from its checkpoint.

use crate::deposition::{quarter_car, set};
use serde_json::{Value, json};
use std::f64::consts::TAU;
use std::path::{Path, PathBuf};
use washboard::scenario::from_value;

/// A fresh folder under the temp dir, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> Self {
        static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let n = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!(
            "washboard-deposition-{tag}-{}-{n}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn washboard_cli(cwd: &Path, args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_washboard"))
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap()
}

#[test]
fn the_represented_passes_are_written_beside_the_simulated_ones() {
    let tmp = TempDir::new("csv");
    let file = tmp.0.join("s.json");
    let scenario = set(
        quarter_car(0.5, 2e-5, 3, 32),
        "study.passes_per_vehicle",
        json!(5),
    );
    std::fs::write(&file, scenario.to_string()).unwrap();
    let out = tmp.0.join("out");
    let run = washboard_cli(
        &tmp.0,
        &[
            "run",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert_eq!(run.status.code(), Some(0), "{run:?}");
    let csv = std::fs::read_to_string(out.join("passes.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert!(lines[0].ends_with(",represented_passes"));
    for (k, line) in lines[1..].iter().enumerate() {
        assert!(line.ends_with(&format!(",{}", 5 * k)), "{line}");
    }
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["deposition"]["represented_passes"], json!(15));
    assert_eq!(summary["deposition"]["passes_per_vehicle"], json!(5));
}

#[test]
fn bad_load_decay_and_pass_scaling_are_rejected_naming_the_field() {
    let cases: Vec<(&str, Value, &str)> = vec![
        ("deformation.load", json!("totl"), "deformation.load"),
        ("deformation.load", json!(1), "deformation.load"),
        (
            "deformation.decay",
            json!({ "exponent": 0.0 }),
            "deformation.decay.exponent",
        ),
        (
            "deformation.decay",
            json!({ "exponent": -0.5 }),
            "deformation.decay.exponent",
        ),
        (
            "deformation.decay",
            json!({ "exponent": 1.5 }),
            "deformation.decay.exponent",
        ),
        (
            "deformation.decay",
            json!({ "exponent": "x" }),
            "deformation.decay.exponent",
        ),
        (
            "deformation.decay",
            json!({ "exp": 0.5 }),
            "deformation.decay.exp",
        ),
        (
            "study.passes_per_vehicle",
            json!(0),
            "study.passes_per_vehicle",
        ),
        (
            "study.passes_per_vehicle",
            json!(-3),
            "study.passes_per_vehicle",
        ),
        (
            "study.passes_per_vehicle",
            json!(2.5),
            "study.passes_per_vehicle",
        ),
        (
            "study.passes_per_vehicle",
            json!("3"),
            "study.passes_per_vehicle",
        ),
        (
            "study.passes_per_vehicle",
            json!(10_000_000),
            "study.passes_per_vehicle",
        ),
    ];
    let tmp = TempDir::new("bad");
    for (path, value, needle) in cases {
        let file = tmp.0.join("bad.json");
        std::fs::write(
            &file,
            set(quarter_car(0.5, 0.01, 2, 32), path, value.clone()).to_string(),
        )
        .unwrap();
        let out = tmp.0.join("result");
        for args in [
            vec!["check", file.to_str().unwrap()],
            vec![
                "run",
                file.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ],
        ] {
            let o = washboard_cli(&tmp.0, &args);
            let stderr = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{path} = {value}: {stderr}");
            assert!(
                stderr.contains(&format!("{needle}:")),
                "{path} = {value}: {stderr}"
            );
            assert!(
                !out.exists() && !tmp.0.join("out").exists(),
                "nothing written"
            );
        }
    }
    // with a decay the K·M factors are summed one by one: a cost limit, named like the others
    let file = tmp.0.join("big.json");
    let big = set(
        set(
            quarter_car(0.5, 0.01, 2000, 32),
            "deformation.decay",
            json!({ "exponent": 0.5 }),
        ),
        "study.passes_per_vehicle",
        json!(1_000_000),
    );
    std::fs::write(&file, big.to_string()).unwrap();
    let o = washboard_cli(&tmp.0, &["check", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{o:?}");
    assert!(String::from_utf8_lossy(&o.stderr).contains("study.passes_per_vehicle: "));
    // on a study that drives no passages the field does not exist (like study.vehicles there)
    let map = json!({
        "vehicle": { "type": "quarter_car", "mass": 1.0,
                     "suspension": { "stiffness": 1.0, "damping": 0.2 } },
        "road": { "profile": { "type": "harmonic", "wavelength": TAU, "amplitude": 1.0 },
                  "ring_wavelengths": 1, "samples_per_wavelength": 16 },
        "speed": 0.8,
        "deformation": { "law": "linear", "p": 0.01 },
        "study": { "type": "amplification", "passes_per_vehicle": 3 }
    });
    let file = tmp.0.join("amp.json");
    std::fs::write(&file, map.to_string()).unwrap();
    let o = washboard_cli(&tmp.0, &["run", file.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("study.passes_per_vehicle:"), "{stderr}");
    assert!(!tmp.0.join("out").exists());
    // the total load and a decay on a one-passage study are ignored fields: warned in the file
    let map = set(
        set(map, "study", json!({ "type": "amplification" })),
        "deformation.load",
        json!("total"),
    );
    std::fs::write(&file, map.to_string()).unwrap();
    let o = washboard_cli(&tmp.0, &["check", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    let o = washboard_cli(
        &tmp.0,
        &[
            "run",
            file.to_str().unwrap(),
            "--set",
            "deformation.decay={\"exponent\": 0.5}",
        ],
    );
    assert_eq!(
        o.status.code(),
        Some(2),
        "a --set of an ignored field: {o:?}"
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("deformation.decay"));
}

#[test]
fn a_scaled_decaying_run_resumes_to_the_identical_result_and_refuses_another_scaling() {
    use washboard::runner::{RunOptions, run};
    // the pass number after a resume continues where the checkpoint stopped, so the decay
    // weights and the represented passes are those of the uninterrupted run
    let scenario = |vehicles: usize, m: usize| {
        let v = set(
            set(
                quarter_car(0.5, 0.01, vehicles, 32),
                "deformation",
                json!({ "law": "linear", "p": 0.01, "load": "total", "decay": { "exponent": 0.5 } }),
            ),
            "study.passes_per_vehicle",
            json!(m),
        );
        from_value(v, "resume").unwrap()
    };
    let full_dir = TempDir::new("resume-full");
    let part_dir = TempDir::new("resume-part");
    let options = |dir: &TempDir, resume: bool| RunOptions {
        out: Some(dir.0.join("out")),
        resume,
        ..Default::default()
    };
    let full = run(&scenario(6, 3), &options(&full_dir, false)).unwrap();
    run(&scenario(2, 3), &options(&part_dir, false)).unwrap();
    let resumed = run(&scenario(6, 3), &options(&part_dir, true)).unwrap();
    crate::csv_table::assert_same_run(
        &full.summary,
        &resumed.summary,
        &full_dir.0.join("out"),
        &part_dir.0.join("out"),
    );
    // the checkpoint of M = 3 is not that of M = 2
    assert!(run(&scenario(8, 2), &options(&part_dir, true)).is_err());
}
