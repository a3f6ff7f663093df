//! Benchmarks of the exact two-mass (wheeled) quarter-car path against the 1-DoF exact path in
//! the same run: one lap on a ring of 8 wavelengths × 256 samples (2048 knot intervals) for the
//! same body and road (`lap/…`). The 1000-vehicle cascade with flights on that ring is in the
//! passage crate (`benches/cascade.rs`), driven through the passage with its warm start.

use criterion::{Criterion, criterion_group, criterion_main};
use std::f64::consts::TAU;
use std::hint::black_box;
use washboard_road::PeriodicCubicSpline;
use washboard_vehicle::exact::{ExactQuarterCar, RoadView, State};
use washboard_vehicle::exact2::{ExactWheeledQuarterCar, WheeledState};
use washboard_vehicle::{ContactLaw, QuarterCar, Suspension, Tyre, Wheel, WheeledQuarterCar};

const WAVELENGTHS: usize = 8;
const PER_WAVELENGTH: usize = 256;

fn samples(amp: f64) -> Vec<f64> {
    let dx = TAU / PER_WAVELENGTH as f64;
    (0..WAVELENGTHS * PER_WAVELENGTH)
        .map(|i| amp * (i as f64 * dx).cos())
        .collect()
}

fn body() -> QuarterCar {
    QuarterCar {
        mass: 1.0,
        suspension: Suspension {
            bilinear: 0.5,
            ..Suspension::linear(1.0, 0.2)
        },
    }
}

fn wheeled() -> WheeledQuarterCar {
    WheeledQuarterCar {
        body: body(),
        wheel: Wheel {
            mass: 0.1,
            tyre: Tyre {
                stiffness: 10.0,
                damping: 0.0,
            },
        },
    }
}

fn bench(c: &mut Criterion) {
    let dx = TAU / PER_WAVELENGTH as f64;
    let v = 1.5;
    let spline = PeriodicCubicSpline::new(&samples(0.1), dx).unwrap();
    let view = RoadView::from_spline(&spline);
    let one = ExactQuarterCar::new(&body(), v, dx).unwrap();
    let two = ExactWheeledQuarterCar::new(&wheeled(), v, dx, 9.81, ContactLaw::Unilateral).unwrap();
    let s1 = one
        .steady_lap(view, State::at_rest(0.0), 1e-12, 100)
        .unwrap()
        .lap
        .start_state;
    let s2 = two
        .steady_lap(view, WheeledState::at_rest(), 1e-12, 100)
        .unwrap()
        .lap
        .start_state;
    let mut group = c.benchmark_group("lap");
    group.bench_function("1dof_exact_8x256", |b| {
        b.iter(|| one.drive_lap(black_box(view), s1).unwrap().end_state)
    });
    group.bench_function("2dof_exact_8x256", |b| {
        b.iter(|| two.drive_lap(black_box(view), s2).unwrap().end_state)
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
