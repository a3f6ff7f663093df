//! The plan and the campaign: `check` (the plan) rejects what `run` would, with the same field;
//! a checkpoint costs the same per passage and is checked field by field on `--resume`; a report
//! that cannot be computed is omitted with a warning, never a reason to discard results.

use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use washboard::Error;
use washboard::runner::{RunOptions, plan, run};
use washboard::scenario::{Scenario, from_value};

fn out_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("washboard-campaign-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn scenario_file(name: &str, overrides: &[(&str, Value)]) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenarios/{name}.json"));
    let mut tree: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    for (k, v) in overrides {
        let mut node = &mut tree;
        let parts: Vec<&str> = k.split('.').collect();
        for p in &parts[..parts.len() - 1] {
            node = &mut node[*p];
        }
        node[parts[parts.len() - 1]] = v.clone();
    }
    from_value(tree, name).unwrap()
}

/// The field path an exit-2 error names.
fn field(e: &Error) -> String {
    match e {
        Error::Invalid(s) | Error::Scenario { source: s, .. } => s.path.clone(),
        other => panic!("not bad input: {other}"),
    }
}

/// What the plan rejects is bad input (exit 2) naming the field, and `run` rejects it with the
/// same message before writing anything.
#[test]
fn the_plan_rejects_what_run_would_with_the_field_named() {
    let cases: Vec<(Scenario, &str)> = vec![
        (
            // A half car needs inertia in the time domain (the linear studies allow μ = 0).
            scenario_file("fig7-bilinear", &[]).with_half_car_inertia(0.0),
            "vehicle.inertia",
        ),
        (
            scenario_file(
                "fig7-bilinear",
                &[("road.samples_per_wavelength", json!(1 << 20))],
            ),
            "road.samples_per_wavelength",
        ),
        (
            scenario_file(
                "fig3-growth-sign",
                &[("study.x.n", json!(4001)), ("study.y.n", json!(4001))],
            ),
            "study.x.n",
        ),
        (
            // An extreme but valid speed: the lap time overflows.
            scenario_file("fig7-bilinear", &[("speed", json!(1e-320))]),
            "speed",
        ),
    ];
    for (s, path) in cases {
        let planned = plan(&s, false).expect_err(path);
        assert_eq!(planned.exit_code(), 2, "{path}: {planned}");
        assert_eq!(field(&planned), path, "{planned}");
        let dir = out_dir("reject");
        let ran = run(
            &s,
            &RunOptions {
                out: Some(dir.clone()),
                ..Default::default()
            },
        )
        .expect_err(path);
        assert_eq!(ran.to_string(), planned.to_string());
        assert!(!dir.exists(), "{path}: nothing written on exit 2");
    }
    // An hb_validation axis outside its group's domain (η = 0) is refused earlier still, by the
    // scenario's validation, naming the axis end.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/hb-validation-bilinear.json");
    let mut tree: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    tree["study"]["x"] = json!({ "group": "eta", "from": 0.0, "to": 1.0, "n": 3 });
    let e = from_value(tree, "eta-zero").unwrap_err();
    assert_eq!(e.path, "study.x.from", "{e}");
    // --force lifts a cost limit (the plan then builds).
    let big = scenario_file(
        "fig3-growth-sign",
        &[("study.x.n", json!(4001)), ("study.y.n", json!(4001))],
    );
    assert!(plan(&big, true).is_ok());
}

trait HalfCarInertia {
    fn with_half_car_inertia(self, inertia: f64) -> Scenario;
}

impl HalfCarInertia for Scenario {
    /// The fig7 road and solver with the README's half car (linear) of the given inertia.
    fn with_half_car_inertia(self, inertia: f64) -> Scenario {
        let mut tree = json!({
            "vehicle": { "type": "half_car", "mass": 700.0, "inertia": inertia,
                "front": { "distance": 1.2, "suspension": { "stiffness": 25000.0, "damping": 2000.0 } },
                "rear": { "distance": 1.4, "suspension": { "stiffness": 22000.0, "damping": 1760.0 } } },
            "road": { "profile": { "type": "harmonic", "wavelength": 4.0, "amplitude": 0.01 },
                      "ring_wavelengths": 4, "samples_per_wavelength": 32 },
            "speed": 10.0,
            "deformation": { "law": "linear", "p": 2e-5 },
            "study": { "type": "multipass", "vehicles": 2, "harmonics": 2 }
        });
        tree["name"] = json!(self.name);
        from_value(tree, "half").unwrap()
    }
}

fn fig7(vehicles: usize) -> Scenario {
    scenario_file(
        "fig7-bilinear",
        &[
            ("study.vehicles", json!(vehicles)),
            ("road.samples_per_wavelength", json!(64)),
        ],
    )
}

fn run_in(dir: &Path, s: &Scenario, resume: bool) -> Result<washboard::runner::RunReport, Error> {
    run(
        s,
        &RunOptions {
            out: Some(dir.to_path_buf()),
            resume,
            ..Default::default()
        },
    )
}

/// Each passage appends one line to the rows file and rewrites a state of constant size, so a
/// checkpoint costs the same at every passage (the old format rewrote every row: quadratic).
#[test]
fn a_checkpoint_costs_the_same_per_passage() {
    let (a, b) = (out_dir("cost-a"), out_dir("cost-b"));
    run_in(&a, &fig7(5), false).unwrap();
    run_in(&b, &fig7(20), false).unwrap();
    let size = |d: &Path, f: &str| std::fs::metadata(d.join(f)).unwrap().len();
    let lines = |d: &Path| {
        std::fs::read_to_string(d.join("checkpoint_rows.jsonl"))
            .unwrap()
            .lines()
            .count()
    };
    assert_eq!((lines(&a), lines(&b)), (6, 21));
    // The state holds the road (fixed size) and the warm start: the same size to within the
    // digits of the numbers (shortest round-trip text: at most 24 bytes a number, 2 numbers
    // and the pass count may change their length).
    let (sa, sb) = (
        size(&a, "checkpoint.json") as i64,
        size(&b, "checkpoint.json") as i64,
    );
    let numbers = 512 + 3;
    assert!((sa - sb).abs() <= numbers * 8, "state {sa} vs {sb} bytes");
    for d in [a, b] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// A checkpoint whose exact warm start has no speed and drift (as written before they were
/// recorded) resumes: the next vehicle starts from the periodic state alone, the ones after it
/// extrapolate again, and every vehicle's lap meets the tolerance.
#[test]
fn resumes_an_exact_warm_start_without_speed_and_drift() {
    let dir = out_dir("resume-bare-warm");
    run_in(&dir, &fig7(3), false).unwrap();
    let state_path = dir.join("checkpoint.json");
    let mut state: Value =
        serde_json::from_str(&std::fs::read_to_string(&state_path).unwrap()).unwrap();
    let exact = state["warm"][0]["exact"].as_object_mut().unwrap();
    assert_eq!(exact["speed"], json!(0.8), "{exact:?}");
    assert_eq!(
        exact["drift"].as_array().map(Vec::len),
        Some(2),
        "{exact:?}"
    );
    exact.remove("speed");
    exact.remove("drift");
    // As written then: format 5, without the digests of later formats.
    let map = state.as_object_mut().unwrap();
    map.insert("format".into(), json!(5));
    map.remove("rows_digest");
    map.remove("digest");
    std::fs::write(&state_path, state.to_string()).unwrap();
    run_in(&dir, &fig7(6), true).unwrap();
    // passes.csv: row 0 the initial road (no lap), then one row per pass
    let residuals = crate::csv_table::columns(&dir.join("passes.csv"))["residual"][1..].to_vec();
    assert_eq!(residuals.len(), 6);
    for (k, residual) in residuals.iter().enumerate() {
        assert!(*residual <= 1e-10, "pass {}: {residual}", k + 1);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--resume` checks every checkpoint field against the scenario: each corruption is bad input
/// (exit 2) naming what does not fit; a good checkpoint resumes bit for bit.
#[test]
fn resume_validates_every_checkpoint_field() {
    let dir = out_dir("resume-check");
    // No checkpoint: said so, not a silent fresh start.
    let none = run_in(&dir, &fig7(6), true).unwrap_err();
    assert_eq!(none.exit_code(), 2);
    assert!(none.to_string().contains("nothing to resume"), "{none}");
    run_in(&dir, &fig7(3), false).unwrap();
    let state_path = dir.join("checkpoint.json");
    let rows_path = dir.join("checkpoint_rows.jsonl");
    let state: Value =
        serde_json::from_str(&std::fs::read_to_string(&state_path).unwrap()).unwrap();
    let rows = std::fs::read_to_string(&rows_path).unwrap();
    let corrupt = |edit: &dyn Fn(&mut Value) -> String, expect: &str| {
        let mut s = state.clone();
        let rows_text = edit(&mut s);
        std::fs::write(&state_path, s.to_string()).unwrap();
        std::fs::write(&rows_path, rows_text).unwrap();
        let e = run_in(&dir, &fig7(6), true).unwrap_err();
        assert_eq!(e.exit_code(), 2, "{expect}: {e}");
        assert!(field(&e).contains(expect), "{expect}: {e}");
    };
    corrupt(
        &|s| {
            s["road"].as_array_mut().unwrap().pop();
            rows.clone()
        },
        "road",
    );
    corrupt(
        &|s| {
            s["passes"] = json!(7);
            rows.clone()
        },
        "passes",
    );
    corrupt(
        &|s| {
            s["identity"] = json!("0");
            rows.clone()
        },
        "identity",
    );
    corrupt(
        &|s| {
            // a half car's state (4 values) for this quarter car
            s["warm"] = json!([{ "general": { "state": [0.0, 0.0, 0.0, 0.0], "modes": ["stick", "stick"] } }]);
            rows.clone()
        },
        "warm[0]",
    );
    // One warm start per traffic class: this run has one.
    corrupt(
        &|s| {
            let slot = s["warm"][0].clone();
            s["warm"] = json!([slot.clone(), slot]);
            rows.clone()
        },
        "warm",
    );
    corrupt(
        &|_| rows.lines().take(2).map(|l| format!("{l}\n")).collect(),
        "line 3",
    );
    corrupt(
        &|_| rows.replacen("\"vehicle\":2", "\"vehicle\":5", 1),
        "line 3.pass.vehicle",
    );
    // Unparsable state.
    std::fs::write(&state_path, "{ not json").unwrap();
    let e = run_in(&dir, &fig7(6), true).unwrap_err();
    assert_eq!(e.exit_code(), 2, "{e}");
    // A good checkpoint (with a stray line of an unrecorded passage) resumes bit for bit.
    std::fs::write(&state_path, state.to_string()).unwrap();
    let stray: String = rows.lines().last().map(|l| format!("{l}\n")).unwrap();
    std::fs::write(&rows_path, format!("{rows}{stray}")).unwrap();
    let resumed = run_in(&dir, &fig7(6), true).unwrap();
    let full_dir = out_dir("resume-full");
    let full = run_in(&full_dir, &fig7(6), false).unwrap();
    for key in ["harmonics", "first_pass", "results"] {
        assert_eq!(full.summary[key], resumed.summary[key], "{key}");
    }
    for file in ["cascade.csv", "passes.csv"] {
        assert_eq!(
            std::fs::read(full_dir.join(file)).unwrap(),
            std::fs::read(dir.join(file)).unwrap(),
            "{file}"
        );
    }
    assert_eq!(
        std::fs::read(full_dir.join("checkpoint_rows.jsonl")).unwrap(),
        std::fs::read(&rows_path).unwrap()
    );
    for d in [dir, full_dir] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// An undamped car at a resonance of its linear part: the short-wave report cannot be computed,
/// so it is omitted with a warning and the finished campaign is kept (it used to exit 1 after
/// the last vehicle).
#[test]
fn a_report_that_cannot_be_computed_is_omitted_with_a_warning() {
    let s = scenario_file(
        "fig8-coulomb",
        &[
            ("vehicle.suspension.damping", json!(0.0)),
            ("speed", json!(0.8)),
            ("study.vehicles", json!(3)),
        ],
    );
    let result = washboard::run(&s);
    let washboard::StudyResult::Multipass(r) = result.unwrap() else {
        panic!("not multipass")
    };
    assert!(r.short_wave.is_none());
    assert!(
        r.warnings
            .iter()
            .any(|w| w.contains("short-wave report is omitted")),
        "{:?}",
        r.warnings
    );
    assert_eq!(r.passes.len(), 3);
}

/// The run identity is the digest of the scenario's meaning: free text does not change it, a
/// value does, and the same scenario gives the same digest.
#[test]
fn the_run_identity_follows_the_meaning() {
    let a = plan(&fig7(3), false).unwrap();
    let mut renamed = fig7(3);
    renamed.name = "other".into();
    renamed.description = Some("changed text".into());
    assert_eq!(plan(&renamed, false).unwrap().identity, a.identity);
    let mut faster = fig7(3);
    faster.speed *= 1.0 + 1e-15;
    assert_ne!(plan(&faster, false).unwrap().identity, a.identity);
    assert_eq!(a.identity.len(), 64);
}

/// Every file-road problem is found by the plan (so by `check`), naming the file and
/// `road.profile.path`: a profile too short to fill the ring, a folder instead of a regular file.
#[test]
fn the_plan_checks_the_profile_file() {
    let dir = out_dir("profile");
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("road.csv");
    let rows: String = (0..10)
        .map(|i| format!("{},{}\n", i as f64 * 0.5, 0.0))
        .collect();
    std::fs::write(&csv, format!("x,u\n{rows}")).unwrap();
    for (path, expect) in [
        (csv.clone(), "longer than the profile's span"),
        (dir.clone(), "not a regular file"),
    ] {
        let s = scenario_file(
            "fig7-bilinear",
            &[(
                "road.profile",
                json!({ "type": "file", "path": path, "wavelength": std::f64::consts::TAU }),
            )],
        );
        let e = plan(&s, false).unwrap_err();
        assert_eq!(e.exit_code(), 2, "{e}");
        assert_eq!(field(&e), "road.profile.path", "{e}");
        assert!(e.to_string().contains(expect), "{e}");
        assert!(e.to_string().contains(&path.display().to_string()), "{e}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Off a terminal (a batch job's log) a multipass run prints plain progress lines on stderr,
/// one every `WASHBOARD_PROGRESS_SECONDS`; here every vehicle, so the last line names them all.
#[test]
fn a_multipass_run_logs_plain_progress_lines_off_a_terminal() {
    let dir = out_dir("progress-lines");
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/fig7-bilinear.json");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_washboard"))
        .args(["run", &scenario.display().to_string(), "--out"])
        .arg(&dir)
        .args(["--set", "study.vehicles=3"])
        .env("WASHBOARD_PROGRESS_SECONDS", "1e-9")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let stderr = String::from_utf8_lossy(&out.stderr);
    let lines: Vec<&str> = stderr
        .lines()
        .filter(|l| l.contains(" vehicles, "))
        .collect();
    assert_eq!(lines.len(), 3, "{stderr}");
    assert!(
        lines[2].starts_with("fig7-bilinear: 3/3 vehicles, "),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// An undamped quarter car driven exactly at its natural frequency (m = c = 1, λ = 2π m, so
/// ω = v Ω_w = ω0 at v = 1 m/s) has no finite one-passage response: `check` refuses the
/// amplification study naming `speed`, instead of `run` failing after planning said ok.
#[test]
fn an_amplification_at_undamped_resonance_is_bad_input_naming_the_speed() {
    let tree = json!({
        "vehicle": { "type": "quarter_car", "mass": 1.0,
                     "suspension": { "stiffness": 1.0, "damping": 0.0 } },
        "road": { "profile": { "type": "harmonic", "wavelength": std::f64::consts::TAU, "amplitude": 1.0 },
                  "ring_wavelengths": 8, "samples_per_wavelength": 64 },
        "speed": 1.0,
        "deformation": { "law": "linear", "p": 0.01 },
        "study": { "type": "amplification" }
    });
    let s = from_value(tree.clone(), "resonance").unwrap();
    let e = plan(&s, false).unwrap_err();
    assert_eq!(e.exit_code(), 2, "{e}");
    assert_eq!(field(&e), "speed", "{e}");
    // Just off resonance the same car plans.
    let mut off = tree;
    off["speed"] = json!(0.9);
    assert!(plan(&from_value(off, "near").unwrap(), false).is_ok());
}

/// An observer that fails after `after` passages (a failing checkpoint writer, say).
struct FailAfter {
    after: usize,
}

impl washboard::campaign::Observer for FailAfter {
    fn passed(&mut self, state: &washboard::campaign::CampaignState) -> Result<(), Error> {
        if state.passes.len() == self.after {
            return Err(Error::CheckpointWriter("failed on purpose"));
        }
        Ok(())
    }
}

/// A campaign that fails keeps what it computed: the result of the vehicles done before the
/// error, bit for bit the result of a run planned for just those vehicles, with the failure
/// and the last good vehicle named.
#[test]
fn a_failed_campaign_keeps_the_vehicles_it_computed() {
    let multipass = |vehicles: usize| {
        let s = scenario_file(
            "fig7-bilinear",
            &[
                ("study.vehicles", json!(vehicles)),
                ("vehicle.contact", json!("bilateral")),
            ],
        );
        let p = plan(&s, false).unwrap();
        match p.study {
            washboard::plan::StudyPlan::Multipass(m) => *m,
            _ => unreachable!("a multipass scenario"),
        }
    };
    let long = multipass(6);
    let failed = washboard::campaign::Campaign::new(&long)
        .unwrap()
        .finish_keeping(&mut FailAfter { after: 3 })
        .unwrap_err();
    assert!(matches!(failed.error, Error::CheckpointWriter(_)));
    let partial = failed.partial.expect("the vehicles done are kept");
    let failure = partial.failure.as_ref().expect("the failure is recorded");
    assert_eq!(failure.last_good_vehicle, 3);
    assert_eq!(failure.failed_vehicle, 4);
    assert!(failure.reason.contains("failed on purpose"));
    let short = multipass(3);
    let done = washboard::campaign::Campaign::new(&short)
        .unwrap()
        .finish(&mut ())
        .unwrap();
    assert_eq!(partial.vehicles, 3);
    assert_eq!(partial.amplitudes, done.amplitudes);
    assert_eq!(partial.phases, done.phases);
    assert_eq!(partial.road.samples(), done.road.samples());
}
