//! `solver.passage`: transient passages in a multipass run (periodic, transient, auto), counted
//! in the summary, marked per pass in `passes.csv`, and independent of resume.

use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use washboard::runner::{RunOptions, RunReport, run};
use washboard::scenario::from_value;

fn out_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("washboard-tp-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// fig7 (the paper's bilinear quarter car, 0.5 m patch) with `solver` and `vehicles` set;
/// `bilateral` glues the wheel to the road.
fn fig7(solver: Value, vehicles: usize, bilateral: bool) -> Value {
    let path = format!(
        "{}/scenarios/fig7-bilinear.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    v["solver"] = solver;
    v["study"]["vehicles"] = json!(vehicles);
    if bilateral {
        v["vehicle"]["contact"] = json!("bilateral");
    }
    v
}

fn run_in(dir: &Path, scenario: &Value, resume: bool) -> Result<RunReport, washboard::Error> {
    let s = from_value(scenario.clone(), "transient").expect("valid scenario");
    run(
        &s,
        &RunOptions {
            out: Some(dir.to_path_buf()),
            resume,
            ..Default::default()
        },
    )
}

/// The `transient` column of `passes.csv` (rows after the initial one).
fn transient_column(dir: &Path) -> Vec<f64> {
    let text = std::fs::read_to_string(dir.join("passes.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "transient")
        .expect("a transient column");
    lines
        .skip(1)
        .map(|l| l.split(',').nth(col).unwrap().parse().unwrap())
        .collect()
}

/// With one lap allowed no vehicle's lap start can repeat on a road that changes every pass:
/// `periodic` stops at the first vehicle that needs more, `auto` records transient passages
/// there instead, says so, counts them and marks each in `passes.csv`.
#[test]
fn auto_falls_back_to_transient_passages_where_no_periodic_lap_is_found() {
    let solver = |passage: &str| json!({ "max_laps": 1, "passage": passage });
    let dir = out_dir("periodic");
    let err = run_in(&dir, &fig7(solver("periodic"), 6, true), false).unwrap_err();
    assert!(err.to_string().contains("no periodic state"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);

    let dir = out_dir("auto");
    let report = run_in(&dir, &fig7(solver("auto"), 6, true), false).unwrap();
    let count = report.summary["transient_passages"]["count"]
        .as_u64()
        .unwrap();
    assert!(count >= 1, "{}", report.summary["transient_passages"]);
    let column = transient_column(&dir);
    assert_eq!(column.len(), 6);
    assert_eq!(column.iter().filter(|v| **v == 1.0).count() as u64, count);
    assert!(
        report
            .warnings
            .iter()
            .any(|w| w.contains("recorded a transient passage")),
        "{:?}",
        report.warnings
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every harmonic amplitude of every road state of a run (`cascade.csv`'s `A` columns, row by
/// row).
fn amplitudes(dir: &std::path::Path) -> Vec<f64> {
    let cascade = crate::csv_table::columns(&dir.join("cascade.csv"));
    (0..cascade["vehicle"].len())
        .flat_map(|k| crate::csv_table::harmonics_row(&cascade, "A", k))
        .collect()
}

/// On fig7 the free motion decays at least by `q = exp(−d(1 − ζ)/(2m)·T)` per lap (the softer,
/// compression side of the bilinear damper, d(1 − ζ) = 0.1 N s/m; lap T = L/v = 16π/0.8 s),
/// q = exp(−0.05·62.83) = 0.043. After 12 approach laps the entry transient is down by
/// q¹² ≈ 4e-17, far below the periodic search's residual (1e-10): the transient passages
/// must give the periodic run's cascade to that residual (1e-8 relative allows for the
/// residual times the passage's gain over 10 vehicles).
#[test]
fn transient_passages_after_enough_approach_laps_are_the_periodic_ones() {
    let vehicles = 10;
    let dir = out_dir("periodic-ref");
    run_in(&dir, &fig7(json!({}), vehicles, true), false).unwrap();
    let a = amplitudes(&dir);
    let _ = std::fs::remove_dir_all(&dir);
    let dir = out_dir("transient-12");
    let transient = run_in(
        &dir,
        &fig7(
            json!({ "passage": "transient", "approach_laps": 12 }),
            vehicles,
            true,
        ),
        false,
    )
    .unwrap();
    assert_eq!(
        transient.summary["transient_passages"]["count"],
        json!(vehicles)
    );
    let b = amplitudes(&dir);
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(a.len(), b.len());
    assert_eq!(a.len(), (vehicles + 1) * 10, "every vehicle's 10 harmonics");
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs() / x.abs().max(1e-3))
        .fold(0.0, f64::max);
    assert!(worst < 1e-8, "largest relative difference {worst:e}");
}

/// A transient passage starts from the static entry state, not from the previous vehicle:
/// a run stopped and resumed gives the uninterrupted run's result bit for bit.
#[test]
fn transient_runs_resume_to_the_identical_result() {
    let scenario = |vehicles| fig7(json!({ "passage": "transient" }), vehicles, false);
    let dir_full = out_dir("full");
    let full = run_in(&dir_full, &scenario(8), false).unwrap();
    let dir = out_dir("part");
    run_in(&dir, &scenario(3), false).unwrap();
    let resumed = run_in(&dir, &scenario(8), true).unwrap();
    crate::csv_table::assert_same_run(&full.summary, &resumed.summary, &dir_full, &dir);
    assert_eq!(
        std::fs::read(dir_full.join("road_final.csv")).unwrap(),
        std::fs::read(dir.join("road_final.csv")).unwrap()
    );
    let _ = std::fs::remove_dir_all(&dir_full);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `solver.approach_laps` and `solver.passage` are validated, naming the field.
#[test]
fn bad_passage_settings_name_their_field() {
    let bad = |solver: Value| {
        from_value(fig7(solver, 2, false), "bad")
            .unwrap_err()
            .to_string()
    };
    assert!(bad(json!({ "passage": "sometimes" })).contains("solver"));
    assert!(bad(json!({ "approach_laps": -1 })).contains("solver"));
}

/// A two-mass car (washboard-saturation with d = 300 N s/m) whose wheel starts to bounce
/// irregularly: under `periodic` the run fails at the first vehicle without a periodic lap and
/// keeps what it computed (every table and plot of the vehicles done, `summary.json` with
/// `"status": "failed"`, the failing and the last good vehicle); under `auto` the same car runs
/// past that vehicle with transient passages.
#[test]
fn a_failed_run_keeps_its_tables_and_auto_runs_past_the_failure() {
    let path = format!(
        "{}/scenarios/washboard-saturation.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut base: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    base["vehicle"]["suspension"]["damping"] = json!(300.0);
    base["study"]["vehicles"] = json!(60);
    let mut periodic = base.clone();
    periodic["solver"] = json!({ "passage": "periodic" });
    let dir = out_dir("failed");
    let err = run_in(&dir, &periodic, false).unwrap_err();
    assert_eq!(err.exit_code(), 1);
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "failed");
    let failure = &summary["failure"];
    let last_good = failure["last_good_vehicle"].as_u64().unwrap();
    assert_eq!(failure["failed_vehicle"].as_u64().unwrap(), last_good + 1);
    assert!(last_good >= 1, "{failure}");
    assert!(
        failure["reason"]
            .as_str()
            .unwrap()
            .contains("no periodic state")
    );
    // the initial row and one per vehicle done
    let passes = std::fs::read_to_string(dir.join("passes.csv")).unwrap();
    assert_eq!(passes.lines().count() as u64, 1 + 1 + last_good);
    for file in [
        "cascade.csv",
        "cascade.svg",
        "metrics.png",
        "road_final.csv",
    ] {
        assert!(dir.join(file).is_file(), "{file} is kept");
    }
    let mut auto = base.clone();
    auto["study"]["vehicles"] = json!(last_good as usize + 5);
    let dir_auto = out_dir("auto-resumed");
    let report = run_in(&dir_auto, &auto, false).unwrap();
    assert_eq!(report.summary["status"], "completed");
    assert!(
        report.summary["transient_passages"]["count"]
            .as_u64()
            .unwrap()
            >= 1
    );
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&dir_auto);
}

/// The passenger-car corner (washboard-saturation) with d = 300 N s/m: its wheel flies from
/// vehicle 29 and bounces irregularly from vehicle 31 (under `periodic` the run stops there).
fn bouncing_corner(vehicles: usize) -> Value {
    let path = format!(
        "{}/scenarios/washboard-saturation.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    v["vehicle"]["suspension"]["damping"] = json!(300.0);
    v["study"]["vehicles"] = json!(vehicles);
    v
}

/// The full-size check, at full size (about 1.5 s on the release CLI, 45 of the 200
/// passages transient, 172 flying): the d = 300 N s/m corner runs to 200 vehicles without
/// stopping under `auto`, every vehicle recorded.
#[test]
fn the_bouncing_corner_runs_to_200_vehicles() {
    let dir = out_dir("corner-200");
    let report = run_in(&dir, &bouncing_corner(200), false).unwrap();
    assert_eq!(report.summary["status"], "completed");
    let transient = transient_column(&dir);
    assert_eq!(transient.len(), 200);
    let count = transient.iter().filter(|t| **t == 1.0).count() as u64;
    assert!(count >= 1, "some passages are transient");
    assert_eq!(report.summary["transient_passages"]["count"], json!(count));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Killed (SIGKILL) mid-run after passages with flights and transient ones, then resumed from
/// its checkpoint: every table is the uninterrupted run's, byte for byte.
#[cfg(unix)]
#[test]
fn a_run_killed_mid_way_resumes_identically_with_flights_and_transient_passages() {
    use std::process::{Command, Stdio};
    let tmp = out_dir("killed");
    std::fs::create_dir_all(&tmp).unwrap();
    let file = tmp.join("corner.json");
    std::fs::write(&file, bouncing_corner(120).to_string()).unwrap();
    let bin = env!("CARGO_BIN_EXE_washboard");
    let run = |out: &Path, resume: bool| {
        let mut c = Command::new(bin);
        c.arg("run").arg(&file).arg("--out").arg(out);
        if resume {
            c.arg("--resume");
        }
        c.stdout(Stdio::null()).stderr(Stdio::null());
        c
    };
    let full = tmp.join("full");
    assert!(run(&full, false).status().unwrap().success());
    let part = tmp.join("part");
    let mut child = run(&part, false).spawn().unwrap();
    let rows = part.join("checkpoint_rows.jsonl");
    // past vehicle 40: flights from 29, transient passages from 31
    while std::fs::read_to_string(&rows).map_or(0, |t| t.lines().count()) < 42 {
        assert!(
            child.try_wait().unwrap().is_none(),
            "finished before the kill"
        );
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(!part.join("summary.json").exists(), "killed mid-run");
    assert!(run(&part, true).status().unwrap().success());
    let passes = std::fs::read_to_string(full.join("passes.csv")).unwrap();
    assert!(passes.lines().next().unwrap().ends_with(",transient"));
    for name in [
        "passes.csv",
        "cascade.csv",
        "road_final.csv",
        "checkpoint_rows.jsonl",
    ] {
        let read = |d: &Path| std::fs::read(d.join(name)).unwrap();
        assert!(
            read(&full) == read(&part),
            "{name} differs after the resume"
        );
    }
    let _ = std::fs::remove_dir_all(&tmp);
}

/// The other full-size check, at full size (about 1.5 s on the release CLI): the
/// linear car of gravel-road-random (300 kg on 30 kN/m and 1.5 kN s/m, 20 cm patch, at
/// 15 m/s) alone on its ISO 8608 class C road runs 300 passes without stopping.
#[test]
fn the_random_road_car_runs_300_passes() {
    let path = format!(
        "{}/scenarios/gravel-road-random.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let car = v["traffic"]["classes"][0]["vehicle"].clone();
    let map = v.as_object_mut().unwrap();
    map.remove("traffic");
    map.insert("vehicle".into(), car);
    map.insert("speed".into(), json!(15.0));
    map.insert(
        "study".into(),
        json!({ "type": "multipass", "vehicles": 300, "harmonics": 10 }),
    );
    let dir = out_dir("random-300");
    let report = run_in(&dir, &v, false).unwrap();
    assert_eq!(report.summary["status"], "completed");
    let passes = std::fs::read_to_string(dir.join("passes.csv")).unwrap();
    assert_eq!(passes.lines().count(), 1 + 1 + 300);
    let _ = std::fs::remove_dir_all(&dir);
}
