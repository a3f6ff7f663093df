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

use super::StudyOutput;
use num_complex::Complex64;
use serde_json::{Map, Value, json};
use washboard_error::Error;
use washboard_harmonic::linear::{Amplification, LinearVehicle, amplification};
pub use washboard_plan::linear::{
    LinearPassagePlan, critical_p_hat, linear_p, linear_vehicle, reference_stiffness,
};

/// The result of the `amplification` study.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AmplificationResult {
    /// V [-].
    pub v: f64,
    /// Δε [rad].
    pub delta_eps: f64,
    /// The passage gain G [N/m].
    pub gain: Complex64,
    /// Ĝ = G/c_ref [-].
    pub gain_hat: Complex64,
    /// The contact-patch factor f [-].
    pub contact_patch_factor: f64,
    /// Road frequency Ω = v Ω_w [rad/s].
    pub omega: f64,
    /// The smallest p̂ f² above which V > 1 [-].
    pub p_hat_critical: f64,
}

/// Computes the study for the plan's linear vehicle and its passage.
pub fn compute(
    vehicle: &LinearVehicle,
    passage: &LinearPassagePlan,
) -> Result<AmplificationResult, Error> {
    let (k, speed) = (passage.base.wavenumber, passage.base.speed);
    let patch = passage.patch_factor;
    let gain = vehicle.passage_gain(speed, k)?;
    let Amplification { v, delta_eps, .. } = amplification(gain, passage.p * patch * patch);
    let gain_hat = gain / passage.reference_stiffness;
    Ok(AmplificationResult {
        v,
        delta_eps,
        gain,
        gain_hat,
        contact_patch_factor: patch,
        omega: speed * k,
        p_hat_critical: critical_p_hat(gain_hat),
    })
}

/// The summary fields of the result (no files).
pub fn outputs(r: &AmplificationResult) -> StudyOutput {
    let mut summary = Map::new();
    summary.insert("V".into(), Value::from(r.v));
    summary.insert("delta_eps".into(), Value::from(r.delta_eps));
    summary.insert("gain".into(), json!({ "re": r.gain.re, "im": r.gain.im }));
    summary.insert(
        "gain_hat".into(),
        json!({ "re": r.gain_hat.re, "im": r.gain_hat.im }),
    );
    summary.insert(
        "contact_patch_factor".into(),
        Value::from(r.contact_patch_factor),
    );
    summary.insert("omega".into(), Value::from(r.omega));
    summary.insert("p_hat_critical".into(), Value::from(r.p_hat_critical));
    StudyOutput {
        summary,
        files: Vec::new(),
        warnings: Vec::new(),
    }
}
