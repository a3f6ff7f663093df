//! Benchmarks of the `multipass` study: the whole fig7/fig8 study the CLI's way (100 vehicles on
//! 8 wavelengths × 256 samples, default tolerances, checkpoint after every passage, HB cascade
//! predictions, CSV/SVG outputs) on the exact fast path; the whole fig7 study in memory
//! (`washboard::run`: plan, campaign, predictions; no files); fig7 at 1 000 vehicles and, glued,
//! at 10 000 vehicles in memory and with checkpoints (a checkpoint costs the same at every
//! passage, so the time per vehicle must not grow); and 10 vehicles of fig7 on the general adaptive integrator for the
//! ratio between the two paths. `multipass_road_laws`: fig7 in memory under the total load,
//! without and with relaxation, transport and hardening together (target: ≤ 10 % more; fig7's
//! exact laps are the cheapest passes there are, so this is the laws' worst case).
//! `multipass_contact`: fig7 at 1 000 vehicles in memory, unilateral (as shipped) against glued.
//! `multipass_cpu`: fig7 at 100 vehicles in memory timed by the thread's time on the CPU, for
//! comparisons on a machine shared with other work.

use criterion::{Criterion, criterion_group, criterion_main};
use std::path::Path;
use std::time::Duration;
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
    let fig7 = load("fig7-bilinear", &[]);
    group.bench_function("fig7-bilinear/100_vehicles_in_memory", |b| {
        b.iter(|| washboard::run(&fig7).unwrap())
    });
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

    // Long campaigns: one sample is seconds, so the fewest samples criterion allows.
    let mut long = c.benchmark_group("multipass_long");
    long.sample_size(10);
    long.warm_up_time(Duration::from_millis(1));
    // 1 000 vehicles as shipped (unilateral contact: from vehicle 120 on the wheel flies and
    // those passes are driven on the general path); 10 000 with the paper's glued contact, the
    // exact path throughout. (Unilateral, fig7 finds no periodic lap within 500 laps near
    // vehicle 1 700, where the road has roughened at the sample scale: an error naming
    // solver.max_laps, not a benchmark.)
    for (vehicles, contact, label) in [
        (1_000usize, None, ""),
        (10_000, Some("vehicle.contact=\"bilateral\""), "_glued"),
    ] {
        let set = format!("study.vehicles={vehicles}");
        let sets: Vec<&str> = std::iter::once(set.as_str()).chain(contact).collect();
        let s = load("fig7-bilinear", &sets);
        long.bench_function(
            format!("fig7-bilinear/{vehicles}_vehicles_in_memory{label}"),
            |b| b.iter(|| washboard::run(&s).unwrap()),
        );
        long.bench_function(
            format!("fig7-bilinear/{vehicles}_vehicles_checkpointed{label}"),
            |b| b.iter(|| run(&s, &ctx).unwrap()),
        );
    }
    long.finish();
    let _ = std::fs::remove_dir_all(&out);

    // Unilateral against glued at 1 000 vehicles, in memory (issue 17's target: within 2×; from
    // vehicle 120 on the unilateral wheel flies, its laps on the exact flight mode).
    let mut contact = c.benchmark_group("multipass_contact");
    contact.sample_size(10);
    contact.warm_up_time(Duration::from_millis(1));
    for (label, contact_law) in [("unilateral", "unilateral"), ("glued", "bilateral")] {
        let law = format!("vehicle.contact=\"{contact_law}\"");
        let s = load("fig7-bilinear", &["study.vehicles=1000", law.as_str()]);
        contact.bench_function(format!("fig7-bilinear/1000_vehicles_{label}"), |b| {
            b.iter(|| washboard::run(&s).unwrap())
        });
    }
    contact.finish();

    let mut laws = c.benchmark_group("multipass_road_laws");
    laws.sample_size(10);
    let total = ["deformation.load=\"total\""];
    let with_laws = [
        "deformation.load=\"total\"",
        r#"deformation.relaxation={"diffusivity": 1e-6}"#,
        r#"deformation.transport={"coefficient": 1e-9, "rolling_resistance": 0.05}"#,
        r#"deformation.hardening={"settlement_scale": 1.0, "exponent": 1.0}"#,
    ];
    for (label, sets) in [
        ("total_load", &total[..]),
        ("total_load_with_laws", &with_laws[..]),
    ] {
        let s = load("fig7-bilinear", sets);
        laws.bench_function(format!("fig7-bilinear/100_vehicles_{label}"), |b| {
            b.iter(|| washboard::run(&s).unwrap())
        });
    }
    laws.finish();

    // fig7 at 100 vehicles in memory timed by this thread's time on the CPU (Linux; the wall
    // clock elsewhere): on a machine shared with other work the time the run waits for a core is
    // left out, so two builds compare by the work they do (`washboard::run` of fig7 runs on
    // the calling thread only).
    let mut cpu = c.benchmark_group("multipass_cpu");
    cpu.sample_size(10);
    cpu.bench_function("fig7-bilinear/100_vehicles_in_memory", |b| {
        b.iter_custom(|iters| {
            let (cpu0, wall0) = (thread_cpu_ns(), std::time::Instant::now());
            for _ in 0..iters {
                std::hint::black_box(washboard::run(&fig7).unwrap());
            }
            match (cpu0, thread_cpu_ns()) {
                (Some(a), Some(b)) => Duration::from_nanos(b.saturating_sub(a)),
                _ => wall0.elapsed(),
            }
        })
    });
    cpu.finish();
}

/// This thread's time on the CPU so far [ns]: the first field of
/// `/proc/thread-self/schedstat` (`None` where there is none).
fn thread_cpu_ns() -> Option<u64> {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

criterion_group!(benches, study);
criterion_main!(benches);
