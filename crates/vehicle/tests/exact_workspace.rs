//! The exact steady lap into a reused workspace against the allocating API: the same lap and
//! trace bit for bit (`steady_trace_lap_into`), and the velocity-only trace
//! (`steady_velocity_lap_into`) with the same `ẏ`, positions, times and modes and NaN elsewhere.

use std::f64::consts::TAU;
use washboard_road::PeriodicCubicSpline;
use washboard_vehicle::exact::{ExactQuarterCar, LapWorkspace, RoadView, State, TracePoint};
use washboard_vehicle::{QuarterCar, Suspension};

fn car(friction: f64) -> QuarterCar {
    QuarterCar {
        mass: 1.0,
        suspension: Suspension {
            stiffness: 1.0,
            damping: 0.2,
            bilinear: 0.5,
            friction,
            cubic_stiffness: 0.0,
        },
    }
}

/// `cos(x) + second·cos(2x + 0.3)` on 4 wavelengths of 2π m, 64 samples each.
fn road(second: f64) -> PeriodicCubicSpline {
    let dx = TAU / 64.0;
    let samples: Vec<f64> = (0..256)
        .map(|i| {
            let x = i as f64 * dx;
            x.cos() + second * (2.0 * x + 0.3).cos()
        })
        .collect();
    PeriodicCubicSpline::new(&samples, dx).unwrap()
}

fn bits(p: &TracePoint) -> [u64; 4] {
    [p.x, p.t, p.ydot, p.y].map(f64::to_bits)
}

#[test]
fn a_reused_workspace_gives_the_allocating_lap_and_trace_bit_for_bit() {
    // Window edges ∓0.25 m about every sample (as a contact patch's), plus a few odd positions.
    let dx = TAU / 64.0;
    let mut positions: Vec<f64> = (0..256).map(|i| i as f64 * dx - 0.25).collect();
    positions.extend((0..256).map(|i| i as f64 * dx + 0.25));
    positions.extend([-3.0, 0.0, 7.77, 1000.0]);
    for friction in [0.0, 0.05] {
        let exact = ExactQuarterCar::new(&car(friction), 0.8, dx).unwrap();
        let (mut work, mut velocities) = (LapWorkspace::new(), LapWorkspace::new());
        // Two roads one after the other into the same workspaces (the second reuses the
        // first's storage and probes), and the first again.
        for second in [0.0, 0.3, 0.0] {
            let spline = road(second);
            let view = RoadView::from_spline(&spline);
            let start = State::at_rest(0.0);
            let (lap, trace) = exact
                .steady_trace_lap(view, start, 1e-10, 200, &positions)
                .unwrap();
            exact
                .steady_trace_lap_into(view, start, 1e-10, 200, &positions, &mut work)
                .unwrap();
            exact
                .steady_velocity_lap_into(view, start, 1e-10, 200, &positions, &mut velocities)
                .unwrap();
            assert_eq!(work.steady(), &lap);
            assert_eq!(velocities.steady(), &lap);
            assert_eq!(trace.len(), positions.len());
            for ((a, b), c) in trace.iter().zip(work.trace()).zip(velocities.trace()) {
                assert_eq!(bits(a), bits(b));
                assert_eq!(a.force.to_bits(), b.force.to_bits());
                assert_eq!(a.mode, b.mode);
                assert_eq!(bits(a)[..3], bits(c)[..3]);
                assert_eq!(a.mode, c.mode);
                assert!(c.y.is_nan() && c.force.is_nan());
            }
        }
    }
}
