//! The exact flight mode of the lumped quarter car against references derived independently:
//! the ballistic landing after a drop on a flat road (`t = √(2h/g)`), and the general path's
//! flight model ([`LumpedFlightModel`] on the event-aware DOP853 at rtol 1e-12) on a road
//! where the car leaves it every wavelength: the same lift-off and landing times, the same
//! cell-mean loads and end state.

use nalgebra::Vector2;
use std::f64::consts::TAU;
use washboard_integrator::{Method, Options, Start, integrate_sampled};
use washboard_road::PeriodicCubicSpline;
use washboard_vehicle::exact::flight::{ContactEventKind, ExactFlightQuarterCar, FlightState};
use washboard_vehicle::exact::{Mode, RoadView};
use washboard_vehicle::hybrid::{AxleMode, LumpedFlightModel};
use washboard_vehicle::{QuarterCar, Suspension};

const G: f64 = 9.81;

fn car(bilinear: f64, friction: f64) -> QuarterCar {
    QuarterCar {
        mass: 400.0,
        suspension: Suspension {
            bilinear,
            friction,
            ..Suspension::linear(2.0e4, 1.5e3)
        },
    }
}

#[test]
fn a_drop_onto_a_flat_road_lands_after_the_ballistic_time() {
    // Released at rest h above its landing height (the end at free length h above the road):
    // free fall x(t) = x_free + h − g t²/2 meets x_free at t = √(2h/g), with the element
    // pressing there (N_g = −d w + R > 0 for w < 0).
    let h = 0.05;
    let road = PeriodicCubicSpline::new(&[0.0; 64], 0.05).unwrap();
    for (zeta, r) in [(0.0, 0.0), (0.3, 100.0)] {
        let exact = ExactFlightQuarterCar::new(&car(zeta, r), 2.0, 0.05, G).unwrap();
        let start = FlightState {
            y: exact.free_length() + h,
            ydot: 0.0,
            mode: Mode::SlipNegative,
            flight: true,
        };
        let lap = exact
            .drive_lap(RoadView::from_spline(&road), start, &[])
            .unwrap();
        let land = lap.contact_events[0];
        assert_eq!(land.kind, ContactEventKind::Landing);
        let expected = (2.0 * h / G).sqrt();
        // the root bracket, 1e-13 of the lap time (1.6 s): 1e-12 s leaves room
        assert!(
            (land.t - expected).abs() < 1e-12,
            "{} vs {expected}",
            land.t
        );
        // every cell wholly in the flight carries exactly the weight in F: the road nothing
        let s = exact.static_load();
        let cells = (expected * 2.0 / 0.05).floor() as usize;
        for (i, l) in lap.loads.iter().enumerate().take(cells).skip(1) {
            assert!((l - s).abs() <= 1e-9 * s, "cell {i}: {l} vs {s}");
        }
    }
}

/// `A cos(2π x/λ)` on 2 wavelengths of 2 m, 256 samples each.
fn harmonic(amplitude: f64) -> PeriodicCubicSpline {
    let dx = 2.0 / 256.0;
    let u: Vec<f64> = (0..512)
        .map(|i| amplitude * (TAU * i as f64 * dx / 2.0).cos())
        .collect();
    PeriodicCubicSpline::new(&u, dx).unwrap()
}

#[test]
fn the_exact_flight_lap_matches_the_general_path() {
    let speed = 15.0;
    let road = harmonic(6e-2);
    let dx = road.spacing();
    let n = road.len();
    let period = n as f64 * dx / speed;
    let opts = Options::default()
        .with_method(Method::Dop853)
        .with_tolerances(1e-12, 1e-15);
    for (zeta, r) in [(0.0, 0.0), (0.3, 0.0), (0.2, 150.0)] {
        let car = car(zeta, r);
        let exact = ExactFlightQuarterCar::new(&car, speed, dx, G).unwrap();
        let s = exact.static_load();
        // Two laps on the exact path from rest on the road: the second starts where the first
        // ended, in whatever contact.
        let rest = FlightState {
            y: road.coefficients()[0][0],
            ydot: 0.0,
            mode: Mode::SlipPositive,
            flight: false,
        };
        let first = exact
            .drive_lap(RoadView::from_spline(&road), rest, &[])
            .unwrap();
        let start = first.end_state;
        let lap = exact
            .drive_lap(RoadView::from_spline(&road), start, &[])
            .unwrap();
        assert!(
            lap.contact_events.len() >= 2,
            "flights: {:?}",
            lap.contact_events
        );
        // The general path from the same state, sampled at the cell boundaries.
        let model = LumpedFlightModel::new(car, &road, speed, G).unwrap();
        let y0 = Vector2::new(start.y, start.ydot);
        let mode = model.settle_contact(
            0.0,
            &y0,
            AxleMode {
                suspension: start.mode,
                flight: start.flight,
            },
        );
        let gen_start = Start {
            t: 0.0,
            y: y0,
            mode: Some(mode),
            step: None,
        };
        let times: Vec<f64> = (0..n).map(|i| (i as f64 + 0.5) * dx / speed).collect();
        let (sol, sampled) =
            integrate_sampled(&model, gen_start, period, &opts, &[&times]).unwrap();
        let contact: Vec<(f64, bool)> = sol
            .events
            .iter()
            .filter(|e| e.from.flight != e.to.flight)
            .map(|e| (e.t, e.to.flight))
            .collect();
        assert_eq!(
            contact.len(),
            lap.contact_events.len(),
            "ζ {zeta} R {r}: {contact:?} vs {:?}",
            lap.contact_events
        );
        for ((t, flies), e) in contact.iter().zip(&lap.contact_events) {
            assert_eq!(*flies, e.kind == ContactEventKind::LiftOff);
            // the general path's event location on its dense output (~1e-12 of the state
            // over rates ~1e-1: 1e-10 s) and the exact root (1e-13 s): 1e-9 s
            assert!((t - e.t).abs() < 1e-9, "ζ {zeta} R {r}: {t} vs {}", e.t);
        }
        // loads: −m Δẏ/Δt between the cell boundaries, the first cell wrapping the lap end
        let ydot: Vec<f64> = sampled[0].iter().map(|y| y[1]).collect();
        let k = -car.mass * speed / dx;
        // (cell 0 spans the lap's start and end: its left boundary is one lap apart on the
        // two paths' conventions, so it is left out)
        let worst = (1..n)
            .map(|i| (k * (ydot[i] - ydot[i - 1]) - lap.loads[i]).abs())
            .fold(0.0, f64::max);
        let dt = contact
            .iter()
            .zip(&lap.contact_events)
            .map(|((t, _), e)| (t - e.t).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "ζ {zeta} R {r}: {} contact events, event times within {dt:e} s, loads within {:e} of S",
            contact.len(),
            worst / s
        );
        assert!(
            worst <= 1e-8 * s,
            "ζ {zeta} R {r}: loads differ by {worst:e} N"
        );
        assert!((sol.y[0] - lap.end_state.y).abs() < 1e-9, "ζ {zeta} R {r}");
        assert!(
            (sol.y[1] - lap.end_state.ydot).abs() < 1e-8,
            "ζ {zeta} R {r}"
        );
    }
}

#[test]
fn the_exact_steady_flight_lap_closes_with_newton_steps() {
    // The lap map with flights is smooth between event-structure changes: Newton on its
    // Jacobian (flight flow, saltations) closes the lap in a few laps where the plain
    // iteration of this lightly damped car (a lap is 0.27 s, the decay time 0.53 s) needs
    // dozens; the periodic lap still flies every wavelength.
    let road = harmonic(6e-2);
    for (zeta, r) in [(0.0, 0.0), (0.3, 0.0), (0.2, 150.0)] {
        let exact = ExactFlightQuarterCar::new(&car(zeta, r), 15.0, road.spacing(), G).unwrap();
        let rest = FlightState {
            y: road.coefficients()[0][0],
            ydot: 0.0,
            mode: Mode::SlipPositive,
            flight: false,
        };
        let steady = exact
            .steady_lap(RoadView::from_spline(&road), rest, 1e-11, 200, &[])
            .unwrap();
        eprintln!(
            "ζ {zeta} R {r}: {} laps, residual {:e}",
            steady.laps, steady.residual
        );
        assert!(steady.residual <= 1e-11);
        assert!(steady.laps <= 12, "ζ {zeta} R {r}: {} laps", steady.laps);
        assert!(steady.lap.contact_events.len() >= 2);
    }
}
