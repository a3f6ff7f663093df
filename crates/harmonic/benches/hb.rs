//! Criterion benchmarks of the harmonic balance: closed-form hb1, and one MHB solve at H = 16
//! for the bilinear damper (cold start from hb1, default grid N = 1024), plus a 100-vehicle
//! MHB cascade at H = 10.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use num_complex::Complex64;
use washboard_harmonic::{
    CascadeConfig, FrictionModel, HbOrder, MhbConfig, MhbSolver, QuarterCarGroups, predict_cascade,
    solve_hb1,
};

fn bench_hb(c: &mut Criterion) {
    // The paper's Fig. 5/7-like bilinear case and a Coulomb case.
    let bilinear = QuarterCarGroups {
        beta: 0.3,
        zeta: 0.5,
        r: 0.0,
        eta: 1.3,
        cubic: 0.0,
    };
    let coulomb = QuarterCarGroups {
        beta: 0.3,
        zeta: 0.0,
        r: 0.15,
        eta: 1.3,
        cubic: 0.0,
    };

    c.bench_function("hb1_solve", |b| {
        b.iter(|| solve_hb1(black_box(&bilinear)).unwrap())
    });
    c.bench_function("hb1_solve_and_force_harmonics_10", |b| {
        b.iter(|| solve_hb1(black_box(&coulomb)).unwrap().force_harmonics(10))
    });

    let h = 16;
    let mut road = vec![Complex64::new(0.0, 0.0); h + 1];
    road[1] = Complex64::new(1.0, 0.0);
    let mut solver = MhbSolver::new(MhbConfig::new(h)).unwrap();
    c.bench_function("mhb_solve_h16_bilinear", |b| {
        b.iter(|| {
            solver
                .solve(black_box(&bilinear), black_box(&road), None)
                .unwrap()
        })
    });
    c.bench_function("mhb_solve_h16_coulomb_exact", |b| {
        b.iter(|| {
            solver
                .solve(black_box(&coulomb), black_box(&road), None)
                .unwrap()
        })
    });
    let mut regularised = MhbConfig::new(h);
    regularised.friction = FrictionModel::Regularised;
    let mut reg_solver = MhbSolver::new(regularised).unwrap();
    c.bench_function("mhb_solve_h16_coulomb_regularised_continuation", |b| {
        b.iter(|| {
            reg_solver
                .solve(black_box(&coulomb), black_box(&road), None)
                .unwrap()
        })
    });

    let cascade = CascadeConfig {
        groups: bilinear,
        p_hat: 0.02,
        vehicles: 100,
        harmonics: 10,
        order: HbOrder::Multi(MhbConfig::new(10)),
        seen_transfer: None,
        load_transfer: None,
        initial: None,
    };
    c.bench_function("cascade_mhb_h10_100_vehicles_bilinear", |b| {
        b.iter(|| predict_cascade(black_box(&cascade)).unwrap())
    });
}

criterion_group!(benches, bench_hb);
criterion_main!(benches);
