//! End-to-end tests of the `washboard` binary (docs/scenarios.md, the scenario contract): every
//! scenario in `scenarios/` checks and runs and writes the contract's files; every class of bad
//! input exits with 2, one line on stderr naming the file and the field path, and leaves no
//! output folder; `--set` changes the result as the physics says; `--help` works.
//!
//! Each test works in its own fresh folder under the system temp dir (removed at the end) and
//! runs the binary with that folder as its working directory, so that a default `out/<name>/`
//! would land there and not in the repository.

use num_complex::Complex64;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The binary under test.
fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_washboard")
}

/// The repository's scenario folder.
fn scenarios_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios")
}

/// A fresh folder under the temp dir, removed on drop.
pub(crate) struct TempDir(PathBuf);

impl TempDir {
    pub(crate) fn new(tag: &str) -> Self {
        static COUNTER: AtomicUsize = AtomicUsize::new(0);
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let dir =
            std::env::temp_dir().join(format!("washboard-cli-{tag}-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("create temp dir");
        Self(dir)
    }

    pub(crate) fn path(&self) -> &Path {
        &self.0
    }

    /// Writes `contents` to `name` inside the folder and returns its path.
    pub(crate) fn write(&self, name: &str, contents: &[u8]) -> PathBuf {
        let path = self.0.join(name);
        std::fs::write(&path, contents).expect("write temp file");
        path
    }

    /// Writes a scenario JSON value to `name`.
    pub(crate) fn scenario(&self, name: &str, value: &Value) -> PathBuf {
        self.write(
            name,
            serde_json::to_string_pretty(value).unwrap().as_bytes(),
        )
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Runs the binary with `args` in the working directory `cwd`.
pub(crate) fn washboard<S: AsRef<std::ffi::OsStr>>(cwd: &Path, args: &[S]) -> Output {
    Command::new(bin())
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("start the washboard binary")
}

pub(crate) fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Every `*.json` in `scenarios/`, sorted (discovered, so scenarios added later are covered).
fn scenario_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(scenarios_dir())
        .expect("read scenarios/")
        .map(|e| e.expect("scenario dir entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    files.sort();
    files
}

/// The dimensionless groups docs/scenarios.md promises for each vehicle type.
fn required_groups(vehicle_type: &str) -> &'static [&'static str] {
    match vehicle_type {
        "quarter_car" => &["beta", "zeta", "r", "eta", "p_hat"],
        "half_car" => &[
            "eta",
            "mu",
            "xi",
            "gamma",
            "beta_hat",
            "p_hat",
            "kappa",
            "wheelbase_phase",
        ],
        other => panic!("unknown vehicle type {other} in a shipped scenario"),
    }
}

/// The type of the vehicle the groups describe: the top-level one, or with `traffic` the first
/// class's (docs/scenarios.md).
fn vehicle_type(raw: &Value) -> &str {
    let vehicle = match raw.get("traffic") {
        Some(t) => &t["classes"][0]["vehicle"],
        None => &raw["vehicle"],
    };
    vehicle["type"].as_str().unwrap()
}

/// The files beside `summary.json` that docs/scenarios.md names for each study.
fn contract_files(study: &str) -> &'static [&'static str] {
    match study {
        "amplification" => &[],
        "map" => &["map.csv", "map.svg", "map.png"],
        "steady_state" => &["force.csv", "force.svg", "force.png"],
        "multipass" => &[
            "cascade.csv",
            "cascade.svg",
            "cascade.png",
            "road_final.csv",
            "road.crg",
        ],
        "hb_validation" => &[
            "validation.csv",
            "validation.svg",
            "validation.png",
            "validation_mhb.svg",
            "validation_mhb.png",
        ],
        "stability" => &["stability.csv", "stability.svg", "stability.png"],
        other => panic!("unknown study type {other} in a shipped scenario"),
    }
}

/// `--set` overrides that keep the suite fast: they shrink the heavy studies (fewer map points,
/// fewer vehicles) without changing what is checked here (that the study runs and writes its
/// files). The physics of the full-size runs is tested elsewhere.
fn shrink(study: &Value) -> Vec<String> {
    match study["type"].as_str().unwrap_or_default() {
        "map" | "hb_validation" => vec!["study.x.n=4".into(), "study.y.n=3".into()],
        "multipass" => vec!["study.vehicles=3".into()],
        _ => Vec::new(),
    }
}

pub(crate) fn sets(overrides: &[String]) -> Vec<String> {
    overrides
        .iter()
        .flat_map(|o| ["--set".to_string(), o.clone()])
        .collect()
}

/// Every file name below `dir` (recursively) that ends in `.tmp`.
pub(crate) fn tmp_files(dir: &Path) -> Vec<PathBuf> {
    let mut found = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let p = entry.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.to_string_lossy().ends_with(".tmp") {
                found.push(p);
            }
        }
    }
    found
}

/// `summary[key]` as an array of `len` entries (panics naming the scenario otherwise).
fn array_of<'a>(file: &Path, summary: &'a Value, key: &str, len: usize) -> &'a Vec<Value> {
    let a = summary[key]
        .as_array()
        .unwrap_or_else(|| panic!("{}: `{key}` is not an array", file.display()));
    assert_eq!(a.len(), len, "{}: length of `{key}`", file.display());
    a
}

/// The study-specific summary fields of docs/scenarios.md's table, with the shapes that follow from
/// the (shrunk) input: map `x`, `y`, `values` (y rows of x columns); multipass `harmonics`
/// (`initial` and `final` amplitudes and phases of H harmonics, the initial base amplitude 1),
/// `results` (of K vehicles), `first_pass`, `short_wave`; steady_state `hb1`/`numeric` `{a0, a1, eps}`, `force_harmonics.numeric`
/// (H+1 entries), `periodicity_residual`; amplification `V`, `delta_eps`.
fn check_study_fields(file: &Path, raw: &Value, summary: &Value) {
    let shrunk = {
        let mut v = raw.clone();
        for o in shrink(&raw["study"]) {
            let (path, value) = o.split_once('=').unwrap();
            let ptr = format!("/{}", path.replace('.', "/"));
            *v.pointer_mut(&ptr).unwrap() = serde_json::from_str(value).unwrap();
        }
        v
    };
    let study = &shrunk["study"];
    let count = |key: &str, default: u64| study[key].as_u64().unwrap_or(default) as usize;
    let number = |v: &Value, what: &str| {
        assert!(v.is_number(), "{}: `{what}` = {v}", file.display());
    };
    match study["type"].as_str().unwrap() {
        "amplification" => {
            number(&summary["V"], "V");
            number(&summary["delta_eps"], "delta_eps");
        }
        "map" => {
            let (nx, ny) = (
                study["x"]["n"].as_u64().unwrap() as usize,
                study["y"]["n"].as_u64().unwrap() as usize,
            );
            array_of(file, summary, "x", nx);
            array_of(file, summary, "y", ny);
            for row in array_of(file, summary, "values", ny) {
                assert_eq!(row.as_array().map(Vec::len), Some(nx), "{}", file.display());
            }
        }
        "multipass" => {
            let k = count("vehicles", 100);
            let harmonics = &summary["harmonics"];
            // H: study.harmonics, or with another study.track the largest harmonic shown (the
            // campaign tracks 1..=H)
            let h = match harmonics["track"].as_str() {
                Some("harmonics") => count("harmonics", 10),
                _ => harmonics["shown"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|e| e["harmonic"].as_u64().unwrap() as usize)
                    .max()
                    .unwrap(),
            };
            assert_eq!(harmonics["count"], json!(h), "{}", file.display());
            for end in ["initial", "final"] {
                for key in ["amplitudes", "phases"] {
                    array_of(file, &harmonics[end], key, h);
                }
            }
            // Normalised by the initial base amplitude: harmonic 1 of the initial road is 1 (to
            // rounding of the FFT of a sampled cosine, ~1e-15).
            let a0 = harmonics["initial"]["amplitudes"][0].as_f64().unwrap();
            assert!((a0 - 1.0).abs() <= 1e-12, "{}: {a0}", file.display());
            assert_eq!(
                summary["results"]["vehicles"],
                json!(k),
                "{}",
                file.display()
            );
            assert!(!summary["first_pass"].is_null(), "{}", file.display());
            assert!(!summary["short_wave"].is_null(), "{}", file.display());
        }
        "steady_state" => {
            let h = count("harmonics", 10);
            for part in ["hb1", "numeric"] {
                for key in ["a0", "a1", "eps"] {
                    number(&summary[part][key], &format!("{part}.{key}"));
                }
            }
            let numeric = summary["force_harmonics"]["numeric"].as_array();
            assert_eq!(numeric.map(Vec::len), Some(h + 1), "{}", file.display());
            assert!(summary["force_harmonics"].get("hb1").is_some());
            number(&summary["periodicity_residual"], "periodicity_residual");
        }
        "stability" => {
            let n = study["speed"]["n"].as_u64().unwrap() as usize;
            for key in ["speeds", "max_growth", "wavelength_at_max"] {
                array_of(file, summary, key, n);
            }
            let onset = summary["results"]["onset"].as_str();
            assert!(
                matches!(onset, Some("in_scan" | "below_scan" | "no_growth")),
                "{}: onset {onset:?}",
                file.display()
            );
        }
        _ => {}
    }
}

#[test]
fn scenarios_folder_is_not_empty() {
    assert!(
        !scenario_files().is_empty(),
        "no scenarios in {}",
        scenarios_dir().display()
    );
}

/// `washboard check` on every shipped scenario: exit 0, "ok", and the groups its vehicle needs.
#[test]
fn every_scenario_checks() {
    let tmp = TempDir::new("check");
    for file in scenario_files() {
        let raw: Value = serde_json::from_str(&std::fs::read_to_string(&file).unwrap())
            .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let out = washboard(tmp.path(), &[Path::new("check"), &file]);
        let stdout = text(&out.stdout);
        assert_eq!(
            out.status.code(),
            Some(0),
            "check {}: stderr {}",
            file.display(),
            text(&out.stderr)
        );
        let (first, rest) = stdout.split_once('\n').unwrap_or((&stdout, ""));
        assert!(first.contains("ok"), "check {}: {first}", file.display());
        let groups: Value = serde_json::from_str(rest)
            .unwrap_or_else(|e| panic!("check {}: groups not JSON ({e}): {rest}", file.display()));
        for g in required_groups(vehicle_type(&raw)) {
            assert!(
                groups.get(g).is_some(),
                "check {}: group {g} missing in {groups}",
                file.display()
            );
        }
    }
    assert!(
        !tmp.path().join("out").exists(),
        "check wrote an out/ folder"
    );
}

/// `washboard run` on every shipped scenario (shrunk, see [`shrink`]): exit 0, the summary's
/// common fields, the study's contract files, and no `*.tmp` left behind (every file is written
/// to a temporary name and renamed into place).
#[test]
fn every_scenario_runs_and_writes_the_contract_files() {
    let tmp = TempDir::new("run");
    let mut failures = Vec::new();
    for file in scenario_files() {
        let raw: Value = serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
        let study = raw["study"]["type"].as_str().unwrap().to_string();
        let stem = file.file_stem().unwrap().to_string_lossy().into_owned();
        let name = raw["name"].as_str().unwrap_or(&stem).to_string();
        let out_dir = tmp.path().join(&stem);
        let mut args = vec![
            "run".to_string(),
            file.display().to_string(),
            "--out".into(),
            out_dir.display().to_string(),
        ];
        args.extend(sets(&shrink(&raw["study"])));
        let out = washboard(tmp.path(), &args);
        if out.status.code() != Some(0) {
            failures.push(format!(
                "{}: exit {:?}, stderr {}",
                file.display(),
                out.status.code(),
                text(&out.stderr).trim()
            ));
            continue;
        }
        let summary_path = out_dir.join("summary.json");
        assert!(
            text(&out.stdout).contains(&summary_path.display().to_string()),
            "{}: stdout should name the summary: {}",
            file.display(),
            text(&out.stdout)
        );
        let summary: Value = serde_json::from_str(
            &std::fs::read_to_string(&summary_path)
                .unwrap_or_else(|e| panic!("{}: summary.json missing: {e}", file.display())),
        )
        .unwrap_or_else(|e| panic!("{}: summary.json does not parse: {e}", file.display()));
        assert_eq!(summary["study"], json!(study), "{}", file.display());
        assert_eq!(summary["name"], json!(name), "{}", file.display());
        assert!(summary["groups"].is_object(), "{}", file.display());
        for g in required_groups(vehicle_type(&raw)) {
            assert!(
                summary["groups"].get(g).is_some(),
                "{}: group {g}",
                file.display()
            );
        }
        let elapsed = summary["elapsed_s"].as_f64();
        assert!(
            elapsed.is_some_and(|t| t >= 0.0 && t.is_finite()),
            "{}: elapsed_s {:?}",
            file.display(),
            summary["elapsed_s"]
        );
        check_study_fields(&file, &raw, &summary);
        for f in contract_files(&study) {
            let p = out_dir.join(f);
            let len = std::fs::metadata(&p).map(|m| m.len()).unwrap_or(0);
            assert!(len > 0, "{}: {f} missing or empty", file.display());
        }
        let leftovers = tmp_files(&out_dir);
        assert!(
            leftovers.is_empty(),
            "{}: temporary files left: {leftovers:?}",
            file.display()
        );
    }
    assert!(
        failures.is_empty(),
        "scenarios that did not run:\n{}",
        failures.join("\n")
    );
    assert!(!tmp.path().join("out").exists(), "run ignored --out");
}

// ---------------------------------------------------------------------------------------------
// Bad input

/// A valid linear quarter car on a harmonic road, `amplification` study.
pub(crate) fn quarter_car() -> Value {
    json!({
        "name": "qc",
        "vehicle": { "type": "quarter_car", "mass": 2.0,
            "suspension": { "stiffness": 50.0, "damping": 3.0 } },
        "road": { "profile": { "type": "harmonic", "wavelength": 4.0, "amplitude": 0.01 },
                  "ring_wavelengths": 1, "samples_per_wavelength": 64 },
        "speed": 1.7,
        "deformation": { "law": "linear", "p": 0.001 },
        "study": { "type": "amplification" }
    })
}

/// Runs an `amplification` scenario with `overrides` and returns (V, Δε) from its summary.
fn amplification(file: &Path, overrides: &[&str]) -> (f64, f64) {
    let tmp = TempDir::new("amp");
    let out_dir = tmp.path().join("result");
    let mut args = vec![
        "run".to_string(),
        file.display().to_string(),
        "--out".into(),
        out_dir.display().to_string(),
    ];
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    args.extend(sets(&overrides));
    let out = washboard(tmp.path(), &args);
    assert_eq!(out.status.code(), Some(0), "stderr {}", text(&out.stderr));
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["study"], "amplification");
    assert!(tmp_files(&out_dir).is_empty(), "temporary files left");
    (
        summary["V"].as_f64().expect("V"),
        summary["delta_eps"].as_f64().expect("delta_eps"),
    )
}

/// Closed form for the linear quarter car `m ÿ = −F`, `F = c(y − u) + d(ẏ − u̇)`, on the road
/// `u = û cos(Ω_w x)` driven at `x = v t`: with `u = Re(û e^{iΩt})`, `Ω = v·2π/λ`,
/// `y = H u`, `H = (c + iΩd)/(c − mΩ² + iΩd)`, and `F = −m ÿ = mΩ² y`, so the force per unit
/// road is `G = mΩ² (c + iΩd)/(c − mΩ² + iΩd)` [N/m]. The road after the passage is
/// `u + p F = Re(û (1 + pG) e^{iΩ_w x})`: `V = |1 + pG|`, `Δε = arg(1 + pG)` (point contact).
fn closed_form(m: f64, c: f64, d: f64, p: f64, v: f64, wavelength: f64) -> (f64, f64) {
    let omega = v * std::f64::consts::TAU / wavelength;
    let num = Complex64::new(c, omega * d);
    let den = Complex64::new(c - m * omega * omega, omega * d);
    let g = m * omega * omega * num / den;
    let z = 1.0 + p * g;
    (z.norm(), z.arg())
}

#[test]
fn set_speed_matches_the_closed_form_amplification() {
    let tmp = TempDir::new("physics");
    let base = quarter_car();
    let file = tmp.scenario("qc.json", &base);
    let (m, c, d, p, lambda) = (2.0, 50.0, 3.0, 0.001, 4.0);
    // Speeds below, near and above resonance (ω0 = 5 rad/s ⇔ v = ω0 λ/2π = 3.18 m/s).
    for v in [0.4, 1.7, 3.0, 3.2, 6.5, 25.0] {
        let set = format!("speed={v}");
        let (vv, de) = amplification(&file, &[&set]);
        let (v_exact, de_exact) = closed_form(m, c, d, p, v, lambda);
        // 1e-12 relative: the closed form is a handful of complex operations (a few ulps each);
        // any modelling difference (sign convention, wrong Ω, patch factor) is ≥ 1e-6 here.
        assert!(
            (vv - v_exact).abs() <= 1e-12 * v_exact,
            "v = {v}: V {vv} vs {v_exact}"
        );
        assert!(
            (de - de_exact).abs() <= 1e-12 * de_exact.abs(),
            "v = {v}: Δε {de} vs {de_exact}"
        );
        // The damper makes the phase move (the paper's Δε ≠ 0 with damping).
        assert!(de_exact != 0.0);
    }
    // --set of a nested field works too: the damping enters the closed form.
    let (vv, de) = amplification(&file, &["vehicle.suspension.damping=7.5", "speed=2.2"]);
    let (v_exact, de_exact) = closed_form(m, c, 7.5, p, 2.2, lambda);
    assert!(
        (vv - v_exact).abs() <= 1e-12 * v_exact,
        "V {vv} vs {v_exact}"
    );
    assert!(
        (de - de_exact).abs() <= 1e-12 * de_exact.abs(),
        "Δε {de} vs {de_exact}"
    );
}

#[test]
fn set_rigid_road_gives_no_change() {
    let tmp = TempDir::new("rigid");
    let file = tmp.scenario("qc.json", &quarter_car());
    // p = 0: the road does not deform, so exactly V = 1 and Δε = 0 (|1 + 0·G| = 1, arg 1 = 0).
    for v in [0.4, 3.2, 25.0] {
        let set = format!("speed={v}");
        let (vv, de) = amplification(&file, &["deformation.p=0", &set]);
        assert_eq!(vv, 1.0, "v = {v}");
        assert_eq!(de, 0.0, "v = {v}");
    }
}

// ---------------------------------------------------------------------------------------------
// Arguments

#[test]
fn help_works_and_no_arguments_is_an_error() {
    let tmp = TempDir::new("help");
    for args in [
        vec!["--help"],
        vec!["-h"],
        vec!["run", "--help"],
        vec!["check", "--help"],
        vec!["help", "run"],
    ] {
        let out = washboard(tmp.path(), &args);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{args:?}: {}",
            text(&out.stderr)
        );
        assert!(text(&out.stdout).contains("Usage"), "{args:?}");
    }
    let out = washboard(tmp.path(), &["run", "--help"]);
    for flag in ["--out", "--set", "--resume"] {
        assert!(text(&out.stdout).contains(flag), "run --help lacks {flag}");
    }
    let none: [&str; 0] = [];
    let out = washboard(tmp.path(), &none);
    assert_eq!(out.status.code(), Some(2), "no arguments");
    assert!(!out.stderr.is_empty(), "no arguments: usage on stderr");
    for args in [
        vec!["run"],
        vec!["frobnicate"],
        vec!["check", "--bogus", "x.json"],
    ] {
        let out = washboard(tmp.path(), &args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
    }
}

// ---------------------------------------------------------------------------------------------
// Robust inputs and output folders (strict JSON, ignored fields, profile files, the lock)

/// A steady-state quarter car, small: the dimensionless car of fig5 at η = 1.5.
pub(crate) fn steady_car() -> Value {
    json!({
        "name": "ss",
        "vehicle": { "type": "quarter_car", "mass": 1.0,
            "suspension": { "stiffness": 1.0, "damping": 0.2, "bilinear": 0.5 } },
        "road": { "profile": { "type": "harmonic", "wavelength": std::f64::consts::TAU, "amplitude": 1.0 },
                  "ring_wavelengths": 1, "samples_per_wavelength": 64 },
        "speed": 1.5,
        "study": { "type": "steady_state", "harmonics": 4, "mhb_harmonics": 4 }
    })
}
