//! The contact-patch filter against the analytic moving average
//! `(1/a) ∫_{x−a/2}^{x+a/2} cos(kξ + φ) dξ = [sin(k(x + a/2) + φ) − sin(k(x − a/2) + φ)]/(k a)`.

use proptest::prelude::*;
use std::f64::consts::{PI, TAU};
use washboard_road::ContactPatch;

/// Exact moving average of `cos(kx + φ)` over `[x − a/2, x + a/2]` (antiderivative of cos).
fn averaged_cosine(k: f64, phase: f64, a: f64, x: f64) -> f64 {
    if k == 0.0 {
        return phase.cos();
    }
    ((k * (x + 0.5 * a) + phase).sin() - (k * (x - 0.5 * a) + phase).sin()) / (k * a)
}

const N: usize = 240;
const DX: f64 = 0.05;

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn moving_average_of_a_cosine() {
    let ring = N as f64 * DX;
    for (m, a) in [(1usize, 0.3), (7, 0.13), (40, 0.5), (3, ring * 0.9)] {
        let k = TAU * m as f64 / ring;
        let phase = 0.7;
        let mut u: Vec<f64> = (0..N).map(|i| (k * i as f64 * DX + phase).cos()).collect();
        let patch = ContactPatch::new(N, DX, a).unwrap();
        patch.apply(&mut u).unwrap();
        let exact: Vec<f64> = (0..N)
            .map(|i| averaged_cosine(k, phase, a, i as f64 * DX))
            .collect();
        // FFT round-off ~ ε log2 N on unit amplitude: 1e-13 leaves a factor > 10 of margin
        let err = max_abs_diff(&u, &exact);
        assert!(err <= 1e-13, "m = {m}, a = {a}: error {err}");
    }
}

#[test]
fn moving_average_of_a_sum_of_cosines_including_mean_and_nyquist() {
    let ring = N as f64 * DX;
    // (bin, amplitude, phase); bin N/2 is the Nyquist cosine cos(π x/Δx) (its phase must be 0 or π:
    // a sine there vanishes at the samples)
    let terms = [
        (0usize, 0.4, 0.0),
        (2, 1.0, 0.3),
        (11, 0.5, -1.2),
        (57, 0.25, 2.0),
        (N / 2, 0.1, PI),
    ];
    let a = 0.17;
    let k_of = |m: usize| TAU * m as f64 / ring;
    let mut u: Vec<f64> = (0..N)
        .map(|i| {
            terms
                .iter()
                .map(|&(m, amp, ph)| amp * (k_of(m) * i as f64 * DX + ph).cos())
                .sum()
        })
        .collect();
    ContactPatch::new(N, DX, a).unwrap().apply(&mut u).unwrap();
    let exact: Vec<f64> = (0..N)
        .map(|i| {
            let x = i as f64 * DX;
            terms
                .iter()
                .map(|&(m, amp, ph)| amp * averaged_cosine(k_of(m), ph, a, x))
                .sum()
        })
        .collect();
    // sum of amplitudes ≈ 2.25: round-off bound 1e-13 scaled by it
    let err = max_abs_diff(&u, &exact);
    assert!(err <= 2.25e-13, "error {err}");
}

/// Composite Simpson rule of `f` over [lo, hi] with `m` (even) subintervals.
fn simpson(f: impl Fn(f64) -> f64, lo: f64, hi: f64, m: usize) -> f64 {
    let h = (hi - lo) / m as f64;
    let inner: f64 = (1..m)
        .map(|i| f(lo + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
        .sum();
    (f(lo) + f(hi) + inner) * h / 3.0
}

#[test]
fn moving_average_of_a_smooth_non_harmonic_profile() {
    // u = exp(cos(Ωx)) has every harmonic (Bessel I_m(1) amplitudes), decaying super-
    // exponentially: at 40 samples per wavelength the aliasing error is ~I_40(1) ~ 1e-60, so the
    // FFT filter must match the true moving average, computed here by quadrature of the function
    let (n_w, per) = (3usize, 40usize);
    let lambda = 0.8;
    let (n, dx) = (n_w * per, lambda / per as f64);
    let omega = TAU / lambda;
    let f = |x: f64| (omega * x).cos().exp();
    let a = 0.37 * lambda;
    let mut u: Vec<f64> = (0..n).map(|i| f(i as f64 * dx)).collect();
    ContactPatch::new(n, dx, a).unwrap().apply(&mut u).unwrap();
    for (i, v) in u.iter().enumerate() {
        let x = i as f64 * dx;
        // Simpson with 2000 panels: mean error h⁴·max|f⁗|/180 with h = a/2000 ≈ 1.5e-4 m and
        // |f⁗| ≲ 10·Ω⁴·e ≈ 1e5, i.e. ≲ 3e-13; 1e-11 relative leaves room for round-off
        let exact = simpson(f, x - a / 2.0, x + a / 2.0, 2000) / a;
        assert!(
            (v - exact).abs() <= 1e-11 * exact,
            "x = {x}: {v} vs {exact}"
        );
    }
}

#[test]
fn a_patch_as_long_as_the_ring_leaves_the_mean() {
    // averaging over one full period gives the mean everywhere (exact for any periodic profile)
    let mut u: Vec<f64> = (0..N).map(|i| ((i * 37) % 11) as f64 - 3.0).collect();
    let mean = u.iter().sum::<f64>() / N as f64;
    ContactPatch::new(N, DX, N as f64 * DX)
        .unwrap()
        .apply(&mut u)
        .unwrap();
    // sin(π m') evaluates to ~1e-16·m', amplitudes O(5): 1e-12 absolute is round-off
    assert!(u.iter().all(|v| (v - mean).abs() <= 1e-12), "{u:?}");
}

#[test]
fn rejects_bad_input() {
    assert!(ContactPatch::new(0, DX, 0.1).is_err());
    assert!(ContactPatch::new(N, 0.0, 0.1).is_err());
    assert!(ContactPatch::new(N, DX, -0.1).is_err());
    assert!(ContactPatch::new(N, DX, f64::NAN).is_err());
    let patch = ContactPatch::new(N, DX, 0.1).unwrap();
    assert!(patch.apply(&mut [0.0; 3]).is_err());
}

proptest! {
    #[test]
    fn zero_length_is_exactly_the_identity(u in prop::collection::vec(-1e3f64..1e3, 1..200)) {
        let patch = ContactPatch::new(u.len(), 0.01, 0.0).unwrap();
        prop_assert!(patch.is_identity());
        let mut v = u.clone();
        patch.apply(&mut v).unwrap();
        prop_assert_eq!(v, u);
    }

    #[test]
    fn the_filter_conserves_the_total(
        u in prop::collection::vec(-1.0f64..1.0, 3..300),
        a in 0.0f64..2.0,
    ) {
        // bin 0 has factor sinc(0) = 1: the ring's total load (or volume) is unchanged
        let mut v = u.clone();
        ContactPatch::new(u.len(), 0.01, a).unwrap().apply(&mut v).unwrap();
        let (s0, s1): (f64, f64) = (u.iter().sum(), v.iter().sum());
        // round-off of N-term sums of O(1) values
        prop_assert!((s0 - s1).abs() <= 1e-12 * u.len() as f64);
    }
}
