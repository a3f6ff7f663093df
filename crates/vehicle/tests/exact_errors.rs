//! Bad input to the exact path gives structured errors, never panics.

use washboard_vehicle::exact::{ExactError, ExactQuarterCar, RoadView, State};
use washboard_vehicle::{QuarterCar, Suspension};

fn car() -> QuarterCar {
    QuarterCar {
        mass: 1.0,
        suspension: Suspension::linear(1.0, 0.2),
    }
}

#[test]
fn progressive_spring_is_refused() {
    let mut qc = car();
    qc.suspension.cubic_stiffness = 0.5;
    assert_eq!(
        ExactQuarterCar::new(&qc, 1.0, 0.1).unwrap_err(),
        ExactError::CubicStiffness {
            cubic_stiffness: 0.5
        }
    );
}

#[test]
fn bad_parameters_are_named() {
    let mut qc = car();
    qc.mass = 0.0;
    assert!(matches!(
        ExactQuarterCar::new(&qc, 1.0, 0.1),
        Err(ExactError::InvalidParameter { name: "mass", .. })
    ));
    assert!(matches!(
        ExactQuarterCar::new(&car(), f64::NAN, 0.1),
        Err(ExactError::InvalidParameter { name: "speed", .. })
    ));
    let mut qc = car();
    qc.suspension.bilinear = 1.5;
    assert!(matches!(
        ExactQuarterCar::new(&qc, 1.0, 0.1),
        Err(ExactError::InvalidParameter {
            name: "bilinear",
            ..
        })
    ));
}

#[test]
fn road_and_state_errors() {
    let coeffs = vec![[0.0, 0.0, 0.0, 0.0]; 8];
    assert_eq!(RoadView::new(&[], 0.1).unwrap_err(), ExactError::EmptyRoad);
    let mut bad = coeffs.clone();
    bad[3][2] = f64::INFINITY;
    assert!(matches!(
        RoadView::new(&bad, 0.1),
        Err(ExactError::NonFiniteRoad {
            interval: 3,
            index: 2,
            ..
        })
    ));
    let road = RoadView::new(&coeffs, 0.1).unwrap();
    let exact = ExactQuarterCar::new(&car(), 1.0, 0.2).unwrap();
    assert!(matches!(
        exact.drive_lap(road, State::at_rest(0.0)),
        Err(ExactError::SpacingMismatch { .. })
    ));
    let exact = ExactQuarterCar::new(&car(), 1.0, 0.1).unwrap();
    assert!(matches!(
        exact.drive_lap(road, State::at_rest(f64::NAN)),
        Err(ExactError::InvalidState { .. })
    ));
    // A flat road and a car at rest: the state repeats exactly, residual 0, one lap.
    let s = exact
        .steady_lap(road, State::at_rest(0.0), 1e-12, 3)
        .unwrap();
    assert_eq!((s.laps, s.residual), (1, 0.0));
    assert!(s.lap.loads.iter().all(|&f| f == 0.0));
}

#[test]
fn non_periodic_after_max_laps_is_an_error() {
    // A lightly damped car released far from equilibrium on a flat road decays by only
    // e^{-d T/(2m)} = e^{-0.0008} per lap, so one lap (max_laps = 1) cannot be periodic to 1e-12.
    let coeffs = vec![[0.0, 0.0, 0.0, 0.0]; 8];
    let road = RoadView::new(&coeffs, 0.1).unwrap();
    let qc = QuarterCar {
        mass: 1.0,
        suspension: Suspension::linear(1.0, 0.002),
    };
    let exact = ExactQuarterCar::new(&qc, 1.0, 0.1).unwrap();
    assert!(matches!(
        exact.steady_lap(road, State::at_rest(1.0), 1e-12, 1),
        Err(ExactError::NotPeriodic { laps: 1, .. })
    ));
    assert!(matches!(
        exact.steady_lap(road, State::at_rest(1.0), 0.0, 5),
        Err(ExactError::InvalidParameter {
            name: "tolerance",
            ..
        })
    ));
}
