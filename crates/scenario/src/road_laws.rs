//! The road's own laws besides the vertical deformation: `deformation.relaxation`,
//! `deformation.transport` and `deformation.hardening`. All optional: absent, the
//! road is what the vertical law leaves (every earlier scenario unchanged).
//!
//! - `relaxation`: `{"diffusivity": D [m² per pass], "per_second": D_t [m²/s], "interval": Δt
//!   [s] or "flow": q [vehicles per hour], "repose_angle": θ_r [°]}` — after each pass every ring
//!   mode is multiplied by `exp(−(D + D_t·Δt)k²)` (Δt the time between two vehicles, `3600/q`
//!   for a flow; needed with `per_second` and only there), then with `repose_angle` no slope is
//!   left steeper than `tan θ_r`.
//! - `transport`: `{"coefficient": κ [m²/N per pass], "rolling_resistance": C_rr [-],
//!   "traction": τ [-]}` — the Exner law `Δu = −∂(κ(C_rr − τ)N_c)/∂x` on the
//!   compression-positive load N_c. A traffic class may set its own τ (`traffic.classes[i].traction`).
//! - `hardening`: `{"settlement_scale": s₀ [m], "exponent": β [-]}` — the vertical law's factor
//!   of sample i becomes `(1 + S_i/s₀)^(−β)`, S_i its accumulated downward settlement; only with
//!   `deformation.load = "total"` (a dynamic load has no settlement to accumulate).

use super::parse::{join, parse_at};
use serde::Deserialize;
use serde_json::Value;
use washboard_error::ScenarioError;

/// `deformation.relaxation`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RelaxationSpec {
    /// Diffusivity per pass D [m²] (≥ 0; default 0).
    pub diffusivity: f64,
    /// Diffusivity rate D_t [m²/s] (≥ 0; default 0).
    pub per_second: f64,
    /// Time between two vehicles Δt [s] (> 0; needed with `per_second`; default 0).
    pub interval: f64,
    /// Angle of repose θ_r [°] in (0, 90), if any.
    pub repose_angle: Option<f64>,
}

impl RelaxationSpec {
    /// The diffusivity of one pass, `D + D_t·Δt` [m²].
    pub fn per_pass(&self) -> f64 {
        self.diffusivity + self.per_second * self.interval
    }

    /// The slope limit `tan θ_r` [-], if any.
    pub fn tan_repose(&self) -> Option<f64> {
        self.repose_angle.map(|deg| deg.to_radians().tan())
    }
}

/// `deformation.transport`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransportSpec {
    /// Mobility κ [m²/N per pass] (≥ 0).
    pub coefficient: f64,
    /// Rolling-resistance coefficient C_rr [-] (≥ 0; default 0).
    pub rolling_resistance: f64,
    /// Traction coefficient τ [-] (finite; default 0).
    pub traction: f64,
}

/// `deformation.hardening`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HardeningSpec {
    /// Settlement scale s₀ [m] (> 0).
    pub settlement_scale: f64,
    /// Exponent β [-] (≥ 0).
    pub exponent: f64,
}

/// The road laws of a scenario (all `None`: none).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RoadLawsSpec {
    /// Relaxation and slope limit.
    pub relaxation: Option<RelaxationSpec>,
    /// Exner transport.
    pub transport: Option<TransportSpec>,
    /// Local hardening.
    pub hardening: Option<HardeningSpec>,
}

impl RoadLawsSpec {
    /// True when no law is set.
    pub fn is_none(&self) -> bool {
        *self == Self::default()
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRelaxation {
    #[serde(default)]
    diffusivity: f64,
    #[serde(default)]
    per_second: f64,
    interval: Option<f64>,
    flow: Option<f64>,
    repose_angle: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTransport {
    coefficient: f64,
    #[serde(default)]
    rolling_resistance: f64,
    #[serde(default)]
    traction: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawHardening {
    settlement_scale: f64,
    exponent: f64,
}

fn non_negative(path: &str, field: &str, value: f64) -> Result<(), ScenarioError> {
    if value.is_finite() && value >= 0.0 {
        return Ok(());
    }
    Err(ScenarioError::new(
        join(path, field),
        format!("must be ≥ 0, got {value}"),
    ))
}

fn relaxation(value: Value) -> Result<RelaxationSpec, ScenarioError> {
    let path = "deformation.relaxation";
    let raw: RawRelaxation = parse_at(value, path)?;
    non_negative(path, "diffusivity", raw.diffusivity)?;
    non_negative(path, "per_second", raw.per_second)?;
    if let Some(dt) = raw.interval
        && !(dt.is_finite() && dt > 0.0)
    {
        return Err(ScenarioError::new(
            join(path, "interval"),
            format!("must be > 0 (the time between two vehicles, s), got {dt}"),
        ));
    }
    let interval = match (raw.interval, raw.flow) {
        (Some(_), Some(_)) => {
            return Err(ScenarioError::new(
                join(path, "flow"),
                "give the time between two vehicles either as interval [s] or as flow [vehicles per hour], not both",
            ));
        }
        (None, Some(q)) if !(q.is_finite() && q > 0.0) => {
            return Err(ScenarioError::new(
                join(path, "flow"),
                format!("must be > 0 (vehicles per hour), got {q}"),
            ));
        }
        (None, Some(q)) => Some(3600.0 / q),
        (dt, None) => dt,
    };
    if raw.per_second > 0.0 && interval.is_none() {
        return Err(ScenarioError::new(
            join(path, "interval"),
            "needed with per_second: the time between two vehicles over which the road relaxes at per_second, as interval [s] or flow [vehicles per hour]",
        ));
    }
    if let Some(theta) = raw.repose_angle
        && !(theta.is_finite() && theta > 0.0 && theta < 90.0)
    {
        return Err(ScenarioError::new(
            join(path, "repose_angle"),
            format!("must lie in (0, 90) degrees, got {theta}"),
        ));
    }
    Ok(RelaxationSpec {
        diffusivity: raw.diffusivity,
        per_second: raw.per_second,
        interval: interval.unwrap_or(0.0),
        repose_angle: raw.repose_angle,
    })
}

fn transport(value: Value) -> Result<TransportSpec, ScenarioError> {
    let path = "deformation.transport";
    let raw: RawTransport = parse_at(value, path)?;
    non_negative(path, "coefficient", raw.coefficient)?;
    non_negative(path, "rolling_resistance", raw.rolling_resistance)?;
    if !raw.traction.is_finite() {
        return Err(ScenarioError::new(
            join(path, "traction"),
            format!("must be a finite number, got {}", raw.traction),
        ));
    }
    let product = raw.coefficient * (raw.rolling_resistance - raw.traction);
    if !product.is_finite() {
        return Err(ScenarioError::new(
            join(path, "coefficient"),
            format!("times (rolling_resistance - traction) must be finite, got {product}"),
        ));
    }
    Ok(TransportSpec {
        coefficient: raw.coefficient,
        rolling_resistance: raw.rolling_resistance,
        traction: raw.traction,
    })
}

fn hardening(value: Value) -> Result<HardeningSpec, ScenarioError> {
    let path = "deformation.hardening";
    let raw: RawHardening = parse_at(value, path)?;
    let s0 = raw.settlement_scale;
    if !(s0.is_finite() && s0 > 0.0) {
        return Err(ScenarioError::new(
            join(path, "settlement_scale"),
            format!("must be > 0, got {s0}"),
        ));
    }
    non_negative(path, "exponent", raw.exponent)?;
    Ok(HardeningSpec {
        settlement_scale: s0,
        exponent: raw.exponent,
    })
}

/// Takes `relaxation`, `transport` and `hardening` out of the `deformation` object `rest` and
/// checks them; `total` says whether the law reads the total load (hardening needs it).
pub(super) fn take(rest: &mut Value, total: bool) -> Result<RoadLawsSpec, ScenarioError> {
    let Value::Object(map) = rest else {
        return Ok(RoadLawsSpec::default());
    };
    let mut laws = RoadLawsSpec::default();
    if let Some(v) = map.remove("relaxation") {
        laws.relaxation = Some(relaxation(v)?);
    }
    if let Some(v) = map.remove("transport") {
        laws.transport = Some(transport(v)?);
    }
    if let Some(v) = map.remove("hardening") {
        if !total {
            return Err(ScenarioError::new(
                "deformation.hardening",
                "needs deformation.load = \"total\": the settlement S_i it accumulates is the total load's (a dynamic load has no static settlement)",
            ));
        }
        laws.hardening = Some(hardening(v)?);
    }
    Ok(laws)
}
