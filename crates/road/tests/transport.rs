//! Exner transport against closed forms: a load mode `A cos(kx + φ)` moves the road by exactly
//! `κ (C_rr − τ) A k sin(kx + φ)`, a uniform load moves nothing, the mean is kept, a Gaussian
//! load bump moves the road by its exact derivative (forward for `C_rr > τ`), and transport +
//! relaxation in one call is "transport, then relax".

use rand_chacha::ChaCha20Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};
use std::f64::consts::{PI, TAU};
use washboard_road::{Relaxation, RoadError, Transport, mode_wavenumber, transport_factor};

const N: usize = 256;
const DX: f64 = 0.01;

/// κ (C_rr − τ) = 1e-9 · 0.1 = 1e-10 m²/N.
const LAW: Transport = Transport {
    mobility: 1e-9,
    rolling_resistance: 0.15,
    traction: 0.05,
};

fn uniform(rng: &mut ChaCha20Rng) -> f64 {
    2.0 * ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64) - 1.0
}

fn random(seed: u64, n: usize, mean: f64, amplitude: f64) -> Vec<f64> {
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

fn x(i: usize) -> f64 {
    i as f64 * DX
}

#[test]
fn a_load_mode_moves_the_road_by_the_exact_derivative() {
    let ring = N as f64 * DX;
    let c = LAW.flux_per_load();
    assert!((c - 1e-10).abs() <= 1e-25);
    let mut engine = Relaxation::new(N, DX).unwrap();
    // static load 3 kN with a dynamic mode of 200 N
    let (static_load, a) = (3000.0, 200.0);
    for (j, phase) in [(1usize, 0.3), (6, -1.0), (50, 2.2), (127, 0.9)] {
        let k = TAU * j as f64 / ring;
        let loads: Vec<f64> = (0..N)
            .map(|i| static_load + a * (k * x(i) + phase).cos())
            .collect();
        // Δu = −∂/∂x [c (N0 + A cos(kx + φ))] = c A k sin(kx + φ)
        let change = |i: usize| c * a * k * (k * x(i) + phase).sin();
        // on a flat zero road, on a settled (offset) road, and on a road carrying another mode
        // of comparable size (cross-talk of the packed transform)
        for (offset, road_amplitude) in [(0.0, 0.0), (-0.01, 0.0), (-0.01, c * a * k)] {
            let road = |i: usize| offset + road_amplitude * (TAU * 3.0 / ring * x(i)).cos();
            let mut u: Vec<f64> = (0..N).map(road).collect();
            engine
                .apply_with_transport(&mut u, 0.0, &LAW, &loads)
                .unwrap();
            let exact: Vec<f64> = (0..N).map(|i| road(i) + change(i)).collect();
            // round-off: the transform's ε log₂N, amplified at high k by the derivative up to
            // k_N/k = N/(2j) relative to the change (≈ 2e-16·8·128 ≈ 2e-13 for j = 1): 1e-12
            // of the change amplitude c A k, plus re-adding the offset, an ulp of it (the road's
            // own precision)
            let err = max_abs_diff(&u, &exact);
            assert!(
                err <= 1e-12 * (c * a * k) + 2.0 * f64::EPSILON * offset.abs(),
                "j = {j}, road {offset} + {road_amplitude:e}: error {err:e} of {:e}",
                c * a * k
            );
        }
    }
}

#[test]
fn a_uniform_load_moves_nothing() {
    let mut engine = Relaxation::new(N, DX).unwrap();
    let before = random(1, N, 0.02, 1e-3);
    let mut u = before.clone();
    engine
        .apply_with_transport(&mut u, 0.0, &LAW, &vec![4321.5; N])
        .unwrap();
    // a uniform flux has zero derivative: what remains is the round trip's round-off on the road,
    // ~ε log₂N ·(1e-3 + ε·0.02): 1e-13 of the road's size is a factor > 10 above it
    let err = max_abs_diff(&u, &before);
    assert!(err <= 1e-13 * 0.021, "error {err:e}");
}

#[test]
fn the_mean_is_conserved_every_call() {
    let mut engine = Relaxation::new(N, DX).unwrap();
    let mut u = random(2, N, -0.03, 1e-3);
    let m0 = mean(&u);
    let rms = (u.iter().map(|v| (v - m0).powi(2)).sum::<f64>() / N as f64).sqrt();
    for call in 0..5 {
        let loads = random(100 + call, N, 2500.0, 800.0);
        let d = if call % 2 == 0 { 0.0 } else { 1e-6 };
        engine
            .apply_with_transport(&mut u, d, &LAW, &loads)
            .unwrap();
        // the k = 0 factor is exactly 0 (transport) and 1 (relaxation); what is left is the
        // round-off of the mean's subtraction and of the transform: 1e-12 of the RMS
        let drift = (mean(&u) - m0).abs();
        assert!(drift <= 1e-12 * rms, "call {call}: drift {drift:e}");
    }
}

#[test]
fn the_nyquist_load_moves_nothing() {
    // (−1)^i has a sine derivative at π/Δx that vanishes at every sample: factor 0
    let mut engine = Relaxation::new(N, DX).unwrap();
    let loads: Vec<f64> = (0..N)
        .map(|i| 1000.0 + if i % 2 == 0 { 300.0 } else { -300.0 })
        .collect();
    let mut u = vec![0.0; N];
    engine
        .apply_with_transport(&mut u, 0.0, &LAW, &loads)
        .unwrap();
    // the change scale would be c·300·π/Δx ≈ 1e-5: round-off of that
    assert!(u.iter().all(|v| v.abs() <= 1e-12 * 1e-5), "{u:?}");
}

#[test]
fn transport_with_relaxation_is_transport_then_relax() {
    let ring = N as f64 * DX;
    let c = LAW.flux_per_load();
    let (k1, k2) = (TAU * 4.0 / ring, TAU * 9.0 / ring);
    let (b, a, phase) = (2e-3, 500.0, 0.4);
    let d = 3e-5;
    let mut u: Vec<f64> = (0..N).map(|i| b * (k1 * x(i)).cos()).collect();
    let loads: Vec<f64> = (0..N)
        .map(|i| 2000.0 + a * (k2 * x(i) + phase).cos())
        .collect();
    let mut engine = Relaxation::new(N, DX).unwrap();
    let mut separate = u.clone();
    engine
        .apply_with_transport(&mut u, d, &LAW, &loads)
        .unwrap();
    // closed form: û ← e^(−Dk²)(û + Δû)
    for (i, v) in u.iter().enumerate() {
        let exact = (-d * k1 * k1).exp() * b * (k1 * x(i)).cos()
            + (-d * k2 * k2).exp() * c * a * k2 * (k2 * x(i) + phase).sin();
        // amplitudes ~2e-3: round-off ~ε log₂N·2e-3 ≈ 4e-18; 1e-12 relative of the sum
        assert!((v - exact).abs() <= 1e-12 * 2e-3, "i = {i}: {v} vs {exact}");
    }
    // and the two steps done one after the other agree
    engine
        .apply_with_transport(&mut separate, 0.0, &LAW, &loads)
        .unwrap();
    engine.apply(&mut separate, d).unwrap();
    assert!(max_abs_diff(&u, &separate) <= 1e-12 * 2e-3);
}

#[test]
fn a_load_bump_carries_material_forward() {
    // a Gaussian load bump: Δu = −c ∂N/∂x = c·peak·(x − x0)/w²·exp(−(x − x0)²/(2w²)), exact to
    // spectral accuracy (the bump is e^(−82) at the seam and its spectrum e^(−490) at the
    // Nyquist wavenumber, both far below round-off); for C_rr > τ material is eroded behind
    // the load and deposited ahead of it (it moves in +x)
    let ring = N as f64 * DX;
    let (x0, width, peak) = (0.5 * ring, 0.1, 1500.0);
    let bump = |x: f64| peak * (-0.5 * ((x - x0) / width).powi(2)).exp();
    let loads: Vec<f64> = (0..N).map(|i| 800.0 + bump(x(i))).collect();
    let mut u = vec![0.0; N];
    Relaxation::new(N, DX)
        .unwrap()
        .apply_with_transport(&mut u, 0.0, &LAW, &loads)
        .unwrap();
    let c = LAW.flux_per_load();
    // the largest change, c·peak/(w√e)
    let scale = c * peak / (width * 1f64.exp().sqrt());
    for (i, v) in u.iter().enumerate() {
        let exact = c * (x(i) - x0) / (width * width) * bump(x(i));
        // round-off ~ε log₂N of the change (the static load is taken out first): 1e-12
        assert!(
            (v - exact).abs() <= 1e-12 * scale,
            "i = {i}: {v:e} vs {exact:e}"
        );
    }
    let ahead = (N / 2 + 1..N / 2 + 30).all(|i| u[i] > 0.0);
    let behind = (N / 2 - 30..N / 2).all(|i| u[i] < 0.0);
    assert!(ahead && behind, "deposited ahead, eroded behind");
}

#[test]
fn the_transfer_function_is_minus_i_k_and_zero_at_nyquist() {
    for j in 1..N / 2 {
        let k = mode_wavenumber(j, N, DX);
        let f = transport_factor(k, DX);
        assert_eq!((f.re, f.im), (0.0, -k));
        // Hermitian: a real load gives a real road
        assert_eq!(transport_factor(-k, DX), f.conj());
    }
    assert_eq!(transport_factor(0.0, DX).norm(), 0.0);
    let nyquist = mode_wavenumber(N / 2, N, DX);
    assert_eq!(transport_factor(nyquist, DX).norm(), 0.0);
    assert_eq!(transport_factor(PI / DX, DX).norm(), 0.0);
}

#[test]
fn nothing_moves_without_transport_or_relaxation() {
    let before = random(4, N, 0.0, 1e-3);
    let loads = random(5, N, 2000.0, 500.0);
    let mut engine = Relaxation::new(N, DX).unwrap();
    let idle = Transport {
        traction: LAW.rolling_resistance,
        ..LAW
    };
    let mut u = before.clone();
    engine
        .apply_with_transport(&mut u, 0.0, &idle, &loads)
        .unwrap();
    engine
        .apply_with_transport(&mut u, 0.0, &LAW, &vec![0.0; N])
        .unwrap();
    assert!(
        u.iter()
            .zip(&before)
            .all(|(a, b)| a.to_bits() == b.to_bits())
    );
}

#[test]
fn rejects_bad_input_and_leaves_the_samples() {
    let mut engine = Relaxation::new(N, DX).unwrap();
    let before = random(6, N, 0.0, 1e-3);
    let mut u = before.clone();
    let loads = vec![1000.0; N];
    for bad in [
        Transport {
            mobility: -1.0,
            ..LAW
        },
        Transport {
            mobility: f64::NAN,
            ..LAW
        },
        Transport {
            rolling_resistance: -0.1,
            ..LAW
        },
        Transport {
            traction: f64::INFINITY,
            ..LAW
        },
        Transport {
            mobility: 1e300,
            rolling_resistance: 1e300,
            traction: -1e300,
        },
    ] {
        assert!(matches!(
            engine.apply_with_transport(&mut u, 0.0, &bad, &loads),
            Err(RoadError::InvalidParameter { .. })
        ));
    }
    assert!(matches!(
        engine.apply_with_transport(&mut u, 0.0, &LAW, &loads[..5]),
        Err(RoadError::LengthMismatch { .. })
    ));
    let mut with_nan = loads.clone();
    with_nan[3] = f64::NAN;
    assert!(matches!(
        engine.apply_with_transport(&mut u, 0.0, &LAW, &with_nan),
        Err(RoadError::NonFinite { index: 3, .. })
    ));
    assert!(
        u.iter()
            .zip(&before)
            .all(|(a, b)| a.to_bits() == b.to_bits())
    );
}
