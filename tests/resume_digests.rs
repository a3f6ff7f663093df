//! `--resume` checks the checkpoint's numbers, not only its shapes: the rows file names its run
//! and `checkpoint.json` holds a digest of the rows and of itself, so rows of another scenario,
//! a pass count lowered by one, an edited road sample or an edited amplitude are each exit 2
//! naming the file; an untouched checkpoint resumes bit for bit.

use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use washboard::Error;
use washboard::runner::{RunOptions, run};
use washboard::scenario::{Scenario, from_value};

fn out_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("washboard-digest-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Fig. 7 shrunk to `vehicles` on 64 samples a wavelength, with the suspension's damping `d`.
fn fig7(vehicles: usize, damping: f64) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/fig7-bilinear.json");
    let mut tree: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    tree["study"]["vehicles"] = json!(vehicles);
    tree["road"]["samples_per_wavelength"] = json!(64);
    tree["vehicle"]["suspension"]["damping"] = json!(damping);
    from_value(tree, "fig7-bilinear").unwrap()
}

fn run_in(dir: &Path, s: &Scenario, resume: bool) -> Result<washboard::runner::RunReport, Error> {
    let options = RunOptions {
        out: Some(dir.to_path_buf()),
        resume,
        ..Default::default()
    };
    run(s, &options)
}

/// Resuming `dir` to 6 vehicles is bad input naming `file`.
fn refused_naming(dir: &Path, damping: f64, file: &str) {
    let e = run_in(dir, &fig7(6, damping), true).unwrap_err();
    assert_eq!(e.exit_code(), 2, "{e}");
    let text = e.to_string();
    assert!(
        text.contains(&format!("{}:", dir.join(file).display())),
        "names {file}: {text}"
    );
}

#[test]
fn edited_numbers_in_a_checkpoint_are_refused_naming_the_file() {
    // The shipped car's damping (scenarios/fig7-bilinear.json).
    let damping = 0.2;
    let dir = out_dir("edits");
    run_in(&dir, &fig7(3, damping), false).unwrap();
    let (state_path, rows_path) = (
        dir.join("checkpoint.json"),
        dir.join("checkpoint_rows.jsonl"),
    );
    let state = std::fs::read_to_string(&state_path).unwrap();
    let rows = std::fs::read_to_string(&rows_path).unwrap();
    let restore = || {
        std::fs::write(&state_path, &state).unwrap();
        std::fs::write(&rows_path, &rows).unwrap();
    };
    let edit_state = |edit: &dyn Fn(&mut Value)| {
        let mut v: Value = serde_json::from_str(&state).unwrap();
        edit(&mut v);
        std::fs::write(&state_path, v.to_string()).unwrap();
    };

    // Rows of another scenario (another damping: the same initial road and shapes).
    let other = out_dir("other");
    run_in(&other, &fig7(3, 0.3), false).unwrap();
    std::fs::copy(other.join("checkpoint_rows.jsonl"), &rows_path).unwrap();
    refused_naming(&dir, damping, "checkpoint_rows.jsonl");
    restore();

    // `passes` lowered by one: the third vehicle would be carved twice.
    edit_state(&|v| v["passes"] = json!(2));
    refused_naming(&dir, damping, "checkpoint.json");
    restore();

    // One road sample changed in its last digit.
    edit_state(&|v| {
        let u = v["road"][5].as_f64().unwrap();
        v["road"][5] = json!(f64::from_bits(u.to_bits() + 1));
    });
    refused_naming(&dir, damping, "checkpoint.json");
    restore();

    // One amplitude of the rows changed in its last digit.
    let mut lines: Vec<Value> = rows
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let a = lines[2]["row"][0][0].as_f64().unwrap();
    lines[2]["row"][0][0] = json!(f64::from_bits(a.to_bits() + 1));
    let edited: String = lines.iter().map(|l| format!("{l}\n")).collect();
    std::fs::write(&rows_path, edited).unwrap();
    refused_naming(&dir, damping, "checkpoint_rows.jsonl");
    restore();

    // Untouched: resumes to the uninterrupted run, bit for bit.
    let resumed = run_in(&dir, &fig7(6, damping), true).unwrap();
    let full_dir = out_dir("full");
    let full = run_in(&full_dir, &fig7(6, damping), false).unwrap();
    for key in ["amplitudes", "phases", "passes"] {
        assert_eq!(full.summary[key], resumed.summary[key], "{key}");
    }
    for f in ["checkpoint_rows.jsonl", "checkpoint.json", "road_final.csv"] {
        assert!(
            std::fs::read(full_dir.join(f)).unwrap() == std::fs::read(dir.join(f)).unwrap(),
            "{f}"
        );
    }
    for d in [dir, other, full_dir] {
        let _ = std::fs::remove_dir_all(d);
    }
}
