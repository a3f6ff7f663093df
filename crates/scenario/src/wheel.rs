//! The wheel and contact fields of a vehicle: `vehicle.wheel` (quarter car) or
//! `vehicle.front.wheel` / `vehicle.rear.wheel` (half car, both or neither) as
//! `{"mass": m_u, "tyre": {"stiffness": c_t, "damping": d_t}}` (kg, N/m, N s/m; `damping`
//! default 0), and `vehicle.contact`: `"unilateral"` (default) or `"bilateral"`.

use super::parse::{join, non_negative, positive};
use serde::Deserialize;
use washboard_error::ScenarioError;
use washboard_vehicle::{ContactLaw, Tyre, Wheel};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawTyre {
    stiffness: f64,
    #[serde(default)]
    damping: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawWheel {
    mass: f64,
    tyre: RawTyre,
    /// The rigid wheel's radius R [m] (`contact_model: "rigid_wheel"` only).
    pub(super) radius: Option<f64>,
}

/// A wheel at `path` (`vehicle.wheel`, `vehicle.front.wheel`): mass and tyre stiffness > 0,
/// tyre damping ≥ 0.
pub(super) fn wheel(raw: RawWheel, path: &str) -> Result<Wheel, ScenarioError> {
    positive(&join(path, "mass"), raw.mass)?;
    let tyre = join(path, "tyre");
    positive(&join(&tyre, "stiffness"), raw.tyre.stiffness)?;
    non_negative(&join(&tyre, "damping"), raw.tyre.damping)?;
    Ok(Wheel {
        mass: raw.mass,
        tyre: Tyre {
            stiffness: raw.tyre.stiffness,
            damping: raw.tyre.damping,
        },
    })
}

/// `vehicle.contact_model` with the wheel's `radius`: `"patch"` (default: the uniform patch of
/// `contact_length`) or `"rigid_wheel"` (a disc of radius R rolling on the road's envelope,
/// point contact: `contact_length` 0). Returns R for a rigid wheel. A radius without
/// `rigid_wheel`, a rigid wheel without one, or with a patch, is an error naming the field.
pub(super) fn contact_model(
    raw: Option<String>,
    radius: Option<f64>,
    contact_length: f64,
    has_wheel: bool,
) -> Result<Option<f64>, ScenarioError> {
    match raw.as_deref() {
        None | Some("patch") => match radius {
            Some(_) => Err(ScenarioError::new(
                "vehicle.wheel.radius",
                "only used with \"contact_model\": \"rigid_wheel\" (the default patch model has no radius)",
            )),
            None => Ok(None),
        },
        Some("rigid_wheel") => {
            if !has_wheel {
                return Err(ScenarioError::new(
                    "vehicle.contact_model",
                    "\"rigid_wheel\" needs a wheel: add vehicle.wheel with its radius",
                ));
            }
            let Some(r) = radius else {
                return Err(ScenarioError::new(
                    "vehicle.wheel.radius",
                    "missing: \"contact_model\": \"rigid_wheel\" needs the wheel's radius [m]",
                ));
            };
            positive("vehicle.wheel.radius", r)?;
            if contact_length != 0.0 {
                return Err(ScenarioError::new(
                    "vehicle.contact_length",
                    format!(
                        "a rigid wheel touches the road at a point: must be 0 with \"contact_model\": \"rigid_wheel\", got {contact_length}"
                    ),
                ));
            }
            Ok(Some(r))
        }
        Some(other) => Err(ScenarioError::new(
            "vehicle.contact_model",
            format!("must be \"patch\" or \"rigid_wheel\", got \"{other}\""),
        )),
    }
}

/// `vehicle.contact`: "unilateral" (default) or "bilateral".
pub(super) fn contact(raw: Option<String>) -> Result<ContactLaw, ScenarioError> {
    match raw.as_deref() {
        None | Some("unilateral") => Ok(ContactLaw::Unilateral),
        Some("bilateral") => Ok(ContactLaw::Bilateral),
        Some(other) => Err(ScenarioError::new(
            "vehicle.contact",
            format!("must be \"unilateral\" or \"bilateral\", got \"{other}\""),
        )),
    }
}

#[cfg(test)]
mod tests {
    use crate::from_value;
    use serde_json::{Value, json};

    fn quarter() -> Value {
        json!({
            "vehicle": { "type": "quarter_car", "mass": 400.0,
                "suspension": { "stiffness": 2.0e4, "damping": 1.5e3 },
                "wheel": { "mass": 40.0, "tyre": { "stiffness": 2.0e5 } } },
            "road": { "profile": { "type": "harmonic", "wavelength": 2.0, "amplitude": 0.003 },
                      "ring_wavelengths": 4, "samples_per_wavelength": 64 },
            "speed": 15.0,
            "deformation": { "law": "linear", "p": 1e-6 },
            "study": { "type": "multipass", "vehicles": 2, "harmonics": 4 }
        })
    }

    fn path_of(v: Value) -> String {
        from_value(v, "x").unwrap_err().path
    }

    #[test]
    fn a_wheel_and_the_contact_law_are_read_with_their_defaults() {
        let s = from_value(quarter(), "x").unwrap();
        assert!(s.vehicle.has_wheels());
        assert_eq!(
            s.vehicle.contact(),
            washboard_vehicle::ContactLaw::Unilateral
        );
        assert_eq!(s.vehicle.mass(), 440.0);
        let mut v = quarter();
        v["vehicle"]["contact"] = json!("bilateral");
        let s = from_value(v, "x").unwrap();
        assert_eq!(
            s.vehicle.contact(),
            washboard_vehicle::ContactLaw::Bilateral
        );
    }

    #[test]
    fn bad_wheels_and_contact_laws_name_their_field() {
        let cases: [(&str, Value, &str); 5] = [
            ("vehicle.wheel.mass", json!(0.0), "vehicle.wheel.mass"),
            (
                "vehicle.wheel.tyre.stiffness",
                json!(-1.0),
                "vehicle.wheel.tyre.stiffness",
            ),
            (
                "vehicle.wheel.tyre.damping",
                json!(-1.0),
                "vehicle.wheel.tyre.damping",
            ),
            ("vehicle.contact", json!("glued"), "vehicle.contact"),
            (
                "vehicle.wheel.tyre.stifness",
                json!(1.0),
                "vehicle.wheel.tyre.stifness",
            ),
        ];
        for (at, value, expect) in cases {
            let mut v = quarter();
            let keys: Vec<&str> = at.split('.').collect();
            let mut node = &mut v;
            for k in &keys[..keys.len() - 1] {
                node = &mut node[*k];
            }
            node[keys[keys.len() - 1]] = value;
            assert_eq!(path_of(v), expect, "{at}");
        }
    }

    #[test]
    fn a_half_car_has_wheels_on_both_axles_or_none() {
        let axle = |d: f64, wheel: bool| {
            let mut a =
                json!({ "distance": d, "suspension": { "stiffness": 3e4, "damping": 2e3 } });
            if wheel {
                a["wheel"] = json!({ "mass": 40.0, "tyre": { "stiffness": 2e5, "damping": 50.0 } });
            }
            a
        };
        let mut v = quarter();
        v["vehicle"] = json!({ "type": "half_car", "mass": 1200.0, "inertia": 1800.0,
            "front": axle(1.1, true), "rear": axle(1.5, false) });
        assert_eq!(path_of(v.clone()), "vehicle.rear.wheel");
        v["vehicle"]["front"] = axle(1.1, false);
        v["vehicle"]["rear"] = axle(1.5, true);
        assert_eq!(path_of(v.clone()), "vehicle.front.wheel");
        v["vehicle"]["front"] = axle(1.1, true);
        let s = from_value(v, "x").unwrap();
        assert_eq!(s.vehicle.mass(), 1280.0);
    }
}
