//! The hybrid vehicle models against closed forms: the linear frequency response, Den Hartog's
//! exact Coulomb + viscous steady state (base excitation), the locked regime, exact cell means,
//! and the half car's decoupled special case.

use crate::cell_means;
use nalgebra::{Vector2, Vector4};
use std::f64::consts::{PI, TAU};
use washboard_integrator::{Method, Options, Start, integrate_sampled};
use washboard_road::HarmonicRoad;
use washboard_test_models::{DenHartog, DenHartogProblem};
use washboard_vehicle::hybrid::{
    HalfCarModel, QuarterCarModel, Regime, SteadySettings, WheelMode, harmonic_steady_state,
};
use washboard_vehicle::{Axle, HalfCar, QuarterCar, Suspension};

fn car(d: f64, zeta: f64, r: f64) -> QuarterCar {
    QuarterCar {
        mass: 1.0,
        suspension: Suspension {
            stiffness: 1.0,
            damping: d,
            bilinear: zeta,
            friction: r,
            cubic_stiffness: 0.0,
        },
    }
}

fn road() -> HarmonicRoad {
    HarmonicRoad {
        amplitude: 1.0,
        wavelength: TAU,
        phase: 0.0,
    }
}

/// Linear quarter car in relative coordinates x = y − u: `m ẍ + d ẋ + c x = −m ü = m Ω² û cos Ωt`,
/// so `x = X cos(Ωt − ε)` with `X/û = mΩ²/√((c − mΩ²)² + (dΩ)²)`, `ε = atan2(dΩ, c − mΩ²)`, and the
/// force `F = c x + d ẋ` has amplitude `X √(c² + (dΩ)²)`.
#[test]
fn linear_steady_state_matches_frequency_response() {
    for (v, method) in [(1.5f64, Method::Dopri5), (0.7, Method::Dop853)] {
        let q = car(0.2, 0.0, 0.0);
        let w = v; // Ω = v·2π/λ with λ = 2π
        let k = 1.0 - w * w;
        let x_amp = w * w / (k * k + (0.2 * w).powi(2)).sqrt();
        let eps = (0.2 * w).atan2(k);
        let opts = Options::default().with_method(method);
        let ss = harmonic_steady_state(&q, &road(), v, 3, &opts, &SteadySettings::default(), None)
            .unwrap();
        // 1e-8 relative: the bar; the residual 1e-10 and rtol 1e-9 stay below it
        assert!(
            (ss.a1 - x_amp).abs() < 1e-8 * x_amp,
            "{method:?}: a1 {} vs {x_amp}",
            ss.a1
        );
        assert!(
            (ss.eps - eps).abs() < 1e-8,
            "{method:?}: eps {} vs {eps}",
            ss.eps
        );
        assert!(ss.a0.abs() < 1e-8 * x_amp, "a0 = {}", ss.a0);
        let n1 = x_amp * (1.0 + (0.2 * w).powi(2)).sqrt();
        assert!((ss.force_harmonics[1] - n1).abs() < 1e-8 * n1);
        // a linear system has no higher harmonics: zero up to the integration error
        assert!(ss.force_harmonics[2].abs() < 1e-8 * n1 && ss.force_harmonics[3].abs() < 1e-8 * n1);
        assert_eq!(ss.regime, Regime::NonStop);
        assert!(ss.residual <= 1e-10);
    }
}

/// First Fourier coefficients (cos, sin) of Den Hartog's exact x (`washboard-test-models`) over
/// one period, by 40-point Gauss–Legendre on 64 sub-intervals of each (smooth) half period:
/// converged to round-off.
fn first_harmonic(ex: &DenHartog) -> (f64, f64) {
    let (xs, ws) = washboard_integrator::gauss_legendre(40);
    let w = ex.problem.omega;
    let half = PI / w;
    let (mut a, mut b) = (0.0, 0.0);
    for p in 0..128 {
        let lo = ex.switch_time + p as f64 * half / 64.0;
        let dl = half / 64.0;
        for (xi, wi) in xs.iter().zip(&ws) {
            let t = lo + 0.5 * dl * (xi + 1.0);
            let x = ex.state(t)[0];
            a += 0.5 * dl * wi * x * (w * t).cos();
            b += 0.5 * dl * wi * x * (w * t).sin();
        }
    }
    let tp = TAU / w;
    (2.0 * a / tp, 2.0 * b / tp)
}

#[test]
fn quarter_car_with_friction_is_den_hartogs_oscillator() {
    let (d, r, v) = (0.2, 0.1, 0.8);
    let q = car(d, 0.0, r);
    let w = v;
    // Den Hartog (1931) with F0 = m Ω² û (base excitation seen in relative coordinates).
    let ex = DenHartog::solve(DenHartogProblem {
        m: 1.0,
        c: 1.0,
        d,
        r,
        f0: w * w,
        omega: w,
    })
    .expect("a non-stop motion");
    let (ac, as_) = first_harmonic(&ex);
    let (a1, eps) = (ac.hypot(as_), as_.atan2(ac));
    let opts = Options::default().with_method(Method::Dop853);
    let ss =
        harmonic_steady_state(&q, &road(), v, 5, &opts, &SteadySettings::default(), None).unwrap();
    // the bar: 1e-8 in amplitude (relative) and phase
    assert!((ss.a1 - a1).abs() < 1e-8 * a1, "a1 {} vs {a1}", ss.a1);
    assert!((ss.eps - eps).abs() < 1e-8, "eps {} vs {eps}", ss.eps);
    // half-wave symmetry: zero mean and no even force harmonics (to integration accuracy)
    assert!(ss.a0.abs() < 1e-8);
    assert!(ss.force_harmonics[2].abs() < 1e-8 && ss.force_harmonics[4].abs() < 1e-8);
    assert_eq!(ss.regime, Regime::NonStop);
}

/// η² ≤ r: from x = 0 the friction needed to hold the suspension, `m Ω² û |cos Ωt|`, never
/// exceeds R, so it stays locked (x ≡ 0, F = −m ü).
#[test]
fn locked_suspension_when_eta_squared_below_r() {
    let q = car(0.2, 0.0, 0.5);
    let v = 0.6; // η² = 0.36 ≤ r = 0.5
    let ss = harmonic_steady_state(
        &q,
        &road(),
        v,
        3,
        &Options::default(),
        &SteadySettings::default(),
        None,
    )
    .unwrap();
    assert_eq!(ss.regime, Regime::Locked);
    // in stick the body follows the road by integrating ÿ = ü: x drifts by ~rtol per period
    assert!(
        ss.a1 < 1e-9 && ss.a0.abs() < 1e-9,
        "a0 {} a1 {}",
        ss.a0,
        ss.a1
    );
    // F = −m ü = m Ω² û cos Ωt: n1 = η² exactly (round-off of the quadrature only)
    // (quadrature round-off only: F in stick is −m ü from the road, not from the state)
    assert!((ss.force_harmonics[1] - v * v).abs() < 1e-12);
    // first-order HB's non-stop bound 4r/π < η² fails too
    assert!(!ss.hb1_nonstop);
}

/// Between the locked and the non-stop regime the element sticks; by the half-wave symmetry of
/// Coulomb friction the stick phases come in pairs.
#[test]
fn stick_phases_come_in_pairs() {
    let q = car(0.2, 0.0, 0.5);
    let ss = harmonic_steady_state(
        &q,
        &road(),
        0.8,
        3,
        &Options::default(),
        &SteadySettings::default(),
        None,
    )
    .unwrap();
    match ss.regime {
        Regime::StickPhases { per_period } => {
            assert!(per_period % 2 == 0 && per_period > 0, "{per_period}")
        }
        other => panic!("expected stick phases, got {other:?}"),
    }
}

/// Cell means from momentum equal the exact mean of F = c x + d ẋ over each cell in the linear
/// steady state: `(1/Δt)∫ F dt` with `x = X cos(Ωt − ε)` in closed form.
#[test]
fn cell_mean_forces_are_exact_means() {
    let (d, v) = (0.2, 1.5);
    let q = car(d, 0.0, 0.0);
    let rd = road();
    let w = v;
    let k = 1.0 - w * w;
    let x_amp = w * w / (k * k + (d * w).powi(2)).sqrt();
    let eps = (d * w).atan2(k);
    // start exactly on the steady state: y = u + x, ẏ = u̇ + ẋ at t = 0
    let y0 = Vector2::new(1.0 + x_amp * eps.cos(), x_amp * w * eps.sin());
    let model = QuarterCarModel::new(q, &rd, v).unwrap();
    let bounds: Vec<f64> = (0..=64).map(|i| i as f64 * 0.05).collect();
    let (_, states) = integrate_sampled(
        &model,
        Start::new(0.0, y0),
        3.2,
        &Options::default(),
        &[&bounds],
    )
    .unwrap();
    let cell_forces = cell_means::quarter(q.mass, &bounds, &states[0]);
    // ∫ (c x + d ẋ) dt = c X sin(Ωt − ε)/Ω + d X cos(Ωt − ε)
    let prim = |t: f64| x_amp * ((w * t - eps).sin() / w + d * (w * t - eps).cos());
    for (i, f) in cell_forces.iter().enumerate() {
        let (a, b) = (bounds[i], bounds[i + 1]);
        let exact = (prim(b) - prim(a)) / (b - a);
        // 1e-8 of the force amplitude: ẏ is accurate to ~rtol, divided by Δt = 0.05
        assert!(
            (f - exact).abs() < 1e-8 * x_amp * 20.0,
            "cell {i}: {f} vs {exact}"
        );
    }
}

/// A half car with `J = m s_f s_r` decouples (the coupling term `1/m − s_f s_r/J` of
/// `ÿ = −A F` vanishes): each axle moves as a quarter car of mass `m s_r/L` (front) and
/// `m s_f/L` (rear). With friction and a bilinear damper on both axles the front wheel must
/// reproduce the quarter car driven over the road shifted by `s_f`.
#[test]
fn decoupled_half_car_equals_two_quarter_cars() {
    let (m, sf, sr, v) = (2.0, 0.6, 0.9, 0.8);
    let l = sf + sr;
    let susp = Suspension {
        stiffness: 1.5,
        damping: 0.3,
        bilinear: 0.4,
        friction: 0.6,
        cubic_stiffness: 0.0,
    };
    let hc = HalfCar {
        mass: m,
        inertia: m * sf * sr,
        front: Axle {
            distance: sf,
            suspension: susp,
        },
        rear: Axle {
            distance: sr,
            suspension: susp,
        },
    };
    let rd = road();
    let half = HalfCarModel::new(hc, &rd, v).unwrap();
    let shifted = HarmonicRoad {
        phase: rd.wavenumber() * sf,
        ..rd
    };
    let qc = QuarterCarModel::new(
        QuarterCar {
            mass: m * sr / l,
            suspension: susp,
        },
        &shifted,
        v,
    )
    .unwrap();
    let opts = Options::default()
        .with_method(Method::Dop853)
        .with_tolerances(1e-11, 1e-14);
    let times: Vec<f64> = (0..=200).map(|i| i as f64 * 0.1).collect();
    let bounds: Vec<f64> = (0..=40).map(|i| i as f64 * 0.5).collect();
    // both start at rest, 0 m: body level, wheels on a road that is not level
    let (h_end, h_states) = integrate_sampled(
        &half,
        Start::new(0.0, Vector4::zeros()),
        20.0,
        &opts,
        &[&bounds, &times],
    )
    .unwrap();
    let h_front = cell_means::half(&hc, true, &bounds, &h_states[0]);
    let (_, q_states) = integrate_sampled(
        &qc,
        Start::new(0.0, Vector2::zeros()),
        20.0,
        &opts,
        &[&bounds, &times],
    )
    .unwrap();
    let q_cells = cell_means::quarter(m * sr / l, &bounds, &q_states[0]);
    for (h, q) in h_states[1].iter().zip(&q_states[1]) {
        let yf = h[0] + sf * h[2];
        // 1e-8 of the road amplitude: both integrations at rtol 1e-11, events located on each
        assert!((yf - q[0]).abs() < 1e-8, "{yf} vs {}", q[0]);
    }
    for (a, b) in h_front.iter().zip(&q_cells) {
        assert!((a - b).abs() < 1e-8 * (1.0 + b.abs()), "{a} vs {b}");
    }
    assert!(
        h_end.events.iter().any(|e| e.to[0] == WheelMode::Stick),
        "the test must exercise sticking"
    );
}
