//! Relaxation against the heat kernel: each ring mode decays by exactly `exp(−D k²)`, the mean is
//! kept, `D = 0` is the identity bit for bit, and relaxations compose (`D₁` then `D₂` is
//! `D₁ + D₂`).

use rand_chacha::ChaCha20Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};
use std::f64::consts::{PI, TAU};
use washboard_road::{Relaxation, RoadError, mode_wavenumber};

const N: usize = 256;
const DX: f64 = 0.01;

fn uniform(rng: &mut ChaCha20Rng) -> f64 {
    // 53 random bits in [−1, 1)
    2.0 * ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64) - 1.0
}

fn rough_road(seed: u64, n: usize, mean: f64, amplitude: f64) -> Vec<f64> {
    let mut rng = ChaCha20Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| mean + amplitude * uniform(&mut rng))
        .collect()
}

fn mean(u: &[f64]) -> f64 {
    u.iter().sum::<f64>() / u.len() as f64
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn a_single_mode_decays_by_the_heat_kernel_factor_per_call() {
    let ring = N as f64 * DX;
    let mut relax = Relaxation::new(N, DX).unwrap();
    let amplitude = 1e-3;
    for (j, phase) in [(1usize, 0.0), (5, 0.7), (37, -2.1), (127, 1.3)] {
        let k = TAU * j as f64 / ring;
        // D k² = 0.4 per call: three calls leave e^(−1.2) ≈ 0.3 of the amplitude, well above
        // round-off
        let d = 0.4 / (k * k);
        let offset = 2.0 * amplitude;
        let mut u: Vec<f64> = (0..N)
            .map(|i| offset + amplitude * (k * i as f64 * DX + phase).cos())
            .collect();
        for calls in 1..=3 {
            relax.apply(&mut u, d).unwrap();
            let a = amplitude * (-0.4 * calls as f64).exp();
            let exact: Vec<f64> = (0..N)
                .map(|i| offset + a * (k * i as f64 * DX + phase).cos())
                .collect();
            // FFT round-off ~ ε log₂N · (|offset| + amplitude) ≈ 2e-16·8·3e-3 ≈ 5e-18, i.e.
            // ~1e-14 of the decayed amplitude: 1e-12 relative leaves a factor 100
            let err = max_abs_diff(&u, &exact);
            assert!(err <= 1e-12 * a, "j = {j}, call {calls}: error {err:e}");
        }
    }
}

#[test]
fn the_nyquist_mode_decays_by_its_own_factor() {
    // (−1)^i is cos(π x/Δx): factor exp(−D π²/Δx²)
    let mut relax = Relaxation::new(N, DX).unwrap();
    let k = PI / DX;
    let d = 0.5 / (k * k);
    let mut u: Vec<f64> = (0..N)
        .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
        .collect();
    relax.apply(&mut u, d).unwrap();
    let a = (-0.5f64).exp();
    for (i, v) in u.iter().enumerate() {
        let exact = if i % 2 == 0 { a } else { -a };
        // unit amplitude: FFT round-off ~1e-15
        assert!((v - exact).abs() <= 1e-13, "i = {i}: {v} vs {exact}");
    }
    // and the wavenumber the engine uses for that bin is π/Δx
    assert!((mode_wavenumber(N / 2, N, DX) - k).abs() <= 1e-15 * k);
}

#[test]
fn a_large_diffusivity_leaves_the_mean_only() {
    // every mode but k = 0 is multiplied by exp(−D k²) ≤ exp(−1e3·(2π/L)²) = 0 in f64
    let mut u = rough_road(11, N, 0.3, 1e-2);
    let m = mean(&u);
    Relaxation::new(N, DX).unwrap().apply(&mut u, 1e3).unwrap();
    for v in &u {
        // the mean is re-added to an FFT of the fluctuations, whose round-off is ~ε·1e-2
        assert!((v - m).abs() <= 1e-15, "{v} vs mean {m}");
    }
}

#[test]
fn the_mean_is_conserved_to_round_off() {
    let mut relax = Relaxation::new(N, DX).unwrap();
    let mut u = rough_road(3, N, -0.05, 2e-3);
    let m0 = mean(&u);
    let rms = (u.iter().map(|v| (v - m0).powi(2)).sum::<f64>() / N as f64).sqrt();
    for (call, d) in [1e-6, 3e-5, 1e-4, 1e-6].into_iter().enumerate() {
        relax.apply(&mut u, d).unwrap();
        // round-off of the mean's subtraction and re-addition (ε|ū| ≈ 1e-17) and of the FFT
        // (≲ ε log₂N · rms): 1e-12 of the RMS is generous
        assert!(
            (mean(&u) - m0).abs() <= 1e-12 * rms,
            "call {call}: {} vs {m0}",
            mean(&u)
        );
    }
}

#[test]
fn zero_diffusivity_is_the_identity_bit_for_bit() {
    let mut relax = Relaxation::new(N, DX).unwrap();
    let before = rough_road(5, N, 0.1, 1.0);
    let mut u = before.clone();
    relax.apply(&mut u, 0.0).unwrap();
    assert!(
        u.iter()
            .zip(&before)
            .all(|(a, b)| a.to_bits() == b.to_bits())
    );
}

#[test]
fn relaxations_compose() {
    // exp(−D₁k²)·exp(−D₂k²) = exp(−(D₁ + D₂)k²): two calls equal one with the sum (this also
    // exercises the factor cache: D₁, D₂ and D₁ + D₂ in turn)
    let mut relax = Relaxation::new(N, DX).unwrap();
    let road = rough_road(7, N, 0.0, 1e-3);
    let (d1, d2) = (2e-6, 5e-6);
    let mut twice = road.clone();
    relax.apply(&mut twice, d1).unwrap();
    relax.apply(&mut twice, d2).unwrap();
    let mut once = road;
    relax.apply(&mut once, d1 + d2).unwrap();
    // three FFT round trips of a 1e-3 road: ~ε log₂N·1e-3 each
    let err = max_abs_diff(&twice, &once);
    assert!(err <= 1e-16, "error {err:e}");
}

#[test]
fn odd_and_tiny_rings() {
    // odd n (no Nyquist bin) and n = 1, 2: a mode still decays by its factor
    for n in [1usize, 2, 3, 45] {
        let mut relax = Relaxation::new(n, DX).unwrap();
        let j = n / 2;
        let k = mode_wavenumber(j, n, DX);
        let mut u: Vec<f64> = (0..n).map(|i| (k * i as f64 * DX).cos()).collect();
        let d = 1e-5;
        relax.apply(&mut u, d).unwrap();
        let f = (-d * k * k).exp();
        for (i, v) in u.iter().enumerate() {
            let exact = f * (k * i as f64 * DX).cos();
            assert!(
                (v - exact).abs() <= 1e-13,
                "n = {n}, i = {i}: {v} vs {exact}"
            );
        }
    }
}

#[test]
fn rejects_bad_input_and_leaves_the_samples() {
    assert!(matches!(
        Relaxation::new(0, DX),
        Err(RoadError::TooFewSamples { .. })
    ));
    for dx in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(Relaxation::new(N, dx).is_err());
    }
    let mut relax = Relaxation::new(N, DX).unwrap();
    let before = rough_road(9, N, 0.0, 1.0);
    let mut u = before.clone();
    for d in [-1e-6, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            relax.apply(&mut u, d),
            Err(RoadError::InvalidParameter { .. })
        ));
    }
    assert!(matches!(
        relax.apply(&mut u[..10], 1e-6),
        Err(RoadError::LengthMismatch { .. })
    ));
    u[17] = f64::NAN;
    assert!(matches!(
        relax.apply(&mut u, 1e-6),
        Err(RoadError::NonFinite { index: 17, .. })
    ));
    u[17] = before[17];
    assert!(
        u.iter()
            .zip(&before)
            .all(|(a, b)| a.to_bits() == b.to_bits())
    );
}
