//! # washboard-test-models
//!
//! Reference problems for the tests and benches of the washboard workspace, each returned with
//! its exact (closed-form) or reference solution, written independently of the code under test
//! (no dependency on any washboard crate):
//!
//! - [`den_hartog`]: the harmonically forced oscillator with viscous and Coulomb friction and
//!   Den Hartog's (1931) exact non-stop steady state;
//! - [`forced`]: the undamped oscillator forced at twice its natural frequency with its exact
//!   solution (the integrator's smooth test problem);
//! - [`fourier`]: the Fourier coefficients of a piecewise-smooth periodic function by composite
//!   Simpson on each smooth piece (the oracle of the harmonic-balance tests);
//! - [`quarter_rk4`]: the dimensionless quarter car (bilinear damper, smooth or exact Coulomb
//!   friction) driven to its periodic steady state by fixed-step RK4, with the harmonics of the
//!   last period and its periodicity residual (the time-domain reference of the MHB tests);
//! - [`rk4`]: the classical RK4 step every time-domain reference takes.
//!
//! Dev-only (`publish = false`): a dev-dependency of the crates whose tests use it.

pub mod den_hartog;
pub mod forced;
pub mod fourier;
pub mod quarter_rk4;
pub mod rk4;

pub use den_hartog::{DenHartog, DenHartogProblem};
pub use forced::ForcedOscillator;
pub use fourier::fourier_coefficients;
pub use quarter_rk4::{QuarterCarOde, SteadyReference, sampled_harmonics};
pub use rk4::rk4_step;
