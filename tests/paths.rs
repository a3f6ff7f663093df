//! Field paths into lists (`--set traffic.classes[1].share=0.3`, sweep axes over list elements,
//! a zip over a car/truck mix) and measured profiles read by picked columns with a unit per
//! column: what they set, what they read, and the exit 2 of each bad input naming its path.

use super::cli::{TempDir, sets, text, washboard};
use super::traffic::{base, out_dir, two_classes, with_traffic};
use serde_json::{Value, json};
use std::path::Path;
use washboard::plan::identity;
use washboard::plan::ring::initial_ring;
use washboard::scenario::{ProfileSpec, from_value};
use washboard::vehicle::ContactLaw;

/// A two-class fleet in cyclic order (shares 0.9/0.1) over `vehicles` passes: cyclic order
/// realises the shares exactly, so the passes per class follow from the shares alone.
fn fleet(vehicles: usize) -> Value {
    let mut v = with_traffic(base(vehicles, 0.01), two_classes("cyclic", [0.9, 0.1]));
    v["name"] = json!("fleet");
    v
}

/// Asserts that `check` rejects `file` with `overrides`: exit 2, one line on stderr naming the
/// file and holding `needle`, nothing on stdout.
fn assert_check_rejects(dir: &Path, file: &Path, overrides: &[&str], needle: &str) {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let mut args = vec!["check".to_string(), file.display().to_string()];
    args.extend(sets(&overrides));
    let out = washboard(dir, &args);
    let stderr = text(&out.stderr);
    let what = format!("washboard {}: stderr {stderr:?}", args.join(" "));
    assert_eq!(out.status.code(), Some(2), "{what}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {what}");
    assert!(stderr.contains(&file.display().to_string()), "{what}");
    assert!(stderr.contains(needle), "names `{needle}`: {what}");
    assert!(out.stdout.is_empty(), "{what}");
}

#[test]
fn set_reaches_a_class_share_and_the_run_drives_that_mix() {
    let tmp = TempDir::new("paths-share");
    let file = tmp.scenario("fleet.json", &fleet(10));
    let out = tmp.path().join("result");
    let args = [
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--set",
        "traffic.classes[0].share=0.7",
        "--set",
        "traffic.classes[1].share=0.3",
    ];
    let run = washboard(tmp.path(), &args);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let classes = summary["traffic"]["classes"].as_array().unwrap();
    assert_eq!(classes[0]["share"], json!(0.7));
    assert_eq!(classes[1]["share"], json!(0.3));
    // Cyclic order gives pass n to the largest deficit n·share − passes: 0.7/0.3 over 10
    // passes is 7 and 3 exactly (the file's 0.9/0.1 would be 9 and 1).
    assert_eq!(classes[0]["passes"], json!(7));
    assert_eq!(classes[1]["passes"], json!(3));
    let truck_passes = crate::csv_table::text_column(&out.join("passes.csv"), "class")
        .iter()
        .filter(|c| *c == "truck")
        .count();
    assert_eq!(truck_passes, 3);
}

#[test]
fn set_reaches_a_class_speed_and_a_band_edge() {
    let mut v = fleet(2);
    for o in [
        "traffic.classes[0].speed=0.75",
        "traffic.classes[1].speed.max=0.9",
    ] {
        washboard::scenario::apply_override(&mut v, o).unwrap();
    }
    let s = from_value(v, "x").unwrap();
    let t = s.traffic.unwrap();
    assert_eq!(t.classes[0].speed.reference(), 0.75);
    assert_eq!(t.classes[1].speed.max(), 0.9);
    // An ISO 8608 band's lower end.
    let mut v = fleet(2);
    v["road"] = json!({ "profile": { "type": "iso8608", "class": "B", "seed": 3,
                                     "wavelengths": [0.5, 30.0] },
                        "length": 25.6, "spacing": 0.05 });
    washboard::scenario::apply_override(&mut v, "road.profile.wavelengths[0]=0.25").unwrap();
    let s = from_value(v, "x").unwrap();
    let ProfileSpec::Iso8608 { road, .. } = s.road.profile else {
        panic!("an iso8608 road")
    };
    assert_eq!(road.wavelengths, Some((0.25, 30.0)));
}

#[test]
fn a_bad_index_exits_2_naming_the_path() {
    let tmp = TempDir::new("paths-bad-index");
    let file = tmp.scenario("fleet.json", &fleet(2));
    assert_check_rejects(
        tmp.path(),
        &file,
        &["traffic.classes[9].share=0.3"],
        "traffic.classes[9]: index 9 out of range (2 classes)",
    );
    assert_check_rejects(
        tmp.path(),
        &file,
        &["traffic.classes[0].speed[0]=1"],
        "traffic.classes[0].speed: --set traffic.classes[0].speed[0]: not a list (a number)",
    );
    assert_check_rejects(
        tmp.path(),
        &file,
        &["traffic.classes[01].share=0.3"],
        "--set: bad field path `traffic.classes[01].share`",
    );
    assert_check_rejects(
        tmp.path(),
        &file,
        &["traffic.classes[1].share=0.3"],
        "traffic.classes: the shares sum to 1.2",
    );
    let mut car = fleet(2);
    let first = car["traffic"]["classes"][0]["vehicle"].clone();
    car.as_object_mut().unwrap().remove("traffic");
    car["vehicle"] = first;
    car["speed"] = json!(0.8);
    let file = tmp.scenario("car.json", &car);
    assert_check_rejects(
        tmp.path(),
        &file,
        &["speed[0]=1"],
        "speed: --set speed[0]: not a list (a number), cannot take an element of it",
    );
    assert_check_rejects(
        tmp.path(),
        &file,
        &["traffic.classes[0].share=1"],
        "traffic.classes[0]: index 0 out of range (traffic.classes is not given)",
    );
}

/// The README's glued gravel experiment: both classes of `gravel-road-random.json` glued by
/// `--set`, no hand-edited copy.
#[test]
fn the_glued_gravel_fleet_is_two_sets() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/gravel-road-random.json");
    let glue = [
        r#"traffic.classes[0].vehicle.contact="bilateral""#.to_string(),
        r#"traffic.classes[1].vehicle.contact="bilateral""#.to_string(),
    ];
    let s = washboard::runner::load(&file, &glue).unwrap();
    let t = s.traffic.as_ref().unwrap();
    assert!(
        t.classes
            .iter()
            .all(|c| c.vehicle.contact() == ContactLaw::Bilateral)
    );
    let plain = washboard::runner::load(&file, &[]).unwrap();
    assert!(
        plain
            .traffic
            .unwrap()
            .classes
            .iter()
            .all(|c| c.vehicle.contact() == ContactLaw::Unilateral)
    );
    let tmp = TempDir::new("paths-glued");
    let mut args = vec!["check".to_string(), file.display().to_string()];
    args.extend(sets(&glue));
    let out = washboard(tmp.path(), &args);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
}

/// FNV-1a 64 of `text`, from the published offset basis and prime.
fn fnv1a(text: &str) -> String {
    let mut h: u64 = 0xcbf29ce484222325;
    for b in text.bytes() {
        h = (h ^ u64::from(b)).wrapping_mul(0x100000001b3);
    }
    format!("{h:016x}")
}

#[test]
fn a_zip_sweep_over_the_truck_share() {
    let tmp = TempDir::new("paths-zip");
    let sweep = json!({
        "base": fleet(10),
        "axes": [
            { "path": "traffic.classes[0].share", "values": [0.9, 0.8, 0.7] },
            { "path": "traffic.classes[1].share", "values": [0.1, 0.2, 0.3] }
        ],
        "combine": "zip",
        "columns": ["traffic.classes[1].share", "traffic.classes[1].passes"]
    });
    let file = tmp.write("mix.json", sweep.to_string().as_bytes());
    let out = tmp.path().join("swept");
    let args = [
        "sweep",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--jobs",
        "1",
    ];
    let run = washboard(tmp.path(), &args);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    let table = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let rows: Vec<Vec<&str>> = table.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 4, "{table}");
    for (row, (car, truck, trucks)) in rows[1..].iter().zip([
        ("0.9", "0.1", "1"),
        ("0.8", "0.2", "2"),
        ("0.7", "0.3", "3"),
    ]) {
        // The id hashes the base's identity (the hash of its canonical JSON), then the
        // canonical JSON of the overrides, keys sorted, the paths as written.
        let base = fnv1a(&washboard::sweep::cases::canonical_json(&sweep["base"]));
        let id = fnv1a(&format!(
            r#"{base}{{"traffic.classes[0].share":{car},"traffic.classes[1].share":{truck}}}"#
        ));
        assert_eq!(row[0], id, "{table}");
        assert!(out.join("cases").join(&id).join("summary.json").is_file());
        // case, the two swept values, the two columns (cyclic order: 10·share trucks), status
        assert_eq!(&row[1..6], [car, truck, truck, trucks, "ok"], "{table}");
    }
    // An index out of range on an axis: exit 2 naming the axis and the path.
    let mut bad = sweep.clone();
    bad["axes"][1]["path"] = json!("traffic.classes[9].share");
    let file = tmp.write("bad.json", bad.to_string().as_bytes());
    let run = washboard(tmp.path(), &["sweep", file.to_str().unwrap()]);
    let stderr = text(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("axes[1].path")
            && stderr.contains("traffic.classes[9]: index 9 out of range (2 classes)"),
        "{stderr}"
    );
    // A value the scenario rejects is attributed to the axis value at the element's path.
    let mut bad = sweep.clone();
    bad["axes"] = json!([{ "path": "traffic.classes[1].speed.min", "values": [0.5, 0.9] }]);
    let file = tmp.write("bad2.json", bad.to_string().as_bytes());
    let run = washboard(tmp.path(), &["sweep", file.to_str().unwrap()]);
    let stderr = text(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("axes[0].values[1]") && stderr.contains("traffic.classes[1].speed.min"),
        "{stderr}"
    );
}

// ---------------------------------------------------------------------------------------------
// Measured profiles by column

/// A survey of 200 uneven points: `x` [m] and two wheel paths `left`, `right`, each written with
/// every digit (shortest round trip), so that its text gives back the values exactly.
fn survey() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let x: Vec<f64> = (0..200)
        .map(|k| 0.1 * k as f64 + 0.02 * (k as f64).sin())
        .collect();
    let left = x.iter().map(|x| 0.003 * (0.7 * x).cos()).collect();
    let right = x
        .iter()
        .map(|x| 0.002 * (1.3 * x + 0.5).sin() + 0.0005 * (4.1 * x).cos())
        .collect();
    (x, left, right)
}

fn file_scenario(profile: Value) -> Value {
    json!({
        "name": "survey",
        "vehicle": { "type": "quarter_car", "mass": 300.0,
                     "suspension": { "stiffness": 20000.0, "damping": 1500.0 },
                     "contact_length": 0.2 },
        "road": { "profile": profile, "length": 19.2, "spacing": 0.05 },
        "speed": 10.0,
        "deformation": { "law": "linear", "p": 1e-9 },
        "study": { "type": "multipass", "vehicles": 2, "harmonics": 4 }
    })
}

fn ring_of(profile: Value) -> Vec<f64> {
    let s = from_value(file_scenario(profile), "x").unwrap();
    initial_ring(&s).unwrap().samples().to_vec()
}

fn bits(samples: &[f64]) -> Vec<u64> {
    samples.iter().map(|v| v.to_bits()).collect()
}

#[test]
fn a_three_column_survey_read_one_wheel_path_at_a_time() {
    let dir = out_dir("survey");
    std::fs::create_dir_all(&dir).unwrap();
    let (x, left, right) = survey();
    let rows = |f: &dyn Fn(usize) -> String| -> String { (0..x.len()).map(f).collect() };
    let three = format!(
        "x,left,right\n{}",
        rows(&|i| format!("{},{},{}\n", x[i], left[i], right[i]))
    );
    std::fs::write(dir.join("survey.csv"), three).unwrap();
    std::fs::write(
        dir.join("right.csv"),
        rows(&|i| format!("{},{}\n", x[i], right[i])),
    )
    .unwrap();
    std::fs::write(
        dir.join("left.csv"),
        rows(&|i| format!("{} {}\n", x[i], left[i])),
    )
    .unwrap();
    let path = |f: &str| dir.join(f).display().to_string();
    let reference_right = bits(&ring_of(
        json!({ "type": "file", "path": path("right.csv") }),
    ));
    let reference_left = bits(&ring_of(
        json!({ "type": "file", "path": path("left.csv") }),
    ));
    assert_ne!(reference_left, reference_right);
    for columns in [
        json!({ "u": "right" }),
        json!({ "x": "x", "u": "right" }),
        json!({ "x": 0, "u": 2 }),
    ] {
        let ring =
            ring_of(json!({ "type": "file", "path": path("survey.csv"), "columns": columns }));
        assert_eq!(bits(&ring), reference_right, "{columns}");
    }
    let ring =
        ring_of(json!({ "type": "file", "path": path("survey.csv"), "columns": { "u": "left" } }));
    assert_eq!(bits(&ring), reference_left);
    // Picked columns on a two-column file read what the default reads.
    let ring = ring_of(
        json!({ "type": "file", "path": path("right.csv"), "columns": { "x": 0, "u": 1 } }),
    );
    assert_eq!(bits(&ring), reference_right);

    // The run identity names the columns when given, and stays as it was without them.
    let identity = |profile: Value| {
        let s = from_value(file_scenario(profile), "x").unwrap();
        let ring = initial_ring(&s).unwrap();
        identity::canonical(&s, Some(ring.samples()))["road"]["profile"].clone()
    };
    let plain = identity(json!({ "type": "file", "path": path("right.csv") }));
    let keys: Vec<&String> = plain.as_object().unwrap().keys().collect();
    assert_eq!(
        keys,
        ["amplitude", "samples_sha256", "type", "wavelength"],
        "{plain}"
    );
    let picked = identity(
        json!({ "type": "file", "path": path("survey.csv"), "columns": { "u": "right" } }),
    );
    assert_eq!(picked["columns"], json!({ "x": 0, "u": "right" }));
    assert_eq!(picked["samples_sha256"], plain["samples_sha256"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_unit_per_column_scales_that_column_only_and_exactly() {
    let dir = out_dir("units");
    std::fs::create_dir_all(&dir).unwrap();
    let (x, _, right) = survey();
    // u written in mm with 4 decimals; the metre file holds exactly what the mm text means
    // scaled by 1e-3 (the parsed mm value times 1e-3, written with every digit).
    let mm: Vec<String> = right.iter().map(|u| format!("{:.4}", u * 1e3)).collect();
    let metres: Vec<f64> = mm
        .iter()
        .map(|t| t.parse::<f64>().unwrap() * 1e-3)
        .collect();
    let u_mm: String = (0..x.len())
        .map(|i| format!("{};{}\n", x[i], mm[i]))
        .collect();
    let u_m: String = (0..x.len())
        .map(|i| format!("{};{}\n", x[i], metres[i]))
        .collect();
    std::fs::write(dir.join("u_mm.csv"), u_mm).unwrap();
    std::fs::write(dir.join("u_m.csv"), u_m).unwrap();
    let path = |f: &str| dir.join(f).display().to_string();
    let reference = bits(&ring_of(json!({ "type": "file", "path": path("u_m.csv") })));
    let scaled =
        ring_of(json!({ "type": "file", "path": path("u_mm.csv"), "unit": { "u": "mm" } }));
    assert_eq!(bits(&scaled), reference);
    let same = ring_of(
        json!({ "type": "file", "path": path("u_mm.csv"), "unit": { "x": "m", "u": "mm" } }),
    );
    assert_eq!(bits(&same), reference);
    // x in mm, u in m: the same exact scaling of x alone.
    let x_mm: Vec<String> = x.iter().map(|x| format!("{:.3}", x * 1e3)).collect();
    let x_m: Vec<f64> = x_mm
        .iter()
        .map(|t| t.parse::<f64>().unwrap() * 1e-3)
        .collect();
    let a: String = (0..x.len())
        .map(|i| format!("{} {}\n", x_mm[i], right[i]))
        .collect();
    let b: String = (0..x.len())
        .map(|i| format!("{} {}\n", x_m[i], right[i]))
        .collect();
    std::fs::write(dir.join("x_mm.csv"), a).unwrap();
    std::fs::write(dir.join("x_m.csv"), b).unwrap();
    let reference = bits(&ring_of(json!({ "type": "file", "path": path("x_m.csv") })));
    let scaled =
        ring_of(json!({ "type": "file", "path": path("x_mm.csv"), "unit": { "x": "mm" } }));
    assert_eq!(bits(&scaled), reference);
    // The run identity names a per-column unit (the samples' digest already differs).
    let s = from_value(
        file_scenario(json!({ "type": "file", "path": path("x_mm.csv"), "unit": { "x": "mm" } })),
        "x",
    )
    .unwrap();
    let ring = initial_ring(&s).unwrap();
    let canonical = identity::canonical(&s, Some(ring.samples()));
    assert_eq!(
        canonical["road"]["profile"]["unit"],
        json!({ "x": "mm", "u": "m" })
    );
    // The one-string form still means both columns.
    let s = from_value(
        file_scenario(json!({ "type": "file", "path": path("x_m.csv"), "unit": "mm" })),
        "x",
    )
    .unwrap();
    let ProfileSpec::File { unit, .. } = s.road.profile else {
        panic!("a file road")
    };
    assert_eq!(
        unit,
        washboard::road::ColumnUnits::both(washboard::road::LengthUnit::Millimetre)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_column_or_unit_the_file_does_not_have_exits_2_naming_the_field() {
    let tmp = TempDir::new("paths-columns");
    let (x, left, right) = survey();
    let rows: String = (0..x.len())
        .map(|i| format!("{},{},{}\n", x[i], left[i], right[i]))
        .collect();
    tmp.write("survey.csv", format!("x,left,right\n{rows}").as_bytes());
    tmp.write("bare.csv", rows.as_bytes());
    let scenario = |file: &str, extra: Value| {
        let mut profile = json!({ "type": "file", "path": file });
        for (k, v) in extra.as_object().unwrap() {
            profile[k] = v.clone();
        }
        file_scenario(profile)
    };
    let cases = [
        (
            scenario("survey.csv", json!({ "columns": { "u": "centre" } })),
            r#"road.profile.columns.u: no column named "centre" (header: x, left, right)"#,
        ),
        (
            scenario("survey.csv", json!({ "columns": { "x": 3 } })),
            "road.profile.columns.x: index 3 out of range: the file has 3 columns (0 … 2; header: x, left, right)",
        ),
        (
            scenario("bare.csv", json!({ "columns": { "u": "right" } })),
            r#"road.profile.columns.u: no column named "right": the file has no header line"#,
        ),
        (
            scenario("survey.csv", json!({ "columns": { "x": 1, "u": "left" } })),
            r#"road.profile.columns.u: "left" is column 1, the column of x too"#,
        ),
        (
            scenario("survey.csv", json!({ "columns": { "y": 1 } })),
            "road.profile.columns.y: unknown field",
        ),
        (
            scenario("survey.csv", json!({ "columns": { "u": -1 } })),
            "road.profile.columns.u: must be a 0-based column index or a header name, got -1",
        ),
        (
            scenario("survey.csv", json!({ "columns": { "u": "left right" } })),
            "road.profile.columns.u: \"left right\" cannot be a header name",
        ),
        (
            scenario("survey.csv", json!({ "columns": [0, 2] })),
            "road.profile.columns",
        ),
        (
            scenario(
                "survey.csv",
                json!({ "columns": { "u": 2 }, "unit": { "u": "cm" } }),
            ),
            r#"road.profile.unit.u: must be "m" or "mm", got "cm""#,
        ),
        (
            scenario("survey.csv", json!({ "unit": { "z": "m" } })),
            "road.profile.unit.z: unknown field",
        ),
        (
            scenario("survey.csv", json!({ "unit": 1 })),
            "road.profile.unit: must be \"m\" or \"mm\" (both columns)",
        ),
    ];
    for (i, (value, needle)) in cases.iter().enumerate() {
        let file = tmp.scenario(&format!("bad{i}.json"), value);
        assert_check_rejects(tmp.path(), &file, &[], needle);
    }
    // Three columns without a pick: an error of the CSV file (named with its line), and the hint.
    let file = tmp.scenario("three.json", &scenario("survey.csv", json!({})));
    let out = washboard(tmp.path(), &["check", file.to_str().unwrap()]);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("road.profile.path")
            && stderr.contains("survey.csv:2: expected 2 fields")
            && stderr.contains("found 3 (pick two of them with road.profile.columns)"),
        "{stderr}"
    );
    // The same through --set, into the columns' object.
    let file = tmp.scenario(
        "set.json",
        &scenario("survey.csv", json!({ "columns": { "u": "left" } })),
    );
    assert_check_rejects(
        tmp.path(),
        &file,
        &[r#"road.profile.columns.u="centre""#],
        r#"road.profile.columns.u: no column named "centre""#,
    );
    let ok = washboard(
        tmp.path(),
        &[
            "check",
            file.to_str().unwrap(),
            "--set",
            r#"road.profile.columns.u="right""#,
        ],
    );
    assert_eq!(ok.status.code(), Some(0), "{}", text(&ok.stderr));
    // A study that does not read the file refuses a --set of its columns.
    let mut amplification = scenario("survey.csv", json!({ "columns": { "u": "left" } }));
    amplification["study"] = json!({ "type": "amplification" });
    amplification["road"] = json!({ "profile": amplification["road"]["profile"].clone(),
                                     "ring_wavelengths": 1, "samples_per_wavelength": 64 });
    amplification["road"]["profile"]["wavelength"] = json!(4.0);
    let file = tmp.scenario("amp.json", &amplification);
    assert_check_rejects(
        tmp.path(),
        &file,
        &["road.profile.columns.u=2"],
        "road.profile.columns.u: --set has no effect on a `amplification` study",
    );
}
