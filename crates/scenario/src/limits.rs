//! Checks before the work of the steady-state studies (`steady_state`, `hb_validation`): the
//! axes inside the groups' domains, the dimensionless groups finite for the scenario's car and at
//! both ends of every axis (extreme values such as `friction = 1e308` would make them infinite in
//! the middle of the run: exit 2 naming the field instead), and the cost of the time-domain
//! search bounded.
//!
//! **Cost.** The steady-state search integrates up to `solver.max_laps` road periods
//! `T = 2π/(η ω0)`. An explicit integrator resolves the fastest mode of the car, whose rate is
//! at least ω0 and grows with the damping (the fast eigenvalue ≈ βω0 for β ≫ 1) and with a cubic
//! spring at the road amplitude (`ω0 √(1 + 3κ₃)`): the work is proportional to the radians of
//! that mode over all laps,
//!
//! ```text
//! W = max_laps · (2π/η) · max(1, β, √(1 + 3κ₃)).
//! ```
//!
//! DOPRI5 at the default tolerances takes about three steps per radian, so [`MAX_RADIANS`] =
//! 10⁷ is some 3·10⁷ steps, tens of seconds, per steady state (the shipped scenarios need at
//! most 1.1·10⁴; η = 0.03 at 500 laps needs 1.1·10⁵). Above it the scenario is refused (exit 2)
//! naming the field that dominates: `speed` (low η: many natural periods per lap),
//! `vehicle.suspension.damping` (a stiff car) or `vehicle.suspension.cubic_stiffness`, with the
//! estimate. `hb_validation` is checked at the worst end of its axes (lowest η, highest β).

use crate::groups::set_quarter_group;
use crate::{Axis, ProfileSpec, QuarterGroup, Scenario, StudySpec, VehicleSpec};
use washboard_error::ScenarioError;
use washboard_harmonic::{HarmonicError, QuarterCarGroups};
use washboard_road::HarmonicRoad;

/// Largest work W (radians of the fastest mode over all laps) of one steady state.
pub const MAX_RADIANS: f64 = 1e7;

/// The groups that set the cost (module docs).
#[derive(Debug, Clone, Copy)]
struct CostGroups {
    eta: f64,
    beta: f64,
    cubic: f64,
}

/// Runs the checks of the module docs on a parsed scenario.
pub fn check(s: &Scenario) -> Result<(), ScenarioError> {
    let (x, y) = match &s.study {
        StudySpec::SteadyState { .. } => (None, None),
        StudySpec::HbValidation { x, y, .. } => {
            quarter_axis(x, "study.x")?;
            quarter_axis(y, "study.y")?;
            (Some(x), Some(y))
        }
        _ => return Ok(()),
    };
    let (VehicleSpec::QuarterCar { car, .. }, ProfileSpec::Harmonic { amplitude, .. }) =
        (&s.vehicle, &s.road.profile)
    else {
        return Ok(()); // the combination checks reject these
    };
    // The groups must exist (finite, in their domains) for the scenario's car and at both ends
    // of every axis: extreme values that would make them NaN or infinite are bad input here,
    // not a failure in the middle of the run.
    let wavenumber = s.road.wavenumber();
    QuarterCarGroups::from_physical(car, s.speed, wavenumber, *amplitude)
        .map_err(|e| ScenarioError::new(group_field(&e), e.to_string()))?;
    let road = HarmonicRoad {
        amplitude: *amplitude,
        wavelength: s.road.profile.wavelength(),
        phase: 0.0,
    };
    for (axis, path) in [(x, "study.x"), (y, "study.y")] {
        let Some(axis) = axis else { continue };
        for (value, end) in [(axis.from, "from"), (axis.to, "to")] {
            let (mut c, mut v) = (*car, s.speed);
            let at = format!("{path}.{end}");
            set_quarter_group(&mut c, &mut v, &road, axis.group, value)
                .map_err(|e| ScenarioError::new(at.clone(), e.to_string()))?;
            QuarterCarGroups::from_physical(&c, v, wavenumber, *amplitude)
                .map_err(|e| ScenarioError::new(at.clone(), e.to_string()))?;
        }
    }
    let susp = &car.suspension;
    let omega0 = (susp.stiffness / car.mass).sqrt();
    let mut g = CostGroups {
        eta: s.speed * s.road.wavenumber() / omega0,
        beta: susp.damping / (car.mass * omega0),
        cubic: susp.cubic_stiffness * amplitude * amplitude / susp.stiffness,
    };
    for axis in [x, y].into_iter().flatten() {
        let (lo, hi) = (axis.from.min(axis.to), axis.from.max(axis.to));
        match axis.group {
            QuarterGroup::Eta => g.eta = lo,
            QuarterGroup::Beta => g.beta = hi,
            QuarterGroup::Zeta | QuarterGroup::R => {}
        }
    }
    let laps = s.solver.max_laps as f64;
    let per_lap = std::f64::consts::TAU / g.eta;
    let stiff = (1.0 + 3.0 * g.cubic).sqrt();
    let rate = 1f64.max(g.beta).max(stiff);
    let work = laps * per_lap * rate;
    if work.is_finite() && work <= MAX_RADIANS {
        return Ok(());
    }
    let (path, cause) = if rate == 1.0 || per_lap >= rate {
        (
            if matches!(x.map(|a| a.group), Some(QuarterGroup::Eta)) {
                "study.x.from"
            } else if matches!(y.map(|a| a.group), Some(QuarterGroup::Eta)) {
                "study.y.from"
            } else {
                "speed"
            },
            format!(
                "η = {:.3e} puts {:.3e} natural periods of the car in one road period",
                g.eta,
                per_lap / std::f64::consts::TAU
            ),
        )
    } else if g.beta >= stiff {
        (
            "vehicle.suspension.damping",
            format!(
                "β = {:.3e}: a stiff car, its fast mode decays {:.3e} times faster than it oscillates",
                g.beta, g.beta
            ),
        )
    } else {
        (
            "vehicle.suspension.cubic_stiffness",
            format!(
                "κ₃ = {:.3e} stiffens the spring {stiff:.3e}-fold at the road amplitude",
                g.cubic
            ),
        )
    };
    Err(ScenarioError::new(
        path,
        format!(
            "the steady-state search would integrate about {work:.3e} radians of the car's fastest mode (solver.max_laps = {} laps; limit {MAX_RADIANS:e}): {cause}",
            s.solver.max_laps
        ),
    ))
}

/// The scenario field behind a group that cannot be formed.
fn group_field(e: &HarmonicError) -> String {
    let name = match e {
        HarmonicError::InvalidParameter { name, .. } => *name,
        HarmonicError::NotRepresented { parameter, .. } => *parameter,
        _ => "",
    };
    match name {
        "mass" => "vehicle.mass".into(),
        "amplitude" => "road.profile.amplitude".into(),
        "eta" | "speed" => "speed".into(),
        "beta" | "damping" => "vehicle.suspension.damping".into(),
        "zeta" | "bilinear" => "vehicle.suspension.bilinear".into(),
        "r" | "friction" => "vehicle.suspension.friction".into(),
        "cubic" | "cubic_stiffness" => "vehicle.suspension.cubic_stiffness".into(),
        _ => "vehicle.suspension.stiffness".into(),
    }
}

/// The domain of a quarter-car group axis: η > 0, β ≥ 0, |ζ| ≤ 1, r ≥ 0 at both ends and at
/// every grid value as [`Axis::values`] computes it (`from + step·i` can round to 0 when the ends
/// differ by many orders of magnitude, e.g. η from 1.8e19 to 2.5).
fn quarter_axis(axis: &Axis<QuarterGroup>, path: &str) -> Result<(), ScenarioError> {
    let values = axis.values();
    let interior = values
        .iter()
        .enumerate()
        .map(|(i, &v)| (v, if i == 0 { "from" } else { "to" }));
    for (value, end) in [(axis.from, "from"), (axis.to, "to")]
        .into_iter()
        .chain(interior)
    {
        let (ok, rule) = match axis.group {
            QuarterGroup::Eta => (value > 0.0, "eta must be > 0"),
            QuarterGroup::Beta => (value >= 0.0, "beta must be >= 0"),
            QuarterGroup::Zeta => (value.abs() <= 1.0, "zeta must lie in [-1, 1]"),
            QuarterGroup::R => (value >= 0.0, "r must be >= 0"),
        };
        if !ok {
            return Err(ScenarioError::new(
                format!("{path}.{end}"),
                format!("{rule}, got {value}"),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::from_value;
    use serde_json::json;

    fn steady(stiffness: f64, damping: f64, speed: f64) -> serde_json::Value {
        json!({
            "vehicle": { "type": "quarter_car", "mass": 1.0,
                "suspension": { "stiffness": stiffness, "damping": damping } },
            "road": { "profile": { "type": "harmonic", "wavelength": std::f64::consts::TAU, "amplitude": 1.0 },
                      "ring_wavelengths": 1, "samples_per_wavelength": 64 },
            "speed": speed,
            "study": { "type": "steady_state" }
        })
    }

    /// W = 500 · 2π/η · max(1, β): at the edge η = 500·2π/10⁷ = 3.14e-4 (speed on this car with
    /// ω0 = 1, Ω_w = 1), on both sides; a stiff car (β = 10⁵ at η = 1.5) is named by its damping.
    #[test]
    fn the_cost_of_a_steady_state_is_bounded_naming_the_dominant_field() {
        let edge = 500.0 * std::f64::consts::TAU / MAX_RADIANS;
        assert!(from_value(steady(1.0, 0.2, edge * 1.01), "x").is_ok());
        let e = from_value(steady(1.0, 0.2, edge * 0.99), "x").unwrap_err();
        assert_eq!(e.path, "speed", "{e}");
        let e = from_value(steady(1.0, 1e5, 1.5), "x").unwrap_err();
        assert_eq!(e.path, "vehicle.suspension.damping", "{e}");
    }

    /// Extreme values whose groups would be infinite are bad input naming the field.
    #[test]
    fn groups_that_cannot_be_formed_are_rejected_naming_the_field() {
        let mut v = steady(1.0, 0.2, 1.0);
        v["vehicle"]["suspension"]["friction"] = json!(1e308);
        v["road"]["profile"]["amplitude"] = json!(1e-300);
        let e = from_value(v, "x").unwrap_err();
        assert_eq!(e.path, "vehicle.suspension.friction", "{e}");
        let mut v = steady(1.0, 0.2, 1.0);
        v["study"] = json!({ "type": "hb_validation",
            "x": { "group": "eta", "from": 0.3, "to": 1e308, "n": 3 },
            "y": { "group": "zeta", "from": 0.0, "to": 0.5, "n": 3 } });
        v["vehicle"]["suspension"]["stiffness"] = json!(1e300);
        let e = from_value(v, "x").unwrap_err();
        assert_eq!(e.path, "study.x.to", "{e}");
    }

    #[test]
    fn hb_validation_axes_outside_their_domain_are_rejected() {
        let mut v = steady(1.0, 0.2, 1.0);
        v["study"] = json!({ "type": "hb_validation",
            "x": { "group": "eta", "from": 0.0, "to": 2.0, "n": 3 },
            "y": { "group": "zeta", "from": 0.0, "to": 1.5, "n": 3 } });
        assert_eq!(from_value(v.clone(), "x").unwrap_err().path, "study.x.from");
        v["study"]["x"]["from"] = json!(0.3);
        assert_eq!(from_value(v.clone(), "x").unwrap_err().path, "study.y.to");
        // Ends in the domain, but the grid rounds its last value to 0 (found by the fuzzer).
        v["study"]["y"]["to"] = json!(0.5);
        v["study"]["x"] =
            json!({ "group": "eta", "from": 18446744073709551615u64, "to": 2.5, "n": 3 });
        assert_eq!(from_value(v, "x").unwrap_err().path, "study.x.to");
    }
}
