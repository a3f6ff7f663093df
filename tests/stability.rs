//! The `stability` study against closed forms written here and against the time-domain
//! multipass campaign: the quasi-static onset of long waves, the critical mode at |g| = 1, and
//! the onset itself (a run just below the critical speed decays in every mode, one just above
//! grows in the predicted mode at the predicted rate).
//!
//! The car is the paper's lumped linear quarter car (m, c, d) in point contact, whose dynamic
//! contact force on a road mode `û e^{i(kx − ωt)}` (ω = v k) is `N = −m ẍ` with the body
//! following through `H = (c + iωd)/(c − mω² + iωd)`: the compression-positive load at a crest
//! is `m g − m ω² H û`, so the law `Δu = −p·N` multiplies the mode by
//! `1 + p m ω² H(ω)·sinc(kΔx/2)` (the cell-mean load window of point contact), and the
//! relaxation by `e^{−D k²}`.

use num_complex::Complex64;
use serde_json::{Value, json};
use washboard::compute::stability::{Critical, StabilityResult};
use washboard::scenario::from_value;
use washboard::{Error, StudyResult};

const MASS: f64 = 1.0;
const STIFFNESS: f64 = 1.0;
const DAMPING: f64 = 0.2;
const P: f64 = 0.01;
const D: f64 = 0.02;

/// The closed-form per-pass factor |g| of a mode of wavenumber `k` [rad/m] at speed `v` [m/s]
/// on a ring of spacing `dx` [m] (module docs).
fn closed_form(v: f64, k: f64, dx: f64) -> f64 {
    let w = v * k;
    let h = Complex64::new(STIFFNESS, w * DAMPING)
        / Complex64::new(STIFFNESS - MASS * w * w, w * DAMPING);
    let x = 0.5 * k * dx;
    let cell = x.sin() / x;
    (Complex64::new(1.0, 0.0) + h * (P * MASS * w * w * cell)).norm() * (-D * k * k).exp()
}

/// The lumped car on an ISO road ring of `length` [m] and `spacing` [m] under the linear law
/// with relaxation, with the given study.
fn scenario(length: f64, spacing: f64, study: Value) -> Value {
    json!({
        "name": "stability-test",
        "vehicle": { "type": "quarter_car", "mass": MASS,
                     "suspension": { "stiffness": STIFFNESS, "damping": DAMPING } },
        "road": { "profile": { "type": "iso8608", "class": "C", "seed": 3 },
                  "length": length, "spacing": spacing },
        "speed": 1.0,
        "deformation": { "law": "linear", "p": P, "relaxation": { "diffusivity": D } },
        "solver": { "method": "exact" },
        "study": study
    })
}

fn stability(v: Value) -> StabilityResult {
    let s = from_value(v, "stability").expect("valid scenario");
    match washboard::run(&s).expect("run") {
        StudyResult::Stability(r) => *r,
        other => panic!("not a stability result: {other:?}"),
    }
}

fn critical(r: &StabilityResult) -> (f64, f64) {
    match r.critical {
        Critical::At {
            speed, wavelength, ..
        } => (speed, wavelength),
        other => panic!("no onset in the scan: {other:?}"),
    }
}

#[test]
fn long_waves_start_to_grow_where_inertia_balances_relaxation() {
    // For ω ≪ ω₀ = √(c/m) the factor is 1 + p m v² k² − D k² + O((ω/ω₀)², p², D²): every long
    // wave starts to grow at v_c = √(D/(p m)) whatever its length. The band 200–400 m at
    // v ≈ 1.4 m/s has ω/ω₀ ≤ 0.045, so the neglected terms are ~(ω/ω₀)² ≈ 2e-3 of the
    // growth; they shift v_c by about half that: tolerance 2e-3 relative.
    let r = stability(scenario(
        32.0,
        0.5,
        json!({ "type": "stability", "speed": { "from": 0.5, "to": 3.0, "n": 26 },
                "wavelengths": { "from": 200.0, "to": 400.0, "n": 5 } }),
    ));
    let (speed, _) = critical(&r);
    let quasi_static = (D / (P * MASS)).sqrt();
    assert!(
        (speed - quasi_static).abs() <= 2e-3 * quasi_static,
        "v_c = {speed} vs √(D/(p m)) = {quasi_static}"
    );
}

#[test]
fn the_critical_mode_reaches_growth_one_at_the_critical_speed() {
    // On the ring's modes L/j, the closed form at the reported (v_c, λ_c) is 1 to the bisection's
    // bracket (1e-10 of v_c, times the slope d|g|/dv ~ 0.1: 1e-11; 1e-9 allowed), every mode
    // decays a relative 1e-6 below v_c and the reported mode grows as much above it.
    let (length, spacing) = (32.0, 0.5);
    let r = stability(scenario(
        length,
        spacing,
        json!({ "type": "stability", "speed": { "from": 0.1, "to": 3.0, "n": 30 } }),
    ));
    let (vc, wavelength) = critical(&r);
    let kc = std::f64::consts::TAU / wavelength;
    assert!((closed_form(vc, kc, spacing) - 1.0).abs() <= 1e-9);
    let below = vc * (1.0 - 1e-6);
    let modes =
        (1..=(length / spacing) as usize / 2).map(|j| std::f64::consts::TAU * j as f64 / length);
    for k in modes {
        assert!(
            closed_form(below, k, spacing) < 1.0,
            "k = {k} grows below v_c"
        );
    }
    assert!(closed_form(vc * (1.0 + 1e-6), kc, spacing) > 1.0);
    // And the grid itself: every |g| equals the closed form (1e-12 relative: the two differ by
    // the order of their roundings only).
    let nv = r.speeds.len();
    for (iw, w) in r.wavelengths.iter().enumerate() {
        for (iv, v) in r.speeds.iter().enumerate() {
            let expected = closed_form(*v, std::f64::consts::TAU / w, spacing);
            let got = r.growth[iw * nv + iv];
            assert!((got - expected).abs() <= 1e-12 * expected, "{v} m/s, {w} m");
        }
    }
}

/// The amplitude ratios A_j(K)/A_j(0) of harmonics 1..=H after K vehicles from `cascade.csv`.
fn cascade_ratios(v: Value, tag: &str) -> Vec<f64> {
    let (cascade, _) = crate::csv_table::run_cascade(v, tag);
    let last = cascade["A1"].len() - 1;
    let first = crate::csv_table::harmonics_row(&cascade, "A", 0);
    let final_row = crate::csv_table::harmonics_row(&cascade, "A", last);
    final_row.iter().zip(&first).map(|(b, a)| b / a).collect()
}

#[test]
fn a_run_below_the_critical_speed_decays_in_every_mode_and_one_above_grows_as_predicted() {
    // The onset in the time domain (the exact path, 20 vehicles on a ring of 1 024 samples,
    // every tracked harmonic j = 1..16, wavelengths 32/j m): at 0.95 v_c every mode decays; at
    // 1.05 v_c the critical mode grows by the closed form's |g|^20 to 1e-6 relative (what the
    // wheel reads of a mode through the samples' spline is off by (kΔx)⁴/384 ≈ 4e-8 of its
    // amplitude, times p|G| per pass).
    let (length, spacing, vehicles) = (32.0, 1.0 / 32.0, 20);
    let r = stability(scenario(
        length,
        spacing,
        json!({ "type": "stability", "speed": { "from": 0.1, "to": 3.0, "n": 30 } }),
    ));
    let (vc, wavelength) = critical(&r);
    let j = (length / wavelength).round() as usize;
    assert!(
        (1..=16).contains(&j),
        "the critical mode {wavelength} m is tracked"
    );
    let multipass = |speed: f64| {
        let mut v = scenario(
            length,
            spacing,
            json!({ "type": "multipass", "vehicles": vehicles, "harmonics": 16,
                    "track": "harmonics" }),
        );
        v["speed"] = json!(speed);
        v
    };
    let below = cascade_ratios(multipass(0.95 * vc), "below");
    assert_eq!(below.len(), 16);
    for (i, ratio) in below.iter().enumerate() {
        assert!(*ratio < 1.0, "harmonic {} grows below v_c: {ratio}", i + 1);
    }
    let above = cascade_ratios(multipass(1.05 * vc), "above");
    let k = std::f64::consts::TAU * j as f64 / length;
    let expected = closed_form(1.05 * vc, k, spacing).powi(vehicles);
    assert!(expected > 1.0);
    let got = above[j - 1];
    assert!(
        (got - expected).abs() <= 1e-6 * expected,
        "harmonic {j}: {got} vs {expected}"
    );
}

fn refused(v: Value) -> (String, String) {
    let s = match from_value(v, "bad") {
        Err(e) => return (e.path, e.message),
        Ok(s) => s,
    };
    match washboard::run(&s) {
        Err(Error::Invalid(e)) => (e.path, e.message),
        other => panic!("expected a refusal, got {other:?}"),
    }
}

#[test]
fn bad_stability_inputs_name_their_field() {
    let study = |speed: Value| json!({ "type": "stability", "speed": speed });
    for (speed, path) in [
        (
            json!({ "from": 0.0, "to": 3.0, "n": 5 }),
            "study.speed.from",
        ),
        (json!({ "from": 2.0, "to": 1.0, "n": 5 }), "study.speed.to"),
        (json!({ "from": 1.0, "to": 3.0, "n": 1 }), "study.speed.n"),
    ] {
        assert_eq!(refused(scenario(32.0, 0.5, study(speed))).0, path);
    }
    let mut power = scenario(32.0, 0.5, study(json!({ "from": 1.0, "to": 3.0, "n": 5 })));
    power["deformation"] = json!({ "law": "power", "p": 1e-3, "exponent": 1.5 });
    assert_eq!(refused(power).0, "deformation.law");
    let mut band = scenario(32.0, 0.5, study(json!({ "from": 1.0, "to": 3.0, "n": 5 })));
    band["study"]["wavelengths"] = json!({ "from": -1.0, "to": 3.0, "n": 5 });
    assert_eq!(refused(band).0, "study.wavelengths.from");
}
