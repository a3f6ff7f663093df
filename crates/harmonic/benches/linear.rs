//! Benchmarks of the linear frequency response: one V evaluation (validation of nothing: the
//! vehicle is validated once; the 2×2 response, G and V, Δε per call). Target < 0.5 µs.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use washboard_harmonic::linear::LinearVehicle;
use washboard_vehicle::{Axle, HalfCar, Suspension};

/// The fig4 car (β̂ = 1) of `scenarios/fig4-amplification.json`.
fn fig4_car() -> HalfCar {
    HalfCar {
        mass: 700.0,
        inertia: 1000.0,
        front: Axle {
            distance: 1.2,
            suspension: Suspension::linear(25_000.0, 2_091.65),
        },
        rear: Axle {
            distance: 1.4,
            suspension: Suspension::linear(22_000.0, 1_840.65),
        },
    }
}

fn one_v(c: &mut Criterion) {
    let car = LinearVehicle::half(&fig4_car()).unwrap();
    let k = std::f64::consts::TAU / 4.0;
    c.bench_function("linear/V_half_car", |b| {
        b.iter(|| {
            car.amplification(black_box(10.0), black_box(k), black_box(2e-5))
                .unwrap()
        })
    });
    c.bench_function("linear/V_half_car_with_validation", |b| {
        b.iter(|| {
            LinearVehicle::half(black_box(&fig4_car()))
                .unwrap()
                .amplification(black_box(10.0), black_box(k), black_box(2e-5))
                .unwrap()
        })
    });
}

criterion_group!(benches, one_v);
criterion_main!(benches);
