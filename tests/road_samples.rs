//! A measured profile given inline (`road.profile` of type `samples`: lists `x`, `u`, as NumPy
//! arrays arrive from Python): the ring it gives against an independent reference (the same
//! points as a two-column file, points on the ring's nodes read back exactly), a run through the
//! CLI, and the exit 2 of each bad list naming its path.

use super::cli::{TempDir, text, washboard};
use serde_json::{Value, json};
use washboard::plan::ring::initial_ring;
use washboard::scenario::from_value;

/// A multipass scenario on a ring of 19.2 m (spacing 0.05 m) with `profile`.
fn scenario(profile: Value) -> Value {
    json!({
        "name": "inline",
        "vehicle": { "type": "quarter_car", "mass": 300.0,
                     "suspension": { "stiffness": 20000.0, "damping": 1500.0 },
                     "contact_length": 0.2 },
        "road": { "profile": profile, "length": 19.2, "spacing": 0.05 },
        "speed": 10.0,
        "deformation": { "law": "linear", "p": 1e-9 },
        "study": { "type": "multipass", "vehicles": 2, "harmonics": 4 }
    })
}

/// 200 unevenly spaced points over 0 … 19.9 m and a two-wave elevation [m].
fn points() -> (Vec<f64>, Vec<f64>) {
    let x: Vec<f64> = (0..200)
        .map(|k| 0.1 * k as f64 + 0.02 * (k as f64).sin())
        .collect();
    let u = x
        .iter()
        .map(|x| 0.002 * (1.3 * x + 0.5).sin() + 0.0005 * (4.1 * x).cos())
        .collect();
    (x, u)
}

fn ring_bits(tree: Value) -> Vec<u64> {
    let s = from_value(tree, "x").unwrap();
    initial_ring(&s)
        .unwrap()
        .samples()
        .iter()
        .map(|v| v.to_bits())
        .collect()
}

#[test]
fn inline_points_give_the_ring_of_the_same_points_in_a_file() {
    let tmp = TempDir::new("samples-file");
    let (x, u) = points();
    // Shortest round-trip text: the file holds the same values bit for bit.
    let rows: String = (0..x.len())
        .map(|i| format!("{},{}\n", x[i], u[i]))
        .collect();
    let file = tmp.write("profile.csv", rows.as_bytes());
    let from_file = ring_bits(scenario(json!({ "type": "file", "path": file })));
    let inline = ring_bits(scenario(json!({ "type": "samples", "x": x, "u": u })));
    assert_eq!(inline.len(), 384);
    assert_eq!(inline, from_file);

    // In millimetres: the values scaled by 10⁻³ as the file's column is.
    let mm: Vec<f64> = u.iter().map(|u| u * 1e3).collect();
    let rows: String = (0..x.len())
        .map(|i| format!("{},{}\n", x[i], mm[i]))
        .collect();
    let file = tmp.write("profile_mm.csv", rows.as_bytes());
    let from_file = ring_bits(scenario(
        json!({ "type": "file", "path": file, "unit": { "x": "m", "u": "mm" } }),
    ));
    let inline = ring_bits(scenario(
        json!({ "type": "samples", "x": x, "u": mm, "unit": { "u": "mm" } }),
    ));
    assert_eq!(inline, from_file);
}

#[test]
fn points_on_the_ring_nodes_are_the_ring() {
    // x_i = i·Δx, i = 0 … N − 1 (the ring's own nodes): interpolation at a node is that node's
    // value, and the last gap (Δx) closes onto the first point, so the ring is u itself.
    let (n, spacing) = (384, 19.2 / 384.0);
    let x: Vec<f64> = (0..n).map(|i| i as f64 * spacing).collect();
    let u: Vec<f64> = x
        .iter()
        .map(|x| 0.001 * (std::f64::consts::TAU * x / 4.8).cos())
        .collect();
    let ring = ring_bits(scenario(json!({ "type": "samples", "x": x, "u": u })));
    let expected: Vec<u64> = u.iter().map(|v| v.to_bits()).collect();
    assert_eq!(ring, expected);
}

#[test]
fn an_inline_profile_runs_as_the_same_file_profile() {
    let tmp = TempDir::new("samples-run");
    let (x, u) = points();
    let rows: String = (0..x.len())
        .map(|i| format!("{},{}\n", x[i], u[i]))
        .collect();
    tmp.write("profile.csv", rows.as_bytes());
    let file = tmp.scenario(
        "file.json",
        &scenario(json!({ "type": "file", "path": "profile.csv" })),
    );
    let inline = tmp.scenario(
        "inline.json",
        &scenario(json!({ "type": "samples", "x": x, "u": u })),
    );
    for (scenario, out) in [(&file, "out_file"), (&inline, "out_inline")] {
        let args = [
            "run".into(),
            scenario.display().to_string(),
            "--out".into(),
            out.into(),
        ];
        let done = washboard(tmp.path(), &args);
        assert_eq!(done.status.code(), Some(0), "{}", text(&done.stderr));
    }
    for table in ["cascade.csv", "passes.csv", "road_final.csv"] {
        let a = std::fs::read(tmp.path().join("out_file").join(table)).unwrap();
        let b = std::fs::read(tmp.path().join("out_inline").join(table)).unwrap();
        assert!(a == b, "{table} differs");
    }
}

#[test]
fn a_bad_inline_profile_exits_2_naming_the_field() {
    let tmp = TempDir::new("samples-bad");
    let (x, u) = points();
    let profile = |x: Value, u: Value, extra: Value| {
        let mut p = json!({ "type": "samples", "x": x, "u": u });
        for (k, v) in extra.as_object().unwrap() {
            p[k] = v.clone();
        }
        scenario(p)
    };
    let short = &u[..199];
    let mut backwards = x.clone();
    backwards[3] = backwards[2];
    let cases = [
        (
            profile(json!(x), json!(short), json!({})),
            "road.profile.u: has 199 values, road.profile.x has 200",
        ),
        (
            profile(json!(backwards), json!(u), json!({})),
            "road.profile.x[3]: x = ",
        ),
        (
            profile(json!([0.0, 1.0, 2.0]), json!([0.0, 0.0, 0.0]), json!({})),
            "road.profile.x: a profile needs at least 4 points, found 3",
        ),
        (
            profile(json!([0.0, "1", 2.0, 3.0]), json!(u[..4]), json!({})),
            "road.profile.x[1]",
        ),
        (
            profile(json!(x), json!(u), json!({ "unit": "cm" })),
            r#"road.profile.unit: must be "m" or "mm", got "cm""#,
        ),
        (
            // 0 … 3 m cannot fill a ring of 19.2 m.
            profile(
                json!([0.0, 1.0, 2.0, 3.0]),
                json!([0.0, 0.0, 0.0, 0.0]),
                json!({}),
            ),
            "road.profile.x: the ring (19.2 m) is longer than the profile's span",
        ),
        (
            profile(json!(x), json!(u), json!({ "path": "a.csv" })),
            "road.profile.path: unknown field",
        ),
    ];
    for (i, (tree, needle)) in cases.iter().enumerate() {
        let file = tmp.scenario(&format!("bad{i}.json"), tree);
        let done = washboard(tmp.path(), &["check".into(), file.display().to_string()]);
        let stderr = text(&done.stderr);
        assert_eq!(done.status.code(), Some(2), "case {i}: {stderr}");
        assert!(
            stderr.contains(needle),
            "case {i}: `{needle}` not in {stderr:?}"
        );
        assert_eq!(stderr.trim_end().lines().count(), 1, "case {i}: {stderr:?}");
    }
}
