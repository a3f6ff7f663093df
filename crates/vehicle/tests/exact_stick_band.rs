//! The exact path's steady lap of a car whose friction can hold it all lap (a nearly flat road
//! that settled under it): a band of stuck fixed points `|c x| ≤ R`, against the closed form
//! of the free slip that ends in it.
//!
//! On a flat road a car released stuck at the deflection `x₀` beyond the band (`c x₀ > R`: the
//! road settled by `x₀` under a stuck car) slips with `w < 0` as the linear oscillator about
//! `x_eq = R/c` (friction `−R`), from rest:
//! `x − x_eq = (x₀ − x_eq) e^{−αt}(cos ω_d t + (α/ω_d) sin ω_d t)`, whose velocity first vanishes
//! at `t = π/ω_d`, where `x − x_eq = −(x₀ − x_eq) e^{−απ/ω_d}` (Den Hartog's half cycle). There
//! the needed friction `|c x|` is below `R`, so it sticks for good: the periodic lap is stuck
//! throughout at that deflection. (Issue: the exact path found no periodic lap here — its Newton
//! estimate from the first lap landed on the band's edge, where the car crept lap after lap,
//! and its fallback drove that lap again for ever.)

use washboard_road::PeriodicCubicSpline;
use washboard_vehicle::exact::{ExactQuarterCar, Mode, RoadView, State};
use washboard_vehicle::{QuarterCar, Suspension};

/// `A cos x` sampled 64 times per 2π m over 4 wavelengths, lowered uniformly by `offset` [m].
fn settled_ripple(amplitude: f64, offset: f64) -> PeriodicCubicSpline {
    let dx = std::f64::consts::TAU / 64.0;
    let samples: Vec<f64> = (0..256)
        .map(|i| amplitude * (i as f64 * dx).cos() - offset)
        .collect();
    PeriodicCubicSpline::new(&samples, dx).unwrap()
}

#[test]
fn a_car_released_beyond_its_stick_band_on_a_flat_road_sticks_where_its_first_half_cycle_ends() {
    // m = c = 1, d = 0.2 (α = 0.1, ω_d = √0.99), R = 1 mm of spring force; released 22 % beyond
    // the band, with a road ripple of 1e-9 m at v = 0.8 m/s (a lap of 31 s, ten half cycles).
    let (m, c, d, r) = (1.0, 1.0, 0.2, 1e-3);
    let car = QuarterCar {
        mass: m,
        suspension: Suspension {
            friction: r,
            ..Suspension::linear(c, d)
        },
    };
    let x0 = 1.22 * r / c;
    let road = settled_ripple(1e-9, x0);
    let exact = ExactQuarterCar::new(&car, 0.8, road.spacing()).unwrap();
    let start = State {
        y: 0.0,
        ydot: 0.0,
        mode: Mode::Stick,
    };
    let steady = exact
        .steady_lap(RoadView::from_spline(&road), start, 1e-10, 500)
        .unwrap();
    let alpha = 0.5 * d / m;
    let omega_d = (c / m - alpha * alpha).sqrt();
    let x_eq = r / c;
    let x_stuck = x_eq - (x0 - x_eq) * (-alpha * std::f64::consts::PI / omega_d).exp();
    assert!((c * x_stuck).abs() < r, "sticks: {x_stuck}");
    let lap = &steady.lap;
    let x = lap.start_state.y - road.coefficients()[0][0];
    // The ripple (1e-9 m, gain |1/(1 − η²)| ≈ 2.8 at η = 0.8) moves the deflection by ~3e-9 m,
    // 4e-6 of x_stuck: 1e-5 relative leaves room.
    assert!(
        (x - x_stuck).abs() <= 1e-5 * x_stuck.abs(),
        "stuck at {x}, closed form {x_stuck}"
    );
    assert_eq!(lap.start_state.mode, Mode::Stick);
    assert_eq!(lap.stats.events, 0, "the periodic lap sticks throughout");
    assert!(steady.residual <= 1e-10, "{}", steady.residual);
    // Two laps: the one that slips into the band, and the stuck one that repeats.
    assert_eq!(steady.laps, 2);
}

#[test]
fn an_overdamped_car_released_beyond_its_stick_band_creeps_to_the_band_edge() {
    // ζ = d/(2√(cm)) = 1.5: the free slip about x_eq = R/c from rest never reverses (an
    // overdamped oscillator released at rest crosses no zero of its velocity), so the car
    // creeps towards the band's edge x_eq without sticking, ever closer lap by lap: the
    // periodic state is the edge, to the ripple's effect (~3e-9 m, 3e-6 of x_eq; 1e-5 leaves
    // room). It used to end in "no periodic state": a plain lap whose residual grew after a
    // Newton lap sent the iteration back to that lap's own start, driving it again for ever.
    let (m, c, d, r) = (1.0, 1.0, 3.0, 1e-3);
    let car = QuarterCar {
        mass: m,
        suspension: Suspension {
            friction: r,
            ..Suspension::linear(c, d)
        },
    };
    let x_eq = r / c;
    for ratio in [1.1, 1.22, 1.5, 2.0] {
        let x0 = ratio * x_eq;
        let road = settled_ripple(1e-9, x0);
        let exact = ExactQuarterCar::new(&car, 0.8, road.spacing()).unwrap();
        let start = State {
            y: 0.0,
            ydot: 0.0,
            mode: Mode::Stick,
        };
        let steady = exact
            .steady_lap(RoadView::from_spline(&road), start, 1e-10, 500)
            .unwrap();
        let x = steady.lap.start_state.y - road.coefficients()[0][0];
        assert!(
            (x - x_eq).abs() <= 1e-5 * x_eq,
            "ratio {ratio}: at {x}, the edge {x_eq}"
        );
        assert!(steady.residual <= 1e-10, "{}", steady.residual);
        assert!(steady.laps <= 40, "ratio {ratio}: {} laps", steady.laps);
    }
}
