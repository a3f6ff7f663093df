//! Multi-harmonic balance (AFT + Newton) against independent references: the exact linear
//! frequency response and the closed-form first-order HB (with the differences derived); the
//! bad inputs. The time-domain references (RK4 to the periodic steady state) are in
//! `hb_mhb_time_domain.rs`.

use std::f64::consts::PI;

use num_complex::Complex64;
use washboard_harmonic::{
    FrictionModel, HarmonicError, MhbConfig, MhbSolver, QuarterCarGroups, solve_hb1,
};

pub(crate) fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

/// Road `cos θ` as harmonics 0..=h.
pub(crate) fn base_road(h: usize) -> Vec<Complex64> {
    let mut u = vec![c(0.0, 0.0); h + 1];
    u[1] = c(1.0, 0.0);
    u
}

#[test]
fn linear_case_equals_the_exact_frequency_response_per_harmonic() {
    // ζ = r = 0: each harmonic decouples, X_j = (jη)² U_j / (1 − (jη)² + i jηβ), and
    // n = x + βx' has N_j = (1 + i jηβ) X_j. A road carrying many harmonics.
    let h = 12;
    let groups = QuarterCarGroups {
        beta: 0.35,
        zeta: 0.0,
        r: 0.0,
        eta: 0.83,
        cubic: 0.0,
    };
    let road: Vec<Complex64> = (0..=h)
        .map(|j| {
            if j == 0 {
                c(0.5, 0.0)
            } else {
                Complex64::from_polar(1.0 / j as f64, 0.7 * j as f64)
            }
        })
        .collect();
    let mut solver = MhbSolver::new(MhbConfig::new(h)).unwrap();
    let sol = solver.solve(&groups, &road, None).unwrap();
    for (j, u) in road.iter().enumerate().skip(1) {
        let w = j as f64 * groups.eta;
        let x = u * (w * w) / c(1.0 - w * w, w * groups.beta);
        let n = x * c(1.0, w * groups.beta);
        // 1e-12 relative (the brief's bound): Newton is exact in one step for a linear system;
        // the residual tolerance 1e-12 and LU round-off are below it.
        assert!(
            (sol.displacement[j] - x).norm() <= 1e-12 * x.norm(),
            "x_{j}"
        );
        assert!((sol.force[j] - n).norm() <= 1e-12 * n.norm(), "n_{j}");
    }
    assert!(sol.displacement[0].norm() <= 1e-15 && sol.force[0].norm() <= 1e-15);
    assert!(
        sol.stats.iterations <= 1,
        "linear: one Newton step, got {:?}",
        sol.stats
    );
}

#[test]
fn one_harmonic_bilinear_equals_hb1_up_to_the_grid_mean_of_abs_sin() {
    // At H = 1, x' = −a1η sin(θ − ε) is a pure sinusoid. |sin| has a mean and even harmonics
    // only, and N-point sampling (N even) folds even harmonics onto even ones: G_1 = 0 exactly, so
    // the base-harmonic balance is hb1's (a1, ε identical to round-off). The mean balance is
    // X_0 = −ζβη a1 · mean_N|sin(θ_n − ε)|, and the grid mean of |sin| differs from 2/π by
    // Σ_{l≠0} of its Fourier coefficients at multiples of N: |error| ≤ (4/π) Σ_{l≥1} 1/((lN)²−1)
    // ≤ (2π/3)/(N²−1), i.e. a relative error of a0 of at most (π²/3)/(N²−1).
    for &(beta, zeta, eta) in &[(0.3, 0.5, 1.2), (0.8, -0.6, 0.7), (0.1, 1.0, 2.0)] {
        let groups = QuarterCarGroups {
            beta,
            zeta,
            r: 0.0,
            eta,
            cubic: 0.0,
        };
        let hb1 = solve_hb1(&groups).unwrap();
        let mut solver = MhbSolver::new(MhbConfig::new(1)).unwrap();
        let n = solver.time_samples() as f64;
        let sol = solver.solve(&groups, &base_road(1), None).unwrap();
        let x1 = sol.displacement[1];
        // 1e-12: round-off and the Newton tolerance.
        assert!((x1.norm() - hb1.a1).abs() <= 1e-12 * hb1.a1);
        assert!((-x1.arg() - hb1.eps).abs() <= 1e-12);
        let bound = PI * PI / 3.0 / (n * n - 1.0);
        let rel = (sol.displacement[0].re - hb1.a0).abs() / hb1.a0.abs();
        assert!(
            rel <= bound,
            "a0 relative error {rel:e} > derived bound {bound:e}"
        );
    }
}

#[test]
fn one_harmonic_coulomb_equals_hb1_with_the_derived_regularisation_bias() {
    // With friction the solver balances tanh(x'/δ). For x' = −a1η sin φ the first harmonic of
    // tanh(sin φ/δ') (δ' = δ/(a1η)) is (4/π)(1 − π²δ'²/24 + O(δ'⁴)) (module docs), so MHB at
    // H = 1 is hb1 with r_eff = r (1 − π²δ'²/24). A fine grid (N = 4096) keeps the tanh resolved:
    // its Fourier coefficients decay like e^{−kπδ'/2}, folding at k = N is ~1e-16.
    let groups = QuarterCarGroups {
        beta: 0.3,
        zeta: 0.0,
        r: 0.15,
        eta: 1.2,
        cubic: 0.0,
    };
    let hb1 = solve_hb1(&groups).unwrap();
    let mut config = MhbConfig::new(1);
    config.time_samples = Some(4096);
    config.friction = FrictionModel::Regularised;
    let mut solver = MhbSolver::new(config).unwrap();
    let sol = solver.solve(&groups, &base_road(1), None).unwrap();
    let a1 = sol.displacement[1].norm();
    let d = sol.stats.delta / (a1 * groups.eta);
    let corrected = solve_hb1(&QuarterCarGroups {
        r: groups.r * (1.0 - PI * PI * d * d / 24.0),
        ..groups
    })
    .unwrap();
    // O(δ'⁴) ≈ 1e-9 remainder (δ' ≈ 6e-3), with the grid max of |x'| used for δ (relative
    // deviation ≤ 1 − cos(π/N) ≈ 3e-7 of δ, i.e. 1e-11 of r): 1e-8 relative.
    let rel_corrected = (a1 - corrected.a1).abs() / corrected.a1;
    let rel_plain = (a1 - hb1.a1).abs() / hb1.a1;
    println!(
        "Coulomb H=1: delta' = {d:e}, |a1 - hb1| = {rel_plain:e}, |a1 - hb1(r_eff)| = {rel_corrected:e}"
    );
    assert!(rel_corrected <= 1e-8, "{rel_corrected:e}");
    // The bias itself is visible and of the predicted size (≥ 10× the corrected error).
    assert!(rel_plain >= 10.0 * rel_corrected);
    assert!(-sol.displacement[1].arg() - corrected.eps < 1e-8);
    // Coulomb alone gives no mean (sgn of a sinusoid has none).
    assert!(sol.displacement[0].norm() <= 1e-14);
}

#[test]
fn one_harmonic_exact_coulomb_equals_hb1() {
    // The exact friction model balances sgn(x') itself: at H = 1 x' is a sinusoid with two
    // simple zeros, the first harmonic of r·sgn(x') is hb1's i·4r/π e^{−iε} and the mean is 0,
    // so MHB(H = 1) is hb1 to round-off — with friction and bilinear damping together (the
    // |x'| mean only differs by the grid's (π²/3)/N² as derived above, so ζ = 0 here).
    for &(beta, r, eta) in &[(0.3, 0.15, 1.2), (0.8, 0.05, 0.7), (0.1, 0.5, 2.0)] {
        let groups = QuarterCarGroups {
            beta,
            zeta: 0.0,
            r,
            eta,
            cubic: 0.0,
        };
        let hb1 = solve_hb1(&groups).unwrap();
        let mut solver = MhbSolver::new(MhbConfig::new(1)).unwrap();
        let sol = solver.solve(&groups, &base_road(1), None).unwrap();
        assert!(
            sol.stats.exact_friction && sol.stats.delta == 0.0,
            "{:?}",
            sol.stats
        );
        let x1 = sol.displacement[1];
        // 1e-12: Newton tolerance and round-off of the zero location (~1e-16 rad).
        assert!(
            (x1.norm() - hb1.a1).abs() <= 1e-12 * hb1.a1,
            "{x1} vs {hb1:?}"
        );
        assert!((-x1.arg() - hb1.eps).abs() <= 1e-12);
        assert!(sol.displacement[0].norm() <= 1e-13);
        let n = hb1.force_harmonics(1);
        assert!((sol.force[1] - n[1]).norm() <= 1e-12 * n[1].norm());
    }
}

#[test]
fn coulomb_mhb_keeps_half_wave_symmetry() {
    // x(θ + π) = −x(θ) is invariant under the odd laws x, x', tanh(x'/δ) when the road has odd
    // harmonics only: the even harmonics of x stay zero (round-off), the time-domain claim of the README (half-wave symmetry).
    let h = 9;
    let groups = QuarterCarGroups {
        beta: 0.3,
        zeta: 0.0,
        r: 0.1,
        eta: 1.1,
        cubic: 0.0,
    };
    let mut road = base_road(h);
    road[3] = c(0.1, 0.05);
    let mut solver = MhbSolver::new(MhbConfig::new(h)).unwrap();
    let sol = solver.solve(&groups, &road, None).unwrap();
    let scale = sol.displacement[1].norm();
    for j in (0..=h).step_by(2) {
        // 1e-13 relative: FFT round-off of a signal of order 1.
        assert!(
            sol.displacement[j].norm() <= 1e-13 * scale,
            "even harmonic {j}"
        );
    }
    assert!(
        sol.displacement[5].norm() > 1e-6 * scale,
        "odd higher harmonics present"
    );
}

#[test]
fn bad_inputs_are_errors() {
    assert!(matches!(
        MhbSolver::new(MhbConfig::new(0)),
        Err(HarmonicError::InvalidParameter { .. })
    ));
    let mut cfg = MhbConfig::new(8);
    cfg.time_samples = Some(32);
    assert!(matches!(
        MhbSolver::new(cfg),
        Err(HarmonicError::InvalidParameter {
            name: "time_samples",
            ..
        })
    ));
    let mut solver = MhbSolver::new(MhbConfig::new(3)).unwrap();
    let g = QuarterCarGroups {
        beta: 0.3,
        zeta: 0.5,
        r: 0.0,
        eta: 1.0,
        cubic: 0.0,
    };
    assert!(matches!(
        solver.solve(&g, &base_road(2), None),
        Err(HarmonicError::LengthMismatch {
            what: "road",
            expected: 4,
            got: 3
        })
    ));
    let mut road = base_road(3);
    road[2] = c(f64::NAN, 0.0);
    assert!(matches!(
        solver.solve(&g, &road, None),
        Err(HarmonicError::InvalidParameter { .. })
    ));
}

/// A cubic spring at H = 1 with ζ = 0: x = a0 + Re X_1 e^{iθ} and x³ sampled on N > 5 points
/// has exact AFT coefficients (degree 3 ≤ N/2), so the MHB balance is the Duffing first-order
/// balance of hb1: a1, ε equal to round-off, a0 = 0 (x³ of a pure cosine has no mean), and the
/// force harmonics 0..=1 agree. With friction (exact sgn) the same holds: the zeros of the
/// sinusoidal x' are exactly hb1's.
#[test]
fn one_harmonic_cubic_spring_equals_hb1() {
    for &(beta, r, eta, cubic) in &[
        (0.2, 0.0, 1.5, 0.3),
        (0.3, 0.1, 0.8, 2.0),
        (0.3, 0.0, 3.0, 0.05),
    ] {
        let groups = QuarterCarGroups {
            beta,
            zeta: 0.0,
            r,
            eta,
            cubic,
        };
        let hb1 = solve_hb1(&groups).unwrap();
        let mut solver = MhbSolver::new(MhbConfig::new(1)).unwrap();
        let sol = solver.solve(&groups, &base_road(1), None).unwrap();
        let x1 = sol.displacement[1];
        // 1e-11: round-off of the AFT sums and the Newton tolerance 1e-12 of the forcing.
        assert!(
            (x1.norm() - hb1.a1).abs() <= 1e-11 * hb1.a1,
            "{groups:?}: a1 {} vs {}",
            x1.norm(),
            hb1.a1
        );
        assert!((-x1.arg() - hb1.eps).abs() <= 1e-11);
        assert!(sol.displacement[0].re.abs() <= 1e-11 * hb1.a1);
        let n1 = hb1.force_harmonics(1);
        for (m, h) in sol.force.iter().zip(&n1) {
            assert!((m - h).norm() <= 1e-10 * hb1.a1);
        }
    }
}
