//! The lumped quarter car's flying laps under unilateral contact on the exact flight mode (the
//! glued driver is the exact path) against the general path's flight model (event-aware DOP853
//! at rtol 1e-12), through the passage: the same loads to 1e-8 of the static load and the same
//! lift-offs, over one lap with flights for each load window, and over a chain of vehicles on
//! a road that each vehicle's loads deform (`Δu = p·loads`), each from its own warm start.

use std::f64::consts::TAU;
use washboard_integrator::{Method, Options};
use washboard_passage::{
    Driver, DriverChoice, Lap, LoadWindow, Passage, PassageConfig, Vehicle, WarmStart,
};
use washboard_road::PeriodicCubicSpline;
use washboard_vehicle::hybrid::SteadySettings;
use washboard_vehicle::{ContactLaw, QuarterCar, Suspension};

/// Two wavelengths of 2 m, 256 samples each, at 15 m/s.
fn config(window: LoadWindow) -> PassageConfig {
    PassageConfig {
        speed: 15.0,
        spacing: 2.0 / 256.0,
        samples: 512,
        window,
        gravity: 9.81,
        contact: ContactLaw::Unilateral,
        options: Options::default()
            .with_method(Method::Dop853)
            .with_tolerances(1e-12, 1e-15),
        steady: SteadySettings {
            tol: 1e-11,
            max_periods: 400,
            give_up_early: false,
        },
    }
}

/// `A cos(2π x / 2 m)` on the ring.
fn harmonic(c: &PassageConfig, amplitude: f64) -> Vec<f64> {
    (0..c.samples)
        .map(|i| amplitude * (TAU * i as f64 * c.spacing / 2.0).cos())
        .collect()
}

/// A 400 kg corner on 20 kN/m and 1.5 kN s/m with a bilinear damper, and `friction` [N].
fn car(friction: f64) -> QuarterCar {
    QuarterCar {
        mass: 400.0,
        suspension: Suspension {
            bilinear: 0.3,
            friction,
            ..Suspension::linear(2.0e4, 1.5e3)
        },
    }
}

/// The passage on the exact flight mode (`Auto`: the exact glued path) and on the general one.
fn passages(car: &QuarterCar, c: PassageConfig) -> (Passage, Passage) {
    let exact = Passage::new(&Vehicle::QuarterCar(*car), c, DriverChoice::Auto).unwrap();
    let general = Passage::new(&Vehicle::QuarterCar(*car), c, DriverChoice::General).unwrap();
    let flies = |p: &Passage| match p.driver() {
        Driver::LumpedUnilateral(d) => d.flies_exactly(),
        _ => panic!("not the unilateral driver"),
    };
    assert!(flies(&exact) && !flies(&general));
    (exact, general)
}

/// Largest load difference relative to the static load, after checking the flights agree.
fn compare(a: &Lap, b: &Lap, s: f64, what: &str) -> f64 {
    let (fa, fb) = (a.contact[0], b.contact[0]);
    assert!(fa.flights >= 1, "{what}: no flight {fa:?}");
    assert_eq!(fa.flights, fb.flights, "{what}: {fa:?} vs {fb:?}");
    // the contact fraction and the longest flight from the event times (1e-9 s apart on the
    // two paths, against a lap of 0.27 s)
    assert!(
        (fa.contact_fraction - fb.contact_fraction).abs() < 1e-7,
        "{what}"
    );
    assert!(
        (fa.longest_flight - fb.longest_flight).abs() < 1e-8,
        "{what}"
    );
    assert_eq!(a.warm.flies(0), b.warm.flies(0), "{what}");
    assert!(matches!(a.warm, WarmStart::General { .. }), "{what}");
    a.loads
        .iter()
        .zip(&b.loads)
        .map(|(x, y)| (x - y).abs() / s)
        .fold(0.0, f64::max)
}

#[test]
fn a_flying_lap_on_the_exact_flight_mode_matches_the_general_path() {
    for window in [LoadWindow::Cell, LoadWindow::Patch { length: 0.2 }] {
        for friction in [0.0, 150.0] {
            let c = config(window);
            let car = car(friction);
            let (exact, general) = passages(&car, c);
            let road = PeriodicCubicSpline::new(&harmonic(&c, 6e-2), c.spacing).unwrap();
            let a = exact.steady_lap(&road, None).unwrap();
            let b = general.steady_lap(&road, None).unwrap();
            let s = car.mass * c.gravity;
            let what = format!("{window:?} R {friction}");
            let d = compare(&a, &b, s, &what);
            // DOP853 at rtol 1e-12 and both steady searches at 1e-11: seen up to 1.5e-9 S with
            // point contact (the general path's event times within a cell), 5e-11 S with the
            // patch
            assert!(d < 1e-8, "{what}: loads {d:e} of S apart");
            // Newton on the exact lap map from rest, against plain lap iteration
            assert!(
                a.stats.laps <= 10 && a.stats.laps < b.stats.laps,
                "{what}: {} vs {} laps",
                a.stats.laps,
                b.stats.laps
            );
            // zero total force in flight, never a pull
            assert!(a.stats.min_contact_force.abs() <= 1e-9 * s, "{what}");
        }
    }
}

#[test]
fn a_chain_of_flying_vehicles_on_an_evolving_road_matches_the_general_path() {
    // 100 vehicles, each from its own path's warm start of the previous one; the ring is
    // deformed by the exact path's loads, p = 2.5e-8 m/N (up to ~0.1 mm per vehicle against a
    // 60 mm ripple), so both paths drive the same road.
    // - Without friction: with R = 150 N the general path's steady search stalls at a residual
    //   of ~1e-9 on the 10th vehicle (sticking at rtol 1e-12), where the exact mode converges.
    // - No flight is born along the chain (6 flights throughout): at p = 2.5e-7 a new flight
    //   appears by vehicle 10 through a grazing contact (a landing and a lift-off within one
    //   cell, 0.009 N of mean load), which the exact root search finds and the general path's
    //   step-end sign test misses (8 against 10 flights), and where the lap map's sensitivity is
    //   unbounded (both searches stall near 1e-9).
    let c = config(LoadWindow::Cell);
    let car = car(0.0);
    let (exact, general) = passages(&car, c);
    let s = car.mass * c.gravity;
    let p = 2.5e-8;
    let mut u = harmonic(&c, 6e-2);
    let u0 = u.clone();
    let (mut wa, mut wb): (Option<WarmStart>, Option<WarmStart>) = (None, None);
    let mut worst = 0.0_f64;
    for k in 0..100 {
        let road = PeriodicCubicSpline::new(&u, c.spacing).unwrap();
        let a = exact.steady_lap(&road, wa.as_ref()).unwrap();
        let b = general.steady_lap(&road, wb.as_ref()).unwrap();
        worst = worst.max(compare(&a, &b, s, &format!("vehicle {k}")));
        for (ui, f) in u.iter_mut().zip(&a.loads) {
            *ui += p * f;
        }
        wa = Some(a.warm);
        wb = Some(b.warm);
    }
    // seen 7.3e-9 S over the 100 vehicles (3.2e-9 over the first 40)
    assert!(worst < 1e-8, "loads {worst:e} of S apart");
    // not a trivial chain: the road moved (seen 9.8 mm) by far more than the loads' agreement
    let moved = u
        .iter()
        .zip(&u0)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(moved > 1e-3, "the ring moved {moved:e} m");
}

#[test]
fn a_vehicle_on_the_road_after_a_flying_one_drives_the_glued_lap_and_hands_on_an_exact_warm_start()
{
    // A vehicle after a flying one is driven with the flight mode at once (no glued lap
    // first). On a road where its wheel stays on, that lap is the glued motion (the same model
    // in contact): the glued exact path's loads to the tolerance, and it hands on an exact
    // warm start, so the vehicle after it tries the glued lap first again.
    let c = config(LoadWindow::Patch { length: 0.2 });
    let car = car(0.0);
    let (exact, _) = passages(&car, c);
    let bilateral = PassageConfig {
        contact: ContactLaw::Bilateral,
        ..c
    };
    let glued = Passage::new(&Vehicle::QuarterCar(car), bilateral, DriverChoice::Auto).unwrap();
    assert!(matches!(glued.driver(), Driver::Exact(_)));
    let s = car.mass * c.gravity;
    let rough = PeriodicCubicSpline::new(&harmonic(&c, 6e-2), c.spacing).unwrap();
    let flying = exact.steady_lap(&rough, None).unwrap();
    assert!(flying.contact[0].flights >= 1, "{:?}", flying.contact);
    assert!(matches!(flying.warm, WarmStart::General { .. }));
    // 1 mm: the wheel's load varies by a few per cent of S, far from lifting
    let calm = PeriodicCubicSpline::new(&harmonic(&c, 1e-3), c.spacing).unwrap();
    let after = exact.steady_lap(&calm, Some(&flying.warm)).unwrap();
    assert_eq!(after.contact[0].flights, 0, "{:?}", after.contact);
    assert_eq!(after.contact[0].contact_fraction, 1.0);
    assert!(
        matches!(after.warm, WarmStart::Exact { .. }),
        "{:?}",
        after.warm
    );
    let reference = glued.steady_lap(&calm, None).unwrap();
    let d = after
        .loads
        .iter()
        .zip(&reference.loads)
        .map(|(x, y)| (x - y).abs() / s)
        .fold(0.0, f64::max);
    // both periodic to 1e-11 of their scales: the loads agree far below 1e-8 S
    assert!(d < 1e-8, "loads {d:e} of S apart");
    let spread = reference.stats.dynamic_load_coefficient;
    assert!(spread > 1e-3, "not a trivial road: {spread:e}");
}
