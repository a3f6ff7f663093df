//! The exact path at very low speed, where one half knot interval lasts longer than half a
//! natural period, against the general (DOPRI5) path at a tight tolerance on the same spline
//! road: the same number of velocity zeros per lap and the same cell loads.
//!
//! At `η = Ω/ω₀ ≈ 0.03` and 8–16 samples per wavelength a half interval `Δx/(2v)` spans
//! `1/(2 n η) ≈ 1–2` natural periods: the relative velocity `w` rings at every knot (the road's
//! third derivative jumps there) and crosses zero several times within one half interval. The
//! exact path's event search assumes at most one sign change of `ẇ` per sub-interval; it must
//! split the half interval to keep that true. The reference knows nothing of that assumption:
//! it locates every zero of `w` on a dense output with error control.

use std::f64::consts::TAU;
use washboard_integrator::{Method, Options, Start, integrate_sampled};
use washboard_road::PeriodicCubicSpline;
use washboard_vehicle::exact::{ExactQuarterCar, RoadView, State};
use washboard_vehicle::hybrid::{QuarterCarModel, SteadySettings, periodic_steady_state};
use washboard_vehicle::{QuarterCar, Suspension};

fn harmonic_spline(n_w: usize, spw: usize) -> PeriodicCubicSpline {
    let dx = TAU / spw as f64;
    let samples: Vec<f64> = (0..n_w * spw).map(|i| (i as f64 * dx).cos()).collect();
    PeriodicCubicSpline::new(&samples, dx).unwrap()
}

/// The dimensionless car of the paper (m = c = 1, ω₀ = 1 rad/s), β = 0.2.
fn car(zeta: f64, friction: f64) -> QuarterCar {
    QuarterCar {
        mass: 1.0,
        suspension: Suspension {
            stiffness: 1.0,
            damping: 0.2,
            bilinear: zeta,
            friction,
            cubic_stiffness: 0.0,
        },
    }
}

/// (events per lap, cell loads) of the general path's periodic lap: DOPRI5 at rtol 1e-12, the
/// loads from ẏ at the cell boundaries (momentum, as the exact path).
fn reference(car: &QuarterCar, spline: &PeriodicCubicSpline, speed: f64) -> (usize, Vec<f64>) {
    let n = spline.len();
    let dx = spline.spacing();
    let period = n as f64 * dx / speed;
    let model = QuarterCarModel::new(*car, spline, speed).unwrap();
    let opts = Options::default()
        .with_method(Method::Dopri5)
        .with_tolerances(1e-12, 1e-14);
    let settings = SteadySettings {
        tol: 1e-12,
        max_periods: 200,
        give_up_early: false,
    };
    let ss = periodic_steady_state(
        &model,
        Start::new(0.0, model.at_road(0.0)),
        period,
        &opts,
        &settings,
    )
    .unwrap();
    let t0 = ss.start.t;
    let times: Vec<f64> = (0..n).map(|i| t0 + (i as f64 + 0.5) * dx / speed).collect();
    let (end, states) = integrate_sampled(&model, ss.start, t0 + period, &opts, &[&times]).unwrap();
    let v: Vec<f64> = states[0].iter().map(|y| y[1]).collect();
    let cell = dx / speed;
    let loads = (0..n)
        .map(|i| {
            let left = if i == 0 { v[n - 1] } else { v[i - 1] };
            -car.mass * (v[i] - left) / cell
        })
        .collect();
    (end.stats.events, loads)
}

fn compare(car: QuarterCar, eta: f64, spw: usize) {
    let spline = harmonic_spline(2, spw);
    // λ = 2π m and ω₀ = 1 rad/s: v = η
    let speed = eta;
    let exact = ExactQuarterCar::new(&car, speed, spline.spacing()).unwrap();
    // the assumption fails without splitting: half interval / half natural period ≈ 1/(n η)
    let half = spline.spacing() / (2.0 * speed);
    assert!(
        half > std::f64::consts::PI,
        "the case must exercise the split: {half}"
    );
    let steady = exact
        .steady_lap(
            RoadView::from_spline(&spline),
            State::at_rest(0.0),
            1e-12,
            200,
        )
        .unwrap();
    let lap = &steady.lap;
    assert!(lap.stats.subintervals > 1, "{:?}", lap.stats);
    let (events, loads) = reference(&car, &spline, speed);
    assert_eq!(
        lap.stats.events, events,
        "η = {eta}, {spw} samples per wavelength: velocity zeros per lap"
    );
    let scale = loads.iter().fold(0.0_f64, |m, f| m.max(f.abs()));
    let err = lap
        .loads
        .iter()
        .zip(&loads)
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    // DOPRI5 at rtol 1e-12 over a lap of ~60 natural periods: ẏ to ~1e-12 relative; a load
    // is Δẏ over a cell of 26–52 s, so its error relative to the largest load is ~1e-10
    assert!(
        err <= 1e-9 * scale,
        "η = {eta}, {spw} samples per wavelength: load error {err:e} vs scale {scale:e}"
    );
}

/// The bilinear damper (ζ = 0.5): events are the zeros of w.
#[test]
fn bilinear_low_speed_matches_dopri5() {
    for (eta, spw) in [(0.03, 8), (0.03, 16), (0.01, 16)] {
        compare(car(0.5, 0.0), eta, spw);
    }
}

/// With Coulomb friction the zeros of w are stick entries and exits too.
#[test]
fn friction_low_speed_matches_dopri5() {
    compare(car(0.5, 1e-5), 0.03, 8);
}
