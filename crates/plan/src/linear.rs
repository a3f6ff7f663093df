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

/// The deformation factor p [m/N] of a linear law; an error for any other law.
pub fn linear_p(scenario: &Scenario) -> Result<f64, Error> {
    match scenario.deformation {
        DeformationSpec::Linear { p } => Ok(p),
        DeformationSpec::Power { .. } => Err(Error::Needs {
            what: format!("`{}`", scenario.study.kind()),
            needs: "the linear deformation law Δu = p·N (V and Δε are not defined for a power law)",
        }),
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
