//! Every headline number of a multipass summary's `results` block is a sweep column, and the
//! column equals the case's summary field.

use crate::sweep::{fig7_sweep, fresh, ok, run, scenario, table, write_sweep};
use serde_json::{Value, json};

/// The paths of every leaf of a JSON object (`a.b.c`), in key order.
fn leaf_paths(value: &Value, prefix: &str, out: &mut Vec<String>) {
    match value {
        Value::Object(map) => {
            for (k, v) in map {
                leaf_paths(v, &format!("{prefix}.{k}"), out);
            }
        }
        _ => out.push(prefix.to_string()),
    }
}

#[test]
fn every_headline_result_is_a_sweep_column_equal_to_the_case_summary() {
    // A stop threshold too, so that its first crossing (`iri_first_reached.stop`) is a column.
    let dir = fresh("headline-columns");
    let mut sweep = fig7_sweep();
    sweep["axes"][0] = json!({ "path": "speed", "values": [0.8, 1.5] });
    sweep["axes"][1] = json!({ "path": "study.stop.iri", "values": [1e3] });
    // The columns: every leaf of a case's `results` block, found from one run of the base.
    let probe = dir.join("probe");
    ok(&run(&[
        "run",
        &scenario("fig7-bilinear.json"),
        "--set",
        "study.vehicles=3",
        "--set",
        "road.ring_wavelengths=2",
        "--set",
        "study.stop.iri=1000",
        "--out",
        probe.to_str().unwrap(),
    ]));
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(probe.join("summary.json")).unwrap())
            .unwrap();
    let mut columns = Vec::new();
    leaf_paths(&summary["results"], "results", &mut columns);
    assert!(
        columns.len() >= 20
            && columns
                .iter()
                .any(|c| c == "results.iri_first_reached.stop"),
        "{columns:?}"
    );
    sweep["columns"] = json!(columns);
    let file = write_sweep(&dir, &sweep);
    let out = dir.join("out");
    ok(&run(&[
        "sweep",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]));
    let rows = table(&out);
    let first_column = rows[0].iter().position(|h| *h == columns[0]).unwrap();
    for row in &rows[1..] {
        let case: Value = serde_json::from_str(
            &std::fs::read_to_string(out.join("cases").join(&row[0]).join("summary.json")).unwrap(),
        )
        .unwrap();
        for (i, path) in columns.iter().enumerate() {
            let mut field = &case;
            for key in path.split('.') {
                field = &field[key];
            }
            let cell = &row[first_column + i];
            match field {
                Value::Null => assert_eq!(cell, "", "{path}"),
                Value::Bool(b) => assert_eq!(cell, &b.to_string(), "{path}"),
                Value::Number(n) => assert_eq!(
                    cell.parse::<f64>().unwrap(),
                    n.as_f64().unwrap(),
                    "{path} of case {}",
                    row[0]
                ),
                other => panic!("{path}: a headline field is a number, a bool or null: {other}"),
            }
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
