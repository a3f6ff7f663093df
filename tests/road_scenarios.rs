//! The shipped random- and measured-road scenarios (issue 10, item 7), shrunk by overrides:
//! a wavelength emerges from random roughness — the linear theory's most unstable one — and a
//! measured profile whose ends do not meet is warned about.

use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use washboard::runner::{RunOptions, run};
use washboard::scenario::from_value;

fn out_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("washboard-rs-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// The shipped scenario with `overrides` (dotted paths) applied, parsed from its own folder so
/// that a relative profile path resolves as from the CLI.
fn shipped(name: &str, overrides: &[(&str, Value)]) -> washboard::Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenarios/{name}.json"));
    let mut tree: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    for (k, v) in overrides {
        let mut node = &mut tree;
        let parts: Vec<&str> = k.split('.').collect();
        for p in &parts[..parts.len() - 1] {
            node = &mut node[*p];
        }
        node[parts[parts.len() - 1]] = v.clone();
    }
    if let Some(file) = tree["road"]["profile"]["path"].as_str() {
        let full = path.parent().unwrap().join(file);
        tree["road"]["profile"]["path"] = json!(full);
    }
    from_value(tree, name).unwrap()
}

fn run_dir(tag: &str, s: &washboard::Scenario) -> (Value, PathBuf) {
    let dir = out_dir(tag);
    let report = run(
        s,
        &RunOptions {
            out: Some(dir.clone()),
            ..Default::default()
        },
    )
    .unwrap();
    (report.summary, dir)
}

/// Column `i` of a CSV file's data rows.
fn column(dir: &Path, file: &str, name: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(dir.join(file)).unwrap();
    let mut lines = text.lines();
    let i = lines
        .next()
        .unwrap()
        .split(',')
        .position(|h| h == name)
        .unwrap();
    lines
        .map(|l| l.split(',').nth(i).unwrap().parse().unwrap())
        .collect()
}

/// Emergence: on the ISO 8608 road under one vehicle type with the linear law, the dominant
/// wavelength ends within one third-octave band of the linear theory's most unstable one, which
/// it was not at the start. Shrunk to a 50 m ring at 0.1 m and a stronger law (p = 1e-7) so the
/// wave emerges within 1500 passes. One vehicle type: the scenario's car alone at 15 m/s (a
/// one-class fleet at a fixed speed is the one-vehicle run bit for bit, tests/traffic.rs).
#[test]
fn the_most_unstable_wavelength_emerges_from_a_random_road() {
    // glued (the linear theory's setting): the car lifts off from pass ~600 on this road
    let s = shipped(
        "gravel-road-random",
        &[
            (
                "traffic",
                json!({ "classes": [{ "name": "car", "share": 1.0, "speed": 15.0,
                    "vehicle": { "type": "quarter_car", "mass": 300.0, "contact_length": 0.2,
                        "suspension": { "stiffness": 30000.0, "damping": 1500.0 },
                        "contact": "bilateral" } }] }),
            ),
            ("road.length", json!(50.0)),
            ("road.spacing", json!(0.1)),
            ("deformation.p", json!(1e-7)),
            ("study.vehicles", json!(1500)),
            ("study.snapshot_every", json!(500)),
        ],
    );
    let (summary, dir) = run_dir("emerge", &s);
    let unstable = summary["spectrum"]["most_unstable_wavelength"]
        .as_f64()
        .unwrap();
    let dominant = column(&dir, "passes.csv", "dominant_wavelength_m");
    let band = |l: f64| (l / unstable).log2().abs() <= 1.0 / 3.0;
    assert!(
        !band(dominant[0]),
        "the initial road is dominated by {} m",
        dominant[0]
    );
    let first = dominant.iter().position(|&l| band(l));
    let last = *dominant.last().unwrap();
    eprintln!(
        "most unstable {unstable} m; dominant {} m initially, {last} m after {} passes; first within one band after {first:?} passes; stopped: {}",
        dominant[0],
        dominant.len() - 1,
        summary["stopped"]
    );
    assert!(
        band(last),
        "dominant {last} m vs most unstable {unstable} m"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_measured_profile_runs_and_its_seam_is_warned_about() {
    let s = shipped("measured-profile", &[("study.vehicles", json!(3))]);
    let (summary, dir) = run_dir("measured", &s);
    let warnings = summary["warnings"].to_string();
    assert!(
        warnings.contains("measured-profile.csv") && warnings.contains("seam"),
        "{warnings}"
    );
    // The jump reported is the file's: u(9.9 m) − u(0) of the shipped CSV, read here directly
    // (mm → m), to the 3 decimals written.
    let csv = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/measured-profile.csv"),
    )
    .unwrap();
    let rows: Vec<f64> = csv
        .lines()
        .filter_map(|l| l.split(';').nth(1)?.trim().parse().ok())
        .collect();
    let jump = (rows[rows.len() - 1] - rows[0]) * 1e-3;
    assert!(
        warnings.contains(&format!("differ by {jump:.3e} m")),
        "{jump:.3e} in {warnings}"
    );
    assert_eq!(column(&dir, "passes.csv", "vehicle").len(), 4);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_random_road_scenario_runs_shrunk() {
    let s = shipped("gravel-road-random", &[("study.vehicles", json!(3))]);
    let (summary, dir) = run_dir("gravel", &s);
    for f in [
        "passes.csv",
        "spectrum.csv",
        "metrics.svg",
        "spectrum.svg",
        "roads.csv",
    ] {
        assert!(dir.join(f).exists(), "{f}");
    }
    // 3 < snapshot_every: roads.csv holds x and the initial road only.
    let roads = std::fs::read_to_string(dir.join("roads.csv")).unwrap();
    assert!(roads.starts_with("x,u_0\n"));
    assert_eq!(roads.lines().count(), 1 + 2000, "100 m at 5 cm");
    assert!(summary.get("stopped").is_none());
    let _ = std::fs::remove_dir_all(&dir);
}
