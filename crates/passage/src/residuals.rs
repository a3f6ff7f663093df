//! What the residuals of a failed steady-state search did ([`classify_residuals`], defined in
//! the vehicle crate's [`washboard_vehicle::residual_trend`] with its criterion, next to the
//! searches that use it to give up early and to say so in their
//! [`washboard_vehicle::VehicleError::NotPeriodic`] message).

pub use washboard_vehicle::residual_trend::{
    CLASSIFIED_LAPS, LOG_NOISE_FLOOR, ResidualTrend, classify_residuals, student_t95,
    will_not_converge,
};
