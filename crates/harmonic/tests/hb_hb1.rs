//! First-order harmonic balance (paper §3): closed form against independent truths —
//! the linear frequency response, the paper's qualitative claims, and a brute-force Fourier
//! integral of the approximate force (an oracle that is itself checked on textbook pairs).

use std::f64::consts::PI;

use num_complex::Complex64;
use washboard_harmonic::HarmonicError;
use washboard_harmonic::hb1::{QuarterCarGroups, solve_hb1};
// The oracle: composite Simpson on each smooth piece (see its docs for the error bound).
use washboard_test_models::fourier_coefficients as fourier_oracle;

fn groups(beta: f64, zeta: f64, r: f64, eta: f64) -> QuarterCarGroups {
    QuarterCarGroups {
        beta,
        zeta,
        r,
        eta,
        cubic: 0.0,
    }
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

// ---- the cubic spring (κ₃ > 0) ----

fn cubic_groups(beta: f64, zeta: f64, r: f64, eta: f64, cubic: f64) -> QuarterCarGroups {
    QuarterCarGroups {
        cubic,
        ..groups(beta, zeta, r, eta)
    }
}

/// Real roots of `a u³ + b u² + c u + d` (Cardano, trigonometric form where all three are
/// real), increasing: an independent solver of the ζ = r = 0 amplitude equation in u = a1².
fn cubic_roots(a: f64, b: f64, c: f64, d: f64) -> Vec<f64> {
    let p = (3.0 * a * c - b * b) / (3.0 * a * a);
    let q = (2.0 * b * b * b - 9.0 * a * b * c + 27.0 * a * a * d) / (27.0 * a * a * a);
    let shift = -b / (3.0 * a);
    if 4.0 * p * p * p + 27.0 * q * q < 0.0 {
        let m = 2.0 * (-p / 3.0).sqrt();
        let theta = (3.0 * q / (p * m)).acos() / 3.0;
        let mut r: Vec<f64> = (0..3)
            .map(|k| m * (theta - 2.0 * PI * k as f64 / 3.0).cos() + shift)
            .collect();
        r.sort_by(f64::total_cmp);
        r
    } else {
        let s = (q * q / 4.0 + p * p * p / 27.0).sqrt();
        vec![(-q / 2.0 + s).cbrt() + (-q / 2.0 - s).cbrt() + shift]
    }
}

/// With ζ = r = 0 (a0 = 0) the Duffing balance is `u(D + (3/4)κ₃u)² + β²η²u = η⁴`, u = a1²,
/// D = 1 − η²: a cubic in u. One real root: hb1's a1 is its square root; three (the fold,
/// β = 0.05, κ₃ = 0.05, η = 1.5: a1 ≈ 2.06, 4.48, 6.51): hb1 says so and gives all three.
#[test]
fn cubic_spring_amplitudes_are_the_roots_of_the_duffing_cubic() {
    for (beta, cubic, eta, expect_roots) in [(0.2, 0.3, 1.5, 1), (0.05, 0.05, 1.5, 3)] {
        let (d, k, b) = (1.0 - eta * eta, 0.75 * cubic, beta * eta);
        let u = cubic_roots(k * k, 2.0 * d * k, d * d + b * b, -eta.powi(4));
        assert_eq!(u.len(), expect_roots);
        let a1: Vec<f64> = u.iter().map(|u| u.sqrt()).collect();
        // 1e-10 relative: bisection to round-off on F(a1) (a few ulps of a1) against Cardano's
        // round-off (≈1e-14 relative for these well-separated roots).
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-10 * y;
        match solve_hb1(&cubic_groups(beta, 0.0, 0.0, eta, cubic)) {
            Ok(s) if expect_roots == 1 => {
                assert!(close(s.a1, a1[0]), "a1 {} vs {}", s.a1, a1[0]);
                assert_eq!(s.a0, 0.0);
            }
            Err(HarmonicError::MultipleSolutions { a1: got }) if expect_roots == 3 => {
                assert_eq!(got.len(), 3, "{got:?}");
                for (g, w) in got.iter().zip(&a1) {
                    assert!(close(*g, *w), "a1 {g} vs {w}");
                }
            }
            other => panic!("expected {expect_roots} roots, got {other:?}"),
        }
    }
}

/// The defining property of the first-order balance, checked by quadrature independently of
/// the closed form: the residual of the ODE `x'' + βx' + ζβ|x'| + r sgn(x') + x + κ₃x³ − η² cos θ`
/// for `x = a0 + a1 cos(θ − ε)` has no mean and no first harmonic — including the a0 coupling
/// of the bilinear damper to the cubic spring (ζ ≠ 0) and friction.
#[test]
fn cubic_spring_balance_holds_by_quadrature() {
    for (beta, zeta, r, eta, cubic) in [
        (0.2, 0.0, 0.0, 1.5, 0.3),
        (0.2, 0.5, 0.0, 1.5, 0.3),
        (0.3, 0.8, 0.1, 0.7, 2.0),
        (0.3, -0.6, 0.05, 2.5, 0.05),
    ] {
        let g = cubic_groups(beta, zeta, r, eta, cubic);
        let s = solve_hb1(&g).unwrap();
        let residual = |t: f64| {
            let phi = t - s.eps;
            let x = s.a0 + s.a1 * phi.cos();
            let v = -s.a1 * eta * phi.sin();
            let acc = -s.a1 * eta * eta * phi.cos();
            let sgn = if v > 0.0 { 1.0 } else { -1.0 };
            acc + beta * v + zeta * beta * v.abs() + r * sgn + x + cubic * x * x * x
                - eta * eta * t.cos()
        };
        let res = fourier_oracle(&residual, &[s.eps, s.eps + PI], 1);
        // 1e-10 of the forcing η²: the oracle's error (~1e-12) plus the closed form's round-off.
        assert!(
            res[0].norm() < 1e-10 * eta * eta && res[1].norm() < 1e-10 * eta * eta,
            "{g:?}: mean {} first {}",
            res[0],
            res[1]
        );
        // The force series matches its own Fourier integral (breakpoints: the zeros of x').
        let oracle = fourier_oracle(&|t| s.force(t), &[s.eps, s.eps + PI], 8);
        let closed = s.force_harmonics(8);
        assert!(
            max_abs_diff(&oracle, &closed) < 1e-10 * s.a1.max(1.0),
            "{g:?}: {oracle:?} vs {closed:?}"
        );
    }
}

/// Every vehicle parameter has a group: a car rebuilt from its groups is the car; the cubic
/// spring (the parameter that once had none) maps to κ₃ = c₃ û²/c.
#[test]
fn the_groups_represent_every_vehicle_parameter() {
    use washboard_vehicle::{QuarterCar, Suspension};
    let car = QuarterCar {
        mass: 2.0,
        suspension: Suspension {
            stiffness: 3.0,
            damping: 0.4,
            bilinear: 0.5,
            friction: 0.02,
            cubic_stiffness: 7.0,
        },
    };
    let (speed, wavenumber, amplitude) = (1.7, 2.0, 0.1);
    let g = QuarterCarGroups::from_physical(&car, speed, wavenumber, amplitude).unwrap();
    assert_eq!(g.cubic, 7.0 * 0.1 * 0.1 / 3.0);
    let (back, back_speed) = g.to_physical(2.0, 3.0, wavenumber, amplitude);
    let rel = |a: f64, b: f64| (a - b).abs() <= 1e-14 * a.abs().max(b.abs());
    assert!(rel(back_speed, speed));
    let (s, b) = (car.suspension, back.suspension);
    for (x, y) in [
        (s.damping, b.damping),
        (s.bilinear, b.bilinear),
        (s.friction, b.friction),
        (s.cubic_stiffness, b.cubic_stiffness),
    ] {
        assert!(rel(x, y), "{x} vs {y}");
    }
    // Groups that drop the cubic term describe another car: the check names the parameter.
    let dropped = QuarterCarGroups { cubic: 0.0, ..g };
    let err = dropped
        .check_represents(&car, speed, wavenumber, amplitude)
        .unwrap_err();
    assert!(
        matches!(
            err,
            HarmonicError::NotRepresented {
                parameter: "cubic_stiffness",
                ..
            }
        ),
        "{err}"
    );
}
