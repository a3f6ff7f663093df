//! The linear vehicle of a scenario and the quantities of one passage over a harmonic road that
//! `amplification` and `map` share.

use num_complex::Complex64;
use washboard_error::Error;
use washboard_harmonic::HarmonicError;
use washboard_harmonic::linear::LinearVehicle;
use washboard_scenario::{DeformationSpec, Scenario, VehicleSpec};

/// The validated linear model of a scenario's vehicle (an error for nonlinear suspensions).
/// Wheeled cars: the two-mass responses of [`washboard_harmonic::linear_wheeled`] (the tyre
/// force loads the road).
pub fn linear_vehicle(vehicle: &VehicleSpec) -> Result<LinearVehicle, HarmonicError> {
    use washboard_harmonic::linear_wheeled::{LinearWheeledHalfCar, LinearWheeledQuarterCar};
    use washboard_vehicle::{WheeledHalfCar, WheeledQuarterCar};
    match vehicle {
        VehicleSpec::QuarterCar {
            car,
            wheel: Some(wheel),
            ..
        } => LinearWheeledQuarterCar::new(&WheeledQuarterCar {
            body: *car,
            wheel: *wheel,
        })
        .map(LinearVehicle::WheeledQuarter),
        VehicleSpec::HalfCar {
            car,
            wheels: Some([front_wheel, rear_wheel]),
            ..
        } => LinearWheeledHalfCar::new(&WheeledHalfCar {
            body: *car,
            front_wheel: *front_wheel,
            rear_wheel: *rear_wheel,
        })
        .map(LinearVehicle::WheeledHalf),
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

/// The deformation factor p [m/N] of a linear law; for any other law bad input naming
/// `deformation.law`.
pub fn linear_p(s: &Scenario) -> Result<f64, Error> {
    match s.deformation {
        DeformationSpec::Linear { p } => Ok(p),
        DeformationSpec::Power { .. } => Err(crate::invalid(
            "deformation.law",
            format!(
                "`{}` needs the linear deformation law Δu = p·N (V and Δε are not defined for a power law)",
                s.study.kind()
            ),
        )),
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

/// One passage of the linear vehicle over the harmonic road, resolved once for `amplification`
/// and `map`: the operating point (vehicle, speed, wavenumber), the linear law's p and the
/// contact patch's factor at the road's wavenumber. Nothing after the plan reads the scenario's
/// road or vehicle for these studies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearPassagePlan {
    /// The vehicle, the speed v [m/s] and the road's base wavenumber Ω_w [rad/m].
    pub base: washboard_scenario::groups::OperatingPoint,
    /// Deformation factor p [m/N] of the linear law.
    pub p: f64,
    /// The contact-patch factor `f = sinc(Ω_w a/2)` at the base wavenumber (1 for point
    /// contact) [-]; maps keep it over the grid, since no group changes a or Ω_w.
    pub patch_factor: f64,
    /// The reference stiffness c_ref [N/m] of `p̂ = p·c_ref` and `Ĝ = G/c_ref`.
    pub reference_stiffness: f64,
}

impl LinearPassagePlan {
    /// The scenario's passage (its deformation law must be linear).
    pub fn of(scenario: &Scenario) -> Result<Self, Error> {
        let base = washboard_scenario::groups::OperatingPoint::of(scenario);
        Ok(Self {
            base,
            p: linear_p(scenario)?,
            patch_factor: washboard_road::patch::contact_patch_factor(
                base.wavenumber,
                scenario.vehicle.contact_length(),
            ),
            reference_stiffness: reference_stiffness(&scenario.vehicle),
        })
    }
}
