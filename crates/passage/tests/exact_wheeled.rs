//! The exact two-mass quarter-car driver through the passage seam: the patch-window loads of a
//! linear car against the closed-form tyre-force response times the patch filter, the momentum
//! balance of the loads, the contact statistics and the warm start.

use crate::passage::with_max_periods;
use std::f64::consts::TAU;
use washboard_integrator::Options;
use washboard_passage::{
    Driver, DriverChoice, LoadWindow, Passage, PassageConfig, Vehicle, WarmStart,
};
use washboard_road::PeriodicCubicSpline;
use washboard_vehicle::hybrid::SteadySettings;
use washboard_vehicle::{ContactLaw, QuarterCar, Suspension, Tyre, Wheel, WheeledQuarterCar};

const PER_WAVELENGTH: usize = 128;

fn config(window: LoadWindow, gravity: f64) -> PassageConfig {
    PassageConfig {
        speed: 1.4,
        spacing: TAU / PER_WAVELENGTH as f64,
        samples: 2 * PER_WAVELENGTH,
        window,
        gravity,
        contact: ContactLaw::Unilateral,
        options: Options::default(),
        steady: SteadySettings {
            tol: 1e-12,
            max_periods: 200,
            give_up_early: false,
        },
    }
}

fn car(zeta: f64, friction: f64) -> WheeledQuarterCar {
    WheeledQuarterCar {
        body: QuarterCar {
            mass: 1.0,
            suspension: Suspension {
                bilinear: zeta,
                friction,
                ..Suspension::linear(1.0, 0.3)
            },
        },
        wheel: Wheel {
            mass: 0.15,
            tyre: Tyre {
                stiffness: 12.0,
                damping: 0.1,
            },
        },
    }
}

fn road(c: &PassageConfig, amp: f64) -> PeriodicCubicSpline {
    let u: Vec<f64> = (0..c.samples)
        .map(|i| amp * (i as f64 * c.spacing).cos())
        .collect();
    PeriodicCubicSpline::new(&u, c.spacing).unwrap()
}

/// `F̂_t/Û` of the linear two-mass car at ω (re, im): `K_s = c + iωd`, `K_t = c_t + iωd_t`,
/// `Y_s = K_s Y_u/(K_s − m_s ω²)`, `(K_s + K_t − m_u ω²) Y_u − K_s Y_s = K_t U`, `F_t = K_t(Y_u − U)`.
fn frf(car: &WheeledQuarterCar, w: f64) -> (f64, f64) {
    let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let div = |a: (f64, f64), b: (f64, f64)| {
        let d = b.0 * b.0 + b.1 * b.1;
        ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
    };
    let s = &car.body.suspension;
    let ks = (s.stiffness, w * s.damping);
    let kt = (car.wheel.tyre.stiffness, w * car.wheel.tyre.damping);
    let ratio = div(ks, (ks.0 - car.body.mass * w * w, ks.1));
    let ksr = mul(ks, ratio);
    let yu = div(
        kt,
        (
            ks.0 + kt.0 - car.wheel.mass * w * w - ksr.0,
            ks.1 + kt.1 - ksr.1,
        ),
    );
    mul(kt, (yu.0 - 1.0, yu.1))
}

/// A patch of length a averages a harmonic load by `sinc(k a/2)` exactly; the remaining error is
/// the spline's `(kΔx)⁴/384 ≈ 1.5e-8` of the amplitude at 128 samples per wavelength, so 5e-8
/// of |F̂_t û|.
#[test]
fn patch_loads_of_a_linear_wheeled_car_are_its_frf_times_the_patch_filter() {
    let a = 0.5;
    let c = config(LoadWindow::Patch { length: a }, 9.81);
    let amp = 0.01;
    let vehicle = Vehicle::WheeledQuarterCar(car(0.0, 0.0));
    let passage = Passage::new(&vehicle, c, DriverChoice::Auto).unwrap();
    assert!(matches!(passage.driver(), Driver::ExactWheeled(_)));
    let lap = passage.steady_lap(&road(&c, amp), None).unwrap();
    let f = frf(&car(0.0, 0.0), c.speed);
    let gain = (f.0 * f.0 + f.1 * f.1).sqrt() * amp;
    let filter = (0.5 * a).sin() / (0.5 * a);
    let worst = lap
        .loads
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let x = i as f64 * c.spacing;
            (l - amp * filter * (f.0 * x.cos() - f.1 * x.sin())).abs() / gain
        })
        .fold(0.0, f64::max);
    assert!(worst < 5e-8, "{worst:e}");
    assert_eq!(lap.contact[0].flights, 0);
    assert_eq!(lap.contact[0].contact_fraction, 1.0);
}

/// With flights and sticking (and a damped tyre, whose landing is `N` turning positive): the
/// loads' mean is zero (the mean total contact force is the weight, to the periodicity residual)
/// on both windows (a patch of a whole number of cells covers every instant equally often); the contact statistics are those of
/// the exact lap; the warm start restarts the periodic lap at once.
#[test]
fn flights_momentum_and_warm_start_through_the_driver() {
    let g = 0.2;
    let vehicle = Vehicle::WheeledQuarterCar(car(0.0, 0.1));
    let s_load = 1.15 * g;
    for window in [
        LoadWindow::Cell,
        LoadWindow::Patch {
            length: 10.0 * TAU / PER_WAVELENGTH as f64,
        },
    ] {
        let c = config(window, g);
        let r = road(&c, 0.1);
        let passage = Passage::new(&vehicle, c, DriverChoice::Exact).unwrap();
        let lap = passage.steady_lap(&r, None).unwrap();
        let mean = lap.loads.iter().sum::<f64>() / lap.loads.len() as f64;
        assert!(mean.abs() < 1e-11 * s_load, "{window:?}: mean {mean:e}");
        let contact = lap.contact[0];
        assert!(contact.flights > 0 && contact.contact_fraction < 1.0);
        assert!(contact.longest_flight > 0.0);
        assert!(
            lap.stats.min_contact_force <= 1e-12 * s_load,
            "a flight: N reaches 0"
        );
        assert!(matches!(&lap.warm, WarmStart::General { flight, .. } if flight.len() == 1));
        let again = passage.steady_lap(&r, Some(&lap.warm)).unwrap();
        assert!(
            again.stats.laps <= 2,
            "{} laps from the warm start",
            again.stats.laps
        );
        let worst = again
            .loads
            .iter()
            .zip(&lap.loads)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-9 * s_load, "{worst:e}");
    }
    let c = config(LoadWindow::Cell, g);
    let general = Passage::new(&vehicle, c, DriverChoice::General);
    assert!(general.is_err() || !matches!(general.unwrap().driver(), Driver::ExactWheeled(_)));
}
/// The exact path and the general path (event-aware DOP853 at rtol 1e-12) drive the same
/// 100-vehicle cascade of the two-mass car with sticking and flights in every lap (the road
/// deformed by `Δu = p F_t` after each vehicle, each starting from the previous vehicle's
/// periodic state): two independent methods, so their agreement pins both. The final roads agree
/// to 1e-8 of the road's amplitude (each lap's loads to the integrator's 1e-12 and the steady
/// tolerance 1e-11; the cascade grows differences by at most its amplification per vehicle).
#[test]
fn exact_and_general_paths_agree_over_a_100_vehicle_cascade_with_flights_and_sticking() {
    use washboard_integrator::Method;
    // more damping than `car` so the general path's plain lap iteration (no Newton) contracts
    // fast enough
    let mut damped = car(0.0, 0.1);
    damped.body.suspension.damping = 0.8;
    damped.wheel.tyre.damping = 0.3;
    let vehicle = Vehicle::WheeledQuarterCar(damped);
    let mut c = config(LoadWindow::Cell, 0.2);
    c.spacing = TAU / 64.0;
    c.samples = 128;
    c.steady.tol = 1e-11;
    c.steady.max_periods = 1000;
    c.options = Options::default()
        .with_method(Method::Dop853)
        .with_tolerances(1e-12, 1e-14);
    let exact = Passage::new(&vehicle, c, DriverChoice::Exact).unwrap();
    let general = Passage::new(&vehicle, c, DriverChoice::General).unwrap();
    assert!(matches!(exact.driver(), Driver::ExactWheeled(_)));
    assert!(!matches!(general.driver(), Driver::ExactWheeled(_)));
    let p = 2e-3;
    let start: Vec<f64> = (0..c.samples)
        .map(|i| 0.1 * (i as f64 * c.spacing).cos())
        .collect();
    let cascade = |passage: &Passage| {
        let mut u = start.clone();
        let mut warm: Option<WarmStart> = None;
        let (mut flights, mut sticks_or_events) = (0, 0);
        for _ in 0..100 {
            let road = PeriodicCubicSpline::new(&u, c.spacing).unwrap();
            let lap = passage.steady_lap(&road, warm.as_ref()).unwrap();
            flights += lap.contact[0].flights;
            sticks_or_events += lap.stats.events;
            for (ui, f) in u.iter_mut().zip(&lap.loads) {
                *ui += p * f;
            }
            warm = Some(lap.warm);
        }
        (u, flights, sticks_or_events)
    };
    let (ue, fe, ee) = cascade(&exact);
    let (ug, fg, _) = cascade(&general);
    assert_eq!(fe, fg, "flights");
    assert!(fe >= 100, "a flight per vehicle at least: {fe}");
    assert!(
        ee > 2 * fe,
        "sticking and slip events besides the flights: {ee}"
    );
    let amp = ue.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let worst = ue
        .iter()
        .zip(&ug)
        .map(|(a, b)| (a - b).abs() / amp)
        .fold(0.0, f64::max);
    println!(
        "cascade: {fe} flights, {ee} events, road amplitude {amp:.4}, worst difference {worst:.2e}"
    );
    assert!(worst < 1e-8, "{worst:e}");
}

/// The extrapolated warm start of the two-mass exact path changes only where Newton starts: over
/// a 60-vehicle cascade with flights the roads with and without the recorded drift agree to the
/// steady tolerance's scale (each lap's start is periodic to 1e-12 relative, so loads differ by
/// about that times their spread; 1e-9 of the road amplitude leaves the growth over 60 vehicles
/// room), and the extrapolated starts need fewer laps.
#[test]
fn the_drift_of_the_warm_start_saves_laps_and_changes_the_cascade_below_its_tolerance() {
    let c = config(LoadWindow::Cell, 0.2);
    let vehicle = Vehicle::WheeledQuarterCar(car(0.0, 0.1));
    let passage = Passage::new(&vehicle, c, DriverChoice::Exact).unwrap();
    assert!(matches!(passage.driver(), Driver::ExactWheeled(_)));
    let cascade = |keep_drift: bool| {
        let mut u: Vec<f64> = (0..c.samples)
            .map(|i| 0.1 * (i as f64 * c.spacing).cos())
            .collect();
        let (mut warm, mut laps, mut flights) = (None::<WarmStart>, 0, 0);
        for _ in 0..60 {
            let spline = PeriodicCubicSpline::new(&u, c.spacing).unwrap();
            let lap = passage.steady_lap(&spline, warm.as_ref()).unwrap();
            laps += lap.stats.laps;
            flights += lap.contact[0].flights;
            for (ui, f) in u.iter_mut().zip(&lap.loads) {
                *ui += 2e-3 * f;
            }
            warm = Some(match lap.warm {
                WarmStart::General {
                    state,
                    modes,
                    flight,
                    ..
                } if !keep_drift => WarmStart::general(state, modes, flight),
                w => w,
            });
        }
        (u, laps, flights)
    };
    let (with, laps_with, flights) = cascade(true);
    let (without, laps_without, _) = cascade(false);
    assert!(flights > 60, "the cascade flies: {flights} flights");
    let amplitude = without.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let worst = with
        .iter()
        .zip(&without)
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(worst < 1e-9 * amplitude, "{worst:e} of {amplitude}");
    assert!(
        laps_with < laps_without,
        "{laps_with} laps extrapolated, {laps_without} without"
    );
}

/// The two-mass exact driver's fallback: a bogus recorded drift fails within a short lap limit
/// on its own, and the passage returns the lap of the periodic state itself, bit for bit.
#[test]
fn an_extrapolated_two_mass_start_that_fails_falls_back_to_the_periodic_state() {
    let c = config(LoadWindow::Cell, 0.2);
    let vehicle = Vehicle::WheeledQuarterCar(car(0.0, 0.1));
    let r = road(&c, 0.1);
    let periodic = Passage::new(&vehicle, c, DriverChoice::Exact)
        .unwrap()
        .steady_lap(&r, None)
        .unwrap();
    let WarmStart::General {
        state,
        modes,
        flight,
        ..
    } = periodic.warm
    else {
        panic!("the two-mass exact path's warm start")
    };
    let passage = Passage::new(&vehicle, with_max_periods(c, 2), DriverChoice::Exact).unwrap();
    let Driver::ExactWheeled(driver) = passage.driver() else {
        panic!("the two-mass exact driver")
    };
    let drift = vec![0.05, -0.2, 0.03, 0.3];
    let shifted: Vec<f64> = state.iter().zip(&drift).map(|(x, d)| x + d).collect();
    let alone = driver.propagator().steady_lap(
        washboard_vehicle::exact::RoadView::from_spline(&r),
        washboard_vehicle::exact2::WheeledState {
            ys: shifted[0],
            vs: shifted[1],
            yu: shifted[2],
            vu: shifted[3],
            mode: modes[0],
            flight: flight.first().copied().unwrap_or(false),
        },
        c.steady.tol,
        2,
    );
    assert!(alone.is_err(), "the bogus start must fail alone");
    let bogus = WarmStart::General {
        state: state.clone(),
        modes: modes.clone(),
        flight: flight.clone(),
        speed: Some(c.speed),
        drift: Some(drift),
        drift_change: None,
    };
    let fallback = passage.steady_lap(&r, Some(&bogus)).unwrap();
    let plain = passage
        .steady_lap(&r, Some(&WarmStart::general(state, modes, flight)))
        .unwrap();
    let bits = |l: &washboard_passage::Lap| l.loads.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&fallback), bits(&plain));
}
