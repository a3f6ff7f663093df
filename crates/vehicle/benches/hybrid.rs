//! The general event-aware integrator on the quarter car: steps per second over 10 periods, and
//! one whole steady state (run-in + recorded period + harmonics) for the fig5-like bilinear
//! (m = 1, c = 1, d = 0.2, ζ = 0.5, R = 0) and fig6-like Coulomb (R = 0.2, ζ = 0) cases, road
//! λ = 2π, û = 1, v = 1.5, defaults rtol 1e-9, atol 1e-12.

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector2;
use std::f64::consts::TAU;
use std::hint::black_box;
use washboard_integrator::{Options, Start, integrate};
use washboard_road::HarmonicRoad;
use washboard_vehicle::hybrid::{QuarterCarModel, SteadySettings, harmonic_steady_state};
use washboard_vehicle::{QuarterCar, Suspension};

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
    let road = HarmonicRoad {
        amplitude: 1.0,
        wavelength: TAU,
        phase: 0.0,
    };
    let opts = Options::default();
    let mut g = c.benchmark_group("quarter_car");
    for (name, q) in [
        ("fig5_bilinear", car(0.5, 0.0)),
        ("fig6_coulomb", car(0.0, 0.2)),
    ] {
        let model = QuarterCarModel::new(q, &road, 1.5).unwrap();
        let t_end = 10.0 * TAU / 1.5;
        let sol = integrate(
            &model,
            Start::new(0.0, Vector2::new(1.0, 0.0)),
            t_end,
            &opts,
            &mut (),
        )
        .unwrap();
        eprintln!("{name}: 10 periods = {:?}", sol.stats);
        g.bench_function(format!("{name}_10_periods"), |b| {
            b.iter(|| {
                integrate(
                    &model,
                    Start::new(0.0, black_box(Vector2::new(1.0, 0.0))),
                    t_end,
                    &opts,
                    &mut (),
                )
                .unwrap()
            })
        });
        let ss = harmonic_steady_state(&q, &road, 1.5, 10, &opts, &SteadySettings::default(), None)
            .unwrap();
        eprintln!(
            "{name}: steady state after {} periods, residual {:e}, {:?}, a0 {} a1 {} eps {}",
            ss.periods, ss.residual, ss.stats, ss.a0, ss.a1, ss.eps
        );
        g.bench_function(format!("{name}_steady_state"), |b| {
            b.iter(|| {
                harmonic_steady_state(
                    &q,
                    &road,
                    black_box(1.5),
                    10,
                    &opts,
                    &SteadySettings::default(),
                    None,
                )
                .unwrap()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
