//! The integrator against closed-form solutions: convergence order, event location, a stick
//! interval, Den Hartog's steady state, and clear errors.

use crate::common;

use common::{DenHartog, Forced, Slip};
use nalgebra::{SVector, Vector2};
use std::f64::consts::PI;
use washboard_integrator::{
    Direction, IntegratorError, Method, Options, PiecewiseSmooth, Start, Transition, integrate,
    integrate_sampled,
};
use washboard_test_models::{DenHartog as DenHartogExact, DenHartogProblem};

fn end_error(method: Method, h: f64, t_end: f64) -> f64 {
    let opts = Options::default().with_method(method).with_fixed_step(h);
    let sol = integrate(
        &Forced,
        Start::new(0.0, Vector2::zeros()),
        t_end,
        &opts,
        &mut (),
    )
    .unwrap();
    (sol.y - Forced::exact(t_end)).amax()
}

/// Fixed-step convergence: with h halved the global error of an order-p method drops by 2^p.
/// Measured order = log2(e(h)/e(h/2)) on the last halving above round-off; the step sizes are
/// chosen so the errors lie between ~1e-5 and ~1e-11 (asymptotic range, far above 1e-15
/// round-off).
#[test]
fn measured_convergence_orders_are_5_and_8() {
    let t_end = 10.0;
    for (method, p, steps) in [
        (Method::Dopri5, 5.0, [50usize, 100, 200]),
        (Method::Dop853, 8.0, [25, 50, 100]),
    ] {
        let e: Vec<f64> = steps
            .iter()
            .map(|n| end_error(method, t_end / *n as f64, t_end))
            .collect();
        for w in e.windows(2) {
            let order = (w[0] / w[1]).log2();
            // ±0.3 is the tolerance the issue sets; pre-asymptotic terms are smaller than that here
            assert!(
                (order - p).abs() <= 0.3,
                "{method:?}: errors {e:?}, order {order}"
            );
        }
    }
}

/// Adaptive defaults (rtol 1e-9, atol 1e-12) give ≥ 8 correct digits on the smooth problem
/// over 10 time units (~1.6 periods) and the two methods agree.
#[test]
fn default_tolerances_give_eight_digits() {
    for method in [Method::Dopri5, Method::Dop853] {
        let opts = Options::default().with_method(method);
        let sol = integrate(
            &Forced,
            Start::new(0.0, Vector2::zeros()),
            10.0,
            &opts,
            &mut (),
        )
        .unwrap();
        let err = (sol.y - Forced::exact(10.0)).amax();
        // amplitude of the solution is ≤ 2/3: 1e-8 absolute is 8 digits
        assert!(err < 1e-8, "{method:?}: {err}");
    }
}

/// Samples come from the interpolant: dense output of order 4 (DOPRI5) / 7 (DOP853) is accurate
/// to about the tolerance between step ends.
#[test]
fn sampled_states_match_exact_solution() {
    let times: Vec<f64> = (0..=1000).map(|i| i as f64 * 0.01).collect();
    for method in [Method::Dopri5, Method::Dop853] {
        let opts = Options::default().with_method(method);
        let (sol, s) = integrate_sampled(
            &Forced,
            Start::new(0.0, Vector2::zeros()),
            10.0,
            &opts,
            &[&times],
        )
        .unwrap();
        assert_eq!(s[0].len(), times.len());
        let worst = times
            .iter()
            .zip(&s[0])
            .map(|(t, y)| (y - Forced::exact(*t)).amax())
            .fold(0.0, f64::max);
        // same 8-digit bound as at step ends: the interpolant must not be the weak point
        assert!(worst < 1e-8, "{method:?}: {worst}");
        assert!(
            sol.stats.steps < 1000,
            "steps were not shortened for the 1001 samples"
        );
    }
}

/// Oscillator ẍ = −x from x = 1: the switching function x crosses zero at t = π/2 + kπ, falling
/// for even k and rising for odd k. Only falling crossings fire here.
struct Crossings;
impl PiecewiseSmooth<2> for Crossings {
    type Mode = u8;
    fn num_switching(&self) -> usize {
        1
    }
    fn rhs(&self, _: &u8, _: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
        Vector2::new(y[1], -y[0])
    }
    fn switching(&self, _: &u8, _: f64, y: &SVector<f64, 2>, g: &mut [f64]) {
        g[0] = y[0];
    }
    fn direction(&self, _: &u8, _: usize) -> Direction {
        Direction::Falling
    }
    fn event(&self, m: &u8, _: usize, _: f64, _: &SVector<f64, 2>) -> Transition<u8, 2> {
        Transition {
            mode: m + 1,
            state: None,
        }
    }
    fn initial_mode(&self, _: f64, _: &SVector<f64, 2>) -> u8 {
        0
    }
}

#[test]
fn event_times_are_located_to_1e_10() {
    for method in [Method::Dopri5, Method::Dop853] {
        // the crossing time is only as accurate as the state (|ẋ| = 1 there): at the default
        // rtol 1e-9 the global error is ~1e-10, so 1e-10 in time needs rtol 1e-11
        let opts = Options::default()
            .with_method(method)
            .with_tolerances(1e-11, 1e-14);
        let sol = integrate(
            &Crossings,
            Start::new(0.0, Vector2::new(1.0, 0.0)),
            20.0,
            &opts,
            &mut (),
        )
        .unwrap();
        // falling crossings of cos t in [0, 20]: π/2, 5π/2, 9π/2 (= 14.1); 13π/2 = 20.4 is outside
        let exact = [PI / 2.0, 2.5 * PI, 4.5 * PI];
        assert_eq!(sol.events.len(), exact.len(), "{method:?}");
        for (e, x) in sol.events.iter().zip(exact) {
            // the bar: 1e-10 in time (state accurate to ~1e-10 at rtol 1e-9)
            assert!((e.t - x).abs() < 1e-10, "{method:?}: {} vs {x}", e.t);
        }
        assert_eq!(sol.mode, 3);
    }
}

/// Block on a table, m ẍ = F(t) − R sgn(ẋ) with Coulomb friction R, ramp force F = F0 − k t.
/// With m = 1, v0 = 1, F0 = 1/2, R = 1, k = 1:
/// - slip up: ẋ = 1 − t/2 − t²/2, zero at t1 = 1 (root of t² + t − 2); x = t − t²/4 − t³/6,
///   x(t1) = 7/12.
/// - at t1 the friction needed to hold the block is F(1) = −1/2, |·| ≤ R: it sticks.
/// - stick until |F| reaches R: F0 − k t2 = −R ⇒ t2 = 3/2.
/// - slip down: ẍ = 3/2 − t ⇒ x = 7/12 − (t − 3/2)³/6.
struct Block;
impl Block {
    fn force(t: f64) -> f64 {
        0.5 - t
    }
}
impl PiecewiseSmooth<2> for Block {
    type Mode = Slip;
    fn num_switching(&self) -> usize {
        1
    }
    fn rhs(&self, mode: &Slip, t: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
        let fr = match mode {
            Slip::Up => 1.0,
            Slip::Down => -1.0,
            Slip::Stick => return Vector2::zeros(),
        };
        Vector2::new(y[1], Self::force(t) - fr)
    }
    fn switching(&self, mode: &Slip, t: f64, y: &SVector<f64, 2>, g: &mut [f64]) {
        g[0] = if *mode == Slip::Stick {
            Self::force(t).abs() - 1.0
        } else {
            y[1]
        };
    }
    fn direction(&self, mode: &Slip, _: usize) -> Direction {
        match mode {
            Slip::Up => Direction::Falling,
            Slip::Down | Slip::Stick => Direction::Rising,
        }
    }
    fn event(&self, from: &Slip, _: usize, t: f64, y: &SVector<f64, 2>) -> Transition<Slip, 2> {
        let f = Self::force(t);
        // leaving stick always slips (at the root |f| = R up to the bracket width)
        let mode = if *from != Slip::Stick && f.abs() <= 1.0 {
            Slip::Stick
        } else if f > 0.0 {
            Slip::Up
        } else {
            Slip::Down
        };
        Transition {
            mode,
            state: Some(Vector2::new(y[0], 0.0)),
        }
    }
    fn initial_mode(&self, _: f64, _: &SVector<f64, 2>) -> Slip {
        Slip::Up
    }
}

#[test]
fn block_under_ramp_force_sticks_on_the_exact_interval() {
    for method in [Method::Dopri5, Method::Dop853] {
        let opts = Options::default().with_method(method);
        let times = [0.5, 1.2, 3.0];
        let (sol, s) = integrate_sampled(
            &Block,
            Start::new(0.0, Vector2::new(0.0, 1.0)),
            3.0,
            &opts,
            &[&times],
        )
        .unwrap();
        let ev: Vec<(f64, Slip)> = sol.events.iter().map(|e| (e.t, e.to)).collect();
        assert_eq!(ev.len(), 2, "{ev:?}");
        // crossing times to the 1e-10
        assert!(
            (ev[0].0 - 1.0).abs() < 1e-10 && ev[0].1 == Slip::Stick,
            "{ev:?}"
        );
        assert!(
            (ev[1].0 - 1.5).abs() < 1e-10 && ev[1].1 == Slip::Down,
            "{ev:?}"
        );
        let x_exact = [
            0.5 - 0.25 / 4.0 - 0.125 / 6.0,
            7.0 / 12.0,
            7.0 / 12.0 - 1.5f64.powi(3) / 6.0,
        ];
        for (y, x) in s[0].iter().zip(x_exact) {
            // piecewise polynomial of degree ≤ 3: both methods are exact up to round-off and event
            // time error (1e-13 × velocity ≤ 1.2)
            assert!((y[0] - x).abs() < 1e-11, "{method:?}: {} vs {x}", y[0]);
        }
    }
}

/// Den Hartog (1931), "Forced vibrations with combined viscous and Coulomb damping", Trans. ASME
/// 53: the exact non-stop steady state of `m ẍ + d ẋ + c x + R sgn ẋ = F0 cos Ωt`, Den
/// Hartog's closed form from `washboard-test-models` (derived there, independent of the code
/// under test).
#[test]
fn den_hartog_steady_state_to_1e_8() {
    let p = DenHartog {
        m: 1.0,
        c: 1.0,
        d: 0.2,
        r: 0.1,
        f0: 1.0,
        omega: 0.8,
    };
    let ex = DenHartogExact::solve(DenHartogProblem {
        m: p.m,
        c: p.c,
        d: p.d,
        r: p.r,
        f0: p.f0,
        omega: p.omega,
    })
    .expect("a non-stop motion");
    let state = |t: f64| Vector2::from(ex.state(t));
    let period = 2.0 * PI / p.omega;
    // non-stop check of the exact solution: ẋ > 0 strictly inside the upward half period
    for i in 1..1000 {
        let t = ex.switch_time + 0.5 * period * i as f64 / 1000.0;
        assert!(state(t)[1] > 0.0);
    }
    // consistency of the closed form: the state repeats after one period and ẋ(τ) = 0
    assert!((state(ex.switch_time + period - 1e-9) - state(ex.switch_time)).amax() < 1e-8);
    assert!(state(ex.switch_time)[1].abs() < 1e-14);

    for method in [Method::Dopri5, Method::Dop853] {
        let opts = Options::default().with_method(method);
        let t0 = ex.switch_time;
        let y0 = state(t0);
        // 2.75 periods: five switches strictly inside, none at the end point
        let t_end = t0 + 2.75 * period;
        let times: Vec<f64> = (0..=600)
            .map(|i| t0 + 2.75 * period * i as f64 / 600.0)
            .collect();
        let start = Start {
            t: t0,
            y: y0,
            mode: Some(Slip::Up),
            step: None,
        };
        let (sol, s) = integrate_sampled(&p, start, t_end, &opts, &[&times]).unwrap();
        let worst = times
            .iter()
            .zip(&s[0])
            .map(|(t, y)| (y[0] - state(*t)[0]).abs())
            .fold(0.0, f64::max);
        // 1e-8 relative to the amplitude bounds both the amplitude and the phase error (a phase
        // error δ shows as ≈ X·δ in x)
        assert!(
            worst < 1e-8 * ex.amplitude,
            "{method:?}: {worst:e} vs X = {}",
            ex.amplitude
        );
        // switch times every half period; first one is the start itself (not an event)
        assert_eq!(sol.events.len(), 5, "{method:?}");
        for (k, e) in sol.events.iter().enumerate() {
            let t_exact = t0 + 0.5 * period * (k + 1) as f64;
            // the switch phase is the other unknown: 1e-8 relative to the period
            assert!(
                (e.t - t_exact).abs() < 1e-8 * period,
                "{method:?}: {} vs {t_exact}",
                e.t
            );
            assert!(e.to != Slip::Stick);
        }
    }
}

/// Bouncing ball with restitution 1/2: infinitely many impacts before t∞ = t1(1 + 2e/(1 − e))
/// = 3 t1 (t1 the first impact). The integrator must stop with a clear error near t∞, not hang.
struct Ball;
impl PiecewiseSmooth<2> for Ball {
    type Mode = ();
    fn num_switching(&self) -> usize {
        1
    }
    fn rhs(&self, _: &(), _: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
        Vector2::new(y[1], -9.81)
    }
    fn switching(&self, _: &(), _: f64, y: &SVector<f64, 2>, g: &mut [f64]) {
        g[0] = y[0];
    }
    fn direction(&self, _: &(), _: usize) -> Direction {
        Direction::Falling
    }
    fn event(&self, _: &(), _: usize, _: f64, y: &SVector<f64, 2>) -> Transition<(), 2> {
        Transition {
            mode: (),
            state: Some(Vector2::new(0.0, -0.5 * y[1])),
        }
    }
    fn initial_mode(&self, _: f64, _: &SVector<f64, 2>) {}
}

#[test]
fn zeno_ball_gives_clear_error_near_accumulation_time() {
    let t1 = (2.0f64 / 9.81).sqrt();
    let t_inf = 3.0 * t1;
    let err = integrate(
        &Ball,
        Start::new(0.0, Vector2::new(1.0, 0.0)),
        10.0,
        &Options::default(),
        &mut (),
    )
    .unwrap_err();
    match err {
        IntegratorError::Zeno { t, .. } | IntegratorError::StepSizeUnderflow { t, .. } => {
            // the guard fires within the last 1e-6 × 10 s before t∞ (plus event-time slack)
            assert!((t - t_inf).abs() < 1e-4, "{err}: t∞ = {t_inf}");
        }
        other => panic!("unexpected {other}"),
    }
}

#[test]
fn bad_inputs_are_errors() {
    let start = Start::new(0.0, Vector2::zeros());
    let bad = Options {
        rtol: -1.0,
        ..Options::default()
    };
    assert!(matches!(
        integrate(&Forced, start, 1.0, &bad, &mut ()),
        Err(IntegratorError::InvalidInput { .. })
    ));
    assert!(matches!(
        integrate(&Forced, start, -1.0, &Options::default(), &mut ()),
        Err(IntegratorError::InvalidInput { .. })
    ));
    let nan = Start::new(0.0, Vector2::new(f64::NAN, 0.0));
    assert!(matches!(
        integrate(&Forced, nan, 1.0, &Options::default(), &mut ()),
        Err(IntegratorError::NonFiniteState { .. })
    ));
    let unsorted = [0.5, 0.1];
    assert!(integrate_sampled(&Forced, start, 1.0, &Options::default(), &[&unsorted]).is_err());
    let outside = [0.5, 1.5];
    assert!(integrate_sampled(&Forced, start, 1.0, &Options::default(), &[&outside]).is_err());
}
