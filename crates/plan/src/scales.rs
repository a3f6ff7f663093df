//! The bound on the ratio of a vehicle's time scales to the time a sample takes to pass: a rate
//! (√(k/m) or d/2m of a spring or damper on a mass) times Δx/v above [`MAX_RATE_TIMES_SAMPLE`]
//! would need more than 10⁶ steps (or exact pieces) per sample, and at extreme values (a wheel
//! mass of 5·10⁻³²⁴ kg, a tyre stiffness of 10³⁰⁸ N/m) the passage's set-up itself does not end.
//! Refused before any passage is built, naming the field that makes the rate extreme.

use washboard_error::{Error, ScenarioError};
use washboard_scenario::{Scenario, VehicleSpec};
use washboard_vehicle::{Suspension, Wheel};

/// The largest rate × Δx/v allowed: 10⁶ steps (or exact pieces) per sample [-].
pub const MAX_RATE_TIMES_SAMPLE: f64 = 1e6;

/// One rate of the vehicle: `num` (a stiffness [N/m] or damping [N s/m]) on `mass` [kg], with
/// the fields that hold them and a partner of each (another stiffness or damping, another mass
/// of the vehicle) that says which of the two is extreme.
struct Rate {
    num: (String, f64),
    mass: (String, f64),
    partner_num: f64,
    partner_mass: f64,
    damping: bool,
}

impl Rate {
    /// The rate [1/s]: √(k/m), or d/(2m) for a damper.
    fn value(&self) -> f64 {
        let r = self.num.1 / self.mass.1;
        if self.damping { 0.5 * r } else { r.sqrt() }
    }

    /// The field to blame: the one further from its partner (ratio against ratio).
    fn culprit(&self) -> &str {
        let num_off = self.num.1 / self.partner_num;
        let mass_off = self.partner_mass / self.mass.1;
        if num_off > mass_off {
            &self.num.0
        } else {
            &self.mass.0
        }
    }
}

/// The rates of one wheel `at` (`vehicle.wheel`, `vehicle.front.wheel`, …) under the
/// suspension `susp_at` on a body of `body_mass` [kg].
fn wheel_rates(
    at: &str,
    wheel: &Wheel,
    susp_at: &str,
    susp: &Suspension,
    body_mass: f64,
) -> Vec<Rate> {
    let mass = (format!("{at}.mass"), wheel.mass);
    let pair = |num: (String, f64), partner: f64, damping: bool| Rate {
        num,
        mass: mass.clone(),
        partner_num: partner,
        partner_mass: body_mass,
        damping,
    };
    let (kt, dt) = (wheel.tyre.stiffness, wheel.tyre.damping);
    vec![
        pair((format!("{at}.tyre.stiffness"), kt), susp.stiffness, false),
        pair((format!("{susp_at}.stiffness"), susp.stiffness), kt, false),
        pair((format!("{at}.tyre.damping"), dt), susp.damping, true),
        pair((format!("{susp_at}.damping"), susp.damping), dt, true),
    ]
}

/// The rates of a suspension `at` on the body mass `mass` [kg] (field `mass_at`).
fn body_rates(at: &str, susp: &Suspension, mass_at: &str, mass: f64, wheel_mass: f64) -> Vec<Rate> {
    let pair = |field: &str, value: f64, damping: bool| Rate {
        num: (format!("{at}.{field}"), value),
        mass: (mass_at.to_string(), mass),
        partner_num: 1.0,
        partner_mass: wheel_mass,
        damping,
    };
    vec![
        pair("stiffness", susp.stiffness, false),
        pair("damping", susp.damping, true),
    ]
}

/// Every rate of `vehicle`, its fields under `vehicle`.
fn rates(vehicle: &VehicleSpec) -> Vec<Rate> {
    match vehicle {
        VehicleSpec::QuarterCar { car, wheel, .. } => {
            let s = &car.suspension;
            let mut out = body_rates("vehicle.suspension", s, "vehicle.mass", car.mass, 1.0);
            if let Some(w) = wheel {
                out.extend(wheel_rates(
                    "vehicle.wheel",
                    w,
                    "vehicle.suspension",
                    s,
                    car.mass,
                ));
                for r in &mut out[..2] {
                    r.partner_mass = w.mass;
                }
            }
            out
        }
        VehicleSpec::HalfCar { car, wheels, .. } => {
            let mut out = Vec::new();
            for (i, (name, axle)) in [("front", &car.front), ("rear", &car.rear)]
                .into_iter()
                .enumerate()
            {
                let susp_at = format!("vehicle.{name}.suspension");
                let wheel_mass = wheels.as_ref().map_or(1.0, |w| w[i].mass);
                out.extend(body_rates(
                    &susp_at,
                    &axle.suspension,
                    "vehicle.mass",
                    car.mass,
                    wheel_mass,
                ));
                if let Some(w) = wheels {
                    let at = format!("vehicle.{name}.wheel");
                    out.extend(wheel_rates(
                        &at,
                        &w[i],
                        &susp_at,
                        &axle.suspension,
                        car.mass,
                    ));
                }
            }
            out
        }
    }
}

/// Refuses a vehicle of `s` whose fastest rate times the time a sample takes at `speed` [m/s]
/// exceeds [`MAX_RATE_TIMES_SAMPLE`] (or is not a number), naming the field that makes it so.
pub fn check(s: &Scenario, speed: f64) -> Result<(), Error> {
    let sample_time = s.road.spacing() / speed;
    for rate in rates(&s.vehicle) {
        let value = rate.value();
        let steps = value * sample_time;
        if value > 0.0 && (steps.is_nan() || steps > MAX_RATE_TIMES_SAMPLE) {
            let field = rate.culprit().to_string();
            let what = if rate.damping { "d/(2m)" } else { "√(k/m)" };
            return Err(Error::Invalid(ScenarioError::new(
                field,
                format!(
                    "too extreme against the time a sample takes to pass: {} on {} = {:e} kg gives a rate {what} = {value:e} 1/s, {steps:e} per sample time Δx/v = {sample_time:e} s (at most {MAX_RATE_TIMES_SAMPLE:e}: more would need that many steps per sample)",
                    rate.num.0, rate.mass.0, rate.mass.1
                ),
            )));
        }
    }
    Ok(())
}
