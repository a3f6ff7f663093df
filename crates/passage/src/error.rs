//! The passage's error type.

use thiserror::Error;

/// Everything that can go wrong while driving a steady lap.
#[derive(Debug, Error)]
pub enum PassageError {
    /// A configuration value is out of its range.
    #[error("{name}: {requirement}, got {value}")]
    InvalidConfig {
        /// Which value (e.g. `speed`).
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// The road given to the lap does not match the configuration.
    #[error("the road holds {found} samples, the passage is configured for {expected}")]
    RoadMismatch {
        /// Samples configured.
        expected: usize,
        /// Samples of the road.
        found: usize,
    },
    /// The warm start belongs to another driver or vehicle.
    #[error("warm start: {0}")]
    WarmStart(WarmStartMismatch),
    /// The vehicle's exact or general (event-aware integrator) path failed (a steady-state
    /// search that found no periodic lap, [`washboard_vehicle::VehicleError::NotPeriodic`],
    /// says what its last residuals did as [`crate::residuals::classify_residuals`] reads them).
    #[error(transparent)]
    Vehicle(#[from] washboard_vehicle::VehicleError),
    /// The integrator failed while recording the lap.
    #[error(transparent)]
    Integrator(#[from] washboard_integrator::IntegratorError),
    /// The road spline could not be built.
    #[error(transparent)]
    Road(#[from] washboard_road::RoadError),
}

impl PassageError {
    /// True for the error of a steady-state search that found no periodic lap within its laps
    /// (the one on which [`crate::PassageMode::Auto`] records a transient passage instead).
    pub fn is_not_periodic(&self) -> bool {
        matches!(
            self,
            PassageError::Vehicle(washboard_vehicle::VehicleError::NotPeriodic { .. })
        )
    }
}

/// Why a warm start cannot start a driver (the text follows `warm start: ` in a passage's error
/// and `warm[i]` in a checkpoint's refusal).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum WarmStartMismatch {
    /// A value of its state is NaN or infinite.
    #[error("the state is not finite")]
    NotFinite,
    /// A general-integrator start of another vehicle's shape.
    #[error("holds {state} state values and {modes} modes, this vehicle has {len} and {wheels}")]
    Shape {
        /// State values it holds.
        state: usize,
        /// Contact modes it holds.
        modes: usize,
        /// State values this vehicle has.
        len: usize,
        /// Wheels (contact modes) this vehicle has.
        wheels: usize,
    },
    /// An exact-path start offered to the general integrator.
    #[error("belongs to the exact path, this run uses the general integrator")]
    ExactPath,
    /// A general-integrator start offered to the exact path.
    #[error("belongs to the general integrator, this run uses the exact path")]
    GeneralPath,
    /// A general-integrator start without a state vector to extrapolate from.
    #[error("holds no state vector")]
    NoStateVector,
}
