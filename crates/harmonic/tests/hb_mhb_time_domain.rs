//! Multi-harmonic balance against a fine fixed-step RK4 integration of the dimensionless ODE to
//! its periodic steady state (bilinear damper, regularised and exact Coulomb friction): the
//! error falls as H grows, at the rates the module docs quote.

use crate::hb_mhb::{base_road, c};
use num_complex::Complex64;
use washboard_harmonic::{FrictionModel, MhbConfig, MhbSolver, QuarterCarGroups};
use washboard_test_models::QuarterCarOde;

fn no_friction(_: f64) -> f64 {
    0.0
}

/// The shared RK4 reference of the groups' ODE ([`QuarterCarOde`]).
fn ode(g: &QuarterCarGroups) -> QuarterCarOde {
    QuarterCarOde {
        beta: g.beta,
        zeta: g.zeta,
        r: g.r,
        eta: g.eta,
    }
}

/// The smooth-friction steady state as (harmonics, periodicity residual).
fn rk4_reference(
    g: &QuarterCarGroups,
    friction: &dyn Fn(f64) -> f64,
    m: usize,
    periods: usize,
    h: usize,
) -> (Vec<Complex64>, f64) {
    let r = ode(g).smooth_steady(friction, m, periods, h);
    (r.harmonics, r.residual)
}

#[test]
fn bilinear_mhb_converges_to_the_time_domain_steady_state_as_h_grows() {
    let groups = QuarterCarGroups {
        beta: 0.3,
        zeta: 0.5,
        r: 0.0,
        eta: 1.3,
        cubic: 0.0,
    };
    let hc = 8; // compared harmonics 0..=8
    // 120 periods: the slowest decay rate is ≥ β(1−ζ)/2 = 0.075 per unit τ, e^{−0.075·120·4.8} ≈ 1e-19,
    // and the measured periodicity residual is asserted below.
    let (xr, periodicity) = rk4_reference(&groups, &no_friction, 1 << 15, 120, hc);
    assert!(
        periodicity < 1e-11,
        "reference not periodic: {periodicity:e}"
    );
    // The oracle checks itself: halving the step changes its harmonics by the coarse run's error
    // (RK4 with kinks: O(step³)); that must be far below the MHB errors measured (≥ 1e-7).
    let (xr_coarse, _) = rk4_reference(&groups, &no_friction, 1 << 14, 120, hc);
    let self_check = xr
        .iter()
        .zip(&xr_coarse)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    println!("reference: periodicity {periodicity:.1e}, |X(2^15) − X(2^14)| = {self_check:.1e}");
    assert!(self_check < 1e-9, "{self_check:e}");
    // Reference force from n = −(x + u)'': N_j = (jη)² (X_j + U_j), N_0 = 0 (exact for the true
    // periodic solution; avoids sampling the kinked n).
    let nr: Vec<Complex64> = (0..=hc)
        .map(|j| {
            let u = if j == 1 { 1.0 } else { 0.0 };
            if j == 0 {
                c(0.0, 0.0)
            } else {
                (xr[j] + u) * (j as f64 * groups.eta).powi(2)
            }
        })
        .collect();

    println!("   H      N   |a1 err|/a1   |a0 err|/|a0|  max_j<=8 |N_j err|/|N_1|  iterations");
    let mut errors = Vec::new();
    for h in [1usize, 2, 4, 8, 16, 32] {
        let mut solver = MhbSolver::new(MhbConfig::new(h)).unwrap();
        let sol = solver.solve(&groups, &base_road(h), None).unwrap();
        let e_a1 = (sol.displacement[1].norm() - xr[1].norm()).abs() / xr[1].norm();
        let e_a0 = (sol.displacement[0].re - xr[0].re).abs() / xr[0].re.abs();
        let e_n = (0..=hc)
            .map(|j| {
                let n = if j <= h { sol.force[j] } else { c(0.0, 0.0) };
                (n - nr[j]).norm()
            })
            .fold(0.0, f64::max)
            / nr[1].norm();
        println!(
            "{h:4} {:6}   {e_a1:11.3e}   {e_a0:11.3e}   {e_n:11.3e}   {}",
            solver.time_samples(),
            sol.stats.iterations
        );
        errors.push((e_a1, e_a0, e_n));
    }
    // Monotone-ish: each error at most 1.5× the previous one (the AFT folding floor can make
    // the last steps level off), and overall a large reduction.
    for w in errors.windows(2) {
        assert!(
            w[1].0 <= 1.5 * w[0].0 + 1e-10 && w[1].2 <= 1.5 * w[0].2 + 1e-10,
            "{errors:?}"
        );
    }
    // The same with a fixed fine grid (N = 2^14, folding ~(2π/3)/N² ≈ 8e-9 of the mean): this
    // isolates the truncation error in H.
    println!("fixed N = 16384:");
    let mut fine = Vec::new();
    for h in [1usize, 2, 4, 8, 16, 32] {
        let mut config = MhbConfig::new(h);
        config.time_samples = Some(1 << 14);
        let mut solver = MhbSolver::new(config).unwrap();
        let sol = solver.solve(&groups, &base_road(h), None).unwrap();
        let e_a1 = (sol.displacement[1].norm() - xr[1].norm()).abs() / xr[1].norm();
        let e_a0 = (sol.displacement[0].re - xr[0].re).abs() / xr[0].re.abs();
        println!("{h:4}  16384   {e_a1:11.3e}   {e_a0:11.3e}");
        fine.push(e_a1);
    }
    // Truncation: x is C² with jumps of x''' (spectrum ~ k⁻⁴); the error in a1 is measured to
    // fall like H^(−2.8); assert at least H⁻¹ (a factor ≥ 4 from H = 8 to 32), robustly.
    assert!(fine[5] <= fine[3] / 4.0, "{fine:?}");
    let (first, last) = (errors[0], errors[errors.len() - 1]);
    // Final bounds at H = 32: the fixed-grid table shows the error is truncation, falling like
    // H^(−2.8…−2.9) (measured 2e-7 in a1 at H = 32), not the grid's folding (the default and the
    // N = 2^14 columns agree to 30 %); the reference's own error is ~1e-11.
    assert!(last.0 < 1e-6 && last.1 < 1e-5 && last.2 < 1e-6, "{last:?}");
    assert!(last.2 < 1e-3 * first.2);
}

#[test]
fn coulomb_mhb_converges_to_the_regularised_time_domain_solution() {
    // With friction the MHB claims to solve x'' + βx' + r·tanh(x'/δ) + x = η² cos θ. That ODE is
    // smooth, so RK4 is accurate (O(step⁴)) and the MHB should converge fast in H: tanh(v/δ)
    // is analytic in a strip of half-width ~πδ_rel/2 in θ, so its harmonics fall like
    // e^{−kπδ_rel/2}. δ_rel = 0.3 (a wide transition, to see that convergence within H ≤ 32).
    let groups = QuarterCarGroups {
        beta: 0.3,
        zeta: 0.0,
        r: 0.15,
        eta: 1.2,
        cubic: 0.0,
    };
    println!("   H   delta     |a1 err|/a1   max_j<=8 |X_j err|/|X_1|");
    let mut errors = Vec::new();
    for h in [2usize, 4, 8, 16, 32] {
        let mut config = MhbConfig::new(h);
        config.friction_width = Some(0.3);
        config.friction = FrictionModel::Regularised;
        config.time_samples = Some(4096);
        let mut solver = MhbSolver::new(config).unwrap();
        let sol = solver.solve(&groups, &base_road(h), None).unwrap();
        let delta = sol.stats.delta;
        let tanh_law = move |v: f64| (v / delta).tanh();
        let (xr, periodicity) = rk4_reference(&groups, &tanh_law, 1 << 13, 120, 8);
        assert!(periodicity < 1e-11, "{periodicity:e}");
        let e_a1 = (sol.displacement[1].norm() - xr[1].norm()).abs() / xr[1].norm();
        let e_x = (0..=8)
            .map(|j| {
                (if j <= h {
                    sol.displacement[j]
                } else {
                    c(0.0, 0.0)
                } - xr[j])
                    .norm()
            })
            .fold(0.0, f64::max)
            / xr[1].norm();
        println!("{h:4}  {delta:.4}   {e_a1:11.3e}   {e_x:11.3e}");
        errors.push(e_x);
    }
    // Geometric decrease. Measured: 1.8e-6 (H = 8), 1.3e-9 (16), 3e-13 (32), i.e. faster than
    // the strip estimate e^{−kπδ_rel/2} of the neglected coefficients (3e-7 at k = 32); RK4
    // (smooth, step T/8192) contributes ~1e-13. Bound 1e-9 at H = 32: between the strip
    // estimate's tail and the measured value, far below the bilinear case's algebraic 2e-7.
    for w in errors.windows(2) {
        assert!(w[1] <= w[0], "{errors:?}");
    }
    assert!(errors[errors.len() - 1] < 1e-9, "{errors:?}");
}

/// The exact-Coulomb non-stop steady state as (harmonics, periodicity residual).
fn rk4_coulomb_reference(
    g: &QuarterCarGroups,
    m: usize,
    periods: usize,
    h: usize,
) -> (Vec<Complex64>, f64) {
    let r = ode(g).coulomb_steady(m, periods, h);
    (r.harmonics, r.residual)
}

#[test]
fn exact_coulomb_mhb_converges_to_the_time_domain_steady_state() {
    // Non-stop case (4r/π = 0.19 ≪ η² = 1.44; the reference asserts no sticking). Odd H only:
    // the even harmonics vanish by half-wave symmetry.
    let groups = QuarterCarGroups {
        beta: 0.3,
        zeta: 0.0,
        r: 0.15,
        eta: 1.2,
        cubic: 0.0,
    };
    let hc = 8;
    let (xr, periodicity) = rk4_coulomb_reference(&groups, 1 << 13, 120, hc);
    let (xr_coarse, _) = rk4_coulomb_reference(&groups, 1 << 12, 120, hc);
    let self_check = xr
        .iter()
        .zip(&xr_coarse)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    println!(
        "Coulomb reference: periodicity {periodicity:.1e}, |X(2^13) − X(2^12)| = {self_check:.1e}"
    );
    assert!(
        periodicity < 1e-11 && self_check < 1e-9,
        "{periodicity:e} {self_check:e}"
    );
    // Half-wave symmetry of the exact steady state : even harmonics vanish.
    assert!(xr[2].norm() < 1e-9 * xr[1].norm() && xr[0].norm() < 1e-9);
    println!("   H   |a1 err|/a1   max_j<=8 |X_j err|/|X_1|   exact");
    let mut errors = Vec::new();
    for h in [1usize, 3, 7, 15, 31] {
        let mut solver = MhbSolver::new(MhbConfig::new(h)).unwrap();
        let sol = solver.solve(&groups, &base_road(h), None).unwrap();
        let e_a1 = (sol.displacement[1].norm() - xr[1].norm()).abs() / xr[1].norm();
        let e_x = (0..=hc)
            .map(|j| {
                (if j <= h {
                    sol.displacement[j]
                } else {
                    c(0.0, 0.0)
                } - xr[j])
                    .norm()
            })
            .fold(0.0, f64::max)
            / xr[1].norm();
        println!(
            "{h:4}   {e_a1:11.3e}   {e_x:11.3e}   {}",
            sol.stats.exact_friction
        );
        assert!(sol.stats.exact_friction);
        errors.push((e_a1, e_x));
    }
    // Measured: 1.4e-3, 7.3e-4, 3.7e-4, 1.8e-4, 9.2e-5 in a1 for H = 1, 3, 7, 15, 31 — exactly
    // O(1/H). That is the Galerkin rate for Coulomb friction: x'' jumps at the zeros of x', so
    // x' has harmonics ~k⁻², the truncated x' misplaces each zero by ~Σ_{k>H} k|X_k| ~ 1/H, and
    // sgn's harmonics move with the zeros at first order (the bilinear |x'| is continuous, the
    // shift enters at second order: hence its faster H^(−2.8)). Assert that rate (each doubling
    // of H+1 at least 1.8× better) and the final value with ~2× margin.
    for w in errors.windows(2) {
        assert!(
            w[1].0 <= w[0].0 / 1.8 && w[1].1 <= w[0].1 / 1.8,
            "{errors:?}"
        );
    }
    let last = errors[errors.len() - 1];
    assert!(last.0 < 2e-4 && last.1 < 2.5e-4, "{last:?}");
}
