//! Benchmarks of the linear studies: the fig4 map at 401 × 401 points, serial and with rayon
//! (rows in parallel on the global pool), and the map's outputs (summary, CSV, SVG).
//! Targets on the 2-core development machine: < 50 ms per map.

use criterion::{Criterion, criterion_group, criterion_main};
use std::path::Path;
use washboard::scenario::StudySpec;
use washboard::studies::map::{Execution, compute, outputs};

fn maps(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/fig4-amplification.json");
    let scenario = washboard::runner::load(&path, &[]).unwrap();
    let StudySpec::Map { quantity, x, y } = scenario.study else {
        panic!("fig4 is a map")
    };
    let (mut x, mut y) = (x, y);
    x.n = 401;
    y.n = 401;
    let mut group = c.benchmark_group("linear/map_401x401");
    group.sample_size(20);
    group.bench_function("serial", |b| {
        b.iter(|| compute(&scenario, &x, &y, Execution::Serial).unwrap())
    });
    group.bench_function("rayon", |b| {
        b.iter(|| compute(&scenario, &x, &y, Execution::Parallel).unwrap())
    });
    let grid = compute(&scenario, &x, &y, Execution::Parallel).unwrap();
    group.sample_size(10);
    group.bench_function("outputs_csv_svg", |b| {
        b.iter(|| outputs(&grid, quantity, &x, &y, "fig4").unwrap())
    });
    group.finish();
}

criterion_group!(benches, maps);
criterion_main!(benches);
