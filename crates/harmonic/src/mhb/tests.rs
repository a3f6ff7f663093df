//! Unit tests of the multi-harmonic balance.

use super::*;

/// Central finite differences of the residual against the analytic AFT Jacobian, with the
/// tanh-regularised or the exact friction (smooth while the zeros of x' stay simple) plus
/// the bilinear term, at a point where x' has simple
/// zeros (a near-double zero makes the exact Jacobian grow like 1/|slope|) away from the grid kinks' influence (the bilinear kink makes FD valid only to
/// O(step) there: a sample crossing zero within ±step changes |v| by at most step·|∂v|).
#[test]
fn analytic_jacobian_matches_finite_differences() {
    let h = 4;
    let mut solver = MhbSolver::new(MhbConfig::new(h)).unwrap();
    // Without and with the cubic spring (κ₃ = 0.7: its displacement kernel).
    let base = QuarterCarGroups {
        beta: 0.4,
        zeta: 0.5,
        r: 0.1,
        eta: 1.3,
        cubic: 0.0,
    };
    let road: Vec<Complex64> = (0..=h)
        .map(|j| Complex64::new(1.0 / (1 + j) as f64, 0.3 * j as f64))
        .collect();
    let x: Vec<Complex64> = (0..=h)
        .map(|j| {
            if j == 0 {
                Complex64::new(-0.1, 0.0)
            } else {
                Complex64::new(0.8 / (j * j) as f64, 0.05 - 0.5 / (j * j) as f64)
            }
        })
        .collect();
    // Regularised (δ = 0.3) and exact friction (the moving zeros of x').
    for (cubic, delta) in [(0.0, Some(0.3)), (0.0, None), (0.7, Some(0.3)), (0.7, None)] {
        let groups = QuarterCarGroups { cubic, ..base };
        let (_, jac) = solver
            .residual_and_jacobian(&groups, &road, &x, delta)
            .unwrap();
        let z0 = pack(&x);
        let step = 1e-7;
        let mut worst: f64 = 0.0;
        for col in 0..z0.len() {
            let mut zp = z0.clone();
            let mut zm = z0.clone();
            zp[col] += step;
            zm[col] -= step;
            let (rp, _) = solver
                .residual_and_jacobian(&groups, &road, &unpack(&zp, h), delta)
                .unwrap();
            let (rm, _) = solver
                .residual_and_jacobian(&groups, &road, &unpack(&zm, h), delta)
                .unwrap();
            for row in 0..z0.len() {
                let fd = (rp[row] - rm[row]) / (2.0 * step);
                worst = worst.max((fd - jac[(row, col)]).abs());
            }
        }
        let scale = jac.amax();
        // 1e-6 relative: central FD truncation O(step²) ≈ 1e-14 plus round-off 1e-16/step ≈ 1e-9,
        // plus the bilinear kink: a sample crossing zero inside ±step adds O(ζβ·N⁻¹) per sample
        // crossing, bounded by ~1e-6 here; a wrong Jacobian entry would be O(1).
        assert!(
            worst <= 1e-6 * scale,
            "worst FD deviation {worst:e} vs scale {scale}"
        );
    }
}

/// The AFT keeps its harmonics for inputs equal bit for bit to the last ones: any change of
/// the point, the friction width, the cubic spring or the friction model gives the numbers of
/// a fresh solver (bit for bit), and so does coming back to an earlier point.
#[test]
fn a_repeated_aft_gives_the_numbers_of_a_fresh_solver() {
    let h = 3;
    let base = QuarterCarGroups {
        beta: 0.3,
        zeta: 0.4,
        r: 0.05,
        eta: 0.9,
        cubic: 0.0,
    };
    let road: Vec<Complex64> = (0..=h)
        .map(|j| Complex64::new(0.5, 0.1 * j as f64))
        .collect();
    let point = |scale: f64| -> Vec<Complex64> {
        (0..=h)
            .map(|j| Complex64::new(scale / (1 + j) as f64, 0.2 * scale))
            .collect()
    };
    let (x1, x2) = (point(1.0), point(1.0 + f64::EPSILON));
    let mut kept = MhbSolver::new(MhbConfig::new(h)).unwrap();
    let sequence = [
        (&x1, 0.0, Some(0.2)),
        (&x1, 0.0, Some(0.2)),
        (&x2, 0.0, Some(0.2)),
        (&x1, 0.0, Some(0.2)),
        (&x1, 0.0, Some(0.3)),
        (&x1, 0.6, Some(0.3)),
        (&x1, 0.6, None),
        (&x1, 0.6, None),
    ];
    for (x, cubic, delta) in sequence {
        let groups = QuarterCarGroups { cubic, ..base };
        let got = kept
            .residual_and_jacobian(&groups, &road, x, delta)
            .unwrap();
        let fresh = MhbSolver::new(MhbConfig::new(h))
            .unwrap()
            .residual_and_jacobian(&groups, &road, x, delta)
            .unwrap();
        let bits = |(r, j): &(Vec<f64>, DMatrix<f64>)| -> Vec<u64> {
            r.iter().chain(j.iter()).map(|v| v.to_bits()).collect()
        };
        assert_eq!(bits(&got), bits(&fresh), "cubic {cubic}, delta {delta:?}");
    }
}
