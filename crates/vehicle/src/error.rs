//! The one error type of the vehicle crate (the exact and the general path).

use crate::residual_trend::ResidualTrend;
use thiserror::Error;
use washboard_integrator::IntegratorError;

/// Why a vehicle model could not be built or driven. Every variant names the offending
/// parameter or value (SI units).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum VehicleError {
    /// The spring is progressive (`c₃ ≠ 0`): the motion is no longer linear within a mode.
    #[error(
        "cubic stiffness c3 = {cubic_stiffness} N/m^3: the exact path needs a linear spring (c3 = 0); use the general integrator"
    )]
    CubicStiffness {
        /// The offending cubic stiffness c₃ [N/m³].
        cubic_stiffness: f64,
    },
    /// A parameter is out of its range (or not finite).
    #[error("invalid {name} = {value}: {requirement}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// The value given (SI units).
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// The road has no knot intervals.
    #[error("the road has no knot intervals")]
    EmptyRoad,
    /// A road coefficient is not finite.
    #[error("road coefficient {index} of knot interval {interval} is not finite ({value})")]
    NonFiniteRoad {
        /// Knot interval.
        interval: usize,
        /// Coefficient index (0..4 for a, b, c, d).
        index: usize,
        /// The value.
        value: f64,
    },
    /// The road's knot spacing differs from the one the propagator was built for.
    #[error(
        "road spacing {road} m differs from the spacing {expected} m the propagator was built for"
    )]
    SpacingMismatch {
        /// Spacing the exact propagator was built for [m].
        expected: f64,
        /// Spacing of the road [m].
        road: f64,
    },
    /// The start state is not finite.
    #[error("start state not finite: y = {y} m, ydot = {ydot} m/s")]
    InvalidState {
        /// Displacement y [m].
        y: f64,
        /// Velocity ẏ [m/s].
        ydot: f64,
    },
    /// Too many mode switches within one half knot interval.
    #[error(
        "Zeno-like switching: {events} mode switches within one half knot interval near x = {x} m (t = {time} s into the lap)"
    )]
    Zeno {
        /// Position of the wheel [m].
        x: f64,
        /// Time since the lap start [s].
        time: f64,
        /// Switches counted in that half interval.
        events: usize,
    },
    /// The lap-start state did not repeat within the allowed number of laps.
    #[error(
        "no periodic state after {laps} laps: residual {residual:e} > tolerance {tolerance:e}; {diagnosis}; last residuals {history}, {events} events per lap",
        history = crate::steady::format_history(history)
    )]
    NotPeriodic {
        /// Laps (periods) driven.
        laps: usize,
        /// Last relative residual.
        residual: f64,
        /// Requested tolerance.
        tolerance: f64,
        /// What its last residuals did (boxed: the error stays small).
        diagnosis: Box<ResidualTrend>,
        /// The last residuals, oldest first.
        history: Vec<f64>,
        /// Mode switches of the last lap whose counters were kept (0 when none was).
        events: usize,
    },
    /// The integration failed.
    #[error(transparent)]
    Integrator(#[from] IntegratorError),
    /// The vehicle is stiff for the explicit integrator: its fastest mode alone would set the
    /// number of steps.
    #[error(
        "stiff vehicle for the explicit integrator: its fastest mode (|λ| ≈ {rate:e} 1/s) caps the step at the stability limit h ≤ {limit}/|λ|, so one period of {period:e} s needs at least {min_steps:.3e} steps (more than {budget:e}), whatever the tolerance; the exact propagation (solver.method = \"exact\" or \"auto\" in a multipass study of a piecewise-linear quarter car) has no step-size limit; otherwise soften the suspension (a looser tolerance does not lift a stability limit)"
    )]
    Stiff {
        /// Estimated modulus of the fastest eigenvalue [1/s].
        rate: f64,
        /// The method's stability limit of `h·|λ|` [-].
        limit: f64,
        /// The period [s].
        period: f64,
        /// The fewest steps per period the stability limit allows.
        min_steps: f64,
        /// The budget of steps per period ([`crate::hybrid::MAX_STEPS_PER_PERIOD`]).
        budget: f64,
    },
    /// The first period took more than [`crate::hybrid::MAX_STEPS_PER_PERIOD`] steps, set by the fastest mode
    /// (mean step within its stability limit, and far more steps than the road's breakpoints
    /// and the events ask for): the integrator resolves a fast, lightly damped ringing.
    #[error(
        "stiff vehicle for the explicit integrator: the first period of {period:e} s took {steps} steps (mean step {h_mean:e} s = {h_lambda:.3}/|λ| for the fastest mode, |λ| ≈ {rate:e} 1/s), far more than its {breakpoints} road breakpoints and {events} events need, and up to solver.max_laps periods may follow; the exact propagation (solver.method = \"exact\" or \"auto\" in a multipass study of a piecewise-linear quarter car) has no step-size limit; otherwise soften the suspension (a looser tolerance does not lift a stability limit)"
    )]
    StiffSteps {
        /// Estimated modulus of the fastest eigenvalue [1/s].
        rate: f64,
        /// The period [s].
        period: f64,
        /// Steps of the first period.
        steps: usize,
        /// Mean step [s].
        h_mean: f64,
        /// `h_mean·|λ|` [-].
        h_lambda: f64,
        /// Breakpoints of the vector field within the period.
        breakpoints: usize,
        /// Events of the first period.
        events: usize,
    },
    /// The integrator found the steps held at its stability limit (Hairer's stiffness test).
    #[error(
        "{source}; the exact propagation (solver.method = \"exact\" or \"auto\" in a multipass study of a piecewise-linear quarter car) has no step-size limit; otherwise soften the suspension (a looser tolerance does not lift a stability limit)"
    )]
    StiffIntegration {
        /// The integrator's report.
        source: IntegratorError,
    },
}
