//! The slope limit: every periodic drop within `Δx·tan_max` (+1e-12 relative) afterwards, the
//! mean kept to round-off, `Σ(u − ū)²` lowered (the termination argument), a road already within
//! the limit untouched bit for bit, and the two-sample ring's closed form.

use proptest::prelude::*;
use rand_chacha::ChaCha20Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};
use washboard_road::slope::max_drop;
use washboard_road::{RoadError, limit_slope, limit_slope_with};

const DX: f64 = 0.01;
const TAN_MAX: f64 = 0.5;
/// The limit drop Δx·tan_max [m].
const H: f64 = DX * TAN_MAX;

fn uniform(rng: &mut ChaCha20Rng) -> f64 {
    2.0 * ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64) - 1.0
}

fn mean(u: &[f64]) -> f64 {
    u.iter().sum::<f64>() / u.len() as f64
}

fn rms(u: &[f64]) -> f64 {
    let m = mean(u);
    (u.iter().map(|v| (v - m).powi(2)).sum::<f64>() / u.len() as f64).sqrt()
}

fn variance_sum(u: &[f64]) -> f64 {
    let m = mean(u);
    u.iter().map(|v| (v - m).powi(2)).sum()
}

/// Checks the post-conditions against the road before.
fn check_limited(before: &[f64], after: &[f64]) {
    // the limit, with the documented tolerance (max|u| ≪ 1100 h here)
    let worst = max_drop(after);
    assert!(worst <= H * (1.0 + 1e-12), "drop {worst:e} > {H:e}");
    // mean: each transfer rounds two additions by half an ulp of |u| ≲ 4h; the sum drifts by at
    // most moves·ε·4h, far below 1e-12 of the RMS for the runs here
    let drift = (mean(after) - mean(before)).abs();
    assert!(drift <= 1e-12 * rms(before), "mean drift {drift:e}");
    // the Lyapunov function of the termination argument went down, and no value left the range
    assert!(variance_sum(after) < variance_sum(before));
    let (lo, hi) = before
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    assert!(after.iter().all(|&v| v >= lo - 1e-15 && v <= hi + 1e-15));
}

#[test]
fn random_rough_roads_end_within_the_limit() {
    for seed in 0..6u64 {
        let mut rng = ChaCha20Rng::seed_from_u64(seed);
        let n = 128 + 97 * seed as usize;
        // white noise of ±3 h: most pairs violate the limit
        let before: Vec<f64> = (0..n).map(|_| 3.0 * H * uniform(&mut rng)).collect();
        let mut u = before.clone();
        let report = limit_slope(&mut u, DX, TAN_MAX).unwrap();
        assert!(report.moves > 0 && report.sweeps >= 2, "{report:?}");
        check_limited(&before, &u);
    }
}

#[test]
fn spikes_and_steps_on_a_smooth_road() {
    let n = 400;
    let smooth = |i: usize| 0.3 * H * (i as f64 * 0.05).sin();
    let mut before: Vec<f64> = (0..n).map(smooth).collect();
    before[50] += 20.0 * H; // a stone
    before[200] -= 15.0 * H; // a pothole
    for v in &mut before[300..320] {
        *v += 6.0 * H; // a kerb
    }
    let mut u = before.clone();
    let report = limit_slope(&mut u, DX, TAN_MAX).unwrap();
    assert!(report.moves > 0);
    check_limited(&before, &u);
    // far from the disturbances the road is untouched (the avalanches are local)
    assert!((120..150).all(|i| u[i].to_bits() == before[i].to_bits()));
}

#[test]
fn a_road_within_the_limit_is_left_bit_identical() {
    let n = 333;
    let mut rng = ChaCha20Rng::seed_from_u64(42);
    // a sinusoid of slope 0.6·tan_max plus noise of ±0.1 h: every drop below 0.8 h
    let before: Vec<f64> = (0..n)
        .map(|i| {
            let k = std::f64::consts::TAU * 3.0 / (n as f64 * DX);
            0.6 * TAN_MAX / k * (k * i as f64 * DX).sin() + 0.05 * H * uniform(&mut rng)
        })
        .collect();
    assert!(max_drop(&before) < H);
    let mut u = before.clone();
    let report = limit_slope(&mut u, DX, TAN_MAX).unwrap();
    assert_eq!((report.sweeps, report.moves), (1, 0));
    assert!(
        u.iter()
            .zip(&before)
            .all(|(a, b)| a.to_bits() == b.to_bits())
    );
}

#[test]
fn two_samples_meet_the_closed_form() {
    // n = 2: one pair (counted twice by periodicity); the limited pair keeps its mean m and ends
    // exactly at the limit: u = m ± h/2
    let (a, b) = (0.03, -0.01);
    let mut u = [a, b];
    limit_slope(&mut u, DX, TAN_MAX).unwrap();
    let m = 0.5 * (a + b);
    // two roundings of values ≲ 0.03: a few ulps
    assert!((u[0] - (m + 0.5 * H)).abs() <= 1e-17);
    assert!((u[1] - (m - 0.5 * H)).abs() <= 1e-17);
}

#[test]
fn the_sweep_bound_returns_an_error() {
    let mut rng = ChaCha20Rng::seed_from_u64(7);
    let mut u: Vec<f64> = (0..200).map(|_| 5.0 * H * uniform(&mut rng)).collect();
    assert!(matches!(
        limit_slope_with(&mut u, DX, TAN_MAX, 1),
        Err(RoadError::NoConvergence { limit: 1, .. })
    ));
}

#[test]
fn rejects_bad_input_and_leaves_the_samples() {
    let before = vec![0.0, 1.0, -1.0, 0.5];
    let mut u = before.clone();
    for (dx, tan) in [
        (0.0, 0.5),
        (-0.01, 0.5),
        (f64::NAN, 0.5),
        (DX, 0.0),
        (DX, -1.0),
        (DX, f64::INFINITY),
        (1e-300, 1e-300),
    ] {
        assert!(matches!(
            limit_slope(&mut u, dx, tan),
            Err(RoadError::InvalidParameter { .. })
        ));
    }
    assert!(limit_slope_with(&mut u, DX, TAN_MAX, 0).is_err());
    assert!(matches!(
        limit_slope(&mut [], DX, TAN_MAX),
        Err(RoadError::TooFewSamples { .. })
    ));
    u[2] = f64::NAN;
    assert!(matches!(
        limit_slope(&mut u, DX, TAN_MAX),
        Err(RoadError::NonFinite { index: 2, .. })
    ));
    u[2] = before[2];
    assert_eq!(u, before);
}

proptest! {
    /// Any road of up to 300 samples within ±10 h: within the limit afterwards, mean kept.
    #[test]
    fn any_road_is_limited(u0 in prop::collection::vec(-10.0 * H..10.0 * H, 2..300)) {
        let mut u = u0.clone();
        let report = limit_slope(&mut u, DX, TAN_MAX).unwrap();
        prop_assert!(max_drop(&u) <= H * (1.0 + 1e-12));
        // the RMS can be 0 (a flat road): bound the drift by ε-scale absolute too
        let drift = (mean(&u) - mean(&u0)).abs();
        prop_assert!(drift <= 1e-12 * rms(&u0) + 1e-18);
        if report.moves == 0 {
            prop_assert!(u.iter().zip(&u0).all(|(a, b)| a.to_bits() == b.to_bits()));
        }
    }
}
