//! # washboard-road
//!
//! The road a vehicle drives over: a periodic ring of `n_w` base wavelengths, sampled at equal
//! spacing, with
//! - [`RoadProfile`]: what a wheel reads (elevation `u` [m] and slope `du/dx` [-]) at position
//!   `x` [m]; the analytic [`HarmonicRoad`] and the sampled ring's interpolant implement it;
//! - [`Ring`]: the sampled periodic road that owns the profile,
//! - a periodic C² interpolation of the samples ([`PeriodicCubicSpline`], see [`spline`]),
//! - the tyre contact-patch filter ([`ContactPatch`], see [`patch`]),
//! - deformation laws `Δu(N)` applied after each passage ([`DeformationLaw`]), on the dynamic or
//!   the total load, with decay and pass scaling ([`Deposition`], see [`deposition`]),
//! - profiles read from and written to CSV (see [`io`]), measured profiles of any spacing
//!   resampled onto the ring (see [`import`]),
//! - ISO 8608 random roads ([`Iso8608Road`], see [`iso8608`]),
//! - the International Roughness Index of the ring ([`Iri`], see [`iri`]),
//! - the ring written as an ASAM OpenCRG road file (see [`crg`]),
//! - the building blocks of further road-evolution laws: relaxation (diffusion) exact per ring
//!   mode and, in the same FFT round trip, Exner material transport ([`Relaxation`], see
//!   [`relaxation`] and [`transport`]), the mass-conserving slope limit ([`limit_slope`], see
//!   [`slope`]), local hardening ([`Hardening`], see [`hardening`]) and the rigid-wheel envelope
//!   ([`RigidWheel`], see [`envelope`]).
//!
//! Conventions: SI units, `u` positive upward, `x` along the direction of travel; loads `N` [N]
//! in the convention of `washboard-vehicle` (`N < 0` presses the road down).
//!
//! ```
//! use washboard_road::{ContactPatch, DeformationLaw, HarmonicRoad, Ring, RoadProfile};
//! # fn main() -> Result<(), washboard_road::RoadError> {
//! let road = HarmonicRoad { amplitude: 0.01, wavelength: 1.0, phase: 0.0 };
//! let mut ring = Ring::from_harmonic(&road, 8, 256)?; // N = 2048, Δx = 1/256 m
//! let patch = ContactPatch::new(ring.len(), ring.spacing(), 0.05)?;
//! let mut seen = ring.snapshot();
//! patch.apply(&mut seen)?; // what a wheel with a 5 cm patch sees
//! let spline = washboard_road::PeriodicCubicSpline::new(&seen, ring.spacing())?;
//! let (u, du) = (spline.elevation(0.3), spline.slope(0.3));
//! assert!(u.abs() <= 0.01 && du.is_finite());
//! let mut loads = vec![-100.0; ring.len()]; // cell-mean forces from a passage [N]
//! patch.apply(&mut loads)?; // spread over the patch
//! DeformationLaw::Linear { p: 1e-6 }.apply(&mut ring, &loads)?;
//! assert!(ring.samples()[0] < 0.01); // pressed down
//! # Ok(())
//! # }
//! ```

pub mod crg;
pub mod deformation;
pub mod deposition;
pub mod envelope;
mod error;
pub mod hardening;
mod harmonic;
pub mod import;
pub mod io;
pub mod iri;
pub mod iso8608;
pub mod patch;
pub mod relaxation;
mod ring;
pub mod slope;
pub mod spline;
pub mod transport;

pub use deformation::DeformationLaw;
pub use deposition::{Deposited, Deposition, LoadBasis};
pub use envelope::{RigidWheel, WheelEnvelope, deposit_at_contact};
pub use error::RoadError;
pub use hardening::{Hardening, HardeningState};
pub use harmonic::HarmonicRoad;
pub use import::{Column, ColumnUnits, Columns, JoinReport, LengthUnit, MeasuredProfile};
pub use iri::Iri;
pub use iso8608::{Iso8608Road, RoughnessClass};
pub use patch::{ContactPatch, PatchWork};
pub use relaxation::{Relaxation, mode_wavenumber, relaxation_factor};
pub use ring::{Ring, wrap_onto_ring};
pub use slope::{SlopeLimitReport, limit_slope, limit_slope_with};
pub use spline::PeriodicCubicSpline;
pub use transport::{Transport, transport_factor};

/// What a wheel reads from the road at position `x` [m] along the ring.
pub trait RoadProfile: Sync {
    /// Elevation `u(x)` [m], positive upward.
    fn elevation(&self, x: f64) -> f64;
    /// Slope `du/dx(x)` [-]; the wheel sees `u̇ = v · du/dx` at speed `v`.
    fn slope(&self, x: f64) -> f64;
}
