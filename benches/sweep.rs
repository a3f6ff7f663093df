//! Benchmarks of `washboard sweep` (issue 11): the sweep's overhead per case — 16 trivial
//! `amplification` cases through plan, case folders, records, the table and the plot, against
//! the same 16 runs through `runner::run` alone — and the speed-up of 2 jobs over 1 on a
//! 16-case nonlinear sweep (fig7's bilinear car at 16 speeds, 10 vehicles each).
//! Targets: overhead under 2 ms per case; 2 jobs ≥ 1.8× faster than 1 (on 2 idle cores).

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use washboard::sweep::{self, ProgressMode, SweepOptions};

fn scenario(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(format!("scenarios/{name}.json"))
        .display()
        .to_string()
}

fn plan(tree: Value, dir: &Path) -> sweep::Plan {
    let file = Path::new("bench-sweep.json");
    let s = sweep::spec::from_value(tree, file, Path::new("")).unwrap();
    sweep::plan(s, Some(dir)).unwrap()
}

/// Runs the plan afresh (its folder removed in the untimed setup).
fn bench_plan(
    c: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    plan: &sweep::Plan,
    jobs: usize,
) {
    let options = SweepOptions {
        jobs: Some(jobs),
        shard: None,
        progress: ProgressMode::Quiet,
    };
    c.bench_function(name, |b| {
        b.iter_batched(
            || {
                let _ = std::fs::remove_dir_all(&plan.dir);
            },
            |()| {
                let report = sweep::run(plan, &options).unwrap();
                assert_eq!((report.failed, report.skipped), (0, 0));
            },
            BatchSize::PerIteration,
        )
    });
}

fn benches(c: &mut Criterion) {
    let root: PathBuf =
        std::env::temp_dir().join(format!("washboard-bench-sweep-{}", std::process::id()));
    let speeds: Vec<f64> = (1..=16).map(|k| k as f64 * 2.0).collect();

    let mut group = c.benchmark_group("sweep_overhead");
    let trivial = plan(
        json!({
            "base": scenario("amplification-half-car"),
            "axes": [{ "path": "speed", "values": speeds }],
            "columns": ["V", "delta_eps"],
        }),
        &root.join("trivial"),
    );
    bench_plan(&mut group, "16_amplification_cases_sweep", &trivial, 1);
    // The same 16 runs without the sweep: the difference is the sweep's overhead.
    let scenarios: Vec<_> = trivial
        .cases
        .iter()
        .map(|c| {
            sweep::backend::load(c.tree.clone(), &trivial.sweep.origin, trivial.sweep.load).unwrap()
        })
        .collect();
    let alone = root.join("alone");
    group.bench_function("16_amplification_cases_alone", |b| {
        b.iter_batched(
            || {
                let _ = std::fs::remove_dir_all(&alone);
            },
            |()| {
                for (s, case) in scenarios.iter().zip(&trivial.cases) {
                    sweep::backend::run(s, &alone.join(&case.id), false).unwrap();
                }
            },
            BatchSize::PerIteration,
        )
    });
    group.finish();

    let mut group = c.benchmark_group("sweep_jobs");
    group.sample_size(10);
    let nonlinear = plan(
        json!({
            "base": scenario("fig7-bilinear"),
            "axes": [
                { "path": "speed", "from": 0.5, "to": 2.0, "n": 16 },
                { "path": "study.vehicles", "values": [10] }
            ],
            "columns": ["harmonics.final.amplitudes[0]"],
        }),
        &root.join("nonlinear"),
    );
    for jobs in [1, 2] {
        bench_plan(
            &mut group,
            &format!("16_fig7_cases_10_vehicles/jobs_{jobs}"),
            &nonlinear,
            jobs,
        );
    }
    group.finish();
    let _ = std::fs::remove_dir_all(&root);
}

criterion_group!(sweep_benches, benches);
criterion_main!(sweep_benches);
