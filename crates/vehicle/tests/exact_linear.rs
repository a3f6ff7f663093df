//! The exact path for the linear quarter car against the closed-form frequency response.
//!
//! Reference: for `m ÿ = −F`, `F = c(y − u) + d(ẏ − u̇)` and the road `u = û cos(ωt)` (wheel at
//! `x = vt` on `û cos(kx)`, `ω = kv`), the steady state is `F = Re(F̂ e^{iωt})` with
//! `F̂ = m ω² H û`, `H = (c + iωd)/(c − mω² + iωd)` (textbook base excitation). The mean of a
//! harmonic over the cell `[t_i − Δt/2, t_i + Δt/2]` is its value at `t_i` times
//! `sinc(ωΔt/2) = sin(ωΔt/2)/(ωΔt/2)`, and `ωΔt/2 = kΔx/2`.

use std::f64::consts::TAU;
use washboard_road::PeriodicCubicSpline;
use washboard_vehicle::exact::{ExactQuarterCar, Mode, RoadView, State};
use washboard_vehicle::{QuarterCar, Suspension};

/// Complex helpers (re, im).
fn cdiv(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    let d = b.0 * b.0 + b.1 * b.1;
    ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
}

/// Harmonic road spline: `n_w` wavelengths `lambda`, `spw` samples per wavelength, amplitude `amp`.
fn harmonic_spline(n_w: usize, spw: usize, lambda: f64, amp: f64) -> PeriodicCubicSpline {
    let dx = lambda / spw as f64;
    let k = TAU / lambda;
    let samples: Vec<f64> = (0..n_w * spw)
        .map(|i| amp * (k * i as f64 * dx).cos())
        .collect();
    PeriodicCubicSpline::new(&samples, dx).unwrap()
}

/// Max error of the cell loads against the closed form, relative to |F̂|.
fn linear_error(car: &QuarterCar, v: f64, spw: usize) -> f64 {
    let (lambda, amp, n_w) = (TAU, 1.0, 2);
    let spline = harmonic_spline(n_w, spw, lambda, amp);
    let road = RoadView::from_spline(&spline);
    let dx = spline.spacing();
    let exact = ExactQuarterCar::new(car, v, dx).unwrap();
    let lap = exact
        .steady_lap(road, State::at_rest(0.0), 1e-13, 20)
        .unwrap();
    let (m, c, d) = (car.mass, car.suspension.stiffness, car.suspension.damping);
    let k = TAU / lambda;
    let om = k * v;
    let h = cdiv((c, om * d), (c - m * om * om, om * d));
    let f_hat = (m * om * om * h.0 * amp, m * om * om * h.1 * amp);
    let arg = 0.5 * k * dx;
    let sinc = arg.sin() / arg;
    let mag = f_hat.0.hypot(f_hat.1);
    lap.lap
        .loads
        .iter()
        .enumerate()
        .map(|(i, &load)| {
            let t = i as f64 * dx / v;
            let (s, co) = (om * t).sin_cos();
            let expected = (f_hat.0 * co - f_hat.1 * s) * sinc;
            (load - expected).abs() / mag
        })
        .fold(0.0, f64::max)
}

fn fig7_linear() -> QuarterCar {
    QuarterCar {
        mass: 1.0,
        suspension: Suspension::linear(1.0, 0.2),
    }
}

#[test]
fn linear_loads_match_frequency_response() {
    // The spline's slope error at 256 samples per wavelength is 1.2e-7 of û·k (road crate's
    // measurement) and enters F through c·x + d·w; 3e-7 of |F̂| allows that with a factor 2.5.
    let err = linear_error(&fig7_linear(), 1.5, 256);
    assert!(err < 3e-7, "error {err:e}");
    // Undamped, overdamped and near-critical cars are exact too (the exponential's branches).
    for d in [0.0, 2.0, 5.0, 2.0 + 1e-9] {
        let car = QuarterCar {
            mass: 1.0,
            suspension: Suspension::linear(1.0, d),
        };
        let err = linear_error(&car, 0.7, 256);
        assert!(err < 3e-7, "d = {d}: error {err:e}");
    }
}

#[test]
fn linear_error_converges_at_the_spline_rate() {
    // The only approximation is the road's spline, error O(Δx⁴) in u and O(Δx³) in u' (de Boor):
    // halving Δx must divide the load error by at least 2³ (observed order ≥ 2.8 allows
    // for the asymptotic regime not yet being exact at 32 samples per wavelength).
    let car = fig7_linear();
    let e1 = linear_error(&car, 1.5, 32);
    let e2 = linear_error(&car, 1.5, 64);
    let order = (e1 / e2).log2();
    eprintln!("errors {e1:e} {e2:e} order {order}");
    assert!(order > 2.8, "order {order}");
}

#[test]
fn linear_steady_state_in_two_laps() {
    // The linear lap map is affine, so the Newton step with its exact Jacobian lands on the
    // fixed point: the second lap is periodic to round-off (1e-12 relative allows ~1e4 ulps
    // of accumulated rounding over 1024 half steps).
    let spline = harmonic_spline(2, 256, TAU, 1.0);
    let exact = ExactQuarterCar::new(&fig7_linear(), 1.5, spline.spacing()).unwrap();
    let s = exact
        .steady_lap(
            RoadView::from_spline(&spline),
            State::at_rest(0.3),
            1e-12,
            10,
        )
        .unwrap();
    assert!(s.laps <= 2, "laps {}", s.laps);
    assert!(s.residual <= 1e-12);
    assert_eq!(s.lap.end_state.mode, s.lap.start_state.mode);
    assert!(matches!(
        s.lap.start_state.mode,
        Mode::SlipPositive | Mode::SlipNegative
    ));
}

#[test]
fn linear_force_std_and_min_match_the_phasor() {
    // F = Re(F̂ e^{iωt}) over whole periods: time-weighted std |F̂|/√2, minimum −|F̂|.
    let (m, c, d, v) = (1.0, 1.0, 0.2, 1.5);
    let spline = harmonic_spline(2, 256, TAU, 1.0);
    let exact = ExactQuarterCar::new(&fig7_linear(), v, spline.spacing()).unwrap();
    let s = exact
        .steady_lap(
            RoadView::from_spline(&spline),
            State::at_rest(0.0),
            1e-13,
            10,
        )
        .unwrap();
    let om = v;
    let h = cdiv((c, om * d), (c - m * om * om, om * d));
    let mag = m * om * om * h.0.hypot(h.1);
    // Spline error ~1e-7 of |F̂| (as above); the quadrature of F² and the Hermite minimum add
    // O((ωh)⁴) ≈ 2e-8 relative: 5e-7 covers both.
    assert!(
        (s.lap.force_std - mag / 2f64.sqrt()).abs() < 5e-7 * mag,
        "std {} vs {}",
        s.lap.force_std,
        mag / 2f64.sqrt()
    );
    assert!(
        (s.lap.force_min + mag).abs() < 5e-7 * mag,
        "min {} vs {}",
        s.lap.force_min,
        -mag
    );
    assert!(s.lap.force_mean.abs() < 1e-12 * mag);
}
