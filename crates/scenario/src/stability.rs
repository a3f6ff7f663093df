//! The `stability` study's inputs: the speeds it scans and the road modes it scans them over.
//!
//! ```json
//! "study": { "type": "stability",
//!            "speed": { "from": 0.5, "to": 20, "n": 100 },
//!            "wavelengths": { "from": 0.2, "to": 10, "n": 200 } }
//! ```
//!
//! `speed` [m/s]: `n` evenly spaced speeds from `from` > 0 to `to` > `from`. `wavelengths` [m]
//! (optional): `n` wavelengths spaced evenly in their logarithm from `from` > 0 to `to` >
//! `from`; without it the study scans the ring's modes (wavelengths L/j for j = 1..=N/2).

use crate::parse::{count, parse_at};
use serde::Deserialize;
use serde_json::Value;
use washboard_error::ScenarioError;

/// Most speeds a stability study scans.
pub const MAX_SPEEDS: usize = 10_000;
/// Most wavelengths of a stability study's band.
pub const MAX_WAVELENGTHS: usize = 100_000;

/// `n` values from `from` to `to` (inclusive): speeds [m/s] or wavelengths [m].
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Range {
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values (≥ 2).
    pub n: usize,
}

impl Range {
    /// The `n` evenly spaced values (the last one `to` exactly).
    pub fn linear(&self) -> Vec<f64> {
        let step = (self.to - self.from) / (self.n - 1) as f64;
        (0..self.n)
            .map(|i| {
                if i + 1 == self.n {
                    self.to
                } else {
                    self.from + step * i as f64
                }
            })
            .collect()
    }

    /// The `n` values evenly spaced in their logarithm (the ends exactly `from` and `to`).
    pub fn geometric(&self) -> Vec<f64> {
        let ratio = (self.to / self.from).ln() / (self.n - 1) as f64;
        (0..self.n)
            .map(|i| match i {
                0 => self.from,
                i if i + 1 == self.n => self.to,
                i => self.from * (ratio * i as f64).exp(),
            })
            .collect()
    }
}

/// The `stability` study's inputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StabilitySpec {
    /// The speeds scanned [m/s] (every traffic class drives at each of them).
    pub speed: Range,
    /// The wavelengths scanned [m] (`None`: the ring's modes L/j, j = 1..=N/2).
    pub wavelengths: Option<Range>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStability {
    speed: Value,
    wavelengths: Option<Value>,
}

/// Parses and checks `study` of type `stability` (without its `type`).
pub(crate) fn parse(rest: Value) -> Result<StabilitySpec, ScenarioError> {
    let raw: RawStability = parse_at(rest, "study")?;
    let speed = range(raw.speed, "study.speed", MAX_SPEEDS)?;
    let wavelengths = raw
        .wavelengths
        .map(|w| range(w, "study.wavelengths", MAX_WAVELENGTHS))
        .transpose()?;
    Ok(StabilitySpec { speed, wavelengths })
}

fn range(value: Value, path: &str, max: usize) -> Result<Range, ScenarioError> {
    let r: Range = parse_at(value, path)?;
    if !(r.from.is_finite() && r.from > 0.0) {
        return Err(ScenarioError::new(
            format!("{path}.from"),
            format!("must be finite and > 0, got {}", r.from),
        ));
    }
    if !(r.to.is_finite() && r.to > r.from) {
        return Err(ScenarioError::new(
            format!("{path}.to"),
            format!("must be finite and > from ({}), got {}", r.from, r.to),
        ));
    }
    count(&format!("{path}.n"), r.n, 2, max)?;
    Ok(r)
}
