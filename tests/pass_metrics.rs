//! Per-pass metrics and the road spectrum of the multipass study (issue 10, items 3 and 5),
//! checked against references independent of the campaign:
//! - the golden car's closed-form IRI of a sinusoid, `IRI = 1000·(2/π)|H(vk)| S(k) A / v` (the
//!   mean of |sin| is 2/π; `H` from the car's two equations, `S` the moving average);
//! - a rigid road (p = 0) does not change, so every per-pass road metric equals the initial one
//!   bit for bit;
//! - a linear car on a harmonic road keeps it a pure harmonic that grows by V per pass
//!   (linear frequency response), so IRI_k = V^k·IRI_0 and RMS_k = V^k·A/√2;
//! - the band spectrum holds the variance (Parseval) and the dominant wavelength is the road's.

use num_complex::Complex64;
use serde_json::{Value, json};
use std::f64::consts::{PI, TAU};
use std::path::PathBuf;
use washboard::harmonic::linear::{LinearVehicle, contact_patch_factor};
use washboard::road::iri::{GoldenCar, IRI_BASELENGTH, IRI_SPEED, moving_average_gain};
use washboard::runner::{RunOptions, run};
use washboard::scenario::from_value;
use washboard::vehicle::{QuarterCar, Suspension};

const WAVELENGTH: f64 = TAU;
const AMPLITUDE: f64 = 0.01;

fn out_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("washboard-pm-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn scenario(p: f64, vehicles: usize, samples: usize) -> Value {
    json!({
        "vehicle": { "type": "quarter_car", "mass": 1.0,
                     "suspension": { "stiffness": 1.0, "damping": 0.2 }, "contact_length": 0.5 },
        "road": { "profile": { "type": "harmonic", "wavelength": WAVELENGTH, "amplitude": AMPLITUDE },
                  "ring_wavelengths": 4, "samples_per_wavelength": samples },
        "speed": 0.8,
        "deformation": { "law": "linear", "p": p },
        "study": { "type": "multipass", "vehicles": vehicles, "harmonics": 2 }
    })
}

/// A CSV file of the run as a header and rows of optional numbers (text columns read as None).
struct Table {
    header: Vec<String>,
    rows: Vec<Vec<Option<f64>>>,
}

impl Table {
    fn column(&self, name: &str) -> Vec<Option<f64>> {
        let i = self.header.iter().position(|h| h == name).expect(name);
        self.rows.iter().map(|r| r[i]).collect()
    }
    fn numbers(&self, name: &str) -> Vec<f64> {
        self.column(name)
            .into_iter()
            .map(|v| v.expect(name))
            .collect()
    }
}

fn read_table(text: &str) -> Table {
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|c| c.parse::<f64>().ok()).collect())
        .collect();
    Table { header, rows }
}

/// Runs the scenario and returns (summary, passes.csv, spectrum.csv).
fn run_tables(tag: &str, tree: Value) -> (Value, Table, Table) {
    let s = from_value(tree, tag).unwrap();
    let dir = out_dir(tag);
    let report = run(
        &s,
        &RunOptions {
            out: Some(dir.clone()),
            ..Default::default()
        },
    )
    .unwrap();
    let read = |f: &str| read_table(&std::fs::read_to_string(dir.join(f)).unwrap());
    let tables = (read("passes.csv"), read("spectrum.csv"));
    for f in ["metrics.svg", "spectrum.svg"] {
        assert!(
            std::fs::read_to_string(dir.join(f))
                .unwrap()
                .starts_with("<svg")
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
    (report.summary, tables.0, tables.1)
}

/// The golden car's IRI [m/km] of a sinusoid of amplitude `a` [m] and wavelength `l` [m].
fn closed_form_iri(a: f64, l: f64) -> f64 {
    let k = TAU / l;
    let h = GoldenCar::ASTM_E1926.relative_velocity_response(IRI_SPEED * k);
    1000.0 * (2.0 / PI) * h.norm() * moving_average_gain(k, IRI_BASELENGTH) * a / IRI_SPEED
}

/// The largest relative error of the M-sample mean of |sin(θ + φ)| over one period against
/// 2/π, over all phases φ: (π/M)²/3 (the kinks at the zeros; 1 % margin).
fn quadrature_bound(m: usize) -> f64 {
    1.01 * (PI / m as f64).powi(2) / 3.0
}

#[test]
fn a_rigid_road_keeps_every_road_metric_of_the_initial_road() {
    let (_, passes, spectrum) = run_tables("rigid", scenario(0.0, 4, 64));
    assert_eq!(passes.rows.len(), 5, "the initial road and 4 passes");
    for name in ["iri_m_per_km", "rms_m", "dominant_wavelength_m"] {
        let values = passes.numbers(name);
        assert!(values.iter().all(|v| *v == values[0]), "{name}: {values:?}");
    }
    assert!(passes.numbers("settlement_m").iter().all(|v| *v == 0.0));
    // Every band of every pass equals the initial road's, bit for bit.
    for row in &spectrum.rows {
        assert_eq!(row[3..], spectrum.rows[0][3..]);
    }
    // The harmonic road's IRI is the closed form up to the quadrature error of mean|sin| over
    // M = 64 samples a period: at most (π/M)²/3 ≈ 8.0e-4 relative over all sample phases.
    let iri0 = passes.numbers("iri_m_per_km")[0];
    let expected = closed_form_iri(AMPLITUDE, WAVELENGTH);
    assert!(
        (iri0 - expected).abs() <= quadrature_bound(64) * expected,
        "IRI {iri0} vs closed form {expected}"
    );
    // RMS of a sinusoid sampled over whole periods: A/√2 to round-off.
    let rms0 = passes.numbers("rms_m")[0];
    assert!((rms0 - AMPLITUDE / 2f64.sqrt()).abs() <= 1e-12 * AMPLITUDE);
    // The dominant wavelength is the road's; the load columns of row 0 are empty.
    assert_eq!(passes.numbers("dominant_wavelength_m")[0], WAVELENGTH);
    assert_eq!(passes.column("min_contact_force_n")[0], None);
}

#[test]
fn a_linear_car_grows_iri_and_rms_by_v_per_pass() {
    let (speed, p, a, samples, vehicles) = (0.8, 0.05, 0.5, 256, 8);
    let car = QuarterCar {
        mass: 1.0,
        suspension: Suspension::linear(1.0, 0.2),
    };
    let lin = LinearVehicle::quarter(&car).unwrap();
    let k_w = TAU / WAVELENGTH;
    let f = contact_patch_factor(k_w, a);
    let v = (Complex64::new(1.0, 0.0) + lin.passage_gain(speed, k_w).unwrap() * (p * f * f)).norm();
    assert!((v - 1.0).abs() > 1e-3, "a visible change per pass: V = {v}");
    let (_, passes, spectrum) = run_tables("linear", scenario(p, vehicles, samples));
    let iri = passes.numbers("iri_m_per_km");
    let rms = passes.numbers("rms_m");
    let growth = passes.column("base_growth_v");
    for k in 1..=vehicles {
        let vk = v.powi(k as i32);
        // The road stays a pure harmonic whose amplitude follows V^k to 1e-6 (tests/multipass.rs)
        // and whose phase moves by Δε a pass: RMS scales exactly (1e-6), IRI up to the
        // quadrature error of mean|sin| at the new sample phase, twice (both IRIs).
        let tol = 2.0 * quadrature_bound(samples) + 1e-6;
        assert!(
            (iri[k] / iri[0] - vk).abs() <= tol * vk,
            "pass {k}: IRI ratio {} vs V^k {vk}",
            iri[k] / iri[0]
        );
        assert!(
            (rms[k] / (AMPLITUDE / 2f64.sqrt()) - vk).abs() <= 1e-6 * vk,
            "pass {k}: RMS"
        );
        let g = growth[k].unwrap();
        assert!((g - v).abs() <= 1e-6 * v, "pass {k}: V {g} vs {v}");
    }
    // Contact forces: one wheel, so the metrics' minimum is the lap's min_contact_force; the
    // lap stays in contact (A = 1 cm on a soft car), so the lift-off fraction is 0.
    let min = passes.column("min_contact_force_n");
    let wheel = passes.column("wheel_min_contact_force_n");
    for k in 1..=vehicles {
        let lap = wheel[k].unwrap();
        let m = min[k].unwrap();
        assert!(
            (m - lap).abs() <= 1e-12 * lap.abs(),
            "pass {k}: {m} vs {lap}"
        );
        assert_eq!(passes.column("lift_off_fraction")[k], Some(0.0));
    }
    // Parseval: the bands' powers (psd · bins/L) add up to the variance RMS²; all the power is
    // in the road's own bin, so only its band is non-zero (to round-off).
    let length = 4.0 * WAVELENGTH;
    let centre_of = |h: &str| h.trim_start_matches("psd_").parse::<f64>().unwrap();
    let band_columns: Vec<usize> = (0..spectrum.header.len())
        .filter(|&i| spectrum.header[i].starts_with("psd_"))
        .collect();
    let row = &spectrum.rows[vehicles];
    let (mut total, mut largest) = (0.0, (0.0, 0usize));
    for &i in &band_columns {
        // psd/L is a band's power when it holds one bin (the road's band: n = 4/L, bins wider
        // than the band); every other band holds only round-off, whatever its bin count.
        if let Some(psd) = row[i] {
            let power = psd / length;
            total += power;
            if psd > largest.0 {
                largest = (psd, i);
            }
        }
    }
    let band = centre_of(&spectrum.header[largest.1]);
    let road_n = 1.0 / WAVELENGTH;
    assert!(
        (band.log2() - road_n.log2()).abs() <= 1.0 / 6.0 + 1e-6,
        "the largest band {band} holds the road's frequency {road_n}"
    );
    let variance = rms[vehicles].powi(2);
    assert!(
        (largest.0 / length - variance).abs() <= 1e-9 * variance,
        "the road's band holds its variance: {} vs {variance}",
        largest.0 / length
    );
    assert!((total - variance).abs() <= 1e-9 * variance);
    assert_eq!(row[1], Some(WAVELENGTH), "dominant wavelength");
}
