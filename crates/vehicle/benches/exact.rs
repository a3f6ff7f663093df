//! Benchmarks of the exact quarter-car path: 5 laps on a ring of 8 wavelengths × 256 samples
//! (2048 knot intervals), fig7-like (bilinear) and fig8-like (Coulomb) cars, plus a warm-started
//! steady lap.

use criterion::{Criterion, criterion_group, criterion_main};
use std::f64::consts::TAU;
use std::hint::black_box;
use washboard_road::PeriodicCubicSpline;
use washboard_vehicle::exact::{ExactQuarterCar, RoadView, State};
use washboard_vehicle::{QuarterCar, Suspension};

fn road() -> PeriodicCubicSpline {
    let (n_w, spw, lambda, amp) = (8, 256, TAU, 1.0);
    let dx = lambda / spw as f64;
    let samples: Vec<f64> = (0..n_w * spw)
        .map(|i| amp * (i as f64 * dx).cos())
        .collect();
    PeriodicCubicSpline::new(&samples, dx).unwrap()
}

fn car(zeta: f64, r: f64) -> QuarterCar {
    QuarterCar {
        mass: 1.0,
        suspension: Suspension {
            stiffness: 1.0,
            damping: 0.2,
            bilinear: zeta,
            friction: r,
            cubic_stiffness: 0.0,
        },
    }
}

fn bench(c: &mut Criterion) {
    let spline = road();
    let view = RoadView::from_spline(&spline);
    for (name, qc) in [
        ("linear", car(0.0, 0.0)),
        ("fig7_bilinear", car(0.5, 0.0)),
        ("fig8_coulomb", car(0.0, 0.2)),
    ] {
        let exact = ExactQuarterCar::new(&qc, 1.5, spline.spacing()).unwrap();
        c.bench_function(&format!("exact_5_laps_{name}"), |b| {
            b.iter(|| {
                let mut s = State::at_rest(0.0);
                for _ in 0..5 {
                    s = exact.drive_lap(black_box(view), s).unwrap().end_state;
                }
                s
            })
        });
        let warm = exact
            .steady_lap(view, State::at_rest(0.0), 1e-12, 100)
            .unwrap()
            .lap
            .start_state;
        // A warm start as in the multipass study: the previous vehicle's periodic state, on a
        // road changed by 1% (here: scaled amplitude).
        let samples: Vec<f64> = (0..spline.len())
            .map(|i| 1.01 * (i as f64 * spline.spacing()).cos())
            .collect();
        let next = PeriodicCubicSpline::new(&samples, spline.spacing()).unwrap();
        let next_view = RoadView::from_spline(&next);
        c.bench_function(&format!("exact_steady_lap_warm_{name}"), |b| {
            b.iter(|| {
                exact
                    .steady_lap(black_box(next_view), warm, 1e-12, 100)
                    .unwrap()
                    .laps
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
