//! The OpenCRG road files of a multipass run (they parse back to the road written, the final one
//! and every snapshot) and bad traffic input (exit 2 naming the field, nothing written).

use super::traffic::{base, out_dir, quarter_car, run_into, two_classes, with_traffic};
use serde_json::{Value, json};
use std::process::Command;

/// The numbers of an OpenCRG LDFI file's data part and its `$ROAD_CRG` values.
fn parse_crg(text: &str) -> (std::collections::HashMap<String, f64>, Vec<Vec<f64>>) {
    let (header, data) = text
        .split_once("$$$$\n")
        .expect("the header ends with $$$$");
    let mut values = std::collections::HashMap::new();
    let road = header
        .split_once("$ROAD_CRG\n")
        .and_then(|(_, rest)| rest.split_once("\n$\n"))
        .expect("a $ROAD_CRG section")
        .0;
    for line in road.lines() {
        if let Some((k, v)) = line.split_once('=') {
            values.insert(k.trim().to_string(), v.trim().parse::<f64>().unwrap());
        }
    }
    let rows = data
        .lines()
        .map(|l| {
            assert!(l.len() <= 80, "an LDFI record holds at most 80 characters");
            assert_eq!(l.len() % 20, 0, "20-character number fields");
            (0..l.len() / 20)
                .map(|i| l[20 * i..20 * i + 20].trim().parse::<f64>().unwrap())
                .collect()
        })
        .collect();
    (values, rows)
}

/// `x, u` columns of a CSV with a header.
fn csv_columns(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(|c| c.parse::<f64>().unwrap()).collect())
        .collect()
}

#[test]
fn the_opencrg_files_hold_the_final_road_and_every_snapshot() {
    let mut scenario = with_traffic(base(6, 0.02), two_classes("cyclic", [0.5, 0.5]));
    scenario["study"]["snapshot_every"] = json!(3);
    let dir = out_dir("crg");
    run_into(&scenario, &dir, false);
    let roads = csv_columns(&std::fs::read_to_string(dir.join("roads.csv")).unwrap());
    let fin = csv_columns(&std::fs::read_to_string(dir.join("road_final.csv")).unwrap());
    let n = fin.len();
    let check = |file: &str, column: &dyn Fn(usize) -> f64| {
        let (values, rows) = parse_crg(&std::fs::read_to_string(dir.join(file)).unwrap());
        let dx = values["REFERENCE_LINE_INCREMENT"];
        assert_eq!(values["REFERENCE_LINE_START_U"], 0.0);
        assert!((values["REFERENCE_LINE_END_U"] - n as f64 * dx).abs() <= 1e-12 * n as f64 * dx);
        assert_eq!(
            rows.len(),
            n + 1,
            "{file}: N + 1 cross sections (the seam repeated)"
        );
        for (i, r) in rows.iter().enumerate() {
            let u = column(i % n);
            // 13 significant digits written: relative 5e-13 of the value (plus the smallest
            // scale of the road, for samples near zero).
            let tol = 5e-13 * u.abs() + 1e-15;
            assert!(
                r.len() == 2 && r.iter().all(|z| (z - u).abs() <= tol),
                "{file} row {i}: {r:?} vs {u}"
            );
        }
    };
    check("road.crg", &|i| fin[i][1]);
    check("road_000003.crg", &|i| roads[i][2]);
    check("road_000006.crg", &|i| roads[i][3]);
    assert!(!dir.join("road_000000.crg").exists());
    // A later run without snapshots removes the stale snapshot files, and nothing else.
    std::fs::write(dir.join("road_notes.crg"), "mine").unwrap();
    scenario["study"]
        .as_object_mut()
        .unwrap()
        .remove("snapshot_every");
    run_into(&scenario, &dir, false);
    assert!(!dir.join("road_000003.crg").exists() && !dir.join("road_000006.crg").exists());
    assert!(dir.join("road.crg").exists() && dir.join("road_notes.crg").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// Runs `check` and `run` on `scenario` through the CLI: exit 2, one line naming `path`,
/// nothing written.
fn assert_rejected(scenario: &Value, path: &str) {
    let dir = out_dir("bad");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bad.json");
    std::fs::write(&file, serde_json::to_string_pretty(scenario).unwrap()).unwrap();
    let out_folder = dir.join("result");
    for args in [
        vec!["check".to_string(), file.display().to_string()],
        vec![
            "run".into(),
            file.display().to_string(),
            "--out".into(),
            out_folder.display().to_string(),
        ],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_washboard"))
            .args(&args)
            .current_dir(&dir)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains(&format!(": {path}: ")),
            "{args:?} names `{path}`: {stderr}"
        );
        assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
        assert!(!out_folder.exists(), "nothing written: {stderr}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_traffic_is_rejected_naming_the_field() {
    let good = with_traffic(base(3, 0.01), two_classes("random", [0.6, 0.4]));
    let set = |pointer: &str, value: Value| {
        let mut v = good.clone();
        *v.pointer_mut(pointer)
            .unwrap_or_else(|| panic!("{pointer}")) = value;
        v
    };
    let cases = [
        (
            set("/traffic/classes/1/share", json!(0.39)),
            "traffic.classes",
        ),
        (
            set("/traffic/classes/1/share", json!(0.4 + 2e-9)),
            "traffic.classes",
        ),
        (
            set("/traffic/classes/0/share", json!(0.0)),
            "traffic.classes[0].share",
        ),
        (
            set("/traffic/classes/0/share", json!(-0.6)),
            "traffic.classes[0].share",
        ),
        (
            set("/traffic/classes/1/name", json!("car")),
            "traffic.classes[1].name",
        ),
        (
            set("/traffic/classes/0/name", json!(" ")),
            "traffic.classes[0].name",
        ),
        (
            set("/traffic/classes/0/name", json!("a,b")),
            "traffic.classes[0].name",
        ),
        (
            set("/traffic/classes/1/speed/min", json!(0.9)),
            "traffic.classes[1].speed.min",
        ),
        (
            set("/traffic/classes/1/speed/min", json!(0.0)),
            "traffic.classes[1].speed.min",
        ),
        (
            set("/traffic/classes/1/speed/std", json!(0.0)),
            "traffic.classes[1].speed.std",
        ),
        (
            set("/traffic/classes/1/speed/std", json!(-1.0)),
            "traffic.classes[1].speed.std",
        ),
        (
            set("/traffic/classes/0/speed", json!(-0.8)),
            "traffic.classes[0].speed",
        ),
        (
            set("/traffic/classes/0/speed", json!(0.0)),
            "traffic.classes[0].speed",
        ),
        (
            set(
                "/traffic/classes/1/speed",
                json!({ "distribution": "uniform", "min": 2.0, "max": 1.0 }),
            ),
            "traffic.classes[1].speed.min",
        ),
        (
            set(
                "/traffic/classes/1/speed",
                json!({ "distribution": "uniform", "min": -1.0, "max": 1.0 }),
            ),
            "traffic.classes[1].speed.min",
        ),
        (
            set(
                "/traffic/classes/1/speed",
                json!({ "distribution": "gamma", "min": 1.0, "max": 2.0 }),
            ),
            "traffic.classes[1].speed.distribution",
        ),
        // [min, max] far in the tail: rejection would never end.
        (
            set(
                "/traffic/classes/1/speed",
                json!({ "distribution": "normal", "mean": 0.7, "std": 0.01, "min": 0.9, "max": 1.0 }),
            ),
            "traffic.classes[1].speed",
        ),
        (set("/traffic/order", json!("cylic")), "traffic.order"),
        (set("/traffic/classes", json!([])), "traffic.classes"),
        (
            set("/traffic/classes/0/vehicle/mass", json!(-1.0)),
            "traffic.classes[0].vehicle.mass",
        ),
    ];
    for (scenario, path) in cases {
        assert_rejected(&scenario, path);
    }
    let mut unknown = good.clone();
    unknown["traffic"]["classes"][1]["vehicle"]["suspension"]["stifness"] = json!(1.0);
    assert_rejected(&unknown, "traffic.classes[1].vehicle.suspension.stifness");
    // traffic beside the top-level vehicle or speed
    let mut both = good.clone();
    both["speed"] = json!(0.8);
    assert_rejected(&both, "speed");
    let mut both = good.clone();
    both["vehicle"] = quarter_car(1.0, 0.2, 0.0);
    assert_rejected(&both, "vehicle");
    // studies of one vehicle refuse traffic, naming it
    let mut amplification = good.clone();
    amplification["study"] = json!({ "type": "amplification" });
    assert_rejected(&amplification, "traffic");
    let mut steady = good;
    steady["study"] = json!({ "type": "steady_state" });
    assert_rejected(&steady, "traffic");
}
