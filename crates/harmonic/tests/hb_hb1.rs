//! First-order harmonic balance (paper §3): closed form against independent truths —
//! the linear frequency response, the paper's qualitative claims, and a brute-force Fourier
//! integral of the approximate force (an oracle that is itself checked on textbook pairs).

use std::f64::consts::PI;

use num_complex::Complex64;
use washboard_harmonic::HarmonicError;
use washboard_harmonic::hb1::{QuarterCarGroups, solve_hb1};

fn groups(beta: f64, zeta: f64, r: f64, eta: f64) -> QuarterCarGroups {
    QuarterCarGroups { beta, zeta, r, eta }
}

/// One-sided Fourier coefficients `N_j = (1/π)∫ f e^{−ijθ}` (j ≥ 1), `N_0` = mean, by composite
/// Simpson on each smooth piece of [0, 2π) between the given breakpoints (jumps/kinks of f).
/// On a smooth piece Simpson's error is O(h⁴ max|∂⁴(f e^{−ijθ})|) ≈ h⁴ j⁴ / 180 per unit length;
/// with 20 000 panels per piece (half-width h ≤ 1.6e-4) that is ~1e-12 for j ≤ 12.
fn fourier_oracle(f: &dyn Fn(f64) -> f64, breakpoints: &[f64], h: usize) -> Vec<Complex64> {
    let mut cuts: Vec<f64> = breakpoints.iter().map(|b| b.rem_euclid(2.0 * PI)).collect();
    cuts.push(0.0);
    cuts.push(2.0 * PI);
    cuts.sort_by(f64::total_cmp);
    cuts.dedup_by(|a, b| (*a - *b).abs() < 1e-15);
    let panels = 20_000;
    let mut out = vec![Complex64::new(0.0, 0.0); h + 1];
    for w in cuts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let dx = (b - a) / panels as f64;
        // Evaluate strictly inside the piece at its ends (one-sided limits) by a tiny inset.
        let inset = 1e-14 * (b - a);
        for k in 0..=2 * panels {
            let t = (a + k as f64 * dx / 2.0).clamp(a + inset, b - inset);
            let weight = if k == 0 || k == 2 * panels {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            } * dx
                / 6.0;
            let fv = f(t) * weight;
            for (j, o) in out.iter_mut().enumerate() {
                *o += fv * Complex64::from_polar(1.0, -(j as f64) * t);
            }
        }
    }
    for (j, o) in out.iter_mut().enumerate() {
        *o /= if j == 0 { 2.0 * PI } else { PI };
    }
    out
}

fn max_abs_diff(a: &[Complex64], b: &[Complex64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).norm())
        .fold(0.0, f64::max)
}

#[test]
fn oracle_reproduces_textbook_fourier_pairs() {
    // Sawtooth θ on [0, 2π): θ = π − 2 Σ sin(jθ)/j, i.e. N_0 = π, N_j = 2i/j (any table of
    // Fourier series, e.g. Abramowitz & Stegun / Bronstein).
    let saw = fourier_oracle(&|t| t, &[], 10);
    let mut expect = vec![Complex64::new(PI, 0.0)];
    expect.extend((1..=10).map(|j| Complex64::new(0.0, 2.0 / j as f64)));
    // 1e-11: Simpson error estimate above (< 1e-13) with margin for summing 4e4 terms.
    assert!(max_abs_diff(&saw, &expect) < 1e-11, "{saw:?}");

    // Triangle |θ − π| on [0, 2π) = π/2 + (4/π) Σ_{j odd} cos(jθ)/j², a kink at π.
    let tri = fourier_oracle(&|t| (t - PI).abs(), &[PI], 10);
    let expect: Vec<Complex64> = (0..=10)
        .map(|j| match j {
            0 => Complex64::new(PI / 2.0, 0.0),
            j if j % 2 == 1 => Complex64::new(4.0 / (PI * (j * j) as f64), 0.0),
            _ => Complex64::new(0.0, 0.0),
        })
        .collect();
    assert!(max_abs_diff(&tri, &expect) < 1e-11, "{tri:?}");

    // Shifted square wave sgn(sin(θ − a)) = (4/π) Σ_{j odd} sin(j(θ − a))/j:
    // N_j = −(4i/(πj)) e^{−ija} for odd j; jumps at a and a + π.
    let a = 0.7;
    let sq = fourier_oracle(&|t| (t - a).sin().signum(), &[a, a + PI], 9);
    let expect: Vec<Complex64> = (0..=9)
        .map(|j| {
            if j % 2 == 1 {
                Complex64::new(0.0, -4.0 / (PI * j as f64))
                    * Complex64::from_polar(1.0, -(j as f64) * a)
            } else {
                Complex64::new(0.0, 0.0)
            }
        })
        .collect();
    assert!(max_abs_diff(&sq, &expect) < 1e-11, "{sq:?}");
}

#[test]
fn zeta_does_not_change_a1_or_eps() {
    // Paper §3: "bilinear damping, i.e. ζ has no influence on the amplitude a1 and the phase
    // shift ε". In the closed form ζ enters only a0, so the equality is exact (bitwise).
    for &(beta, r, eta) in &[
        (0.2, 0.0, 0.7),
        (0.5, 0.1, 1.3),
        (1.0, 0.3, 2.5),
        (0.05, 0.0, 1.0),
    ] {
        let base = solve_hb1(&groups(beta, 0.0, r, eta)).unwrap();
        for zeta in [-0.8, -0.3, 0.3, 0.5, 1.0] {
            let s = solve_hb1(&groups(beta, zeta, r, eta)).unwrap();
            assert_eq!(s.a1, base.a1);
            assert_eq!(s.eps, base.eps);
        }
    }
}

#[test]
fn bilinear_damping_lowers_the_mean_and_friction_keeps_its_sign() {
    // Paper §3: bilinear damping shifts the mean negative, a0 < 0; "additional Coulomb friction
    // changes the magnitude of a0, but not the sign".
    for &(beta, eta) in &[(0.2, 0.7), (0.5, 1.3), (1.0, 2.5)] {
        let plain = solve_hb1(&groups(beta, 0.5, 0.0, eta)).unwrap();
        assert!(plain.a0 < 0.0);
        for r in [0.05, 0.1, 0.2] {
            let with_r = solve_hb1(&groups(beta, 0.5, r, eta)).unwrap();
            assert!(with_r.a0 < 0.0, "sign kept");
            // Friction reduces a1 (the sin-balance gains 4r/π), so |a0| = (2/π)ζβη a1 shrinks.
            assert!(with_r.a0.abs() < plain.a0.abs(), "size changed");
        }
    }
}

#[test]
fn linear_case_is_the_frequency_response() {
    // ζ = r = 0: x'' + βx' + x = η² e^{iθ} ⇒ X1 = η² / (1 − η² + iβη), and the force
    // n = x + βx' has N1 = (1 + iβη) X1, all other harmonics zero.
    for &(beta, eta) in &[(0.1, 0.5), (0.3, 1.0), (0.7, 1.7), (2.0, 4.0)] {
        let s = solve_hb1(&groups(beta, 0.0, 0.0, eta)).unwrap();
        let x1 = Complex64::new(eta * eta, 0.0) / Complex64::new(1.0 - eta * eta, beta * eta);
        // 1e-14 relative: a handful of flops in each form, round-off only.
        assert!(
            (s.displacement_harmonic() - x1).norm() <= 1e-14 * x1.norm(),
            "{beta} {eta}"
        );
        let n = s.force_harmonics(6);
        let n1 = Complex64::new(1.0, beta * eta) * x1;
        assert!((n[1] - n1).norm() <= 1e-14 * n1.norm());
        assert!(
            n.iter()
                .enumerate()
                .filter(|(j, _)| *j != 1)
                .all(|(_, c)| c.norm() <= 1e-15 * n1.norm())
        );
        assert_eq!(s.a0, 0.0);
    }
}

#[test]
fn balance_equations_hold() {
    // The three balance equations of the module docs, directly.
    for &(beta, zeta, r, eta) in &[
        (0.3, 0.5, 0.1, 1.2),
        (0.8, -0.4, 0.3, 0.9),
        (0.1, 1.0, 0.0, 0.5),
    ] {
        let s = solve_hb1(&groups(beta, zeta, r, eta)).unwrap();
        let e2 = eta * eta;
        // Relative 1e-13: round-off of a quadratic's root with O(1) coefficients.
        assert!(((1.0 - e2) * s.a1 - e2 * s.eps.cos()).abs() <= 1e-13 * e2);
        assert!((beta * eta * s.a1 + 4.0 * r / PI - e2 * s.eps.sin()).abs() <= 1e-13 * e2);
        assert!((s.a0 + 2.0 / PI * zeta * beta * eta * s.a1).abs() <= 1e-15 * s.a1);
        assert!(s.a1 > 0.0 && (0.0..=PI).contains(&s.eps));
    }
}

#[test]
fn closed_form_force_harmonics_match_the_numerical_fourier_integral() {
    for &(beta, zeta, r, eta) in &[
        (0.3, 0.5, 0.0, 1.2),
        (0.3, 0.0, 0.2, 1.2),
        (0.8, -0.4, 0.3, 0.9),
        (0.5, 0.7, 0.1, 2.2),
    ] {
        let s = solve_hb1(&groups(beta, zeta, r, eta)).unwrap();
        let h = 12;
        let closed = s.force_harmonics(h);
        // n(θ) jumps (sgn) and kinks (|x'|) where x' = 0: θ = ε and ε + π.
        let numeric = fourier_oracle(&|t| s.force(t), &[s.eps, s.eps + PI], h);
        let scale = closed[1].norm();
        // 1e-11 relative: the oracle's accuracy (textbook-pair test above).
        assert!(
            max_abs_diff(&closed, &numeric) <= 1e-11 * scale,
            "{closed:?}\n{numeric:?}"
        );
    }
}

#[test]
fn bilinear_gives_base_and_even_harmonics_coulomb_base_and_odd() {
    // Paper §3: "with bilinear damping the normal forces … contain only the base frequency and
    // even multiples whereas with Coulomb friction only the base frequency and odd multiples".
    let bil = solve_hb1(&groups(0.4, 0.6, 0.0, 1.3))
        .unwrap()
        .force_harmonics(10);
    let scale = bil[1].norm();
    for (j, c) in bil.iter().enumerate() {
        if j % 2 == 1 && j > 1 {
            assert_eq!(c.norm(), 0.0, "odd harmonic {j} of the bilinear force");
        }
        if j % 2 == 0 && j > 0 {
            assert!(c.norm() > 1e-3 * scale, "even harmonic {j} present");
        }
    }
    // The mean force vanishes (n = −(x+u)'' is a second derivative); round-off only.
    assert!(bil[0].norm() <= 1e-15 * scale);

    let cou = solve_hb1(&groups(0.4, 0.0, 0.2, 1.3))
        .unwrap()
        .force_harmonics(10);
    for (j, c) in cou.iter().enumerate() {
        if j % 2 == 0 {
            assert_eq!(c.norm(), 0.0, "even harmonic {j} of the Coulomb force");
        } else {
            assert!(c.norm() > 1e-3 * cou[1].norm(), "odd harmonic {j} present");
        }
    }
}

#[test]
fn sticking_is_a_structured_error_never_nan() {
    // 4r/π ≥ η²: no non-stop solution.
    let eta: f64 = 0.8;
    let r_crit = PI * eta * eta / 4.0;
    // (r_crit itself rounds either way in 4r/π vs η²; one part in 1e12 above is unambiguous.)
    for r in [r_crit * (1.0 + 1e-12), 1.5 * r_crit, 10.0] {
        match solve_hb1(&groups(0.3, 0.5, r, eta)) {
            Err(HarmonicError::NoNonStopSolution { eta: e, r: rr }) => {
                assert_eq!((e, rr), (eta, r));
            }
            other => panic!("expected NoNonStopSolution, got {other:?}"),
        }
    }
    // Just below the threshold the amplitude is small and positive, not NaN.
    let s = solve_hb1(&groups(0.3, 0.5, r_crit * (1.0 - 1e-9), eta)).unwrap();
    assert!(s.a1.is_finite() && s.a1 > 0.0);
}

#[test]
fn bad_groups_and_undamped_resonance_are_errors() {
    assert!(matches!(
        solve_hb1(&groups(-0.1, 0.0, 0.0, 1.0)),
        Err(HarmonicError::InvalidParameter { name: "beta", .. })
    ));
    assert!(matches!(
        solve_hb1(&groups(0.1, 1.5, 0.0, 1.0)),
        Err(HarmonicError::InvalidParameter { name: "zeta", .. })
    ));
    assert!(matches!(
        solve_hb1(&groups(0.1, 0.0, f64::NAN, 1.0)),
        Err(HarmonicError::InvalidParameter { name: "r", .. })
    ));
    assert!(matches!(
        solve_hb1(&groups(0.1, 0.0, 0.0, 0.0)),
        Err(HarmonicError::InvalidParameter { name: "eta", .. })
    ));
    for r in [0.0, 0.1] {
        assert!(matches!(
            solve_hb1(&groups(0.0, 0.0, r, 1.0)),
            Err(HarmonicError::UndampedResonance { .. })
        ));
    }
}

#[test]
fn from_physical_gives_the_papers_groups() {
    use washboard_vehicle::{QuarterCar, Suspension};
    // m = 4 kg, c = 100 N/m ⇒ ω0 = 5 rad/s; d = 6 N s/m ⇒ β = 6/(4·5) = 0.3;
    // R = 2 N, û = 0.1 m ⇒ r = 2/(100·0.1) = 0.2; v = 3 m/s, Ω_w = 2 rad/m ⇒ η = 6/5.
    let car = QuarterCar {
        mass: 4.0,
        suspension: Suspension {
            bilinear: 0.5,
            friction: 2.0,
            ..Suspension::linear(100.0, 6.0)
        },
    };
    let g = QuarterCarGroups::from_physical(&car, 3.0, 2.0, 0.1).unwrap();
    let expect = groups(0.3, 0.5, 0.2, 1.2);
    // 1e-15 relative: one division each.
    for (a, b) in [
        (g.beta, expect.beta),
        (g.zeta, expect.zeta),
        (g.r, expect.r),
        (g.eta, expect.eta),
    ] {
        assert!((a - b).abs() <= 1e-15 * b.abs());
    }
}
