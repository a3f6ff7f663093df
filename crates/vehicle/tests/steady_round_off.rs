//! A steady-state search whose residual stalls at its round-off floor is accepted (and flagged),
//! on both paths; one that does not close says why.
//!
//! The floor is the rounding noise of the computed lap map: no lap can repeat closer than
//! that, so a tolerance below it must end as [`Convergence::Stalled`] with the residual within
//! [`FLOOR_FACTOR`] × the estimated floor, not as "not periodic" after `max_laps`. And the lap
//! accepted there must be periodic in the sense that matters: driving it again from its own end
//! state gives the same loads to rounding.

use std::f64::consts::TAU;
use washboard_integrator::{Options, Start};
use washboard_road::{DeformationLaw, HarmonicRoad, PeriodicCubicSpline, Ring};
use washboard_vehicle::exact::{ExactQuarterCar, RoadView, State};
use washboard_vehicle::hybrid::{
    HybridError, QuarterCarModel, SteadySettings, periodic_steady_state,
};
use washboard_vehicle::residual_trend::ResidualTrend;
use washboard_vehicle::steady::{Convergence, FLOOR_FACTOR};
use washboard_vehicle::{QuarterCar, Suspension};

fn bilinear_car() -> QuarterCar {
    QuarterCar {
        mass: 1.0,
        suspension: Suspension {
            stiffness: 1.0,
            damping: 0.2,
            bilinear: 0.5,
            friction: 0.0,
            cubic_stiffness: 0.0,
        },
    }
}

fn harmonic_spline(n_w: usize, spw: usize) -> PeriodicCubicSpline {
    let dx = TAU / spw as f64;
    let samples: Vec<f64> = (0..n_w * spw).map(|i| (i as f64 * dx).cos()).collect();
    PeriodicCubicSpline::new(&samples, dx).unwrap()
}

fn assert_stalled(c: Convergence, residual: f64) {
    match c {
        Convergence::Stalled {
            residual: r, floor, ..
        } => {
            assert_eq!(r, residual);
            assert!(
                residual <= FLOOR_FACTOR * floor,
                "{residual:e} vs floor {floor:e}"
            );
            assert!(c.warning().is_some());
        }
        // an exactly repeating lap is the one way to meet a tolerance below ε
        Convergence::Converged => assert_eq!(residual, 0.0),
    }
}

/// A tolerance of 1e-17, below the resolution of f64 (ε = 2.2e-16), cannot be met by a lap map
/// computed in floating point: both paths must report a stall at the floor.
#[test]
fn tolerance_below_epsilon_stalls_at_the_floor_on_both_paths() {
    let spline = harmonic_spline(2, 64);
    let car = bilinear_car();
    let speed = 0.8;
    let exact = ExactQuarterCar::new(&car, speed, spline.spacing()).unwrap();
    let steady = exact
        .steady_lap(
            RoadView::from_spline(&spline),
            State::at_rest(0.0),
            1e-17,
            200,
        )
        .unwrap();
    assert_stalled(steady.convergence, steady.residual);

    let model = QuarterCarModel::new(car, &spline, speed).unwrap();
    let settings = SteadySettings {
        tol: 1e-17,
        max_periods: 200,
        give_up_early: false,
    };
    let period = spline.period() / speed;
    let ss = periodic_steady_state(
        &model,
        Start::new(0.0, model.at_road(0.0)),
        period,
        &Options::default(),
        &settings,
    )
    .unwrap();
    assert_stalled(ss.convergence, ss.residual);
}

/// Issue 8's case: the point-contact bilinear car (β = 0.2, ζ = 0.5, η = 1.5) over 8 × 512
/// samples at p̂ = 0.01, vehicle after vehicle as the multipass study drives it. The road
/// roughens at the sample scale and by vehicle 69 the lap map's rounding noise (a 2-cycle at
/// 3.4e-10) exceeds steady_tol = 1e-10: that vehicle used to end the run.
#[test]
fn rough_road_campaign_accepts_the_stalled_lap() {
    let car = bilinear_car();
    let (speed, spw) = (1.5, 512);
    let road = HarmonicRoad {
        amplitude: 1.0,
        wavelength: TAU,
        phase: 0.0,
    };
    let mut ring = Ring::from_harmonic(&road, 8, spw).unwrap();
    let law = DeformationLaw::Linear { p: 0.01 };
    let exact = ExactQuarterCar::new(&car, speed, ring.spacing()).unwrap();
    let mut warm = State::at_rest(0.0);
    let mut stalled = Vec::new();
    for vehicle in 1..=80 {
        let spline = PeriodicCubicSpline::new(ring.samples(), ring.spacing()).unwrap();
        let view = RoadView::from_spline(&spline);
        let (steady, _) = exact
            .steady_trace_lap(view, warm, 1e-10, 500, &[])
            .unwrap_or_else(|e| panic!("vehicle {vehicle}: {e}"));
        if let Convergence::Stalled { .. } = steady.convergence {
            assert_stalled(steady.convergence, steady.residual);
            // the accepted lap repeats: one more lap from its end gives the same loads to the
            // floor's order (the loads are Δẏ over a cell: noise of ẏ over the cell time)
            let again = exact.drive_lap(view, steady.lap.end_state).unwrap();
            let scale = steady.lap.loads.iter().fold(0.0_f64, |m, f| m.max(f.abs()));
            let diff = steady
                .lap
                .loads
                .iter()
                .zip(&again.loads)
                .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
            assert!(
                diff <= 1e-6 * scale,
                "vehicle {vehicle}: {diff:e} vs {scale:e}"
            );
            stalled.push(vehicle);
        }
        law.apply(&mut ring, &steady.lap.loads).unwrap();
        warm = steady.lap.end_state;
    }
    eprintln!("stalled vehicles: {stalled:?}");
    assert!(!stalled.is_empty(), "the case must reach the floor");
}

/// A search that runs out of periods says why: here the residual is still falling, at the
/// lap map's contraction `e^{−αT}` (α = d/2m; the general path iterates the plain map).
#[test]
fn too_few_periods_say_the_residual_is_still_falling() {
    let spline = harmonic_spline(1, 64);
    let car = QuarterCar {
        mass: 1.0,
        suspension: Suspension::linear(1.0, 0.004),
    };
    let speed = 0.3;
    let period = spline.period() / speed;
    let model = QuarterCarModel::new(car, &spline, speed).unwrap();
    let settings = SteadySettings {
        tol: 1e-10,
        max_periods: 12,
        give_up_early: false,
    };
    let err = periodic_steady_state(
        &model,
        Start::new(0.0, model.at_road(0.0)),
        period,
        &Options::default(),
        &settings,
    )
    .unwrap_err();
    match &err {
        HybridError::NotPeriodic {
            diagnosis, history, ..
        } => {
            assert_eq!(history.len(), 8);
            let expected = (-0.002 * period).exp();
            match **diagnosis {
                // the ∞-norm of a rotating residual wobbles around the modulus e^{−αT} by a
                // few per cent per lap; over 5 laps ±0.1 covers it
                ResidualTrend::Falling {
                    rate, laps_needed, ..
                } => {
                    assert!((rate - expected).abs() <= 0.1, "{rate} vs {expected}");
                    assert!(laps_needed.is_finite() && laps_needed > 1.0);
                }
                other => panic!("{other:?}: {err}"),
            }
            assert!(err.to_string().contains("raise solver.max_laps"), "{err}");
        }
        other => panic!("{other}"),
    }
}
