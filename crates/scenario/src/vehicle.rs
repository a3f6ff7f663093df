//! The `vehicle` object: a quarter car or a half car, its suspensions, optional wheels and the
//! contact law, each field validated with its path.

use super::VehicleSpec;
use super::parse::{finite, join, non_negative, parse_at, positive, split_tag, unknown_kind};
use super::wheel::{RawWheel, contact, wheel};
use serde::Deserialize;
use serde_json::Value;
use washboard_error::ScenarioError;
use washboard_vehicle::{Axle, HalfCar, QuarterCar, Suspension, Wheel};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSuspension {
    stiffness: f64,
    damping: f64,
    #[serde(default)]
    bilinear: f64,
    #[serde(default)]
    friction: f64,
    #[serde(default)]
    cubic_stiffness: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawQuarterCar {
    mass: f64,
    suspension: RawSuspension,
    #[serde(default)]
    contact_length: f64,
    #[serde(default)]
    wheel: Option<RawWheel>,
    #[serde(default)]
    contact: Option<String>,
    #[serde(default)]
    contact_model: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAxle {
    distance: f64,
    suspension: RawSuspension,
    #[serde(default)]
    wheel: Option<RawWheel>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawHalfCar {
    mass: f64,
    inertia: f64,
    front: RawAxle,
    rear: RawAxle,
    #[serde(default)]
    contact_length: f64,
    #[serde(default)]
    contact: Option<String>,
    #[serde(default)]
    contact_model: Option<String>,
}

/// The rigid wheel of this release is the quarter car's: a half car keeps the patch.
fn half_car_contact_model(raw: &RawHalfCar) -> Result<(), ScenarioError> {
    if let Some(model) = raw.contact_model.as_deref().filter(|m| *m != "patch") {
        return Err(ScenarioError::new(
            "vehicle.contact_model",
            format!(
                "a half car has the patch contact only (\"{model}\" is the quarter car's in this release)"
            ),
        ));
    }
    for (axle, path) in [
        (&raw.front, "vehicle.front.wheel.radius"),
        (&raw.rear, "vehicle.rear.wheel.radius"),
    ] {
        if axle.wheel.as_ref().is_some_and(|w| w.radius.is_some()) {
            return Err(ScenarioError::new(
                path,
                "a half car has the patch contact only: the rigid wheel (and its radius) is the quarter car's in this release",
            ));
        }
    }
    Ok(())
}

fn suspension(raw: RawSuspension, path: &str) -> Result<Suspension, ScenarioError> {
    positive(&join(path, "stiffness"), raw.stiffness)?;
    non_negative(&join(path, "damping"), raw.damping)?;
    finite(&join(path, "bilinear"), raw.bilinear)?;
    if raw.bilinear.abs() > 1.0 {
        return Err(ScenarioError::new(
            join(path, "bilinear"),
            format!(
                "must lie in [-1, 1] (a damper that never pushes the wrong way), got {}",
                raw.bilinear
            ),
        ));
    }
    non_negative(&join(path, "friction"), raw.friction)?;
    non_negative(&join(path, "cubic_stiffness"), raw.cubic_stiffness)?;
    Ok(Suspension {
        stiffness: raw.stiffness,
        damping: raw.damping,
        bilinear: raw.bilinear,
        friction: raw.friction,
        cubic_stiffness: raw.cubic_stiffness,
    })
}

/// Parses and validates the `vehicle` object (`type` `quarter_car` or `half_car`).
pub(super) fn vehicle(value: Value) -> Result<VehicleSpec, ScenarioError> {
    let (kind, rest) = split_tag(value, "vehicle", "type")?;
    match kind.as_str() {
        "quarter_car" => {
            let raw: RawQuarterCar = parse_at(rest, "vehicle")?;
            positive("vehicle.mass", raw.mass)?;
            non_negative("vehicle.contact_length", raw.contact_length)?;
            let rigid_wheel = super::wheel::contact_model(
                raw.contact_model,
                raw.wheel.as_ref().and_then(|w| w.radius),
                raw.contact_length,
                raw.wheel.is_some(),
            )?;
            Ok(VehicleSpec::QuarterCar {
                rigid_wheel,
                car: QuarterCar {
                    mass: raw.mass,
                    suspension: suspension(raw.suspension, "vehicle.suspension")?,
                },
                contact_length: raw.contact_length,
                wheel: raw.wheel.map(|w| wheel(w, "vehicle.wheel")).transpose()?,
                contact: contact(raw.contact)?,
            })
        }
        "half_car" => {
            let raw: RawHalfCar = parse_at(rest, "vehicle")?;
            half_car_contact_model(&raw)?;
            positive("vehicle.mass", raw.mass)?;
            non_negative("vehicle.inertia", raw.inertia)?;
            non_negative("vehicle.contact_length", raw.contact_length)?;
            let axle = |raw: RawAxle, path: &str| -> Result<(Axle, Option<Wheel>), ScenarioError> {
                positive(&join(path, "distance"), raw.distance)?;
                let w = raw
                    .wheel
                    .map(|w| wheel(w, &join(path, "wheel")))
                    .transpose()?;
                Ok((
                    Axle {
                        distance: raw.distance,
                        suspension: suspension(raw.suspension, &join(path, "suspension"))?,
                    },
                    w,
                ))
            };
            let (front, front_wheel) = axle(raw.front, "vehicle.front")?;
            let (rear, rear_wheel) = axle(raw.rear, "vehicle.rear")?;
            let wheels = match (front_wheel, rear_wheel) {
                (Some(f), Some(r)) => Some([f, r]),
                (None, None) => None,
                (Some(_), None) => {
                    return Err(ScenarioError::new(
                        "vehicle.rear.wheel",
                        "missing: a half car has a wheel on both axles or on neither",
                    ));
                }
                (None, Some(_)) => {
                    return Err(ScenarioError::new(
                        "vehicle.front.wheel",
                        "missing: a half car has a wheel on both axles or on neither",
                    ));
                }
            };
            Ok(VehicleSpec::HalfCar {
                car: HalfCar {
                    mass: raw.mass,
                    inertia: raw.inertia,
                    front,
                    rear,
                },
                contact_length: raw.contact_length,
                wheels,
                contact: contact(raw.contact)?,
            })
        }
        other => Err(unknown_kind(
            "vehicle",
            "type",
            other,
            &["quarter_car", "half_car"],
        )),
    }
}
