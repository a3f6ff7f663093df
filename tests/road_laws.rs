//! The road laws of issue 16 (relaxation, Exner transport, hardening) through the multipass
//! campaign, against closed forms derived here: the exact per-mode relaxation, the mean kept by
//! transport, the linear theory of a pass with both, the hardening recursion, and a resume.

use num_complex::Complex64;
use serde_json::{Value, json};
use std::f64::consts::TAU;
use std::path::{Path, PathBuf};
use washboard::harmonic::linear::LinearVehicle;
use washboard::runner::{RunOptions, RunReport, run};
use washboard::scenario::from_value;
use washboard::vehicle::{QuarterCar, Suspension};

fn out_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("washboard-rl-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn run_in(v: &Value, dir: &Path, resume: bool) -> RunReport {
    let s = from_value(v.clone(), "road-laws").expect("valid scenario");
    run(
        &s,
        &RunOptions {
            out: Some(dir.to_path_buf()),
            resume,
            ..Default::default()
        },
    )
    .expect("run")
}

/// A run's `cascade.csv` (by column) and the per-pass mean settlement [m] (`passes.csv`'s
/// `settlement_m`, positive down) of vehicles 1..=K.
fn summary_and_settlements(tag: &str, v: &Value) -> (Table, Vec<f64>) {
    let dir = out_dir(tag);
    run_in(v, &dir, false);
    let cascade = crate::csv_table::columns(&dir.join("cascade.csv"));
    let csv = std::fs::read_to_string(dir.join("passes.csv")).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (vehicle, settlement) = (col("vehicle"), col("settlement_m"));
    let settled = lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|c| c[vehicle].parse::<usize>().unwrap() > 0)
        .map(|c| c[settlement].parse::<f64>().unwrap())
        .collect();
    (cascade, settled)
}

/// A CSV table by column.
type Table = std::collections::HashMap<String, Vec<f64>>;

/// A run's `cascade.csv` by column.
fn summary(tag: &str, v: &Value) -> Table {
    summary_and_settlements(tag, v).0
}

/// A linear quarter car (m = 1 kg, c = 1 N/m, d = 0.2 N·s/m) at 0.8 m/s on a harmonic ring of
/// wavelength 2π m (base k = 1 rad/m), 4 wavelengths, with the given deformation object.
fn scenario(deformation: Value, contact_length: f64, samples: usize, vehicles: usize) -> Value {
    json!({
        "vehicle": { "type": "quarter_car", "mass": 1.0, "contact_length": contact_length,
                     "suspension": { "stiffness": 1.0, "damping": 0.2 } },
        "road": { "profile": { "type": "harmonic", "wavelength": TAU, "amplitude": 1.0 },
                  "ring_wavelengths": 4, "samples_per_wavelength": samples },
        "speed": 0.8,
        "deformation": deformation,
        "solver": { "method": "exact" },
        "study": { "type": "multipass", "vehicles": vehicles, "harmonics": 2 }
    })
}

/// The base harmonic's column `key` (`A`: amplitude, `phi`: phase, `linear_A`: the linear
/// prediction) of `cascade.csv` after vehicle `k`.
/// The passage gain G [N/m] of [`scenario`]'s lumped linear car (m = 1 kg, c = 1 N/m,
/// d = 0.2 N s/m) at 0.8 m/s on its base mode k = 1 rad/m.
pub(crate) fn lumped_gain() -> Complex64 {
    let car = QuarterCar {
        mass: 1.0,
        suspension: Suspension::linear(1.0, 0.2),
    };
    LinearVehicle::quarter(&car)
        .unwrap()
        .passage_gain(0.8, 1.0)
        .unwrap()
}

/// The per-pass factor of that car's base mode under the linear law p [m/N], relaxation D [m²]
/// and transport `κ(C_rr − τ)` [m²/N] on a patch a [m], written from the gain alone:
/// `e^(−D k²)(1 + pGT + ik·κ(C_rr − τ)·G·T)` with `T = sinc²(ka/2)`, k = 1 (the transport reads
/// N_c = Σ S − load, whose mode is −G·T·û; the flux's derivative is −ik).
pub(crate) fn lumped_factor(p: f64, d: f64, transport: f64, a: f64) -> Complex64 {
    let g = lumped_gain();
    let t = ((0.5 * a).sin() / (0.5 * a)).powi(2);
    let i = Complex64::new(0.0, 1.0);
    (Complex64::new(1.0, 0.0) + g * (p * t) + i * (transport * t) * g) * (-d).exp()
}

fn base(s: &Table, key: &str, k: usize) -> f64 {
    s[&format!("{key}1")][k]
}

#[test]
fn on_a_rigid_road_relaxation_damps_the_mode_by_exactly_exp_minus_d_k2() {
    // p = 0: the vertical law adds exactly 0, so only the relaxation acts: the base (k = 1)
    // after n passes is exp(−n D). 1e-12 relative: the FFT round trip's round-off (~1e-15 per
    // pass) over 10 passes, far below.
    let d = 0.01;
    let v = scenario(
        json!({ "law": "linear", "p": 0.0, "relaxation": { "diffusivity": d } }),
        0.0,
        64,
        10,
    );
    let s = summary("relax", &v);
    for n in 1..=10 {
        let expected = (-(n as f64) * d).exp();
        let got = base(&s, "A", n);
        assert!(
            (got - expected).abs() <= 1e-12 * expected,
            "pass {n}: {got} vs {expected}"
        );
    }
}

#[test]
fn transport_keeps_the_road_mean_every_pass() {
    // Transport alone (p = 0) moves material along the road: the base changes, the mean does
    // not (the spectral derivative has no k = 0 mode): |settlement| at round-off of the
    // amplitude (1e-13 m against an amplitude of 1 m).
    let v = scenario(
        json!({ "law": "linear", "p": 0.0,
                "transport": { "coefficient": 0.02, "rolling_resistance": 0.3, "traction": 0.1 } }),
        0.5,
        64,
        8,
    );
    let (s, settled) = summary_and_settlements("transport-mean", &v);
    assert!((base(&s, "A", 8) - 1.0).abs() > 1e-4, "transport must act");
    assert_eq!(settled.len(), 8);
    for (k, m) in settled.iter().enumerate() {
        assert!(m.abs() <= 1e-13, "pass {}: mean moved by {m}", k + 1);
    }
}

#[test]
fn a_linear_car_follows_the_pass_theory_with_relaxation_and_transport() {
    // Per pass the base mode is multiplied by g = e^(−D k²)(1 + pGT + ik·κ(C_rr − τ)·G·T)
    // (the transport reads N_c = Σ S − load, whose mode is −G·T·û; the flux's derivative is
    // −ik), T = sinc²(ka/2) on a patch a = 0.5 m. Written here from the gain alone. 1e-6
    // relative over 20 passes: the spline's interpolation error of what the wheel sees at 256
    // samples per wavelength, (kΔx)⁴/384 ≈ 1e-9, times p|G| (as tests/multipass.rs).
    let (p, d, kappa, crr, tau, a): (f64, f64, f64, f64, f64, f64) =
        (0.05, 0.002, 0.02, 0.3, 0.1, 0.5);
    let v = scenario(
        json!({ "law": "linear", "p": p, "relaxation": { "diffusivity": d },
                "transport": { "coefficient": kappa, "rolling_resistance": crr, "traction": tau } }),
        a,
        256,
        20,
    );
    let s = summary("theory", &v);
    let factor = lumped_factor(p, d, kappa * (crr - tau), a);
    let no_transport = lumped_factor(p, d, 0.0, a);
    assert!(
        (factor - no_transport).norm() > 1e-3,
        "the transport must change the factor visibly"
    );
    for k in 1..=20 {
        let expected = factor.norm().powi(k as i32);
        let got = base(&s, "A", k);
        assert!(
            (got - expected).abs() <= 1e-6 * expected,
            "pass {k}: {got} vs {expected}"
        );
        let turn = base(&s, "phi", k) - base(&s, "phi", 0) - k as f64 * factor.arg();
        let turn = (turn + std::f64::consts::PI).rem_euclid(TAU) - std::f64::consts::PI;
        assert!(turn.abs() <= 1e-6, "pass {k}: phase off by {turn}");
    }
    // The campaign's own linear prediction is the same theory.
    let predicted = base(&s, "linear_A", 20);
    let expected = factor.norm().powi(20);
    assert!((predicted - expected).abs() <= 1e-12 * expected);
}

#[test]
fn hardening_under_a_uniform_load_follows_its_recursion() {
    // A road of amplitude 1e-9 m (a near-uniform total load m g = 9.81 N): every sample settles
    // alike, S_{m+1} = S_m + p·N·(1 + S_m/s₀)^(−β). Relative 1e-7: the road's ripple perturbs the
    // load by ~|G|·1e-9 N against 9.81 N, and the recursion's own rounding is ~1e-15.
    let (p, s0, beta, n) = (1e-3, 0.01, 1.0, 12);
    let mut v = scenario(
        json!({ "law": "linear", "p": p, "load": "total",
                "hardening": { "settlement_scale": s0, "exponent": beta } }),
        0.0,
        32,
        n,
    );
    v["road"]["profile"]["amplitude"] = json!(1e-9);
    let (_, measured) = summary_and_settlements("hardening", &v);
    assert_eq!(measured.len(), n);
    let load = 9.81;
    let mut settled = 0.0_f64;
    for (m, got) in measured.iter().enumerate() {
        settled += p * load * (1.0 + settled / s0).powf(-beta);
        assert!(
            (got - settled).abs() <= 1e-7 * settled,
            "pass {}: {got} vs {settled}",
            m + 1
        );
    }
    // Without hardening the settlement would be p·N per pass: clearly larger.
    assert!(settled < 0.8 * p * load * n as f64);
}

#[test]
fn a_run_with_every_road_law_resumes_to_the_identical_result() {
    // Hardening's settlement lives in the checkpoint (format 5): a resumed run equals an
    // uninterrupted one bit for bit.
    let v = |vehicles: usize| {
        let mut v = scenario(
            json!({ "law": "linear", "p": 1e-3, "load": "total",
                    "relaxation": { "diffusivity": 1e-3, "per_second": 1e-4, "interval": 2.0,
                                    "repose_angle": 35.0 },
                    "transport": { "coefficient": 1e-3, "rolling_resistance": 0.2 },
                    "hardening": { "settlement_scale": 0.05, "exponent": 0.5 } }),
            0.5,
            32,
            vehicles,
        );
        v["road"]["profile"]["amplitude"] = json!(0.1);
        v
    };
    let full_dir = out_dir("resume-full");
    let full = run_in(&v(10), &full_dir, false);
    let dir = out_dir("resume-part");
    run_in(&v(4), &dir, false);
    let checkpoint = std::fs::read_to_string(dir.join("checkpoint.json")).unwrap();
    assert!(
        checkpoint.contains("\"settled\""),
        "the checkpoint holds S_i"
    );
    let resumed = run_in(&v(10), &dir, true);
    crate::csv_table::assert_same_run(&full.summary, &resumed.summary, &full_dir, &dir);
    let _ = std::fs::remove_dir_all(&full_dir);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_format_4_checkpoint_resumes_while_hardening_is_off() {
    // Format 5 only added the hardening's `settled`: a format-4 checkpoint (none) means the
    // same for a run without hardening and resumes bit for bit.
    let v = |vehicles: usize| {
        scenario(
            json!({ "law": "linear", "p": 0.01, "relaxation": { "diffusivity": 1e-3 } }),
            0.5,
            32,
            vehicles,
        )
    };
    let full_dir = out_dir("v4-full");
    let full = run_in(&v(6), &full_dir, false);
    let dir = out_dir("v4-part");
    run_in(&v(3), &dir, false);
    let path = dir.join("checkpoint.json");
    let mut state: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(state["format"], json!(6));
    // As format 4 wrote it: no `settled` (none without hardening) and no digests.
    let map = state.as_object_mut().unwrap();
    map.insert("format".into(), json!(4));
    map.remove("rows_digest");
    map.remove("digest");
    std::fs::write(&path, state.to_string()).unwrap();
    let resumed = run_in(&v(6), &dir, true);
    assert_eq!(full.summary["harmonics"], resumed.summary["harmonics"]);
    assert_eq!(
        std::fs::read(full_dir.join("cascade.csv")).unwrap(),
        std::fs::read(dir.join("cascade.csv")).unwrap()
    );
    // (Under a hardening run a format-4 state is refused: crates/outputs/src/checkpoint.rs.)
    let _ = std::fs::remove_dir_all(&full_dir);
    let _ = std::fs::remove_dir_all(&dir);
}
