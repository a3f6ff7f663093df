//! The multipass study's stop conditions (`study.stop`) and road snapshots
//! (`study.snapshot_every`).
//!
//! `study.stop` is an object with any of:
//! - `amplitude_ratio` r > 0, r ≠ 1: the base harmonic's amplitude over its initial one has
//!   reached r (≥ r for r > 1: growth; ≤ r for r < 1: decay);
//! - `iri` x > 0 [m/km]: the road's IRI has reached x (≥ x);
//! - `lift_off_fraction` f in (0, 1]: at least the fraction f of the samples saw a negative
//!   contact force in the pass.
//!
//! The run ends after the first vehicle whose pass crosses one of them (checked in the order
//! above). `study.snapshot_every` s ≥ 1 writes the road after every s-th vehicle (and the
//! initial road) to `roads.csv`.

use super::{count, join, parse_at, positive};
use serde::Deserialize;
use serde_json::Value;
use washboard_error::ScenarioError;

/// The stop conditions of a multipass study (all `None`: run all vehicles).
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StopSpec {
    /// Stop when the base amplitude ratio A₁(k)/A₁(0) reaches this [-].
    pub amplitude_ratio: Option<f64>,
    /// Stop when the IRI reaches this [m/km].
    pub iri: Option<f64>,
    /// Stop when this fraction of the samples lifts off in one pass [-].
    pub lift_off_fraction: Option<f64>,
}

impl StopSpec {
    /// True when no condition is set.
    pub fn is_empty(&self) -> bool {
        self.amplitude_ratio.is_none() && self.iri.is_none() && self.lift_off_fraction.is_none()
    }
}

/// Parses and checks `study.stop` (`None`: absent).
pub fn parse_stop(value: Option<Value>) -> Result<StopSpec, ScenarioError> {
    let path = "study.stop";
    let Some(value) = value else {
        return Ok(StopSpec::default());
    };
    let stop: StopSpec = parse_at(value, path)?;
    if stop.is_empty() {
        return Err(ScenarioError::new(
            path,
            "give at least one of amplitude_ratio, iri, lift_off_fraction (or leave stop out)",
        ));
    }
    if let Some(r) = stop.amplitude_ratio {
        let at = join(path, "amplitude_ratio");
        positive(&at, r)?;
        if r == 1.0 {
            return Err(ScenarioError::new(
                at,
                "must differ from 1 (the initial road already has ratio 1)",
            ));
        }
    }
    if let Some(x) = stop.iri {
        positive(&join(path, "iri"), x)?;
    }
    if let Some(f) = stop.lift_off_fraction {
        let at = join(path, "lift_off_fraction");
        positive(&at, f)?;
        if f > 1.0 {
            return Err(ScenarioError::new(at, format!("must be <= 1, got {f}")));
        }
    }
    Ok(stop)
}

/// Checks `study.snapshot_every` (1 ..= 100 000).
pub fn check_snapshot_every(every: Option<usize>) -> Result<(), ScenarioError> {
    match every {
        Some(s) => count("study.snapshot_every", s, 1, 100_000),
        None => Ok(()),
    }
}
