//! The panels of a multipass run's `metrics.svg`: the road's state per pass (IRI, RMS, mean
//! settlement: lines) and each vehicle's own lap (contact forces, dynamic load coefficient,
//! contact: lines for one vehicle; with mixed traffic one colour per traffic class, markers
//! without connecting lines, so that alternating classes stay apart).
//!
//! The contact panel shows, per pass, the fraction of the lap the worst wheel spends on the
//! road (`passes.csv` `contact_fraction`, 1 without flights) and the fraction of the ring where
//! the total contact force fell below zero (`lift_off_fraction`).

use washboard_campaign::MultipassResult;
use washboard_campaign::metrics::RoadMetrics;
use washboard_error::Error;
use washboard_plot::metrics::{Curve, Marker, MetricsPlot, Panel};

/// A lap quantity per pass: one line, or with traffic one marker curve per class.
struct Lap<'a> {
    r: &'a MultipassResult,
}

impl Lap<'_> {
    /// `f(k)` of vehicle k + 1 at index k + 1 (index 0, the initial road, has no lap): a line
    /// labelled `label` in palette colour `colour`, or one curve per traffic class (that
    /// class's passes only, in the class's colour, with `marker`, labelled `class label`).
    fn curves(
        &self,
        label: &str,
        colour: usize,
        marker: Marker,
        f: &dyn Fn(usize) -> f64,
    ) -> Vec<Curve> {
        let all: Vec<f64> = std::iter::once(f64::NAN)
            .chain((0..self.r.passes.len()).map(f))
            .collect();
        let Some(traffic) = self.r.traffic.as_ref().filter(|t| t.classes.len() > 1) else {
            return vec![Curve::line(label, all, colour)];
        };
        (0..traffic.classes.len())
            .map(|c| Curve {
                label: format!("{} {label}", traffic.classes[c].name),
                values: all
                    .iter()
                    .enumerate()
                    .map(|(k, &v)| {
                        let own = k > 0 && traffic.sequence[k - 1].class == c;
                        if own { v } else { f64::NAN }
                    })
                    .collect(),
                // class colours after black (the lines' first colour)
                colour: c + 1,
                marker,
            })
            .collect()
    }
}

/// `metrics.svg` of `r`, titled with `name`.
pub fn svg(r: &MultipassResult, name: &str) -> Result<String, Error> {
    let roads: Vec<&RoadMetrics> = std::iter::once(&r.initial_metrics)
        .chain(r.metrics.iter().map(|m| &m.road))
        .collect();
    let series =
        |f: &dyn Fn(&RoadMetrics) -> f64| -> Vec<f64> { roads.iter().map(|m| f(m)).collect() };
    let lap = Lap { r };
    let mut forces = lap.curves("min", 0, Marker::Ring, &|k| r.metrics[k].contact.min);
    forces.extend(lap.curves("max", 1, Marker::Dot, &|k| r.metrics[k].contact.max));
    let mut contact = lap.curves("in contact (fraction of the lap)", 0, Marker::Dot, &|k| {
        r.passes[k].contact_fraction
    });
    contact.extend(
        lap.curves("lift-off (fraction of the ring)", 1, Marker::Ring, &|k| {
            r.metrics[k].contact.lift_off_fraction
        }),
    );
    let plot = MetricsPlot {
        title: format!("{name}: per-pass metrics"),
        panels: vec![
            Panel {
                label: "IRI [m/km]".into(),
                curves: vec![Curve::line("IRI", series(&|m| m.iri), 0)],
            },
            Panel {
                label: "RMS roughness [mm]".into(),
                curves: vec![Curve::line("RMS", series(&|m| 1e3 * m.rms), 0)],
            },
            // on its own axis: the mean settles by far more than the roughness grows
            Panel {
                label: "mean settlement [mm]".into(),
                curves: vec![Curve::line(
                    "mean settlement (down)",
                    series(&|m| 1e3 * m.settlement),
                    0,
                )],
            },
            Panel {
                label: "contact force [N]".into(),
                curves: forces,
            },
            Panel {
                label: "DLC [-]".into(),
                curves: lap.curves("dynamic load coefficient", 0, Marker::Dot, &|k| {
                    r.passes[k].dynamic_load_coefficient
                }),
            },
            Panel {
                label: "contact [-]".into(),
                curves: contact,
            },
        ],
    };
    Ok(plot.to_svg()?)
}
