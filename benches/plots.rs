//! What the plots cost a study: drawing a cascade and a 150 × 150 heat map as SVG, and
//! rendering each SVG to PNG (resvg, embedded font).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use washboard::plot::cascade::Cascade;
use washboard::plot::heatmap::{self, HeatMap, Palette, Scale};
use washboard::plot::png::svg_to_png;

fn plots(c: &mut Criterion) {
    let rows: Vec<Vec<f64>> = (0..=100)
        .map(|k| {
            (1..=10)
                .map(|j| 1.016f64.powi(k) * 10f64.powi(-j))
                .collect()
        })
        .collect();
    let shown: Vec<(usize, f64)> = (1..=10).map(|j| (j, 1.0 / j as f64)).collect();
    let cascade = || {
        Cascade {
            amplitudes: &rows,
            shown: &shown,
            predictions: vec![("first-order HB".into(), &rows), ("MHB".into(), &rows)],
            title: "cascade",
        }
        .to_svg()
        .unwrap()
    };
    let n = 151;
    let axis: Vec<f64> = (0..n).map(|i| i as f64 / (n - 1) as f64).collect();
    let values: Vec<f64> = axis
        .iter()
        .flat_map(|&y| {
            axis.iter()
                .map(move |&x| 1.0 + (3.0 * x).sin() * (2.0 * y).cos())
        })
        .collect();
    let levels = heatmap::nice_levels(0.0, 2.0, 8);
    let map = || {
        heatmap::render_svg(&HeatMap {
            x: &axis,
            y: &axis,
            values: &values,
            contour_values: &values,
            levels: &levels,
            label_every: 1,
            label_prefix: "",
            x_label: "η",
            y_label: "μ",
            title: "map",
            scale: Scale::Continuous {
                label: "V",
                palette: Palette::Sequential,
            },
            masks: &[],
            nan_label: "no value",
            marker: None,
        })
        .unwrap()
    };
    let (cascade_svg, map_svg) = (cascade(), map());
    // The font database is built once per process; build it before timing.
    svg_to_png(&cascade_svg).unwrap();
    let mut group = c.benchmark_group("plots");
    group.bench_function("cascade/svg", |b| b.iter(|| black_box(cascade())));
    group.bench_function("cascade/png", |b| {
        b.iter(|| black_box(svg_to_png(&cascade_svg).unwrap()))
    });
    group.bench_function("map_150x150/svg", |b| b.iter(|| black_box(map())));
    group.bench_function("map_150x150/png", |b| {
        b.iter(|| black_box(svg_to_png(&map_svg).unwrap()))
    });
    group.finish();
}

criterion_group!(benches, plots);
criterion_main!(benches);
