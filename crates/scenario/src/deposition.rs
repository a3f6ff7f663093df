//! `deformation.load` and `deformation.decay` (how a lap's loads enter the law) and
//! `study.passes_per_vehicle` (pass scaling): their parsing, defaults and checks.
//!
//! - `deformation.load`: `"dynamic"` (the paper's: the law reads the dynamic force) or
//!   `"total"` (the whole contact force, compression positive; the road settles under it).
//!   Default `dynamic` for the `linear` law, `total` for `power`.
//! - `deformation.decay`: `{"exponent": b}`, b in (0, 1]; the n-th represented pass gets the
//!   factor `n^(b−1)`. Default none (b = 1).
//! - `study.passes_per_vehicle` M: a whole number in 1..=[`MAX_PASSES_PER_VEHICLE`]; each
//!   simulated passage stands for M identical ones. Default 1. A field of the `multipass`
//!   study only: on any other study it is an unknown field, like `study.vehicles`.

use super::parse::{join, parse_at};
use serde::Deserialize;
use serde_json::Value;
use washboard_error::ScenarioError;
pub use washboard_road::LoadBasis;

/// The largest `study.passes_per_vehicle`: the decay weight sums M terms per passage, and
/// beyond this a represented pass count is better simulated than scaled.
pub const MAX_PASSES_PER_VEHICLE: u64 = 1_000_000;

/// How the lap's loads enter the deformation law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DepositionSpec {
    /// Which force the law reads (`deformation.load`).
    pub load: LoadBasis,
    /// Decay exponent b in (0, 1] (`deformation.decay.exponent`; 1: no decay).
    pub decay: f64,
    /// Relaxation, transport and hardening (`deformation.relaxation`, `.transport`,
    /// `.hardening`; none by default).
    pub laws: super::road_laws::RoadLawsSpec,
}

impl DepositionSpec {
    /// The defaults of a law: the dynamic load for `linear`, the total load for `power`; no
    /// decay.
    pub fn default_for(power: bool) -> Self {
        Self {
            load: if power {
                LoadBasis::Total
            } else {
                LoadBasis::Dynamic
            },
            decay: 1.0,
            laws: super::road_laws::RoadLawsSpec::default(),
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDecay {
    exponent: f64,
}

/// Takes `load` and `decay` out of the `deformation` object `rest` (the law's own fields stay)
/// and checks them; `power` selects the default load basis.
pub(super) fn take(rest: &mut Value, power: bool) -> Result<DepositionSpec, ScenarioError> {
    let mut spec = DepositionSpec::default_for(power);
    let Value::Object(map) = rest else {
        return Ok(spec);
    };
    if let Some(load) = map.remove("load") {
        spec.load = match load.as_str() {
            Some("dynamic") => LoadBasis::Dynamic,
            Some("total") => LoadBasis::Total,
            _ => {
                return Err(ScenarioError::new(
                    "deformation.load",
                    format!("must be \"dynamic\" or \"total\", got {load}"),
                ));
            }
        };
    }
    if let Some(decay) = map.remove("decay") {
        let path = "deformation.decay";
        let raw: RawDecay = parse_at(decay, path)?;
        let b = raw.exponent;
        if !(b.is_finite() && b > 0.0 && b <= 1.0) {
            return Err(ScenarioError::new(
                join(path, "exponent"),
                format!("must lie in (0, 1] (1: no decay), got {b}"),
            ));
        }
        spec.decay = b;
    }
    spec.laws = super::road_laws::take(rest, spec.load == LoadBasis::Total)?;
    Ok(spec)
}

/// Reads `study.passes_per_vehicle` (absent: 1).
pub(super) fn passes_per_vehicle(value: Option<Value>) -> Result<usize, ScenarioError> {
    let Some(value) = value else {
        return Ok(1);
    };
    match value.as_u64() {
        Some(m) if (1..=MAX_PASSES_PER_VEHICLE).contains(&m) => Ok(m as usize),
        _ => Err(ScenarioError::new(
            "study.passes_per_vehicle",
            format!("must be a whole number in [1, {MAX_PASSES_PER_VEHICLE}], got {value}"),
        )),
    }
}
