//! The crate's error type (shared by the linear, hb1 and mhb modules; each adds its own variants).

/// Everything that can go wrong in `washboard-harmonic`; every variant names the offending value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HarmonicError {
    // ---- linear frequency response (linear.rs) ----
    /// The linear frequency response was asked of a vehicle with a nonlinear suspension element.
    #[error(
        "the linear frequency response needs linear suspensions: {axle} has bilinear = {bilinear}, friction = {friction} N, cubic stiffness = {cubic_stiffness} N/m^3"
    )]
    NonlinearSuspension {
        /// Which element (`"quarter car"`, `"front"`, `"rear"`).
        axle: &'static str,
        /// Its bilinear damping ratio ζ [-].
        bilinear: f64,
        /// Its Coulomb friction force R [N].
        friction: f64,
        /// Its cubic stiffness c₃ [N/m³].
        cubic_stiffness: f64,
    },
    /// A vehicle or operating parameter is out of its domain (non-finite, negative, zero mass…).
    #[error("invalid parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Name of the parameter (e.g. `"mass"`, `"front.distance"`).
        name: &'static str,
        /// The value given.
        value: f64,
        /// What the value must satisfy.
        reason: &'static str,
    },
    /// The undamped system is driven exactly at a natural frequency: the response is unbounded.
    #[error("the linear response is singular at angular frequency {omega} rad/s (undamped resonance)")]
    Resonance {
        /// Angular excitation frequency Ω [rad/s].
        omega: f64,
    },
}
