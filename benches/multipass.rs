//! Benchmarks of the `multipass` study (issue 4): the whole fig7/fig8 study (100 vehicles on
//! 8 wavelengths × 256 samples, default tolerances, single-threaded pass loop, checkpoint after
//! every passage, HB cascade predictions, CSV/SVG outputs) on the exact fast path, and 10
//! vehicles of fig7 on the general adaptive integrator for the ratio between the two.
//! Target on the 2-core development machine: the whole fig7 study under 100 ms.

use criterion::{Criterion, criterion_group, criterion_main};
use std::path::Path;
use washboard::studies::{RunContext, run};

fn study(c: &mut Criterion) {
    let out = std::env::temp_dir().join(format!("washboard-bench-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    let ctx = RunContext {
        out_dir: out.clone(),
        resume: false,
        progress: false,
    };
    let load = |name: &str, sets: &[&str]| {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenarios/{name}.json"));
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        washboard::runner::load(&path, &sets).unwrap()
    };
    let mut group = c.benchmark_group("multipass");
    group.sample_size(10);
    for name in ["fig7-bilinear", "fig8-coulomb"] {
        let scenario = load(name, &[]);
        group.bench_function(format!("{name}/100_vehicles_exact"), |b| {
            b.iter(|| run(&scenario, &ctx).unwrap())
        });
    }
    let exact = load("fig7-bilinear", &["study.vehicles=10"]);
    group.bench_function("fig7-bilinear/10_vehicles_exact", |b| {
        b.iter(|| run(&exact, &ctx).unwrap())
    });
    let general = load(
        "fig7-bilinear",
        &["study.vehicles=10", "solver.method=\"dopri5\""],
    );
    group.bench_function("fig7-bilinear/10_vehicles_dopri5", |b| {
        b.iter(|| run(&general, &ctx).unwrap())
    });
    group.finish();
    let _ = std::fs::remove_dir_all(&out);
}

criterion_group!(benches, study);
criterion_main!(benches);
