//! The rigid-wheel envelope against the closed forms of a sinusoid `u = A cos(kx)`: the crest is
//! touched at the crest, a trough is touched when `A k² R ≤ 1` and bridged (two symmetric
//! contacts, the tangent point found by bisection on the continuous formula) when `A k² R > 1`;
//! everywhere, the grid maximum is within its `O(Δx²)` bound of the continuous maximum. Loads
//! moved to the contact keep their total.

use rand_chacha::ChaCha20Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};
use std::f64::consts::TAU;
use washboard_road::{RigidWheel, RoadError, deposit_at_contact};

/// 2 wavelengths of 0.64 m, 256 samples each: Δx = 2.5 mm, crests at i = 0, 256, troughs at
/// i = 128, 384 (on samples).
const PER: usize = 256;
const N: usize = 2 * PER;
const LAMBDA: f64 = 0.64;
const DX: f64 = LAMBDA / PER as f64;
const R: f64 = 0.1;

fn k() -> f64 {
    TAU / LAMBDA
}

fn sinusoid(a: f64) -> Vec<f64> {
    (0..N).map(|i| a * (k() * i as f64 * DX).cos()).collect()
}

/// `f(s) = u(x + s) − R + √(R² − s²)` for the continuous sinusoid.
fn lift(a: f64, x: f64, s: f64) -> f64 {
    a * (k() * (x + s)).cos() - R + (R * R - s * s).sqrt()
}

/// `f'(s)`.
fn lift_slope(a: f64, x: f64, s: f64) -> f64 {
    -a * k() * (k() * (x + s)).sin() - s / (R * R - s * s).sqrt()
}

/// The root of a decreasing `g` on `(lo, hi)` with `g(lo) > 0 > g(hi)`, by bisection to the
/// resolution of f64.
fn bisect(g: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid == lo || mid == hi {
            break;
        }
        if g(mid) > 0.0 { lo = mid } else { hi = mid }
    }
    0.5 * (lo + hi)
}

/// The grid error bound `½ (Δx/2)² max|f''|` over `|s − s*| ≤ Δx` (sampled finely; |f''| is
/// smooth there), with `f'' = −A k² cos(k(x + s)) − R²/(R² − s²)^{3/2}`.
fn grid_bound(a: f64, x: f64, s_star: f64) -> f64 {
    let curvature = (0..=20)
        .map(|m| s_star - DX + m as f64 * DX / 10.0)
        .filter(|s| s.abs() < R)
        .map(|s| (-a * k() * k() * (k() * (x + s)).cos() - R * R / (R * R - s * s).powf(1.5)).abs())
        .fold(0.0, f64::max);
    0.5 * (0.5 * DX).powi(2) * curvature * 1.1
}

#[test]
fn a_flat_road_is_its_own_envelope() {
    let wheel = RigidWheel::new(N, DX, R).unwrap();
    let u = vec![0.37; N];
    let env = wheel.envelope(&u).unwrap();
    // the sag is 0 exactly at s = 0 and positive elsewhere: y = u bit for bit, contact below
    assert!(
        env.elevation
            .iter()
            .all(|y| y.to_bits() == 0.37f64.to_bits())
    );
    assert!(env.contact.iter().enumerate().all(|(i, &c)| c == i));
    assert_eq!(wheel.half_width(), 40); // ⌊0.1/0.0025⌋
}

#[test]
fn the_crest_is_touched_at_the_crest() {
    // f(s) = A cos(ks) − sag(s) ≤ A = f(0), strictly for s ≠ 0, for any A and R
    let wheel = RigidWheel::new(N, DX, R).unwrap();
    for a in [0.01, 0.05, 0.3] {
        let u = sinusoid(a);
        let env = wheel.envelope(&u).unwrap();
        for crest in [0, PER] {
            assert_eq!(env.elevation[crest], u[crest]);
            assert_eq!(env.contact[crest], crest);
        }
    }
}

#[test]
fn a_trough_the_disc_fits_is_touched_at_the_trough() {
    // A k² R = 0.5 ≤ 1: A(1 − cos ks) ≤ A k² s²/2 < s²/(2R) < sag(s) for s ≠ 0, so f(0) = −A is
    // the maximum: exact on the grid (s = 0 is a grid point)
    let a = 0.5 / (k() * k() * R);
    let wheel = RigidWheel::new(N, DX, R).unwrap();
    let u = sinusoid(a);
    let env = wheel.envelope(&u).unwrap();
    for trough in [PER / 2, PER + PER / 2] {
        assert_eq!(env.elevation[trough], u[trough]);
        assert!((u[trough] + a).abs() <= 1e-16);
        assert_eq!(env.contact[trough], trough);
    }
}

#[test]
fn a_trough_too_narrow_is_bridged_at_the_tangent_points() {
    // A k² R = 1.5 > 1: f'(0⁺) > 0, so the disc rests on two symmetric points ±s*, the root of
    // f'(s) = A k sin(ks) − s/√(R² − s²) (unique on (0, R) since R < λ/2: f' = (s/√)(g − 1)
    // with g = A k sin(ks)√(R² − s²)/s decreasing)
    let a = 1.5 / (k() * k() * R);
    let wheel = RigidWheel::new(N, DX, R).unwrap();
    let u = sinusoid(a);
    let env = wheel.envelope(&u).unwrap();
    for trough in [PER / 2, PER + PER / 2] {
        let x = trough as f64 * DX;
        let s_star = bisect(|s| lift_slope(a, x, s), 1e-9, R * (1.0 - 1e-12));
        let exact = lift(a, x, s_star);
        let y = env.elevation[trough];
        assert!(y > -a + 1e-3, "bridged: {y} above the trough {}", -a);
        // the grid maximum is at most the continuous one (up to rounding of a few ulps), and at
        // least its value at the grid point nearest s*, within ½ (Δx/2)² max|f''| of it
        let bound = grid_bound(a, x, s_star);
        assert!(
            y <= exact + 1e-15,
            "{y} above the continuous maximum {exact}"
        );
        assert!(y >= exact - bound, "{y} vs {exact}, bound {bound:e}");
        // f is unimodal on each side: the grid maximiser is a grid neighbour of ±s*
        let offset = env.contact[trough] as f64 - trough as f64;
        let j = (s_star / DX).floor();
        assert!(
            [j, j + 1.0, -j, -j - 1.0].contains(&offset),
            "contact offset {offset}, s*/Δx = {}",
            s_star / DX
        );
        // and the grid values at +j and −j are equal (the symmetric contacts)
        let jj = offset.abs() as usize;
        let (front, back) = (u[trough + jj], u[trough - jj]);
        // the samples are cos(k·iΔx) with arguments up to k·NΔx = 4π: the argument's rounding
        // (ε·4π) times A k·… is a few ulps of A
        assert!((front - back).abs() <= 4.0 * f64::EPSILON * 4.0 * std::f64::consts::PI * a);
    }
}

#[test]
fn everywhere_the_grid_maximum_is_within_its_bound() {
    // A k² R = 0.8 < 1: f'' ≤ A k² − 1/R < 0, so f is concave at every position and its maximum
    // is the unique root of f', found by bisection on the continuous formula
    let a = 0.8 / (k() * k() * R);
    let wheel = RigidWheel::new(N, DX, R).unwrap();
    let u = sinusoid(a);
    let env = wheel.envelope(&u).unwrap();
    for (i, (&y, &under)) in env.elevation.iter().zip(&u).enumerate() {
        let x = i as f64 * DX;
        let edge = R * (1.0 - 1e-12);
        let s_star = bisect(|s| lift_slope(a, x, s), -edge, edge);
        let exact = lift(a, x, s_star);
        assert!(y <= exact + 1e-15, "i = {i}: {y} above {exact}");
        assert!(
            y >= exact - grid_bound(a, x, s_star),
            "i = {i}: {y} vs {exact}"
        );
        // the wheel never sits below the road under its centre
        assert!(y >= under);
    }
}

#[test]
fn loads_moved_to_the_contact_keep_their_total() {
    let mut rng = ChaCha20Rng::seed_from_u64(1);
    let n = 300;
    // integer loads: every partial sum is exact, so the totals are equal bit for bit
    let loads: Vec<f64> = (0..n).map(|_| -((rng.next_u64() % 5000) as f64)).collect();
    let contact: Vec<usize> = (0..n)
        .map(|_| (rng.next_u64() % n as u64) as usize)
        .collect();
    let mut out = vec![f64::NAN; n];
    deposit_at_contact(&contact, &loads, &mut out).unwrap();
    assert_eq!(out.iter().sum::<f64>(), loads.iter().sum::<f64>());
    // by hand
    let mut by_hand = vec![0.0; n];
    for (&c, &l) in contact.iter().zip(&loads) {
        by_hand[c] += l;
    }
    assert_eq!(out, by_hand);
    // a bridged trough's contacts: the total still holds (to the rounding of the sums)
    let a = 1.5 / (k() * k() * R);
    let env = RigidWheel::new(N, DX, R)
        .unwrap()
        .envelope(&sinusoid(a))
        .unwrap();
    let wheel_loads: Vec<f64> = (0..N).map(|i| -1000.0 - 100.0 * (i as f64).sin()).collect();
    let mut on_road = vec![0.0; N];
    deposit_at_contact(&env.contact, &wheel_loads, &mut on_road).unwrap();
    let (total, moved) = (wheel_loads.iter().sum::<f64>(), on_road.iter().sum::<f64>());
    // sums of 512 terms of ~1e3: rounding ≲ 512·ε·5e5
    assert!((total - moved).abs() <= 1e-12 * total.abs());
}

#[test]
fn rejects_bad_input() {
    for r in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            RigidWheel::new(N, DX, r),
            Err(RoadError::InvalidParameter { .. })
        ));
    }
    assert!(RigidWheel::new(0, DX, R).is_err());
    assert!(RigidWheel::new(N, 0.0, R).is_err());
    // 2⌊R/Δx⌋ + 1 ≤ n: R = 255.9 Δx fits 512 samples, R = 256 Δx does not
    assert!(RigidWheel::new(N, DX, 255.9 * DX).is_ok());
    assert!(RigidWheel::new(N, DX, 256.0 * DX).is_err());
    let wheel = RigidWheel::new(N, DX, R).unwrap();
    assert!(matches!(
        wheel.envelope(&[0.0; 3]),
        Err(RoadError::LengthMismatch { .. })
    ));
    let mut u = vec![0.0; N];
    u[9] = f64::NAN;
    assert!(matches!(
        wheel.envelope(&u),
        Err(RoadError::NonFinite { index: 9, .. })
    ));
    let mut out = vec![7.0; 3];
    assert!(matches!(
        deposit_at_contact(&[0, 3, 1], &[1.0; 3], &mut out),
        Err(RoadError::IndexOutOfRange { index: 3, .. })
    ));
    assert!(deposit_at_contact(&[0, 1], &[1.0; 3], &mut out).is_err());
    assert!(deposit_at_contact(&[0, 1, 2], &[1.0, f64::NAN, 1.0], &mut out).is_err());
    assert_eq!(out, [7.0; 3]);
}

#[test]
fn a_random_road_matches_the_definition_by_hand() {
    // y_c(x_i) = max_{|j| ≤ J} [u_{i+j mod n} − R + √(R² − (jΔx)²)], first maximiser in
    // increasing j, written out directly (across the seam and away from it)
    let mut rng = ChaCha20Rng::seed_from_u64(3);
    let (n, dx, r) = (97usize, 0.01, 0.137);
    let u: Vec<f64> = (0..n)
        .map(|_| 1e-2 * ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 - 0.5))
        .collect();
    let env = RigidWheel::new(n, dx, r).unwrap().envelope(&u).unwrap();
    let half = 13i64; // ⌊0.137/0.01⌋
    for i in 0..n {
        let (mut best, mut at) = (f64::NEG_INFINITY, 0);
        for j in -half..=half {
            let index = (i as i64 + j).rem_euclid(n as i64) as usize;
            let s = j as f64 * dx;
            // the sag in its cancellation-free form, as documented
            let value = u[index] - s * s / (r + (r * r - s * s).sqrt());
            if value > best {
                (best, at) = (value, index);
            }
        }
        assert_eq!(env.elevation[i], best, "i = {i}");
        assert_eq!(env.contact[i], at, "i = {i}");
    }
}

/// The continuous contact offset `s*` of a sinusoid `A cos(kx)` sampled `per` times a
/// wavelength, at position `x`: the root of f'(s) near the grid's maximiser (no bridging:
/// `A k² R < 1`, f is concave near its single maximum).
fn continuous_offset(a: f64, x: f64) -> f64 {
    bisect(|s| lift_slope(a, x, s), -0.5 * R, 0.5 * R)
}

/// The largest |grid contact point − continuous contact point| [m] over the positions of a
/// sinusoid of amplitude `a` sampled `per` times a wavelength.
fn worst_contact_error(a: f64, per: usize) -> f64 {
    let (n, dx) = (2 * per, LAMBDA / per as f64);
    let wheel = RigidWheel::new(n, dx, R).unwrap();
    let u: Vec<f64> = (0..n).map(|i| a * (k() * i as f64 * dx).cos()).collect();
    let env = wheel.envelope(&u).unwrap();
    let mut offsets = Vec::new();
    wheel.contact_offsets_into(&u, &env, &mut offsets).unwrap();
    (0..n)
        .map(|i| {
            let mut m = env.contact[i] as isize - i as isize;
            if m > n as isize / 2 {
                m -= n as isize;
            } else if m < -(n as isize) / 2 {
                m += n as isize;
            }
            let grid = m as f64 * dx + offsets[i];
            (grid - continuous_offset(a, i as f64 * dx)).abs()
        })
        .fold(0.0, f64::max)
}

#[test]
fn the_refined_contact_point_converges_at_second_order() {
    // A k² R = 0.1 (no bridging). The parabola through the grid maximum and its neighbours has
    // its vertex O(Δx²) from the continuous maximiser: halving Δx divides the worst error by
    // about 4 (at least 3 asked), and at 256 samples per wavelength it is far below Δx/2, the
    // grid's own error.
    let a = 0.1 / (k() * k() * R);
    let coarse = worst_contact_error(a, 256);
    let fine = worst_contact_error(a, 512);
    assert!(coarse <= 0.05 * DX, "coarse error {coarse} m vs Δx {DX} m");
    assert!(fine <= coarse / 3.0, "fine {fine} vs coarse {coarse}");
}

#[test]
fn at_small_amplitude_the_contact_offset_is_the_effective_radius_times_the_slope() {
    // Slopes far below Δx/(2R): the contact stays on its sample and δ_i = R_Δ (u_{i+1} −
    // u_{i−1})/(2Δx) up to terms of relative order A k/(Δx/R) ≈ 1e-5 here; R_Δ → R.
    let a = 1e-8;
    let wheel = RigidWheel::new(N, DX, R).unwrap();
    let u = sinusoid(a);
    let env = wheel.envelope(&u).unwrap();
    let mut offsets = Vec::new();
    wheel.contact_offsets_into(&u, &env, &mut offsets).unwrap();
    let r_eff = wheel.effective_radius();
    assert!((r_eff - R).abs() <= (DX / R).powi(2) * R);
    for i in 0..N {
        assert_eq!(env.contact[i], i);
        let slope = (u[(i + 1) % N] - u[(i + N - 1) % N]) / (2.0 * DX);
        let expected = r_eff * slope;
        assert!(
            (offsets[i] - expected).abs() <= 1e-4 * a * k() * R,
            "{i}: {} vs {expected}",
            offsets[i]
        );
    }
}
