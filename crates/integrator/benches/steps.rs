//! Steps per second: this crate's DOPRI5/DOP853 against `ode_solvers` 0.6.2 `Dopri5` (the
//! reference) on the smooth forced oscillator ẍ + x = cos 2t over [0, 100] at rtol 1e-9.

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{SVector, Vector2};
use ode_solvers::{Dopri5, System};
use std::hint::black_box;
use washboard_integrator::{Method, Options, Start, integrate};
use washboard_test_models::ForcedOscillator;

#[path = "../tests/common/mod.rs"]
mod common;
use common::Forced;

struct Reference;
impl System<f64, SVector<f64, 2>> for Reference {
    fn system(&self, t: f64, y: &SVector<f64, 2>, dy: &mut SVector<f64, 2>) {
        *dy = SVector::from(ForcedOscillator::rhs(t, &(*y).into()));
    }
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("forced_oscillator_0_100_rtol1e-9");
    for m in [Method::Dopri5, Method::Dop853] {
        let opts = Options::default().with_method(m);
        let steps = integrate(
            &Forced,
            Start::new(0.0, Vector2::zeros()),
            100.0,
            &opts,
            &mut (),
        )
        .unwrap()
        .stats
        .steps;
        eprintln!("{m:?}: {steps} steps per run");
        g.bench_function(format!("{m:?}"), |b| {
            b.iter(|| {
                integrate(
                    &Forced,
                    Start::new(0.0, black_box(Vector2::zeros())),
                    100.0,
                    &opts,
                    &mut (),
                )
                .unwrap()
            })
        });
    }
    g.bench_function("ode_solvers_Dopri5", |b| {
        b.iter(|| {
            let mut s = Dopri5::new(
                Reference,
                0.0,
                100.0,
                1.0,
                black_box(Vector2::zeros()),
                1e-9,
                1e-12,
            );
            s.set_output(ode_solvers::OutputType::Sparse);
            s.integrate().unwrap()
        })
    });
    let mut s = Dopri5::new(Reference, 0.0, 100.0, 1.0, Vector2::zeros(), 1e-9, 1e-12);
    s.set_output(ode_solvers::OutputType::Sparse);
    eprintln!(
        "ode_solvers Dopri5: {} steps per run",
        s.integrate().unwrap().accepted_steps
    );
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
