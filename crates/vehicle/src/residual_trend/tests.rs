//! The classification of residual sequences against sequences built with a known trend,
//! cycle or noise.

use super::*;

/// Deterministic uniform noise in [−1, 1) (an LCG: no dependency).
fn noise(n: usize, seed: u64) -> Vec<f64> {
    let mut state = seed;
    (0..n)
        .map(|_| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            2.0 * ((state >> 11) as f64 / (1u64 << 53) as f64) - 1.0
        })
        .collect()
}

#[test]
fn a_geometric_sequence_falls_at_its_rate_with_the_laps_it_needs() {
    let r: Vec<f64> = (0..20).map(|k| 1e-2 * 0.984f64.powi(k)).collect();
    match classify_residuals(&r, 1e-10) {
        ResidualTrend::Falling {
            rate,
            laps_needed,
            laps,
            ..
        } => {
            assert!((rate - 0.984).abs() < 1e-12, "{rate}");
            assert_eq!(laps, CLASSIFIED_LAPS);
            let expected = (1e-10 / r[19]).ln() / 0.984f64.ln();
            assert!((laps_needed - expected).abs() < 1e-6 * expected);
        }
        other => panic!("{other:?}"),
    }
    // With 10 % noise on each residual the rate 0.8 is still seen (and within its error).
    let wobble = noise(8, 7);
    let r: Vec<f64> = (0..8)
        .map(|k| 0.8f64.powi(k) * (1.0 + 0.1 * wobble[k as usize]))
        .collect();
    match classify_residuals(&r, 1e-10) {
        ResidualTrend::Falling {
            rate,
            log_rate_error,
            ..
        } => assert!((rate.ln() - 0.8f64.ln()).abs() < 3.0 * log_rate_error + 1e-3),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_noisy_flat_sequence_has_no_trend() {
    // Residuals near 1e-2 with ±30 % noise and no trend (fig7's vehicle 1731). The test is
    // at 95 %: over many seeds about 5 % may read as a trend by chance, not more.
    let seeds = 400u64;
    let trends = (0..seeds)
        .filter(|&seed| {
            let wobble = noise(8, seed);
            let r: Vec<f64> = wobble.iter().map(|w| 1e-2 * (1.0 + 0.3 * w)).collect();
            matches!(
                classify_residuals(&r, 1e-10),
                ResidualTrend::Falling { .. } | ResidualTrend::Growing { .. }
            )
        })
        .count();
    assert!(
        trends as u64 * 10 <= seeds,
        "{trends} of {seeds} flat sequences read as a trend"
    );
    // A fixed one for the exact verdict.
    let r = [
        1.1e-2, 0.93e-2, 1.05e-2, 1.02e-2, 0.9e-2, 1.08e-2, 1.07e-2, 0.95e-2,
    ];
    assert!(
        matches!(classify_residuals(&r, 1e-10), ResidualTrend::NoTrend { .. }),
        "{:?}",
        classify_residuals(&r, 1e-10)
    );
}

#[test]
fn an_alternating_sequence_oscillates_and_a_decaying_one_falls() {
    let r: Vec<f64> = (0..8)
        .map(|k| if k % 2 == 0 { 3e-3 } else { 1e-3 })
        .collect();
    match classify_residuals(&r, 1e-10) {
        ResidualTrend::Oscillating {
            ratio,
            period,
            laps,
        } => {
            assert!((ratio - 3.0).abs() < 1e-9, "{ratio}");
            assert_eq!((period, laps), (2, 8));
        }
        other => panic!("{other:?}"),
    }
    // The same alternation on a decay at 0.7 per lap: the trend is seen through it.
    let r: Vec<f64> = (0..8)
        .map(|k| 0.7f64.powi(k) * if k % 2 == 0 { 3.0 } else { 1.0 })
        .collect();
    match classify_residuals(&r, 1e-10) {
        ResidualTrend::Falling { rate, .. } => assert!((rate - 0.7).abs() < 1e-9),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_cycle_of_three_laps_oscillates_and_a_spiral_into_the_fixed_point_falls() {
    // A lumped car flying over a two-harmonic road (amplitude 16 m, fig7's car): the lap
    // map's 3-cycle, its residuals repeating to rounding. The fit alone reads this window
    // as falling by 0.964 per lap.
    let levels = [
        0.245_350_437_729_1,
        0.645_602_057_897_9,
        0.885_787_723_202_3,
    ];
    let r: Vec<f64> = (0..8)
        .map(|k| levels[k % 3] * (1.0 + 1e-13 * (k as f64)))
        .collect();
    match classify_residuals(&r, 1e-10) {
        ResidualTrend::Oscillating {
            ratio,
            period,
            laps,
        } => {
            assert_eq!((period, laps), (3, 8));
            assert!((ratio - levels[2] / levels[0]).abs() < 1e-9 * ratio);
        }
        other => panic!("{other:?}"),
    }
    assert!(will_not_converge(&r, levels[0], 1e-10, usize::MAX));
    // Four-lap cycles too; the same shape decaying by 0.9 per lap is a fall, not a cycle.
    let r: Vec<f64> = (0..8).map(|k| [1e-3, 4e-3, 2e-3, 8e-3][k % 4]).collect();
    assert!(matches!(
        classify_residuals(&r, 1e-10),
        ResidualTrend::Oscillating { period: 4, .. }
    ));
    let r: Vec<f64> = (0..8)
        .map(|k| levels[k % 3] * 0.9f64.powi(k as i32))
        .collect();
    assert!(matches!(
        classify_residuals(&r, 1e-10),
        ResidualTrend::Falling { .. } | ResidualTrend::NoTrend { .. }
    ));
    assert!(!matches!(
        classify_residuals(&r, 1e-10),
        ResidualTrend::Oscillating { .. }
    ));
    // A constant residual repeats with every period: left to the fit (no trend).
    assert!(matches!(
        classify_residuals(&[2e-3; 8], 1e-10),
        ResidualTrend::NoTrend { .. }
    ));
}

#[test]
fn growth_and_too_few_residuals_are_told_apart() {
    let r: Vec<f64> = (0..8).map(|k| 1e-8 * 1.5f64.powi(k)).collect();
    assert!(matches!(
        classify_residuals(&r, 1e-10),
        ResidualTrend::Growing { rate, .. } if (rate - 1.5).abs() < 1e-9
    ));
    assert_eq!(
        classify_residuals(&[1e-3, 1e-4], 1e-10),
        ResidualTrend::TooFew
    );
    // only the trailing run of usable residuals counts
    assert_eq!(
        classify_residuals(&[1e-3, 1e-4, f64::NAN, 1e-5, 1e-6], 1e-10),
        ResidualTrend::TooFew
    );
    assert!(matches!(
        classify_residuals(&[f64::INFINITY, 1e-3, 1e-4, 1e-5], 1e-10),
        ResidualTrend::Falling { laps: 3, .. }
    ));
    // two-parameter fit below 5 residuals: a clean 3-point decay
    assert!(matches!(
        classify_residuals(&[1e-3, 1e-4, 1e-5], 1e-10),
        ResidualTrend::Falling { rate, laps_needed, .. }
            if (rate - 0.1).abs() < 1e-12 && (laps_needed - 5.0).abs() < 1e-9
    ));
}

#[test]
fn a_search_gives_up_only_on_a_full_window_that_cannot_reach_the_tolerance() {
    let falling: Vec<f64> = (0..8).map(|k| 1e-2 * 0.5f64.powi(k)).collect();
    // 1e-2·0.5^7 = 7.8e-5 to 1e-10 at a factor 2 per lap: log2(7.8e5) = 19.6 laps
    let needed = (falling[7] / 1e-10).log2();
    assert!(!will_not_converge(
        &falling,
        f64::INFINITY,
        1e-10,
        needed.ceil() as usize
    ));
    assert!(will_not_converge(
        &falling,
        f64::INFINITY,
        1e-10,
        needed.floor() as usize
    ));
    // fig7's slow flight laps: 0.984 per lap from 1e-2 needs ~1 100 laps
    let slow: Vec<f64> = (0..8).map(|k| 1e-2 * 0.984f64.powi(k)).collect();
    assert!(will_not_converge(&slow, f64::INFINITY, 1e-10, 492));
    assert!(!will_not_converge(&slow, f64::INFINITY, 1e-10, 2000));
    let flat = [
        1.1e-2, 0.93e-2, 1.05e-2, 1.02e-2, 0.9e-2, 1.08e-2, 1.07e-2, 0.95e-2,
    ];
    assert!(will_not_converge(&flat, 0.9e-2, 1e-10, usize::MAX));
    let alternating: Vec<f64> = (0..8).map(|k| [3e-3, 1e-3][k % 2]).collect();
    assert!(will_not_converge(&alternating, 1e-3, 1e-10, usize::MAX));
    let growing: Vec<f64> = (0..8).map(|k| 1e-8 * 1.5f64.powi(k)).collect();
    assert!(will_not_converge(&growing, 1e-8, 1e-10, usize::MAX));
    // fewer than a full window, or a window with a non-finite residual: no verdict
    assert!(!will_not_converge(&flat[..7], 0.9e-2, 1e-10, 0));
    let mut broken = flat;
    broken[2] = f64::NAN;
    assert!(!will_not_converge(&broken, 0.9e-2, 1e-10, 0));
    // Hops, then a steep fall (fig7's vehicle 124, Newton between flight patterns, which
    // closes 6 laps later): no trend over the window; progress where it is the search's
    // start or its residuals undercut the earlier best.
    let hops = [
        3.85e-2, 1.42e-2, 2.25e-2, 8.02e-2, 5.54e-1, 6.55e-2, 1.36e-2, 8.83e-4,
    ];
    assert!(matches!(
        classify_residuals(&hops, 1e-10),
        ResidualTrend::NoTrend { .. }
    ));
    assert!(!will_not_converge(&hops, f64::INFINITY, 1e-10, 492));
    assert!(!will_not_converge(&hops, 1e-2, 1e-10, 492));
    // the same window after an earlier, lower residual: no progress, give up
    assert!(will_not_converge(&hops, 1e-3, 1e-10, 492));
}
