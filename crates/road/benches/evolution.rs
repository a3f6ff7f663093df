//! The road-evolution building blocks per pass: relaxation + transport (one FFT round trip),
//! hardening (harden + accumulate), the slope limit's check on a road within the limit, and the
//! rigid-wheel envelope.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use washboard_road::{Hardening, HardeningState, Relaxation, RigidWheel, Transport, limit_slope};

const TRANSPORT: Transport = Transport {
    mobility: 1e-9,
    rolling_resistance: 0.15,
    traction: 0.05,
};

fn road(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 1e-3 * (i as f64 * 0.0491).sin() + 2e-4 * (i as f64 * 0.713).cos())
        .collect()
}

fn loads(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 3000.0 + 400.0 * (i as f64 * 0.0491).cos())
        .collect()
}

fn benches(c: &mut Criterion) {
    for n in [2048usize, 16384] {
        let dx = 1.0 / 256.0;
        let mut engine = Relaxation::new(n, dx).unwrap();
        let (mut u, n_c) = (road(n), loads(n));
        c.bench_function(&format!("relax_and_transport_{n}"), |b| {
            b.iter(|| {
                engine
                    .apply_with_transport(black_box(&mut u), 1e-9, &TRANSPORT, &n_c)
                    .unwrap()
            })
        });
        let law = Hardening {
            settlement_scale: 1e-3,
            exponent: 0.7,
        };
        let mut state = HardeningState::new(n);
        state.accumulate(&vec![-1e-5; n]).unwrap();
        let base: Vec<f64> = n_c.iter().map(|l| -1e-9 * l).collect();
        let mut du = base.clone();
        c.bench_function(&format!("hardening_settle_beta0.7_{n}"), |b| {
            b.iter(|| {
                du.copy_from_slice(&base);
                law.settle(&mut state, black_box(&mut du)).unwrap();
            })
        });
        let fast = Hardening {
            exponent: 1.0,
            ..law
        };
        c.bench_function(&format!("hardening_settle_beta1_{n}"), |b| {
            b.iter(|| {
                du.copy_from_slice(&base);
                fast.settle(&mut state, black_box(&mut du)).unwrap();
            })
        });
        let mut smooth = road(n);
        c.bench_function(&format!("slope_limit_check_{n}"), |b| {
            b.iter(|| limit_slope(black_box(&mut smooth), dx, 0.5).unwrap())
        });
        let wheel = RigidWheel::new(n, dx, 0.05).unwrap();
        let mut out = wheel.envelope(&u).unwrap();
        c.bench_function(&format!("rigid_wheel_envelope_r0.05_{n}"), |b| {
            b.iter(|| wheel.envelope_into(black_box(&u), &mut out).unwrap())
        });
    }
}

criterion_group!(evolution_benches, benches);
criterion_main!(evolution_benches);
