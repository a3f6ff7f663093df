//! Convergence of the periodic cubic spline on a harmonic road.
//!
//! Textbook expectation (de Boor, *A Practical Guide to Splines*, ch. V): the interpolating cubic
//! spline of a smooth periodic function converges as O(Δx⁴) in the value and O(Δx³) in the first
//! derivative.

use std::f64::consts::TAU;
use washboard_road::{HarmonicRoad, PeriodicCubicSpline, RoadProfile};

/// Max errors of u and u' (relative to û and û·Ω_w) over a dense grid, for `n` samples per
/// wavelength on a ring of `n_w` wavelengths.
fn max_errors(n: usize, n_w: usize) -> (f64, f64) {
    let road = HarmonicRoad {
        amplitude: 0.02,
        wavelength: 1.7,
        phase: 0.4,
    };
    let big_n = n * n_w;
    let h = road.wavelength / n as f64;
    let samples: Vec<f64> = (0..big_n).map(|i| road.elevation(i as f64 * h)).collect();
    let spline = PeriodicCubicSpline::new(&samples, h).unwrap();
    let (mut eu, mut ed) = (0.0f64, 0.0f64);
    // 37 points per interval (not a divisor-friendly number, so no point hits a special location),
    // and positions beyond one period to exercise wrapping.
    let m = 37 * big_n;
    for k in 0..=m {
        let x = -0.5 * spline.period() + 2.0 * spline.period() * k as f64 / m as f64;
        eu = eu.max((spline.elevation(x) - road.elevation(x)).abs());
        ed = ed.max((spline.slope(x) - road.slope(x)).abs());
    }
    (
        eu / road.amplitude,
        ed / (road.amplitude * road.wavenumber()),
    )
}

#[test]
fn value_converges_at_fourth_order_and_slope_at_third() {
    let ns = [16usize, 32, 64, 128];
    let errs: Vec<(f64, f64)> = ns.iter().map(|&n| max_errors(n, 3)).collect();
    for w in errs.windows(2) {
        let order_u = (w[0].0 / w[1].0).log2();
        let order_d = (w[0].1 / w[1].1).log2();
        eprintln!("orders: u {order_u:.3}, u' {order_d:.3}");
        // the brief's acceptance band: ±0.3 around the theoretical order
        assert!(
            (order_u - 4.0).abs() <= 0.3,
            "u order {order_u}, errors {errs:?}"
        );
        assert!(
            (order_d - 3.0).abs() <= 0.3,
            "u' order {order_d}, errors {errs:?}"
        );
    }
}

#[test]
fn error_at_256_samples_per_wavelength_matches_the_documented_size() {
    let (eu, ed) = max_errors(256, 2);
    eprintln!("256 samples/wavelength: relative error u {eu:.3e}, u' {ed:.3e}");
    let (eu64, ed64) = max_errors(64, 2);
    eprintln!("64 samples/wavelength: relative error u {eu64:.3e}, u' {ed64:.3e}");
    // Birkhoff & de Boor: the uniform cubic spline's leading error term at interval midpoints is
    // Δx⁴ u⁗/384, i.e. (Ω_w Δx)⁴/384 relative for a harmonic; the next term is O((Ω_w Δx)²) ≈ 6e-4
    // relative, so 1 % is a tight but safe band.
    let kh = TAU / 256.0;
    let expected = kh.powi(4) / 384.0;
    assert!(
        (eu - expected).abs() <= 1e-2 * expected,
        "u error {eu} vs {expected}"
    );
    // slope: the general bound (1/24) Δx³ max|u⁗| (de Boor, ch. V) relative to û Ω_w
    assert!(ed <= kh.powi(3) / 24.0, "u' error {ed}");
}

#[test]
fn curvature_matches_the_harmonic_at_second_order() {
    let road = HarmonicRoad {
        amplitude: 1.0,
        wavelength: 1.0,
        phase: 0.0,
    };
    let n = 128;
    let h = 1.0 / n as f64;
    let samples: Vec<f64> = (0..n).map(|i| road.elevation(i as f64 * h)).collect();
    let spline = PeriodicCubicSpline::new(&samples, h).unwrap();
    let k2 = road.wavenumber().powi(2);
    let mut e = 0.0f64;
    for k in 0..(n * 13) {
        let x = k as f64 / (n * 13) as f64;
        e = e.max((spline.curvature(x) + k2 * road.elevation(x)).abs() / k2);
    }
    // curvature error O((Ω Δx)²); (Ω Δx)² ≈ 2.4e-3, the constant is < 1/12 + margin
    assert!(
        e <= (road.wavenumber() * h).powi(2) / 6.0,
        "curvature error {e}"
    );
}

mod properties {
    use proptest::prelude::*;
    use washboard_road::{PeriodicCubicSpline, RoadProfile};

    fn samples() -> impl Strategy<Value = Vec<f64>> {
        prop::collection::vec(-1.0f64..1.0, 3..64)
    }

    proptest! {
        #[test]
        fn interpolates_its_samples(u in samples(), h in 0.01f64..2.0) {
            let s = PeriodicCubicSpline::new(&u, h).unwrap();
            for (i, &ui) in u.iter().enumerate() {
                // x = i·h may land at the end of interval i−1: the cubic there sums to u_i up to
                // round-off of terms of size ≲ max|u|·(a few)
                prop_assert!((s.elevation(i as f64 * h) - ui).abs() <= 1e-12);
            }
        }

        #[test]
        fn slope_is_the_derivative_of_elevation(u in samples(), t in 0.0f64..1.0) {
            let h = 0.1;
            let s = PeriodicCubicSpline::new(&u, h).unwrap();
            let x = t * s.period();
            let e = 1e-5 * h;
            let fd = (s.elevation(x + e) - s.elevation(x - e)) / (2.0 * e);
            // central difference: truncation e²·max|u'''|/6 with |u'''| ≲ 6·max|d| ~ 1e4 (O(1) data
            // at Δx = 0.1), i.e. ~1e-9, plus round-off ε·max|u|/e ~ 2e-10; a knot inside
            // [x−e, x+e] only changes u''' there, not u'. 1e-7 absolute on slopes of O(10).
            prop_assert!((fd - s.slope(x)).abs() <= 1e-7, "{} vs {}", fd, s.slope(x));
        }

        #[test]
        fn rotating_the_samples_shifts_the_spline(u in samples(), shift in 0usize..64, t in 0.0f64..1.0) {
            let h = 0.25;
            let shift = shift % u.len();
            let mut r = u.clone();
            r.rotate_left(shift);
            let (s, sr) = (PeriodicCubicSpline::new(&u, h).unwrap(), PeriodicCubicSpline::new(&r, h).unwrap());
            let x = t * s.period();
            let xs = x + shift as f64 * h;
            // the same interpolant (unique periodic spline), evaluated through a different wrap
            prop_assert!((sr.elevation(x) - s.elevation(xs)).abs() <= 1e-12);
            prop_assert!((sr.slope(x) - s.slope(xs)).abs() <= 1e-10);
        }

        #[test]
        fn constants_are_reproduced_exactly(c in -1e3f64..1e3, n in 3usize..50) {
            let s = PeriodicCubicSpline::new(&vec![c; n], 0.3).unwrap();
            // zero right-hand side gives M = 0 exactly, so b = c = d = 0
            for &[a, b, cc, d] in s.coefficients() {
                prop_assert_eq!((a, b, cc, d), (c, 0.0, 0.0, 0.0));
            }
        }
    }

    #[test]
    fn evaluation_wraps_periodically() {
        let u = [0.0, 1.0, 0.5, -0.25, 0.1];
        let s = PeriodicCubicSpline::new(&u, 0.2).unwrap();
        for x in [0.03, 0.37, 0.9] {
            for k in [-3.0, -1.0, 1.0, 1000.0] {
                let xk = x + k * s.period();
                // fmod is exact; the shifted x itself carries ~|k|·L·ε rounding, times slope O(10)
                let tol = 1e-13 * (1.0 + k.abs());
                assert!(
                    (s.elevation(xk) - s.elevation(x)).abs() <= tol,
                    "x={x}, k={k}"
                );
            }
        }
        assert!(s.elevation(f64::NAN).is_nan());
        assert!(s.slope(f64::INFINITY).is_nan());
    }
}

/// The one-lookup evaluations give the single evaluations' bits, on and off the ring (several
/// laps ahead and behind).
#[test]
fn one_lookup_evaluations_are_the_single_ones() {
    let h = TAU / 64.0;
    let samples: Vec<f64> = (0..256)
        .map(|i| (i as f64 * h).sin() + 0.1 * (3.0 * i as f64 * h).cos())
        .collect();
    let spline = PeriodicCubicSpline::new(&samples, h).unwrap();
    let bits = |v: f64| v.to_bits();
    for k in 0..20_000 {
        let x = -3.0 * spline.period() + k as f64 * 0.002_718_281_828 * spline.period();
        let (u, s, c) = spline.elevation_slope_curvature(x);
        let (u2, s2) = spline.elevation_and_slope(x);
        assert_eq!(bits(u), bits(spline.elevation(x)), "x = {x}");
        assert_eq!(bits(s), bits(spline.slope(x)), "x = {x}");
        assert_eq!(bits(c), bits(spline.curvature(x)), "x = {x}");
        assert_eq!((bits(u2), bits(s2)), (bits(u), bits(s)), "x = {x}");
    }
}
