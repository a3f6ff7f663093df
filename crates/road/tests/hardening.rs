//! Local hardening: the per-pass recursion under a uniform load, computed by hand, the closed
//! values of the factor, β = 0 as no hardening, and the accumulation of downward settlement only.

use washboard_road::{Hardening, HardeningState, RoadError};

#[test]
fn uniform_load_follows_the_recursion() {
    // S_{m+1} = S_m + p N (1 + S_m/s₀)^(−β), by hand, against harden + accumulate
    let (p, load, s0) = (2e-8, 5000.0, 1e-3); // p N = 1e-4 m per pass: 10 % of s₀
    let n = 7;
    for beta in [0.5, 1.0, 2.3] {
        let law = Hardening {
            settlement_scale: s0,
            exponent: beta,
        };
        let mut state = HardeningState::new(n);
        let mut by_hand = 0.0_f64;
        for pass in 0..300 {
            let mut increments = vec![-p * load; n];
            law.harden(&state, &mut increments).unwrap();
            state.accumulate(&increments).unwrap();
            by_hand += p * load * (1.0 + by_hand / s0).powf(-beta);
            // each pass rounds a few operations (≲ 4 ulps of S) and the map S ↦ S + pN f(S) has
            // derivative in (0, 1] (f decreasing), so errors do not grow: after 300 passes
            // ≲ 1.2e3 ulps ≈ 3e-13 relative; 1e-12 bounds it
            for &s in state.settled() {
                assert!(
                    (s - by_hand).abs() <= 1e-12 * by_hand,
                    "β = {beta}, pass {pass}: {s} vs {by_hand}"
                );
            }
        }
    }
}

#[test]
fn settle_is_harden_then_accumulate() {
    let law = Hardening {
        settlement_scale: 1e-3,
        exponent: 0.7,
    };
    let raw: Vec<f64> = (0..50).map(|i| 1e-4 * ((i as f64) * 0.37).sin()).collect();
    let (mut one, mut two) = (HardeningState::new(50), HardeningState::new(50));
    for _ in 0..20 {
        let (mut a, mut b) = (raw.clone(), raw.clone());
        law.settle(&mut one, &mut a).unwrap();
        law.harden(&two, &mut b).unwrap();
        two.accumulate(&b).unwrap();
        // the same operations on the same values: bit for bit
        assert_eq!(a, b);
        assert_eq!(one, two);
    }
}

#[test]
fn the_fast_exponents_agree_with_powf() {
    // β = ½, 1, 2 avoid powf: a square root or divisions, each within an ulp or two of it
    for beta in [0.5, 1.0, 2.0] {
        let law = Hardening {
            settlement_scale: 3e-3,
            exponent: beta,
        };
        for s in [1e-9, 1e-5, 2e-3, 0.7, 1e3] {
            let by_powf = (1.0 + s / 3e-3_f64).powf(-beta);
            assert!((law.factor(s) - by_powf).abs() <= 4.0 * f64::EPSILON * by_powf);
        }
    }
}

#[test]
fn the_factor_has_its_closed_values() {
    let s0 = 2e-3;
    for (beta, at_s0) in [
        (1.0, 0.5),
        (2.0, 0.25),
        (0.5, std::f64::consts::FRAC_1_SQRT_2),
    ] {
        let law = Hardening {
            settlement_scale: s0,
            exponent: beta,
        };
        // (1 + 1)^(−β) = 2^(−β): one rounding of pow
        assert!((law.factor(s0) - at_s0).abs() <= 2.0 * f64::EPSILON * at_s0);
        // (1 + 3)^(−β) = 4^(−β)
        let at_3s0 = 4f64.powf(-beta);
        assert!((law.factor(3.0 * s0) - at_3s0).abs() <= 4.0 * f64::EPSILON * at_3s0);
        assert_eq!(law.factor(0.0), 1.0);
    }
}

#[test]
fn beta_zero_is_no_hardening_exactly() {
    let law = Hardening {
        settlement_scale: 1e-3,
        exponent: 0.0,
    };
    let state = HardeningState::from_settled(vec![0.0, 1e-4, 1.0, 1e9]).unwrap();
    let before = [-1e-4, -3.3e-7, 2e-5, -0.1];
    let mut increments = before;
    law.harden(&state, &mut increments).unwrap();
    assert_eq!(increments, before);
    let mut factors = [0.0; 4];
    law.factors_into(&state, &mut factors).unwrap();
    assert_eq!(factors, [1.0; 4]);
}

#[test]
fn only_downward_increments_accumulate() {
    let mut state = HardeningState::from_settled(vec![1e-3, 2e-3, 0.0]).unwrap();
    state.accumulate(&[-5e-4, 7e-4, 0.0]).unwrap();
    // 1e-3 + 5e-4 is one rounding; the lifted and unloaded samples keep their settlement
    assert!((state.settled()[0] - 1.5e-3).abs() <= f64::EPSILON * 1.5e-3);
    assert_eq!(&state.settled()[1..], &[2e-3, 0.0]);
    assert_eq!(state.len(), 3);
    assert_eq!(state.clone().into_settled(), state.settled());
}

#[test]
fn rejects_bad_input_and_changes_nothing() {
    for (s0, beta) in [
        (0.0, 1.0),
        (-1e-3, 1.0),
        (f64::NAN, 1.0),
        (f64::INFINITY, 1.0),
        (1e-3, -0.5),
        (1e-3, f64::NAN),
        (1e-3, f64::INFINITY),
    ] {
        let law = Hardening {
            settlement_scale: s0,
            exponent: beta,
        };
        assert!(matches!(
            law.validate(),
            Err(RoadError::InvalidParameter { .. })
        ));
        let mut du = [-1e-4];
        assert!(law.harden(&HardeningState::new(1), &mut du).is_err());
        assert_eq!(du, [-1e-4]);
    }
    assert!(HardeningState::from_settled(vec![0.0, -1e-9]).is_err());
    assert!(HardeningState::from_settled(vec![f64::NAN]).is_err());
    let law = Hardening {
        settlement_scale: 1e-3,
        exponent: 1.0,
    };
    let mut state = HardeningState::new(3);
    assert!(matches!(
        state.accumulate(&[0.0; 2]),
        Err(RoadError::LengthMismatch { .. })
    ));
    assert!(matches!(
        state.accumulate(&[-1e-4, f64::NAN, 0.0]),
        Err(RoadError::NonFinite { index: 1, .. })
    ));
    assert_eq!(state.settled(), &[0.0; 3]);
    let mut big = HardeningState::from_settled(vec![f64::MAX]).unwrap();
    assert!(big.accumulate(&[-f64::MAX]).is_err());
    assert!(law.settle(&mut big, &mut [-f64::MAX]).is_err());
    assert_eq!(big.settled(), &[f64::MAX]);
    let mut du = [-1e-4, f64::NAN, 0.0];
    assert!(law.settle(&mut state, &mut du).is_err());
    assert_eq!(du[0], -1e-4);
    assert!(law.factors_into(&state, &mut [0.0; 2]).is_err());
    assert!(law.harden(&state, &mut [f64::INFINITY, 0.0, 0.0]).is_err());
}
