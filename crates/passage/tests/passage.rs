//! The passage's one definition of a lap's loads and statistics, checked by driving the same
//! vehicle over the same road on both paths (the exact propagation and the event-aware
//! integrator): they are independent methods, so agreement pins both to the same definition.

use washboard_integrator::{Method, Options};
use washboard_passage::{
    Driver, DriverChoice, Lap, LoadWindow, Passage, PassageConfig, Vehicle, WarmStart,
    WarmStartMismatch,
};
use washboard_road::PeriodicCubicSpline;
use washboard_vehicle::hybrid::SteadySettings;
use washboard_vehicle::{ContactLaw, QuarterCar, Suspension};

const WAVELENGTHS: usize = 4;
const PER_WAVELENGTH: usize = 64;

fn config(window: LoadWindow, rtol: f64) -> PassageConfig {
    let wavelength = std::f64::consts::TAU;
    PassageConfig {
        speed: 0.8,
        spacing: wavelength / PER_WAVELENGTH as f64,
        samples: WAVELENGTHS * PER_WAVELENGTH,
        window,
        gravity: 9.81,
        contact: ContactLaw::Bilateral,
        options: Options::default()
            .with_method(Method::Dop853)
            .with_tolerances(rtol, 1e-14),
        steady: SteadySettings {
            tol: 1e-11,
            max_periods: 500,
            give_up_early: false,
        },
    }
}

/// A bilinear damper (two slip modes, events every half period) on a two-harmonic road, so the
/// loads are not a pure sinusoid.
fn car() -> QuarterCar {
    QuarterCar {
        mass: 1.0,
        suspension: Suspension {
            bilinear: 0.5,
            ..Suspension::linear(1.0, 0.2)
        },
    }
}

fn road(c: &PassageConfig) -> PeriodicCubicSpline {
    let k = std::f64::consts::TAU / (c.spacing * PER_WAVELENGTH as f64);
    let u: Vec<f64> = (0..c.samples)
        .map(|i| {
            let x = i as f64 * c.spacing;
            (k * x).cos() + 0.2 * (2.0 * k * x + 0.3).sin()
        })
        .collect();
    PeriodicCubicSpline::new(&u, c.spacing).unwrap()
}

fn lap(choice: DriverChoice, window: LoadWindow) -> (Lap, Passage) {
    let c = config(window, 1e-12);
    let passage = Passage::new(&Vehicle::QuarterCar(car()), c, choice).unwrap();
    match (choice, passage.driver()) {
        (DriverChoice::Exact, Driver::Exact(_))
        | (DriverChoice::General, Driver::QuarterCar(_)) => {}
        (choice, d) => panic!("{choice:?} chose {d:?}"),
    }
    (passage.steady_lap(&road(&c), None).unwrap(), passage)
}

fn assert_same_lap(window: LoadWindow) {
    let (exact, _) = lap(DriverChoice::Exact, window);
    let (general, passage) = lap(DriverChoice::General, window);
    let scale = exact.loads.iter().fold(0.0f64, |m, f| m.max(f.abs()));
    let worst = exact
        .loads
        .iter()
        .zip(&general.loads)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    // DOP853 at rtol 1e-12 gives ẏ to ~1e-11 relative; a load is Δẏ/Δt over a window about a
    // tenth of the lap, which amplifies that by ~10-100: 1e-8 of the largest load is safe and
    // still 1e4 times smaller than any modelling difference (e.g. the cell-vs-patch change).
    assert!(
        worst <= 1e-8 * scale,
        "{window:?}: loads differ by {worst:e} (scale {scale:e})"
    );
    let (e, g) = (exact.stats, general.stats);
    let dlc = (e.dynamic_load_coefficient - g.dynamic_load_coefficient).abs();
    assert!(
        dlc <= 1e-8 * e.dynamic_load_coefficient,
        "{window:?}: dynamic load coefficient {} vs {}",
        e.dynamic_load_coefficient,
        g.dynamic_load_coefficient
    );
    let static_load = passage.static_loads()[0];
    assert!(
        (e.min_contact_force - g.min_contact_force).abs() <= 1e-8 * static_load,
        "{window:?}: minimum contact force {} vs {}",
        e.min_contact_force,
        g.min_contact_force
    );
    // The bilinear damper switches where w changes sign: the same switches on both paths.
    assert_eq!(e.events, g.events, "{window:?}: events per lap");
    assert!(
        e.events >= 2 * WAVELENGTHS,
        "{window:?}: {} events",
        e.events
    );
    // The statistic is the spread of the loads themselves (one definition on both paths).
    let n = exact.loads.len() as f64;
    let mean = exact.loads.iter().sum::<f64>() / n;
    let std = (exact.loads.iter().map(|f| (f - mean).powi(2)).sum::<f64>() / n).sqrt();
    assert!((std / static_load - e.dynamic_load_coefficient).abs() <= 1e-14);
}

#[test]
fn exact_and_general_paths_give_the_same_loads_and_statistics_with_a_patch() {
    assert_same_lap(LoadWindow::Patch { length: 0.5 });
}

#[test]
fn exact_and_general_paths_give_the_same_loads_and_statistics_at_point_contact() {
    assert_same_lap(LoadWindow::Cell);
}

/// The loads conserve momentum: over a periodic lap the mean wheel force is zero (the body
/// returns to the same velocity), and the cells of point contact tile the lap, so their loads
/// telescope to `−m (ẏ(T) − ẏ(0)) / T`: zero to round-off and the steady residual.
#[test]
fn the_loads_of_a_periodic_lap_have_zero_mean() {
    for choice in [DriverChoice::Exact, DriverChoice::General] {
        let (lap, passage) = lap(choice, LoadWindow::Cell);
        let mean = lap.loads.iter().sum::<f64>() / lap.loads.len() as f64;
        assert!(
            mean.abs() <= 1e-9 * passage.static_loads()[0],
            "{choice:?}: mean load {mean:e}"
        );
    }
}

#[test]
fn a_warm_start_of_the_other_path_is_refused_with_its_reason() {
    let c = config(LoadWindow::Cell, 1e-9);
    let exact = Passage::new(&Vehicle::QuarterCar(car()), c, DriverChoice::Auto).unwrap();
    let general = WarmStart::general(
        vec![0.0, 0.0],
        vec![washboard_passage::ContactMode::Stick],
        Vec::new(),
    );
    let e = exact.steady_lap(&road(&c), Some(&general)).unwrap_err();
    assert!(e.to_string().contains("general integrator"), "{e}");
    let g = Passage::new(&Vehicle::QuarterCar(car()), c, DriverChoice::General).unwrap();
    let wrong = WarmStart::general(
        vec![0.0; 4],
        vec![washboard_passage::ContactMode::Stick; 2],
        Vec::new(),
    );
    let shape = g.accepts(&wrong).unwrap_err();
    // The quarter car's general path holds 2 state values (y, ẏ) and 1 wheel.
    let (state, modes, len, wheels) = (4, 2, 2, 1);
    assert_eq!(
        shape,
        WarmStartMismatch::Shape {
            state,
            modes,
            len,
            wheels
        }
    );
    assert_eq!(
        shape.to_string(),
        "holds 4 state values and 2 modes, this vehicle has 2 and 1"
    );
    let nan = WarmStart::general(
        vec![f64::NAN, 0.0],
        vec![washboard_passage::ContactMode::Stick],
        Vec::new(),
    );
    assert_eq!(g.accepts(&nan), Err(WarmStartMismatch::NotFinite));
}

/// A half car with `J = m s_f s_r` decouples (the coupling term `1/m − s_f s_r/J` vanishes):
/// each axle moves as a quarter car of mass `m s_r/L` (front) and `m s_f/L` (rear). A road
/// sample's load is indexed by where the wheel is, not when, so on the periodic lap the half
/// car loads the ring with the sum of the two quarter cars' loads: the half-car force split
/// (from Δż and Δθ̇) against two independent single-mass laps.
#[test]
fn a_decoupled_half_car_loads_the_road_like_its_two_quarter_cars() {
    let (m, sf, sr) = (2.0, 0.6, 0.9);
    let l = sf + sr;
    let suspension = Suspension {
        bilinear: 0.4,
        ..Suspension::linear(1.5, 0.3)
    };
    let half = washboard_vehicle::HalfCar {
        mass: m,
        inertia: m * sf * sr,
        front: washboard_vehicle::Axle {
            distance: sf,
            suspension,
        },
        rear: washboard_vehicle::Axle {
            distance: sr,
            suspension,
        },
    };
    let quarter = |mass: f64| Vehicle::QuarterCar(QuarterCar { mass, suspension });
    for window in [LoadWindow::Cell, LoadWindow::Patch { length: 0.3 }] {
        let c = config(window, 1e-12);
        let rd = road(&c);
        let lap = |v: &Vehicle| {
            Passage::new(v, c, DriverChoice::General)
                .unwrap()
                .steady_lap(&rd, None)
                .unwrap()
        };
        let h = lap(&Vehicle::HalfCar(half));
        let (front, rear) = (lap(&quarter(m * sr / l)), lap(&quarter(m * sf / l)));
        let scale = h.loads.iter().fold(0.0f64, |a, f| a.max(f.abs()));
        for (i, ((a, b), c)) in h
            .loads
            .iter()
            .zip(&front.loads)
            .zip(&rear.loads)
            .enumerate()
        {
            // Three DOP853 laps at rtol 1e-12: the loads agree to ~1e-10 of their scale; 1e-8
            // leaves room for the window division (see the exact-vs-general test).
            assert!(
                (a - (b + c)).abs() <= 1e-8 * scale,
                "{window:?} sample {i}: {a} vs {} + {}",
                b,
                c
            );
        }
        // The events of the half car are those of its two axles.
        assert_eq!(
            h.stats.events,
            front.stats.events + rear.stats.events,
            "{window:?}"
        );
    }
}

/// `c` with at most `laps` laps to find the periodic lap.
pub(crate) fn with_max_periods(c: PassageConfig, laps: usize) -> PassageConfig {
    PassageConfig {
        steady: SteadySettings {
            tol: c.steady.tol,
            max_periods: laps,
            give_up_early: false,
        },
        ..c
    }
}

/// A recorded drift that no longer predicts (a bogus one here) sends the extrapolated start off
/// the periodic lap, beyond a short lap limit; the exact driver then starts from the periodic
/// state itself and returns its lap, bit for bit the lap of the plain warm start.
#[test]
fn an_extrapolated_start_that_fails_falls_back_to_the_periodic_state() {
    let c = config(LoadWindow::Cell, 1e-12);
    let vehicle = Vehicle::QuarterCar(car());
    let r = road(&c);
    let periodic = Passage::new(&vehicle, c, DriverChoice::Exact)
        .unwrap()
        .steady_lap(&r, None)
        .unwrap();
    let WarmStart::Exact { y, ydot, mode, .. } = periodic.warm else {
        panic!("the exact path's warm start")
    };
    let passage = Passage::new(&vehicle, with_max_periods(c, 2), DriverChoice::Exact).unwrap();
    let Driver::Exact(_) = passage.driver() else {
        panic!("the exact driver")
    };
    let bogus = WarmStart::Exact {
        y,
        ydot,
        mode,
        speed: Some(c.speed),
        drift: Some([0.7, -0.4]),
    };
    // The extrapolated start alone finds no periodic lap within two laps ...
    let alone = washboard_vehicle::exact::ExactQuarterCar::new(&car(), c.speed, c.spacing)
        .unwrap()
        .steady_lap(
            washboard_vehicle::exact::RoadView::from_spline(&r),
            washboard_vehicle::exact::State {
                y: y + 0.7,
                ydot: ydot - 0.4,
                mode,
            },
            c.steady.tol,
            2,
        );
    assert!(alone.is_err(), "the bogus start must fail alone");
    // ... the passage falls back to the periodic state.
    let fallback = passage.steady_lap(&r, Some(&bogus)).unwrap();
    let plain = passage
        .steady_lap(&r, Some(&WarmStart::exact(y, ydot, mode)))
        .unwrap();
    let bits = |l: &Lap| l.loads.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&fallback), bits(&plain));
}
