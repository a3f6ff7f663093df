//! Benchmarks of the quarter-car steady-state studies: one whole `steady_state` study (time
//! domain, HB1, MHB H = 16, force traces and plot) for the fig5 (bilinear) and fig6 (Coulomb)
//! scenarios, and one `hb_validation` grid point (time domain + HB1 + MHB, no outputs) for each.

use criterion::{Criterion, criterion_group, criterion_main};
use std::path::Path;
use washboard::studies::hb_validation::{set_quarter_group, validate_point};
use washboard::studies::steady_state::quarter_car_on_harmonic_road;
use washboard::studies::{self, RunContext};

fn load(name: &str) -> washboard::Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(name);
    washboard::runner::load(&path, &[]).unwrap()
}

fn steady_state(c: &mut Criterion) {
    let ctx = RunContext {
        out_dir: std::env::temp_dir(),
        resume: false,
        progress: false,
    };
    let mut group = c.benchmark_group("steady_state/study");
    group.sample_size(20);
    for file in ["fig5-bilinear-force.json", "fig6-coulomb-force.json"] {
        let scenario = load(file);
        group.bench_function(file.trim_end_matches(".json"), |b| {
            b.iter(|| studies::run(&scenario, &ctx).unwrap())
        });
    }
    group.finish();
}

fn hb_validation_point(c: &mut Criterion) {
    let scenario = load("hb-validation-bilinear.json");
    let (car, road) = quarter_car_on_harmonic_road(&scenario).unwrap();
    let mut group = c.benchmark_group("hb_validation/point");
    group.sample_size(20);
    // (zeta, r) at eta = 1.5, beta = 0.2: the fig5 and fig6 operating points.
    for (label, zeta, r) in [("bilinear", 0.5, 0.0), ("coulomb", 0.0, 0.2)] {
        let (mut car, mut speed) = (car, scenario.speed);
        use washboard::scenario::QuarterGroup as G;
        for (g, v) in [(G::Eta, 1.5), (G::Beta, 0.2), (G::Zeta, zeta), (G::R, r)] {
            set_quarter_group(&mut car, &mut speed, &road, g, v).unwrap();
        }
        group.bench_function(label, |b| {
            b.iter(|| validate_point(&car, &road, speed, 10, 16, &scenario.solver).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, steady_state, hb_validation_point);
criterion_main!(benches);
