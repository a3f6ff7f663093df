//! Mixed traffic (`traffic`, issue 10 item 4); its files and bad input in `traffic_files.rs`.
//!
//! References, independent of the code under test: a one-class fleet is the one-vehicle run
//! (bit for bit); thread counts and re-runs change nothing; the cyclic order's counts over a
//! full cycle are the shares times the cycle (exact integers); random order's class counts are
//! binomial (4σ band); the truncated normal's moments by Simpson quadrature of its density; the
//! linear cascade of a fleet is the product of each pass's factor `1 + p G f²` computed here
//! from the frequency response.

use num_complex::Complex64;
use serde_json::{Value, json};
use std::f64::consts::TAU;
use std::path::{Path, PathBuf};
use washboard::harmonic::linear::{LinearVehicle, contact_patch_factor};
use washboard::plan::traffic::{Draw, sequence};
use washboard::runner::{RunOptions, run};
use washboard::scenario::from_value;
use washboard::scenario::traffic::TrafficSpec;
use washboard::vehicle::{QuarterCar, Suspension};

const WAVELENGTH: f64 = TAU;

/// A fresh folder per call (tests run in parallel).
pub(crate) fn out_dir(tag: &str) -> PathBuf {
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir =
        std::env::temp_dir().join(format!("washboard-tr-{}-{call}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

pub(crate) fn run_into(scenario: &Value, dir: &Path, resume: bool) -> Value {
    let s = from_value(scenario.clone(), "traffic").expect("valid scenario");
    run(
        &s,
        &RunOptions {
            out: Some(dir.to_path_buf()),
            resume,
            ..Default::default()
        },
    )
    .expect("run")
    .summary
}

pub(crate) fn quarter_car(mass: f64, damping: f64, bilinear: f64) -> Value {
    json!({ "type": "quarter_car", "mass": mass,
            "suspension": { "stiffness": 1.0, "damping": damping, "bilinear": bilinear },
            "contact_length": 0.5 })
}

/// A multipass scenario on a harmonic ring without vehicle and speed.
pub(crate) fn base(vehicles: usize, p: f64) -> Value {
    json!({
        "name": "t",
        "road": { "profile": { "type": "harmonic", "wavelength": WAVELENGTH, "amplitude": 1.0 },
                  "ring_wavelengths": 4, "samples_per_wavelength": 128 },
        "deformation": { "law": "linear", "p": p },
        "study": { "type": "multipass", "vehicles": vehicles, "harmonics": 4 }
    })
}

pub(crate) fn with_traffic(mut v: Value, traffic: Value) -> Value {
    v["traffic"] = traffic;
    v
}

fn traffic_spec(traffic: Value) -> TrafficSpec {
    from_value(with_traffic(base(1, 0.01), traffic), "t")
        .expect("valid traffic")
        .traffic
        .expect("has traffic")
}

pub(crate) fn two_classes(order: &str, shares: [f64; 2]) -> Value {
    json!({ "seed": 11, "order": order, "classes": [
        { "name": "car", "share": shares[0], "vehicle": quarter_car(1.0, 0.2, 0.5), "speed": 0.8 },
        { "name": "truck", "share": shares[1], "vehicle": quarter_car(2.5, 0.4, 0.0),
          "speed": { "distribution": "normal", "mean": 0.7, "std": 0.05, "min": 0.6, "max": 0.8 } } ] })
}

/// The files of a folder, by name (the lock and temporaries never remain).
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().into_string().unwrap(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    out.sort();
    out
}

/// `passes.csv` without the columns that name the vehicle (speed, class).
fn without_vehicle_columns(text: &[u8]) -> Vec<String> {
    String::from_utf8(text.to_vec())
        .unwrap()
        .lines()
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            let mut kept = vec![cells[0]];
            kept.extend(&cells[3..]);
            kept.join(",")
        })
        .collect()
}

#[test]
fn a_one_class_fleet_equals_the_single_vehicle_run_bit_for_bit() {
    // The bilinear car of Fig. 7 (exact driver, warm starts matter), 12 vehicles with snapshots.
    let mut single = base(12, 0.01);
    single["vehicle"] = quarter_car(1.0, 0.2, 0.5);
    single["speed"] = json!(0.8);
    single["study"]["snapshot_every"] = json!(4);
    let mut fleet = single.clone();
    let vehicle = fleet.as_object_mut().unwrap().remove("vehicle").unwrap();
    fleet.as_object_mut().unwrap().remove("speed");
    fleet["traffic"] = json!({ "seed": 5, "classes": [
        { "name": "car", "share": 1.0, "vehicle": vehicle, "speed": 0.8 } ] });
    let (d1, d2) = (out_dir("single"), out_dir("fleet"));
    let s1 = run_into(&single, &d1, false);
    let s2 = run_into(&fleet, &d2, false);
    let (f1, f2) = (files(&d1), files(&d2));
    let names = |f: &[(String, Vec<u8>)]| f.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
    assert_eq!(names(&f1), names(&f2), "the same files");
    for ((name, a), (_, b)) in f1.iter().zip(&f2) {
        match name.as_str() {
            // The run identity differs (traffic is part of it); the state does not.
            "checkpoint.json" => {
                let (a, b): (Value, Value) = (
                    serde_json::from_slice(a).unwrap(),
                    serde_json::from_slice(b).unwrap(),
                );
                for key in ["format", "passes", "road", "warm"] {
                    assert_eq!(a[key], b[key], "checkpoint.json {key}");
                }
            }
            "passes.csv" => assert_eq!(
                without_vehicle_columns(a),
                without_vehicle_columns(b),
                "passes.csv beside speed and class"
            ),
            // Line 0 names the run identity (different); every row is the same.
            "checkpoint_rows.jsonl" => {
                let rows = |t: &[u8]| -> Vec<Value> {
                    let text = String::from_utf8(t.to_vec()).unwrap();
                    let mut rows: Vec<Value> = text
                        .lines()
                        .map(|l| serde_json::from_str(l).unwrap())
                        .collect();
                    assert!(rows[0]["identity"].is_string(), "line 0 holds the identity");
                    rows[0].as_object_mut().unwrap().remove("identity");
                    rows
                };
                assert_eq!(rows(a), rows(b), "checkpoint_rows.jsonl");
            }
            // The summary's page shows the scenario, which differs (traffic in place of vehicle).
            "summary.json" | "report.html" => {}
            _ => assert!(a == b, "{name} differs"),
        }
    }
    // The summary: every field of the single run, bit for bit, beside the traffic's own.
    for (key, value) in s1.as_object().unwrap() {
        match key.as_str() {
            "elapsed_s" => {}
            _ => assert_eq!(value, &s2[key], "summary {key}"),
        }
    }
    assert_eq!(s2["traffic"]["classes"][0]["passes"], json!(12));
    let _ = std::fs::remove_dir_all(&d1);
    let _ = std::fs::remove_dir_all(&d2);
}

#[test]
fn the_run_is_the_same_on_one_and_two_threads_and_on_a_rerun() {
    let scenario = with_traffic(base(8, 0.01), two_classes("random", [0.6, 0.4]));
    let mut results = Vec::new();
    for threads in [1, 2, 1] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let dir = out_dir(&format!("threads{threads}"));
        let summary = pool.install(|| run_into(&scenario, &dir, false));
        let road = std::fs::read(dir.join("road_final.csv")).unwrap();
        let passes = std::fs::read(dir.join("passes.csv")).unwrap();
        let cascade = std::fs::read(dir.join("cascade.csv")).unwrap();
        let classes = crate::csv_table::text_column(&dir.join("passes.csv"), "class");
        results.push((summary["results"].clone(), cascade, road, passes, classes));
        let _ = std::fs::remove_dir_all(&dir);
    }
    assert!(results[0] == results[1], "1 and 2 threads differ");
    assert!(results[0] == results[2], "a re-run differs");
    // Both classes drove (seed 11): the check is not vacuous.
    let classes: Vec<&str> = results[0].4.iter().map(String::as_str).collect();
    assert!(
        classes.contains(&"car") && classes.contains(&"truck"),
        "{classes:?}"
    );
    // The sequence in rayon pools of 1 and 2 threads, and its prefix independent of the length.
    let spec = traffic_spec(two_classes("random", [0.6, 0.4]));
    let in_pool = |threads: usize| -> Vec<Draw> {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| sequence(&spec, 500).unwrap())
    };
    let one = in_pool(1);
    assert!(one == in_pool(2));
    assert!(sequence(&spec, 200).unwrap()[..] == one[..200]);
}

#[test]
fn resume_regenerates_the_sequence_and_continues_bit_for_bit() {
    let scenario = |vehicles: usize| {
        let mut v = with_traffic(base(vehicles, 0.01), two_classes("random", [0.5, 0.5]));
        v["name"] = json!("resume");
        v
    };
    let (full, part) = (out_dir("resume-full"), out_dir("resume-part"));
    let s_full = run_into(&scenario(14), &full, false);
    run_into(&scenario(6), &part, false);
    let s_resumed = run_into(&scenario(14), &part, true);
    for key in ["harmonics", "first_pass", "results", "traffic"] {
        assert_eq!(s_full[key], s_resumed[key], "{key} after --resume");
    }
    for f in ["road_final.csv", "passes.csv", "cascade.csv", "road.crg"] {
        assert!(
            std::fs::read(full.join(f)).unwrap() == std::fs::read(part.join(f)).unwrap(),
            "{f} after --resume"
        );
    }
    // The checkpoint holds one warm start per class.
    let state: Value =
        serde_json::from_slice(&std::fs::read(part.join("checkpoint.json")).unwrap()).unwrap();
    assert_eq!(state["warm"].as_array().unwrap().len(), 2);
    let _ = std::fs::remove_dir_all(&full);
    let _ = std::fs::remove_dir_all(&part);
}

fn shares_traffic(order: &str, seed: u64, shares: &[f64]) -> TrafficSpec {
    let classes: Vec<Value> = shares
        .iter()
        .enumerate()
        .map(|(i, s)| {
            json!({ "name": format!("c{i}"), "share": s,
                              "vehicle": quarter_car(1.0, 0.2, 0.0), "speed": 0.8 })
        })
        .collect();
    traffic_spec(json!({ "seed": seed, "order": order, "classes": classes }))
}

fn counts(draws: &[Draw], classes: usize) -> Vec<usize> {
    let mut c = vec![0; classes];
    for d in draws {
        c[d.class] += 1;
    }
    c
}

#[test]
fn cyclic_order_realises_the_shares_exactly_over_every_full_cycle() {
    // (shares, cycle D with every D·share whole)
    let cases: [(&[f64], usize); 4] = [
        (&[0.9, 0.1], 10),
        (&[0.5, 0.3, 0.2], 10),
        (&[0.7, 0.2, 0.1], 10),
        (&[0.25, 0.375, 0.125, 0.25], 8),
    ];
    for (shares, cycle) in cases {
        let spec = shares_traffic("cyclic", 0, shares);
        let draws = sequence(&spec, 7 * cycle).unwrap();
        for block in draws.chunks(cycle) {
            let expected: Vec<usize> = shares
                .iter()
                .map(|s| (s * cycle as f64).round() as usize)
                .collect();
            assert_eq!(
                counts(block, shares.len()),
                expected,
                "{shares:?}: one cycle"
            );
        }
        // The pattern repeats with the cycle, and every prefix stays within one pass of n·share.
        for k in cycle..draws.len() {
            assert_eq!(
                draws[k].class,
                draws[k - cycle].class,
                "{shares:?}: period {cycle}"
            );
        }
        for n in 1..=draws.len() {
            let c = counts(&draws[..n], shares.len());
            for (i, s) in shares.iter().enumerate() {
                let off = c[i] as f64 - n as f64 * s;
                assert!(
                    off.abs() < 1.0,
                    "{shares:?}: after {n} passes class {i} is off by {off}"
                );
            }
        }
    }
}

#[test]
fn random_order_frequencies_lie_in_the_binomial_four_sigma_band() {
    let n = 20_000;
    for (seed, shares) in [
        (1, vec![0.9, 0.1]),
        (2, vec![0.5, 0.3, 0.2]),
        (3, vec![0.05, 0.95]),
    ] {
        let spec = shares_traffic("random", seed, &shares);
        let c = counts(&sequence(&spec, n).unwrap(), shares.len());
        for (i, s) in shares.iter().enumerate() {
            let expected = n as f64 * s;
            let sigma = (n as f64 * s * (1.0 - s)).sqrt();
            let off = c[i] as f64 - expected;
            assert!(
                off.abs() <= 4.0 * sigma,
                "seed {seed} {shares:?}: class {i} drawn {} times, expected {expected} ± 4·{sigma:.1}",
                c[i]
            );
        }
    }
}

/// ∫ f over [a, b] by composite Simpson with `n` (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut sum = f(a) + f(b);
    for i in 1..n {
        sum += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    sum * h / 3.0
}

#[test]
fn truncated_normal_speeds_have_the_truncated_moments() {
    // Asymmetric truncation: the mean moves off 20 and the spread shrinks.
    let (mu, sd, lo, hi) = (20.0, 4.0, 14.0, 30.0);
    let spec = traffic_spec(json!({ "seed": 9, "classes": [
        { "name": "car", "share": 1.0, "vehicle": quarter_car(1.0, 0.2, 0.0),
          "speed": { "distribution": "normal", "mean": mu, "std": sd, "min": lo, "max": hi } } ] }));
    let n = 100_000;
    let speeds: Vec<f64> = sequence(&spec, n)
        .unwrap()
        .iter()
        .map(|d| d.speed)
        .collect();
    assert!(speeds.iter().all(|v| (lo..=hi).contains(v)));
    // Moments of the truncated density by quadrature (the density's own formula, no CDF):
    // 20 000 Simpson intervals integrate these smooth integrands to ~1e-15.
    let pdf = |x: f64| (-0.5 * ((x - mu) / sd).powi(2)).exp();
    let z = simpson(pdf, lo, hi, 20_000);
    let mean = simpson(|x| x * pdf(x), lo, hi, 20_000) / z;
    let var = simpson(|x| (x - mean).powi(2) * pdf(x), lo, hi, 20_000) / z;
    let m4 = simpson(|x| (x - mean).powi(4) * pdf(x), lo, hi, 20_000) / z;
    assert!(
        (mean - mu).abs() > 0.1,
        "the truncation must move the mean: {mean}"
    );
    let sample_mean = speeds.iter().sum::<f64>() / n as f64;
    let sample_var = speeds
        .iter()
        .map(|v| (v - sample_mean).powi(2))
        .sum::<f64>()
        / (n - 1) as f64;
    // 4 standard errors: σ/√n for the mean, √((μ₄ − σ⁴)/n) for the variance.
    let se_mean = (var / n as f64).sqrt();
    let se_var = ((m4 - var * var) / n as f64).sqrt();
    assert!(
        (sample_mean - mean).abs() <= 4.0 * se_mean,
        "mean {sample_mean} against {mean} ± 4·{se_mean:.2e}"
    );
    assert!(
        (sample_var - var).abs() <= 4.0 * se_var,
        "variance {sample_var} against {var} ± 4·{se_var:.2e}"
    );
    // Uniform speeds: mean (a+b)/2, variance (b−a)²/12.
    let spec = traffic_spec(json!({ "seed": 4, "classes": [
        { "name": "car", "share": 1.0, "vehicle": quarter_car(1.0, 0.2, 0.0),
          "speed": { "distribution": "uniform", "min": 10.0, "max": 16.0 } } ] }));
    let speeds: Vec<f64> = sequence(&spec, n)
        .unwrap()
        .iter()
        .map(|d| d.speed)
        .collect();
    let m = speeds.iter().sum::<f64>() / n as f64;
    let se = (36.0 / 12.0 / n as f64).sqrt();
    assert!((m - 13.0).abs() <= 4.0 * se, "uniform mean {m}");
    assert!(speeds.iter().all(|v| (10.0..=16.0).contains(v)));
}

#[test]
fn a_linear_fleet_follows_the_product_of_its_passes_factors() {
    let traffic = json!({ "seed": 3, "order": "random", "classes": [
        { "name": "light", "share": 0.5, "vehicle": quarter_car(1.0, 0.2, 0.0), "speed": 0.8 },
        { "name": "heavy", "share": 0.5, "vehicle": quarter_car(2.0, 0.3, 0.0),
          "speed": { "distribution": "uniform", "min": 0.6, "max": 0.9 } } ] });
    let p = 0.01;
    let scenario = with_traffic(base(12, p), traffic);
    let dir = out_dir("linear");
    let summary = run_into(&scenario, &dir, false);
    let cascade = crate::csv_table::columns(&dir.join("cascade.csv"));
    let speeds = crate::csv_table::columns(&dir.join("passes.csv"))["speed"].clone();
    // row 0 of passes.csv is the initial road (class `initial`)
    let classes = crate::csv_table::text_column(&dir.join("passes.csv"), "class")[1..].to_vec();
    let _ = std::fs::remove_dir_all(&dir);
    let k_w = TAU / WAVELENGTH;
    let f = contact_patch_factor(k_w, 0.5);
    let mut product = Complex64::new(1.0, 0.0);
    let mut heavy = 0;
    for (k, class) in classes.iter().enumerate() {
        let (mass, damping) = match class.as_str() {
            "light" => (1.0, 0.2),
            _ => {
                heavy += 1;
                (2.0, 0.3)
            }
        };
        let car = QuarterCar {
            mass,
            suspension: Suspension::linear(1.0, damping),
        };
        let g = LinearVehicle::quarter(&car)
            .unwrap()
            .passage_gain(speeds[k + 1], k_w)
            .unwrap();
        product *= Complex64::new(1.0, 0.0) + g * (p * f * f);
        let amp = cascade["A1"][k + 1];
        // 1e-6 relative, as for one vehicle (tests/multipass.rs): the spline's interpolation
        // error of what the wheel sees, (Ω_w Δx)⁴/384 ≈ 2e-8 at 128 samples, times p|G|.
        assert!(
            (amp - product.norm()).abs() <= 1e-6 * product.norm(),
            "vehicle {}: A = {amp}, product of factors {}",
            k + 1,
            product.norm()
        );
        let predicted = cascade["linear_A1"][k + 1];
        assert!((predicted - product.norm()).abs() <= 1e-12 * product.norm());
    }
    assert!(heavy > 0 && heavy < classes.len(), "both classes drove");
    assert_eq!(classes.len(), 12);
    assert!((product.norm() - 1.0).abs() > 1e-3, "a visible change");
    assert!(summary["predictions"]["hb1"]["error"].is_string());
}

#[test]
fn a_fleet_of_a_quarter_car_and_a_half_car_keeps_each_class_its_driver_and_static_load() {
    // Exact path (quarter car, 1 kg) and the general integrator (half car, 3 kg) alternating
    // (cyclic 1/2, 1/2): each pass starts from its own class's warm start and reports its
    // contact forces about its own static load m·g. The road is 1 mm high, so the dynamic loads
    // (stiffness 1 N/m: ~1e-3 N) are far below 1 % of the static ones (9.81 N and 29.43 N).
    let half = json!({ "type": "half_car", "mass": 3.0, "inertia": 1.2, "contact_length": 0.4,
        "front": { "distance": 1.1, "suspension": { "stiffness": 1.0, "damping": 0.2 } },
        "rear": { "distance": 1.4, "suspension": { "stiffness": 1.2, "damping": 0.24 } } });
    let mut scenario = with_traffic(
        base(6, 0.01),
        json!({ "order": "cyclic", "classes": [
            { "name": "quarter", "share": 0.5, "vehicle": quarter_car(1.0, 0.2, 0.0), "speed": 0.8 },
            { "name": "half", "share": 0.5, "vehicle": half, "speed": 0.7 } ] }),
    );
    scenario["road"]["profile"]["amplitude"] = json!(1e-3);
    let dir = out_dir("mixed-types");
    let summary = run_into(&scenario, &dir, false);
    let passes = std::fs::read_to_string(dir.join("passes.csv")).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    for (k, line) in passes.lines().skip(2).enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        let (class, weight) = if k % 2 == 0 {
            ("quarter", 1.0 * 9.81)
        } else {
            ("half", 3.0 * 9.81)
        };
        assert_eq!(cells[2], class, "pass {}", k + 1);
        for column in [7, 8] {
            let force: f64 = cells[column].parse().unwrap();
            assert!(
                (force - weight).abs() <= 0.01 * weight,
                "pass {} ({class}): contact force {force} N against m·g = {weight} N",
                k + 1
            );
        }
    }
    // the initial road and one row per pass
    assert_eq!(passes.lines().skip(1).count(), 7);
    assert_eq!(summary["results"]["vehicles"], json!(6));
    assert_eq!(summary["traffic"]["classes"][1]["passes"], json!(3));
}
