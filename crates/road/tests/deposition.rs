//! The deposition: load basis (dynamic or total), decay with the pass number, pass scaling.
//! References: the laws' closed forms, the Euler–Maclaurin expansion of `Σ j^(−1/2)` (with
//! ζ(1/2)), and bit-for-bit identity with the plain law where the deposition must not act.

use washboard_road::deposition::{CLAMP_ROUND_OFF, decay_weight};
use washboard_road::{DeformationLaw, Deposition, HarmonicRoad, LoadBasis, Ring, RoadError};

fn flat_ring(n: usize) -> Ring {
    Ring::from_samples(1.0, 1, vec![0.0; n]).unwrap()
}

fn rough_ring() -> Ring {
    let road = HarmonicRoad {
        amplitude: 0.01,
        wavelength: 1.0,
        phase: 0.3,
    };
    Ring::from_harmonic(&road, 2, 16).unwrap()
}

fn loads(n: usize) -> Vec<f64> {
    // irregular values of both signs, none exactly representable as a small binary fraction
    (0..n)
        .map(|i| ((i as f64) * 1.618_033_988_749_895).sin() * 123.456_789 - 7.1)
        .collect()
}

fn total(law: DeformationLaw, static_load: f64) -> Deposition {
    Deposition {
        basis: LoadBasis::Total,
        static_load,
        ..Deposition::plain(law)
    }
}

#[test]
fn the_dynamic_load_without_decay_or_scaling_is_the_plain_law_bit_for_bit() {
    for law in [
        DeformationLaw::Linear { p: 2.5e-5 },
        DeformationLaw::Power {
            p: 1e-4,
            exponent: 1.3,
        },
    ] {
        let (mut a, mut b) = (rough_ring(), rough_ring());
        let loads = loads(a.len());
        let deposition = Deposition::plain(law);
        for step in 1..=5 {
            law.apply(&mut a, &loads).unwrap();
            let done = deposition.apply(&mut b, &loads, step).unwrap();
            assert_eq!(done.weight, 1.0);
            assert_eq!(done.clamped, 0);
        }
        let bits = |r: &Ring| r.samples().iter().map(|u| u.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a), bits(&b));
    }
}

#[test]
fn the_linear_law_on_the_total_load_settles_by_p_times_the_whole_force() {
    // Δu_i = −p (S − load_i): sample by sample, and so Σ Δu_i = −p (n S − Σ load_i)
    let (p, s) = (3e-6, 450.0);
    let mut ring = rough_ring();
    let before = ring.snapshot();
    let loads = loads(ring.len());
    let done = total(DeformationLaw::Linear { p }, s)
        .apply(&mut ring, &loads, 1)
        .unwrap();
    assert_eq!(done.clamped, 0);
    let mut sum_du = 0.0;
    for ((u, u0), load) in ring.samples().iter().zip(&before).zip(&loads) {
        let expected = -p * (s - load);
        // one subtraction, one multiply, one add: a few ulps of the terms
        assert!((u - u0 - expected).abs() <= 8.0 * f64::EPSILON * (u0.abs() + expected.abs()));
        sum_du += u - u0;
    }
    let expected_sum = -p * (ring.len() as f64 * s - loads.iter().sum::<f64>());
    assert!((sum_du - expected_sum).abs() <= 1e-12 * expected_sum.abs());
}

#[test]
fn the_power_law_on_a_constant_total_load_gives_minus_p_n_to_the_k() {
    // N = S − load = 9 N and 4 N: 9^1.5 = 27, 4^1.5 = 8, exactly up to powf's rounding
    let law = DeformationLaw::Power {
        p: 1e-3,
        exponent: 1.5,
    };
    let mut ring = flat_ring(4);
    total(law, 10.0)
        .apply(&mut ring, &[1.0, 6.0, 1.0, 6.0], 1)
        .unwrap();
    for (u, n) in ring.samples().iter().zip([9.0_f64, 4.0, 9.0, 4.0]) {
        let expected = -1e-3 * n.powf(1.5);
        assert!((u - expected).abs() <= 2.0 * f64::EPSILON * expected.abs());
    }
    assert!((ring.samples()[0] + 27e-3).abs() <= 1e-17);
    assert!((ring.samples()[1] + 8e-3).abs() <= 1e-17);
}

#[test]
fn a_negative_total_load_is_clamped_to_zero_and_counted_beyond_round_off() {
    let (p, s) = (1e-5, 100.0);
    let mut ring = flat_ring(5);
    // a glued wheel pulling (load > S), a flight (load = S), round-off of a flight, pressing
    let loads = [
        150.0,
        s,
        s * (1.0 + 0.5 * CLAMP_ROUND_OFF),
        s * (1.0 + 2.0 * CLAMP_ROUND_OFF),
        -20.0,
    ];
    let done = total(DeformationLaw::Linear { p }, s)
        .apply(&mut ring, &loads, 1)
        .unwrap();
    assert_eq!(
        done.clamped, 2,
        "the pulling sample and the one beyond round-off"
    );
    assert_eq!(&ring.samples()[..4], &[0.0; 4], "no settlement where N ≤ 0");
    assert!((ring.samples()[4] + p * 120.0).abs() <= 2.0 * f64::EPSILON * p * 120.0);
    // the dynamic basis never clamps: the paper's law lifts the road where it is pulled
    let mut ring = flat_ring(5);
    let done = Deposition::plain(DeformationLaw::Linear { p })
        .apply(&mut ring, &loads, 1)
        .unwrap();
    assert_eq!(done.clamped, 0);
    assert!(ring.samples()[0] > 0.0);
}

/// ζ(1/2), to double precision.
const ZETA_HALF: f64 = -1.460_354_508_809_586_8;

/// `Σ_{j=1}^{n} j^(−1/2)` by Euler–Maclaurin: `2√n + ζ(1/2) + n^(−1/2)/2 − n^(−3/2)/24
/// + n^(−7/2)/384 − …` (the next term is O(n^(−11/2)), below 1e-16 for n ≥ 1000).
fn sum_inverse_sqrt(n: f64) -> f64 {
    2.0 * n.sqrt() + ZETA_HALF + 0.5 / n.sqrt() - n.powf(-1.5) / 24.0 + n.powf(-3.5) / 384.0
}

#[test]
fn decay_after_n_passes_follows_the_closed_form_with_and_without_scaling() {
    // flat road, constant total load N: u after n represented passes = −p N Σ_{j≤n} j^(b−1);
    // for b = 1/2 the sum has the Euler–Maclaurin form above, independent of the code's sum
    let (p, s, b, n) = (2e-6, 300.0, 0.5, 1000);
    let expected = -p * s * sum_inverse_sqrt(n as f64);
    for m in [1, 10, 1000] {
        let deposition = Deposition {
            decay: b,
            passes_per_step: m,
            ..total(DeformationLaw::Linear { p }, s)
        };
        let mut ring = flat_ring(3);
        for step in 1..=n / m {
            deposition.apply(&mut ring, &[0.0; 3], step).unwrap();
        }
        for u in ring.samples() {
            // round-off of ≤ 1000 additions of terms of one sign: ~1e-13 relative
            assert!(
                (u - expected).abs() <= 1e-12 * expected.abs(),
                "M = {m}: {u} vs {expected}"
            );
        }
    }
    // no decay: exactly n times the one-pass settlement of a small integer load in binary
    let deposition = Deposition {
        passes_per_step: 8,
        ..total(DeformationLaw::Linear { p: 0.25 }, 4.0)
    };
    let mut ring = flat_ring(2);
    deposition.apply(&mut ring, &[0.0, 2.0], 1).unwrap();
    assert_eq!(ring.samples(), &[-8.0, -4.0]);
}

#[test]
fn the_decay_weight_sums_the_represented_passes() {
    assert_eq!(decay_weight(1, 1, 0.3), 1.0);
    assert_eq!(decay_weight(41, 10, 1.0), 10.0);
    // n^(b−1) for one pass; ten passes split into two steps add up
    assert!((decay_weight(7, 1, 0.4) - 7f64.powf(-0.6)).abs() <= f64::EPSILON);
    let whole = decay_weight(1, 10, 0.4);
    let split = decay_weight(1, 4, 0.4) + decay_weight(5, 6, 0.4);
    assert!((whole - split).abs() <= 4.0 * f64::EPSILON * whole);
    // step k of M passes covers (k−1)M+1..=kM
    let d = Deposition {
        decay: 0.4,
        passes_per_step: 5,
        ..Deposition::plain(DeformationLaw::Linear { p: 1.0 })
    };
    assert_eq!(d.weight(3), decay_weight(11, 5, 0.4));
}

#[test]
fn scaling_the_linear_law_multiplies_the_increment() {
    // dynamic basis, M = 4: Δu = 4 p N (the loads held fixed over the represented passes)
    let mut ring = rough_ring();
    let before = ring.snapshot();
    let loads = loads(ring.len());
    let d = Deposition {
        passes_per_step: 4,
        ..Deposition::plain(DeformationLaw::Linear { p: 1e-5 })
    };
    assert_eq!(d.apply(&mut ring, &loads, 2).unwrap().weight, 4.0);
    for ((u, u0), n) in ring.samples().iter().zip(&before).zip(&loads) {
        let expected = 4.0 * 1e-5 * n;
        assert!((u - u0 - expected).abs() <= 4.0 * f64::EPSILON * (u0.abs() + expected.abs()));
    }
}

#[test]
fn bad_parameters_and_loads_leave_the_ring_unchanged() {
    let law = DeformationLaw::Linear { p: 1e-3 };
    for decay in [0.0, -0.5, 1.5, f64::NAN, f64::INFINITY] {
        let d = Deposition {
            decay,
            ..Deposition::plain(law)
        };
        assert!(matches!(
            d.validate(),
            Err(RoadError::InvalidParameter { name: "decay", .. })
        ));
    }
    let d = Deposition {
        passes_per_step: 0,
        ..Deposition::plain(law)
    };
    assert!(d.validate().is_err());
    for s in [0.0, -1.0, f64::NAN] {
        assert!(total(law, s).validate().is_err());
    }
    let mut ring = flat_ring(3);
    let d = total(law, 10.0);
    assert!(d.apply(&mut ring, &[0.0; 3], 0).is_err());
    assert!(matches!(
        d.apply(&mut ring, &[1.0, f64::NAN, 0.0], 1),
        Err(RoadError::NonFinite { index: 1, .. })
    ));
    let big = total(
        DeformationLaw::Power {
            p: 1.0,
            exponent: 400.0,
        },
        1e10,
    );
    assert!(matches!(
        big.apply(&mut ring, &[0.0, 0.0, 0.0], 1),
        Err(RoadError::NonFiniteIncrement { index: 0, .. })
    ));
    assert!(matches!(
        d.apply(&mut ring, &[0.0; 2], 1),
        Err(RoadError::LengthMismatch { .. })
    ));
    assert_eq!(ring.samples(), &[0.0; 3]);
}
