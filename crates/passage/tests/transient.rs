//! The transient passage, checked against what is derived independently of it: the entry state
//! at rest on a flat raised ring (no load at all), momentum over the recorded lap (the split
//! window of sample 0), the damped linear car's lap contraction `e^{λ T}` from its eigenvalues
//! (the transient loads approach the periodic ones at that rate), bit-for-bit independence of
//! the warm start and the reused buffers, and the automatic fallback.

use washboard_integrator::{Method, Options};
use washboard_passage::{
    DEFAULT_APPROACH_LAPS, DriverChoice, Lap, LoadWindow, Passage, PassageConfig, PassageKind,
    PassageMode, PassageWork, Vehicle,
};
use washboard_road::PeriodicCubicSpline;
use washboard_vehicle::hybrid::SteadySettings;
use washboard_vehicle::{
    Axle, ContactLaw, HalfCar, QuarterCar, Suspension, Tyre, Wheel, WheeledHalfCar,
    WheeledQuarterCar,
};

const WAVELENGTHS: usize = 4;
const PER_WAVELENGTH: usize = 64;
const WAVELENGTH: f64 = std::f64::consts::TAU;

fn config(speed: f64, window: LoadWindow, contact: ContactLaw, gravity: f64) -> PassageConfig {
    PassageConfig {
        speed,
        spacing: WAVELENGTH / PER_WAVELENGTH as f64,
        samples: WAVELENGTHS * PER_WAVELENGTH,
        window,
        gravity,
        contact,
        options: Options::default()
            .with_method(Method::Dop853)
            .with_tolerances(1e-12, 1e-14),
        steady: SteadySettings {
            tol: 1e-12,
            max_periods: 500,
            give_up_early: false,
        },
    }
}

/// Two harmonics plus an offset (a ring worn below zero: the entry must start at u(0)).
fn road(c: &PassageConfig, amplitude: f64) -> PeriodicCubicSpline {
    let k = std::f64::consts::TAU / WAVELENGTH;
    let u: Vec<f64> = (0..c.samples)
        .map(|i| {
            let x = i as f64 * c.spacing;
            amplitude * ((k * x).cos() + 0.2 * (2.0 * k * x + 0.3).sin()) - 0.05
        })
        .collect();
    PeriodicCubicSpline::new(&u, c.spacing).unwrap()
}

fn lumped(stiffness: f64, damping: f64) -> QuarterCar {
    QuarterCar {
        mass: 1.0,
        suspension: Suspension::linear(stiffness, damping),
    }
}

fn two_mass() -> WheeledQuarterCar {
    WheeledQuarterCar {
        body: lumped(1.0, 0.5),
        wheel: Wheel {
            mass: 0.1,
            tyre: Tyre {
                stiffness: 20.0,
                damping: 0.1,
            },
        },
    }
}

fn half_car() -> HalfCar {
    let axle = |distance, c| Axle {
        distance,
        suspension: Suspension::linear(c, 0.4),
    };
    HalfCar {
        mass: 1.0,
        inertia: 0.8,
        front: axle(0.9, 1.0),
        rear: axle(1.3, 1.2),
    }
}

fn wheeled_half() -> WheeledHalfCar {
    let wheel = Wheel {
        mass: 0.1,
        tyre: Tyre {
            stiffness: 20.0,
            damping: 0.1,
        },
    };
    WheeledHalfCar {
        body: half_car(),
        front_wheel: wheel,
        rear_wheel: wheel,
    }
}

/// Every vehicle and driver with a transient passage: (what, vehicle, contact, choice).
fn every_driver() -> Vec<(&'static str, Vehicle, ContactLaw, DriverChoice)> {
    use ContactLaw::{Bilateral, Unilateral};
    use DriverChoice::{Auto, General};
    vec![
        (
            "exact lumped",
            Vehicle::QuarterCar(lumped(1.0, 0.4)),
            Bilateral,
            Auto,
        ),
        (
            "general lumped",
            Vehicle::QuarterCar(lumped(1.0, 0.4)),
            Bilateral,
            General,
        ),
        (
            "lumped unilateral",
            Vehicle::QuarterCar(lumped(1.0, 0.4)),
            Unilateral,
            Auto,
        ),
        ("half car", Vehicle::HalfCar(half_car()), Bilateral, Auto),
        (
            "exact two-mass",
            Vehicle::WheeledQuarterCar(two_mass()),
            Unilateral,
            Auto,
        ),
        (
            "general two-mass",
            Vehicle::WheeledQuarterCar(two_mass()),
            Unilateral,
            General,
        ),
        (
            "wheeled half",
            Vehicle::WheeledHalfCar(wheeled_half()),
            Unilateral,
            Auto,
        ),
    ]
}

fn bits(loads: &[f64]) -> Vec<u64> {
    loads.iter().map(|f| f.to_bits()).collect()
}

#[test]
fn a_car_entering_a_flat_raised_ring_stays_at_rest() {
    // On a flat ring at height h the entry state (at rest, springs at static deflection, on
    // the road at u(0) = h) is the equilibrium: no load, no change over the lap, on every
    // driver and both windows. (A start at y = 0 instead of h would bounce by h.)
    for window in [LoadWindow::Cell, LoadWindow::Patch { length: 0.3 }] {
        for (what, vehicle, contact, choice) in every_driver() {
            let c = config(0.8, window, contact, 9.81);
            let flat = PeriodicCubicSpline::new(&vec![0.03; c.samples], c.spacing).unwrap();
            let passage = Passage::new(&vehicle, c, choice).unwrap();
            let lap = passage.transient_lap(&flat, 1).unwrap();
            let worst = lap.loads.iter().fold(0.0f64, |m, f| m.max(f.abs()));
            let weight = passage.static_loads().iter().sum::<f64>();
            assert!(worst <= 1e-12 * weight, "{what} {window:?}: load {worst:e}");
            assert!(
                lap.stats.residual <= 1e-12,
                "{what}: {:e}",
                lap.stats.residual
            );
            assert_eq!(lap.stats.laps, 2, "{what}");
            assert!(lap.contact.iter().all(|w| w.flights == 0), "{what}");
        }
    }
}

#[test]
fn the_recorded_lap_balances_momentum_with_its_split_first_window() {
    // Point-contact cells tile the lap, the first split over its end and start: the loads'
    // impulse is minus the lap's change of momentum, −m (ẏ(T) − ẏ(0)), with ẏ(0) = 0 at the
    // entry (approach_laps = 0) and ẏ(T) the end state handed on as the warm start.
    for choice in [DriverChoice::Exact, DriverChoice::General] {
        let c = config(0.8, LoadWindow::Cell, ContactLaw::Bilateral, 9.81);
        let car = lumped(1.0, 0.4);
        let passage = Passage::new(&Vehicle::QuarterCar(car), c, choice).unwrap();
        let lap = passage.transient_lap(&road(&c, 0.1), 0).unwrap();
        let end_velocity = match &lap.warm {
            washboard_passage::WarmStart::Exact { ydot, .. } => *ydot,
            washboard_passage::WarmStart::General { state, .. } => state[1],
        };
        let impulse: f64 = lap.loads.iter().map(|f| f * c.spacing / c.speed).sum();
        let expected = -car.mass * end_velocity;
        let scale = lap.loads.iter().fold(0.0f64, |m, f| m.max(f.abs())) * c.period();
        assert!(
            (impulse - expected).abs() <= 1e-9 * scale,
            "{choice:?}: impulse {impulse:e} vs {expected:e}"
        );
        assert!(
            expected.abs() > 1e-4 * scale,
            "{choice:?}: a lap that changes"
        );
    }
}

/// Slowest eigenvalue of `m ÿ = −c y − d ẏ` (overdamped: real).
fn slowest_eigenvalue(car: &QuarterCar) -> f64 {
    let (m, c, d) = (car.mass, car.suspension.stiffness, car.suspension.damping);
    let (a, b) = (d / m, c / m);
    assert!(a * a > 4.0 * b, "overdamped");
    0.5 * (-a + (a * a - 4.0 * b).sqrt())
}

fn largest_difference(a: &Lap, b: &Lap) -> f64 {
    a.loads
        .iter()
        .zip(&b.loads)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn the_transient_lap_approaches_the_periodic_one_at_the_lap_contraction() {
    // The damped linear car's lap map is affine, z ↦ Φ z + b with Φ = e^{A T}: after n
    // approach laps the start is Φ^n (z_entry − z*) off the periodic state, and the loads
    // (linear in the start) are off by M Φ^n (z_entry − z*). Overdamped (c = 1, d = 3: λ =
    // −0.382 and −2.618 1/s) at T = 2.39 s, Φ's eigenvalues e^{λ T} are 0.40 and 1.9e-3: the
    // difference shrinks by e^{λ₁ T} per lap, up to the fast mode's share, which falls by
    // 1.9e-3/0.40 = 4.7e-3 per lap (seen: 4e-5 of the ratio at n = 3, 2e-7 at n = 4).
    let car = lumped(1.0, 3.0);
    let contraction = |c: &PassageConfig| (slowest_eigenvalue(&car) * c.period()).exp();
    // Tolerances: the exact path is exact to round-off (loads ~30 N, differences ≥ 1e-2 N):
    // 1e-5 covers the subdominant term; the general path adds DOP853's ~1e-9 N per load.
    for (choice, window, tolerance) in [
        (DriverChoice::Exact, LoadWindow::Cell, 1e-5),
        (DriverChoice::Exact, LoadWindow::Patch { length: 0.4 }, 1e-5),
        (DriverChoice::General, LoadWindow::Cell, 1e-4),
    ] {
        let c = config(10.5, window, ContactLaw::Bilateral, 9.81);
        let expected = contraction(&c);
        assert!((0.35..0.45).contains(&expected), "{expected}");
        let passage = Passage::new(&Vehicle::QuarterCar(car), c, choice).unwrap();
        let ring = road(&c, 1.0);
        let periodic = passage.steady_lap(&ring, None).unwrap();
        let off: Vec<f64> = (4..=7)
            .map(|n| largest_difference(&passage.transient_lap(&ring, n).unwrap(), &periodic))
            .collect();
        for pair in off.windows(2) {
            let ratio = pair[1] / pair[0];
            assert!(
                (ratio / expected - 1.0).abs() <= tolerance,
                "{choice:?} {window:?}: ratio {ratio} vs e^(λT) = {expected} ({off:?})"
            );
        }
        // The residual the transient lap reports contracts at the same rate.
        let residuals: Vec<f64> = (5..=7)
            .map(|n| passage.transient_lap(&ring, n).unwrap().stats.residual)
            .collect();
        for pair in residuals.windows(2) {
            let ratio = pair[1] / pair[0];
            assert!(
                (ratio / expected - 1.0).abs() <= 1e-2,
                "{choice:?}: residual ratio {ratio} vs {expected}"
            );
        }
    }
}

#[test]
fn a_transient_passage_ignores_the_warm_start_and_the_reused_buffers() {
    for window in [LoadWindow::Cell, LoadWindow::Patch { length: 0.3 }] {
        for (what, vehicle, contact, choice) in every_driver() {
            // gravity 0.05 m/s² on a road of amplitude 0.3: the lumped unilateral car flies
            let c = config(0.8, window, contact, 0.05);
            let ring = road(&c, 0.3);
            let passage = Passage::new(&vehicle, c, choice).unwrap();
            let fresh = passage.transient_lap(&ring, DEFAULT_APPROACH_LAPS).unwrap();
            assert_eq!(fresh.stats.laps, DEFAULT_APPROACH_LAPS + 1, "{what}");
            if what == "lumped unilateral" {
                assert!(
                    fresh.contact[0].flights > 0,
                    "{what}: flies {:?}",
                    fresh.stats
                );
            }
            // Buffers that held another road's laps, and a warm start from that road.
            let other = road(&c, 0.05);
            let mut work = PassageWork::new();
            let mut lap = passage.steady_lap(&other, None).unwrap();
            let warm = lap.warm.clone();
            passage
                .steady_lap_into(&other, Some(&warm), &mut work, &mut lap)
                .unwrap();
            let mode = PassageMode::Transient {
                approach_laps: DEFAULT_APPROACH_LAPS,
            };
            for warm in [None, Some(&warm)] {
                let outcome = passage
                    .lap_into(mode, &ring, warm, &mut work, &mut lap)
                    .unwrap();
                assert_eq!(outcome.kind, PassageKind::Transient);
                assert_eq!(bits(&lap.loads), bits(&fresh.loads), "{what} {window:?}");
                assert_eq!(lap.stats, fresh.stats, "{what}");
                assert_eq!(lap.contact, fresh.contact, "{what}");
                assert_eq!(lap.warm, fresh.warm, "{what}");
            }
        }
    }
}

#[test]
fn auto_records_the_periodic_lap_where_found_and_the_transient_one_where_not() {
    let c = config(0.8, LoadWindow::Cell, ContactLaw::Bilateral, 9.81);
    let car = QuarterCar {
        mass: 1.0,
        suspension: Suspension {
            bilinear: 0.5,
            ..Suspension::linear(1.0, 0.2)
        },
    };
    let ring = road(&c, 0.5);
    let auto = PassageMode::Auto { approach_laps: 3 };
    let mut work = PassageWork::new();
    let mut lap = Lap::empty();
    // Found: the very lap of the periodic passage.
    let passage = Passage::new(&Vehicle::QuarterCar(car), c, DriverChoice::Exact).unwrap();
    let periodic = passage.steady_lap(&ring, None).unwrap();
    let outcome = passage
        .lap_into(auto, &ring, None, &mut work, &mut lap)
        .unwrap();
    assert_eq!(outcome.kind, PassageKind::Periodic);
    assert!(outcome.periodic_error.is_none() && outcome.warning().is_none());
    assert_eq!(lap, periodic);
    // Not found within one lap: the transient passage, with the reason kept.
    let short = PassageConfig {
        steady: SteadySettings {
            max_periods: 1,
            ..c.steady
        },
        ..c
    };
    let passage = Passage::new(&Vehicle::QuarterCar(car), short, DriverChoice::Exact).unwrap();
    let error = passage.steady_lap(&ring, None).unwrap_err();
    assert!(error.is_not_periodic(), "{error}");
    let outcome = passage
        .lap_into(auto, &ring, None, &mut work, &mut lap)
        .unwrap();
    assert_eq!(outcome.kind, PassageKind::Transient);
    assert_eq!(lap, passage.transient_lap(&ring, 3).unwrap());
    let warning = outcome.warning().unwrap();
    assert!(
        warning.contains("no periodic state after 1 laps"),
        "{warning}"
    );
    assert!(warning.contains("transient passage"), "{warning}");
    // The names a scenario uses.
    assert_eq!(PassageMode::from_name("auto", 3), Some(auto));
    assert_eq!(
        PassageMode::from_name("periodic", 3),
        Some(PassageMode::Periodic)
    );
    assert_eq!(PassageMode::from_name("steady", 3), None);
}
