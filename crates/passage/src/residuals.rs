//! The non-convergence message of a failed steady-state search ([`not_periodic_message`]),
//! built from what its residuals did ([`classify_residuals`], defined in the vehicle crate's
//! [`washboard_vehicle::residual_trend`] with its criterion, next to the searches that use it to
//! give up early).

use washboard_vehicle::VehicleError;
pub use washboard_vehicle::residual_trend::{
    CLASSIFIED_LAPS, LOG_NOISE_FLOOR, ResidualTrend, classify_residuals, student_t95,
    will_not_converge,
};

/// The message of a failed steady-state search ([`VehicleError::NotPeriodic`]) with the
/// residuals classified here (`None` for any other error): the vehicle crate's own wording
/// with its diagnosis replaced by [`classify_residuals`]'s.
pub fn not_periodic_message(error: &VehicleError) -> Option<String> {
    let VehicleError::NotPeriodic {
        laps,
        residual,
        tolerance,
        history,
        events,
        ..
    } = error
    else {
        return None;
    };
    let items: Vec<String> = history.iter().map(|r| format!("{r:.2e}")).collect();
    Some(format!(
        "no periodic state after {laps} laps: residual {residual:e} > tolerance {tolerance:e}; {}; last residuals [{}], {events} events per lap",
        classify_residuals(history, *tolerance),
        items.join(", ")
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_message_says_what_the_residuals_did() {
        let error = |history: Vec<f64>| VehicleError::NotPeriodic {
            laps: 500,
            residual: *history.last().unwrap(),
            tolerance: 1e-10,
            diagnosis: washboard_vehicle::steady::NonConvergence::TooFewLaps,
            history,
            events: 12,
        };
        let flat = error(vec![
            1.1e-2, 0.93e-2, 1.05e-2, 1.02e-2, 0.9e-2, 1.08e-2, 1.07e-2, 0.95e-2,
        ]);
        let message = not_periodic_message(&flat).unwrap();
        assert!(
            message.starts_with("no periodic state after 500 laps"),
            "{message}"
        );
        assert!(message.contains("no trend"), "{message}");
        assert!(!message.contains("more laps needed"), "{message}");
        let falling = error((0..8).map(|k| 1e-3 * 0.984f64.powi(k)).collect());
        let message = not_periodic_message(&falling).unwrap();
        assert!(message.contains("falling by a factor 0.984"), "{message}");
        assert!(message.contains("more laps needed"), "{message}");
        let other = VehicleError::InvalidState { y: 0.0, ydot: 0.0 };
        assert_eq!(not_periodic_message(&other), None);
    }
}
