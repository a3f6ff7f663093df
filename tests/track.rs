//! `study.track` and the cascade's physical coordinates.
//!
//! References, independent of the code under test: the most unstable ring mode of the shipped
//! random road from the documented growth law (docs/numerics.md: per pass a mode of wavenumber
//! k is multiplied by `1 + p G(v, k) T(k)`, `G = mΩ²(c + iΩd)/(c − mΩ² + iΩd)` at Ω = v k for a
//! lumped quarter car, `T = sinc²(k a/2)` for a patch a; a fleet's growth is
//! `exp(Σ_c s_c ln|g_c|)` at each class's reference speed), written here from the formula; the
//! absolute amplitudes against the normalised ones times the reference amplitude, which is
//! itself checked against a direct DFT of the initial road (roads.csv) and against the
//! amplitude of a harmonic road; the snap of a listed wavelength is the nearest harmonic
//! `round(L/λ)`.

use super::cli::{TempDir, washboard};
use super::cli_bad_input::assert_rejected;
use num_complex::Complex64;
use serde_json::{Value, json};
use std::collections::HashMap;
use std::f64::consts::TAU;
use std::path::{Path, PathBuf};
use washboard::runner::{RunOptions, run};
use washboard::scenario::from_value;

fn out_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("washboard-track-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// The shipped `gravel-road-random` with `vehicles` passes, a snapshot of the initial road
/// (roads.csv `u_0`) and `study` fields merged in.
fn gravel(vehicles: usize, study: Value) -> Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/gravel-road-random.json");
    let mut tree: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    tree["study"]["vehicles"] = json!(vehicles);
    tree["study"]["snapshot_every"] = json!(vehicles);
    tree["study"].as_object_mut().unwrap().remove("stop");
    for (k, v) in study.as_object().unwrap() {
        tree["study"][k] = v.clone();
    }
    tree
}

fn run_into(tree: &Value, tag: &str) -> (Value, PathBuf) {
    let dir = out_dir(tag);
    let s = from_value(tree.clone(), tag).expect("valid scenario");
    let report = run(
        &s,
        &RunOptions {
            out: Some(dir.clone()),
            ..Default::default()
        },
    )
    .expect("run");
    (report.summary, dir)
}

/// A CSV file's columns by header name.
fn columns(path: &Path) -> HashMap<String, Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut out: HashMap<String, Vec<f64>> = HashMap::new();
    for line in lines {
        for (h, v) in header.iter().zip(line.split(',')) {
            out.entry(h.clone())
                .or_default()
                .push(v.parse().unwrap_or(f64::NAN));
        }
    }
    out
}

fn sinc(x: f64) -> f64 {
    if x == 0.0 { 1.0 } else { x.sin() / x }
}

/// The fleet's per-pass growth of the ring mode of wavenumber k [rad/m] from the documented
/// law: every class (share, mass, stiffness, damping, patch, reference speed) a lumped quarter
/// car, `g_c = |1 + p G_c T_c|`, fleet `exp(Σ s_c ln g_c)`.
fn fleet_growth(tree: &Value, k: f64) -> f64 {
    let p = tree["deformation"]["p"].as_f64().unwrap();
    let mut log = 0.0;
    for c in tree["traffic"]["classes"].as_array().unwrap() {
        let v = &c["vehicle"];
        let (m, a) = (
            v["mass"].as_f64().unwrap(),
            v["contact_length"].as_f64().unwrap(),
        );
        let stiffness = v["suspension"]["stiffness"].as_f64().unwrap();
        let damping = v["suspension"]["damping"].as_f64().unwrap();
        // the reference speed: the fixed speed or the normal's mean (inside [min, max] here)
        let speed = c["speed"]
            .as_f64()
            .unwrap_or_else(|| c["speed"]["mean"].as_f64().unwrap());
        let omega = speed * k;
        let spring = Complex64::new(stiffness, omega * damping);
        let gain = m * omega * omega * spring / (spring - m * omega * omega);
        let t = sinc(0.5 * k * a).powi(2);
        log += c["share"].as_f64().unwrap() * (1.0 + p * gain * t).norm().ln();
    }
    log.exp()
}

#[test]
fn the_random_road_tracks_the_most_unstable_mode_of_the_growth_law() {
    let tree = gravel(3, json!({}));
    let length = tree["road"]["length"].as_f64().unwrap();
    let samples = (length / tree["road"]["spacing"].as_f64().unwrap()).round() as usize;
    // the growth law's fastest ring mode m over 1..=N/2 (the first of equal ones)
    let (mut best, mut best_growth) = (0, f64::NEG_INFINITY);
    for m in 1..=samples / 2 {
        let g = fleet_growth(&tree, TAU * m as f64 / length);
        if g > best_growth {
            (best, best_growth) = (m, g);
        }
    }
    assert!(best > 2, "the law's peak lies inside the ring: mode {best}");
    let (summary, dir) = run_into(&tree, "unstable");
    let h = &summary["harmonics"];
    assert_eq!(h["track"], "unstable", "the default on a random road");
    assert_eq!(h["most_unstable_harmonic"], json!(best));
    let shown: Vec<(u64, f64)> = h["shown"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            (
                e["harmonic"].as_u64().unwrap(),
                e["wavelength_m"].as_f64().unwrap(),
            )
        })
        .collect();
    for m in [best - 1, best, best + 1] {
        let (_, w) = shown
            .iter()
            .find(|(j, _)| *j == m as u64)
            .unwrap_or_else(|| panic!("mode {m} (and its neighbours) tracked: {shown:?}"));
        assert!(
            (w - length / m as f64).abs() <= 1e-12 * w,
            "λ of mode {m}: {w}"
        );
    }
    // the campaign tracks 1..=span: the neighbour above is the span here
    assert_eq!(h["count"], json!(best + 1));
    let csv = columns(&dir.join("cascade.csv"));
    assert_eq!(csv[&format!("A{best}")].len(), 4, "K + 1 rows");
    let label = format!("{:.3}", length / best as f64);
    assert!(
        csv.contains_key(&format!("A{best}_mm_at_{label}m")),
        "the mm column names the wavelength: {:?}",
        csv.keys()
            .filter(|k| k.contains("_mm_"))
            .collect::<Vec<_>>()
    );
    let svg = std::fs::read_to_string(dir.join("cascade.svg")).unwrap();
    assert!(
        svg.contains(&format!("{best}: {label} m")),
        "legend names λ"
    );
}

#[test]
fn absolute_amplitudes_are_the_normalised_ones_times_the_reference_amplitude() {
    let (summary, dir) = run_into(&gravel(2, json!({})), "absolute");
    let reference = summary["harmonics"]["reference_amplitude_m"]
        .as_f64()
        .unwrap();
    // the reference: harmonic 1 of the initial road by a direct DFT of roads.csv's u_0
    let roads = columns(&dir.join("roads.csv"));
    let (x, u) = (&roads["x"], &roads["u_0"]);
    let length = summary["harmonics"]["base_wavelength_m"].as_f64().unwrap();
    let n = u.len() as f64;
    let z: Complex64 = x
        .iter()
        .zip(u)
        .map(|(x, u)| u * Complex64::from_polar(1.0, -TAU * x / length))
        .sum();
    let dft = 2.0 * z.norm() / n;
    assert!(
        (reference - dft).abs() <= 1e-9 * dft,
        "{reference} vs {dft}"
    );
    let csv = columns(&dir.join("cascade.csv"));
    let count = summary["harmonics"]["count"].as_u64().unwrap() as usize;
    for j in 1..=count {
        let key = csv
            .keys()
            .find(|k| k.starts_with(&format!("A{j}_mm_at_")))
            .unwrap_or_else(|| panic!("A{j} in mm"))
            .clone();
        for (a, mm) in csv[&format!("A{j}")].iter().zip(&csv[&key]) {
            let want = a * reference * 1000.0;
            assert!(
                (mm - want).abs() <= 1e-12 * want.abs(),
                "{key}: {mm} vs {want}"
            );
        }
    }
    assert_eq!(
        csv["A1"][0], 1.0,
        "normalised by the initial base amplitude"
    );
}

/// A harmonic road of amplitude 3 mm: the reference amplitude is 3 mm, so A_j in mm is 3·A_j,
/// and the default track is today's harmonics 1..=H.
#[test]
fn a_harmonic_road_keeps_its_harmonics_and_its_amplitude_in_mm() {
    let tree = json!({
        "vehicle": { "type": "quarter_car", "mass": 1.0, "contact_length": 0.5,
                     "suspension": { "stiffness": 1.0, "damping": 0.2 } },
        "road": { "profile": { "type": "harmonic", "wavelength": 8.0, "amplitude": 0.003 },
                  "ring_wavelengths": 2, "samples_per_wavelength": 64 },
        "speed": 0.8,
        "deformation": { "law": "linear", "p": 0.01 },
        "study": { "type": "multipass", "vehicles": 2, "harmonics": 3 }
    });
    let (summary, dir) = run_into(&tree, "harmonic");
    let h = &summary["harmonics"];
    assert_eq!(h["track"], "harmonics");
    assert_eq!(h["count"], 3);
    let reference = h["reference_amplitude_m"].as_f64().unwrap();
    assert!((reference - 0.003).abs() <= 1e-15, "{reference}");
    let csv = columns(&dir.join("cascade.csv"));
    for (j, w) in [(1, "8"), (2, "4"), (3, "2.667")] {
        let mm = &csv[&format!("A{j}_mm_at_{w}m")];
        let a = &csv[&format!("A{j}")];
        let want = a[2] * 3.0;
        assert!((mm[2] - want).abs() <= 1e-12 * want.abs().max(1e-300));
    }
}

#[test]
fn listed_wavelengths_snap_to_the_nearest_harmonic() {
    // 100/5.3 = 18.87 → 19; 100/33 = 3.03 → 3; 5.25 and 5.3 both snap to 19 (listed once)
    let (summary, _) = run_into(&gravel(1, json!({ "track": [5.3, 33.0, 5.25] })), "list");
    let h = &summary["harmonics"];
    assert_eq!(h["track"], "wavelengths");
    let shown: Vec<u64> = h["shown"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["harmonic"].as_u64().unwrap())
        .collect();
    assert_eq!(shown, vec![3, 19]);
    assert_eq!(h["count"], 19);
    let snapped = h["snapped"].as_array().unwrap();
    assert_eq!(snapped.len(), 3);
    for (s, (asked, j)) in snapped.iter().zip([(5.3, 19), (33.0, 3), (5.25, 19)]) {
        assert_eq!(s["requested_m"], json!(asked));
        assert_eq!(s["harmonic"], json!(j));
        assert_eq!(s["wavelength_m"], json!(100.0 / j as f64));
    }
}

#[test]
fn bad_track_values_are_rejected_naming_the_field() {
    let tmp = TempDir::new("track-bad");
    let file = tmp.scenario("g.json", &gravel(1, json!({})));
    for (set, needle) in [
        ("study.track=\"modes\"", "study.track"),
        ("study.track=[]", "study.track"),
        ("study.track=3", "study.track"),
        ("study.track=[6.0,0]", "study.track[1]"),
        ("study.track=[-5]", "study.track[0]"),
        // the ring is 100 m; two samples are 0.1 m
        ("study.track=[150]", "study.track[0]"),
        ("study.track=[5,0.09]", "study.track[1]"),
    ] {
        assert_rejected(&file, &[set], needle);
    }
    // the field is a multipass field: another study refuses it
    let out = washboard(
        tmp.path(),
        &[
            "check",
            file.to_str().unwrap(),
            "--set",
            "study={\"type\": \"stability\", \"speed\": {\"from\": 1, \"to\": 2, \"n\": 2}, \"track\": \"unstable\"}",
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("track"));
}
