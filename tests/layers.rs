//! The workspace's crates depend only downward: each crate has a layer, and every dependency
//! (normal, dev or build) of a workspace crate on another names a strictly lower layer. The
//! layers are the table of docs/architecture.md; `cargo metadata` gives the real edges, so a
//! `Cargo.toml` that adds an upward (or sideways) edge fails here, and a new crate must be given
//! a layer before the suite passes.

use serde_json::Value;

/// Layer of each workspace crate, bottom (0) to top; see docs/architecture.md.
const LAYERS: &[(&str, u32)] = &[
    ("washboard-test-models", 0),
    ("washboard-integrator", 1),
    ("washboard-spectrum", 1),
    ("washboard-plot", 1),
    ("washboard-road", 2),
    ("washboard-vehicle", 3),
    ("washboard-harmonic", 4),
    ("washboard-passage", 5),
    ("washboard-error", 6),
    ("washboard-scenario", 7),
    ("washboard-plan", 8),
    ("washboard-campaign", 9),
    ("washboard-compute", 9),
    ("washboard-outputs", 10),
    ("washboard-sweep", 11),
    ("washboard", 12),
    ("washboard-python", 13),
];

/// The edges `(from, to, kind)` between workspace crates that do not go strictly down, and the
/// workspace crates without a layer, from `cargo metadata --no-deps` output.
fn violations(metadata: &Value, layers: &[(&str, u32)]) -> (Vec<String>, Vec<String>) {
    let layer = |name: &str| layers.iter().find(|(n, _)| *n == name).map(|(_, l)| *l);
    let packages = metadata["packages"]
        .as_array()
        .expect("metadata has packages");
    let members: Vec<&str> = packages
        .iter()
        .map(|p| p["name"].as_str().expect("package name"))
        .collect();
    let mut upward = Vec::new();
    let mut unplaced = Vec::new();
    for package in packages {
        let from = package["name"].as_str().expect("package name");
        let Some(from_layer) = layer(from) else {
            unplaced.push(from.to_string());
            continue;
        };
        for dep in package["dependencies"].as_array().expect("dependencies") {
            let to = dep["name"].as_str().expect("dependency name");
            if !members.contains(&to) {
                continue; // a registry crate
            }
            let kind = dep["kind"].as_str().unwrap_or("normal");
            match layer(to) {
                Some(to_layer) if to_layer < from_layer => {}
                _ => upward.push(format!("{from} → {to} ({kind})")),
            }
        }
    }
    (upward, unplaced)
}

fn metadata() -> Value {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = std::process::Command::new(cargo)
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "cargo metadata failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("cargo metadata prints JSON")
}

#[test]
fn every_workspace_crate_depends_only_downward() {
    let (upward, unplaced) = violations(&metadata(), LAYERS);
    assert!(unplaced.is_empty(), "crates without a layer: {unplaced:?}");
    assert!(upward.is_empty(), "edges that do not go down: {upward:?}");
}

/// The check fails on an upward edge: the real metadata with one dependency added from the plan
/// to the campaign above it (and one sideways, campaign → compute) is refused, naming both.
#[test]
fn an_upward_edge_is_refused() {
    let mut metadata = metadata();
    let packages = metadata["packages"].as_array_mut().unwrap();
    let add = |packages: &mut Vec<Value>, from: &str, to: &str| {
        let package = packages.iter_mut().find(|p| p["name"] == from).unwrap();
        package["dependencies"]
            .as_array_mut()
            .unwrap()
            .push(serde_json::json!({ "name": to, "kind": null }));
    };
    add(packages, "washboard-plan", "washboard-campaign");
    add(packages, "washboard-campaign", "washboard-compute");
    let (mut upward, _) = violations(&metadata, LAYERS);
    upward.sort();
    assert_eq!(
        upward,
        [
            "washboard-campaign → washboard-compute (normal)",
            "washboard-plan → washboard-campaign (normal)",
        ]
    );
}
