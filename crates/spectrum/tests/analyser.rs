//! The analyser against exactly constructed ring profiles.

use proptest::prelude::*;
use std::f64::consts::{PI, TAU};
use washboard_spectrum::{Analyser, SpectrumError, Tracker, wavenumbers, wrap_phase};

const N_W: usize = 8;
const PER: usize = 64;
const N: usize = N_W * PER;
const WAVELENGTH: f64 = 1.3;

fn dx() -> f64 {
    WAVELENGTH / PER as f64
}

/// `mean + Σ A cos(j Ω_w x + φ)` sampled on the ring.
fn profile(mean: f64, terms: &[(f64, f64, f64)]) -> Vec<f64> {
    let omega = TAU / WAVELENGTH;
    (0..N)
        .map(|i| {
            let x = i as f64 * dx();
            mean + terms
                .iter()
                .map(|&(j, a, ph)| a * (j * omega * x + ph).cos())
                .sum::<f64>()
        })
        .collect()
}

/// Phase difference wrapped, for comparisons across the ±π cut.
fn phase_err(a: f64, b: f64) -> f64 {
    wrap_phase(a - b).abs()
}

#[test]
fn exact_harmonics_are_recovered_to_round_off() {
    let terms = [
        (1.0, 1.0, 0.3),
        (2.0, 0.25, -2.0),
        (3.0, 0.5, 3.0),
        (7.0, 1e-3, -0.7),
    ];
    let u = profile(0.05, &terms);
    let mut an = Analyser::new(N, N_W).unwrap();
    let res = an.analyse(&u, 10).unwrap();
    // mean of O(1) samples: round-off of an N-term sum
    assert!((res.mean - 0.05).abs() <= 1e-14);
    for (j, h) in res.harmonics.iter().enumerate() {
        let j = j + 1;
        match terms.iter().find(|t| t.0 as usize == j) {
            Some(&(_, a, ph)) => {
                // the brief's bar: amplitudes and phases to 1e-12 (phase error relative to A)
                assert!(
                    (h.amplitude - a).abs() <= 1e-12,
                    "j={j}: {} vs {a}",
                    h.amplitude
                );
                assert!(
                    phase_err(h.phase, ph) * a <= 1e-12,
                    "j={j}: {} vs {ph}",
                    h.phase
                );
            }
            // harmonics 4, 5, 6, 8, 9, 10 are absent: round-off, ~ε·Σ|A|
            None => assert!(h.amplitude <= 1e-14, "j={j}: {}", h.amplitude),
        }
    }
    // everything is tracked: the untracked variance is round-off (variance ~ 0.66)
    assert!(
        res.untracked_fraction <= 1e-26,
        "{}",
        res.untracked_fraction
    );
    // Parseval: variance = Σ A²/2
    let var: f64 = terms.iter().map(|t| t.1 * t.1 / 2.0).sum();
    assert!((res.variance - var).abs() <= 1e-14 * var);
}

#[test]
fn every_other_bin_is_at_round_off() {
    let u = profile(0.0, &[(1.0, 1.0, 0.3), (2.0, 0.4, 1.0)]);
    let mut an = Analyser::new(N, N_W).unwrap();
    let c = an.coefficients(&u).unwrap();
    for (m, z) in c.iter().enumerate() {
        let f = m.min(N - m);
        if f != N_W && f != 2 * N_W {
            // round-off: the sampled cosines' arguments reach ~100 rad, so each sample carries
            // ~100·ε ≈ 2e-14 error, averaged down by the 1/N normalisation to ~1e-15
            assert!(z.norm() <= 1e-14, "bin {m}: {z}");
        }
    }
}

#[test]
fn a_subharmonic_does_not_leak_into_tracked_bins() {
    // wavenumber (1 + 3/8) Ω_w: bin 11, between harmonics 1 (bin 8) and 2 (bin 16)
    let u = profile(0.0, &[(1.0, 1.0, 0.0), (11.0 / 8.0, 0.3, 0.4)]);
    let mut an = Analyser::new(N, N_W).unwrap();
    let res = an.analyse(&u, 4).unwrap();
    assert!((res.harmonics[0].amplitude - 1.0).abs() <= 1e-12);
    for h in &res.harmonics[1..] {
        assert!(h.amplitude <= 1e-14, "{h:?}");
    }
    // its variance 0.045 of 0.545 is reported as untracked
    let expected = 0.045 / 0.545;
    assert!((res.untracked_fraction - expected).abs() <= 1e-12 * expected);
}

#[test]
fn nyquist_harmonic_uses_the_cosine_convention() {
    // N_W = 8, N = 16: harmonic 1 sits at bin 8 = N/2; samples (−1)^i · A cos φ
    let u: Vec<f64> = (0..16)
        .map(|i| if i % 2 == 0 { -0.5 } else { 0.5 })
        .collect();
    let mut an = Analyser::new(16, 8).unwrap();
    let h = an.harmonics(&u, 1).unwrap()[0];
    assert!((h.amplitude - 0.5).abs() <= 1e-15);
    assert_eq!(h.phase, PI);
}

#[test]
fn amplitude_spectrum_matches_the_construction() {
    // mean 0.2, bin 8 (harmonic 1) amplitude 1, bin 13 amplitude 0.3, Nyquist cosine 0.05
    let mut u = profile(0.2, &[(1.0, 1.0, 0.4), (13.0 / 8.0, 0.3, -1.0)]);
    for (i, v) in u.iter_mut().enumerate() {
        *v += if i % 2 == 0 { 0.05 } else { -0.05 };
    }
    let mut an = Analyser::new(N, N_W).unwrap();
    let a = an.amplitude_spectrum(&u).unwrap();
    assert_eq!(a.len(), N / 2 + 1);
    for (m, expected) in [
        (0, 0.2),
        (8, 1.0),
        (13, 0.3),
        (N / 2, 0.05),
        (5, 0.0),
        (200, 0.0),
    ] {
        // round-off as in every_other_bin_is_at_round_off
        assert!(
            (a[m] - expected).abs() <= 1e-14,
            "bin {m}: {} vs {expected}",
            a[m]
        );
    }
}

#[test]
fn wavenumbers_of_the_bins() {
    let k = wavenumbers(N, dx());
    assert_eq!(k.len(), N / 2 + 1);
    // bin N_W is the base wavenumber 2π/λ; the last is the Nyquist wavenumber π/Δx
    assert!((k[N_W] - TAU / WAVELENGTH).abs() <= 1e-14 * k[N_W]);
    assert!((k[N / 2] - PI / dx()).abs() <= 1e-14 * k[N / 2]);
    assert!(wavenumbers(0, 1.0).is_empty());
}

#[test]
fn bad_input_is_an_error() {
    assert!(matches!(
        Analyser::new(10, 3),
        Err(SpectrumError::NotDivisible { .. })
    ));
    assert!(matches!(
        Analyser::new(0, 1),
        Err(SpectrumError::NotDivisible { .. })
    ));
    let mut an = Analyser::new(16, 2).unwrap();
    assert_eq!(an.max_harmonics(), 4);
    assert!(matches!(
        an.harmonics(&[0.0; 16], 5),
        Err(SpectrumError::TooManyHarmonics { max: 4, .. })
    ));
    assert!(matches!(
        an.harmonics(&[0.0; 15], 2),
        Err(SpectrumError::LengthMismatch { .. })
    ));
    let mut bad = [0.0; 16];
    bad[3] = f64::NAN;
    assert!(matches!(
        an.harmonics(&bad, 2),
        Err(SpectrumError::NonFinite { index: 3, .. })
    ));
    let flat = an.analyse(&[1.0; 16], 2).unwrap();
    assert_eq!(flat.untracked_fraction, 0.0);
}

#[test]
fn tracker_reports_the_geometric_cascade() {
    // road after k passes: A_1 = 0.8^k · 0.01, φ_1 = 0.3 + 0.5 k (wrapping past π);
    // A_2 = 1.1^k · 0.002, φ_2 = −0.2 − 0.9 k
    let mut an = Analyser::new(N, N_W).unwrap();
    let mut tr = Tracker::new(2);
    let passes = 12;
    for k in 0..=passes {
        let kf = k as f64;
        let u = profile(
            0.0,
            &[
                (1.0, 0.01 * 0.8f64.powi(k), 0.3 + 0.5 * kf),
                (2.0, 0.002 * 1.1f64.powi(k), -0.2 - 0.9 * kf),
            ],
        );
        tr.record(&mut an, &u).unwrap();
    }
    assert_eq!(tr.passes(), passes as usize);
    for (j, (v, de)) in [(1, (0.8, 0.5)), (2, (1.1, -0.9))] {
        for pc in tr.per_pass(j).unwrap() {
            // amplitudes recovered to ~1e-15 relative at these sizes: 1e-11 on their ratio
            assert!((pc.v - v).abs() <= 1e-11 * v, "j={j}: {pc:?}");
            assert!((pc.delta_eps - de).abs() <= 1e-11, "j={j}: {pc:?}");
        }
    }
    let table = tr.amplitude_table().unwrap();
    assert_eq!(table.len(), passes as usize + 1);
    assert!((table[0][0] - 1.0).abs() <= 1e-15);
    assert!((table[5][1] - 0.2 * 1.1f64.powi(5)).abs() <= 1e-12 * table[5][1]);
    assert!(matches!(
        tr.per_pass(3),
        Err(SpectrumError::NoSuchHarmonic {
            harmonic: 3,
            count: 2
        })
    ));
    assert!(matches!(
        Tracker::new(1).amplitude_table(),
        Err(SpectrumError::NoBaseAmplitude { .. })
    ));
    assert!(tr.push(vec![]).is_err());
}

proptest! {
    #[test]
    fn shifting_the_profile_shifts_phases_by_j_omega_shift(
        shift_samples in 1usize..N,
        a1 in 0.1f64..1.0, p1 in -3.0f64..3.0,
        a3 in 0.1f64..1.0, p3 in -3.0f64..3.0,
    ) {
        // u(x + s) = Σ A_j cos(j Ω_w x + φ_j + j Ω_w s): rotating the samples by s = shift·Δx
        // advances every phase by j Ω_w s
        let u = profile(0.0, &[(1.0, a1, p1), (3.0, a3, p3)]);
        let mut shifted = u.clone();
        shifted.rotate_left(shift_samples);
        let mut an = Analyser::new(N, N_W).unwrap();
        let h0 = an.harmonics(&u, 3).unwrap();
        let h1 = an.harmonics(&shifted, 3).unwrap();
        let s = shift_samples as f64 * dx();
        let omega = TAU / WAVELENGTH;
        for j in [1usize, 3] {
            let expected = h0[j - 1].phase + j as f64 * omega * s;
            // phases of O(0.1..1) amplitudes to round-off; 1e-12 rad with margin
            prop_assert!(phase_err(h1[j - 1].phase, expected) <= 1e-12);
            prop_assert!((h1[j - 1].amplitude - h0[j - 1].amplitude).abs() <= 1e-13);
        }
    }
}

proptest! {
    #[test]
    fn parseval_and_the_untracked_split(
        u in prop::collection::vec(-1.0f64..1.0, 24..=24),
        count in 0usize..=4,
    ) {
        // 24 samples, 3 ring wavelengths: harmonics 1..=4 are bins 3, 6, 9, 12 (12 = Nyquist)
        let mut an = Analyser::new(24, 3).unwrap();
        let res = an.analyse(&u, count).unwrap();
        let mean = u.iter().sum::<f64>() / 24.0;
        let var = u.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / 24.0;
        // Parseval, to round-off of 24-term sums of O(1) values
        prop_assert!((res.mean - mean).abs() <= 1e-15 * 24.0);
        prop_assert!((res.variance - var).abs() <= 1e-14 * (1.0 + var));
        // tracked variance: A_j²/2 per harmonic, A²(=|c|²) at the Nyquist bin
        let tracked: f64 = res
            .harmonics
            .iter()
            .enumerate()
            .map(|(j, h)| if j + 1 == 4 { h.amplitude.powi(2) } else { h.amplitude.powi(2) / 2.0 })
            .sum();
        prop_assert!((res.untracked_variance + tracked - res.variance).abs() <= 1e-14 * (1.0 + var));
    }
}
