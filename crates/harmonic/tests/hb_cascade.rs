//! The spectral pass-by-pass cascade: closed-form linear multipass (V^k, k·Δε), the paper's
//! spectral claims for the first-order HB, and what the multi-harmonic balance changes.

use num_complex::Complex64;
use washboard_harmonic::{
    CascadeConfig, HarmonicError, HbOrder, MhbConfig, QuarterCarGroups, predict_cascade,
};

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

/// Linear force per unit road of harmonic j: n_j = G(jη) u_j, G(w) = w²(1 + iβw)/(1 − w² + iβw)
/// (x_j = w² u_j / (1 − w² + iβw) and n = x + βx').
fn g_lin(beta: f64, w: f64) -> Complex64 {
    c(w * w, 0.0) * c(1.0, beta * w) / c(1.0 - w * w, beta * w)
}

fn config(
    groups: QuarterCarGroups,
    p_hat: f64,
    vehicles: usize,
    harmonics: usize,
    order: HbOrder,
) -> CascadeConfig {
    CascadeConfig {
        groups,
        p_hat,
        vehicles,
        harmonics,
        order,
        seen_transfer: None,
        load_transfer: None,
        initial: None,
    }
}

#[test]
fn linear_cascade_is_v_to_the_k_with_k_delta_eps() {
    // Paper §2: u_K = V^{K−1} u0 cos(Ω_w x + (K−1)Δε) with the K-th vehicle meeting u_{K−1};
    // here row k is after k vehicles: A_1 = V^k, φ_1 = k·Δε, with 1 + p̂G = V e^{iΔε}.
    let groups = QuarterCarGroups {
        beta: 0.4,
        zeta: 0.0,
        r: 0.0,
        eta: 0.9,
        cubic: 0.0,
    };
    let p_hat = 0.01;
    let k_max = 50;
    let step = c(1.0, 0.0) + g_lin(groups.beta, groups.eta) * p_hat;
    for order in [HbOrder::First, HbOrder::Multi(MhbConfig::new(4))] {
        let res = predict_cascade(&config(groups, p_hat, k_max, 4, order.clone())).unwrap();
        assert_eq!(res.amplitudes.len(), k_max + 1);
        for k in 0..=k_max {
            let expect = step.powu(k as u32);
            let got = res.spectra[k][1];
            // 1e-11 relative: k products of a factor known to ~1e-14 (Newton tol 1e-12 per pass
            // acts on p̂·n only, i.e. 1e-14 of the road).
            assert!(
                (got - expect).norm() <= 1e-11 * expect.norm(),
                "{order:?} k = {k}"
            );
            for j in 2..=4 {
                assert!(
                    res.amplitudes[k][j - 1] <= 1e-14,
                    "linear: no higher harmonics"
                );
            }
        }
    }
}

#[test]
fn linear_multi_harmonic_road_with_contact_patch_factors() {
    // With seen factors f_j (and no separate load window) the wheel sees f_j U_j and the road
    // receives p̂ f_j N_j, so each harmonic
    // of a linear car is multiplied per pass by 1 + p̂ f_j² G(jη).
    let h = 5;
    let groups = QuarterCarGroups {
        beta: 0.3,
        zeta: 0.0,
        r: 0.0,
        eta: 0.7,
        cubic: 0.0,
    };
    let p_hat = 0.02;
    let transfer: Vec<f64> = (0..=h)
        .map(|j| 1.0 / (1.0 + 0.1 * (j * j) as f64))
        .collect();
    let initial: Vec<Complex64> = (0..=h)
        .map(|j| Complex64::from_polar(1.0 / (1 + j) as f64, 0.4 * j as f64))
        .collect();
    let mut cfg = config(groups, p_hat, 20, h, HbOrder::Multi(MhbConfig::new(h)));
    cfg.seen_transfer = Some(transfer.clone());
    cfg.initial = Some(initial.clone());
    let res = predict_cascade(&cfg).unwrap();
    for j in 1..=h {
        let f = transfer[j];
        let factor = c(1.0, 0.0) + g_lin(groups.beta, j as f64 * groups.eta) * (p_hat * f * f);
        let expect = initial[j] * factor.powu(20);
        // 1e-11 relative, as above.
        assert!(
            (res.spectra[20][j] - expect).norm() <= 1e-11 * expect.norm(),
            "harmonic {j}"
        );
    }
    // A load window other than what the wheel sees (point contact's cell means): the wheel
    // sees f_j U_j, the road receives p̂ l_j N_j, so the factor is 1 + p̂ f_j l_j G(jη).
    let load: Vec<f64> = (0..=h).map(|j| 1.0 - 0.03 * j as f64).collect();
    cfg.load_transfer = Some(load.clone());
    let res = predict_cascade(&cfg).unwrap();
    for j in 1..=h {
        let t = transfer[j] * load[j];
        let factor = c(1.0, 0.0) + g_lin(groups.beta, j as f64 * groups.eta) * (p_hat * t);
        let expect = initial[j] * factor.powu(20);
        assert!(
            (res.spectra[20][j] - expect).norm() <= 1e-11 * expect.norm(),
            "harmonic {j} with a separate load window"
        );
    }
}

#[test]
fn rigid_road_does_not_change() {
    let groups = QuarterCarGroups {
        beta: 0.3,
        zeta: 0.5,
        r: 0.1,
        eta: 1.2,
        cubic: 0.0,
    };
    for order in [HbOrder::First, HbOrder::Multi(MhbConfig::new(6))] {
        let res = predict_cascade(&config(groups, 0.0, 5, 6, order)).unwrap();
        assert!(res.spectra.iter().all(|row| row == &res.spectra[0]));
    }
}

#[test]
fn the_road_goes_down_where_the_wheel_presses_harder() {
    // Slow vehicle (η = 0.3): the body follows the road, ÿ ≈ ü, so at a trough (θ = π, ü > 0)
    // F = −mÿ < 0 (pressing harder) and the first passage must lower the road there; at the
    // crest (θ = 0) it raises it. Δu(θ) = Re Σ ΔU_j e^{ijθ}.
    let groups = QuarterCarGroups {
        beta: 0.2,
        zeta: 0.0,
        r: 0.0,
        eta: 0.3,
        cubic: 0.0,
    };
    let res = predict_cascade(&config(groups, 0.05, 1, 3, HbOrder::First)).unwrap();
    let du = |theta: f64| -> f64 {
        (1..=3)
            .map(|j| {
                ((res.spectra[1][j] - res.spectra[0][j])
                    * Complex64::from_polar(1.0, j as f64 * theta))
                .re
            })
            .sum()
    };
    assert!(du(std::f64::consts::PI) < 0.0 && du(0.0) > 0.0);
    assert!(
        res.amplitudes[1][0] > 1.0,
        "so the ripple grows: V > 1 at low speed"
    );
}

#[test]
fn first_order_spectra_bilinear_even_coulomb_odd() {
    // Paper §3/Figs 7–8 (analytical side): bilinear ⇒ road gets base + even harmonics only;
    // Coulomb ⇒ base + odd only. Exact zeros: hb1's closed form has no such terms.
    let h = 10;
    let bil = predict_cascade(&config(
        QuarterCarGroups {
            beta: 0.4,
            zeta: 0.6,
            r: 0.0,
            eta: 1.3,
            cubic: 0.0,
        },
        0.02,
        30,
        h,
        HbOrder::First,
    ))
    .unwrap();
    let cou = predict_cascade(&config(
        QuarterCarGroups {
            beta: 0.4,
            zeta: 0.0,
            r: 0.1,
            eta: 1.3,
            cubic: 0.0,
        },
        0.02,
        30,
        h,
        HbOrder::First,
    ))
    .unwrap();
    for j in 2..=h {
        let (b, cc) = (bil.amplitudes[30][j - 1], cou.amplitudes[30][j - 1]);
        if j % 2 == 1 {
            assert_eq!(b, 0.0, "bilinear, odd harmonic {j}");
            assert!(cc > 0.0, "Coulomb, odd harmonic {j}");
        } else {
            assert!(b > 0.0, "bilinear, even harmonic {j}");
            assert_eq!(cc, 0.0, "Coulomb, even harmonic {j}");
        }
    }
}

#[test]
fn multi_harmonic_bilinear_produces_odd_harmonics_coulomb_stays_odd() {
    // Once the road carries harmonic 2, |x'| of a two-harmonic velocity has all harmonics, so the
    // MHB (like the paper's numerics, Fig. 7) puts energy into 3, 5, … — the disagreement with
    // first-order HB the paper reports. Coulomb keeps half-wave symmetry: even harmonics stay at
    // round-off (docs/numerics.md).
    let h = 8;
    let k = 30;
    let bil = predict_cascade(&config(
        QuarterCarGroups {
            beta: 0.4,
            zeta: 0.6,
            r: 0.0,
            eta: 1.3,
            cubic: 0.0,
        },
        0.02,
        k,
        h,
        HbOrder::Multi(MhbConfig::new(h)),
    ))
    .unwrap();
    let a = &bil.amplitudes[k];
    println!("MHB bilinear cascade, after {k} vehicles: {a:?}");
    // Harmonic 3 is generated at second order in the road's harmonic 2 (∝ ζβ·A_2): after 30
    // passes at p̂ = 0.02 it must be far above round-off (1e-12); measured 7e-3, i.e. of the
    // order of the even harmonic 4, so 1e-4 is a safe floor that no round-off can reach.
    assert!(a[2] > 1e-4, "odd harmonic 3 appears: {a:?}");

    let cou = predict_cascade(&config(
        QuarterCarGroups {
            beta: 0.4,
            zeta: 0.0,
            r: 0.1,
            eta: 1.3,
            cubic: 0.0,
        },
        0.02,
        k,
        h,
        HbOrder::Multi(MhbConfig::new(h)),
    ))
    .unwrap();
    assert!(
        cou.exact_friction.iter().all(|&e| e),
        "non-stop: exact friction every pass"
    );
    let a = &cou.amplitudes[k];
    for j in (2..=h).step_by(2) {
        // 1e-12: FFT round-off accumulated over 30 passes, relative to A_1 ~ 1.
        assert!(a[j - 1] <= 1e-12, "Coulomb even harmonic {j}: {a:?}");
    }
    assert!(a[2] > 1e-4, "Coulomb odd harmonic 3 present");
}

#[test]
fn cascade_errors_are_structured() {
    let groups = QuarterCarGroups {
        beta: 0.3,
        zeta: 0.0,
        r: 1.0,
        eta: 0.8,
        cubic: 0.0,
    };
    // 4r/π = 1.27 ≥ η² = 0.64: the very first vehicle sticks.
    match predict_cascade(&config(groups, 0.01, 3, 3, HbOrder::First)) {
        Err(HarmonicError::CascadeFailed { vehicle: 1, source }) => {
            assert!(matches!(*source, HarmonicError::NoNonStopSolution { .. }));
        }
        other => panic!("{other:?}"),
    }
    let mut cfg = config(
        QuarterCarGroups { r: 0.0, ..groups },
        0.01,
        3,
        3,
        HbOrder::Multi(MhbConfig::new(4)),
    );
    assert!(matches!(
        predict_cascade(&cfg),
        Err(HarmonicError::LengthMismatch { .. })
    ));
    cfg.order = HbOrder::First;
    cfg.seen_transfer = Some(vec![1.0; 2]);
    assert!(matches!(
        predict_cascade(&cfg),
        Err(HarmonicError::LengthMismatch {
            what: "seen_transfer",
            ..
        })
    ));
    cfg.seen_transfer = None;
    cfg.load_transfer = Some(vec![1.0; 2]);
    assert!(matches!(
        predict_cascade(&cfg),
        Err(HarmonicError::LengthMismatch {
            what: "load_transfer",
            ..
        })
    ));
}
