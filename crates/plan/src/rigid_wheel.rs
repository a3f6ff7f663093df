//! The rigid wheel of a plan (`vehicle.contact_model: "rigid_wheel"`): the wheel on its ring,
//! its shifted deposit per pass, and the check that one step of it cannot overshoot.

use washboard_error::{Error, ScenarioError};
use washboard_road::{LoadBasis, RigidWheel};
use washboard_scenario::{DeformationSpec, Scenario};

fn invalid(path: &str, message: impl Into<String>) -> Error {
    Error::Invalid(ScenarioError::new(path, message))
}

/// The rigid wheel of `s` on its ring, if `vehicle.contact_model` asks for one,
/// and its shifted deposit per pass `E = p·ΣS·R_Δ` [m²] under the total load with `static_load`
/// ΣS [N] (0 under the dynamic load, whose shifted deposit is of second order), for steps of
/// `passes` represented passes.
///
/// # Errors
/// A rigid wheel under the power law (not in this release), a wheel longer
/// than the ring (naming `vehicle.wheel.radius`), a shifted deposit too large for the ring's
/// short waves (naming `deformation.p`).
pub(crate) fn rigid_wheel_of(
    s: &Scenario,
    static_load: f64,
    passes: usize,
) -> Result<(Option<RigidWheel>, f64), Error> {
    let Some(radius) = s.vehicle.rigid_wheel() else {
        return Ok((None, 0.0));
    };
    let DeformationSpec::Linear { p } = s.deformation else {
        return Err(invalid(
            "vehicle.contact_model",
            "the rigid wheel's shifted deposit is the linear law's (Δu = −p·N); use the patch with the power law",
        ));
    };
    let wheel = RigidWheel::new(s.road.samples(), s.road.spacing(), radius)
        .map_err(|e| invalid("vehicle.wheel.radius", e.to_string()))?;
    let envelope = match s.deposition.load {
        LoadBasis::Total => p * static_load * wheel.effective_radius(),
        LoadBasis::Dynamic => 0.0,
    };
    check_envelope_step(s, envelope * passes as f64)?;
    Ok((Some(wheel), envelope))
}

/// The shifted deposit acts like one explicit diffusion step of `E_step = M·p·ΣS·R_Δ` [m²] per
/// step (per mode `1 − E_step k sin(kΔx)/Δx`): it overshoots, and the shortest waves grow
/// without bound, where `E_step · max_k k sin(kΔx)/Δx > 2` over the ring's modes. Refused
/// there, naming `deformation.p` (a real road settles far less per pass than that).
fn check_envelope_step(s: &Scenario, step: f64) -> Result<(), Error> {
    let dx = s.road.spacing();
    let worst = washboard_spectrum::wavenumbers(s.road.samples(), dx)
        .iter()
        .map(|k| k * (k * dx).sin() / dx)
        .fold(0.0, f64::max);
    if step * worst > 2.0 {
        return Err(invalid(
            "deformation.p",
            format!(
                "with the rigid wheel the static load lands at the contact point, a diffusion of p·ΣS·R_Δ·M = {step:.3e} m² per step: above 2/{worst:.4e} = {:.3e} m² it overshoots and the ring's short waves grow without bound; lower p (or study.passes_per_vehicle), or use a coarser ring",
                2.0 / worst
            ),
        ));
    }
    Ok(())
}
