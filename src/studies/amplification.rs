//! The `amplification` study: V and Δε of one passage of a linear vehicle over the harmonic road
//! (paper §2), from the frequency response of [`washboard_harmonic::linear`].
//!
//! A road `û cos(Ω_w x + φ)` becomes `V û cos(Ω_w x + φ + Δε)` with `V e^{iΔε} = 1 + p G f²`:
//! `G` [N/m] the passage gain (both wheels' forces per unit road, each loading the road where it
//! is), `f = sinc(Ω_w a/2)` the contact-patch factor (1 for the paper's point contact, `a = 0`).
//!
//! Summary fields: `V`, `delta_eps` [rad], `gain` (`{re, im}` of G [N/m]), `gain_hat`
//! (G / c_ref with c_ref = c_f, or c for a quarter car), `contact_patch_factor`, `omega`
//! [rad/s], and `p_hat_critical`: the smallest `p̂ f²` above which `V > 1`
//! (`−2 Re Ĝ/|Ĝ|²` where `Re Ĝ < 0`; 0 where every `p̂ > 0` amplifies).

use super::{RunContext, StudyOutput};
use crate::error::Error;
use crate::scenario::{DeformationSpec, Scenario, VehicleSpec};
use num_complex::Complex64;
use serde_json::{Map, Value, json};
use washboard_harmonic::HarmonicError;
use washboard_harmonic::linear::{
    Amplification, LinearVehicle, amplification, contact_patch_factor,
};

/// The validated linear model of a scenario's vehicle (an error for nonlinear suspensions).
pub fn linear_vehicle(vehicle: &VehicleSpec) -> Result<LinearVehicle, HarmonicError> {
    match vehicle {
        VehicleSpec::QuarterCar { car, .. } => LinearVehicle::quarter(car),
        VehicleSpec::HalfCar { car, .. } => LinearVehicle::half(car),
    }
}

/// The stiffness [N/m] that makes `p̂ = p·c_ref` and `Ĝ = G/c_ref`: `c_f` (half car) or `c`.
pub fn reference_stiffness(vehicle: &VehicleSpec) -> f64 {
    match vehicle {
        VehicleSpec::QuarterCar { car, .. } => car.suspension.stiffness,
        VehicleSpec::HalfCar { car, .. } => car.front.suspension.stiffness,
    }
}

/// The deformation factor p [m/N] of a linear law; an error for any other law.
pub fn linear_p(scenario: &Scenario) -> Result<f64, Error> {
    match scenario.deformation {
        DeformationSpec::Linear { p } => Ok(p),
        DeformationSpec::Power { .. } => Err(Error::Failed(format!(
            "`{}` needs the linear deformation law Δu = p·N (V and Δε are not defined for a power law)",
            scenario.study.kind()
        ))),
    }
}

/// The smallest `p̂` (times f²) above which one passage amplifies (`V > 1`), from `Ĝ`:
/// `|1 + p̂Ĝ|² > 1 ⟺ p̂ (2 Re Ĝ + p̂ |Ĝ|²) > 0`, so `−2 Re Ĝ/|Ĝ|²` where `Re Ĝ < 0`, else 0.
pub fn critical_p_hat(gain_hat: Complex64) -> f64 {
    if gain_hat.re < 0.0 {
        -2.0 * gain_hat.re / gain_hat.norm_sqr()
    } else {
        0.0
    }
}

/// Runs the `amplification` study.
pub fn run(scenario: &Scenario, _ctx: &RunContext) -> Result<StudyOutput, Error> {
    let vehicle = linear_vehicle(&scenario.vehicle)
        .map_err(|e| Error::Failed(format!("amplification: {e}")))?;
    let p = linear_p(scenario)?;
    let k = scenario.road.wavenumber();
    let patch = contact_patch_factor(k, scenario.vehicle.contact_length());
    let gain = vehicle
        .passage_gain(scenario.speed, k)
        .map_err(|e| Error::Failed(format!("amplification: {e}")))?;
    let Amplification { v, delta_eps, .. } = amplification(gain, p * patch * patch);
    let gain_hat = gain / reference_stiffness(&scenario.vehicle);
    let mut summary = Map::new();
    summary.insert("V".into(), Value::from(v));
    summary.insert("delta_eps".into(), Value::from(delta_eps));
    summary.insert("gain".into(), json!({ "re": gain.re, "im": gain.im }));
    summary.insert(
        "gain_hat".into(),
        json!({ "re": gain_hat.re, "im": gain_hat.im }),
    );
    summary.insert("contact_patch_factor".into(), Value::from(patch));
    summary.insert("omega".into(), Value::from(scenario.speed * k));
    summary.insert(
        "p_hat_critical".into(),
        Value::from(critical_p_hat(gain_hat)),
    );
    Ok(StudyOutput {
        summary,
        files: Vec::new(),
        warnings: Vec::new(),
    })
}
