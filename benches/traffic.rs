//! Benchmarks of mixed traffic: the shipped two-class fleet (`gravel-road-random`: lumped
//! quarter cars at a truncated-normal speed and quarter trucks at a fixed one, random order) in
//! memory (`washboard::run`: plan, campaign, predictions; no files), single-threaded by nature
//! (the campaign is sequential), at two pass counts on a 4096-sample ring and at two ring sizes
//! for the same passes — the cost must be linear in both — and the cost of building one
//! passage (what a pass at a drawn speed adds).
//!
//! `cargo bench --bench traffic -- --warm-up-time 1 --measurement-time 3`

use criterion::{Criterion, criterion_group, criterion_main};
use std::path::Path;
use washboard::passage::{DriverChoice, Passage, Vehicle};

/// The fleet on a 100 m ring of `samples` samples for `passes` passes (no stop, no snapshots).
fn fleet(samples: usize, passes: usize) -> washboard::Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/gravel-road-random.json");
    let mut tree: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let study = tree["study"].as_object_mut().unwrap();
    study.remove("stop");
    study.remove("snapshot_every");
    study.insert("vehicles".into(), passes.into());
    tree["road"]["spacing"] = (100.0 / samples as f64).into();
    washboard::scenario::from_value(tree, "bench").unwrap()
}

fn traffic(c: &mut Criterion) {
    let mut group = c.benchmark_group("traffic");
    group.sample_size(10);
    for (samples, passes) in [(4096, 200), (4096, 400), (2048, 200)] {
        let s = fleet(samples, passes);
        group.bench_function(format!("{passes}_passes_{samples}_samples"), |b| {
            b.iter(|| washboard::run(&s).unwrap())
        });
    }
    // One passage at a drawn speed (the exact quarter car's driver, 4096 samples).
    let s = fleet(4096, 1);
    let plan = washboard::Plan::new(&s).unwrap();
    let washboard::plan::StudyPlan::Multipass(m) = &plan.study else {
        unreachable!()
    };
    let washboard::scenario::VehicleSpec::QuarterCar { car, .. } = s.vehicle else {
        unreachable!()
    };
    let config = *m.passage.config();
    group.bench_function("passage_new_exact_quarter_car", |b| {
        b.iter(|| {
            Passage::new(
                &Vehicle::QuarterCar(car),
                std::hint::black_box(config),
                DriverChoice::Auto,
            )
            .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, traffic);
criterion_main!(benches);
