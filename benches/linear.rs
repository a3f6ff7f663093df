//! Benchmarks of the linear studies: the fig4 map at 401 × 401 points, serial and with rayon
//! (rows in parallel on the global pool), and the map's outputs (summary, CSV, SVG).
//! Targets on the 2-core development machine: < 50 ms per map. And the `stability` study of
//! `scenarios/gravel-road-stability.json` (a two-mass car with relaxation and transport) on
//! 100 speeds × 1 024 ring modes, the critical speed's bisection included: target ≤ 50 ms.

use criterion::{Criterion, criterion_group, criterion_main};
use std::path::Path;
use washboard::scenario::StudySpec;
use washboard::studies::amplification::LinearPassagePlan;
use washboard::studies::map::{Execution, compute, outputs};

fn maps(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/fig4-amplification.json");
    let scenario = washboard::runner::load(&path, &[]).unwrap();
    let StudySpec::Map { quantity, x, y } = scenario.study else {
        panic!("fig4 is a map")
    };
    let passage = LinearPassagePlan::of(&scenario).unwrap();
    let (mut x, mut y) = (x, y);
    x.n = 401;
    y.n = 401;
    let mut group = c.benchmark_group("linear/map_401x401");
    group.sample_size(20);
    group.bench_function("serial", |b| {
        b.iter(|| compute(&passage, &x, &y, Execution::Serial).unwrap())
    });
    group.bench_function("rayon", |b| {
        b.iter(|| compute(&passage, &x, &y, Execution::Parallel).unwrap())
    });
    let grid = compute(&passage, &x, &y, Execution::Parallel).unwrap();
    group.sample_size(10);
    group.bench_function("outputs_csv_svg", |b| {
        b.iter(|| outputs(&grid, quantity, &x, &y, "fig4").unwrap())
    });
    group.finish();
}

fn stability(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/gravel-road-stability.json");
    // 2 048 samples on the 50 m ring: 1 024 modes.
    let set = [
        r#"study.speed={"from": 0.5, "to": 30, "n": 100}"#.to_string(),
        "road.spacing=0.0244140625".to_string(),
    ];
    let scenario = washboard::runner::load(&path, &set).unwrap();
    let plan = washboard::Plan::new(&scenario).unwrap();
    let washboard::plan::StudyPlan::Stability(st) = &plan.study else {
        panic!("a stability study")
    };
    assert_eq!(st.wavelengths.len(), 1024);
    let mut group = c.benchmark_group("linear/stability_100x1024");
    group.sample_size(20);
    for (name, execution) in [
        ("serial", Execution::Serial),
        ("rayon", Execution::Parallel),
    ] {
        group.bench_function(name, |b| {
            b.iter(|| washboard::compute::stability::compute(st, execution))
        });
    }
    group.finish();
}

criterion_group!(benches, maps, stability);
criterion_main!(benches);
