//! # washboard-road
//!
//! The road a vehicle drives over: a periodic ring of `n_w` base wavelengths, sampled at equal
//! spacing, with
//! - [`RoadProfile`]: what a wheel reads (elevation `u` [m] and slope `du/dx` [-]) at position
//!   `x` [m]; the analytic [`HarmonicRoad`] and the sampled ring's interpolant implement it;
//! - a periodic C² interpolation of the samples (see `spline`),
//! - the tyre contact-patch filter (see `patch`),
//! - deformation laws `Δu(N)` applied after each passage (see `deformation`),
//! - profiles read from and written to CSV (see `io`).
//!
//! Conventions: SI units, `u` positive upward, `x` along the direction of travel.

mod error;
mod harmonic;
pub mod spline;

pub use error::RoadError;
pub use harmonic::HarmonicRoad;
pub use spline::PeriodicCubicSpline;

/// What a wheel reads from the road at position `x` [m] along the ring.
pub trait RoadProfile: Sync {
    /// Elevation `u(x)` [m], positive upward.
    fn elevation(&self, x: f64) -> f64;
    /// Slope `du/dx(x)` [-]; the wheel sees `u̇ = v · du/dx` at speed `v`.
    fn slope(&self, x: f64) -> f64;
}
