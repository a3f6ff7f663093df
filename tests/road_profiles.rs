//! `road.profile` types `iso8608` and tolerant `file`, and `road.length`/`road.spacing` as the
//! other way to size the ring: parsing, the field each bad value is reported at, and the rings
//! the scenarios build.

use serde_json::{Value, json};
use std::path::PathBuf;
use washboard::plan::ring::initial_ring;
use washboard::road::{Iso8608Road, RoughnessClass};
use washboard::runner::{RunOptions, run};
use washboard::scenario::{ProfileSpec, from_value};

fn scenario(road: Value) -> Value {
    json!({
        "vehicle": { "type": "quarter_car", "mass": 300.0,
                     "suspension": { "stiffness": 20000.0, "damping": 1500.0 },
                     "contact_length": 0.2 },
        "road": road,
        "speed": 10.0,
        "deformation": { "law": "linear", "p": 1e-9 },
        "study": { "type": "multipass", "vehicles": 2, "harmonics": 4 }
    })
}

fn error_path(road: Value) -> String {
    from_value(scenario(road), "x").unwrap_err().path
}

fn tmp(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "washboard-road-profiles-{tag}-{}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn an_iso8608_road_sized_by_length_and_spacing() {
    let s = from_value(
        scenario(json!({
            "profile": { "type": "iso8608", "class": "C", "seed": 7 },
            "length": 51.2, "spacing": 0.1
        })),
        "x",
    )
    .unwrap();
    // base wavelength defaults to the ring length: one base wavelength of 512 samples
    assert_eq!(
        (s.road.ring_wavelengths, s.road.samples_per_wavelength),
        (1, 512)
    );
    assert_eq!(s.road.profile.wavelength(), 51.2);
    let ProfileSpec::Iso8608 { road, class, .. } = &s.road.profile else {
        panic!("{:?}", s.road.profile)
    };
    assert_eq!(*class, Some(RoughnessClass::C));
    assert_eq!(road.waviness, 2.0);
    let ring = initial_ring(&s).unwrap();
    // the ring is exactly the library's road for this seed on this ring
    let expected = Iso8608Road::class(RoughnessClass::C, 7)
        .samples(512, 51.2 / 512.0)
        .unwrap();
    assert_eq!(ring.samples(), &expected[..]);
    // a shorter base wavelength: 4 of them, 128 samples each
    let s = from_value(
        scenario(json!({
            "profile": { "type": "iso8608", "psd": 1e-5, "waviness": 2.5, "seed": 1,
                         "wavelength": 12.8, "wavelengths": [0.5, 20.0], "amplitudes": "rayleigh" },
            "length": 51.2, "spacing": 0.1
        })),
        "x",
    )
    .unwrap();
    assert_eq!(
        (s.road.ring_wavelengths, s.road.samples_per_wavelength),
        (4, 128)
    );
}

#[test]
fn one_pair_sizes_the_ring_never_both() {
    let profile = json!({ "type": "iso8608", "class": "A", "seed": 1 });
    assert_eq!(
        error_path(json!({ "profile": profile, "length": 10.0, "spacing": 0.1,
                           "ring_wavelengths": 1, "samples_per_wavelength": 100 })),
        "road.length"
    );
    assert_eq!(
        error_path(json!({ "profile": profile, "spacing": 0.1, "ring_wavelengths": 1 })),
        "road.spacing"
    );
    assert_eq!(
        error_path(json!({ "profile": profile, "length": 10.0 })),
        "road.spacing"
    );
    assert_eq!(
        error_path(json!({ "profile": profile })),
        "road.ring_wavelengths"
    );
    // 10 m / 0.3 m is not a whole number of samples
    assert_eq!(
        error_path(json!({ "profile": profile, "length": 10.0, "spacing": 0.3 })),
        "road.spacing"
    );
    // 10 m / 3 m is not a whole number of base wavelengths
    assert_eq!(
        error_path(
            json!({ "profile": { "type": "iso8608", "class": "A", "seed": 1, "wavelength": 3.0 },
                           "length": 10.0, "spacing": 0.1 })
        ),
        "road.profile.wavelength"
    );
    // the ring pair needs the wavelength it counts
    assert_eq!(
        error_path(
            json!({ "profile": profile, "ring_wavelengths": 1, "samples_per_wavelength": 64 })
        ),
        "road.profile.wavelength"
    );
    // a harmonic road on a ring sized by length: 8 of its wavelengths
    let s = from_value(
        scenario(
            json!({ "profile": { "type": "harmonic", "wavelength": 2.0, "amplitude": 0.01 },
                         "length": 16.0, "spacing": 0.0625 }),
        ),
        "x",
    )
    .unwrap();
    assert_eq!(
        (s.road.ring_wavelengths, s.road.samples_per_wavelength),
        (8, 32)
    );
}

#[test]
fn bad_iso8608_fields_are_named() {
    let road = |profile: Value| json!({ "profile": profile, "length": 25.6, "spacing": 0.1 });
    for (profile, path) in [
        (
            json!({ "type": "iso8608", "class": "I", "seed": 1 }),
            "road.profile.class",
        ),
        (
            json!({ "type": "iso8608", "class": "AB", "seed": 1 }),
            "road.profile.class",
        ),
        (
            json!({ "type": "iso8608", "psd": -1e-6, "seed": 1 }),
            "road.profile.psd",
        ),
        (
            json!({ "type": "iso8608", "class": "A", "psd": 1e-6, "seed": 1 }),
            "road.profile.psd",
        ),
        (
            json!({ "type": "iso8608", "seed": 1 }),
            "road.profile.class",
        ),
        (
            json!({ "type": "iso8608", "class": "A", "seed": 1, "wavelengths": [2.0, 1.0] }),
            "road.profile.wavelengths[1]",
        ),
        (
            json!({ "type": "iso8608", "class": "A", "seed": 1, "wavelengths": [-2.0, 1.0] }),
            "road.profile.wavelengths[0]",
        ),
        (
            json!({ "type": "iso8608", "class": "A", "seed": 1, "wavelengths": [0.5, "x"] }),
            "road.profile.wavelengths[1]",
        ),
        // the default base wavelength (25.6 m) lies outside the band
        (
            json!({ "type": "iso8608", "class": "A", "seed": 1, "wavelengths": [0.5, 10.0] }),
            "road.profile.wavelength",
        ),
        (
            json!({ "type": "iso8608", "class": "A", "seed": 1, "amplitudes": "gaussian" }),
            "road.profile.amplitudes",
        ),
        (
            json!({ "type": "iso8608", "class": "A", "seed": 1, "colour": 1 }),
            "road.profile.colour",
        ),
        (
            json!({ "type": "file", "path": "x.csv", "unit": "cm" }),
            "road.profile.unit",
        ),
    ] {
        assert_eq!(error_path(road(profile.clone())), path, "{profile}");
    }
    // a missing field is reported at its own path (as everywhere in scenarios)
    let e = from_value(
        scenario(road(json!({ "type": "iso8608", "class": "A" }))),
        "x",
    )
    .unwrap_err();
    assert_eq!(e.path, "road.profile.seed");
    assert!(e.message.contains("seed"), "{e}");
}

#[test]
fn a_measured_profile_in_mm_with_header_and_semicolons_gives_the_same_ring() {
    let dir = tmp("mm");
    // an uneven-spaced road, written once in m with all digits and once in mm, 6 decimals
    let points: Vec<(f64, f64)> = (0..300)
        .map(|k| {
            let x = 0.1 * k as f64 + 0.02 * (k as f64).sin();
            (x, 0.003 * (0.7 * x).cos() + 0.001 * (2.9 * x).sin())
        })
        .collect();
    let metres: String = points.iter().map(|(x, u)| format!("{x},{u}\n")).collect();
    let mm: String = std::iter::once("x_mm;u_mm\n".to_string())
        .chain(
            points
                .iter()
                .map(|(x, u)| format!("{:.6};{:.6}\n", x * 1e3, u * 1e3)),
        )
        .collect();
    std::fs::write(dir.join("m.csv"), metres).unwrap();
    std::fs::write(dir.join("mm.csv"), mm).unwrap();
    let ring = |file: &str, unit: &str| {
        let s = from_value(
            scenario(json!({
                "profile": { "type": "file", "path": dir.join(file), "unit": unit },
                "length": 25.6, "spacing": 0.05
            })),
            "x",
        )
        .unwrap();
        initial_ring(&s).unwrap()
    };
    let (a, b) = (ring("m.csv", "m"), ring("mm.csv", "mm"));
    assert_eq!(a.len(), 512);
    // 6 decimals in mm: ±5e-10 m in x and u; max slope 0.003·0.7 + 0.001·2.9 = 0.005
    let bound = 5e-10 * (1.0 + 0.005) + 1e-15;
    for (p, q) in a.samples().iter().zip(b.samples()) {
        assert!((p - q).abs() <= bound, "{p} vs {q}");
    }
    // a bad line is reported with the file, the line and the scenario field
    std::fs::write(dir.join("bad.csv"), "x;u\n0;0\n1;0\n2;nan\n3;0\n").unwrap();
    let s = from_value(
        scenario(
            json!({ "profile": { "type": "file", "path": dir.join("bad.csv") },
                         "length": 3.0, "spacing": 0.25 }),
        ),
        "x",
    )
    .unwrap();
    let e = initial_ring(&s).unwrap_err();
    assert_eq!(e.exit_code(), 2);
    let text = e.to_string();
    assert!(
        text.contains("road.profile.path") && text.contains("bad.csv:4:"),
        "{text}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_multipass_run_on_an_iso8608_road() {
    // the wiring end to end: a short rigid-ish run on a class B road tracks the 4 longest waves
    let dir = tmp("run");
    let s = from_value(
        scenario(json!({
            "profile": { "type": "iso8608", "class": "B", "seed": 3, "wavelengths": [0.5, 30.0] },
            "length": 25.6, "spacing": 0.05
        })),
        "iso-run",
    )
    .unwrap();
    let report = run(
        &s,
        &RunOptions {
            out: Some(dir.clone()),
            ..Default::default()
        },
    )
    .unwrap();
    let cascade = crate::csv_table::columns(&dir.join("cascade.csv"));
    assert_eq!(cascade["A1"].len(), 3, "K + 1 rows");
    // row 0 is normalised by the initial base amplitude: 1 for harmonic 1
    assert_eq!(cascade["A1"][0], 1.0);
    assert_eq!(
        report.summary["harmonics"]["initial"]["amplitudes"][0],
        json!(1.0)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn both_ring_pairs_exit_2_naming_the_field() {
    let dir = tmp("cli");
    let file = dir.join("both.json");
    let value = scenario(json!({
        "profile": { "type": "iso8608", "class": "A", "seed": 1 },
        "length": 10.0, "spacing": 0.1, "ring_wavelengths": 1, "samples_per_wavelength": 100
    }));
    std::fs::write(&file, serde_json::to_string(&value).unwrap()).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_washboard"))
        .arg("check")
        .arg(&file)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("road.length: give either road.length"),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_psd_whose_every_mode_underflows_names_the_psd() {
    // On a 10 m ring G_d(n0)·(n/n0)^(−2)·2/L ≤ 5e-324·2/10 rounds to 0 for every mode m ≥ 1:
    // the road would be flat, and the error once said "wavelengths = NaN".
    let s = from_value(
        scenario(
            json!({ "profile": { "type": "iso8608", "psd": 5e-324, "seed": 1 },
                         "length": 10.0, "spacing": 0.05 }),
        ),
        "x",
    )
    .unwrap();
    let e = initial_ring(&s).unwrap_err();
    assert_eq!(e.exit_code(), 2);
    match &e {
        washboard::Error::Invalid(source) => assert_eq!(source.path, "road.profile.psd", "{e}"),
        other => panic!("{other}"),
    }
    assert!(!e.to_string().contains("NaN"), "{e}");
}
