//! # washboard-road
//!
//! The road a vehicle drives over: a periodic ring of `n_w` base wavelengths, sampled at equal
//! spacing, with
//! - [`RoadProfile`]: what a wheel reads (elevation `u` [m] and slope `du/dx` [-]) at position
//!   `x` [m]; the analytic [`HarmonicRoad`] and the sampled ring's interpolant implement it;
//! - [`Ring`]: the sampled periodic road that owns the profile,
//! - a periodic C² interpolation of the samples ([`PeriodicCubicSpline`], see [`spline`]),
//! - the tyre contact-patch filter ([`ContactPatch`], see [`patch`]),
//! - deformation laws `Δu(N)` applied after each passage ([`DeformationLaw`]),
//! - profiles read from and written to CSV (see [`io`]).
//!
//! Conventions: SI units, `u` positive upward, `x` along the direction of travel.

pub mod deformation;
mod error;
mod harmonic;
pub mod io;
pub mod patch;
mod ring;
pub mod spline;

pub use deformation::DeformationLaw;
pub use error::RoadError;
pub use harmonic::HarmonicRoad;
pub use patch::ContactPatch;
pub use ring::Ring;
pub use spline::PeriodicCubicSpline;

/// What a wheel reads from the road at position `x` [m] along the ring.
pub trait RoadProfile: Sync {
    /// Elevation `u(x)` [m], positive upward.
    fn elevation(&self, x: f64) -> f64;
    /// Slope `du/dx(x)` [-]; the wheel sees `u̇ = v · du/dx` at speed `v`.
    fn slope(&self, x: f64) -> f64;
}
