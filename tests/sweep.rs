//! End-to-end tests of `washboard sweep` and `washboard merge`: the table does not depend on
//! `--jobs` and equals each case run alone; an interrupted sweep finishes only its missing
//! cases; shards merged equal the unsharded sweep; SLURM array variables pick the same cases as
//! `--shard`; bad sweeps exit 2 naming the field and write nothing.

use serde_json::{Value, json};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::SystemTime;

fn exe() -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_washboard"));
    for var in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_COUNT",
        "SLURM_ARRAY_TASK_MIN",
        "SLURM_ARRAY_TASK_STEP",
    ] {
        cmd.env_remove(var);
    }
    cmd
}

/// A fresh folder for one test (parallel tests never share one).
pub(crate) fn fresh(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("washboard-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

pub(crate) fn scenario(name: &str) -> String {
    format!("{}/scenarios/{name}", env!("CARGO_MANIFEST_DIR"))
}

pub(crate) fn write_sweep(dir: &Path, sweep: &Value) -> PathBuf {
    let file = dir.join("sweep.json");
    std::fs::write(&file, serde_json::to_string_pretty(sweep).unwrap()).unwrap();
    file
}

pub(crate) fn run(args: &[&str]) -> Output {
    exe().args(args).output().unwrap()
}

pub(crate) fn ok(output: &Output) {
    assert!(
        output.status.success(),
        "exit {:?}\nstdout: {}\nstderr: {}",
        output.status.code(),
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
}

/// A small nonlinear sweep: fig7's bilinear car over 3 speeds and 2 dampings, 3 vehicles on a
/// 2-wavelength ring (6 cases, each a few ms).
pub(crate) fn fig7_sweep() -> Value {
    json!({
        "base": scenario("fig7-bilinear.json"),
        "axes": [
            { "path": "speed", "values": [0.6, 0.8, 1.5] },
            { "path": "vehicle.suspension.damping", "from": 0.1, "to": 0.3, "n": 2 },
            { "path": "study.vehicles", "values": [3] },
            { "path": "road.ring_wavelengths", "values": [2] }
        ],
        "columns": ["harmonics.final.amplitudes[0]", "harmonics.final.amplitudes[1]", "first_pass.V", "name"]
    })
}

/// The CSV as rows of cells (no quoted commas in these tables).
pub(crate) fn table(dir: &Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(dir.join("sweep.csv"))
        .unwrap()
        .lines()
        .map(|l| l.split(',').map(String::from).collect())
        .collect()
}

fn summary_without_time(file: &Path) -> Value {
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(file).unwrap()).unwrap();
    v.as_object_mut().unwrap().remove("elapsed_s");
    v
}

/// Every file under `dir` with its modification time and bytes.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, (SystemTime, Vec<u8>)> {
    let mut files = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else {
                let modified = std::fs::metadata(&path).unwrap().modified().unwrap();
                files.insert(path.clone(), (modified, std::fs::read(&path).unwrap()));
            }
        }
    }
    files
}

fn case_ids(dir: &Path) -> BTreeSet<String> {
    std::fs::read_dir(dir.join("cases"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect()
}

#[test]
fn the_table_does_not_depend_on_jobs_and_equals_each_case_run_alone() {
    let dir = fresh("jobs");
    let file = write_sweep(&dir, &fig7_sweep());
    let (one, two) = (dir.join("one"), dir.join("two"));
    ok(&run(&[
        "sweep",
        file.to_str().unwrap(),
        "--out",
        one.to_str().unwrap(),
        "--jobs",
        "1",
    ]));
    ok(&run(&[
        "sweep",
        file.to_str().unwrap(),
        "--out",
        two.to_str().unwrap(),
        "--jobs",
        "2",
    ]));
    let a = std::fs::read_to_string(one.join("sweep.csv")).unwrap();
    assert_eq!(a, std::fs::read_to_string(two.join("sweep.csv")).unwrap());
    assert!(one.join("sweep.svg").is_file());

    let rows = table(&one);
    assert_eq!(
        rows[0],
        [
            "case",
            "speed",
            "vehicle.suspension.damping",
            "study.vehicles",
            "road.ring_wavelengths",
            "harmonics.final.amplitudes[0]",
            "harmonics.final.amplitudes[1]",
            "first_pass.V",
            "name",
            "status",
            "exit_code",
            "error"
        ]
    );
    assert_eq!(rows.len(), 1 + 6, "3 speeds × 2 dampings");
    // Product order: the first axis varies slowest.
    let speeds: Vec<&str> = rows[1..].iter().map(|r| r[1].as_str()).collect();
    assert_eq!(speeds, ["0.6", "0.6", "0.8", "0.8", "1.5", "1.5"]);
    let ids: BTreeSet<&str> = rows[1..].iter().map(|r| r[0].as_str()).collect();
    assert_eq!(ids.len(), 6, "distinct ids");

    for row in &rows[1..] {
        assert_eq!(row[9], "ok", "{row:?}");
        let alone = dir.join(format!("alone-{}", row[0]));
        let sets = [
            format!("speed={}", row[1]),
            format!("vehicle.suspension.damping={}", row[2]),
            format!("study.vehicles={}", row[3]),
            format!("road.ring_wavelengths={}", row[4]),
        ];
        let mut args = vec!["run".to_string(), scenario("fig7-bilinear.json")];
        for s in &sets {
            args.extend(["--set".to_string(), s.clone()]);
        }
        args.extend(["--out".to_string(), alone.display().to_string()]);
        ok(&exe().args(&args).output().unwrap());
        let case = one.join("cases").join(&row[0]);
        let s_alone = summary_without_time(&alone.join("summary.json"));
        assert_eq!(summary_without_time(&case.join("summary.json")), s_alone);
        for f in ["cascade.csv", "road_final.csv"] {
            assert_eq!(
                std::fs::read(case.join(f)).unwrap(),
                std::fs::read(alone.join(f)).unwrap(),
                "{f}"
            );
        }
        // The tabulated cells are the alone run's values, exactly: A1 of cascade.csv's last
        // row, V of passes.csv's first vehicle.
        let cascade = crate::csv_table::columns(&alone.join("cascade.csv"));
        let passes = crate::csv_table::columns(&alone.join("passes.csv"));
        assert_eq!(
            row[5].parse::<f64>().unwrap(),
            *cascade["A1"].last().unwrap()
        );
        assert_eq!(row[7].parse::<f64>().unwrap(), passes["base_growth_v"][1]);
        assert_eq!(
            s_alone["first_pass"]["V"].as_f64(),
            Some(passes["base_growth_v"][1])
        );
        assert_eq!(row[8], "fig7-bilinear");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_interrupted_sweep_finishes_only_the_missing_cases() {
    let dir = fresh("resume");
    let file = write_sweep(&dir, &fig7_sweep());
    let out = dir.join("out");
    let out_s = out.to_str().unwrap();
    ok(&run(&["sweep", file.to_str().unwrap(), "--out", out_s]));
    let first = std::fs::read(out.join("sweep.csv")).unwrap();
    let ids: Vec<String> = table(&out)[1..].iter().map(|r| r[0].clone()).collect();

    // Kill simulation: two cases never ran, a third was interrupted mid-run (its record says
    // `running`, its summary is not written yet), a fourth belongs to an older scenario.
    std::fs::remove_dir_all(out.join("cases").join(&ids[0])).unwrap();
    std::fs::remove_dir_all(out.join("cases").join(&ids[3])).unwrap();
    let interrupted = out.join("cases").join(&ids[4]);
    let record = interrupted.join("case.json");
    let mut r: Value = serde_json::from_str(&std::fs::read_to_string(&record).unwrap()).unwrap();
    r["status"] = json!("running");
    std::fs::write(&record, r.to_string()).unwrap();
    std::fs::remove_file(interrupted.join("summary.json")).unwrap();
    let stale = out.join("cases").join(&ids[5]).join("case.json");
    let mut r: Value = serde_json::from_str(&std::fs::read_to_string(&stale).unwrap()).unwrap();
    r["scenario"]["gravity"] = json!(1.62);
    std::fs::write(&stale, r.to_string()).unwrap();
    std::fs::remove_file(out.join("sweep.csv")).unwrap();

    let untouched: Vec<&String> = vec![&ids[1], &ids[2]];
    let before: Vec<_> = untouched
        .iter()
        .map(|id| snapshot(&out.join("cases").join(id)))
        .collect();
    ok(&run(&["sweep", file.to_str().unwrap(), "--out", out_s]));
    for (id, before) in untouched.iter().zip(&before) {
        assert_eq!(
            &snapshot(&out.join("cases").join(id)),
            before,
            "case {id} was rerun"
        );
    }
    for id in [&ids[0], &ids[3], &ids[4], &ids[5]] {
        assert!(
            out.join("cases").join(id).join("summary.json").is_file(),
            "{id} not run"
        );
    }
    assert_eq!(std::fs::read(out.join("sweep.csv")).unwrap(), first);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn shards_merged_equal_the_unsharded_sweep_and_slurm_selects_the_same_cases() {
    let dir = fresh("shards");
    let file = write_sweep(&dir, &fig7_sweep());
    let f = file.to_str().unwrap();
    let whole = dir.join("whole");
    ok(&run(&[
        "sweep",
        f,
        "--out",
        whole.to_str().unwrap(),
        "--jobs",
        "2",
    ]));
    let rows = table(&whole);
    let ids: Vec<String> = rows[1..].iter().map(|r| r[0].clone()).collect();

    let sharded = dir.join("sharded");
    let s = sharded.to_str().unwrap();
    for i in 0..3 {
        ok(&run(&[
            "sweep",
            f,
            "--out",
            s,
            "--shard",
            &format!("{i}/3"),
        ]));
        assert!(
            !sharded.join("sweep.csv").exists(),
            "a shard writes no table"
        );
        // Shard i ran exactly the cases i, i + 3, ... (so far: shards 0..=i).
        let expected: BTreeSet<String> = ids
            .iter()
            .enumerate()
            .filter(|(k, _)| k % 3 <= i)
            .map(|(_, id)| id.clone())
            .collect();
        assert_eq!(case_ids(&sharded), expected);
    }
    let merged = run(&["merge", s]);
    ok(&merged);
    assert_eq!(
        std::fs::read(sharded.join("sweep.csv")).unwrap(),
        std::fs::read(whole.join("sweep.csv")).unwrap()
    );

    // SLURM_ARRAY_TASK_ID = 1 of 3 picks the cases of --shard 1/3; --array=5-7 (MIN 5) too.
    for (id, min) in [("1", None), ("6", Some("5"))] {
        let slurm = dir.join(format!("slurm-{id}"));
        let mut cmd = exe();
        cmd.args(["sweep", f, "--out", slurm.to_str().unwrap()])
            .env("SLURM_ARRAY_TASK_ID", id)
            .env("SLURM_ARRAY_TASK_COUNT", "3");
        if let Some(min) = min {
            cmd.env("SLURM_ARRAY_TASK_MIN", min);
        }
        ok(&cmd.output().unwrap());
        let by_shard = dir.join("by-shard");
        let _ = std::fs::remove_dir_all(&by_shard);
        ok(&run(&[
            "sweep",
            f,
            "--out",
            by_shard.to_str().unwrap(),
            "--shard",
            "1/3",
        ]));
        assert_eq!(case_ids(&slurm), case_ids(&by_shard));
        assert_eq!(case_ids(&slurm), [ids[1].clone(), ids[4].clone()].into());
    }
    // A merge with a shard missing marks its cases and exits 1.
    let partial = dir.join("partial");
    ok(&run(&[
        "sweep",
        f,
        "--out",
        partial.to_str().unwrap(),
        "--shard",
        "0/2",
    ]));
    let out = run(&["merge", partial.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let missing = table(&partial)[1..]
        .iter()
        .filter(|r| r[9] == "missing")
        .count();
    assert_eq!(missing, 3);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_failing_case_is_recorded_and_the_others_go_on() {
    let dir = fresh("failing");
    let mut sweep = fig7_sweep();
    // One lap cannot reach the periodic state (residual 0.69 > 1e-10): under the periodic
    // passage (not the default `auto`, which would record a transient one) that case fails.
    sweep["axes"] = json!([
        { "path": "solver.max_laps", "values": [500, 1, 400] },
        { "path": "study.vehicles", "values": [2] },
        { "path": "solver.passage", "values": ["periodic"] }
    ]);
    sweep["columns"] = json!(["harmonics.final.amplitudes[0]", "amplitude"]);
    let file = write_sweep(&dir, &sweep);
    let out = dir.join("out");
    let output = run(&[
        "sweep",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(output.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("1 of 3 cases failed"), "{stderr}");
    assert!(
        stderr.contains("warning: columns[1]: `amplitude` is in no finished case's summary"),
        "{stderr}"
    );
    let rows = table(&out);
    let status: Vec<&str> = rows[1..].iter().map(|r| r[6].as_str()).collect();
    assert_eq!(status, ["ok", "failed", "ok"]);
    assert_eq!(rows[2][7], "1", "exit code of a failed run");
    assert!(
        rows[2][8].contains("no periodic state after 1 laps"),
        "{:?}",
        rows[2]
    );
    assert_eq!(rows[2][4], "", "no value for a failed case");
    assert!(
        rows[1..].iter().all(|r| r[5].is_empty()),
        "the unknown column is empty"
    );
    // max_laps 500 and 400 both converge in fewer laps: the same amplitudes.
    assert_eq!(rows[1][4], rows[3][4]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn progress_lines_when_not_on_a_terminal() {
    let dir = fresh("progress");
    let file = write_sweep(&dir, &fig7_sweep());
    let out = dir.join("out");
    let output = exe()
        .args([
            "sweep",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--jobs",
            "1",
        ])
        .env("WASHBOARD_PROGRESS_SECONDS", "1000")
        .output()
        .unwrap();
    ok(&output);
    let stderr = String::from_utf8_lossy(&output.stderr);
    let lines: Vec<&str> = stderr.lines().collect();
    // The start and the end; the interval is far longer than the run.
    assert_eq!(lines.len(), 2, "{stderr}");
    assert!(
        lines[0].starts_with("sweep: 0/6 cases run (0 failed)"),
        "{stderr}"
    );
    assert!(
        lines[1].starts_with("sweep: 6/6 cases run (0 failed)"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_sweeps_exit_2_naming_the_field_and_write_nothing() {
    let dir = fresh("bad");
    let base = scenario("amplification-half-car.json");
    let axis = |a: Value| json!({ "base": base, "axes": a });
    let cases = [
        (
            axis(json!([{ "path": "vehicle.front.suspension.dampin", "values": [1] }])),
            "axes[0].path",
        ),
        (
            axis(json!([{ "path": "vehicle.wheels.count", "values": [1] }])),
            "axes[0].path",
        ),
        (
            axis(json!([{ "path": "speed", "values": [] }])),
            "axes[0].values",
        ),
        (
            axis(json!([{ "path": "speed", "from": 1, "to": 2, "n": 0 }])),
            "axes[0].n",
        ),
        (
            axis(json!([{ "path": "speed", "from": 0, "to": 2, "n": 3, "scale": "log" }])),
            "axes[0].from",
        ),
        (
            axis(json!([{ "path": "speed", "values": [10, -1] }])),
            "axes[0].values[1]",
        ),
        (
            axis(json!([{ "path": "speed", "from": -1, "to": 2, "n": 4 }])),
            "axes[0].from",
        ),
        (
            json!({ "base": base, "combine": "zip", "axes": [
                { "path": "speed", "values": [1, 2, 3] },
                { "path": "gravity", "values": [9, 10] }
            ] }),
            "axes[1]",
        ),
        (
            json!({ "base": "nowhere.json", "axes": [{ "path": "speed", "values": [1] }] }),
            "base",
        ),
        (
            json!({ "base": base, "axes": [{ "path": "speed", "values": [1] }], "columns": ["V["] }),
            "columns[0]",
        ),
    ];
    for (i, (sweep, field)) in cases.iter().enumerate() {
        let file = dir.join(format!("bad{i}.json"));
        std::fs::write(&file, sweep.to_string()).unwrap();
        let out = dir.join(format!("out{i}"));
        let output = run(&[
            "sweep",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{sweep}: {stderr}");
        assert!(
            stderr.starts_with(&format!("error: {}: {field}: ", file.display())),
            "{sweep}: {stderr}"
        );
        assert!(!out.exists(), "{sweep}: wrote {}", out.display());
    }
    // A shard I ≥ N, and SLURM variables that do not fit.
    let good = write_sweep(&dir, &axis(json!([{ "path": "speed", "values": [1, 2] }])));
    let out = dir.join("out-shard");
    for shard in ["3/3", "1/0", "x"] {
        let output = run(&[
            "sweep",
            good.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--shard",
            shard,
        ]);
        assert_eq!(output.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&output.stderr).starts_with("error: --shard: "));
        assert!(!out.exists());
    }
    let output = exe()
        .args([
            "sweep",
            good.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .env("SLURM_ARRAY_TASK_ID", "3")
        .env("SLURM_ARRAY_TASK_COUNT", "3")
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).starts_with("error: SLURM_ARRAY_TASK_ID: "));
    assert!(!out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_shipped_sweep_validates_and_its_cases_run() {
    let dir = fresh("shipped");
    let file = scenario("sweeps/fig7-speed.json");
    let out = dir.join("out");
    // Shard 0/7: 2 of the 14 cases (speed 0.5 with the linear and the bilinear damper).
    ok(&run(&[
        "sweep",
        &file,
        "--out",
        out.to_str().unwrap(),
        "--shard",
        "0/7",
    ]));
    assert_eq!(case_ids(&out).len(), 2);
    let merged = run(&["merge", out.to_str().unwrap()]);
    assert_eq!(merged.status.code(), Some(1), "12 cases missing");
    let rows = table(&out);
    assert_eq!(rows.len(), 15);
    assert_eq!(rows[1..].iter().filter(|r| r[9] == "ok").count(), 2);
    // The linear damper (bilinear = 0) carves no second harmonic: round-off only.
    let linear = rows[1..]
        .iter()
        .find(|r| r[9] == "ok" && r[2] == "0")
        .unwrap();
    assert!(linear[5].parse::<f64>().unwrap() < 1e-12, "{linear:?}");
    // the last column is the headline IRI after the last vehicle: a roughness, > 0
    assert_eq!(rows[0][8], "results.iri_m_per_km.final");
    assert!(linear[8].parse::<f64>().unwrap() > 0.0, "{linear:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}
