//! Mixed traffic (`traffic`): vehicle classes with shares and speeds, in place of the top-level
//! `vehicle` and `speed` of a `multipass` study.
//!
//! ```json
//! "traffic": { "seed": 7, "order": "random",
//!   "classes": [
//!     { "name": "car",   "share": 0.9, "vehicle": { ... }, "speed": 22.0 },
//!     { "name": "truck", "share": 0.1, "vehicle": { ... },
//!       "speed": { "distribution": "normal", "mean": 18, "std": 2, "min": 12, "max": 24 } } ] }
//! ```
//!
//! - `seed` (default 0): the seed of the draws (ChaCha8, see `washboard_plan::traffic`);
//! - `order`: `random` (default: each pass draws its class by share) or `cyclic` (the classes
//!   dealt in a fixed repeating pattern that realises the shares as closely as possible);
//! - per class: `name` (unique, non-empty, no `,` `"` or control characters: it is a CSV cell),
//!   `share` (> 0; the shares sum to 1 within 1e-9), `vehicle` (the schema of the top-level
//!   `vehicle`) and `speed` [m/s]: a number, `{"distribution": "uniform", "min", "max"}` or
//!   `{"distribution": "normal", "mean", "std", "min", "max"}` (a normal truncated to
//!   [min, max] by rejection).
//!
//! Errors name the field (`traffic.classes[1].speed.min: ...`).

use super::VehicleSpec;
use super::parse::{finite, join, parse_at, positive, split_tag, unknown_kind, vehicle};
use serde::Deserialize;
use serde_json::Value;
use washboard_error::ScenarioError;

/// Largest distance of the shares' sum from 1.
pub const SHARE_SUM_TOL: f64 = 1e-9;

/// Smallest probability the truncation interval of a normal speed may hold: rejection then
/// needs at most 1/P = 1000 draws per accepted speed on average.
pub const MIN_TRUNCATED_MASS: f64 = 1e-3;

/// The traffic of a multipass study.
#[derive(Debug, Clone, PartialEq)]
pub struct TrafficSpec {
    /// Seed of the class and speed draws.
    pub seed: u64,
    /// How the classes follow each other.
    pub order: TrafficOrder,
    /// The classes (at least one), in the scenario's order.
    pub classes: Vec<VehicleClass>,
}

/// How the classes follow each other over the passes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrafficOrder {
    /// Each pass draws its class with probability equal to the share.
    Random,
    /// A fixed repeating pattern (largest deficit first, see `washboard_plan::traffic`).
    Cyclic,
}

impl TrafficOrder {
    /// The name as written in scenarios.
    pub fn name(self) -> &'static str {
        match self {
            TrafficOrder::Random => "random",
            TrafficOrder::Cyclic => "cyclic",
        }
    }
}

/// The most classes a traffic may hold: 256 (`check` plans each class as a vehicle of its own,
/// a second or so per 256 classes).
pub const MAX_CLASSES: usize = 256;

/// One vehicle class of the traffic.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleClass {
    /// Its name (unique in the traffic; a CSV cell).
    pub name: String,
    /// Its share of the passes (> 0).
    pub share: f64,
    /// The vehicle.
    pub vehicle: VehicleSpec,
    /// Its speed.
    pub speed: SpeedSpec,
    /// Its own traction coefficient τ [-] for `deformation.transport` (`None`: the transport's
    /// `traction`): a driven class (τ > 0) beside towed ones.
    pub traction: Option<f64>,
}

/// The speed of a class [m/s].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpeedSpec {
    /// Every vehicle of the class at this speed.
    Fixed(f64),
    /// Uniform on [min, max].
    Uniform {
        /// Lower bound [m/s] (> 0).
        min: f64,
        /// Upper bound [m/s] (≥ min).
        max: f64,
    },
    /// Normal N(mean, std²) truncated to [min, max] (by rejection).
    Normal {
        /// Mean of the untruncated normal [m/s].
        mean: f64,
        /// Standard deviation of the untruncated normal [m/s] (> 0).
        std: f64,
        /// Lower bound [m/s] (> 0).
        min: f64,
        /// Upper bound [m/s] (> min).
        max: f64,
    },
}

impl SpeedSpec {
    /// Slowest possible speed [m/s].
    pub fn min(&self) -> f64 {
        match *self {
            SpeedSpec::Fixed(v) => v,
            SpeedSpec::Uniform { min, .. } | SpeedSpec::Normal { min, .. } => min,
        }
    }

    /// Fastest possible speed [m/s].
    pub fn max(&self) -> f64 {
        match *self {
            SpeedSpec::Fixed(v) => v,
            SpeedSpec::Uniform { max, .. } | SpeedSpec::Normal { max, .. } => max,
        }
    }

    /// The class's reference speed [m/s]: the fixed speed, the uniform's midpoint, or the
    /// normal's mean clamped to [min, max] (used for the dimensionless groups).
    pub fn reference(&self) -> f64 {
        match *self {
            SpeedSpec::Fixed(v) => v,
            SpeedSpec::Uniform { min, max } => 0.5 * (min + max),
            SpeedSpec::Normal { mean, min, max, .. } => mean.clamp(min, max),
        }
    }

    /// True for a fixed speed (one passage configuration for the class).
    pub fn is_fixed(&self) -> bool {
        matches!(self, SpeedSpec::Fixed(_))
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTraffic {
    #[serde(default)]
    seed: u64,
    order: Option<Value>,
    classes: Vec<Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawClass {
    name: String,
    share: f64,
    vehicle: Value,
    speed: Value,
    traction: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawUniform {
    min: f64,
    max: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawNormal {
    mean: f64,
    std: f64,
    min: f64,
    max: f64,
}

/// The standard normal CDF Φ(x), from the complementary error function of Numerical Recipes
/// (`erfcc`, a Chebyshev fit with fractional error below 1.2·10⁻⁷ everywhere): ample for the
/// mass check of a truncation interval.
pub fn normal_cdf(x: f64) -> f64 {
    let z = (x / std::f64::consts::SQRT_2).abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let erfc = t * poly.exp();
    if x >= 0.0 {
        1.0 - 0.5 * erfc
    } else {
        0.5 * erfc
    }
}

fn speed(value: Value, path: &str) -> Result<SpeedSpec, ScenarioError> {
    if let Value::Number(n) = &value {
        let v = n.as_f64().unwrap_or(f64::NAN);
        positive(path, v)?;
        return Ok(SpeedSpec::Fixed(v));
    }
    if !value.is_object() {
        return Err(ScenarioError::new(
            path,
            format!("must be a speed [m/s] or a distribution object, got {value}"),
        ));
    }
    let (kind, rest) = split_tag(value, path, "distribution")?;
    let bounds = |min: f64, max: f64, equal_ok: bool| -> Result<(), ScenarioError> {
        positive(&join(path, "min"), min)?;
        finite(&join(path, "max"), max)?;
        if min > max || (!equal_ok && min == max) {
            return Err(ScenarioError::new(
                join(path, "min"),
                format!(
                    "must be {} max = {max}, got {min}",
                    if equal_ok { "<=" } else { "<" }
                ),
            ));
        }
        Ok(())
    };
    match kind.as_str() {
        "uniform" => {
            let raw: RawUniform = parse_at(rest, path)?;
            bounds(raw.min, raw.max, true)?;
            Ok(SpeedSpec::Uniform {
                min: raw.min,
                max: raw.max,
            })
        }
        "normal" => {
            let raw: RawNormal = parse_at(rest, path)?;
            finite(&join(path, "mean"), raw.mean)?;
            positive(&join(path, "std"), raw.std)?;
            bounds(raw.min, raw.max, false)?;
            let mass = normal_cdf((raw.max - raw.mean) / raw.std)
                - normal_cdf((raw.min - raw.mean) / raw.std);
            if mass.is_nan() || mass < MIN_TRUNCATED_MASS {
                return Err(ScenarioError::new(
                    path,
                    format!(
                        "[min, max] = [{}, {}] holds the probability {mass:.3e} of N({}, {}²), below {MIN_TRUNCATED_MASS}: rejection would take too long; move the bounds towards the mean",
                        raw.min, raw.max, raw.mean, raw.std
                    ),
                ));
            }
            Ok(SpeedSpec::Normal {
                mean: raw.mean,
                std: raw.std,
                min: raw.min,
                max: raw.max,
            })
        }
        other => Err(unknown_kind(
            path,
            "distribution",
            other,
            &["uniform", "normal"],
        )),
    }
}

/// A class's vehicle: the top-level parser, its error paths moved under the class.
fn class_vehicle(value: Value, path: &str) -> Result<VehicleSpec, ScenarioError> {
    vehicle(value).map_err(|e| {
        let rest = e.path.strip_prefix("vehicle").unwrap_or(&e.path);
        ScenarioError::new(format!("{path}{rest}"), e.message)
    })
}

/// Parses and checks `traffic` (module docs).
pub fn parse_traffic(value: Value) -> Result<TrafficSpec, ScenarioError> {
    let raw: RawTraffic = parse_at(value, "traffic")?;
    let order = match raw.order {
        None => TrafficOrder::Random,
        Some(Value::String(s)) => match s.as_str() {
            "random" => TrafficOrder::Random,
            "cyclic" => TrafficOrder::Cyclic,
            other => {
                return Err(unknown_kind(
                    "traffic",
                    "order",
                    other,
                    &["random", "cyclic"],
                ));
            }
        },
        Some(other) => {
            return Err(ScenarioError::new(
                "traffic.order",
                format!("must be a string, got {other}"),
            ));
        }
    };
    if raw.classes.is_empty() {
        return Err(ScenarioError::new(
            "traffic.classes",
            "must hold at least one class",
        ));
    }
    if raw.classes.len() > MAX_CLASSES {
        return Err(ScenarioError::new(
            "traffic.classes",
            format!(
                "holds {} classes, at most {MAX_CLASSES} are allowed (each is planned as a vehicle of its own)",
                raw.classes.len()
            ),
        ));
    }
    let mut classes: Vec<VehicleClass> = Vec::with_capacity(raw.classes.len());
    for (i, value) in raw.classes.into_iter().enumerate() {
        let path = format!("traffic.classes[{i}]");
        let c: RawClass = parse_at(value, &path)?;
        let name_path = join(&path, "name");
        if c.name.trim().is_empty() {
            return Err(ScenarioError::new(name_path, "must not be empty"));
        }
        if c.name.contains([',', '"']) || c.name.chars().any(char::is_control) {
            return Err(ScenarioError::new(
                name_path,
                format!(
                    "must hold no `,`, `\"` or control characters (it is a CSV cell), got {:?}",
                    c.name
                ),
            ));
        }
        if let Some(j) = classes.iter().position(|other| other.name == c.name) {
            return Err(ScenarioError::new(
                name_path,
                format!("`{}` is also the name of traffic.classes[{j}]", c.name),
            ));
        }
        positive(&join(&path, "share"), c.share)?;
        if let Some(t) = c.traction
            && !t.is_finite()
        {
            return Err(ScenarioError::new(
                join(&path, "traction"),
                format!("must be finite, got {t}"),
            ));
        }
        classes.push(VehicleClass {
            name: c.name,
            share: c.share,
            vehicle: class_vehicle(c.vehicle, &join(&path, "vehicle"))?,
            speed: speed(c.speed, &join(&path, "speed"))?,
            traction: c.traction,
        });
    }
    let sum: f64 = classes.iter().map(|c| c.share).sum();
    if (sum - 1.0).abs() > SHARE_SUM_TOL {
        return Err(ScenarioError::new(
            "traffic.classes",
            format!("the shares sum to {sum}, they must sum to 1 (within {SHARE_SUM_TOL:e})"),
        ));
    }
    Ok(TrafficSpec {
        seed: raw.seed,
        order,
        classes,
    })
}

/// The scenario of one class alone: its vehicle, `speed` (the given speed, e.g. one end of
/// its range) and its own `traction` at the top level, no traffic. Every check of one vehicle runs on it, its errors
/// moved under the class with [`under_class`].
pub fn class_scenario(s: &super::Scenario, class: usize, speed: f64) -> super::Scenario {
    let mut one = s.clone();
    if let Some(t) = &s.traffic {
        one.vehicle = t.classes[class].vehicle;
        if let (Some(tau), Some(transport)) = (
            t.classes[class].traction,
            one.deposition.laws.transport.as_mut(),
        ) {
            transport.traction = tau;
        }
    }
    one.speed = speed;
    one.traffic = None;
    one
}

/// A path of a one-vehicle scenario (`vehicle.mass`, `speed`) as the path of class `class`
/// (`traffic.classes[1].vehicle.mass`, `traffic.classes[1].speed`); other paths unchanged.
pub fn class_path(path: &str, class: usize) -> String {
    let moved = ["vehicle", "speed"].iter().any(|top| {
        path == *top
            || path
                .strip_prefix(top)
                .is_some_and(|rest| rest.starts_with('.'))
    });
    if moved {
        format!("traffic.classes[{class}].{path}")
    } else {
        path.to_string()
    }
}

/// [`class_path`] of an error.
pub fn under_class(e: ScenarioError, class: usize) -> ScenarioError {
    ScenarioError::new(class_path(&e.path, class), e.message)
}

/// Runs `check` on every class alone at its slowest and its fastest speed (module docs), the
/// errors naming the class's fields; on `s` itself without traffic.
pub fn check_each_class<E>(
    s: &super::Scenario,
    check: impl Fn(&super::Scenario) -> Result<(), E>,
    move_error: impl Fn(E, usize) -> E,
) -> Result<(), E> {
    let Some(t) = &s.traffic else {
        return check(s);
    };
    for (i, class) in t.classes.iter().enumerate() {
        for v in [class.speed.min(), class.speed.max()] {
            check(&class_scenario(s, i, v)).map_err(|e| move_error(e, i))?;
        }
    }
    Ok(())
}
